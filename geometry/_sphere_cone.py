"""The sphere-cone aeroshell (:class:`SphereCone`: spherical nose, conical forebody, toroidal
shoulder, conical backshell) and the paper's Mars Pathfinder-like blunt body
(:func:`pathfinder_like`).

Lengths in metres, angles in degrees (field names end in ``_deg``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from aeroshell.checks import validate
from aeroshell.geometry import profiles
from aeroshell.geometry._lazy import trimesh
from aeroshell.geometry._shape_base import (
    SIZE_RANGE,
    _dimension,
    _edge,
    _fields,
    _RoundReference,
    _secondary,
)
from aeroshell.geometry.mesh import from_profile, sections_for
from aeroshell.geometry.profiles import Segment

__all__ = [
    "PATHFINDER_BACKSHELL_HALF_ANGLE_DEG",
    "PATHFINDER_BACKSHELL_TOP_RATIO",
    "PATHFINDER_RN_OVER_D",
    "PATHFINDER_RS_OVER_D",
    "SphereCone",
    "pathfinder_like",
]

#: Mars Pathfinder aeroshell ratios (Braun et al., "Mars Pathfinder six-degree-of-freedom
#: entry analysis", J. Spacecraft Rockets 32(6), 1995; Spencer et al., AAS 98-146, 1998):
#: 2.65 m diameter, 70° forebody, nose radius 0.6638 m (Rn/D ≈ 0.25), shoulder radius
#: 0.0662 m (Rs/D ≈ 0.025), backshell cone 46.63°.
PATHFINDER_RN_OVER_D = 0.25
PATHFINDER_RS_OVER_D = 0.025
PATHFINDER_BACKSHELL_HALF_ANGLE_DEG = 46.63
#: Radius of the flat backshell closeout over the base radius. Not given by the sources
#: above; chosen so that the 10 m body's backshell area is the paper's 105.8 m² (see
#: meshes/README.md, where the consequence for the enclosed volume is shown).
PATHFINDER_BACKSHELL_TOP_RATIO = 0.275


@dataclass(frozen=True)
class SphereCone(_RoundReference):
    """A sphere-cone forebody with a toroidal shoulder and a conical backshell.

    Parameters
    ----------
    diameter
        Base (largest) diameter D, m. > 0.
    half_angle_deg
        Forebody cone half-angle, degrees, in (0, 90).
    nose_radius
        Nose sphere radius, m. > 0, small enough that the cone exists.
    shoulder_radius
        Shoulder torus radius, m, >= 0 (0: a sharp corner).
    backshell_half_angle_deg
        Backshell cone half-angle from the axis, degrees, in (0, 90).
    backshell_top_ratio
        Radius of the flat backshell closeout over D/2, in (0, 1).
    """

    diameter: float = 10.0
    half_angle_deg: float = 70.0
    nose_radius: float = 2.5
    shoulder_radius: float = 0.0
    backshell_half_angle_deg: float = PATHFINDER_BACKSHELL_HALF_ANGLE_DEG
    backshell_top_ratio: float = PATHFINDER_BACKSHELL_TOP_RATIO

    def __post_init__(self) -> None:
        d = _dimension("diameter", self.diameter)
        th = validate.in_range(
            "half_angle_deg", self.half_angle_deg, 0, 90, "deg", low_open=True, high_open=True
        )
        rn = _secondary("nose_radius", self.nose_radius, d, "diameter")
        rs = validate.non_negative("shoulder_radius", self.shoulder_radius, "m")
        validate.in_range(
            "backshell_half_angle_deg", self.backshell_half_angle_deg, 0, 90, "deg",
            low_open=True, high_open=True,
        )
        validate.in_range(
            "backshell_top_ratio", self.backshell_top_ratio, 0, 1, low_open=True, high_open=True
        )
        rb = d / 2
        t = math.radians(th)
        if rs >= rb:
            raise ValueError(
                f"shoulder_radius must be < diameter/2 = {rb:g} m, got {rs:g}"
            )
        rn_max = (rb - rs * (1 - math.cos(t))) / math.cos(t)
        if rn >= rn_max:
            raise ValueError(
                f"nose_radius must be < {rn_max:.6g} m for diameter {d:g} m, "
                f"half_angle_deg {th:g} and shoulder_radius {rs:g} m (the cone would vanish), "
                f"got {rn:g}"
            )
        top = self.backshell_top_ratio * rb
        if top >= rb - rs * (1 - math.cos(math.radians(self.backshell_half_angle_deg))):
            raise ValueError("backshell_top_ratio leaves no backshell cone; use a smaller value")
        st = self.stations()
        if not (math.isfinite(st.x_c) and st.x_c <= SIZE_RANGE[1]):
            raise ValueError(
                f"half_angle_deg {th:g} makes a forebody {st.x_c:.3g} m long for diameter "
                f"{d:g} m, more than {SIZE_RANGE[1]:g} m: use a larger half_angle_deg"
            )

    def _radians(self):
        return (
            self.diameter / 2,
            math.radians(self.half_angle_deg),
            self.nose_radius,
            self.shoulder_radius,
            math.radians(self.backshell_half_angle_deg),
            self.backshell_top_ratio * self.diameter / 2,
        )

    def stations(self) -> profiles.SphereConeStations:
        rb, th, rn, rs, _, _ = self._radians()
        return profiles.sphere_cone_stations(rb, th, rn, rs)

    def profile(self, max_edge: float) -> list[Segment]:
        rb, th, rn, rs, tb, top = self._radians()
        return profiles.sphere_cone_profile(rb, th, rn, rs, tb, top, max_edge)

    def analytic(self) -> dict[str, float]:
        """Closed-form areas (m²) by region, forebody area (nose + cone + shoulder) and
        backshell area (everything aft of the largest diameter)."""
        rb, th, rn, rs, tb, top = self._radians()
        fore = profiles.sphere_cone_forebody_area(rb, th, rn, rs)
        back = profiles.backshell_analytic(rb, th, rn, rs, tb, top)
        areas = {**fore, "backshell": back["backshell"], "backshell_cap": back["backshell_cap"]}
        return {
            "areas": areas,
            "forebody_area": fore["nose"] + fore["forebody"] + fore["shoulder"],
            "backshell_area": back["backshell"] + back["backshell_cap"],
            "total_area": sum(areas.values()),
            "length": back["x_top"],
        }

    def build(self, max_edge: float | None = None) -> trimesh.Trimesh:
        """Tagged watertight mesh. ``max_edge`` (m): longest edge, default D/60."""
        h = _edge(max_edge, self.diameter)
        return from_profile(
            self.profile(h), sections_for(self.diameter / 2, h),
            reference=self._reference(), shape=_fields(self),
        )

    def _reference(self) -> dict:
        return {"area": self.reference_area, "length": self.reference_length,
                "moment_point": (0.0, 0.0, 0.0)}

    def scaled(self, factor: float) -> SphereCone:
        s = validate.positive("scale factor", factor)
        return dataclasses.replace(
            self, diameter=self.diameter * s, nose_radius=self.nose_radius * s,
            shoulder_radius=self.shoulder_radius * s,
        )


def pathfinder_like(diameter: float = 10.0, shoulder: bool = False) -> SphereCone:
    """The paper's blunt body: a Mars Pathfinder-like 70° sphere-cone scaled to ``diameter``.

    Nose radius D/4 (Pathfinder's Rn/Rb = 0.5) and Pathfinder's 46.63° backshell cone.
    The corner is sharp by default: the paper's wetted area, 83.5 m² at D = 10 m, is the
    sharp-cornered forebody's (83.50 m²); ``shoulder=True`` adds Pathfinder's shoulder
    radius D/40 (forebody area 87.58 m² at D = 10 m).
    """
    d = validate.positive("diameter", diameter, "m")
    return SphereCone(
        diameter=d, half_angle_deg=70.0, nose_radius=PATHFINDER_RN_OVER_D * d,
        shoulder_radius=PATHFINDER_RS_OVER_D * d if shoulder else 0.0,
    )
