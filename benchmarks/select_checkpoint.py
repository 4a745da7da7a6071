"""Pick a grasp policy's checkpoint on validation seeds, never on the held-out ones.

The evaluation callback of a training run scores each checkpoint on 20-40 random-object
episodes, too few to tell a policy that holds the box 97 times in 100 from one that holds it
85 times. This script exports every ``<algo>_<N>_steps.zip`` of the given run directories
(with its VecNormalize statistics) to a NumPy policy, the artefact that would be shipped, and
scores it per object on validation seeds from ``--seed`` (default 3000: disjoint from training,
from the evaluation callback's 10000 + seed and from the held-out 1000-1099 that the docs
report).

It runs in two stages so that its cost fits a working session: every checkpoint on
``--screen-object`` (the hardest object, default the box) with ``--screen-episodes`` seeds,
then the best ``--top`` of them on all four objects with ``--episodes`` seeds. A checkpoint
ranks by its worst object, then by its mean. ``--screen-size-scale 1.1`` screens at the top of
the object's size draw, where the SECR grasp checkpoints differ most (docs/training.md).

The env is the runs' recorded one (their ``env_kwargs``); ``--env-kwargs JSON`` scores on
another, e.g. ``'{}'`` for the registered defaults when a run trained on a wider size draw
(``size_range``) or other reward weights, and is needed when the runs recorded different ones.

``--jobs N`` scores in N worker processes (the scores do not depend on it: every evaluation
is seeded on its own).

Run: ``PYTHONPATH=. python benchmarks/select_checkpoint.py runs/secr_scratch/SECR-Grasp-v0_ppo_s2
runs/secr_scratch/SECR-Grasp-v0_ppo_s3 --min-steps 100000 --json out/select.json``.
Checkpoints contain pickled objects: point it only at runs you trained.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import re
import sys
import tempfile
from collections.abc import Callable
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

import secr_env  # noqa: F401
from secr_env._io import write_text_atomic
from secr_env.policies.rollout import make_env
from secr_env.tasks.grasp import OBJECTS
from secr_env.training.evaluation import evaluate, run_config
from secr_env.training.export import export_policy

CHECKPOINT = re.compile(r"^(?P<algo>[a-z]+)_(?P<steps>\d+)_steps\.zip$")


def checkpoints(
    run_dir: Path, min_steps: int, max_steps: int | None = None
) -> list[tuple[int, Path]]:
    """The ``(steps, path)`` of each periodic checkpoint in ``run_dir`` with ``min_steps`` to
    ``max_steps`` (None: no limit) steps, in step order."""
    found = []
    for p in run_dir.iterdir():
        m = CHECKPOINT.match(p.name)
        steps = int(m["steps"]) if m else -1
        if m and steps >= min_steps and (max_steps is None or steps <= max_steps):
            found.append((steps, p))
    return sorted(found)


def success_rate(
    policy: Path,
    env_id: str,
    env_kwargs: dict,
    obj: str,
    episodes: int,
    seed: int,
    reset_options: dict | None = None,
) -> float:
    """Success rate of the policy file ``policy`` on ``obj``, seeds ``seed .. seed + episodes - 1``
    (:func:`secr_env.training.evaluation.evaluate`, with ``reset_options``)."""
    kw = {**env_kwargs, "object": obj}
    r = evaluate(
        policy, env_id, episodes=episodes, seed=seed, env_kwargs=kw, reset_options=reset_options
    )
    return r["success_rate"]


class _Serial(Executor):
    """An executor that runs each call at once (``--jobs 1``: no worker processes)."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        f: Future = Future()
        f.set_result(fn(*args, **kwargs))
        return f


