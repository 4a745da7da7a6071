"""``hyperparams``: the shipped ``sac.yml`` (rl-zoo3's ``--conf-file secr_env.hyperparams.sac``)."""

from typing import Any


def __getattr__(name: str) -> Any:
    if name == "hyperparams":
        from secr_env.training.hyperparams import shipped_hyperparams

        return shipped_hyperparams("sac")
    raise AttributeError(name)
