"""NumPy policy files: format, validation, export from SB3, and the shipped grasp policy."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

import secr_env  # noqa: F401
from secr_env.policies.trained import SHIPPED, MlpActor, load_shipped, shipped_path


def _actor(**over) -> MlpActor:
    rng = np.random.default_rng(0)
    kw = dict(
        weights=(rng.normal(size=(8, 5)), rng.normal(size=(3, 8))),
        biases=(rng.normal(size=8), rng.normal(size=3)),
        activation="tanh",
        squash=False,
        obs_mean=rng.normal(size=5),
        obs_var=rng.uniform(0.5, 2.0, size=5),
        clip_obs=10.0,
        epsilon=1e-8,
        action_low=-np.ones(3),
        action_high=np.ones(3),
        metadata={"env_id": "X"},
    )
    kw.update(over)
    return MlpActor(**kw)


def test_act_matches_hand_computation_and_clips():
    a = _actor()
    obs = np.arange(5.0)
    z = (obs - a.obs_mean) / np.sqrt(a.obs_var + a.epsilon)
    expected = np.clip(a.weights[1] @ np.tanh(a.weights[0] @ z + a.biases[0]) + a.biases[1], -1, 1)
    np.testing.assert_allclose(a.act(obs), expected, rtol=1e-6)
    assert a.act(obs).dtype == np.float32
    assert a.act(np.stack([obs, obs])).shape == (2, 3)


def test_squashed_actor_stays_inside_the_bounds():
    lo, hi = np.array([-1.0, 0.0, 2.0]), np.array([1.0, 1.0, 4.0])
    a = _actor(squash=True, action_low=lo, action_high=hi)
    acts = a.act(np.random.default_rng(1).normal(scale=100, size=(50, 5)))
    assert np.all(acts >= a.action_low - 1e-6) and np.all(acts <= a.action_high + 1e-6)


@pytest.mark.parametrize(
    "over, match",
    [
        ({"activation": "gelu"}, "activation"),
        ({"biases": (np.zeros(7), np.zeros(3))}, "layer 0"),
        ({"action_low": -np.ones(2), "action_high": np.ones(2)}, "action dimension"),
    ],
)
def test_invalid_actor_raises(over, match):
    with pytest.raises(ValueError, match=match):
        _actor(**over)


def test_bad_observations_raise():
    a = _actor()
    with pytest.raises(ValueError, match="obs shape"):
        a.act(np.zeros(4))
    with pytest.raises(ValueError, match="NaN"):
        a.act(np.array([0, 0, np.nan, 0, 0]))


def test_file_round_trip_and_corrupt_files(tmp_path):
    a = _actor()
    path = tmp_path / "p.npz"
    np.savez_compressed(path, **a.arrays())
    b = MlpActor.load(path)
    obs = np.linspace(-1, 1, 5)
    np.testing.assert_array_equal(a.act(obs), b.act(obs))
    assert b.metadata == {"env_id": "X"}
    truncated = tmp_path / "t.npz"
    truncated.write_bytes(path.read_bytes()[: len(path.read_bytes()) // 2])
    with pytest.raises(ValueError, match="not a valid secr-env policy file"):
        MlpActor.load(truncated)
    with pytest.raises(FileNotFoundError):
        MlpActor.load(tmp_path / "missing.npz")
    with pytest.raises(ValueError, match="env_id"):
        shipped_path("CCECR-Bend-v0")


@pytest.mark.parametrize("algo", ["ppo", "sac", "td3"])
def test_export_matches_sb3_predict(tmp_path, algo):
    """The exported actor reproduces SB3's deterministic ``predict`` to float32 precision
    (1e-5: torch computes in float32, the actor in float64)."""
    pytest.importorskip("stable_baselines3")
    import torch
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from secr_env.training.checkpoints import algo_class
    from secr_env.training.export import export_policy

    torch.manual_seed(0)
    venv = VecNormalize(DummyVecEnv([lambda: gym.make("SECR-Bend-v0", max_episode_steps=20)]))
    kw = {"policy_kwargs": {"net_arch": [16, 16]}}
    if algo != "ppo":
        kw["buffer_size"] = 100
    model = algo_class(algo)("MlpPolicy", venv, seed=0, **kw)
    obs = venv.reset()
    for _ in range(30):  # gather some VecNormalize statistics
        obs, *_ = venv.step(np.array([venv.action_space.sample()]))
    # Perturb the weights away from their (partly zero) initialisation.
    with torch.no_grad():
        for p in model.policy.parameters():
            p.add_(0.3 * torch.randn_like(p))
    model.save(tmp_path / "m.zip")
    from secr_env.training.checkpoints import save_vecnormalize_atomic

    save_vecnormalize_atomic(venv, tmp_path / "vecnormalize.npz")
    actor = export_policy(tmp_path / "m.zip", tmp_path / "m.npz", {"env_id": "SECR-Bend-v0"})
    assert MlpActor.load(tmp_path / "m.npz").metadata["algo"] == algo
    env = gym.make("SECR-Bend-v0")
    raw, _ = env.reset(seed=3)
    venv.training = False
    from secr_env.policies import Policy
    from secr_env.training.evaluation import SB3Policy

    sb3 = SB3Policy(model, venv)
    assert isinstance(sb3, Policy)
    for _ in range(10):
        expected = model.predict(venv.normalize_obs(raw[None]), deterministic=True)[0][0]
        np.testing.assert_allclose(actor.act(raw), expected, atol=1e-5)
        np.testing.assert_array_equal(sb3.act(raw, {}), expected)
        assert sb3.act(raw, {}).dtype == np.float32 and sb3.act(raw, {}).shape == (3,)
        raw, *_ = env.step(expected)
    with pytest.raises(ValueError, match=".npz"):
        export_policy(tmp_path / "m.zip", tmp_path / "m.zip")


# --- the shipped grasp policy ---------------------------------------------------------------
# Per shipped id: its action for the observation linspace(-1, 1) and its first action of the
# episode with seed 1000, recorded when it was shipped.
SHIPPED_ACTIONS = {
    "SECR-Grasp-v0": (
        [0.06667780131101608, 0.1383618414402008, -0.3453885316848755],
        [0.710501492023468, -0.0005383729585446417, -0.0734814703464508],
    ),
    "CCECR-Grasp-v0": (
        [-0.8207197785377502, -1.0, 0.6310551762580872],
        [-0.6494722962379456, -0.2674393355846405, 0.018072109669446945],
    ),
}


def test_every_shipped_policy_has_recorded_actions():
    assert set(SHIPPED_ACTIONS) == set(SHIPPED)


@pytest.mark.parametrize("env_id", sorted(SHIPPED_ACTIONS))
def test_shipped_grasp_policy_gives_the_actions_it_always_gave(env_id):
    """The shipped file loads and gives the actions recorded when it was shipped (float32 of a
    float64 forward pass; 1e-6 allows another BLAS's rounding)."""
    from secr_env.policies import Policy, run_episode

    actor = load_shipped(env_id)
    assert isinstance(actor, Policy)
    obs = np.linspace(-1, 1, actor.obs_dim)
    expected, first_expected = SHIPPED_ACTIONS[env_id]
    np.testing.assert_allclose(actor.act(obs), expected, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(actor.act(obs, {"time": 0.0}), actor.act(obs))
    env = gym.make(env_id, **actor.metadata["env_kwargs"])
    first = []
    run_episode(env, actor, seed=1000, max_steps=1, on_step=lambda s: first.append(s.action))
    np.testing.assert_allclose(first[0], first_expected, rtol=0, atol=1e-6)


def test_loaded_policies_are_policies(tmp_path):
    from secr_env.policies import Policy
    from secr_env.training.evaluation import load_policy

    loaded = load_policy("shipped", "SECR-Grasp-v0")
    assert isinstance(loaded, Policy) and loaded.env_id == "SECR-Grasp-v0"
    assert loaded.env_kwargs == {}  # the registered env: full observation, random object
    obs = np.linspace(-1, 1, load_shipped("SECR-Grasp-v0").obs_dim)
    np.testing.assert_array_equal(loaded.act(obs), load_shipped("SECR-Grasp-v0").act(obs))
    with pytest.raises(ValueError, match="env id"):
        load_policy("shipped")
    with pytest.raises(FileNotFoundError):
        load_policy(tmp_path / "missing.npz")


def test_shipped_policies_fit_their_env():
    for env_id in SHIPPED:
        actor = load_shipped(env_id)
        env = gym.make(env_id, **actor.metadata["env_kwargs"])
        assert actor.obs_dim == env.observation_space.shape[0]
        assert actor.act_dim == env.action_space.shape[0]
        assert shipped_path(env_id).stat().st_size < 2_000_000
        assert actor.metadata["env_id"] == env_id
        json.dumps(actor.metadata)


# Episodes of the shipped policy re-run here: seeds 1000..1019 (held out from training, whose
# env seeds start at 0 and evaluation seeds at 10000). Same code on the same CPU reproduces the
# recorded count exactly; another CPU or MuJoCo build can round differently, and a grasp on the
# edge can then flip. The margin allows 3 of 20 episodes (0.15) to flip before the test fails.
SHIPPED_TEST_SEEDS = 20
SHIPPED_MARGIN = 0.15


@pytest.mark.slow
@pytest.mark.parametrize("env_id", sorted(SHIPPED))
def test_shipped_grasp_policy_reaches_its_recorded_success_rate(env_id):
    from secr_env.training.evaluation import evaluate

    actor = load_shipped(env_id)
    recorded = actor.metadata["test_seeds"]
    assert recorded["seed"] == 1000 and recorded["episodes"] == SHIPPED_TEST_SEEDS
    r = evaluate("shipped", env_id, episodes=SHIPPED_TEST_SEEDS, seed=1000)
    assert r["success_rate"] >= recorded["success_rate"] - SHIPPED_MARGIN, r
    # and it is a real policy: random actions held none of 400 SECR held-out objects
    # (docs/history.md) and of 200 CCECR ones (docs/training.md), so 5 of 20 cannot be luck
    assert r["success_rate"] >= 0.25, r


def test_evaluate_cli_runs_the_shipped_policy(capsys):
    from secr_env.cli import main

    argv = ["evaluate", "--model", "shipped", "--env", "SECR-Grasp-v0", "--episodes", "1"]
    assert main([*argv, "--seed", "1000", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["episodes"] == 1 and report["model"].endswith("SECR-Grasp-v0_ppo.npz")
    assert report["objects"] and report["mean_length"] >= 150


def test_evaluate_applies_reset_options_to_every_episode(capsys):
    from secr_env.cli import main
    from secr_env.training.evaluation import evaluate

    kw = {"object": "random"}
    r = evaluate(
        "shipped",
        "SECR-Grasp-v0",
        episodes=2,
        seed=1000,
        env_kwargs=kw,
        reset_options={"object": "cylinder"},
    )
    assert r["objects"] == ["cylinder", "cylinder"] and r["reset_options"] == {"object": "cylinder"}
    # a random object can be the mouse, whose mesh keeps its size: refused at the first reset
    with pytest.raises(ValueError, match="size_scale.*mouse"):
        evaluate(
            "shipped", "SECR-Grasp-v0", episodes=50, seed=1000, reset_options={"size_scale": 1.1}
        )
    with pytest.raises(ValueError, match="reset_options"):
        evaluate("shipped", "SECR-Grasp-v0", episodes=1, reset_options="size_scale=1.1")
    argv = ["evaluate", "shipped", "--env", "SECR-Grasp-v0", "--reset-options", '{"size_scale": 9}']
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("secr-env: error:") and "size_scale" in err[0]


class _Payload:
    """Unpickling this creates a marker file: a harmless stand-in for planted code."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (open, (self.marker, "w"))


def _tiny_model(tmp_path, normalize=True):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    venv = make_vec_env(lambda: gym.make("SECR-Bend-v0"), n_envs=1)
    if normalize:
        venv = VecNormalize(venv)
    model = PPO("MlpPolicy", venv, n_steps=16, batch_size=16, seed=0)
    venv.reset()
    for _ in range(5):
        venv.step(np.array([venv.action_space.sample()]))
    model.save(tmp_path / "m.zip")
    return model, venv


def test_pickled_statistics_next_to_a_model_are_never_loaded_implicitly(tmp_path):
    import pickle

    from secr_env.training.checkpoints import load_vecnormalize_stats
    from secr_env.training.export import export_policy

    _tiny_model(tmp_path, normalize=False)
    marker = tmp_path / "payload-ran"
    (tmp_path / "vecnormalize.pkl").write_bytes(pickle.dumps(_Payload(marker)))
    assert load_vecnormalize_stats(tmp_path / "m.zip") is None
    export_policy(tmp_path / "m.zip", tmp_path / "out.npz", {"env_id": "SECR-Bend-v0"})
    assert not marker.exists()
    # Named explicitly, a .pkl is unpickled (the user's choice): here it is not a VecNormalize.
    with pytest.raises(ValueError, match="not a valid pickled VecNormalize"):
        load_vecnormalize_stats(tmp_path / "m.zip", tmp_path / "vecnormalize.pkl")


def test_normalisation_statistics_round_trip_without_pickle(tmp_path):
    from secr_env.training.checkpoints import (
        NormalizationStats,
        load_vecnormalize_stats,
        save_vecnormalize_atomic,
    )

    _, venv = _tiny_model(tmp_path)
    save_vecnormalize_atomic(venv, tmp_path / "vecnormalize.npz")
    stats = load_vecnormalize_stats(tmp_path / "m.zip")
    obs = np.random.default_rng(0).normal(size=(2, venv.observation_space.shape[0]))
    np.testing.assert_array_equal(stats.normalize_obs(obs), venv.normalize_obs(obs))
    again = stats.to_vecnormalize(venv.venv)
    np.testing.assert_array_equal(again.obs_rms.var, venv.obs_rms.var)
    assert again.obs_rms.count == venv.obs_rms.count
    with np.load(tmp_path / "vecnormalize.npz", allow_pickle=False) as z:  # no object arrays
        assert all(z[k].dtype != object for k in z.files)
    # A corrupt file is a clear error, not a traceback from deep inside numpy.
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="not a valid normalisation statistics file"):
        NormalizationStats.load(tmp_path / "bad.npz")


def test_policy_files_with_object_arrays_are_refused_unread(tmp_path):
    marker = tmp_path / "payload-ran"
    np.savez(tmp_path / "evil.npz", weights_0=np.array([_Payload(marker)], dtype=object))
    with pytest.raises(ValueError):
        MlpActor.load(tmp_path / "evil.npz")
    assert not marker.exists()


def test_statistics_from_another_moment_than_the_model_are_refused(tmp_path):
    from secr_env.training.checkpoints import load_vecnormalize_stats, save_vecnormalize_atomic

    model, venv = _tiny_model(tmp_path)  # saved at 0 steps
    save_vecnormalize_atomic(venv, tmp_path / "vecnormalize.npz", int(model.num_timesteps))
    assert load_vecnormalize_stats(tmp_path / "m.zip").num_timesteps == 0
    save_vecnormalize_atomic(venv, tmp_path / "vecnormalize.npz", 128)  # a later save
    with pytest.raises(ValueError, match="not a pair"):
        load_vecnormalize_stats(tmp_path / "m.zip")
    # Named explicitly, the user's choice wins.
    explicit = load_vecnormalize_stats(tmp_path / "m.zip", tmp_path / "vecnormalize.npz")
    assert explicit.num_timesteps == 128


def test_policy_file_whose_metadata_is_not_an_object_is_a_clear_error(tmp_path):
    a = _actor()
    arrays = a.arrays()
    arrays["metadata"] = np.array(json.dumps([1, 2, 3]))
    np.savez(tmp_path / "list.npz", **arrays)
    with pytest.raises(ValueError, match="not a valid secr-env policy file: invalid metadata"):
        MlpActor.load(tmp_path / "list.npz")
