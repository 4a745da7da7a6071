"""Tasks as array code over K worlds: one implementation for one environment and for K.

A task computes, for the worlds it is given, the observation, the reward terms, termination,
success and ``info`` from a :class:`~secr_env.sim.state.BatchState` (the physics state after a
control step), with numpy over arrays whose first axis is the world. A single gymnasium
environment runs its task with K = 1 on the state of its own ``MjData``; the batched vector
env (:class:`~secr_env.vector.BatchedVectorEnv`) runs the same class with K worlds on the
backend's state. Both therefore execute the same floating-point operations, and the ``cpu``
backend is bit-identical to K single environments by construction.

Subclasses (:class:`~secr_env.tasks.reach.BendTask`, :class:`~secr_env.tasks.reach.ContractTask`,
:class:`~secr_env.tasks.grasp.GraspTask`) define the reward terms, the per-world task state, the
reset of one world, and the task's part of the observation and ``info``.
"""

from __future__ import annotations

from typing import Any, ClassVar

import mujoco
import numpy as np

from secr_env.sim.robot import RobotIndex
from secr_env.sim.state import BatchState
from secr_env.tasks.observation import ObservationLayout, RobotObservation, robot_layout


def row_sums(x: np.ndarray) -> np.ndarray:
    """Sum of each row as numpy sums one 1-D array (pairwise): fancy indexing can return a
    Fortran-ordered array, whose row sums numpy adds in another order."""
    return np.ascontiguousarray(x).sum(axis=1)


def sum3(x: np.ndarray) -> np.ndarray:
    """Sum over a last axis of length 3, shape (..., 3) -> (...): ``(x0 + x1) + x2``, the
    order in which numpy's ``sum`` adds three numbers (so the same bits), without the
    overhead of a reduction over a short axis."""
    out = x[..., 0] + x[..., 1]
    out += x[..., 2]
    return out


