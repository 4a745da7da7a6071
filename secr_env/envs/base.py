"""Common gymnasium environment for the rolling-disk robots.

Control: 3 servo commands at ``1 / (timestep * frame_skip)`` Hz (default 2 ms x 10 = 50 Hz).
Subclasses name their task (:mod:`secr_env.tasks`): its array code, run here for one world,
samples the task at reset and computes the observation, reward terms, termination, success
and ``info`` after each step. The batched vector env runs the same task code for K worlds.
"""

from __future__ import annotations

import math
import os
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from secr_env._checks import check_int, check_real
from secr_env.model.params import RobotParams, preset
from secr_env.sim.randomization import (
    ROBOT_FACTORS,
    DomainRandomizer,
    check_ranges,
    draw_factors,
)
from secr_env.sim.simulation import SceneHook, Simulation, frame_skip_for
from secr_env.sim.state import BatchState, data_views
from secr_env.tasks.base import Task
from secr_env.tasks.observation import ObservationLayout, RobotObservation

_WORLD0 = np.zeros(1, dtype=int)  # the rows of a single environment in the task array code
_STABLE, _UNSTABLE = np.zeros(1, dtype=bool), np.ones(1, dtype=bool)
for _flags in (_WORLD0, _STABLE, _UNSTABLE):
    _flags.flags.writeable = False  # shared by every step: nothing may write into them


