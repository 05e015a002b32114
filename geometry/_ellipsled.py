"""The ellipsled (:class:`Ellipsled`): ellipsoidal nose, straight cylindrical or elliptic
body, flat base; its nose fineness is the continuous parameter of L/D calibration.

Lengths in metres.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from aeroshell.checks import validate
from aeroshell.geometry import profiles
from aeroshell.geometry._lazy import trimesh
from aeroshell.geometry._shape_base import _dimension, _edge, _fields
from aeroshell.geometry.mesh import from_profile, sections_for

__all__ = ["Ellipsled"]


@dataclass(frozen=True)
class Ellipsled:
    """An ellipsled: ellipsoidal nose, straight (cylindrical or elliptic) body, flat base.

    Parameters
    ----------
    length
        Overall length, m (> 0).
    width
        Largest width (y extent), m (> 0).
    height
        Largest height (z extent), m (> 0); default equal to ``width`` (circular section).
    nose_fineness
        Axial length of the ellipsoidal nose over the half-width, in (0, 2 length/width).
        1 is a hemispherical nose; larger values make a more slender nose (less axial
        force, more L/D). This is the continuous parameter for L/D calibration.
    """

    length: float = 30.0
    width: float = 10.0
    height: float | None = None
    nose_fineness: float = 1.0

    def __post_init__(self) -> None:
        L = _dimension("length", self.length)
        w = _dimension("width", self.width)
        if self.height is not None:
            hh = _dimension("height", self.height)
            if not 1e-3 <= hh / w <= 1e3:
                raise ValueError(f"height must be within [1e-3, 1e3] x width ({w:g} m), "
                                 f"got {hh:g}")
        max_f = 2.0 * L / w
        validate.in_range(
            "nose_fineness", self.nose_fineness, 0, max_f, low_open=True, high_open=False
        )

    @property
    def h(self) -> float:
        return float(self.width if self.height is None else self.height)

    @property
    def nose_length(self) -> float:
        """Axial length of the nose, m."""
        return self.nose_fineness * self.width / 2

    @property
    def reference_area(self) -> float:
        """Largest cross-section π (w/2)(h/2), m²."""
        return math.pi * self.width * self.h / 4

    @property
    def reference_length(self) -> float:
        """Equivalent diameter 2 sqrt((w/2)(h/2)), m."""
        return math.sqrt(self.width * self.h)

    def analytic(self) -> dict[str, float]:
        """Closed-form areas and volume for a circular section (``height == width``)."""
        R = self.width / 2
        Ln = self.nose_length
        body = 2 * math.pi * R * (self.length - Ln)
        if abs(Ln - R) < 1e-12:
            nose = 2 * math.pi * R**2
        elif Ln > R:  # prolate half-spheroid
            e = math.sqrt(1 - R**2 / Ln**2)
            nose = math.pi * R**2 * (1 + Ln / (R * e) * math.asin(e))
        else:  # oblate half-spheroid
            e = math.sqrt(1 - Ln**2 / R**2)
            nose = math.pi * R**2 + math.pi * Ln**2 / e * math.atanh(e)
        base = math.pi * R**2
        vol = math.pi * R**2 * (self.length - Ln) + 2.0 / 3.0 * math.pi * R**2 * Ln
        return {
            "areas": {"nose": nose, "body": body, "base": base},
            "total_area": nose + body + base,
            "lateral_area": nose + body,
            "volume": vol,
            "circular": self.height is None or self.height == self.width,
        }

    def build(self, max_edge: float | None = None) -> trimesh.Trimesh:
        """Tagged watertight mesh. ``max_edge`` (m): longest edge, default length/120."""
        h = _edge(max_edge, self.length / 2)
        segs = profiles.ellipsled_profile(self.length, self.width / 2, self.nose_length, h)
        return from_profile(
            segs, sections_for(max(self.width, self.h) / 2, h),
            reference={"area": self.reference_area, "length": self.reference_length},
            z_scale=self.h / self.width, shape=_fields(self),
        )

    def scaled(self, factor: float) -> Ellipsled:
        s = validate.positive("scale factor", factor)
        return dataclasses.replace(
            self, length=self.length * s, width=self.width * s,
            height=None if self.height is None else self.height * s,
        )
