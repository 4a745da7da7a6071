"""The physics state of K worlds after a control step, as host arrays for the task code.

:class:`BatchState` holds what the tasks read from ``MjData`` (positions, velocities, frames,
tendon lengths, actuator forces, contacts), stacked over worlds in C MuJoCo's layout and in
float64. The ``cpu`` backend fills it from each world's ``MjData``
(:meth:`BatchState.from_datas`); the ``warp`` backend from its device arrays, one host copy per
field for all worlds (:meth:`~secr_env.vector.backends.WarpBackend.batch_state`); a single
environment is the case K = 1 (:meth:`BatchState.from_data`), so one task code serves both.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

#: The per-world ``MjData`` fields of a :class:`BatchState`, each stacked to (K, ...).
DENSE = (
    "time",
    "qpos",
    "qvel",
    "xpos",
    "xquat",
    "xmat",
    "site_xpos",
    "site_xmat",
    "ten_length",
    "actuator_force",
)


_ARRAYS = DENSE[1:]  # the array fields (views of MjData for one world)
_NO_GEOMS = np.zeros((0, 2), dtype=int)
_NO_FORCES = np.zeros(0)
_NO_WORLDS = np.zeros(0, dtype=int)
_NO_GEOMS.flags.writeable = _NO_FORCES.flags.writeable = _NO_WORLDS.flags.writeable = False


def data_views(data: mujoco.MjData) -> dict[str, np.ndarray]:
    """The array fields of a :class:`BatchState` of one world, as (1, ...) views of
    ``data``'s memory (they follow every step and reset of that ``MjData``)."""
    return {name: getattr(data, name)[None] for name in _ARRAYS}


@dataclass
class BatchState:
    """State of K worlds; first axis the world. Positions in m, velocities in SI units.

    Attributes:
        time: simulation time, s, (K,).
        qpos, qvel: (K, nq), (K, nv).
        xpos, xquat, xmat: body frames in the world, (K, nbody, 3), (K, nbody, 4),
            (K, nbody, 9) (row-major 3x3).
        site_xpos, site_xmat: site frames, (K, nsite, 3), (K, nsite, 9) (row-major 3x3).
        ten_length: tendon lengths, m, (K, ntendon).
        actuator_force: actuator forces (here joint torques, N m), (K, nu).
        contact_world: world of each contact, int, (n,), ascending; within a world the
            contacts keep MuJoCo's order.
        contact_geom: the two geoms of each contact, int, (n, 2).
        contact_normal_force: normal force of each contact, N, (n,); 0 for contacts that are
            not in the constraint solver (as ``mj_contactForce`` gives).
        sensordata: (K, nsensordata), or None. Where the grasp scene has its contact sensors
            (:func:`~secr_env.tasks.grasp.add_contact_sensors`) the task reads contacts from
            them, and the contact lists may be empty.
    """

    time: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray
    xpos: np.ndarray
    xquat: np.ndarray
    xmat: np.ndarray
    site_xpos: np.ndarray
    site_xmat: np.ndarray
    ten_length: np.ndarray
    actuator_force: np.ndarray
    contact_world: np.ndarray
    contact_geom: np.ndarray
    contact_normal_force: np.ndarray
    sensordata: np.ndarray | None = None

    @classmethod
    def from_datas(cls, datas: Sequence[mujoco.MjData]) -> BatchState:
        """Stack the worlds' ``MjData`` (elliptic friction cones: the normal force is the
        first row of a contact's constraint force)."""
        worlds, geoms, forces = [], [], []
        for w, d in enumerate(datas):
            n = d.ncon
            if not n:
                continue
            c = d.contact
            adr = c.efc_address
            worlds.append(np.full(n, w))
            geoms.append(np.stack([c.geom1, c.geom2], axis=1))
            forces.append(np.where(adr >= 0, d.efc_force[np.maximum(adr, 0)], 0.0))
        return cls(
            **{name: np.stack([np.asarray(getattr(d, name)) for d in datas]) for name in DENSE},
            contact_world=np.concatenate(worlds) if worlds else np.zeros(0, dtype=int),
            contact_geom=np.concatenate(geoms) if geoms else np.zeros((0, 2), dtype=int),
            contact_normal_force=np.concatenate(forces) if forces else np.zeros(0),
            sensordata=np.stack([d.sensordata for d in datas]),
        )

    @classmethod
    def from_data(
        cls, data: mujoco.MjData, views: dict[str, np.ndarray] | None = None
    ) -> BatchState:
        """One world (K = 1) from its ``MjData``: contacts from the contact list, no sensors.

        ``views``: :func:`data_views` of this ``data``, made once by a caller that reads the
        same ``MjData`` every step (the arrays are views, so they follow the data)."""
        n = data.ncon
        if n:
            c = data.contact
            adr = c.efc_address
            geom = c.geom
            force = np.where(adr >= 0, data.efc_force[np.maximum(adr, 0)], 0.0)
        else:
            geom, force = _NO_GEOMS, _NO_FORCES
        return cls(
            time=np.array([data.time]),
            **(views if views is not None else data_views(data)),
            contact_world=np.zeros(n, dtype=int) if n else _NO_WORLDS,
            contact_geom=geom,
            contact_normal_force=force,
        )

    def copy(self) -> BatchState:
        """A copy whose arrays are this state's, copied (writable, and no longer following
        the memory they were views of)."""
        fields: dict[str, Any] = {
            f.name: None if (v := getattr(self, f.name)) is None else np.array(v)
            for f in dataclasses.fields(self)
        }
        return BatchState(**fields)

    def set_world(self, i: int, data: mujoco.MjData) -> None:
        """Replace world ``i``'s dense fields with ``data``'s (contact lists untouched: use
        with sensors)."""
        for name in DENSE:
            getattr(self, name)[i] = getattr(data, name)
        if self.sensordata is not None:
            self.sensordata[i] = data.sensordata
