"""A gymnasium ``VectorEnv`` whose K worlds are stepped in one batched physics call.

:class:`BatchedVectorEnv` holds K single environments made exactly as ``gym.make(env_id,
**kwargs)`` makes them (same wrappers, same task code, each seeded as ``env.reset(seed=...)``
seeds it) and replaces only their physics stepping: before the K ``env.step`` calls, one batched
call of the chosen backend advances all K worlds by ``frame_skip`` physics steps; each world's
``Simulation.step`` then takes its result instead of stepping itself. Reward, observation,
termination, truncation (time limit), ``info`` and randomisation are the single environment's
own code, so they cannot drift from it. Autoreset, ``info`` batching and seeding are those of
:class:`gymnasium.vector.SyncVectorEnv` (``AutoresetMode.NEXT_STEP``), which this class extends.

Exactness: the ``cpu`` backend is bit-identical to K separate environments. A world whose batched
step raised a MuJoCo warning or error, or whose action the batched path does not recognise, is
stepped serially by the single environment's code, so divergence handling is exact too.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, SyncVectorEnv

from secr_env._checks import check_int
from secr_env.envs.base import RollingDiskEnv
from secr_env.sim.simulation import Simulation
from secr_env.vector.backends import BACKENDS, PhysicsBackend, make_backend


class _Pending:
    """The batched result waiting for world ``i``'s ``Simulation.step`` call."""

    __slots__ = ("ok", "setpoint", "target")

    def __init__(self, target: np.ndarray, setpoint: np.ndarray, ok: bool) -> None:
        self.target, self.setpoint, self.ok = target, setpoint, ok


