"""MJCF generator: :class:`RobotParams` -> ``mujoco.MjSpec`` of a rolling-disk robot.

Design (why it is built this way):

* **Rolling joint = two coupled hinges.** Disk ``j + 1`` rolling without slip on disk ``j`` is
  reproduced exactly by a hinge at the centre of disk ``j`` (angle ``alpha``, turning the line of
  centres) and a hinge at the centre of disk ``j + 1`` (angle ``beta``), coupled by a joint
  equality ``beta = (r_j / r_{j+1}) alpha``: the contact point travels the same arc on both
  circles. A single hinge at the contact point would shrink the centre distance and get the tendon
  moment arm wrong (by a few per cent at 10 deg per joint). The total rolling angle is
  ``alpha + beta``.
* **Two rolling axes.** The paper's perpendicular notch patterns let each joint roll about x and
  about y. The hinges are ordered x, y at disk ``j`` and y, x at disk ``j + 1``: with this
  palindromic order a k = 1 chain bends in any plane exactly (no twist); for k < 1 a bend out of
  the notch planes carries the small twist of a Cardan joint (measured in ``docs/validation.md``).
* **Contraction** is an axial slide along the line of centres with a spring (the notch bridges)
  and a stiff hard stop at ``contraction_ratio`` of the centre distance.
* **Stiffness of one joint is split between its two hinges** in proportion to their share of the
  rotation (``K_a = K theta / alpha``, ``K_b = K theta / beta``), so the elastic energy is
  ``K theta^2 / 2`` and the rolling equality carries almost no static load.
* **Servos** are position loops on the tendon length: control = servo angle (rad), tendon pull =
  pulley radius x angle, force limited to [0, stall torque] (a tendon can only pull, and a slack
  tendon carries no force). The actuator's gear is ``-1 / pulley_radius``, so its scalar force is
  the servo shaft torque in N.m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import mujoco
import numpy as np

from secr_env.model import analytic
from secr_env.model import names as nm
from secr_env.model.params import RobotParams

# Intermediate rolling bodies: small against the disks so they do not change the dynamics,
# non-zero so the mass matrix stays well conditioned.
_ROLL_BODY_MASS_FRACTION = 1e-3
# Hinge armature: at least 1e-5 kg m^2. MuJoCo's soft constraints are mass-normalised, so the
# 6 mm tip disk (1e-8 kg m^2) let a 70 N tendon push its rolling equality and notch limit apart
# by up to 1 rad under random servo commands; with the floor the violation stays below 0.01 rad.
# The added inertia slows the tip's free oscillation only (it does not change any equilibrium).
_HINGE_ARMATURE_FRACTION = 0.5
_HINGE_ARMATURE_MIN_KG_M2 = 1e-5
_SLIDE_ARMATURE_FRACTION = 0.05
_SLIDE_ARMATURE_MIN_KG = 1e-3
# Pure rolling must hold tightly: the equality is what makes the spiral exact.
_ROLLING_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
# Notch closure (rolling limit). A nearly hard limit (impedance 0.99-0.999, time constant
# 2 dt) chattered against the stiff servo once the notches closed: 2.7 mm of endless tip
# oscillation at full command, no quasi-static state. Impedance 0.95-0.99 with a 5 dt time
# constant settles completely (0.000 mm) and overshoots the notch by < 1 deg.
_LIMIT_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
_LIMIT_TIMECONST_STEPS = 5.0
# The contraction hard stop stays nearly hard: with the notch-limit softness the two
# contraction tendons overran the SECR's small tip stops by 3x their travel.
_STOP_SOLIMP = (0.99, 0.999, 0.0005, 0.5, 2.0)

TPU_RGBA = (0.93, 0.55, 0.18, 1.0)
TENDON_RGBA = {
    "bend": (0.85, 0.1, 0.1, 1.0),
    "contract_a": (0.1, 0.3, 0.9, 1.0),
    "contract_b": (0.1, 0.6, 0.9, 1.0),
}


@dataclass(frozen=True)
class JointProperties:
    """Per-joint mechanical properties derived from the parameters (SI units)."""

    bend_stiffness_nm_rad: np.ndarray
    """Rolling stiffness of each joint about either axis (torque per total rolling angle)."""
    axial_stiffness_n_m: np.ndarray
    """Contraction spring stiffness of each joint, N/m."""
    max_contraction_m: np.ndarray
    radius_ratio: np.ndarray
    """r_j / r_{j+1} of each joint (rolling coupling ratio)."""


@dataclass(frozen=True)
class ServoProperties:
    """Derived servo settings, one entry per tendon in :data:`names.TENDONS` order."""

    range_rad: tuple[float, float, float]
    rest_length_m: tuple[float, float, float]
    max_tension_n: float


def _disk_mass_inertia(p: RobotParams, n: int) -> tuple[float, np.ndarray]:
    a = p.outer_radii_m()[n]
    b = p.lumen_radii_m()[n]
    h = 2.0 * p.rolling_radii_m()[n]
    mass = p.density_kg_m3 * p.solid_fraction * math.pi * (a * a - b * b) * h
    ixx = mass * (3.0 * (a * a + b * b) + h * h) / 12.0
    izz = mass * (a * a + b * b) / 2.0
    return mass, np.array([ixx, ixx, izz])


def joint_properties(p: RobotParams) -> JointProperties:
    """Stiffness and limits of every joint from the material and notch geometry."""
    r = np.array(p.rolling_radii_m())
    a = np.array(p.outer_radii_m())
    lum = np.array(p.lumen_radii_m())
    nj = p.n_joints
    # Bridges take the size of the smaller disk of the joint.
    rs, width = r[1:], 2.0 * (a[1:] - lum[1:])
    t = p.bridge_thickness_ratio * rs
    # The general taper rounds differently from ratio * rs: the default keeps its own bits.
    if p.bridge_thickness_exponent != 1.0:
        t = p.bridge_thickness_ratio * rs[0] * (rs / rs[0]) ** p.bridge_thickness_exponent
    length = p.bridge_length_ratio * rs
    second_moment = width * t**3 / 12.0
    k_bend = p.youngs_modulus_pa * second_moment / length
    k_axial = 2.0 * 12.0 * p.youngs_modulus_pa * second_moment / length**3
    if p.stiffness_law == "uniform":
        # Stiffness proportional to the tendon moment arm (~ k**j) makes a uniform tension bend
        # every joint by the same angle; axial stiffness ~ k**-j makes its strain uniform too.
        j = np.arange(nj)
        k_bend = k_bend[0] * p.k**j
        k_axial = k_axial[0] * p.k ** (-j.astype(float))
    return JointProperties(
        bend_stiffness_nm_rad=k_bend,
        axial_stiffness_n_m=k_axial,
        max_contraction_m=np.array(p.max_contraction_m()),
        radius_ratio=r[:-1] / r[1:],
    )


def tendon_azimuths(p: RobotParams) -> dict[str, float]:
    """Azimuth of each tendon about the tube axis, rad (from the x notch plane)."""
    b = p.bend_tendon_azimuth_rad
    return {"bend": b, "contract_a": b + math.pi / 2, "contract_b": b - math.pi / 2}


def tendon_disks(p: RobotParams) -> dict[str, range]:
    """Disks each tendon is routed through (it is anchored at the last one)."""
    end = p.contraction_end_disk()
    return {"bend": range(p.n_disks), "contract_a": range(end + 1), "contract_b": range(end + 1)}


def servo_properties(p: RobotParams) -> ServoProperties:
    """Servo travel and rest tendon lengths (analytic, straight chain)."""
    r = np.array(p.rolling_radii_m())
    e = np.array(p.tendon_offsets_m())
    disks = tendon_disks(p)
    rest = []
    for tendon, az in tendon_azimuths(p).items():
        last = disks[tendon][-1]
        rest.append(analytic.tendon_length(r, e, 0.0, azimuth=az, plane_azimuth=az, last=last))
    jp = joint_properties(p)
    # Derived travel = geometric pull that closes the notches + the series stretch of the tendon
    # and servo loop under the tension that closing them needs, with a margin.
    bend_range = p.bend_servo_range_rad
    if bend_range == 0.0:
        pull = -analytic.tendon_length_change(r, e, p.notch_angle_rad)
        tension = np.max(jp.bend_stiffness_nm_rad * p.notch_angle_rad / e[1:])
        bend_range = 1.05 * (pull + tension / p.tendon_stiffness_n_m) / p.pulley_radius_m
    con_range = p.contraction_servo_range_rad
    if con_range == 0.0:
        end = p.contraction_end_disk()
        travel = float(np.sum(jp.max_contraction_m[:end]))
        # Two tendons share the spring force of the stiffest contracted joint.
        tension = 0.5 * float(np.max((jp.axial_stiffness_n_m * jp.max_contraction_m)[:end]))
        con_range = 1.1 * (travel + tension / p.tendon_stiffness_n_m) / p.pulley_radius_m
    return ServoProperties(
        range_rad=(bend_range, con_range, con_range),
        rest_length_m=(rest[0], rest[1], rest[2]),
        max_tension_n=p.max_tendon_tension_n(),
    )


def servo_poles(p: RobotParams) -> tuple[tuple[float, float], tuple[float, float]]:
    """The servo's two poles as ``((tau1, w1), (tau2, w2))``: time constants (s) and weights.

    The horn angle follows the set-point ``u`` through two cascaded first-order lags,
    ``H(s) = 1 / ((1 + tau1 s)(1 + tau2 s))``. By partial fractions this equals
    ``w1 / (1 + tau1 s) + w2 / (1 + tau2 s)`` with ``w1 = tau1 / (tau1 - tau2)`` and
    ``w2 = -tau2 / (tau1 - tau2)``: two MuJoCo ``filterexact`` actuators on the same tendon,
    fed the same ``ctrl``, whose gains are ``kp w1`` and ``kp w2``. MuJoCo integrates both
    exactly at the physics rate, in C MuJoCo, ``mujoco.batch`` and MuJoCo Warp alike; since
    ``w1 / tau1 + w2 / tau2 = 0`` a set-point step moves the horn continuously in angle and
    in velocity. ``tau2 = 0`` gives one lag (``w2 = 0``); ``tau1 = 0`` an ideal servo.
    """
    tau1, tau2 = p.servo_time_constant_s, p.servo_motor_time_constant_s
    if tau2 == 0.0:
        return (tau1, 1.0), (0.0, 0.0)
    return (tau1, tau1 / (tau1 - tau2)), (tau2, -tau2 / (tau1 - tau2))


def _add_servo_actuator(
    spec: mujoco.MjSpec,
    name: str,
    tendon: str,
    pole: tuple[float, float],
    p: RobotParams,
    range_rad: float,
) -> mujoco.MjsActuator:
    """One pole of a servo: a ``filterexact`` lag of ``ctrl`` (servo angle, rad) with gain
    ``kp x weight`` on ``tendon``; force in servo N.m (gear -1 / pulley radius)."""
    tau, weight = pole
    act = spec.add_actuator(name=name, target=tendon)
    act.trntype = mujoco.mjtTrn.mjTRN_TENDON
    act.gear[0] = -1.0 / p.pulley_radius_m
    if tau > 0.0:
        act.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
        act.dynprm[0] = tau
    act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    act.gainprm[0] = p.tendon_stiffness_n_m * p.pulley_radius_m**2 * weight
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.ctrlrange = [0.0, range_rad]
    return act


def servo_step_response(p: RobotParams, t_s: np.ndarray) -> np.ndarray:
    """Horn angle after a unit set-point step at t = 0, as a fraction of the step, at times
    ``t_s`` (s, any shape): ``1 - w1 exp(-t / tau1) - w2 exp(-t / tau2)``."""
    t = np.asarray(t_s, dtype=float)
    out = np.ones_like(t)
    for tau, w in servo_poles(p):
        if tau > 0.0:
            out -= w * np.exp(-t / tau)
    return out


# Floors well above MuJoCo's mjMINVAL (1e-15) and far below any preset's smallest body (the
# SECR's intermediate tip body: 1.1e-6 kg, 1e-11 kg m^2): light or tiny designs still compile.
_MIN_BODY_MASS_KG = 1e-9
_MIN_BODY_INERTIA_KG_M2 = 1e-14


def _set_inertial(body: mujoco.MjsBody, mass: float, inertia: np.ndarray) -> None:
    body.explicitinertial = True
    body.mass = max(mass, _MIN_BODY_MASS_KG)
    body.inertia = np.maximum(inertia, _MIN_BODY_INERTIA_KG_M2)
    body.ipos = [0.0, 0.0, 0.0]


def _add_hinge(
    body: mujoco.MjsBody,
    name: str,
    axis: tuple[float, float, float],
    stiffness: float,
    damping: float,
    limit: float,
    armature: float,
    solref: tuple[float, float],
) -> None:
    jnt = body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(axis))
    jnt.stiffness[0] = stiffness
    jnt.damping[0] = damping
    jnt.armature = armature
    jnt.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    jnt.range = [-limit, limit]
    jnt.solref_limit = list(solref)
    jnt.solimp_limit = list(_LIMIT_SOLIMP)


def add_robot(
    spec: mujoco.MjSpec,
    parent: mujoco.MjsBody,
    p: RobotParams,
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0),
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0),
) -> mujoco.MjsBody:
    """Add the robot (bodies, joints, equalities, tendons, servos, sensors) under ``parent``.

    The robot's frame ``robot_base`` sits at the base face of disk 0, z along the tube towards
    the tip. Returns the ``robot_base`` body.
    """
    jp = joint_properties(p)
    sp = servo_properties(p)
    radii = p.rolling_radii_m()
    outer = p.outer_radii_m()
    offsets = p.tendon_offsets_m()
    dist = p.center_distances_m()
    azimuths = tendon_azimuths(p)
    routed = tendon_disks(p)
    axes = ("x", "y") if p.rolling_axes == "two" else ("y",)
    axis_vec = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0)}
    solref = (2.0 * p.timestep_s, 1.0)
    limit_solref = (_LIMIT_TIMECONST_STEPS * p.timestep_s, 1.0)

    base = parent.add_body(name=nm.ROBOT_BASE, pos=list(pos), quat=list(quat))
    base.add_site(name=nm.BASE_SITE, size=[0.002, 0, 0], rgba=[0.2, 0.2, 0.2, 0.5])

    body = base
    parent_pos = [0.0, 0.0, radii[0]]
    for n in range(p.n_disks):
        if n == 0:
            disk = body.add_body(name=nm.disk(0), pos=parent_pos)
        else:
            j = n - 1
            roll = body.add_body(name=nm.roll_body(j))
            m_next, i_next = _disk_mass_inertia(p, n)
            _set_inertial(
                roll, _ROLL_BODY_MASS_FRACTION * m_next, _ROLL_BODY_MASS_FRACTION * i_next
            )
            k_theta = jp.bend_stiffness_nm_rad[j]
            rho = jp.radius_ratio[j]
            arm = max(_HINGE_ARMATURE_FRACTION * i_next[0], _HINGE_ARMATURE_MIN_KG_M2)
            lim_a = p.notch_angle_rad / (1.0 + rho)
            for ax in axes:
                ka = k_theta * (1.0 + rho)
                _add_hinge(
                    roll,
                    nm.roll_hinge(j, ax, "a"),
                    axis_vec[ax],
                    ka,
                    p.damping_time_s * ka,
                    lim_a,
                    arm,
                    limit_solref,
                )
            if p.contraction_joints:
                slide = roll.add_joint(
                    name=nm.contraction_slide(j),
                    type=mujoco.mjtJoint.mjJNT_SLIDE,
                    axis=[0.0, 0.0, 1.0],
                )
                slide.stiffness[0] = jp.axial_stiffness_n_m[j]
                slide.damping[0] = p.damping_time_s * jp.axial_stiffness_n_m[j]
                slide.armature = max(_SLIDE_ARMATURE_FRACTION * m_next, _SLIDE_ARMATURE_MIN_KG)
                slide.limited = mujoco.mjtLimited.mjLIMITED_TRUE
                slide.range = [-jp.max_contraction_m[j], 0.0]
                slide.solref_limit = list(solref)
                slide.solimp_limit = list(_STOP_SOLIMP)
            disk = roll.add_body(name=nm.disk(n), pos=[0.0, 0.0, dist[j]])
            for ax in reversed(axes):
                kb = k_theta * (1.0 + rho) / rho
                _add_hinge(
                    disk,
                    nm.roll_hinge(j, ax, "b"),
                    axis_vec[ax],
                    kb,
                    p.damping_time_s * kb,
                    rho * lim_a,
                    arm,
                    limit_solref,
                )
                eq = spec.add_equality(name=nm.rolling_equality(j, ax))
                eq.type = mujoco.mjtEq.mjEQ_JOINT
                eq.objtype = mujoco.mjtObj.mjOBJ_JOINT
                eq.name1 = nm.roll_hinge(j, ax, "b")
                eq.name2 = nm.roll_hinge(j, ax, "a")
                eq.data[:5] = [0.0, rho, 0.0, 0.0, 0.0]
                eq.solref = list(solref)
                eq.solimp = list(_ROLLING_SOLIMP)
            spec.add_exclude(bodyname1=nm.disk(n - 1), bodyname2=nm.disk(n))
        mass, inertia = _disk_mass_inertia(p, n)
        _set_inertial(disk, mass, inertia)
        disk.add_geom(
            name=nm.disk_geom(n),
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[outer[n], 0.8 * radii[n], 0.0],
            rgba=list(TPU_RGBA),
            # condim 6: sliding, torsional and rolling friction over the contact patch.
            friction=[
                p.tpu_friction,
                0.2 * p.contact_patch_ratio * outer[n],
                p.contact_patch_ratio * outer[n],
            ],
            condim=6,
            mass=0.0,
        )
        disk.add_site(
            name=nm.disk_center_site(n),
            size=[0.1 * radii[n], 0, 0],
            rgba=[0.1, 0.1, 0.1, 1.0],
            group=3,
        )
        for tendon, az in azimuths.items():
            if n in routed[tendon]:
                e = offsets[n]
                disk.add_site(
                    name=nm.tendon_site(tendon, n),
                    size=[p.tendon_hole_radius_m, 0, 0],
                    pos=[e * math.cos(az), e * math.sin(az), 0.0],
                    group=4,
                )
        body = disk
    body.add_site(
        name=nm.TIP_SITE, pos=[0.0, 0.0, radii[-1]], size=[0.003, 0, 0], rgba=[0.1, 0.8, 0.1, 1.0]
    )

    poles = servo_poles(p)
    for i, tendon in enumerate(nm.TENDONS):
        ten = spec.add_tendon(
            name=tendon, rgba=list(TENDON_RGBA[tendon]), width=2.0 * p.tendon_hole_radius_m
        )
        ten.armature = p.tendon_armature_kg
        for n in routed[tendon]:
            ten.wrap_site(nm.tendon_site(tendon, n))
        # The servo's stall torque caps the sum of its two actuators (a tendon only pulls).
        ten.actfrclimited = mujoco.mjtLimited.mjLIMITED_TRUE
        ten.actfrcrange = [0.0, p.stall_torque_nm]
        # f = kp (horn angle - (gear * L - gear * L_rest)) - kv d(gear L)/dt, in servo N.m,
        # where horn angle = w1 a1 + w2 a2 (see servo_poles); the bias sits on the first actuator.
        kp = p.tendon_stiffness_n_m * p.pulley_radius_m**2
        kv = p.tendon_damping_n_s_m * p.pulley_radius_m**2
        act = _add_servo_actuator(spec, nm.ACTUATORS[i], tendon, poles[0], p, sp.range_rad[i])
        act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        act.biasprm[:3] = [-kp * sp.rest_length_m[i] / p.pulley_radius_m, -kp, -kv]
        spec.add_sensor(
            name=nm.tendon_length_sensor(tendon),
            type=mujoco.mjtSensor.mjSENS_TENDONPOS,
            objtype=mujoco.mjtObj.mjOBJ_TENDON,
            objname=tendon,
        )
        spec.add_sensor(
            name=nm.servo_torque_sensor(tendon),
            type=mujoco.mjtSensor.mjSENS_TENDONACTFRC,
            objtype=mujoco.mjtObj.mjOBJ_TENDON,
            objname=tendon,
        )
    # The second poles after all first ones: ctrl[:3] stays the three servos in action order.
    for i, tendon in enumerate(nm.TENDONS):
        _add_servo_actuator(spec, nm.SERVO_POLE2_ACTUATORS[i], tendon, poles[1], p, sp.range_rad[i])
    spec.add_sensor(
        name=nm.SENSOR_TIP_POS,
        type=mujoco.mjtSensor.mjSENS_FRAMEPOS,
        objtype=mujoco.mjtObj.mjOBJ_SITE,
        objname=nm.TIP_SITE,
    )
    spec.add_sensor(
        name=nm.SENSOR_TIP_QUAT,
        type=mujoco.mjtSensor.mjSENS_FRAMEQUAT,
        objtype=mujoco.mjtObj.mjOBJ_SITE,
        objname=nm.TIP_SITE,
    )
    return base


def configure_options(spec: mujoco.MjSpec, p: RobotParams) -> None:
    """Compiler and physics options this robot needs (radians, integrator, solver, gravity)."""
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    spec.option.timestep = p.timestep_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    # A serial chain: MuJoCo's automatic choice goes sparse at nv >= 60 (the grasp scene), whose
    # Newton solver is slower here than the dense one (docs/benchmarks.md).
    spec.option.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    spec.option.gravity = [0.0, 0.0, -9.81 if p.gravity else 0.0]


def build_robot_spec(p: RobotParams) -> mujoco.MjSpec:
    """The robot alone (Menagerie's robot file): base fixed at the world origin, tip up."""
    spec = mujoco.MjSpec()
    spec.modelname = f"{p.name}_robot"
    configure_options(spec, p)
    add_robot(spec, spec.worldbody, p)
    set_contact_time_constant(spec, p)
    _add_home_key(spec)
    return spec


def template_path(name: str) -> Path:
    """Path of a hand-written MJCF file shipped in ``xml_templates/``."""
    return _data_dir("xml_templates") / name


def asset_path(name: str) -> Path:
    """Path of a file shipped in ``assets/``."""
    return _data_dir("assets") / name


def _data_dir(kind: str) -> Path:
    # Inside a wheel the data directories live in the package; in a source checkout they sit at
    # the repository root next to the package.
    packaged = Path(str(resources.files("secr_env"))) / kind
    if packaged.is_dir():
        return packaged
    source = Path(__file__).resolve().parents[2] / kind
    if source.is_dir():
        return source
    raise FileNotFoundError(
        f"secr_env data directory {kind!r} not found (looked in {packaged} and {source})"
    )


# The robot hangs from the mount, tip down: 180 deg about x.
HANG_DOWN_QUAT = (0.0, 1.0, 0.0, 0.0)


def build_scene_spec(p: RobotParams, scene: str = "scene.xml") -> mujoco.MjSpec:
    """Robot hanging from the ``mount`` body of a hand-written scene (floor, lights, cameras)."""
    spec = mujoco.MjSpec.from_file(str(template_path(scene)))
    spec.modelname = f"{p.name}_scene"
    configure_options(spec, p)
    mount = spec.body(nm.MOUNT)
    if mount is None:
        raise ValueError(f"scene {scene!r} has no body named {nm.MOUNT!r}")
    add_robot(spec, mount, p, quat=HANG_DOWN_QUAT)
    set_contact_time_constant(spec, p)
    _add_home_key(spec)
    return spec


def set_contact_time_constant(spec: mujoco.MjSpec, p: RobotParams) -> None:
    """Give every geom of ``spec`` the contact time constant of ``p`` (damping ratio 1).

    MuJoCo mixes the ``solref`` of the two geoms of a contact, so the robot's disks and the
    objects they touch all need it (why this value: docs/grasp-physics.md).
    """
    solref = [p.contact_time_constant(), 1.0]
    for geom in spec.geoms:
        geom.solref = solref


def _add_home_key(spec: mujoco.MjSpec) -> None:
    # Straight, untensioned robot: every joint and servo at zero.
    spec.add_key(name=nm.KEY_HOME)


def build_model(p: RobotParams, *, scene: bool = True) -> mujoco.MjModel:
    """Compile the robot (in the default scene unless ``scene=False``)."""
    spec = build_scene_spec(p) if scene else build_robot_spec(p)
    return spec.compile()


def to_xml(p: RobotParams, *, scene: bool = True) -> str:
    """MJCF text of the robot (in its scene unless ``scene=False``); deterministic."""
    spec = build_scene_spec(p) if scene else build_robot_spec(p)
    spec.compile()
    return spec.to_xml()
