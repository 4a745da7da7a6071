"""Quasi-static sweep: contract the robot, then bend it command by command, settling at each one.

Contract: :class:`QuasiStaticSweep` owns one MuJoCo simulation of a robot. :meth:`contract` pulls
both contraction servos to full travel and settles there; :meth:`bend` then visits bending
commands in increasing order without a reset and yields, per command, the settled state of
:func:`settle` (SI units: m, rad, N). Nothing here fits or reports; the simulator is imported only
when a sweep is constructed.

Choices (where the paper is silent), recorded in every report by its callers:

* **Frames** are bending-servo commands given as fractions of the servo travel
  (:func:`servo_fractions`: equally spaced over ``travel``, by default 20 % to 90 %). Not 100 %:
  the derived travel closes every notch, where the shape is set by the joint limits rather than
  the stiffness law, and the simulator reaches no static equilibrium there (the joints pressed
  into the notch limits chatter by 1-4 mm at the default 2 ms timestep; the same chatter,
  smaller, affects lower commands once the material law has closed the tip notches, and halving
  the timestep removes it there). A frame that does not settle is still returned, averaged over
  the last second, with ``settled: False`` and its oscillation amplitude: such frames are never
  hidden.
* **Quasi-static.** The frames are visited in increasing order without a reset (like the SOFA
  runs, which pull the tendon step by step); at each one the servo ramps at its rated speed and
  then holds until no disk centre moves more than ``_SETTLE_TOL_M`` (1 um) within a 0.5 s
  window, for at most ``settle_s`` simulated seconds.
* **Contraction** is applied first and then held while the robot bends, as in the paper's Figs. 7
  and 8(b). The bending tendon runs along the contracted joints, so contraction leaves it slack
  by about the contraction (measured: its rest length minus its length after the contraction
  stage, :attr:`QuasiStaticSweep.slack_m`); a fraction then means command
  ``slack + fraction * (range - slack)`` of the travel that remains beyond that slack, so that
  the first frame bends in every case.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from typing import Any, NamedTuple

import numpy as np

from secr_env.analysis.bending_plane import BendingPlane
from secr_env.model.params import RobotParams

__all__ = ["BendFrame", "QuasiStaticSweep", "servo_fractions", "settle"]

_CONTROL_DT_S = 0.02  # control step of the sweep (frame_skip = 0.02 s / timestep)
_SETTLE_WINDOW_S = 0.5  # settled: no centre moved more than _SETTLE_TOL_M within this window
_SETTLE_TOL_M = 1e-6
_AVERAGE_WINDOW_S = 1.0  # an unsettled frame is the mean over this last window


def servo_fractions(n_frames: int, travel: tuple[float, float]) -> np.ndarray:
    """Bending commands as fractions of the servo travel, (n_frames,); one frame = the upper end."""
    if n_frames == 1:
        return np.array([travel[1]])
    return np.linspace(travel[0], travel[1], n_frames)


def settle(sim: Any, target: np.ndarray, settle_s: float) -> dict[str, Any]:
    """Ramp the servos of ``sim`` to ``target`` (3,), rad, and hold until the centres stop moving.

    Holds for at most ``settle_s`` simulated seconds. Returns a dict: ``centres`` (N, 3), m;
    ``angles`` (J, A), the hinge rolling angles about each rolling axis, rad; ``contraction``
    (J,), m; ``disk_rotations`` (N, 3, 3) (a mean of rotation matrices when unsettled: take the
    nearest rotation where it is used); these four are the last sample when settled, else the
    mean over the last second.
    Then ``tendon_lengths`` (3,), m, and ``tendon_tensions`` (3,), N, at the end; ``settled``
    (bool); ``settle_time_s`` (ramp and hold, s); ``oscillation_m``, the largest distance of a
    disk centre from its window mean (0 when settled).

    Raises:
        RuntimeError: the simulation diverged.
    """
    n_window = max(2, int(round(_SETTLE_WINDOW_S / sim.control_dt)))
    n_average = max(n_window, int(round(_AVERAGE_WINDOW_S / sim.control_dt)))
    max_hold = max(n_window, int(math.ceil(settle_s / sim.control_dt)))
    centres: list[np.ndarray] = []
    angles: list[np.ndarray] = []
    contraction: list[np.ndarray] = []
    rotations: list[np.ndarray] = []
    t_start = float(sim.data.time)
    # Ramp: the rate limiter moves the set-point by at most servo_speed * control_dt a step.
    n_ramp = 0
    while np.any(np.abs(sim.setpoint_rad - target) > 1e-12):
        if sim.step(target):
            raise RuntimeError(_diverged_message(sim))
        n_ramp += 1
        if n_ramp > 100_000:  # pragma: no cover - the rate limit always reaches the target
            raise RuntimeError("servo set-point never reached its target")
    settled = False
    for _ in range(max_hold):
        if sim.step(target):
            raise RuntimeError(_diverged_message(sim))
        centres.append(sim.idx.disk_centers(sim.data))
        angles.append(sim.idx.rolling_angles(sim.data))
        contraction.append(sim.idx.contraction(sim.data))
        rotations.append(sim.data.xmat[sim.idx.disk_body].reshape(-1, 3, 3).copy())
        if len(centres) > n_average:
            del centres[0], angles[0], contraction[0], rotations[0]
        if len(centres) >= n_window:
            window = np.asarray(centres[-n_window:])
            if float(np.ptp(window, axis=0).max()) < _SETTLE_TOL_M:
                settled = True
                break
    c = np.asarray(centres)
    use = slice(len(centres) - 1, None) if settled else slice(None)
    spread = np.linalg.norm(c[use] - c[use].mean(axis=0), axis=2).max()
    return {
        "centres": c[use].mean(axis=0),
        "angles": np.asarray(angles)[use].mean(axis=0),
        "contraction": np.asarray(contraction)[use].mean(axis=0),
        "disk_rotations": np.asarray(rotations)[use].mean(axis=0),
        "tendon_lengths": sim.idx.tendon_lengths(sim.data),
        "tendon_tensions": sim.idx.tendon_tensions(sim.data),
        "settled": settled,
        "settle_time_s": float(sim.data.time) - t_start,
        "oscillation_m": float(spread) if not settled else 0.0,
    }


def _diverged_message(sim: Any) -> str:
    return (
        f"simulation diverged at t={sim.data.time:.3f} s (MuJoCo warning or non-finite state) "
        f"with servo set-points {np.round(sim.setpoint_rad, 4).tolist()} rad"
    )


class BendFrame(NamedTuple):
    """One settled bending command of :meth:`QuasiStaticSweep.bend`."""

    fraction: float  # of the servo travel beyond the contraction slack
    command_rad: float  # bending servo command
    state: dict[str, Any]  # as returned by settle()


class QuasiStaticSweep:
    """One simulation of ``params`` driven through the contraction stage and the bending frames.

    Attributes:
        sim: the :class:`~secr_env.sim.simulation.Simulation` (control step 0.02 s).
        plane: the :class:`BendingPlane` of the robot base and bending tendon.
        rest_bend_m: bending tendon length before anything is pulled, m.
        bend_range_rad, contraction_range_rad: travel of the bending and contraction servos, rad.
        slack_m: bending tendon slack left by :meth:`contract`, m (0 before it).
    """

    def __init__(self, params: RobotParams, settle_s: float) -> None:
        from secr_env.sim.simulation import Simulation  # mujoco import only when running

        self.params = params
        self.settle_s = settle_s
        frame_skip = max(1, int(round(_CONTROL_DT_S / params.timestep_s)))
        self.sim = Simulation(params, frame_skip=frame_skip)
        base_id = self.sim.model.body("robot_base").id
        self.plane = BendingPlane(
            self.sim.data.xpos[base_id].copy(),
            self.sim.data.xmat[base_id].reshape(3, 3).copy(),
            params.bend_tendon_azimuth_rad,
        )
        self.rest_bend_m = float(self.sim.idx.tendon_lengths(self.sim.data)[0])
        self.bend_range_rad = float(self.sim.servo_range_rad[0])
        self.contraction_range_rad = float(self.sim.servo_range_rad[1])
        self.slack_m = 0.0
        self._slack_rad = 0.0
        self._target = np.zeros(3)

    def contract(self) -> tuple[np.ndarray, dict[str, Any]]:
        """Pull both contraction servos to full travel and settle.

        Returns their commands (2,), rad, and the settled state (:func:`settle`); records the
        bending tendon slack that the contraction leaves (:attr:`slack_m`).
        """
        self._target[1:] = self.sim.servo_range_rad[1:]
        s = settle(self.sim, self._target, self.settle_s)
        # The bending tendon runs along the contracted joints: its path is shorter by about the
        # contraction, and that much of its travel only takes up slack.
        self.slack_m = max(0.0, self.rest_bend_m - float(s["tendon_lengths"][0]))
        self._slack_rad = min(self.slack_m / self.params.pulley_radius_m, self.bend_range_rad)
        return self._target[1:].copy(), s

    def bend(self, fractions: Iterable[float]) -> Iterator[BendFrame]:
        """Settle at each bending command in turn, holding the contraction; lazily, in order."""
        for fraction in fractions:
            self._target[0] = self._slack_rad + fraction * (self.bend_range_rad - self._slack_rad)
            s = settle(self.sim, self._target, self.settle_s)
            yield BendFrame(fraction, float(self._target[0]), s)

    @property
    def simulated_s(self) -> float:
        """Simulated time so far, s."""
        return float(self.sim.data.time)
