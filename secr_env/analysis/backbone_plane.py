"""Best-fit plane of backbone points, and the input checks shared by the curve fits.

Contract: backbone points are an ``(N, 3)`` float array in metres, ordered from base to tip.
:func:`fit_plane` returns a :class:`PlaneFit` whose in-plane frame ``(basis[0], basis[1])`` is
right-handed about ``normal``; :func:`to_world` maps ``(M, 2)`` plane coordinates (m) back to
``(M, 3)`` world points (m). The orientation conventions are those of
:mod:`secr_env.analysis.fitting`.

The underscored helpers are shared with the other fitting modules (:mod:`.spiral_distance`,
:mod:`.spiral_pole`, :mod:`.spiral_fit`, :mod:`.circle_fit`), which import this module and never
the reverse. Numpy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["PlaneFit", "fit_plane", "to_world"]

# Relative singular-value threshold below which points count as collinear / coincident.
_COLLINEAR_RTOL = 1e-9


# ----------------------------------------------------------------------------------------------
# Input validation and small 2-D geometry
# ----------------------------------------------------------------------------------------------


def as_points(points: ArrayLike, name: str, min_points: int, dim: int = 3) -> np.ndarray:
    """``points`` as a finite float array (N, ``dim``), N >= ``min_points``; ValueError
    naming ``name`` otherwise."""
    try:
        arr = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric array of shape (N, {dim})") from exc
    if arr.ndim != 2 or arr.shape[1] != dim:
        raise ValueError(f"{name} must have shape (N, {dim}), got {arr.shape}")
    if arr.shape[0] < min_points:
        raise ValueError(f"{name} must have at least {min_points} rows, got {arr.shape[0]}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains non-finite values")
    return arr


def as_finite_float(value: float, name: str) -> float:
    """``value`` as a finite float; ValueError naming ``name`` otherwise."""
    try:
        out = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a real number") from exc
    if not math.isfinite(out):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return out


def as_normal_hint(normal_hint: ArrayLike | None) -> np.ndarray | None:
    """A plane-normal hint as a finite non-zero vector (3,), or None."""
    if normal_hint is None:
        return None
    hint = np.asarray(normal_hint, dtype=float)
    if hint.shape != (3,) or not np.all(np.isfinite(hint)) or not np.any(hint):
        raise ValueError("normal_hint must be a finite non-zero vector of shape (3,)")
    return hint


def arc_length(points: np.ndarray) -> np.ndarray:
    """Cumulative polyline length at each of ``points`` (N, d), same unit, (N,)."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return np.concatenate(([0.0], np.cumsum(seg)))


def is_collinear_2d(p2: np.ndarray) -> bool:
    """Whether the 2-D points ``p2`` (N, 2) lie on one line (to round-off)."""
    s = np.linalg.svd(p2 - p2.mean(axis=0), compute_uv=False)
    return bool(s[0] == 0.0 or s[-1] <= _COLLINEAR_RTOL * s[0])


def circumcenter(p1: np.ndarray, p2: np.ndarray, p3: np.ndarray) -> np.ndarray | None:
    """Centre (2,) of the circle through three 2-D points; None if they are collinear."""
    ax, ay = p1
    bx, by = p2
    cx, cy = p3
    den = 2.0 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    scale = max(np.ptp([ax, bx, cx]), np.ptp([ay, by, cy])) ** 2
    if abs(den) <= _COLLINEAR_RTOL * scale:
        return None
    a2, b2, c2 = ax * ax + ay * ay, bx * bx + by * by, cx * cx + cy * cy
    ux = (a2 * (by - cy) + b2 * (cy - ay) + c2 * (ay - by)) / den
    uy = (a2 * (cx - bx) + b2 * (ax - cx) + c2 * (bx - ax)) / den
    return np.array([ux, uy])


# ----------------------------------------------------------------------------------------------
# Plane
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PlaneFit:
    """Best-fit (total least squares) plane of a point set.

    Attributes
    ----------
    origin : np.ndarray, shape (3,)
        Centroid of the points, m.
    normal : np.ndarray, shape (3,)
        Unit normal.
    basis : np.ndarray, shape (2, 3)
        Orthonormal in-plane axes (rows), with ``cross(basis[0], basis[1]) == normal``.
    points_2d : np.ndarray, shape (N, 2)
        Coordinates of the points projected onto the plane, m.
    out_of_plane : np.ndarray, shape (N,)
        Signed distance of each point to the plane along ``normal``, m.
    """

    origin: np.ndarray
    normal: np.ndarray
    basis: np.ndarray
    points_2d: np.ndarray
    out_of_plane: np.ndarray


