"""How closely a batched physics backend follows C MuJoCo, one control step at a time.

Contact dynamics are chaotic: two correct simulators that differ in the last bit (float32 on
the GPU kernels against float64 in C) drift apart over an episode, and after a few seconds of
grasping a free-running comparison measures that drift, not the backend. So the comparison here
is *teacher-forced*: along one C MuJoCo episode (the single environments of ``gym.make``, driven
by the scripted grasp), every control step starts the batched world from the reference world's
exact episode state (physics, servo set-points, task state, step counter), steps both with the
same action and records how far apart they land. Every state of the episode, contacts included,
is tested, and no error is carried from one step to the next.

Used by the Warp tests (``tests/test_vector.py``) and ``benchmarks/bench_warp_agreement.py``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import gymnasium as gym
import numpy as np

from secr_env._checks import check_int
from secr_env.envs.grasp import GraspEnv
from secr_env.policies.scripted import GraspPolicy
from secr_env.tasks.grasp import design_key
from secr_env.vector import BatchedVectorEnv

if TYPE_CHECKING:
    from secr_env.envs.base import RollingDiskEnv


@dataclass(frozen=True)
class AgreementReport:
    """Per world and control step: the backend's step against C MuJoCo's from the same state.

    All arrays have shape (n,), one row per (step, world).

    Attributes:
        step: control step index in the episode.
        world: world index.
        contacts_ref: robot-object contacts after C MuJoCo's step (``info["contacts"]``).
        contacts_backend: the same after the backend's step.
        qpos_err: max abs difference of ``qpos`` (rad for hinges, m for positions).
        tip_err_m: max abs difference of the tip position (m, world frame).
        object_err_m: max abs difference of the object position (m, world frame).
        reward_err: abs difference of the reward.
        flags_equal: terminated, truncated and ``is_success`` all equal.
    """

    step: np.ndarray
    world: np.ndarray
    contacts_ref: np.ndarray
    contacts_backend: np.ndarray
    qpos_err: np.ndarray
    tip_err_m: np.ndarray
    object_err_m: np.ndarray
    reward_err: np.ndarray
    flags_equal: np.ndarray

    @property
    def same_contacts(self) -> np.ndarray:
        """Rows where both found the same number of robot-object contacts, bool (n,)."""
        return self.contacts_ref == self.contacts_backend

    @property
    def in_contact(self) -> np.ndarray:
        """Rows where C MuJoCo's world touches the object, bool (n,)."""
        return self.contacts_ref > 0

    def summary(self) -> dict[str, Any]:
        """Row counts, and the median, 95th percentile and maximum of each error over two row
        sets: ``{error}_{stat}`` over the rows in contact where both found the same number of
        contacts, ``{error}_{stat}_all_rows`` over every row."""
        sel = self.in_contact & self.same_contacts
        out: dict[str, Any] = {
            "rows": int(self.step.size),
            "rows_in_contact": int(self.in_contact.sum()),
            "rows_contact_count_differs": int((~self.same_contacts).sum()),
            "rows_flags_differ": int((~self.flags_equal).sum()),
        }
        for name in ("qpos_err", "tip_err_m", "object_err_m", "reward_err"):
            x = getattr(self, name)
            for suffix, rows in (("", x[sel]), ("_all_rows", x)):
                if rows.size:
                    out[f"{name}_median{suffix}"] = float(np.median(rows))
                    out[f"{name}_p95{suffix}"] = float(np.quantile(rows, 0.95))
                    out[f"{name}_max{suffix}"] = float(rows.max())
        return out


def _copy_episode_state(src: gym.Env, vec: BatchedVectorEnv, i: int) -> None:
    """Make world ``i`` of ``vec`` continue ``src``'s episode: physics, set-points, task and
    step counter (which lives in ``src``'s TimeLimit)."""
    state = cast("RollingDiskEnv", src.unwrapped).get_episode_state()
    vec.set_world_state(i, state | {"elapsed_steps": src.get_wrapper_attr("_elapsed_steps")})


