"""Grasp environment: wrap an object, then hold it when the support is taken away."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from secr_env._checks import check_choice, check_real
from secr_env.envs.base import RollingDiskEnv
from secr_env.tasks.grasp import (
    GRASP_DESIGNS,
    MASS_RANGE,
    OBJECTS,
    POS_NOISE_M,
    SIZE_RANGE,
    ObjectHandles,
    configure_objects,
    distance_m,
    object_half_extents,
    release_support,
    robot_family,
)

# Held = within this distance (m) of where the support let go, touching nothing but the robot.
# A distance, not a fall: a fall-only test counted an object that the squeezed arm flung
# upwards at release (5 m/s, 2 m high) as held, and PPO learned to throw objects.
HELD_MAX_DISPLACEMENT_M = 0.03
# Contacts counted in the contact reward and observation (more saturate).
MAX_CONTACTS = 20
OBSERVATIONS = ("full", "object")


class GraspEnv(RollingDiskEnv):
    """Full-arm wrapping grasp (the paper's Fig. 8(c)).

    ## Task
    An object (``object="box" | "mouse" | "duster" | "cylinder" | "random"``) starts held by a
    support beside the hanging robot, inside the region its curl sweeps. During the grasp phase
    (``grasp_time_s``, default 3 s) the robot wraps it; then the support is taken away and the
    object must stay held, touching nothing but the robot, for the hold phase (``hold_time_s``,
    default 2 s). Sizes, masses and randomisation ranges: :mod:`secr_env.tasks.grasp`.

    The grasp environments use the ``uniform`` stiffness law by default (the paper's embodied
    curve): with the ``material`` law the tip curls into a tight coil before the middle bends,
    and no robust scripted wrap of the 5-6 cm objects has been found for it yet (pass
    ``robot={"stiffness_law": "material"}`` to try it).

    ## Action Space
    As :class:`~secr_env.envs.reach.BendEnv`.

    ## Observation Space
    ``observation="full"`` (default): the robot state of :class:`~secr_env.envs.reach.BendEnv`,
    then: object position (m) and quaternion, object linear velocity (m/s), object half extents
    (m), object type (one-hot, 4), number of robot-object contacts (/ 20), total normal contact
    force (N), phase (0 grasp, 1 hold) and the fraction of the episode elapsed.

    ``observation="object"`` (12 values): the object's position at reset (m), half extents (m)
    and type (one-hot, 4), the phase and the fraction of the episode elapsed; nothing that the
    robot's motion changes. A policy on it is a learned feed-forward grasp conditioned on the
    object (open loop, like the scripted grasps).

    ## Rewards
    ``contact = w_contact * min(contacts, 20) / 20`` (wrap the object);
    ``drop = -w_drop * displacement / 0.03 m`` after release (displacement = distance of the
    object from where it was released);
    ``held = w_held`` per step while held after release; ``control`` as in BendEnv.

    ## Episode
    250 steps (5 s). Success (``info["is_success"]``): after release the object has stayed held
    at every step so far; at the last step this is the episode's outcome. Held = touching
    nothing but the robot and less than 30 mm from where it was released. Terminated when the
    object is lost after release; truncated by the time limit or on divergence.
    """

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
        robot: dict[str, Any] | None = None,
        observation: str = "full",
        **kwargs: Any,
    ) -> None:
        check_choice("object", object, (*OBJECTS, "random"))
        check_choice("observation", observation, OBSERVATIONS)
        self.observation_mode = observation
        self._start_pos = np.zeros(3)
        for name, v in (("grasp_time_s", grasp_time_s), ("hold_time_s", hold_time_s)):
            check_real(name, v, 0.0, math.inf, hi_open=True, unit="s")
        self._set_weights(contact=w_contact, drop=w_drop, held=w_held, control=w_control)
        self.object_choice = object
        self.randomize = bool(randomize)
        self.grasp_time_s, self.hold_time_s = float(grasp_time_s), float(hold_time_s)
        merged = {"stiffness_law": "uniform", **(robot or {})}
        super().__init__(variant=variant, robot=merged, scene="grasp_scene.xml", **kwargs)
        self._init_kwargs["robot"] = dict(robot or {})
        self.objects = {n: ObjectHandles.find(self.model, n) for n in OBJECTS}
        self._robot_geoms = np.zeros(self.model.ngeom, dtype=bool)
        for b in range(self.model.nbody):
            if self.model.body(b).name.startswith("disk_"):
                self._robot_geoms[self.model.body_geomadr[b]] = True
        self.active = OBJECTS[0]
        self._contact_cache: tuple[Any, tuple[int, float, bool]] | None = None
        self.released = False
        self.held_since_release = True
        self.release_z = 0.0
        self.release_pos = np.zeros(3)
        designs = GRASP_DESIGNS[robot_family(self.params.k)]
        self._nominal = {name: d.pos_m for name, d in designs.items()}

    def _extra_kwargs(self) -> dict[str, Any]:
        return super()._extra_kwargs() | {
            "object": self.object_choice,
            "randomize": self.randomize,
            "grasp_time_s": self.grasp_time_s,
            "hold_time_s": self.hold_time_s,
            "observation": self.observation_mode,
        }

    # --- task ------------------------------------------------------------------------------
    def _task_reset(self) -> None:
        rng = self.np_random
        if self.object_choice == "random":
            self.active = OBJECTS[int(rng.integers(len(OBJECTS)))]
        else:
            self.active = self.object_choice
        pos = np.array(self._nominal[self.active])
        size_scale = mass_scale = 1.0
        if self.randomize:
            pos = pos + rng.uniform(-1.0, 1.0, 3) * POS_NOISE_M
            size_scale = float(rng.uniform(*SIZE_RANGE))
            mass_scale = float(rng.uniform(*MASS_RANGE))
        configure_objects(
            self.model, self.data, self.objects, self.active, pos, size_scale, mass_scale
        )
        self.released = False
        self.held_since_release = True
        self.release_z = float(pos[2])
        self.release_pos = pos.copy()
        self._start_pos = pos.copy()
        self._contact_cache = None

    def _contacts(self) -> tuple[int, float, bool]:
        """Robot-object contacts, their total normal force (N), and any other object contact.

        Cached per physics state: reward, observation and info of one step all read it.
        """
        key = (self.data.time, self.active)
        if self._contact_cache is not None and self._contact_cache[0] == key:
            return self._contact_cache[1]
        result = self._scan_contacts()
        self._contact_cache = (key, result)
        return result

    def _scan_contacts(self) -> tuple[int, float, bool]:
        h = self.objects[self.active]
        n, force, other = 0, 0.0, False
        f6 = np.zeros(6)
        for i in range(self.data.ncon):
            c = self.data.contact[i]
            if h.geom not in (c.geom1, c.geom2):
                continue
            partner = c.geom2 if c.geom1 == h.geom else c.geom1
            if self._robot_geoms[partner]:
                n += 1
                mujoco.mj_contactForce(self.model, self.data, i, f6)
                force += abs(f6[0])
            else:
                other = True
        return n, force, other

    def _displacement(self) -> float:
        """Distance (m) of the object from where it was released; 0 before release."""
        if not self.released:
            return 0.0
        pos = self.data.xpos[self.objects[self.active].body]
        return float(distance_m(pos, self.release_pos))

    def _object_z(self) -> float:
        return float(self.data.xpos[self.objects[self.active].body][2])

    def _reward_term_names(self) -> tuple[str, ...]:
        return tuple(self._weights)

    def _task_step(self) -> tuple[dict[str, float], bool, bool]:
        if not self.released and self.data.time >= self.grasp_time_s - 1e-9:
            release_support(self.data, self.objects)
            self.released = True
            self.release_z = self._object_z()
            self.release_pos = self.data.xpos[self.objects[self.active].body].copy()
        n, _, other = self._contacts()
        moved = self._displacement()
        # Touching nothing else and staying put: over the hold phase a free fall would drop
        # metres, so the robot carries it (a momentary gap in the contact list is no loss).
        held = self.released and not other and moved < HELD_MAX_DISPLACEMENT_M
        if self.released and not held:
            self.held_since_release = False
        lost = self.released and (other or moved >= HELD_MAX_DISPLACEMENT_M)
        w = self._weights
        terms = {
            "contact": w["contact"] * min(n, MAX_CONTACTS) / MAX_CONTACTS,
            "drop": -w["drop"] * moved / HELD_MAX_DISPLACEMENT_M,
            "held": w["held"] * float(held),
            "control": self._control_term(),
        }
        success = self.released and self.held_since_release
        return terms, success, lost

    def _robot_obs_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        if self.observation_mode == "object":
            return np.zeros(0), np.zeros(0)
        return super()._robot_obs_bounds()

    def _robot_obs(self) -> np.ndarray:
        if self.observation_mode == "object":
            return np.zeros(0)
        return super()._robot_obs()

    def _task_obs_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        if self.observation_mode == "object":
            hi = np.concatenate([np.full(3, 1.0), np.full(3, 0.2), np.ones(4), [1.0, 1.0]])
            lo = -hi
            lo[3:] = 0.0
            return lo, hi
        hi = np.concatenate(
            [
                np.full(3, 1.0),
                np.ones(4),
                np.full(3, 10.0),
                np.full(3, 0.2),
                np.ones(4),
                [1.0, 1000.0, 1.0, 1.0],
            ]
        )
        lo = -hi
        lo[10:] = 0.0
        return lo, hi

    def _task_obs(self) -> np.ndarray:
        h = self.objects[self.active]
        one_hot = np.zeros(len(OBJECTS))
        one_hot[OBJECTS.index(self.active)] = 1.0
        episode = self.grasp_time_s + self.hold_time_s
        if self.observation_mode == "object":
            return np.concatenate(
                [
                    self._start_pos,
                    object_half_extents(self.model, h),
                    one_hot,
                    [float(self.released), min(self.data.time / episode, 1.0)],
                ]
            )
        n, force, _ = self._contacts()
        return np.concatenate(
            [
                self.data.xpos[h.body],
                self.data.xquat[h.body],
                self.data.qvel[h.qvel : h.qvel + 3],
                object_half_extents(self.model, h),
                one_hot,
                [
                    min(n, MAX_CONTACTS) / MAX_CONTACTS,
                    force,
                    float(self.released),
                    min(self.data.time / episode, 1.0),
                ],
            ]
        )

    def _task_info(self) -> dict[str, Any]:
        n, force, other = self._contacts()
        return {
            "object": self.active,
            "object_pos": self.data.xpos[self.objects[self.active].body].copy(),
            "released": self.released,
            "contacts": n,
            "contact_force": force,
            "object_drop": max(0.0, self.release_z - self._object_z()) if self.released else 0.0,
            "object_displacement": self._displacement(),
        }

    def _task_state(self) -> Any:
        h = self.objects[self.active]
        return {
            "active": self.active,
            "released": self.released,
            "held": self.held_since_release,
            "release_z": self.release_z,
            "start_pos": self._start_pos.copy(),
            "release_pos": self.release_pos.copy(),
            "size": self.model.geom_size[h.geom].copy(),
            "mass": float(self.model.body_mass[h.body]),
            "inertia": self.model.body_inertia[h.body].copy(),
            "aabb": self.model.geom_aabb[h.geom].copy(),
            "rbound": float(self.model.geom_rbound[h.geom]),
        }

    def _set_task_state(self, state: Any) -> None:
        self.active = state["active"]
        h = self.objects[self.active]
        for name, other in self.objects.items():
            on = name == self.active
            self.model.body_gravcomp[other.body] = 0.0 if on else 1.0
        self.model.geom_size[h.geom] = state["size"]
        self.model.body_mass[h.body] = state["mass"]
        self.model.body_inertia[h.body] = state["inertia"]
        self.model.geom_aabb[h.geom] = state["aabb"]
        self.model.geom_rbound[h.geom] = state["rbound"]
        self.released, self.held_since_release = state["released"], state["held"]
        self.release_z = state["release_z"]
        self._start_pos = np.array(state["start_pos"])
        self.release_pos = np.array(state["release_pos"])
