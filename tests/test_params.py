import math

import mujoco
import numpy as np
import pytest

from secr_env.model import RobotParams, build_model, preset
from secr_env.model.params import PRESETS
from secr_env.sim import RobotIndex


def test_secr_matches_paper_dimensions():
    p = preset("secr")
    assert p.k == 0.87
    # Paper: 248 mm long; the issue allows 3 %.
    assert p.length_m() == pytest.approx(0.248, rel=0.03)
    assert p.outer_radii_m()[0] == pytest.approx(0.022, abs=1e-9)
    # Paper: tapering to ~6 mm.
    assert p.outer_radii_m()[-1] == pytest.approx(0.006, abs=0.0005)
    assert p.contraction_end == "half"


def test_ccecr_matches_paper_dimensions():
    p = preset("ccecr")
    assert p.k == 1.0
    assert p.length_m() == pytest.approx(0.200, rel=0.03)
    assert p.outer_radius_m == pytest.approx(0.015)
    assert p.lumen_radius_m == pytest.approx(0.0075)
    assert p.tendon_offset_m == pytest.approx(0.012)
    # k = 1: every disk is the same.
    assert max(p.outer_radii_m()) == min(p.outer_radii_m())
    assert preset("ccecr_full").contraction_end == "tip"


def test_full_bend_range_covers_paper_requirement():
    # SECR must curl one full turn, CCECR half a turn, at the notch limits.
    assert PRESETS["secr"].notch_angle_rad * PRESETS["secr"].n_joints >= 2 * math.pi
    assert PRESETS["ccecr"].notch_angle_rad * PRESETS["ccecr"].n_joints >= math.pi


def test_params_are_frozen_and_replace_validates():
    p = preset("secr")
    with pytest.raises(AttributeError):
        p.k = 0.5  # type: ignore[misc]
    assert p.replace(n_disks=12).n_disks == 12
    with pytest.raises(ValueError, match="unknown robot parameter"):
        p.replace(not_a_field=1)


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("k", 0.0, "k=0.0"),
        ("bridge_thickness_exponent", -0.1, "bridge_thickness_exponent=-0.1"),
        ("bridge_thickness_exponent", 2.5, "bridge_thickness_exponent=2.5"),
        ("k", -0.5, "k="),
        ("k", 1.2, "k=1.2"),
        ("k", float("nan"), "k="),
        ("n_disks", 1, "n_disks=1"),
        ("n_disks", 2.5, "n_disks=2.5"),
        ("n_disks", True, "n_disks=True"),
        ("rolling_radius_m", 0.0, "rolling_radius_m"),
        ("rolling_radius_m", -0.01, "rolling_radius_m"),
        ("outer_radius_m", 22.0, "millimetres"),
        ("rolling_radius_m", 21.5, "millimetres"),
        ("lumen_radius_m", 0.022, "lumen_radius_m"),
        ("lumen_radius_m", 0.03, "lumen_radius_m"),
        ("tendon_offset_m", 0.005, "tendon_offset_m"),  # inside the lumen
        ("tendon_offset_m", 0.0219, "tendon_offset_m"),  # breaks through the outer wall
        ("youngs_modulus_pa", 0.0, "youngs_modulus_pa"),
        ("youngs_modulus_pa", -1e6, "youngs_modulus_pa"),
        ("density_kg_m3", 0.0, "density_kg_m3"),
        ("pulley_radius_m", 0.0, "pulley_radius_m"),
        ("pulley_radius_m", 20.0, "millimetres"),
        ("contraction_end", "beyond_tip", "contraction_end"),
        ("stiffness_law", "stiff", "stiffness_law"),
        ("rolling_axes", "three", "rolling_axes"),
        ("notch_angle_rad", 0.0, "notch_angle_rad"),
        ("timestep_s", 0.0, "timestep_s"),
        ("damping_time_s", -0.1, "damping_time_s"),
        ("tendon_damping_n_s_m", -1.0, "tendon_damping_n_s_m"),
        # Edges that passed construction and failed in MuJoCo's compiler or at reset:
        ("contraction_ratio", 0.0, "contraction_ratio"),  # an empty slide range
        ("damping_time_s", 0.0, "damping_time_s"),  # undamped: diverged at reset
        ("timestep_s", 0.01, "timestep_s"),  # diverged at reset
        ("n_disks", 60, "n_disks=60"),  # tip disks below MuJoCo's smallest mass
        ("contraction_joints", "no", "contraction_joints"),
        ("rolling_radius_m", 0.003, "tendon_offset_m"),  # the notches would not pull it
    ],
)
def test_bad_parameter_raises_value_error_naming_it(field, value, match):
    with pytest.raises(ValueError, match=match) as err:
        preset("secr", **{field: value})
    assert field in str(err.value)
    assert "allowed" in str(err.value)


def test_unknown_variant_raises():
    with pytest.raises(ValueError, match="variant"):
        preset("octopus")


@pytest.mark.parametrize("overrides", [{"k": 1.0}, {"n_disks": 2}, {"k": 1.0, "n_disks": 2}])
def test_valid_edge_values_build_and_simulate(overrides, make_sim):
    sim = make_sim("secr", **overrides)
    sim.idx.write_servo_ctrl(sim.data.ctrl, sim.model.actuator_ctrlrange[sim.idx.actuator, 1])
    sim.step(1.0)
    assert sim.warnings() == 0
    assert all(math.isfinite(x) for x in sim.data.qpos)
    assert RobotParams(**overrides).n_disks >= 2
    assert build_model(sim.params).nu == 6


