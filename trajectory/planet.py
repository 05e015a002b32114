"""The planet a trajectory flies over: gravitational parameter, radius, rotation, J2.

Frames and angles (used by every module of :mod:`trajectory`)
---------------------------------------------------------------
- Position in planet-fixed spherical coordinates: radius ``r`` (m), planetocentric latitude
  and east longitude (rad inside, ``_deg`` at the edges).
- **Altitude** is ``r - radius``: above a sphere of the planet's reference radius. Gravity is
  oblate (J2), the altitude datum is not; that is the frame of the Mars Pathfinder
  reconstruction (a 3396.0 km sphere, :data:`MARS_PATHFINDER_FRAME`).
- Velocity relative to the rotating planet: speed ``V``, flight-path angle ``gamma`` (positive
  above the local horizontal) and heading ``psi`` (azimuth, clockwise from north: 90 deg is
  east). The paper's entry speeds and flight-path angles are inertial:
  :func:`inertial_to_relative` and :func:`relative_to_inertial` convert.

Constants
---------
``MARS``: gravitational parameter GM = 42828.3748574 km^3/s^2 and J2 = 8.750e-4 * sqrt(5)
(normalised C20 of JGMRO_120F, Konopliv et al., Icarus 274, 253, 2016; reference radius
3396.0 km; J2 rescaled to the equatorial radius so that J2 R^2 is kept); equatorial radius
3396.19 km (IAU WGCCRE 2015, Archinal et al., Celest. Mech. Dyn. Astr. 130:22, 2018); rotation
rate 350.89198226 deg/day = 7.0882181e-5 rad/s (same IAU report).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from aeroshell.checks import validate

#: Standard gravity (m/s^2), for Earth g and specific impulse (BIPM SI brochure).
G0 = 9.80665

_JGMRO_RADIUS = 3396.0e3
_JGMRO_J2 = 8.750e-4 * math.sqrt(5.0)


@dataclass(frozen=True)
class Planet:
    """A rotating planet with zonal (J2) gravity.

    Parameters
    ----------
    name
        A label.
    mu
        Gravitational parameter GM (m^3/s^2), > 0.
    radius
        Reference (equatorial) radius (m), > 0: the altitude datum and the J2 reference radius.
    omega
        Rotation rate (rad/s), >= 0, about the north pole.
    j2
        Second zonal harmonic (-), >= 0 (0: point-mass gravity).
    """

    name: str = "mars"
    mu: float = 4.28283748574e13
    radius: float = 3396.19e3
    omega: float = 7.0882181e-5
    j2: float = _JGMRO_J2 * (_JGMRO_RADIUS / 3396.19e3) ** 2

    def __post_init__(self) -> None:
        object.__setattr__(self, "mu", validate.positive("planet mu", self.mu, "m^3/s^2"))
        object.__setattr__(self, "radius", validate.positive("planet radius", self.radius, "m"))
        object.__setattr__(self, "omega",
                           validate.non_negative("planet omega", self.omega, "rad/s"))
        object.__setattr__(self, "j2", validate.in_range("planet j2", self.j2, 0.0, 0.1))

    @property
    def surface_gravity(self) -> float:
        """GM / radius^2 (m/s^2): the "Mars weight" of thrust-to-weight limits (3.713 for Mars)."""
        return self.mu / self.radius**2

    def spherical(self) -> Planet:
        """The same planet with point-mass gravity and no rotation (for checks)."""
        return replace(self, name=f"{self.name}-spherical", omega=0.0, j2=0.0)

    def gravity(self, r: float, lat: float) -> tuple[float, float]:
        """Radial (positive up) and northward gravity components (m/s^2) at radius ``r`` (m),
        planetocentric latitude ``lat`` (rad); the same formula as the kernel."""
        s = math.sin(lat)
        k = self.mu * self.j2 * self.radius**2 / r**4
        g_r = -self.mu / r**2 + 1.5 * k * (3.0 * s * s - 1.0)
        g_n = -3.0 * k * s * math.cos(lat)
        return g_r, g_n


#: Mars (see the module notes for the sources).
MARS = Planet()
#: The frame of the Mars Pathfinder reconstruction (trajectory/data/README.md): the JGMRO_120F
#: reference sphere of 3396.0 km as the altitude datum, J2 at that radius, Mars rotation.
MARS_PATHFINDER_FRAME = Planet(name="mars-pathfinder-frame", radius=_JGMRO_RADIUS, j2=_JGMRO_J2)


def _enu(speed: float, fpa: float, heading: float) -> np.ndarray:
    c = math.cos(fpa)
    return np.array([speed * c * math.sin(heading), speed * c * math.cos(heading),
                     speed * math.sin(fpa)])


def _from_enu(v: np.ndarray) -> tuple[float, float, float]:
    speed = float(np.linalg.norm(v))
    if speed == 0.0:
        return 0.0, 0.0, 0.0
    fpa = math.asin(max(-1.0, min(1.0, v[2] / speed)))
    heading = math.atan2(v[0], v[1]) % (2.0 * math.pi)
    return speed, fpa, heading


def inertial_to_relative(planet: Planet, r: float, lat: float, speed: float, fpa: float,
                         heading: float) -> tuple[float, float, float]:
    """Inertial speed (m/s), flight-path angle and heading (rad) at radius ``r`` (m) and
    latitude ``lat`` (rad) -> the same relative to the rotating planet: subtract the
    velocity of the ground, omega r cos(lat), eastward."""
    v = _enu(speed, fpa, heading)
    v[0] -= planet.omega * r * math.cos(lat)
    return _from_enu(v)


def relative_to_inertial(planet: Planet, r: float, lat: float, speed: float, fpa: float,
                         heading: float) -> tuple[float, float, float]:
    """The inverse of :func:`inertial_to_relative`."""
    v = _enu(speed, fpa, heading)
    v[0] += planet.omega * r * math.cos(lat)
    return _from_enu(v)
