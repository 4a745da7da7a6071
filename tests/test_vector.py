"""Batched vector env (secr_env.vector) against K separate single environments.

The reference everywhere is gymnasium's SyncVectorEnv over ``gym.make(ID)``: K separate single
environments stepped one after the other, with gymnasium's own autoreset and info batching.

Tolerances: the ``cpu`` backend (mujoco.batch) must be bit-identical (``np.array_equal``) in
observations, rewards, terminated, truncated and every info entry. The ``warp`` backend computes
in float32: observations within 2e-3 absolute + 2e-3 relative (a few float32 ulps of a 100 N
tension or a 50 rad/s rate are far below that; a wrong contact or a missed substep is far
above), rewards within 1e-3, flags equal.
"""

from __future__ import annotations

import importlib.util

import gymnasium as gym
import numpy as np
import pytest

import secr_env  # noqa: F401  (registers the ids)
from secr_env.policies import GraspPolicy
from secr_env.vector import BatchedVectorEnv

HAS_WARP = (
    importlib.util.find_spec("mujoco_warp") is not None
    and importlib.util.find_spec("warp") is not None
)


def _sync(env_id: str, k: int, **kwargs) -> gym.vector.SyncVectorEnv:
    return gym.vector.SyncVectorEnv([lambda: gym.make(env_id, **kwargs) for _ in range(k)])


def _assert_same_step(got, ref, t: int) -> None:
    names = ("obs", "reward", "terminated", "truncated")
    for name, a, b in zip(names, got[:4], ref[:4], strict=True):
        assert a.dtype == b.dtype, (t, name)
        assert np.array_equal(a, b), f"step {t}: {name} differs: {a} vs {b}"
    assert got[4].keys() == ref[4].keys(), t
    for key in ref[4]:
        assert np.array_equal(np.asarray(got[4][key]), np.asarray(ref[4][key])), (t, key)


def test_add_info_equals_gymnasiums():
    """The faster info batching gives gymnasium's result: keys and their order, dtypes, masks,
    nested dicts, final_obs, worlds missing a key."""
    vec = BatchedVectorEnv("SECR-Bend-v0", 3)
    infos = [
        {"a": 1.5, "b": True, "c": np.arange(3.0), "d": np.float32(2), "e": "x", "n": {"m": 1}},
        {"b": False, "final_obs": np.ones(2), "a": -2.0, "f": 7},
        {"c": np.ones(3), "n": {"m": 3, "k": 0.5}, "e": None},
    ]
    ours, theirs = {}, {}
    for i, info in enumerate(infos):
        ours = vec._add_info(ours, info, i)
        theirs = gym.vector.VectorEnv._add_info(vec, theirs, info, i)
    assert list(ours) == list(theirs)

    def same(x, y):
        if isinstance(x, dict):
            return list(x) == list(y) and all(same(x[k], y[k]) for k in x)
        return (
            x.dtype == y.dtype
            and x.shape == y.shape
            and all(np.array_equal(np.asarray(u), np.asarray(v)) for u, v in zip(x, y, strict=True))
        )

    assert all(same(ours[k], theirs[k]) for k in ours)
    vec.close()


def test_cpu_grasp_episode_with_contacts_is_bit_identical():
    """Grasp episodes (random objects, sizes, masses, poses per world) through release, hold,
    loss of the object (terminated) and the autoreset that follows."""
    k, steps = 3, 200  # every world holds after release; world 0 lets go at step 170
    vec = BatchedVectorEnv("SECR-Grasp-v0", k, backend="cpu")
    ref = _sync("SECR-Grasp-v0", k)
    got_reset, ref_reset = vec.reset(seed=3), ref.reset(seed=3)
    assert np.array_equal(got_reset[0], ref_reset[0])
    assert list(got_reset[1]["object"]) == list(ref_reset[1]["object"])
    assert len(set(got_reset[1]["object"])) > 1  # the worlds really run different models
    rng = np.random.default_rng(0)
    max_contacts, successes, terminations, autoresets = 0, 0, 0, 0
    info = ref_reset[1]
    for t in range(steps):
        a = _scripted_from_info(info, rng, "secr")
        if t >= 170:
            a[0] = -1.0  # servos to rest: the object falls, the episode terminates
        got, exp = vec.step(a), ref.step(a)
        _assert_same_step(got, exp, t)
        info = exp[4]
        max_contacts = max(max_contacts, int(got[4]["contacts"].max()))
        successes += int(np.sum(got[4]["is_success"]))
        terminations += int(np.sum(got[2]))
        autoresets += int(np.sum(got[4]["time"] == 0.0))
    assert max_contacts >= 3  # the episode has robot-object contacts
    assert successes >= 1  # held after the support was released
    assert terminations >= 1  # then lost
    assert autoresets >= 1  # and the autoreset happened in the window
    assert vec.serial_fallbacks == 0  # every step went through the batched call
    vec.close()
    ref.close()


