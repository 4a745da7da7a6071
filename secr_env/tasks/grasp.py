"""Grasp task: the four objects of the paper's Fig. 8(c), their randomisation and the support.

Objects (``xml_templates/grasp_scene.xml``; long axis along world y, across the bending plane):

=========  ==========================  ========  ==================================
object     size                        mass      what it stands for
=========  ==========================  ========  ==================================
box        100 x 60 x 50 mm            40 g      light cardboard box
mouse      110 x 62 x 38 mm (mesh)     80 g      computer mouse
duster     120 x 50 x 35 mm            60 g      whiteboard duster (felt on wood)
cylinder   radius 30 mm, 100 mm long   60 g      can-like cylinder
=========  ==========================  ========  ==================================

Randomisation (``randomize=True``): mass x U(0.8, 1.2); size x U(0.9, 1.1) for the box, duster
and cylinder (the mouse mesh keeps its size); position +- 3 mm in x, y and z
about the object's nominal pose in the robot's curl.

The support is a clamp (a weld between the object and the mocap body ``support``) that holds the
object at its start pose during the grasp phase and is removed at release; its posts are drawn
but do not collide, so the arm can wrap freely.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from secr_env.model import names as nm
from secr_env.model.params import RobotParams, robot_family
from secr_env.sim.robot import RobotIndex
from secr_env.sim.state import BatchState
from secr_env.tasks.base import Task, distance_m, row_sums, sum3
from secr_env.tasks.observation import ObservationLayout, field

# and the constants and helpers below
__all__ = ["GraspTask", "design_key", "distance_m", "robot_family"]

OBJECTS = ("box", "mouse", "duster", "cylinder")
MASS_RANGE = (0.8, 1.2)
SIZE_RANGE = (0.9, 1.1)
POS_NOISE_M = np.array([0.003, 0.003, 0.003])
_PARK_Z_M = -1.0  # where the support goes when it is taken away


@dataclass(frozen=True)
class GraspDesign:
    """Where an object starts and how the scripted grasp wraps it, for one robot."""

    pos_m: tuple[float, float, float]
    """Nominal object centre in the world frame, m (the robot hangs from z = 0.46 m and curls
    towards +x)."""
    bend_level: float
    """Normalised bending command the scripted wrap ramps to, in [-1, 1]."""
    hold_squeeze: float = 0.0
    """Bending command added once the support is taken away (normalised units, >= 0; the
    scripted grasp ramps it in over 0.5 s). While the clamp carries the object the arm only
    cradles it; once the arm carries the object's weight, a firmer wrap keeps the bending
    servo's jitter from walking it off the arm (docs/grasp-physics.md). 0 for the cylinder:
    a round object squeezed in a partial curl is pushed out of it."""


#: The scripted grasp of every robot family and object, in one table: nominal pose, bending
#: level and the squeeze added after release, chosen by grid searches with the scripted grasp
#: on design seeds (docs/grasp-physics.md; the squeeze on design seeds 200-239 under command
#: noise). The SECR cups the object with a partial curl; the CCECR closes its arc around it.
#: Every object starts clear of the straight arm under every randomised draw (tested): a start
#: inside the arm is refused at reset (:func:`start_clearance_m`).
GRASP_DESIGNS: dict[str, dict[str, GraspDesign]] = {
    "secr": {
        "box": GraspDesign((0.060, 0.0, 0.405), 0.2, hold_squeeze=0.1),
        "mouse": GraspDesign((0.060, 0.0, 0.410), 0.2, hold_squeeze=0.1),
        "duster": GraspDesign((0.060, 0.0, 0.390), 0.2, hold_squeeze=0.1),
        "cylinder": GraspDesign((0.065, 0.0, 0.400), 0.2),
    },
    "ccecr": {
        "box": GraspDesign((0.0575, 0.0, 0.430), 0.6, hold_squeeze=0.1),
        "mouse": GraspDesign((0.0575, 0.0, 0.430), 0.6, hold_squeeze=0.1),
        "duster": GraspDesign((0.0575, 0.0, 0.430), 0.8),
        "cylinder": GraspDesign((0.0575, 0.0, 0.430), 0.8),
    },
    # The fast model's CCECR (one rolling axis, no slides): the full model's table but the
    # duster's level, which held it 54 of 100 there (level 0.7: 6/6 on design seeds), and
    # the box without the squeeze (with it, 14 of 20 design seeds at noise std 0.1, not 20).
    "ccecr_planar": {
        "box": GraspDesign((0.0575, 0.0, 0.430), 0.6),
        "mouse": GraspDesign((0.0575, 0.0, 0.430), 0.6, hold_squeeze=0.1),
        "duster": GraspDesign((0.0575, 0.0, 0.430), 0.7),
        "cylinder": GraspDesign((0.0575, 0.0, 0.430), 0.8),
    },
}


def design_key(params: RobotParams) -> str:
    """The key of :data:`GRASP_DESIGNS` for robot ``params`` (a ``RobotParams``): its preset's
    name where the table has its own designs (the fast CCECR model), else its family."""
    return params.name if params.name in GRASP_DESIGNS else params.family


#: Contacts whose forces an object's robot contact sensor reports (its ``num``).
CONTACT_SENSOR_SLOTS = 32


@dataclass(frozen=True)
class ObjectHandles:
    """Ids of one object in a compiled grasp scene, and the constants it needs when active.

    The four objects are child bodies of one free body (``object`` in
    ``xml_templates/grasp_scene.xml``): ``qpos`` and ``qvel`` are that body's free joint, the
    same for every object. ``quat`` is the object's start orientation (its body's fixed rotation
    in the free body), ``park_pos`` where it sits in the free body's frame when not in use (m).
    """

    name: str
    body: int
    geom: int
    qpos: int
    qvel: int
    weld: int
    base_size: np.ndarray
    base_mass: float
    base_inertia: np.ndarray
    park_pos: np.ndarray
    quat: np.ndarray
    tree_bodies: np.ndarray
    """The free body and the four object bodies (ids)."""
    tree_invweight0: np.ndarray
    """``body_invweight0`` of :attr:`tree_bodies` with this object active, (5, 2)."""
    tree_subtreemass: np.ndarray
    """``body_subtreemass`` of :attr:`tree_bodies` with this object active, kg, (5,)."""
    dof_invweight0: np.ndarray
    """``dof_invweight0`` of the free joint with this object active, (6,)."""

    @classmethod
    def find_all(cls, model: mujoco.MjModel) -> dict[str, ObjectHandles]:
        """The handles of every object of :data:`OBJECTS` in ``model`` (a grasp scene).

        MuJoCo computes the constants that set a contact's softness (``body_invweight0``)
        from the masses at compile time, when all four objects weigh on the free body. Each
        object's constants are computed here with it as the free body's only mass, as a body
        of its own would have them.
        """
        bodies = {n: model.body(f"object_{n}").id for n in OBJECTS}
        root = int(model.body_rootid[bodies[OBJECTS[0]]])
        joint = int(model.body_jntadr[root])
        if joint < 0 or model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_FREE:
            raise ValueError("invalid grasp scene: the objects' root body has no free joint")
        tree = np.array([root, *bodies.values()])
        qpos, qvel = int(model.jnt_qposadr[joint]), int(model.jnt_dofadr[joint])
        probe = copy.copy(model)
        probe_data = mujoco.MjData(probe)
        handles = {}
        for name, body in bodies.items():
            for other in bodies.values():
                on = other == body
                probe.body_pos[other] = 0.0 if on else model.body_pos[other]
                probe.body_mass[other] = model.body_mass[other] if on else 0.0
                probe.body_inertia[other] = model.body_inertia[other] if on else 0.0
            mujoco.mj_setConst(probe, probe_data)
            invweight0 = probe.body_invweight0[tree].copy()
            # The massless free body gets its object's: C MuJoCo weights a weld or contact by
            # the object's body, MuJoCo Warp by the body it is welded to (the free body).
            invweight0[0] = probe.body_invweight0[body]
            geom = model.geom(f"object_{name}_geom").id
            handles[name] = cls(
                name=name,
                body=body,
                geom=geom,
                qpos=qpos,
                qvel=qvel,
                weld=model.equality(f"support_hold_{name}").id,
                base_size=model.geom_size[geom].copy(),
                base_mass=float(model.body_mass[body]),
                base_inertia=model.body_inertia[body].copy(),
                park_pos=model.body_pos[body].copy(),
                quat=model.body_quat[body].copy(),
                tree_bodies=tree,
                tree_invweight0=invweight0,
                tree_subtreemass=probe.body_subtreemass[tree].copy(),
                dof_invweight0=probe.dof_invweight0[qvel : qvel + 6].copy(),
            )
        return handles


def activate_object(
    model: mujoco.MjModel,
    objects: dict[str, ObjectHandles],
    active: str,
    mass_kg: float,
    inertia: np.ndarray,
) -> None:
    """Make ``active`` the free body's object, of mass ``mass_kg`` and diagonal inertia
    ``inertia`` (kg m^2, (3,)), at the free body's origin; park the others with zero mass."""
    for name, h in objects.items():
        on = name == active
        model.body_pos[h.body] = 0.0 if on else h.park_pos
        model.body_mass[h.body] = mass_kg if on else 0.0
        model.body_inertia[h.body] = inertia if on else 0.0
    h = objects[active]
    model.body_invweight0[h.tree_bodies] = h.tree_invweight0
    model.body_subtreemass[h.tree_bodies] = h.tree_subtreemass
    model.dof_invweight0[h.qvel : h.qvel + 6] = h.dof_invweight0


