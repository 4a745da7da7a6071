"""The demo command: scripted episode, MP4 video and metrics."""

import json

import imageio.v2 as imageio
import numpy as np
import pytest

from secr_env.cli import main
from secr_env.demo import run_demo


def test_grasp_demo_writes_playable_video_and_metrics(tmp_path, capsys):
    video, metrics = tmp_path / "grasp.mp4", tmp_path / "metrics.json"
    rc = main(
        [
            "demo",
            "grasp",
            "--variant",
            "secr",
            "--object",
            "duster",
            "--seed",
            "0",
            "--video",
            str(video),
            "--json",
            str(metrics),
            "--width",
            "128",
            "--height",
            "96",
            "--no-progress",
        ]
    )
    assert rc == 0
    printed = json.loads(capsys.readouterr().out)
    saved = json.loads(metrics.read_text())
    assert printed == saved
    assert saved["success"] is True and saved["steps"] == 250 and saved["frames"] == 250
    for key in ("final_length_m", "tip_pos_m", "contacts", "wall_time_s"):
        assert key in saved
    reader = imageio.get_reader(str(video))
    frames = [f for f in reader]
    assert len(frames) == 250
    assert frames[0].shape == (96, 128, 3) and np.std(frames[-1]) > 5
    assert not list(tmp_path.glob(".*partial*"))


@pytest.mark.parametrize("demo", ["curl", "uncurl", "contract-bend"])
def test_demos_succeed_without_video(demo):
    m = run_demo(demo, "ccecr", progress=False)
    assert m["success"] and not m["sim_unstable"] and m["frames"] == 0


def test_bad_demo_arguments():
    with pytest.raises(ValueError, match="demo"):
        run_demo("dance", "secr", progress=False)
    with pytest.raises(ValueError, match="variant"):
        run_demo("curl", "octopus", progress=False)
    with pytest.raises(ValueError, match="policy"):
        run_demo("grasp", "secr", policy="learned", progress=False)
    with pytest.raises(ValueError, match="SECR-Bend-v0"):  # no policy is shipped for it
        run_demo("curl", "secr", policy="trained", progress=False)


@pytest.mark.parametrize("variant", ["secr", "ccecr"])
def test_grasp_demo_with_the_shipped_policy_runs_from_observations(variant):
    m = run_demo("grasp", variant, obj="cylinder", seed=1000, policy="trained", progress=False)
    assert m["policy"] == "trained" and not m["sim_unstable"]
    assert m["steps"] >= 150  # at least until the support is taken away at 3 s


# --- the one policy interface and the one episode loop ---------------------------------------
def test_every_policy_implements_the_policy_protocol():
    from secr_env.policies import (
        POLICIES,
        NoisyPolicy,
        Policy,
        RandomPolicy,
        TunedGraspPolicy,
    )
    from secr_env.policies.trained import load_shipped

    policies = [cls() for cls in POLICIES.values()]
    policies += [TunedGraspPolicy("ccecr"), RandomPolicy(0), load_shipped("SECR-Grasp-v0")]
    policies.append(NoisyPolicy(RandomPolicy(1), 0.1, np.random.default_rng(2)))
    info = {"time": 1.0, "object": "box"}
    for p in policies:
        assert isinstance(p, Policy), p
        p.reset()
        obs_dim = getattr(p, "obs_dim", 12)  # a trained policy reads its env's observation
        a = p.act(np.zeros(obs_dim, np.float32), info)
        assert a.dtype == np.float32 and a.shape == (3,), p
        assert np.all(np.abs(a) <= 1.0), p


def test_scripted_policies_read_the_time_from_info():
    import gymnasium as gym

    from secr_env.policies import CurlPolicy, GraspPolicy, TunedGraspPolicy

    curl = CurlPolicy()
    for t in (0.0, 0.7, 2.0, 3.5):
        np.testing.assert_array_equal(curl.act(np.zeros(3), {"time": t}), curl.action_at(t))
    assert curl.action_at(1.0).dtype == np.float32 and curl.action_at(1.0).shape == (3,)
    # The tuned grasp reads the episode's object from info.
    tuned = TunedGraspPolicy.for_env(gym.make("CCECR-Grasp-v0"))
    assert tuned.variant == "ccecr"
    for obj in ("box", "duster"):
        np.testing.assert_array_equal(
            tuned.act(None, {"time": 1.2, "object": obj}),
            GraspPolicy.for_object(obj, "ccecr").action_at(1.2),
        )
    with pytest.raises(ValueError, match="variant"):
        TunedGraspPolicy("octopus")


def test_run_episode_is_deterministic_and_reports_the_episode():
    import gymnasium as gym

    from secr_env.policies import CurlPolicy, RandomPolicy, run_episode

    env = gym.make("SECR-Bend-v0", max_episode_steps=20)
    steps = []
    r = run_episode(env, CurlPolicy(), seed=3, on_step=steps.append)
    assert r.length == 20 == len(steps) and r.truncated and not r.terminated
    assert [s.index for s in steps] == list(range(20))
    assert r.episode_return == pytest.approx(sum(s.reward for s in steps))
    assert r.info is steps[-1].next_info and r.reset_info is steps[0].info
    assert r.success == bool(r.info["is_success"])
    # each transition's info is the one its action was chosen from
    for prev, s in zip(steps, steps[1:], strict=False):
        assert s.info is prev.next_info and s.obs is prev.next_obs
        np.testing.assert_array_equal(s.action, CurlPolicy().action_at(s.info["time"]))
    # same seed and policy state, same trajectory (a random policy too)
    runs = []
    for _ in range(2):
        obs: list[np.ndarray] = []
        res = run_episode(
            env, RandomPolicy(5), seed=4, on_step=lambda s, obs=obs: obs.append(s.next_obs)
        )
        runs.append((res.episode_return, np.stack(obs)))
    assert runs[0][0] == runs[1][0] and runs[0][1].tobytes() == runs[1][1].tobytes()
    # max_steps ends an episode early, with neither flag set
    short = run_episode(env, CurlPolicy(), seed=3, max_steps=5)
    assert short.length == 5 and not (short.terminated or short.truncated)
    assert run_episode(env, CurlPolicy(), seed=3, max_steps=0).length == 0
    with pytest.raises(ValueError, match="max_steps"):
        run_episode(env, CurlPolicy(), seed=3, max_steps=-1)


def test_video_needs_a_rendering_backend(monkeypatch, tmp_path):
    """Without a display MuJoCo renders only with MUJOCO_GL=egl/osmesa, which it reads when
    first imported; a video request without one fails before the episode starts."""
    from secr_env.policies.rollout import check_video_backend

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("MUJOCO_GL", "disable")
    with pytest.raises(ValueError, match="MUJOCO_GL=egl"):
        run_demo("curl", "secr", video=tmp_path / "v.mp4", progress=False)
    assert not list(tmp_path.iterdir())
    check_video_backend(None)  # no video, no check
    monkeypatch.setenv("MUJOCO_GL", "egl")
    check_video_backend(tmp_path / "v.mp4")
