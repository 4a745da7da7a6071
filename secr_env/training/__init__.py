"""Training infrastructure: stable-baselines3 PPO / SAC / TD3 on the secr_env environments.

* :func:`train` with a :class:`TrainConfig` (``train.py`` / ``secr-env train``) writes
  ``LOG_DIR/<env>_<algo>_s<seed>/``: ``config.json``, ``<algo>_<N>_steps.zip`` checkpoints,
  ``best_model.zip`` (by evaluation success rate), ``evaluations.npz``, ``final_model.zip``
  (or ``interrupted_model.zip``), and ``vecnormalize.npz`` with ``--normalize``. Every model
  file is written atomically.
* Exit codes of the command: 0 finished, 130 SIGINT, 143 SIGTERM (a loadable
  ``interrupted_model.zip`` is saved first), 2 bad arguments or checkpoint.
* :func:`evaluate` reports the success rate with a 95% Wilson interval.

Importing this package does not import torch or stable-baselines3.
"""

from __future__ import annotations

from secr_env.training.cli import add_evaluate_parser, add_train_parser, main
from secr_env.training.hyperparams import load_hyperparams

__all__ = [
    "TrainConfig",
    "TrainResult",
    "add_evaluate_parser",
    "add_train_parser",
    "evaluate",
    "load_hyperparams",
    "load_model",
    "main",
    "train",
    "wilson_interval",
]


def __getattr__(name: str):
    if name in ("TrainConfig", "TrainResult", "train"):
        from secr_env.training import run

        return getattr(run, name)
    if name in ("evaluate", "wilson_interval"):
        from secr_env.training import evaluation as _ev

        return getattr(_ev, name)
    if name == "load_model":
        from secr_env.training.checkpoints import load_model

        return load_model
    raise AttributeError(name)
