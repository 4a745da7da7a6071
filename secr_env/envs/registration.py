"""Versioned environment ids, registered with gymnasium on ``import secr_env``.

Each id also has a ``vector_entry_point``: ``gym.make_vec(ID, num_envs=K,
vectorization_mode="vector_entry_point", backend="cpu" | "warp")`` gives a
:class:`~secr_env.vector.BatchedVectorEnv` (K worlds per batched physics call). Since gymnasium
prefers a vector entry point when ``vectorization_mode`` is not given, a plain
``gym.make_vec(ID, num_envs=K)`` gives it too; ``"sync"`` / ``"async"`` still work.
"""

from __future__ import annotations

import gymnasium

# Episode lengths at the default 50 Hz control rate.
ENV_SPECS = {
    "Bend": ("secr_env.envs.reach:BendEnv", 200),
    "Contract": ("secr_env.envs.reach:ContractEnv", 150),
    "Grasp": ("secr_env.envs.grasp:GraspEnv", 250),
}
VARIANTS = {"SECR": "secr", "CCECR": "ccecr"}
#: The fast model (one rolling axis, no contraction slides, 4 ms; ``model.params.PLANAR``):
#: registered for the tasks it can do (it cannot contract).
PLANAR_VARIANTS = {"SECRPlanar": "secr_planar", "CCECRPlanar": "ccecr_planar"}
PLANAR_TASKS = ("Bend", "Grasp")
#: Registered id prefix of every robot preset (``ccecr_full``: a CCECR whose contraction
#: tendons run to the tip, made with ``gym.make("CCECR-...", variant="ccecr_full")``).
PRESET_PREFIX = {
    "secr": "SECR",
    "ccecr": "CCECR",
    "ccecr_full": "CCECR",
    "secr_planar": "SECRPlanar",
    "ccecr_planar": "CCECRPlanar",
}


def env_id(variant: str, task: str) -> str:
    """The registered id of ``task`` (``"Bend"``, ``"Contract"``, ``"Grasp"``) for a robot
    preset, e.g. ``env_id("ccecr", "Grasp") == "CCECR-Grasp-v0"``.

    Raises:
        ValueError: an unknown preset or task.
    """
    if variant not in PRESET_PREFIX:
        raise ValueError(f"invalid variant={variant!r}: allowed {sorted(PRESET_PREFIX)}")
    tasks = PLANAR_TASKS if variant in PLANAR_VARIANTS.values() else tuple(ENV_SPECS)
    if task not in tasks:
        raise ValueError(f"invalid task={task!r} for variant={variant!r}: allowed {list(tasks)}")
    return f"{PRESET_PREFIX[variant]}-{task}-v0"


def _registered() -> list[tuple[str, str, str]]:
    """(id, variant, task) of every registered environment."""
    full = [(p, v, t) for p, v in VARIANTS.items() for t in ENV_SPECS]
    planar = [(p, v, t) for p, v in PLANAR_VARIANTS.items() for t in PLANAR_TASKS]
    return [(f"{p}-{t}-v0", v, t) for p, v, t in full + planar]


def env_ids(*, planar: bool = True) -> list[str]:
    """Every registered id, e.g. ``SECR-Bend-v0`` (the fast model's ``SECRPlanar-Grasp-v0``
    too unless ``planar=False``)."""
    return [i for i, v, _ in _registered() if planar or v not in PLANAR_VARIANTS.values()]


def register_all() -> None:
    for env_id, variant, task in _registered():
        entry_point, steps = ENV_SPECS[task]
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point=entry_point,
            max_episode_steps=steps,
            vector_entry_point=f"secr_env.vector.entry:make_{task.lower()}",
            kwargs={"variant": variant},
        )
