"""Atomic model / VecNormalize saving and checked loading of stable-baselines3 checkpoints."""

from __future__ import annotations

import json
import os
import pickle
import zipfile
from pathlib import Path
from typing import Any

from secr_env._io import atomic_path

ALGO_CLASSES = {"ppo": "PPO", "sac": "SAC", "td3": "TD3"}


def algo_class(algo: str):
    import stable_baselines3

    try:
        return getattr(stable_baselines3, ALGO_CLASSES[algo])
    except KeyError:
        raise ValueError(f"unknown algorithm {algo!r}; choose from {tuple(ALGO_CLASSES)}") from None


def save_model_atomic(model: Any, path: str | os.PathLike[str]) -> Path:
    """``model.save`` onto a temporary ``.zip`` in the same directory, fsync, ``os.replace``."""
    path = Path(path)
    if path.suffix != ".zip":
        raise ValueError(f"model path must end in .zip: {path}")
    with atomic_path(path) as tmp:
        model.save(tmp)
    return path


def save_vecnormalize_atomic(venv: Any, path: str | os.PathLike[str]) -> Path:
    with atomic_path(path) as tmp:
        venv.save(tmp)
    return Path(path)


def vecnormalize_path_for(model_path: str | os.PathLike[str]) -> Path | None:
    """Statistics saved with a checkpoint: ``<algo>_vecnormalize_<N>_steps.pkl`` for
    ``<algo>_<N>_steps.zip``, else ``vecnormalize.pkl`` in the same directory; None if neither."""
    p = Path(model_path)
    parts = p.stem.split("_")
    if len(parts) == 3 and parts[2] == "steps":
        candidate = p.with_name(f"{parts[0]}_vecnormalize_{parts[1]}_steps.pkl")
        if candidate.is_file():
            return candidate
    if p.stem == "best_model" and p.with_name("best_vecnormalize.pkl").is_file():
        return p.with_name("best_vecnormalize.pkl")
    candidate = p.with_name("vecnormalize.pkl")
    return candidate if candidate.is_file() else None


def infer_algo(model_path: str | os.PathLike[str]) -> str:
    """The algorithm of a saved model, from its policy class (PPO / SAC / TD3)."""
    data = _read_data(model_path)
    module = str((data.get("policy_class") or {}).get("__module__", ""))
    for algo in ("sac", "td3"):
        if f".{algo}." in module:
            return algo
    if "common.policies" in module:
        return "ppo"
    raise ValueError(f"checkpoint {model_path} has an unknown policy class module {module!r}")


def _read_data(model_path: str | os.PathLike[str]) -> dict[str, Any]:
    path = Path(model_path)
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint at {path}")
    try:
        with zipfile.ZipFile(path) as zf:
            return json.loads(zf.read("data"))
    except (zipfile.BadZipFile, KeyError, ValueError, EOFError, OSError) as exc:
        raise ValueError(
            f"checkpoint {path} is not a valid stable-baselines3 model: {type(exc).__name__}: {exc}"
        ) from exc


def load_model(
    model_path: str | os.PathLike[str],
    algo: str | None = None,
    env: Any = None,
    device: str = "cpu",
    **kwargs: Any,
):
    """Load a model; a missing file raises FileNotFoundError, a corrupt or truncated one
    ``ValueError("checkpoint PATH is not a valid stable-baselines3 model: ...")``."""
    path = Path(model_path)
    algo = algo or infer_algo(path)  # also validates the zip
    cls = algo_class(algo)
    try:
        return cls.load(path, env=env, device=device, **kwargs)
    except FileNotFoundError:
        raise
    except (
        zipfile.BadZipFile,
        ValueError,
        KeyError,
        EOFError,
        OSError,
        RuntimeError,
        pickle.UnpicklingError,
        AssertionError,
    ) as exc:
        raise ValueError(
            f"checkpoint {path} is not a valid stable-baselines3 model: {type(exc).__name__}: {exc}"
        ) from exc
