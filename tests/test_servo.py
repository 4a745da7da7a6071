"""The servo model: two lags integrated at the physics rate, the same in every backend.

Closed form (``secr_env.model.generator.servo_step_response``): after a set-point step the
horn angle is ``1 - w1 exp(-t / tau1) - w2 exp(-t / tau2)`` of the step. MuJoCo's
``filterexact`` integrates each pole exactly, so the simulated horn follows it to round-off;
the issue's 5 % tolerance is asserted on time constants fitted to the simulated response,
which is what a user identifying the servo on a bench would measure.
"""

from __future__ import annotations

import importlib.util

import gymnasium as gym
import mujoco
import numpy as np
import pytest
from scipy.optimize import curve_fit

import secr_env  # noqa: F401
from secr_env.model import preset
from secr_env.model.generator import servo_poles, servo_step_response
from secr_env.sim.simulation import Simulation
from secr_env.vector import BatchedVectorEnv

HAS_WARP = (
    importlib.util.find_spec("mujoco_warp") is not None
    and importlib.util.find_spec("warp") is not None
)
STEP_RAD = 0.1  # below the rate limit's 0.16 rad per control step: a true step


def _two_pole(t, tau1, tau2):
    w1, w2 = tau1 / (tau1 - tau2), -tau2 / (tau1 - tau2)
    return 1.0 - w1 * np.exp(-t / tau1) - w2 * np.exp(-t / tau2)


