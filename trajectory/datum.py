"""Where the ground is: the MOLA areoid, the landing site's elevation, altitude above ground.

Three altitudes
---------------
- ``altitude``: ``r - planet.radius``, above the planet's reference sphere (the integration
  variable; 3396.0 km for the built-in cases, the frame of the Pathfinder reconstruction).
- ``altitude_areoid``: above the **MOLA areoid** (the datum of MOLA elevations and of Mars
  atmosphere models such as MarsGRAM), ``r - R_areoid``.
- ``altitude_agl``: above the ground, ``r - (R_areoid + elevation_mola)``.

The areoid
----------
:func:`areoid_radius` is the rotating-J2 equipotential of the gravity field of
:data:`aeroshell.trajectory.planet.MARS` (GM, J2 R², rotation) through the MOLA mean equatorial
radius :data:`MOLA_EQUATORIAL_RADIUS` = 3396.000 km (the MOLA areoid's reference: Smith et al., J.
Geophys. Res. 106(E10), 23689, 2001). It is 17.8 km lower at the poles than at the equator.
The real areoid has higher harmonics (Tharsis): at the Mars Pathfinder site the
published numbers, radius 3389.72 km at elevation -3.682 km MOLA, give a local areoid radius of
3393.40 km; this model gives 3394.09 km there (19.116 N), 0.69 km high
(:data:`AREOID_MODEL_ACCURACY`, the stated accuracy of this approximation, 1 km;
``tests/unit/test_landing_site_datum.py``).

Local-sphere approximation
--------------------------
A flight uses one areoid radius, the one at its landing site (:class:`Datum`): the areoid and
the ground are spheres through the site. This is the convention of the Pathfinder
reconstruction itself (its altitude is radius minus the site's radius). Along an eastward
near-equatorial track (the built-in cases) the J2 areoid varies by under 0.1 km; along
Pathfinder's (22.7 N to 19.1 N) by 0.7 km.

Atmospheres
-----------
With a site, an atmosphere table is read as heights above the MOLA areoid (MarsGRAM's
convention), and moved onto the flight's sphere by :attr:`Datum.areoid_offset`. The Pathfinder
profile is referenced through its own site: height above the areoid = height above the
Pathfinder landing site + the site's MOLA elevation (-3.682 km)
(:func:`aeroshell.trajectory.atmosphere.pathfinder` with ``datum="areoid"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from aeroshell.checks import validate
from aeroshell.trajectory.planet import MARS, Planet

#: The MOLA areoid's mean equatorial radius (m): Smith et al. (2001), J. Geophys. Res.
#: 106(E10), 23689-23722.
MOLA_EQUATORIAL_RADIUS = 3396.0e3
#: The stated accuracy (m) of :func:`areoid_radius` against a published areoid radius (the
#: Pathfinder site: 0.69 km; the real areoid's longitude terms reach ~1-2 km).
AREOID_MODEL_ACCURACY = 1000.0

#: Mars Pathfinder's landing site. Elevation -3682 m relative to the MOLA areoid (Smith et al.
#: 1999, Science 284, 1495; Golombek et al. 1999, J. Geophys. Res. 104(E4), 8523, as quoted in
#: docs/trajectory.md); radius 3389.72 km (the PDS EDL archive's landing radius,
#: trajectory/data/README.md); 19.116 N, 326.555 E (the reconstruction's last row, 1.48 km
#: above the site).
PATHFINDER_ELEVATION_MOLA = -3682.0
PATHFINDER_SITE_RADIUS = 3389.72e3
PATHFINDER_SITE_LAT_DEG = 19.116
#: The same site in the reconstruction's frame (the frame of the entry state): 1.202 km below
#: the archive's radius, i.e. -7.482 km on column 3 (trajectory/data/README.md).
PATHFINDER_FRAME_GROUND_RADIUS = 3396.0e3 - 7482.0


def _potential(planet: Planet, r: float, s: float) -> float:
    """Gravity + centrifugal potential (m²/s², positive convention) at radius ``r`` (m) and
    sin(latitude) ``s``."""
    p2 = 0.5 * (3.0 * s * s - 1.0)
    return (planet.mu / r * (1.0 - planet.j2 * (planet.radius / r) ** 2 * p2)
            + 0.5 * planet.omega**2 * r * r * (1.0 - s * s))


def areoid_radius(lat_deg: float, planet: Planet = MARS,
                  equatorial_radius: float = MOLA_EQUATORIAL_RADIUS) -> float:
    """Radius (m) of the rotating-J2 equipotential through ``equatorial_radius`` (m) at the
    equator, at planetocentric latitude ``lat_deg`` (deg); Newton on the potential."""
    lat = math.radians(validate.in_range("areoid lat_deg", lat_deg, -90.0, 90.0, "deg"))
    s = math.sin(lat)
    w0 = _potential(planet, equatorial_radius, 0.0)
    r = equatorial_radius
    for _ in range(20):
        h = 1.0
        f = _potential(planet, r, s) - w0
        df = (_potential(planet, r + h, s) - _potential(planet, r - h, s)) / (2.0 * h)
        step = f / df
        r -= step
        if abs(step) < 1e-6:
            break
    return r


@dataclass(frozen=True)
class Datum:
    """The landing site of a flight: its local areoid radius and its MOLA elevation.

    Parameters
    ----------
    sphere_radius
        The planet's reference radius (m), > 0: the datum of ``altitude``.
    areoid_radius
        Radius of the MOLA areoid at the site (m), > 0.
    elevation_mola
        Elevation of the ground above the MOLA areoid (m), in [-9000, 22000].
    source
        Where the elevation comes from (a citation or "default ...").
    areoid_source
        How ``areoid_radius`` was obtained.
    lat_deg
        Latitude of the site (deg) used for the areoid, optional.
    """

    sphere_radius: float
    areoid_radius: float
    elevation_mola: float
    source: str = ""
    areoid_source: str = ""
    lat_deg: float | None = None

    def __post_init__(self) -> None:
        validate.positive("datum sphere_radius", self.sphere_radius, "m")
        validate.positive("datum areoid_radius", self.areoid_radius, "m")
        validate.in_range("[flight.site] elevation_mola", self.elevation_mola, -9000.0,
                          22000.0, "m")

    @property
    def areoid_offset(self) -> float:
        """``R_areoid - sphere_radius`` (m): altitude = altitude_areoid + this."""
        return self.areoid_radius - self.sphere_radius

    @property
    def ground_radius(self) -> float:
        """Radius of the ground (m)."""
        return self.areoid_radius + self.elevation_mola

    @property
    def ground_altitude(self) -> float:
        """The ground on the sphere's altitude scale (m)."""
        return self.ground_radius - self.sphere_radius

    def areoid_height(self, altitude):
        """Height above the MOLA areoid (m) of a sphere ``altitude`` (m, scalar or array)."""
        return altitude - self.areoid_offset

    def agl(self, altitude):
        """Height above the ground (m) of a sphere ``altitude`` (m, scalar or array)."""
        return altitude - self.ground_altitude

    def with_elevation(self, elevation_mola: float, source: str) -> Datum:
        """The same areoid, another ground elevation (m MOLA)."""
        return replace(self, elevation_mola=float(elevation_mola), source=source)

    def as_dict(self) -> dict:
        """JSON-ready summary entry."""
        return {"elevation_mola": self.elevation_mola, "source": self.source,
                "areoid_radius": self.areoid_radius, "areoid_source": self.areoid_source,
                "ground_radius": self.ground_radius, "ground_altitude": self.ground_altitude,
                "sphere_radius": self.sphere_radius, "lat_deg": self.lat_deg}


