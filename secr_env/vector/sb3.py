"""stable-baselines3 adapter for :class:`~secr_env.vector.env.BatchedVectorEnv`.

stable-baselines3 expects a ``VecEnv`` that resets a finished world in the same step and puts
the last observation in ``info["terminal_observation"]`` (as ``DummyVecEnv``); gymnasium's
vector envs reset on the next step instead. :class:`SB3BatchedVecEnv` bridges the two: after a
step it resets the worlds that ended (``reset(options={"reset_mask": done})``, which calls
each world's ``env.reset()`` exactly as ``DummyVecEnv`` does), so its observations, rewards,
dones and infos equal ``DummyVecEnv`` over the same single environments.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnv,
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
)

from secr_env.vector.env import BatchedVectorEnv


def _split_info(info: dict[str, Any], n: int) -> list[dict[str, Any]]:
    """Gymnasium's batched info (``key`` / ``_key`` mask arrays) as one dict per world."""
    out: list[dict[str, Any]] = [{} for _ in range(n)]
    for key, values in info.items():
        if key.startswith("_"):
            continue
        mask = info.get(f"_{key}")
        worlds = range(n) if mask is None else [i for i, m in enumerate(mask.tolist()) if m]
        if isinstance(values, np.ndarray) and values.ndim == 1 and values.dtype != object:
            scalars = values.tolist()  # Python scalars, as .item() gives, in one call
            for i in worlds:
                out[i][key] = scalars[i]
            continue
        for i in worlds:
            v = values[i]
            out[i][key] = v.item() if isinstance(v, np.generic) else v
    return out


class SB3BatchedVecEnv(VecEnv):
    """A :class:`BatchedVectorEnv` as a stable-baselines3 ``VecEnv``.

    Args:
        venv: the batched vector env (K worlds). Wrap the adapter in ``VecMonitor`` for
            episode statistics (``info_keywords=("is_success",)``).
    """

    def __init__(self, venv: BatchedVectorEnv) -> None:
        if not isinstance(venv, BatchedVectorEnv):
            raise ValueError(f"invalid venv={venv!r}: allowed a BatchedVectorEnv")
        self.venv = venv
        self._actions: np.ndarray | None = None
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)

    def reset(self) -> VecEnvObs:
        options = None
        if any(self._options):
            if any(o != self._options[0] for o in self._options):
                raise NotImplementedError(
                    "per-world reset options are not supported by the batched vector env; "
                    "set the same options for every world"
                )
            options = dict(self._options[0])
        obs, info = self.venv.reset(seed=list(self._seeds), options=options)
        self.reset_infos = _split_info(info, self.num_envs)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> VecEnvStepReturn:
        if self._actions is None:
            raise RuntimeError("step_wait() called without step_async()")
        obs, rewards, terminated, truncated, info = self.venv.step(self._actions)
        self._actions = None
        dones = terminated | truncated
        infos = _split_info(info, self.num_envs)
        for i in range(self.num_envs):
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        if dones.any():
            for j in np.flatnonzero(dones):
                infos[j]["terminal_observation"] = obs[j].copy()
            new_obs, reset_info = self.venv.reset(options={"reset_mask": dones.copy()})
            obs = obs.copy()
            obs[dones] = new_obs[dones]
            for i, ri in enumerate(_split_info(reset_info, self.num_envs)):
                if dones[i]:
                    self.reset_infos[i] = ri
        # DummyVecEnv's reward buffer is float32.
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def _targets(self, indices: VecEnvIndices) -> list[gym.Env]:
        ids = list(self._get_indices(indices))
        for i in ids:
            self.venv.sync_world(i)  # the backend holds the state between steps
        return [self.venv.envs[i] for i in ids]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return [e.get_wrapper_attr(attr_name) for e in self._targets(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for e in self._targets(indices):
            e.set_wrapper_attr(attr_name, value)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        return [
            e.get_wrapper_attr(method_name)(*method_args, **method_kwargs)
            for e in self._targets(indices)
        ]

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        from stable_baselines3.common import env_util

        return [env_util.is_wrapped(e, wrapper_class) for e in self._targets(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        raise NotImplementedError("the batched vector env does not render")
