"""One shape-validation run: check the case, build the robot, sweep it, report every frame.

Contract: :func:`run_validation` takes one case (variant, bending plane, contraction, stiffness
law, frames) and returns the report dict of ``report_schema.json``; it raises ``ValueError``
naming an invalid argument before anything is simulated, and ``RuntimeError`` if the simulation
diverges or a frame cannot be fitted. The sweep is :mod:`.sweep`, each frame :mod:`.frame_report`,
the assembly :mod:`.report`.

Choices (where the paper is silent), also recorded in every report:

* **Contraction**: ``"half"`` ends the contraction tendons at the half-length disk, ``"full"`` at
  the tip; both servos are pulled to full travel before bending (:mod:`.sweep`).
* **Gravity.** The paper's SOFA runs had gravity; the idealised embodied curve has none. The
  default ``gravity=None`` resolves to *on* for the material law (the paper's setting, robot
  hanging tip-down from its mount) and *off* for the uniform law, whose equal-angle curve is the
  idealised model and is only reached without gravity. Pass ``True``/``False`` to force it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from typing import Any, Literal

from secr_env._checks import check_int, check_real
from secr_env.analysis.cases import (
    CONTRACTIONS,
    PLANAR_VARIANTS,
    STIFFNESS_LAWS,
    VARIANTS,
    Case,
    check_case_choice,
)
from secr_env.analysis.frame_report import build_frame
from secr_env.analysis.report import build_report
from secr_env.analysis.sweep import QuasiStaticSweep, servo_fractions
from secr_env.model.params import RobotParams, preset

__all__ = ["run_validation"]

# Arguments of run_validation that set these fields; robot_overrides may not set them too.
_CONTROLLED_FIELDS = ("stiffness_law", "bend_tendon_azimuth_rad", "contraction_end", "gravity")


def _check_travel(travel: Any) -> tuple[float, float]:
    try:
        lo, hi = travel
    except (TypeError, ValueError):
        raise ValueError(f"invalid travel={travel!r}: allowed a pair (lo, hi)") from None
    lo_f = check_real("travel[0]", lo, 0.0, 1.0, lo_open=True)
    hi_f = check_real("travel[1]", hi, 0.0, 1.0, lo_open=True)
    if hi_f < lo_f:
        raise ValueError(f"invalid travel={travel!r}: allowed 0 < lo <= hi <= 1")
    return lo_f, hi_f


def run_validation(
    variant: str,
    *,
    plane_angle_deg: float = 0.0,
    contraction: Literal["none", "half", "full"] = "none",
    stiffness: Literal["material", "uniform"] = "material",
    n_frames: int = 6,
    robot_overrides: Mapping[str, Any] | None = None,
    settle_s: float = 30.0,
    gravity: bool | None = None,
    travel: tuple[float, float] = (0.2, 0.9),
) -> dict[str, Any]:
    """Sweep the bending servo, fit the embodied curve at every frame and return a report.

    Args:
        variant: ``"secr"`` (log spiral, k < 1) or ``"ccecr"`` (circle, k = 1).
        plane_angle_deg: azimuth of the bending tendon about the tube axis from the x notch plane,
            deg, in [-360, 360]; 0 bends in the rolling-disk (notch) plane, 30/45 in an
            arbitrary plane.
        contraction: ``"none"`` (contraction servos at rest), ``"half"`` (both at full pull,
            tendons ending at the half-length disk) or ``"full"`` (full pull, ending at the tip);
            applied before bending.
        stiffness: joint stiffness law, ``"material"`` (TPU bridges, the tip curls first) or
            ``"uniform"`` (equal rolling angles: the idealised embodied curve).
        n_frames: number of bending commands (>= 1), equally spaced over ``travel``.
        robot_overrides: other :class:`RobotParams` fields (e.g. ``{"n_disks": 8}``); may not
            set the fields the arguments above control.
        settle_s: longest hold at one command, simulated s (> 0); a frame that does not settle in
            that time is reported with ``settled: false``.
        gravity: ``None`` (default) = on for the material law (the paper's SOFA runs), off for
            the uniform law (the idealised model); or force ``True``/``False``.
        travel: first and last bending command as fractions of the servo travel,
            ``0 < lo <= hi <= 1`` (one frame: the last).

    Returns:
        The report (JSON-serialisable dict, schema ``report_schema.json``): ``case``, ``robot``,
        ``contraction_stage``, ``frames`` (per frame: command, tendon displacement, equilibrium
        state, fits, deviations, analytic predictions), ``averages``, ``profile``, ``timing``.

    Raises:
        ValueError: an invalid argument (the message names it).
        RuntimeError: the simulation diverged, or a frame's backbone is straight (nothing to
            fit).
    """
    variant_s = check_case_choice("variant", variant, VARIANTS)
    plane = check_real("plane_angle_deg", plane_angle_deg, -360.0, 360.0, lo_open=False)
    contraction_s = check_case_choice("contraction", contraction, CONTRACTIONS)
    stiffness_s = check_case_choice("stiffness", stiffness, STIFFNESS_LAWS)
    n = check_int("n_frames", n_frames, 1)
    hold = check_real("settle_s", settle_s, 0.0, 1e5, lo_open=True)
    travel_t = _check_travel(travel)
    if gravity is not None and not isinstance(gravity, bool):
        raise ValueError(f"invalid gravity={gravity!r}: allowed None, True or False")
    if robot_overrides is not None and not isinstance(robot_overrides, Mapping):
        raise ValueError(f"invalid robot_overrides={robot_overrides!r}: allowed a dict or None")
    overrides = dict(robot_overrides or {})
    clash = sorted(set(overrides) & set(_CONTROLLED_FIELDS))
    if clash:
        raise ValueError(
            f"invalid robot_overrides: {clash} are set by run_validation's arguments "
            "(stiffness, plane_angle_deg, contraction, gravity)"
        )
    if variant_s in PLANAR_VARIANTS and (plane != 0.0 or contraction_s != "none"):
        raise ValueError(
            f"invalid case for variant={variant_s!r} (one rolling axis, no contraction): "
            f"allowed plane_angle_deg=0 and contraction='none', got {plane:g} and "
            f"{contraction_s!r}"
        )
    gravity_on = (stiffness_s == "material") if gravity is None else gravity

    params = preset(
        variant_s,
        stiffness_law=stiffness_s,
        bend_tendon_azimuth_rad=math.radians(plane),
        contraction_end="tip" if contraction_s == "full" else "half",
        gravity=gravity_on,
        **overrides,
    )
    case = Case(variant_s, plane, contraction_s, n, hold, travel_t, overrides, gravity)
    return _run(params, case)


def _run(params: RobotParams, case: Case) -> dict[str, Any]:
    wall_start = time.perf_counter()
    sweep = QuasiStaticSweep(params, case.settle_s)
    stage = sweep.contract() if case.contraction != "none" else None
    # Each frame is fitted as soon as it has settled, so a frame that cannot be fitted stops the
    # sweep there rather than after the remaining frames have been simulated.
    frames = [
        build_frame(i, f.fraction, f.command_rad, f.state, params, sweep.plane, sweep.rest_bend_m)
        for i, f in enumerate(sweep.bend(servo_fractions(case.n_frames, case.travel)))
    ]
    return build_report(case, params, sweep, stage, frames, wall_start)
