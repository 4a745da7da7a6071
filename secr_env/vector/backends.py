"""Batched physics backends: advance K worlds by one control step in one call.

A backend steps the MuJoCo state of K :class:`~secr_env.sim.simulation.Simulation` worlds. It
keeps the worlds' state between steps, reading a world's ``MjData`` only after it was reset or
edited (:meth:`PhysicsBackend.models_changed`, :meth:`PhysicsBackend.upload`), runs
``frame_skip`` physics steps for all of them at once, and returns what the tasks read as one
:class:`~secr_env.sim.state.BatchState` (:meth:`PhysicsBackend.batch_state`);
:meth:`PhysicsBackend.write_back` copies one world's state into its ``MjData`` on request.

* :class:`CpuBackend` uses ``mujoco.batch.Batch`` (MuJoCo's C++ thread pool, persistent: one
  ``MjData`` per world, with each world on its own ``MjModel``). It is bit-identical to
  ``mj_step`` on each world, at any thread count.
* :class:`WarpBackend` uses MuJoCo Warp (``pip install 'secr-env[warp]'``) on a CUDA device or
  Warp's CPU device. It computes in float32 on the GPU kernels' algorithms, so it matches C
  MuJoCo only to a tolerance.

A world whose step raised a MuJoCo warning (divergence, full contact buffer, ...) or error is
reported as failed. Where the backend can put the world's state from before the step back
(:attr:`PhysicsBackend.exact_fallback`: ``cpu``), the caller re-runs that control step serially
with the single environment's code, which reproduces its divergence handling exactly.
"""

from __future__ import annotations

import dataclasses
import os
import warnings
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from secr_env.sim.simulation import Simulation
from secr_env.sim.state import DENSE, BatchState
from secr_env.vector.diagnostics import cylinder_multiccd_pairs

_INTEGRATION = mujoco.mjtState.mjSTATE_INTEGRATION

#: Backend names accepted by :class:`~secr_env.vector.env.BatchedVectorEnv`.
BACKENDS = ("cpu", "warp")


def _check_nthread(nthread: int | None) -> int:
    if nthread is None:
        return os.cpu_count() or 1
    if isinstance(nthread, bool) or not isinstance(nthread, (int, np.integer)) or nthread < 1:
        raise ValueError(f"invalid nthread={nthread!r}: allowed an integer >= 1 or None (all)")
    return int(nthread)


class PhysicsBackend:
    """Interface of a batched backend over the worlds ``sims`` (all of one scene layout)."""

    name = ""

    def __init__(self, sims: Sequence[Simulation]) -> None:
        if len(sims) < 1:
            raise ValueError("invalid number of worlds 0: allowed >= 1")
        self.sims = list(sims)
        self.frame_skip = sims[0].frame_skip

    #: Whether :meth:`restore` can put a failed world's state from before the step into its
    #: ``MjData``, so that the step can be re-run serially in C MuJoCo.
    exact_fallback = False

    def models_changed(self, ids: Sequence[int] | np.ndarray) -> None:
        """Worlds ``ids`` were reset or edited (model or state): the next step reads them
        from their ``MjModel`` and ``MjData``."""

    def step(self, ids: np.ndarray, ctrl: np.ndarray) -> np.ndarray:
        """Advance worlds ``ids`` (sorted, unique) by ``frame_skip`` physics steps.

        Args:
            ids: world indices, int, shape (n,).
            ctrl: full ``ctrl`` vector of each of those worlds, shape (n, nu).

        Returns:
            ``ok``, bool, shape (n,): False where the world raised a MuJoCo warning or error
            (or, without warnings, turned non-finite).
        """
        raise NotImplementedError

    def write_back(self, i: int) -> None:
        """Copy world ``i``'s current state (and derived fields) into its ``MjData``."""
        raise NotImplementedError

    def restore(self, i: int) -> None:
        """Put world ``i``'s state from before the last step into its ``MjData`` (backends
        with :attr:`exact_fallback`); the next step reads the world from it again."""
        raise NotImplementedError(f"backend {self.name!r} cannot restore a world")

    def upload(self, ids: Sequence[int] | np.ndarray, names: Sequence[str]) -> None:
        """Take fields ``names`` of worlds ``ids`` from their ``MjData`` (the task changed
        them, e.g. opened the support's clamp)."""

    def batch_state(self) -> BatchState:
        """The state of all worlds after the last :meth:`step`. Its arrays may be views of
        the backend's memory, valid until the next step and possibly read-only (use
        :meth:`BatchState.copy` to keep or edit them)."""
        raise NotImplementedError

    def close(self) -> None:
        """Release threads and device memory."""


