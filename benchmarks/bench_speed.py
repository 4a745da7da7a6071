"""The speed levers and the fast model, as ratios against a baseline in the same run.

    PYTHONPATH=. python benchmarks/bench_speed.py [--steps N] [--rounds R] [--json FILE]

Cases (each an environment stepped by the same scripted policy from the same seeds):

* ``levers off``: the full model with MuJoCo's automatic Jacobian choice (sparse at nv >= 60,
  i.e. in the grasp scene): the physics before the dense-Jacobian lever; the baseline;
* ``dense`` (the default): ``jacobian="dense"``;
* ``dense, multiccd off``: one contact point per convex pair;
* ``planar``: the fast model (``SECRPlanar-*`` / ``CCECRPlanar-*``), dense.

For the Bend task the policy is the scripted curl (free bending, no contact); for Grasp the
closed-loop scripted grasp of a random object (contacts during most of the episode), and
uniform random actions as a second load. Every case is timed with the thread's CPU time
(``time.thread_time``), interleaved round by round, best of ``--rounds``; the report gives
env steps/s, simulated seconds per CPU second (x real time) and the ratio to the baseline.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")

import gymnasium as gym  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import secr_env  # noqa: E402
from secr_env._io import write_text_atomic  # noqa: E402
from secr_env.policies import ClosedLoopGraspPolicy, CurlPolicy, RandomPolicy  # noqa: E402

AUTO = int(mujoco.mjtJacobian.mjJAC_AUTO)


def _cases(robot: str, task: str) -> dict[str, tuple[str, dict[str, Any], int | None]]:
    full, planar = f"{robot}-{task}-v0", f"{robot}Planar-{task}-v0"
    return {
        "levers off": (full, {}, AUTO),
        "dense": (full, {}, None),
        "dense, multiccd off": (full, {"multiccd": False}, None),
        "planar": (planar, {}, None),
    }


def _policy(load: str, env: gym.Env) -> Any:
    if load == "scripted":
        if "Grasp" in env.spec.id:
            return ClosedLoopGraspPolicy.for_env(env)
        return CurlPolicy()
    return RandomPolicy(seed=0)


def _run(env: gym.Env, policy: Any, steps: int, seed: int) -> tuple[float, float]:
    """CPU seconds and simulated seconds of ``steps`` env steps (resets included)."""
    obs, info = env.reset(seed=seed)
    policy.reset()
    sim_s = 0.0
    dt = env.unwrapped.sim.control_dt
    t0 = time.thread_time()
    for _ in range(steps):
        obs, _, term, trunc, info = env.step(policy.act(obs, info))
        sim_s += dt
        if term or trunc:
            seed += 1
            obs, info = env.reset(seed=seed)
            policy.reset()
    return time.thread_time() - t0, sim_s


def measure(robot: str, task: str, load: str, steps: int, rounds: int) -> dict[str, Any]:
    """Best-of-``rounds`` steps/s of every case of ``robot``/``task`` under ``load``."""
    envs = {}
    for name, (env_id, kwargs, jacobian) in _cases(robot, task).items():
        env = gym.make(env_id, **kwargs)
        if jacobian is not None:
            env.unwrapped.model.opt.jacobian = jacobian
        envs[name] = env
    best = dict.fromkeys(envs, np.inf)
    sim = dict.fromkeys(envs, 0.0)
    for _ in range(rounds):
        for name, env in envs.items():
            cpu, sim_s = _run(env, _policy(load, env), steps, seed=1000)
            if cpu < best[name]:
                best[name], sim[name] = cpu, sim_s
    base = steps / best["levers off"]
    rows = {}
    for name in envs:
        rate = steps / best[name]
        rows[name] = {
            "steps_per_s": rate,
            "x_real_time": sim[name] / best[name],
            "ratio": rate / base,
        }
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--robots", default="SECR,CCECR")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    record: dict[str, Any] = {
        "machine": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "mujoco": mujoco.__version__,
        "secr_env": secr_env.__version__ if hasattr(secr_env, "__version__") else None,
        "steps": args.steps,
        "rounds": args.rounds,
        "results": {},
    }
    print(f"{'case':44s} {'steps/s':>9s} {'x real':>8s} {'ratio':>6s}")
    for robot in args.robots.split(","):
        for task, load in (("Bend", "scripted"), ("Grasp", "scripted"), ("Grasp", "random")):
            rows = measure(robot, task, load, args.steps, args.rounds)
            record["results"][f"{robot}-{task}-{load}"] = rows
            for name, r in rows.items():
                label = f"{robot}-{task} {load:8s} {name}"
                print(
                    f"{label:44s} {r['steps_per_s']:9.0f} {r['x_real_time']:8.1f} {r['ratio']:6.2f}"
                )
    if args.json:
        write_text_atomic(args.json, json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
