"""Meridian profiles of axisymmetric bodies.

A profile is a list of :class:`Segment`, each a polyline in the meridian plane given as
``(r, x)`` pairs (radius from the axis and axial station from the nose, metres) and the
name of the surface region it generates. Consecutive segments share their end points.
A body profile starts and ends on the axis (``r = 0``); a ring (the IAD alone) is a
closed loop that does not touch the axis.

The functions here are pure geometry with closed-form areas and volumes where they exist,
so that tests can compare meshes against analytic values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Segment:
    """One region's part of a meridian: ``points`` is an (n, 2) array of (r, x) in metres."""

    region: str
    points: np.ndarray

    @property
    def length(self) -> float:
        d = np.diff(self.points, axis=0)
        return float(np.hypot(d[:, 0], d[:, 1]).sum())


#: Largest angle (rad) spanned by one edge on a circular arc, whatever the edge length.
MAX_ARC_STEP = math.radians(5.0)


def _arc(center: tuple[float, float], radius: float, t0: float, t1: float, n: int) -> np.ndarray:
    """Circular arc in the (r, x) plane; angle t measured so that (r, x) = c + R(sin t, -cos t)."""
    n = max(int(n), 2, int(math.ceil(abs(t1 - t0) / MAX_ARC_STEP)) + 1)
    t = np.linspace(t0, t1, n)
    return np.column_stack([center[0] + radius * np.sin(t), center[1] - radius * np.cos(t)])


def _line(p0: tuple[float, float], p1: tuple[float, float], n: int) -> np.ndarray:
    s = np.linspace(0.0, 1.0, max(int(n), 2))[:, None]
    return (1 - s) * np.asarray(p0, float) + s * np.asarray(p1, float)


def _count(length: float, max_edge: float) -> int:
    return max(2, int(math.ceil(length / max_edge)) + 1)


# --------------------------------------------------------------------------- sphere-cone
@dataclass(frozen=True)
class SphereConeStations:
    """Key stations of a sphere-cone forebody (all metres; angles in radians).

    The nose sphere (centre on the axis at ``x = rn``) meets the cone at ``(r_t, x_t)``;
    the cone meets the shoulder torus at ``(r_c, x_c)``; the shoulder reaches the base
    radius ``rb`` at ``x_s`` (the end of the forebody).
    """

    rn: float
    theta: float
    rb: float
    rs: float
    r_t: float
    x_t: float
    r_c: float
    x_c: float
    x_s: float
    shoulder_center: tuple[float, float]


def sphere_cone_stations(rb: float, theta: float, rn: float, rs: float) -> SphereConeStations:
    """Stations of the forebody with base radius ``rb``, cone half-angle ``theta`` (rad),
    nose radius ``rn`` and shoulder radius ``rs``."""
    r_t = rn * math.cos(theta)
    x_t = rn * (1.0 - math.sin(theta))
    # shoulder circle centre: at radius rb - rs; tangent to the cone
    r_c = (rb - rs) + rs * math.cos(theta)
    # cone line: x = x_t + (r - r_t)/tan(theta)
    x_c = x_t + (r_c - r_t) / math.tan(theta)
    # centre of shoulder is inward-aft of the cone end along the inward normal
    cx = x_c + rs * math.sin(theta)
    return SphereConeStations(
        rn=rn, theta=theta, rb=rb, rs=rs, r_t=r_t, x_t=x_t, r_c=r_c, x_c=x_c, x_s=cx,
        shoulder_center=(rb - rs, cx),
    )


def sphere_cone_forebody_area(rb: float, theta: float, rn: float, rs: float) -> dict[str, float]:
    """Closed-form areas (m²) of the nose cap, cone and fore shoulder (up to r = rb)."""
    st = sphere_cone_stations(rb, theta, rn, rs)
    nose = 2.0 * math.pi * rn**2 * (1.0 - math.sin(theta))
    slant = (st.r_c - st.r_t) / math.sin(theta)
    cone = math.pi * (st.r_t + st.r_c) * slant
    # torus zone: point = (a + rs cos u, cx - rs sin u), u from theta to 0
    # for u from theta (cone tangency) down to 0 (max radius): dA = 2*pi*r*rs du
    a = rb - rs
    shoulder = 2.0 * math.pi * rs * (a * theta + rs * math.sin(theta))
    return {"nose": nose, "forebody": cone, "shoulder": shoulder}


