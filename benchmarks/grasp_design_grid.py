"""Grid search of a grasp design: where the object sits and how far the bend servo pulls.

For one robot (``--env``), stiffness law (``--law``) and object, every cell of the grid
(object centre ``x`` and ``z`` in m, world frame, y = 0; bend ``level`` in [-1, 1]) runs the
open-loop grasp (:class:`secr_env.policies.GraspPolicy` with that level) on seeds
``--seed .. --seed + N - 1`` (default 200: design seeds, apart from the held-out seeds
1000-1099) and counts the objects held at the end. Cells whose object would start inside the
arm are skipped. Prints one line per cell and the best cells; ``--json`` writes them all
(atomically). ``--policy contact-wrap`` runs the wrap closed on contact instead
(:class:`secr_env.policies.ContactWrapPolicy` with its defaults: it finds its own level, so
``--levels`` is not used and each cell's ``level`` is the mean level at which the wrap closed,
null in the JSON if it never did).

    PYTHONPATH=. python benchmarks/grasp_design_grid.py --env SECR-Grasp-v0 --law material \\
        --object box --x 0.05,0.06,0.07 --z 0.30,0.33,0.36,0.39 --levels 0,0.2,0.4,0.6 \\
        --episodes 4
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
from typing import Any

import gymnasium as gym

import secr_env  # noqa: F401
from secr_env._io import write_text_atomic
from secr_env.policies import ContactWrapPolicy, GraspPolicy, run_episode
from secr_env.tasks.grasp import OBJECTS


def run_grid(
    env_id: str,
    law: str,
    obj: str,
    xs: list[float],
    zs: list[float],
    levels: list[float],
    episodes: int,
    seed: int,
    policy_kind: str = "level",
) -> list[dict[str, Any]]:
    """Held count of every cell (see the module docstring), in grid order."""
    env = gym.make(env_id, object=obj, robot={"stiffness_law": law})
    task = env.unwrapped.task
    # A plain first reset at the designed pose: gymnasium's passive env checker breaks (TypeError
    # at the next step) when the first reset of an env raises, as a cell inside the arm does.
    env.reset(seed=seed)
    rows = []
    try:
        contact = policy_kind == "contact-wrap"
        for x, z, level in itertools.product(xs, zs, [math.nan] if contact else levels):
            task.nominal[obj] = (x, 0.0, z)
            policy = ContactWrapPolicy() if contact else GraspPolicy(level=level)
            held, closed = 0, []  # closed: the levels at which the contact wrap closed
            try:
                for i in range(episodes):
                    held += run_episode(env, policy, seed=seed + i).success
                    if isinstance(policy, ContactWrapPolicy) and policy.closed_at is not None:
                        closed.append(policy.closed_at[1])
            except ValueError:  # the object would start inside the arm
                print(f"{obj} x {x:.3f} z {z:.3f}: starts inside the arm, not run", flush=True)
                continue
            if contact:
                level = sum(closed) / len(closed) if closed else math.nan
            rows.append(
                {
                    "x_m": x,
                    "z_m": z,
                    "level": None if math.isnan(level) else level,  # JSON has no NaN
                    "held": held,
                    "episodes": episodes,
                }
            )
            print(f"{obj} x {x:.3f} z {z:.3f} level {level:+.2f}: {held}/{episodes}", flush=True)
    finally:
        env.close()
    return rows


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",") if v]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--env", default="SECR-Grasp-v0")
    ap.add_argument("--law", choices=("uniform", "material"), default="material")
    ap.add_argument("--object", choices=OBJECTS, default="box")
    ap.add_argument("--x", default="0.05,0.06,0.07", help="object centre x values, m")
    ap.add_argument("--z", default="0.33,0.36,0.39", help="object centre z values, m")
    ap.add_argument("--levels", default="0,0.2,0.4", help="bend levels in [-1, 1]")
    ap.add_argument("--policy", choices=("level", "contact-wrap"), default="level")
    ap.add_argument("--episodes", type=int, default=4)
    # design seeds, apart from the held-out seeds 1000-1099 that the robustness tables use
    ap.add_argument("--seed", type=int, default=200)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    try:
        xs, zs, levels = _floats(args.x), _floats(args.z), _floats(args.levels)
    except ValueError as exc:
        print(f"secr-env: error: {exc}", file=sys.stderr)
        return 2
    if args.episodes < 1 or not (xs and zs and levels) or any(abs(v) > 1 for v in levels):
        print(
            "secr-env: error: --episodes must be >= 1, --x/--z/--levels non-empty, "
            "levels in [-1, 1]",
            file=sys.stderr,
        )
        return 2
    rows = run_grid(
        args.env, args.law, args.object, xs, zs, levels, args.episodes, args.seed, args.policy
    )
    best = sorted(rows, key=lambda r: -r["held"])[:5]
    print("best:", ", ".join(f"({r['x_m']}, {r['z_m']}, {r['level']}): {r['held']}" for r in best))
    if args.json:
        write_text_atomic(args.json, json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
