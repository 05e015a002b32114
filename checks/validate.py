"""Validation of user-facing parameters.

Every check raises :class:`ValueError` with a message that names the parameter,
the value received and the valid range, so that the CLI can print it as one line.
These helpers sit at the bottom of the import graph: every floor may use them.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy is imported where it is used: `aeroshell --help` stays light
    import numpy as np


def _fmt(value: object) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    return repr(value)


def number(name: str, value: object, unit: str = "") -> float:
    """Return ``value`` as a finite float, or raise naming ``name``."""
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a number{_u(unit)}, got {value!r}")
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number{_u(unit)}, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be a finite number{_u(unit)}, got {_fmt(v)}")
    return v


def _u(unit: str) -> str:
    return f" (in {unit})" if unit else ""


def positive(name: str, value: object, unit: str = "") -> float:
    """Finite and > 0."""
    v = number(name, value, unit)
    if v <= 0.0:
        raise ValueError(f"{name} must be > 0{_u(unit)}, got {_fmt(v)}")
    return v


def non_negative(name: str, value: object, unit: str = "") -> float:
    """Finite and >= 0."""
    v = number(name, value, unit)
    if v < 0.0:
        raise ValueError(f"{name} must be >= 0{_u(unit)}, got {_fmt(v)}")
    return v


def in_range(
    name: str,
    value: object,
    low: float,
    high: float,
    unit: str = "",
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Finite and within [low, high] (either end optionally open)."""
    v = number(name, value, unit)
    bad_low = v <= low if low_open else v < low
    bad_high = v >= high if high_open else v > high
    if bad_low or bad_high:
        lb = "(" if low_open else "["
        hb = ")" if high_open else "]"
        raise ValueError(
            f"{name} must be in {lb}{_fmt(float(low))}, {_fmt(float(high))}{hb}{_u(unit)}, "
            f"got {_fmt(v)}"
        )
    return v


def integer(name: str, value: object, low: int, high: int | None = None) -> int:
    """An integer within [low, high]."""
    if isinstance(value, bool):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    try:
        f = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an integer, got {value!r}") from None
    if not math.isfinite(f) or f != int(f):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    i = int(f)
    if i < low or (high is not None and i > high):
        rng = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ValueError(f"{name} must be an integer {rng}, got {i}")
    return i


def finite_array(name: str, values: Iterable[float] | np.ndarray, unit: str = "") -> np.ndarray:
    """A non-empty 1-D float array with only finite entries."""
    import numpy as np

    try:
        a = np.atleast_1d(np.asarray(values, dtype=float)).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers{_u(unit)}, got {values!r}") from None
    if a.size == 0:
        raise ValueError(f"{name} must contain at least one value{_u(unit)}, got an empty range")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite{_u(unit)}, got {a[~np.isfinite(a)][0]:g}")
    return a


def choice(name: str, value: str, options: Iterable[str]) -> str:
    """One of ``options``."""
    opts = list(options)
    if value not in opts:
        raise ValueError(f"{name} must be one of {', '.join(opts)}; got {value!r}")
    return value


def env_limit(env: str, default: int) -> int:
    """A work limit from the environment variable ``env`` (a number >= 1), else ``default``."""
    import os

    text = os.environ.get(env, "").strip()
    if not text:
        return default
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"{env} must be a number, got {text!r}") from None
    if not (math.isfinite(v) and v >= 1):
        raise ValueError(f"{env} must be a number >= 1, got {text!r}")
    return int(v)
