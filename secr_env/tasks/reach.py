"""Bending and contraction tasks: reach a tip position or a robot length.

Targets are drawn from a table of reachable quasi-static poses, computed once per robot
parameter set by settling the robot under pseudo-random servo commands (fixed seed), so every
target can be reached.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from secr_env.model.params import RobotParams
from secr_env.sim.robot import RobotIndex
from secr_env.sim.state import BatchState
from secr_env.tasks.base import Task, distance_m
from secr_env.tasks.observation import ObservationLayout, field

BEND_SUCCESS_M = 0.005
CONTRACT_SUCCESS_M = 0.001

# Quasi-static poses for target sampling: enough for variety, cheap enough to build at start-up.
_N_WORKSPACE_SAMPLES = 32
_SETTLE_S = 1.2


@dataclass(frozen=True)
class Workspace:
    """Reachable quasi-static poses: commands (normalised, (M, 3)), tip positions (m, (M, 3))
    and robot lengths (m, (M,))."""

    commands: np.ndarray
    tip_pos: np.ndarray
    length: np.ndarray


@functools.lru_cache(maxsize=16)
def reachable_workspace(params: RobotParams, mode: str) -> Workspace:
    """Settle the robot under sampled commands; ``mode`` is ``"bend"`` or ``"contract"``.

    ``bend`` samples all three servos (bending in any plane: unequal contraction tendons bend
    the chain across the bending tendon's plane); ``contract`` keeps the bending servo at rest
    for half of the samples and pulls both contraction servos, so that every target needs
    contraction.
    """
    from secr_env.sim.simulation import Simulation, frame_skip_for

    sim = Simulation(params, frame_skip=frame_skip_for(0.02, params.timestep_s))
    rng = np.random.default_rng(12345)
    n = _N_WORKSPACE_SAMPLES
    if mode == "bend":
        cmds = rng.uniform(-1.0, 1.0, size=(n, 3))
    elif mode == "contract":
        con = rng.uniform(-0.2, 1.0, size=(n, 1))
        bend = np.where(rng.uniform(size=(n, 1)) < 0.5, -1.0, rng.uniform(-1.0, 0.6, (n, 1)))
        cmds = np.hstack([bend, con, con])
    else:
        raise ValueError(f"invalid mode={mode!r}: allowed 'bend' or 'contract'")
    tips, lengths = [], []
    steps = int(round(_SETTLE_S / sim.control_dt))
    for c in cmds:
        sim.reset()
        target = sim.action_to_angle(c)
        for _ in range(steps):
            if sim.step(target):
                raise RuntimeError(f"workspace sample diverged for command {c}")
        tips.append(sim.idx.tip_pos(sim.data))
        lengths.append(sim.idx.length(sim.data))
    return Workspace(cmds.astype(float), np.array(tips), np.array(lengths))


class BendTask(Task):
    """Move the tip to a target drawn from :func:`reachable_workspace` (``"bend"``), K worlds.

    Terms: ``distance = -w_distance * |tip - target| / 0.05 m``, ``success = w_success`` while
    within :data:`BEND_SUCCESS_M`, ``control``. Never terminates.
    """

    REWARD_TERMS = ("distance", "success", "control")
    WORLD_FIELDS = (*Task.WORLD_FIELDS, "target")

    def __init__(
        self,
        model: mujoco.MjModel,
        idx: RobotIndex,
        k: int,
        servo_range_rad: np.ndarray,
        weights: dict[str, float],
        robot_observation: bool = True,
    ) -> None:
        super().__init__(model, idx, k, servo_range_rad, weights, robot_observation)
        self.target = np.zeros((self.k, 3))

    def _task_layout(self) -> ObservationLayout:
        return ObservationLayout(
            (field("target_pos_world_m", -1.0, 1.0, 3), field("target_minus_tip_m", -1.0, 1.0, 3))
        )

    def reset_world(
        self,
        i: int,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        rng: np.random.Generator,
        options: dict[str, Any] | None = None,
    ) -> None:
        super().reset_world(i, model, data, rng, options)
        ws = reachable_workspace(self.idx.params, "bend")
        # Targets are in the frame of the workspace sample, the world frame (same scene).
        self.target[i] = ws.tip_pos[int(rng.integers(len(ws.tip_pos)))]

    def _measure(self, ids: np.ndarray, s: BatchState) -> dict[str, Any]:
        tip = s.site_xpos[ids, self.idx.tip_site]
        return {"tip": tip, "err": distance_m(tip, self.target[ids])}

    def _terms(
        self, ids: np.ndarray, s: BatchState, m: dict[str, Any], unstable: np.ndarray
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
        w = self.weights
        success = m["err"] < BEND_SUCCESS_M
        terms = {
            "distance": -w["distance"] * m["err"] / 0.05,
            "success": w["success"] * success.astype(float),
        }
        return terms, success, np.zeros(len(ids), dtype=bool)

    def _task_obs(self, ids: np.ndarray, s: BatchState, m: dict[str, Any]) -> list[np.ndarray]:
        target = self.target[ids]
        return [target, target - m["tip"]]

    def _task_info(self, ids: np.ndarray, s: BatchState, m: dict[str, Any]) -> dict[str, Any]:
        return {"target": self.target[ids], "tip_error": m["err"]}


class ContractTask(Task):
    """Reach a target robot length from :func:`reachable_workspace` (``"contract"``), K worlds.

    Terms: ``length = -w_length * |length - target| / 0.005 m``, ``success = w_success`` within
    :data:`CONTRACT_SUCCESS_M`, ``bend = -w_bend * |tip lateral offset from the base| / 0.05 m``,
    ``control``. Never terminates.
    """

    REWARD_TERMS = ("length", "success", "bend", "control")
    WORLD_FIELDS = (*Task.WORLD_FIELDS, "target_length")

    def __init__(
        self,
        model: mujoco.MjModel,
        idx: RobotIndex,
        k: int,
        servo_range_rad: np.ndarray,
        weights: dict[str, float],
        robot_observation: bool = True,
    ) -> None:
        super().__init__(model, idx, k, servo_range_rad, weights, robot_observation)
        self.target_length = np.full(self.k, idx.params.length_m())

    def _task_layout(self) -> ObservationLayout:
        L = self.idx.params.length_m()
        return ObservationLayout(
            (field("target_length_m", 0.0, L, 1), field("length_minus_target_m", -L, L, 1))
        )

    def reset_world(
        self,
        i: int,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        rng: np.random.Generator,
        options: dict[str, Any] | None = None,
    ) -> None:
        super().reset_world(i, model, data, rng, options)
        ws = reachable_workspace(self.idx.params, "contract")
        self.target_length[i] = ws.length[int(rng.integers(len(ws.length)))]

    def _measure(self, ids: np.ndarray, s: BatchState) -> dict[str, Any]:
        length = self.length_m(ids, s)
        return {"length": length, "err": np.abs(length - self.target_length[ids])}

    def _terms(
        self, ids: np.ndarray, s: BatchState, m: dict[str, Any], unstable: np.ndarray
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
        w = self.weights
        success = m["err"] < CONTRACT_SUCCESS_M
        offset = s.site_xpos[ids, self.idx.tip_site] - s.site_xpos[ids, self.idx.base_site]
        lateral = np.hypot(offset[:, 0], offset[:, 1])
        terms = {
            "length": -w["length"] * m["err"] / 0.005,
            "success": w["success"] * success.astype(float),
            "bend": -w["bend"] * lateral / 0.05,
        }
        return terms, success, np.zeros(len(ids), dtype=bool)

    def _task_obs(self, ids: np.ndarray, s: BatchState, m: dict[str, Any]) -> list[np.ndarray]:
        target = self.target_length[ids]
        return [target, m["length"] - target]

    def _task_info(self, ids: np.ndarray, s: BatchState, m: dict[str, Any]) -> dict[str, Any]:
        return {"target_length": self.target_length[ids], "length_error": m["err"]}
