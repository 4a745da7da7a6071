"""Training runs: resolved config, vec envs, callbacks, signal-safe saving, resume."""

from __future__ import annotations

import dataclasses
import datetime
import importlib.metadata
import importlib.util
import json
import os
import re
import shutil
import signal
import sys
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from secr_env._checks import check_choice, check_int
from secr_env._io import check_output_dir, write_text_atomic
from secr_env.training.checkpoints import NormalizationStats
from secr_env.training.envs import VEC_BACKENDS
from secr_env.training.hyperparams import (
    ALGOS,
    algo_kwargs,
    as_mapping,
    check_algo_keys,
    load_hyperparams,
    normalize_settings,
    resume_overrides,
    wrapper_specs,
)
from secr_env.training.replay import (
    REPLAY_BUFFER_FILE,
    load_replay_buffer,
    replay_buffer_steps,
    save_replay_buffer,
)

if TYPE_CHECKING:
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.logger import KVWriter

#: Exit codes: 0 finished; 130 interrupted by SIGINT (or KeyboardInterrupt); 143 by SIGTERM.
EXIT_SIGINT = 128 + signal.SIGINT
EXIT_SIGTERM = 128 + signal.SIGTERM


@dataclasses.dataclass
class TrainConfig:
    """What :func:`train` runs (the ``train`` command's arguments); :meth:`check` validates it."""

    env: str
    algo: str = "ppo"
    timesteps: int | None = None  # None: the hyper-parameters' n_timesteps
    n_envs: int | None = None  # None: the hyper-parameters' n_envs
    seed: int = 0
    env_kwargs: dict[str, Any] = dataclasses.field(default_factory=dict)
    #: An rl-zoo3 hyper-parameter file replacing the shipped one (None: the shipped file).
    conf_file: str | None = None
    #: Single keys replacing the entry's (rl-zoo3's ``--hyperparams key:value``).
    hyperparams: dict[str, Any] = dataclasses.field(default_factory=dict)
    log_dir: str = "logs"
    save_freq: int = 0  # total env steps between checkpoints; 0: none
    eval_freq: int = 0  # total env steps between evaluations; 0: none
    eval_episodes: int = 10
    resume: str | None = None
    #: Normalisation statistics to resume with (``.npz``, or a pickled ``.pkl`` you trust);
    #: None: the ``.npz`` saved next to ``resume``.
    vecnormalize: str | None = None
    device: str = "cpu"
    normalize: bool | None = None  # None: the hyper-parameters' normalize
    progress: bool = True
    torch_threads: int = 1
    verbose: int = 0
    vec_backend: str = "none"  # "none" (SubprocVecEnv/DummyVecEnv), "cpu" or "warp" (batched)
    # Grasp ids: scripted episodes for a warm start (behaviour cloning + value targets); 0: none
    pretrain_episodes: int = 0
    tensorboard: bool = False  # TensorBoard logs in <run dir>/tensorboard (extra "train")
    #: Start again in a run directory that already holds a run (its products are removed).
    overwrite: bool = False

    def check(self) -> None:
        """ValueError for a bad value: a count out of range, an unknown algorithm or vec
        backend, a warm start outside the Grasp ids, bad hyper-parameters (an ``env_wrapper``
        needs ``vec_backend="none"``), an unknown env id or a keyword argument the env does not
        take (one env is built to check the last two)."""
        check_choice("algo", self.algo, ALGOS)
        for name, lo in (("timesteps", 1), ("n_envs", 1)):
            if getattr(self, name) is not None:
                check_int(name, getattr(self, name), lo)
        check_int("seed", self.seed, 0)
        for flag in ("overwrite", "tensorboard", "progress"):
            if not isinstance(getattr(self, flag), bool):
                raise ValueError(f"invalid {flag}={getattr(self, flag)!r}: allowed True or False")
        for name in ("save_freq", "eval_freq", "verbose", "pretrain_episodes"):
            check_int(name, getattr(self, name), 0)
        check_int("eval_episodes", self.eval_episodes, 1)
        check_int("torch_threads", self.torch_threads, 1)
        check_choice("vec_backend", self.vec_backend, VEC_BACKENDS)
        if not isinstance(self.env_kwargs, dict):
            raise ValueError(f"invalid env_kwargs={self.env_kwargs!r}: allowed a dict")
        if not isinstance(self.hyperparams, dict):
            raise ValueError(
                f"invalid hyperparams={self.hyperparams!r}: allowed a dict of keys replacing "
                "the entry's (a YAML file is conf_file)"
            )
        if self.conf_file is not None and not Path(self.conf_file).is_file():
            raise ValueError(f"invalid conf_file={self.conf_file!r}: no such file")
        if self.pretrain_episodes > 0 and "Grasp" not in self.env:
            raise ValueError(
                f"invalid pretrain_episodes={self.pretrain_episodes} for env={self.env!r}: "
                "the scripted warm start exists for Grasp ids only (allowed 0)"
            )
        from secr_env.policies.rollout import make_env

        hp = self.resolved_hyperparams()
        if hp.get("env_wrapper") and self.vec_backend != "none":
            raise ValueError(
                f"env_wrapper needs vec_backend='none' (the batched {self.vec_backend!r} vector "
                "env has no per-world gymnasium env to wrap)"
            )
        make_env(self.env, **self.resolved_env_kwargs(hp)).close()

    def resolved_hyperparams(self) -> dict[str, Any]:
        """The entry for ``env`` of ``conf_file`` (or the shipped file) with ``hyperparams``
        applied, its keys and values checked (ValueError)."""
        hp = load_hyperparams(self.algo, self.env, self.conf_file, self.hyperparams)
        check_algo_keys(self.algo, hp, self.conf_file or f"{self.algo}.yml")
        return hp

    def resolved_env_kwargs(self, hp: dict[str, Any]) -> dict[str, Any]:
        """The entry's ``env_kwargs`` updated with ``env_kwargs`` (the command line wins,
        as in rl-zoo3)."""
        return {**as_mapping(hp.get("env_kwargs") or {}, "env_kwargs"), **self.env_kwargs}


