"""Backbone shape fitting: best plane, logarithmic spiral and circular arc.

This reproduces the shape validation of the paper (section IV, "Design validation using SOFA
framework"): the backbone points of the robot (an ``(N, 3)`` array in metres, ordered from base to
tip) are reduced to 2-D by an SVD plane fit, then

* the spiral robot (SECR) is compared with a logarithmic spiral ``rho = a * exp(b * theta)`` about
  an unknown pole (:func:`fit_log_spiral`), and
* the constant-curvature robot (CCECR) with a circular arc (:func:`fit_circle`).

The deviation of each point is its shortest distance to the fitted curve, in 3-D (the out-of-plane
part of the point is included), reported per point together with the arc length from the base.

Conventions
-----------
* All lengths are in metres, angles in radians.
* Plane coordinates ``(x, y)`` are taken along ``PlaneFit.basis[0]`` and ``PlaneFit.basis[1]``;
  ``basis[0] x basis[1] == normal``, so a positive polar angle turns counter-clockwise seen from
  the tip of the normal.
* Unless a ``normal_hint`` is given, the plane normal is oriented so that the backbone turns
  counter-clockwise from base to tip.  For spirals this makes ``theta`` increase from base to tip,
  so ``b < 0`` means the radius shrinks towards the tip and, for a rolling-disk chain with ratio
  ``k`` and joint angle ``psi``, ``b == ln(k) / |psi|``.  Pass ``normal_hint`` (e.g. the bending
  plane normal of the robot) to get signed ``psi`` instead: ``b == ln(k) / psi``.
* The polar angle of a spiral is unwrapped along the point order and anchored so that the first
  point's angle lies in ``[-pi, pi)``; ``a`` refers to that branch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import least_squares, minimize, minimize_scalar

__all__ = [
    "CircleFit",
    "PlaneFit",
    "SpiralFit",
    "fit_circle",
    "fit_log_spiral",
    "fit_plane",
    "spiral_point_distance",
    "to_world",
]

_TWO_PI = 2.0 * math.pi
# Relative singular-value threshold below which points count as collinear / coincident.
_COLLINEAR_RTOL = 1e-9


# ----------------------------------------------------------------------------------------------
# Input validation
# ----------------------------------------------------------------------------------------------


def _as_points(points: ArrayLike, name: str, min_points: int, dim: int = 3) -> np.ndarray:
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


def _as_finite_float(value: float, name: str) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a real number") from exc
    if not math.isfinite(out):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return out


def _as_normal_hint(normal_hint: ArrayLike | None) -> np.ndarray | None:
    if normal_hint is None:
        return None
    hint = np.asarray(normal_hint, dtype=float)
    if hint.shape != (3,) or not np.all(np.isfinite(hint)) or not np.any(hint):
        raise ValueError("normal_hint must be a finite non-zero vector of shape (3,)")
    return hint


def _arc_length(points: np.ndarray) -> np.ndarray:
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return np.concatenate(([0.0], np.cumsum(seg)))


def _is_collinear_2d(p2: np.ndarray) -> bool:
    s = np.linalg.svd(p2 - p2.mean(axis=0), compute_uv=False)
    return bool(s[0] == 0.0 or s[-1] <= _COLLINEAR_RTOL * s[0])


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
    pts = _as_points(points, "points", 3)
    return _fit_plane(pts, _as_normal_hint(normal_hint), np.ones(len(pts), dtype=bool))


def _fit_plane(pts: np.ndarray, hint: np.ndarray | None, mask: np.ndarray) -> PlaneFit:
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


def _mirrored(plane: PlaneFit) -> PlaneFit:
    """Same plane viewed from the other side (flips the sense of rotation of 2-D angles)."""
    basis = plane.basis.copy()
    basis[1] = -basis[1]
    p2 = plane.points_2d.copy()
    p2[:, 1] = -p2[:, 1]
    return PlaneFit(plane.origin, -plane.normal, basis, p2, -plane.out_of_plane)


# ----------------------------------------------------------------------------------------------
# Distance from points to a logarithmic spiral
# ----------------------------------------------------------------------------------------------
#
# Every distance evaluation is done in a frame rotated so that the query point q lies on the
# positive x axis at distance r from the pole, and the curve is written relative to one of its
# crossings of the ray through q: s(u) = rho_ref * exp(b u) * (cos u, sin u).  This keeps the
# angle argument small (no precision loss for spirals with many turns or tiny b) and avoids the
# cancellation of the law-of-cosines form near the curve.


def _rel_distance(r: np.ndarray, rho: np.ndarray, b: float, u: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore", invalid="ignore"):
        e = rho * np.exp(b * u)
        d = np.hypot(e * np.cos(u) - r, e * np.sin(u))
    return np.where(np.isnan(d), np.inf, d)


def _newton_foot(
    r: np.ndarray,
    rho: np.ndarray,
    b: float,
    u: np.ndarray,
    lo: np.ndarray | float = -np.inf,
    hi: np.ndarray | float = np.inf,
    iters: int = 8,
) -> tuple[np.ndarray, np.ndarray]:
    """Safeguarded Newton iterations on 0.5*|s(u) - q|^2; returns (u, distance)."""
    u = np.array(u, dtype=float, copy=True)
    d = _rel_distance(r, rho, b, u)
    b2m1 = b * b - 1.0
    for _ in range(iters):
        with np.errstate(over="ignore", invalid="ignore"):
            e = rho * np.exp(b * u)
            cu, su = np.cos(u), np.sin(u)
            dx, dy = e * cu - r, e * su
            s1x, s1y = e * (b * cu - su), e * (b * su + cu)
            s2x, s2y = e * (b2m1 * cu - 2.0 * b * su), e * (b2m1 * su + 2.0 * b * cu)
            g = dx * s1x + dy * s1y
            h = s1x * s1x + s1y * s1y + dx * s2x + dy * s2y
            step = np.where(h > 0.0, -g / h, 0.0)
        step = np.clip(np.nan_to_num(step, nan=0.0, posinf=0.0, neginf=0.0), -0.5, 0.5)
        u_new = np.clip(u + step, lo, hi)
        d_new = _rel_distance(r, rho, b, u_new)
        better = d_new <= d
        u = np.where(better, u_new, u)
        d = np.where(better, d_new, d)
    return u, d


def _own_turn_distance(r: np.ndarray, rho: np.ndarray, b: float, iters: int = 3) -> np.ndarray:
    """Distance of each point to the spiral near its own crossing of the point's ray.

    A lean, branch-free variant of :func:`_newton_foot` for the Nelder-Mead objective, which is
    evaluated hundreds of times.  The start is the foot point of the linearised curve,
    ``u0 = b (r - rho) / (rho (1 + b^2))``, from which Newton converges in a couple of steps for
    any point reasonably close to the curve.
    """
    u = np.clip(b * (r - rho) / (rho * (1.0 + b * b)), -1.0, 1.0)
    b2m1 = b * b - 1.0
    for _ in range(iters):
        e = rho * np.exp(b * u)
        cu, su = np.cos(u), np.sin(u)
        dx, dy = e * cu - r, e * su
        s1x, s1y = e * (b * cu - su), e * (b * su + cu)
        g = dx * s1x + dy * s1y
        jj = s1x * s1x + s1y * s1y
        h = jj + e * (dx * (b2m1 * cu - 2.0 * b * su) + dy * (b2m1 * su + 2.0 * b * cu))
        # Gauss-Newton curvature |s'|^2 > 0 is the fallback where the full Hessian is not positive.
        u = np.clip(u - g / np.where(h > 0.0, h, jj), -1.0, 1.0)
    e = rho * np.exp(b * u)
    return np.hypot(e * np.cos(u) - r, e * np.sin(u))


def _scalar_distance(u: float, r: np.ndarray, rho: np.ndarray, b: float) -> float:
    return float(_rel_distance(r, rho, b, np.array([u]))[0])


def _min_rel_distance(
    r: np.ndarray, rho: np.ndarray, b: float, u_lo: np.ndarray, u_hi: np.ndarray
) -> np.ndarray:
    """Global minimum over u in [u_lo, u_hi] of |s(u) - q|, per point.

    A dense grid finds every basin (at least 64 samples per turn), the basins that could hold
    the minimum are refined with a bounded Brent search, and a Newton polish takes the foot point
    to machine precision (Brent's tolerance alone would leave ~1e-9 m errors for points lying on
    the curve, where the distance is V-shaped in u).
    """
    m = r.shape[0]
    if m == 0:
        return np.empty(0)
    span = u_hi - u_lo
    n_grid = max(65, int(math.ceil(64.0 * float(np.max(span)) / _TWO_PI)) + 1)
    grid = u_lo[:, None] + span[:, None] * np.linspace(0.0, 1.0, n_grid)
    dist = _rel_distance(r[:, None], rho[:, None], b, grid)
    padded = np.pad(dist, ((0, 0), (1, 1)), constant_values=np.inf)
    is_min = (dist <= padded[:, :-2]) & (dist <= padded[:, 2:])
    spacing = span / (n_grid - 1)
    out = np.empty(m)
    for i in range(m):
        cand = np.flatnonzero(is_min[i])
        d_best = float(dist[i].min())
        # d(u) is Lipschitz with constant max|s'| = max rho exp(b u) sqrt(1 + b^2), so within a
        # grid cell it can dip below a sample by at most max|s'| * spacing: basins sampled
        # higher than that above the best sample cannot hold the minimum.
        log_speed = math.log(max(rho[i], 1e-300)) + min(max(b * u_lo[i], b * u_hi[i]), 700.0)
        margin = math.exp(log_speed) * math.sqrt(1.0 + b * b) * float(spacing[i])
        cand = cand[dist[i, cand] <= d_best + margin]
        cand = cand[np.argsort(dist[i, cand])][:4]
        best = d_best
        r_i, rho_i = np.array([r[i]]), np.array([rho[i]])
        lo, hi = float(u_lo[i]), float(u_hi[i])
        for j in cand:
            a_lo, a_hi = grid[i, max(j - 1, 0)], grid[i, min(j + 1, n_grid - 1)]
            uu, dd = float(grid[i, j]), float(dist[i, j])
            if a_hi > a_lo:
                res = minimize_scalar(
                    _scalar_distance,
                    bounds=(a_lo, a_hi),
                    args=(r_i, rho_i, b),
                    method="bounded",
                    options={"xatol": 1e-9 * max(1.0, abs(a_hi))},
                )
                if res.fun < dd:
                    uu, dd = float(res.x), float(res.fun)
            _, d_pol = _newton_foot(r_i, rho_i, b, np.array([uu]), lo, hi)
            best = min(best, dd, float(d_pol[0]))
        out[i] = best
    return out


def spiral_point_distance(
    a: float,
    b: float,
    center_2d: ArrayLike,
    points_2d: ArrayLike,
    *,
    theta_range: tuple[float, float] | None = None,
) -> np.ndarray:
    """Exact shortest distance from 2-D points to the logarithmic spiral ``rho = a exp(b theta)``.

    Parameters
    ----------
    a : float
        Spiral scale, m (``a > 0``).
    b : float
        Spiral growth rate per radian (any sign; ``b == 0`` is a circle of radius ``a``).
    center_2d : array_like, shape (2,)
        Pole of the spiral in the same 2-D frame as ``points_2d``, m.
    points_2d : array_like, shape (M, 2) or (2,)
        Query points, m.
    theta_range : (float, float), optional
        Restrict the curve to polar angles ``theta_range[0] <= theta <= theta_range[1]`` (in the
        gauge in which ``a`` is defined).  By default the whole curve, all of its infinitely
        many turns, is used.

    Returns
    -------
    np.ndarray, shape (M,) or ()
        Distances, m.

    Notes
    -----
    For the whole curve, the ray from the pole through a point crosses the spiral at radii
    ``r * exp(2 pi b (n - t))``; the nearest curve point must lie on the single turn between the
    two crossings that bracket the point (its distance is bounded by both radial gaps), so that
    one turn is searched globally (grid, then bounded Brent, then Newton polish).  With a
    restricted range every turn inside the range is searched the same way, and the end points
    are candidates too.

    As ``b -> 0`` the turns of the whole curve crowd together (radial spacing ``2 pi |b| r``),
    so any point is close to some turn; use ``theta_range`` to measure against a finite arc.
    """
    a_f = _as_finite_float(a, "a")
    b_f = _as_finite_float(b, "b")
    if a_f <= 0.0:
        raise ValueError(f"a must be positive, got {a!r}")
    c = np.asarray(center_2d, dtype=float)
    if c.shape != (2,) or not np.all(np.isfinite(c)):
        raise ValueError(f"center_2d must be a finite array of shape (2,), got shape {c.shape}")
    p = np.asarray(points_2d, dtype=float)
    if p.ndim not in (1, 2) or p.shape[-1] != 2:
        raise ValueError(f"points_2d must have shape (M, 2) or (2,), got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError("points_2d contains non-finite values")
    out_shape = p.shape[:-1]
    q = p.reshape(-1, 2) - c
    r = np.hypot(q[:, 0], q[:, 1])
    phi = np.arctan2(q[:, 1], q[:, 0])

    if theta_range is not None:
        t0 = _as_finite_float(theta_range[0], "theta_range[0]")
        t1 = _as_finite_float(theta_range[1], "theta_range[1]")
        if t1 < t0:
            raise ValueError(f"theta_range must be increasing, got {theta_range!r}")
        mid = 0.5 * (t0 + t1)
        theta_ref = phi + _TWO_PI * np.round((mid - phi) / _TWO_PI)
        rho_ref = a_f * np.exp(b_f * theta_ref)
        d = _min_rel_distance(r, rho_ref, b_f, t0 - theta_ref, t1 - theta_ref)
        return d.reshape(out_shape)

    if b_f == 0.0:
        return np.abs(r - a_f).reshape(out_shape)
    d = np.zeros(r.shape)
    on_pole = r == 0.0  # the pole is a limit point of the curve: distance 0
    rr, pp = r[~on_pole], phi[~on_pole]
    t = (np.log(rr / a_f) - b_f * pp) / (_TWO_PI * b_f)
    rho0 = rr * np.exp(-_TWO_PI * b_f * (t - np.floor(t)))
    zeros = np.zeros_like(rr)
    d[~on_pole] = _min_rel_distance(rr, rho0, b_f, zeros, zeros + _TWO_PI)
    return d.reshape(out_shape)


# ----------------------------------------------------------------------------------------------
# Logarithmic spiral fit
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SpiralFit:
    """Result of :func:`fit_log_spiral`.

    Attributes
    ----------
    a : float
        Scale of ``rho = a * exp(b * theta)``, m (for the angle branch of ``theta``).
    b : float
        Growth rate per radian (dimensionless).
    center_2d : np.ndarray, shape (2,)
        Pole in plane coordinates, m.
    center : np.ndarray, shape (3,)
        Pole in world coordinates, m.
    theta : np.ndarray, shape (N,)
        Polar angle of each point about the pole, unwrapped along the point order, rad.
    deviation : np.ndarray, shape (N,)
        Shortest 3-D distance of each point to the fitted arc (in-plane distance combined with
        the out-of-plane offset), m.
    mean_deviation, max_deviation : float
        Mean and maximum of ``deviation``, m.
    arc_length : np.ndarray, shape (N,)
        Distance from the base along the polyline of the points, m.
    plane : PlaneFit
        Plane the fit lives in.
    n_inliers : int
        Number of points kept by the outlier filter and used for the fit.
    inliers : np.ndarray, shape (N,), bool
        Mask of those points.
    """

    a: float
    b: float
    center_2d: np.ndarray
    center: np.ndarray
    theta: np.ndarray
    deviation: np.ndarray
    mean_deviation: float
    max_deviation: float
    arc_length: np.ndarray
    plane: PlaneFit
    n_inliers: int
    inliers: np.ndarray

    def radius(self, theta: ArrayLike) -> np.ndarray:
        """Spiral radius ``a * exp(b * theta)`` at polar angle(s) ``theta`` (rad), m."""
        return self.a * np.exp(self.b * np.asarray(theta, dtype=float))

    def sample(self, n: int = 200, extend: float = 0.0) -> np.ndarray:
        """Points of the fitted spiral, for plotting.

        Parameters
        ----------
        n : int
            Number of samples (``>= 2``).
        extend : float
            Extend the angle range beyond both the base and the tip by this fraction of the
            fitted range (``>= 0``).

        Returns
        -------
        np.ndarray, shape (n, 3)
            World coordinates from the base end to the tip end, m.
        """
        if int(n) != n or n < 2:
            raise ValueError(f"n must be an integer >= 2, got {n!r}")
        ext = _as_finite_float(extend, "extend")
        if ext < 0.0:
            raise ValueError(f"extend must be >= 0, got {extend!r}")
        span = self.theta[-1] - self.theta[0]
        th = np.linspace(self.theta[0] - ext * span, self.theta[-1] + ext * span, int(n))
        rho = self.radius(th)
        p2 = self.center_2d + np.column_stack((rho * np.cos(th), rho * np.sin(th)))
        return to_world(self.plane, p2)


def _log_objective(c: np.ndarray, p: np.ndarray) -> tuple[float, np.ndarray]:
    """Radius-weighted log-residual objective for the pole, and its gradient.

    For a candidate pole the points are put in polar form (angle unwrapped along the point
    order) and ``ln(rho)`` is regressed on ``theta`` by least squares with weights ``rho**2``;
    the objective is the weighted residual sum of squares over N.  Each weighted log residual
    ``rho * (ln(rho) - fit)`` is, to first order, the radial misfit in length units: with
    unweighted log residuals the objective would shrink like 1/distance as the pole moves away
    (rewarding a pole at the edge of the box), and points near the pole would dominate the fit
    because the same positional noise gives them a 1/rho larger log residual.

    The gradient uses variable projection: the derivatives of the regression coefficients drop
    out because the weighted residuals are orthogonal to [1, theta].
    """
    d = p - c
    rho2 = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    y = 0.5 * np.log(rho2)
    th = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    w = rho2 / rho2.sum()
    thc = th - w @ th
    yc = y - w @ y
    sxx = float(w @ (thc * thc))
    slope = float(w @ (thc * yc)) / sxx if sxx > 1e-300 else 0.0
    e = yc - slope * thc
    n = len(p)
    f = float(rho2 @ (e * e)) / n
    # d ln(rho)/dc = -d/rho^2 ;  d theta/dc = (d_y, -d_x)/rho^2 ;  d rho^2/dc = -2 d
    dy_dc = -d / rho2[:, None]
    dth_dc = np.column_stack((d[:, 1], -d[:, 0])) / rho2[:, None]
    grad = ((e * e) @ (-2.0 * d) + 2.0 * (rho2 * e) @ (dy_dc - slope * dth_dc)) / n
    if not (math.isfinite(f) and np.all(np.isfinite(grad))):
        return 1e300, np.zeros(2)
    return f, grad


def _circumcenter(p1: np.ndarray, p2: np.ndarray, p3: np.ndarray) -> np.ndarray | None:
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


def _similarity_center(p: np.ndarray) -> np.ndarray | None:
    """Fixed point of the best spiral similarity mapping each point onto the next.

    Samples of a rolling-disk chain satisfy z[n+1] - c = k exp(i psi) (z[n] - c) exactly, so this
    least-squares fixed point is the pole itself for such data and a good start otherwise.
    """
    z = p[:, 0] + 1j * p[:, 1]
    design = np.column_stack((z[:-1], np.ones(len(z) - 1)))
    (alpha, beta), *_ = np.linalg.lstsq(design, z[1:], rcond=None)
    if abs(1.0 - alpha) < 1e-9:
        return None
    c = beta / (1.0 - alpha)
    return np.array([c.real, c.imag])


def _fit_center(p: np.ndarray, starts: list[np.ndarray], half_box: float) -> np.ndarray:
    bounds = [(-half_box, half_box)] * 2
    best_x, best_f = None, math.inf
    for x0 in starts:
        x0 = np.clip(x0, -0.999 * half_box, 0.999 * half_box)
        res = minimize(
            _log_objective,
            x0,
            args=(p,),
            jac=True,
            method="L-BFGS-B",
            bounds=bounds,
            options={"maxiter": 1000, "ftol": 1e-16, "gtol": 1e-13},
        )
        if res.fun < best_f:
            best_x, best_f = res.x, float(res.fun)
        if best_f < 1e-24:
            break  # an exact fit (misfit ~1e-12 of the extent) cannot be beaten by other starts
    assert best_x is not None
    return np.asarray(best_x, dtype=float)


def _unwrap_masked(phi: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Unwrap angles along the inliers; give each outlier the branch nearest its neighbours."""
    idx = np.flatnonzero(mask)
    th = np.empty_like(phi)
    th[idx] = np.unwrap(phi[idx])
    out = np.flatnonzero(~mask)
    if out.size:
        ref = np.interp(out, idx, th[idx])
        th[out] = phi[out] + _TWO_PI * np.round((ref - phi[out]) / _TWO_PI)
    return th


