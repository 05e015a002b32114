"""An IAD jettisoned at the descent's start Mach hands the vehicle straight to the terminal
descent (paper III.C.3); jettisoned at Mach 1 a 40 t capsule (beta 356 kg/m^2) re-accelerates
above Mach 1 and never stages."""

from __future__ import annotations

import dataclasses

import numpy as np
from aeroshell.sizing import flight_sizing as fs
from aeroshell.studies import sizing_cases
from aeroshell.trajectory import fly as tfly


def test_iad_jettisoned_at_mach_0p8_hands_over_to_the_gravity_turn():
    # at the Pathfinder site's elevation (-3682 m MOLA), where this lift-up design lands
    p = sizing_cases.problem({"vehicle": "sphere_cone_10m", "entry_mass_t": 40,
                              "entry_velocity_kms": 4.0, "decelerator": "iad30",
                              "landing_elevation_m": -3682.0})
    x = np.array([-10.0] + [0.0] * 8)  # FPA and eight bank angles, full lift up
    flight = fs.apply(p.flight, p.variables, x)
    res = tfly.fly(flight, history=False)
    s = res.summary
    names = [e["name"] for e in s["events"]]
    assert s["feasible"], s["reason"]
    assert names.index("iad_deploy") < names.index("iad_jettison") < names.index(
        "gravity_turn_end")
    jet = next(e for e in s["events"] if e["name"] == "iad_jettison")
    assert abs(jet["mach"] - 0.8) < 0.01
    assert s["touchdown"]["speed"] < 1.0
    # the same flight with the IAD jettisoned at Mach 1: no terminal descent
    dec = dataclasses.replace(flight.decelerator, jettison_mach=1.0)
    bad = tfly.fly(dataclasses.replace(flight, decelerator=dec), history=False).summary
    assert not bad["feasible"] and "never reached Mach 0.8" in bad["reason"]
