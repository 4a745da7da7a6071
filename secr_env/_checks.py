"""Argument checks shared by the parameter dataclass and the command-line pipelines.

Each raises ``ValueError("invalid <label><name>=<value>: allowed <range>")``, so a message
always names the argument, the value and what would have been accepted.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np


def fail(name: str, value: Any, allowed: str, label: str = "") -> None:
    """Raise the standard ValueError for ``name=value``."""
    raise ValueError(f"invalid {label}{name}={value!r}: allowed {allowed}")


def check_real(
    name: str,
    value: Any,
    lo: float,
    hi: float,
    *,
    lo_open: bool = True,
    hi_open: bool = False,
    unit: str = "",
    label: str = "",
) -> float:
    """``value`` as a finite float inside the interval (open or closed at each end)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        fail(name, value, f"a real number{' in ' + unit if unit else ''}", label)
    x = float(value)
    if not math.isfinite(x):
        fail(name, value, "a finite number", label)
    below = x <= lo if lo_open else x < lo
    above = x >= hi if hi_open else x > hi
    if below or above:
        lb = "(" if lo_open else "["
        rb = ")" if hi_open else "]"
        fail(name, value, f"{lb}{lo:g}, {hi:g}{rb}{' ' + unit if unit else ''}", label)
    return x


def check_int(name: str, value: Any, lo: int, label: str = "") -> int:
    """``value`` as an int >= ``lo`` (bools are refused)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lo:
        fail(name, value, f"an integer >= {lo}", label)
    return int(value)


def check_choice(name: str, value: Any, choices: Sequence[str], label: str = "") -> Any:
    """``value`` if it is one of ``choices``."""
    if value not in choices:
        fail(name, value, f"one of {list(choices)}", label)
    return value
