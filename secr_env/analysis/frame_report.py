"""One frame of the validation report: the fitted curve, the closed-form predictions, the state.

Contract: :func:`build_frame` turns the settled state of one bending command
(:func:`~secr_env.analysis.sweep.settle`) into the JSON-ready ``frames[i]`` entry of
``report_schema.json``: lengths in mm where the key ends in ``_mm``, in m where it ends in ``_m``,
angles in rad, plane coordinates in the :class:`~secr_env.analysis.bending_plane.BendingPlane`.
:func:`mm` is the metres-to-millimetres conversion of every ``_mm`` field.

What a frame compares the simulated disk centres (the backbone points, base to tip) with:

* the embodied curve the design promises. SECR (k < 1): a logarithmic spiral
  (:func:`~secr_env.analysis.fitting.fit_log_spiral`), and the fitted ``b`` against the
  rolling-disk value ``ln(k) / psi`` for the mean measured rolling angle ``psi``. CCECR (k = 1):
  a circular arc, by least squares (``fit``) and by the paper's three-point construction (first,
  middle, last point; ``fit_three_point``);
* two closed-form predictions (:func:`secr_env.model.analytic.chain_centers`): ``analytic`` uses
  the measured in-plane rolling angle of every joint (and the measured contraction), so it checks
  the kinematics of the rigid-link surrogate: zero in the notch plane up to settling; between the
  notch planes it shows the Cardan twist of a k < 1 chain and, once notches close, the per-axis
  notch limits (a square in the two rolling angles), along which a closed joint slides out of the
  tendon plane towards the 45 deg diagonal. ``embodied`` uses the same mean angle ``psi`` at
  every joint, the paper's idealised embodied curve.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from secr_env.analysis.bending_plane import BendingPlane, distance_from_base, joint_rotations
from secr_env.analysis.fitting import CircleFit, SpiralFit, fit_circle, fit_log_spiral
from secr_env.model import analytic
from secr_env.model.params import RobotParams

__all__ = ["build_frame", "mm"]

_CURVE_SAMPLES = 120  # points of each fitted curve stored for the figures


def mm(x: Any) -> Any:
    """Lengths in m (scalar or array) as mm, as a float or nested lists of floats."""
    return (np.asarray(x, dtype=float) * 1e3).tolist()


def _prediction(
    frame: BendingPlane,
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
        "centers_plane_mm": mm(la),
        "deviation_mm": mm(dev),
        "mean_deviation_mm": float(dev.mean() * 1e3),
        "max_deviation_mm": float(dev.max() * 1e3),
    }


def _fit_dict(
    fit: SpiralFit | CircleFit, frame: BendingPlane, kind: str, method: str
) -> dict[str, Any]:
    curve = frame.to_plane(fit.sample(_CURVE_SAMPLES))[:, :2]
    out = {
        "kind": kind,
        "method": method,
        "a_m": None,
        "b": None,
        "radius_m": None,
        "center_m": np.asarray(fit.center, dtype=float).tolist(),
        "center_plane_mm": mm(frame.to_plane(np.asarray(fit.center)[None])[0, :2]),
        "plane_normal": np.asarray(fit.plane.normal, dtype=float).tolist(),
        "deviation_mm": mm(fit.deviation),
        "mean_deviation_mm": float(fit.mean_deviation * 1e3),
        "max_deviation_mm": float(fit.max_deviation * 1e3),
        "curve_plane_mm": mm(curve),
        "n_inliers": None,
    }
    if isinstance(fit, SpiralFit):
        out.update(a_m=float(fit.a), b=float(fit.b), n_inliers=int(fit.n_inliers))
    else:
        out.update(radius_m=float(fit.radius))
    return out


def build_frame(
    index: int,
    fraction: float,
    command: float,
    s: dict[str, Any],
    params: RobotParams,
    frame: BendingPlane,
    rest_bend: float,
) -> dict[str, Any]:
    """The report entry of frame ``index``.

    Args:
        index: frame number, from 0.
        fraction: bending command as a fraction of the servo travel beyond the slack.
        command: bending servo command, rad.
        s: settled state of :func:`~secr_env.analysis.sweep.settle`.
        params: the simulated robot.
        frame: its bending plane.
        rest_bend: bending tendon length before anything was pulled, m.

    Raises:
        RuntimeError: the backbone is straight, so no curve can be fitted.
    """
    radii = np.asarray(params.rolling_radii_m())
    centres = s["centres"]
    theta, theta_out, twist = joint_rotations(s["disk_rotations"], frame)
    psi = float(theta.mean())
    distances = np.asarray(params.center_distances_m()) - s["contraction"]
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
        "contraction_mm": mm(s["contraction"]),
        "centers_m": centres.tolist(),
        "centers_plane_mm": mm(frame.to_plane(centres)),
        "disk_angle_rad": disk_angle.tolist(),
        "distance_from_base_mm": mm(distance_from_base(centres, float(radii[0]))),
        "fit": fit,
        "fit_three_point": three,
        "b_analytic": b_analytic,
        "b_relative_error": b_err,
        "analytic": pred,
        "embodied": emb,
    }
