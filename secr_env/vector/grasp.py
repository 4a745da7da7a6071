"""The grasp task of :class:`~secr_env.envs.grasp.GraspEnv`, vectorised over K worlds.

:class:`BatchedGraspTask` computes the observation, reward terms, termination, success and
``info`` of every world at once from a :class:`~secr_env.vector.state.BatchState`, with numpy
over arrays instead of one Python call chain per world. It keeps the per-world task state
(object, release, hold, last actions, step count) in arrays; a world's reset is the single
environment's own code, whose result :meth:`BatchedGraspTask.load_world` reads in.

It does what ``GraspEnv.step`` (with gymnasium's ``TimeLimit``) does, in the same floating
point operations in the same order, so on the same physics state it gives the same values
(tested against the single environment, bit for bit, on the ``cpu`` backend).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from secr_env.envs.grasp import HELD_MAX_DISPLACEMENT_M, MAX_CONTACTS, GraspEnv
from secr_env.model import names as nm
from secr_env.tasks.grasp import CONTACT_SENSOR_SLOTS, OBJECTS, distance_m
from secr_env.vector.state import BatchState


def _row_sums(x: np.ndarray) -> np.ndarray:
    """Sum of each row as numpy sums one 1-D array (pairwise): fancy indexing can return a
    Fortran-ordered array, whose row sums numpy adds in another order."""
    return np.ascontiguousarray(x).sum(axis=1)


#: Reward terms in the order GraspEnv sums them.
TERMS = ("contact", "drop", "held", "control")


class BatchedGraspTask:
    """Grasp task state and step arithmetic of K worlds.

    Args:
        worlds: the K unwrapped single environments (one scene layout, same keyword
            arguments); world 0 supplies the indices, weights and bounds.
        max_episode_steps: the time limit (steps) of ``gym.make``'s ``TimeLimit``, or None.
    """

    def __init__(self, worlds: list[GraspEnv], max_episode_steps: int | None) -> None:
        w0 = worlds[0]
        k = len(worlds)
        self.k = k
        self.max_episode_steps = max_episode_steps
        self.observation_mode = w0.observation_mode
        self.weights = dict(w0._weights)
        self.grasp_time_s = w0.grasp_time_s
        self.episode_s = w0.grasp_time_s + w0.hold_time_s
        idx = w0.idx
        self._hinge_a, self._hinge_b = idx.hinge_a_qpos.ravel(), idx.hinge_b_qpos.ravel()
        self._hinge_a_dof, self._hinge_b_dof = idx.hinge_a_dof.ravel(), idx.hinge_b_dof.ravel()
        self._slide_qpos, self._slide_dof = idx.slide_qpos, idx.slide_dof
        self._tendon, self._tip = idx.tendon, idx.tip_site
        self._tensions = idx.tensions_from_forces
        self._rest_length = idx.rest_length_m
        self._setpoint_scale = w0._setpoint_scale
        self._low, self._high = w0.observation_space.low, w0.observation_space.high
        handles = [w0.objects[n] for n in OBJECTS]
        self._obj_body = np.array([h.body for h in handles])
        self._obj_geom = np.array([h.geom for h in handles])
        self._obj_qvel = np.array([h.qvel for h in handles])
        self.weld_ids = np.array([h.weld for h in handles])
        self._robot_geoms = w0._robot_geoms
        # Contact sensors (add_contact_sensors), where the scene has them: sensordata address
        # of each object's robot and any-partner sensor.
        m = w0.model

        def sensor_adr(partner: str) -> np.ndarray:
            names = [nm.object_contact_sensor(n, partner) for n in OBJECTS]
            return np.array([m.sensor_adr[m.sensor(name).id] for name in names])

        try:
            self._sensor_robot, self._sensor_any = sensor_adr("robot"), sensor_adr("any")
        except KeyError:
            self._sensor_robot = self._sensor_any = None
        self._names = np.array(OBJECTS, dtype=object)
        # per-world task state
        self.active = np.zeros(k, dtype=int)
        self.start_pos = np.zeros((k, 3))
        self.half_extents = np.zeros((k, 3))
        self.released = np.zeros(k, dtype=bool)
        self.held = np.ones(k, dtype=bool)
        self.release_z = np.zeros(k)
        self.release_pos = np.zeros((k, 3))
        self.last_action = np.full((k, 3), -1.0)
        self.prev_action = np.full((k, 3), -1.0)
        self.elapsed = np.zeros(k, dtype=int)

    def load_world(self, i: int, world: GraspEnv, elapsed: int = 0) -> None:
        """Take world ``i``'s task state from its single environment (after its reset)."""
        h = world.objects[world.active]
        self.active[i] = OBJECTS.index(world.active)
        self.start_pos[i] = world._start_pos
        self.half_extents[i] = world.model.geom_aabb[h.geom, 3:]
        self.released[i] = world.released
        self.held[i] = world.held_since_release
        self.release_z[i] = world.release_z
        self.release_pos[i] = world.release_pos
        self.last_action[i] = world._last_action
        self.prev_action[i] = world._prev_action
        self.elapsed[i] = elapsed

    # --- one control step ------------------------------------------------------------------
    def releasing(self, ids: np.ndarray, time: np.ndarray) -> np.ndarray:
        """Of worlds ``ids``, those whose support is taken away after this step."""
        due = ~self.released[ids] & (time[ids] >= self.grasp_time_s - 1e-9)
        return ids[due]

    def step(
        self,
        ids: np.ndarray,
        s: BatchState,
        actions: np.ndarray,
        setpoints: np.ndarray,
        unstable: np.ndarray,
        released_now: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Task step of worlds ``ids`` after their physics step.

        Args:
            ids: stepped worlds, int, (n,).
            s: the state of all K worlds (rows ``ids`` are read).
            actions: the clipped actions of worlds ``ids``, float64, (n, 3).
            setpoints: their servo set-points after the step, rad, (n, 3).
            unstable: worlds ``ids`` whose simulation diverged, bool, (n,).
            released_now: worlds (of ``ids``) whose support was just taken away.

        Returns:
            ``obs`` (n, obs_dim) float32, ``reward`` (n,), ``terminated`` (n,),
            ``truncated`` (n,), and the ``info`` entries as (n, ...) arrays.
        """
        w = self.weights
        self.prev_action[ids], self.last_action[ids] = self.last_action[ids], actions
        if released_now.size:
            body = self._obj_body[self.active[released_now]]
            self.released[released_now] = True
            self.release_z[released_now] = s.xpos[released_now, body, 2]
            self.release_pos[released_now] = s.xpos[released_now, body]
        active = self.active[ids]
        body = self._obj_body[active]
        pos = s.xpos[ids, body]
        released = self.released[ids]
        n, force, other = self._contacts(ids, s)
        moved = np.where(released, distance_m(pos, self.release_pos[ids]), 0.0)
        held = released & ~other & (moved < HELD_MAX_DISPLACEMENT_M)
        lost = released & (other | (moved >= HELD_MAX_DISPLACEMENT_M))
        self.held[ids[released & ~held & ~unstable]] = False
        change = self.last_action[ids] - self.prev_action[ids]
        terms = {
            "contact": w["contact"] * np.minimum(n, MAX_CONTACTS) / MAX_CONTACTS,
            "drop": -w["drop"] * moved / HELD_MAX_DISPLACEMENT_M,
            "held": w["held"] * held.astype(float),
            "control": -w["control"] * np.sum(change**2, axis=1),
        }
        success = released & self.held[ids] & ~unstable
        terminated = lost & ~unstable
        reward = np.zeros(len(ids))
        for name in TERMS:
            terms[name] = np.where(unstable, 0.0, terms[name])
            reward = reward + terms[name]
        self.elapsed[ids] += 1
        truncated = unstable.copy()
        if self.max_episode_steps is not None:
            truncated |= self.elapsed[ids] >= self.max_episode_steps
        obs = self._obs(ids, s, setpoints, n, force)
        if unstable.any():
            obs[unstable] = self._bound(np.nan_to_num(self._raw_obs(ids, s, setpoints, n, force)))[
                unstable
            ]
        z = pos[:, 2]
        info: dict[str, Any] = {
            "is_success": success,
            "tip_pos": s.site_xpos[ids, self._tip],
            "length": self._rest_length + _row_sums(s.qpos[ids][:, self._slide_qpos]),
            "sim_unstable": unstable,
            "time": s.time[ids],
            **{f"reward_{k}": v for k, v in terms.items()},
            "object": self._names[active],
            "object_pos": pos,
            "released": released,
            "contacts": n,
            "contact_force": force,
            "object_drop": np.where(released, np.maximum(0.0, self.release_z[ids] - z), 0.0),
            "object_displacement": moved,
        }
        return obs, reward, terminated, truncated, info

    def sensor_overflow(self, ids: np.ndarray, s: BatchState) -> bool:
        """Whether a world of ``ids`` has more robot contacts than its sensor's force slots
        (the contact lists must then be read instead)."""
        if s.sensordata is None or self._sensor_robot is None:
            return False
        found = s.sensordata[ids, self._sensor_robot[self.active[ids]]]
        return bool(np.any(found > CONTACT_SENSOR_SLOTS))

    def _contacts(
        self, ids: np.ndarray, s: BatchState
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per world of ``ids``: robot-object contacts (int), their total normal force (N) and
        whether the object touches anything else (GraspEnv._scan_contacts)."""
        if s.sensordata is not None and self._sensor_robot is not None:
            return self._sensor_contacts(ids, s)
        k = self.k
        cw = s.contact_world
        g = s.contact_geom
        obj = self._obj_geom[self.active[cw]]
        first = g[:, 0] == obj
        touching = first | (g[:, 1] == obj)
        partner = np.where(first, g[:, 1], g[:, 0])
        robot = touching & self._robot_geoms[partner]
        rw = cw[robot]
        # bincount adds in contact order, as the single env's loop does.
        n = np.bincount(rw, minlength=k)[ids]
        force = np.bincount(rw, weights=np.abs(s.contact_normal_force[robot]), minlength=k)
        force = force.astype(np.float64, copy=False)[ids]  # bincount of nothing gives int64
        other = np.bincount(cw[touching & ~robot], minlength=k)[ids] > 0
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
        rows = sd[ids]
        m = np.arange(len(ids))
        n = rows[m, adr].astype(np.int64)
        force = np.zeros(len(ids))
        for j in range(min(int(n.max(initial=0)), CONTACT_SENSOR_SLOTS)):
            # slot j: found, then the force in the contact frame (normal first)
            force = force + np.where(j < n, np.abs(rows[m, adr + 4 * j + 1]), 0.0)
        other = rows[m, self._sensor_any[active]].astype(np.int64) > n
        return n, force, other

    def _raw_obs(
        self, ids: np.ndarray, s: BatchState, setpoints: np.ndarray, n: np.ndarray, f: np.ndarray
    ) -> np.ndarray:
        m = len(ids)
        active = self.active[ids]
        one_hot = np.zeros((m, len(OBJECTS)))
        one_hot[np.arange(m), active] = 1.0
        frac = np.minimum(s.time[ids] / self.episode_s, 1.0)
        released = self.released[ids].astype(float)
        if self.observation_mode == "object":
            cols = [self.start_pos[ids], self.half_extents[ids], one_hot, released, frac]
            return np.concatenate([c.reshape(m, -1) for c in cols], axis=1)
        q, v = s.qpos[ids], s.qvel[ids]
        body = self._obj_body[active]
        qv = self._obj_qvel[active][:, None] + np.arange(3)
        cols = [
            q[:, self._hinge_a] + q[:, self._hinge_b],
            v[:, self._hinge_a_dof] + v[:, self._hinge_b_dof],
            -q[:, self._slide_qpos],
            -v[:, self._slide_dof],
            s.ten_length[ids][:, self._tendon],
            self._setpoint_scale * setpoints - 1.0,
            self._tensions(s.actuator_force[ids]),
            s.site_xpos[ids, self._tip],
            s.site_xmat[ids, self._tip, 2::3],
            s.xpos[ids, body],
            s.xquat[ids, body],
            np.take_along_axis(v, qv, axis=1),
            self.half_extents[ids],
            one_hot,
            np.minimum(n, MAX_CONTACTS) / MAX_CONTACTS,
            f,
            released,
            frac,
        ]
        return np.concatenate([c.reshape(m, -1) for c in cols], axis=1)

    def _bound(self, obs: np.ndarray) -> np.ndarray:
        return np.minimum(np.maximum(obs, self._low), self._high).astype(np.float32)

    def _obs(
        self, ids: np.ndarray, s: BatchState, setpoints: np.ndarray, n: np.ndarray, f: np.ndarray
    ) -> np.ndarray:
        return self._bound(self._raw_obs(ids, s, setpoints, n, f))
