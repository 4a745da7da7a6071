import math

import pytest

from secr_env.model import RobotParams, build_model, preset
from secr_env.model.params import PRESETS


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