@pytest.mark.parametrize("nthread", [1, 2])
@pytest.mark.parametrize("env_id", ["SECR-Bend-v0", "CCECR-Contract-v0"])
def test_cpu_autoreset_and_success_like_sync_vector_env(env_id, nthread):
    """Short episodes: NEXT_STEP autoreset, info masks and is_success as SyncVectorEnv."""
    k = 3
    vec = BatchedVectorEnv(
        env_id, k, backend="cpu", backend_options={"nthread": nthread}, max_episode_steps=6
    )
    ref = _sync(env_id, k, max_episode_steps=6)
    assert vec.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    assert np.array_equal(
        vec.reset(seed=[7, None, 9])[0][[0, 2]], ref.reset(seed=[7, 8, 9])[0][[0, 2]]
    )
    vec.reset(seed=11)
    ref.reset(seed=11)
    rng = np.random.default_rng(1)
    truncations = 0
    for t in range(20):
        a = rng.uniform(-1.5, 1.5, (k, 3))  # out-of-range values are clipped per world
        got, exp = vec.step(a), ref.step(a)
        _assert_same_step(got, exp, t)
        truncations += int(got[3].sum())
    assert truncations == 3 * k  # steps 6, 13, 20 end an episode in every world
    vec.close()
    ref.close()


def test_cpu_divergence_falls_back_to_the_single_env_code():
    """A world that blows up is stepped serially: sim_unstable, truncated, same state."""
    k = 2
    vec = BatchedVectorEnv("SECR-Bend-v0", k, backend="cpu")
    ref = _sync("SECR-Bend-v0", k)
    vec.reset(seed=0)
    ref.reset(seed=0)
    for envs in (vec.worlds, [e.unwrapped for e in ref.envs]):
        envs[1].data.qvel[:] = 1e12  # MuJoCo resets this world with a warning at once
    a = np.zeros((k, 3))
    got, exp = vec.step(a), ref.step(a)
    _assert_same_step(got, exp, 0)
    assert list(got[3]) == [False, True] and bool(got[4]["sim_unstable"][1])
    assert vec.serial_fallbacks == 1
    _assert_same_step(vec.step(a), ref.step(a), 1)  # the autoreset of world 1
    vec.close()
    ref.close()


def _scripted_from_info(info: dict, rng: np.random.Generator, variant: str) -> np.ndarray:
    """The scripted grasp of each world's object at its time (both read from ``info``, so the
    worlds' envs are not read), plus noise of std 0.02 on every servo."""
    acts = [
        GraspPolicy.for_object(obj, variant).action_at(t) + rng.normal(0.0, 0.02, 3)
        for obj, t in zip(info["object"], info["time"], strict=True)
    ]
    return np.asarray(acts, dtype=np.float32)


# Short episodes (release at 1.5 s) so that each run covers wrap, release, hold, loss and the
# autoreset; the second case ends its episodes by the time limit (truncation) instead.
BATCHED_CASES = [
    ("SECR-Grasp-v0", {"grasp_time_s": 1.5, "hold_time_s": 1.0, "max_episode_steps": 150}, 300),
    ("SECR-Grasp-v0", {"observation": "object", "max_episode_steps": 60}, 130),
    (
        "CCECR-Grasp-v0",
        {"grasp_time_s": 1.5, "hold_time_s": 1.0, "w_control": 0.5, "w_reach": 0.1}
        | {"w_wrap": 0.2, "w_motion": 0.1, "w_effort": 0.1, "w_squeeze": 0.1}  # every dense term
        | {"size_range": (0.95, 1.12)},  # a task parameter the batched task must carry over
        200,
    ),
]