def sphere_datum(planet: Planet, ground_altitude: float = 0.0) -> Datum:
    """No site given: the reference sphere is the areoid, the ground ``ground_altitude`` (m)
    above it (the documented default of a case without ``[flight.site]``)."""
    return Datum(planet.radius, planet.radius, float(ground_altitude),
                 source="none given: the reference sphere as areoid (no [flight.site])",
                 areoid_source="the planet's reference sphere")


def site_datum(planet: Planet, elevation_mola: float, source: str, lat_deg: float,
               ground_radius: float | None = None) -> Datum:
    """A site at ``elevation_mola`` (m MOLA) and ``lat_deg``: the areoid radius is
    ``ground_radius - elevation_mola`` when the frame pins the ground's radius (Pathfinder),
    else :func:`areoid_radius` at ``lat_deg``."""
    e = validate.in_range("[flight.site] elevation_mola", elevation_mola, -9000.0, 22000.0,
                          "m")
    if ground_radius is not None:
        g = validate.positive("[flight.site] ground_radius", ground_radius, "m")
        return Datum(planet.radius, g - e, e, source,
                     f"ground_radius {g:.1f} m less the elevation (the frame's own site)",
                     lat_deg)
    return Datum(planet.radius, areoid_radius(lat_deg), e, source,
                 f"rotating-J2 equipotential through {MOLA_EQUATORIAL_RADIUS / 1e3:.3f} km at "
                 f"{lat_deg:.3f} deg (aeroshell.trajectory.datum.areoid_radius)", lat_deg)
