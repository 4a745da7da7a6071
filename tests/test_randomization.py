"""Domain randomisation: deterministic per seed, inside its ranges, applied to the right
constants from their nominal values, refused where it would be silently ignored."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import secr_env  # noqa: F401
from secr_env.model import names as nm

DR = {
    "stiffness": (0.8, 1.2),
    "damping": (0.5, 2.0),
    "friction": (0.7, 1.0),
    "servo_time_constant": (0.8, 1.25),
    "tendon_stiffness": (0.5, 1.5),
    "tendon_damping": (0.5, 1.5),
    "object_mass": (0.5, 2.0),
}


def _trajectory(seed: int) -> tuple[dict, bytes]:
    env = gym.make("SECR-Grasp-v0", object="cylinder", domain_randomization=DR)
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs.tobytes()]
    for _ in range(30):
        obs, *_ = env.step(rng.uniform(-1, 1, 3).astype(np.float32))
        out.append(obs.tobytes())
    env.close()
    return info["domain_randomization"], b"".join(out)


def test_same_seed_same_factors_and_trajectory_and_factors_in_range():
    f1, t1 = _trajectory(5)
    f2, t2 = _trajectory(5)
    f3, _ = _trajectory(6)
    assert f1 == f2 and t1 == t2
    assert f1 != f3
    assert set(f1) == set(DR)
    for key, (lo, hi) in DR.items():
        assert lo <= f1[key] <= hi and lo <= f3[key] <= hi


def test_factors_scale_the_nominal_constants_without_compounding():
    plain = gym.make("SECR-Grasp-v0", object="cylinder", randomize=False).unwrapped
    env = gym.make("SECR-Grasp-v0", object="cylinder", randomize=False, domain_randomization=DR)
    u = env.unwrapped
    hinge = plain.model.joint(nm.roll_hinge(3, "x", "a")).id
    geom = plain.model.geom(nm.disk_geom(2)).id
    act = plain.model.actuator(nm.ACTUATORS[0]).id
    body = plain.task.objects["cylinder"].body
    plain.reset(seed=0)
    for seed in (0, 1, 2):  # each reset starts again from the nominal values
        _, info = env.reset(seed=seed)
        f = info["domain_randomization"]
        assert u.model.jnt_stiffness[hinge] == pytest.approx(
            plain.model.jnt_stiffness[hinge] * f["stiffness"]
        )
        dof = u.model.jnt_dofadr[hinge]
        assert u.model.dof_damping[dof] == pytest.approx(
            plain.model.dof_damping[dof] * f["damping"]
        )
        np.testing.assert_allclose(
            u.model.geom_friction[geom], plain.model.geom_friction[geom] * f["friction"]
        )
        assert u.model.actuator_dynprm[act, 0] == pytest.approx(
            plain.model.actuator_dynprm[act, 0] * f["servo_time_constant"]
        )
        assert u.model.actuator_gainprm[act, 0] == pytest.approx(
            plain.model.actuator_gainprm[act, 0] * f["tendon_stiffness"]
        )
        assert u.model.actuator_biasprm[act, 2] == pytest.approx(
            plain.model.actuator_biasprm[act, 2] * f["tendon_damping"]
        )
        assert u.model.body_mass[body] == pytest.approx(
            plain.model.body_mass[body] * f["object_mass"]
        )
    env.close()


def test_episode_state_restores_the_factors():
    env = gym.make("SECR-Bend-v0", domain_randomization={"stiffness": (0.5, 2.0)})
    env.reset(seed=1)
    state = env.unwrapped.get_episode_state()
    k = env.unwrapped.model.jnt_stiffness.copy()
    env.reset(seed=2)
    env.unwrapped.set_episode_state(state)
    np.testing.assert_array_equal(env.unwrapped.model.jnt_stiffness, k)
    env.close()


@pytest.mark.parametrize(
    ("env_id", "dr", "message"),
    [
        ("SECR-Bend-v0", {"object_mass": (1, 2)}, "invalid domain_randomization key 'object_mass'"),
        ("SECR-Bend-v0", {"stiffness": (1.2, 0.8)}, "low <= high"),
        ("SECR-Bend-v0", {"stiffness": (0.0, 1.0)}, "0.1 <= low"),
        ("SECR-Bend-v0", {"stiffness": (1.0, float("nan"))}, "allowed factors"),
        ("SECR-Bend-v0", {"stiffness": 1.0}, "allowed (low, high)"),
        ("SECR-Bend-v0", [("stiffness", (1, 2))], "allowed a dict"),
    ],
)
def test_bad_ranges_raise(env_id, dr, message):
    with pytest.raises(ValueError) as exc:
        gym.make(env_id, domain_randomization=dr)
    assert message in str(exc.value)


def test_the_batched_vector_env_refuses_it():
    from secr_env.vector import BatchedVectorEnv

    with pytest.raises(ValueError, match="domain_randomization for the batched vector env"):
        BatchedVectorEnv("SECR-Bend-v0", 2, domain_randomization={"stiffness": (0.9, 1.1)})
