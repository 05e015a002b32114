"""Packaging density and ballistic coefficient (paper Table 2 and section IV.C).

Packaging density
    ``rho = m / V``: entry mass (kg) over the volume (m³) the outer mould line encloses.
    :data:`PAPER_TABLE2` is the paper's Table 2 (kg/m³, 10 m sphere-cone and 10 x 30 m
    ellipsled, 20-100 t); each column implies a volume ``m / rho``: 247.2 m³ for the
    sphere-cone and 2222 m³ for the ellipsled (the 60 t ellipsled entry, 26.0 kg/m³,
    implies 2308 m³ and is out of line with the rest: 27.0 is what 2222 m³ gives).
    The hemisphere-cylinder of 10 x 30 m encloses 2225.3 m³, matching the ellipsled
    column; the Pathfinder-like 10 m body encloses far less than 247.2 m³, and no backshell
    of the paper's 105.8 m² can close it around that much (:func:`max_volume_with_backshell`).

Ballistic coefficient
    ``m / (CD A_ref)`` (kg/m²) with ``CD`` at trim. The paper quotes 149 and 413 for the 20 t
    10 x 30 m and 6 x 18 m ellipsleds (its text says kg/m³; the unit is kg/m²). Photographic
    scaling by ``s`` multiplies the volume by ``s³`` and ``CD A_ref`` by ``s²``.
"""

from __future__ import annotations

import math

import numpy as np
from aeroshell.checks import validate

#: Paper Table 2: entry mass (t) -> packaging density (kg/m³) of (sphere-cone, ellipsled).
PAPER_TABLE2 = {
    20: (80.9, 9.0),
    40: (161.8, 18.0),
    60: (242.7, 26.0),
    80: (323.6, 36.0),
    100: (404.5, 44.9),
}
#: Paper section IV.C: photographically scaled ellipsleds at 20 t, packaging density (kg/m³).
PAPER_SCALED = {"8x24": 17.6, "6x18": 41.6}
#: Paper section IV.C: ballistic coefficients (kg/m²) of the 20 t 10 x 30 and 6 x 18 m
#: ellipsleds.
PAPER_BALLISTIC = {"10x30": 149.0, "6x18": 413.0}


def packaging_density(mass: float, volume: float) -> float:
    """Entry mass (kg) over enclosed volume (m³), kg/m³."""
    m = validate.positive("mass", mass, "kg")
    v = validate.positive("volume", volume, "m^3")
    return m / v


def implied_volume(mass: float, density: float) -> float:
    """Volume (m³) that a packaging density (kg/m³) implies for a mass (kg)."""
    m = validate.positive("mass", mass, "kg")
    rho = validate.positive("density", density, "kg/m^3")
    return m / rho


def enclosed_volume(mesh) -> float:
    """Volume (m³) enclosed by a closed mesh (refuses an open or inverted one)."""
    if not mesh.is_watertight:
        raise ValueError("the mesh is not closed (watertight): its enclosed volume is undefined")
    v = float(mesh.volume)
    if v <= 0.0:
        raise ValueError(f"the mesh is inverted (volume {v:g} m^3): its normals point inward")
    return v


def ballistic_coefficient(mass: float, cd: float, reference_area: float) -> float:
    """``m / (CD A_ref)`` in kg/m² (mass kg, area m²)."""
    m = validate.positive("mass", mass, "kg")
    c = validate.positive("CD", cd)
    a = validate.positive("reference area", reference_area, "m^2")
    return m / (c * a)


def ballistic_coefficient_at(mesh, mass: float, alpha: float, beta: float = 0.0,
                             mach: float = np.inf, model: str = "newtonian", **aero) -> dict:
    """Ballistic coefficient of ``mesh`` at ``alpha`` (rad), normally its trim angle.

    The default pressure model is plain Newtonian (``Cp_max = 2``), the paper's ("a
    Newtonian impact model"); ``CD`` and hence the ballistic coefficient scale with
    ``Cp_max`` (the modified-Newtonian default of :mod:`aeroshell.aero.panel` gives 6 % less drag).

    Returns
    -------
    dict
        ``ballistic_coefficient`` (kg/m²), ``CD``, ``reference_area`` (m²), ``LD``.
    """
    from aeroshell.aero import panel

    ref = panel.reference_of(mesh)
    c = panel.coefficients(mesh, alpha, beta, mach, model=model, reference=ref, **aero)
    return {"ballistic_coefficient": ballistic_coefficient(mass, c["CD"], ref.area),
            "CD": c["CD"], "reference_area": ref.area, "LD": c["LD"]}


