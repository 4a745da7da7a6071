"""``hyperparams``: the shipped ``ppo.yml`` (rl-zoo3's ``--conf-file secr_env.hyperparams.ppo``)."""

from typing import Any


def __getattr__(name: str) -> Any:
    if name == "hyperparams":
        from secr_env.training.hyperparams import shipped_hyperparams

        return shipped_hyperparams("ppo")
    raise AttributeError(name)
