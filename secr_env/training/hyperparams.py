"""Hyper-parameters per env id from the YAML files shipped in ``secr_env/hyperparams/``."""

from __future__ import annotations

import copy
import os
import re
from importlib import resources
from pathlib import Path
from typing import Any

ALGOS = ("ppo", "sac", "td3")
#: Keys consumed by the trainer itself; every other key goes to the algorithm's constructor.
TRAINER_KEYS = ("policy", "n_timesteps", "n_envs", "normalize", "noise_type", "noise_std")


def _load_yaml(text: str, source: str) -> dict[str, Any]:
    try:
        import yaml
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ImportError("training needs PyYAML: pip install 'secr-env[train]'") from exc
    try:
        data = yaml.safe_load(text) or {}
    except yaml.YAMLError as exc:
        first = " ".join(str(exc).split())
        raise ValueError(f"{source}: not valid YAML: {first}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{source}: hyper-parameter file must be a mapping, got {type(data)}")
    return data


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict) and key != "net_arch":
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


_ENV_ID = re.compile(r"^([\w.-]+/)?[\w.-]+-v\d+$")


def _select(data: dict[str, Any], env_id: str, source: str) -> dict[str, Any]:
    """``default`` merged with the entry for ``env_id``; a flat mapping is used as is.

    A file is keyed when it has a ``default`` entry or any top-level key that is an env id
    (``Name-vN``); a keyed file without an entry for ``env_id`` gives its ``default`` (and
    ValueError when it has none, rather than passing the other ids' entries on as
    hyper-parameters).
    """
    ids = sorted(k for k in data if isinstance(k, str) and _ENV_ID.match(k))
    keyed = "default" in data or bool(ids)
    if not keyed:
        return copy.deepcopy(data)
    if env_id not in data and "default" not in data:
        raise ValueError(
            f"{source}: no entry for {env_id!r} and no 'default' entry (its entries: {ids})"
        )
    stray = sorted(set(data) - set(ids) - {"default"})
    if stray:
        raise ValueError(
            f"{source}: keyed by env id, but {stray} are neither env ids nor 'default' "
            "(put hyper-parameters under 'default' or an id)"
        )
    default = data.get("default") or {}
    entry = data.get(env_id) or {}
    for name, value in (("default", default), (env_id, entry)):
        if not isinstance(value, dict):
            raise ValueError(f"{source}: entry {name!r} must be a mapping")
    return _merge(default, entry)


def shipped_hyperparams_text(algo: str) -> str:
    if algo not in ALGOS:
        raise ValueError(f"unknown algorithm {algo!r}; choose from {ALGOS}")
    return resources.files("secr_env").joinpath(f"hyperparams/{algo}.yml").read_text("utf-8")


def load_hyperparams(
    algo: str, env_id: str, path: str | os.PathLike[str] | None = None
) -> dict[str, Any]:
    """Resolved hyper-parameters for ``algo`` on ``env_id``.

    The shipped file's ``default`` entry, then its ``env_id`` entry, then (if ``path`` is given)
    that file's ``default`` and ``env_id`` entries (or the whole file when it is a flat mapping)
    are merged in that order; later values win, nested mappings are merged key by key.
    """
    env_id = env_id.split(":", 1)[-1]
    params = _select(_load_yaml(shipped_hyperparams_text(algo), f"{algo}.yml"), env_id, algo)
    if path is not None:
        p = Path(path)
        params = _merge(params, _select(_load_yaml(p.read_text("utf-8"), str(p)), env_id, str(p)))
    return params


def linear_schedule(initial: float):
    """Linear decay from ``initial`` to 0 over training (SB3's progress_remaining)."""

    def schedule(progress_remaining: float) -> float:
        return progress_remaining * initial

    return schedule


def algo_kwargs(algo: str, params: dict[str, Any], n_actions: int) -> dict[str, Any]:
    """Constructor keyword arguments from resolved hyper-parameters (strings made objects)."""
    import numpy as np
    import torch.nn

    kwargs = {k: copy.deepcopy(v) for k, v in params.items() if k not in TRAINER_KEYS}
    for key in ("learning_rate", "clip_range"):
        value = kwargs.get(key)
        if isinstance(value, str) and value.startswith("lin_"):
            kwargs[key] = linear_schedule(float(value[4:]))
    pk = kwargs.get("policy_kwargs")
    if isinstance(pk, dict) and isinstance(pk.get("activation_fn"), str):
        name = pk["activation_fn"]
        if not hasattr(torch.nn, name):
            raise ValueError(f"unknown activation_fn {name!r} (a torch.nn class name)")
        pk["activation_fn"] = getattr(torch.nn, name)
    if isinstance(pk, dict) and isinstance(pk.get("net_arch"), dict) and algo != "ppo":
        raise ValueError("net_arch as a mapping is only for PPO")
    noise_type = params.get("noise_type")
    if noise_type and algo in ("sac", "td3"):
        from stable_baselines3.common.noise import NormalActionNoise

        if noise_type != "normal":
            raise ValueError(f"unsupported noise_type {noise_type!r}; only 'normal'")
        std = float(params.get("noise_std", 0.1))
        kwargs["action_noise"] = NormalActionNoise(np.zeros(n_actions), std * np.ones(n_actions))
    return kwargs


def check_algo_keys(algo: str, params: dict[str, Any], source: str = "hyper-parameters") -> None:
    """ValueError for a key that is neither a trainer key (:data:`TRAINER_KEYS`) nor a
    keyword argument of the algorithm's constructor (checked before any env is built)."""
    import inspect

    from secr_env.training.checkpoints import algo_class

    accepted = set(inspect.signature(algo_class(algo).__init__).parameters) - {"self", "env"}
    unknown = sorted(set(params) - accepted - set(TRAINER_KEYS))
    if unknown:
        raise ValueError(
            f"{source}: unknown key(s) {unknown} for {algo}: allowed the trainer's "
            f"{list(TRAINER_KEYS)} and {algo_class(algo).__name__}'s keyword arguments"
        )
