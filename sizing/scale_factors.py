"""Slender-body scale factors of the structure and backshell mass models (paper Eqs. 3 and 5).

``k_structure = (s_wet,slender / s_wet,blunt)^(1/2)`` multiplies the blunt-body forebody
structure relation (Eq. 2) and ``k_backshell = ((s_total - s_wet)_slender /
s_backshell,blunt)^(1/2)`` the blunt backshell fraction (Eq. 4). The exponent 1/2 is the
paper's (that of the Euler buckling load of a pinned-pinned column).

The paper's inputs are :data:`PAPER` (m²): 349.1 and 83.5 (wetted areas at trim), 593.4
(the ellipsled's non-wetted area) and 105.8 (the sphere-cone's backshell), giving
``k_structure = 2.045`` and ``k_backshell = 2.368``. :func:`scale_factors` computes them
from meshes with the definitions of :mod:`aeroshell.aero.areas` (wetted = windward, unscreened area
at trim; non-wetted = total - wetted).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from aeroshell.checks import validate

#: The paper's areas (m², section III.C.2).
PAPER = {
    "s_wet_slender": 349.1,
    "s_wet_blunt": 83.5,
    "s_nonwet_slender": 593.4,
    "s_backshell_blunt": 105.8,
}


def k_structure(s_wet_slender: float, s_wet_blunt: float) -> float:
    """Structure scale factor ``(s_wet,slender / s_wet,blunt)^(1/2)`` (-); areas in m²."""
    a = validate.positive("s_wet_slender", s_wet_slender, "m^2")
    b = validate.positive("s_wet_blunt", s_wet_blunt, "m^2")
    return math.sqrt(a / b)


def k_backshell(s_nonwet_slender: float, s_backshell_blunt: float) -> float:
    """Backshell scale factor ``((s_total - s_wet)_slender / s_backshell,blunt)^(1/2)`` (-).

    ``s_nonwet_slender`` is the slender body's non-wetted area ``s_total - s_wet`` (m²).
    """
    a = validate.positive("s_nonwet_slender", s_nonwet_slender, "m^2")
    b = validate.positive("s_backshell_blunt", s_backshell_blunt, "m^2")
    return math.sqrt(a / b)


@dataclass(frozen=True)
class ScaleFactors:
    """The two scale factors and the areas they come from (m²).

    Attributes
    ----------
    s_wet_slender, s_wet_blunt
        Wetted areas at trim.
    s_nonwet_slender
        Slender body's ``s_total - s_wet``.
    s_backshell_blunt
        Blunt body's backshell area.
    """

    s_wet_slender: float
    s_wet_blunt: float
    s_nonwet_slender: float
    s_backshell_blunt: float

    def __post_init__(self) -> None:
        for name in ("s_wet_slender", "s_wet_blunt", "s_nonwet_slender", "s_backshell_blunt"):
            validate.positive(name, getattr(self, name), "m^2")

    @property
    def k_structure(self) -> float:
        """``(s_wet,slender / s_wet,blunt)^(1/2)``."""
        return k_structure(self.s_wet_slender, self.s_wet_blunt)

    @property
    def k_backshell(self) -> float:
        """``((s_total - s_wet)_slender / s_backshell,blunt)^(1/2)``."""
        return k_backshell(self.s_nonwet_slender, self.s_backshell_blunt)

    def scaled_slender(self, factor: float) -> ScaleFactors:
        """The factors for the slender body photographically scaled by ``factor`` (its areas
        times ``factor**2``; the blunt body unchanged): both k scale with ``factor``."""
        s = validate.positive("scale factor", factor)
        return ScaleFactors(self.s_wet_slender * s * s, self.s_wet_blunt,
                            self.s_nonwet_slender * s * s, self.s_backshell_blunt)

    def as_dict(self) -> dict:
        return {"s_wet_slender": self.s_wet_slender, "s_wet_blunt": self.s_wet_blunt,
                "s_nonwet_slender": self.s_nonwet_slender,
                "s_backshell_blunt": self.s_backshell_blunt,
                "k_structure": self.k_structure, "k_backshell": self.k_backshell}


def paper_scale_factors() -> ScaleFactors:
    """The paper's factors from its published areas (:data:`PAPER`): 2.045 and 2.368."""
    return ScaleFactors(**PAPER)


def from_areas(slender, blunt, *, blunt_backshell: str = "geometric") -> ScaleFactors:
    """Scale factors from two :class:`aeroshell.aero.areas.Areas` (each at its trim angle).

    ``blunt_backshell``: ``"geometric"`` uses the blunt body's ``backshell*`` regions (the
    paper's "backshell area of the sphere-cone"; falls back to total - wetted when the mesh
    has no tags), ``"non-wetted"`` uses its total - wetted area.
    """
    validate.choice("blunt_backshell", blunt_backshell, ("geometric", "non-wetted"))
    back = blunt.backshell_area
    if blunt_backshell == "geometric" and blunt.geometric_backshell_area is not None:
        back = blunt.geometric_backshell_area
    return ScaleFactors(s_wet_slender=slender.wetted_area, s_wet_blunt=blunt.wetted_area,
                        s_nonwet_slender=slender.backshell_area, s_backshell_blunt=back)


def scale_factors(slender_mesh, alpha_slender: float, blunt_mesh, alpha_blunt: float,
                  **kwargs) -> ScaleFactors:
    """Scale factors of a slender mesh at ``alpha_slender`` against a blunt mesh at
    ``alpha_blunt`` (rad). ``kwargs`` go to :func:`aeroshell.aero.areas.areas_at`."""
    from aeroshell.aero.areas import areas_at

    return from_areas(areas_at(slender_mesh, alpha_slender, **kwargs),
                      areas_at(blunt_mesh, alpha_blunt, **kwargs))


#: Where the k factors can come from: the vehicle's own areas (default) or the paper's.
K_SOURCES = ("vehicle", "paper", "blunt")


def k_factors(source: str = "vehicle", areas: ScaleFactors | None = None) -> dict:
    """The structure and backshell factors and where they came from.

    Parameters
    ----------
    source
        ``"vehicle"``: from ``areas`` (the vehicle's own wetted/backshell areas against the
        blunt reference, e.g. :func:`scale_factors` on its meshes); ``"paper"``: the paper's
        published areas (:data:`PAPER`: 2.045 and 2.368), to reproduce its numbers;
        ``"blunt"``: both 1 (a blunt body is its own reference: Eqs. 2 and 4).
    areas
        Required for ``"vehicle"``.

    Returns
    -------
    dict
        ``k_structure``, ``k_backshell``, ``source`` and the four areas (m², None for blunt).
    """
    validate.choice("k source", source, K_SOURCES)
    if source == "blunt":
        return {"k_structure": 1.0, "k_backshell": 1.0, "source": "blunt (Eqs. 2 and 4)",
                "s_wet_slender": None, "s_wet_blunt": None, "s_nonwet_slender": None,
                "s_backshell_blunt": None}
    if source == "paper":
        f, label = paper_scale_factors(), "paper areas (III.C.2)"
    else:
        if areas is None:
            raise ValueError("k source 'vehicle' needs the vehicle's areas (a ScaleFactors); "
                             "or choose source 'paper' or 'blunt'")
        f, label = areas, "vehicle areas"
    return {**f.as_dict(), "source": label}
