"""Callbacks: atomic periodic checkpoints and evaluation by success rate."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, cast

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import VecNormalize, sync_envs_normalization

from secr_env._io import atomic_path
from secr_env.training.checkpoints import save_model_atomic, save_vecnormalize_atomic
from secr_env.training.replay import REPLAY_BUFFER_FILE, save_replay_buffer


class _EveryNSteps(BaseCallback):
    """Fires when ``num_timesteps`` crosses a multiple of ``freq`` (total env steps, all envs)."""

    def __init__(self, freq: int, verbose: int = 0):
        super().__init__(verbose)
        self.freq = int(freq)
        self._next = 0

    def _init_callback(self) -> None:
        # The model's count: this callback's own num_timesteps is only set at the first step,
        # and after a resume the next firing is the next multiple of freq, not the first step.
        n = int(self.model.num_timesteps)
        self._next = (n // self.freq + 1) * self.freq if self.freq > 0 else 0

    def _on_step(self) -> bool:
        if self.freq > 0 and self.num_timesteps >= self._next:
            self._next = (self.num_timesteps // self.freq + 1) * self.freq
            return self._fire()
        return True

    def _fire(self) -> bool:  # pragma: no cover - abstract
        raise NotImplementedError


class AtomicCheckpointCallback(_EveryNSteps):
    """``<prefix>_<N>_steps.zip`` and ``<prefix>_vecnormalize_<N>_steps.npz``, atomically; for
    off-policy models also the run's :data:`~secr_env.training.replay.REPLAY_BUFFER_FILE`."""

    def __init__(self, save_freq: int, save_path: str | os.PathLike[str], name_prefix: str):
        super().__init__(save_freq)
        self.save_path = Path(save_path)
        self.name_prefix = name_prefix

    def _fire(self) -> bool:
        n = self.num_timesteps
        buffer = getattr(self.model, "replay_buffer", None)
        if buffer is not None:  # off-policy: the run's one replay buffer file, stamped first
            save_replay_buffer(buffer, self.save_path / REPLAY_BUFFER_FILE, n)
        save_model_atomic(self.model, self.save_path / f"{self.name_prefix}_{n}_steps.zip")
        venv = self.model.get_vec_normalize_env()
        if venv is not None:
            save_vecnormalize_atomic(
                venv, self.save_path / f"{self.name_prefix}_vecnormalize_{n}_steps.npz", n
            )
        return True


class SuccessEvalCallback(_EveryNSteps):
    """Evaluate every ``eval_freq`` steps on ``eval_env`` (reseeded to ``eval_seed`` each time, so
    every evaluation sees the same episodes); keep ``best_model.zip`` by success rate (ties broken
    by mean reward) and ``evaluations.npz`` with ``timesteps``, ``success_rate``,
    ``mean_reward``, ``results`` (episode returns), ``ep_lengths`` and ``successes``.

    With ``resume=True`` an ``evaluations.npz`` already in ``log_path`` is continued: its
    entries up to the model's step count are kept (later ones belong to a run that was not
    continued) and the best score is the best of all its entries, so that ``best_model.zip``
    is only replaced by a better model."""

    def __init__(
        self,
        eval_env: Any,
        eval_freq: int,
        n_eval_episodes: int,
        log_path: str | os.PathLike[str],
        eval_seed: int,
        deterministic: bool = True,
        verbose: int = 0,
        resume: bool = False,
    ):
        super().__init__(eval_freq, verbose)
        self.resume = bool(resume)
        self.eval_env = eval_env
        self.n_eval_episodes = int(n_eval_episodes)
        self.log_path = Path(log_path)
        self.eval_seed = int(eval_seed)
        self.deterministic = deterministic
        self.best = (-np.inf, -np.inf)
        self.history: dict[str, list[Any]] = {
            k: [] for k in ("timesteps", "success_rate", "mean_reward", "results", "ep_lengths")
        }
        self.history["successes"] = []

    def _init_callback(self) -> None:
        super()._init_callback()
        path = self.log_path / "evaluations.npz"
        if not (self.resume and path.is_file()):
            return
        with np.load(path, allow_pickle=False) as old:
            saved = {k: old[k] for k in self.history}
        if len(saved["success_rate"]):
            best = int(np.lexsort((saved["mean_reward"], saved["success_rate"]))[-1])
            self.best = (float(saved["success_rate"][best]), float(saved["mean_reward"][best]))
        keep = saved["timesteps"] <= int(self.model.num_timesteps)
        for k, v in saved.items():
            self.history[k] = [x.tolist() if isinstance(x, np.ndarray) else x for x in v[keep]]

    def evaluate_now(self) -> dict[str, Any]:
        if isinstance(self.eval_env, VecNormalize) or self.model.get_vec_normalize_env():
            sync_envs_normalization(self.training_env, self.eval_env)
        successes: list[bool] = []

        def on_step(locals_: dict[str, Any], _globals: dict[str, Any]) -> None:
            if locals_["done"]:
                successes.append(bool(locals_["info"].get("is_success", False)))

        self.eval_env.seed(self.eval_seed)
        returns, lengths = cast(
            "tuple[list[float], list[int]]",  # the per-episode lists (return_episode_rewards)
            evaluate_policy(
                self.model,
                self.eval_env,
                n_eval_episodes=self.n_eval_episodes,
                deterministic=self.deterministic,
                return_episode_rewards=True,
                callback=on_step,
                warn=False,
            ),
        )
        rate = float(np.mean(successes)) if successes else 0.0
        return {
            "success_rate": rate,
            "mean_reward": float(np.mean(returns)),
            "returns": list(map(float, returns)),
            "lengths": list(map(int, lengths)),
            "successes": successes[: self.n_eval_episodes],
        }

    def _fire(self) -> bool:
        r = self.evaluate_now()
        h = self.history
        h["timesteps"].append(self.num_timesteps)
        h["success_rate"].append(r["success_rate"])
        h["mean_reward"].append(r["mean_reward"])
        h["results"].append(r["returns"])
        h["ep_lengths"].append(r["lengths"])
        h["successes"].append(r["successes"])
        with atomic_path(self.log_path / "evaluations.npz") as tmp:
            np.savez(tmp, **cast("dict[str, Any]", {k: np.asarray(v) for k, v in h.items()}))
        self.logger.record("eval/success_rate", r["success_rate"])
        self.logger.record("eval/mean_reward", r["mean_reward"])
        if self.verbose:
            print(
                f"eval at {self.num_timesteps} steps: success {r['success_rate']:.2f}, "
                f"mean reward {r['mean_reward']:.3f}"
            )
        score = (r["success_rate"], r["mean_reward"])
        if score > self.best:
            self.best = score
            save_model_atomic(self.model, self.log_path / "best_model.zip")
            venv = self.model.get_vec_normalize_env()
            if venv is not None:
                save_vecnormalize_atomic(
                    venv, self.log_path / "best_vecnormalize.npz", self.num_timesteps
                )
        return True
