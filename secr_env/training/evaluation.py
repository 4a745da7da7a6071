"""Evaluate a saved policy: success rate with a 95% Wilson interval, returns, episode lengths.

Saved policies load as :class:`~secr_env.policies.Policy` objects (:func:`load_policy`; an SB3
checkpoint through the :class:`SB3Policy` adapter) and run in
:func:`secr_env.policies.run_episode`.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from secr_env._checks import check_int
from secr_env.policies.base import Policy

if TYPE_CHECKING:
    from secr_env.policies.rollout import Transition


def wilson_interval(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion (95% for the default ``z``)."""
    if n <= 0:
        return (0.0, 1.0)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return (lo, hi)


def run_config(model_path: str | os.PathLike[str]) -> dict[str, Any]:
    """The ``config.json`` a training run wrote next to ``model_path`` (its ``"args"`` are the
    :class:`~secr_env.training.run.TrainConfig`); ``{}`` if there is none or it is unreadable."""
    cfg = Path(model_path).parent / "config.json"
    if cfg.is_file():
        try:
            return json.loads(cfg.read_text("utf-8"))
        except ValueError:
            return {}
    return {}


def evaluate(
    model_path: str | os.PathLike[str],
    env_id: str | None = None,
    episodes: int = 20,
    seed: int = 0,
    video: str | os.PathLike[str] | None = None,
    *,
    algo: str | None = None,
    env_kwargs: dict[str, Any] | None = None,
    deterministic: bool = True,
    device: str = "cpu",
    vecnormalize: str | os.PathLike[str] | None = None,
    reset_options: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Run ``episodes`` episodes of a saved policy, episode ``i`` reset with seed ``seed + i``
    and ``reset_options`` (the env's reset options, e.g. ``{"size_scale": 1.1}`` for a grasp
    env, the same for every episode; the env checks them at the first reset).

    ``model_path``: an SB3 checkpoint (``.zip``, which contains pickled objects: load only
    checkpoints you trust; the ``.npz`` normalisation statistics next to it, or
    ``vecnormalize`` when given, are applied, frozen; ``algo`` is read from it), a NumPy
    policy file (``.npz``, see
    :mod:`secr_env.policies.trained`), or ``"shipped"`` for the policy shipped for ``env_id``.
    ``env_id``/``env_kwargs`` default to those in the run's ``config.json`` next to the model
    (or the policy file's metadata). Actions are deterministic by default. ``video``: an MP4
    of all episodes, one frame after every step (needs imageio, ``secr-env[video]``, and
    without a display ``MUJOCO_GL=egl`` set before Python starts; checked first).
    Returns ``success_rate``, ``success_ci95`` (Wilson), ``successes``, ``episodes``,
    ``mean_return``, ``std_return``, ``mean_length``, ``std_length``, ``returns``, ``lengths``,
    ``objects`` (grasp ids: the object of each episode), ``seed`` and ``reset_options``.
    """
    from secr_env.policies.rollout import check_video_backend, make_env, run_episode, video_writer

    check_int("episodes", episodes, 1)
    if reset_options is not None and not isinstance(reset_options, dict):
        raise ValueError(f"invalid reset_options={reset_options!r}: allowed a dict or None")
    check_video_backend(video)
    policy = load_policy(
        model_path,
        env_id,
        algo=algo,
        device=device,
        deterministic=deterministic,
        vecnormalize=vecnormalize,
    )
    env_id = env_id or policy.env_id
    if env_kwargs is None:
        env_kwargs = dict(policy.env_kwargs)
    if not env_id:
        raise ValueError(f"no env id given and none recorded with {policy.path}")
    make_kw = {"render_mode": "rgb_array"} if video else {}
    env = make_env(env_id, **env_kwargs, **make_kw)
    returns: list[float] = []
    lengths: list[int] = []
    successes: list[bool] = []
    objects: list[str] = []
    with contextlib.ExitStack() as stack:
        stack.callback(env.close)
        on_step = None
        if video:
            fps = int(env.metadata.get("render_fps", 50))
            writer = stack.enter_context(video_writer(video, fps))

            def on_step(_: Transition) -> None:
                writer.append_data(env.render())

        for i in range(episodes):
            r = run_episode(env, policy, seed=seed + i, options=reset_options, on_step=on_step)
            returns.append(r.episode_return)
            lengths.append(r.length)
            successes.append(r.success)
            if "object" in r.info:
                objects.append(str(r.info["object"]))
    k = int(sum(successes))
    lo, hi = wilson_interval(k, episodes)
    return {
        "model": str(policy.path),
        "env": env_id,
        "episodes": episodes,
        "seed": seed,
        "reset_options": reset_options,
        "successes": k,
        "success_rate": k / episodes,
        "success_ci95": [lo, hi],
        "mean_return": float(np.mean(returns)),
        "std_return": float(np.std(returns)),
        "mean_length": float(np.mean(lengths)),
        "std_length": float(np.std(lengths)),
        "returns": returns,
        "lengths": lengths,
        "objects": objects,
        "video": str(video) if video else None,
    }


class SB3Policy:
    """A stable-baselines3 model as a :class:`~secr_env.policies.Policy` (it reads the
    observation).

    Args:
        model: the SB3 algorithm (PPO, SAC or TD3) whose ``predict`` gives the action.
        vecnormalize: the VecNormalize the model was trained with (its observation statistics
            are applied, frozen), or None.
        deterministic: the distribution's mode (True) or a sample (False, torch's generator).
    """

    def __init__(
        self, model: Any, vecnormalize: Any | None = None, deterministic: bool = True
    ) -> None:
        self.model = model
        self.vecnormalize = vecnormalize
        self.deterministic = bool(deterministic)

    @classmethod
    def load(
        cls,
        path: str | os.PathLike[str],
        algo: str | None = None,
        *,
        device: str = "cpu",
        deterministic: bool = True,
        vecnormalize: str | os.PathLike[str] | None = None,
    ) -> SB3Policy:
        """Load a checkpoint (``.zip``: pickled objects inside, load only files you trust)
        and its normalisation statistics (:func:`~secr_env.training.checkpoints.
        load_vecnormalize_stats`: ``vecnormalize``, else the ``.npz`` saved next to it)."""
        from secr_env.training.checkpoints import load_model, load_vecnormalize_stats

        stats = load_vecnormalize_stats(path, vecnormalize)  # checked before the model loads
        model = load_model(path, algo, device=device)
        return cls(model, stats, deterministic)

    def reset(self) -> None:
        """Nothing to reset (the MLP policies have no memory)."""

    def act(self, obs: np.ndarray, info: Mapping[str, Any] | None = None) -> np.ndarray:
        """The model's action for one observation, float32, shape (act_dim,); ``info`` is not
        read."""
        o = np.asarray(obs)[None]
        vn = self.vecnormalize
        if vn is not None and vn.norm_obs:
            o = vn.normalize_obs(o)
        action = self.model.predict(o, deterministic=self.deterministic)[0][0]
        return np.asarray(action, dtype=np.float32)


@dataclass(frozen=True)
class LoadedPolicy:
    """A saved policy ready to run: the :class:`~secr_env.policies.Policy`, the file it came
    from, and the env id and keyword arguments recorded with it (None / {} if none were).

    It is itself a policy (``reset`` and ``act`` are the wrapped policy's).
    """

    policy: Policy
    path: Path
    env_id: str | None
    env_kwargs: dict[str, Any]

    def reset(self) -> None:
        """Reset the wrapped policy."""
        self.policy.reset()

    def act(self, obs: np.ndarray, info: Mapping[str, Any] | None = None) -> np.ndarray:
        """The wrapped policy's action (float32, shape (3,))."""
        return self.policy.act(obs, {} if info is None else info)


def load_policy(
    model_path: str | os.PathLike[str],
    env_id: str | None = None,
    *,
    algo: str | None = None,
    device: str = "cpu",
    deterministic: bool = True,
    vecnormalize: str | os.PathLike[str] | None = None,
) -> LoadedPolicy:
    """Load an SB3 checkpoint (``.zip``, with its frozen VecNormalize statistics, as an
    :class:`SB3Policy`), a NumPy policy file (``.npz``, an
    :class:`~secr_env.policies.trained.MlpActor`) or ``"shipped"`` (the policy shipped for
    ``env_id``)."""
    from secr_env.policies.trained import MlpActor, shipped_path

    if str(model_path) == "shipped":
        if not env_id:
            raise ValueError("model 'shipped' needs an env id (--env)")
        model_path = shipped_path(env_id)
    path = Path(model_path)
    if path.suffix == ".npz":
        actor = MlpActor.load(path)
        meta = actor.metadata
        return LoadedPolicy(actor, path, meta.get("env_id"), dict(meta.get("env_kwargs") or {}))
    sb3 = SB3Policy.load(
        path, algo, device=device, deterministic=deterministic, vecnormalize=vecnormalize
    )
    args = run_config(path).get("args", {})
    return LoadedPolicy(sb3, path, args.get("env"), dict(args.get("env_kwargs") or {}))


def format_report(r: dict[str, Any]) -> str:
    lo, hi = r["success_ci95"]
    return (
        f"{r['env']}: {r['episodes']} episodes, success {r['success_rate']:.3f} "
        f"(95% CI {lo:.3f}-{hi:.3f}), return {r['mean_return']:.3f} +- {r['std_return']:.3f}, "
        f"length {r['mean_length']:.1f}"
    )
