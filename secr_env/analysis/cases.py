"""The case vocabulary of the shape validation: variants, contraction modes, stiffness laws.

Contract: ``VARIANTS``, ``CONTRACTIONS`` and ``STIFFNESS_LAWS`` are the values
:func:`~secr_env.analysis.pipeline.run_validation` and ``secr-env validate`` accept; ``CASE_*`` are
the axes of the paper's case grid (:func:`~secr_env.analysis.case_grid.run_all_cases`, plane
angles in deg). :class:`Case` is one validated case as the report records it, and
:func:`case_name` its directory-safe label. No numpy, no simulator: every other validation module
may import this one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from secr_env._checks import check_choice, fail

__all__ = [
    "CASE_CONTRACTIONS",
    "CASE_PLANES_DEG",
    "CASE_VARIANTS",
    "CONTRACTIONS",
    "STIFFNESS_LAWS",
    "VARIANTS",
    "PLANAR_VARIANTS",
    "Case",
    "case_name",
    "check_case_choice",
]

VARIANTS = ("secr", "ccecr", "secr_planar", "ccecr_planar")
#: The fast model's presets: one rolling axis and no contraction, so only their notch plane
#: (``plane_angle_deg`` 0) and ``contraction="none"`` can be validated.
PLANAR_VARIANTS = ("secr_planar", "ccecr_planar")
CONTRACTIONS = ("none", "half", "full")
STIFFNESS_LAWS = ("material", "uniform")
CASE_VARIANTS = ("secr", "ccecr")
CASE_CONTRACTIONS = CONTRACTIONS
CASE_PLANES_DEG = (0.0, 30.0, 45.0)


def check_case_choice(name: str, value: Any, choices: Sequence[str]) -> str:
    """``value`` lower-cased if it is one of ``choices``; else ``ValueError`` naming ``name``."""
    if not isinstance(value, str):
        fail(name, value, f"one of {list(choices)}")
    return check_choice(name, value.lower(), choices)


def case_name(variant: str, contraction: str, plane_angle_deg: float) -> str:
    """Directory-safe case label, e.g. ``secr-half-45deg``."""
    return f"{variant}-{contraction}-{plane_angle_deg:g}deg".replace(".", "p")


@dataclass(frozen=True)
class Case:
    """The validated arguments of one :func:`~secr_env.analysis.pipeline.run_validation` call.

    Attributes:
        variant: one of ``VARIANTS``.
        plane_angle_deg: bending tendon azimuth from the notch plane, deg.
        contraction: one of ``CONTRACTIONS``.
        n_frames: number of bending commands (>= 1).
        settle_s: longest hold at one command, simulated s.
        travel: first and last bending command as fractions of the servo travel.
        robot_overrides: the extra :class:`~secr_env.model.params.RobotParams` fields.
        gravity_argument: the ``gravity`` argument as given (``None``: resolved by the law).
    """

    variant: str
    plane_angle_deg: float
    contraction: str
    n_frames: int
    settle_s: float
    travel: tuple[float, float]
    robot_overrides: dict[str, Any]
    gravity_argument: bool | None

    @property
    def name(self) -> str:
        """:func:`case_name` of this case."""
        return case_name(self.variant, self.contraction, self.plane_angle_deg)
