"""Bend (reach a tip position) and Contract (reach a robot length) environments."""

from __future__ import annotations

from typing import Any

import numpy as np

from secr_env.envs.base import RollingDiskEnv
from secr_env.tasks.observation import ObservationLayout, field
from secr_env.tasks.reach import reachable_workspace

BEND_SUCCESS_M = 0.005
CONTRACT_SUCCESS_M = 0.001


class BendEnv(RollingDiskEnv):
    """Move the tip to a target position sampled from the reachable workspace.

    ## Action Space
    ``Box(-1, 1, (3,), float32)``: [bending servo, contraction servo A, contraction servo B],
    each mapped linearly onto the servo's travel (-1 = at rest, tendon not pulled; +1 = full
    pull). Out-of-range values are clipped; NaN/inf or a wrong shape raise ``ValueError``.

    ## Observation Space
    ``Box(float32)``, finite bounds: rolling angle of every joint about each rolling axis (rad),
    their rates (rad/s), contraction of every joint (m) and its rate (m/s), the three tendon
    lengths (m), servo set-points (normalised to [-1, 1]), tendon tensions (N), tip position
    (m, world) and tip axis (unit vector), then the target tip position (m) and target - tip (m).

    ## Rewards
    ``distance = -w_distance * |tip - target| / 0.05 m``; ``success = w_success`` while the tip is
    within 5 mm; ``control = -w_control * |a_t - a_{t-1}|^2``. The reward is their sum; every
    term is in ``info`` as ``reward_<name>``.

    ## Episode
    Reset: straight robot, servos at rest, a target drawn with the environment's generator from
    32 settled poses under pseudo-random commands (bending in any plane, since unequal
    contraction tendons bend across the bending tendon's plane). Success (``info["is_success"]``):
    tip within 5 mm of the target. Never terminates; truncated by the time limit (200 steps =
    4 s) or on simulation divergence (``info["sim_unstable"]``).
    """

    def __init__(
        self,
        variant: str = "secr",
        w_distance: float = 1.0,
        w_success: float = 1.0,
        w_control: float = 0.01,
        **kwargs: Any,
    ) -> None:
        self._set_weights(distance=w_distance, success=w_success, control=w_control)
        super().__init__(variant=variant, **kwargs)
        self.target = np.zeros(3)
        self._tip_error = 0.0

    def _task_layout(self) -> ObservationLayout:
        return ObservationLayout(
            (field("target_pos_world_m", -1.0, 1.0, 3), field("target_minus_tip_m", -1.0, 1.0, 3))
        )

    def _task_obs(self) -> np.ndarray:
        return np.concatenate([self.target, self.target - self.idx.tip_pos(self.data)])

    def _task_reset(self) -> None:
        ws = reachable_workspace(self.params, "bend")
        i = int(self.np_random.integers(len(ws.tip_pos)))
        # Targets are in the robot's frame of the workspace sample, which is the world frame
        # (same scene, same mount).
        self.target = ws.tip_pos[i].copy()
        self._tip_error = float(np.linalg.norm(self.idx.tip_pos(self.data) - self.target))

    def _reward_term_names(self) -> tuple[str, ...]:
        return tuple(self._weights)

    def _task_step(self) -> tuple[dict[str, float], bool, bool]:
        err = float(np.linalg.norm(self.idx.tip_pos(self.data) - self.target))
        self._tip_error = err
        success = err < BEND_SUCCESS_M
        terms = {
            "distance": -self._weights["distance"] * err / 0.05,
            "success": self._weights["success"] * float(success),
            "control": self._control_term(),
        }
        return terms, success, False

    def _task_info(self) -> dict[str, Any]:
        return {
            "target": self.target.copy(),
            "tip_error": self._tip_error,
        }

    def _task_state(self) -> Any:
        return self.target.copy()

    def _set_task_state(self, state: Any) -> None:
        self.target = state.copy()


class ContractEnv(RollingDiskEnv):
    """Reach a target robot length that needs contraction.

    ## Action Space
    As :class:`BendEnv`.

    ## Observation Space
    The robot state of :class:`BendEnv`, then the target length (m) and length - target (m).

    ## Rewards
    ``length = -w_length * |length - target| / 0.005 m``; ``success = w_success`` while within
    1 mm; ``bend = -w_bend * |tip lateral offset| / 0.05 m`` (stay straight unless the target came
    from a bent pose); ``control`` as in :class:`BendEnv`.

    ## Episode
    Targets are lengths of settled poses with both contraction servos pulled (half of them with
    the bending servo at rest, half also bent). Success: length within 1 mm of the target.
    Truncated after 150 steps (3 s) or on divergence.
    """

    def __init__(
        self,
        variant: str = "secr",
        w_length: float = 1.0,
        w_success: float = 1.0,
        w_bend: float = 0.0,
        w_control: float = 0.01,
        **kwargs: Any,
    ) -> None:
        self._set_weights(length=w_length, success=w_success, bend=w_bend, control=w_control)
        super().__init__(variant=variant, **kwargs)
        self.target_length = self.params.length_m()

    def _task_layout(self) -> ObservationLayout:
        L = self.params.length_m()
        return ObservationLayout(
            (field("target_length_m", 0.0, L, 1), field("length_minus_target_m", -L, L, 1))
        )

    def _task_obs(self) -> np.ndarray:
        length = self.robot_length()
        return np.array([self.target_length, length - self.target_length])

    def _task_reset(self) -> None:
        ws = reachable_workspace(self.params, "contract")
        i = int(self.np_random.integers(len(ws.length)))
        self.target_length = float(ws.length[i])

    def _reward_term_names(self) -> tuple[str, ...]:
        return tuple(self._weights)

    def _task_step(self) -> tuple[dict[str, float], bool, bool]:
        err = abs(self.robot_length() - self.target_length)
        success = err < CONTRACT_SUCCESS_M
        base = self.data.site_xpos[self.idx.base_site]
        lateral = float(np.hypot(*(self.idx.tip_pos(self.data) - base)[:2]))
        terms = {
            "length": -self._weights["length"] * err / 0.005,
            "success": self._weights["success"] * float(success),
            "bend": -self._weights["bend"] * lateral / 0.05,
            "control": self._control_term(),
        }
        return terms, success, False

    def _task_info(self) -> dict[str, Any]:
        return {
            "target_length": self.target_length,
            "length_error": abs(self.robot_length() - self.target_length),
        }

    def _task_state(self) -> Any:
        return self.target_length

    def _set_task_state(self, state: Any) -> None:
        self.target_length = float(state)
