"""Hyper-parameters per env id, in rl-baselines3-zoo's file format.

The shipped files (``secr_env/hyperparams/{ppo,sac,td3}.yml``) are rl-zoo3 hyper-parameter
files: one per algorithm, keyed by env id, each entry complete (YAML anchors and ``<<`` merge
keys share the common settings), with a ``default`` entry for ids without one. They are read
here with the zoo's semantics -- the entry for the id, else ``default``; a ``--conf-file``
replaces the shipped file; ``--hyperparams key:value`` pairs replace single keys -- so that the
same file trains the same policy under ``secr-env train`` and ``python -m rl_zoo3.train``.

One difference is deliberate: the zoo ``eval``\\ s string values (``policy_kwargs: "dict(...)"``)
and secr-env parses them with :func:`secr_env._literal.parse_literal` (data and ``nn.X``
classes only), because a hyper-parameter file may come from anywhere.
"""

from __future__ import annotations

import copy
import importlib
import os
import re
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

from secr_env._literal import parse_literal

ALGOS = ("ppo", "sac", "td3")
#: Keys consumed by the trainer itself; every other key goes to the algorithm's constructor.
TRAINER_KEYS = (
    "policy",
    "n_timesteps",
    "n_envs",
    "normalize",
    "noise_type",
    "noise_std",
    "env_kwargs",
    "env_wrapper",
    "monitor_kwargs",
)
#: rl-zoo3 keys that ``secr-env train`` does not run (train with ``python -m rl_zoo3.train``).
ZOO_ONLY_KEYS = ("frame_stack", "callback", "vec_env_wrapper", "replay_buffer_class")
#: Modules whose classes an ``env_wrapper`` entry may name (imported by name, so only
#: installed, well-known packages: a hyper-parameter file cannot import code of its own).
WRAPPER_MODULES = (
    "gymnasium.wrappers",
    "stable_baselines3.common",
    "sb3_contrib.common.wrappers",
    "rl_zoo3.wrappers",
    "secr_env",
)
_SCHEDULE_KEYS = ("learning_rate", "clip_range", "clip_range_vf")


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


_ENV_ID = re.compile(r"^([\w.-]+/)?[\w.-]+-v\d+$")


def _select(data: dict[str, Any], env_id: str, source: str) -> dict[str, Any]:
    """rl-zoo3's choice: the entry for ``env_id``, else the ``default`` entry (a copy)."""
    stray = sorted(k for k in data if not (isinstance(k, str) and _ENV_ID.match(k)))
    stray = [k for k in stray if k != "default"]
    if stray:
        raise ValueError(
            f"{source}: keyed by env id (rl-zoo3 format), but {stray} are neither env ids nor "
            "'default' (put hyper-parameters under an id or 'default')"
        )
    if env_id in data:
        name = env_id
    elif "default" in data:
        name = "default"
    else:
        ids = sorted(data)
        raise ValueError(f"{source}: no entry for {env_id!r} and no 'default' entry (has {ids})")
    entry = data[name]
    if entry is None:
        entry = {}
    if not isinstance(entry, dict):
        raise ValueError(f"{source}: entry {name!r} must be a mapping")
    return copy.deepcopy(entry)


def shipped_hyperparams_path(algo: str) -> Path:
    """Path of the shipped rl-zoo3 hyper-parameter file for ``algo`` (``ppo``, ``sac``, ``td3``)."""
    if algo not in ALGOS:
        raise ValueError(f"invalid algo={algo!r}: allowed one of {list(ALGOS)}")
    return Path(str(resources.files("secr_env").joinpath(f"hyperparams/{algo}.yml")))


def shipped_hyperparams_text(algo: str) -> str:
    return shipped_hyperparams_path(algo).read_text("utf-8")


def shipped_hyperparams(algo: str) -> dict[str, Any]:
    """The shipped file for ``algo`` as rl-zoo3 reads it (``yaml.safe_load``): env id -> entry."""
    return _load_yaml(shipped_hyperparams_text(algo), f"{algo}.yml")


