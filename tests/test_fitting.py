"""Tests for secr_env.analysis.fitting (plane, log-spiral and circle fits)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from secr_env.analysis.fitting import (
    CircleFit,
    PlaneFit,
    SpiralFit,
    fit_circle,
    fit_log_spiral,
    fit_plane,
    spiral_point_distance,
    to_world,
)

NOISE = 1e-4  # 0.1 mm


def _embed(p2: np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Put planar points into a random 3-D plane; returns (points, rotation, translation)."""
    rot = Rotation.random(random_state=seed).as_matrix()
    shift = np.random.default_rng(seed).normal(scale=0.1, size=3)
    pts = np.column_stack((p2, np.zeros(len(p2)))) @ rot.T + shift
    return pts, rot, shift


def _chain(
    n: int,
    k: float,
    psi_deg: float,
    *,
    rho1: float = 0.08,
    theta1: float = 0.3,
    center: tuple[float, float] = (0.01, -0.02),
    seed: int = 0,
    noise: float = 0.0,
) -> dict:
    """Joint points of a rolling-disk chain: rho_n = rho1 k^(n-1), theta_n = theta1 + (n-1) psi."""
    psi = math.radians(psi_deg)
    i = np.arange(n)
    rho = rho1 * k**i
    theta = theta1 + i * psi
    p2 = np.asarray(center) + np.column_stack((rho * np.cos(theta), rho * np.sin(theta)))
    pts, rot, shift = _embed(p2, seed)
    if noise:
        pts = pts + np.random.default_rng(seed + 1000).normal(scale=noise, size=pts.shape)
    return {
        "points": pts,
        "center": np.array([center[0], center[1], 0.0]) @ rot.T + shift,
        "normal": rot[:, 2],
        "b": math.log(k) / psi,
        "rho": rho,
        "psi": psi,
    }


def _arc(radius: float, span_deg: float, n: int, seed: int, noise: float = 0.0) -> dict:
    theta = np.radians(np.linspace(-40.0, -40.0 + span_deg, n))
    center = np.array([0.02, 0.01])
    p2 = center + radius * np.column_stack((np.cos(theta), np.sin(theta)))
    pts, rot, shift = _embed(p2, seed)
    if noise:
        pts = pts + np.random.default_rng(seed + 2000).normal(scale=noise, size=pts.shape)
    return {"points": pts, "center": np.r_[center, 0.0] @ rot.T + shift, "normal": rot[:, 2]}


# ----------------------------------------------------------------------------------------------
# Plane
# ----------------------------------------------------------------------------------------------


def test_fit_plane_recovers_plane_and_round_trips() -> None:
    rng = np.random.default_rng(3)
    pts, rot, _ = _embed(rng.uniform(-0.05, 0.05, size=(12, 2)), seed=4)
    plane = fit_plane(pts)
    assert isinstance(plane, PlaneFit)
    assert abs(abs(plane.normal @ rot[:, 2]) - 1.0) < 1e-12
    np.testing.assert_allclose(plane.basis @ plane.basis.T, np.eye(2), atol=1e-12)
    np.testing.assert_allclose(np.cross(plane.basis[0], plane.basis[1]), plane.normal, atol=1e-12)
    np.testing.assert_allclose(plane.out_of_plane, 0.0, atol=1e-12)
    np.testing.assert_allclose(to_world(plane, plane.points_2d), pts, atol=1e-12)
    np.testing.assert_allclose(plane.origin, pts.mean(axis=0), atol=1e-15)


def test_fit_plane_normal_hint_and_out_of_plane_sign() -> None:
    pts, rot, _ = _embed(np.random.default_rng(0).uniform(-0.05, 0.05, size=(8, 2)), seed=1)
    pts[2] += 0.001 * rot[:, 2]
    for sign in (1.0, -1.0):
        plane = fit_plane(pts, normal_hint=sign * rot[:, 2])
        assert plane.normal @ rot[:, 2] * sign > 0.99
        # The lifted point sits on the hint's side of the plane.
        assert plane.out_of_plane[2] * sign > 5e-4


# ----------------------------------------------------------------------------------------------
# Log spiral: noiseless rolling-disk samples
# ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("n", "k", "psi_deg"),
    [(10, 0.87, 10.0), (10, 0.87, 25.0), (10, 0.87, 40.0), (10, 0.87, -25.0), (20, 0.87, 20.0)],
)
def test_spiral_noiseless_recovers_parameters(n: int, k: float, psi_deg: float) -> None:
    case = _chain(n, k, psi_deg, seed=n + abs(int(psi_deg)))
    fit = fit_log_spiral(case["points"], normal_hint=case["normal"])
    assert isinstance(fit, SpiralFit)
    # The physical relation of a rolling-disk chain.
    assert fit.b == pytest.approx(math.log(k) / math.radians(psi_deg), rel=1e-4)
    assert fit.b == pytest.approx(case["b"], rel=1e-4)
    assert np.linalg.norm(fit.center - case["center"]) < 1e-6
    assert fit.mean_deviation < 1e-7
    assert fit.max_deviation < 1e-7
    assert fit.n_inliers == n
    # a is tied to the branch of theta: the model radius must reproduce each joint's radius.
    np.testing.assert_allclose(fit.radius(fit.theta), case["rho"], rtol=1e-6)
    np.testing.assert_allclose(np.diff(fit.theta), case["psi"], atol=1e-6)
    assert -math.pi <= fit.theta[0] < math.pi


