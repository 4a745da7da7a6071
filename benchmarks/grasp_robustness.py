"""Scripted-grasp robustness: success under per-step command noise and object pose offsets.

For each robot (``--envs``), object and condition this runs the scripted grasp on seeds
``--seed .. --seed + N - 1`` and reports the success rate with its 95 % Wilson interval.
``--policy open-loop`` (default) is the tuned bend profile of each object
(:class:`secr_env.policies.TunedGraspPolicy`); ``--policy closed-loop`` steers it towards the
object (:class:`secr_env.policies.ClosedLoopGraspPolicy`); ``--policy contact-wrap`` is the wrap
closed on contact (:class:`secr_env.policies.ContactWrapPolicy`, not tuned per object), with
``--policy-kwargs`` (a JSON object) for its arguments. Conditions:

* ``noise=S``: per-step Gaussian noise of std ``S`` on all three commands, clipped to
  [-1, 1]; the noise of episode ``seed`` comes from ``np.random.default_rng([12345, seed])``,
  so every model variant sees the same noise;
* ``offset=AXIS:D``: the object's nominal pose moved by ``D`` metres along world ``AXIS``
  (x, y or z) before the usual +-3 mm randomisation. A seed whose start would overlap the
  arm (the environment refuses it) is counted as an invalid start and left out of the rate.

Also reported per condition when ``--cone`` is given, over the robot-object contacts of the
hold phase (after release), sampled once per control step:

* ``cone_limit_fraction``: the fraction of contact steps whose friction uses > 95 % of the
  elliptic cone (sliding, torsional and rolling components, each over its coefficient);
* ``cone_limit_force_fraction``: the share of the normal force that those contacts carry;
* ``sliding_limit_fraction``: the fraction of contact steps whose sliding friction alone uses
  > 95 % of the cone (the torsional and rolling torques left out);
* ``cone_limit_dominant``: among the contacts at the limit, the fraction whose largest
  normalised component is sliding, torsional or rolling.

Run: ``PYTHONPATH=. python benchmarks/grasp_robustness.py --episodes 100 --seed 1000
--noise 0,0.03,0.1 --offsets 0.01 --json out/grasp_robustness.json`` (``--jobs 2`` runs the
cells in two processes).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import sys
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

import secr_env  # noqa: F401
from secr_env._io import write_text_atomic
from secr_env.policies import ClosedLoopGraspPolicy, ContactWrapPolicy, Policy, TunedGraspPolicy
from secr_env.tasks.grasp import OBJECTS
from secr_env.training.evaluation import wilson_interval

NOISE_SEED = 12345
CONE_LIMIT = 0.95
#: ``--policy`` values: the scripted grasp policy of a robot (its ``GRASP_DESIGNS`` rows), or
#: the contact-closed wrap; each makes the policy for an env and ``--policy-kwargs``.
GRASP_POLICIES: dict[str, Any] = {
    "open-loop": lambda env, **kw: TunedGraspPolicy.for_env(env),
    "closed-loop": lambda env, **kw: ClosedLoopGraspPolicy.for_env(env),
    "contact-wrap": lambda env, **kw: ContactWrapPolicy(**kw),
}
#: The policies that take ``--policy-kwargs``.
POLICIES_WITH_KWARGS = ("contact-wrap",)


#: Names of the friction components of a condim-6 contact, in ``cone_limit_dominant``.
CONE_COMPONENTS = ("sliding", "torsional", "rolling")


def _cone_terms(
    model: mujoco.MjModel, data: mujoco.MjData, i: int, f6: np.ndarray
) -> tuple[float, np.ndarray]:
    """Normal force (N) of contact ``i`` and its friction's cone usage by component, shape (3,):
    the norm of (sliding, torsional, rolling) force or torque over its coefficient, divided by
    the normal force; the norm of the three is the usage of the elliptic cone (1 = on it)."""
    c = data.contact[i]
    mujoco.mj_contactForce(model, data, i, f6)
    parts = np.zeros(3)
    if f6[0] <= 0.0:
        return 0.0, parts
    dim = int(c.dim)
    q = f6[1:dim] / np.asarray(c.friction[: dim - 1]) / f6[0]
    parts[0] = np.hypot(q[0], q[1])
    if dim >= 4:
        parts[1] = abs(q[2])
    if dim == 6:
        parts[2] = np.hypot(q[3], q[4])
    return float(f6[0]), parts


def run_cell(
    env_id: str,
    obj: str,
    episodes: int,
    seed: int,
    noise: float,
    offset: tuple[str, float] | None,
    cone: bool,
    env_kwargs: dict[str, Any],
    policy: str = "open-loop",
    policy_kwargs: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Success count of the scripted grasp in one condition (see the module docstring)."""
    env = gym.make(env_id, object=obj, **env_kwargs)
    u = env.unwrapped
    options = None
    if offset is not None:
        axis, d = offset
        off = np.zeros(3)
        off["xyz".index(axis)] = d
        options = {"object_offset_m": off}
    # the robot's designs and release time, or the contact wrap's arguments
    script: Policy = GRASP_POLICIES[policy](env, **(policy_kwargs or {}))
    # A plain first reset: gymnasium's passive env checker breaks (TypeError at the next step)
    # when the first reset of an env raises, as an invalid offset's does. Seeded resets follow.
    env.reset(seed=seed)
    held, at_limit, contact_steps, invalid = 0, 0, 0, 0
    sliding_limit, fn_total, fn_at_limit = 0, 0.0, 0.0
    dominant = np.zeros(3, dtype=np.int64)
    f6 = np.zeros(6)
    for i in range(episodes):
        rng = np.random.default_rng([NOISE_SEED, seed + i])
        try:
            obs, info = env.reset(seed=seed + i, options=options)
        except ValueError:  # an offset that starts the object inside the arm: no grasp
            invalid += 1
            continue
        script.reset()
        done = False
        while not done:
            a = script.act(obs, info)
            if noise > 0.0:
                a = np.clip(a + rng.normal(0.0, noise, 3), -1.0, 1.0).astype(np.float32)
            obs, _, term, trunc, info = env.step(a)
            done = term or trunc
            if cone and info["released"]:
                g = u.objects[u.active].geom
                for k in range(u.data.ncon):
                    c = u.data.contact[k]
                    if g in (c.geom1, c.geom2):
                        fn, parts = _cone_terms(u.model, u.data, k, f6)
                        contact_steps += 1
                        fn_total += fn
                        sliding_limit += parts[0] > CONE_LIMIT
                        if np.linalg.norm(parts) > CONE_LIMIT:
                            at_limit += 1
                            fn_at_limit += fn
                            dominant[np.argmax(parts)] += 1
        held += bool(info["is_success"])
    valid = episodes - invalid
    lo, hi = wilson_interval(held, valid) if valid else (float("nan"), float("nan"))
    out = {
        "env": env_id,
        "object": obj,
        "noise": noise,
        "offset": None if offset is None else f"{offset[0]}:{offset[1]:+g}",
        "policy": policy,
        "held": held,
        "episodes": valid,
        "invalid_starts": invalid,
        "rate": held / valid if valid else None,
        "ci95": [lo, hi],
    }
    if cone:
        # no contact after release: the fractions are None
        out["contact_steps"] = contact_steps
        out["cone_limit_fraction"] = at_limit / contact_steps if contact_steps else None
        out["cone_limit_force_fraction"] = fn_at_limit / fn_total if fn_total > 0 else None
        out["sliding_limit_fraction"] = sliding_limit / contact_steps if contact_steps else None
        out["cone_limit_dominant"] = (
            dict(zip(CONE_COMPONENTS, (dominant / at_limit).tolist(), strict=True))
            if at_limit
            else None
        )
    return out