def _with_previous_config(path: Path, config: dict[str, Any], resuming: bool) -> dict[str, Any]:
    """The run's ``config.json`` content: ``config``, or when resuming into a run directory
    that has one, the first run's record with this start appended to its ``"resumes"``."""
    if not (resuming and path.is_file()):
        return config
    try:
        first = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return config  # unreadable: the new record replaces it
    if not isinstance(first, dict):
        return config
    first.setdefault("resumes", []).append(config)
    return first


@dataclasses.dataclass
class TrainResult:
    run_dir: Path
    model_path: Path  # final_model.zip, or interrupted_model.zip
    num_timesteps: int
    interrupted: bool
    signal: int | None  # the signal that interrupted, if any


def _warm_start(model: Any, cfg: TrainConfig, run_dir: Path, env_kwargs: dict[str, Any]) -> None:
    """Behaviour cloning of the scripted grasp before RL (:mod:`secr_env.training.pretrain`);
    the demonstration seeds (``seed + 20000 ...``) are disjoint from training and evaluation."""
    import numpy as np

    from secr_env.training.pretrain import pretrain_from_scripted, scripted_demonstrations

    demos = scripted_demonstrations(
        cfg.env,
        cfg.pretrain_episodes,
        cfg.seed + 20_000,
        float(model.gamma),
        env_kwargs,
        action_noise=0.0,
    )
    fit = pretrain_from_scripted(model, demos, seed=cfg.seed)
    record = {
        "episodes": cfg.pretrain_episodes,
        "demo_success_rate": float(np.mean(demos.successes)),
        "samples": int(len(demos.obs)),
        **fit,
    }
    write_text_atomic(run_dir / "pretrain.json", json.dumps(record, indent=2) + "\n")
    # The warm start alone, to compare with what RL makes of it.
    from secr_env.training.checkpoints import save_model_atomic, save_vecnormalize_atomic

    save_model_atomic(model, run_dir / "pretrained_model.zip")
    vn = model.get_vec_normalize_env()
    if vn is not None:
        # Its own name: the run's vecnormalize.npz is rewritten at the end of training.
        save_vecnormalize_atomic(
            vn, run_dir / "pretrained_vecnormalize.npz", int(model.num_timesteps)
        )


