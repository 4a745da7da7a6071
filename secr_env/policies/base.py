"""The one policy interface every controller implements, and two generic policies.

A :class:`Policy` runs in an episode loop (:func:`secr_env.policies.rollout.run_episode`)::

    obs, info = env.reset(seed=seed)
    policy.reset()
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy.act(obs, info))

``obs`` and ``info`` are what the environment returned from the last ``reset`` or ``step``.
Every environment of this package puts the simulated time (s) in ``info["time"]``; the grasp
environments also put the episode's object in ``info["object"]``. Scripted policies read the
time, trained ones the observation. The action is the normalised servo command
``[bending, contraction A, contraction B]``: float32, shape (3,), in [-1, 1] (-1 = servo at
rest).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol, runtime_checkable

import numpy as np

ACTION_DIM = 3


@runtime_checkable
class Policy(Protocol):
    """A controller for one environment of this package.

    ``reset()`` is called once at the start of every episode, after ``env.reset``; ``act(obs,
    info)`` once per control step with the observation and ``info`` the environment returned
    last, and returns the action: float32, shape (3,), normalised servo commands in [-1, 1].
    """

    def reset(self) -> None:
        """Start a new episode (a stateless policy does nothing)."""
        ...

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """The action (float32, shape (3,)) for observation ``obs`` and step ``info``."""
        ...


class RandomPolicy:
    """Uniform random actions in [-1, 1] from its own generator.

    ``reset()`` does not reseed: a run seeded once gives a new, reproducible action sequence in
    every episode.

    Args:
        seed: seed of the generator (``numpy.random.default_rng``), or a generator to draw from.
    """

    def __init__(self, seed: int | np.random.Generator | None = None) -> None:
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)

    def reset(self) -> None:
        """Nothing to reset (the generator runs on across episodes)."""

    def act(self, obs: np.ndarray, info: Mapping[str, Any] | None = None) -> np.ndarray:
        """A uniform random action, float32, shape (3,); ``obs`` and ``info`` are not read."""
        return self.rng.uniform(-1, 1, ACTION_DIM).astype(np.float32)


class NoisyPolicy:
    """Another policy's action plus Gaussian noise, clipped to [-1, 1].

    Every step draws one standard normal sample of shape (3,) from ``rng`` (also when ``std``
    is 0, so the random stream does not depend on ``std``).

    Args:
        policy: the policy whose actions are perturbed.
        std: standard deviation of the noise, in normalised action units (>= 0).
        rng: the generator the noise is drawn from.
    """

    def __init__(self, policy: Policy, std: float, rng: np.random.Generator) -> None:
        if not std >= 0.0:
            raise ValueError(f"invalid std={std!r}: allowed a real number >= 0")
        self.policy = policy
        self.std = float(std)
        self.rng = rng

    def reset(self) -> None:
        """Reset the wrapped policy."""
        self.policy.reset()

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """The wrapped policy's action plus noise, clipped to [-1, 1]; float32, shape (3,)."""
        a = self.policy.act(obs, info)
        noisy = np.clip(a + self.std * self.rng.standard_normal(a.shape), -1.0, 1.0)
        return noisy.astype(np.float32)
