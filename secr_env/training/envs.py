"""Vectorised, monitored training and evaluation environments."""

from __future__ import annotations

import multiprocessing
import signal
from typing import Any

INFO_KEYWORDS = ("is_success",)


def qualified_id(env_id: str) -> str:
    """``secr_env:ID`` so that a fresh worker process imports the package (and registers ids)."""
    return env_id if ":" in env_id else f"secr_env:{env_id}"


class EnvFactory:
    """Picklable env constructor: ``gym.make("secr_env:ID", **kwargs)`` wrapped in a Monitor.

    In a worker process it ignores SIGINT, so a Ctrl-C in the terminal (sent to the whole process
    group) reaches only the trainer, which saves and then closes the workers cleanly.
    """

    def __init__(self, env_id: str, env_kwargs: dict[str, Any] | None = None, **make_kw: Any):
        self.env_id = qualified_id(env_id)
        self.env_kwargs = dict(env_kwargs or {})
        self.make_kw = make_kw

    def __call__(self):
        import gymnasium as gym
        from stable_baselines3.common.monitor import Monitor

        if multiprocessing.parent_process() is not None:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        env = gym.make(self.env_id, **self.env_kwargs, **self.make_kw)
        return Monitor(env, info_keywords=INFO_KEYWORDS)


def make_vec_env(
    env_id: str,
    n_envs: int,
    seed: int,
    env_kwargs: dict[str, Any] | None = None,
    **make_kw: Any,
):
    """SubprocVecEnv (forkserver) for ``n_envs > 1``, else DummyVecEnv; env ``i`` seeded ``seed+i``.

    A script that calls this with ``n_envs > 1`` needs an ``if __name__ == "__main__":`` guard.
    """
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    if n_envs < 1:
        raise ValueError(f"n_envs must be >= 1, got {n_envs}")
    fns = [EnvFactory(env_id, env_kwargs, **make_kw) for _ in range(n_envs)]
    venv = SubprocVecEnv(fns, start_method="forkserver") if n_envs > 1 else DummyVecEnv(fns)
    venv.seed(seed)
    venv.action_space.seed(seed)
    return venv
