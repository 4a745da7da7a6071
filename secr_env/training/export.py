"""Export a stable-baselines3 checkpoint to a NumPy policy file (:mod:`secr_env.policies.trained`).

Only the deterministic actor is kept (and the frozen observation statistics), which is what
evaluation and the demo need; the value function and optimiser state are dropped, so a policy
file is a few hundred kB instead of a few MB and loads without torch.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from secr_env.policies.trained import MlpActor

_ACT_NAMES = {"Tanh": "tanh", "ReLU": "relu"}


def _linear_stack(modules: list[Any]) -> tuple[list[np.ndarray], list[np.ndarray], set[str]]:
    import torch.nn as nn

    weights, biases, acts = [], [], set()
    for m in modules:
        if isinstance(m, nn.Linear):
            weights.append(m.weight.detach().cpu().numpy().astype(np.float64))
            biases.append(m.bias.detach().cpu().numpy().astype(np.float64))
        elif isinstance(m, nn.Sequential):
            w, b, a = _linear_stack(list(m))
            weights += w
            biases += b
            acts |= a
        elif type(m).__name__ in _ACT_NAMES:
            acts.add(_ACT_NAMES[type(m).__name__])
        elif isinstance(m, nn.Flatten | nn.Identity):
            continue
        else:
            raise ValueError(f"cannot export layer {type(m).__name__}: only MLP policies")
    return weights, biases, acts


def actor_from_model(
    model: Any,
    obs_rms: Any = None,
    clip_obs: float = 10.0,
    epsilon: float = 1e-8,
    metadata: dict[str, Any] | None = None,
) -> MlpActor:
    """The deterministic actor of an SB3 PPO, SAC or TD3 MLP model as an :class:`MlpActor`.

    ``obs_rms``: VecNormalize's ``obs_rms`` (RunningMeanStd) or None.
    """
    from stable_baselines3 import PPO, SAC, TD3
    from stable_baselines3.common.torch_layers import FlattenExtractor

    policy = model.policy
    extractor = getattr(policy, "features_extractor", None) or policy.actor.features_extractor
    if not isinstance(extractor, FlattenExtractor):
        raise ValueError(f"cannot export features extractor {type(extractor).__name__}")
    if isinstance(model, PPO):
        hidden = list(policy.mlp_extractor.policy_net)
        out = [policy.action_net]
        squash, algo = False, "ppo"
    elif isinstance(model, SAC):
        hidden = list(policy.actor.latent_pi)
        out = [policy.actor.mu]
        squash, algo = True, "sac"
    elif isinstance(model, TD3):
        layers = list(policy.actor.mu)
        if type(layers[-1]).__name__ != "Tanh":
            raise ValueError("TD3 actor without a final Tanh")
        hidden, out = layers[:-2], [layers[-2]]
        squash, algo = True, "td3"
    else:
        raise ValueError(f"cannot export {type(model).__name__}: allowed PPO, SAC, TD3")
    w, b, acts = _linear_stack(hidden)
    wo, bo, _ = _linear_stack(out)
    if len(acts) > 1:
        raise ValueError(f"mixed activations {sorted(acts)} cannot be exported")
    space = model.action_space
    return MlpActor(
        weights=tuple(w + wo),
        biases=tuple(b + bo),
        activation=acts.pop() if acts else "tanh",
        squash=squash,
        obs_mean=None if obs_rms is None else np.array(obs_rms.mean, dtype=np.float64),
        obs_var=None if obs_rms is None else np.array(obs_rms.var, dtype=np.float64),
        clip_obs=float(clip_obs),
        epsilon=float(epsilon),
        action_low=np.array(space.low, dtype=np.float64),
        action_high=np.array(space.high, dtype=np.float64),
        metadata={"algo": algo, "num_timesteps": int(model.num_timesteps), **(metadata or {})},
    )


def export_policy(
    model_path: str | os.PathLike[str],
    out_path: str | os.PathLike[str],
    metadata: dict[str, Any] | None = None,
    vecnormalize: str | os.PathLike[str] | None = None,
) -> MlpActor:
    """Write the actor of the checkpoint ``model_path`` to ``out_path`` (``.npz``, atomically).

    The normalisation statistics (``vecnormalize``, else the ``.npz`` saved next to the
    checkpoint, see :func:`secr_env.training.checkpoints.load_vecnormalize_stats`) are
    included when present. The checkpoint contains pickled objects: export only checkpoints
    you trust; the ``.npz`` it writes is safe to share.
    """
    from secr_env.training.checkpoints import load_model, load_vecnormalize_stats

    out = Path(out_path)
    if out.suffix != ".npz":
        raise ValueError(f"invalid out_path={str(out)!r}: allowed a path ending in .npz")
    vn = load_vecnormalize_stats(model_path, vecnormalize)
    model = load_model(model_path)
    obs_rms, clip_obs, eps = None, 10.0, 1e-8
    if vn is not None and vn.norm_obs:
        obs_rms, clip_obs, eps = vn.obs_rms, float(vn.clip_obs), float(vn.epsilon)
    actor = actor_from_model(model, obs_rms, clip_obs, eps, metadata)
    actor.save(out)
    return actor
