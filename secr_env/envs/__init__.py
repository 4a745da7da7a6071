"""Gymnasium environments (registered on ``import secr_env``)."""

from secr_env.envs.base import RollingDiskEnv
from secr_env.envs.grasp import GraspEnv
from secr_env.envs.reach import BendEnv, ContractEnv

__all__ = ["BendEnv", "ContractEnv", "GraspEnv", "RollingDiskEnv"]
