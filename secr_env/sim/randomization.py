"""Domain randomisation of a compiled robot scene: per-episode factors on physical constants.

Each key of a ``domain_randomization`` mapping names a group of constants of the compiled
MuJoCo model and gives a range ``(low, high)`` of a factor drawn uniformly per episode; the
constants are reset to their nominal values and multiplied by the factor:

==========================  ========================================================================
key                         constants (all robot joints, disks, servos)
==========================  ========================================================================
``stiffness``               every rolling hinge's and contraction slide's stiffness: the material
                            modulus E (the joint stiffness is proportional to E)
``damping``                 every robot joint's damping
``friction``                the disks' friction coefficients (sliding, torsional, rolling)
``servo_time_constant``     both time constants of every servo (its two ``filterexact`` poles)
``tendon_stiffness``        the servo loop's stiffness, which in this model is the steel tendon's
                            stiffness seen at the pulley: the servo gain
``tendon_damping``          the servo loop's damping (the tendon's)
==========================  ========================================================================

The grasp environments add ``object_mass`` (the object's mass factor, drawn instead of the
task's own randomisation). Not randomised: tendon friction (not modelled), the stall torque.
Factors lie in :data:`FACTOR_LIMITS`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import mujoco
import numpy as np

from secr_env.model import names as nm

#: Randomised groups of the robot scene (see the module docstring).
ROBOT_FACTORS = (
    "stiffness",
    "damping",
    "friction",
    "servo_time_constant",
    "tendon_stiffness",
    "tendon_damping",
)
#: Allowed range of every factor.
FACTOR_LIMITS = (0.1, 10.0)


def check_ranges(ranges: Any, allowed: tuple[str, ...]) -> dict[str, tuple[float, float]]:
    """``ranges`` as ``{key: (low, high)}``; ValueError for an unknown key or a range that is
    not two finite numbers with ``FACTOR_LIMITS[0] <= low <= high <= FACTOR_LIMITS[1]``."""
    if ranges is None:
        return {}
    if not isinstance(ranges, Mapping):
        raise ValueError(
            f"invalid domain_randomization={ranges!r}: allowed a dict of key: (low, high)"
        )
    out = {}
    lo_limit, hi_limit = FACTOR_LIMITS
    for key, value in ranges.items():
        if key not in allowed:
            raise ValueError(f"invalid domain_randomization key {key!r}: allowed {list(allowed)}")
        try:
            low, high = (float(v) for v in value)
        except (TypeError, ValueError):
            raise ValueError(
                f"invalid domain_randomization[{key!r}]={value!r}: allowed (low, high)"
            ) from None
        if not (math.isfinite(low) and math.isfinite(high) and lo_limit <= low <= high <= hi_limit):
            raise ValueError(
                f"invalid domain_randomization[{key!r}]={value!r}: allowed factors "
                f"{lo_limit} <= low <= high <= {hi_limit}"
            )
        out[str(key)] = (low, high)
    return out


def draw_factors(
    ranges: Mapping[str, tuple[float, float]], rng: np.random.Generator
) -> dict[str, float]:
    """One factor per key of ``ranges``, uniform in its range, drawn in sorted key order from
    ``rng`` (so a seed gives the same factors whatever the mapping's order)."""
    return {k: float(rng.uniform(*ranges[k])) for k in sorted(ranges)}


class DomainRandomizer:
    """Applies drawn factors to one compiled robot scene, always from its nominal constants.

    Args:
        model: the compiled scene (changed in place by :meth:`apply`).
        n_joints: the robot's joint count (``RobotParams.n_joints``).
        n_disks: the robot's disk count.
    """

    def __init__(self, model: mujoco.MjModel, n_joints: int, n_disks: int) -> None:
        self.model = model
        joints = []
        for j in range(n_joints):
            for axis in ("x", "y"):
                for side in ("a", "b"):
                    jid = mujoco.mj_name2id(
                        model, mujoco.mjtObj.mjOBJ_JOINT, nm.roll_hinge(j, axis, side)
                    )
                    if jid >= 0:
                        joints.append(jid)
            jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, nm.contraction_slide(j))
            if jid >= 0:
                joints.append(jid)
        self._joints = np.array(joints, dtype=int)
        self._dofs = model.jnt_dofadr[self._joints]
        self._geoms = np.array([model.geom(nm.disk_geom(n)).id for n in range(n_disks)])
        names = (*nm.ACTUATORS, *nm.SERVO_POLE2_ACTUATORS)
        acts = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in names]
        self._acts = np.array([a for a in acts if a >= 0])
        # The loop's affine bias (stiffness and damping) sits on each servo's first actuator.
        self._bias_acts = np.array([model.actuator(a).id for a in nm.ACTUATORS])
        self._nominal = {
            "stiffness": model.jnt_stiffness[self._joints].copy(),
            "damping": model.dof_damping[self._dofs].copy(),
            "friction": model.geom_friction[self._geoms].copy(),
            "dynprm": model.actuator_dynprm[self._acts, 0].copy(),
            "gainprm": model.actuator_gainprm[self._acts, 0].copy(),
            "biasprm": model.actuator_biasprm[self._bias_acts, :3].copy(),
        }

    def apply(self, factors: Mapping[str, float]) -> None:
        """Reset the constants to nominal and multiply them by the :data:`ROBOT_FACTORS` of
        ``factors`` (missing: 1; other keys, such as ``object_mass``, are the env's)."""
        m, nom = self.model, self._nominal
        f = {k: float(factors.get(k, 1.0)) for k in ROBOT_FACTORS}
        m.jnt_stiffness[self._joints] = nom["stiffness"] * f["stiffness"]
        m.dof_damping[self._dofs] = nom["damping"] * f["damping"]
        m.geom_friction[self._geoms] = nom["friction"] * f["friction"]
        m.actuator_dynprm[self._acts, 0] = nom["dynprm"] * f["servo_time_constant"]
        m.actuator_gainprm[self._acts, 0] = nom["gainprm"] * f["tendon_stiffness"]
        bias = nom["biasprm"].copy()
        bias[:, :2] *= f["tendon_stiffness"]
        bias[:, 2] *= f["tendon_damping"]
        m.actuator_biasprm[self._bias_acts, :3] = bias
