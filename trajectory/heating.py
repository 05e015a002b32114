"""Stagnation heating along a flight through one interface: :class:`HeatingGrid`.

A heating model is a table of ``ln q`` (q the heat flux, W/m^2) over ``ln rho`` (kg/m^3)
and ``ln V`` (m/s). The kernel interpolates it bilinearly, extrapolating linearly beyond the
grid (``aeroshell.trajectory.eom_tables.heat_rate``), and sets q = 0 where rho < :data:`RHO_MIN`
(1e-14 kg/m^3).
It integrates the heat load (J/m^2) and tracks the peak heat rate.

- :func:`sutton_graves`: the stagnation-point relation of Sutton and Graves (1971),
  ``q = k sqrt(rho / R_n) V^3``; ln q is linear in ln rho and ln V, so a 2 x 2 grid with
  linear extrapolation is exact everywhere.
- :func:`from_database`: any object with ``flight_grid(alpha_deg, quantity="peak") ->
  (ln_rho, ln_v, ln_q)`` (the aerothermal database of ``aeroshell.aero.heating``, the peak over the
  body), taken by duck typing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from aeroshell.checks import validate

#: Below this density (kg/m^3) the heat flux is zero.
RHO_MIN = 1e-14
#: Sutton-Graves constant for Mars (CO2) atmospheres, SI (kg^0.5 / m): Sutton and Graves,
#: "A general stagnation-point convective heating equation for arbitrary gas mixtures",
#: NASA TR R-376 (1971).
K_MARS = 1.9027e-4


@dataclass(frozen=True)
class HeatingGrid:
    """``ln_q`` (ln W/m^2), shape (len(ln_rho), len(ln_v)), over ``ln_rho`` (ln kg/m^3) and
    ``ln_v`` (ln m/s), both strictly increasing, at least 2 points each; ``label`` says which
    model."""

    ln_rho: np.ndarray
    ln_v: np.ndarray
    ln_q: np.ndarray
    label: str = "heating"

    def __post_init__(self) -> None:
        r = validate.finite_array("heating ln_rho", self.ln_rho)
        v = validate.finite_array("heating ln_v", self.ln_v)
        for name, a in (("ln_rho", r), ("ln_v", v)):
            if a.size < 2 or np.any(np.diff(a) <= 0):
                raise ValueError(f"heating {name} must be strictly increasing with at least "
                                 f"2 points, got {a.size}")
        q = np.asarray(self.ln_q, dtype=float)
        if q.shape != (r.size, v.size):
            raise ValueError(f"heating ln_q must have shape ({r.size}, {v.size}), "
                             f"got {q.shape}")
        if not np.all(np.isfinite(q)):
            raise ValueError("heating ln_q must be finite")
        object.__setattr__(self, "ln_rho", r)
        object.__setattr__(self, "ln_v", v)
        object.__setattr__(self, "ln_q", np.ascontiguousarray(q))

    def rate(self, density, speed) -> np.ndarray:
        """Heat flux (W/m^2) at densities (kg/m^3) and speeds (m/s), as the kernel has it."""
        from aeroshell.trajectory import eom_tables

        rho = np.atleast_1d(np.asarray(density, float))
        vel = np.broadcast_to(np.asarray(speed, float), rho.shape)
        return np.array([eom_tables.heat_rate(float(a), float(b), self.ln_rho, self.ln_v, self.ln_q,
                                       RHO_MIN) for a, b in zip(rho, vel, strict=True)])


def sutton_graves(nose_radius: float, k: float = K_MARS) -> HeatingGrid:
    """Sutton-Graves stagnation heat flux ``k sqrt(rho/R_n) V^3`` (W/m^2) for a nose radius
    (m); ``k`` defaults to the Mars (CO2) value 1.9027e-4 kg^0.5/m."""
    rn = validate.positive("nose_radius", nose_radius, "m")
    k = validate.positive("k", k)
    ln_rho = np.log([1e-10, 1.0])
    ln_v = np.log([100.0, 10000.0])
    ln_q = (math.log(k) - 0.5 * math.log(rn) + 0.5 * ln_rho[:, None] + 3.0 * ln_v[None, :])
    return HeatingGrid(ln_rho, ln_v, ln_q, f"sutton-graves(Rn={rn:g} m)")


def from_database(obj, alpha_deg: float, quantity: str = "peak") -> HeatingGrid:
    """A grid from any object with ``flight_grid(alpha_deg, quantity=...) -> (ln_rho, ln_v,
    ln_q)``; the label names the object's class and the angle of attack."""
    fn = getattr(obj, "flight_grid", None)
    if not callable(fn):
        raise ValueError(f"heating database {type(obj).__name__} has no flight_grid(alpha_deg, "
                         "quantity) method")
    a = validate.in_range("alpha_deg", alpha_deg, -180.0, 180.0, "deg")
    ln_rho, ln_v, ln_q = fn(a, quantity=quantity)
    return HeatingGrid(np.asarray(ln_rho, float), np.asarray(ln_v, float),
                       np.asarray(ln_q, float),
                       f"{type(obj).__name__}(alpha={a:g} deg, {quantity})")