class CpuBackend(PhysicsBackend):
    """``mujoco.batch`` on ``nthread`` threads (default: all cores), bit-identical to C MuJoCo.

    Args:
        sims: the worlds.
        nthread: threads of the batch's pool, including the caller's; None = ``os.cpu_count()``.
    """

    name = "cpu"
    exact_fallback = True

    def __init__(self, sims: Sequence[Simulation], nthread: int | None = None) -> None:
        super().__init__(sims)
        self.nthread = _check_nthread(nthread)
        from mujoco import batch as mj_batch

        self._batch_mod = mj_batch
        # persistent=True: one MjData per world, so contacts and constraint forces (arena
        # fields the batch cannot bind) come back whole with get_data().
        self._batch = mj_batch.Batch(sims[0].model, len(sims), self.nthread, persistent=True)
        self._batch.set_models([s.model for s in self.sims])
        self._state = self._batch.state  # (K, nstate) mjSTATE_INTEGRATION rows
        self._ctrl = self._batch.bind("ctrl")
        self._warning = self._batch.warning  # (K, mjNWARNING, [lastinfo, number]), writable
        self._models_dirty = False
        self._dirty = np.ones(len(sims), dtype=bool)
        # Output fields are copied out after every call from their registration on.
        self._binds = {name: self._batch.bind(name) for name in _BOUND_FIELDS}
        self._before: tuple[np.ndarray, np.ndarray] | None = None

    def models_changed(self, ids: Sequence[int] | np.ndarray) -> None:
        # The batch reads the caller models but must be told again after one was edited.
        if len(ids):
            self._models_dirty = True
            self._dirty[np.asarray(ids, dtype=int)] = True

    def upload(self, ids: Sequence[int] | np.ndarray, names: Sequence[str]) -> None:
        rows = np.asarray(ids, dtype=int)
        for name in names:
            view = self._batch.bind(name)
            view[rows] = np.stack([getattr(self.sims[i].data, name) for i in rows]).reshape(
                view[rows].shape
            )

    def restore(self, i: int) -> None:
        if self._before is None:
            raise RuntimeError("restore() before a step")
        ids, rows = self._before
        s = self.sims[i]
        mujoco.mj_setState(s.model, s.data, rows[int(np.searchsorted(ids, i))], _INTEGRATION)
        self._dirty[i] = True

    def batch_state(self) -> BatchState:
        # Views of the batch's rows and outputs, as the single env's state is of its MjData:
        # valid until the next step, read-only where the batch's outputs are.
        return BatchState(
            **self._binds,  # the dense fields and sensordata (the contacts come from sensors)
            contact_world=np.zeros(0, dtype=np.int64),
            contact_geom=np.zeros((0, 2), dtype=np.int64),
            contact_normal_force=np.zeros(0),
        )

    def step(self, ids: np.ndarray, ctrl: np.ndarray) -> np.ndarray:
        if self._models_dirty:
            self._batch.set_models([s.model for s in self.sims])
            self._models_dirty = False
        fresh = ids[self._dirty[ids]]
        for i in fresh:
            s = self.sims[i]
            mujoco.mj_getState(s.model, s.data, self._state[i], _INTEGRATION)
        self._dirty[fresh] = False
        self._before = (np.array(ids), self._state[np.asarray(ids)])  # fancy indexing: a copy
        self._ctrl[ids] = ctrl
        # Zeroed per call: a warning during this call then shows as a count >= 1 (a divergence
        # resets MjData, counters included, before counting, so totals alone could hide it).
        self._warning[ids] = 0
        sel = None if len(ids) == len(self.sims) else np.asarray(ids, dtype=np.int32)
        failed = np.zeros(len(ids), dtype=bool)
        try:
            self._batch.step(sel, nstep=self.frame_skip)
        except self._batch_mod.SimulationError as exc:
            failed = np.isin(ids, exc.ids)
        warned = self._warning[ids, :, 1].any(axis=1)
        return ~(failed | warned)

    def write_back(self, i: int) -> None:
        if self._dirty[i]:
            return  # reset, restored or edited since: its MjData is the current state
        s = self.sims[i]
        before = s.warning_numbers()
        self._batch.get_data(i, s.data)
        # No warning happened in this call: keep the world's own counters, as mj_step would.
        s.set_warning_numbers(before)

    def close(self) -> None:
        self._batch = None


