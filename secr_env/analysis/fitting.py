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

Modules (each imports only those above it; this one re-exports their public names):

* :mod:`.backbone_plane`: :class:`PlaneFit`, :func:`fit_plane`, :func:`to_world` and the input
  checks shared by the fits;
* :mod:`.spiral_distance`: :func:`spiral_point_distance` (exact point-to-spiral distance);
* :mod:`.spiral_pole`: the pole search and outlier filter of the spiral fit;
* :mod:`.spiral_fit`: :class:`SpiralFit`, :func:`fit_log_spiral`;
* :mod:`.circle_fit`: :class:`CircleFit`, :func:`fit_circle`.
"""

from __future__ import annotations

from secr_env.analysis.backbone_plane import PlaneFit, fit_plane, to_world
from secr_env.analysis.circle_fit import CircleFit, fit_circle
from secr_env.analysis.spiral_distance import spiral_point_distance
from secr_env.analysis.spiral_fit import SpiralFit, fit_log_spiral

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
