"""A gymnasium ``VectorEnv`` whose K worlds are stepped in one batched physics call.

:class:`BatchedVectorEnv` holds K single environments made exactly as ``gym.make(env_id,
**kwargs)`` makes them (each seeded as ``env.reset(seed=...)`` seeds it): their resets are the
single environment's own code. A step advances all K worlds in one call of the chosen physics
backend, then runs the environment's task (:mod:`secr_env.tasks`) for all of them at once: the
same array code that a single environment runs for its one world, so observations, rewards,
termination, success and ``info`` cannot drift from it. Autoreset (``NEXT_STEP``), ``info``
batching and seeding are those of :class:`gymnasium.vector.SyncVectorEnv`, which this class
extends.

Exactness: the ``cpu`` backend is bit-identical to K separate environments. A world whose
batched step raised a MuJoCo warning or error is re-stepped by the single environment's code
from its state before the step, so divergence handling is exact too.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NoReturn, cast

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, SyncVectorEnv

from secr_env._checks import check_int
from secr_env.envs.base import RollingDiskEnv
from secr_env.envs.grasp import GraspEnv
from secr_env.sim.simulation import Simulation, rate_limited_setpoints, servo_targets
from secr_env.sim.state import BatchState
from secr_env.tasks.base import Task
from secr_env.tasks.grasp import add_contact_sensors
from secr_env.vector.backends import BACKENDS, PhysicsBackend, make_backend


class BatchedVectorEnv(SyncVectorEnv):
    """K rolling-disk environments, physics stepped in one batched call per control step.

    Args:
        env_id: a registered id, e.g. ``"SECR-Grasp-v0"``.
        num_envs: number of worlds K (>= 1).
        backend: ``"cpu"`` (``mujoco.batch``, all cores, bit-identical) or ``"warp"`` (MuJoCo
            Warp, optional extra ``secr-env[warp]``; CUDA or Warp's CPU device).
        backend_options: for ``"cpu"``: ``nthread`` (default all cores); for ``"warp"``:
            ``device`` (e.g. ``"cuda:0"``, ``"cpu"``), ``nconmax``, ``njmax`` (per world).
        copy: return copies of the batched observations (as ``SyncVectorEnv``).
        **env_kwargs: keyword arguments of ``gym.make`` for every world (``max_episode_steps``,
            ``object``, ``robot``, reward weights, ...).

    The worlds' state stays in the backend between steps; ``worlds[i].data`` and the
    world's task state are brought up to date by :meth:`sync_world` (the SB3 adapter's
    ``get_attr`` / ``env_method`` do it). On ``cpu`` the grasp scene gets two contact sensors
    per object (:func:`~secr_env.tasks.grasp.add_contact_sensors`; they do not act on the
    physics), read from the batch's ``sensordata``; a step with more robot contacts than
    sensor slots reads the contact lists instead. On ``warp`` a world whose state turns
    non-finite ends its episode as a diverged single env does (truncated,
    ``info["sim_unstable"]``) instead of being re-stepped in C MuJoCo.

    Spaces: ``action_space`` is ``Box(-1, 1, (K, 3), float32)``; ``observation_space`` is the
    single environment's, batched to ``(K, obs_dim)``. ``reset(seed=s)`` seeds world ``i`` with
    ``s + i``, as ``SyncVectorEnv`` does. ``metadata["autoreset_mode"]`` is ``NEXT_STEP``: the
    step after an episode ended resets that world and returns its reset observation with reward
    0.

    Raises:
        ValueError: a bad ``num_envs``, ``backend`` or backend option; ``render_mode`` (the
            batched env does not render; render a single env instead).
        NotImplementedError: a feature the backend cannot simulate, named in the message.
    """

    # The single environment's spaces (RollingDiskEnv's): boxes.
    single_action_space: gym.spaces.Box
    single_observation_space: gym.spaces.Box

    def __init__(
        self,
        env_id: str,
        num_envs: int,
        *,
        backend: str = "cpu",
        backend_options: dict[str, Any] | None = None,
        copy: bool = True,
        **env_kwargs: Any,
    ) -> None:
        num_envs = check_int("num_envs", num_envs, 1)
        if backend not in BACKENDS:
            raise ValueError(f"invalid backend={backend!r}: allowed one of {list(BACKENDS)}")
        if env_kwargs.get("domain_randomization"):
            raise ValueError(
                "invalid domain_randomization for the batched vector env: allowed None (its "
                "worlds share one reset path without it; use gym.make_vec(..., "
                "vectorization_mode='sync') for randomised worlds)"
            )
        if env_kwargs.get("render_mode") is not None:
            raise ValueError(
                f"invalid render_mode={env_kwargs['render_mode']!r} for the batched vector env: "
                "allowed None (render a single gym.make env instead)"
            )
        if backend_options is not None and not isinstance(backend_options, dict):
            raise ValueError(f"invalid backend_options={backend_options!r}: allowed a dict")
        self.env_id = env_id
        self.env_kwargs = dict(env_kwargs)
        world_kwargs = dict(env_kwargs)
        if backend == "cpu" and _is_grasp_entry_point(env_id):
            # The grasp task reads contacts from sensors, which mujoco.batch returns for all
            # worlds in one array (the contact lists would need a copy of each world's
            # MjData). Sensors do not act on the physics: tested bit-identical.
            world_kwargs["scene_hook"] = _with_contact_sensors(env_kwargs.get("scene_hook"))

        def make_world() -> gym.Env:
            return gym.make(env_id, **world_kwargs)

        fns: list[Callable[[], gym.Env]] = [make_world] * int(num_envs)
        super().__init__(fns, copy=copy, autoreset_mode=AutoresetMode.NEXT_STEP)
        self.worlds: list[RollingDiskEnv] = []
        for e in self.envs:
            u = e.unwrapped
            if not isinstance(u, RollingDiskEnv):
                super().close()
                raise ValueError(
                    f"invalid env_id={env_id!r}: allowed a secr_env rolling-disk environment"
                )
            self.worlds.append(u)
        #: The worlds' task, K worlds of the single environment's task class.
        self.task: Task = self.worlds[0].task.batched(self.num_envs)
        self._max_episode_steps = _time_limit(self.envs[0])
        self._elapsed = np.zeros(self.num_envs, dtype=int)
        self.sims: list[Simulation] = [w.sim for w in self.worlds]
        self.backend_name = backend
        try:
            self.backend: PhysicsBackend = make_backend(
                backend, self.sims, **(backend_options or {})
            )
        except BaseException:
            super().close()
            raise
        self.metadata["backend"] = backend
        self._setpoints = np.zeros((self.num_envs, 3))
        self._ctrl = np.stack([s.data.ctrl for s in self.sims])
        self._servo_range_rad = np.stack([s.servo_range_rad for s in self.sims])
        self._max_servo_step = np.array([[s.max_servo_step_rad] for s in self.sims])
        #: worlds re-stepped serially because their batched step failed (diagnostics).
        self.serial_fallbacks = 0
        #: steps whose contacts were read from the contact lists because a world had more
        #: robot contacts than its contact sensor's slots (diagnostics).
        self.sensor_overflows = 0

    def _add_info(
        self, vector_infos: dict[str, Any], env_info: dict[str, Any], env_num: int
    ) -> dict[str, Any]:
        """gymnasium's ``VectorEnv._add_info`` with the same result (keys, order, dtypes,
        masks), without allocating a throw-away mask array per key and world (gymnasium's
        ``dict.get`` default)."""
        n = self.num_envs
        for key, value in env_info.items():
            if key == "final_obs" or isinstance(value, dict):
                super()._add_info(vector_infos, {key: value}, env_num)  # gymnasium's own path
                continue
            array = vector_infos.get(key)
            if array is None:
                kind = type(value)
                if kind in (int, float, bool) or issubclass(kind, np.number):
                    array = np.zeros(n, dtype=kind)
                elif isinstance(value, np.ndarray):
                    array = np.zeros((n, *value.shape), dtype=value.dtype)
                else:
                    array = np.full(n, fill_value=None, dtype=object)
                vector_infos[key] = array
                mask = vector_infos[f"_{key}"] = np.zeros(n, dtype=np.bool_)
            else:
                mask = vector_infos[f"_{key}"]
            array[env_num] = value
            mask[env_num] = True
        return vector_infos

    # --- gymnasium API --------------------------------------------------------------------
    def _check_actions(self, actions: Any) -> np.ndarray:
        a = np.asarray(actions)
        shape = (self.num_envs, *self.single_action_space.shape)
        if a.shape != shape:
            raise ValueError(
                f"invalid actions shape {a.shape}: allowed {shape} (one action per world)"
            )
        if not np.issubdtype(a.dtype, np.number) or not np.all(np.isfinite(a)):
            raise ValueError("invalid actions: NaN, inf or non-numeric (allowed finite values)")
        return a

    def reset(
        self,
        *,
        seed: int | list[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset worlds (all, or ``options["reset_mask"]``); ``seed`` as ``SyncVectorEnv``."""
        mask = None
        if options is not None and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"])
        result = super().reset(seed=seed, options=options)
        ids = np.arange(self.num_envs) if mask is None else np.flatnonzero(mask)
        for i in ids:
            self._world_was_reset(int(i))
        self.backend.models_changed(ids)
        return result

    def _world_was_reset(self, i: int) -> None:
        self._setpoints[i] = self.sims[i].setpoint_rad
        self._ctrl[i] = self.sims[i].data.ctrl
        self.task.copy_world(i, self.worlds[i].task)
        self._elapsed[i] = 0

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Step all K worlds; returns batched ``(obs, reward, terminated, truncated, info)``.

        Args:
            actions: shape (K, 3), finite; clipped to [-1, 1] per world as in the single env.
        """
        actions = self._check_actions(actions)
        task = self.task
        k = self.num_envs
        obs = np.zeros((k, *self.single_observation_space.shape), dtype=np.float32)
        rewards = np.zeros(k)
        terminated = np.zeros(k, dtype=bool)
        truncated = np.zeros(k, dtype=bool)
        infos: dict[str, Any] = {}
        resetting = np.flatnonzero(self._autoreset_envs)
        ids = np.flatnonzero(~self._autoreset_envs)
        if ids.size:
            a = np.minimum(np.maximum(np.asarray(actions[ids], dtype=np.float64), -1.0), 1.0)
            setpoints, unstable, state = self._physics(ids, a)
            changed = task.scene_changes(ids[~unstable], state.time)
            for i in changed:
                task.apply_scene_change(self.sims[i].model, self.sims[i].data)
            if changed.size:
                self.backend.upload(changed, task.SCENE_FIELDS)
            o, r, te, step_info = task.step(ids, state, a, setpoints, unstable, changed)
            # gymnasium's TimeLimit, which wraps each single env
            self._elapsed[ids] += 1
            tr = unstable.copy()
            if self._max_episode_steps is not None:
                tr |= self._elapsed[ids] >= self._max_episode_steps
            obs[ids], rewards[ids], terminated[ids], truncated[ids] = o, r, te, tr
            every = ids.size == k  # no world is resetting: the task's rows are the worlds
            all_worlds = np.ones(k, dtype=np.bool_)
            for key, value in step_info.items():
                value = np.asarray(value)
                if every:
                    full = value  # fresh arrays of the task step, one row per world
                    mask = all_worlds.copy()  # (a copy is cheaper than np.ones)
                else:
                    if value.dtype == object:
                        full = np.full((k, *value.shape[1:]), None, dtype=object)
                    else:
                        full = np.zeros((k, *value.shape[1:]), dtype=value.dtype)
                    full[ids] = value
                    mask = np.zeros(k, dtype=np.bool_)
                    mask[ids] = True
                infos[key], infos[f"_{key}"] = full, mask
        for i in resetting:
            o_i, info_i = self.envs[i].reset()
            self._world_was_reset(int(i))
            obs[i] = o_i
            infos = self._add_info(infos, info_i, int(i))
        self.backend.models_changed(resetting)
        self._autoreset_envs = np.logical_or(terminated, truncated)
        return (obs, rewards, terminated, truncated, infos)

    def _physics(self, ids: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray, BatchState]:
        """Step worlds ``ids``; returns their set-points, which diverged, and the state."""
        # The arithmetic of RollingDiskEnv.step and Simulation.step before mj_step, for all
        # worlds at once (elementwise, so the same bits).
        targets = servo_targets(a, self._servo_range_rad[ids])
        setpoints = rate_limited_setpoints(
            self._setpoints[ids], targets, self._max_servo_step[ids], self._servo_range_rad[ids]
        )
        ctrl = self._ctrl[ids]
        self.sims[0].idx.write_servo_ctrl(ctrl, setpoints)
        self._ctrl[ids] = ctrl
        ok = self.backend.step(ids, ctrl)
        state = self.backend.batch_state()
        unstable = ~ok
        if self.backend.exact_fallback:
            # A world whose batched step raised a MuJoCo warning is re-stepped serially from
            # its state before the step: the single env's divergence handling, exactly.
            failed = np.flatnonzero(~ok)
            if failed.size:
                state = state.copy()  # the backend's state may be read-only views
            for row in failed:
                i = int(ids[row])
                sim = self.sims[i]
                self.backend.restore(i)
                sim.setpoint_rad = self._setpoints[i].copy()
                unstable[row] = sim.step(targets[row])
                setpoints[row] = sim.setpoint_rad
                state.set_world(i, sim.data)
                self.serial_fallbacks += 1
            if self.task.sensor_overflow(ids, state):
                # More robot contacts than sensor slots: read the contact lists this step.
                self.sensor_overflows += 1
                for row in np.flatnonzero(ok):
                    self.backend.write_back(int(ids[row]))
                state = BatchState.from_datas([s.data for s in self.sims])
                state.sensordata = None
        self._setpoints[ids] = setpoints
        return setpoints, unstable, state

    # --- the worlds' single environments ----------------------------------------------------
    def sync_world(self, i: int) -> RollingDiskEnv:
        """Bring world ``i``'s single environment up to date (its ``MjData``, servo set-points
        and task state) and return it (unwrapped). Read-only use: the backend keeps its own
        copy of the state; to change a world, use :meth:`set_world_state`."""
        world = self.worlds[i]
        if self._elapsed[i] > 0:  # stepped since its reset: the backend has the state
            self.backend.write_back(i)
            world.sim.setpoint_rad = self._setpoints[i].copy()
            world.task.copy_world(0, self.task, i)
        return world

    def get_world_state(self, i: int) -> dict[str, Any]:
        """World ``i``'s episode state (as :meth:`RollingDiskEnv.get_episode_state`, plus its
        step count), for :meth:`set_world_state`."""
        state = self.sync_world(i).get_episode_state()
        return state | {"elapsed_steps": int(self._elapsed[i])}

    def set_world_state(self, i: int, state: dict[str, Any]) -> None:
        """Continue, in world ``i``, the episode captured by :meth:`get_world_state` or by a
        single environment's ``get_episode_state`` (with ``elapsed_steps``, the time limit's
        step count, 0 if absent). The world's model must have the same layout."""
        world = self.worlds[i]
        world.set_episode_state(state)
        self._setpoints[i] = world.sim.setpoint_rad
        self._ctrl[i] = world.sim.data.ctrl
        self.task.copy_world(i, world.task)
        self._elapsed[i] = int(state.get("elapsed_steps", 0))
        self._autoreset_envs[i] = False
        self.backend.models_changed([i])

    def render(self) -> NoReturn:
        raise NotImplementedError(
            "render is not supported by the batched vector env; render a single env"
        )

    def close_extras(self, **kwargs: Any) -> None:
        """Close the worlds and release the backend."""
        if getattr(self, "backend", None) is not None:
            self.backend.close()
        super().close_extras(**kwargs)


def _time_limit(env: gym.Env) -> int | None:
    """``max_episode_steps`` of the ``TimeLimit`` wrapper in ``env``'s chain, or None."""
    while isinstance(env, gym.Wrapper):
        if isinstance(env, gym.wrappers.TimeLimit):
            return int(env._max_episode_steps)
        env = env.env
    return None


def _with_contact_sensors(hook: Callable[[Any], None] | None) -> Callable[[Any], None]:
    """A scene hook that runs ``hook`` (if any), then adds the grasp objects' contact sensors."""

    def add(spec: Any) -> None:
        if hook is not None:
            hook(spec)
        add_contact_sensors(spec)

    return add


def _is_grasp_entry_point(env_id: str) -> bool:
    """Whether ``env_id``'s registered entry point is a GraspEnv class (a factory function's
    grasp env then reads the contact lists instead of sensors: correct, slower)."""
    try:
        # entry_point may also be a callable (or None): load_env_creator then raises, as before.
        creator = gym.envs.registration.load_env_creator(cast(str, gym.spec(env_id).entry_point))
    except gym.error.Error:
        return False  # gym.make raises its own, clearer error
    return isinstance(creator, type) and issubclass(creator, GraspEnv)
