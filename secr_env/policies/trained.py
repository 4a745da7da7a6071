"""Trained policies exported to plain NumPy: run a learned controller without torch or SB3.

A policy file (``.npz``, written by :func:`secr_env.training.export.export_policy`) holds the
actor of a stable-baselines3 MLP policy (weights, biases, activation), the observation
normalisation statistics it was trained with (VecNormalize, frozen) and a JSON metadata record
(env id, algorithm, training steps, measured success rates). Inference is a few small matrix
products, so the shipped policies work in the base install (no ``[train]`` extra).

An :class:`MlpActor` implements :class:`secr_env.policies.Policy` (it reads the observation).
The package ships one policy per env id listed in :data:`SHIPPED`; load one with
:func:`load_shipped`.
"""

from __future__ import annotations

import json
import os
import zipfile
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any, cast

import numpy as np

# Env id -> policy file inside ``secr_env/policies/data``.
SHIPPED: dict[str, str] = {
    "SECR-Grasp-v0": "SECR-Grasp-v0_ppo.npz",
    "CCECR-Grasp-v0": "CCECR-Grasp-v0_ppo.npz",
}

_ACTIVATIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "tanh": np.tanh,
    "relu": lambda x: np.maximum(x, 0.0),
    "identity": lambda x: x,
}
FORMAT_VERSION = 1


