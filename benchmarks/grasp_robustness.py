"""Scripted-grasp robustness: success under per-step command noise and object pose offsets.

For each robot (``--envs``), object and condition this runs the scripted grasp on seeds
``--seed .. --seed + N - 1`` and reports the success rate with its 95 % Wilson interval.
``--policy open-loop`` (default) is the tuned bend profile of each object
(:class:`secr_env.policies.TunedGraspPolicy`); ``--policy closed-loop`` steers it towards the
object (:class:`secr_env.policies.ClosedLoopGraspPolicy`). Conditions:

* ``noise=S``: per-step Gaussian noise of std ``S`` on all three commands, clipped to
  [-1, 1]; the noise of episode ``seed`` comes from ``np.random.default_rng([12345, seed])``,
  so every model variant sees the same noise;
* ``offset=AXIS:D``: the object's nominal pose moved by ``D`` metres along world ``AXIS``
  (x, y or z) before the usual +-3 mm randomisation. A seed whose start would overlap the
  arm (the environment refuses it) is counted as an invalid start and left out of the rate.

Also reported per condition: the fraction of contact steps of the hold phase at the friction
cone's limit (``cone_limit``, robot-object contacts whose friction uses > 95 % of the
elliptic cone) when ``--cone`` is given.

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
from secr_env.policies import ClosedLoopGraspPolicy, Policy, TunedGraspPolicy
from secr_env.tasks.grasp import OBJECTS
from secr_env.training.evaluation import wilson_interval

NOISE_SEED = 12345
CONE_LIMIT = 0.95
#: ``--policy`` values: the scripted grasp policy of a robot (its ``GRASP_DESIGNS`` rows).
GRASP_POLICIES = {"open-loop": TunedGraspPolicy, "closed-loop": ClosedLoopGraspPolicy}


def _cone_usage(model: mujoco.MjModel, data: mujoco.MjData, i: int, f6: np.ndarray) -> float:
    """Friction-cone usage of contact ``i``: norm of (friction component / coefficient) over
    the normal force (1 = on the elliptic cone)."""
    c = data.contact[i]
    mujoco.mj_contactForce(model, data, i, f6)
    if f6[0] <= 0.0:
        return 0.0
    dim = int(c.dim)
    mu = np.asarray(c.friction[: dim - 1])
    return float(np.linalg.norm(f6[1:dim] / mu) / f6[0])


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
    script: Policy = GRASP_POLICIES[policy].for_env(env)  # the robot's designs, release time
    # A plain first reset: gymnasium's passive env checker breaks (TypeError at the next step)
    # when the first reset of an env raises, as an invalid offset's does. Seeded resets follow.
    env.reset(seed=seed)
    held, at_limit, contact_steps, invalid = 0, 0, 0, 0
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
                        contact_steps += 1
                        at_limit += _cone_usage(u.model, u.data, k, f6) > CONE_LIMIT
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
        out["cone_limit_fraction"] = at_limit / contact_steps if contact_steps else None
    return out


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
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--json", default=None, help="write the results here (atomically)")
    args = ap.parse_args(argv)
    try:
        env_kwargs = json.loads(args.env_kwargs)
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
    cells = []
    for env_id in args.envs.split(","):
        for obj in args.objects.split(","):
            for s in noises:
                cells.append(
                    (env_id, obj, args.episodes, args.seed, s, None, args.cone, env_kwargs)
                    + (args.policy,)
                )
            for d in offsets:
                for axis in "xyz":
                    for sign in (1.0, -1.0):
                        off = (axis, sign * d)
                        cells.append(
                            (env_id, obj, args.episodes, args.seed, 0.0, off, False, env_kwargs)
                            + (args.policy,)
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
        cone = r.get("cone_limit_fraction")
        extra = f"  cone-limit {cone:.3f}" if cone is not None else ""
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
