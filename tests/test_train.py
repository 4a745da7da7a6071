"""Training infrastructure: train.py run dir, resume, signals, corrupt checkpoints, determinism."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("yaml")

from secr_env.training import TrainConfig, evaluate, load_model, train  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
ENV = "SECR-Bend-v0"
ENV_KWARGS = {"max_episode_steps": 50}
TINY = """\
default:
  policy: MlpPolicy
  n_timesteps: 1000
  n_steps: 64
  batch_size: 64
  n_epochs: 1
  normalize: false
  policy_kwargs: "dict(net_arch=dict(pi=[16], vf=[16]))"
"""


def _hp(tmp: Path) -> Path:
    tmp.mkdir(parents=True, exist_ok=True)
    p = tmp / "tiny.yml"
    p.write_text(TINY)
    return p


def _train_cmd(tmp: Path, *extra: str) -> list[str]:
    return [
        sys.executable,
        str(ROOT / "train.py"),
        "--env",
        ENV,
        "--algo",
        "ppo",
        "--conf-file",
        str(_hp(tmp)),
        "--log-dir",
        str(tmp / "logs"),
        "--env-kwargs",
        json.dumps(ENV_KWARGS),
        "--no-progress",
        *extra,
    ]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("smoke")
    cmd = _train_cmd(
        tmp,
        *("--timesteps", "256", "--n-envs", "2", "--seed", "3"),
        *("--save-freq", "128", "--eval-freq", "128", "--eval-episodes", "2"),
    )
    proc = subprocess.run(cmd, env=_env(), capture_output=True, text=True, timeout=180)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return tmp / "logs" / f"{ENV}_ppo_s3"


def _config(tmp: Path, **kw) -> TrainConfig:
    base = dict(
        env=ENV,
        algo="ppo",
        timesteps=128,
        n_envs=1,
        seed=0,
        env_kwargs=dict(ENV_KWARGS),
        conf_file=str(_hp(tmp)),
        log_dir=str(tmp / "logs"),
        progress=False,
    )
    base.update(kw)
    return TrainConfig(**base)


def test_smoke_run_dir(smoke_run: Path):
    for name in ("config.json", "ppo_128_steps.zip", "best_model.zip", "final_model.zip"):
        assert (smoke_run / name).is_file(), name
    cfg = json.loads((smoke_run / "config.json").read_text())
    assert cfg["hyperparams"]["n_steps"] == 64
    assert cfg["torch_threads"] == 1
    assert set(cfg["versions"]) >= {"mujoco", "gymnasium", "stable_baselines3", "torch", "numpy"}
    assert cfg["started_utc"].endswith("+00:00")
    import secr_env

    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True)
    from_checkout = Path(secr_env.__file__).resolve().parent == ROOT / "secr_env"
    if head.returncode == 0 and from_checkout:  # the source's commit is recorded
        assert cfg["source"]["commit"] == head.stdout.decode().strip()
        assert isinstance(cfg["source"]["dirty"], bool)
    else:  # an installed copy: no commit to record
        assert cfg["source"] is None
    ev = np.load(smoke_run / "evaluations.npz")
    assert list(ev["timesteps"]) == [128, 256]
    assert np.all((ev["success_rate"] >= 0) & (ev["success_rate"] <= 1))
    assert ev["mean_reward"].shape == (2,)
    assert load_model(smoke_run / "final_model.zip").num_timesteps == 256
    assert not list(smoke_run.glob("*.partial*"))


def test_resume_continues_timesteps(smoke_run: Path, tmp_path: Path):
    ckpt = smoke_run / "ppo_128_steps.zip"
    assert load_model(ckpt).num_timesteps == 128
    result = train(_config(tmp_path, resume=str(ckpt), timesteps=128))
    assert not result.interrupted
    assert result.num_timesteps >= 256
    assert load_model(result.model_path).num_timesteps == result.num_timesteps
    assert json.loads((result.run_dir / "config.json").read_text())["resumed_at_timesteps"] == 128


def test_resume_applies_the_optimiser_overrides_and_refuses_the_others(
    smoke_run: Path, tmp_path: Path
):
    """``hyperparams`` on a resume change the optimiser's settings of the loaded model (they
    were silently ignored before); keys that shape the checkpoint (here the rollout length)
    are refused before any work, naming the allowed ones."""
    ckpt = smoke_run / "ppo_128_steps.zip"
    assert load_model(ckpt).learning_rate != 1e-5
    result = train(
        _config(
            tmp_path,
            resume=str(ckpt),
            timesteps=64,
            hyperparams={"learning_rate": 1e-5, "n_epochs": 2, "clip_range": 0.05},
        )
    )
    model = load_model(result.model_path)
    assert model.learning_rate == 1e-5 and model.n_epochs == 2
    assert model.lr_schedule(0.5) == 1e-5 and model.clip_range(0.5) == 0.05
    with pytest.raises(ValueError, match=r"invalid hyperparams \['n_steps'\] with resume.*allowed"):
        train(_config(tmp_path / "b", resume=str(ckpt), hyperparams={"n_steps": 32}))
    assert not (tmp_path / "b" / "logs").exists()


def test_resume_into_the_same_run_keeps_its_history(tmp_path: Path):
    first = train(_config(tmp_path, timesteps=256, save_freq=128, eval_freq=128, eval_episodes=2))
    run = first.run_dir
    before = np.load(run / "evaluations.npz")
    assert list(before["timesteps"]) == [128, 256]
    resumed = train(
        _config(
            tmp_path,
            timesteps=256,
            save_freq=128,
            eval_freq=128,
            eval_episodes=2,
            resume=str(run / "ppo_128_steps.zip"),
        )
    )
    assert resumed.run_dir == run and resumed.num_timesteps == 384
    ev = np.load(run / "evaluations.npz")
    # The entry before the resume point stays; the evaluations continue at the next multiple
    # of eval_freq (256), not at the first step after the resume.
    assert list(ev["timesteps"]) == [128, 256, 384]
    assert ev["success_rate"][0] == before["success_rate"][0]
    assert ev["mean_reward"][0] == before["mean_reward"][0]
    # Checkpoints too: the next multiple of save_freq after 128.
    assert (run / "ppo_256_steps.zip").is_file() and (run / "ppo_384_steps.zip").is_file()
    cfg = json.loads((run / "config.json").read_text())
    assert cfg["resumed_from"] is None and cfg["args"]["timesteps"] == 256  # the first run's
    (again,) = cfg["resumes"]
    assert again["resumed_at_timesteps"] == 128


def test_resumed_evaluation_keeps_the_best_score(tmp_path: Path):
    from types import SimpleNamespace

    from secr_env.training.callbacks import SuccessEvalCallback

    h = {
        "timesteps": [100, 200, 300],
        "success_rate": [0.5, 0.9, 0.7],
        "mean_reward": [1.0, 2.0, 3.0],
        "results": [[1.0, 1.0]] * 3,
        "ep_lengths": [[5, 5]] * 3,
        "successes": [[True, False]] * 3,
    }
    np.savez(tmp_path / "evaluations.npz", **{k: np.asarray(v) for k, v in h.items()})
    cb = SuccessEvalCallback(None, 100, 2, tmp_path, eval_seed=0, resume=True)
    cb.model = SimpleNamespace(num_timesteps=200)
    cb._init_callback()
    assert cb.best == (0.9, 2.0)  # the best of every saved entry
    assert cb.history["timesteps"] == [100, 200]  # those after the resume point are dropped
    assert cb.history["successes"] == [[True, False]] * 2
    assert cb._next == 300


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signal_saves_interrupted_model(tmp_path: Path, sig: int):
    cmd = _train_cmd(tmp_path, "--timesteps", "10000000", "--n-envs", "1", "--save-freq", "64")
    proc = subprocess.Popen(
        cmd, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    run_dir = tmp_path / "logs" / f"{ENV}_ppo_s0"
    try:
        deadline = time.monotonic() + 120
        # config.json is written just before learning starts; the first checkpoint shows steps ran.
        for name in ("config.json", "ppo_64_steps.zip"):
            while not (run_dir / name).is_file():
                assert proc.poll() is None, proc.communicate()[0]
                assert time.monotonic() < deadline, f"no {name}"
                time.sleep(0.05)
        proc.send_signal(sig)
        out, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 128 + sig, out
    model = load_model(run_dir / "interrupted_model.zip")
    assert model.num_timesteps >= 64
    assert not (run_dir / "final_model.zip").exists()


def test_truncated_checkpoint_raises_clear_error(smoke_run: Path, tmp_path: Path):
    data = (smoke_run / "ppo_128_steps.zip").read_bytes()
    bad = tmp_path / "ppo_128_steps.zip"
    bad.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="is not a valid stable-baselines3 model"):
        load_model(bad)
    with pytest.raises(ValueError, match="is not a valid stable-baselines3 model"):
        train(_config(tmp_path, resume=str(bad)))


def test_same_seed_same_weights(tmp_path: Path):
    a = train(_config(tmp_path / "a", seed=7))
    b = train(_config(tmp_path / "b", seed=7))
    sa = load_model(a.model_path).policy.state_dict()
    sb = load_model(b.model_path).policy.state_dict()
    assert sa.keys() == sb.keys()
    for k in sa:
        assert np.array_equal(sa[k].numpy(), sb[k].numpy()), k


def test_evaluate_reports_success_rate_with_ci(smoke_run: Path):
    r = evaluate(smoke_run / "best_model.zip", None, episodes=3, seed=0)
    assert r["env"] == ENV
    assert 0.0 <= r["success_rate"] <= 1.0
    lo, hi = r["success_ci95"]
    assert 0.0 <= lo <= r["success_rate"] <= hi <= 1.0
    assert r["mean_length"] == 50
    assert np.isfinite(r["mean_return"]) and r["std_return"] >= 0


def test_scripted_warm_start_clones_the_grasp(tmp_path):
    """``--pretrain-scripted``: cloning cuts the actor's squared error against the scripted
    commands on the demonstration states at least tenfold (3 short episodes, 30 epochs), the
    run records it, and the warm-started model alone is saved."""
    hp = tmp_path / "hp.yml"
    hp.write_text(
        "default:\n  policy: MlpPolicy\n  n_timesteps: 64\n  n_steps: 64\n  batch_size: 64\n"
        "  n_epochs: 1\n"
        "  normalize: {norm_obs: true, norm_reward: false}\n"
        "  policy_kwargs:\n    net_arch: {pi: [32, 32], vf: [32, 32]}\n"
    )
    cfg = TrainConfig(
        env="SECR-Grasp-v0",
        timesteps=64,
        n_envs=1,
        env_kwargs={"observation": "object", "max_episode_steps": 60},
        conf_file=str(hp),
        log_dir=str(tmp_path / "logs"),
        progress=False,
        pretrain_episodes=3,
    )
    result = train(cfg)
    record = json.loads((result.run_dir / "pretrain.json").read_text())
    assert record["episodes"] == 3 and record["samples"] == 3 * 60
    assert record["action_mse"] < record["action_mse_before"] / 10
    assert (result.run_dir / "pretrained_model.zip").is_file()
    # its own statistics, not the run's final vecnormalize.npz
    from secr_env.training.checkpoints import vecnormalize_path_for

    stats = vecnormalize_path_for(result.run_dir / "pretrained_model.zip")
    assert stats == result.run_dir / "pretrained_vecnormalize.npz" and stats.is_file()


def test_warm_start_arguments_are_checked():
    from secr_env.training.pretrain import scripted_demonstrations

    with pytest.raises(ValueError, match="env_id"):
        scripted_demonstrations("SECR-Bend-v0", 2, 0, 0.99)
    with pytest.raises(ValueError, match="episodes"):
        scripted_demonstrations("SECR-Grasp-v0", 0, 0, 0.99)


def test_tensorboard_logs_are_written(tmp_path):
    """``tensorboard=True`` writes event files under ``<run dir>/tensorboard``."""
    pytest.importorskip("tensorboard")
    cfg = TrainConfig(
        env=ENV,
        timesteps=128,
        n_envs=1,
        env_kwargs=ENV_KWARGS,
        conf_file=str(_hp(tmp_path)),
        log_dir=str(tmp_path / "logs"),
        progress=False,
        tensorboard=True,
    )
    result = train(cfg)
    events = list((result.run_dir / "tensorboard").rglob("events.out.tfevents.*"))
    assert events and events[0].stat().st_size > 0


# --- user errors: one line ``secr-env: error: ...``, exit status 2, before any work ----------
def test_train_py_reports_user_errors_in_one_line(tmp_path: Path):
    """``python train.py`` uses the ``secr-env`` error convention, and checks the values before
    it builds anything (no run directory appears)."""
    cases = [
        (["--algo", "a2c"], "secr-env: error: argument --algo: invalid choice: 'a2c'"),
        (["--n-envs", "0"], "secr-env: error: invalid n_envs=0: allowed an integer >= 1"),
        (["--env-kwargs", '{"colour": 1}'], "secr-env: error: invalid env_kwargs for SECR-Bend-v0"),
    ]
    for extra, prefix in cases:
        cmd = _train_cmd(tmp_path, "--timesteps", "64", *extra)
        proc = subprocess.run(cmd, env=_env(), capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2, proc.stderr
        assert len(proc.stderr.splitlines()) == 1 and proc.stderr.startswith(prefix), proc.stderr
        assert not (tmp_path / "logs").exists()


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (["--env", "Nope-v0"], "secr-env: error: invalid env='Nope-v0': allowed a registered"),
        (["--timesteps", "0"], "secr-env: error: invalid timesteps=0: allowed an integer >= 1"),
        (
            ["--pretrain-scripted", "2"],
            "secr-env: error: invalid pretrain_episodes=2 for env='SECR-Bend-v0': the scripted "
            "warm start exists for Grasp ids only (allowed 0)",
        ),
        (
            ["--resume", "missing.zip"],
            "secr-env: error: no checkpoint at missing.zip",
        ),
        (["--conf-file", "bad.yml"], "secr-env: error: bad.yml: not valid YAML"),
        (["--conf-file", "unknown.yml"], "secr-env: error: unknown.yml: unknown key(s) ['nope']"),
        (["--conf-file", "absent.yml"], "secr-env: error: invalid conf_file='absent.yml'"),
        (["--conf-file", "zoo_only.yml"], "secr-env: error: zoo_only.yml: ['frame_stack'] are"),
        (["--hyperparams", "hp.yml"], "secr-env: error: --hyperparams takes key:value pairs"),
        (["--hyperparams", "gamma"], "secr-env: error: --hyperparams: 'gamma' is not key:value"),
        (
            ["--hyperparams", "policy_kwargs:__import__('os')"],
            "secr-env: error: --hyperparams policy_kwargs: \"__import__('os')\" is not a literal",
        ),
        (
            ["--hyperparams", "env_wrapper:'os.system'"],
            "secr-env: error: invalid env_wrapper='os.system': allowed classes of",
        ),
        (["--vecnormalize", "x.npz"], "secr-env: error: vecnormalize is for resuming"),
        (["--env-kwargs", "{bad"], "secr-env: error: argument --env-kwargs: not valid JSON"),
    ],
)
def test_train_command_reports_user_errors_in_one_line(tmp_path, monkeypatch, capsys, argv, line):
    from secr_env.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.yml").write_text("default: [unclosed\n")
    entry = "default:\n  policy: MlpPolicy\n  n_timesteps: 64\n"
    (tmp_path / "unknown.yml").write_text(entry + "  nope: 3\n")
    (tmp_path / "zoo_only.yml").write_text(entry + "  frame_stack: 4\n")
    with pytest.raises(SystemExit) as exc:
        main(["train", "--env", ENV, "--log-dir", "logs", "--no-progress", *argv])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and err.startswith(line), err
    assert not (tmp_path / "logs").exists()


def test_hyperparameter_files_are_read_as_rl_zoo3_reads_them(tmp_path: Path):
    """rl-zoo3's semantics: the id's entry whole (not merged with ``default`` or the shipped
    file), else ``default``; overrides replace single keys; other top-level keys are an error."""
    from secr_env.training.hyperparams import load_hyperparams

    other = tmp_path / "other.yml"
    other.write_text("SECR-Grasp-v0:\n  gamma: 0.9\n")
    assert load_hyperparams("ppo", "SECR-Grasp-v0", other) == {"gamma": 0.9}
    with pytest.raises(ValueError, match="no entry for 'SECR-Bend-v0' and no 'default'"):
        load_hyperparams("ppo", "SECR-Bend-v0", other)
    both = tmp_path / "both.yml"
    both.write_text("default:\n  gamma: 0.8\n  n_steps: 64\nSECR-Grasp-v0:\n  gamma: 0.9\n")
    assert load_hyperparams("ppo", "SECR-Grasp-v0", both) == {"gamma": 0.9}
    assert load_hyperparams("ppo", "SECR-Bend-v0", both) == {"gamma": 0.8, "n_steps": 64}
    assert load_hyperparams("ppo", "SECR-Bend-v0", both, {"gamma": 0.7})["gamma"] == 0.7
    mixed = tmp_path / "mixed.yml"
    mixed.write_text("default:\n  gamma: 0.9\nn_steps: 64\n")
    with pytest.raises(ValueError, match=r"\['n_steps'\] are neither env ids"):
        load_hyperparams("ppo", "SECR-Bend-v0", mixed)
    # The fast model's ids train with the full model's settings.
    assert load_hyperparams("ppo", "SECRPlanar-Grasp-v0") == load_hyperparams(
        "ppo", "SECR-Grasp-v0"
    )


@pytest.mark.parametrize("algo", ["ppo", "sac", "td3"])
def test_shipped_files_are_complete_zoo_entries(algo):
    """Every registered id has its own complete entry (rl-zoo3 does not merge ``default`` in):
    each passes the key check, and the zoo's own reader (``yaml.safe_load``) sees the same."""
    import yaml

    import secr_env
    from secr_env.training.hyperparams import (
        algo_kwargs,
        check_algo_keys,
        load_hyperparams,
        shipped_hyperparams_path,
    )

    raw = yaml.safe_load(shipped_hyperparams_path(algo).read_text())
    for env_id in secr_env.env_ids():
        assert env_id in raw, env_id
        hp = load_hyperparams(algo, env_id)
        assert hp == raw[env_id]
        check_algo_keys(algo, hp)
        kwargs = algo_kwargs(algo, hp, 3)
        assert isinstance(kwargs["policy_kwargs"], dict)
    import secr_env.hyperparams.ppo as module  # what rl-zoo3's --conf-file imports

    assert module.hyperparams == yaml.safe_load(shipped_hyperparams_path("ppo").read_text())


