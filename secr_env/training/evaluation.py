"""Evaluate a saved policy: success rate with a 95% Wilson interval, returns, episode lengths."""

from __future__ import annotations

import contextlib
import json
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np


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


def _run_config(model_path: Path) -> dict[str, Any]:
    cfg = model_path.parent / "config.json"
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
) -> dict[str, Any]:
    """Run ``episodes`` episodes of a saved policy, episode ``i`` reset with seed ``seed + i``.

    ``model_path``: an SB3 checkpoint (``.zip``; VecNormalize statistics next to it are applied,
    frozen; ``algo`` is read from it), a NumPy policy file (``.npz``, see
    :mod:`secr_env.policies.trained`), or ``"shipped"`` for the policy shipped for ``env_id``.
    ``env_id``/``env_kwargs`` default to those in the run's ``config.json`` next to the model
    (or the policy file's metadata). Actions are deterministic by default. ``video``: an MP4
    of all episodes (needs imageio, ``secr-env[video]``).
    Returns ``success_rate``, ``success_ci95`` (Wilson), ``successes``, ``episodes``,
    ``mean_return``, ``std_return``, ``mean_length``, ``std_length``, ``returns``, ``lengths``,
    ``objects`` (grasp ids: the object of each episode).
    """
    os.environ.setdefault("MUJOCO_GL", "egl")
    import gymnasium as gym

    import secr_env  # noqa: F401 - registers the ids

    if episodes < 1:
        raise ValueError(f"invalid episodes={episodes}: allowed >= 1")
    policy = load_policy(model_path, env_id, algo=algo, device=device, deterministic=deterministic)
    act, path = policy.act, policy.path
    env_id = env_id or policy.env_id
    if env_kwargs is None:
        env_kwargs = dict(policy.env_kwargs)
    if not env_id:
        raise ValueError(f"no env id given and none recorded with {path}")
    make_kw = {"render_mode": "rgb_array"} if video else {}
    env = gym.make(env_id, **env_kwargs, **make_kw)
    returns: list[float] = []
    lengths: list[int] = []
    successes: list[bool] = []
    objects: list[str] = []
    with contextlib.ExitStack() as stack:
        stack.callback(env.close)
        writer = None
        if video:
            from secr_env.demo import _video_writer

            fps = int(env.metadata.get("render_fps", 50))
            writer = stack.enter_context(_video_writer(video, fps))
        for i in range(episodes):
            obs, info = env.reset(seed=seed + i)
            done, ret, length = False, 0.0, 0
            while not done:
                if writer is not None:
                    writer.append_data(env.render())
                obs, reward, terminated, truncated, info = env.step(act(obs))
                ret += float(reward)
                length += 1
                done = terminated or truncated
            returns.append(ret)
            lengths.append(length)
            successes.append(bool(info.get("is_success", False)))
            if "object" in info:
                objects.append(str(info["object"]))
    k = int(sum(successes))
    lo, hi = wilson_interval(k, episodes)
    return {
        "model": str(path),
        "env": env_id,
        "episodes": episodes,
        "seed": seed,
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


class LoadedPolicy(NamedTuple):
    """A saved policy ready to run: ``act(obs) -> action``, the file it came from, and the env
    id and keyword arguments recorded with it (None / {} if none were)."""

    act: Callable[[np.ndarray], np.ndarray]
    path: Path
    env_id: str | None
    env_kwargs: dict[str, Any]


def load_policy(
    model_path: str | os.PathLike[str],
    env_id: str | None = None,
    *,
    algo: str | None = None,
    device: str = "cpu",
    deterministic: bool = True,
) -> LoadedPolicy:
    """Load an SB3 checkpoint (``.zip``, with its frozen VecNormalize statistics), a NumPy
    policy file (``.npz``) or ``"shipped"`` (the policy shipped for ``env_id``)."""
    from secr_env.policies.trained import MlpActor, shipped_path

    if str(model_path) == "shipped":
        if not env_id:
            raise ValueError("model 'shipped' needs an env id (--env)")
        model_path = shipped_path(env_id)
    path = Path(model_path)
    if path.suffix == ".npz":
        actor = MlpActor.load(path)
        meta = actor.metadata
        return LoadedPolicy(actor.act, path, meta.get("env_id"), dict(meta.get("env_kwargs") or {}))
    from secr_env.training.checkpoints import load_model, load_vecnormalize_stats

    model = load_model(path, algo, device=device)
    vn = load_vecnormalize_stats(path)

    def act(obs: np.ndarray) -> np.ndarray:
        o = obs[None]
        if vn is not None and vn.norm_obs:
            o = vn.normalize_obs(o)
        return model.predict(o, deterministic=deterministic)[0][0]

    args = _run_config(path).get("args", {})
    return LoadedPolicy(act, path, args.get("env"), dict(args.get("env_kwargs") or {}))


def format_report(r: dict[str, Any]) -> str:
    lo, hi = r["success_ci95"]
    return (
        f"{r['env']}: {r['episodes']} episodes, success {r['success_rate']:.3f} "
        f"(95% CI {lo:.3f}-{hi:.3f}), return {r['mean_return']:.3f} +- {r['std_return']:.3f}, "
        f"length {r['mean_length']:.1f}"
    )
