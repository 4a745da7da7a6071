"""Evaluate a saved policy: success rate with a 95% Wilson interval, returns, episode lengths."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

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
    """Run ``episodes`` episodes of a saved model (deterministic actions by default).

    ``env_id``/``env_kwargs`` default to those in the run's ``config.json`` next to the model;
    ``algo`` is read from the checkpoint. VecNormalize statistics next to the model are applied
    (frozen). ``video``: an MP4 of all episodes (needs imageio, ``secr-env[video]``).
    Returns ``success_rate``, ``success_ci95`` (Wilson), ``successes``, ``episodes``,
    ``mean_return``, ``std_return``, ``mean_length``, ``std_length``, ``returns``, ``lengths``.
    """
    os.environ.setdefault("MUJOCO_GL", "egl")
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from secr_env.training.checkpoints import load_model, vecnormalize_path_for
    from secr_env.training.envs import EnvFactory

    path = Path(model_path)
    cfg = _run_config(path)
    env_id = env_id or cfg.get("args", {}).get("env")
    if not env_id:
        raise ValueError(f"no env id given and no config.json next to {path}")
    if env_kwargs is None:
        env_kwargs = dict(cfg.get("args", {}).get("env_kwargs") or {})
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    model = load_model(path, algo, device=device)
    make_kw = {"render_mode": "rgb_array"} if video else {}
    base = DummyVecEnv([EnvFactory(env_id, env_kwargs, **make_kw)])
    venv = base
    vn_path = vecnormalize_path_for(path)
    if vn_path is not None:
        venv = VecNormalize.load(str(vn_path), venv)
        venv.training = False
        venv.norm_reward = False
    returns: list[float] = []
    lengths: list[int] = []
    successes: list[bool] = []
    writer_cm = None
    try:
        writer = None
        if video:
            from secr_env.demo import _video_writer

            fps = int(base.envs[0].metadata.get("render_fps", 50))
            writer_cm = _video_writer(video, fps)
            writer = writer_cm.__enter__()
        venv.seed(seed)
        obs = venv.reset()
        ep_ret, ep_len = 0.0, 0
        while len(returns) < episodes:
            if writer is not None:
                writer.append_data(base.envs[0].render())
            action, _ = model.predict(obs, deterministic=deterministic)
            obs, reward, done, info = venv.step(action)
            raw = info[0].get("episode")
            ep_ret += float(venv.get_original_reward()[0] if vn_path else reward[0])
            ep_len += 1
            if done[0]:
                if raw is not None:  # Monitor's unnormalised numbers
                    ep_ret, ep_len = float(raw["r"]), int(raw["l"])
                returns.append(ep_ret)
                lengths.append(ep_len)
                successes.append(bool(info[0].get("is_success", False)))
                ep_ret, ep_len = 0.0, 0
        if writer_cm is not None:
            writer_cm.__exit__(None, None, None)
            writer_cm = None
    except BaseException as exc:
        if writer_cm is not None:
            writer_cm.__exit__(type(exc), exc, exc.__traceback__)
        raise
    finally:
        venv.close()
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
        "video": str(video) if video else None,
    }


def format_report(r: dict[str, Any]) -> str:
    lo, hi = r["success_ci95"]
    return (
        f"{r['env']}: {r['episodes']} episodes, success {r['success_rate']:.3f} "
        f"(95% CI {lo:.3f}-{hi:.3f}), return {r['mean_return']:.3f} +- {r['std_return']:.3f}, "
        f"length {r['mean_length']:.1f}"
    )
