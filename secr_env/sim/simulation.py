"""A compiled robot scene with servo rate limiting and divergence detection.

:class:`Simulation` owns one ``MjModel``/``MjData`` pair, compiled once; :meth:`reset` restores
the initial state without recompiling. Servo commands are rate limited here, once per control
step (sampled rate limiter): the set-point moves towards the command by at most
``servo_speed_rad_s * control_dt`` per control step. The servo's own response to its set-point
(two lags, :func:`secr_env.model.generator.servo_poles`) is part of the MuJoCo model and is
integrated at the physics rate; since its impulse response is positive, the horn never turns
faster than the rate-limited set-point.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from secr_env._checks import check_real
from secr_env.model.generator import build_scene_spec
from secr_env.model.params import RobotParams
from secr_env.sim.robot import RobotIndex
from secr_env.sim.warnings import install_mujoco_warning_handler

SceneHook = Callable[[mujoco.MjSpec], None]


def frame_skip_for(control_dt_s: float, timestep_s: float) -> int:
    """Physics steps per control step; ValueError unless ``control_dt_s`` (s) is a whole
    number (>= 1) of ``timestep_s`` (s)."""
    check_real("control_dt_s", control_dt_s, 0.0, 1.0, lo_open=True, unit="s")
    n = int(round(control_dt_s / timestep_s))
    if n < 1 or abs(n * timestep_s - control_dt_s) > 1e-9 * max(1.0, control_dt_s):
        raise ValueError(
            f"invalid control_dt_s={control_dt_s!r}: allowed a whole multiple (>= 1) of the "
            f"timestep {timestep_s} s"
        )
    return n


def servo_targets(action: np.ndarray, servo_range_rad: np.ndarray) -> np.ndarray:
    """Servo angles (rad) for normalised commands ``action`` in [-1, 1] (clipped), linear on
    each servo's range ``servo_range_rad`` (rad). Shapes (..., 3), elementwise, so a batch of
    worlds gets the same bits as one world at a time."""
    return 0.5 * (np.minimum(np.maximum(action, -1.0), 1.0) + 1.0) * servo_range_rad


def rate_limited_setpoints(
    setpoint_rad: np.ndarray,
    target_rad: np.ndarray,
    max_step_rad: float | np.ndarray,
    servo_range_rad: np.ndarray,
) -> np.ndarray:
    """Set-points (rad) after one control step from ``setpoint_rad`` towards ``target_rad``:
    at most ``max_step_rad`` per servo, then inside [0, ``servo_range_rad``]. Shapes (..., 3),
    elementwise (a batch gives the same bits as one world at a time)."""
    # np.minimum/np.maximum: np.clip's Python wrapper costs more than the arithmetic here.
    delta = np.minimum(np.maximum(target_rad - setpoint_rad, -max_step_rad), max_step_rad)
    return np.minimum(np.maximum(setpoint_rad + delta, 0.0), servo_range_rad)


class Simulation:
    """Robot scene, stepped in control steps of ``frame_skip`` physics steps.

    Args:
        params: robot parameters.
        frame_skip: physics steps per control step (>= 1).
        scene_hook: optional function that edits the scene spec before it is compiled.
        scene: hand-written scene file in ``xml_templates/`` the robot hangs in.
    """

    def __init__(
        self,
        params: RobotParams,
        frame_skip: int = 10,
        scene_hook: SceneHook | None = None,
        scene: str = "scene.xml",
    ) -> None:
        if isinstance(frame_skip, bool) or not isinstance(frame_skip, int) or frame_skip < 1:
            raise ValueError(f"invalid frame_skip={frame_skip!r}: allowed an integer >= 1")
        install_mujoco_warning_handler()
        self.params = params
        self.frame_skip = frame_skip
        spec = build_scene_spec(params, scene=scene)
        if scene_hook is not None:
            scene_hook(spec)
        self.spec = spec
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.idx = RobotIndex.from_model(self.model, params)
        self.servo_range_rad = self.model.actuator_ctrlrange[self.idx.actuator, 1].copy()
        self.control_dt = self.model.opt.timestep * frame_skip
        self._max_servo_step = params.servo_speed_rad_s * self.control_dt
        self.setpoint_rad = np.zeros(3)
        self.unstable = False
        # Views of MjData's memory, made once: building a view costs about as much as the
        # arithmetic on it, and these are read after every physics or control step.
        self._warning_number = self.data.warning.number  # (mjNWARNING,) counters
        self._qpos, self._qvel = self.data.qpos, self.data.qvel
        self.reset()

    def reset(self) -> None:
        """Back to the home keyframe: straight robot, servos at rest, time 0."""
        mujoco.mj_resetDataKeyframe(self.model, self.data, 0)
        self.setpoint_rad[:] = 0.0
        self.unstable = False
        mujoco.mj_forward(self.model, self.data)

    @property
    def max_servo_step_rad(self) -> float:
        """Largest set-point change per control step (rad): servo speed x control period."""
        return self._max_servo_step

    def action_to_angle(self, action: np.ndarray) -> np.ndarray:
        """Map normalised commands in [-1, 1] linearly onto each servo's range, rad, shape (3,)."""
        return servo_targets(action, self.servo_range_rad)

    def step(self, target_rad: np.ndarray) -> bool:
        """Advance one control step towards servo angles ``target_rad`` (rad, shape (3,)).

        Returns ``True`` if the simulation diverged (a MuJoCo warning or a non-finite state);
        stepping stops at the first bad physics step, so the state is never one that MuJoCo
        silently reset.
        """
        self.setpoint_rad = self.next_setpoint(target_rad)
        self.idx.write_servo_ctrl(self.data.ctrl, self.setpoint_rad)
        before = self._warning_count()
        for _ in range(self.frame_skip):
            t = self.data.time
            mujoco.mj_step(self.model, self.data)
            # MuJoCo's silent auto-reset on divergence sets the time back to 0: stop at once.
            if self.data.time <= t:
                self.unstable = True
                break
        if self._warning_count() != before:
            self.unstable = True
        return self.check_finite()

    def next_setpoint(self, target_rad: np.ndarray) -> np.ndarray:
        """The servo set-points (rad, shape (3,)) after one control step towards
        ``target_rad``: the sampled rate limit, then the servo range. Does not change state."""
        return rate_limited_setpoints(
            self.setpoint_rad, target_rad, self._max_servo_step, self.servo_range_rad
        )

    def check_finite(self) -> bool:
        """Mark the simulation unstable if ``qpos`` or ``qvel`` holds a NaN or inf; returns
        :attr:`unstable`. (The tail of :meth:`step`, for code that steps the physics itself.)"""
        # A NaN or inf anywhere makes the sums non-finite (one reduction each, no temporaries).
        if not self.unstable and not math.isfinite(self._qpos.sum() + self._qvel.sum()):
            self.unstable = True
        return self.unstable

    def _warning_count(self) -> int:
        return int(self._warning_number.sum())

    def warning_numbers(self) -> list[int]:
        """MuJoCo's warning counters of this world's ``MjData``, one per warning type."""
        return self._warning_number.tolist()

    def set_warning_numbers(self, numbers: list[int]) -> None:
        """Put back counters from :meth:`warning_numbers` (after copying a state in that
        was stepped elsewhere without a warning, so the counters read as after ``mj_step``)."""
        if len(numbers) != self._warning_number.size:
            raise ValueError(
                f"invalid numbers of length {len(numbers)}: allowed {self._warning_number.size}"
            )
        self._warning_number[:] = numbers

    def get_state(self) -> np.ndarray:
        """Integration state (mjSTATE_INTEGRATION, warm start included) + servo set-points."""
        size = mujoco.mj_stateSize(self.model, mujoco.mjtState.mjSTATE_INTEGRATION)
        state = np.empty(size)
        mujoco.mj_getState(self.model, self.data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        return np.concatenate([state, self.setpoint_rad])

    def set_state(self, state: np.ndarray) -> None:
        """Restore a state from :meth:`get_state`."""
        mujoco.mj_setState(
            self.model, self.data, np.asarray(state[:-3]), mujoco.mjtState.mjSTATE_INTEGRATION
        )
        self.setpoint_rad = np.array(state[-3:], dtype=float)
        self.idx.write_servo_ctrl(self.data.ctrl, self.setpoint_rad)
        mujoco.mj_forward(self.model, self.data)
