"""Grasp environment: wrap an object, then hold it when the support is taken away."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from secr_env._checks import check_choice, check_real
from secr_env.envs.base import RollingDiskEnv
from secr_env.model.params import preset
from secr_env.tasks.grasp import (
    GRASP_DESIGNS,
    HELD_MAX_DISPLACEMENT_M,
    MAX_CONTACTS,
    OBJECTS,
    OBSERVATIONS,
    SIZE_RANGE,
    SIZE_SCALE_LIMITS,
    GraspTask,
    activate_object,
    design_key,
)

__all__ = ["HELD_MAX_DISPLACEMENT_M", "MAX_CONTACTS", "OBSERVATIONS", "GraspEnv"]


def grasp_stiffness_law(variant: str, robot: dict[str, Any]) -> str:
    """The stiffness law a grasp environment uses when ``robot`` does not name one.

    ``"material"`` (the printed robot's) for a robot without taper (k = 1: the CCECR), where
    every joint is the same and the two laws give the same stiffness, bit for bit (tested);
    ``"uniform"`` for a tapered robot (the SECR), whose material law curls the tip into a coil
    smaller than the objects before the base bends, so that no robust wrap of them was found
    (docs/grasp-physics.md, "The printed robot's stiffness law").

    Raises:
        ValueError: an unknown ``variant`` or an invalid ``robot`` field (as
            :func:`~secr_env.model.params.preset`).
    """
    return "material" if preset(variant, **robot).k == 1.0 else "uniform"


def check_size_range(value: Any) -> tuple[float, float]:
    """``value`` as a size range ``(low, high)``: two reals in :data:`SIZE_SCALE_LIMITS`
    (multiples of nominal), ``low <= high``."""
    lo_lim, hi_lim = SIZE_SCALE_LIMITS
    allowed = f"(low, high) with {lo_lim:g} <= low <= high <= {hi_lim:g}"
    try:
        lo, hi = value
        lo = check_real("size_range", lo, lo_lim, hi_lim, lo_open=False)
        hi = check_real("size_range", hi, lo_lim, hi_lim, lo_open=False)
    except (TypeError, ValueError):
        raise ValueError(f"invalid size_range={value!r}: allowed {allowed}") from None
    if lo > hi:
        raise ValueError(f"invalid size_range={value!r}: allowed {allowed}")
    return lo, hi


class GraspEnv(RollingDiskEnv):
    """Full-arm wrapping grasp (the paper's Fig. 8(c)).

    ## Task
    An object (``object="box" | "mouse" | "duster" | "cylinder" | "random"``) starts held by a
    support beside the hanging robot, inside the region its curl sweeps. During the grasp phase
    (``grasp_time_s``, default 3 s) the robot wraps it; then the support is taken away and the
    object must stay held, touching nothing but the robot, for the hold phase (``hold_time_s``,
    default 2 s). Sizes, masses and randomisation ranges: :mod:`secr_env.tasks.grasp`;
    ``size_range`` (default ``(0.9, 1.1)``) widens or narrows the size draw of the box, duster
    and cylinder (multiples of nominal, within [0.1, 5]); a range whose largest object could
    start inside the straight arm is refused (ValueError).

    Stiffness law by default (:func:`grasp_stiffness_law`): the CCECR's is the printed robot's
    ``material`` law, which for its equal disks is the same as ``uniform``; the SECR uses the
    ``uniform`` law (the paper's embodied curve), because with the ``material`` law its tip curls
    into a tight coil before the middle bends, and no robust scripted wrap of the 5-6 cm objects
    has been found for it (pass ``robot={"stiffness_law": "material"}`` to try it; the tuned
    scripted grasps are the uniform law's, and the wrap that does best on it is
    ``ContactWrapPolicy(push_limit_n=0.6, repull=0.2)``; on the full model this law needs
    ``timestep_s=0.001`` with ``contact_time_constant_s=0.004``, its 2 ms default is not
    converged for it: docs/grasp-physics.md).

    ## Action Space
    As :class:`~secr_env.envs.reach.BendEnv`.

    ## Observation Space
    ``observation="full"`` (default): the robot state of :class:`~secr_env.envs.reach.BendEnv`,
    then: object position (m) and quaternion, object linear velocity (m/s), object half extents
    (m), object type (one-hot, 4), number of robot-object contacts (/ 20), total normal contact
    force (N), the arm's gap to the object (m) and its wrap angle around it (rad), phase (0
    grasp, 1 hold) and the fraction of the episode elapsed. ``observation_layout`` names every
    index.

    ``observation="object"`` (12 values): the object's position at reset (m), half extents (m)
    and type (one-hot, 4), the phase and the fraction of the episode elapsed; nothing that the
    robot's motion changes. A policy on it is a learned feed-forward grasp conditioned on the
    object (open loop, like the scripted grasps).

    ## Rewards
    The terms lead from reaching to wrapping to holding; each is in ``info`` as
    ``reward_<name>`` and they sum to the reward (weights ``w_<name>``, default in brackets):

    * ``reach = -w_reach * min(gap / 0.05 m, 1)`` [0.1]: ``gap`` is the smallest distance from a
      disk's rim to the object's bounding box (``info["arm_gap"]``, m), 0 when touching.
    * ``contact = w_contact * min(contacts, 20) / 20`` [0.1]: robot-object contacts.
    * ``wrap = w_wrap * min(angle / pi, 1)`` [0.2]: the angle about the object's centre, in the
      bending plane, spanned by the disks within 5 mm of its box (``info["wrap_angle"]``, rad).
    * ``drop = -w_drop * displacement / 0.03 m`` [1] after release (displacement = distance of
      the object from where it was released).
    * ``motion = -w_motion * min(object speed / 0.1 m/s, 1)`` [0.1]: keep the object still.
    * ``held = w_held`` [1] per step while held after release.
    * ``effort = -w_effort * sum(tendon tensions) / (3 * max tension)`` [0]: tendon effort.
    * ``squeeze = w_squeeze * min(contact force / 5 N, 1)`` [0] before release: how firmly
      the arm presses on the object (the total robot-object normal force) when the support
      goes.
    * ``control`` [0.01] as in BendEnv.

    ## Episode
    250 steps (5 s). Success (``info["is_success"]``): after release the object has stayed held
    at every step so far; at the last step this is the episode's outcome. Held = touching
    nothing but the robot and less than 30 mm from where it was released. Terminated when the
    object is lost after release; truncated by the time limit or on divergence.
    """

    task: GraspTask  # made by _make_task

    def __init__(
        self,
        variant: str = "secr",
        object: str = "random",  # noqa: A002 - the issue's keyword
        randomize: bool = True,
        grasp_time_s: float = 3.0,
        hold_time_s: float = 2.0,
        w_contact: float = 0.1,
        w_drop: float = 1.0,
        w_held: float = 1.0,
        w_control: float = 0.01,
        w_reach: float = 0.1,
        w_wrap: float = 0.2,
        w_motion: float = 0.1,
        w_effort: float = 0.0,
        w_squeeze: float = 0.0,
        size_range: tuple[float, float] = SIZE_RANGE,
        robot: dict[str, Any] | None = None,
        observation: str = "full",
        **kwargs: Any,
    ) -> None:
        check_choice("object", object, (*OBJECTS, "random"))
        check_choice("observation", observation, OBSERVATIONS)
        self.observation_mode = observation
        for name, v in (("grasp_time_s", grasp_time_s), ("hold_time_s", hold_time_s)):
            check_real(name, v, 0.0, math.inf, hi_open=True, unit="s")
        self._set_weights(
            reach=w_reach,
            contact=w_contact,
            wrap=w_wrap,
            drop=w_drop,
            motion=w_motion,
            held=w_held,
            effort=w_effort,
            squeeze=w_squeeze,
            control=w_control,
        )
        self.object_choice = object
        if not isinstance(randomize, (bool, np.bool_)):
            raise ValueError(f"invalid randomize={randomize!r}: allowed True or False")
        self.randomize = bool(randomize)
        self.size_range = check_size_range(size_range)
        self.grasp_time_s, self.hold_time_s = float(grasp_time_s), float(hold_time_s)
        merged = robot  # not a dict: the base class refuses it with its own message
        if robot is None or isinstance(robot, dict):
            merged = dict(robot or {})
            if "stiffness_law" not in merged:
                merged["stiffness_law"] = grasp_stiffness_law(variant, merged)
        super().__init__(variant=variant, robot=merged, scene="grasp_scene.xml", **kwargs)
        self._init_kwargs["robot"] = dict(robot or {})
        self.objects = self.task.objects
        # A draw no larger than the default's starts clear (tested); only a larger top can not.
        worst = (
            self.task.worst_start_clearance_m(self.model)
            if self.size_range[1] > SIZE_RANGE[1]
            else {}
        )
        inside = {n: c for n, c in worst.items() if c <= 0}
        if inside:
            first, clear = next(iter(inside.items()))
            raise ValueError(
                f"invalid size_range={list(self.size_range)}: at size {self.size_range[1]:g} "
                f"the {first} can start {-clear * 1e3:.1f} mm inside the arm's straight rest "
                f"pose; allowed: a largest size that leaves every object clear of the arm"
            )

    DOMAIN_RANDOMIZATION_KEYS = (*RollingDiskEnv.DOMAIN_RANDOMIZATION_KEYS, "object_mass")

    def _randomized_options(self, options: dict[str, Any] | None) -> dict[str, Any] | None:
        """``object_mass``: the drawn factor becomes the ``mass_scale`` reset option (unless the
        caller gave one), in place of the task's own mass draw."""
        factor = self.domain_factors.get("object_mass")
        if factor is None or (options and "mass_scale" in options):
            return options
        return {**(options or {}), "mass_scale": factor}

    def _make_task(self) -> GraspTask:
        designs = GRASP_DESIGNS[design_key(self.params)]
        return GraspTask(
            self.model,
            self.idx,
            1,
            self.sim.servo_range_rad,
            self._weights,
            self.grasp_time_s,
            self.hold_time_s,
            self.observation_mode,
            self.object_choice,
            self.randomize,
            {name: d.pos_m for name, d in designs.items()},
            self.size_range,
        )

    # World 0's task state, by name.
    @property
    def active(self) -> str:
        """The object of this episode."""
        return OBJECTS[int(self.task.active[0])]

    @property
    def released(self) -> bool:
        """Whether the support has been taken away."""
        return bool(self.task.released[0])

    @property
    def held_since_release(self) -> bool:
        return bool(self.task.held[0])

    @property
    def release_pos(self) -> np.ndarray:
        """Object position (m, world) when the support let go (its start before)."""
        return self.task.release_pos[0].copy()

    def _extra_kwargs(self) -> dict[str, Any]:
        return super()._extra_kwargs() | {
            "object": self.object_choice,
            "randomize": self.randomize,
            "size_range": self.size_range,
            "grasp_time_s": self.grasp_time_s,
            "hold_time_s": self.hold_time_s,
            "observation": self.observation_mode,
        }

    def _task_state(self) -> Any:
        h = self.objects[self.active]
        return {
            "task": super()._task_state(),
            "size": self.model.geom_size[h.geom].copy(),
            "mass": float(self.model.body_mass[h.body]),
            "inertia": self.model.body_inertia[h.body].copy(),
            "aabb": self.model.geom_aabb[h.geom].copy(),
            "rbound": float(self.model.geom_rbound[h.geom]),
        }

    def _set_task_state(self, state: Any) -> None:
        super()._set_task_state(state["task"])
        h = self.objects[self.active]
        activate_object(self.model, self.objects, self.active, state["mass"], state["inertia"])
        self.model.geom_size[h.geom] = state["size"]
        self.model.geom_aabb[h.geom] = state["aabb"]
        self.model.geom_rbound[h.geom] = state["rbound"]