def _primitive_inertia(kind: int, size: np.ndarray, mass: float) -> np.ndarray:
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        a, b, c = 2.0 * size
        return mass / 12.0 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        r, h = size[0], 2.0 * size[1]
        side = mass * (3.0 * r * r + h * h) / 12.0
        return np.array([side, side, 0.5 * mass * r * r])
    raise ValueError(f"no inertia formula for geom type {kind}")


def configure_objects(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    objects: dict[str, ObjectHandles],
    active: str,
    pos: np.ndarray,
    size_scale: float,
    mass_scale: float,
) -> None:
    """Activate one object at ``pos`` (m, world) held by the support; park the others.

    Parked objects ride 2 m above the active one, in its frame, with no mass, so they touch
    nothing, add nothing to the dynamics, and switching objects needs no recompilation. Every
    object keeps its collision filters: batched backends that share filters between worlds
    (MuJoCo Warp) can then give each world its own object. Size changes update the collision
    bounds and inertia too.
    """
    for h in objects.values():
        data.eq_active[h.weld] = int(h.name == active)
    h = objects[active]
    data.qpos[h.qpos : h.qpos + 3] = pos
    data.qpos[h.qpos + 3 : h.qpos + 7] = (1.0, 0.0, 0.0, 0.0)  # the object's body turns it
    data.qvel[h.qvel : h.qvel + 6] = 0.0
    kind = int(model.geom_type[h.geom])
    mass = h.base_mass * mass_scale
    if kind == mujoco.mjtGeom.mjGEOM_MESH:
        # A mesh cannot be rescaled at run time: mass only, inertia scaled with it.
        inertia = h.base_inertia * mass_scale
    else:
        size = h.base_size * size_scale
        model.geom_size[h.geom] = size
        n = 2 if kind == mujoco.mjtGeom.mjGEOM_CYLINDER else 3
        half = np.array([size[0], size[0], size[1]]) if n == 2 else size[:3]
        model.geom_aabb[h.geom, 3:] = half
        model.geom_rbound[h.geom] = float(np.linalg.norm(half))
        inertia = _primitive_inertia(kind, size, mass)
    activate_object(model, objects, active, mass, inertia)
    data.mocap_pos[0] = pos
    data.mocap_quat[0] = h.quat


