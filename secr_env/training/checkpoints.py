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
    ``<algo>_<N>_steps.zip``, ``<name>_vecnormalize.pkl`` for ``<name>_model.zip`` where it
    exists, else ``vecnormalize.pkl`` in the same directory; None if none exists."""
    p = Path(model_path)
    parts = p.stem.split("_")
    if len(parts) == 3 and parts[2] == "steps":
        candidate = p.with_name(f"{parts[0]}_vecnormalize_{parts[1]}_steps.pkl")
        if candidate.is_file():
            return candidate
    if p.stem.endswith("_model"):  # best_model -> best_vecnormalize.pkl, pretrained_model -> ...
        candidate = p.with_name(f"{p.stem[: -len('_model')]}_vecnormalize.pkl")
        if candidate.is_file():
            return candidate
    candidate = p.with_name("vecnormalize.pkl")
    return candidate if candidate.is_file() else None


def load_vecnormalize_stats(model_path: str | os.PathLike[str]) -> Any:
    """The VecNormalize saved with ``model_path`` (see :func:`vecnormalize_path_for`), frozen
    (``training=False``), or None. Without a venv: only its statistics and ``normalize_obs``
    are usable, which is all that evaluation and export need."""
    vn_path = vecnormalize_path_for(model_path)
    if vn_path is None:
        return None
    with open(vn_path, "rb") as f:
        vn = pickle.load(f)  # noqa: S301 - our own training output
    vn.training = False
    return vn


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