def test_literal_parser_reads_zoo_strings_and_runs_nothing():
    import torch.nn

    from secr_env._literal import parse_key_values, parse_literal

    text = "dict(net_arch=dict(pi=[64, 64], vf=[64]), activation_fn=nn.ReLU, log_std_init=-2)"
    assert parse_literal(text) == {
        "net_arch": {"pi": [64, 64], "vf": [64]},
        "activation_fn": torch.nn.ReLU,
        "log_std_init": -2,
    }
    assert parse_literal("{'norm_obs': True, 'norm_reward': False}") == {
        "norm_obs": True,
        "norm_reward": False,
    }
    assert parse_literal("th.nn.Tanh") is torch.nn.Tanh
    assert parse_key_values(["gamma:0.98", "lr:'lin_3e-4'"], "x") == {
        "gamma": 0.98,
        "lr": "lin_3e-4",
    }
    for bad in (
        "__import__('os').system('x')",
        "open('f')",
        "nn.functional.relu",
        "os.sep",
        "1 + 2",
        "dict(**x)",
        "[x for x in y]",
        "nn.Nope",
        "-'a'",
    ):
        with pytest.raises(ValueError):
            parse_literal(bad)


def test_env_wrapper_and_env_kwargs_of_the_file_are_applied(tmp_path: Path):
    """rl-zoo3's ``env_wrapper`` (class path with kwargs, Monitor innermost) and ``env_kwargs``
    (the command line's win) reach the training envs."""
    from secr_env.training.envs import EnvFactory
    from secr_env.training.hyperparams import wrapper_specs

    specs = wrapper_specs([{"gymnasium.wrappers.TimeLimit": {"max_episode_steps": 7}}])
    env = EnvFactory(ENV, {"max_episode_steps": 50}, specs)()
    assert type(env).__name__ == "TimeLimit" and type(env.env).__name__ == "Monitor"
    env.reset(seed=0)
    steps = 0
    while True:
        steps += 1
        *_, terminated, truncated, _ = env.step(env.action_space.sample() * 0)
        if terminated or truncated:
            break
    assert steps == 7
    env.close()
    hp = tmp_path / "hp.yml"
    hp.write_text(TINY + "  env_kwargs: {max_episode_steps: 30, observation: object}\n")
    cfg = TrainConfig(env="SECR-Grasp-v0", conf_file=str(hp), env_kwargs={"max_episode_steps": 9})
    assert cfg.resolved_env_kwargs(cfg.resolved_hyperparams()) == {
        "max_episode_steps": 9,
        "observation": "object",
    }


