"""Property tests of the closed forms (paper eqs. 1-19) against each other."""

import numpy as np
import pytest

from secr_env.model import analytic as an

CASES = [
    (0.87, np.radians(10.0)),
    (0.87, np.radians(40.0)),
    (0.6, np.radians(-25.0)),
    (0.95, np.radians(75.0)),
]


@pytest.mark.parametrize(("k", "psi"), CASES)
def test_iterated_centres_equal_closed_form(k, psi):
    r = an.geometric_radii(0.02, k, 12)
    c_iter = an.chain_centers(r, psi)
    s1 = an.first_step(0.02, k, psi)
    c_closed = an.closed_form_centers(0j, s1, k, psi, 12)
    np.testing.assert_allclose(c_iter, c_closed, atol=1e-15)


@pytest.mark.parametrize(("k", "psi"), CASES)
def test_polar_recurrence_about_limit_point(k, psi):
    r = an.geometric_radii(0.02, k, 12)
    c = an.chain_centers(r, psi)
    s1 = an.first_step(0.02, k, psi)
    z_inf = an.limit_point(0j, s1, k, psi)
    rho, theta = an.polar_about(c, z_inf)
    # eq. (9): rho_{n+1} = k rho_n, theta_{n+1} = theta_n + psi
    np.testing.assert_allclose(rho[1:] / rho[:-1], k, rtol=1e-12)
    np.testing.assert_allclose(np.diff(theta), psi, atol=1e-12)
    # eq. (11): rho = rho0 exp(b theta), b = ln k / psi
    sp = an.spiral_parameters(0j, s1, k, psi)
    assert sp["b"] == pytest.approx(np.log(k) / psi)
    np.testing.assert_allclose(rho, sp["rho0"] * np.exp(sp["b"] * theta), rtol=1e-12)


def test_centres_converge_to_limit_point():
    k, psi = 0.87, np.radians(30)
    r = an.geometric_radii(0.02, k, 400)
    c = an.chain_centers(r, psi)
    z_inf = an.limit_point(0j, an.first_step(0.02, k, psi), k, psi)
    assert np.linalg.norm(c[-1] - z_inf) < 1e-15 + 0.02 * 2 * k**399 / (1 - k)


@pytest.mark.parametrize("psi_deg", [5.0, 20.0, 45.0, 170.0])
def test_constant_curvature_centres_on_circle(psi_deg):
    psi = np.radians(psi_deg)
    r = np.full(10, 0.01)
    c = an.chain_centers(r, psi)
    p = an.circle_center(c[3], c[4], psi)
    dist = np.linalg.norm(c - p, axis=1)
    rc = an.circle_radius(0.02, psi)
    # eq. (17) and (19): every centre at R_c = d / (2 sin(psi/2)) from P
    np.testing.assert_allclose(dist, rc, rtol=1e-12)
    # eq. (15): C_{n+1} - P = R(psi) (C_n - P)
    rot = np.array([[np.cos(psi), np.sin(psi)], [-np.sin(psi), np.cos(psi)]])
    np.testing.assert_allclose((c[1:] - p), (c[:-1] - p) @ rot.T, atol=1e-15)


def test_singular_cases_raise():
    with pytest.raises(ValueError, match="psi"):
        an.circle_radius(0.02, 0.0)
    with pytest.raises(ValueError, match="psi"):
        an.circle_center((0, 0), (0, 1), 0.0)
    with pytest.raises(ValueError, match="k"):
        an.spiral_parameters(0j, 1 + 0j, 1.0, 0.3)
    with pytest.raises(ValueError, match="straight"):
        an.limit_point(0j, 1 + 0j, 1.0, 0.0)


def test_tendon_length_single_joint_chord_formula():
    # k = 1: L = d - 2 e sin(theta/2) exactly (straight segment between holes).
    r, e = np.full(2, 0.01), np.full(2, 0.012)
    for th in np.radians([0.0, 10.0, 25.0, 60.0]):
        assert an.tendon_length(r, e, th) == pytest.approx(
            0.02 - 2 * 0.012 * np.sin(th / 2), abs=1e-15
        )


def test_tendon_length_change_small_angle_moment_arm():
    # Small angles: the moment arm of joint j is 2 k e_j / (1 + k) (the holes sit at e_j and
    # k e_j), divided by the rest segment's length over d (the holes are not collinear).
    k, n = 0.87, 10
    r = an.geometric_radii(0.0215, k, n)
    e = an.geometric_radii(0.0176, k, n)
    d = an.center_distances(r)
    th = 1e-7
    dl = an.tendon_length_change(r, e, th)
    arm = 2 * k * e[:-1] / (1 + k) / np.sqrt(1 + (e[:-1] * (1 - k) / d) ** 2)
    assert dl == pytest.approx(-th * arm.sum(), rel=1e-5)
    # k = 1: the moment arm is exactly the offset.
    assert an.tendon_length_change(np.full(n, 0.01), np.full(n, 0.012), th) == pytest.approx(
        -th * 0.012 * (n - 1), rel=1e-6
    )


def test_tendon_azimuth_projects_offset():
    r, e = np.full(5, 0.01), np.full(5, 0.012)
    th = np.radians(20)
    full = an.tendon_length_change(r, e, th, azimuth=0.0)
    at_60 = an.tendon_length_change(r, e, th, azimuth=np.radians(60))
    across = an.tendon_length_change(r, e, th, azimuth=np.radians(90))
    assert at_60 == pytest.approx(0.5 * full, rel=1e-12)
    assert across == pytest.approx(0.0, abs=1e-15)