def add_contact_sensors(spec: mujoco.MjSpec) -> None:
    """Add two MuJoCo contact sensors per object to a grasp scene spec (a ``scene_hook``).

    ``object_<name>_contacts_robot``: the object's contacts with the robot (the subtree of the
    first disk: every disk geom), ``found`` then the contact-frame ``force`` (normal first) of
    the first :data:`CONTACT_SENSOR_SLOTS` contacts in MuJoCo's contact order.
    ``object_<name>_contacts_any``: ``found`` over every partner. ``found`` counts all matches,
    beyond the slots. Sensors do not act on the physics; the batched grasp task reads them from
    ``sensordata``, which ``mujoco.batch`` returns for all worlds in one array, instead of each
    world's contact list.
    """
    found = 1 << int(mujoco.mjtConDataField.mjCONDATA_FOUND)
    force = 1 << int(mujoco.mjtConDataField.mjCONDATA_FORCE)
    for name in OBJECTS:
        for partner in ("robot", "any"):
            s = spec.add_sensor()
            s.name = nm.object_contact_sensor(name, partner)
            s.type = mujoco.mjtSensor.mjSENS_CONTACT
            s.objtype = mujoco.mjtObj.mjOBJ_GEOM
            s.objname = f"object_{name}_geom"
            if partner == "robot":
                s.reftype = mujoco.mjtObj.mjOBJ_XBODY  # a subtree
                s.refname = nm.disk(0)
                s.intprm[0], s.intprm[2] = found | force, CONTACT_SENSOR_SLOTS
            else:
                s.intprm[0], s.intprm[2] = found, 1
            s.intprm[1] = 0  # no reduction: contacts in MuJoCo's order


#: Distances beyond this (m) are not resolved by :func:`start_clearance_m`.
CLEARANCE_MAX_M = 0.05


def start_clearance_m(
    model: mujoco.MjModel, data: mujoco.MjData, disk_geoms: np.ndarray, geom: int
) -> float:
    """Smallest signed distance (m) between object geom ``geom`` and the arm's disk geoms
    ``disk_geoms``, from ``data``'s current geom poses; negative where they overlap, capped
    at :data:`CLEARANCE_MAX_M`.

    A start pose inside the arm is no grasp: MuJoCo pushes the two apart with the full
    contact stiffness, and the support held the object against a bent, loaded arm that threw
    it at release (docs/grasp-physics.md).
    """
    return min(
        mujoco.mj_geomDistance(model, data, int(g), geom, CLEARANCE_MAX_M, None) for g in disk_geoms
    )


def release_support(data: mujoco.MjData, objects: dict[str, ObjectHandles]) -> None:
    """Take the support away: open every clamp and move the posts out of the scene."""
    for h in objects.values():
        data.eq_active[h.weld] = 0
    data.mocap_pos[0] = [0.0, 0.0, _PARK_Z_M]


#: ``size_scale`` and ``mass_scale`` reset options: allowed ranges (multiples of nominal).
SIZE_SCALE_LIMITS = (0.1, 5.0)
MASS_SCALE_LIMITS = (0.01, 1000.0)


