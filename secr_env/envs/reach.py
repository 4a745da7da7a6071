"""Bend (reach a tip position) and Contract (reach a robot length) environments."""

from __future__ import annotations

from typing import Any

import numpy as np

from secr_env.envs.base import RollingDiskEnv
from secr_env.tasks.reach import BEND_SUCCESS_M, CONTRACT_SUCCESS_M, BendTask, ContractTask

__all__ = ["BEND_SUCCESS_M", "CONTRACT_SUCCESS_M", "BendEnv", "ContractEnv"]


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

    task: BendTask  # made by _make_task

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

    def _make_task(self) -> BendTask:
        return BendTask(self.model, self.idx, 1, self.sim.servo_range_rad, self._weights)

    @property
    def target(self) -> np.ndarray:
        """This episode's target tip position, m, world frame."""
        return self.task.target[0].copy()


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

    task: ContractTask  # made by _make_task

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

    def _make_task(self) -> ContractTask:
        return ContractTask(self.model, self.idx, 1, self.sim.servo_range_rad, self._weights)

    @property
    def target_length(self) -> float:
        """This episode's target robot length, m."""
        return float(self.task.target_length[0])