def test_a_second_run_into_the_same_directory_needs_resume_or_overwrite(tmp_path: Path):
    first = train(_config(tmp_path, timesteps=128, save_freq=64))
    assert (first.run_dir / "ppo_64_steps.zip").is_file()
    with pytest.raises(ValueError, match="already holds a run"):
        train(_config(tmp_path, timesteps=128, save_freq=64))
    again = train(_config(tmp_path, timesteps=64, overwrite=True))
    assert again.run_dir == first.run_dir
    assert not (first.run_dir / "ppo_64_steps.zip").exists()  # the old run's products are gone
    assert load_model(again.model_path).num_timesteps == 64


def test_run_lock_refuses_a_live_owner_and_takes_over_a_dead_one(tmp_path: Path):
    cfg = _config(tmp_path, timesteps=64)
    from secr_env.training.run import run_dir_for

    run = run_dir_for(cfg)
    run.mkdir(parents=True)
    (run / ".lock").write_text(str(os.getpid()))  # alive: this very process
    with pytest.raises(ValueError, match="in use by another training"):
        train(cfg)
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()  # fmt: skip
    (run / ".lock").write_text(dead)
    train(cfg)
    assert not (run / ".lock").exists()


def test_training_leaves_no_temporary_directories(tmp_path: Path):
    import tempfile

    before = set(Path(tempfile.gettempdir()).glob("SB3-*"))
    result = train(_config(tmp_path, timesteps=64))
    assert set(Path(tempfile.gettempdir()).glob("SB3-*")) == before
    assert not list(result.run_dir.glob(".*"))  # no lock, no .partial files


