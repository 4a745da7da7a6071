"""``secr-env sweep``: run or resume a design study (see :mod:`secr_env.studies.sweep`)."""

from __future__ import annotations

import argparse

from secr_env.cli import SubParsers
from secr_env.studies.sweep import BACKENDS


def _cmd_sweep(args: argparse.Namespace) -> int:
    from secr_env.studies.sweep import load_config, run_sweep

    config = load_config(args.config)  # every cell checked before anything runs
    result = run_sweep(
        config,
        args.out,
        backend=args.backend,
        address=args.address,
        workers=args.workers,
        retry_failed=args.retry_failed,
        progress=not args.no_progress,
    )
    if args.figures:
        from secr_env.studies.figures import write_figures

        for path in write_figures(result.table_path, result.out_dir):
            print(f"wrote {path}")
    print(
        f"{len(result.rows)} cells in {result.table_path} ({result.ran} run now, "
        f"{result.skipped} already done, {result.failed} failed) in {result.wall_s:.1f} s"
    )
    return 0


def add_sweep_parser(subparsers: SubParsers) -> argparse.ArgumentParser:
    """Register ``sweep`` (``set_defaults(func=...)``, the function returns the exit code)."""
    p = subparsers.add_parser(
        "sweep",
        help="run or resume a design study (grasp envelope, payload, curl order) locally or on Ray",
        description="Run the cells of a sweep configuration (YAML) and write results.jsonl and "
        "results.csv to --out; run again to resume (finished cells are skipped).",
    )
    p.add_argument("config", help="the sweep configuration (YAML)")
    p.add_argument("--out", required=True, metavar="DIR", help="results directory")
    p.add_argument("--backend", choices=BACKENDS, default="ray", help="default: ray")
    p.add_argument("--address", default=None, help="a Ray cluster to join (ray backend)")
    p.add_argument(
        "--workers", type=int, default=None, help="CPUs of the local Ray instance (default: all)"
    )
    p.add_argument("--retry-failed", action="store_true", help="run failed cells again")
    p.add_argument("--figures", action="store_true", help="write the study's figures (matplotlib)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_sweep)
    return p