@pytest.mark.parametrize(("env_id", "kwargs", "steps"), BATCHED_CASES)
def test_cpu_batched_grasp_task_is_bit_identical(env_id, kwargs, steps):
    """The grasp task's array code on K worlds of the batch against K separate single
    envs: observations, rewards, terminated, truncated and every info entry bit for bit."""
    k = 3
    variant = "ccecr" if env_id.startswith("CCECR") else "secr"
    vec = BatchedVectorEnv(env_id, k, backend="cpu", **kwargs)
    ref = _sync(env_id, k, **kwargs)
    got_reset, (obs_ref, info) = vec.reset(seed=3), ref.reset(seed=3)
    assert np.array_equal(got_reset[0], obs_ref)
    rng = np.random.default_rng(0)
    seen = dict.fromkeys(("contact", "success", "ended", "autoreset"), 0)
    for t in range(steps):
        a = _scripted_from_info(info, rng, variant)
        got, exp = vec.step(a), ref.step(a)
        _assert_same_step(got, exp, t)
        info = exp[4]
        seen["contact"] += int(np.sum(info["contacts"] > 0))
        seen["success"] += int(np.sum(info["is_success"]))
        seen["ended"] += int(np.sum(exp[2] | exp[3]))
        seen["autoreset"] += int(np.sum(info["time"] == 0.0))
    if kwargs.get("observation") != "object":
        assert seen["contact"] > 0 and seen["success"] > 0, seen
    assert seen["ended"] >= k and seen["autoreset"] >= k, seen
    assert vec.serial_fallbacks == 0
    vec.close()
    ref.close()


def test_cpu_sensor_overflow_reads_the_contact_lists(monkeypatch):
    """With 2 contact-sensor slots a wrap has more robot contacts than slots: those steps read
    the contact lists instead, and the results stay bit-identical to the single envs."""
    import secr_env.tasks.grasp as task_grasp

    monkeypatch.setattr(task_grasp, "CONTACT_SENSOR_SLOTS", 2)
    k = 2
    kwargs = {"grasp_time_s": 1.5, "hold_time_s": 1.0, "max_episode_steps": 120}
    vec = BatchedVectorEnv("SECR-Grasp-v0", k, backend="cpu", **kwargs)
    ref = _sync("SECR-Grasp-v0", k, **kwargs)
    vec.reset(seed=5)
    _, info = ref.reset(seed=5)
    rng = np.random.default_rng(1)
    most = 0
    for t in range(120):
        a = _scripted_from_info(info, rng, "secr")
        got, exp = vec.step(a), ref.step(a)
        _assert_same_step(got, exp, t)
        info = exp[4]
        most = max(most, int(info["contacts"].max()))
    assert most > 2, most
    assert vec.sensor_overflows > 0
    vec.close()
    ref.close()


def test_cpu_batched_grasp_divergence_is_the_single_envs():
    """A world that blows up: the serial fallback, then the vectorised task reports it as the
    single env does (sim_unstable, truncated, reward 0), then the autoreset."""
    k = 2
    vec = BatchedVectorEnv("SECR-Grasp-v0", k, backend="cpu")
    ref = _sync("SECR-Grasp-v0", k)
    vec.reset(seed=0)
    ref.reset(seed=0)
    for envs in (vec.worlds, [e.unwrapped for e in ref.envs]):
        envs[1].data.qvel[:] = 1e12
    a = np.zeros((k, 3))
    got, exp = vec.step(a), ref.step(a)
    _assert_same_step(got, exp, 0)
    assert list(got[3]) == [False, True] and bool(got[4]["sim_unstable"][1])
    assert vec.serial_fallbacks == 1
    for t in range(1, 4):
        _assert_same_step(vec.step(a), ref.step(a), t)
    vec.close()
    ref.close()