def _polar(p: np.ndarray, c: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    d = p - c
    r = np.hypot(d[:, 0], d[:, 1])
    th = _unwrap_masked(np.arctan2(d[:, 1], d[:, 0]), mask)
    return r, th


def _log_regression(r: np.ndarray, th: np.ndarray) -> tuple[float, float, float]:
    """Weighted (``r**2``) fit ln(r) = alpha + b (th - th_mean); returns (alpha, b, th_mean).

    Same weighting as :func:`_log_objective`, so it reproduces the regression at the optimum.
    """
    r2 = np.maximum(r * r, 1e-300)
    w = r2 / r2.sum()
    y = 0.5 * np.log(r2)
    th_mean = float(w @ th)
    y_mean = float(w @ y)
    thc = th - th_mean
    sxx = float(w @ (thc * thc))
    slope = float(w @ (thc * (y - y_mean))) / sxx if sxx > 1e-300 else 0.0
    return y_mean, slope, th_mean


def fit_log_spiral(
    points: ArrayLike,
    *,
    max_iter: int = 5000,
    outlier_sigma: float = 3.0,
    n_refine: int = 3,
    normal_hint: ArrayLike | None = None,
) -> SpiralFit:
    """Fit a logarithmic spiral ``rho = a * exp(b * theta)`` with unknown pole to backbone points.

    Follows the paper's recipe: SVD plane fit and projection; pole by bounded L-BFGS-B on
    logarithmic residuals, refined by outlier filtering; then ``(a, b)`` by Nelder-Mead with the
    pole fixed.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        Backbone points in metres, ordered from base to tip, ``N >= 4``.  Consecutive points
        should be less than half a turn apart about the pole (true for any rolling-disk chain),
        since the polar angle is unwrapped along the point order.
    max_iter : int
        Iteration limit of the Nelder-Mead stage (the paper uses 5000).
    outlier_sigma : float
        Points whose radius-scaled log residual (radial misfit) is more than ``outlier_sigma``
        robust standard deviations (1.4826 * MAD) from the median are excluded from the fit.
        They are still reported in ``deviation``.
    n_refine : int
        Maximum number of outlier-filtering / pole-refitting rounds (0 disables filtering).  The
        filter never keeps fewer than ``max(4, ceil(N / 2))`` points.
    normal_hint : array_like, shape (3,), optional
        Orientation of the plane normal; see :func:`fit_plane`.  Without it the normal is chosen
        so that ``theta`` increases from base to tip, making ``b < 0`` a spiral that tightens
        towards the tip.

    Returns
    -------
    SpiralFit

    Raises
    ------
    ValueError
        On malformed ``points`` (shape, fewer than 4 points, non-finite, collinear) or invalid
        options.

    Notes
    -----
    Pole search.  For a candidate pole ``c`` the points are put in polar form, the angle is
    unwrapped along the point order and ``ln(rho)`` is regressed on ``theta``; the objective is
    the residual sum of squares of these logarithmic residuals, weighted by ``rho**2`` so that
    each term is a radial misfit in length units (see ``_log_objective`` for why).  L-BFGS-B
    (analytic gradient) is run inside a box centred on the data whose half-width is three times
    the larger of the data extent and the radius of the circle through the first, middle and
    last points (capped at 100 extents), from several starts: the fixed point of the best spiral
    similarity between consecutive points (exact for rolling-disk samples), that circle's
    centre, the data median (the paper's initialisation) and the centroid.  The best result
    wins.

    Outlier filtering.  Residuals are judged against a robust noise scale estimated once from
    all points; after each round the SVD plane and then the pole are refitted on the inliers.

    Nelder-Mead stage.  With the pole fixed, ``(a, b)`` minimise the mean squared perpendicular
    distance of the inliers to the spiral, each point measured to its own turn (Newton foot
    point), starting from the log-regression estimate.

    Deviation.  Measured to the fitted arc, i.e. the curve restricted to the data's angle range
    extended by one mean angular step at each end, searching every turn inside it.  Using the
    whole infinite curve instead would make near-circular fits (``b ~ 0``, whose turns crowd
    together) look artificially good.
    """
    pts = _as_points(points, "points", 4)
    if int(max_iter) != max_iter or max_iter < 1:
        raise ValueError(f"max_iter must be a positive integer, got {max_iter!r}")
    sigma = _as_finite_float(outlier_sigma, "outlier_sigma")
    if sigma <= 0.0:
        raise ValueError(f"outlier_sigma must be positive, got {outlier_sigma!r}")
    if int(n_refine) != n_refine or n_refine < 0:
        raise ValueError(f"n_refine must be a non-negative integer, got {n_refine!r}")
    hint = _as_normal_hint(normal_hint)

    plane = _fit_plane(pts, hint, np.ones(len(pts), dtype=bool))
    p2 = plane.points_2d
    if _is_collinear_2d(p2):
        raise ValueError("points are collinear; a spiral needs a curved backbone")
    n = len(pts)

    # Work in coordinates normalised by the data extent so optimiser tolerances are scale-free.
    shift = p2.mean(axis=0)
    scale = float(np.hypot(*np.ptp(p2, axis=0)))
    pn = (p2 - shift) / scale

    mid = n // 2
    circ = _circumcenter(pn[0], pn[mid], pn[-1])
    r3 = float(np.linalg.norm(pn[0] - circ)) if circ is not None else math.inf
    half_box = 3.0 * max(1.0, min(r3, 100.0))
    # Most informative start first, so that exact data can stop the multi-start early.
    starts = [
        start
        for start in (_similarity_center(pn), circ, np.median(pn, axis=0), np.zeros(2))
        if start is not None and np.all(np.isfinite(start))
    ]

    mask = np.ones(n, dtype=bool)
    c = _fit_center(pn, starts, half_box)
    n_keep_min = max(4, math.ceil(n / 2))
    robust_std = math.nan
    for _ in range(int(n_refine)):
        r, th = _polar(pn, c, mask)
        alpha, slope, th_mean = _log_regression(r[mask], th[mask])
        # Radius-scaled log residuals: radial misfits in length units, as in the objective.
        res = r * (np.log(np.maximum(r, 1e-300)) - (alpha + slope * (th - th_mean)))
        dev = np.abs(res - np.median(res[mask]))
        if math.isnan(robust_std):
            if n <= 4:
                break
            # The noise scale is estimated once, from all points: re-estimating it from the
            # survivors shrinks it each round and clips ordinary Gaussian points in a cascade.
            # sqrt(n / (n - 4)) undoes the shrinkage of residuals by the 4 fitted parameters;
            # the floor stops noiseless data (residuals ~1e-13) from being filtered at random.
            robust_std = 1.4826 * float(np.median(dev)) * math.sqrt(n / (n - 4))
            robust_std = max(robust_std, 1e-9)
        new_mask = dev <= sigma * robust_std
        if new_mask.sum() < n_keep_min:
            new_mask = np.zeros(n, dtype=bool)
            new_mask[np.argsort(dev, kind="stable")[:n_keep_min]] = True
        if np.array_equal(new_mask, mask):
            break
        mask = new_mask
        # An outlier also tilts the SVD plane (and so distorts every projected point), so the
        # plane is refitted on the inliers too, keeping its orientation.
        c_world = to_world(plane, c * scale + shift)
        plane = _fit_plane(pts, plane.normal, mask)
        p2 = plane.points_2d
        pn = (p2 - shift) / scale
        c = _fit_center(
            pn[mask], [((c_world - plane.origin) @ plane.basis.T - shift) / scale], half_box
        )

    center_2d = c * scale + shift
    r, th = _polar(p2, center_2d, mask)
    if hint is None and th[-1] < th[0]:
        plane = _mirrored(plane)
        p2 = plane.points_2d
        center_2d = center_2d * np.array([1.0, -1.0])
        r, th = _polar(p2, center_2d, mask)
    th = th - _TWO_PI * math.floor((th[0] + math.pi) / _TWO_PI)

    # Nelder-Mead on (alpha, b), ln(rho) = alpha + b (theta - theta_mean): centring theta
    # decorrelates the two parameters, which the simplex method appreciates.
    r_in = r[mask] / scale
    th_in = th[mask]
    alpha0, b0, th_mean = _log_regression(r_in, th_in)

    def objective(x: np.ndarray) -> float:
        rho = np.exp(x[0] + x[1] * (th_in - th_mean))
        d = _own_turn_distance(r_in, rho, float(x[1]))
        return float(np.mean(d * d))

    x0 = np.array([alpha0, b0])
    f0 = objective(x0)
    simplex = np.array([x0, x0 + [1e-3, 0.0], x0 + [0.0, 1e-3 * max(1.0, abs(b0))]])
    nm = minimize(
        objective,
        x0,
        method="Nelder-Mead",
        options={
            "maxiter": int(max_iter),
            "xatol": 1e-10,
            # Relative to the starting misfit, which an absolute tolerance could not be for both
            # noisy and noiseless data; the floor (a misfit of 1e-11 of the data extent) ends
            # noiseless fits once the parameters are resolved to ~1e-11.
            "fatol": max(1e-12 * f0, 1e-22),
            "initial_simplex": simplex,
        },
    )
    x = nm.x if nm.fun <= f0 else x0
    b = float(x[1])
    a = float(math.exp(x[0] - b * th_mean) * scale)

    step = abs(th[-1] - th[0]) / (n - 1)
    in_plane = spiral_point_distance(
        a, b, center_2d, p2, theta_range=(float(th.min()) - step, float(th.max()) + step)
    )
    deviation = np.hypot(in_plane, plane.out_of_plane)
    return SpiralFit(
        a=a,
        b=b,
        center_2d=center_2d,
        center=to_world(plane, center_2d),
        theta=th,
        deviation=deviation,
        mean_deviation=float(deviation.mean()),
        max_deviation=float(deviation.max()),
        arc_length=_arc_length(pts),
        plane=plane,
        n_inliers=int(mask.sum()),
        inliers=mask,
    )


# ----------------------------------------------------------------------------------------------
# Circle fit
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CircleFit:
    """Result of :func:`fit_circle`.

    Attributes
    ----------
    center : np.ndarray, shape (3,)
        Circle centre in world coordinates, m.
    center_2d : np.ndarray, shape (2,)
        Circle centre in plane coordinates, m.
    radius : float
        Radius, m.
    deviation : np.ndarray, shape (N,)
        Shortest 3-D distance of each point to the circle (in-plane radial misfit combined with
        the out-of-plane offset), m.
    mean_deviation, max_deviation : float
        Mean and maximum of ``deviation``, m.
    arc_length : np.ndarray, shape (N,)
        Distance from the base along the polyline of the points, m.
    plane : PlaneFit
        Plane the circle lies in.
    method : str
        ``"three_point"`` or ``"least_squares"``.
    theta : np.ndarray, shape (N,)
        Polar angle of each point about the centre, unwrapped along the point order, rad.
    """

    center: np.ndarray
    center_2d: np.ndarray
    radius: float
    deviation: np.ndarray
    mean_deviation: float
    max_deviation: float
    arc_length: np.ndarray
    plane: PlaneFit
    method: str
    theta: np.ndarray

    def sample(self, n: int = 200) -> np.ndarray:
        """Points of the fitted arc from the first to the last data point (not the full circle).

        Parameters
        ----------
        n : int
            Number of samples (``>= 2``).

        Returns
        -------
        np.ndarray, shape (n, 3)
            World coordinates, m.
        """
        if int(n) != n or n < 2:
            raise ValueError(f"n must be an integer >= 2, got {n!r}")
        th = np.linspace(self.theta[0], self.theta[-1], int(n))
        p2 = self.center_2d + self.radius * np.column_stack((np.cos(th), np.sin(th)))
        return to_world(self.plane, p2)


def fit_circle(
    points: ArrayLike,
    *,
    method: Literal["three_point", "least_squares"] = "least_squares",
    normal_hint: ArrayLike | None = None,
) -> CircleFit:
    """Fit a circular arc to backbone points (constant-curvature robot).

    The points are first projected onto their SVD best-fit plane, as in the paper.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        Backbone points in metres, ordered from base to tip, ``N >= 3``.
    method : {"least_squares", "three_point"}
        ``"least_squares"`` (default) minimises the sum of squared geometric distances of all
        points (algebraic Kasa fit refined by Levenberg-Marquardt); it uses every point and is
        far less sensitive to noise than a three-point construction, hence the default.
        ``"three_point"`` passes the circle through the first, middle (index ``N // 2``) and
        last projected points, which reproduces the paper's procedure.
    normal_hint : array_like, shape (3,), optional
        Orientation of the plane normal; see :func:`fit_plane`.

    Returns
    -------
    CircleFit

    Raises
    ------
    ValueError
        On malformed ``points`` (shape, fewer than 3 points, non-finite), collinear points
        (for ``"three_point"``: collinear first/middle/last points), or an unknown ``method``.
    """
    if method not in ("three_point", "least_squares"):
        raise ValueError(f"method must be 'three_point' or 'least_squares', got {method!r}")
    pts = _as_points(points, "points", 3)
    plane = fit_plane(pts, normal_hint=normal_hint)
    p2 = plane.points_2d
    if _is_collinear_2d(p2):
        raise ValueError("points are collinear; no circle can be fitted")
    n = len(pts)

    if method == "three_point":
        c = _circumcenter(p2[0], p2[n // 2], p2[-1])
        if c is None:
            raise ValueError("points: first, middle and last points are collinear")
        radius = float(np.linalg.norm(p2[0] - c))
    else:
        shift = p2.mean(axis=0)
        scale = float(np.hypot(*np.ptp(p2, axis=0)))
        q = (p2 - shift) / scale
        design = np.column_stack((2.0 * q, np.ones(n)))
        (cx, cy, k), *_ = np.linalg.lstsq(design, np.einsum("ij,ij->i", q, q), rcond=None)
        r0 = math.sqrt(max(k + cx * cx + cy * cy, 1e-300))

        def residuals(x: np.ndarray) -> np.ndarray:
            return np.hypot(q[:, 0] - x[0], q[:, 1] - x[1]) - x[2]

        sol = least_squares(
            residuals, np.array([cx, cy, r0]), method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15
        )
        c = sol.x[:2] * scale + shift
        radius = float(abs(sol.x[2]) * scale)

    d = p2 - c
    theta = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    in_plane = np.abs(np.hypot(d[:, 0], d[:, 1]) - radius)
    deviation = np.hypot(in_plane, plane.out_of_plane)
    return CircleFit(
        center=to_world(plane, c),
        center_2d=c,
        radius=radius,
        deviation=deviation,
        mean_deviation=float(deviation.mean()),
        max_deviation=float(deviation.max()),
        arc_length=_arc_length(pts),
        plane=plane,
        method=method,
        theta=theta,
    )
