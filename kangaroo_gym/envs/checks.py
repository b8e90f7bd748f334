"""Argument checks where arguments enter the envs: by type and range, with errors that name the argument, the value
and what is allowed. Booleans are booleans (``"False"`` is not false), numbers are numbers (``True`` is not 1)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

_REALS = (int, float, np.integer, np.floating)


def number(
    name: str, value: Any, lo: float = -math.inf, hi: float = math.inf, *, lo_open: bool = False, hi_open: bool = False
) -> float:
    """``value`` as a finite float in [lo, hi] (an open end with ``lo_open`` / ``hi_open``)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, _REALS):
        raise TypeError(f"{name} must be a number, got {value!r} ({type(value).__name__})")
    v = float(value)
    below = v <= lo if lo_open else v < lo
    above = v >= hi if hi_open else v > hi
    if not math.isfinite(v) or below or above:
        raise ValueError(
            f"{name} must be a finite number in {'(' if lo_open else '['}{lo}, {hi}"
            f"{')' if hi_open else ']'}, got {value!r}"
        )
    return v


def integer(name: str, value: Any, lo: int, hi: int) -> int:
    """``value`` as an int in [lo, hi]; a float is refused even when it is whole."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {value!r} ({type(value).__name__})")
    if not lo <= int(value) <= hi:
        raise ValueError(f"{name} must be an integer in [{lo}, {hi}], got {value!r}")
    return int(value)


def boolean(name: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {value!r} ({type(value).__name__})")
    return bool(value)


def choice(name: str, value: Any, allowed: Sequence[Any]) -> Any:
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(repr(a) for a in allowed)}; got {value!r}")
    return value


def interval(name: str, value: Any, lo: float, hi: float, contains: float | None = None) -> tuple[float, float]:
    """``value`` as a (low, high) pair of finite numbers, low < high, within [lo, hi], and containing ``contains``
    (for a termination range: the start state must be inside it)."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) and not isinstance(value, np.ndarray):
        raise TypeError(f"{name} must be a (low, high) pair, got {value!r}")
    if len(value) != 2:
        raise ValueError(f"{name} must be a (low, high) pair, got {len(value)} values: {value!r}")
    a, b = (number(f"{name}[{i}]", v, lo, hi) for i, v in enumerate(value))
    if not a < b:
        raise ValueError(f"{name} must have low < high, got {value!r}")
    if contains is not None and not a <= contains <= b:
        raise ValueError(
            f"{name} must contain {contains:.3f} (the start state's value: the episode would end at "
            f"once), got {value!r}"
        )
    return a, b