def fit_plane(points: ArrayLike, *, normal_hint: ArrayLike | None = None) -> PlaneFit:
    """Fit the best plane through 3-D points by SVD and project the points onto it.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        Points in metres, ``N >= 3``, ordered from base to tip (the order only matters for the
        orientation conventions below).
    normal_hint : array_like, shape (3,), optional
        If given, the normal is flipped to point into the half-space of this vector.  Otherwise
        it is oriented so that the polyline through the points turns counter-clockwise on
        average seen from the tip of the normal (deterministic, and what makes spiral angles
        increase from base to tip).

    Returns
    -------
    PlaneFit
        ``basis[0]`` is the principal direction of the points, signed to point from the first
        towards the last point; ``basis[1] = normal x basis[0]``.

    Raises
    ------
    ValueError
        If ``points`` has the wrong shape, fewer than 3 rows, non-finite values, or all points
        coincide.  Collinear points are accepted (the normal is then arbitrary but
        deterministic); the curve fits reject them.
    """
    pts = as_points(points, "points", 3)
    return fit_plane_masked(pts, as_normal_hint(normal_hint), np.ones(len(pts), dtype=bool))


def fit_plane_masked(pts: np.ndarray, hint: np.ndarray | None, mask: np.ndarray) -> PlaneFit:
    """Plane through ``pts[mask]`` (validated input); all points are projected onto it."""
    used = pts[mask]
    origin = used.mean(axis=0)
    _, s, vt = np.linalg.svd(used - origin, full_matrices=False)
    scale = max(float(np.max(np.abs(used))), 1.0)
    if s[0] <= 1e-14 * scale * math.sqrt(len(used)):
        raise ValueError("points are all coincident; no plane can be fitted")
    e1 = vt[0].copy()
    normal = vt[2].copy()
    if np.dot(used[-1] - used[0], e1) < 0.0:
        e1 = -e1

    flip_score = 0.0
    if hint is not None:
        flip_score = float(np.dot(normal, hint))
    if flip_score == 0.0:
        steps = np.diff(used, axis=0)
        flip_score = float(np.dot(np.cross(steps[:-1], steps[1:]).sum(axis=0), normal))
    if flip_score == 0.0:
        # Straight data: no turning sense to follow, so fall back to a fixed sign convention.
        flip_score = float(normal[np.argmax(np.abs(normal))])
    if flip_score < 0.0:
        normal = -normal
    e2 = np.cross(normal, e1)
    basis = np.vstack((e1, e2))
    centred = pts - origin
    return PlaneFit(
        origin=origin,
        normal=normal,
        basis=basis,
        points_2d=centred @ basis.T,
        out_of_plane=centred @ normal,
    )


def to_world(plane: PlaneFit, points_2d: ArrayLike) -> np.ndarray:
    """Map plane coordinates back to 3-D world coordinates.

    Parameters
    ----------
    plane : PlaneFit
        The plane whose frame ``points_2d`` is expressed in.
    points_2d : array_like, shape (M, 2) or (2,)
        In-plane coordinates, m.

    Returns
    -------
    np.ndarray, shape (M, 3) or (3,)
        World coordinates, m.
    """
    p2 = np.asarray(points_2d, dtype=float)
    if p2.shape[-1:] != (2,) or p2.ndim > 2:
        raise ValueError(f"points_2d must have shape (M, 2) or (2,), got {p2.shape}")
    return plane.origin + p2 @ plane.basis


def mirrored_plane(plane: PlaneFit) -> PlaneFit:
    """Same plane viewed from the other side (flips the sense of rotation of 2-D angles)."""
    basis = plane.basis.copy()
    basis[1] = -basis[1]
    p2 = plane.points_2d.copy()
    p2[:, 1] = -p2[:, 1]
    return PlaneFit(plane.origin, -plane.normal, basis, p2, -plane.out_of_plane)