def world_half_extents(model: mujoco.MjModel, h: ObjectHandles) -> np.ndarray:
    """Half extents (m, shape (3,)) of the nominal object's bounding box along world x, y, z
    at its start orientation (the body-frame box rotated by the body's quaternion)."""
    kind_half = h.base_size[:3]
    if int(model.geom_type[h.geom]) == mujoco.mjtGeom.mjGEOM_CYLINDER:  # (radius, half length)
        kind_half = np.array([h.base_size[0], h.base_size[0], h.base_size[1]])
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, h.quat)
    return np.abs(rot.reshape(3, 3)) @ kind_half


def object_half_extents(model: mujoco.MjModel, h: ObjectHandles) -> np.ndarray:
    """Half extents of the object's bounding box in its body frame, m, shape (3,)."""
    return model.geom_aabb[h.geom, 3:].copy()


# Held = within this distance (m) of where the support let go, touching nothing but the robot.
# A distance, not a fall: a fall-only test counted an object that the squeezed arm flung
# upwards at release (5 m/s, 2 m high) as held, and PPO learned to throw objects.
HELD_MAX_DISPLACEMENT_M = 0.03
#: Contacts counted in the contact reward and observation (more saturate).
MAX_CONTACTS = 20
#: Values of the grasp task's ``observation`` argument.
OBSERVATIONS = ("full", "object")
#: Reward terms, in the order they are summed.
REWARD_TERMS = (
    "reach",
    "contact",
    "wrap",
    "drop",
    "motion",
    "held",
    "effort",
    "squeeze",
    "control",
)
# Scales of the dense terms: the gap (m) at which reach saturates, the wrap angle (rad) that
# counts as a full wrap, the object speed (m/s) at which motion saturates.
REACH_SCALE_M = 0.05
FULL_WRAP_RAD = math.pi
MOTION_SCALE_M_S = 0.1
# The robot-object normal force (N) at which the squeeze term saturates: below the 8.2 N mean
# with which the closed-loop scripted grasp holds the largest boxes at release, 0.35 N the
# mean of the learned grasps that lost them (docs/training.md); the box weighs about 0.4 N.
SQUEEZE_SCALE_N = 5.0
# A disk within this gap (m) of the object's box counts towards the wrap angle.
WRAP_GAP_M = 0.005


def grasp_layout(observation: str) -> ObservationLayout:
    """The grasp task's part of the observation (after the robot's, with ``"full"``)."""
    one_hot = field("object_type", 0.0, 1.0, len(OBJECTS))
    half = field("object_half_extents_m", 0.0, 0.2, 3)
    clock = (field("released", 0.0, 1.0, 1), field("episode_fraction", 0.0, 1.0, 1))
    if observation == "object":
        return ObservationLayout(
            (field("object_start_pos_world_m", -1.0, 1.0, 3), half, one_hot, *clock)
        )
    return ObservationLayout(
        (
            field("object_pos_world_m", -1.0, 1.0, 3),
            field("object_quat_world", -1.0, 1.0, 4),
            field("object_vel_world_m_s", -10.0, 10.0, 3),
            half,
            one_hot,
            field("contacts", 0.0, 1.0, 1),
            field("contact_force_n", 0.0, 1000.0, 1),
            field("arm_gap_m", 0.0, 1.0, 1),
            field("wrap_angle_rad", 0.0, 2.0 * math.pi, 1),
            *clock,
        )
    )


_ONE_HOT = np.eye(len(OBJECTS))