@dataclass(frozen=True)
class MlpActor:
    """Deterministic actor of an MLP policy: ``action = out(act(... act(W1 o + b1) ...))``.

    Attributes:
        weights: per layer, shape (n_out, n_in) (the torch ``Linear`` layout).
        biases: per layer, shape (n_out,).
        activation: hidden activation, one of ``tanh``, ``relu``.
        squash: True for SAC/TD3 actors (``tanh`` on the output), False for PPO (the Gaussian
            mean, clipped to the action bounds as SB3's ``predict`` does).
        obs_mean, obs_var: VecNormalize statistics, shape (obs_dim,), or None.
        clip_obs: bound on the normalised observation.
        epsilon: VecNormalize's variance floor.
        action_low, action_high: action bounds, shape (act_dim,).
        metadata: what was recorded at export (env id, algorithm, steps, results).
    """

    weights: tuple[np.ndarray, ...]
    biases: tuple[np.ndarray, ...]
    activation: str
    squash: bool
    obs_mean: np.ndarray | None
    obs_var: np.ndarray | None
    clip_obs: float
    epsilon: float
    action_low: np.ndarray
    action_high: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.activation not in _ACTIVATIONS:
            raise ValueError(
                f"invalid activation={self.activation!r}: allowed {sorted(_ACTIVATIONS)}"
            )
        if not self.weights or len(self.weights) != len(self.biases):
            raise ValueError("weights and biases must be non-empty and of equal length")
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            if w.ndim != 2 or b.shape != (w.shape[0],):
                raise ValueError(f"layer {i}: weight {w.shape} and bias {b.shape} do not match")
            if i and w.shape[1] != self.weights[i - 1].shape[0]:
                raise ValueError(f"layer {i}: input size {w.shape[1]} != previous output size")
        if self.weights[-1].shape[0] != self.action_low.shape[0]:
            raise ValueError("last layer size differs from the action dimension")
        if not isinstance(self.metadata, dict):
            raise ValueError(
                f"invalid metadata of type {type(self.metadata).__name__}: allowed a JSON object"
            )

    @property
    def obs_dim(self) -> int:
        return int(self.weights[0].shape[1])

    @property
    def act_dim(self) -> int:
        return int(self.weights[-1].shape[0])

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        """The observation as the network saw it in training (float64)."""
        o = np.asarray(obs, dtype=np.float64)
        if self.obs_mean is None or self.obs_var is None:
            return o
        return np.clip(
            (o - self.obs_mean) / np.sqrt(self.obs_var + self.epsilon),
            -self.clip_obs,
            self.clip_obs,
        )

    def reset(self) -> None:
        """Nothing to reset (the actor has no memory)."""

    def act(self, obs: np.ndarray, info: Mapping[str, Any] | None = None) -> np.ndarray:
        """Deterministic action for one observation (shape (obs_dim,)) or a batch (B, obs_dim).

        The :class:`~secr_env.policies.Policy` step; ``info`` is not read. Returns float32
        actions in the action bounds, shape (act_dim,) or (B, act_dim).
        """
        o = np.asarray(obs)
        if o.shape[-1] != self.obs_dim or o.ndim not in (1, 2):
            raise ValueError(
                f"invalid obs shape {o.shape}: allowed ({self.obs_dim},) or (B, {self.obs_dim})"
            )
        if not np.all(np.isfinite(o)):
            raise ValueError("obs contains NaN or inf")
        x = self.normalize(o)
        f = _ACTIVATIONS[self.activation]
        last = len(self.weights) - 1
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            x = x @ w.T + b
            if i < last:
                x = f(x)
        if self.squash:  # SAC/TD3: tanh into [-1, 1], then rescaled to the bounds
            x = self.action_low + 0.5 * (np.tanh(x) + 1.0) * (self.action_high - self.action_low)
        return np.clip(x, self.action_low, self.action_high).astype(np.float32)

    # --- files -----------------------------------------------------------------------------
    def arrays(self) -> dict[str, np.ndarray]:
        """The arrays written to a policy file."""
        out: dict[str, np.ndarray] = {
            "format_version": np.array(FORMAT_VERSION),
            "n_layers": np.array(len(self.weights)),
            "activation": np.array(self.activation),
            "squash": np.array(self.squash),
            "clip_obs": np.array(self.clip_obs),
            "epsilon": np.array(self.epsilon),
            "action_low": self.action_low,
            "action_high": self.action_high,
            "metadata": np.array(json.dumps(self.metadata, sort_keys=True)),
        }
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            out[f"w{i}"], out[f"b{i}"] = w, b
        if self.obs_mean is not None and self.obs_var is not None:
            out["obs_mean"], out["obs_var"] = self.obs_mean, self.obs_var
        return out

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the policy file ``path`` (``.npz``) atomically; returns the path."""
        from secr_env._io import atomic_path

        with atomic_path(path) as tmp, open(tmp, "wb") as f:
            np.savez_compressed(f, **cast("dict[str, Any]", self.arrays()))
        return Path(path)

    def with_metadata(self, **entries: Any) -> MlpActor:
        """A copy with ``entries`` added to :attr:`metadata`."""
        return replace(self, metadata={**self.metadata, **entries})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> MlpActor:
        """Read a policy file; a missing, truncated or foreign file raises a clear error."""
        p = Path(path)
        if not p.is_file():
            raise FileNotFoundError(f"no policy file at {p}")
        try:
            with np.load(p, allow_pickle=False) as z:
                version = int(z["format_version"])
                if version != FORMAT_VERSION:
                    raise ValueError(
                        f"format_version {version}, this package reads {FORMAT_VERSION}"
                    )
                n = int(z["n_layers"])
                has_norm = "obs_mean" in z.files
                return cls(
                    weights=tuple(np.array(z[f"w{i}"], dtype=np.float64) for i in range(n)),
                    biases=tuple(np.array(z[f"b{i}"], dtype=np.float64) for i in range(n)),
                    activation=str(z["activation"]),
                    squash=bool(z["squash"]),
                    obs_mean=np.array(z["obs_mean"], dtype=np.float64) if has_norm else None,
                    obs_var=np.array(z["obs_var"], dtype=np.float64) if has_norm else None,
                    clip_obs=float(z["clip_obs"]),
                    epsilon=float(z["epsilon"]),
                    action_low=np.array(z["action_low"], dtype=np.float64),
                    action_high=np.array(z["action_high"], dtype=np.float64),
                    metadata=json.loads(str(z["metadata"])),
                )
        except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile) as exc:
            if isinstance(exc, FileNotFoundError):
                raise
            raise ValueError(f"{p} is not a valid secr-env policy file: {exc}") from exc


def shipped_path(env_id: str) -> Path:
    """Path of the policy shipped for ``env_id``; ValueError if there is none."""
    if env_id not in SHIPPED:
        raise ValueError(
            f"invalid env_id={env_id!r}: a shipped policy exists for {sorted(SHIPPED)}"
        )
    return Path(str(resources.files("secr_env.policies").joinpath("data", SHIPPED[env_id])))


def load_shipped(env_id: str = "SECR-Grasp-v0") -> MlpActor:
    """The trained policy shipped with the package for ``env_id``."""
    return MlpActor.load(shipped_path(env_id))
