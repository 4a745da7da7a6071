"""Warm start from the scripted grasp: behaviour cloning of the actor, Monte-Carlo value targets.

A warm start for RL on the grasp task, whose sparse hold reward only comes 3 s after the
wrap that earns it (results with and without it: ``docs/training.md``,
``docs/grasp-physics.md``). :func:`pretrain_from_scripted` runs the
scripted grasp (:class:`~secr_env.policies.scripted.TunedGraspPolicy`, one tuned level per
object) for some episodes of :func:`secr_env.policies.run_episode` and, before RL starts:

* sets the VecNormalize observation statistics to those of the demonstrations;
* fits the actor's deterministic action to the scripted action (mean squared error);
* for PPO, fits the value function to the demonstrations' discounted returns, so that the first
  advantages are not noise that would undo the cloned actor.

RL then fine-tunes the warm-started policy as usual. The result is reported as "scripted
warm start + PPO", never as RL from scratch.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from secr_env._checks import check_int
from secr_env.policies.base import NoisyPolicy
from secr_env.policies.rollout import Transition, make_env, run_episode
from secr_env.policies.scripted import TunedGraspPolicy

if TYPE_CHECKING:
    import torch

_VAR_FLOOR = 1e-6


@dataclass(frozen=True)
class Demonstrations:
    """Scripted episodes: observations (N, obs_dim), actions (N, 3), discounted returns (N,),
    and per episode the object and the outcome."""

    obs: np.ndarray
    actions: np.ndarray
    returns: np.ndarray
    objects: tuple[str, ...]
    successes: tuple[bool, ...]


def scripted_demonstrations(
    env_id: str,
    episodes: int,
    seed: int,
    gamma: float,
    env_kwargs: dict[str, Any] | None = None,
    action_noise: float = 0.1,
) -> Demonstrations:
    """Run the scripted grasp for ``episodes`` episodes (seeds ``seed + i``) of a Grasp id.

    The executed action is the scripted one plus Gaussian noise (std ``action_noise``, clipped
    to the action bounds); the recorded label is the clean scripted action. Without the noise
    the demonstrations visit only the script's own states (the contraction servos never leave
    rest), and the cloned policy's first small error takes it where it has never been (DART,
    Laskey et al. 2017).
    """
    if "Grasp" not in env_id:
        raise ValueError(f"invalid env_id={env_id!r}: scripted demonstrations exist for Grasp ids")
    check_int("episodes", episodes, 1)
    env = make_env(env_id, **(env_kwargs or {}))
    script = TunedGraspPolicy.for_env(env)
    executed = NoisyPolicy(script, action_noise, np.random.default_rng(seed))
    obs_l: list[np.ndarray] = []
    act_l: list[np.ndarray] = []
    ret_l: list[float] = []
    objs: list[str] = []
    wins: list[bool] = []
    try:
        for i in range(episodes):
            rewards: list[float] = []

            def record(step: Transition, rewards: list[float] = rewards) -> None:
                obs_l.append(step.obs)
                act_l.append(script.act(step.obs, step.info))  # the label: the clean action
                rewards.append(step.reward)

            result = run_episode(env, executed, seed=seed + i, on_step=record)
            g, rets = 0.0, []
            for r in reversed(rewards):
                g = r + gamma * g
                rets.append(g)
            ret_l.extend(reversed(rets))
            objs.append(str(result.info["object"]))
            wins.append(result.success)
    finally:
        env.close()
    return Demonstrations(
        np.asarray(obs_l, dtype=np.float32),
        np.asarray(act_l, dtype=np.float32),
        np.asarray(ret_l, dtype=np.float32),
        tuple(objs),
        tuple(wins),
    )


def pretrain_from_scripted(
    model: Any,
    demos: Demonstrations,
    epochs: int = 30,
    batch_size: int = 256,
    learning_rate: float = 1e-3,
    seed: int = 0,
    min_updates: int = 2000,
) -> dict[str, float]:
    """Fit ``model``'s actor (and PPO's value function) to ``demos`` in place.

    The model's VecNormalize (if any) gets the demonstrations' observation statistics first.
    Returns the mean squared action error before and after, and for PPO the value error (in
    return units).
    """
    import torch
    from stable_baselines3 import PPO, SAC, TD3

    vn = model.get_vec_normalize_env()
    obs = demos.obs.astype(np.float64)
    if vn is not None and vn.norm_obs:
        vn.obs_rms.mean = obs.mean(axis=0)
        # Features the script never moves (out-of-plane angles, ~1e-9) would otherwise be
        # divided by ~1e-4 and saturate at the first deviation; 1e-6 is (1 mm or 1 mrad)^2.
        vn.obs_rms.var = np.maximum(obs.var(axis=0), _VAR_FLOOR)
        vn.obs_rms.count = float(len(obs))
        obs = vn.normalize_obs(obs)
    if vn is not None and vn.norm_reward and isinstance(model, PPO):
        raise ValueError("value pretraining needs raw rewards: set normalize norm_reward: false")
    dev = model.device
    o = torch.as_tensor(obs, dtype=torch.float32, device=dev)
    a = torch.as_tensor(demos.actions, dtype=torch.float32, device=dev)
    if not isinstance(model, PPO):  # a tanh-squashed actor cannot reach the bounds
        a = a.clamp(-0.999, 0.999)
    g = torch.as_tensor(demos.returns, dtype=torch.float32, device=dev)
    policy = model.policy
    if isinstance(model, PPO):
        params = list(policy.parameters())
    elif isinstance(model, SAC | TD3):
        params = list(policy.actor.parameters())
    else:
        raise ValueError(f"cannot pretrain {type(model).__name__}: allowed PPO, SAC, TD3")
    opt = torch.optim.Adam(params, lr=learning_rate)
    with torch.no_grad():
        before = float(torch.mean((_actor_action(model, o) - a) ** 2))
    gen = torch.Generator().manual_seed(seed)
    n = len(o)
    # Few demonstrations still get enough gradient steps.
    epochs = max(epochs, -(-min_updates // -(-n // batch_size)))
    policy.set_training_mode(True)
    act_err = val_err = float("nan")
    for _ in range(epochs):
        perm = torch.randperm(n, generator=gen)
        a_sum = v_sum = 0.0
        for start in range(0, n, batch_size):
            idx = perm[start : start + batch_size].to(dev)
            ob = o[idx]
            loss_a = torch.mean((_actor_action(model, ob) - a[idx]) ** 2)
            loss = loss_a
            if isinstance(model, PPO):
                loss_v = torch.mean((policy.predict_values(ob).flatten() - g[idx]) ** 2)
                loss = loss_a + 1e-3 * loss_v  # returns are O(100), actions O(1)
                v_sum += float(loss_v.detach()) * len(idx)
            opt.zero_grad()
            loss.backward()
            opt.step()
            a_sum += float(loss_a.detach()) * len(idx)
        act_err = a_sum / n
        val_err = v_sum / n if isinstance(model, PPO) else float("nan")
    policy.set_training_mode(False)
    if isinstance(model, SAC | TD3):  # the target actor starts from the cloned one
        target = getattr(model, "actor_target", None)
        if target is not None:
            target.load_state_dict(policy.actor.state_dict())
    return {"action_mse_before": before, "action_mse": act_err, "value_mse": val_err}


def _actor_action(model: Any, obs: Any) -> Any:
    from stable_baselines3 import PPO

    if isinstance(model, PPO):
        # A Box action space: one torch distribution (a list only for MultiCategorical).
        dist = cast(
            "torch.distributions.Distribution", model.policy.get_distribution(obs).distribution
        )
        return dist.mean
    return model.policy.actor(obs, deterministic=True)
