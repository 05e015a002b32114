"""Heating databases: stagnation, peak and radiative heat flux over (density, speed, alpha).

A :class:`HeatingDatabase` is a pandas frame (one row per condition, :data:`COLUMNS`) plus a
``meta`` dict (mesh hash, options, nose radius, grid, software), written to Parquet with the
metadata in the schema (key ``aeroshell-heating``) or to a plain CSV with the metadata in its
sidecar ``<name>.csv.json`` (:mod:`aeroshell.geometry.files`), like
:class:`aeroshell.aero.table.AeroTable`.

The grid is uniform in ``ln rho`` and ``ln V`` so that a trajectory can interpolate
``ln q`` bilinearly inside its numba loop (:meth:`HeatingDatabase.flight_grid`); the default
spacing (:data:`D_LN_RHO`, :data:`D_LN_V`) keeps that interpolation within
:data:`INTERPOLATION_TOLERANCE` of a direct solution (``tests/integration/test_heating_table.py``).
"""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from aeroshell.aero import flow
from aeroshell.aero import heating as ht
from aeroshell.aero import heating_kernels as hk
from aeroshell.checks import validate

if TYPE_CHECKING:  # pandas is imported by what builds or reads a frame, not by this module
    import pandas as pd

#: Columns of :attr:`HeatingDatabase.frame`.
COLUMNS = ("density", "velocity", "alpha_deg", "q_stagnation", "q_peak", "q_radiative",
           "peak_face", "peak_x", "peak_y", "peak_z", "valid")
#: Quantities of :meth:`HeatingDatabase.flight_grid` (W/m^2).
QUANTITIES = ("peak", "stagnation", "radiative", "peak+radiative", "stagnation+radiative")
#: Default grid: densities and speeds covered (kg/m^3, m/s) and steps in their logarithms.
DENSITY_RANGE = (1e-7, 1e-1)
VELOCITY_RANGE = (500.0, 7500.0)
D_LN_RHO = 0.25
D_LN_V = 0.04
#: Largest |ln q (bilinear) - ln q (direct)| of the default grid off its nodes (turbulent).
INTERPOLATION_TOLERANCE = 0.02
#: Floor of the heat fluxes before the logarithm (W/m^2): radiative heating is 0 below 6 km/s.
Q_FLOOR = 1e-3
_KEY = b"aeroshell-heating"
_FORMAT = 1


def _flux(quantity: str, stagnation, peak, radiative):
    """The heat flux (W/m^2) one of :data:`QUANTITIES` names, from its parts (arrays or frame
    columns; ``radiative`` may be None for a quantity without it)."""
    if quantity == "peak":
        return peak
    if quantity == "stagnation":
        return stagnation
    if quantity == "radiative":
        return radiative
    return (peak if quantity == "peak+radiative" else stagnation) + radiative


def _ln_q(q: np.ndarray) -> np.ndarray:
    """``ln q`` of heat fluxes (W/m^2), floored at :data:`Q_FLOOR` first."""
    return np.log(np.maximum(q, Q_FLOOR))