def test_cpu_step_results_are_not_overwritten_by_the_next_step():
    """The cpu backend hands the task views of the batch's memory; what a step returned must
    stay as it was after the next step (the task copies what it returns)."""
    import copy

    vec = BatchedVectorEnv("SECR-Grasp-v0", 2)
    try:
        vec.reset(seed=3)
        rng = np.random.default_rng(0)
        obs, rew, _, _, info = vec.step(rng.uniform(-1, 1, (2, 3)))
        kept = copy.deepcopy((obs, rew, info))
        obs2, *_ = vec.step(rng.uniform(-1, 1, (2, 3)))
        assert not np.array_equal(obs2, kept[0])  # the state did move
        assert np.array_equal(obs, kept[0]) and np.array_equal(rew, kept[1])
        for key, value in kept[2].items():
            assert np.array_equal(info[key], value), key
    finally:
        vec.close()


def test_batched_bad_actions_raise():
    vec = BatchedVectorEnv("SECR-Grasp-v0", 2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match="NaN"):
        vec.step(np.array([[0.0, 0.0, np.inf], [0.0, 0.0, 0.0]]))
    vec.close()


def test_make_vec_entry_point_and_spaces():
    envs = gym.make_vec("CCECR-Bend-v0", num_envs=2, vectorization_mode="vector_entry_point")
    assert isinstance(envs, BatchedVectorEnv)
    assert envs.metadata["backend"] == "cpu"
    assert envs.worlds[0].params.k == 1.0  # the CCECR preset, not the SECR one
    assert envs.envs[0].spec.max_episode_steps == 200
    single = gym.make("CCECR-Bend-v0")
    assert envs.single_observation_space == single.observation_space
    assert envs.action_space.shape == (2, 3)
    obs, _ = envs.reset(seed=0)
    assert envs.observation_space.contains(obs)
    envs.close()


def test_bad_input_raises_naming_the_parameter():
    with pytest.raises(ValueError, match="num_envs"):
        BatchedVectorEnv("SECR-Bend-v0", 0)
    with pytest.raises(ValueError, match="backend"):
        BatchedVectorEnv("SECR-Bend-v0", 2, backend="gpu")
    with pytest.raises(ValueError, match="nthread"):
        BatchedVectorEnv("SECR-Bend-v0", 2, backend_options={"nthread": 0})
    with pytest.raises(ValueError, match="device"):
        BatchedVectorEnv("SECR-Bend-v0", 2, backend_options={"device": "cuda"})
    with pytest.raises(ValueError, match="render_mode"):
        BatchedVectorEnv("SECR-Bend-v0", 2, render_mode="rgb_array")
    envs = BatchedVectorEnv("SECR-Bend-v0", 2)
    envs.reset(seed=0)
    with pytest.raises(ValueError, match="actions shape"):
        envs.step(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="NaN"):
        envs.step(np.full((2, 3), np.nan))
    envs.close()


def test_sb3_adapter_equals_dummy_vec_env():
    from stable_baselines3.common.vec_env import DummyVecEnv

    from secr_env.vector import SB3BatchedVecEnv

    k, kw = 2, {"max_episode_steps": 4}
    ours = SB3BatchedVecEnv(BatchedVectorEnv("SECR-Contract-v0", k, **kw))
    ref = DummyVecEnv([lambda: gym.make("SECR-Contract-v0", **kw) for _ in range(k)])
    ours.seed(5)
    ref.seed(5)
    assert np.array_equal(ours.reset(), ref.reset())
    rng = np.random.default_rng(2)
    dones = 0
    for t in range(10):
        a = rng.uniform(-1, 1, (k, 3)).astype(np.float32)
        o1, r1, d1, i1 = ours.step(a)
        o2, r2, d2, i2 = ref.step(a)
        assert np.array_equal(o1, o2) and np.array_equal(r1, r2) and np.array_equal(d1, d2), t
        assert r1.dtype == r2.dtype and d1.dtype == d2.dtype
        for a_info, b_info in zip(i1, i2, strict=True):
            assert a_info.keys() == b_info.keys(), t
            for key in b_info:
                assert np.array_equal(a_info[key], b_info[key]), (t, key)
        dones += int(d1.sum())
    assert dones == 2 * k  # steps 4 and 8
    assert ours.env_method("robot_length") == ref.env_method("robot_length")
    assert ours.get_attr("render_mode") == [None, None]
    ours.close()