def _fit_taus(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    popt, _ = curve_fit(_two_pole, t, y, p0=(0.1, 0.02), bounds=([0.01, 0.001], [1.0, 0.5]))
    return np.array(popt)


def test_poles_are_a_partial_fraction_of_two_lags():
    p = preset("secr")
    (t1, w1), (t2, w2) = servo_poles(p)
    assert (t1, t2) == (p.servo_time_constant_s, p.servo_motor_time_constant_s)
    assert w1 + w2 == pytest.approx(1.0)  # unit steady-state gain
    assert w1 / t1 + w2 / t2 == pytest.approx(0.0, abs=1e-9)  # no velocity jump at a step
    assert servo_poles(p.replace(servo_motor_time_constant_s=0.0)) == ((t1, 1.0), (0.0, 0.0))


@pytest.mark.parametrize("variant", ["secr", "ccecr"])
def test_single_env_step_response_matches_the_time_constants(variant):
    sim = Simulation(preset(variant, gravity=False))
    t, horn = [], []
    sim.idx.write_servo_ctrl(sim.data.ctrl, np.array([STEP_RAD, 0.0, 0.0]))
    for _ in range(250):  # 0.5 s at 2 ms
        mujoco.mj_step(sim.model, sim.data)
        t.append(sim.data.time)
        horn.append(sim.idx.servo_angles(sim.data)[0])
    t, y = np.array(t), np.array(horn) / STEP_RAD
    p = sim.params
    # filterexact is exact: the closed form to round-off (the set-point is applied from t = 0).
    np.testing.assert_allclose(y, servo_step_response(p, t), atol=1e-9)
    taus = _fit_taus(t, y)
    expected = [p.servo_time_constant_s, p.servo_motor_time_constant_s]
    np.testing.assert_allclose(taus, expected, rtol=0.05)


def test_horn_velocity_is_continuous_and_bounded_by_the_rate_limit():
    sim = Simulation(preset("secr", gravity=False))
    dt = sim.model.opt.timestep
    # A full-range command: the rate limiter raises the set-point by 0.16 rad per control step.
    angles = _physics_steps(
        sim, [sim.servo_range_rad] * 40, lambda: sim.idx.servo_angles(sim.data)[0]
    )
    v = np.diff(angles) / dt
    acc = np.diff(v) / dt
    # The set-point is a staircase of 0.16 rad per 20 ms; its ripple after the lags is 0.5 %.
    assert v.max() <= sim.params.servo_speed_rad_s * 1.01
    assert v.max() > 0.95 * sim.params.servo_speed_rad_s  # and it does reach full speed
    # An ideal servo would jump 0.16 rad in one step (80 rad/s); the two lags keep the horn's
    # acceleration to what its 8 rad/s staircase input allows: < 8 rad/s / tau2.
    assert np.abs(acc).max() < sim.params.servo_speed_rad_s / sim.params.servo_motor_time_constant_s


def _physics_steps(sim: Simulation, targets, read) -> list:
    """Control steps of ``sim`` towards each of ``targets`` (Simulation.step's set-point stage),
    returning ``read()`` after every physics step."""
    out = []
    for target in targets:
        sim.setpoint_rad = sim.next_setpoint(np.asarray(target, dtype=float))
        sim.idx.write_servo_ctrl(sim.data.ctrl, sim.setpoint_rad)
        for _ in range(sim.frame_skip):
            mujoco.mj_step(sim.model, sim.data)
            out.append(read())
    return out


def _vector_step_response(backend: str, **options) -> tuple[np.ndarray, np.ndarray]:
    envs = BatchedVectorEnv(
        "SECR-Bend-v0", 2, backend=backend, backend_options=options, multiccd=False
    )
    envs.reset(seed=0)
    w = envs.worlds[0]
    a = np.full((2, 3), -1.0, np.float32)
    a[:, 0] = 2.0 * STEP_RAD / w.sim.servo_range_rad[0] - 1.0
    t, y = [], []
    for _ in range(20):
        envs.step(a)
        worlds = [envs.sync_world(i) for i in range(2)]  # the state lives in the backend
        t.append(worlds[0].data.time)
        y.append([u.idx.servo_angles(u.data)[0] for u in worlds])
    envs.close()
    return np.array(t), np.array(y) / STEP_RAD


def test_cpu_backend_step_response_is_the_single_envs():
    env = gym.make("SECR-Bend-v0", multiccd=False)
    env.reset(seed=0)
    u = env.unwrapped
    a = np.full(3, -1.0, np.float32)
    a[0] = 2.0 * STEP_RAD / u.sim.servo_range_rad[0] - 1.0
    ref = []
    for _ in range(20):
        env.step(a)
        ref.append(u.idx.servo_angles(u.data)[0] / STEP_RAD)
    t, y = _vector_step_response("cpu", nthread=2)
    assert np.array_equal(y[:, 0], np.array(ref)) and np.array_equal(y[:, 1], np.array(ref))
    # the float32 action puts the set-point within 3e-7 of the step
    np.testing.assert_allclose(y[:, 0], servo_step_response(u.params, t), atol=1e-6)


@pytest.mark.skipif(not HAS_WARP, reason="needs secr-env[warp] (mujoco-warp)")
@pytest.mark.slow
def test_warp_backend_step_response_matches_the_time_constants():
    t, y = _vector_step_response("warp", device="cpu")
    p = preset("secr")
    # float32 kernels: the closed form to 1e-5 of the step; the fitted poles within 5 %.
    np.testing.assert_allclose(y[:, 0], servo_step_response(p, t), atol=1e-5)
    taus = _fit_taus(t, y[:, 0])
    np.testing.assert_allclose(
        taus, [p.servo_time_constant_s, p.servo_motor_time_constant_s], rtol=0.05
    )


def test_free_arm_under_command_noise_is_smooth():
    """The issue's acceptance numbers on a free SECR arm at the box grasp level (uniform law,
    no object), bend channel noise std 0.03 per control step, every physics step of 1.5 s:
    tension peak <= 2x its mean, never slack, tip acceleration <= 3 m/s^2 RMS. The ideal
    servo this model replaced gave 66 N peaks on a 3.5 N mean, 23 % slack and 99 m/s^2."""
    sim = Simulation(preset("secr", stiffness_law="uniform"))
    rng = np.random.default_rng([12345, 0])
    level = np.array([0.2, -1.0, -1.0])  # the scripted box grasp's commands
    target = sim.action_to_angle(level)
    for _ in range(150):  # 3 s to settle at the level
        sim.step(target)
    noisy = [sim.action_to_angle(level + [rng.normal(0.0, 0.03), 0.0, 0.0]) for _ in range(75)]
    rows = np.array(
        _physics_steps(
            sim,
            noisy,
            lambda: np.r_[sim.idx.tendon_tensions(sim.data)[0], sim.idx.tip_pos(sim.data)],
        )
    )
    tension, tip = rows[:, 0], rows[:, 1:]
    dt = sim.model.opt.timestep
    acc = np.linalg.norm(np.diff(tip, 2, axis=0), axis=1) / dt**2
    assert tension.min() > 0.0
    assert tension.max() <= 2.0 * tension.mean()
    assert np.sqrt(np.mean(acc**2)) <= 3.0
