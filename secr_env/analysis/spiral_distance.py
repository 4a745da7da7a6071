"""Exact shortest distance from 2-D points to a logarithmic spiral.

Contract: :func:`spiral_point_distance` takes the spiral ``rho = a exp(b theta)`` (``a`` in m,
``b`` per rad) about a pole ``center_2d`` (m) and query points ``(M, 2)`` (m) in the same plane
frame, and returns the distances ``(M,)`` in m, to the whole curve or to the arc
``theta_range`` (rad). ``own_turn_distance`` is the fast local variant that the Nelder-Mead stage
of :func:`~secr_env.analysis.spiral_fit.fit_log_spiral` evaluates hundreds of times.

Every distance evaluation is done in a frame rotated so that the query point q lies on the
positive x axis at distance r from the pole, and the curve is written relative to one of its
crossings of the ray through q: s(u) = rho_ref * exp(b u) * (cos u, sin u).  This keeps the
angle argument small (no precision loss for spirals with many turns or tiny b) and avoids the
cancellation of the law-of-cosines form near the curve.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import minimize_scalar

from secr_env.analysis.backbone_plane import as_finite_float

__all__ = ["spiral_point_distance"]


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


def own_turn_distance(r: np.ndarray, rho: np.ndarray, b: float, iters: int = 3) -> np.ndarray:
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
    n_grid = max(65, int(math.ceil(64.0 * float(np.max(span)) / math.tau)) + 1)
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
    a_f = as_finite_float(a, "a")
    b_f = as_finite_float(b, "b")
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
        t0 = as_finite_float(theta_range[0], "theta_range[0]")
        t1 = as_finite_float(theta_range[1], "theta_range[1]")
        if t1 < t0:
            raise ValueError(f"theta_range must be increasing, got {theta_range!r}")
        mid = 0.5 * (t0 + t1)
        theta_ref = phi + math.tau * np.round((mid - phi) / math.tau)
        rho_ref = a_f * np.exp(b_f * theta_ref)
        d = _min_rel_distance(r, rho_ref, b_f, t0 - theta_ref, t1 - theta_ref)
        return d.reshape(out_shape)

    if b_f == 0.0:
        return np.abs(r - a_f).reshape(out_shape)
    d = np.zeros(r.shape)
    on_pole = r == 0.0  # the pole is a limit point of the curve: distance 0
    rr, pp = r[~on_pole], phi[~on_pole]
    t = (np.log(rr / a_f) - b_f * pp) / (math.tau * b_f)
    rho0 = rr * np.exp(-math.tau * b_f * (t - np.floor(t)))
    zeros = np.zeros_like(rr)
    d[~on_pole] = _min_rel_distance(rr, rho0, b_f, zeros, zeros + math.tau)
    return d.reshape(out_shape)
