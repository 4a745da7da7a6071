"""The generated MJCF: structure, names, determinism and physics against the closed forms."""

import math
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from secr_env.model import analytic as an
from secr_env.model import build_model, build_robot_spec, preset, to_xml
from secr_env.model import names as nm

GOLDEN = Path(__file__).parent / "golden"


def _robot_counts(p):
    nj = p.n_joints
    axes = 2 if p.rolling_axes == "two" else 1
    slides = nj if p.contraction_joints else 0
    return {
        "hinges": 2 * axes * nj,
        "slides": slides,
        "eq": axes * nj,
        "bodies": 1 + p.n_disks + nj,
    }


@pytest.mark.parametrize("variant", ["secr", "ccecr", "ccecr_full", "secr_planar"])
@pytest.mark.parametrize(
    "overrides", [{}, {"rolling_axes": "one"}, {"n_disks": 6}, {"contraction_joints": False}]
)
def test_element_counts_follow_from_parameters(variant, overrides):
    p = preset(variant, **overrides)
    m = build_model(p, scene=False)
    c = _robot_counts(p)
    assert np.sum(m.jnt_type == mujoco.mjtJoint.mjJNT_HINGE) == c["hinges"]
    assert np.sum(m.jnt_type == mujoco.mjtJoint.mjJNT_SLIDE) == c["slides"]
    assert m.neq == c["eq"]
    assert m.nbody == 1 + c["bodies"]  # + world
    assert m.ntendon == 3 and m.nu == 6  # two poles per servo
    assert m.nv == c["hinges"] + c["slides"]
    # Contraction tendons end at the half-length disk or at the tip.
    end = p.contraction_end_disk()
    n_sites = [m.tendon_num[m.tendon(t).id] for t in nm.TENDONS]
    assert n_sites == [p.n_disks, end + 1, end + 1]


@pytest.mark.parametrize("variant", ["secr", "ccecr"])
def test_every_element_is_named_and_angles_are_radian(variant):
    m = build_model(preset(variant))
    kinds = {
        mujoco.mjtObj.mjOBJ_BODY: m.nbody,
        mujoco.mjtObj.mjOBJ_JOINT: m.njnt,
        mujoco.mjtObj.mjOBJ_GEOM: m.ngeom,
        mujoco.mjtObj.mjOBJ_SITE: m.nsite,
        mujoco.mjtObj.mjOBJ_TENDON: m.ntendon,
        mujoco.mjtObj.mjOBJ_ACTUATOR: m.nu,
        mujoco.mjtObj.mjOBJ_CAMERA: m.ncam,
        mujoco.mjtObj.mjOBJ_EQUALITY: m.neq,
        mujoco.mjtObj.mjOBJ_SENSOR: m.nsensor,
        mujoco.mjtObj.mjOBJ_LIGHT: m.nlight,
    }
    for kind, count in kinds.items():
        start = 1 if kind == mujoco.mjtObj.mjOBJ_BODY else 0  # the world body
        for i in range(start, count):
            assert mujoco.mj_id2name(m, kind, i), f"unnamed {kind.name} {i}"
    assert set(nm.CAMERAS) <= {m.camera(i).name for i in range(m.ncam)}
    assert '<compiler angle="radian"/>' in to_xml(preset(variant))


@pytest.mark.parametrize("variant", ["secr", "ccecr"])
def test_same_parameters_give_byte_identical_xml_across_processes(variant):
    code = (
        "from secr_env.model import preset, to_xml; import sys; "
        f"sys.stdout.write(to_xml(preset('{variant}')))"
    )
    other = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=Path(__file__).parents[1],
    ).stdout
    assert other == to_xml(preset(variant))


@pytest.mark.parametrize("variant", ["secr", "ccecr"])
def test_golden_xml(variant):
    golden = GOLDEN / f"{variant}_scene.xml"
    header, _, body = golden.read_text().partition("\n")
    version = header.removeprefix("<!-- mujoco ").removesuffix(" -->")
    if version != mujoco.__version__:
        pytest.skip(f"golden file written with mujoco {version}, running {mujoco.__version__}")
    assert to_xml(preset(variant)) == body, (
        "generated MJCF changed; if intended, regenerate with `python tests/golden/regenerate.py`"
    )


def _hinge_angles_for_direction(w):
    # Hinge angles (about x then y) that point the line of centres along unit vector w.
    b = np.arcsin(np.clip(w[0], -1, 1))
    a = np.arctan2(-w[1], w[2])
    return a, b


