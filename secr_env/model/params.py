"""Robot parameters: one frozen, validated dataclass and the paper's presets.

Every length is in metres, every angle in radians, mass density in kg/m^3, stiffness in
SI units. All per-disk quantities of disk ``n`` (0-based, ``n = 0`` is the base disk) scale
self-similarly with the reduction ratio: ``x_n = x_0 * k**n``. That keeps every joint of the
chain a scaled copy of the first one, which is what makes the embodied curve an exact
logarithmic spiral (k < 1) or circle (k = 1) under the ``uniform`` stiffness law.

Choices where the paper is silent or inconsistent (documented here; measurements in
``docs/model.md``):

* **Number of disks and rolling radius.** The tube of disk ``n`` spans ``2 r_n`` along the axis
  (tangent rolling circles), so the length is ``2 r_0 (1 - k**N) / (1 - k)``. For the SECR,
  ``N = 10`` and ``r_0 = 21.5 mm`` give 248.6 mm (paper: 248 mm) and an outer radius tapering
  from 22 mm to ``22 * 0.87**9 = 6.28 mm`` (paper: 22 -> 6 mm). The paper's 5.24 degree slant
  angle would taper 22 mm only to about 10.7 mm over 248 mm; we follow the 22 -> 6 mm taper, which
  the geometric disk sequence implies. For the CCECR, ``N = 10`` disks of rolling radius 10 mm
  give 200 mm with the 15 mm tube radius.
* **Notch closure.** Each notch is a wedge whose faces meet when the joint has rolled by
  ``notch_angle``; that angle is the joint limit, the same for every joint of a self-similar
  chain. SECR: 45 deg x 9 joints = 405 deg of curl; CCECR: 25 deg x 9 = 225 deg.
* **Contraction.** Closing the notch mouth along the axis shortens each joint by at most
  ``contraction_ratio`` of its centre distance (default 0.1, the paper's visible "about a tenth").
* **Material.** The paper's SOFA runs used E = 70 kPa, but the Ultimaker TPU 95A data sheet it
  cites gives a tensile modulus of 26 MPa; with 70 kPa the printed SECR could not hold its own
  weight (base joint stiffness ~4e-4 N m/rad), so the default is 26 MPa.
* **Bridges.** Each notch leaves two flexure bridges (one each side of the lumen) of thickness
  ``bridge_thickness_ratio * r`` (for the default ``bridge_thickness_exponent`` 1), axial length
  ``bridge_length_ratio * r`` and width equal to the tube wall; bending stiffness
  ``E w t^3 / (12 l)`` (two bridges) and axial stiffness of two fixed-guided beams
  ``2 * 12 E I / l^3``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from typing import Any, Literal

from secr_env._checks import check_choice, check_real, fail

StiffnessLaw = Literal["material", "uniform"]
RollingAxes = Literal["two", "one"]
TendonEnd = Literal["half", "tip"]

_STALL_TORQUE_35KGCM_NM = 35.0 * 9.80665 / 100.0  # 35 kg.cm = 3.432 N.m

# Parameters whose value is a length in metres and which should never be as large as this:
# a value of 22 here almost certainly means 22 mm typed as metres.
_MAX_PLAUSIBLE_LENGTH_M = 2.0


@dataclass(frozen=True)
class RobotParams:
    """Geometry, material, actuation and simulation parameters of a rolling-disk robot.

    Construct one directly, from a preset (:func:`preset`), or with
    :meth:`replace`. Invalid values raise ``ValueError`` naming the field, the value and the
    allowed range.
    """

    name: str = "secr"
    """Label used in the model name."""

    # --- geometry -----------------------------------------------------------------------
    n_disks: int = 10
    """Number of rigid disks, base disk included (>= 2). Joints: ``n_disks - 1``."""
    k: float = 0.87
    """Radius reduction ratio between consecutive disks, 0 < k <= 1 (1 = constant curvature)."""
    rolling_radius_m: float = 0.0215
    """Rolling-circle radius r_0 of the base disk, m. Disk n spans 2 r_n along the axis."""
    outer_radius_m: float = 0.022
    """Tube outer radius at the base disk, m."""
    lumen_radius_m: float = 0.0075
    """Central lumen (hollow passage) radius at the base disk, m."""
    tendon_offset_m: float = 0.0176
    """Distance of the tendon holes from the tube axis at the base disk, m."""
    tendon_hole_radius_m: float = 0.0005
    """Radius of the tendon holes, m (0.7 mm steel strand in a 1 mm hole)."""
    rolling_axes: RollingAxes = "two"
    """``"two"``: every joint rolls about two perpendicular axes (the paper's perpendicular
    notch patterns), so the robot bends in any plane; ``"one"``: single bending plane (x-z)."""
    notch_angle_rad: float = math.radians(45.0)
    """Wedge angle of each notch = rolling angle at which it closes (joint limit), rad."""
    contraction_ratio: float = 0.1
    """Maximum axial shortening of a joint as a fraction of its centre distance (0..0.5)."""
    contraction_joints: bool = True
    """Whether each joint has its sprung contraction slide. ``False`` makes the tube rigid
    along its axis (the joints only roll): 9 fewer degrees of freedom and stable at a 4 ms
    timestep. The contraction tendons then cannot shorten the robot; with
    ``rolling_axes="one"`` they lie on the bending plane's neutral axis and do nothing at all
    (their servos still pull and report tension)."""

    # --- material -----------------------------------------------------------------------
    stiffness_law: StiffnessLaw = "material"
    """``"material"``: joint stiffness from the TPU bridges (scales with r^3, so the tip curls
    first); ``"uniform"``: stiffness proportional to the tendon moment arm so that a uniform
    tendon tension bends every joint by the same angle (the paper's idealised embodied curve); it
    equals the material law with ``bridge_thickness_exponent`` 1/3."""
    youngs_modulus_pa: float = 26.0e6
    """Young's modulus of the printed TPU, Pa (Ultimaker TPU 95A data sheet: 26 MPa)."""
    poisson_ratio: float = 0.48
    """Poisson's ratio of TPU (paper, ref. [37])."""
    density_kg_m3: float = 1220.0
    """TPU density, kg/m^3 (Ultimaker TPU 95A data sheet: 1.22 g/cm^3)."""
    solid_fraction: float = 0.7
    """Fraction of each disk's hollow-tube volume left after the notches are cut (0..1]."""
    bridge_thickness_ratio: float = 0.1
    """Flexure bridge thickness over the joint's (smaller) rolling radius, at the first joint."""
    bridge_thickness_exponent: float = 1.0
    """How the bridge thickness follows the disks along the arm (``material`` law), in [0, 2]:
    ``t_j = bridge_thickness_ratio * r_0 * (r_j / r_0) ** exponent`` (r_j: joint j's smaller
    rolling radius). 1: every bridge a scaled copy (stiffness ~ r^3, the tip bends first); 0:
    one thickness (stiffness the same at every joint, the base bends first); 1/3: stiffness ~ r,
    the ``uniform`` law's, so every joint bends equally (docs/model.md). No effect for k = 1."""
    bridge_length_ratio: float = 0.33
    """Flexure bridge axial length over the joint's rolling radius."""
    damping_time_s: float = 0.2
    """Joint damping over stiffness (relaxation time of one joint), s, in [0.01, 10]; TPU is
    lossy."""
    tpu_friction: float = 0.8
    """Sliding friction coefficient of TPU on typical objects (dimensionless)."""
    contact_patch_ratio: float = 1.0
    """Rolling-friction length of a disk's contact as a fraction of its outer radius. A rigid
    disk touches a surface at a point, the printed TPU link over a patch as wide as the tube
    (ratio 1: the tube's radius); the patch resists tipping of a held object (torque up to
    this length x normal force)."""
    contact_time_constant_s: float = 0.0
    """Time constant of the scene's contacts (MuJoCo ``solref[0]``, damping ratio 1), s.
    0 (default) = two timesteps, the stiffest MuJoCo integrates stably: MuJoCo scales contact
    stiffness with the bodies' effective mass, and the gram-scale tip disks need the stiffest
    setting to come near a printed TPU wall's (docs/grasp-physics.md)."""

    # --- tendons and servos -------------------------------------------------------------
    bend_tendon_azimuth_rad: float = 0.0
    """Azimuth of the bending tendon about the tube axis, measured from the x notch plane,
    rad. The two contraction tendons lie at +-90 deg from it."""
    contraction_end: TendonEnd = "half"
    """Where both contraction tendons end: ``"half"`` (disk containing half the length) or
    ``"tip"``."""
    pulley_radius_m: float = 0.02
    """Servo pulley radius, m. Tendon pull = pulley radius x servo angle."""
    stall_torque_nm: float = _STALL_TORQUE_35KGCM_NM
    """Servo stall torque, N.m (35 kg.cm). Caps the tendon tension at torque / pulley radius."""
    servo_speed_rad_s: float = 8.0
    """Servo no-load speed, rad/s (0.13 s / 60 deg, typical 35 kg.cm servo at 6.8 V)."""
    bend_servo_range_rad: float = 0.0
    """Bending servo travel, rad. 0 (default) = derived: the angle that closes every notch of
    the bending plane plus 5 %."""
    contraction_servo_range_rad: float = 0.0
    """Contraction servo travel, rad. 0 (default) = derived: the angle that closes every
    contracted notch plus 10 %."""
    servo_time_constant_s: float = 0.07
    """Dominant time constant of the servo's position response, s (first of two real poles;
    0 = ideal servo: the horn follows the set-point at once). With the second pole below,
    about 2 Hz of -3 dB bandwidth: a 35 kg.cm hobby servo's position loop. See
    :func:`secr_env.model.generator.servo_step_response`."""
    servo_motor_time_constant_s: float = 0.03
    """Second, faster pole of the servo's position response (motor and gear train), s;
    0 = first-order servo. Must be below 0.9 x ``servo_time_constant_s``."""
    tendon_stiffness_n_m: float = 2.0e4
    """Series stiffness of steel strand plus servo position loop, along the tendon, N/m."""
    tendon_damping_n_s_m: float = 100.0
    """Servo position-loop damping along the tendon, N.s/m."""
    tendon_armature_kg: float = 0.0
    """Reflected servo inertia along the tendon, kg. Default 0: MuJoCo's tendon armature omits
    the velocity terms of a configuration-dependent tendon Jacobian, and 0.05 kg pumped a
    sustained 2 mm lateral swing into a contracting CCECR."""

    # --- simulation ---------------------------------------------------------------------
    timestep_s: float = 0.002
    """Physics timestep, s, in (0, 0.005]; the control period (20 ms) must be a whole number
    of timesteps."""
    gravity: bool = True
    """Whether gravity acts (off for the idealised quasi-static shape tests)."""

    def __post_init__(self) -> None:
        _validate(self)

    # --- derived quantities (pure functions of the fields) -------------------------------
    @property
    def n_joints(self) -> int:
        """Number of rolling joints (``n_disks - 1``)."""
        return self.n_disks - 1

    def scale(self, n: int) -> float:
        """Self-similar scale factor ``k**n`` of disk ``n``."""
        return self.k**n

    def rolling_radii_m(self) -> list[float]:
        """Rolling radii r_n of every disk, m, shape (n_disks,)."""
        return [self.rolling_radius_m * self.scale(n) for n in range(self.n_disks)]

    def outer_radii_m(self) -> list[float]:
        """Outer tube radius of every disk, m, shape (n_disks,)."""
        return [self.outer_radius_m * self.scale(n) for n in range(self.n_disks)]

    def lumen_radii_m(self) -> list[float]:
        """Lumen radius of every disk, m, shape (n_disks,)."""
        return [self.lumen_radius_m * self.scale(n) for n in range(self.n_disks)]

    def tendon_offsets_m(self) -> list[float]:
        """Tendon-hole distance from the axis at every disk, m, shape (n_disks,)."""
        return [self.tendon_offset_m * self.scale(n) for n in range(self.n_disks)]

    def center_distances_m(self) -> list[float]:
        """Centre distance d_j = r_j + r_{j+1} of every joint, m, shape (n_joints,)."""
        r = self.rolling_radii_m()
        return [r[j] + r[j + 1] for j in range(self.n_joints)]

    @property
    def family(self) -> str:
        """``"secr"`` for a log-spiral robot (k < 1), ``"ccecr"`` for constant curvature."""
        return robot_family(self.k)

    def length_m(self) -> float:
        """Straight length from the base face to the tip face, m (sum of 2 r_n)."""
        return 2.0 * sum(self.rolling_radii_m())

    def contraction_end_disk(self) -> int:
        """Index of the disk where the contraction tendons end."""
        if self.contraction_end == "tip":
            return self.n_disks - 1
        half = 0.5 * self.length_m()
        top = 0.0
        for n, r in enumerate(self.rolling_radii_m()):
            top += 2.0 * r
            if top >= half - 1e-12:
                return max(n, 1)
        return self.n_disks - 1  # pragma: no cover - the loop always reaches the tip

    def max_contraction_m(self) -> list[float]:
        """Maximum axial shortening of every joint, m, shape (n_joints,)."""
        return [self.contraction_ratio * d for d in self.center_distances_m()]

    def max_tendon_tension_n(self) -> float:
        """Tendon tension at servo stall, N."""
        return self.stall_torque_nm / self.pulley_radius_m

    def contact_time_constant(self) -> float:
        """Contact ``solref`` time constant in use, s (``contact_time_constant_s`` or, when 0,
        two timesteps)."""
        return self.contact_time_constant_s or 2.0 * self.timestep_s

    def replace(self, **changes: Any) -> RobotParams:
        """Return a copy with ``changes`` applied (validated; unknown names raise ValueError)."""
        known = {f.name for f in fields(self) if not f.name.startswith("_")}
        unknown = sorted(set(changes) - known)
        if unknown:
            raise ValueError(f"unknown robot parameter(s) {unknown}; allowed: {sorted(known)}")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain-dict form (JSON-serialisable), public fields only."""
        return {f.name: getattr(self, f.name) for f in fields(self) if not f.name.startswith("_")}


_LABEL = "robot parameter "
_MIN_DAMPING_TIME_S = 0.01
_MAX_TIMESTEP_S = 0.005
#: The smallest printable disk (0.5 mm rolling radius): 60 disks at k = 0.87 gave masses below
#: MuJoCo's mjMINVAL.
_MIN_DISK_RADIUS_M = 5e-4


def _max_disks(p: RobotParams) -> int:
    if p.k >= 1.0:
        return 200
    return 1 + int(math.floor(math.log(_MIN_DISK_RADIUS_M / p.rolling_radius_m) / math.log(p.k)))


def _fail(name: str, value: Any, allowed: str) -> None:
    fail(name, value, allowed, _LABEL)


def _check_real(p: RobotParams, name: str, lo: float, hi: float, **kwargs: Any) -> float:
    return check_real(name, getattr(p, name), lo, hi, label=_LABEL, **kwargs)


def _check_choice(p: RobotParams, name: str, choices: tuple[str, ...]) -> None:
    check_choice(name, getattr(p, name), choices, _LABEL)


def _validate(p: RobotParams) -> None:
    if not isinstance(p.name, str) or not p.name:
        _fail("name", p.name, "a non-empty string")
    if isinstance(p.n_disks, bool) or not isinstance(p.n_disks, int):
        _fail("n_disks", p.n_disks, "an integer >= 2")
    if not 2 <= p.n_disks <= 200:
        _fail("n_disks", p.n_disks, "an integer in [2, 200]")
    _check_real(p, "k", 0.0, 1.0)
    for name in (
        "rolling_radius_m",
        "outer_radius_m",
        "lumen_radius_m",
        "tendon_offset_m",
        "tendon_hole_radius_m",
        "pulley_radius_m",
    ):
        x = _check_real(p, name, 0.0, math.inf, hi_open=True, unit="m")
        if x >= _MAX_PLAUSIBLE_LENGTH_M:
            _fail(
                name,
                getattr(p, name),
                f"(0, {_MAX_PLAUSIBLE_LENGTH_M:g}) m -- lengths are in metres; "
                f"did you pass millimetres ({x:g} mm = {x / 1000:g} m)?",
            )
    if p.lumen_radius_m >= p.outer_radius_m:
        _fail(
            "lumen_radius_m",
            p.lumen_radius_m,
            f"(0, outer_radius_m={p.outer_radius_m:g}) m: the lumen must fit inside the tube",
        )
    wall_lo = p.lumen_radius_m + p.tendon_hole_radius_m
    wall_hi = p.outer_radius_m - p.tendon_hole_radius_m
    if not wall_lo < p.tendon_offset_m < wall_hi:
        _fail(
            "tendon_offset_m",
            p.tendon_offset_m,
            f"({wall_lo:g}, {wall_hi:g}) m: the tendon hole must lie in the material between "
            "the lumen and the outer wall",
        )
    _check_choice(p, "rolling_axes", ("two", "one"))
    _check_real(p, "notch_angle_rad", 0.0, math.pi / 2, unit="rad")
    # 0 would give each slide an empty range (a compiler error): no contraction is
    # contraction_joints=False.
    _check_real(p, "contraction_ratio", 0.0, 0.5, hi_open=True)
    _check_choice(p, "stiffness_law", ("material", "uniform"))
    _check_real(p, "youngs_modulus_pa", 0.0, 1e12, unit="Pa")
    _check_real(p, "poisson_ratio", -1.0, 0.5, hi_open=True)
    _check_real(p, "density_kg_m3", 0.0, 1e5, unit="kg/m^3")
    _check_real(p, "solid_fraction", 0.0, 1.0)
    _check_real(p, "bridge_thickness_ratio", 0.0, 1.0)
    _check_real(p, "bridge_thickness_exponent", 0.0, 2.0, lo_open=False)
    _check_real(p, "bridge_length_ratio", 0.0, 2.0)
    # Undamped TPU joints (0 s) diverged at the first reset; 0.01 s simulated stably.
    _check_real(p, "damping_time_s", _MIN_DAMPING_TIME_S, 10.0, lo_open=False, unit="s")
    _check_real(p, "tpu_friction", 0.0, 10.0)
    _check_real(p, "contact_patch_ratio", 0.0, 2.0, lo_open=False)
    _check_real(p, "bend_tendon_azimuth_rad", -2 * math.pi, 2 * math.pi, lo_open=False, unit="rad")
    _check_choice(p, "contraction_end", ("half", "tip"))
    _check_real(p, "stall_torque_nm", 0.0, 1e4, unit="N.m")
    _check_real(p, "servo_speed_rad_s", 0.0, 1e4, unit="rad/s")
    _check_real(p, "bend_servo_range_rad", 0.0, 100.0, lo_open=False, unit="rad")
    _check_real(p, "contraction_servo_range_rad", 0.0, 100.0, lo_open=False, unit="rad")
    _check_real(p, "servo_time_constant_s", 0.0, 1.0, lo_open=False, unit="s")
    _check_real(p, "servo_motor_time_constant_s", 0.0, 1.0, lo_open=False, unit="s")
    tau1, tau2 = p.servo_time_constant_s, p.servo_motor_time_constant_s
    if tau2 > 0.0 and not tau2 < 0.9 * tau1:
        _fail(
            "servo_motor_time_constant_s",
            tau2,
            f"0 or (0, {0.9 * tau1:g}) s: below 0.9 x servo_time_constant_s={tau1:g} s "
            "(the two poles must be distinct and the motor's the faster)",
        )
    _check_real(p, "contact_time_constant_s", 0.0, 1.0, lo_open=False, unit="s")
    _check_real(p, "tendon_stiffness_n_m", 0.0, 1e9, unit="N/m")
    _check_real(p, "tendon_damping_n_s_m", 0.0, 1e7, lo_open=False, unit="N.s/m")
    _check_real(p, "tendon_armature_kg", 0.0, 1e3, lo_open=False, unit="kg")
    # 4 and 5 ms ran 300 steps of random commands without divergence on every preset; 10 ms
    # diverged at the first reset.
    _check_real(p, "timestep_s", 0.0, _MAX_TIMESTEP_S, unit="s")
    # Closing the notches must pull the bending tendon in (a positive servo travel): with the
    # tendon holes far outside a short joint's rolling circle it would not.
    from secr_env.model.analytic import tendon_length_change

    pull = -tendon_length_change(p.rolling_radii_m(), p.tendon_offsets_m(), p.notch_angle_rad)
    if not pull > 0.0:
        _fail(
            "tendon_offset_m",
            p.tendon_offset_m,
            f"a value for which closing the notches shortens the bending tendon (here it "
            f"changes by {-pull:+.3g} m with rolling_radius_m={p.rolling_radius_m:g} m)",
        )
    tip_r = p.rolling_radius_m * p.k ** (p.n_disks - 1)
    if tip_r < _MIN_DISK_RADIUS_M:
        _fail(
            "n_disks",
            p.n_disks,
            f"at most {_max_disks(p)} for rolling_radius_m={p.rolling_radius_m:g} m and "
            f"k={p.k:g}: the tip disk's rolling radius ({tip_r:.2e} m) must be at least "
            f"{_MIN_DISK_RADIUS_M:g} m (smaller disks have masses MuJoCo cannot simulate)",
        )
    for flag in ("gravity", "contraction_joints"):
        if not isinstance(getattr(p, flag), bool):
            _fail(flag, getattr(p, flag), "True or False")


PRESETS: dict[str, RobotParams] = {
    "secr": RobotParams(),
    "ccecr": RobotParams(
        name="ccecr",
        k=1.0,
        rolling_radius_m=0.010,
        outer_radius_m=0.015,
        lumen_radius_m=0.0075,
        tendon_offset_m=0.012,
        notch_angle_rad=math.radians(25.0),
    ),
}
PRESETS["ccecr_full"] = PRESETS["ccecr"].replace(name="ccecr_full", contraction_end="tip")

#: The fast model for RL (``*_planar`` presets): one rolling axis, no contraction slides and a
#: 4 ms timestep (the control rate stays 50 Hz). Exact in its bending plane; it cannot bend out
#: of the plane or contract. Without the slides' axial compliance the stiff tendon chattered
#: against the closing notches of the CCECR (up to 6 rad/s step to step, at 2 ms too); 0.05 kg
#: of tendon armature (a small part of a geared servo's reflected inertia, which is of the order
#: of kilograms along the tendon) settles it, and is safe here because the planar model has no
#: contraction (see ``tendon_armature_kg``).
PLANAR = {
    "rolling_axes": "one",
    "contraction_joints": False,
    "timestep_s": 0.004,
    "tendon_armature_kg": 0.05,
}
PRESETS["secr_planar"] = PRESETS["secr"].replace(name="secr_planar", **PLANAR)
PRESETS["ccecr_planar"] = PRESETS["ccecr"].replace(name="ccecr_planar", **PLANAR)


def robot_family(k: float) -> str:
    """``"secr"`` for a log-spiral robot (k < 1), ``"ccecr"`` for constant curvature (k = 1):
    the one place that tells the two designs apart by their radius ratio."""
    return "secr" if k < 1.0 else "ccecr"


def preset(variant: str, **overrides: Any) -> RobotParams:
    """Parameters of a named preset (``"secr"``, ``"ccecr"``, ``"ccecr_full"``,
    ``"secr_planar"``, ``"ccecr_planar"``) with overrides.

    ``ccecr_full`` is the CCECR with both contraction tendons running to the tip (the paper's
    full-length contraction, Fig. 7(b)); ``ccecr`` contracts the lower half (Fig. 7(a)). The
    ``*_planar`` presets are the fast model (:data:`PLANAR`).
    """
    key = variant.lower().replace("-", "_")
    if key not in PRESETS:
        raise ValueError(f"invalid variant {variant!r}: allowed one of {sorted(PRESETS)}")
    return PRESETS[key].replace(**overrides) if overrides else PRESETS[key]