def _tiny_ppo_hyperparams(tmp_path, n_steps: int):
    """A hyperparameter YAML for a PPO run of a few seconds: ``n_steps`` per update, tiny nets."""
    hp = tmp_path / "tiny.yml"
    hp.write_text(
        f"default:\n  policy: MlpPolicy\n  n_timesteps: 1000\n  n_steps: {n_steps}\n"
        f"  batch_size: {n_steps}\n  n_epochs: 1\n  normalize: false\n"
        "  policy_kwargs: 'dict(net_arch=dict(pi=[16], vf=[16]))'\n"
    )
    return hp


def test_train_cli_runs_with_vec_backend_cpu(tmp_path):
    pytest.importorskip("stable_baselines3")
    pytest.importorskip("yaml")
    from secr_env.training.cli import main

    hp = _tiny_ppo_hyperparams(tmp_path, 64)
    argv = ["--env", "SECR-Bend-v0", "--algo", "ppo", "--timesteps", "256", "--n-envs", "2"]
    argv += ["--vec-backend", "cpu", "--conf-file", str(hp), "--log-dir", str(tmp_path)]
    argv += ["--env-kwargs", '{"max_episode_steps": 50}', "--no-progress", "--seed", "1"]
    # with observation normalisation and evaluations: SB3 copies the statistics into the
    # evaluation env wrapper by wrapper, so its wrappers must match the batched env's
    argv += ["--normalize", "--eval-freq", "128", "--eval-episodes", "2"]
    assert main(argv) == 0
    run = tmp_path / "SECR-Bend-v0_ppo_s1"
    assert (run / "final_model.zip").exists()
    import json

    assert json.loads((run / "config.json").read_text())["args"]["vec_backend"] == "cpu"
    assert list(np.load(run / "evaluations.npz")["timesteps"]) == [128, 256]


def test_train_cli_runs_every_task_batched(tmp_path):
    pytest.importorskip("stable_baselines3")
    pytest.importorskip("yaml")
    from secr_env.training.cli import main

    hp = _tiny_ppo_hyperparams(tmp_path, 32)
    common = ["--algo", "ppo", "--timesteps", "128", "--n-envs", "2", "--vec-backend", "cpu"]
    common += ["--conf-file", str(hp), "--log-dir", str(tmp_path), "--no-progress"]
    common += ["--env-kwargs", '{"max_episode_steps": 20}', "--seed", "1"]
    for env_id in ("SECR-Grasp-v0", "SECR-Bend-v0"):  # every task runs batched
        assert main(["--env", env_id, *common]) == 0
        assert (tmp_path / f"{env_id}_ppo_s1" / "final_model.zip").exists()


# --- MuJoCo Warp ------------------------------------------------------------------------------
warp_only = pytest.mark.skipif(not HAS_WARP, reason="needs secr-env[warp] (mujoco-warp)")


@warp_only
def test_warp_rejects_per_world_collision_filters():
    vec = BatchedVectorEnv(
        "SECR-Grasp-v0", 2, backend="warp", backend_options={"device": "cpu"}, multiccd=False
    )
    vec.worlds[1].model.geom_contype[vec.worlds[1].objects["box"].geom] = 0
    with pytest.raises(NotImplementedError, match="geom_contype"):
        vec.backend.models_changed([1])
    vec.close()


