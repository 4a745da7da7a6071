"""``vector_entry_point`` creators: ``gym.make_vec(ID, num_envs=K, vectorization_mode=...)``.

``gym.make_vec("SECR-Grasp-v0", num_envs=8, vectorization_mode="vector_entry_point",
backend="cpu")`` builds a :class:`~secr_env.vector.env.BatchedVectorEnv`; every other keyword
goes to each world's ``gym.make``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from secr_env.envs.registration import env_id
from secr_env.vector.env import BatchedVectorEnv


def _creator(task: str) -> Callable[..., BatchedVectorEnv]:
    def make(num_envs: int = 1, variant: str = "secr", **kwargs: Any) -> BatchedVectorEnv:
        return BatchedVectorEnv(env_id(variant, task), num_envs, variant=variant, **kwargs)

    make.__name__ = make.__qualname__ = f"make_{task.lower()}"
    make.__doc__ = f"A batched {task} vector env of ``num_envs`` worlds (see BatchedVectorEnv)."
    return make


make_bend = _creator("Bend")
make_contract = _creator("Contract")
make_grasp = _creator("Grasp")