class GraspTask(Task):
    """The grasp task of K worlds (:class:`~secr_env.tasks.base.Task`): wrap the object, then
    hold it once the support is taken away.

    Args:
        model, idx, k, servo_range_rad, weights: as :class:`~secr_env.tasks.base.Task`.
        grasp_time_s, hold_time_s: the phases, s.
        observation: one of :data:`OBSERVATIONS`.
        choice: the object of every episode (a name of :data:`OBJECTS` or ``"random"``).
        randomize: randomise the object's pose, size and mass at reset.
        nominal: each object's nominal centre, m, world frame (``GRASP_DESIGNS``).
        size_range: (low, high) of the randomised size factor of the box, duster and cylinder
            (multiples of nominal, drawn uniformly; :data:`SIZE_RANGE` by default).
        objects: the objects' handles (:meth:`ObjectHandles.find_all` of ``model`` as
            compiled; found in ``model`` when None, which must then be unedited).
    """

    REWARD_TERMS = REWARD_TERMS
    WORLD_FIELDS = (
        *Task.WORLD_FIELDS,
        "active",
        "start_pos",
        "half_extents",
        "released",
        "held",
        "release_z",
        "release_pos",
    )
    SCENE_FIELDS = ("eq_active", "mocap_pos")
    # Each object's contact sensor addresses; None where the scene has no contact sensors.
    _sensor_robot: np.ndarray | None
    _sensor_any: np.ndarray | None

    def __init__(
        self,
        model: mujoco.MjModel,
        idx: RobotIndex,
        k: int,
        servo_range_rad: np.ndarray,
        weights: dict[str, float],
        grasp_time_s: float,
        hold_time_s: float,
        observation: str,
        choice: str,
        randomize: bool,
        nominal: dict[str, tuple[float, float, float]],
        size_range: tuple[float, float] = SIZE_RANGE,
        objects: dict[str, ObjectHandles] | None = None,
    ) -> None:
        self.size_range = (float(size_range[0]), float(size_range[1]))
        self.grasp_time_s = float(grasp_time_s)
        self.episode_s = float(grasp_time_s + hold_time_s)
        self.observation_mode = observation
        self.choice, self.randomize, self.nominal = choice, bool(randomize), dict(nominal)
        super().__init__(
            model, idx, k, servo_range_rad, weights, robot_observation=observation == "full"
        )
        del self._config["robot_observation"]  # follows from ``observation``
        self._config.update(
            grasp_time_s=grasp_time_s,
            hold_time_s=hold_time_s,
            observation=observation,
            choice=choice,
            randomize=randomize,
            nominal=nominal,
            size_range=self.size_range,
        )
        # The handles hold the objects' compile-time sizes, masses and parking places; a task
        # made later (batched) shares them, since resets have edited the model since.
        self.objects = objects if objects is not None else ObjectHandles.find_all(model)
        self._config["objects"] = self.objects
        handles = [self.objects[n] for n in OBJECTS]
        self._obj_body = np.array([h.body for h in handles])
        self._obj_geom = np.array([h.geom for h in handles])
        # qvel addresses of each object's linear velocity, (4, 3)
        self._obj_qvel3 = np.array([h.qvel for h in handles])[:, None] + np.arange(3)
        self._disk_body = idx.disk_body
        self._disk_radius = model.geom_size[model.body_geomadr[idx.disk_body], 0].copy()
        self._max_tension = idx.params.max_tendon_tension_n()
        self._robot_geoms = np.zeros(model.ngeom, dtype=bool)
        self._disk_geoms = model.body_geomadr[idx.disk_body]
        self._robot_geoms[self._disk_geoms] = True
        self._object_geoms = np.zeros(model.ngeom, dtype=bool)
        self._object_geoms[self._obj_geom] = True

        def sensor_adr(partner: str) -> np.ndarray:
            names = [nm.object_contact_sensor(n, partner) for n in OBJECTS]
            return np.array([model.sensor_adr[model.sensor(name).id] for name in names])

        try:  # contact sensors, where the scene has them (add_contact_sensors)
            self._sensor_robot, self._sensor_any = sensor_adr("robot"), sensor_adr("any")
        except KeyError:
            self._sensor_robot = self._sensor_any = None
        self._names = np.array(OBJECTS, dtype=object)
        k = self.k
        self.active = np.zeros(k, dtype=int)
        self.start_pos = np.zeros((k, 3))
        self.half_extents = np.zeros((k, 3))
        self.released = np.zeros(k, dtype=bool)
        self.held = np.ones(k, dtype=bool)
        self.release_z = np.zeros(k)
        self.release_pos = np.zeros((k, 3))

    def _task_layout(self) -> ObservationLayout:
        return grasp_layout(self.observation_mode)

    # --- reset -----------------------------------------------------------------------------
    RESET_OPTIONS = ("object", "object_offset_m", "size_scale", "mass_scale")

    def check_reset_options(self, options: dict[str, Any] | None) -> None:
        """As :meth:`Task.check_reset_options`; also the values: ``object`` one of
        :data:`OBJECTS`, ``object_offset_m`` three finite numbers of at most 0.05 m,
        ``size_scale`` in :data:`SIZE_SCALE_LIMITS`, ``mass_scale`` in
        :data:`MASS_SCALE_LIMITS`; a ``size_scale`` other than 1 needs an episode object other
        than the mouse (a mesh keeps its size), so not the ``"random"`` choice without an
        ``object`` option."""
        super().check_reset_options(options)
        options = options or {}
        if "object" in options and options["object"] not in OBJECTS:
            raise ValueError(
                f"invalid reset option object={options['object']!r}: allowed one of {list(OBJECTS)}"
            )
        for key, (lo, hi) in (("size_scale", SIZE_SCALE_LIMITS), ("mass_scale", MASS_SCALE_LIMITS)):
            if key in options:
                v = options[key]
                if isinstance(v, bool) or not isinstance(v, int | float) or not lo <= v <= hi:
                    raise ValueError(
                        f"invalid reset option {key}={v!r}: allowed a number in [{lo}, {hi}]"
                    )
        if options.get("size_scale", 1.0) != 1.0:
            # the mouse is a mesh and keeps its size: refuse at once what would otherwise fail
            # at the first mouse episode of a random-object run
            episode_object = options.get("object", self.choice)
            if episode_object in ("mouse", "random"):
                raise ValueError(
                    f"invalid reset option size_scale={options['size_scale']!r} with object "
                    f"{episode_object!r}: the mouse is a mesh and keeps its size (allowed 1); "
                    "give another object (the reset option object, or the env's object=...)"
                )
        if "object_offset_m" in options:
            off = np.asarray(options["object_offset_m"], dtype=float)
            if off.shape != (3,) or not np.all(np.isfinite(off)) or np.abs(off).max() > 0.05:
                raise ValueError(
                    f"invalid reset option object_offset_m={options['object_offset_m']!r}: "
                    "allowed three finite numbers in [-0.05, 0.05] m (x, y, z, world frame)"
                )

    def reset_world(
        self,
        i: int,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        rng: np.random.Generator,
        options: dict[str, Any] | None = None,
    ) -> None:
        """Draw world ``i``'s object, its pose, size and mass from ``rng``, and set it up in
        the world's ``model`` and ``data``.

        ``options``: ``object`` (this episode's object instead of the task's choice),
        ``object_offset_m`` (x, y, z in m, world frame: added to the object's nominal pose
        before the randomisation), ``size_scale`` and ``mass_scale`` (this episode's size and
        mass as multiples of the nominal ones, instead of the randomised draws; the position
        noise still applies). A ``size_scale`` other than 1 also moves the nominal pose by
        ``(s - 1)`` half extents away from the arm (+x) and down (-z), so that the object's
        face towards the arm and its top stay where the nominal object has them (a size study
        then varies the size, not the arm's reach). The mouse is a mesh: its ``size_scale``
        must be 1 (ValueError).

        Raises:
            ValueError: the object would start inside the arm's straight rest pose (an offset
                or a size that puts it there; the designs of ``GRASP_DESIGNS`` start clear of
                it under every randomised draw).
        """
        super().reset_world(i, model, data, rng, options)
        options = options or {}
        choice = options.get("object", self.choice)
        active = OBJECTS[int(rng.integers(len(OBJECTS)))] if choice == "random" else choice
        pos = np.array(self.nominal[active]) + np.asarray(
            options.get("object_offset_m", (0.0, 0.0, 0.0)), dtype=float
        )
        size_scale = mass_scale = 1.0
        if self.randomize:
            pos = pos + rng.uniform(-1.0, 1.0, 3) * POS_NOISE_M
            size_scale = float(rng.uniform(*self.size_range))
            mass_scale = float(rng.uniform(*MASS_RANGE))
        if "size_scale" in options:
            size_scale = float(options["size_scale"])
            if active == "mouse" and size_scale != 1.0:
                raise ValueError(
                    "invalid reset option size_scale for the mouse: a mesh keeps its size "
                    "(allowed 1)"
                )
            half = world_half_extents(model, self.objects[active])
            pos = pos + (size_scale - 1.0) * np.array([half[0], 0.0, -half[2]])
        if "mass_scale" in options:
            mass_scale = float(options["mass_scale"])
        configure_objects(model, data, self.objects, active, pos, size_scale, mass_scale)
        clearance = self.clearance_m(model, data, active)
        if clearance < 0.0:
            given = {k: options[k] for k in ("object_offset_m", "size_scale") if k in options}
            raise ValueError(
                f"invalid start pose{f' (reset options {given})' if given else ''}: the "
                f"{active} at {np.round(pos, 4).tolist()} m starts {-clearance * 1e3:.1f} mm "
                "inside the arm's straight rest pose; allowed: poses that leave it clear of "
                "the arm"
            )
        self.active[i] = OBJECTS.index(active)
        self.start_pos[i] = pos
        self.half_extents[i] = object_half_extents(model, self.objects[active])
        self.released[i] = False
        self.held[i] = True
        self.release_z[i] = pos[2]
        self.release_pos[i] = pos

    def clearance_m(self, model: mujoco.MjModel, data: mujoco.MjData, active: str) -> float:
        """Clearance (m, :func:`start_clearance_m`) between object ``active``, as
        :func:`configure_objects` placed it, and the arm in ``data``'s joint positions (the
        straight rest pose at reset); runs MuJoCo's kinematics on ``data`` first."""
        mujoco.mj_kinematics(model, data)
        return start_clearance_m(model, data, self._disk_geoms, self.objects[active].geom)

    def worst_start_clearance_m(self, model: mujoco.MjModel) -> dict[str, float]:
        """Each object's smallest clearance (m, :func:`start_clearance_m`) to the straight rest
        arm over the randomisation's worst corners: :data:`POS_NOISE_M` towards the arm and
        either way in y and z, at the largest size of ``size_range`` (the mouse keeps its
        size). Works on a copy of ``model`` (``model`` is left as it is)."""
        model = copy.copy(model)
        data = mujoco.MjData(model)  # qpos0: the straight rest pose
        worst: dict[str, float] = {}
        for name in OBJECTS:
            scale = 1.0 if name == "mouse" else self.size_range[1]
            clear = math.inf
            for dy, dz in ((-1, -1), (-1, 1), (1, -1), (1, 1)):
                pos = np.array(self.nominal[name]) + POS_NOISE_M * [-1, dy, dz]
                configure_objects(model, data, self.objects, name, pos, scale, 1.0)
                clear = min(clear, self.clearance_m(model, data, name))
            worst[name] = clear
        return worst

    # --- release -----------------------------------------------------------------------------
    def scene_changes(self, ids: np.ndarray, time: np.ndarray) -> np.ndarray:
        """Of worlds ``ids``, those whose support is taken away after this step."""
        due = ~self.released[ids] & (time[ids] >= self.grasp_time_s - 1e-9)
        return ids[due]

    def apply_scene_change(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        release_support(data, self.objects)

    def _scene_changed(self, changed: np.ndarray, s: BatchState) -> None:
        if changed.size:
            body = self._obj_body[self.active[changed]]
            self.released[changed] = True
            self.release_z[changed] = s.xpos[changed, body, 2]
            self.release_pos[changed] = s.xpos[changed, body]

    # --- terms, observation, info ----------------------------------------------------------
    def _measure(self, ids: np.ndarray, s: BatchState) -> dict[str, Any]:
        active = self.active[ids]
        body = self._obj_body[active]
        pos = s.xpos[ids, body]
        n, force, other = self._contacts(ids, s)
        released = self.released[ids]
        moved = distance_m(pos, self.release_pos[ids])
        if not released.all():
            moved = np.where(released, moved, 0.0)
        gap, wrap = self._arm_geometry(ids, s, pos, s.xmat[ids, body])
        return {
            "active": active,
            "body": body,
            "released": released,
            "pos": pos,
            "vel": s.qvel[ids[:, None], self._obj_qvel3[active]],
            "n": n,
            "force": force,
            "other": other,
            "moved": moved,
            "gap": gap,
            "wrap": wrap,
        }

    def _arm_geometry(
        self, ids: np.ndarray, s: BatchState, pos: np.ndarray, xmat: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Per world: the gap (m) between the arm and the object, and the wrap angle (rad).

        The gap is the smallest distance from a disk's rim (its centre less its radius) to the
        object's bounding box, 0 when touching. The wrap angle is the angle, about the object's
        centre in the bending plane (world x-z), that the disks within :data:`WRAP_GAP_M` of
        the box span: 0 for one touching disk, pi when the arm cups half the object.
        """
        # (n, N, 3), a fresh array; every step below works in place in it (the same
        # arithmetic as out-of-place, without the temporaries: each costs microseconds here)
        rel = s.xpos[ids[:, None], self._disk_body]
        rel -= pos[:, None, :]
        # in the object's frame: R^T (c - p) per disk, R the body's row-major xmat
        local = rel @ xmat.reshape(-1, 3, 3)
        np.abs(local, out=local)
        local -= self.half_extents[ids][:, None, :]
        np.maximum(local, 0.0, out=local)  # how far outside the box, per axis
        local *= local
        rim = np.sqrt(sum3(local))
        rim -= self._disk_radius
        gap = np.maximum(rim.min(axis=1), 0.0)
        near = rim <= WRAP_GAP_M
        if not near.any():
            return gap, np.zeros(len(ids))
        angle = np.arctan2(rel[..., 2], rel[..., 0])  # (n, N), in the x-z plane
        # Angles relative to the base disk's, unwrapped along the arm (its disks are a chain,
        # so consecutive near disks are less than pi apart).
        steps = angle[:, 1:] - angle[:, :-1]
        steps += math.pi
        steps %= 2.0 * math.pi
        steps -= math.pi
        along = np.zeros(angle.shape)
        np.cumsum(steps, axis=1, out=along[:, 1:])
        lo = np.where(near, along, np.inf).min(axis=1)
        hi = np.where(near, along, -np.inf).max(axis=1)
        # a world with no near disk has hi - lo = -inf: its wrap is 0
        wrap = np.maximum(hi - lo, 0.0)
        return gap, np.minimum(wrap, 2.0 * math.pi, out=wrap)

    def _terms(
        self, ids: np.ndarray, s: BatchState, m: dict[str, Any], unstable: np.ndarray
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
        w = self.weights
        released = m["released"]
        moved, other = m["moved"], m["other"]
        # Touching nothing else and staying put: over the hold phase a free fall would drop
        # metres, so the robot carries it (a momentary gap in the contact list is no loss).
        held = released & ~other & (moved < HELD_MAX_DISPLACEMENT_M)
        lost = released & (other | (moved >= HELD_MAX_DISPLACEMENT_M))
        dropped = released & ~held & ~unstable
        if dropped.any():
            self.held[ids[dropped]] = False
        vel = m["vel"]
        speed = np.sqrt(sum3(vel * vel))
        tension = m["tension"]
        terms = {
            "reach": -w["reach"] * np.minimum(m["gap"] / REACH_SCALE_M, 1.0),
            "contact": w["contact"] * np.minimum(m["n"], MAX_CONTACTS) / MAX_CONTACTS,
            "wrap": w["wrap"] * np.minimum(m["wrap"] / FULL_WRAP_RAD, 1.0),
            "drop": -w["drop"] * moved / HELD_MAX_DISPLACEMENT_M,
            "motion": -w["motion"] * np.minimum(speed / MOTION_SCALE_M_S, 1.0),
            "held": w["held"] * held.astype(float),
            "effort": -w["effort"] * sum3(tension) / (3.0 * self._max_tension),
            # before the release only: a firm wrap when the support goes
            "squeeze": w["squeeze"]
            * np.where(released, 0.0, np.minimum(m["force"] / SQUEEZE_SCALE_N, 1.0)),
        }
        return terms, released & self.held[ids], lost

    def _task_info(self, ids: np.ndarray, s: BatchState, m: dict[str, Any]) -> dict[str, Any]:
        released = m["released"]
        z = m["pos"][:, 2]
        return {
            "object": self._names[m["active"]],
            "object_pos": m["pos"],
            "released": released,
            "contacts": m["n"],
            "contact_force": m["force"],
            "object_drop": np.where(released, np.maximum(0.0, self.release_z[ids] - z), 0.0),
            "object_displacement": m["moved"],
            "arm_gap": m["gap"],
            "wrap_angle": m["wrap"],
        }

    def _task_obs(self, ids: np.ndarray, s: BatchState, m: dict[str, Any]) -> list[np.ndarray]:
        active = m["active"]
        one_hot = _ONE_HOT[active]
        frac = np.minimum(s.time[ids] / self.episode_s, 1.0)
        released = m["released"].astype(float)
        if self.observation_mode == "object":
            return [self.start_pos[ids], self.half_extents[ids], one_hot, released, frac]
        return [
            m["pos"],
            s.xquat[ids, m["body"]],
            m["vel"],
            self.half_extents[ids],
            one_hot,
            np.minimum(m["n"], MAX_CONTACTS) / MAX_CONTACTS,
            m["force"],
            m["gap"],
            m["wrap"],
            released,
            frac,
        ]

    def sensor_overflow(self, ids: np.ndarray, s: BatchState) -> bool:
        """Whether the contacts of worlds ``ids`` must be read from the contact lists: a world
        has more robot contacts than its sensor's force slots, or the scene of a state without
        contact lists has no contact sensors."""
        if s.sensordata is None:
            return False  # the state carries the contact lists
        if self._sensor_robot is None:
            return True
        found = s.sensordata[ids, self._sensor_robot[self.active[ids]]]
        return bool(np.any(found > CONTACT_SENSOR_SLOTS))

    def _contacts(
        self, ids: np.ndarray, s: BatchState
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per world of ``ids``: robot-object contacts (int), their total normal force (N) and
        whether the object touches anything else."""
        if s.sensordata is not None and self._sensor_robot is not None:
            return self._sensor_contacts(ids, s)  # the resident cpu batch: no contact lists
        k = len(s.time)
        cw = s.contact_world
        g = s.contact_geom
        obj = self._obj_geom[self.active[cw]]
        first = g[:, 0] == obj
        touching = first | (g[:, 1] == obj)
        partner = np.where(first, g[:, 1], g[:, 0])
        robot = touching & self._robot_geoms[partner]
        rw = cw[robot]
        # bincount adds in contact order, one world or K.
        n = np.bincount(rw, minlength=k)[ids]
        force = np.bincount(rw, weights=np.abs(s.contact_normal_force[robot]), minlength=k)
        force = force.astype(np.float64, copy=False)[ids]  # bincount of nothing gives int64
        # Anything else an object geom touches, a parked one's contacts included (a parked
        # object rides on the active one: it can touch something only if that one tumbled).
        any_object = self._object_geoms[g[:, 0]] | self._object_geoms[g[:, 1]]
        other = np.bincount(cw[any_object & ~robot], minlength=k)[ids] > 0
        return n, force, other

    def _sensor_contacts(
        self, ids: np.ndarray, s: BatchState
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`_contacts` from the contact sensors (same values: the slots hold the robot
        contacts in contact order, and their normal forces are added in that order)."""
        sd = s.sensordata
        assert sd is not None and self._sensor_robot is not None and self._sensor_any is not None
        active = self.active[ids]
        adr = self._sensor_robot[active]
        # single entries of the worlds' rows (a copy of the rows would be 4 kB per world)
        n = sd[ids, adr].astype(np.int64)
        force = np.zeros(len(ids))
        for j in range(min(int(n.max(initial=0)), CONTACT_SENSOR_SLOTS)):
            # slot j: found, then the force in the contact frame (normal first)
            force = force + np.where(j < n, np.abs(sd[ids, adr + 4 * j + 1]), 0.0)
        # every object's contacts with anything (the parked ones touch nothing unless the
        # active one tumbled), beyond the active one's with the robot
        found = row_sums(sd[ids[:, None], self._sensor_any]).astype(np.int64)
        other = found > n
        return n, force, other