def _fail(message: str) -> NoReturn:
    print(f"secr-env: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run directories of one env id")
    parser.add_argument("--min-steps", type=int, default=0)
    parser.add_argument("--max-steps", type=int, default=None)
    parser.add_argument("--seed", type=int, default=3000, help="first validation seed")
    parser.add_argument("--screen-object", default="box", choices=list(OBJECTS))
    parser.add_argument("--screen-episodes", type=int, default=50)
    parser.add_argument(
        "--screen-size-scale",
        type=float,
        default=None,
        metavar="S",
        help="screen at this object size (the reset option size_scale, e.g. 1.1: the top of "
        "the size draw, where the grasp checkpoints differ most); default: the random draw",
    )
    parser.add_argument(
        "--env-kwargs",
        default=None,
        metavar="JSON",
        help="score on the env with these kwargs (a JSON object, e.g. '{}' for the registered "
        "defaults) instead of those the runs recorded; needed when the runs recorded "
        "different ones",
    )
    parser.add_argument("--top", type=int, default=3)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--jobs", type=int, default=1, help="worker processes")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    if args.jobs < 1:
        _fail(f"invalid --jobs {args.jobs}: allowed an integer >= 1")
    for d in args.runs:
        if not d.is_dir():
            _fail(f"run directory {str(d)!r} does not exist")
    configs = [run_config(d / "config.json").get("args", {}) for d in args.runs]
    env_ids = {c.get("env") for c in configs}
    if len(env_ids) != 1 or None in env_ids:
        _fail(f"the runs must share one recorded env id, found {sorted(map(str, env_ids))}")
    env_id = env_ids.pop()
    if args.env_kwargs is not None:
        try:
            env_kwargs = json.loads(args.env_kwargs)
        except ValueError as exc:
            _fail(f"invalid --env-kwargs {args.env_kwargs!r}: not valid JSON ({exc})")
        if not isinstance(env_kwargs, dict):
            _fail(f"invalid --env-kwargs {args.env_kwargs!r}: allowed a JSON object")
    else:
        recorded = [c.get("env_kwargs") or {} for c in configs]
        if any(r != recorded[0] for r in recorded):
            _fail(
                "the runs recorded different env kwargs "
                f"({', '.join(json.dumps(r) for r in recorded)}): pass --env-kwargs to score "
                "them on one env"
            )
        env_kwargs = dict(recorded[0])
    env_kwargs.pop("object", None)
    cands = [
        (d, n, p) for d in args.runs for n, p in checkpoints(d, args.min_steps, args.max_steps)
    ]
    if not cands:
        _fail("no <algo>_<N>_steps.zip checkpoints between --min-steps and --max-steps")
    screen_options = None
    if args.screen_size_scale is not None:
        screen_options = {"size_scale": args.screen_size_scale}
    try:  # the env's own checks of its kwargs, before any export
        probe = make_env(env_id, **env_kwargs, object=args.screen_object)
    except (TypeError, ValueError) as exc:
        _fail(f"invalid env kwargs {json.dumps(env_kwargs)}: {exc}")
    try:  # and the task's of the screen's reset options (range; the mouse keeps its size)
        if screen_options is not None:
            probe.unwrapped.task.check_reset_options(screen_options)  # type: ignore[attr-defined]
    except ValueError as exc:
        _fail(f"invalid --screen-size-scale {args.screen_size_scale}: {exc}")
    finally:
        probe.close()

    names = [d.name for d in args.runs]
    # run directories of one id and seed share a name: then their parent tells them apart
    label = {
        str(d): d.name if names.count(d.name) == 1 else f"{d.parent.name}/{d.name}"
        for d in args.runs
    }
    rows: list[dict] = []
    pool: Executor = (
        _Serial()
        if args.jobs == 1
        else ProcessPoolExecutor(args.jobs, mp_context=multiprocessing.get_context("spawn"))
    )
    with tempfile.TemporaryDirectory() as tmp, pool:
        files = {p: Path(tmp) / f"{i}.npz" for i, (_, _, p) in enumerate(cands)}
        for p, f in files.items():
            export_policy(p, f)
        screen = args.screen_object, args.screen_episodes, args.seed
        futures = [
            pool.submit(success_rate, files[p], env_id, env_kwargs, *screen, screen_options)
            for *_, p in cands
        ]
        for (d, n, p), fut in zip(cands, futures, strict=True):
            rate = fut.result()
            rows.append({"run": str(d), "steps": n, "checkpoint": str(p), "screen": rate})
            at = "" if screen_options is None else f" at size x{args.screen_size_scale:g}"
            print(f"{label[str(d)]} {n:>8d}: {args.screen_object}{at} {rate:.2f}", flush=True)
        best = sorted(rows, key=lambda r: (-r["screen"], r["steps"]))[: args.top]
        per_object = [
            {
                o: pool.submit(
                    success_rate,
                    files[Path(r["checkpoint"])],
                    env_id,
                    env_kwargs,
                    o,
                    args.episodes,
                    args.seed,
                )
                for o in OBJECTS
            }
            for r in best
        ]
        for r, futs in zip(best, per_object, strict=True):
            r["per_object"] = {o: fut.result() for o, fut in futs.items()}
            v = list(r["per_object"].values())
            r["worst"], r["mean"] = min(v), float(np.mean(v))
            print(f"{label[r['run']]} {r['steps']:>8d}: {r['per_object']}", flush=True)
    best.sort(key=lambda r: (-r["worst"], -r["mean"], r["steps"]))
    print("| run | steps | " + " | ".join(OBJECTS) + " |")
    print("|---|---:|" + "---:|" * len(OBJECTS))
    for r in best:
        cells = " | ".join(f"{r['per_object'][o]:.2f}" for o in OBJECTS)
        print(f"| {label[r['run']]} | {r['steps']} | {cells} |")
    if args.json:
        last_seed = args.seed + max(args.episodes, args.screen_episodes) - 1
        out = {
            "env": env_id,
            "validation_seeds": [args.seed, last_seed],
            "env_kwargs": env_kwargs,
            "screen_object": args.screen_object,
            "screen_reset_options": screen_options,
            "screened": rows,
            "ranked": best,
        }
        write_text_atomic(args.json, json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()