#: What a training writes into its run directory (``--overwrite`` removes these first).
_PRODUCTS = ("*.zip", "*.npz", "*.pkl", "config.json", "pretrain.json")
_LOCK = ".lock"


def _has_products(run_dir: Path) -> bool:
    return run_dir.is_dir() and any(any(run_dir.glob(g)) for g in _PRODUCTS)


def _check_run_dir(run_dir: Path, cfg: TrainConfig) -> None:
    """ValueError, before anything is built, if the run directory cannot be used."""
    if run_dir.exists() and not run_dir.is_dir():
        raise ValueError(f"invalid log_dir: the run directory {run_dir} exists and is a file")
    check_output_dir(run_dir, "log_dir", cfg.log_dir)
    if cfg.resume is None and not cfg.overwrite and _has_products(run_dir):
        raise ValueError(
            f"run directory {run_dir} already holds a run: pass resume (--resume CHECKPOINT) "
            "to continue it, overwrite (--overwrite) to start it again, or another "
            "log_dir or seed"
        )


def _remove_products(run_dir: Path) -> None:
    for pattern in _PRODUCTS:
        for path in run_dir.glob(pattern):
            path.unlink()
    tb = run_dir / "tensorboard"
    if tb.is_dir():
        shutil.rmtree(tb)


def _remove_partials(run_dir: Path) -> None:
    # Left by a process killed (SIGKILL) in the middle of an atomic write.
    for path in run_dir.glob(".*.partial*"):
        path.unlink(missing_ok=True)


class _RunLock:
    """``<run dir>/.lock`` holding this process's id: a second training into the same run
    directory fails with a clear error while the first runs (a lock whose process is gone is
    taken over)."""

    def __init__(self, run_dir: Path) -> None:
        self.path = run_dir / _LOCK

    def __enter__(self) -> _RunLock:
        for _ in range(2):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                try:
                    pid = int(self.path.read_text().strip() or 0)
                except (OSError, ValueError):
                    pid = 0
                if pid > 0 and _alive(pid):
                    raise ValueError(
                        f"run directory {self.path.parent} is in use by another training "
                        f"(process {pid}); wait for it or choose another log_dir or seed"
                    ) from None
                self.path.unlink(missing_ok=True)  # stale: its process is gone
                continue
            with os.fdopen(fd, "w") as f:
                f.write(str(os.getpid()))
            return self
        raise ValueError(f"could not take the lock {self.path}")

    def __exit__(self, *exc: object) -> None:
        self.path.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def run_dir_for(cfg: TrainConfig) -> Path:
    """``<log_dir>/<env>_<algo>_s<seed>``; the env id's module prefix is dropped and any
    character outside letters, digits, ``-``, ``_`` and ``.`` becomes ``_`` (a namespace
    ``/`` or ``..`` cannot leave ``log_dir``)."""
    env = cfg.env.split(":", 1)[-1]
    safe = re.sub(r"[^A-Za-z0-9_.-]", "_", env).lstrip(".") or "env"
    return Path(cfg.log_dir) / f"{safe}_{cfg.algo}_s{cfg.seed}"


def package_versions() -> dict[str, str | None]:
    out: dict[str, str | None] = {}
    for name in ("secr_env", "mujoco", "gymnasium", "stable_baselines3", "torch", "numpy"):
        dist = {"secr_env": "secr-env", "stable_baselines3": "stable-baselines3"}.get(name, name)
        try:
            out[name] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            out[name] = None
    return out