def distance_m(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Euclidean distance (m) between points ``a`` and ``b``, shapes (..., 3) -> (...).

    A row-wise formula rather than ``np.linalg.norm``, whose single-vector path goes through
    BLAS ``dot`` and can round differently from a batch.
    """
    d = np.asarray(a, dtype=float) - b  # a fresh array: squared in place
    d *= d
    return np.sqrt(sum3(d))


class Task:
    """Base of the array tasks: actions, control term, robot observation, common ``info``.

    Args:
        model: a compiled scene (world 0's; all K worlds share its layout).
        idx: the robot's indices in it.
        k: number of worlds (>= 1).
        servo_range_rad: each servo's travel, rad, (3,).
        weights: reward weight of every term of :attr:`REWARD_TERMS`.
        robot_observation: whether the observation starts with the robot's state
            (:func:`~secr_env.tasks.observation.robot_layout`).
    """

    #: Reward terms, in the order they are summed; ``control`` is computed here.
    REWARD_TERMS: ClassVar[tuple[str, ...]] = ("control",)
    #: Per-world arrays (first axis the world) that make up the task state.
    WORLD_FIELDS: ClassVar[tuple[str, ...]] = ("last_action", "prev_action")

    def __init__(
        self,
        model: mujoco.MjModel,
        idx: RobotIndex,
        k: int,
        servo_range_rad: np.ndarray,
        weights: dict[str, float],
        robot_observation: bool = True,
    ) -> None:
        missing = sorted(set(self.REWARD_TERMS) - set(weights))
        if missing:
            raise ValueError(f"missing reward weights {missing} for {type(self).__name__}")
        self._config: dict[str, Any] = {
            "model": model,
            "idx": idx,
            "servo_range_rad": servo_range_rad,
            "weights": dict(weights),
            "robot_observation": robot_observation,
        }
        self.k = int(k)
        self.weights = dict(weights)
        self.idx = idx
        self._robot_obs = RobotObservation(idx, model.nq, model.nv, servo_range_rad)
        self._with_robot = bool(robot_observation)
        robot = robot_layout(idx.params, idx) if robot_observation else ObservationLayout(())
        #: Which index of the observation holds which quantity (robot part, then the task's).
        self.layout: ObservationLayout = robot + self._task_layout()
        self._low, self._high = self.layout.low, self.layout.high
        self._reward_keys = tuple(f"reward_{name}" for name in self.REWARD_TERMS)
        self.last_action = np.full((self.k, 3), -1.0)
        self.prev_action = np.full((self.k, 3), -1.0)

    def batched(self, k: int) -> Task:
        """The same task (same configuration) for ``k`` worlds, every world in its reset state
        until :meth:`copy_world` or :meth:`reset_world` fills it."""
        return type(self)(k=k, **self._config)

    # --- per-world state -----------------------------------------------------------------
    def copy_world(self, i: int, other: Task, j: int = 0) -> None:
        """World ``i`` takes the task state of world ``j`` of ``other`` (same task class)."""
        for name in self.WORLD_FIELDS:
            getattr(self, name)[i] = getattr(other, name)[j]

    def world_state(self, i: int) -> dict[str, Any]:
        """World ``i``'s task state (copies), for :meth:`set_world_state`."""
        return {name: np.copy(getattr(self, name)[i]) for name in self.WORLD_FIELDS}

    def set_world_state(self, i: int, state: dict[str, Any]) -> None:
        for name in self.WORLD_FIELDS:
            getattr(self, name)[i] = state[name]

    #: Keys of ``reset(options=...)`` that :meth:`reset_world` reads.
    RESET_OPTIONS: ClassVar[tuple[str, ...]] = ()

    def check_reset_options(self, options: dict[str, Any] | None) -> None:
        """ValueError for a key of ``options`` that this task does not read."""
        bad = sorted(set(options or {}) - set(self.RESET_OPTIONS) - {"reset_mask"})
        if bad:
            raise ValueError(f"invalid reset option(s) {bad}: allowed {sorted(self.RESET_OPTIONS)}")

    def reset_world(
        self,
        i: int,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        rng: np.random.Generator,
        options: dict[str, Any] | None = None,
    ) -> None:
        """Start world ``i``'s episode: draw its task from ``rng`` (``options``: the keys of
        :attr:`RESET_OPTIONS`) and set up its ``model`` and ``data`` (subclasses extend this;
        here the last actions go to rest)."""
        self.last_action[i] = -1.0
        self.prev_action[i] = -1.0

    def scene_changes(self, ids: np.ndarray, time: np.ndarray) -> np.ndarray:
        """Of worlds ``ids``, those whose scene the task changes after this step (``time``:
        every world's time, s, (K,)); see :meth:`apply_scene_change`. None by default."""
        return ids[:0]

    def apply_scene_change(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Change one world's scene (``MjData`` fields of :attr:`SCENE_FIELDS`)."""

    #: ``MjData`` fields that :meth:`apply_scene_change` edits.
    SCENE_FIELDS: ClassVar[tuple[str, ...]] = ()

    def sensor_overflow(self, ids: np.ndarray, s: BatchState) -> bool:
        """Whether the contact sensors of worlds ``ids`` overflowed, so that the contact lists
        must be read instead (tasks that read contact sensors override this)."""
        return False

    # --- one control step ------------------------------------------------------------------
    def step(
        self,
        ids: np.ndarray,
        s: BatchState,
        actions: np.ndarray,
        setpoints: np.ndarray,
        unstable: np.ndarray,
        changed: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Task step of worlds ``ids`` after their physics step.

        Args:
            ids: stepped worlds, int, (n,); ``s`` has a row for each of the K worlds.
            s: the state of the worlds.
            actions: the clipped actions of worlds ``ids``, float64, (n, 3).
            setpoints: their servo set-points after the step, rad, (n, 3).
            unstable: worlds of ``ids`` whose simulation diverged (and was reset), bool, (n,).
            changed: worlds (of ``ids``) whose scene :meth:`apply_scene_change` just changed.

        Returns:
            ``obs`` (n, obs_dim) float32, ``reward`` (n,), ``terminated`` (n,), and ``info``
            as (n, ...) arrays: ``is_success``, ``tip_pos`` (m), ``length`` (m),
            ``sim_unstable``, ``time`` (s), ``reward_<term>`` for every term, then the task's.
            A diverged world gets reward 0, no success and no termination (the caller
            truncates its episode).
        """
        last = self.last_action[ids]
        self.prev_action[ids] = last
        self.last_action[ids] = actions
        self._scene_changed(changed, s)
        m = self._measured(ids, s)
        terms, success, terminated = self._terms(ids, s, m, unstable)
        change = self.last_action[ids] - last
        change *= change
        terms["control"] = -self.weights["control"] * sum3(change)
        any_unstable = bool(unstable.any())
        if any_unstable:
            success = success & ~unstable
            terminated = terminated & ~unstable
        reward = np.zeros(len(ids))
        info = self._common_info(ids, s, unstable, success)
        for name, key in zip(self.REWARD_TERMS, self._reward_keys, strict=True):
            term = np.where(unstable, 0.0, terms[name]) if any_unstable else terms[name]
            reward += term  # in place: the same sums, in the same order, as reward + term
            info[key] = term
        info.update(self._task_info(ids, s, m))
        obs = self._obs(ids, s, setpoints, m, unstable if any_unstable else None)
        return obs, reward, terminated, info

    def observe(
        self, ids: np.ndarray, s: BatchState, setpoints: np.ndarray
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Observation (n, obs_dim) float32 and ``info`` of worlds ``ids`` without a step
        (after a reset): ``is_success`` False, no reward terms."""
        m = self._measured(ids, s)
        none = np.zeros(len(ids), dtype=bool)
        info = self._common_info(ids, s, none, none.copy())
        info.update(self._task_info(ids, s, m))
        return self._obs(ids, s, setpoints, m, None), info

    def _measured(self, ids: np.ndarray, s: BatchState) -> dict[str, Any]:
        """:meth:`_measure` plus ``"tension"``, the tendon tensions (N, (n, 3)) that the
        robot observation and the tasks' terms share."""
        m = self._measure(ids, s)
        m["tension"] = self.idx.tensions_from_forces(s.actuator_force[ids])
        return m

    # --- subclass hooks ------------------------------------------------------------------
    def _task_layout(self) -> ObservationLayout:
        return ObservationLayout(())

    def _scene_changed(self, changed: np.ndarray, s: BatchState) -> None:
        """Record what the task needs from the worlds whose scene just changed."""

    def _measure(self, ids: np.ndarray, s: BatchState) -> dict[str, Any]:
        """Quantities of worlds ``ids`` that the terms, observation and info share
        (:meth:`_measured` adds ``"tension"``)."""
        return {}

    def _terms(
        self, ids: np.ndarray, s: BatchState, m: dict[str, Any], unstable: np.ndarray
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
        """Reward terms (all but ``control``), success and terminated of worlds ``ids``."""
        n = len(ids)
        return {}, np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)

    def _task_obs(self, ids: np.ndarray, s: BatchState, m: dict[str, Any]) -> list[np.ndarray]:
        """The task's observation columns, each (n, ...), in :meth:`_task_layout` order."""
        return []

    def _task_info(self, ids: np.ndarray, s: BatchState, m: dict[str, Any]) -> dict[str, Any]:
        return {}

    # --- shared ----------------------------------------------------------------------------
    def _common_info(
        self, ids: np.ndarray, s: BatchState, unstable: np.ndarray, success: np.ndarray
    ) -> dict[str, Any]:
        return {
            "is_success": success,
            "tip_pos": s.site_xpos[ids, self.idx.tip_site],
            "length": self.length_m(ids, s),
            "sim_unstable": unstable,
            "time": s.time[ids],
        }

    def length_m(self, ids: np.ndarray, s: BatchState) -> np.ndarray:
        """Backbone length of worlds ``ids``, m, (n,): the rest length less the contraction."""
        return self.idx.rest_length_m + row_sums(s.qpos[ids][:, self.idx.slide_qpos])

    def _obs(
        self,
        ids: np.ndarray,
        s: BatchState,
        setpoints: np.ndarray,
        m: dict[str, Any],
        unstable: np.ndarray | None,
    ) -> np.ndarray:
        """Observation of worlds ``ids`` (float32), clipped to the layout's bounds; worlds
        ``unstable`` (None: none) have NaN/inf replaced first."""
        n = len(ids)
        if n == 0:
            return np.empty((0, self._low.size), dtype=np.float32)
        cols = self._robot_obs.columns(s, ids, setpoints, m["tension"]) if self._with_robot else []
        for col in self._task_obs(ids, s, m):
            cols.append(col if col.ndim == 2 else col.reshape(n, -1))
        # one copy of every column, in layout order
        raw = np.concatenate(cols, axis=1, dtype=np.float64)
        if unstable is not None:
            raw[unstable] = np.nan_to_num(raw[unstable])
        np.maximum(raw, self._low, out=raw)
        np.minimum(raw, self._high, out=raw)
        return raw.astype(np.float32)
