"""Gymnasium environments: checkers, determinism, bad input, divergence, rendering."""

import pickle
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import secr_env
from secr_env.policies import TunedGraspPolicy

IDS = secr_env.env_ids()


@pytest.fixture(scope="module", params=IDS)
def env(request):
    e = gym.make(request.param)
    yield e
    e.close()


def test_all_ids_registered():
    tasks = ("Bend", "Contract", "Grasp")
    full = {f"{robot}-{task}-v0" for robot in ("SECR", "CCECR") for task in tasks}
    planar = {f"{robot}Planar-{task}-v0" for robot in ("SECR", "CCECR") for task in tasks[::2]}
    assert set(IDS) == full | planar
    assert set(secr_env.env_ids(planar=False)) == full
    for i in IDS:
        assert gym.spec(i).max_episode_steps > 0


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_checker_passes_without_warnings(env_id, recwarn):
    e = gym.make(env_id)
    check_env(e.unwrapped, skip_render_check=True)
    ours = [w for w in recwarn if "secr_env" in str(w.filename)]
    assert not ours, [str(w.message) for w in ours]


def test_spaces_and_observation(env):
    assert env.action_space == gym.spaces.Box(-1, 1, (3,), np.float32)
    obs, info = env.reset(seed=1)
    assert obs.dtype == env.observation_space.dtype
    assert np.all(np.isfinite(env.observation_space.low))
    assert np.all(np.isfinite(env.observation_space.high))
    rng = np.random.default_rng(0)
    history = [obs]
    # Targets change between episodes only; the grasp's contact and phase entries need a
    # whole episode (the support is released after 3 s), and an arm that reaches the object,
    # which starts clear of it: there the actions are the tuned grasp plus wide noise.
    grasp = "Grasp" in env.spec.id
    steps = env.spec.max_episode_steps if grasp else 25
    script = TunedGraspPolicy.for_env(env) if grasp else None
    for episode in range(3):
        obs, info = env.reset(seed=10 + episode)
        for _ in range(steps):
            a = rng.uniform(-1, 1, 3)
            if script is not None:
                a = np.clip(script.act(obs, info) + rng.normal(0.0, 0.3, 3), -1.0, 1.0)
            obs, r, term, trunc, info = env.step(a.astype(np.float32))
            assert env.observation_space.contains(obs)
            assert isinstance(r, float) and isinstance(term, bool) and isinstance(trunc, bool)
            history.append(obs)
            if term or trunc:
                break
    h = np.array(history)
    constant = np.flatnonzero(np.ptp(h, axis=0) == 0)
    expected: list[int] = []
    if "Planar" in env.spec.id:
        # The fast model moves in the x-z plane and cannot contract: exactly the out-of-plane
        # entries and the contraction tendons' lengths stay constant.
        layout = env.unwrapped.observation_layout
        expected = [layout.slice("tendon_length_m").start + i for i in (1, 2)]
        for name in (
            "tip_pos_world_m",
            "tip_axis_world",
            "target_pos_world_m",
            "target_minus_tip_m",
        ):
            if name in layout.names:
                expected.append(layout.slice(name).start + 1)  # world y
    assert constant.tolist() == sorted(expected), f"constant observation element(s) {constant}"


def test_reward_is_sum_of_terms_and_info_is_copied(env):
    env.reset(seed=3)
    _, r, _, _, info = env.step(np.ones(3, np.float32))
    terms = [v for k, v in info.items() if k.startswith("reward_")]
    assert terms and r == pytest.approx(sum(terms))
    for key in ("is_success", "tip_pos", "length", "sim_unstable"):
        assert key in info
    tip = info["tip_pos"]
    env.step(-np.ones(3, np.float32))
    assert not np.shares_memory(tip, env.unwrapped.data.site_xpos)
    centres = env.unwrapped.disk_centers()
    assert centres.shape == (env.unwrapped.params.n_disks, 3)


