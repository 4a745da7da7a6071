"""Every MJCF element name of the generated robot, from one place.

Names say what the element is and, for positions, in which frame. Indices are 0-based: disk
``n`` (``n = 0`` is the fixed base disk), joint ``j`` between disk ``j`` and disk ``j + 1``.
"""

from __future__ import annotations

ROBOT_BASE = "robot_base"
MOUNT = "mount"
TIP_SITE = "tip"
BASE_SITE = "base"

TENDONS = ("bend", "contract_a", "contract_b")
"""Tendon names in action order: bending, contraction A, contraction B."""

ACTUATORS = tuple(f"servo_{t}" for t in TENDONS)
"""Servo actuator names in action order: the position loop on each tendon, with the servo's
dominant pole (see :func:`secr_env.model.generator.servo_poles`)."""

SERVO_POLE2_ACTUATORS = tuple(f"servo_{t}_pole2" for t in TENDONS)
"""Companion actuators carrying each servo's second pole; they take the same ``ctrl`` as
:data:`ACTUATORS` (write both with :meth:`secr_env.sim.RobotIndex.write_servo_ctrl`)."""


def servo_actuators(servo: int) -> tuple[str, str]:
    """Both actuators of servo ``servo`` (0 bending, 1-2 contraction): write a set-point to
    both (``data.ctrl[[model.actuator(n).id for n in servo_actuators(0)]] = angle``)."""
    return ACTUATORS[servo], SERVO_POLE2_ACTUATORS[servo]


SENSOR_TIP_POS = "tip_pos_world"
SENSOR_TIP_QUAT = "tip_quat_world"
KEY_HOME = "home"

CAMERAS = ("side_view", "front_view", "perspective_view")


def disk(n: int) -> str:
    """Body of disk ``n``; its frame sits at the disk centre, z along the tube axis."""
    return f"disk_{n:02d}"


def roll_body(j: int) -> str:
    """Light intermediate body of joint ``j``, carrying the line of centres."""
    return f"roll_{j:02d}"


def roll_hinge(j: int, axis: str, side: str) -> str:
    """Rolling hinge of joint ``j`` about ``axis`` ('x' or 'y'); side 'a' at the centre of disk
    ``j``, side 'b' at the centre of disk ``j + 1``."""
    return f"roll_{j:02d}_{axis}_{side}"


def contraction_slide(j: int) -> str:
    """Axial slide of joint ``j`` (negative = notch closed along the axis, chain shorter)."""
    return f"contract_{j:02d}"


def rolling_equality(j: int, axis: str) -> str:
    """Joint equality that enforces pure rolling at joint ``j`` about ``axis``."""
    return f"rolling_{j:02d}_{axis}"


def disk_geom(n: int) -> str:
    """Collision and visual geom of disk ``n``."""
    return f"disk_{n:02d}_shell"


def disk_center_site(n: int) -> str:
    """Site at the centre of disk ``n`` (the backbone point the paper tracks)."""
    return f"disk_{n:02d}_center"


def tendon_site(tendon: str, n: int) -> str:
    """Routing site of ``tendon`` at disk ``n``."""
    return f"{tendon}_hole_{n:02d}"


def tendon_length_sensor(tendon: str) -> str:
    return f"{tendon}_length"


def servo_torque_sensor(tendon: str) -> str:
    """Servo shaft torque on ``tendon``, N.m: the sum of its two actuators after the stall
    clamp (tension = torque / pulley radius)."""
    return f"{tendon}_servo_torque"


def object_contact_sensor(obj: str, partner: str) -> str:
    """Contact sensor of grasp object ``obj`` with ``partner``: ``"robot"`` (any disk) or
    ``"any"`` (any geom)."""
    return f"object_{obj}_contacts_{partner}"
