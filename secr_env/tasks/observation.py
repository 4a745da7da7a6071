"""Observation layouts (which index holds which quantity) and the robot's observation.

An :class:`ObservationLayout` is the one table of an environment's observation vector: named
fields, in order, each with its size and bounds. Environments build their ``observation_space``
from it and policies read fields by name (``layout.slice("tip_pos_world_m")``) instead of
index arithmetic.

:class:`RobotObservation` computes the robot part of every environment's observation as array
code over K worlds (a single environment is K = 1), from a
:class:`~secr_env.sim.state.BatchState`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from secr_env.model.params import RobotParams
from secr_env.sim.robot import RobotIndex
from secr_env.sim.state import BatchState

# Observation bounds (finite, so the Box is bounded): rates are clipped to these.
MAX_RATE_RAD_S = 50.0
MAX_CONTRACTION_RATE_M_S = 1.0
MAX_POS_M = 1.0


@dataclass(frozen=True)
class ObsField:
    """One named block of an observation vector, with its bounds (float64, shape (size,))."""

    name: str
    low: np.ndarray
    high: np.ndarray

    @property
    def size(self) -> int:
        return int(self.low.size)


def field(
    name: str,
    low: float | Sequence[float] | np.ndarray,
    high: float | np.ndarray,
    size: int | None = None,
) -> ObsField:
    """An :class:`ObsField`; scalar bounds are repeated ``size`` times."""
    lo = np.asarray(low, dtype=float).reshape(-1)
    hi = np.asarray(high, dtype=float).reshape(-1)
    n = size if size is not None else max(lo.size, hi.size)
    lo = np.broadcast_to(lo, (n,)).copy() if lo.size == 1 else lo
    hi = np.broadcast_to(hi, (n,)).copy() if hi.size == 1 else hi
    if lo.shape != (n,) or hi.shape != (n,):
        raise ValueError(f"observation field {name!r}: bounds of size {lo.size}, {hi.size} != {n}")
    return ObsField(name, lo, hi)


@dataclass(frozen=True)
class ObservationLayout:
    """The fields of an observation vector, in order."""

    fields: tuple[ObsField, ...]

    def __post_init__(self) -> None:
        names = [f.name for f in self.fields]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate observation field names in {names}")

    def __add__(self, other: ObservationLayout) -> ObservationLayout:
        return ObservationLayout(self.fields + other.fields)

    def __len__(self) -> int:
        return sum(f.size for f in self.fields)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)

    def slice(self, name: str) -> slice:
        """Where field ``name`` lies in the observation vector."""
        start = 0
        for f in self.fields:
            if f.name == name:
                return slice(start, start + f.size)
            start += f.size
        raise KeyError(f"no observation field {name!r}: the fields are {list(self.names)}")

    @property
    def low(self) -> np.ndarray:
        return np.concatenate([f.low for f in self.fields]) if self.fields else np.zeros(0)

    @property
    def high(self) -> np.ndarray:
        return np.concatenate([f.high for f in self.fields]) if self.fields else np.zeros(0)

    def unpack(self, obs: np.ndarray) -> dict[str, np.ndarray]:
        """The fields of ``obs`` (shape (..., len(self))) by name, as views."""
        obs = np.asarray(obs)
        if obs.shape[-1] != len(self):
            raise ValueError(f"observation of size {obs.shape[-1]}: this layout has {len(self)}")
        return {f.name: obs[..., self.slice(f.name)] for f in self.fields}

    def describe(self) -> str:
        """The table as text: index range, name and size of each field."""
        rows, start = [], 0
        for f in self.fields:
            rows.append(f"{start:4d}-{start + f.size - 1:<4d} {f.name} ({f.size})")
            start += f.size
        return "\n".join(rows)


def robot_layout(params: RobotParams, idx: RobotIndex) -> ObservationLayout:
    """The robot state that every environment observes first (SI units, world frame)."""
    na = len(idx.axes) * params.n_joints
    nj = params.n_joints if params.contraction_joints else 0
    ang = 1.2 * params.notch_angle_rad
    con = np.array(params.max_contraction_m()[:nj]) * 1.2
    return ObservationLayout(
        (
            field("rolling_angle_rad", -ang, ang, na),
            field("rolling_rate_rad_s", -MAX_RATE_RAD_S, MAX_RATE_RAD_S, na),
            # contraction is >= 0; the lower bound allows the joint limit's softness
            field("contraction_m", -0.2 * con, con),
            field("contraction_rate_m_s", -MAX_CONTRACTION_RATE_M_S, MAX_CONTRACTION_RATE_M_S, nj),
            field("tendon_length_m", 0.0, 2.0 * params.length_m(), 3),
            field("servo_setpoint", -1.0, 1.0, 3),
            field("tendon_tension_n", 0.0, params.max_tendon_tension_n(), 3),
            field("tip_pos_world_m", -MAX_POS_M, MAX_POS_M, 3),
            field("tip_axis_world", -1.0, 1.0, 3),
        )
    )


class RobotObservation:
    """The robot part of the observation (:func:`robot_layout`) of K worlds at once.

    Args:
        idx: the robot's indices in the compiled model.
        nq, nv: sizes of ``qpos`` and ``qvel``.
        servo_range_rad: each servo's travel, rad, shape (3,) (normalises the set-points).
    """

    def __init__(self, idx: RobotIndex, nq: int, nv: int, servo_range_rad: np.ndarray) -> None:
        na = idx.hinge_a_qpos.size
        nj = idx.slide_qpos.size
        # Rolling angles and their rates are sums of two joints' [qpos, qvel] entries, the
        # contraction and its rate the negated slides': two gathers, an add and a negation
        # over all worlds. (A matrix product would give the same exact sums but goes through
        # BLAS, whose threads cost more than the product when the physics holds the cores.)
        self._first = np.concatenate(
            (
                idx.hinge_a_qpos.ravel(),
                nq + idx.hinge_a_dof.ravel(),
                idx.slide_qpos,
                nq + idx.slide_dof,
            )
        ).astype(np.intp)
        self._second = np.concatenate(
            (idx.hinge_b_qpos.ravel(), nq + idx.hinge_b_dof.ravel())
        ).astype(np.intp)
        self._n_hinge = 2 * na
        #: Width of the robot observation (:func:`robot_layout`).
        self.size = 2 * (na + nj) + 15
        self._idx = idx
        self._setpoint_scale = 2.0 / np.asarray(servo_range_rad, dtype=float)

    def columns(
        self,
        s: BatchState,
        ids: np.ndarray | slice,
        setpoints_rad: np.ndarray,
        tension_n: np.ndarray | None = None,
    ) -> list[np.ndarray]:
        """The robot observation of worlds ``ids`` as float64 blocks (n, width), in
        :func:`robot_layout` order; their widths add up to :attr:`size`. Arguments as for
        :meth:`__call__`."""
        idx = self._idx
        if tension_n is None:
            tension_n = idx.tensions_from_forces(s.actuator_force[ids])
        state = np.concatenate((s.qpos[ids], s.qvel[ids]), axis=1)
        joints = state[:, self._first]  # angles, rates, then the slides' position and rate
        joints[:, : self._n_hinge] += state[:, self._second]
        slides = joints[:, self._n_hinge :]
        np.negative(slides, out=slides)
        setpoint = self._setpoint_scale * setpoints_rad
        setpoint -= 1.0
        return [
            joints,
            s.ten_length[ids][:, idx.tendon],
            setpoint,
            tension_n,
            s.site_xpos[ids, idx.tip_site],
            s.site_xmat[ids, idx.tip_site, 2::3],
        ]

    def __call__(
        self,
        s: BatchState,
        ids: np.ndarray | slice,
        setpoints_rad: np.ndarray,
        tension_n: np.ndarray | None = None,
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """Robot observation of worlds ``ids``, float64, shape (n, len(robot_layout)).

        Args:
            s: the worlds' state.
            ids: rows of ``s`` to read.
            setpoints_rad: those worlds' servo set-points after the step, rad, (n, 3).
            tension_n: their tendon tensions (N, (n, 3)) if already computed.
            out: write into these columns (n, len(robot_layout)) and return them.
        """
        return np.concatenate(self.columns(s, ids, setpoints_rad, tension_n), axis=1, out=out)