def _set_planar_bend(sim, theta, plane_deg):
    """Equal rolling angles theta in the bending plane at plane_deg from the x notch plane."""
    phi = np.radians(plane_deg)
    u = np.array([-np.sin(phi), np.cos(phi), 0.0])
    q = sim.data.qpos
    for j in range(sim.params.n_joints):
        rho = sim.idx.radius_ratio[j]
        alpha = theta / (1 + rho)
        w = Rotation.from_rotvec(u * alpha).apply([0, 0, 1.0])
        a, b = _hinge_angles_for_direction(w)
        if sim.params.rolling_axes == "two":
            ax, ay = sim.idx.hinge_a_qpos[j]
            bx, by = sim.idx.hinge_b_qpos[j]
            q[ax], q[ay], q[bx], q[by] = a, b, rho * a, rho * b
        else:
            q[sim.idx.hinge_a_qpos[j, 0]] = alpha
            q[sim.idx.hinge_b_qpos[j, 0]] = rho * alpha
    mujoco.mj_forward(sim.model, sim.data)


def _analytic_3d(p, theta, plane_deg):
    r = p.rolling_radii_m()
    c = an.chain_centers(r, theta, base_center=(0.0, r[0]))
    phi = np.radians(plane_deg)
    return np.stack([c[:, 0] * np.cos(phi), c[:, 0] * np.sin(phi), c[:, 1]], axis=1)


@pytest.mark.parametrize("variant", ["secr", "ccecr", "secr_planar", "ccecr_planar"])
@pytest.mark.parametrize("theta_deg", [-20.0, 5.0, 25.0, 45.0])
@pytest.mark.parametrize("axes", ["two", "one"])
def test_forward_kinematics_in_notch_plane_equals_analytic(variant, theta_deg, axes, make_sim):
    if variant.endswith("_planar") and axes == "two":
        pytest.skip("the fast model has one rolling axis")
    sim = make_sim(variant, rolling_axes=axes)
    theta = np.radians(theta_deg)
    sim.idx.set_rolling_angles(sim.data, np.full(sim.params.n_joints, theta))
    mujoco.mj_forward(sim.model, sim.data)
    got = sim.idx.disk_centers(sim.data)
    # 1e-6 m: the bound; the construction is exact, so this only absorbs round-off.
    np.testing.assert_allclose(got, _analytic_3d(sim.params, theta, 0.0), atol=1e-6)


@pytest.mark.parametrize("theta_deg", [10.0, 30.0, 45.0])
def test_forward_kinematics_at_45_degrees_k1_is_exact(theta_deg, make_sim):
    # With the palindromic hinge order (x, y | y, x) a k = 1 chain bends in any plane exactly.
    sim = make_sim("ccecr")
    theta = np.radians(theta_deg)
    _set_planar_bend(sim, theta, 45.0)
    np.testing.assert_allclose(
        sim.idx.disk_centers(sim.data), _analytic_3d(sim.params, theta, 45.0), atol=1e-6
    )


@pytest.mark.parametrize(("theta_deg", "bound_mm"), [(10.0, 0.15), (30.0, 1.6), (45.0, 2.2)])
def test_forward_kinematics_at_45_degrees_k087_has_bounded_cardan_twist(
    theta_deg, bound_mm, make_sim
):
    # For k < 1, the second hinge pair turns by 1/k times the first about x and about y
    # separately, so a bend between the notch planes is not a pure rotation: the chain twists
    # slightly (like a Cardan joint). The deviation from the planar log spiral is second order
    # in the bend (measured 0.11 / 1.42 / 1.98 mm at 10 / 30 / 45 deg per joint over 248 mm).
    sim = make_sim("secr")
    theta = np.radians(theta_deg)
    _set_planar_bend(sim, theta, 45.0)
    err = np.abs(sim.idx.disk_centers(sim.data) - _analytic_3d(sim.params, theta, 45.0)).max()
    assert err < bound_mm * 1e-3
    assert err > 1e-6  # the twist is real, not hidden


def _settle_with_bend(sim, fraction, seconds=20.0):
    hi = sim.model.actuator_ctrlrange[sim.idx.actuator, 1]
    sim.idx.write_servo_ctrl(sim.data.ctrl, np.array([fraction * hi[0], 0.0, 0.0]))
    sim.step(seconds)
    assert sim.warnings() == 0


