"""The MSL and human cases sized at several landing-site elevations (docs/sizing.md, "Where
the ground is"): descent propellant, where the descent starts (AGL), its Δv, the payload.

    python benchmarks/landing_elevation.py [--workers 1] [--trades]

``--trades`` adds three 40 t orbital trade cases of the paper (blunt with the 30 m IAD, blunt
with retropropulsion, ellipsled with the 30 m IAD) at -3682 and 0 m MOLA: their payload
fractions (about a minute).

Each case is optimised with its own GA settings (24 x 15, seed 1) through the study setting
``landing_elevation_m`` (studies/sizing_cases.py); the areoid stays the case's.
"""

from __future__ import annotations

import argparse
import math

from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import optimise as op
from aeroshell.studies import sizing_cases
from aeroshell.trajectory.planet import G0, MARS_PATHFINDER_FRAME

ELEVATIONS = {"msl": (-3682.0, 0.0, 1000.0), "human": (-3682.0, 0.0)}
TRADES = ({"vehicle": "sphere_cone_10m", "decelerator": "iad30"},
          {"vehicle": "sphere_cone_10m", "decelerator": "srp"},
          {"vehicle": "ellipsled_10x30", "decelerator": "iad30"})


def trades(workers: int) -> None:
    print("\n| vehicle | decelerator | site, m MOLA | feasible | payload fraction |")
    print("|---|---|---|---|---|")
    for c in TRADES:
        for e in (-3682.0, 0.0):
            p = sizing_cases.problem({**c, "entry_mass_t": 40, "entry_velocity_kms": 4.0,
                                      "landing_elevation_m": e})
            r = fs.size_case(p, op.GAOptions(**{**p.ga, "workers": workers, "progress": False}))
            print(f"| {c['vehicle']} | {c['decelerator']} | {e:+.0f} | {r.feasible} | "
                  f"{r.ledger.payload / 40000.0:.4f} |", flush=True)


def row(case: str, elevation: float, workers: int) -> dict:
    p = sizing_cases.problem({"case": case, "landing_elevation_m": elevation})
    res = fs.size_case(p, op.GAOptions(**{**p.ga, "workers": workers, "progress": False}))
    s = res.flight.summary
    ev = {e["name"]: e for e in s["events"]}
    start = ev.get("descent_start", {})
    fold = case == "msl"
    rows = res.ledger.rows(fold_propulsion=fold)
    m0 = res.ledger.inputs["ignition_mass"]  # after the drops at ignition
    burned = s["propellant"].get("descent", 0.0)
    isp = p.flight.descent.isp
    dv = isp * G0 * math.log(m0 / (m0 - burned)) if burned > 0 else 0.0
    return {"case": case, "elevation_m": elevation, "feasible": res.feasible,
            "descent_propellant": rows["descent_propellant"], "payload": res.ledger.payload,
            "start_agl": start.get("altitude_agl", float("nan")),
            "start_speed": start.get("speed", float("nan")),
            "start_mach": start.get("mach", float("nan")), "ignition_mass": m0,
            "burned": burned, "dv": dv,
            "tw": s.get("descent", {}).get("thrust_to_weight", float("nan"))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--trades", action="store_true")
    a = ap.parse_args()
    print("| case | site, m MOLA | feasible | descent propellant (Table row), kg | payload, kg "
          "| descent start, km AGL | speed there, m/s | Mach | ignition mass, kg "
          "| burned, kg | Δv, m/s | T/W flown |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    msl = []
    for case, elevations in ELEVATIONS.items():
        for e in elevations:
            r = row(case, e, a.workers)
            if case == "msl":
                msl.append(r)
            print(f"| {case} | {e:+.0f} | {r['feasible']} | {r['descent_propellant']:.0f} | "
                  f"{r['payload']:.0f} | {r['start_agl'] / 1e3:.2f} | {r['start_speed']:.1f} | "
                  f"{r['start_mach']:.2f} | {r['ignition_mass']:.0f} | {r['burned']:.0f} | "
                  f"{r['dv']:.0f} | {r['tw']:.2f} |")
    # the paper's 165 kg (150 kg before its 10 % margin) at aeroshell's MSL ignition mass
    m0 = msl[-1]["ignition_mass"]
    dv = 350.0 * G0 * math.log(m0 / (m0 - 165.0 / 1.1))
    print(f"\nTable 4's 165 kg = 150 kg burned + 10 %: {150 / m0:.1%} of the {m0:.0f} kg "
          f"ignition mass, delta-v {dv:.0f} m/s at Isp 350 s; a constant-thrust vertical descent "
          f"from 5 km to rest needs at least 2 sqrt(2 g h) = "
          f"{2 * math.sqrt(2 * MARS_PATHFINDER_FRAME.surface_gravity * 5000):.0f} m/s")
    if a.trades:
        trades(a.workers)


if __name__ == "__main__":
    main()
