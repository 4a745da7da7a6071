"""The ``secr-env validate`` command: one case, or the case grid with ``--all``.

Contract: :func:`add_validate_parser` registers ``validate`` on an ``argparse`` sub-parser
collection; the command writes ``report.json`` and figures into ``--out`` (or the grid's
sub-directories), prints the frame table (or the grid summary) and returns exit status 0, or 1
if a grid case failed. An invalid argument raises ``ValueError`` naming it.
"""

from __future__ import annotations

import argparse
from typing import Any

from secr_env.analysis.case_grid import run_all_cases
from secr_env.analysis.cases import CONTRACTIONS, STIFFNESS_LAWS, VARIANTS
from secr_env.analysis.pipeline import run_validation
from secr_env.analysis.report import write_report
from secr_env.analysis.tables import format_frame_table

__all__ = ["add_validate_parser"]


def add_validate_parser(subparsers: Any) -> None:
    """Register ``validate`` on an ``argparse`` sub-parser collection."""
    v = subparsers.add_parser(
        "validate",
        help="bend a robot over several tendon displacements and fit its embodied curve",
        description=(
            "Shape validation (paper section IV): sweep the bending servo, fit a log spiral "
            "(SECR) or circle (CCECR) to the disk centres, write report.json and figures."
        ),
    )
    v.add_argument("--variant", choices=VARIANTS, help="robot (required unless --all)")
    v.add_argument(
        "--plane-angle",
        type=float,
        default=0.0,
        metavar="DEG",
        help="bending tendon azimuth from the notch plane, deg (default 0)",
    )
    v.add_argument("--contraction", choices=CONTRACTIONS, default="none")
    v.add_argument("--stiffness", choices=STIFFNESS_LAWS, default="material")
    v.add_argument("--frames", type=int, default=6, metavar="N", help="bending commands")
    v.add_argument(
        "--gravity",
        choices=("auto", "on", "off"),
        default="auto",
        help="auto: on for the material law (paper), off for uniform",
    )
    v.add_argument(
        "--settle-s",
        type=float,
        default=30.0,
        metavar="S",
        help="longest hold per frame, simulated s",
    )
    v.add_argument("--no-figures", action="store_true", help="write report.json only")
    v.add_argument(
        "--all",
        action="store_true",
        help="run the paper's case grid (both variants x contraction x plane "
        "0/30/45 deg) into sub-directories of --out",
    )
    v.add_argument("--out", required=True, metavar="DIR", help="output directory")
    v.set_defaults(func=_cmd_validate)


def _cmd_validate(args: argparse.Namespace) -> int:
    gravity = {"auto": None, "on": True, "off": False}[args.gravity]
    if args.all:
        summary = run_all_cases(
            args.out,
            stiffness=args.stiffness,
            n_frames=args.frames,
            settle_s=args.settle_s,
            gravity=gravity,
            figures=not args.no_figures,
            progress=print,
        )
        print(summary["markdown"])
        print(f"grid: {len(summary['cases'])} cases in {summary['wall_s']:.1f} s -> {args.out}")
        return 1 if any(r.get("error") for r in summary["cases"]) else 0
    if args.variant is None:
        raise ValueError("invalid variant=None: --variant is required unless --all")
    report = run_validation(
        args.variant,
        plane_angle_deg=args.plane_angle,
        contraction=args.contraction,
        stiffness=args.stiffness,
        n_frames=args.frames,
        settle_s=args.settle_s,
        gravity=gravity,
    )
    written = write_report(report, args.out, figures=not args.no_figures)
    print(format_frame_table(report))
    for p in written:
        print(f"wrote {p}")
    return 0
