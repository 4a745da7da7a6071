"""``hyperparams``: the shipped ``td3.yml`` (rl-zoo3's ``--conf-file secr_env.hyperparams.td3``)."""

from typing import Any


def __getattr__(name: str) -> Any:
    if name == "hyperparams":
        from secr_env.training.hyperparams import shipped_hyperparams

        return shipped_hyperparams("td3")
    raise AttributeError(name)