@pytest.mark.parametrize(
    ("field", "value"),
    [("damping_time_s", 0.01), ("timestep_s", 0.005), ("n_disks", 27), ("contraction_ratio", 1e-3)],
)
def test_range_edges_build_and_simulate(field, value, make_sim):
    sim = make_sim("secr", **{field: value})
    rng = np.random.default_rng(0)
    lo, hi = sim.model.actuator_ctrlrange[sim.idx.actuator].T
    for _ in range(10):
        sim.idx.write_servo_ctrl(sim.data.ctrl, rng.uniform(lo, hi))
        sim.step(0.1)
    assert sim.warnings() == 0
    assert np.all(np.isfinite(sim.data.qpos))


# Every real field's validated range (log-uniform where it spans decades): the fuzz draws
# inside them, so each drawn value passes its own check; cross-field rules may still reject.
_FUZZ_RANGES = {
    "k": (0.5, 1.0, False),
    "rolling_radius_m": (1e-3, 0.2, True),
    "outer_radius_m": (1e-3, 0.3, True),
    "lumen_radius_m": (1e-4, 0.2, True),
    "tendon_offset_m": (1e-4, 0.3, True),
    "tendon_hole_radius_m": (1e-5, 1e-2, True),
    "notch_angle_rad": (0.01, math.pi / 2, False),
    "contraction_ratio": (1e-3, 0.499, False),
    "youngs_modulus_pa": (1e3, 1e12, True),
    "poisson_ratio": (-0.99, 0.49, False),
    "density_kg_m3": (1.0, 1e5, True),
    "solid_fraction": (0.01, 1.0, False),
    "bridge_thickness_ratio": (0.01, 1.0, False),
    "bridge_length_ratio": (0.01, 2.0, False),
    "damping_time_s": (0.01, 10.0, True),
    "tpu_friction": (0.0, 10.0, False),
    "contact_patch_ratio": (0.0, 2.0, False),
    "bend_tendon_azimuth_rad": (-6.28, 6.28, False),
    "pulley_radius_m": (1e-3, 0.5, True),
    "stall_torque_nm": (1e-3, 1e4, True),
    "servo_speed_rad_s": (1e-2, 1e4, True),
    "servo_time_constant_s": (0.0, 1.0, False),
    "tendon_stiffness_n_m": (1.0, 1e9, True),
    "tendon_damping_n_s_m": (0.0, 1e7, False),
    "tendon_armature_kg": (0.0, 1e3, False),
    "timestep_s": (1e-4, 0.005, True),
    "contact_time_constant_s": (0.0, 1.0, False),
    "bridge_thickness_exponent": (0.0, 2.0, False),
}


def test_fuzz_parameters_inside_their_ranges_build_and_step():
    """300 seeded random designs (half the fields drawn inside their validated ranges, the
    rest at the SECR defaults): each either raises ValueError at construction or compiles
    and takes 100 physics steps of random servo commands without an exception."""
    rng = np.random.default_rng(2026)
    built = 0
    for _ in range(300):
        kw = {}
        for name, (lo, hi, log) in _FUZZ_RANGES.items():
            if rng.random() < 0.5:
                continue
            u = rng.uniform(math.log(lo), math.log(hi)) if log else rng.uniform(lo, hi)
            kw[name] = float(math.exp(u) if log else u)
        if rng.random() < 0.3:
            kw["n_disks"] = int(rng.integers(2, 40))
        if rng.random() < 0.3:
            kw["rolling_axes"] = str(rng.choice(["one", "two"]))
        if rng.random() < 0.3:
            kw["contraction_joints"] = bool(rng.random() < 0.5)
        if rng.random() < 0.3:
            kw["stiffness_law"] = str(rng.choice(["material", "uniform"]))
        try:
            p = RobotParams(**kw)
        except ValueError:
            continue
        model = build_model(p, scene=False)
        data = mujoco.MjData(model)
        idx = RobotIndex.from_model(model, p)
        lo, hi = model.actuator_ctrlrange[idx.actuator].T
        for _ in range(100):
            idx.write_servo_ctrl(data.ctrl, rng.uniform(lo, hi))
            mujoco.mj_step(model, data)
        built += 1
    assert built >= 50  # the cross-field rules leave enough designs to mean something


def test_bridge_thickness_exponent_sets_the_stiffness_law():
    """Bridges thinning as the cube root of the disk radius give the uniform law's joints
    (bend stiffness ~ r, axial ~ 1/r), to round-off; one thickness gives equal bend stiffness
    at every joint; the default (scaled copies) gives stiffness ~ r^3."""
    from secr_env.model.generator import joint_properties

    p = preset("secr")
    uniform = joint_properties(p.replace(stiffness_law="uniform"))
    cube_root = joint_properties(p.replace(bridge_thickness_exponent=1.0 / 3.0))
    np.testing.assert_allclose(
        cube_root.bend_stiffness_nm_rad, uniform.bend_stiffness_nm_rad, rtol=1e-12
    )
    np.testing.assert_allclose(
        cube_root.axial_stiffness_n_m, uniform.axial_stiffness_n_m, rtol=1e-12
    )
    constant = joint_properties(p.replace(bridge_thickness_exponent=0.0)).bend_stiffness_nm_rad
    np.testing.assert_allclose(constant, constant[0], rtol=1e-12)
    scaled = joint_properties(p).bend_stiffness_nm_rad
    r = np.array(p.rolling_radii_m())[1:]
    np.testing.assert_allclose(scaled / scaled[0], (r / r[0]) ** 3, rtol=1e-12)
    assert scaled[0] == constant[0] == cube_root.bend_stiffness_nm_rad[0]  # same first bridge
