"""Environment throughput: steps/s per id, 1 process and a 2-worker SubprocVecEnv.

For each registered id this measures, in the same run:

* ``env steps/s``: ``env.step`` with random actions in one process (resets included);
* ``mj_step share``: the time spent inside ``mujoco.mj_step`` during that same run (each call
  timed), so that ``overhead = env time / mj_step time - 1`` is the cost of the environment
  layer (servo rate limit, divergence checks, observation, reward, info) on the very same
  trajectory;
* ``x real time``: simulated seconds per wall second of the environment;
* ``2 workers``: steps/s summed over a stable-baselines3 ``SubprocVecEnv`` with 2 workers.

Run: ``PYTHONPATH=. python benchmarks/bench_envs.py [--steps N] [--ids ID ...] [--json FILE]``.
The machine is shared and noisy: each measurement is the best of ``--repeats`` rounds.
"""

from __future__ import annotations

import argparse
import json
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import gymnasium as gym  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import secr_env  # noqa: E402
from secr_env._io import write_text_atomic  # noqa: E402


class _StepTimer:
    """Wraps ``mujoco.mj_step`` to add up the time spent inside it."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self._orig = mujoco.mj_step

    def __enter__(self) -> _StepTimer:
        orig = self._orig

        def timed(m: mujoco.MjModel, d: mujoco.MjData, nstep: int = 1) -> None:
            t = time.perf_counter()
            orig(m, d, nstep)
            self.seconds += time.perf_counter() - t

        mujoco.mj_step = timed
        return self

    def __exit__(self, *exc: object) -> None:
        mujoco.mj_step = self._orig


def _env_rate(env_id: str, steps: int) -> tuple[float, float, float]:
    """(env steps/s, simulated s per wall s, env time / mj_step time - 1)."""
    env = gym.make(env_id)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (steps, 3)).astype(np.float32)
    with _StepTimer() as timer:
        t0 = time.perf_counter()
        for a in actions:
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        wall = time.perf_counter() - t0
    sim_s = steps * env.unwrapped.sim.control_dt
    env.close()
    return steps / wall, sim_s / wall, wall / timer.seconds - 1.0


def _subproc_rate(env_id: str, steps: int) -> float:
    from stable_baselines3.common.vec_env import SubprocVecEnv

    venv = SubprocVecEnv([lambda: gym.make(f"secr_env:{env_id}") for _ in range(2)])
    venv.reset()
    rng = np.random.default_rng(0)
    n = steps // 2
    actions = rng.uniform(-1, 1, (n, 2, 3)).astype(np.float32)
    t0 = time.perf_counter()
    for a in actions:
        venv.step(a)
    wall = time.perf_counter() - t0
    venv.close()
    return 2 * n / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--ids", nargs="*", default=secr_env.env_ids())
    parser.add_argument("--no-subproc", action="store_true")
    parser.add_argument("--json")
    args = parser.parse_args()
    rows = []
    for env_id in args.ids:
        _env_rate(env_id, 50)  # warm up: workspace tables, caches
        env_sps, rtf, overhead = max(_env_rate(env_id, args.steps) for _ in range(args.repeats))
        sub = None if args.no_subproc else _subproc_rate(env_id, args.steps)
        rows.append(
            {
                "id": env_id,
                "env_steps_per_s": env_sps,
                "overhead": overhead,
                "x_real_time": rtf,
                "subproc2_steps_per_s": sub,
            }
        )
        print(f"  {env_id:20s} {env_sps:8.0f} env steps/s", flush=True)
    print("\n| id | env steps/s | env overhead | x real time | 2 workers steps/s |")
    print("|---|---:|---:|---:|---:|")
    for r in rows:
        sub = "-" if r["subproc2_steps_per_s"] is None else f"{r['subproc2_steps_per_s']:.0f}"
        print(
            f"| {r['id']} | {r['env_steps_per_s']:.0f} | {100 * r['overhead']:.1f} % | "
            f"{r['x_real_time']:.1f} | {sub} |"
        )
    if args.json:
        write_text_atomic(args.json, json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
