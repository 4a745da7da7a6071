"""The validation report: assembling it from one sweep, and writing it atomically.

Contract: :func:`build_report` returns the JSON-serialisable report of ``report_schema.json``
(version :data:`~secr_env.analysis.schema.SCHEMA_VERSION`): ``case``, ``robot``, ``params``,
``contraction_stage``, ``frames`` (:func:`~secr_env.analysis.frame_report.build_frame`),
``averages`` (means over frames), ``profile`` (per disk, across frames) and ``timing``; lengths in
mm where the key ends in ``_mm``, m where it ends in ``_m``, angles in rad. :func:`write_report`
checks a report against the schema before anything is written and replaces ``report.json`` only
once the new file is complete; figures (matplotlib) only when asked for.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from secr_env._io import atomic_path
from secr_env.analysis.cases import Case
from secr_env.analysis.frame_report import mm
from secr_env.analysis.schema import SCHEMA_VERSION, check_report
from secr_env.analysis.sweep import QuasiStaticSweep
from secr_env.model.params import RobotParams

__all__ = ["build_report", "write_report"]


def _trend(distance_mm: np.ndarray, deviation_mm: np.ndarray) -> dict[str, Any]:
    """Base-to-tip trend of a deviation profile: thirds and the least-squares slope."""
    n = len(deviation_mm)
    third = max(1, n // 3)
    base = float(np.mean(deviation_mm[:third]))
    tip = float(np.mean(deviation_mm[-third:]))
    slope = float(np.polyfit(distance_mm, deviation_mm, 1)[0]) if n >= 2 else 0.0
    # Flat: tip and base differ by less than 20 % of the mean deviation or by less than 10 um.
    threshold = max(0.2 * float(np.mean(deviation_mm)), 0.01)
    change = tip - base
    direction = (
        "increasing" if change > threshold else "decreasing" if change < -threshold else "flat"
    )
    return {
        "base_third_mm": base,
        "tip_third_mm": tip,
        "slope_mm_per_100mm": 100.0 * slope,
        "direction": direction,
    }


def _summarise(frames: list[dict[str, Any]]) -> tuple[dict[str, Any], dict[str, Any]]:
    """The report's ``averages`` (means over frames) and ``profile`` (per disk)."""

    def mean_of(get: Callable[[dict[str, Any]], float]) -> float:
        return float(np.mean([get(f) for f in frames]))

    three = [f["fit_three_point"] for f in frames]
    has_three = all(t is not None for t in three)
    averages = {
        "mean_deviation_mm": mean_of(lambda f: f["fit"]["mean_deviation_mm"]),
        "max_deviation_mm": mean_of(lambda f: f["fit"]["max_deviation_mm"]),
        "worst_max_deviation_mm": float(max(f["fit"]["max_deviation_mm"] for f in frames)),
        "three_point_mean_deviation_mm": (
            float(np.mean([t["mean_deviation_mm"] for t in three])) if has_three else None
        ),
        "three_point_max_deviation_mm": (
            float(np.mean([t["max_deviation_mm"] for t in three])) if has_three else None
        ),
        "analytic_mean_deviation_mm": mean_of(lambda f: f["analytic"]["mean_deviation_mm"]),
        "analytic_max_deviation_mm": mean_of(lambda f: f["analytic"]["max_deviation_mm"]),
        "embodied_mean_deviation_mm": mean_of(lambda f: f["embodied"]["mean_deviation_mm"]),
        "embodied_max_deviation_mm": mean_of(lambda f: f["embodied"]["max_deviation_mm"]),
        "frames_settled": int(sum(bool(f["settled"]) for f in frames)),
        "max_oscillation_mm": float(max(f["oscillation_mm"] for f in frames)),
    }
    dist = np.mean([f["distance_from_base_mm"] for f in frames], axis=0)
    dev = np.asarray([f["fit"]["deviation_mm"] for f in frames])
    profile = {
        "distance_from_base_mm": dist.tolist(),
        "mean_deviation_mm": dev.mean(axis=0).tolist(),
        "max_deviation_mm": dev.max(axis=0).tolist(),
        "trend": _trend(dist, dev.mean(axis=0)),
    }
    return averages, profile