class _HostArray:
    """A device array, copied to the host on first use and then reused."""

    _host: np.ndarray | None

    def __init__(self, array: Any) -> None:
        self._array, self._host = array, None
        self.shape, self.dtype = array.shape, array.dtype

    def numpy(self) -> np.ndarray:
        if self._host is None:
            self._host = self._array.numpy()
        return self._host


class _HostView:
    """Read-only host view of a MuJoCo Warp ``Data`` after one step.

    ``mujoco_warp.get_data_into`` reads every array of all worlds to extract one world; through
    this view each array crosses to the host once per step instead of once per world.
    """

    _cache: dict[str, Any]

    def __init__(self, obj: Any, array_type: type) -> None:
        self._obj, self._array_type, self._cache = obj, array_type, {}

    def __getattr__(self, name: str) -> Any:
        cache = self.__dict__["_cache"]
        if name not in cache:
            value = getattr(self._obj, name)
            if isinstance(value, self._array_type):
                value = _HostArray(value)
            elif dataclasses.is_dataclass(value) and not isinstance(value, type):
                value = _HostView(value, self._array_type)
            cache[name] = value
        return cache[name]


#: MjData fields the resident cpu backend binds (state views and outputs of every call).
_BOUND_FIELDS = (*DENSE, "sensordata")
#: MjData fields that make up a world's state on the device (with ``time`` and ``ctrl``).
_STATE_FIELDS = ("qpos", "qvel", "act", "qacc_warmstart", "mocap_pos", "mocap_quat", "eq_active")


