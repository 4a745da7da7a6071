"""Route MuJoCo's warnings to Python logging instead of ``MUJOCO_LOG.TXT`` in the cwd."""

from __future__ import annotations

import logging

import mujoco

logger = logging.getLogger("secr_env.mujoco")
_installed = False


def _warn(msg: bytes | str) -> None:
    text = msg.decode() if isinstance(msg, bytes) else msg
    logger.warning("MuJoCo: %s", text.strip())


def install_mujoco_warning_handler() -> None:
    """Install the handler once per process (MuJoCo's handler is process-global).

    MuJoCo still counts every warning in ``MjData.warning``, which is what the simulation layer
    uses to detect divergence; only the printing and the log file change.
    """
    global _installed
    if not _installed:
        mujoco.set_mju_user_warning(_warn)
        _installed = True