@pytest.mark.parametrize("variant", ["secr", "ccecr", "secr_planar", "ccecr_planar"])
@pytest.mark.parametrize("fraction", [0.3, 0.7])
def test_quasi_static_uniform_bending_follows_analytic_curve(variant, fraction, make_sim):
    sim = make_sim(variant, stiffness_law="uniform", gravity=False)
    _settle_with_bend(sim, fraction)
    theta = sim.idx.rolling_angles(sim.data)[:, -1]
    assert np.ptp(theta) < 1e-4  # equal rolling angles, rad
    if len(sim.idx.axes) == 2:
        assert abs(sim.idx.rolling_angles(sim.data)[:, 0]).max() < 1e-9  # no out-of-plane roll
    p = sim.params
    r = p.rolling_radii_m()
    dist = np.array(p.center_distances_m())
    if p.contraction_joints:
        dist = dist - sim.idx.contraction(sim.data)
    c = an.chain_centers(r, theta.mean(), base_center=(0.0, r[0]), distances=dist)
    got = sim.idx.disk_centers(sim.data)
    # 0.1 mm: the bound for the quasi-static shape.
    assert np.abs(got[:, [0, 2]] - c).max() < 1e-4
    if p.k < 1:
        # The centres lie on the log spiral with b = ln k / psi about the limit point.
        s1 = complex(c[1, 1] - c[0, 1], c[1, 0] - c[0, 0])
        z_inf = an.limit_point(complex(c[0, 1], c[0, 0]), s1, p.k, theta.mean())
        rho, ang = an.polar_about(got[:, [0, 2]], z_inf)
        b = np.polyfit(ang, np.log(rho), 1)[0]
        assert b == pytest.approx(np.log(p.k) / theta.mean(), rel=1e-3)
    else:
        rc = an.circle_radius(dist[0], theta.mean())
        pc = an.circle_center(c[0], c[1], theta.mean())
        np.testing.assert_allclose(np.linalg.norm(got[:, [0, 2]] - pc, axis=1), rc, atol=1e-4)


@pytest.mark.parametrize("variant", ["secr", "ccecr"])
@pytest.mark.parametrize("law", ["uniform", "material"])
def test_tendon_length_equals_analytic(variant, law, make_sim):
    sim = make_sim(variant, stiffness_law=law, gravity=False)
    # Below the notch limits, where pure rolling holds to ~1e-7 rad at rest.
    _settle_with_bend(sim, 0.3, seconds=20.0)
    assert sim.idx.rolling_violation(sim.data) < 1e-5
    p = sim.params
    theta = sim.idx.rolling_angles(sim.data)[:, -1]
    dist = np.array(p.center_distances_m()) - sim.idx.contraction(sim.data)
    expected = an.tendon_length(p.rolling_radii_m(), p.tendon_offsets_m(), theta, distances=dist)
    assert sim.idx.tendon_lengths(sim.data)[0] == pytest.approx(expected, abs=1e-6)


def test_material_law_curls_tip_first(make_sim):
    sim = make_sim("secr", gravity=False)
    _settle_with_bend(sim, 0.3, seconds=5.0)
    theta = sim.idx.rolling_angles(sim.data)[:, -1]
    assert np.all(np.diff(theta) > 0)


@pytest.mark.parametrize(("variant", "min_deg"), [("secr", 360.0), ("ccecr", 180.0)])
def test_full_bending_command_curls_enough(variant, min_deg, make_sim):
    sim = make_sim(variant)
    _settle_with_bend(sim, 1.0, seconds=4.0)
    total = np.degrees(sim.idx.rolling_angles(sim.data)[:, -1].sum())
    assert total >= min_deg
    # Notch closure is the joint limit: no joint goes much past it (1 deg of limit softness).
    assert (
        np.degrees(sim.idx.rolling_angles(sim.data).max())
        < np.degrees(sim.params.notch_angle_rad) + 1.0
    )


def test_tight_curl_does_not_interpenetrate(make_sim):
    sim = make_sim("secr", scene=True)
    _settle_with_bend(sim, 1.0, seconds=4.0)
    robot_geoms = {sim.model.geom(nm.disk_geom(n)).id for n in range(sim.params.n_disks)}
    for c in sim.data.contact[: sim.data.ncon]:
        if c.geom1 in robot_geoms and c.geom2 in robot_geoms:
            assert c.dist > -1e-3


@pytest.mark.parametrize("variant", ["ccecr", "ccecr_full", "secr"])
def test_contraction_shortens_along_axis(variant, make_sim):
    sim = make_sim(variant, gravity=False)
    length0 = sim.params.length_m()
    hi = sim.model.actuator_ctrlrange[sim.idx.actuator, 1]
    sim.idx.write_servo_ctrl(sim.data.ctrl, np.array([0.0, hi[1], hi[2]]))
    sim.step(3.0)
    assert sim.warnings() == 0
    p = sim.params
    end = p.contraction_end_disk()
    shortening = sim.idx.contraction(sim.data)
    shorter = length0 - sim.idx.length(sim.data)
    expected_max = sum(p.max_contraction_m()[:end])
    # Contracted joints close (to within 10 % of their hard stop); the rest stay open.
    assert shorter > 0.9 * expected_max
    np.testing.assert_array_less(-1e-5, shortening)
    assert np.all(shortening[:end] > 0.9 * np.array(p.max_contraction_m()[:end]))
    assert np.all(shortening[end:] < 0.05 * np.array(p.max_contraction_m()[end:]))
    tip = sim.idx.tip_pos(sim.data)
    if p.k == 1.0:
        assert np.hypot(tip[0], tip[1]) < 1e-3  # the bound for the CCECR
    assert np.hypot(tip[0], tip[1]) < 2e-3


