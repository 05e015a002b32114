"""Mars Pathfinder's ballistic entry side by side: AMAT (its own venv) against aeroshell.

AMAT (Athul Girija's Aerocapture Mission Analysis Tool, PyPI ``amat``) is never a dependency of
aeroshell. It runs in a virtual environment of its own, through ``benchmarks/amat_pathfinder.py``
(a subprocess); its interpreter is ``$AMAT_PYTHON`` (default ``/work/venvs/amat/bin/python``)::

    python3 -m venv /work/venvs/amat && /work/venvs/amat/bin/pip install amat
    python benchmarks/bench_amat.py [--runs 7] [--json out.json]

Both fly the same case (trajectory/data/README.md): planet-relative entry 7478.63 m/s at
-13.6499 deg, azimuth 253.15 deg, radius 3522.2 km; 585.3 kg, 5.526 m^2, L/D 0, the continuum
flight-traced CD(Mach) (``aeroshell.aero.reference_data.pathfinder_cd_continuum()``, handed to AMAT
as a table), the reconstructed Pathfinder atmosphere, to the parachute mortar fire (169.6 s after
entry). Printed: each side's peak deceleration (m/s^2) and its time after entry, against the
flight's 155.38 m/s^2 at 77.52 s; the median wall time of one trajectory (after a warm-up) and
the ratio AMAT / aeroshell.
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

DEFAULT_AMAT_PYTHON = "/work/venvs/amat/bin/python"
MAKE_VENV = "python3 -m venv /work/venvs/amat && /work/venvs/amat/bin/pip install amat"

#: The flight (trajectory/data/README.md): peak axial deceleration and its time after entry.
FLIGHT_PEAK = 155.38       # m/s^2
FLIGHT_PEAK_TIME = 77.52   # s
G0 = 9.80665               # m/s^2 per Earth g

#: The case, in SI (degrees where the name says so).
CASE = {
    "entry_speed": 7478.63, "entry_fpa_deg": -13.6499, "entry_azimuth_deg": 253.15,
    "entry_radius": 3522.2e3, "mass": 585.3, "reference_area": 5.526, "t_end": 169.6,
}


def _entry_lat_lon() -> tuple[float, float]:
    """Latitude and longitude (deg) at entry interface (t = 38.202 s on the file's axis)."""
    import numpy as np
    from aeroshell.trajectory import atmosphere

    d = atmosphere.pathfinder_data()
    return (float(np.interp(38.202, d[:, 0], d[:, 3])), float(np.interp(38.202, d[:, 0], d[:, 4])))


def amat_python() -> str:
    return os.environ.get("AMAT_PYTHON", DEFAULT_AMAT_PYTHON)


def cd_table() -> dict:
    """The continuum flight CD(Mach) as ``{"mach": [...], "cd": [...]}``."""
    from aeroshell.aero.reference_data import pathfinder_cd_continuum

    df = pathfinder_cd_continuum()
    return {"mach": [float(m) for m in df.mach], "cd": [float(c) for c in df.cd]}


def amat_side(runs: int, cd: dict) -> dict:
    """Run ``amat_pathfinder.py`` in AMAT's venv and return its JSON line."""
    exe = amat_python()
    if not Path(exe).exists():
        print(f"bench_amat: AMAT's venv is missing ({exe}); create it with:\n  {MAKE_VENV}\n"
              "(or point AMAT_PYTHON at an interpreter that has `amat`)", file=sys.stderr)
        raise SystemExit(2)
    with tempfile.TemporaryDirectory(prefix="bench-amat-") as tmp:
        cd_file = Path(tmp) / "cd.json"
        cd_file.write_text(json.dumps(cd))
        cmd = [exe, str(ROOT / "benchmarks" / "amat_pathfinder.py"), "--runs", str(runs),
               "--cd-json", str(cd_file)]
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=str(ROOT))
    if proc.returncode != 0:
        tail = (proc.stderr.strip().splitlines() or ["(no output)"])[-1]
        print(f"bench_amat: AMAT run failed ({shlex.join(cmd)}): {tail}", file=sys.stderr)
        raise SystemExit(2)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def aeroshell_side(runs: int, cd: dict) -> dict | None:
    """The same entry flown by aeroshell (``aeroshell.trajectory.fly.fly_ballistic``), or None if
    that does not exist yet (issue 8 is being built; the coordinator wires the call at merge).

    The history frame of a ``FlightResult`` has the columns ``t`` (s after entry) and
    ``deceleration_g`` (Earth g), from which the peak is read the same way as AMAT's.
    """
    try:
        from aeroshell.trajectory.fly import fly_ballistic
    except ImportError as exc:
        print("aeroshell side: pending (aeroshell.trajectory.fly.fly_ballistic is not available: "
              f"{exc})")
        return None
    import numpy as np
    from aeroshell.trajectory import planet

    lat, lon = _entry_lat_lon()

    def once():
        # the inputs AMAT gets: the continuum CD(Mach) table, the Pathfinder reconstruction,
        # the same planet-relative state (azimuth as in trajectory/data/README.md), to 169.6 s
        return fly_ballistic(
            CASE["mass"], CASE["reference_area"], (np.asarray(cd["mach"]), np.asarray(cd["cd"])),
            CASE["entry_radius"] - planet.MARS_PATHFINDER_FRAME.radius, CASE["entry_speed"],
            CASE["entry_fpa_deg"], lat_deg=lat, lon_deg=lon,
            heading_deg=CASE["entry_azimuth_deg"], planet=planet.MARS_PATHFINDER_FRAME,
            nose_radius=0.6625, stop_time=CASE["t_end"], ref_length=1.325)

    result = once()  # warm-up: numba compilation / cache load
    walls = []
    for _ in range(max(1, runs)):
        t0 = time.perf_counter()
        once()
        walls.append(time.perf_counter() - t0)
    h = result.history
    return {"peak_deceleration": float(result.summary["peak_deceleration"]),
            "peak_time": float(result.summary["peak_deceleration_time"]),
            "wall_time_median": statistics.median(walls),
            "wall_times": walls, "final_time": float(h["t"].iloc[-1]),
            "final_speed": float(h["speed"].iloc[-1]),
            "final_altitude": float(h["altitude"].iloc[-1])}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7, help="timed runs per side after a warm-up")
    ap.add_argument("--json", default=None, help="also write the figures to this JSON file")
    args = ap.parse_args(argv)

    print(machine.describe())
    cd = cd_table()
    amat = amat_side(args.runs, cd)
    print(f"AMAT {amat['amat_version']} (numpy {amat['numpy']}), CD(Mach) table, dt "
          f"{amat['dt']:g} s, tol {amat['solver_tol']:g}, {amat['runs']} runs after a warm-up")
    print(f"  peak deceleration  {amat['peak_deceleration']:8.2f} m/s^2 at "
          f"{amat['peak_time']:6.2f} s after entry   (flight {FLIGHT_PEAK:.2f} at "
          f"{FLIGHT_PEAK_TIME:.2f} s: {amat['peak_deceleration'] - FLIGHT_PEAK:+.2f} m/s^2, "
          f"{amat['peak_time'] - FLIGHT_PEAK_TIME:+.2f} s)")
    print(f"  at {amat['final_time']:.1f} s: {amat['final_speed']:.1f} m/s, "
          f"{amat['final_altitude'] / 1e3:.3f} km above 3396.0 km (flight at mortar fire: "
          "387.7 m/s, 1.677 km)")
    print(f"  wall time per trajectory (median)  {amat['wall_time_median'] * 1e3:8.1f} ms")

    ours = aeroshell_side(args.runs, cd)
    figures = {"amat": amat, "aeroshell": ours,
               "flight": {"peak_deceleration": FLIGHT_PEAK, "peak_time": FLIGHT_PEAK_TIME}}
    if ours is not None:
        ratio = amat["wall_time_median"] / ours["wall_time_median"]
        figures["wall_time_ratio_amat_over_aeroshell"] = ratio
        figures["peak_difference_aeroshell_minus_amat"] = (ours["peak_deceleration"]
                                                           - amat["peak_deceleration"])
        print("aeroshell")
        print(f"  peak deceleration  {ours['peak_deceleration']:8.2f} m/s^2 at "
              f"{ours['peak_time']:6.2f} s after entry   (flight "
              f"{ours['peak_deceleration'] - FLIGHT_PEAK:+.2f} m/s^2, "
              f"{ours['peak_time'] - FLIGHT_PEAK_TIME:+.2f} s)")
        print(f"  wall time per trajectory (median)  {ours['wall_time_median'] * 1e3:8.1f} ms")
        print(f"aeroshell - AMAT: peak {figures['peak_difference_aeroshell_minus_amat']:+.2f} "
              f"m/s^2, {ours['peak_time'] - amat['peak_time']:+.2f} s; wall time AMAT / "
              f"aeroshell = {ratio:.1f}x")
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
