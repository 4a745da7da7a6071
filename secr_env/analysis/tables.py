"""Plain-text and Markdown tables of validation reports.

Contract: :func:`format_frame_table` renders one report (``report_schema.json``) frame by frame;
:func:`summary_row` reduces a report to the per-case averages that :func:`format_summary_markdown`
tabulates (one row per case; a row with a non-empty ``error`` is shown as failed). Lengths are
printed in mm, rolling angles in deg. Pure formatting: no simulation, no files.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

__all__ = ["format_frame_table", "format_summary_markdown", "summary_row"]


def format_frame_table(report: Mapping[str, Any]) -> str:
    """Plain-text table: per frame displacement, b or radius, mean/max deviation, settling."""
    spiral = report["case"]["curve"] == "log_spiral"
    head = "b (fit / ln k/psi)" if spiral else "radius mm (LS / 3-pt)"
    lines = [
        f"{report['case']['name']}: {report['case']['stiffness']} law, "
        f"gravity {'on' if report['case']['gravity'] else 'off'}",
        f"{'frame':>5} {'pull mm':>8} {'psi deg':>8} {head:>22} {'mean mm':>8} {'max mm':>8}"
        f" {'analytic mm':>11}  settled",
    ]
    for f in report["frames"]:
        if spiral:
            ba = f["b_analytic"]
            val = f"{f['fit']['b']:.4f} / {ba:.4f}" if ba is not None else f"{f['fit']['b']:.4f}"
        else:
            val = f"{f['fit']['radius_m'] * 1e3:.2f} / {f['fit_three_point']['radius_m'] * 1e3:.2f}"
        osc = "yes" if f["settled"] else f"NO (osc {f['oscillation_mm']:.3f} mm)"
        lines.append(
            f"{f['index']:>5} {f['tendon_displacement_mm']:>8.2f} "
            f"{math.degrees(f['psi_mean_rad']):>8.2f} {val:>22} "
            f"{f['fit']['mean_deviation_mm']:>8.3f} {f['fit']['max_deviation_mm']:>8.3f} "
            f"{f['analytic']['max_deviation_mm']:>11.3f}  {osc}"
        )
    a = report["averages"]
    t = report["profile"]["trend"]
    lines.append(
        f"average: mean {a['mean_deviation_mm']:.3f} mm, max {a['max_deviation_mm']:.3f} mm; "
        f"base->tip {t['base_third_mm']:.3f} -> {t['tip_third_mm']:.3f} mm ({t['direction']}); "
        f"{a['frames_settled']}/{len(report['frames'])} frames settled"
    )
    return "\n".join(lines)


def summary_row(report: Mapping[str, Any]) -> dict[str, Any]:
    """The summary row of one report: case, averages (mm), trend, settling, wall time (s)."""
    a = report["averages"]
    c = report["case"]
    return {
        "case": c["name"],
        "variant": c["variant"],
        "contraction": c["contraction"],
        "plane_angle_deg": c["plane_angle_deg"],
        "curve": c["curve"],
        "gravity": c["gravity"],
        "mean_deviation_mm": a["mean_deviation_mm"],
        "max_deviation_mm": a["max_deviation_mm"],
        "three_point_mean_deviation_mm": a["three_point_mean_deviation_mm"],
        "three_point_max_deviation_mm": a["three_point_max_deviation_mm"],
        "analytic_max_deviation_mm": a["analytic_max_deviation_mm"],
        "embodied_mean_deviation_mm": a["embodied_mean_deviation_mm"],
        "trend": report["profile"]["trend"],
        "frames_settled": a["frames_settled"],
        "n_frames": len(report["frames"]),
        "max_oscillation_mm": a["max_oscillation_mm"],
        "wall_s": report["timing"]["wall_s"],
        "error": None,
    }


def format_summary_markdown(rows: Iterable[Mapping[str, Any]]) -> str:
    """Markdown table of the per-case averages (one row per case)."""
    lines = [
        "| case | curve | mean dev (mm) | max dev (mm) | base -> tip mean dev (mm) | trend "
        "| 3-pt circle mean / max (mm) | analytic max (mm) | settled |",
        "|---|---|---:|---:|---|---|---:|---:|---:|",
    ]
    for r in rows:
        if r.get("error"):
            lines.append(f"| {r['case']} | - | FAILED: {r['error']} | | | | | | |")
            continue
        t = r["trend"]
        three = (
            f"{r['three_point_mean_deviation_mm']:.3f} / {r['three_point_max_deviation_mm']:.3f}"
            if r["three_point_mean_deviation_mm"] is not None
            else "-"
        )
        settled = f"{r['frames_settled']}/{r['n_frames']}"
        if r["frames_settled"] < r["n_frames"]:
            settled += f" (osc {r['max_oscillation_mm']:.2f} mm)"
        lines.append(
            f"| {r['case']} | {'spiral' if r['curve'] == 'log_spiral' else 'circle'} "
            f"| {r['mean_deviation_mm']:.3f} | {r['max_deviation_mm']:.3f} "
            f"| {t['base_third_mm']:.3f} -> {t['tip_third_mm']:.3f} | {t['direction']} "
            f"| {three} | {r['analytic_max_deviation_mm']:.3f} | {settled} |"
        )
    return "\n".join(lines)
