"""Standalone MJCF of the presets, shipped in the package for use without secr-env.

``secr_env/mjcf/<preset>_robot.xml`` (the robot alone, base fixed at the origin, tip up) and
``<preset>_scene.xml`` (hanging from the mount in the default scene: floor, lights, cameras)
are plain MJCF with no file references: ``python -m mujoco.viewer --mjcf=...`` or any MuJoCo
framework loads them. They are generated from :class:`~secr_env.model.params.RobotParams` by
:func:`write_standalone` (``secr-env mjcf``) and the tests check that the shipped files equal
a fresh generation.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import mujoco

from secr_env._io import write_text_atomic
from secr_env.model.generator import build_robot_spec, build_scene_spec
from secr_env.model.params import preset

#: The presets shipped as standalone MJCF.
STANDALONE_PRESETS = ("secr", "ccecr", "secr_planar", "ccecr_planar")
KINDS = ("robot", "scene")


def standalone_xml(variant: str, kind: str) -> str:
    """MJCF text of preset ``variant``: ``kind="robot"`` (alone) or ``"scene"``, headed by a
    comment naming the generator and the MuJoCo version."""
    if kind not in KINDS:
        raise ValueError(f"invalid kind={kind!r}: allowed {list(KINDS)}")
    p = preset(variant)
    spec = build_robot_spec(p) if kind == "robot" else build_scene_spec(p)
    spec.compile()
    header = (
        f"<!-- secr-env preset {variant!r} ({kind}), generated with mujoco "
        f"{mujoco.__version__} by `secr-env mjcf`; do not edit -->\n"
    )
    return header + spec.to_xml()


def shipped_dir() -> Path:
    """The package's ``mjcf`` directory."""
    return Path(str(resources.files("secr_env"))) / "mjcf"


def shipped_path(variant: str, kind: str) -> Path:
    """Path of the shipped file of preset ``variant`` and ``kind``."""
    return shipped_dir() / f"{variant}_{kind}.xml"


def write_standalone(out_dir: str | Path | None = None) -> list[Path]:
    """Write every preset's robot and scene MJCF into ``out_dir`` (default: the package's
    ``mjcf`` directory), atomically; returns the paths written."""
    out = Path(out_dir) if out_dir is not None else shipped_dir()
    written = []
    for variant in STANDALONE_PRESETS:
        for kind in KINDS:
            path = out / f"{variant}_{kind}.xml"
            write_text_atomic(path, standalone_xml(variant, kind))
            written.append(path)
    return written
