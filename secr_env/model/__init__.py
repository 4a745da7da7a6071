"""Robot model: parameters -> analytic kinematics -> MjSpec. Never imports gymnasium."""

from secr_env.model.generator import (
    add_robot,
    build_model,
    build_robot_spec,
    build_scene_spec,
    joint_properties,
    servo_properties,
    to_xml,
)
from secr_env.model.params import PRESETS, RobotParams, preset, robot_family

__all__ = [
    "PRESETS",
    "RobotParams",
    "add_robot",
    "build_model",
    "build_robot_spec",
    "build_scene_spec",
    "joint_properties",
    "preset",
    "robot_family",
    "servo_properties",
    "to_xml",
]
