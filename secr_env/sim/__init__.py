"""Simulation layer: compiled model + data, state read-out, servo commands, stepping."""

from secr_env.sim.robot import RobotIndex

__all__ = ["RobotIndex"]
