"""A few paper-trades cases under both IAD mass readings and the retropropulsion's budget
(docs/sizing.md, "The IAD mass two ways" and "Retropropulsion"): one GA per case (the study's
24 x 15, seed 2009), printed as a markdown table.

    python benchmarks/decelerator_readings.py [--cases blunt-40-iad30 ...] [--workers 1]

Each case is ``shape-mass_t-decelerator[-implied][-twN][-direct]``; shape ``blunt``
(sphere_cone_10m) or ``slender`` (ellipsled_10x30); from orbit (4 km/s) unless ``direct``
(6.75 km/s); ``implied``: the paper-implied IAD mass; ``twN``: thrust-to-weight limit N.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import mass_models as mm
from aeroshell.sizing import optimise as op
from aeroshell.studies import sizing_cases as sc

SHAPES = {"blunt": "sphere_cone_10m", "slender": "ellipsled_10x30"}
DEFAULT = ("blunt-40-iad30", "blunt-40-iad30-implied", "blunt-40-srp",
           "blunt-100-iad50", "blunt-100-iad50-implied", "blunt-100-srp")


def srp_budget(res, area: float) -> dict:
    """The burn's velocity budget (m/s) from the flown history: ideal (rocket equation on the
    propellant burned), thrust, aerodynamic (sensed minus thrust: drag and lift) and gravity
    shares of the speed lost, and the thrust coefficient ``C_T = T/(q A)`` (``area`` m²) at
    the burn's start and end."""
    h = res.history
    t = h["t"].to_numpy()
    ph = h["phase"].astype(str).to_numpy()
    on = ph == "srp"
    if not on.any():
        return {}
    ts, m, T = t[on], h["mass"].to_numpy()[on], h["thrust"].to_numpy()[on]
    v, g = h["speed"].to_numpy()[on], h["deceleration_g"].to_numpy()[on] * 9.80665
    fpa = np.radians(h["fpa_deg"].to_numpy()[on])
    a_thr = T / m
    a_drag = np.maximum(g - a_thr, 0.0)  # sensed deceleration minus thrust: the aerodynamic part
    grav = 3.711 * np.sin(-fpa)          # gravity along -V (speed gained)
    q = h["dynamic_pressure"].to_numpy()[on]
    ct = T / np.maximum(q * area, 1e-9)
    thrusting = T > 0
    integ = getattr(np, "trapezoid", None) or np.trapz
    return {"dv_ideal": 350.0 * 9.806 * math.log(m[0] / m[-1]),
            "dv_thrust": float(integ(a_thr, ts)), "dv_drag": float(integ(a_drag, ts)),
            "dv_gravity": float(integ(grav, ts)), "speed_lost": float(v[0] - v[-1]),
            "q_start": float(q[0]),
            "ct_first": float(ct[thrusting][0]) if thrusting.any() else math.nan,
            "ct_last": float(ct[thrusting][-1]) if thrusting.any() else math.nan,
            "dv_drag_ct_below_0p8": float(integ(np.where(ct < 0.8, a_drag, 0.0), ts)),
            "mach_start": float(h["mach"].to_numpy()[on][0])}


def _nominal(p) -> tuple:
    return tuple(fs._get(p.flight, v.path) if v.index is None
                 else fs._get(p.flight, v.path)[v.index] for v in p.variables)


def _stored(settings: dict, p) -> tuple:
    """The stored paper-trades optimum of the same case (vehicle, speed, decelerator, mass)."""
    from pathlib import Path

    import pandas as pd

    f = Path(__file__).resolve().parents[1] / "docs" / "studies_results" / "paper-trades.csv"
    d = pd.read_csv(f)
    row = d[(d.vehicle == settings["vehicle"])
            & (d.entry_velocity_kms == settings["entry_velocity_kms"])
            & (d.decelerator == settings["decelerator"])
            & (d.entry_mass_t == settings["entry_mass_t"])]
    if row.empty:
        return ()
    r = row.iloc[0]
    return (tuple(float(r[f"x_{v.name}"]) for v in p.variables),)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cases", nargs="*", default=list(DEFAULT))
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--from-stored", action="store_true",
                    help="seed each GA with the stored paper-trades optimum of the same case "
                         "(docs/studies_results/paper-trades.csv) beside the case's nominal")
    a = ap.parse_args()
    print("| case | feasible | payload, t | payload fraction | IAD, kg (m0 fraction) | "
          "q_deploy, Pa | propellant (SRP + descent + margin) / m0 | SRP burn: Δv ideal / "
          "thrust / aerodynamic (sensed) / gravity, m/s | T/W flown | binding |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name in a.cases:
        parts = name.split("-")
        shape, mass, dec = parts[0], float(parts[1]), parts[2]
        settings = {"vehicle": SHAPES[shape], "entry_mass_t": mass, "entry_velocity_kms": 4.0,
                    "decelerator": dec}
        for extra in parts[3:]:
            if extra == "implied":
                settings["iad_mass_model"] = "paper-implied"
            elif extra == "direct":
                settings["entry_velocity_kms"] = 6.75
            elif extra.startswith("tw"):
                settings["tw_limit"] = float(extra[2:])
            else:
                raise SystemExit(f"unknown case suffix {extra!r} in {name!r}")
        p = sc.problem(settings)
        ga = {**p.ga, "seed": 2009, "workers": a.workers, "progress": False}
        if a.from_stored:
            ga["initial"] = (_nominal(p), *_stored(settings, p))
        r = fs.size_case(p, op.GAOptions(**ga))
        led, m0 = r.ledger, p.sizing.entry_mass
        ms = led.masses()
        iad = sum(v for k, v in ms.items() if k.startswith("iad_"))
        prop = sum(ms.get(k, 0.0) for k in ("descent_propellant", "divert_propellant",
                                            "propellant_margin"))
        b = srp_budget(r.flight, p.flight.aero.area)
        bud = (f"{b['dv_ideal']:.0f} / {b['dv_thrust']:.0f} / {b['dv_drag']:.0f} "
               f"({b['dv_drag_ct_below_0p8']:.0f} at C_T < 0.8) / {b['dv_gravity']:.0f} "
               f"(Mach {b['mach_start']:.1f}, q {b['q_start']:.0f} Pa; C_T "
               f"{b['ct_first']:.2f} -> {b['ct_last']:.2f})" if b else "")
        print(f"| {name} | {r.feasible} | {led.payload / 1e3:.2f} | {led.payload / m0:.3f} | "
              f"{iad:.0f} ({iad / m0:.4f}) | {led.inputs.get('q_deploy', math.nan):.0f} | "
              f"{prop / m0:.3f} | {bud} | "
              f"{led.inputs.get('thrust_to_weight_mars', math.nan):.2f} | "
              f"{r.binding().name[:60]} |", flush=True)
    print(f"\npaper-implied IAD fraction {mm.PAPER_IMPLIED_IAD_FRACTION:.4f} m0; 8 x that = "
          f"{8 * mm.PAPER_IMPLIED_IAD_FRACTION:.3f} m0 (the paper's SRP propellant)")


if __name__ == "__main__":
    main()
