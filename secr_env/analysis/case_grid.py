"""The paper's case grid (``secr-env validate --all``): every case, its report and a summary.

Contract: :func:`run_all_cases` runs :func:`~secr_env.analysis.pipeline.run_validation` for each
variant x contraction x bending plane (deg), writes ``<out_dir>/<case>/report.json`` (+ figures)
for each and ``<out_dir>/summary.json`` and ``summary.md`` for the grid, all atomically. The grid
is checked before anything runs; a case whose simulation fails is recorded with its error and
the grid goes on.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np

from secr_env._checks import check_real
from secr_env._io import atomic_path, write_text_atomic
from secr_env.analysis.cases import (
    CASE_CONTRACTIONS,
    CASE_PLANES_DEG,
    CASE_VARIANTS,
    CONTRACTIONS,
    VARIANTS,
    case_name,
    check_case_choice,
)
from secr_env.analysis.pipeline import run_validation
from secr_env.analysis.report import write_report
from secr_env.analysis.schema import SCHEMA_VERSION
from secr_env.analysis.tables import format_summary_markdown, summary_row

__all__ = ["run_all_cases"]


def run_all_cases(
    out_dir: str | Path,
    *,
    variants: Sequence[str] = CASE_VARIANTS,
    contractions: Sequence[str] = CASE_CONTRACTIONS,
    planes_deg: Sequence[float] = CASE_PLANES_DEG,
    stiffness: Literal["material", "uniform"] = "material",
    n_frames: int = 6,
    settle_s: float = 30.0,
    gravity: bool | None = None,
    figures: bool = True,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run the paper's case grid (variants x contraction x bending plane) and summarise it.

    Writes ``out_dir/<case>/report.json`` (+ figures) for every case and ``out_dir/summary.json``
    and ``out_dir/summary.md`` (the Markdown table of averages). A case whose simulation fails
    is recorded in the summary with its error instead of stopping the grid. Returns the summary.
    """
    out = Path(out_dir)
    # Validate the grid up front so a typo does not surface after an hour.
    for v in variants:
        check_case_choice("variants", v, VARIANTS)
    for c in contractions:
        check_case_choice("contractions", c, CONTRACTIONS)
    for p in planes_deg:
        check_real("planes_deg", p, -360.0, 360.0, lo_open=False)
    wall0 = time.perf_counter()
    rows = []
    for v in variants:
        for c in contractions:
            for p in planes_deg:
                name = case_name(v.lower(), c.lower(), float(p))
                try:
                    report = run_validation(
                        v,
                        plane_angle_deg=p,
                        contraction=c,  # type: ignore[arg-type]
                        stiffness=stiffness,
                        n_frames=n_frames,
                        settle_s=settle_s,
                        gravity=gravity,
                    )
                    write_report(report, out / name, figures=figures)
                    row = summary_row(report)
                except (RuntimeError, np.linalg.LinAlgError) as exc:
                    row = {"case": name, "error": f"{type(exc).__name__}: {exc}"}
                rows.append(row)
                if progress is not None:
                    progress(
                        f"{name}: "
                        + (
                            row["error"]
                            if row.get("error")
                            else f"mean {row['mean_deviation_mm']:.3f} mm, "
                            f"max {row['max_deviation_mm']:.3f} mm ({row['wall_s']:.1f} s)"
                        )
                    )
    markdown = format_summary_markdown(rows)
    summary = {
        "schema_version": SCHEMA_VERSION,
        "stiffness": stiffness,
        "gravity_argument": gravity,
        "n_frames": n_frames,
        "settle_s": settle_s,
        "cases": rows,
        "wall_s": time.perf_counter() - wall0,
        "markdown": markdown,
    }
    with atomic_path(out / "summary.json") as tmp, open(tmp, "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=1, allow_nan=False)
        f.write("\n")
    write_text_atomic(out / "summary.md", markdown + "\n")
    return summary