@warp_only
@pytest.mark.slow
def test_warp_cpu_device_gives_each_world_its_own_object():
    """object="random" on Warp: 4 worlds, 4 objects (seeds 8-11 draw all four), 3 control
    steps of the approach (no contact yet) against C; tolerances as the bend test's below."""
    k = 4
    vec = BatchedVectorEnv(
        "SECR-Grasp-v0", k, backend="warp", backend_options={"device": "cpu"}, multiccd=False
    )
    ref = _sync("SECR-Grasp-v0", k, multiccd=False)
    _, info = vec.reset(seed=8)
    _, info_ref = ref.reset(seed=8)
    assert list(info["object"]) == list(info_ref["object"])
    assert len(set(info["object"])) == 4, info["object"]
    for t in range(3):
        a = [
            GraspPolicy.for_object(obj, "secr").action_at(time)
            for obj, time in zip(info_ref["object"], info_ref["time"], strict=True)
        ]
        a = np.stack(a).astype(np.float32)
        got, exp = vec.step(a), ref.step(a)
        info_ref = exp[4]
        np.testing.assert_allclose(got[0], exp[0], rtol=1e-4, atol=5e-3, err_msg=f"step {t}")
        np.testing.assert_allclose(got[4]["object_pos"], exp[4]["object_pos"], rtol=0, atol=1e-5)
        np.testing.assert_allclose(got[4]["tip_pos"], exp[4]["tip_pos"], rtol=0, atol=1e-5)
    assert vec.serial_fallbacks == 0
    vec.close()


@warp_only
@pytest.mark.slow
def test_warp_cpu_device_matches_single_envs_without_contacts():
    """Warp's CPU device, 2 worlds, 5 control steps of random actions from reset (no contact).

    The first Warp call compiles its kernels (minutes on 2 cores; cached in ~/.cache/warp).
    """
    k = 2
    kw = {"multiccd": False}  # no contact here; the same Warp kernels as the grasp test
    vec = BatchedVectorEnv(
        "SECR-Bend-v0", k, backend="warp", backend_options={"device": "cpu"}, **kw
    )
    ref = _sync("SECR-Bend-v0", k, **kw)
    vec.reset(seed=1)
    ref.reset(seed=1)
    tip = slice(-12, -9)  # tip position block of the Bend observation (then axis, task)
    rng = np.random.default_rng(0)
    for t in range(5):
        a = rng.uniform(-1, 1, (k, 3)).astype(np.float32)
        got, exp = vec.step(a), ref.step(a)
        # float32 kernels: angles ~1e-6 rad, rates ~1e-4 rad/s, tensions ~1e-3 N measured
        np.testing.assert_allclose(got[0], exp[0], rtol=1e-4, atol=5e-3, err_msg=f"step {t}")
        np.testing.assert_allclose(got[0][:, tip], exp[0][:, tip], rtol=0, atol=1e-5)
        np.testing.assert_allclose(got[1], exp[1], rtol=0, atol=1e-4)
        assert np.array_equal(got[3], exp[3]) and np.array_equal(got[4]["time"], exp[4]["time"])
    assert vec.serial_fallbacks == 0
    vec.close()


@warp_only
@pytest.mark.slow
def test_warp_cpu_device_grasp_episode_agrees_step_by_step():
    """Warp in contact, teacher-forced along a C MuJoCo cylinder grasp (2 worlds, steps 80-200:
    contact onset, wrap, release at 150, hold), one point per convex pair (multiccd=False).

    Every control step starts Warp from C's exact episode state (secr_env.analysis.
    backend_agreement). Measured on this machine (one free body for the four objects), steps
    80-200, over the rows where both found the same contacts: tip median 0.3 um, 95th
    percentile 10 um, max 0.37 mm (one row of the hold, step 194; the next 0.19 mm); 3 of 240
    rows differ in contact count (a grazing contact, |dist| ~ 0, found by one and not the
    other). The median and 95th percentile are bounded at about 3x what was measured (float32
    in a stiff chain: a step's rounding is amplified by the solver), the maximum, a single row
    of a heavy tail, at about 3x its value; a wrong contact model misses the median and the
    percentile by orders of magnitude: with multiccd on, Warp's cylinder multi-contact gives a
    tip median of 0.89 mm and 257 of 332 rows with other contacts.
    """
    from secr_env.analysis.backend_agreement import measure_agreement

    rep = measure_agreement(
        "SECR-Grasp-v0",
        backend="warp",
        num_envs=2,
        seed=20,
        start_step=80,
        end_step=200,
        backend_options={"device": "cpu"},
        object="cylinder",
        multiccd=False,
    )
    s = rep.summary()
    assert rep.step.size == 2 * 120 and s["rows_in_contact"] >= 0.8 * rep.step.size, s
    assert s["rows_flags_differ"] == 0, s  # terminated, truncated, is_success
    assert s["rows_contact_count_differs"] <= 0.05 * rep.step.size, s
    assert s["tip_err_m_median"] <= 1e-6, s
    assert s["tip_err_m_p95"] <= 3e-5, s
    assert s["tip_err_m_max"] <= 1e-3, s
    assert s["object_err_m_max"] <= 1e-3, s
    assert s["tip_err_m_max_all_rows"] <= 2e-3, s
    assert s["reward_err_median"] <= 1e-4, s