def test_stands_under_gravity_in_scene(make_sim):
    sim = make_sim("secr", scene=True)
    mujoco.mj_forward(sim.model, sim.data)
    base = sim.data.site_xpos[sim.idx.base_site].copy()
    sim.step(3.0)
    assert sim.warnings() == 0
    tip = sim.idx.tip_pos(sim.data)
    # Hanging from the mount, the robot stays straight below it.
    assert np.hypot(*(tip - base)[:2]) < 1e-3
    assert base[2] - tip[2] == pytest.approx(sim.params.length_m(), abs=2e-3)
    assert np.abs(sim.data.qvel).max() < 1e-2


@pytest.mark.parametrize("variant", ["secr", "ccecr", "ccecr_full", "secr_planar", "ccecr_planar"])
def test_random_full_range_commands_are_stable(variant, make_sim):
    sim = make_sim(variant, scene=True)
    rng = np.random.default_rng(0)
    lo, hi = sim.model.actuator_ctrlrange[sim.idx.actuator].T
    worst = 0.0
    for _ in range(50):  # a new command every 0.1 s for 5 s
        sim.idx.write_servo_ctrl(sim.data.ctrl, rng.uniform(lo, hi))
        sim.step(0.1)
        assert sim.warnings() == 0
        worst = max(worst, sim.idx.rolling_violation(sim.data))
    assert np.all(np.isfinite(sim.data.qpos)) and np.all(np.isfinite(sim.data.qvel))
    # Pure rolling holds through violent commands: the worst sampled violation was 0.024 /
    # 0.061 / 0.047 rad (secr / ccecr / ccecr_full); with near-hard notch limits it reached
    # 0.14-0.18 rad, which this bound rejects.
    assert worst < 0.08


def test_servo_force_is_pull_only_and_capped(make_sim):
    sim = make_sim("secr", gravity=False)
    p = sim.params
    # Slack tendon (servo at rest, chain bent the other way by a push): no tension.
    sim.data.ctrl[:] = 0.0
    sim.step(0.2)
    assert np.all(sim.idx.tendon_tensions(sim.data) >= 0.0)
    hi = sim.model.actuator_ctrlrange[sim.idx.actuator, 1]
    sim.idx.write_servo_ctrl(sim.data.ctrl, np.array([hi[0], 0.0, 0.0]))
    sim.step(3.0)
    assert sim.idx.tendon_tensions(sim.data)[0] <= p.max_tendon_tension_n() + 1e-9
    assert math.isclose(p.max_tendon_tension_n(), p.stall_torque_nm / p.pulley_radius_m)


def test_servo_stall_caps_the_sum_of_both_poles(make_sim):
    # Contraction servos with 4 rad of travel pull the slides onto their hard stops and keep
    # pulling: kp x the excess is far above stall, so the tendon-level clamp must act on the
    # sum of each servo's two actuators (one of which has a negative gain).
    sim = make_sim("ccecr", gravity=False, contraction_servo_range_rad=4.0)
    sim.idx.write_servo_ctrl(sim.data.ctrl, np.array([0.0, 4.0, 4.0]))
    sim.step(2.0)
    tension = sim.idx.tendon_tensions(sim.data)
    np.testing.assert_allclose(tension[1:], sim.params.max_tendon_tension_n(), rtol=1e-9)
    torque = sim.data.sensordata[sim.model.sensor(nm.servo_torque_sensor("contract_a")).adr[0]]
    assert torque == pytest.approx(sim.params.stall_torque_nm, rel=1e-9)


def test_robot_file_compiles_alone():
    spec = build_robot_spec(preset("secr"))
    m = spec.compile()
    assert m.nkey == 1 and m.key(nm.KEY_HOME).id == 0


@pytest.mark.parametrize(
    ("variant", "law"), [("secr", "uniform"), ("ccecr", "uniform"), ("secr", "material")]
)
def test_closed_notches_reach_a_quasi_static_state(variant, law, make_sim):
    # With every notch closed the limits must not chatter against the stiff servo (they did,
    # by 2.7 mm, with near-hard limit impedance): the tip comes to rest.
    sim = make_sim(variant, stiffness_law=law, gravity=False)
    _settle_with_bend(sim, 1.0, seconds=6.0)
    tips = []
    for _ in range(500):
        mujoco.mj_step(sim.model, sim.data)
        tips.append(sim.idx.tip_pos(sim.data))
    assert np.ptp(np.array(tips), axis=0).max() < 1e-5