def _jsonable(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def _stage_dict(
    stage: tuple[np.ndarray, dict[str, Any]], sweep: QuasiStaticSweep, params: RobotParams
) -> dict[str, Any]:
    command, s = stage
    return {
        "servo_command_rad": command.tolist(),
        "settled": s["settled"],
        "settle_time_s": s["settle_time_s"],
        "oscillation_mm": s["oscillation_m"] * 1e3,
        "contraction_mm": mm(s["contraction"]),
        "total_contraction_mm": float(np.sum(s["contraction"]) * 1e3),
        "end_disk": params.contraction_end_disk(),
        "bend_tendon_slack_mm": sweep.slack_m * 1e3,
    }


def build_report(
    case: Case,
    params: RobotParams,
    sweep: QuasiStaticSweep,
    stage: tuple[np.ndarray, dict[str, Any]] | None,
    frames: list[dict[str, Any]],
    wall_start: float,
) -> dict[str, Any]:
    """The report of one finished sweep.

    Args:
        case: the validated arguments of the run.
        params: the simulated robot.
        sweep: the sweep, after its last frame.
        stage: what :meth:`QuasiStaticSweep.contract` returned, or ``None`` (no contraction).
        frames: the :func:`~secr_env.analysis.frame_report.build_frame` entries, in order.
        wall_start: :func:`time.perf_counter` at the start of the run, s.
    """
    averages, profile = _summarise(frames)
    plane = sweep.plane
    return {
        "schema_version": SCHEMA_VERSION,
        "generator": "secr_env.analysis.validate",
        "case": {
            "name": case.name,
            "variant": case.variant,
            "plane_angle_deg": case.plane_angle_deg,
            "contraction": case.contraction,
            "stiffness": params.stiffness_law,
            "gravity": params.gravity,
            "gravity_argument": case.gravity_argument,
            "n_frames": case.n_frames,
            "travel_fraction": list(case.travel),
            "settle_s": case.settle_s,
            "curve": "log_spiral" if params.k < 1.0 else "circle",
            "robot_overrides": _jsonable(case.robot_overrides),
        },
        "robot": {
            "n_disks": params.n_disks,
            "k": params.k,
            "rolling_radii_mm": mm(np.asarray(params.rolling_radii_m())),
            "outer_radii_mm": mm(params.outer_radii_m()),
            "notch_angle_deg": math.degrees(params.notch_angle_rad),
            "bend_servo_range_rad": sweep.bend_range_rad,
            "contraction_servo_range_rad": sweep.contraction_range_rad,
            "pulley_radius_m": params.pulley_radius_m,
            "contraction_end_disk": params.contraction_end_disk(),
            "bending_plane": {
                "origin_m": plane.origin.tolist(),
                "lateral": plane.lateral.tolist(),
                "axial": plane.axial.tolist(),
                "out": plane.out.tolist(),
            },
        },
        "params": _jsonable(params.to_dict()),
        "contraction_stage": None if stage is None else _stage_dict(stage, sweep, params),
        "frames": frames,
        "averages": averages,
        "profile": profile,
        "timing": {"wall_s": time.perf_counter() - wall_start, "simulated_s": sweep.simulated_s},
    }


def write_report(
    report: Mapping[str, Any], out_dir: str | Path, *, figures: bool = False
) -> list[Path]:
    """Write ``out_dir/report.json`` (schema-checked, atomic) and optionally the figures.

    The report is checked against the schema before anything is written and serialised into a
    temporary file that replaces ``report.json`` only once complete, so a failure (invalid report,
    full disk, unwritable directory) raises and never leaves a partial or stale-mixed file.
    Returns the paths written (report first).

    Raises:
        ValueError: the report does not match ``report_schema.json`` (the message names the
            fields); nothing is written.
        TypeError: part of the report cannot be encoded as JSON.
        OSError: the directory cannot be written.
    """
    check_report(report)
    out = Path(out_dir)
    path = out / "report.json"
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as f:
        json.dump(report, f, indent=1, allow_nan=False)
        f.write("\n")
    written = [path]
    if figures:
        from secr_env.analysis.figures import make_figures  # matplotlib only when asked

        written.extend(make_figures(report, out))
    return written
