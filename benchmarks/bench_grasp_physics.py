"""Grasp environment speed on the earlier physics and on today's, as a ratio in one run.

``earlier`` is today's code with ``servo_time_constant_s=0`` (ideal servo),
``contact_time_constant_s=0.02`` (MuJoCo's default) and ``contact_patch_ratio=0.5``; ``now``
is the default. Each round runs the scripted grasp of every object (seeds 200..200+E-1, noise
std 0 and 0.03 on all servos) with both variants one after the other; the rate is env steps per
CPU second of this process (``time.process_time``: less sensitive to other load on a shared
machine than wall time), and the reported value is the best round.

Run: ``PYTHONPATH=. python benchmarks/bench_grasp_physics.py --env SECR-Grasp-v0 --rounds 3``
"""

from __future__ import annotations

import argparse
import json
import time

import gymnasium as gym
import numpy as np

import secr_env  # noqa: F401
from secr_env._io import write_text_atomic
from secr_env.policies import GraspPolicy
from secr_env.tasks.grasp import OBJECTS

VARIANTS = {
    "earlier": {
        "servo_time_constant_s": 0.0,
        "servo_motor_time_constant_s": 0.0,
        "contact_time_constant_s": 0.02,
        "contact_patch_ratio": 0.5,
    },
    "now": {},
}


def _rate(env_id: str, robot: dict, noise: float, episodes: int) -> float:
    variant = gym.spec(env_id).kwargs["variant"]
    steps, cpu = 0, 0.0
    for obj in OBJECTS:
        env = gym.make(env_id, object=obj, robot=robot)
        u = env.unwrapped
        pol = GraspPolicy.for_object(obj, variant)
        for seed in range(200, 200 + episodes):
            env.reset(seed=seed)
            rng = np.random.default_rng([12345, seed])
            t0 = time.process_time()
            for _ in range(250):  # no early stop: every variant steps the same count
                a = pol.action_at(u.data.time)
                if noise:
                    a = np.clip(a + rng.normal(0.0, noise, 3), -1, 1).astype(np.float32)
                env.step(a)
            cpu += time.process_time() - t0
            steps += 250
    return steps / cpu


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--env", default="SECR-Grasp-v0")
    ap.add_argument("--episodes", type=int, default=2, help="per object and round")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    best: dict[tuple[str, float], float] = {}
    for _ in range(args.rounds):
        for noise in (0.0, 0.03):
            for name, robot in VARIANTS.items():
                r = _rate(args.env, robot, noise, args.episodes)
                best[(name, noise)] = max(best.get((name, noise), 0.0), r)
    rows = []
    for noise in (0.0, 0.03):
        e, n = best[("earlier", noise)], best[("now", noise)]
        rows.append({"env": args.env, "noise": noise, "earlier": e, "now": n, "ratio": n / e})
        print(
            f"{args.env} noise {noise:<4g}: earlier {e:6.0f}, now {n:6.0f} env steps per CPU s"
            f"  (ratio {n / e:.2f})"
        )
    if args.json:
        write_text_atomic(args.json, json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
