"""secr-env: MuJoCo rolling-disk continuum robots (SECR and CCECR) with gymnasium environments."""

__version__ = "0.1.0"
