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
    with pytest.raises(ValueError, match="CCECR-Grasp-v0"):  # no policy is shipped for it
        run_demo("grasp", "ccecr", policy="trained", progress=False)


def test_grasp_demo_with_the_shipped_policy_runs_from_observations():
    m = run_demo("grasp", "secr", obj="cylinder", seed=1000, policy="trained", progress=False)
    assert m["policy"] == "trained" and not m["sim_unstable"]
    assert m["steps"] >= 150  # at least until the support is taken away at 3 s