class WarpBackend(PhysicsBackend):
    """MuJoCo Warp on ``device`` (``"cuda:0"``, ``"cpu"``, or None for Warp's default).

    All worlds share one device model. Fields the single environment randomises per world
    (which object is active: the object bodies' positions in the free body, masses, inertias
    and the constants that follow them; sizes and collision bounds) are batched per world, so
    each world can hold its own object. Collision
    filters (``geom_contype``/``geom_conaffinity``) cannot differ between worlds in MuJoCo Warp;
    worlds whose filters differ (an edited model) raise ``NotImplementedError``.

    On a CUDA device the ``frame_skip`` physics steps are captured once as a CUDA graph.
    MuJoCo Warp has no warning counters: a world is reported failed when its state is not
    finite, and is then re-stepped serially in C MuJoCo.

    Contacts: with multiccd on (the envs' default), MuJoCo Warp 4.0's multi-contact for a pair
    of cylinders (disk on disk, disk on the grasp cylinder) finds other contacts than C MuJoCo,
    so the two diverge in such contacts; with ``multiccd=False`` they agree (measurements:
    ``docs/benchmarks.md``, ``benchmarks/bench_warp_agreement.py``). Building this backend on
    a model with cylinder-cylinder pairs and multiccd on warns
    (:func:`~secr_env.vector.diagnostics.cylinder_multiccd_pairs`).
    """

    name = "warp"
    #: MjModel fields that may differ between worlds (batched on the device).
    PER_WORLD_FIELDS = (
        "body_pos",
        "body_mass",
        "body_inertia",
        "body_invweight0",
        "body_subtreemass",
        "dof_invweight0",
        "geom_size",
        "geom_aabb",
        "geom_rbound",
    )
    #: Per-world MjModel fields that MuJoCo Warp shares between worlds.
    SHARED_FIELDS = ("geom_contype", "geom_conaffinity")

    def __init__(
        self,
        sims: Sequence[Simulation],
        device: str | None = None,
        nconmax: int | None = None,
        njmax: int | None = None,
    ) -> None:
        super().__init__(sims)
        try:
            import mujoco_warp as mjw
            import warp as wp
        except ImportError as exc:
            raise ImportError(
                "backend='warp' needs MuJoCo Warp: pip install 'secr-env[warp]' "
                f"(mujoco-warp matching mujoco {mujoco.__version__}, warp-lang); {exc}"
            ) from exc
        self.wp, self.mjw = wp, mjw
        types = mjw._src.types  # noqa: SLF001 - the contact kinds get_data_into exports
        self._exported_contacts = int(types.ContactType.CONSTRAINT | types.ContactType.PASSIVE)
        self.device = wp.get_device(device)
        # Our models ask C MuJoCo for dense Jacobians (faster for the serial chain); MuJoCo
        # Warp allows dense only up to nv = 60, so these worlds (and their serial fallback)
        # use MuJoCo's automatic choice.
        for sim in sims:
            sim.model.opt.jacobian = int(mujoco.mjtJacobian.mjJAC_AUTO)
            mujoco.mj_forward(sim.model, sim.data)  # constraint Jacobians in the new layout
        m0, d0 = sims[0].model, sims[0].data
        k = len(sims)
        self._k = k
        pairs = cylinder_multiccd_pairs(m0)
        if pairs:
            warnings.warn(
                f"backend='warp' with multiccd on and {len(pairs)} cylinder-cylinder collision "
                f"pairs (e.g. {pairs[0]}): MuJoCo Warp's cylinder multi-contact finds other "
                "contacts than C MuJoCo (see WarpBackend); make the envs with multiccd=False "
                "for results that agree with the cpu backend",
                UserWarning,
                stacklevel=3,
            )
        with wp.ScopedDevice(self.device):
            try:
                self._m = mjw.put_model(m0, batch_sizes=dict.fromkeys(self.PER_WORLD_FIELDS, k))
            except NotImplementedError as exc:
                raise NotImplementedError(
                    f"backend='warp': MuJoCo Warp does not support this model: {exc}"
                ) from exc
            # Contact and constraint capacity per world: a wrapped object touches many disks.
            self._d = mjw.put_data(
                m0,
                d0,
                nworld=k,
                nconmax=nconmax if nconmax is not None else 64,
                njmax=njmax if njmax is not None else 512,
            )
        self._graph: Any = None
        self._host: _HostView | None = None
        self._time = np.array([sim.data.time for sim in sims])  # float64, as C MuJoCo's
        self._dirty = np.ones(k, dtype=bool)  # state to be read from MjData
        self._upload_models()

    # --- model ----------------------------------------------------------------------------
    def _upload_models(self) -> None:
        models = [s.model for s in self.sims]
        for name in self.SHARED_FIELDS:
            ref = getattr(models[0], name)
            for i, m in enumerate(models[1:], start=1):
                if not np.array_equal(getattr(m, name), ref):
                    raise NotImplementedError(
                        f"backend='warp': per-world {name} (world 0 and world {i} differ) is "
                        "not supported: MuJoCo Warp shares collision filters between worlds; "
                        "edit every world's model alike"
                    )
        shared = getattr(self._m, self.SHARED_FIELDS[0]).numpy()
        if not np.array_equal(shared, models[0].geom_contype):
            for name in self.SHARED_FIELDS:
                getattr(self._m, name).assign(getattr(models[0], name))
            self._graph = None
        for name in self.PER_WORLD_FIELDS:
            arr = getattr(self._m, name)
            like = arr.numpy()  # (K, n, ...) with vector types expanded
            host = np.stack([getattr(m, name) for m in models]).astype(like.dtype)
            arr.assign(host.reshape(like.shape))

    # --- stepping -------------------------------------------------------------------------
    def _gather(self, name: str, ids: np.ndarray, values: np.ndarray | None = None) -> None:
        arr = getattr(self._d, name)
        host = arr.numpy()
        if values is None:
            for i in ids:
                host[i] = getattr(self.sims[i].data, name).reshape(host[i].shape)
        else:
            host[ids] = values.reshape(host[ids].shape)
        arr.assign(host)

    def _substeps(self) -> None:
        for _ in range(self.frame_skip):
            self.mjw.step(self._m, self._d)

    def models_changed(self, ids: Sequence[int] | np.ndarray) -> None:
        if len(ids):
            self._upload_models()
            self._dirty[np.asarray(ids, dtype=int)] = True

    def upload(self, ids: Sequence[int] | np.ndarray, names: Sequence[str]) -> None:
        with self.wp.ScopedDevice(self.device):
            for name in names:
                self._gather(name, np.asarray(ids, dtype=int))

    def step(self, ids: np.ndarray, ctrl: np.ndarray) -> np.ndarray:
        wp = self.wp
        with wp.ScopedDevice(self.device):
            # The device holds every world's state; only worlds reset since the last step
            # are read from their MjData.
            fresh = ids[self._dirty[ids]]
            if fresh.size:
                for name in _STATE_FIELDS:
                    self._gather(name, fresh)
                self._time[fresh] = [self.sims[i].data.time for i in fresh]
                self._dirty[fresh] = False
            self._gather("ctrl", ids, ctrl)
            t = self._d.time.numpy()
            t[ids] = self._time[ids]
            self._d.time.assign(t)
            # Warp keeps time in float32; the tasks compare time with thresholds (release at
            # grasp_time_s), so the worlds get C MuJoCo's float64 sum instead (the same adds
            # in the same order as mj_step's, one world or all at once).
            dt = float(self.sims[0].model.opt.timestep)
            ti = self._time[ids]
            for _ in range(self.frame_skip):
                ti = ti + dt
            self._time[ids] = ti
            if self.device.is_cuda:
                if self._graph is None:
                    with wp.ScopedCapture() as cap:
                        self._substeps()
                    self._graph = cap.graph
                wp.capture_launch(self._graph)
            else:
                self._substeps()
            wp.synchronize_device(self.device)
        qpos, qvel = self._d.qpos.numpy()[ids], self._d.qvel.numpy()[ids]
        ok = np.isfinite(qpos).all(axis=1) & np.isfinite(qvel).all(axis=1)
        self._host = _HostView(self._d, wp.array)
        return ok

    def batch_state(self) -> BatchState:
        h = self._host
        if h is None:
            raise RuntimeError("batch_state() before the first step")
        k = self._k
        d = self._d
        # As mujoco_warp.get_data_into exports them: the contacts of the constraint and
        # passive types, within the buffer. Only the filled rows (and, of the constraint
        # forces, the filled columns) are copied: on a GPU they cross PCIe every step.
        nacon = min(int(d.nacon.numpy()[0]), d.contact.worldid.shape[0])
        kind = d.contact.type[:nacon].numpy()
        keep = (kind & self._exported_contacts) != 0
        world = d.contact.worldid[:nacon].numpy()[keep]
        order = np.argsort(world, kind="stable")
        world = world[order].astype(np.int64)
        geom = d.contact.geom[:nacon].numpy()[keep][order].astype(np.int64)
        adr = d.contact.efc_address[:nacon].numpy()[keep, 0][order]
        nefc = min(int(d.nefc.numpy().max(initial=0)), d.efc.force.shape[1])
        efc_force = d.efc.force[:, :nefc].numpy() if nefc else np.zeros((k, 1))
        normal = np.where(adr >= 0, efc_force[world, np.clip(adr, 0, max(nefc - 1, 0))], 0.0)

        def f64(name: str, *shape: int) -> np.ndarray:
            return getattr(h, name).numpy().astype(np.float64).reshape(k, *shape)

        m = self.sims[0].model
        return BatchState(
            time=self._time.copy(),
            qpos=f64("qpos", m.nq),
            qvel=f64("qvel", m.nv),
            xpos=f64("xpos", m.nbody, 3),
            xquat=f64("xquat", m.nbody, 4),
            xmat=f64("xmat", m.nbody, 9),
            site_xpos=f64("site_xpos", m.nsite, 3),
            site_xmat=f64("site_xmat", m.nsite, 9),
            ten_length=f64("ten_length", m.ntendon),
            actuator_force=f64("actuator_force", m.nu),
            contact_world=world,
            contact_geom=geom,
            contact_normal_force=normal.astype(np.float64),
        )

    def write_back(self, i: int) -> None:
        if self._dirty[i]:
            return  # reset or edited since: its MjData is the current state
        if self._host is None:
            raise RuntimeError("write_back() before the first step")
        s = self.sims[i]
        self.mjw.get_data_into(s.data, s.model, self._host, world_id=i)
        s.data.time = self._time[i]
        # get_data_into fills contact.geom but not the geom1/geom2 aliases the tasks read.
        c = s.data.contact
        if s.data.ncon:
            c.geom1[:] = c.geom[:, 0]
            c.geom2[:] = c.geom[:, 1]

    def close(self) -> None:
        self._graph = self._host = None
        self._m = self._d = None


def make_backend(name: str, sims: Sequence[Simulation], **options: Any) -> PhysicsBackend:
    """The backend ``name`` (one of :data:`BACKENDS`) over ``sims``; ``options`` go to it."""
    if name == "cpu":
        allowed = {"nthread"}
        cls: type[PhysicsBackend] = CpuBackend
    elif name == "warp":
        allowed = {"device", "nconmax", "njmax"}
        cls = WarpBackend
    else:
        raise ValueError(f"invalid backend={name!r}: allowed one of {list(BACKENDS)}")
    bad = sorted(set(options) - allowed)
    if bad:
        raise ValueError(
            f"invalid backend option(s) {bad} for backend={name!r}: allowed {sorted(allowed)}"
        )
    return cls(sims, **options)