def source_state() -> dict[str, Any] | None:
    """The git commit of the ``secr_env`` source that runs (``commit``, and ``dirty``: whether
    tracked files differ from it), or None outside a git checkout or without git."""
    import subprocess

    pkg = Path(__file__).resolve().parents[1]
    try:
        commit = subprocess.run(
            ["git", "-C", str(pkg), "rev-parse", "HEAD", "--show-toplevel"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        lines = commit.stdout.split()
        # Only the checkout whose secr_env/ is this package (an installed copy inside some
        # other repository, e.g. a virtual environment in this one, has no commit).
        if commit.returncode != 0 or len(lines) != 2 or Path(lines[1]) / "secr_env" != pkg:
            return None
        status = subprocess.run(
            ["git", "-C", str(pkg), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return {"commit": lines[0], "dirty": bool(status.stdout.strip())}


def _progress_available() -> bool:
    try:
        import rich  # noqa: F401
        import tqdm  # noqa: F401
    except ImportError:
        return False
    return True


class _SignalState:
    received: int | None = None


def install_signal_handlers() -> dict[int, Any]:
    """SIGINT and SIGTERM raise KeyboardInterrupt (a background process otherwise ignores SIGINT
    and SIGTERM kills without cleanup). Returns the previous handlers."""

    def handler(signum: int, _frame: Any) -> None:
        _SignalState.received = signum
        raise KeyboardInterrupt(f"signal {signal.Signals(signum).name}")

    previous: dict[int, Any] = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        previous[sig] = signal.signal(sig, handler)
    return previous


def restore_signal_handlers(previous: dict[int, Any]) -> None:
    for sig, h in previous.items():
        signal.signal(sig, h)


def _close(venv: Any) -> None:
    if venv is None:
        return
    try:
        venv.close()
    except (EOFError, BrokenPipeError, ConnectionResetError, OSError):
        pass


def train(cfg: TrainConfig) -> TrainResult:
    """Run one training; see the module docstring of :mod:`secr_env.training`.

    The configuration and the checkpoint to resume from are checked first
    (:meth:`TrainConfig.check`; ValueError). A KeyboardInterrupt (SIGINT/SIGTERM once
    :func:`install_signal_handlers` ran) during training saves ``interrupted_model.zip`` and
    returns with ``interrupted=True``.
    """
    cfg.check()
    import torch
    from stable_baselines3.common.utils import set_random_seed

    from secr_env.training.checkpoints import (
        infer_algo,
        load_vecnormalize_stats,
    )

    if cfg.vecnormalize is not None and cfg.resume is None:
        raise ValueError("vecnormalize is for resuming: give resume too")
    stats = None
    if cfg.resume is not None:
        resumed_algo = infer_algo(cfg.resume)  # validates the checkpoint before anything starts
        stats = load_vecnormalize_stats(cfg.resume, cfg.vecnormalize)  # and its statistics
        if resumed_algo != cfg.algo:
            raise ValueError(f"checkpoint {cfg.resume} is a {resumed_algo} model, not {cfg.algo}")
    if cfg.tensorboard and importlib.util.find_spec("tensorboard") is None:
        raise ValueError(
            "tensorboard=True needs the tensorboard package: pip install -e '.[train]'"
        )
    hp = cfg.resolved_hyperparams()
    if cfg.resume is not None:
        resume_overrides(cfg.algo, cfg.hyperparams)  # refused keys fail before any work
    timesteps = int(cfg.timesteps if cfg.timesteps is not None else hp["n_timesteps"])
    n_envs = int(cfg.n_envs if cfg.n_envs is not None else hp.get("n_envs", 1))
    normalize, norm_kwargs = normalize_settings(hp)
    if cfg.normalize is not None:
        normalize = cfg.normalize

    run_dir = run_dir_for(cfg)
    _check_run_dir(run_dir, cfg)
    torch.set_num_threads(int(cfg.torch_threads))
    set_random_seed(cfg.seed)
    run_dir.mkdir(parents=True, exist_ok=True)
    with _RunLock(run_dir):
        if cfg.overwrite and cfg.resume is None:
            _remove_products(run_dir)
        _remove_partials(run_dir)
        return _train_in(cfg, run_dir, hp, timesteps, n_envs, normalize, norm_kwargs, stats)


def _train_in(
    cfg: TrainConfig,
    run_dir: Path,
    hp: dict[str, Any],
    timesteps: int,
    n_envs: int,
    normalize: bool,
    norm_kwargs: dict[str, Any],
    stats: NormalizationStats | None,
) -> TrainResult:
    """The training itself, in a checked and locked run directory; ``stats``: the checked
    normalisation statistics to resume with (None: fresh ones)."""
    import numpy as np
    import torch
    from stable_baselines3.common.vec_env import VecNormalize

    from secr_env.training.callbacks import AtomicCheckpointCallback, SuccessEvalCallback
    from secr_env.training.checkpoints import (
        algo_class,
        load_model,
        save_model_atomic,
        save_vecnormalize_atomic,
    )
    from secr_env.training.envs import make_vec_env

    venv = eval_env = model = None
    interrupted = completed = False
    _SignalState.received = None
    try:
        env_kwargs = cfg.resolved_env_kwargs(hp)
        wrap: dict[str, Any] = {
            "wrappers": wrapper_specs(hp.get("env_wrapper")),
            "monitor_kwargs": as_mapping(hp.get("monitor_kwargs") or {}, "monitor_kwargs"),
        }
        venv = make_vec_env(
            cfg.env, n_envs, cfg.seed, env_kwargs, vec_backend=cfg.vec_backend, **wrap
        )
        if normalize:
            venv = (
                stats.to_vecnormalize(venv)
                if stats is not None
                else VecNormalize(venv, **norm_kwargs)
            )
        tb_dir = str(run_dir / "tensorboard") if cfg.tensorboard else None
        if cfg.resume is not None:
            overrides = resume_overrides(cfg.algo, cfg.hyperparams)
            model = load_model(
                cfg.resume, cfg.algo, env=venv, device=cfg.device, custom_objects=overrides
            )
            model.tensorboard_log = tb_dir
            model.set_random_seed(cfg.seed)
            _resume_replay_buffer(model, Path(cfg.resume).parent / REPLAY_BUFFER_FILE)
        else:
            cls = algo_class(cfg.algo)
            act_shape = cast("tuple[int, ...]", venv.action_space.shape)  # a Box's
            kwargs = algo_kwargs(cfg.algo, hp, int(np.prod(act_shape)))
            model = cls(
                hp.get("policy", "MlpPolicy"),
                venv,
                seed=cfg.seed,
                device=cfg.device,
                verbose=cfg.verbose,
                tensorboard_log=tb_dir,
                **kwargs,
            )
            if cfg.pretrain_episodes > 0:
                _warm_start(model, cfg, run_dir, env_kwargs)
        callbacks: list[BaseCallback] = []
        if cfg.save_freq > 0:
            callbacks.append(AtomicCheckpointCallback(cfg.save_freq, run_dir, cfg.algo))
        if cfg.eval_freq > 0:
            # The same wrapper chain as the training env's (SB3 copies the normalisation
            # statistics wrapper by wrapper), always in C MuJoCo: a batched env of one world
            # when training is batched (bit-identical to the single env), else DummyVecEnv.
            eval_backend = "none" if cfg.vec_backend == "none" else "cpu"
            eval_env = make_vec_env(
                cfg.env, 1, cfg.seed + 10_000, env_kwargs, vec_backend=eval_backend, **wrap
            )
            if normalize:
                eval_env = VecNormalize(eval_env, training=False, norm_reward=False)
            callbacks.append(
                SuccessEvalCallback(
                    eval_env,
                    cfg.eval_freq,
                    cfg.eval_episodes,
                    run_dir,
                    eval_seed=cfg.seed + 10_000,
                    verbose=cfg.verbose,
                    resume=cfg.resume is not None,
                )
            )
        progress = cfg.progress and _progress_available()
        if cfg.progress and not progress:
            warnings.warn(
                "progress bar needs tqdm and rich (pip install 'secr-env[train]'); disabled",
                stacklevel=2,
            )
        config = {
            "args": dataclasses.asdict(cfg),
            "run_dir": str(run_dir),
            "timesteps": timesteps,
            "n_envs": n_envs,
            "normalize": normalize,
            "hyperparams": hp,
            "resumed_from": cfg.resume,
            "resumed_at_timesteps": int(model.num_timesteps) if cfg.resume else None,
            "versions": package_versions(),
            "source": source_state(),
            "started_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
            "torch_threads": torch.get_num_threads(),
            "python": sys.version.split()[0],
        }
        config = _with_previous_config(run_dir / "config.json", config, cfg.resume is not None)
        write_text_atomic(
            run_dir / "config.json", json.dumps(config, indent=2, sort_keys=True, default=str)
        )
        if not cfg.tensorboard:
            # SB3's default logger makes an empty SB3-<date> directory in /tmp per run.
            from stable_baselines3.common.logger import HumanOutputFormat, Logger

            formats: list[KVWriter] = [HumanOutputFormat(sys.stdout)] if cfg.verbose else []
            model.set_logger(Logger(folder=None, output_formats=formats))
        model.learn(
            total_timesteps=timesteps,
            callback=callbacks,
            reset_num_timesteps=cfg.resume is None,
            progress_bar=progress,
        )
        completed = True
    except KeyboardInterrupt:
        if model is None:
            raise
        interrupted = True
    finally:
        # A second signal while saving must not leave a half-written file: ignore them now.
        old: dict[int, Any] = {
            s: signal.signal(s, signal.SIG_IGN) for s in (signal.SIGINT, signal.SIGTERM)
        }
        try:
            if model is not None and (interrupted or completed):
                name = "interrupted_model.zip" if interrupted else "final_model.zip"
                # Statistics first, stamped with the step count: a crash before the model is
                # written leaves an old model whose count no longer matches (a clear error at
                # load), never a new model silently paired with old statistics.
                vn = model.get_vec_normalize_env()
                if vn is not None:
                    save_vecnormalize_atomic(
                        vn, run_dir / "vecnormalize.npz", int(model.num_timesteps)
                    )
                buffer = getattr(model, "replay_buffer", None)
                if buffer is not None:
                    save_replay_buffer(
                        buffer, run_dir / REPLAY_BUFFER_FILE, int(model.num_timesteps)
                    )
                model_path = save_model_atomic(model, run_dir / name)
            _close(venv)
            _close(eval_env)
        finally:
            restore_signal_handlers(old)
    return TrainResult(
        run_dir=run_dir,
        model_path=model_path,
        num_timesteps=int(model.num_timesteps),
        interrupted=interrupted,
        signal=_SignalState.received,
    )


def _resume_replay_buffer(model: Any, path: Path) -> None:
    """Fill a resumed off-policy model's replay buffer from the run's ``path`` when it was
    saved at the checkpoint's step count; otherwise warn that the buffer starts empty."""
    buffer = getattr(model, "replay_buffer", None)
    if buffer is None:
        return  # on-policy
    steps = int(model.num_timesteps)
    if not path.is_file():
        warnings.warn(
            f"no {path.name} next to the checkpoint: the resumed run starts with an empty "
            "replay buffer",
            stacklevel=3,
        )
        return
    saved = replay_buffer_steps(path)
    if saved != steps:
        warnings.warn(
            f"{path} was saved at {saved} steps, the checkpoint at {steps}: the resumed run "
            "starts with an empty replay buffer",
            stacklevel=3,
        )
        return
    load_replay_buffer(buffer, path)


def exit_code(result: TrainResult | None) -> int:
    """The process exit status: 0 when training finished, else that of the signal which
    interrupted it (``result`` None: interrupted before training started)."""
    if result is not None and not result.interrupted:
        return 0
    received = _SignalState.received if result is None else result.signal
    return EXIT_SIGTERM if received == signal.SIGTERM else EXIT_SIGINT