def table2(volumes: dict[str, float], masses_t=(20, 40, 60, 80, 100)):
    """Packaging densities beside the paper's Table 2.

    Parameters
    ----------
    volumes
        ``{"sphere_cone": V, "ellipsled": V}`` enclosed volumes (m³).
    masses_t
        Entry masses (t); the paper's values appear where it has them.

    Returns
    -------
    pandas.DataFrame
        Per mass: ``paper_<name>`` (kg/m³), ``paper_volume_<name>`` (m³ implied),
        ``<name>`` (ours, kg/m³) and ``ratio_<name>`` (ours / paper).
    """
    import pandas as pd

    names = ("sphere_cone", "ellipsled")
    unknown = sorted(set(volumes) - set(names))
    if unknown:
        raise ValueError(f"volumes keys must be among {', '.join(names)}; got {unknown}")
    rows = []
    for mt in masses_t:
        m = validate.positive("entry mass", mt, "t") * 1000.0
        row = {"mass_t": float(mt)}
        paper = PAPER_TABLE2.get(int(mt)) if float(mt).is_integer() else None
        for j, name in enumerate(names):
            if name not in volumes:
                continue
            p = None if paper is None else paper[j]
            ours = packaging_density(m, volumes[name])
            row[f"paper_{name}"] = p
            row[f"paper_volume_{name}"] = None if p is None else implied_volume(m, p)
            row[name] = ours
            row[f"ratio_{name}"] = None if p is None else ours / p
        rows.append(row)
    return pd.DataFrame(rows)


def spherical_cap_volume(area: float, radius: float) -> float:
    """Largest volume (m³) a surface of ``area`` (m²) spanning a circle of ``radius`` (m)
    can enclose together with the disc of that circle: a spherical cap's (isoperimetric
    problem with a fixed boundary), ``h = sqrt(A/pi - a²)``, ``V = pi h (3a² + h²) / 6``.

    Raises ``ValueError`` when ``area`` is smaller than the disc (``pi a²``).
    """
    A = validate.positive("area", area, "m^2")
    a = validate.positive("radius", radius, "m")
    if A < math.pi * a * a:
        raise ValueError(f"area {A:g} m^2 cannot span a circle of radius {a:g} m "
                         f"(needs >= {math.pi * a * a:.6g} m^2)")
    h = math.sqrt(A / math.pi - a * a)
    return math.pi * h * (3 * a * a + h * h) / 6.0


def forebody_volume(mesh) -> tuple[float, float, float]:
    """Volume (m³) between a body of revolution's forebody and its base plane.

    The base plane is the station of the largest radius. Returns ``(volume, x_base,
    base_radius)`` (m³, m, m).
    """
    v = np.asarray(mesh.vertices, dtype=float)
    r = np.hypot(v[:, 1], v[:, 2])
    rb = float(r.max())
    ring = r >= rb * (1 - 1e-9)
    x_base = float(v[ring, 0].min())
    # divergence theorem about a point of the base plane: the base disc adds nothing
    c = np.asarray(mesh.triangles_center, dtype=float)
    front = c[:, 0] < x_base
    rel = c[front] - np.array([x_base, 0.0, 0.0])
    n = np.asarray(mesh.face_normals, dtype=float)[front]
    a = np.asarray(mesh.area_faces, dtype=float)[front]
    vol = float(np.einsum("ij,ij->i", rel, n) @ a) / 3.0
    return vol, x_base, rb


def max_volume_with_backshell(mesh, backshell_area: float) -> dict:
    """Upper bound on the volume of a body with ``mesh``'s forebody and a backshell of
    ``backshell_area`` (m²): forebody volume + :func:`spherical_cap_volume`.

    Returns ``{"forebody_volume", "max_backshell_volume", "max_volume", "base_radius"}``
    (m³, m).
    """
    vf, _, rb = forebody_volume(mesh)
    vb = spherical_cap_volume(backshell_area, rb)
    return {"forebody_volume": vf, "max_backshell_volume": vb, "max_volume": vf + vb,
            "base_radius": rb}


def min_backshell_area(mesh, volume: float) -> float:
    """Smallest backshell area (m²) that can close ``mesh``'s forebody around ``volume`` (m³):
    the spherical cap over the base circle holding ``volume - forebody volume``."""
    from scipy.optimize import brentq

    target = validate.positive("volume", volume, "m^3")
    vf, _, rb = forebody_volume(mesh)
    need = target - vf
    if need <= 0.0:
        return math.pi * rb * rb
    h = brentq(lambda h: math.pi * h * (3 * rb * rb + h * h) / 6.0 - need, 0.0,
               10.0 * (rb + need ** (1 / 3)))
    return math.pi * (rb * rb + h * h)