def test_spiral_more_than_one_turn() -> None:
    case = _chain(20, 0.87, 25.0, seed=11)  # 475 degrees of turning
    fit = fit_log_spiral(case["points"], normal_hint=case["normal"])
    assert fit.theta[-1] - fit.theta[0] > 2 * math.pi
    assert fit.b == pytest.approx(case["b"], rel=1e-4)
    assert np.linalg.norm(fit.center - case["center"]) < 1e-6
    assert fit.mean_deviation < 1e-7


def test_spiral_orientation_convention_without_hint() -> None:
    # Wound clockwise in its own frame; without a hint the fit views it from the side that makes
    # theta increase base -> tip, so b = ln(k)/|psi| < 0 (tightening towards the tip).
    case = _chain(10, 0.87, -25.0, seed=5)
    fit = fit_log_spiral(case["points"])
    assert np.all(np.diff(fit.theta) > 0)
    assert fit.b == pytest.approx(math.log(0.87) / math.radians(25.0), rel=1e-4)
    assert fit.plane.normal @ case["normal"] < -0.99
    assert np.linalg.norm(fit.center - case["center"]) < 1e-6


def test_spiral_sample_and_arc_length() -> None:
    case = _chain(10, 0.87, 25.0, seed=2)
    fit = fit_log_spiral(case["points"])
    curve = fit.sample(50)
    assert curve.shape == (50, 3)
    np.testing.assert_allclose(curve[0], case["points"][0], atol=1e-9)
    np.testing.assert_allclose(curve[-1], case["points"][-1], atol=1e-9)
    longer = fit.sample(50, extend=0.1)
    assert np.linalg.norm(longer[0] - case["points"][0]) > 1e-3
    steps = np.linalg.norm(np.diff(case["points"], axis=0), axis=1)
    np.testing.assert_allclose(fit.arc_length, np.r_[0.0, np.cumsum(steps)], atol=1e-15)


# ----------------------------------------------------------------------------------------------
# Log spiral: noise and outliers
# ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("n", "psi_deg", "b_rtol"),
    [
        (10, 40.0, 0.01),
        (20, 20.0, 0.01),
        # 10 joints over 225 degrees: the 4-parameter fit is less well conditioned and the
        # scatter of b itself is ~0.7 % rms for 0.1 mm noise (1.6 % worst of 30 seeds).
        (10, 25.0, 0.03),
    ],
)
def test_spiral_with_noise(n: int, psi_deg: float, b_rtol: float) -> None:
    for seed in range(2):
        case = _chain(n, 0.87, psi_deg, seed=seed, noise=NOISE)
        fit = fit_log_spiral(case["points"], normal_hint=case["normal"])
        assert fit.b == pytest.approx(case["b"], rel=b_rtol)
        assert fit.mean_deviation < 3 * NOISE
        assert np.linalg.norm(fit.center - case["center"]) < 20 * NOISE


def test_spiral_outlier_is_filtered() -> None:
    case = _chain(15, 0.87, 25.0, seed=3, noise=0.5 * NOISE)
    pts = case["points"].copy()
    pts[7] += np.array([0.004, 0.003, 0.0])  # 5 mm, partly out of the plane
    fit = fit_log_spiral(pts, normal_hint=case["normal"])
    unfiltered = fit_log_spiral(pts, normal_hint=case["normal"], n_refine=0)
    assert not fit.inliers[7]
    assert fit.n_inliers == 14 and unfiltered.n_inliers == 15
    assert fit.b == pytest.approx(case["b"], rel=0.005)
    # The plane is refitted without the outlier, so the other points fit to the noise level.
    others = np.arange(15) != 7
    assert fit.deviation[others].mean() < 1.5 * 0.5 * NOISE
    assert unfiltered.deviation[others].mean() > 3 * 0.5 * NOISE
    assert np.linalg.norm(fit.center - case["center"]) < 1e-4
    # The outlier is still reported, with its large deviation.
    assert fit.deviation[7] > 3e-3


# ----------------------------------------------------------------------------------------------
# Wrong model / special cases
# ----------------------------------------------------------------------------------------------


