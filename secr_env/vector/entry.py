"""``vector_entry_point`` creators: ``gym.make_vec(ID, num_envs=K, vectorization_mode=...)``.

``gym.make_vec("SECR-Grasp-v0", num_envs=8, vectorization_mode="vector_entry_point",
backend="cpu")`` builds a :class:`~secr_env.vector.env.BatchedVectorEnv`; every other keyword
goes to each world's ``gym.make``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from secr_env.vector.env import BatchedVectorEnv

# Registered id prefix of each robot preset (``ccecr_full`` is a CCECR with longer tendons).
_PREFIX = {"secr": "SECR", "ccecr": "CCECR", "ccecr_full": "CCECR"}


def _creator(task: str) -> Callable[..., BatchedVectorEnv]:
    def make(num_envs: int = 1, variant: str = "secr", **kwargs: Any) -> BatchedVectorEnv:
        prefix = _PREFIX.get(variant, "SECR")
        return BatchedVectorEnv(f"{prefix}-{task}-v0", num_envs, variant=variant, **kwargs)

    make.__name__ = make.__qualname__ = f"make_{task.lower()}"
    make.__doc__ = f"A batched {task} vector env of ``num_envs`` worlds (see BatchedVectorEnv)."
    return make


make_bend = _creator("Bend")
make_contract = _creator("Contract")
make_grasp = _creator("Grasp")