def test_interrupted_before_training_exit_status_names_the_signal():
    from secr_env.training.run import _SignalState, exit_code

    _SignalState.received = signal.SIGTERM
    try:
        assert exit_code(None) == 143
        _SignalState.received = signal.SIGINT
        assert exit_code(None) == 130
    finally:
        _SignalState.received = None


@pytest.mark.slow
def test_sigkill_at_random_moments_then_resume_loses_nothing(tmp_path: Path):
    """Killed with SIGKILL five times at random moments, each time resumed from its newest
    checkpoint: every file in the run directory loads and the evaluation history is intact."""
    rng = np.random.default_rng(7)
    run = tmp_path / "logs" / f"{ENV}_ppo_s0"
    base = ("--timesteps", "100000", "--seed", "0", "--n-envs", "1", "--save-freq", "64")
    base += ("--eval-freq", "64")
    base += ("--eval-episodes", "1")
    for attempt in range(5):
        extra: tuple[str, ...] = ()
        ckpts = sorted(run.glob("ppo_*_steps.zip"), key=lambda p: int(p.stem.split("_")[1]))
        if ckpts:
            extra = ("--resume", str(ckpts[-1]))
        elif run.exists():
            extra = ("--overwrite",)
        done = {p.name for p in ckpts}
        proc = subprocess.Popen(_train_cmd(tmp_path, *base, *extra), env=_env())
        # Once this attempt has written a checkpoint it is training; kill it at a random moment
        # of the next 0-2 s (checkpoints and evaluations come every few tenths of a second, so
        # the kill may land in the middle of writing either).
        deadline = time.monotonic() + 180.0
        while not {p.name for p in run.glob("ppo_*_steps.zip")} - done:
            assert proc.poll() is None and time.monotonic() < deadline, "training did not start"
            time.sleep(0.05)
        time.sleep(float(rng.uniform(0.0, 2.0)))
        proc.kill()
        proc.wait()
        # A kill in the middle of an atomic write leaves its hidden ".*.partial*" temporary
        # (the next run removes it); every real file must load.
        files = [p for p in run.iterdir() if not p.name.startswith(".")]
        for p in (f for f in files if f.suffix == ".zip"):
            assert load_model(p).num_timesteps > 0, p
        for p in (f for f in files if f.suffix == ".npz"):
            with np.load(p, allow_pickle=False) as z:
                assert z.files, p
        if (run / "config.json").exists():
            json.loads((run / "config.json").read_text())
        if (run / "evaluations.npz").exists():
            steps = np.load(run / "evaluations.npz")["timesteps"]
            assert np.all(np.diff(steps) > 0), (attempt, steps)  # one entry per evaluation
    assert len(list(run.glob("ppo_*_steps.zip"))) >= 5  # every attempt made progress
    # The temporaries of killed writes are gone once a run starts in the directory again.
    from secr_env.training.run import _remove_partials

    _remove_partials(run)
    assert not list(run.glob(".*.partial*"))


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (["nope.zip", "out.npz"], "secr-env: error: invalid model='nope.zip': no such checkpoint"),
        (["m.zip", "out.npz", "--test-seed", "-1"], "secr-env: error: invalid test_seed=-1"),
        (["m.zip", "."], "secr-env: error: invalid output='.': it is a directory"),
    ],
)
def test_export_checks_its_arguments_before_writing(tmp_path, monkeypatch, capsys, argv, line):
    from secr_env.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.zip").write_bytes(b"")  # exists; never read, the checks come first
    with pytest.raises(SystemExit) as exc:
        main(["export", *argv])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and err.startswith(line), err
    assert not (tmp_path / "out.npz").exists()


