"""Atomic model / VecNormalize saving and checked loading of stable-baselines3 checkpoints."""

from __future__ import annotations

import json
import os
import pickle
import zipfile
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from secr_env._io import atomic_path

if TYPE_CHECKING:
    from stable_baselines3.common.running_mean_std import RunningMeanStd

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


#: What a checkpoint file is, for help texts and docs.
TRUST_NOTE = (
    "stable-baselines3 checkpoints (.zip) contain pickled Python objects: load only files you "
    "trust; share policies as the NumPy .npz of 'secr-env export'"
)
_STATS_FIELDS = {
    "obs_mean": 1,
    "obs_var": 1,
    "obs_count": 0,
    "ret_mean": 0,
    "ret_var": 0,
    "ret_count": 0,
    "clip_obs": 0,
    "clip_reward": 0,
    "gamma": 0,
    "epsilon": 0,
    "norm_obs": 0,
    "norm_reward": 0,
}


@dataclass(frozen=True)
class NormalizationStats:
    """VecNormalize's running statistics without its env, stored as a NumPy ``.npz`` (no
    pickle): everything evaluation, export and a resumed training need."""

    obs_mean: np.ndarray
    obs_var: np.ndarray
    obs_count: float
    ret_mean: float
    ret_var: float
    ret_count: float
    clip_obs: float
    clip_reward: float
    gamma: float
    epsilon: float
    norm_obs: bool
    norm_reward: bool
    num_timesteps: int = -1
    """The model's step count when these were saved (-1: unknown), so that a model and
    statistics from different moments (a crash between the two writes) are caught."""

    @classmethod
    def from_vecnormalize(cls, vn: Any, num_timesteps: int = -1) -> NormalizationStats:
        if isinstance(vn.obs_rms, dict):
            raise ValueError("dict observation spaces are not supported")
        return cls(
            obs_mean=np.array(vn.obs_rms.mean, dtype=np.float64),
            obs_var=np.array(vn.obs_rms.var, dtype=np.float64),
            obs_count=float(vn.obs_rms.count),
            ret_mean=float(np.asarray(vn.ret_rms.mean)),
            ret_var=float(np.asarray(vn.ret_rms.var)),
            ret_count=float(vn.ret_rms.count),
            clip_obs=float(vn.clip_obs),
            clip_reward=float(vn.clip_reward),
            gamma=float(vn.gamma),
            epsilon=float(vn.epsilon),
            norm_obs=bool(vn.norm_obs),
            norm_reward=bool(vn.norm_reward),
            num_timesteps=int(num_timesteps),
        )

    @property
    def obs_rms(self) -> Any:
        """The observation statistics as VecNormalize's ``obs_rms`` (``mean``, ``var``,
        ``count``)."""
        return SimpleNamespace(mean=self.obs_mean, var=self.obs_var, count=self.obs_count)

    def normalize_obs(self, obs: np.ndarray) -> np.ndarray:
        """VecNormalize's observation normalisation (the same arithmetic, float32 out); the
        identity when ``norm_obs`` is False."""
        if not self.norm_obs:
            return obs
        z = (obs - self.obs_mean) / np.sqrt(self.obs_var + self.epsilon)
        return np.clip(z, -self.clip_obs, self.clip_obs).astype(np.float32)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the statistics to ``path`` (``.npz``, atomically)."""
        path = Path(path)
        if path.suffix != ".npz":
            raise ValueError(f"invalid path={str(path)!r}: allowed a path ending in .npz")
        fields = (*_STATS_FIELDS, "num_timesteps")
        with atomic_path(path) as tmp, open(tmp, "wb") as f:
            np.savez(f, **cast("dict[str, Any]", {k: np.asarray(getattr(self, k)) for k in fields}))
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> NormalizationStats:
        """Read statistics written by :meth:`save` (never unpickles); ValueError for a file
        that is not one."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"no normalisation statistics at {path}")
        try:
            with np.load(path, allow_pickle=False) as z:
                values = {k: np.asarray(z[k]) for k in _STATS_FIELDS}
                steps = int(z["num_timesteps"]) if "num_timesteps" in z.files else -1
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
            raise ValueError(
                f"{path} is not a valid normalisation statistics file: {type(exc).__name__}: {exc}"
            ) from exc
        for k, ndim in _STATS_FIELDS.items():
            v = values[k]
            if v.ndim != ndim or not np.all(np.isfinite(v.astype(np.float64))):
                raise ValueError(f"{path} is not a valid normalisation statistics file: {k}")
        if values["obs_mean"].shape != values["obs_var"].shape:
            raise ValueError(f"{path} is not a valid normalisation statistics file: obs shapes")
        scalars: dict[str, Any] = {
            k: (bool(v) if k.startswith("norm_") else float(v))
            for k, v in values.items()
            if _STATS_FIELDS[k] == 0
        }
        return cls(
            obs_mean=values["obs_mean"].astype(np.float64),
            obs_var=values["obs_var"].astype(np.float64),
            num_timesteps=steps,
            **scalars,
        )

    def to_vecnormalize(self, venv: Any, training: bool = True) -> Any:
        """A ``VecNormalize`` around ``venv`` that continues from these statistics."""
        from stable_baselines3.common.vec_env import VecNormalize

        vn = VecNormalize(
            venv,
            training=training,
            norm_obs=self.norm_obs,
            norm_reward=self.norm_reward,
            clip_obs=self.clip_obs,
            clip_reward=self.clip_reward,
            gamma=self.gamma,
            epsilon=self.epsilon,
        )
        obs_rms = cast("RunningMeanStd", vn.obs_rms)  # a Box space's (not a Dict space's)
        if obs_rms.mean.shape != self.obs_mean.shape:
            raise ValueError(
                f"normalisation statistics of shape {self.obs_mean.shape} for observations of "
                f"shape {obs_rms.mean.shape}"
            )
        obs_rms.mean, obs_rms.var = self.obs_mean.copy(), self.obs_var.copy()
        obs_rms.count = self.obs_count
        # SB3 infers ndarray for RunningMeanStd.mean/var; shape () statistics hold float64
        # scalars (as SB3's own update_from_moments stores them).
        vn.ret_rms.mean, vn.ret_rms.var = np.float64(self.ret_mean), np.float64(self.ret_var)  # type: ignore[assignment]
        vn.ret_rms.count = self.ret_count
        return vn


