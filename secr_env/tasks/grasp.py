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

from dataclasses import dataclass

import mujoco
import numpy as np

from secr_env.model import names as nm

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


#: The scripted grasp of every robot family and object, in one table: nominal pose and bending
#: level, chosen by grid searches over pose and level with the scripted grasp (seeds 1000+,
#: docs/grasp-physics.md). The SECR cups the object with a partial curl; the CCECR closes its
#: arc around it.
GRASP_DESIGNS: dict[str, dict[str, GraspDesign]] = {
    "secr": {
        "box": GraspDesign((0.060, 0.0, 0.405), 0.2),
        "mouse": GraspDesign((0.060, 0.0, 0.410), 0.2),
        "duster": GraspDesign((0.060, 0.0, 0.390), 0.2),
        "cylinder": GraspDesign((0.065, 0.0, 0.400), 0.3),
    },
    "ccecr": {
        "box": GraspDesign((0.040, 0.0, 0.430), 0.7),
        "mouse": GraspDesign((0.050, 0.0, 0.440), 0.6),
        "duster": GraspDesign((0.040, 0.0, 0.440), 1.0),
        "cylinder": GraspDesign((0.045, 0.0, 0.440), 1.0),
    },
}


def robot_family(k: float) -> str:
    """``"secr"`` for a log-spiral robot (k < 1), ``"ccecr"`` for constant curvature."""
    return "secr" if k < 1.0 else "ccecr"


#: Contacts whose forces an object's robot contact sensor reports (its ``num``).
CONTACT_SENSOR_SLOTS = 32


@dataclass(frozen=True)
class ObjectHandles:
    """Ids of one object in a compiled grasp scene."""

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

    @classmethod
    def find(cls, model: mujoco.MjModel, name: str) -> ObjectHandles:
        body = model.body(f"object_{name}").id
        geom = model.geom(f"object_{name}_geom").id
        joint = model.joint(f"object_{name}_free").id
        return cls(
            name=name,
            body=body,
            geom=geom,
            qpos=int(model.jnt_qposadr[joint]),
            qvel=int(model.jnt_dofadr[joint]),
            weld=model.equality(f"support_hold_{name}").id,
            base_size=model.geom_size[geom].copy(),
            base_mass=float(model.body_mass[body]),
            base_inertia=model.body_inertia[body].copy(),
            park_pos=model.body_pos[body].copy(),
            quat=model.body_quat[body].copy(),
        )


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

    Parked objects float in place (gravity compensation) 1 m from the arm and clear of the
    floor, so they touch nothing, and switching objects needs no recompilation. Every object
    keeps its collision filters: batched backends that share filters between worlds (MuJoCo
    Warp) can then give each world its own object. Size changes update the collision bounds
    and inertia too.
    """
    for name, h in objects.items():
        on = name == active
        model.body_gravcomp[h.body] = 0.0 if on else 1.0
        data.eq_active[h.weld] = int(on)
        adr = h.qpos
        data.qpos[adr : adr + 3] = pos if on else h.park_pos
        data.qpos[adr + 3 : adr + 7] = h.quat
        data.qvel[h.qvel : h.qvel + 6] = 0.0
    h = objects[active]
    kind = int(model.geom_type[h.geom])
    mass = h.base_mass * mass_scale
    if kind == mujoco.mjtGeom.mjGEOM_MESH:
        # A mesh cannot be rescaled at run time: mass only, inertia scaled with it.
        model.body_mass[h.body] = mass
        model.body_inertia[h.body] = h.base_inertia * mass_scale
    else:
        size = h.base_size * size_scale
        model.geom_size[h.geom] = size
        n = 2 if kind == mujoco.mjtGeom.mjGEOM_CYLINDER else 3
        half = np.array([size[0], size[0], size[1]]) if n == 2 else size[:3]
        model.geom_aabb[h.geom, 3:] = half
        model.geom_rbound[h.geom] = float(np.linalg.norm(half))
        model.body_mass[h.body] = mass
        model.body_inertia[h.body] = _primitive_inertia(kind, size, mass)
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


def release_support(data: mujoco.MjData, objects: dict[str, ObjectHandles]) -> None:
    """Take the support away: open every clamp and move the posts out of the scene."""
    for h in objects.values():
        data.eq_active[h.weld] = 0
    data.mocap_pos[0] = [0.0, 0.0, _PARK_Z_M]


def distance_m(a: np.ndarray, b: np.ndarray) -> np.ndarray | float:
    """Euclidean distance (m) between points ``a`` and ``b``, shapes (..., 3).

    One formula for one world and for a batch (``np.linalg.norm`` of a single vector goes
    through BLAS ``dot``, whose rounding can differ from a row-wise sum), so that the batched
    grasp task gives the single environment's bits.
    """
    d = np.asarray(a, dtype=float) - b
    return np.sqrt(np.sum(d * d, axis=-1))


def object_half_extents(model: mujoco.MjModel, h: ObjectHandles) -> np.ndarray:
    """Half extents of the object's bounding box in its body frame, m, shape (3,)."""
    return model.geom_aabb[h.geom, 3:].copy()
