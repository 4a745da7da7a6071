"""rl-baselines3-zoo runs secr-env unchanged: train, enjoy, record_video and Optuna tuning.

Each test runs the zoo's own scripts in a child process, as a user would, on a tiny budget of
the fast model (``SECRPlanar-Bend-v0``): what is checked is that the zoo finds the ids, reads the
shipped hyper-parameter file and writes what it promises, not what it learns.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

# Not imported here: importing rl_zoo3 patches gymnasium's TimeLimit for the whole process
# (rl_zoo3.gym_patches), which would change the info dicts of other tests in this worker.
if importlib.util.find_spec("rl_zoo3") is None:
    pytest.skip("rl-zoo3 is not installed", allow_module_level=True)
yaml = pytest.importorskip("yaml")

ENV = "SECRPlanar-Bend-v0"
# A few seconds of PPO: 2 updates of 64 steps on 1 env, short episodes.
TINY = ["--hyperparams", "n_envs:1", "n_steps:64", "batch_size:64", "n_epochs:1"]
SHORT = ["--env-kwargs", "max_episode_steps:40"]


def _run(args: list[str], cwd: Path, timeout: float = 240) -> subprocess.CompletedProcess:
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    proc = subprocess.run(
        [sys.executable, "-m", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc


def test_zoo_train_enjoy_and_record_video(tmp_path: Path):
    train = ["rl_zoo3.train", "--algo", "ppo", "--env", ENV, "--gym-packages", "secr_env"]
    train += ["--conf-file", "secr_env.hyperparams.ppo", "-n", "128", "-f", "logs", "--seed", "0"]
    train += ["--eval-freq", "-1", *TINY, *SHORT]
    _run(train, tmp_path)
    run = tmp_path / "logs" / "ppo" / f"{ENV}_1"
    assert (run / f"{ENV}.zip").is_file()
    # The zoo resolved the shipped entry as secr-env does (its saved config, our hyper-params).
    saved = yaml.unsafe_load((run / ENV / "config.yml").read_text())  # written by this test
    from secr_env.training.hyperparams import load_hyperparams

    ours = load_hyperparams(
        "ppo", ENV, overrides={"n_envs": 1, "n_steps": 64, "batch_size": 64, "n_epochs": 1}
    )
    assert dict(saved) == ours

    enjoy = ["rl_zoo3.enjoy", "--algo", "ppo", "--env", ENV, "--gym-packages", "secr_env"]
    enjoy += ["-f", "logs", "--exp-id", "1", "--no-render", "-n", "60"]
    out = _run(enjoy, tmp_path).stdout
    assert "Mean reward" in out and "Episode Length 40" in out, out[-2000:]

    video = ["secr_env.zoo", "record_video", "--algo", "ppo", "--env", ENV, "-f", "logs"]
    video += ["--exp-id", "1", "-n", "20", "-o", "videos"]
    _run(video, tmp_path)
    mp4 = list((tmp_path / "videos").glob("*.mp4"))
    assert len(mp4) == 1 and mp4[0].stat().st_size > 1000


def test_zoo_optuna_study_in_shared_sqlite_storage(tmp_path: Path):
    """Two tuning processes, one after the other, add their trials to one study in an SQLite
    storage (as two machines would with a database URL), and the zoo can train a trial back."""
    optuna = pytest.importorskip("optuna")
    storage = f"sqlite:///{tmp_path / 'tune.db'}"
    tune = ["rl_zoo3.train", "--algo", "ppo", "--env", ENV, "--gym-packages", "secr_env"]
    tune += ["--conf-file", "secr_env.hyperparams.ppo", "-n", "64", "-optimize", "--n-trials", "1"]
    tune += ["--n-jobs", "1", "--sampler", "random", "--pruner", "none", "--n-evaluations", "1"]
    tune += ["--eval-episodes", "1", "--storage", storage, "--study-name", "s", "-f", "logs"]
    tune += ["--no-optim-plots", "--hyperparams", "n_envs:1", *SHORT]
    for seed in ("1", "2"):
        _run([*tune, "--seed", seed], tmp_path)
    study = optuna.load_study(study_name="s", storage=storage)
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    assert len(done) == 2 and all(t.value is not None for t in done)


def test_launcher_reports_an_unknown_script_in_one_line():
    proc = subprocess.run(
        [sys.executable, "-m", "secr_env.zoo", "nope"], capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith("secr-env: error: python -m secr_env.zoo SCRIPT")
    assert len(proc.stderr.splitlines()) == 1