def save_vecnormalize_atomic(
    venv: Any, path: str | os.PathLike[str], num_timesteps: int = -1
) -> Path:
    """``venv``'s statistics as :class:`NormalizationStats` at ``path`` (``.npz``), stamped
    with the model's step count."""
    return NormalizationStats.from_vecnormalize(venv, num_timesteps).save(path)


def vecnormalize_path_for(model_path: str | os.PathLike[str]) -> Path | None:
    """Statistics saved with a checkpoint: ``<algo>_vecnormalize_<N>_steps.npz`` for
    ``<algo>_<N>_steps.zip``, ``<name>_vecnormalize.npz`` for ``<name>_model.zip`` where it
    exists, else ``vecnormalize.npz`` in the same directory; None if none exists. Pickled
    ``.pkl`` statistics (older runs) are never picked up here: pass them explicitly."""
    p = Path(model_path)
    parts = p.stem.split("_")
    if len(parts) == 3 and parts[2] == "steps":
        candidate = p.with_name(f"{parts[0]}_vecnormalize_{parts[1]}_steps.npz")
        if candidate.is_file():
            return candidate
    if p.stem.endswith("_model"):  # best_model -> best_vecnormalize.npz, pretrained_model -> ...
        candidate = p.with_name(f"{p.stem[: -len('_model')]}_vecnormalize.npz")
        if candidate.is_file():
            return candidate
    candidate = p.with_name("vecnormalize.npz")
    return candidate if candidate.is_file() else None


def load_vecnormalize_stats(
    model_path: str | os.PathLike[str], path: str | os.PathLike[str] | None = None
) -> NormalizationStats | None:
    """The normalisation statistics of ``model_path``: ``path`` when given, else the ``.npz``
    saved next to it (:func:`vecnormalize_path_for`), else None.

    ``path`` may be a pickled VecNormalize (``.pkl``, what secr-env wrote before
    :class:`NormalizationStats`): it is unpickled only because it was named explicitly, so
    pass only files you trust. A corrupt file raises ValueError.
    """
    if path is None:
        found = vecnormalize_path_for(model_path)
        if found is None:
            return None
        stats = NormalizationStats.load(found)
        steps = _read_data(model_path).get("num_timesteps")
        if stats.num_timesteps >= 0 and steps is not None and int(steps) != stats.num_timesteps:
            raise ValueError(
                f"{found} was saved at {stats.num_timesteps} steps but {model_path} at {steps}: "
                "they are not a pair (a crash between the two writes?); name the statistics to "
                "use with --vecnormalize"
            )
        return stats
    p = Path(path)
    if p.suffix != ".pkl":
        return NormalizationStats.load(p)
    if not p.is_file():
        raise FileNotFoundError(f"no normalisation statistics at {p}")
    try:
        with open(p, "rb") as f:
            vn = pickle.load(f)  # noqa: S301 - named explicitly by the user
        return NormalizationStats.from_vecnormalize(vn)
    except (pickle.UnpicklingError, EOFError, AttributeError, ValueError, TypeError) as exc:
        raise ValueError(
            f"{p} is not a valid pickled VecNormalize: {type(exc).__name__}: {exc}"
        ) from exc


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