@dataclass
class HeatingDatabase:
    """Heat flux of one vehicle over a grid of conditions.

    Attributes
    ----------
    frame : pandas.DataFrame with :data:`COLUMNS` (W/m^2, kg/m^3, m/s, deg, m); rows ordered by
        alpha, density, velocity (fastest)
    meta : provenance (mesh hash, faces, options, nose radius, grid, software)
    """

    frame: pd.DataFrame
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        missing = [c for c in COLUMNS if c not in self.frame.columns]
        if missing:
            raise ValueError(f"HeatingDatabase frame is missing columns {missing}")

    def __len__(self) -> int:
        return len(self.frame)

    @property
    def alphas_deg(self) -> np.ndarray:
        return np.unique(self.frame["alpha_deg"].to_numpy())

    def _grid(self, alpha_deg: float, column) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        f = self.frame[np.isclose(self.frame["alpha_deg"].to_numpy(), alpha_deg, atol=1e-9)]
        f = f.sort_values(["density", "velocity"])
        rho = np.unique(f["density"].to_numpy())
        v = np.unique(f["velocity"].to_numpy())
        vals = column(f).reshape(rho.size, v.size)
        return rho, v, vals

    def flight_grid(self, alpha_deg: float, quantity: str = "peak"
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(ln_rho, ln_v, ln_q)`` for bilinear interpolation in ``(ln rho, ln V)``.

        Parameters
        ----------
        alpha_deg : angle of attack (deg), within the table's range; between two tabulated
            angles ``ln q`` is interpolated linearly in alpha
        quantity : one of :data:`QUANTITIES` ("peak": the peak anywhere on the body;
            "stagnation": at the stagnation point; "+radiative" adds Tauber-Sutton)

        Returns
        -------
        ln_rho : (n,) increasing, uniform; ln_v : (m,) increasing, uniform;
        ln_q : (n, m) C-contiguous, ln of the heat flux in W/m^2 (floored at 1e-3 W/m^2)
        """
        validate.choice("quantity", quantity, QUANTITIES)
        a = validate.number("alpha_deg", alpha_deg, "deg")
        al = self.alphas_deg
        if a < al[0] - 1e-9 or a > al[-1] + 1e-9:
            raise ValueError(f"alpha_deg must be in [{al[0]:g}, {al[-1]:g}] (the table's), "
                             f"got {a:g}")

        def col(f):
            q = _flux(quantity, f["q_stagnation"], f["q_peak"], f["q_radiative"])
            return _ln_q(q.to_numpy(dtype=float))

        j = int(np.clip(np.searchsorted(al, a), 1, max(al.size - 1, 1)))
        if al.size == 1 or abs(a - al[j - 1]) < 1e-9:
            rho, v, lq = self._grid(al[j - 1] if al.size > 1 else al[0], col)
        elif abs(a - al[j]) < 1e-9:
            rho, v, lq = self._grid(al[j], col)
        else:
            rho, v, l0 = self._grid(al[j - 1], col)
            _, _, l1 = self._grid(al[j], col)
            t = (a - al[j - 1]) / (al[j] - al[j - 1])
            lq = (1.0 - t) * l0 + t * l1
        return (np.ascontiguousarray(np.log(rho)), np.ascontiguousarray(np.log(v)),
                np.ascontiguousarray(lq))

    def evaluate(self, density, velocity, alpha_deg: float, quantity: str = "peak"):
        """Heat flux (W/m^2) interpolated as a trajectory would (bilinear in ln, exp)."""
        lr, lv, lq = self.flight_grid(alpha_deg, quantity)
        rho = np.atleast_1d(np.asarray(density, dtype=float))
        v = np.atleast_1d(np.asarray(velocity, dtype=float))
        if np.any(~(rho > 0)) or np.any(~(v > 0)):
            raise ValueError("density (kg/m^3) and velocity (m/s) must be > 0")
        rho, v = np.broadcast_arrays(rho, v)
        out = np.exp(hk.bilinear_many(lr, lv, lq, np.log(rho).ravel().copy(),
                                      np.log(v).ravel().copy()))
        return out.reshape(rho.shape) if out.size > 1 else float(out[0])

    # ---------------------------------------------------------------- files
    def write(self, path) -> Path:
        """Write ``.parquet`` (metadata in the schema) or ``.csv`` (metadata in the sidecar
        ``<name>.csv.json``) atomically; returns the path."""
        from aeroshell.geometry.files import write_frame

        p = Path(path)
        if p.suffix.lower() not in (".parquet", ".csv"):
            raise ValueError(f"heating database file must end in .parquet or .csv, got "
                             f"{p.name!r}")
        blob = json.dumps({"format": _FORMAT, "meta": self.meta}, allow_nan=False)
        return write_frame(p, self.frame.loc[:, list(COLUMNS)], blob, "# aeroshell-heating ",
                           parquet_key=_KEY)


def read_database(path) -> HeatingDatabase:
    """Load a file written by :meth:`HeatingDatabase.write` (``ValueError`` otherwise)."""
    from aeroshell.geometry.files import read_frame

    p = Path(path)
    if not p.is_file():
        raise ValueError(f"heating database {str(p)!r} does not exist or is not a file")
    try:
        frame, blob = read_frame(p, "# aeroshell-heating ", parquet_key=_KEY)
    except ValueError as exc:
        raise ValueError(f"{p.name}: not an aeroshell heating database ({exc})") from None
    except Exception as exc:  # pyarrow errors
        raise ValueError(f"{p.name}: cannot read ({type(exc).__name__}: {exc})") from None
    return HeatingDatabase(frame.loc[:, list(COLUMNS)], blob.get("meta", {}))


def default_grid(density_range=DENSITY_RANGE, velocity_range=VELOCITY_RANGE,
                 d_ln_rho: float = D_LN_RHO, d_ln_v: float = D_LN_V
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Densities (kg/m^3) and speeds (m/s) uniform in their logarithms, covering the ranges."""
    out = []
    for name, (lo, hi), d, unit in (("density", density_range, d_ln_rho, "kg/m^3"),
                                    ("velocity", velocity_range, d_ln_v, "m/s")):
        lo = validate.positive(f"{name} low", lo, unit)
        hi = validate.positive(f"{name} high", hi, unit)
        if not hi > lo:
            raise ValueError(f"{name} range must have high > low, got {lo:g}..{hi:g} {unit}")
        d = validate.positive(f"{name} log step", d)
        n = max(int(math.ceil(math.log(hi / lo) / d - 1e-9)) + 1, 2)
        out.append(np.exp(np.linspace(math.log(lo), math.log(hi), n)))
    return out[0], out[1]


def _conditions(alpha_deg, density, velocity, beta_deg: float,
                opt: ht.HeatingOptions) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The checked angles (deg), densities (kg/m^3) and speeds (m/s) of a database (the
    default grid where a grid is None)."""
    a = validate.finite_array("alpha_deg", alpha_deg, "deg")
    for x in a:
        validate.in_range("alpha_deg", x, -180.0, 180.0, "deg")
    validate.in_range("beta_deg", beta_deg, -90.0, 90.0, "deg")
    if density is None or velocity is None:
        d0, v0 = default_grid()
        density = d0 if density is None else density
        velocity = v0 if velocity is None else velocity
    rho = validate.finite_array("density", density, "kg/m^3")
    vel = validate.finite_array("velocity", velocity, "m/s")
    for name, g in (("density", rho), ("velocity", vel)):
        if np.any(g <= 0) or np.any(np.diff(g) <= 0):
            raise ValueError(f"{name} grid must be positive and increasing")
        if g.size > 2 and not np.allclose(np.diff(np.log(g)), np.diff(np.log(g))[0],
                                          rtol=1e-6, atol=1e-12):
            raise ValueError(f"{name} grid must be uniform in its logarithm (trajectory "
                             "interpolation assumes it)")
    return a, rho, vel


def _cp_max(vel: np.ndarray, opt: ht.HeatingOptions) -> tuple[np.ndarray, np.ndarray]:
    """Each speed's free-stream Mach number at the options' temperature and its Newtonian
    ``Cp_max`` (Mach floored at 1)."""
    mach_v = vel / math.sqrt(opt.gas.gamma * ht.GAS_CONSTANT * opt.temperature)
    return mach_v, np.array([flow.cp_max(max(m, 1.0), opt.gamma) for m in mach_v])


def _grid_at(mesh, alpha_deg: float, beta_deg: float, rho, vel, cpm,
             opt: ht.HeatingOptions) -> tuple[np.ndarray, float]:
    """Stagnation and peak heat flux (W/m^2) and the peak's face at every (density, speed)
    of the grid (density outer, speed fastest) at one angle: ``(n, 3)``, and the nose radius
    (m) used."""
    mu0, t0, s_mu = ht.SUTHERLAND_CO2
    geo = ht.flow_geometry(mesh, math.radians(alpha_deg), math.radians(beta_deg))
    rn = opt.nose_radius if opt.nose_radius is not None else \
        ht.effective_nose_radius(mesh, geo)
    out = hk.grid_heating(geo.w, geo.x, geo.r, geo.order, geo.pred, rho, vel, cpm,
                          opt.temperature, ht.GAS_CONSTANT, opt.gamma,
                          opt.wall_temperature, opt.prandtl, rn, ht.K_SUTTON_GRAVES_MARS,
                          mu0, t0, s_mu, ht.REGIMES.index(opt.regime),
                          opt.re_theta_transition, opt.hot_wall,
                          ht.edge_distance(mesh, geo, opt)).reshape(-1, 3)
    return out, rn


def _radiative(rr, vv, rn: float) -> np.ndarray:
    """Tauber-Sutton radiative flux (W/m^2) at each condition."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ht.HeatingWarning)
        return np.array([ht.tauber_sutton_mars(r_, v_, rn) for r_, v_ in zip(rr, vv,
                                                                            strict=True)])


def build_database(mesh, alpha_deg, density=None, velocity=None, beta_deg: float = 0.0,
                   options: ht.HeatingOptions | None = None, progress=None) -> HeatingDatabase:
    """Heat flux of ``mesh`` over ``alpha_deg x density x velocity``.

    Parameters
    ----------
    mesh : trimesh.Trimesh (body axes, m)
    alpha_deg : angles of attack (deg), 1-D
    density, velocity : grids (kg/m^3, m/s), each uniform in its logarithm; default
        :func:`default_grid` (1e-7..1e-1 kg/m^3, 500..7500 m/s)
    beta_deg : sideslip (deg)
    options : :class:`aeroshell.aero.heating.HeatingOptions`
    progress : optional callable ``progress(done, total)``
    """
    import pandas as pd

    opt = ht.HeatingOptions() if options is None else options
    a, rho, vel = _conditions(alpha_deg, density, velocity, beta_deg, opt)
    rr, vv = np.meshgrid(rho, vel, indexing="ij")
    rr, vv = rr.ravel(), vv.ravel()
    mach_v, cpm = _cp_max(vel, opt)
    mach = np.repeat(mach_v[None, :], rho.size, axis=0).ravel()
    centroids = np.asarray(mesh.triangles_center)
    frames = []
    rn_used = None
    for k, al in enumerate(a):
        out, rn = _grid_at(mesh, al, beta_deg, rho, vel, cpm, opt)
        rn_used = rn
        qrad = _radiative(rr, vv, rn)
        face = out[:, 2].astype(np.int64)
        valid = (rr >= ht.RHO_CONTINUUM) & (vv >= ht.V_MIN_VALID) & (mach >= flow.MACH_WARN)
        frames.append(pd.DataFrame({
            "density": rr, "velocity": vv, "alpha_deg": np.full(rr.size, float(al)),
            "q_stagnation": out[:, 0], "q_peak": out[:, 1], "q_radiative": qrad,
            "peak_face": face, "peak_x": centroids[face, 0], "peak_y": centroids[face, 1],
            "peak_z": centroids[face, 2], "valid": valid}))
        if progress is not None:
            progress(k + 1, a.size)
    from aeroshell.aero import occlusion

    meta = {"mesh_hash": occlusion.mesh_hash(mesh), "n_faces": int(len(mesh.faces)),
            "options": opt.as_dict(), "nose_radius": rn_used, "beta_deg": float(beta_deg),
            "grid": {"density": [float(rho[0]), float(rho[-1]), int(rho.size)],
                     "velocity": [float(vel[0]), float(vel[-1]), int(vel.size)]},
            "units": {"q": "W/m^2", "density": "kg/m^3", "velocity": "m/s"},
            "interpolation": "bilinear in (ln rho, ln V) of ln q",
            "software": f"aeroshell {_version()}"}
    return HeatingDatabase(pd.concat(frames, ignore_index=True), meta)


def flight_grid_of_mesh(mesh, alpha_deg: float, quantity: str = "peak",
                        options: ht.HeatingOptions | None = None, density=None, velocity=None
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``build_database(mesh, [alpha_deg], ...).flight_grid(alpha_deg, quantity)``, bit for
    bit, without the database: no pandas frame (nor pandas' import, 0.2-0.5 s of a command
    that flies the ``"mesh"`` heating model) and the radiative flux computed only for a
    quantity that has it. ``(ln_rho, ln_v, ln_q)`` as :meth:`HeatingDatabase.flight_grid`
    returns them (ln kg/m^3, ln m/s, ln W/m^2)."""
    validate.choice("quantity", quantity, QUANTITIES)
    opt = ht.HeatingOptions() if options is None else options
    a, rho, vel = _conditions([alpha_deg], density, velocity, 0.0, opt)
    rr, vv = np.meshgrid(rho, vel, indexing="ij")
    rr, vv = rr.ravel(), vv.ravel()
    _, cpm = _cp_max(vel, opt)
    out, rn = _grid_at(mesh, a[0], 0.0, rho, vel, cpm, opt)
    qrad = _radiative(rr, vv, rn) if "radiative" in quantity else None
    q = _flux(quantity, out[:, 0], out[:, 1], qrad)
    # the database's arithmetic: its rows (density outer, speed fastest: the frame's order
    # after its sort), the floored logarithm of a contiguous copy, the grid as its uniques
    ln_q = _ln_q(np.ascontiguousarray(q, dtype=float))
    return (np.ascontiguousarray(np.log(np.unique(rr))),
            np.ascontiguousarray(np.log(np.unique(vv))),
            np.ascontiguousarray(ln_q.reshape(rho.size, vel.size)))


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("aeroshell")
    except metadata.PackageNotFoundError:  # pragma: no cover
        return "unknown"
