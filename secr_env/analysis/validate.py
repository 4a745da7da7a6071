"""Shape validation: the paper's section IV ("Design validation using SOFA framework") in MuJoCo.

For one case (variant, bending plane, contraction, stiffness law) :func:`run_validation` sweeps
the bending servo over ``n_frames`` tendon displacements, lets the robot settle at each one,
reads the disk centres (the backbone points, base to tip) and compares them with the embodied
curve the design promises:

* SECR (k < 1): a logarithmic spiral, fitted with :func:`~secr_env.analysis.fitting.fit_log_spiral`
  (SVD plane, L-BFGS-B pole, Nelder-Mead ``a, b``), and the fitted ``b`` against the rolling-disk
  value ``ln(k) / psi`` for the mean measured rolling angle ``psi``;
* CCECR (k = 1): a circular arc, by least squares (default) and by the paper's three-point
  construction (first, middle, last point), both reported.

Besides the fitted curve, every frame is compared with two closed-form predictions
(:func:`secr_env.model.analytic.chain_centers`): ``analytic`` uses the measured in-plane rolling
angle of every joint (and the measured contraction), so it checks the kinematics of the rigid-link
surrogate: zero in the notch plane up to settling; between the notch planes it shows the Cardan
twist of a k < 1 chain and, once notches close, the per-axis notch limits (a square in the two
rolling angles), along which a closed joint slides out of the tendon plane towards the 45 deg
diagonal. ``embodied`` uses the same mean angle ``psi`` at every joint, the paper's idealised
embodied curve.

Choices (where the paper is silent), also recorded in every report:

* **Frames** are equally spaced bending-servo commands from 20 % to 90 % of the servo travel
  (``travel``). Not 100 %: the derived travel closes every notch, where the shape is set by the
  joint limits rather than the stiffness law, and the simulator reaches no static equilibrium
  there (the joints pressed into the notch limits chatter by 1-4 mm at the default 2 ms
  timestep; the same chatter, smaller, affects lower commands once the material law has closed
  the tip notches, and halving the timestep removes it there). A frame that does not settle is
  still reported, averaged over the last second, with ``settled: false`` and its oscillation
  amplitude: such frames are never hidden.
* **Quasi-static sweep.** The frames are visited in increasing order without a reset (like the
  SOFA runs, which pull the tendon step by step); at each one the servo ramps at its rated speed
  and then holds until no disk centre moves more than ``_SETTLE_TOL_M`` (1 um) within a
  0.5 s window, for at most ``settle_s`` simulated seconds.
* **Contraction** is applied first (both contraction servos ramped to full travel and settled),
  then held while the robot bends, as in the paper's Figs. 7 and 8(b): ``"half"`` ends the
  contraction tendons at the half-length disk, ``"full"`` at the tip. The bending tendon runs
  along the contracted joints, so contraction leaves it slack by about the contraction (measured:
  its rest length minus its length after the contraction stage, ``bend_tendon_slack_mm``); the
  frames then span ``travel`` of the servo travel that remains beyond that slack, i.e. command
  ``slack + fraction * (range - slack)``, so that the first frame bends in every case.
* **Gravity.** The paper's SOFA runs had gravity; the idealised embodied curve has none. The
  default ``gravity=None`` resolves to *on* for the material law (the paper's setting, robot
  hanging tip-down from its mount) and *off* for the uniform law, whose equal-angle curve is the
  idealised model and is only reached without gravity. Pass ``True``/``False`` to force it.
* **Distance from the base** of disk ``n`` is measured along the backbone: from the base face
  to the centre of disk 0 (``r_0``) plus the polyline through the centres.
* **Bending-plane coordinates** (figures, ``*_plane_mm``): origin at the base face, ``axial``
  along the straight robot's axis (towards the tip), ``lateral`` towards the bending tendon
  (``bend_tendon_azimuth_rad`` about the axis), ``out`` completing a right-handed frame.

Reports are written by :func:`write_report` (``report.json``, checked against
``report_schema.json`` first, atomic) and plotted by :mod:`secr_env.analysis.figures`.
:func:`run_all_cases` runs the paper's case grid. ``secr-env validate`` is registered by
:func:`add_validate_parser`.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import numpy as np

from secr_env._checks import check_choice, check_int, check_real, fail
from secr_env._io import atomic_path, write_text_atomic
from secr_env.analysis.fitting import fit_circle, fit_log_spiral
from secr_env.model import analytic
from secr_env.model.params import RobotParams, preset

__all__ = [
    "CASE_CONTRACTIONS",
    "CASE_PLANES_DEG",
    "CASE_VARIANTS",
    "SCHEMA_VERSION",
    "add_validate_parser",
    "check_report",
    "format_frame_table",
    "format_summary_markdown",
    "load_schema",
    "run_all_cases",
    "run_validation",
    "validate_against_schema",
    "write_report",
]

SCHEMA_VERSION = 1
VARIANTS = ("secr", "ccecr")
CONTRACTIONS = ("none", "half", "full")
STIFFNESS_LAWS = ("material", "uniform")
CASE_VARIANTS = VARIANTS
CASE_CONTRACTIONS = CONTRACTIONS
CASE_PLANES_DEG = (0.0, 30.0, 45.0)

_CONTROL_DT_S = 0.02  # control step of the sweep (frame_skip = 0.02 s / timestep)
_SETTLE_WINDOW_S = 0.5  # settled: no centre moved more than _SETTLE_TOL_M within this window
_SETTLE_TOL_M = 1e-6
_AVERAGE_WINDOW_S = 1.0  # an unsettled frame is the mean over this last window
_CURVE_SAMPLES = 120  # points of each fitted curve stored for the figures
# Arguments of run_validation that set these fields; robot_overrides may not set them too.
_CONTROLLED_FIELDS = ("stiffness_law", "bend_tendon_azimuth_rad", "contraction_end", "gravity")


# ----------------------------------------------------------------------------------------------
# Input validation
# ----------------------------------------------------------------------------------------------


def _check_choice(name: str, value: Any, choices: Sequence[str]) -> str:
    if not isinstance(value, str):
        fail(name, value, f"one of {list(choices)}")
    return check_choice(name, value.lower(), choices)


def _check_real(name: str, value: Any, lo: float, hi: float, *, lo_open: bool = False) -> float:
    return check_real(name, value, lo, hi, lo_open=lo_open)


def _check_travel(travel: Any) -> tuple[float, float]:
    try:
        lo, hi = travel
    except (TypeError, ValueError):
        raise ValueError(f"invalid travel={travel!r}: allowed a pair (lo, hi)") from None
    lo_f = _check_real("travel[0]", lo, 0.0, 1.0, lo_open=True)
    hi_f = _check_real("travel[1]", hi, 0.0, 1.0, lo_open=True)
    if hi_f < lo_f:
        raise ValueError(f"invalid travel={travel!r}: allowed 0 < lo <= hi <= 1")
    return lo_f, hi_f


def _servo_fractions(n_frames: int, travel: tuple[float, float]) -> np.ndarray:
    """Bending commands as fractions of the servo travel; one frame = the upper end."""
    if n_frames == 1:
        return np.array([travel[1]])
    return np.linspace(travel[0], travel[1], n_frames)


# ----------------------------------------------------------------------------------------------
# Simulation: settle at a command
# ----------------------------------------------------------------------------------------------


def _settle(sim: Any, target: np.ndarray, settle_s: float) -> dict[str, Any]:
    """Ramp the servos to ``target`` and hold until the centres stop moving.

    Returns the (window-averaged if unsettled) disk centres, rolling angles and contraction, the
    tendon state, whether it settled, how long it took and the residual oscillation.
    """
    n_window = max(2, int(round(_SETTLE_WINDOW_S / sim.control_dt)))
    n_average = max(n_window, int(round(_AVERAGE_WINDOW_S / sim.control_dt)))
    max_hold = max(n_window, int(math.ceil(settle_s / sim.control_dt)))
    centres: list[np.ndarray] = []
    angles: list[np.ndarray] = []
    contraction: list[np.ndarray] = []
    rotations: list[np.ndarray] = []
    t_start = float(sim.data.time)
    # Ramp: the rate limiter moves the set-point by at most servo_speed * control_dt a step.
    n_ramp = 0
    while np.any(np.abs(sim.setpoint_rad - target) > 1e-12):
        if sim.step(target):
            raise RuntimeError(_diverged_message(sim))
        n_ramp += 1
        if n_ramp > 100_000:  # pragma: no cover - the rate limit always reaches the target
            raise RuntimeError("servo set-point never reached its target")
    settled = False
    for _ in range(max_hold):
        if sim.step(target):
            raise RuntimeError(_diverged_message(sim))
        centres.append(sim.idx.disk_centers(sim.data))
        angles.append(sim.idx.rolling_angles(sim.data))
        contraction.append(sim.idx.contraction(sim.data))
        rotations.append(sim.data.xmat[sim.idx.disk_body].reshape(-1, 3, 3).copy())
        if len(centres) > n_average:
            del centres[0], angles[0], contraction[0], rotations[0]
        if len(centres) >= n_window:
            window = np.asarray(centres[-n_window:])
            if float(np.ptp(window, axis=0).max()) < _SETTLE_TOL_M:
                settled = True
                break
    c = np.asarray(centres)
    use = slice(len(centres) - 1, None) if settled else slice(None)
    spread = np.linalg.norm(c[use] - c[use].mean(axis=0), axis=2).max()
    return {
        "centres": c[use].mean(axis=0),
        "angles": np.asarray(angles)[use].mean(axis=0),
        "contraction": np.asarray(contraction)[use].mean(axis=0),
        # Mean of rotation matrices; the nearest rotation is taken where it is used.
        "disk_rotations": np.asarray(rotations)[use].mean(axis=0),
        "tendon_lengths": sim.idx.tendon_lengths(sim.data),
        "tendon_tensions": sim.idx.tendon_tensions(sim.data),
        "settled": settled,
        "settle_time_s": float(sim.data.time) - t_start,
        # Largest distance of a disk centre from its window mean: 0 when settled.
        "oscillation_m": float(spread) if not settled else 0.0,
    }


def _diverged_message(sim: Any) -> str:
    return (
        f"simulation diverged at t={sim.data.time:.3f} s (MuJoCo warning or non-finite state) "
        f"with servo set-points {np.round(sim.setpoint_rad, 4).tolist()} rad"
    )


# ----------------------------------------------------------------------------------------------
# Geometry helpers
# ----------------------------------------------------------------------------------------------


class _PlaneFrame:
    """Bending-plane frame: origin at the base face, (lateral, axial, out) unit vectors."""

    def __init__(self, origin: np.ndarray, rot: np.ndarray, azimuth: float) -> None:
        self.origin = np.asarray(origin, dtype=float)
        self.lateral = rot @ np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
        self.axial = rot @ np.array([0.0, 0.0, 1.0])
        self.out = np.cross(self.lateral, self.axial)
        self.matrix = np.vstack([self.lateral, self.axial, self.out])

    def to_plane(self, world: np.ndarray) -> np.ndarray:
        """World points (M, 3) -> (lateral, axial, out) (M, 3), same unit."""
        return (np.asarray(world, dtype=float) - self.origin) @ self.matrix.T

    def to_world(self, lateral_axial: np.ndarray) -> np.ndarray:
        """In-plane (lateral, axial) points (M, 2) -> world (M, 3)."""
        la = np.asarray(lateral_axial, dtype=float)
        return self.origin + la[:, :1] * self.lateral + la[:, 1:2] * self.axial


def _joint_rotations(
    rotations: np.ndarray, frame: _PlaneFrame
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rotation of disk j + 1 relative to disk j, split in the bending-plane frame, rad, (J,) x 3.

    Returns the components of the relative rotation vector (world frame) about the axis that
    turns ``axial`` towards ``lateral`` (the in-plane rolling angle: positive bends towards the
    tendon), about the axis that turns ``axial`` towards ``out`` (out-of-plane rolling) and about
    ``axial`` (twist). In the notch plane the first equals the hinge sum ``alpha + beta`` of
    :meth:`RobotIndex.rolling_angles`; elsewhere it avoids the second-order error of projecting the
    two Cardan hinge angles onto the plane.
    """
    from scipy.spatial.transform import Rotation

    rot = Rotation.from_matrix(np.asarray(rotations, dtype=float))
    rel = rot[1:] * rot[:-1].inv()  # world-frame rotation taking disk j onto disk j + 1
    w = rel.as_rotvec()
    in_plane_axis = np.cross(frame.axial, frame.lateral)
    out_axis = np.cross(frame.axial, frame.out)
    return w @ in_plane_axis, w @ out_axis, w @ frame.axial


