"""Index bookkeeping and state read-out for a compiled rolling-disk robot.

:class:`RobotIndex` resolves every named element once (ids, qpos/qvel addresses) so that the
hot path reads MuJoCo arrays with fancy indexing only. All outputs are fresh numpy arrays in SI
units (never views into ``MjData``).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from secr_env.model import names as nm
from secr_env.model.generator import servo_poles
from secr_env.model.params import RobotParams


@dataclass(frozen=True)
class RobotIndex:
    """Addresses of the robot's elements in a compiled model."""

    params: RobotParams
    axes: tuple[str, ...]
    disk_body: np.ndarray
    """(N,) body ids of the disks."""
    hinge_a_qpos: np.ndarray
    """(J, A) qpos addresses of the rolling hinges at disk j (A = number of rolling axes)."""
    hinge_b_qpos: np.ndarray
    hinge_a_dof: np.ndarray
    hinge_b_dof: np.ndarray
    slide_qpos: np.ndarray
    """(J,) qpos addresses of the contraction slides ((0,) without contraction joints)."""
    slide_dof: np.ndarray
    radius_ratio: np.ndarray
    """(J,) r_j / r_{j+1}."""
    tendon: np.ndarray
    """(3,) tendon ids in action order."""
    actuator: np.ndarray
    """(3,) servo actuator ids in action order (first pole, with the position loop)."""
    actuator_pole2: np.ndarray
    """(3,) companion actuator ids (second pole); same ``ctrl`` as :attr:`actuator`."""
    servo_act: np.ndarray
    """(2, 3) ``act`` addresses of both poles of each servo."""
    servo_weights: np.ndarray
    """(2,) partial-fraction weights of the two poles (horn angle = w @ act)."""
    servo_taus_s: np.ndarray
    """(2,) time constants of the two poles, s (0 = no lag)."""
    tip_site: int
    base_site: int
    pulley_radius_m: float
    rest_length_m: float
    """Length of the uncontracted robot, m."""

    @classmethod
    def from_model(cls, model: mujoco.MjModel, params: RobotParams) -> RobotIndex:
        axes = ("x", "y") if params.rolling_axes == "two" else ("y",)
        nj = params.n_joints

        def jid(name: str) -> int:
            return model.joint(name).id

        a_ids = np.array([[jid(nm.roll_hinge(j, ax, "a")) for ax in axes] for j in range(nj)])
        b_ids = np.array([[jid(nm.roll_hinge(j, ax, "b")) for ax in axes] for j in range(nj)])
        n_slides = nj if params.contraction_joints else 0
        s_ids = np.array([jid(nm.contraction_slide(j)) for j in range(n_slides)], dtype=int)
        r = np.array(params.rolling_radii_m())
        actuator = np.array([model.actuator(a).id for a in nm.ACTUATORS])
        pole2 = np.array([model.actuator(a).id for a in nm.SERVO_POLE2_ACTUATORS])
        poles = servo_poles(params)
        return cls(
            params=params,
            axes=axes,
            disk_body=np.array([model.body(nm.disk(n)).id for n in range(params.n_disks)]),
            hinge_a_qpos=model.jnt_qposadr[a_ids],
            hinge_b_qpos=model.jnt_qposadr[b_ids],
            hinge_a_dof=model.jnt_dofadr[a_ids],
            hinge_b_dof=model.jnt_dofadr[b_ids],
            slide_qpos=model.jnt_qposadr[s_ids],
            slide_dof=model.jnt_dofadr[s_ids],
            radius_ratio=r[:-1] / r[1:],
            tendon=np.array([model.tendon(t).id for t in nm.TENDONS]),
            actuator=actuator,
            actuator_pole2=pole2,
            servo_act=np.stack([model.actuator_actadr[actuator], model.actuator_actadr[pole2]]),
            servo_weights=np.array([w for _, w in poles]),
            servo_taus_s=np.array([tau for tau, _ in poles]),
            tip_site=model.site(nm.TIP_SITE).id,
            base_site=model.site(nm.BASE_SITE).id,
            pulley_radius_m=params.pulley_radius_m,
            rest_length_m=params.length_m(),
        )

    # --- read-out ------------------------------------------------------------------------
    def disk_centers(self, data: mujoco.MjData) -> np.ndarray:
        """Disk-centre positions in the world frame, m, shape (N, 3)."""
        return data.xpos[self.disk_body].copy()

    def rolling_angles(self, data: mujoco.MjData) -> np.ndarray:
        """Total rolling angle of every joint about each rolling axis, rad, shape (J, A)."""
        return data.qpos[self.hinge_a_qpos] + data.qpos[self.hinge_b_qpos]

    def rolling_rates(self, data: mujoco.MjData) -> np.ndarray:
        """Rates of :meth:`rolling_angles`, rad/s, shape (J, A)."""
        return data.qvel[self.hinge_a_dof] + data.qvel[self.hinge_b_dof]

    def contraction(self, data: mujoco.MjData) -> np.ndarray:
        """Axial shortening of every joint (>= 0 when contracted), m, shape (J,) (zeros
        without contraction joints: the tube is rigid along its axis)."""
        if not self.slide_qpos.size:
            return np.zeros(self.radius_ratio.size)
        return -data.qpos[self.slide_qpos]

    def contraction_rates(self, data: mujoco.MjData) -> np.ndarray:
        """Rate of :meth:`contraction`, m/s, shape (J,)."""
        if not self.slide_dof.size:
            return np.zeros(self.radius_ratio.size)
        return -data.qvel[self.slide_dof]

    def rolling_violation(self, data: mujoco.MjData) -> float:
        """Largest violation of the pure-rolling coupling ``beta - rho alpha``, rad."""
        a = data.qpos[self.hinge_a_qpos]
        b = data.qpos[self.hinge_b_qpos]
        return float(np.max(np.abs(b - self.radius_ratio[:, None] * a)))

    def tendon_lengths(self, data: mujoco.MjData) -> np.ndarray:
        """Lengths of the bending and both contraction tendons, m, shape (3,)."""
        return data.ten_length[self.tendon].copy()

    def tendon_tensions(self, data: mujoco.MjData) -> np.ndarray:
        """Tendon tensions from the servos (>= 0), N, shape (3,)."""
        return self.tensions_from_forces(data.actuator_force)

    def tensions_from_forces(self, actuator_force: np.ndarray) -> np.ndarray:
        """Tendon tensions (N, shape (..., 3)) from ``actuator_force`` (N.m, shape (..., nu)):
        both poles of each servo (MuJoCo has applied the stall clamp to their sum)."""
        f = actuator_force[..., self.actuator] + actuator_force[..., self.actuator_pole2]
        return f * (1.0 / self.pulley_radius_m)

    def servo_angles(self, data: mujoco.MjData) -> np.ndarray:
        """Horn angle of each servo, rad, shape (3,): the set-point after the servo's lags
        (with no lag, the ``ctrl`` itself)."""
        if self.servo_taus_s[0] == 0.0:
            return data.ctrl[self.actuator].copy()
        if self.servo_taus_s[1] == 0.0:
            return data.act[self.servo_act[0]].copy()
        return self.servo_weights @ data.act[self.servo_act]

    def write_servo_ctrl(self, ctrl: np.ndarray, angles_rad: np.ndarray) -> None:
        """Write servo set-points ``angles_rad`` (rad, shape (..., 3)) into ``ctrl`` (shape
        (..., nu), e.g. ``data.ctrl`` or a batch of them): both poles of every servo."""
        ctrl[..., self.actuator] = angles_rad
        ctrl[..., self.actuator_pole2] = angles_rad

    def tip_pos(self, data: mujoco.MjData) -> np.ndarray:
        """Tip position in the world frame, m, shape (3,)."""
        return data.site_xpos[self.tip_site].copy()

    def tip_axis(self, data: mujoco.MjData) -> np.ndarray:
        """Unit vector of the tip's tube axis in the world frame, shape (3,)."""
        return data.site_xmat[self.tip_site].reshape(3, 3)[:, 2].copy()

    def length(self, data: mujoco.MjData) -> float:
        """Backbone length from the base face to the tip face, m.

        Base face to the first centre, the centre-to-centre polyline, the last centre to the tip
        face: ``sum(2 r_n) - sum(contraction)``, since every centre distance is exactly
        ``r_j + r_{j+1}`` less its slide. Pure rolling keeps it constant.
        """
        return self.rest_length_m + float(data.qpos[self.slide_qpos].sum())

    # --- write --------------------------------------------------------------------------
    def set_rolling_angles(self, data: mujoco.MjData, theta: np.ndarray) -> None:
        """Set joint angles so that joint j rolls by ``theta[j, axis]`` under pure rolling.

        ``theta`` has shape (J, A) or (J,) (applied to the last axis, y: bending in the x-z
        notch plane). Hinge a takes ``theta / (1 + rho)`` and hinge b ``rho theta / (1 + rho)``.
        Call ``mujoco.mj_forward`` afterwards.
        """
        th = np.asarray(theta, dtype=float)
        if th.ndim == 1:
            full = np.zeros(self.hinge_a_qpos.shape)
            full[:, -1] = th
            th = full
        rho = self.radius_ratio[:, None]
        data.qpos[self.hinge_a_qpos] = th / (1.0 + rho)
        data.qpos[self.hinge_b_qpos] = rho * th / (1.0 + rho)
