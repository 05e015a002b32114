"""Wetted, total and backshell areas of a vehicle at an attitude.

Definition of "wetted"
----------------------
The **wetted area** at an attitude ``(alpha, beta)`` is the area the freestream impacts in
Newtonian flow: the faces whose outward normal ``n`` faces the flow (``n . v < 0``, i.e.
positive local inclination ``delta``, ``sin delta = -n . v``) and that no other part of the
body screens from it (the same occlusion rays as :func:`aeroshell.aero.panel.surface_cp`). It is the
area carrying ``Cp > 0`` in the Newtonian models. A partly occluded face counts with its
exposed fraction. ``min_inclination`` (rad) optionally counts only faces inclined more than
that to the flow (a stricter "wetted" used to probe other definitions; default 0).

The **backshell (non-wetted) area** is ``total - wetted``, the paper's
``(s_total - s_wet)`` of Eq. (5). For a sphere-cone the whole forebody is windward while
``|alpha|`` is below the cone half-angle (70 deg) and nothing aft of the shoulder is while
``|alpha|`` is below the backshell half-angle (46.63 deg, Pathfinder), so there wetted =
forebody area and non-wetted = the geometric backshell: the paper's 83.5 m² and 105.8 m²
for the 10 m Pathfinder-like body at -19.3 deg.
:attr:`Areas.geometric_backshell_area` gives the area of the regions named ``backshell*``
(aft of the largest diameter) when the mesh carries region tags.

Note for a slender body: a cylinder at any ``alpha > 0`` has exactly half its lateral
area windward, so the 10 x 30 m ellipsled's body alone gives 392.7 m² at 35 deg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from aeroshell.aero import flow, occlusion, panel
from aeroshell.checks import validate


@dataclass(frozen=True)
class Areas:
    """Areas of a vehicle at one attitude (m²).

    Attributes
    ----------
    alpha, beta
        Attitude (rad).
    wetted_area
        Windward, unscreened area (see the module notes).
    total_area
        Whole surface.
    backshell_area
        ``total_area - wetted_area`` (non-wetted, the paper's effective backshell).
    geometric_backshell_area
        Area of the ``backshell*`` regions, or ``None`` when the mesh has none.
    areas, wetted
        Per region: total and wetted area.
    min_inclination
        Smallest local inclination counted as wetted (rad).
    shadow
        ``"occlusion"`` or ``"backface"``.
    """

    alpha: float
    beta: float
    wetted_area: float
    total_area: float
    backshell_area: float
    geometric_backshell_area: float | None
    areas: dict = field(default_factory=dict)
    wetted: dict = field(default_factory=dict)
    min_inclination: float = 0.0
    shadow: str = "occlusion"

    def __post_init__(self) -> None:
        validate.non_negative("wetted_area", self.wetted_area, "m^2")
        validate.positive("total_area", self.total_area, "m^2")
        if self.wetted_area > self.total_area * (1 + 1e-12):
            raise ValueError("wetted_area must not exceed total_area")

    @property
    def alpha_deg(self) -> float:
        return math.degrees(self.alpha)

    def as_dict(self) -> dict:
        """JSON-ready (angles in degrees, areas in m²)."""
        return {
            "alpha_deg": self.alpha_deg, "beta_deg": math.degrees(self.beta),
            "wetted_area": self.wetted_area, "total_area": self.total_area,
            "backshell_area": self.backshell_area,
            "non_wetted_area": self.backshell_area,
            "geometric_backshell_area": self.geometric_backshell_area,
            "areas": dict(self.areas), "wetted": dict(self.wetted),
            "min_inclination_deg": math.degrees(self.min_inclination),
            "shadow": self.shadow,
            "definition": "wetted = windward (n.v < 0) and not occluded; "
                          "backshell_area = total_area - wetted_area",
        }


def wetted_fraction(mesh, alpha: float, beta: float = 0.0, *, shadow: str = "occlusion",
                    min_inclination: float = 0.0, samples: int = 4) -> np.ndarray:
    """Wetted fraction (0..1) of every face at ``(alpha, beta)`` (rad).

    1 for windward unscreened faces inclined more than ``min_inclination`` (rad) to the
    flow, 0 for the rest, the exposed fraction for partly occluded faces.
    """
    validate.in_range("alpha", alpha, -math.pi, math.pi, "rad")
    validate.in_range("beta", beta, -0.5 * math.pi, 0.5 * math.pi, "rad")
    validate.choice("shadow", shadow, panel.SHADOWS)
    mi = validate.in_range("min_inclination", min_inclination, 0.0, 0.5 * math.pi, "rad",
                           high_open=True)
    v = flow.freestream_direction(alpha, beta)
    normals = np.asarray(mesh.face_normals, dtype=float)
    c = normals @ v
    frac = (c < -math.sin(mi)).astype(float) if mi > 0 else (c < 0.0).astype(float)
    if shadow == "occlusion":
        idx, hidden = occlusion.occluded_faces(mesh, v, samples=samples)
        frac[idx] *= 1.0 - hidden
    return frac


def areas_at(mesh, alpha: float, beta: float = 0.0, *, shadow: str = "occlusion",
             min_inclination: float = 0.0, samples: int = 4) -> Areas:
    """Wetted, total, non-wetted and per-region areas of ``mesh`` at ``(alpha, beta)`` (rad).

    See the module notes for the definitions.
    """
    from aeroshell.geometry.properties import face_regions

    frac = wetted_fraction(mesh, alpha, beta, shadow=shadow, min_inclination=min_inclination,
                           samples=samples)
    a = np.asarray(mesh.area_faces, dtype=float)
    regions = face_regions(mesh)
    names = list(mesh.metadata.get("region_names") or sorted(set(regions)))
    per = {str(n): float(a[regions == n].sum()) for n in names}
    wet = {str(n): float((a * frac)[regions == n].sum()) for n in names}
    total = float(a.sum())
    wetted = float((a * frac).sum())
    back = [n for n in per if n.startswith("backshell")]
    return Areas(
        alpha=float(alpha), beta=float(beta), wetted_area=wetted, total_area=total,
        backshell_area=total - wetted,
        geometric_backshell_area=sum(per[n] for n in back) if back else None,
        areas=per, wetted=wet, min_inclination=float(min_inclination), shadow=shadow,
    )
