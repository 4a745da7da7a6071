"""Pole search of the logarithmic-spiral fit: radius-weighted log regression, outlier filter.

Contract: :func:`locate_pole` takes validated backbone points ``(N, 3)`` (m) and their SVD plane
and returns the plane refitted on the inliers, the pole in its coordinates ``(2,)`` (m), the
inlier mask ``(N,)`` and the length scale (m) the search normalised by; :func:`polar` and
:func:`log_regression` also serve the Nelder-Mead stage. The objective, its starts and the
filter are described in the notes of :func:`~secr_env.analysis.spiral_fit.fit_log_spiral`, this
module's only user, hence no public names. Numpy and scipy only.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize

from secr_env.analysis.backbone_plane import (
    PlaneFit,
    circumcenter,
    fit_plane_masked,
    to_world,
)

__all__: list[str] = []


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
        th[out] = phi[out] + math.tau * np.round((ref - phi[out]) / math.tau)
    return th


def polar(p: np.ndarray, c: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    d = p - c
    r = np.hypot(d[:, 0], d[:, 1])
    th = _unwrap_masked(np.arctan2(d[:, 1], d[:, 0]), mask)
    return r, th


def log_regression(r: np.ndarray, th: np.ndarray) -> tuple[float, float, float]:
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


def locate_pole(
    pts: np.ndarray, plane: PlaneFit, sigma: float, n_refine: int
) -> tuple[PlaneFit, np.ndarray, np.ndarray, float]:
    """Pole of the spiral through ``pts`` (N, 3), m, with outlier filtering.

    ``plane`` is the SVD plane of all points (not collinear in it), ``sigma`` the outlier
    threshold in robust standard deviations and ``n_refine`` the number of filter rounds.
    Returns the plane refitted on the inliers (same orientation), the pole in its coordinates
    (2,), m, the inlier mask (N,) and the length scale of the normalised search, m.
    """
    p2 = plane.points_2d
    n = len(pts)
    # Work in coordinates normalised by the data extent so optimiser tolerances are scale-free.
    shift = p2.mean(axis=0)
    scale = float(np.hypot(*np.ptp(p2, axis=0)))
    pn = (p2 - shift) / scale

    mid = n // 2
    circ = circumcenter(pn[0], pn[mid], pn[-1])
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
        r, th = polar(pn, c, mask)
        alpha, slope, th_mean = log_regression(r[mask], th[mask])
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
        plane = fit_plane_masked(pts, plane.normal, mask)
        p2 = plane.points_2d
        pn = (p2 - shift) / scale
        c = _fit_center(
            pn[mask], [((c_world - plane.origin) @ plane.basis.T - shift) / scale], half_box
        )

    center_2d = c * scale + shift
    return plane, center_2d, mask, scale
