"""Batched simulation: K worlds per physics call (``mujoco.batch`` on CPU, MuJoCo Warp on GPU).

``BatchedVectorEnv(env_id, num_envs, backend="cpu" | "warp")`` is a gymnasium ``VectorEnv``
with the single environment's observations, rewards, termination, truncation, autoreset and
``is_success``; ``SB3BatchedVecEnv`` adapts it to stable-baselines3.
"""

from secr_env.vector.backends import BACKENDS, CpuBackend, PhysicsBackend, WarpBackend
from secr_env.vector.env import BatchedVectorEnv

__all__ = [
    "BACKENDS",
    "BatchedVectorEnv",
    "CpuBackend",
    "PhysicsBackend",
    "SB3BatchedVecEnv",
    "WarpBackend",
]


def __getattr__(name: str):
    # stable-baselines3 is an optional dependency: import the adapter only when asked for.
    if name == "SB3BatchedVecEnv":
        from secr_env.vector.sb3 import SB3BatchedVecEnv

        return SB3BatchedVecEnv
    raise AttributeError(f"module 'secr_env.vector' has no attribute {name!r}")