def _rollout(env_id, seed, n=200):
    e = gym.make(env_id)
    obs, _ = e.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs.tobytes()]
    for _ in range(n):
        obs, r, term, trunc, info = e.step(rng.uniform(-1, 1, 3).astype(np.float32))
        out.append(
            obs.tobytes()
            + np.float64(r).tobytes()
            + repr(sorted((k, np.asarray(v).tobytes()) for k, v in info.items())).encode()
        )
        if term or trunc:
            obs, _ = e.reset()
            out.append(obs.tobytes())
    return out


@pytest.mark.parametrize("env_id", ["SECR-Contract-v0", "CCECR-Bend-v0"])
def test_same_seed_bit_identical_across_episode_boundary_and_processes(env_id):
    # 200 steps cross the Contract episode boundary (150 steps).
    a = _rollout(env_id, 7)
    assert a == _rollout(env_id, 7)
    code = (
        "import sys, hashlib; sys.path.insert(0, 'tests'); from test_envs import _rollout; "
        f"print(hashlib.sha256(b''.join(_rollout('{env_id}', 7))).hexdigest())"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    import hashlib

    assert r.stdout.strip() == hashlib.sha256(b"".join(a)).hexdigest()


def test_reset_after_steps_equals_fresh_reset():
    e1, e2 = gym.make("SECR-Bend-v0"), gym.make("SECR-Bend-v0")
    e1.reset(seed=5)
    for _ in range(30):
        e1.step(np.ones(3, np.float32))
    o1, i1 = e1.reset(seed=11)
    o2, i2 = e2.reset(seed=11)
    assert o1.tobytes() == o2.tobytes()
    np.testing.assert_array_equal(i1["target"], i2["target"])


def test_pickle_round_trip_continues_identically():
    e = gym.make("SECR-Bend-v0").unwrapped
    e.reset(seed=2)
    for _ in range(10):
        e.step(np.array([0.5, -1, 0.2], np.float32))
    clone = pickle.loads(pickle.dumps(e))
    for _ in range(10):
        a = np.array([1.0, 0.3, -0.4], np.float32)
        o1, r1, *_ = e.step(a)
        o2, r2, *_ = clone.step(a)
        assert o1.tobytes() == o2.tobytes() and r1 == r2


@pytest.mark.parametrize(
    "action", [np.array([np.nan, 0, 0]), np.array([0, np.inf, 0]), np.array([0, 0, -np.inf])]
)
def test_non_finite_action_raises(action):
    e = gym.make("SECR-Bend-v0")
    e.reset(seed=0)
    with pytest.raises(ValueError, match="NaN or inf"):
        e.step(action)


@pytest.mark.parametrize("action", [np.zeros(2), np.zeros(4), np.zeros((3, 1)), 0.5])
def test_wrong_action_shape_raises(action):
    e = gym.make("SECR-Bend-v0")
    e.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        e.step(action)


def test_out_of_range_action_is_clipped():
    e1, e2 = gym.make("CCECR-Bend-v0"), gym.make("CCECR-Bend-v0")
    e1.reset(seed=0)
    e2.reset(seed=0)
    o1, *_ = e1.step(np.array([5.0, -3.0, 1.5]))
    o2, *_ = e2.step(np.array([1.0, -1.0, 1.0]))
    assert o1.tobytes() == o2.tobytes()


def test_forced_divergence_is_detected_and_flagged():
    e = gym.make("SECR-Bend-v0")
    e.reset(seed=0)
    u = e.unwrapped
    u.data.qvel[:] = 1e12  # blows up the next step
    obs, r, term, trunc, info = e.step(np.zeros(3))
    assert trunc and not term
    assert info["sim_unstable"] is True
    assert np.all(np.isfinite(obs)) and e.observation_space.contains(obs)


def test_warning_counters_are_read_from_and_written_to_the_data():
    """The simulation reads MuJoCo's warning counters through one view of ``MjData``: a
    warning raised by a step is seen, and counters put back land in the data itself."""
    e = gym.make("SECR-Bend-v0")
    e.reset(seed=0)
    sim = e.unwrapped.sim
    assert sim.warning_numbers() == [0] * len(sim.data.warning)
    sim.data.qvel[:] = 1e12
    assert sim.step(sim.action_to_angle(np.zeros(3)))  # diverged
    assert sum(sim.warning_numbers()) >= 1
    sim.set_warning_numbers([3] + [0] * (len(sim.data.warning) - 1))
    assert sim.data.warning[0].number == 3 and sum(sim.warning_numbers()) == 3
    with pytest.raises(ValueError, match="numbers"):
        sim.set_warning_numbers([0])


def test_invalid_robot_kwargs_raise():
    with pytest.raises(ValueError, match="k="):
        gym.make("SECR-Bend-v0", robot={"k": 2.0})
    with pytest.raises(ValueError, match="unknown robot parameter"):
        gym.make("SECR-Bend-v0", robot={"stiffness": 1.0})
    with pytest.raises(ValueError, match="frame_skip"):
        gym.make("SECR-Bend-v0", frame_skip=0)
    with pytest.raises(ValueError, match="w_distance"):
        gym.make("SECR-Bend-v0", w_distance=-1.0)
    with pytest.raises(ValueError, match="camera_name"):
        gym.make("SECR-Bend-v0", camera_name="nope")
    e = gym.make("SECR-Bend-v0", robot={"stiffness_law": "uniform"}, frame_skip=5)
    assert e.unwrapped.params.stiffness_law == "uniform"
    assert e.unwrapped.metadata["render_fps"] == 100


def test_multiccd_false_gives_one_contact_per_convex_pair():
    """multiccd=False: never two contacts for one disk/object pair; the default does make
    several (measured along this scripted box grasp: up to 2 per pair)."""
    import collections
    import pickle

    from secr_env.policies import GraspPolicy

    most = {}
    for multiccd in (True, False):
        env = gym.make("SECR-Grasp-v0", object="box", multiccd=multiccd)
        env.reset(seed=0)
        u, pol = env.unwrapped, GraspPolicy.for_object("box", "secr")
        worst = 0
        for _ in range(160):
            env.step(pol.action_at(u.data.time))
            pairs = collections.Counter(tuple(c.geom) for c in u.data.contact[: u.data.ncon])
            worst = max(worst, max(pairs.values(), default=0))
        most[multiccd] = worst
    assert most[False] == 1 and most[True] >= 2, most
    assert pickle.loads(pickle.dumps(u)).model.opt.disableflags == u.model.opt.disableflags
    with pytest.raises(ValueError, match="multiccd"):
        gym.make("SECR-Grasp-v0", multiccd="no")


def test_control_rate_is_kept_when_the_timestep_changes():
    e = gym.make("SECR-Bend-v0", robot={"timestep_s": 0.004})
    assert e.unwrapped.sim.frame_skip == 5
    assert e.unwrapped.sim.control_dt == pytest.approx(0.02)
    assert gym.make("SECR-Bend-v0", control_dt_s=0.04).unwrapped.sim.frame_skip == 20
    with pytest.raises(ValueError, match="control_dt_s"):
        gym.make("SECR-Bend-v0", robot={"timestep_s": 0.003})
    with pytest.raises(ValueError, match="control_dt_s"):
        gym.make("SECR-Bend-v0", control_dt_s=-0.02)


def test_rgb_and_depth_frames():
    e = gym.make("SECR-Bend-v0", render_mode="rgb_array", width=160, height=128)
    e.reset(seed=0)
    frame = e.render()
    assert frame.shape == (128, 160, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # not blank
    d = gym.make("SECR-Bend-v0", render_mode="depth_array", width=64, height=48)
    d.reset(seed=0)
    depth = d.render()
    assert depth.shape == (48, 64) and np.ptp(depth) > 0


def test_human_render_without_display_raises(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    e = gym.make("SECR-Bend-v0", render_mode="human")
    e.reset(seed=0)
    with pytest.raises(RuntimeError, match="display"):
        e.render()
    with pytest.raises(RuntimeError, match="display"):  # human mode draws every step
        e.step(np.zeros(3, np.float32))


@pytest.mark.parametrize("mode", ["sync", "async"])
@pytest.mark.parametrize("env_id", IDS)
def test_make_vec_steps(env_id, mode):
    envs = gym.make_vec(env_id, num_envs=2, vectorization_mode=mode)
    obs, _ = envs.reset(seed=0)
    assert obs.shape[0] == 2
    for _ in range(3):
        obs, r, term, trunc, info = envs.step(envs.action_space.sample())
    assert r.shape == (2,) and np.all(np.isfinite(obs))
    envs.close()


@pytest.mark.parametrize("env_id", IDS)
def test_stable_baselines3_checker_passes(env_id):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    e = gym.make(env_id).unwrapped
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_check_env(e, warn=True, skip_render_check=True)


@pytest.mark.parametrize("env_id", IDS)
def test_sb3_subproc_vec_env_steps_every_id(env_id):
    from stable_baselines3.common.vec_env import SubprocVecEnv

    # "secr_env:" makes gymnasium import the package in the fresh worker processes.
    venv = SubprocVecEnv([lambda i=env_id: gym.make(f"secr_env:{i}") for _ in range(2)])
    venv.reset()
    for _ in range(3):
        obs, r, done, info = venv.step(np.stack([venv.action_space.sample()] * 2))
    assert obs.shape[0] == 2 and np.all(np.isfinite(r))
    venv.close()


def test_divergence_writes_no_mujoco_log_in_cwd(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    e = gym.make("CCECR-Bend-v0")
    e.reset(seed=0)
    e.unwrapped.data.qvel[:] = 1e12
    *_, trunc, info = e.step(np.zeros(3))
    assert trunc and info["sim_unstable"]
    assert int(sum(w.number for w in e.unwrapped.data.warning)) > 0  # MuJoCo did warn
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


def test_robot_observation_matches_robot_index_read_out(env):
    # The observation's joint part comes from precomputed qpos/qvel maps; it must equal the
    # named read-outs it stands for, in the documented order.
    env.reset(seed=1)
    rng = np.random.default_rng(1)
    for _ in range(20):
        env.step(rng.uniform(-1, 1, 3).astype(np.float32))
    u = env.unwrapped
    s, d = u.idx, u.data
    expected = np.concatenate(
        [
            s.rolling_angles(d).ravel(),
            s.rolling_rates(d).ravel(),
            # the fast model has no contraction joints and observes none
            s.contraction(d) if s.slide_qpos.size else [],
            s.contraction_rates(d) if s.slide_qpos.size else [],
            s.tendon_lengths(d),
            2.0 * u.sim.setpoint_rad / u.sim.servo_range_rad - 1.0,
            s.tendon_tensions(d),
            s.tip_pos(d),
            s.tip_axis(d),
        ]
    )
    np.testing.assert_allclose(u._robot_obs(), expected, rtol=0, atol=1e-12)


def test_observation_layout_names_every_index(env):
    """The layout table covers the observation vector exactly, and its named fields hold what
    their names say (read back from ``info`` and the state, to float32 rounding)."""
    u = env.unwrapped
    layout = u.observation_layout
    assert len(layout) == env.observation_space.shape[0]
    np.testing.assert_array_equal(layout.low.astype(np.float32), env.observation_space.low)
    env.reset(seed=2)
    for _ in range(5):
        obs, *_, info = env.step(np.array([0.5, -1.0, -1.0], dtype=np.float32))
    fields = layout.unpack(obs)
    assert sum(v.size for v in fields.values()) == obs.size
    if "tip_pos_world_m" in fields:
        np.testing.assert_allclose(fields["tip_pos_world_m"], info["tip_pos"], atol=1e-6)
        np.testing.assert_allclose(
            fields["tendon_tension_n"], u.idx.tendon_tensions(u.data), rtol=1e-6, atol=1e-5
        )
    if "object_pos_world_m" in fields:
        np.testing.assert_allclose(fields["object_pos_world_m"], info["object_pos"], atol=1e-6)
        assert fields["contacts"][0] == np.float32(min(info["contacts"], 20) / 20)
    with pytest.raises(KeyError, match="no observation field"):
        layout.slice("no_such_field")


def test_env_id_table():
    from secr_env.envs.registration import env_id, env_ids

    assert env_id("ccecr_full", "Grasp") == "CCECR-Grasp-v0"
    assert {env_id(v, t) for v in ("secr", "ccecr") for t in ("Bend", "Contract", "Grasp")} == set(
        env_ids(planar=False)
    )
    assert env_id("secr_planar", "Grasp") == "SECRPlanar-Grasp-v0"
    for bad in (("octopus", "Bend"), ("secr", "Swim"), ("secr_planar", "Contract")):
        with pytest.raises(ValueError, match="invalid"):
            env_id(*bad)


@pytest.mark.parametrize(
    ("env_id", "kwargs", "match"),
    [
        ("SECR-Bend-v0", {"width": 0}, "width=0"),
        ("SECR-Bend-v0", {"height": -5}, "height=-5"),
        ("SECR-Grasp-v0", {"randomize": "False"}, "randomize='False'"),
    ],
)
def test_bad_env_arguments_raise_at_construction(env_id, kwargs, match):
    with pytest.raises(ValueError, match=match):
        gym.make(env_id, **kwargs)


@pytest.mark.parametrize("env_id", ["SECR-Bend-v0", "SECRPlanar-Grasp-v0"])
def test_dt_and_frame_skip_follow_gymnasiums_mujoco_envs(env_id):
    u = gym.make(env_id).unwrapped
    assert u.frame_skip * u.model.opt.timestep == pytest.approx(u.dt)
    assert u.dt == pytest.approx(0.02)  # 50 Hz control for the full and the fast model
    assert u.metadata["render_fps"] == round(1.0 / u.dt)


def test_standard_wrappers_work(tmp_path):
    from gymnasium.wrappers import (
        FlattenObservation,
        NormalizeObservation,
        RecordEpisodeStatistics,
        RecordVideo,
        TimeLimit,
    )

    env = gym.make("SECR-Bend-v0", render_mode="rgb_array", width=64, height=64)
    env = TimeLimit(env, max_episode_steps=5)
    env = RecordEpisodeStatistics(env)
    env = NormalizeObservation(FlattenObservation(env))
    env = RecordVideo(env, str(tmp_path / "video"), episode_trigger=lambda i: True)
    obs, _ = env.reset(seed=0)
    assert obs.shape == env.observation_space.shape
    for _ in range(5):
        obs, _, term, trunc, info = env.step(env.action_space.sample())
    assert trunc and not term
    assert info["episode"]["l"] == 5 and np.isfinite(info["episode"]["r"])
    env.close()
    assert list((tmp_path / "video").glob("*.mp4"))


def test_sum3_adds_as_numpy_sum_does():
    """The tasks' three-term sums must give numpy's bits (rewards and observations of the
    single env, the batched env and earlier releases agree bit for bit)."""
    from secr_env.tasks.base import sum3

    rng = np.random.default_rng(0)
    for shape in [(1, 3), (7, 3), (5, 22, 3)]:
        x = rng.normal(size=shape) * 10.0 ** rng.integers(-8, 9, size=shape)
        f = np.swapaxes(np.ascontiguousarray(np.swapaxes(x, 0, -1)), 0, -1)  # strided last axis
        for arr in (x, f):
            assert np.array_equal(sum3(arr), arr.sum(axis=-1))