@warp_only
def test_warp_warns_about_cylinder_multiccd():
    with pytest.warns(UserWarning, match="multiccd=False"):
        vec = BatchedVectorEnv(
            "SECR-Grasp-v0", 1, backend="warp", backend_options={"device": "cpu"}
        )
    vec.close()
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        BatchedVectorEnv(
            "SECR-Grasp-v0",
            1,
            backend="warp",
            backend_options={"device": "cpu"},
            multiccd=False,
        ).close()


def test_cylinder_multiccd_pairs_are_the_non_adjacent_disks():
    from secr_env.vector.diagnostics import cylinder_multiccd_pairs

    m = gym.make("SECR-Bend-v0").unwrapped.model
    pairs = cylinder_multiccd_pairs(m)
    n = sum(m.geom(g).name.endswith("_shell") for g in range(m.ngeom))
    assert len(pairs) == n * (n - 1) // 2 - (n - 1)  # adjacent disks are excluded
    assert cylinder_multiccd_pairs(gym.make("SECR-Bend-v0", multiccd=False).unwrapped.model) == []


def test_measure_agreement_rejects_bad_arguments():
    from secr_env.analysis.backend_agreement import measure_agreement

    with pytest.raises(ValueError, match="object='random'"):
        measure_agreement(backend="cpu")
    with pytest.raises(ValueError, match="end_step"):
        measure_agreement(backend="cpu", object="box", start_step=5, end_step=5)
    with pytest.raises(ValueError, match="env_id"):
        measure_agreement("SECR-Bend-v0", backend="cpu", object="box")


def test_measure_agreement_cpu_backend_is_exact():
    """The cpu backend, teacher-forced through contact onset: zero error on every row."""
    from secr_env.analysis.backend_agreement import measure_agreement

    # the scripted cylinder grasp first touches at steps 94 (seed 20) and 95 (seed 21)
    rep = measure_agreement(backend="cpu", start_step=90, end_step=100, object="cylinder")
    assert rep.in_contact.any()
    for name in ("qpos_err", "tip_err_m", "object_err_m", "reward_err"):
        assert np.all(getattr(rep, name) == 0.0), name
    assert rep.flags_equal.all() and rep.same_contacts.all()


@warp_only
def test_warp_non_finite_world_is_truncated():
    """A NaN in one world's device state: that world ends its episode as a diverged single
    env does (truncated, sim_unstable, reward 0, finite observation); the other steps on."""
    k = 2
    vec = BatchedVectorEnv(
        "SECR-Grasp-v0",
        k,
        backend="warp",
        backend_options={"device": "cpu"},
        multiccd=False,
    )
    vec.reset(seed=0)
    a = np.zeros((k, 3), dtype=np.float32)
    vec.step(a)
    qpos = vec.backend._d.qpos.numpy()
    qpos[1, 0] = np.nan
    vec.backend._d.qpos.assign(qpos)
    obs, reward, terminated, truncated, info = vec.step(a)
    assert list(truncated) == [False, True] and not terminated.any()
    assert list(info["sim_unstable"]) == [False, True] and reward[1] == 0.0
    assert np.all(np.isfinite(obs))
    obs, _, _, truncated, info = vec.step(a)  # the autoreset of world 1
    assert info["time"][1] == 0.0 and not truncated.any()
    vec.close()