def load_hyperparams(
    algo: str,
    env_id: str,
    conf_file: str | os.PathLike[str] | None = None,
    overrides: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Resolved hyper-parameters for ``algo`` on ``env_id``, as rl-zoo3 resolves them.

    ``conf_file`` (a YAML file in the zoo's format) replaces the shipped file; its entry for
    ``env_id`` (else its ``default``) is taken whole, not merged with the shipped one. Then
    ``overrides`` (the ``--hyperparams key:value`` pairs) replace single top-level keys.
    """
    env_id = env_id.split(":", 1)[-1]
    if conf_file is None:
        params = _select(shipped_hyperparams(algo), env_id, f"{algo}.yml")
    else:
        p = Path(conf_file)
        params = _select(_load_yaml(p.read_text("utf-8"), str(p)), env_id, str(p))
    params.update(copy.deepcopy(overrides or {}))
    return params


def linear_schedule(initial: float) -> Callable[[float], float]:
    """Linear decay from ``initial`` to 0 over training (SB3's progress_remaining)."""

    def schedule(progress_remaining: float) -> float:
        return progress_remaining * initial

    return schedule


def as_mapping(value: Any, key: str) -> dict[str, Any]:
    """A mapping written as YAML or as a Python-literal string (rl-zoo3's ``"dict(...)"``)."""
    if isinstance(value, str):
        value = parse_literal(value, key)
    if not isinstance(value, dict):
        raise ValueError(f"invalid {key}={value!r}: allowed a mapping or a 'dict(...)' string")
    return value


def normalize_settings(params: dict[str, Any]) -> tuple[bool, dict[str, Any]]:
    """``(normalize, VecNormalize kwargs)`` from the ``normalize`` key (bool, mapping or
    rl-zoo3's string form); like the zoo, the algorithm's ``gamma`` is passed on."""
    value = params.get("normalize", False)
    if isinstance(value, str):
        value = parse_literal(value, "normalize")
    if isinstance(value, bool):
        kwargs: dict[str, Any] = {}
        enabled = value
    elif isinstance(value, dict):
        kwargs, enabled = dict(value), True
    else:
        raise ValueError(f"invalid normalize={value!r}: allowed true, false or a mapping")
    if enabled and "gamma" in params:
        kwargs.setdefault("gamma", params["gamma"])
    return enabled, kwargs


def _resolve_class(path: str, key: str) -> type:
    module_name, _, class_name = path.rpartition(".")
    if not any(module_name == m or module_name.startswith(m + ".") for m in WRAPPER_MODULES):
        raise ValueError(
            f"invalid {key}={path!r}: allowed classes of {list(WRAPPER_MODULES)} (a file "
            "cannot import code of its own; wrap the env in your script instead)"
        )
    try:
        cls = getattr(importlib.import_module(module_name), class_name)
    except (ImportError, AttributeError):
        raise ValueError(f"invalid {key}={path!r}: no such class") from None
    if not isinstance(cls, type):
        raise ValueError(f"invalid {key}={path!r}: not a class")
    return cls


def wrapper_specs(value: Any) -> list[tuple[str, dict[str, Any]]]:
    """rl-zoo3's ``env_wrapper`` (a class path, or a list of paths and ``{path: kwargs}``) as
    ``[(path, kwargs), ...]``, each class checked (see :data:`WRAPPER_MODULES`)."""
    if value is None:
        return []
    items = value if isinstance(value, list) else [value]
    specs: list[tuple[str, dict[str, Any]]] = []
    for item in items:
        if isinstance(item, dict):
            if len(item) != 1:
                raise ValueError(f"invalid env_wrapper entry {item!r}: allowed {{path: kwargs}}")
            ((path, kwargs),) = item.items()
            kwargs = {} if kwargs is None else as_mapping(kwargs, f"env_wrapper {path}")
        else:
            path, kwargs = item, {}
        if not isinstance(path, str):
            raise ValueError(f"invalid env_wrapper entry {item!r}: allowed a class path")
        _resolve_class(path, "env_wrapper")
        specs.append((path, dict(kwargs)))
    return specs


def apply_wrappers(env: Any, specs: list[tuple[str, dict[str, Any]]]) -> Any:
    """``env`` wrapped in the classes of :func:`wrapper_specs`, first one innermost."""
    for path, kwargs in specs:
        env = _resolve_class(path, "env_wrapper")(env, **kwargs)
    return env


def algo_kwargs(algo: str, params: dict[str, Any], n_actions: int) -> dict[str, Any]:
    """Constructor keyword arguments from resolved hyper-parameters (strings made objects)."""
    import numpy as np
    import torch.nn

    kwargs = {k: copy.deepcopy(v) for k, v in params.items() if k not in TRAINER_KEYS}
    for key in _SCHEDULE_KEYS:
        value = kwargs.get(key)
        if isinstance(value, str):
            if not value.startswith("lin_"):
                raise ValueError(f"invalid {key}={value!r}: allowed a number or 'lin_<number>'")
            kwargs[key] = linear_schedule(float(value[4:]))
    if isinstance(kwargs.get("train_freq"), list):
        kwargs["train_freq"] = tuple(kwargs["train_freq"])
    if "policy_kwargs" in kwargs:
        pk = as_mapping(kwargs["policy_kwargs"], "policy_kwargs")
        if isinstance(pk.get("activation_fn"), str):
            name = pk["activation_fn"]
            if not hasattr(torch.nn, name):
                raise ValueError(f"unknown activation_fn {name!r} (a torch.nn class name)")
            pk["activation_fn"] = getattr(torch.nn, name)
        if isinstance(pk.get("net_arch"), dict) and algo != "ppo":
            raise ValueError("net_arch as a mapping is only for PPO")
        kwargs["policy_kwargs"] = pk
    noise_type = params.get("noise_type")
    if noise_type and algo in ("sac", "td3"):
        from stable_baselines3.common.noise import NormalActionNoise

        if noise_type != "normal":
            raise ValueError(f"unsupported noise_type {noise_type!r}; only 'normal'")
        std = float(params.get("noise_std", 0.1))
        kwargs["action_noise"] = NormalActionNoise(np.zeros(n_actions), std * np.ones(n_actions))
    return kwargs


#: The algorithm keys that ``--hyperparams`` may change on a resumed run: the optimiser's and
#: the loss's settings. The others shape what the checkpoint holds (the network, the buffers,
#: the exploration noise) and stay the checkpoint's.
RESUME_KEYS = {
    "ppo": (
        "learning_rate",
        "clip_range",
        "ent_coef",
        "vf_coef",
        "max_grad_norm",
        "n_epochs",
        "batch_size",
        "target_kl",
        "gamma",
        "gae_lambda",
    ),
    "sac": ("learning_rate", "gamma", "tau", "batch_size", "gradient_steps"),
    "td3": ("learning_rate", "gamma", "tau", "batch_size", "gradient_steps"),
}


def resume_overrides(algo: str, overrides: dict[str, Any]) -> dict[str, Any]:
    """The ``custom_objects`` that apply the ``--hyperparams`` overrides ``overrides`` to a
    resumed model (schedules made functions). Trainer keys (:data:`TRAINER_KEYS`) are not the
    model's and are left out. ValueError for an algorithm key outside :data:`RESUME_KEYS`,
    which a resume cannot change (before, every override was silently ignored on resume)."""
    algo_keys = {k: v for k, v in overrides.items() if k not in TRAINER_KEYS}
    allowed = RESUME_KEYS.get(algo, ())
    refused = sorted(set(algo_keys) - set(allowed))
    if refused:
        raise ValueError(
            f"invalid hyperparams {refused} with resume: a resumed {algo} keeps its "
            f"checkpoint's; allowed {list(allowed)}"
        )
    return algo_kwargs(algo, algo_keys, 0)


def check_algo_keys(algo: str, params: dict[str, Any], source: str = "hyper-parameters") -> None:
    """ValueError for a key that is neither a trainer key (:data:`TRAINER_KEYS`) nor a
    keyword argument of the algorithm's constructor, or that only rl-zoo3 runs (checked before
    any env is built); the values of ``policy_kwargs``, ``normalize``, ``env_wrapper`` and
    ``monitor_kwargs`` are parsed here too."""
    import inspect

    from secr_env.training.checkpoints import algo_class

    zoo_only = sorted(set(params) & set(ZOO_ONLY_KEYS))
    if zoo_only:
        raise ValueError(
            f"{source}: {zoo_only} are rl-zoo3 features that secr-env train does not run: "
            "train with python -m rl_zoo3.train (docs/ecosystem.md)"
        )
    accepted = set(inspect.signature(algo_class(algo).__init__).parameters) - {"self", "env"}
    unknown = sorted(set(params) - accepted - set(TRAINER_KEYS))
    if unknown:
        raise ValueError(
            f"{source}: unknown key(s) {unknown} for {algo}: allowed the trainer's "
            f"{list(TRAINER_KEYS)} and {algo_class(algo).__name__}'s keyword arguments"
        )
    if "n_timesteps" not in params or "policy" not in params:
        raise ValueError(f"{source}: an entry needs 'policy' and 'n_timesteps' (as in rl-zoo3)")
    if "policy_kwargs" in params:
        as_mapping(params["policy_kwargs"], "policy_kwargs")
    normalize_settings(params)
    wrapper_specs(params.get("env_wrapper"))
    if "env_kwargs" in params:
        as_mapping(params["env_kwargs"], "env_kwargs")
    if "monitor_kwargs" in params:
        from stable_baselines3.common.monitor import Monitor

        allowed = set(inspect.signature(Monitor.__init__).parameters) - {"self", "env"}
        bad = sorted(set(as_mapping(params["monitor_kwargs"], "monitor_kwargs")) - allowed)
        if bad:
            raise ValueError(f"{source}: monitor_kwargs {bad} unknown: allowed {sorted(allowed)}")