def test_run_directory_names_stay_inside_the_log_dir(tmp_path: Path):
    from secr_env.training.run import run_dir_for

    for env in ("secr_env:SECR-Bend-v0", "../../X-v0", "ns/Name-v0"):
        d = run_dir_for(TrainConfig(env=env, log_dir=str(tmp_path)))
        assert d.parent == tmp_path and d.name not in (".", ".."), d  # one component


TINY_SAC = """\
default:
  policy: MlpPolicy
  n_timesteps: 1000
  buffer_size: 1000
  learning_starts: 20
  batch_size: 16
  train_freq: 4
  gradient_steps: 1
  normalize: false
  policy_kwargs: "dict(net_arch=[16])"
"""


def test_sac_resume_continues_with_the_replay_buffer(tmp_path: Path):
    """An off-policy run saves its replay buffer without pickle; a resume from the checkpoint
    of the same step count refills it, one from an older checkpoint warns and starts empty."""
    from secr_env.training.replay import REPLAY_BUFFER_FILE, load_replay_buffer
    from secr_env.training.run import _resume_replay_buffer

    hp = tmp_path / "sac.yml"
    hp.write_text(TINY_SAC)
    cfg = _config(tmp_path, algo="sac", conf_file=str(hp), timesteps=120, save_freq=60)
    first = train(cfg)
    saved = first.run_dir / REPLAY_BUFFER_FILE
    with np.load(saved, allow_pickle=False) as z:
        assert int(z["num_timesteps"]) == 120 and int(z["pos"]) == 120
        rewards = z["rewards"].copy()
    assert rewards.shape == (120, 1) and np.all(np.isfinite(rewards))

    model = load_model(first.model_path)
    assert model.replay_buffer.pos == 0  # SB3's own load: an empty buffer
    _resume_replay_buffer(model, saved)
    assert model.replay_buffer.pos == 120
    np.testing.assert_array_equal(model.replay_buffer.rewards[:120], rewards)

    older = load_model(first.run_dir / "sac_60_steps.zip")
    with pytest.warns(UserWarning, match="saved at 120 steps, the checkpoint at 60"):
        _resume_replay_buffer(older, saved)
    assert older.replay_buffer.pos == 0

    again = train(
        _config(tmp_path, algo="sac", conf_file=str(hp), timesteps=60, resume=str(first.model_path))
    )
    assert again.num_timesteps == 180
    with np.load(saved, allow_pickle=False) as z:  # the first 120 rows are the first run's
        assert int(z["num_timesteps"]) == 180
        np.testing.assert_array_equal(z["rewards"][:120], rewards)

    small = load_model(first.model_path, buffer_size=500)
    with pytest.raises(ValueError, match="buffer_size=1000"):
        load_replay_buffer(small.replay_buffer, saved)