def sphere_cone_profile(
    rb: float,
    theta: float,
    rn: float,
    rs: float,
    backshell_theta: float,
    backshell_top_radius: float,
    max_edge: float,
) -> list[Segment]:
    """Closed meridian of a sphere-cone with a conical backshell and flat top.

    The shoulder torus continues past the base radius until it is tangent to the backshell
    cone (half-angle ``backshell_theta`` from the axis, closing aft), which runs to the
    radius ``backshell_top_radius``, closed by a flat cap.
    """
    st = sphere_cone_stations(rb, theta, rn, rs)
    segs: list[Segment] = []
    # nose cap: sphere centre (0, rn); at polar angle t: (rn sin t, rn - rn cos t)
    t_end = math.pi / 2 - theta
    segs.append(Segment("nose", _arc((0.0, rn), rn, 0.0, t_end, _count(rn * t_end, max_edge))))
    cone_len = (st.r_c - st.r_t) / math.sin(theta)
    segs.append(
        Segment("forebody", _line((st.r_t, st.x_t), (st.r_c, st.x_c), _count(cone_len, max_edge)))
    )
    a, cx = st.shoulder_center
    if rs > 0:
        # arc angle t with (r, x) = (a, cx) + rs (sin t, -cos t): cone tangency at t = pi/2 - theta
        t0 = math.pi / 2 - theta
        segs.append(
            Segment("shoulder", _arc((a, cx), rs, t0, math.pi / 2, _count(rs * theta, max_edge)))
        )
        # aft part of the shoulder: from t = pi/2 to tangency with the backshell cone
        t1 = math.pi / 2 + backshell_theta
        aft = _arc((a, cx), rs, math.pi / 2, t1, _count(rs * (t1 - math.pi / 2), max_edge))
        p_b = aft[-1]
    else:
        aft = None
        p_b = np.array([rb, st.x_c])
    # backshell cone from p_b inward-aft to the top radius
    r_top = backshell_top_radius
    x_top = p_b[1] + (p_b[0] - r_top) / math.tan(backshell_theta)
    back_len = (p_b[0] - r_top) / math.sin(backshell_theta)
    line = _line(tuple(p_b), (r_top, x_top), _count(back_len, max_edge))
    back = line if aft is None else np.vstack([aft, line[1:]])
    segs.append(Segment("backshell", back))
    cap = _line((r_top, x_top), (0.0, x_top), _count(r_top, max_edge))
    segs.append(Segment("backshell_cap", cap))
    return segs


def backshell_analytic(
    rb: float, theta: float, rn: float, rs: float, backshell_theta: float, r_top: float
) -> dict[str, float]:
    """Closed-form areas (m²) of the aft shoulder, backshell cone and cap, and the volume (m³)
    of the whole closed sphere-cone body."""
    st = sphere_cone_stations(rb, theta, rn, rs)
    a, cx = st.shoulder_center
    # aft shoulder: u from 0 (max radius) to backshell_theta (cone tangency), r = a + rs cos u
    u1 = backshell_theta
    aft = 2.0 * math.pi * rs * (a * u1 + rs * math.sin(u1))
    r_b = a + rs * math.cos(u1)
    x_b = cx + rs * math.sin(u1)
    slant = (r_b - r_top) / math.sin(backshell_theta)
    cone = math.pi * (r_b + r_top) * slant
    cap = math.pi * r_top**2
    x_top = x_b + (r_b - r_top) / math.tan(backshell_theta)
    return {
        "backshell": aft + cone,
        "backshell_cap": cap,
        "x_top": x_top,
    }


# --------------------------------------------------------------------------- ellipsled
def ellipsled_profile(
    length: float, radius: float, nose_length: float, max_edge: float
) -> list[Segment]:
    """Meridian of an ellipsled of unit aspect: semi-elliptical nose of axial length
    ``nose_length`` and radius ``radius``, a cylinder to ``length`` and a flat base.

    The cross-section is made elliptical afterwards by scaling ``z``.
    """
    # ellipse: r = R sin t, x = Ln (1 - cos t), t in [0, pi/2]; sample by arc length
    t = np.linspace(0.0, math.pi / 2, 4001)
    r = radius * np.sin(t)
    x = nose_length * (1.0 - np.cos(t))
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(r), np.diff(x)))])
    n = _count(s[-1], max_edge)
    # cluster towards the nose tip for blunt noses: uniform in arc length is fine
    si = np.linspace(0.0, s[-1], n)
    ti = np.interp(si, s, t)
    nose = np.column_stack([radius * np.sin(ti), nose_length * (1.0 - np.cos(ti))])
    body_len = length - nose_length
    segs = [Segment("nose", nose)]
    if body_len > 0:
        segs.append(
            Segment("body", _line((radius, nose_length), (radius, length),
                                  _count(body_len, max_edge)))
        )
    segs.append(Segment("base", _line((radius, length), (0.0, length), _count(radius, max_edge))))
    return segs
