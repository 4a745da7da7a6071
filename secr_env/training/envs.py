"""Vectorised, monitored training and evaluation environments."""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import gymnasium as gym
    from stable_baselines3.common.vec_env import VecEnv

INFO_KEYWORDS = ("is_success",)
#: ``--vec-backend`` choices: ``none`` = one process per env (SubprocVecEnv / DummyVecEnv);
#: ``cpu`` / ``warp`` = one BatchedVectorEnv (see :mod:`secr_env.vector`).
VEC_BACKENDS = ("none", "cpu", "warp")


def qualified_id(env_id: str) -> str:
    """``secr_env:ID`` so that a fresh worker process imports the package (and registers ids)."""
    return env_id if ":" in env_id else f"secr_env:{env_id}"


class EnvFactory:
    """Picklable env constructor: ``gym.make("secr_env:ID", **kwargs)`` wrapped in a Monitor and
    then in ``wrappers`` (rl-zoo3's ``env_wrapper``, as ``[(class path, kwargs), ...]``; the
    order of SB3's ``make_vec_env``).

    In a worker process it ignores SIGINT, so a Ctrl-C in the terminal (sent to the whole process
    group) reaches only the trainer, which saves and then closes the workers cleanly.
    """

    def __init__(
        self,
        env_id: str,
        env_kwargs: dict[str, Any] | None = None,
        wrappers: list[tuple[str, dict[str, Any]]] | None = None,
        monitor_kwargs: dict[str, Any] | None = None,
        **make_kw: Any,
    ):
        self.env_id = qualified_id(env_id)
        self.env_kwargs = dict(env_kwargs or {})
        self.wrappers = list(wrappers or [])
        self.monitor_kwargs = {"info_keywords": INFO_KEYWORDS, **(monitor_kwargs or {})}
        self.make_kw = make_kw

    def __call__(self):
        import gymnasium as gym
        from stable_baselines3.common.monitor import Monitor

        if multiprocessing.parent_process() is not None:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        from secr_env.training.hyperparams import apply_wrappers

        env = gym.make(self.env_id, **self.env_kwargs, **self.make_kw)
        return apply_wrappers(Monitor(env, **self.monitor_kwargs), self.wrappers)


def make_vec_env(
    env_id: str,
    n_envs: int,
    seed: int,
    env_kwargs: dict[str, Any] | None = None,
    vec_backend: str = "none",
    wrappers: list[tuple[str, dict[str, Any]]] | None = None,
    monitor_kwargs: dict[str, Any] | None = None,
    **make_kw: Any,
):
    """The training VecEnv; env ``i`` seeded ``seed+i``.

    ``vec_backend="none"``: SubprocVecEnv (forkserver) for ``n_envs > 1``, else DummyVecEnv, each
    env in a Monitor. ``"cpu"`` / ``"warp"``: one :class:`~secr_env.vector.BatchedVectorEnv` of
    ``n_envs`` worlds in this process, behind :class:`~secr_env.vector.SB3BatchedVecEnv` and a
    VecMonitor (same episode statistics).

    A script that calls this with ``n_envs > 1`` and ``vec_backend="none"`` needs an
    ``if __name__ == "__main__":`` guard.
    """
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecMonitor

    if n_envs < 1:
        raise ValueError(f"n_envs must be >= 1, got {n_envs}")
    if vec_backend not in VEC_BACKENDS:
        raise ValueError(
            f"invalid vec_backend={vec_backend!r}: allowed one of {list(VEC_BACKENDS)}"
        )
    if vec_backend != "none" and wrappers:
        raise ValueError("wrappers need vec_backend='none' (a batched env has no env to wrap)")
    if vec_backend != "none":
        from secr_env.vector import BatchedVectorEnv, SB3BatchedVecEnv

        kwargs = {**dict(env_kwargs or {}), **make_kw}
        batched = BatchedVectorEnv(
            qualified_id(env_id).split(":", 1)[-1],
            n_envs,
            backend=vec_backend,
            **kwargs,
        )
        keywords = (monitor_kwargs or {}).get("info_keywords", INFO_KEYWORDS)
        venv: VecEnv = VecMonitor(SB3BatchedVecEnv(batched), info_keywords=tuple(keywords))
    else:
        fns: list[Callable[[], gym.Env]] = [
            EnvFactory(env_id, env_kwargs, wrappers, monitor_kwargs, **make_kw)
            for _ in range(n_envs)
        ]
        venv = SubprocVecEnv(fns, start_method="forkserver") if n_envs > 1 else DummyVecEnv(fns)
    venv.seed(seed)
    venv.action_space.seed(seed)
    return venv
