"""Logarithmic-spiral fit of backbone points (the SECR's embodied curve, paper section IV).

Contract: :func:`fit_log_spiral` takes backbone points ``(N, 3)`` in metres, base to tip, and
returns a :class:`SpiralFit`: ``rho = a exp(b theta)`` (``a`` in m, ``b`` per rad) about a pole,
in the SVD plane of the points, with the 3-D deviation of every point (m). The angle and sign
conventions are those of :mod:`secr_env.analysis.fitting`. Numpy and scipy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import minimize

from secr_env.analysis.backbone_plane import (
    PlaneFit,
    arc_length,
    as_finite_float,
    as_normal_hint,
    as_points,
    fit_plane_masked,
    is_collinear_2d,
    mirrored_plane,
    to_world,
)
from secr_env.analysis.spiral_distance import own_turn_distance, spiral_point_distance
from secr_env.analysis.spiral_pole import locate_pole, log_regression, polar

__all__ = ["SpiralFit", "fit_log_spiral"]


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
        ext = as_finite_float(extend, "extend")
        if ext < 0.0:
            raise ValueError(f"extend must be >= 0, got {extend!r}")
        span = self.theta[-1] - self.theta[0]
        th = np.linspace(self.theta[0] - ext * span, self.theta[-1] + ext * span, int(n))
        rho = self.radius(th)
        p2 = self.center_2d + np.column_stack((rho * np.cos(th), rho * np.sin(th)))
        return to_world(self.plane, p2)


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
    unwrapped along the point order and ``ln(rho)`` is regressed on ``theta``; the objective is the
    residual sum of squares of these logarithmic residuals, weighted by ``rho**2`` so that each term
    is a radial misfit in length units (see ``_log_objective`` in
    :mod:`~secr_env.analysis.spiral_pole` for why).  L-BFGS-B (analytic gradient) is run inside a
    box centred on the data whose half-width is three times the larger of the data extent and the
    radius of the circle through the first, middle and last points (capped at 100 extents), from
    several starts: the fixed point of the best spiral similarity between consecutive points (exact
    for rolling-disk samples), that circle's centre, the data median (the paper's initialisation)
    and the centroid.  The best result wins.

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
    pts = as_points(points, "points", 4)
    if int(max_iter) != max_iter or max_iter < 1:
        raise ValueError(f"max_iter must be a positive integer, got {max_iter!r}")
    sigma = as_finite_float(outlier_sigma, "outlier_sigma")
    if sigma <= 0.0:
        raise ValueError(f"outlier_sigma must be positive, got {outlier_sigma!r}")
    if int(n_refine) != n_refine or n_refine < 0:
        raise ValueError(f"n_refine must be a non-negative integer, got {n_refine!r}")
    hint = as_normal_hint(normal_hint)

    plane = fit_plane_masked(pts, hint, np.ones(len(pts), dtype=bool))
    p2 = plane.points_2d
    if is_collinear_2d(p2):
        raise ValueError("points are collinear; a spiral needs a curved backbone")
    n = len(pts)

    plane, center_2d, mask, scale = locate_pole(pts, plane, sigma, int(n_refine))
    p2 = plane.points_2d
    # Orient theta base -> tip unless the caller fixed the normal.
    r, th = polar(p2, center_2d, mask)
    if hint is None and th[-1] < th[0]:
        plane = mirrored_plane(plane)
        p2 = plane.points_2d
        center_2d = center_2d * np.array([1.0, -1.0])
        r, th = polar(p2, center_2d, mask)
    th = th - math.tau * math.floor((th[0] + math.pi) / math.tau)

    # Nelder-Mead on (alpha, b), ln(rho) = alpha + b (theta - theta_mean): centring theta
    # decorrelates the two parameters, which the simplex method appreciates.
    r_in = r[mask] / scale
    th_in = th[mask]
    alpha0, b0, th_mean = log_regression(r_in, th_in)

    def objective(x: np.ndarray) -> float:
        rho = np.exp(x[0] + x[1] * (th_in - th_mean))
        d = own_turn_distance(r_in, rho, float(x[1]))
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
        arc_length=arc_length(pts),
        plane=plane,
        n_inliers=int(mask.sum()),
        inliers=mask,
    )
