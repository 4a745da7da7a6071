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
#: Registered id prefix of every robot preset (``ccecr_full``: a CCECR whose contraction
#: tendons run to the tip, made with ``gym.make("CCECR-...", variant="ccecr_full")``).
PRESET_PREFIX = {"secr": "SECR", "ccecr": "CCECR", "ccecr_full": "CCECR"}


def env_id(variant: str, task: str) -> str:
    """The registered id of ``task`` (``"Bend"``, ``"Contract"``, ``"Grasp"``) for a robot
    preset, e.g. ``env_id("ccecr", "Grasp") == "CCECR-Grasp-v0"``.

    Raises:
        ValueError: an unknown preset or task.
    """
    if variant not in PRESET_PREFIX:
        raise ValueError(f"invalid variant={variant!r}: allowed {sorted(PRESET_PREFIX)}")
    if task not in ENV_SPECS:
        raise ValueError(f"invalid task={task!r}: allowed {sorted(ENV_SPECS)}")
    return f"{PRESET_PREFIX[variant]}-{task}-v0"


def env_ids() -> list[str]:
    """Every registered id, e.g. ``SECR-Bend-v0``."""
    return [f"{v}-{task}-v0" for v in VARIANTS for task in ENV_SPECS]


def register_all() -> None:
    for prefix, variant in VARIANTS.items():
        for task, (entry_point, steps) in ENV_SPECS.items():
            env_id = f"{prefix}-{task}-v0"
            if env_id in gymnasium.registry:
                continue
            gymnasium.register(
                id=env_id,
                entry_point=entry_point,
                max_episode_steps=steps,
                vector_entry_point=f"secr_env.vector.entry:make_{task.lower()}",
                kwargs={"variant": variant},
            )