def test_spiral_fit_to_sine_wave_deviates() -> None:
    x = np.linspace(0.0, 0.2, 20)
    pts, _, _ = _embed(np.column_stack((x, 0.02 * np.sin(2 * np.pi * x / 0.13))), seed=7)
    assert fit_log_spiral(pts).mean_deviation > 5e-3


def test_spiral_fit_to_kinked_line_deviates() -> None:
    s = np.linspace(0.0, 0.1, 6)
    leg2 = np.column_stack((0.1 + s[1:] * math.cos(0.5), s[1:] * math.sin(0.5)))
    pts, _, _ = _embed(np.vstack((np.column_stack((s, 0 * s)), leg2)), seed=8)
    assert fit_log_spiral(pts).mean_deviation > 1e-3


def test_circle_fit_to_spiral_deviates() -> None:
    case = _chain(10, 0.8, 25.0, seed=3)
    assert fit_circle(case["points"]).mean_deviation > 2e-3
    assert fit_circle(case["points"], method="three_point").max_deviation > 2e-3
    assert fit_log_spiral(case["points"]).mean_deviation < 1e-7


@pytest.mark.parametrize("span_deg", [90.0, 200.0])
def test_spiral_fit_to_circle_gives_zero_b(span_deg: float) -> None:
    case = _arc(0.07, span_deg, 12, seed=5)
    fit = fit_log_spiral(case["points"])
    assert abs(fit.b) < 1e-6
    assert fit.a == pytest.approx(0.07, rel=1e-6)
    assert np.linalg.norm(fit.center - case["center"]) < 1e-7
    assert fit.mean_deviation < 1e-7


# ----------------------------------------------------------------------------------------------
# Circle
# ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["least_squares", "three_point"])
@pytest.mark.parametrize("span_deg", [90.0, 200.0])
def test_circle_noiseless_exact(method: str, span_deg: float) -> None:
    case = _arc(0.1, span_deg, 15, seed=int(span_deg))
    fit = fit_circle(case["points"], method=method)  # type: ignore[arg-type]
    assert isinstance(fit, CircleFit) and fit.method == method
    assert abs(fit.radius - 0.1) < 1e-9
    assert np.linalg.norm(fit.center - case["center"]) < 1e-9
    assert fit.max_deviation < 1e-9
    assert fit.theta[-1] - fit.theta[0] == pytest.approx(math.radians(span_deg))


@pytest.mark.parametrize("span_deg", [90.0, 200.0])
def test_circle_with_noise(span_deg: float) -> None:
    for seed in range(3):
        case = _arc(0.1, span_deg, 20, seed=seed, noise=NOISE)
        fit = fit_circle(case["points"])
        assert fit.radius == pytest.approx(0.1, rel=0.005)
        assert fit.mean_deviation < 3 * NOISE
        # The least-squares fit leaves no more misfit than the circle through three points.
        three = fit_circle(case["points"], method="three_point")
        assert np.sum(fit.deviation**2) <= np.sum(three.deviation**2) + 1e-15


def test_circle_sample_is_the_data_arc() -> None:
    case = _arc(0.1, 200.0, 15, seed=9)
    fit = fit_circle(case["points"])
    arc = fit.sample(101)
    assert arc.shape == (101, 3)
    np.testing.assert_allclose(arc[0], case["points"][0], atol=1e-9)
    np.testing.assert_allclose(arc[-1], case["points"][-1], atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(arc - fit.center, axis=1), 0.1, atol=1e-9)
    # The middle sample lies on the data side (the arc through the points, not its complement).
    assert np.min(np.linalg.norm(case["points"] - arc[50], axis=1)) < 0.02


# ----------------------------------------------------------------------------------------------
# spiral_point_distance
# ----------------------------------------------------------------------------------------------


def _spiral_xy(a: float, b: float, theta: np.ndarray) -> np.ndarray:
    rho = a * np.exp(b * theta)
    return np.column_stack((rho * np.cos(theta), rho * np.sin(theta)))


def test_spiral_point_distance_normal_offset() -> None:
    a, b, offset = 0.01, 0.15, 1e-3
    center = np.array([0.003, -0.002])
    theta = np.linspace(0.5, 6 * math.pi, 40)  # three turns: the nearest turn matters
    tangent = np.column_stack(
        (b * np.cos(theta) - np.sin(theta), b * np.sin(theta) + np.cos(theta))
    ) / math.hypot(1.0, b)
    normal = np.column_stack((-tangent[:, 1], tangent[:, 0]))
    on_curve = center + _spiral_xy(a, b, theta)
    for side in (1.0, -1.0):
        d = spiral_point_distance(a, b, center, on_curve + side * offset * normal)
        np.testing.assert_allclose(d, offset, rtol=1e-9)
    np.testing.assert_allclose(spiral_point_distance(a, b, center, on_curve), 0.0, atol=1e-13)


