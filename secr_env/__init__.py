"""secr-env: MuJoCo rolling-disk continuum robots (SECR and CCECR) with gymnasium environments.

Importing the package registers the environments (``SECR-Bend-v0``, ...) with gymnasium.
"""

from secr_env.envs.registration import env_ids, register_all

__version__ = "0.1.0"

register_all()

__all__ = ["__version__", "env_ids"]
