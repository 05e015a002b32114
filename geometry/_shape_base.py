"""What every parametric shape shares: the physical size ranges and their checks, the
default and checked mesh edge length, the reference values of a round body, and the
parameter record (``{"type": ..., **fields}``) a built mesh carries in ``metadata["shape"]``.

All lengths in metres.
"""

from __future__ import annotations

import dataclasses
import math

from aeroshell.checks import validate

__all__ = ["MIN_RELATIVE_LENGTH", "SIZE_RANGE"]

#: Physical range of a vehicle's main dimensions (diameter, length, width, height), m: from a
#: wind-tunnel model to the largest conceivable decelerator. Outside it the meshes lose
#: their meaning (or overflow: areas of a 1e300 m body are inf).
SIZE_RANGE = (1e-3, 1e4)
#: Smallest secondary length (nose radius, shell thickness) over the main size: below it the
#: mesh's faces degenerate at double precision.
MIN_RELATIVE_LENGTH = 1e-6


def _dimension(name: str, value: object) -> float:
    """A main dimension within :data:`SIZE_RANGE` (m)."""
    return validate.in_range(name, value, *SIZE_RANGE, "m")


def _secondary(name: str, value: object, size: float, size_name: str) -> float:
    """A positive secondary length of at least ``MIN_RELATIVE_LENGTH * size`` (m)."""
    v = validate.positive(name, value, "m")
    low = MIN_RELATIVE_LENGTH * size
    if v < low or v > SIZE_RANGE[1]:
        raise ValueError(f"{name} must be in [{low:g}, {SIZE_RANGE[1]:g}] m "
                         f"({MIN_RELATIVE_LENGTH:g} x {size_name} and up), got {v:g}")
    return v


def _default_max_edge(size: float) -> float:
    return size / 60.0


def _fields(obj) -> dict:
    return {"type": type(obj).__name__, **dataclasses.asdict(obj)}


class _RoundReference:
    """Reference values of a body of revolution whose field ``diameter`` is its largest."""

    @property
    def reference_area(self) -> float:
        """π D²/4, m² (D the base or deployed diameter)."""
        return math.pi * self.diameter**2 / 4

    @property
    def reference_length(self) -> float:
        """D, m."""
        return float(self.diameter)


def _edge(max_edge: float | None, size: float) -> float:
    if max_edge is None:
        return _default_max_edge(size)
    h = validate.positive("max_edge", max_edge, "m")
    if h < 1e-5 * size:  # ~1e10 faces: never meant
        raise ValueError(f"max_edge must be >= {1e-5 * size:g} m (1e-5 of the body's size "
                         f"{size:g} m), got {h:g}")
    return h
