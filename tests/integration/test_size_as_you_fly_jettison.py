"""Size as you fly in the trajectory (paper III.D.1): the flight loses each mass when it
leaves, sized from what it has seen, and the ledger's accounting agrees with what flew."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import ledger as lg
from aeroshell.studies import sizing_cases as sc
from aeroshell.trajectory import flight_case
from aeroshell.trajectory import fly as tfly


def _nominal(p):
    return [fs._get(p.flight, v.path)[v.index] if v.index is not None
            else fs._get(p.flight, v.path) for v in p.variables]


#: The Pathfinder site's elevation (m MOLA): there the human and blunt-IAD nominal designs
#: (lift up) land; at their own 0 km MOLA sites they cannot stop within T/W 3.
LOW_SITE = -3682.0


def _at_low_site(p):
    return dataclasses.replace(p, flight=dataclasses.replace(
        p.flight, datum=p.flight.datum.with_elevation(LOW_SITE, "test: the Pathfinder site")))


def _problems():
    yield "msl (parachute)", fs.load("msl")
    yield "human (none)", _at_low_site(fs.load("human"))
    yield "blunt 40 t, 30 m IAD", sc.problem({"vehicle": "sphere_cone_10m",
                                              "decelerator": "iad30", "entry_mass_t": 40,
                                              "landing_elevation_m": LOW_SITE})
    yield "blunt 40 t, retropropulsion", sc.problem({"vehicle": "sphere_cone_10m",
                                                     "decelerator": "srp", "entry_mass_t": 40})


@pytest.fixture(scope="module", params=list(range(4)), ids=[n for n, _ in _problems()])
def flown(request):
    name, p = list(_problems())[request.param]
    e = fs.evaluate_design(_nominal(p), p, keep=True)
    return p, e.info["ledger"], e.info["flight"]


def test_flown_ignition_mass_is_the_ledgers(flown):
    p, led, res = flown
    h = res.history
    i = int(np.argmax(h["thrust"].to_numpy() > 0))
    assert h["mass"].to_numpy()[i] == pytest.approx(led.inputs["ignition_mass"], rel=1e-9)
    # so the ledger needs no scaling: its propellant is what the flight burned (the mass lost
    # after ignition less what was jettisoned then: a retropropulsion burn keeps the
    # heatshield and drops it at the hand-over to the terminal descent)
    t_ign = h["t"].to_numpy()[i]
    dropped = sum(d["mass"] for d in res.summary["jettisons"] if d["t"] > t_ign + 1e-9)
    burned = h["mass"].to_numpy()[i] - h["mass"].to_numpy()[-1] - dropped
    assert led.masses()["descent_propellant"] == pytest.approx(burned, rel=1e-9)


def test_retropropulsion_keeps_the_heatshield_through_the_burn():
    p = sc.problem({"vehicle": "sphere_cone_10m", "decelerator": "srp", "entry_mass_t": 40})
    e = fs.evaluate_design(_nominal(p), p, keep=True)
    led, res = e.info["ledger"], e.info["flight"]
    ev = {d["name"]: d["t"] for d in res.summary["events"]}
    drops = {d["event"]: d for d in res.summary["jettisons"]}
    # the burn starts with the forebody on: only the RCS propellant leaves there
    assert drops["srp_start"]["mass"] == pytest.approx(led.masses()["rcs_propellant"])
    if "descent_start" in ev:  # the heatshield leaves at the hand-over, sized from then
        hs = led.masses()["heatshield_tps"] + led.masses()["heatshield_structure"]
        assert drops["ignition"]["t"] == pytest.approx(ev["descent_start"])
        assert drops["ignition"]["mass"] == pytest.approx(hs, rel=1e-9)


def test_every_jettison_is_a_ledger_entry_that_left_then(flown):
    p, led, res = flown
    drops = res.summary["jettisons"]
    assert drops, "a sized flight jettisons at least at ignition"
    for d in drops:
        left = sum(e.mass for e in led.entries if e.jettisoned_at is not None
                   and abs(e.jettisoned_at - d["t"]) < 1e-6 and e.name not in
                   ("descent_propellant", "divert_propellant", "rcs_propellant"))
        rcs = led.masses()["rcs_propellant"] if d is drops[0] else 0.0
        assert d["mass"] == pytest.approx(left + rcs, rel=1e-9, abs=1e-9)


def test_touchdown_mass_is_what_the_ledger_has_on_board(flown):
    p, led, res = flown
    td = res.summary["touchdown"]
    # the divert is the ledger's own rocket equation on the flown end mass (g0 = 9.806 m/s²,
    # the paper's, against the trajectory's standard 9.80665)
    assert td["mass"] == pytest.approx(led.on_board(td["t"]), rel=1e-5)
    assert res.history["mass"].to_numpy()[-1] == pytest.approx(
        led.on_board(td["t"]) + led.masses().get("divert_propellant", 0.0), rel=1e-9)


def test_without_flown_jettisons_the_flight_keeps_its_mass_to_ignition():
    p = fs.load("msl")
    q = dataclasses.replace(p, sizing=dataclasses.replace(p.sizing, fly_jettisons=False))
    res = fs.evaluate_design(_nominal(q), q, keep=True).info["flight"]
    h = res.history
    i = int(np.argmax(h["thrust"].to_numpy() > 0))
    assert h["mass"].to_numpy()[i] == pytest.approx(p.flight.mass)
    assert res.summary["jettisons"] == []


def test_a_hook_drops_exactly_its_mass_and_bad_hooks_are_refused():
    base = flight_case.load("human")
    base = dataclasses.replace(base, datum=base.datum.with_elevation(LOW_SITE, "test"))
    res = tfly.fly(dataclasses.replace(base, jettison=lambda ev, t, seen: 1000.0))
    (d,) = res.summary["jettisons"]
    assert d["event"] == "ignition" and d["mass"] == 1000.0
    h = res.history
    i = int(np.argmax(h["thrust"].to_numpy() > 0))
    assert h["mass"].to_numpy()[i] == pytest.approx(base.mass - 1000.0)
    with pytest.raises(ValueError, match="jettison"):
        tfly.fly(dataclasses.replace(base, jettison=lambda ev, t, seen: -1.0))
    with pytest.raises(ValueError, match="jettison"):
        dataclasses.replace(base, jettison=42.0)


def test_the_hook_sees_the_flight_so_far():
    seen = []
    base = flight_case.load("msl")
    res = tfly.fly(dataclasses.replace(base, jettison=lambda ev, t, s: seen.append(
        (ev, t, dict(s))) or 0.0))
    (dep, ign) = seen
    assert dep[0] == "decelerator_deploy" and dep[2]["first"]
    assert ign[0] == "ignition" and not ign[2]["first"]
    assert dep[2]["q_deploy"] == pytest.approx(res.summary["deploy"]["dynamic_pressure"])
    assert ign[2]["q_max"] == pytest.approx(res.summary["peak_dynamic_pressure"], rel=1e-12)
    assert ign[2]["heat_load"] == pytest.approx(res.summary["heat_load_heatshield"], rel=1e-12)


def test_jettison_is_the_ledgers_rule():
    cfg = lg.SizingConfig(entry_mass=2616.0, parachute_diameter=19.7,
                          backshell_jettison_at_ignition=True)
    j = lg.Jettison(cfg)
    seen = {"heat_load": 3.0e7, "q_max": 9.0e3, "q_deploy": 600.0, "first": False,
            "decelerator_jettisoned": False}
    from aeroshell.sizing import mass_models as mm

    want = (mm.dgb_parachute(19.7) + 0.14 * 2616.0 + mm.heatshield_tps_eq1(3000.0, 2616.0)
            + mm.forebody_structure_eq2(9.0e3, 2616.0))
    assert j("ignition", 300.0, seen) == pytest.approx(want)
    assert j("decelerator_deploy", 200.0, {**seen, "first": True}) == pytest.approx(
        mm.rcs_propellant_eq11(2616.0))