def test_spiral_point_distance_matches_brute_force() -> None:
    a, b = 0.01, -0.2
    center = np.array([0.0, 0.0])
    rng = np.random.default_rng(0)
    pts = rng.uniform(-0.06, 0.06, size=(15, 2))
    # Dense polyline over every turn that can matter for these points (|r| <= 0.085).
    theta = np.linspace(-12.0, 40.0, 300_001)
    curve = _spiral_xy(a, b, theta)
    brute = np.array([np.min(np.linalg.norm(curve - p, axis=1)) for p in pts])
    exact = spiral_point_distance(a, b, center, pts)
    assert np.all(exact <= brute + 1e-12)
    np.testing.assert_allclose(exact, brute, atol=2e-6)
    # Restricted to a finite arc the answer changes, and again matches brute force.
    window = (0.0, 2.0 * math.pi)
    sub = (theta >= window[0]) & (theta <= window[1])
    brute_w = np.array([np.min(np.linalg.norm(curve[sub] - p, axis=1)) for p in pts])
    exact_w = spiral_point_distance(a, b, center, pts, theta_range=window)
    assert np.all(exact_w <= brute_w + 1e-12)
    np.testing.assert_allclose(exact_w, brute_w, atol=2e-6)
    assert np.any(exact_w > exact + 1e-3)


def test_spiral_point_distance_circle_case() -> None:
    pts = np.array([[0.05, 0.0], [0.0, 0.2], [-0.1, -0.1]])
    expected = np.abs(np.linalg.norm(pts, axis=1) - 0.1)
    np.testing.assert_allclose(spiral_point_distance(0.1, 0.0, [0.0, 0.0], pts), expected)
    assert spiral_point_distance(0.1, 0.2, [0.0, 0.0], [0.3, 0.4]).shape == ()


# ----------------------------------------------------------------------------------------------
# Input validation
# ----------------------------------------------------------------------------------------------


def _line(n: int) -> np.ndarray:
    return np.outer(np.linspace(0.0, 0.1, n), [1.0, 2.0, 3.0])


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: fit_log_spiral(_chain(3, 0.87, 20.0)["points"]), "points"),
        (lambda: fit_log_spiral(np.zeros((10, 2))), "points"),
        (lambda: fit_log_spiral(np.full((10, 3), np.nan)), "points"),
        (lambda: fit_log_spiral(_line(10)), "collinear"),
        (lambda: fit_log_spiral(_chain(10, 0.87, 20.0)["points"], max_iter=0), "max_iter"),
        (lambda: fit_log_spiral(_chain(10, 0.87, 20.0)["points"], outlier_sigma=-1), "sigma"),
        (lambda: fit_log_spiral(_chain(10, 0.87, 20.0)["points"], n_refine=-1), "n_refine"),
        (lambda: fit_circle(np.zeros((2, 3))), "points"),
        (lambda: fit_circle([[0, 0, 0], [1, 0, 0], [np.inf, 0, 0]]), "points"),
        (lambda: fit_circle(_line(6)), "collinear"),
        (lambda: fit_circle(_arc(0.1, 90, 5, 0)["points"], method="spline"), "method"),
        (lambda: fit_plane(np.ones((5, 3))), "coincident"),
        (lambda: fit_plane(_arc(0.1, 90, 5, 0)["points"], normal_hint=[0, 0, 0]), "normal_hint"),
        (lambda: spiral_point_distance(-1.0, 0.1, [0, 0], [[1, 1]]), "a must"),
        (lambda: spiral_point_distance(1.0, np.nan, [0, 0], [[1, 1]]), "b must"),
        (lambda: spiral_point_distance(1.0, 0.1, [0, 0, 0], [[1, 1]]), "center_2d"),
        (lambda: spiral_point_distance(1.0, 0.1, [0, 0], [[1, 1, 1]]), "points_2d"),
    ],
)
def test_bad_input_raises(call, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()


def test_three_point_rejects_collinear_first_middle_last() -> None:
    # An S-curve whose first, middle and last points are collinear.
    x = np.linspace(-1.0, 1.0, 9)
    pts, _, _ = _embed(0.05 * np.column_stack((x, np.sin(np.pi * x))), seed=0)
    with pytest.raises(ValueError, match="collinear"):
        fit_circle(pts, method="three_point")
    assert fit_circle(pts).mean_deviation > 1e-3


def test_fitting_reexports_every_public_name_from_its_home_module():
    import importlib

    from secr_env.analysis import fitting

    for name in fitting.__all__:
        obj = getattr(fitting, name)
        home = importlib.import_module(obj.__module__)
        assert home.__name__ != fitting.__name__, name
        assert getattr(home, name) is obj and name in home.__all__, name