def measure_agreement(
    env_id: str = "SECR-Grasp-v0",
    *,
    backend: str = "warp",
    num_envs: int = 2,
    seed: int = 20,
    start_step: int = 80,
    end_step: int = 250,
    backend_options: dict[str, Any] | None = None,
    **env_kwargs: Any,
) -> AgreementReport:
    """Teacher-forced agreement of ``backend`` with C MuJoCo along a scripted grasp episode.

    World ``i`` is seeded ``seed + i`` in both. Steps before ``start_step`` run in C only (the
    approach, without contact, is cheap to skip); from ``start_step`` to ``end_step`` every step
    is compared as described in the module docstring.

    Args:
        env_id: a grasp environment id (``SECR-Grasp-v0``, ``CCECR-Grasp-v0``).
        backend: a :class:`~secr_env.vector.BatchedVectorEnv` backend name.
        num_envs: worlds K (>= 1).
        seed: seed of world 0.
        start_step: first compared control step (>= 0).
        end_step: one past the last compared step (> start_step). The comparison stops early
            when a reference world's episode ends (object lost or time limit, 250 steps).
        backend_options: passed to the backend (e.g. ``{"device": "cpu"}`` for Warp).
        **env_kwargs: ``gym.make`` keywords (``object`` must be fixed, e.g. ``"cylinder"``;
            ``multiccd``).

    Raises:
        ValueError: a bad step range or count, a non-grasp env, ``object="random"``, or an
            episode that ends before ``start_step``.
    """
    check_int("num_envs", num_envs, 1)
    check_int("start_step", start_step, 0)
    check_int("end_step", end_step, start_step + 1)
    # entry_point may also be a callable (or None): load_env_creator then raises, as before.
    creator = gym.envs.registration.load_env_creator(cast(str, gym.spec(env_id).entry_point))
    if not (isinstance(creator, type) and issubclass(creator, GraspEnv)):
        raise ValueError(f"invalid env_id={env_id!r}: allowed a grasp environment id")
    if env_kwargs.get("object", "random") == "random":
        raise ValueError("invalid object='random': allowed a fixed object name, e.g. 'cylinder'")
    refs = [gym.make(env_id, **env_kwargs) for _ in range(num_envs)]
    vec = BatchedVectorEnv(
        env_id, num_envs, backend=backend, backend_options=backend_options, **env_kwargs
    )
    try:
        rows: list[tuple] = []
        for i, r in enumerate(refs):
            r.reset(seed=seed + i)
        vec.reset(seed=seed)
        variant = design_key(cast(GraspEnv, refs[0].unwrapped).params)
        policies = [
            GraspPolicy.for_object(cast(GraspEnv, r.unwrapped).active, variant) for r in refs
        ]
        ended = False
        for t in range(end_step):
            acts = np.stack(
                [
                    p.action_at(cast(GraspEnv, r.unwrapped).data.time)
                    for p, r in zip(policies, refs, strict=True)
                ]
            ).astype(np.float32)
            if t < start_step:
                for r, a in zip(refs, acts, strict=True):
                    r.step(a)
                continue
            for i, r in enumerate(refs):
                _copy_episode_state(r, vec, i)
            obs_b, rew_b, term_b, trunc_b, info_b = vec.step(acts)
            for i, (r, a) in enumerate(zip(refs, acts, strict=True)):
                obs, rew, term, trunc, info = r.step(a)
                rows.append(
                    (
                        t,
                        i,
                        int(info["contacts"]),
                        int(info_b["contacts"][i]),
                        float(
                            np.abs(
                                cast(GraspEnv, r.unwrapped).data.qpos - vec.sync_world(i).data.qpos
                            ).max()
                        ),
                        float(np.abs(info["tip_pos"] - info_b["tip_pos"][i]).max()),
                        float(np.abs(info["object_pos"] - info_b["object_pos"][i]).max()),
                        abs(float(rew) - float(rew_b[i])),
                        bool(term) == bool(term_b[i])
                        and bool(trunc) == bool(trunc_b[i])
                        and bool(info["is_success"]) == bool(info_b["is_success"][i]),
                    )
                )
                ended = ended or bool(term or trunc)
            if ended:  # the next step would autoreset; the comparison ends with the episode
                break
    finally:
        vec.close()
        for r in refs:
            r.close()
    if not rows:
        raise ValueError(f"invalid start_step={start_step}: allowed a step before the episode ends")
    cols = list(zip(*rows, strict=True))
    return AgreementReport(
        step=np.array(cols[0], dtype=int),
        world=np.array(cols[1], dtype=int),
        contacts_ref=np.array(cols[2], dtype=int),
        contacts_backend=np.array(cols[3], dtype=int),
        qpos_err=np.array(cols[4]),
        tip_err_m=np.array(cols[5]),
        object_err_m=np.array(cols[6]),
        reward_err=np.array(cols[7]),
        flags_equal=np.array(cols[8], dtype=bool),
    )