class BatchedVectorEnv(SyncVectorEnv):
    """K rolling-disk environments, physics stepped in one batched call per control step.

    Args:
        env_id: a registered id, e.g. ``"SECR-Grasp-v0"``.
        num_envs: number of worlds K (>= 1).
        backend: ``"cpu"`` (``mujoco.batch``, all cores, bit-identical) or ``"warp"`` (MuJoCo
            Warp, optional extra ``secr-env[warp]``; CUDA or Warp's CPU device).
        backend_options: for ``"cpu"``: ``nthread`` (default all cores); for ``"warp"``:
            ``device`` (e.g. ``"cuda:0"``, ``"cpu"``), ``nconmax``, ``njmax`` (per world).
        copy: return copies of the batched observations (as ``SyncVectorEnv``).
        **env_kwargs: keyword arguments of ``gym.make`` for every world (``max_episode_steps``,
            ``object``, ``robot``, reward weights, ...).

    Spaces: ``action_space`` is ``Box(-1, 1, (K, 3), float32)``; ``observation_space`` is the
    single environment's, batched to ``(K, obs_dim)``. ``reset(seed=s)`` seeds world ``i`` with
    ``s + i``, as ``SyncVectorEnv`` does. ``metadata["autoreset_mode"]`` is ``NEXT_STEP``: the
    step after an episode ended resets that world and returns its reset observation with reward
    0.

    Raises:
        ValueError: a bad ``num_envs``, ``backend`` or backend option; ``render_mode`` (the
            batched env does not render; render a single env instead).
        NotImplementedError: a feature the backend cannot simulate, named in the message.
    """

    def __init__(
        self,
        env_id: str,
        num_envs: int,
        *,
        backend: str = "cpu",
        backend_options: dict[str, Any] | None = None,
        copy: bool = True,
        **env_kwargs: Any,
    ) -> None:
        num_envs = check_int("num_envs", num_envs, 1)
        if backend not in BACKENDS:
            raise ValueError(f"invalid backend={backend!r}: allowed one of {list(BACKENDS)}")
        if env_kwargs.get("render_mode") is not None:
            raise ValueError(
                f"invalid render_mode={env_kwargs['render_mode']!r} for the batched vector env: "
                "allowed None (render a single gym.make env instead)"
            )
        if backend_options is not None and not isinstance(backend_options, dict):
            raise ValueError(f"invalid backend_options={backend_options!r}: allowed a dict")
        self.env_id = env_id
        self.env_kwargs = dict(env_kwargs)

        def make_world() -> gym.Env:
            return gym.make(env_id, **env_kwargs)

        fns: list[Callable[[], gym.Env]] = [make_world] * int(num_envs)
        super().__init__(fns, copy=copy, autoreset_mode=AutoresetMode.NEXT_STEP)
        self.worlds: list[RollingDiskEnv] = []
        for e in self.envs:
            u = e.unwrapped
            if not isinstance(u, RollingDiskEnv):
                raise ValueError(
                    f"invalid env_id={env_id!r}: allowed a secr_env rolling-disk environment"
                )
            self.worlds.append(u)
        self.sims: list[Simulation] = [w.sim for w in self.worlds]
        self.backend_name = backend
        if (
            backend == "warp"
            and self.num_envs > 1
            and any(getattr(w, "object_choice", None) == "random" for w in self.worlds)
        ):
            super().close()
            raise NotImplementedError(
                "backend='warp' does not support per-world object choice (object='random'): "
                "MuJoCo Warp shares collision filters (geom_contype/geom_conaffinity) between "
                "worlds; pass a fixed object=... (size, mass and pose are still randomised "
                "per world)"
            )
        try:
            self.backend: PhysicsBackend = make_backend(
                backend, self.sims, **(backend_options or {})
            )
        except BaseException:
            super().close()
            raise
        self.metadata["backend"] = backend
        self._pending: list[_Pending | None] = [None] * self.num_envs
        self._serial_steps = [s.step for s in self.sims]
        for i, s in enumerate(self.sims):
            # Only the physics call is replaced; everything around it is the env's own code.
            s.step = self._commit_fn(i)  # type: ignore[method-assign]
        #: worlds stepped serially because their batched step failed (diagnostics).
        self.serial_fallbacks = 0

    # --- physics --------------------------------------------------------------------------
    def _commit_fn(self, i: int) -> Callable[[np.ndarray], bool]:
        sim = self.sims[i]
        serial = self._serial_steps[i]
        venv = self

        def step(target_rad: np.ndarray) -> bool:
            p = venv._pending[i]
            venv._pending[i] = None
            if p is None or not p.ok or not np.array_equal(target_rad, p.target):
                if p is not None:
                    venv.serial_fallbacks += 1
                return serial(target_rad)
            venv.backend.write_back(i)
            sim.setpoint_rad = p.setpoint
            return sim.check_finite()

        return step

    def _batched_physics(self, actions: np.ndarray) -> None:
        """Step every world that will step (not autoresetting) in one backend call."""
        ids = np.flatnonzero(~self._autoreset_envs)
        if ids.size == 0:
            return
        nu = self.sims[0].model.nu
        ctrl = np.empty((ids.size, nu))
        targets, setpoints = [], []
        for row, i in enumerate(ids):
            sim = self.sims[i]
            # What RollingDiskEnv.step and Simulation.step compute before mj_step (same
            # arithmetic, so the same bits); a mismatch is caught in the commit and stepped
            # serially.
            a = np.asarray(actions[i], dtype=np.float64)
            a = np.minimum(np.maximum(a, -1.0), 1.0)
            target = sim.action_to_angle(a)
            setpoint = sim.next_setpoint(target)
            ctrl[row] = sim.data.ctrl
            ctrl[row, sim.idx.actuator] = setpoint
            targets.append(target)
            setpoints.append(setpoint)
        ok = self.backend.step(ids, ctrl)
        for row, i in enumerate(ids):
            self._pending[i] = _Pending(targets[row], setpoints[row], bool(ok[row]))

    # --- gymnasium API --------------------------------------------------------------------
    def _check_actions(self, actions: Any) -> np.ndarray:
        a = np.asarray(actions)
        shape = (self.num_envs, *self.single_action_space.shape)
        if a.shape != shape:
            raise ValueError(
                f"invalid actions shape {a.shape}: allowed {shape} (one action per world)"
            )
        if not np.issubdtype(a.dtype, np.number) or not np.all(np.isfinite(a)):
            raise ValueError("invalid actions: NaN, inf or non-numeric (allowed finite values)")
        return a

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Step all K worlds; returns batched ``(obs, reward, terminated, truncated, info)``.

        Args:
            actions: shape (K, 3), finite; clipped to [-1, 1] per world as in the single env.
        """
        a = self._check_actions(actions)
        resetting = np.flatnonzero(self._autoreset_envs)
        try:
            self._batched_physics(a)
            result = super().step(a)
        finally:
            self._pending = [None] * self.num_envs
        self.backend.models_changed(resetting)
        return result

    def reset(
        self,
        *,
        seed: int | list[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset worlds (all, or ``options["reset_mask"]``); ``seed`` as ``SyncVectorEnv``."""
        mask = None
        if options is not None and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"])
        result = super().reset(seed=seed, options=options)
        ids = np.arange(self.num_envs) if mask is None else np.flatnonzero(mask)
        self.backend.models_changed(ids)
        return result

    def render(self) -> None:
        raise NotImplementedError(
            "render is not supported by the batched vector env; render a single env"
        )

    def close_extras(self, **kwargs: Any) -> None:
        """Close the worlds and release the backend."""
        if getattr(self, "backend", None) is not None:
            self.backend.close()
        super().close_extras(**kwargs)
