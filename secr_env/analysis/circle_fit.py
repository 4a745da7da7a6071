"""Circular-arc fit of backbone points (the CCECR's embodied curve, paper section IV).

Contract: :func:`fit_circle` takes backbone points ``(N, 3)`` in metres, base to tip, and returns
a :class:`CircleFit`: centre (m), radius (m) and the 3-D deviation of every point (m), by least
squares (default) or by the paper's first/middle/last-point construction. Numpy and scipy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import least_squares

from secr_env.analysis.backbone_plane import (
    PlaneFit,
    arc_length,
    as_points,
    circumcenter,
    fit_plane,
    is_collinear_2d,
    to_world,
)

__all__ = ["CircleFit", "fit_circle"]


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
    pts = as_points(points, "points", 3)
    plane = fit_plane(pts, normal_hint=normal_hint)
    p2 = plane.points_2d
    if is_collinear_2d(p2):
        raise ValueError("points are collinear; no circle can be fitted")
    n = len(pts)

    if method == "three_point":
        c = circumcenter(p2[0], p2[n // 2], p2[-1])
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
        arc_length=arc_length(pts),
        plane=plane,
        method=method,
        theta=theta,
    )