def _distance_from_base(centres: np.ndarray, r0: float) -> np.ndarray:
    seg = np.linalg.norm(np.diff(centres, axis=0), axis=1)
    return r0 + np.concatenate([[0.0], np.cumsum(seg)])


def _mm(x: Any) -> Any:
    return (np.asarray(x, dtype=float) * 1e3).tolist()


def _prediction(
    frame: _PlaneFrame,
    radii: np.ndarray,
    theta: np.ndarray,
    distances: np.ndarray,
    centres: np.ndarray,
) -> dict[str, Any]:
    """Closed-form centres for rolling angles ``theta`` and their distance to ``centres``."""
    la = analytic.chain_centers(radii, theta, base_center=(0.0, radii[0]), distances=distances)
    world = frame.to_world(la)
    dev = np.linalg.norm(world - centres, axis=1)
    return {
        "centers_plane_mm": _mm(la),
        "deviation_mm": _mm(dev),
        "mean_deviation_mm": float(dev.mean() * 1e3),
        "max_deviation_mm": float(dev.max() * 1e3),
    }


def _fit_dict(fit: Any, frame: _PlaneFrame, kind: str, method: str) -> dict[str, Any]:
    curve = frame.to_plane(fit.sample(_CURVE_SAMPLES))[:, :2]
    out = {
        "kind": kind,
        "method": method,
        "a_m": None,
        "b": None,
        "radius_m": None,
        "center_m": np.asarray(fit.center, dtype=float).tolist(),
        "center_plane_mm": _mm(frame.to_plane(np.asarray(fit.center)[None])[0, :2]),
        "plane_normal": np.asarray(fit.plane.normal, dtype=float).tolist(),
        "deviation_mm": _mm(fit.deviation),
        "mean_deviation_mm": float(fit.mean_deviation * 1e3),
        "max_deviation_mm": float(fit.max_deviation * 1e3),
        "curve_plane_mm": _mm(curve),
        "n_inliers": None,
    }
    if kind == "log_spiral":
        out.update(a_m=float(fit.a), b=float(fit.b), n_inliers=int(fit.n_inliers))
    else:
        out.update(radius_m=float(fit.radius))
    return out