def has_display() -> bool:
    """Whether a window can be opened (``DISPLAY`` or ``WAYLAND_DISPLAY`` is set)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class RollingDiskEnv(gym.Env[np.ndarray, np.ndarray]):
    """Base class: robot, servos, observation of the robot state, rendering, divergence.

    Args:
        variant: robot preset (``"secr"``, ``"ccecr"``, ``"ccecr_full"``).
        robot: overrides of :class:`~secr_env.model.params.RobotParams` fields.
        frame_skip: physics steps per environment step; default ``control_dt_s / timestep``
            (10 at the presets' 2 ms), so that a faster timestep keeps the 50 Hz control rate
            and the episode's duration.
        control_dt_s: control period (s) used when ``frame_skip`` is not given; it must be a
            whole number of timesteps.
        render_mode: ``"rgb_array"``, ``"depth_array"`` or ``"human"`` (MuJoCo's passive
            viewer, drawn after every step; needs a display, else ``step`` and ``render``
            raise a RuntimeError saying so).
        width, height: frame size in pixels.
        camera_name: a camera of the scene (``side_view``, ``front_view``,
            ``perspective_view``).
        multiccd: MuJoCo's multi-contact convex collision (default True, MuJoCo's default):
            several contact points per pair of convex geoms (arm disk on object, disk on
            disk) where faces meet. False sets ``mjDSBL_MULTICCD``: one point per pair
            (``docs/history.md`` compares the two on the grasps). Use False with the
            ``warp`` vector backend, which agrees with C MuJoCo in contact only then
            (:class:`~secr_env.vector.backends.WarpBackend`).
        domain_randomization: per-episode factors on physical constants, ``{key: (low,
            high)}`` with keys of :attr:`DOMAIN_RANDOMIZATION_KEYS` (meanings:
            :mod:`secr_env.sim.randomization`); drawn at every reset from the environment's
            generator (so the same seed draws the same factors), reported in the reset
            ``info["domain_randomization"]`` and in :attr:`domain_factors`. None (default): off.
    """

    metadata = {"render_modes": ["human", "rgb_array", "depth_array"], "render_fps": 50}
    #: Keys of ``domain_randomization`` this environment draws (:mod:`secr_env.sim.randomization`).
    DOMAIN_RANDOMIZATION_KEYS: tuple[str, ...] = ROBOT_FACTORS

    def __init__(
        self,
        variant: str = "secr",
        robot: dict[str, Any] | None = None,
        frame_skip: int | None = None,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera_name: str = "side_view",
        scene_hook: SceneHook | None = None,
        scene: str = "scene.xml",
        control_dt_s: float = 0.02,
        multiccd: bool = True,
        domain_randomization: dict[str, Any] | None = None,
    ) -> None:
        if robot is not None and not isinstance(robot, dict):
            raise ValueError(f"invalid robot={robot!r}: allowed a dict of RobotParams fields")
        self._init_kwargs = {
            "variant": variant,
            "robot": dict(robot or {}),
            "frame_skip": frame_skip,
            "control_dt_s": control_dt_s,
            "render_mode": render_mode,
            "width": width,
            "height": height,
            "camera_name": camera_name,
            "multiccd": multiccd,
            "domain_randomization": domain_randomization,
        }
        self._dr_ranges = check_ranges(domain_randomization, self.DOMAIN_RANDOMIZATION_KEYS)
        if not isinstance(multiccd, (bool, np.bool_)):
            raise ValueError(f"invalid multiccd={multiccd!r}: allowed True or False")
        check_int("width", width, 1)
        check_int("height", height, 1)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"invalid render_mode={render_mode!r}: allowed "
                f"{self.metadata['render_modes']} or None"
            )
        self.params: RobotParams = preset(variant, **(robot or {}))
        if frame_skip is None:
            frame_skip = frame_skip_for(control_dt_s, self.params.timestep_s)
        self.sim = Simulation(
            self.params, frame_skip=frame_skip, scene_hook=scene_hook, scene=scene
        )
        self.model = self.sim.model
        if not multiccd:
            self.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)
        self.data = self.sim.data
        self._data_views = data_views(self.data)  # made once: building views costs
        self.idx = self.sim.idx
        self._randomizer = (
            DomainRandomizer(self.model, self.params.n_joints, self.params.n_disks)
            if self._dr_ranges
            else None
        )
        #: This episode's domain-randomisation factors (empty when it is off).
        self.domain_factors: dict[str, float] = {}
        if camera_name not in [self.model.camera(i).name for i in range(self.model.ncam)]:
            raise ValueError(
                f"invalid camera_name={camera_name!r}: allowed "
                f"{[self.model.camera(i).name for i in range(self.model.ncam)]}"
            )
        self.render_mode = render_mode
        self.width, self.height, self.camera_name = int(width), int(height), camera_name
        self._renderer: mujoco.Renderer | None = None
        self._viewer: Any = None  # MuJoCo's passive viewer (render_mode="human")
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.sim.control_dt))}

        self._robot_observation = RobotObservation(
            self.idx, self.model.nq, self.model.nv, self.sim.servo_range_rad
        )
        #: The task's array code, run here for one world (K = 1); the batched vector env runs
        #: the same class for K worlds.
        self.task: Task = self._make_task()
        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        #: Which index of the observation holds which quantity.
        self.observation_layout: ObservationLayout = self.task.layout
        self.observation_space = spaces.Box(
            self.observation_layout.low.astype(np.float32),
            self.observation_layout.high.astype(np.float32),
            dtype=np.float32,
        )

    @property
    def dt(self) -> float:
        """Control period, s: one :meth:`step` (Gymnasium's MuJoCo envs' ``dt``)."""
        return self.sim.control_dt

    @property
    def frame_skip(self) -> int:
        """Physics steps per :meth:`step`."""
        return self.sim.frame_skip

    def _make_task(self) -> Task:
        """The environment's task for one world (subclasses)."""
        raise NotImplementedError

    # --- observation ---------------------------------------------------------------------
    def _state(self) -> BatchState:
        """This world's physics state as the task code reads it (K = 1)."""
        return BatchState.from_data(self.data, self._data_views)

    def _robot_obs(self) -> np.ndarray:
        """The robot's observation (:func:`~secr_env.tasks.observation.robot_layout`)."""
        return self._robot_observation(self._state(), _WORLD0, self.sim.setpoint_rad[None])[0]

    # --- gymnasium API -------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; ``options``: the task's reset options (the grasp task:
        ``object``, ``object_offset_m``); an unknown option raises ``ValueError``."""
        self.task.check_reset_options(options)
        super().reset(seed=seed)
        self.sim.reset()
        if self._randomizer is not None:
            self.domain_factors = draw_factors(self._dr_ranges, self.np_random)
            self._randomizer.apply(self.domain_factors)
            options = self._randomized_options(options)
        self.task.reset_world(0, self.model, self.data, self.np_random, options)
        mujoco.mj_forward(self.model, self.data)
        obs, info = self.task.observe(_WORLD0, self._state(), self.sim.setpoint_rad[None])
        row = _row(info)
        if self._randomizer is not None:
            row["domain_randomization"] = dict(self.domain_factors)
        return obs[0], row

    def _randomized_options(self, options: dict[str, Any] | None) -> dict[str, Any] | None:
        """The reset options with the drawn task factors applied (subclasses; the grasp
        environments' ``object_mass``)."""
        return options

    def check_action(self, action: np.ndarray) -> np.ndarray:
        """``action`` as float64, clipped to [-1, 1].

        Raises:
            ValueError: a shape other than (3,), or NaN/inf.
        """
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (3,):
            raise ValueError(
                f"invalid action shape {a.shape}: allowed (3,) = [bending servo, "
                "contraction servo A, contraction servo B]"
            )
        if not np.isfinite(a).all():
            raise ValueError(
                f"invalid action {a.tolist()}: NaN or inf (allowed finite values, "
                "clipped to [-1, 1])"
            )
        return np.minimum(np.maximum(a, -1.0), 1.0)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = self.check_action(action)
        self.sim.step(self.sim.action_to_angle(a))
        ids = _WORLD0
        state = self._state()
        diverged = bool(self.sim.unstable)
        unstable = _UNSTABLE if diverged else _STABLE
        changed = self.task.scene_changes(ids[:0] if diverged else ids, state.time)
        if changed.size:
            self.task.apply_scene_change(self.model, self.data)
        obs, reward, terminated, info = self.task.step(
            ids, state, a[None], self.sim.setpoint_rad[None], unstable, changed
        )
        if self.render_mode == "human":  # Gymnasium's convention: human mode draws every step
            self.render()
        # A diverged simulation was reset: the episode is truncated (info["sim_unstable"]).
        return obs[0], float(reward[0]), bool(terminated[0]), bool(unstable[0]), _row(info)

    def robot_length(self) -> float:
        """Current backbone length, m."""
        return self.idx.length(self.data)

    def disk_centers(self) -> np.ndarray:
        """Disk-centre positions in the world frame, m, shape (n_disks, 3)."""
        return self.idx.disk_centers(self.data)

    # --- rendering -----------------------------------------------------------------------
    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode=...")
            return None
        if self.render_mode == "human":
            if not has_display():
                raise RuntimeError(
                    "render_mode='human' needs a display (DISPLAY is not set); "
                    "use render_mode='rgb_array' with MUJOCO_GL=egl instead"
                )
            if self._viewer is None:
                # Imported only with a display (it loads the windowing library); "from"
                # keeps the module-level name mujoco out of this function's locals.
                from mujoco import viewer as mujoco_viewer

                self._viewer = mujoco_viewer.launch_passive(self.model, self.data)
            if self._viewer.is_running():
                self._viewer.sync()
            return None
        if self._renderer is None:
            self._renderer = mujoco.Renderer(self.model, height=self.height, width=self.width)
        r = self._renderer
        if self.render_mode == "depth_array":
            r.enable_depth_rendering()
        r.update_scene(self.data, camera=self.camera_name)
        frame = r.render()
        if self.render_mode == "depth_array":
            r.disable_depth_rendering()
        return frame.copy()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None

    # --- episode state: pickling, teacher forcing ------------------------------------------
    def get_episode_state(self) -> dict[str, Any]:
        """Everything that continues this episode in an environment made with the same
        keyword arguments (:meth:`set_episode_state`): physics, servo set-points, the task's
        state and the random generator. Copies; nothing is shared with the environment."""
        return {
            "state": self.sim.get_state(),
            "task": self._task_state(),
            "rng": self._np_random.bit_generator.state if self._np_random else None,
            "unstable": self.sim.unstable,
            "domain_factors": dict(self.domain_factors),
        }

    def set_episode_state(self, state: dict[str, Any]) -> None:
        """Continue the episode captured by :meth:`get_episode_state`."""
        self.sim.set_state(state["state"])
        self._set_task_state(state["task"])
        if state["rng"] is not None:
            self._np_random = np.random.Generator(np.random.PCG64())
            self._np_random.bit_generator.state = state["rng"]
        self.sim.unstable = state["unstable"]
        self.domain_factors = dict(state.get("domain_factors", {}))
        if self._randomizer is not None:
            self._randomizer.apply(self.domain_factors)

    def __getstate__(self) -> dict[str, Any]:
        return {"kwargs": self._extra_kwargs() | self._init_kwargs, **self.get_episode_state()}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(**state["kwargs"])  # type: ignore[misc]
        self.set_episode_state(state)

    def _extra_kwargs(self) -> dict[str, Any]:
        return {f"w_{k}": v for k, v in getattr(self, "_weights", {}).items()}

    def _set_weights(self, **weights: float) -> None:
        """Validate and store reward weights (``w_<term>`` keyword arguments)."""
        self._weights = {
            k: check_real(f"w_{k}", v, 0.0, math.inf, lo_open=False, hi_open=True)
            for k, v in weights.items()
        }

    def _task_state(self) -> Any:
        """This world's task state (override to add model edits the task made)."""
        return self.task.world_state(0)

    def _set_task_state(self, state: Any) -> None:
        self.task.set_world_state(0, state)


def _row(info: dict[str, Any]) -> dict[str, Any]:
    """World 0 of a task's batched ``info``, as Python scalars and fresh arrays."""
    out: dict[str, Any] = {}
    for key, value in info.items():
        if value.ndim == 1:
            # .item(): numpy bool, integer and floating scalars become bool, int and float
            out[key] = value.item(0) if value.dtype != object else value[0]
        else:
            out[key] = value[0].copy()
    return out