def _fmt(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--envs", default="SECR-Grasp-v0,CCECR-Grasp-v0")
    ap.add_argument("--objects", default=",".join(OBJECTS))
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--noise", default="0,0.03,0.1", help="comma-separated noise stds")
    ap.add_argument("--offsets", default="", help="offset distance in m (each axis, +-)")
    ap.add_argument("--cone", action="store_true", help="report the cone-limit fraction")
    ap.add_argument("--env-kwargs", default="{}", help="JSON keyword arguments for gym.make")
    ap.add_argument("--policy", choices=sorted(GRASP_POLICIES), default="open-loop")
    ap.add_argument("--policy-kwargs", default="{}", help="JSON arguments of --policy contact-wrap")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--json", default=None, help="write the results here (atomically)")
    args = ap.parse_args(argv)
    try:
        env_kwargs = json.loads(args.env_kwargs)
        policy_kwargs = json.loads(args.policy_kwargs)
        noises = [float(x) for x in args.noise.split(",") if x]
        offsets = [float(x) for x in args.offsets.split(",") if x]
    except ValueError as exc:
        print(f"secr-env: error: {exc}", file=sys.stderr)
        return 2
    if args.episodes < 1 or args.jobs < 1 or not isinstance(env_kwargs, dict):
        print(
            "secr-env: error: --episodes and --jobs must be >= 1, --env-kwargs a JSON object",
            file=sys.stderr,
        )
        return 2
    if not isinstance(policy_kwargs, dict) or (
        policy_kwargs and args.policy not in POLICIES_WITH_KWARGS
    ):
        print(
            f"secr-env: error: --policy-kwargs must be a JSON object, for --policy "
            f"{' or '.join(POLICIES_WITH_KWARGS)} only",
            file=sys.stderr,
        )
        return 2
    if args.policy in POLICIES_WITH_KWARGS:
        try:  # a bad argument is refused before any episode runs
            GRASP_POLICIES[args.policy](None, **policy_kwargs)
        except (TypeError, ValueError) as exc:
            print(f"secr-env: error: --policy-kwargs: {exc}", file=sys.stderr)
            return 2
    cells = []
    for env_id in args.envs.split(","):
        for obj in args.objects.split(","):
            for s in noises:
                cells.append(
                    (env_id, obj, args.episodes, args.seed, s, None, args.cone, env_kwargs)
                    + (args.policy, policy_kwargs)
                )
            for d in offsets:
                for axis in "xyz":
                    for sign in (1.0, -1.0):
                        off = (axis, sign * d)
                        cells.append(
                            (env_id, obj, args.episodes, args.seed, 0.0, off, False, env_kwargs)
                            + (args.policy, policy_kwargs)
                        )
    if args.jobs == 1:
        results = [run_cell(*cell) for cell in cells]
    else:
        # spawn, not fork: a process that has run MuJoCo's thread pools (mujoco.batch) must
        # not be forked (its children crash joining threads that do not exist in them).
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(args.jobs, mp_context=ctx) as pool:
            results = list(pool.map(run_cell, *zip(*cells, strict=True)))
    for r in results:
        extra = ""
        if r.get("cone_limit_fraction") is not None:
            keys = ("cone_limit_fraction", "cone_limit_force_fraction", "sliding_limit_fraction")
            extra = "  cone-limit {} (force {}, sliding alone {})".format(
                *map(_fmt, map(r.get, keys))
            )
        if r["invalid_starts"]:
            extra += f"  ({r['invalid_starts']} starts inside the arm, not run)"
        print(
            f"{r['env']:16s} {r['object']:9s} noise {r['noise']:<5g} offset {r['offset'] or '-':9s}"
            f" {r['held']:3d}/{r['episodes']}  [{r['ci95'][0]:.2f}, {r['ci95'][1]:.2f}]{extra}"
        )
    if args.json:
        write_text_atomic(args.json, json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
