"""Mars atmospheres: the Pathfinder reconstruction, an exponential model, user tables.

Every model becomes the same plain arrays for the kernel (:attr:`Atmosphere.kernel_arrays`):
``ln rho``, ``ln p`` and ``T`` against altitude, interpolated by a monotone cubic (PCHIP,
:func:`pchip`, scipy's to the bit) through the given points, sampled on a uniform grid of
:data:`GRID_STEP` (25 m) with the PCHIP derivatives and evaluated in the kernel by cubic
Hermite interpolation (C1 in altitude; it reproduces the table points exactly and an
exponential exactly).

Beyond the table
----------------
Above the highest and below the lowest point the density and pressure continue
exponentially with the local scale heights, ``d ln rho/dh`` and ``d ln p/dh`` fitted by
least squares over the top (bottom) :data:`EXTENSION_FIT` = 5 km of the table (at least three
points), from the end values; the temperature is held at the end value.

Gas
---
Speed of sound ``a = sqrt(gamma R T / M)``; the molar mass also gives the hard-sphere mean
free path ``lambda = M / (N_A sqrt(2) pi d^2 rho)`` for the Knudsen number, with ``d`` =
:data:`CO2_DIAMETER` (the Viking lower-atmosphere mixture of hard-sphere diameters, 95 % CO2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from importlib import resources
from pathlib import Path

import numpy as np
from aeroshell.checks import validate

#: Universal gas constant (J/mol/K) and Avogadro's number (1/mol), CODATA 2018.
R_UNIVERSAL = 8.314462618
N_AVOGADRO = 6.02214076e23
#: Effective hard-sphere diameter of the Mars lower-atmosphere mixture (m): CO2 4.59e-10,
#: N2 3.75e-10, Ar 3.64e-10 weighted by the Viking number fractions (Owen et al. 1977).
CO2_DIAMETER = 4.551e-10
#: Ratio of specific heats and molar mass (kg/mol) of the Pathfinder drag table
#: (aero/data/README.md): gamma 1.335, M 43.49 g/mol.
MARS_GAMMA = 1.335
MARS_MOLAR_MASS = 43.49e-3
#: Uniform altitude step of the kernel grid (m) and the extension fit window (m).
GRID_STEP = 25.0
EXTENSION_FIT = 5000.0


@dataclass(frozen=True)
class Atmosphere:
    """An atmosphere as a table against altitude (m, strictly increasing).

    Parameters
    ----------
    name
        A label.
    altitude
        Altitudes (m), strictly increasing, at least 2.
    density, pressure, temperature
        kg/m^3, Pa, K at those altitudes, all > 0.
    gamma
        Ratio of specific heats (-), in (1, 5/3].
    molar_mass
        Mean molar mass (kg/mol), > 0.
    """

    name: str
    altitude: np.ndarray
    density: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray
    gamma: float = MARS_GAMMA
    molar_mass: float = MARS_MOLAR_MASS
    _arrays: tuple = field(default=(), repr=False, compare=False)

    def __post_init__(self) -> None:
        h = validate.finite_array("atmosphere altitude", self.altitude, "m")
        if h.size < 2:
            raise ValueError(f"atmosphere altitude needs at least 2 points, got {h.size}")
        d = np.diff(h)
        if not (np.all(d > 0) or np.all(d < 0)):
            i = int(np.argmax(np.sign(d) != np.sign(d[0])))
            raise ValueError(f"atmosphere altitude must be strictly monotonic; it turns at "
                             f"row {i + 1} ({h[i + 1]:g} m after {h[i]:g} m)")
        cols = {}
        for name, unit in (("density", "kg/m^3"), ("pressure", "Pa"), ("temperature", "K")):
            a = validate.finite_array(f"atmosphere {name}", getattr(self, name), unit)
            if a.size != h.size:
                raise ValueError(f"atmosphere {name} has {a.size} values for {h.size} altitudes")
            if np.any(a <= 0):
                raise ValueError(f"atmosphere {name} must be > 0 ({unit}), got {a.min():g}")
            cols[name] = a
        order = np.argsort(h)
        object.__setattr__(self, "altitude", h[order])
        for name, a in cols.items():
            object.__setattr__(self, name, a[order])
        validate.in_range("gamma", self.gamma, 1.0, 5.0 / 3.0, low_open=True)
        validate.positive("molar_mass", self.molar_mass, "kg/mol")
        if not isinstance(self._arrays, _Reuse):
            object.__setattr__(self, "_arrays", _kernel_arrays(self))
        else:  # with_density: the pressure and temperature columns are the parent's
            object.__setattr__(self, "_arrays", _kernel_arrays(self, self._arrays.parent))

    def __reduce__(self):
        """Pickled as its columns: the kernel's 25 m grid (:attr:`kernel_arrays`, ~250 kB of
        the ~280 kB a sizing problem pickled to, sent with every chunk of a GA generation to
        the workers) is rebuilt on unpickling, bit for bit: the same columns through the same
        interpolation."""
        # every field but the derived grid, in the constructor's order (``_arrays`` is last)
        return (type(self), tuple(getattr(self, f.name) for f in fields(self)
                                  if f.name != "_arrays"))

    def with_density(self, density, name: str | None = None) -> Atmosphere:
        """The same table with another density column (kg/m^3, on the same altitudes): the
        kernel's pressure and temperature columns are reused, only ln rho is interpolated
        again (the same arrays as a new :class:`Atmosphere` of these columns would have)."""
        return Atmosphere(self.name if name is None else name, self.altitude, density,
                          self.pressure, self.temperature, self.gamma, self.molar_mass,
                          _Reuse(self))

    @property
    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """``(atm, atmp)`` for :func:`aeroshell.trajectory.eom_tables.atm_eval` (see its
        docstring)."""
        return self._arrays

    def shifted(self, dh: float, name: str | None = None) -> Atmosphere:
        """The same atmosphere on an altitude scale ``dh`` (m) higher: the profile at
        ``h + dh`` is the old one at ``h`` (moves an areoid-referenced table onto a sphere)."""
        dh = validate.number("atmosphere shift", dh, "m")
        return Atmosphere(self.name if name is None else name, self.altitude + dh,
                          self.density, self.pressure, self.temperature, self.gamma,
                          self.molar_mass)

    @property
    def specific_gas_constant(self) -> float:
        """R / M (J/kg/K)."""
        return R_UNIVERSAL / self.molar_mass

    def knudsen_constant(self, length: float) -> float:
        """``C`` with Kn = C / rho for a reference length (m): M/(N_A sqrt 2 pi d^2 L)."""
        return self.molar_mass / (N_AVOGADRO * math.sqrt(2.0) * math.pi * CO2_DIAMETER**2
                                  * validate.positive("reference length", length, "m"))

    def at(self, altitude) -> dict[str, np.ndarray]:
        """Density, pressure, temperature and speed of sound at altitudes (m), as the
        kernel sees them."""
        from aeroshell.trajectory import eom_tables

        h = np.atleast_1d(np.asarray(altitude, dtype=float))
        res = eom_tables.atm_eval_many(h, *self._arrays)
        t = res[:, 2]
        return {"density": res[:, 0], "pressure": res[:, 1], "temperature": t,
                "speed_of_sound": np.sqrt(self.gamma * self.specific_gas_constant * t)}


def _slope(h: np.ndarray, y: np.ndarray, top: bool) -> float:
    if top:
        sel = h >= h[-1] - EXTENSION_FIT
        if sel.sum() < 3:
            sel = np.arange(h.size) >= h.size - 3
    else:
        sel = h <= h[0] + EXTENSION_FIT
        if sel.sum() < 3:
            sel = np.arange(h.size) < 3
    if sel.sum() < 2:
        sel = np.ones(h.size, bool)
    return float(np.polyfit(h[sel], y[sel], 1)[0])


def _pchip_edge(h0: float, h1: float, m0: float, m1: float) -> float:
    d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if np.sign(d) != np.sign(m0):
        return 0.0
    if np.sign(m0) != np.sign(m1) and abs(d) > 3.0 * abs(m0):
        return 3.0 * m0
    return float(d)


def pchip(x: np.ndarray, y: np.ndarray, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The PCHIP interpolant (Fritsch-Carlson, shape-preserving; one-sided three-point ends,
    Moler's pchiptx) of ``y(x)`` and its derivative at ``xi`` (``x`` strictly increasing).

    The same operations, in the same order, as ``scipy.interpolate.PchipInterpolator`` and
    its ``PPoly`` evaluation, so the numbers are bit for bit scipy's (a unit test compares):
    here so that flying a case does not import ``scipy.interpolate`` (about 0.8 s, with
    scipy.spatial and scipy.sparse)."""
    hk = x[1:] - x[:-1]
    mk = (y[1:] - y[:-1]) / hk
    if y.size == 2:
        dk = np.array([mk[0], mk[0]])
    else:
        smk = np.sign(mk)
        flat = (smk[1:] != smk[:-1]) | (mk[1:] == 0) | (mk[:-1] == 0)
        w1 = 2 * hk[1:] + hk[:-1]
        w2 = hk[1:] + 2 * hk[:-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            whmean = (w1 / mk[:-1] + w2 / mk[1:]) / (w1 + w2)
        dk = np.zeros_like(y)
        dk[1:-1][~flat] = 1.0 / whmean[~flat]
        dk[0] = _pchip_edge(hk[0], hk[1], mk[0], mk[1])
        dk[-1] = _pchip_edge(hk[-1], hk[-2], mk[-1], mk[-2])
    dx = np.diff(x)
    slope = np.diff(y) / dx
    t = (dk[:-1] + dk[1:] - 2 * slope) / dx
    c0, c1, c2, c3 = t / dx, (slope - dk[:-1]) / dx - t, dk[:-1], y[:-1]
    i = np.clip(np.searchsorted(x, xi, side="right") - 1, 0, x.size - 2)
    s = xi - x[i]
    s2 = s * s
    value = ((c3[i] + c2[i] * s) + c1[i] * s2) + c0[i] * (s2 * s)
    slope_at = (c2[i] + (c1[i] * s) * 2.0) + (c0[i] * s2) * 3.0
    return value, slope_at


class _Reuse(tuple):
    """:meth:`Atmosphere.with_density`'s marker: the parent whose pressure and temperature
    kernel columns are reused."""

    def __new__(cls, parent):
        obj = super().__new__(cls, ())
        obj.parent = parent
        return obj


def _kernel_arrays(atm: Atmosphere, parent: Atmosphere | None = None
                   ) -> tuple[np.ndarray, np.ndarray]:
    h = atm.altitude
    cols = [np.log(atm.density), np.log(atm.pressure), atm.temperature]
    n = int(math.ceil((h[-1] - h[0]) / GRID_STEP)) + 1
    dh = (h[-1] - h[0]) / (n - 1)
    grid = h[0] + dh * np.arange(n)
    grid[-1] = h[-1]
    if parent is not None:  # the same altitudes, pressure and temperature: ln rho only
        old, oldp = parent.kernel_arrays
        arr = old.copy()
        arr[:, 0], arr[:, 1] = pchip(h, cols[0], grid)
        slopes = [_slope(h, cols[0], True), oldp[4], _slope(h, cols[0], False), oldp[6]]
        return arr, np.array([h[0], dh, float(n), *slopes])
    arr = np.empty((n, 6))
    for k, y in enumerate(cols):
        arr[:, 2 * k], arr[:, 2 * k + 1] = pchip(h, y, grid)
    slopes = [_slope(h, cols[0], True), _slope(h, cols[1], True),
              _slope(h, cols[0], False), _slope(h, cols[1], False)]
    atmp = np.array([h[0], dh, float(n), *slopes])
    return arr, atmp


#: The Pathfinder landing site on column 3 of the reconstruction (m): archive altitude 0.
PATHFINDER_GROUND_COLUMN3 = -7482.0


def pathfinder(datum: str = "sphere") -> Atmosphere:
    """The Mars Pathfinder reconstruction (trajectory/data/README.md): density, pressure and
    temperature, 1.477 to 133.373 km on column 3; gamma 1.335, M 43.49 g/mol.

    ``datum="sphere"``: against ``altitude_tacode`` (column 3: above the 3396.0 km sphere in
    the frame of the entry state; the ground at :data:`PATHFINDER_GROUND_COLUMN3`).
    ``datum="areoid"``: against height above the MOLA areoid, the height above the landing
    site plus the site's MOLA elevation
    (:data:`aeroshell.trajectory.datum.PATHFINDER_ELEVATION_MOLA`): column 3 + 7.482 km - 3.682 km
    (docs/trajectory.md, "Where the ground is")."""
    from aeroshell.trajectory.datum import PATHFINDER_ELEVATION_MOLA

    d = pathfinder_data()
    validate.choice("pathfinder atmosphere datum", datum, ("sphere", "areoid"))
    shift = 0.0 if datum == "sphere" else PATHFINDER_ELEVATION_MOLA - PATHFINDER_GROUND_COLUMN3
    name = "pathfinder" if datum == "sphere" else "pathfinder (MOLA areoid)"
    return Atmosphere(name, d[:, 2] * 1e3 + shift, d[:, 5], d[:, 8], d[:, 9])


def pathfinder_data() -> np.ndarray:
    """The raw table ``trajectory/data/pathfinder_atmosphere.dat`` (701 x 13, units of its
    header: s, km, km, deg, deg, kg/m^3 ..., Pa, K ..., g/mol)."""
    data = resources.files("aeroshell.trajectory") / "data"
    text = (data / "pathfinder_atmosphere.dat").read_text()
    rows = [line.split() for line in text.splitlines() if line.strip() and line[0] != "#"]
    return np.array(rows, dtype=float)


def exponential(surface_density: float = 0.020, scale_height: float = 11.1e3,
                temperature: float = 210.0, top: float = 200e3,
                gamma: float = MARS_GAMMA, molar_mass: float = MARS_MOLAR_MASS) -> Atmosphere:
    """rho = rho0 exp(-h/H), isothermal. Defaults: Mars, rho0 0.020 kg/m^3, H 11.1 km,
    T 210 K (NASA Mars Fact Sheet, D. R. Williams, NSSDCA). Pressure rho R T / M, so that
    its scale height is H as well (exact everywhere: the extension has the same slope)."""
    rho0 = validate.positive("surface_density", surface_density, "kg/m^3")
    H = validate.positive("scale_height", scale_height, "m")
    T = validate.positive("temperature", temperature, "K")
    top = validate.positive("top", top, "m")
    h = np.array([0.0, top])
    rho = rho0 * np.exp(-h / H)
    return Atmosphere(f"exponential(rho0={rho0:g}, H={H:g})", h, rho,
                      rho * R_UNIVERSAL / molar_mass * T, np.full(2, T), gamma, molar_mass)


def from_table(altitude, density, temperature=None, pressure=None, name: str = "table",
               gamma: float = MARS_GAMMA, molar_mass: float = MARS_MOLAR_MASS) -> Atmosphere:
    """A user table: altitude (m, strictly monotonic) and density (kg/m^3), with temperature
    (K) or pressure (Pa) or both; the missing one from the ideal gas ``p = rho R T / M``."""
    rho = validate.finite_array("atmosphere density", density, "kg/m^3")
    if temperature is None and pressure is None:
        raise ValueError("an atmosphere table needs temperature (K) or pressure (Pa) "
                         "besides altitude and density")
    rs = R_UNIVERSAL / validate.positive("molar_mass", molar_mass, "kg/mol")
    if temperature is not None:
        T = validate.finite_array("atmosphere temperature", temperature, "K")
        P = rho * rs * T if pressure is None else validate.finite_array(
            "atmosphere pressure", pressure, "Pa")
    else:
        P = validate.finite_array("atmosphere pressure", pressure, "Pa")
        if P.size == rho.size and np.all(rho > 0):
            T = P / (rho * rs)
        else:
            T = P
    return Atmosphere(name, np.asarray(altitude, float), rho, P, T, gamma, molar_mass)


def read_csv(path, gamma: float = MARS_GAMMA, molar_mass: float = MARS_MOLAR_MASS
             ) -> Atmosphere:
    """A CSV with a header naming ``altitude`` (m) and ``density`` (kg/m^3) and at least one
    of ``temperature`` (K) and ``pressure`` (Pa); ``#`` lines are comments."""
    import pandas as pd

    p = Path(path)
    if not p.is_file():
        raise ValueError(f"atmosphere table {str(p)!r} does not exist or is not a file")
    try:
        df = pd.read_csv(p, comment="#", skipinitialspace=True)
    except Exception as exc:  # parser errors
        raise ValueError(f"{p.name}: cannot read the atmosphere table ({exc})") from None
    df.columns = [str(c).strip().lower() for c in df.columns]
    for c in ("altitude", "density"):
        if c not in df.columns:
            raise ValueError(f"{p.name}: atmosphere table needs a column {c!r}; "
                             f"got {', '.join(df.columns)}")
    return from_table(df["altitude"], df["density"],
                      df["temperature"] if "temperature" in df.columns else None,
                      df["pressure"] if "pressure" in df.columns else None,
                      name=p.stem, gamma=gamma, molar_mass=molar_mass)
