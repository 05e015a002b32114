"""Mars Pathfinder's ballistic entry flown in AMAT (runs INSIDE AMAT's own virtual environment).

AMAT (Athul Girija's Aerocapture Mission Analysis Tool, PyPI ``amat``) is never a dependency of
aeroshell: it lives in a venv of its own and this script imports nothing from aeroshell, so that
it runs there. ``benchmarks/bench_amat.py`` runs it through a subprocess::

    python3 -m venv /work/venvs/amat && /work/venvs/amat/bin/pip install amat
    /work/venvs/amat/bin/python benchmarks/amat_pathfinder.py [--runs 7] [--cd-json FILE]

It prints ONE JSON line: AMAT's peak drag deceleration (m/s^2), its time after entry (s), the
median wall time of one trajectory over ``--runs`` runs after a warm-up, and the settings used.

The case (trajectory/data/README.md): planet-relative entry state 7478.63 m/s, flight-path angle
-13.6499 deg, azimuth 253.15 deg (clockwise from north), entry radius 3522.2 km; mass 585.3 kg,
reference area 5.526 m^2, L/D 0, CD(Mach) the continuum flight-traced drag coefficient
(``aero/data/pathfinder_cd_flight.txt``, Kn < 0.005, mean per Mach, linear in Mach, held
constant outside 1.8...43), atmosphere the reconstructed Pathfinder profile
(``trajectory/data/pathfinder_atmosphere.dat``). AMAT details handled here:

- AMAT altitudes are above its Mars radius (RP = 3389.5 km). The atmosphere file's altitude
  (column 3) is above 3396.0 km in the frame of the entry state, so the table AMAT reads gets
  ``h = column3 + 3396.0 km - RP`` and the entry altitude is ``3522.2 km - RP``: every point
  sits at its true radius, whatever AMAT's datum.
- AMAT returns zero density above ``h_thres`` and ends a trajectory as a skip-out above
  ``h_skip`` (both 120 km for Mars): the entry is at 132.7 km above RP, so both are raised to the
  top of the table. It stops below ``h_trap`` (10 km), lowered to the bottom of the table
  (1.48 km above 3396.0 km; below it AMAT's interpolated density would be 0).
- AMAT's speed of sound is sqrt(CPCV p / rho) with Mars CPCV 1.289; the flight CD table's Mach
  uses gamma 1.335, so CPCV is set to 1.335 before the table is loaded (same Mach as the table).
- AMAT's heading psi is measured from east towards north (its EOM: d(lon)/dt ~ cos psi,
  d(lat)/dt ~ sin psi), so psi = 90 deg - azimuth = -163.15 deg.
- AMAT 2.3.0 calls ``np.float`` (removed in numpy 1.24) in ``Vehicle.computeMachScalar``, the
  path a user-defined CD(Mach) takes; with the numpy it installs (1.26) that raises, so the alias
  is restored (``np.float = float``) before AMAT is used.
- AMAT's Mars rotates (OMEGA 7.088e-5 rad/s) and has J2 gravity; the entry latitude and
  longitude are the file's at entry interface (t = 38.202 s on its time axis).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
ATMOSPHERE = ROOT / "trajectory" / "data" / "pathfinder_atmosphere.dat"
CD_TABLE = ROOT / "aero" / "data" / "pathfinder_cd_flight.txt"

#: The case (trajectory/data/README.md).
ENTRY_SPEED = 7478.63          # m/s, planet-relative
ENTRY_FPA_DEG = -13.6499       # deg, planet-relative
ENTRY_AZIMUTH_DEG = 253.15     # deg, clockwise from north
ENTRY_RADIUS = 3522.2e3        # m
DATUM_RADIUS = 3396.0e3        # m: the atmosphere file's altitude (column 3) is above this sphere
ENTRY_TIME_ON_FILE = 38.202    # s on the file's time axis
MASS = 585.3                   # kg
AREA = 5.526                   # m^2
NOSE_RADIUS = 0.6625           # m (Rn = D/4, D = 2.65 m; only AMAT's heating uses it)
GAMMA_CD_TABLE = 1.335         # ratio of specific heats of the CD table's Mach number
FLIGHT_TIME = 169.6            # s after entry: Pathfinder's parachute mortar fire


def cd_continuum_table(path: Path = CD_TABLE) -> tuple[np.ndarray, np.ndarray]:
    """``(mach, cd)``: the continuum (Kn < 0.005) rows of the flight CD table, mean per Mach.

    The same rule as ``aeroshell.aero.reference_data.pathfinder_cd_continuum()`` (re-read here
    because this script cannot import aeroshell in AMAT's venv).
    """
    rows: dict[float, list[float]] = {}
    mach = float("nan")
    for line in path.read_text().splitlines()[1:]:
        s = line.strip()
        if not s or s.startswith("#") or s.startswith("variables"):
            continue
        if s.startswith("MACH"):
            mach = float(s.split()[1])
            continue
        kn, cd = (float(x) for x in s.split()[:2])
        if kn < 0.005:
            rows.setdefault(mach, []).append(cd)
    m = np.array(sorted(rows))
    return m, np.array([float(np.mean(rows[k])) for k in m])


def entry_lat_lon(atm: np.ndarray) -> tuple[float, float]:
    """Latitude and longitude (deg) at entry interface, interpolated on the file's time axis."""
    return (float(np.interp(ENTRY_TIME_ON_FILE, atm[:, 0], atm[:, 3])),
            float(np.interp(ENTRY_TIME_ON_FILE, atm[:, 0], atm[:, 4])))


def build(cd_mach: np.ndarray, cd: np.ndarray, table_dir: str):
    """AMAT's planet and vehicle for the case (see the module docstring)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from AMAT.planet import Planet
        from AMAT.vehicle import Vehicle
    if not hasattr(np, "float"):
        np.float = float  # AMAT 2.3.0 still calls np.float (removed in numpy 1.24)

    atm = np.loadtxt(ATMOSPHERE)
    planet = Planet("MARS")
    planet.CPCV = GAMMA_CD_TABLE
    h = atm[:, 2] * 1e3 + DATUM_RADIUS - planet.RP          # m above AMAT's RP
    order = np.argsort(h)
    # columns: height (m), temperature (K), pressure (Pa), density (kg/m^3)
    table = np.column_stack([h, atm[:, 9], atm[:, 8], atm[:, 5]])[order]
    table_file = os.path.join(table_dir, "pathfinder_atmosphere_amat.txt")
    np.savetxt(table_file, table)
    planet.loadAtmosphereModel(table_file, 0, 1, 2, 3, intType="linear")
    planet.h_thres = planet.h_skip = float(table[-1, 0])
    planet.h_trap = float(table[0, 0])  # below the table AMAT's density would be 0

    cd_avg = float(np.mean(cd))
    vehicle = Vehicle("Pathfinder", MASS, MASS / (cd_avg * AREA), 0.0, AREA, 0.0, NOSE_RADIUS,
                      planet, userDefinedCDMach=True)

    def cd_of_mach(m):
        return np.interp(m, cd_mach, cd)  # scalar in, scalar out; array in, array out

    vehicle.setCDMachFunction(cd_of_mach)
    lat, lon = entry_lat_lon(atm)
    vehicle.setInitialState((ENTRY_RADIUS - planet.RP) / 1e3, lon, lat, ENTRY_SPEED / 1e3,
                            90.0 - ENTRY_AZIMUTH_DEG, ENTRY_FPA_DEG, 0.0, 0.0)
    vehicle.setSolverParams(1e-6)
    return planet, vehicle, (lat, lon)


def fly(vehicle, dt: float) -> dict:
    """One trajectory to parachute deploy time; the peak drag deceleration and its time."""
    vehicle.propogateEntry(FLIGHT_TIME, dt, 0.0)
    t = np.asarray(vehicle.tc, dtype=float)
    a = np.asarray(vehicle.acc_drag_g, dtype=float) * vehicle.planetObj.EARTHG
    k = int(np.argmax(a))
    # Parabola through the peak sample and its neighbours: time and value between samples.
    t_peak, a_peak = float(t[k]), float(a[k])
    if 0 < k < len(a) - 1:
        y0, y1, y2 = a[k - 1], a[k], a[k + 1]
        den = y0 - 2 * y1 + y2
        if den < 0:
            s = 0.5 * (y0 - y2) / den
            t_peak = float(t[k] + s * (t[k + 1] - t[k]))
            a_peak = float(y1 - 0.25 * (y0 - y2) * s)
    return {"peak_deceleration": a_peak, "peak_time": t_peak, "samples": len(t),
            "final_time": float(t[-1]), "final_speed": float(vehicle.vc[-1]),
            "final_altitude": float(vehicle.rc[-1] - DATUM_RADIUS),  # m above 3396.0 km
            "exitflag": float(vehicle.exitflag)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7, help="timed runs after one warm-up [7]")
    ap.add_argument("--dt", type=float, default=0.1, help="AMAT output step, s [0.1]")
    ap.add_argument("--cd-json", default=None,
                    help="CD(Mach) table as JSON {mach: [...], cd: [...]} (default: read "
                         "aero/data/pathfinder_cd_flight.txt, continuum rows)")
    args = ap.parse_args(argv)
    if args.cd_json:
        data = json.loads(Path(args.cd_json).read_text())
        cd_mach, cd = np.asarray(data["mach"], float), np.asarray(data["cd"], float)
        cd_source = args.cd_json
    else:
        cd_mach, cd = cd_continuum_table()
        cd_source = str(CD_TABLE.relative_to(ROOT))
    with tempfile.TemporaryDirectory(prefix="amat-pathfinder-") as tmp:
        import AMAT  # noqa: F401 - fail early, before timing, if AMAT is missing

        planet, vehicle, (lat, lon) = build(cd_mach, cd, tmp)
        result = fly(vehicle, args.dt)                       # warm-up (and the numbers)
        walls = []
        for _ in range(max(1, args.runs)):
            t0 = time.perf_counter()
            fly(vehicle, args.dt)
            walls.append(time.perf_counter() - t0)
    from importlib.metadata import version

    out = {
        "tool": "AMAT", "amat_version": version("amat"), "numpy": np.__version__,
        **result,
        "wall_time_median": statistics.median(walls), "wall_times": walls,
        "runs": len(walls), "dt": args.dt, "solver_tol": 1e-6, "flight_time": FLIGHT_TIME,
        "cd": "CD(Mach) continuum flight table, linear in Mach",
        "cd_source": cd_source, "cd_mach_range": [float(cd_mach[0]), float(cd_mach[-1])],
        "entry_altitude_amat": (ENTRY_RADIUS - planet.RP), "amat_rp": planet.RP,
        "entry_lat_deg": lat, "entry_lon_deg": lon,
        "amat_heading_deg": 90.0 - ENTRY_AZIMUTH_DEG, "cpcv": planet.CPCV,
    }
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