# ----------------------------------------------------------------------------------------------
# Averages and profile
# ----------------------------------------------------------------------------------------------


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


# ----------------------------------------------------------------------------------------------
# Public API
# ----------------------------------------------------------------------------------------------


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
        RuntimeError: the simulation diverged.
    """
    variant_s = _check_choice("variant", variant, VARIANTS)
    plane = _check_real("plane_angle_deg", plane_angle_deg, -360.0, 360.0)
    contraction_s = _check_choice("contraction", contraction, CONTRACTIONS)
    stiffness_s = _check_choice("stiffness", stiffness, STIFFNESS_LAWS)
    n = check_int("n_frames", n_frames, 1)
    hold = _check_real("settle_s", settle_s, 0.0, 1e5, lo_open=True)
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
    gravity_on = (stiffness_s == "material") if gravity is None else gravity

    params = preset(
        variant_s,
        stiffness_law=stiffness_s,
        bend_tendon_azimuth_rad=math.radians(plane),
        contraction_end="tip" if contraction_s == "full" else "half",
        gravity=gravity_on,
        **overrides,
    )
    return _run(params, variant_s, plane, contraction_s, n, hold, travel_t, overrides, gravity)


def _run(
    params: RobotParams,
    variant: str,
    plane: float,
    contraction: str,
    n_frames: int,
    settle_s: float,
    travel: tuple[float, float],
    overrides: dict[str, Any],
    gravity_arg: bool | None,
) -> dict[str, Any]:
    from secr_env.sim.simulation import Simulation  # mujoco import only when running

    wall0 = time.perf_counter()
    frame_skip = max(1, int(round(_CONTROL_DT_S / params.timestep_s)))
    sim = Simulation(params, frame_skip=frame_skip)
    base_id = sim.model.body("robot_base").id
    frame = _PlaneFrame(
        sim.data.xpos[base_id].copy(),
        sim.data.xmat[base_id].reshape(3, 3).copy(),
        params.bend_tendon_azimuth_rad,
    )
    radii = np.asarray(params.rolling_radii_m())
    d0 = np.asarray(params.center_distances_m())
    rest_bend = float(sim.idx.tendon_lengths(sim.data)[0])
    bend_range = float(sim.servo_range_rad[0])
    target = np.zeros(3)
    stage = None
    slack_rad = 0.0
    if contraction != "none":
        target[1:] = sim.servo_range_rad[1:]
        s = _settle(sim, target, settle_s)
        # The bending tendon runs along the contracted joints: its path is shorter by about the
        # contraction, and that much of its travel only takes up slack.
        slack_m = max(0.0, rest_bend - float(s["tendon_lengths"][0]))
        slack_rad = min(slack_m / params.pulley_radius_m, bend_range)
        stage = {
            "servo_command_rad": target[1:].tolist(),
            "settled": s["settled"],
            "settle_time_s": s["settle_time_s"],
            "oscillation_mm": s["oscillation_m"] * 1e3,
            "contraction_mm": _mm(s["contraction"]),
            "total_contraction_mm": float(np.sum(s["contraction"]) * 1e3),
            "end_disk": params.contraction_end_disk(),
            "bend_tendon_slack_mm": slack_m * 1e3,
        }

    frames = []
    for i, fraction in enumerate(_servo_fractions(n_frames, travel)):
        target[0] = slack_rad + fraction * (bend_range - slack_rad)
        s = _settle(sim, target, settle_s)
        frames.append(_frame_report(i, fraction, target[0], s, params, frame, radii, d0, rest_bend))
    averages, profile = _summarise(frames)
    return {
        "schema_version": SCHEMA_VERSION,
        "generator": "secr_env.analysis.validate",
        "case": {
            "name": case_name(variant, contraction, plane),
            "variant": variant,
            "plane_angle_deg": plane,
            "contraction": contraction,
            "stiffness": params.stiffness_law,
            "gravity": params.gravity,
            "gravity_argument": gravity_arg,
            "n_frames": n_frames,
            "travel_fraction": list(travel),
            "settle_s": settle_s,
            "curve": "log_spiral" if params.k < 1.0 else "circle",
            "robot_overrides": _jsonable(overrides),
        },
        "robot": {
            "n_disks": params.n_disks,
            "k": params.k,
            "rolling_radii_mm": _mm(radii),
            "outer_radii_mm": _mm(params.outer_radii_m()),
            "notch_angle_deg": math.degrees(params.notch_angle_rad),
            "bend_servo_range_rad": float(sim.servo_range_rad[0]),
            "contraction_servo_range_rad": float(sim.servo_range_rad[1]),
            "pulley_radius_m": params.pulley_radius_m,
            "contraction_end_disk": params.contraction_end_disk(),
            "bending_plane": {
                "origin_m": frame.origin.tolist(),
                "lateral": frame.lateral.tolist(),
                "axial": frame.axial.tolist(),
                "out": frame.out.tolist(),
            },
        },
        "params": _jsonable(params.to_dict()),
        "contraction_stage": stage,
        "frames": frames,
        "averages": averages,
        "profile": profile,
        "timing": {"wall_s": time.perf_counter() - wall0, "simulated_s": float(sim.data.time)},
    }


def _frame_report(
    index: int,
    fraction: float,
    command: float,
    s: dict[str, Any],
    params: RobotParams,
    frame: _PlaneFrame,
    radii: np.ndarray,
    d0: np.ndarray,
    rest_bend: float,
) -> dict[str, Any]:
    centres = s["centres"]
    theta, theta_out, twist = _joint_rotations(s["disk_rotations"], frame)
    psi = float(theta.mean())
    distances = d0 - s["contraction"]
    try:
        if params.k < 1.0:
            fit = _fit_dict(fit_log_spiral(centres), frame, "log_spiral", "nelder_mead")
            three = None
            # fit_log_spiral without a normal hint orients theta base -> tip: b = ln(k) / |psi|.
            b_analytic = float(math.log(params.k) / abs(psi)) if abs(psi) > 1e-12 else None
        else:
            fit = _fit_dict(fit_circle(centres), frame, "circle", "least_squares")
            three = _fit_dict(
                fit_circle(centres, method="three_point"), frame, "circle", "three_point"
            )
            b_analytic = None
    except ValueError as exc:  # a straight backbone: the command did not bend the robot
        raise RuntimeError(
            f"frame {index} (servo {command:.4f} rad, mean rolling angle "
            f"{math.degrees(psi):.3g} deg): no curve can be fitted: {exc}"
        ) from exc
    b_err = None
    if b_analytic is not None and fit["b"] is not None:
        b_err = float(fit["b"] / b_analytic - 1.0)
    pred = _prediction(frame, radii, theta, distances, centres)
    emb = _prediction(frame, radii, np.full(theta.shape, psi), distances, centres)
    emb["psi_rad"] = psi
    # Orientation of each disk's tube axis in the bending plane (figures), from axial to lateral.
    ax = frame.to_plane(frame.origin + s["disk_rotations"][:, :, 2])
    disk_angle = np.arctan2(ax[:, 0], ax[:, 1])
    return {
        "index": index,
        "servo_fraction": float(fraction),
        "servo_command_rad": float(command),
        "tendon_displacement_m": float(params.pulley_radius_m * command),
        "tendon_displacement_mm": float(params.pulley_radius_m * command * 1e3),
        "tendon_pull_measured_mm": float((rest_bend - s["tendon_lengths"][0]) * 1e3),
        "tendon_tension_n": float(s["tendon_tensions"][0]),
        "settled": bool(s["settled"]),
        "settle_time_s": float(s["settle_time_s"]),
        "oscillation_mm": float(s["oscillation_m"] * 1e3),
        "rolling_angles_rad": theta.tolist(),
        "out_of_plane_rolling_rad": theta_out.tolist(),
        "twist_rad": twist.tolist(),
        "hinge_rolling_angles_rad": np.asarray(s["angles"]).tolist(),
        "psi_mean_rad": psi,
        "psi_std_rad": float(theta.std()),
        "contraction_mm": _mm(s["contraction"]),
        "centers_m": centres.tolist(),
        "centers_plane_mm": _mm(frame.to_plane(centres)),
        "disk_angle_rad": disk_angle.tolist(),
        "distance_from_base_mm": _mm(_distance_from_base(centres, float(radii[0]))),
        "fit": fit,
        "fit_three_point": three,
        "b_analytic": b_analytic,
        "b_relative_error": b_err,
        "analytic": pred,
        "embodied": emb,
    }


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


def case_name(variant: str, contraction: str, plane_angle_deg: float) -> str:
    """Directory-safe case label, e.g. ``secr-half-45deg``."""
    return f"{variant}-{contraction}-{plane_angle_deg:g}deg".replace(".", "p")


# ----------------------------------------------------------------------------------------------
# Schema check and writing
# ----------------------------------------------------------------------------------------------


def load_schema() -> dict[str, Any]:
    """The JSON Schema of a report (``report_schema.json`` next to this module)."""
    text = resources.files("secr_env.analysis").joinpath("report_schema.json").read_text("utf-8")
    return json.loads(text)


_JSON_TYPES: dict[str, Callable[[Any], bool]] = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    "boolean": lambda v: isinstance(v, bool),
    "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
    "null": lambda v: v is None,
}


def validate_against_schema(
    value: Any, schema: Mapping[str, Any], path: str = "$", defs: Mapping[str, Any] | None = None
) -> list[str]:
    """Check ``value`` against the JSON Schema subset the report schema uses; returns errors.

    Supported keywords: ``type`` (string or list), ``properties``, ``required``,
    ``additionalProperties`` (bool), ``items``, ``minItems``, ``maxItems``, ``enum``,
    ``minimum``, ``$ref`` to ``#/$defs/...``; numbers must also be finite (JSON has no NaN).
    Unsupported keywords raise ``ValueError`` so the schema cannot silently outgrow the checker.
    """
    defs = schema.get("$defs", {}) if defs is None else defs
    known = {
        "$schema",
        "$id",
        "$defs",
        "$ref",
        "$comment",
        "title",
        "description",
        "type",
        "properties",
        "required",
        "additionalProperties",
        "items",
        "minItems",
        "maxItems",
        "enum",
        "minimum",
    }
    unknown = set(schema) - known
    if unknown:
        raise ValueError(f"schema at {path} uses unsupported keywords {sorted(unknown)}")
    if "$ref" in schema:
        ref = schema["$ref"]
        if not ref.startswith("#/$defs/"):
            raise ValueError(f"unsupported $ref {ref!r} at {path}")
        return validate_against_schema(value, defs[ref.removeprefix("#/$defs/")], path, defs)
    errors: list[str] = []
    if "type" in schema:
        types = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(_JSON_TYPES[t](value) for t in types):
            return [f"{path}: expected {' or '.join(types)}, got {type(value).__name__}"]
    if isinstance(value, float) and not math.isfinite(value):
        errors.append(f"{path}: non-finite number {value!r}")
    if "enum" in schema and value not in schema["enum"]:
        errors.append(f"{path}: {value!r} not one of {schema['enum']}")
    if "minimum" in schema and _JSON_TYPES["number"](value) and value < schema["minimum"]:
        errors.append(f"{path}: {value!r} < minimum {schema['minimum']}")
    if isinstance(value, dict):
        for key in schema.get("required", []):
            if key not in value:
                errors.append(f"{path}: missing required key {key!r}")
        props = schema.get("properties", {})
        for key, item in value.items():
            if key in props:
                errors.extend(validate_against_schema(item, props[key], f"{path}.{key}", defs))
            elif schema.get("additionalProperties", True) is False:
                errors.append(f"{path}: unexpected key {key!r}")
    if isinstance(value, list):
        if "minItems" in schema and len(value) < schema["minItems"]:
            errors.append(f"{path}: {len(value)} items < minItems {schema['minItems']}")
        if "maxItems" in schema and len(value) > schema["maxItems"]:
            errors.append(f"{path}: {len(value)} items > maxItems {schema['maxItems']}")
        if "items" in schema:
            for i, item in enumerate(value):
                errors.extend(validate_against_schema(item, schema["items"], f"{path}[{i}]", defs))
    return errors


def check_report(report: Mapping[str, Any]) -> None:
    """Raise ``ValueError`` listing every way ``report`` departs from the schema."""
    errors = validate_against_schema(report, load_schema())
    if errors:
        shown = "; ".join(errors[:10])
        more = f" (+{len(errors) - 10} more)" if len(errors) > 10 else ""
        raise ValueError(f"report does not match report_schema.json: {shown}{more}")


def write_report(
    report: Mapping[str, Any], out_dir: str | Path, *, figures: bool = False
) -> list[Path]:
    """Write ``out_dir/report.json`` (schema-checked, atomic) and optionally the figures.

    The report is checked against the schema before anything is written and serialised into a
    temporary file that replaces ``report.json`` only once complete, so a failure (invalid report,
    full disk, unwritable directory) raises and never leaves a partial or stale-mixed file.
    Returns the paths written (report first).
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


# ----------------------------------------------------------------------------------------------
# Tables
# ----------------------------------------------------------------------------------------------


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


def _summary_row(report: Mapping[str, Any]) -> dict[str, Any]:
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


# ----------------------------------------------------------------------------------------------
# Case grid
# ----------------------------------------------------------------------------------------------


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
        _check_choice("variants", v, VARIANTS)
    for c in contractions:
        _check_choice("contractions", c, CONTRACTIONS)
    for p in planes_deg:
        _check_real("planes_deg", p, -360.0, 360.0)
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
                    row = _summary_row(report)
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


# ----------------------------------------------------------------------------------------------
# Command line
# ----------------------------------------------------------------------------------------------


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
