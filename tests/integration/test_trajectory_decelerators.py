"""Supersonic decelerators in flight: IAD (aeroshell's panel CD), DGB parachute, SRP."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from aeroshell.trajectory import decelerators, descent, eom_tables, flight_case, fly
from aeroshell.trajectory.planet import G0


@pytest.fixture(scope="module")
def msl():
    return flight_case.load("msl")


def _drag_jump(res, phase_before, phase_after):
    h = res.history
    i = h.index[h.phase == phase_after][0]
    assert h.phase[i - 1] == phase_before
    return h.loc[i - 1], h.loc[i]


def test_iad_from_the_panel_solution_deploys_at_mach_5_and_goes_subsonic(msl):
    from aeroshell.geometry import shapes

    body = shapes.pathfinder_like(4.5)
    iad = decelerators.IAD(diameter=10.0, deploy_mach=5.0)
    aero_iad = decelerators.iad_aero(body, 10.0, max_edge=0.4)
    # modified Newtonian CD of the deployed tension cone on its own area: blunt, ~1.3-1.6
    assert 1.2 < aero_iad.cd[-1, 0] < 1.7
    assert aero_iad.area == pytest.approx(math.pi * 25.0)
    cfg = replace(msl, decelerator=iad, shape=body)
    res = fly.fly(replace(cfg, decelerator=replace(iad, mach=tuple(aero_iad.mach),
                                                   cd=tuple(aero_iad.cd[:, 0]))))
    names = [e["name"] for e in res.summary["events"]]
    assert "iad_deploy" in names and "iad_jettison" in names
    dep = res.summary["deploy"]
    assert dep["mach"] == pytest.approx(5.0, abs=1e-4)
    jet = next(e for e in res.summary["events"] if e["name"] == "iad_jettison")
    assert jet["mach"] == pytest.approx(1.0, abs=1e-4)
    # the drag force jumps by the ratio of drag areas at deployment
    a, b = _drag_jump(res, "entry", "iad")
    ratio = b.deceleration_g / a.deceleration_g
    cd_body = 1.54
    cd_iad = eom_tables.interp1(5.0, aero_iad.mach, np.ascontiguousarray(aero_iad.cd[:, 0]))
    lift_factor = math.hypot(1.0, 0.21)  # the entry phase also carries lift
    assert ratio == pytest.approx(cd_iad * aero_iad.area / (cd_body * msl.aero.area)
                                  / lift_factor, rel=0.01)


def test_parachute_deploys_inside_the_viking_box_and_adds_its_drag(msl):
    res = fly.fly(msl)
    s = res.summary
    assert s["feasible"], s["reason"]
    dep = s["mortar_fire"]
    assert dep["mach"] == pytest.approx(1.8, abs=1e-4)
    assert s["parachute_in_viking_box"] and 250 <= dep["dynamic_pressure"] <= 700
    a, b = _drag_jump(res, "entry", "parachute")
    chute = decelerators.Parachute(19.7)
    cd_chute = np.interp(1.8, chute.mach, chute.cd)
    expect = (1.54 * msl.aero.area + cd_chute * chute.area) / (
        1.54 * msl.aero.area * math.hypot(1.0, 0.21))
    assert b.deceleration_g / a.deceleration_g == pytest.approx(expect, rel=0.01)
    # deployed too early (Mach 3) is outside the box: reported, not raised
    late = fly.fly(replace(msl, decelerator=decelerators.Parachute(19.7, deploy_mach=3.0)),
                   history=False).summary
    assert not late["feasible"] and "Viking box" in late["reason"]


def test_retropropulsion_thrust_drag_fraction_and_propellant(msl):
    srp = decelerators.Retropropulsion(throttle=(0.3, 0.5, 0.8, 1.0, 1.0, 1.0, 0.9, 0.8,
                                                 0.7, 0.6), tw=2.5)
    cfg = replace(msl, decelerator=srp)
    res = fly.fly(cfg)
    h = res.history
    burn = h[h.phase == "srp"]
    assert len(burn) > 10
    tmax = 2.5 * cfg.mass * cfg.planet.surface_gravity
    assert burn.thrust.max() <= tmax * (1 + 1e-12)
    # thrust follows the throttle profile in relative speed
    v = burn.speed.to_numpy()
    expect = tmax * np.interp(v, srp.velocities[::-1], srp.throttle[::-1])
    assert np.allclose(burn.thrust, expect, rtol=1e-9)
    # deceleration = (q CD frac(C_T) A + T) / m (+ lift): the drag fraction at C_T
    ct_tab, frac_tab = decelerators.srp_fraction()
    row = burn.iloc[len(burn) // 2]
    ct = row.thrust / (row.dynamic_pressure * cfg.aero.area)
    drag = row.dynamic_pressure * 1.54 * np.interp(ct, ct_tab, frac_tab) * cfg.aero.area
    lift = row.dynamic_pressure * 1.54 * 0.21 * cfg.aero.area
    acc = math.hypot(drag + row.thrust, lift) / row.mass
    assert row.deceleration_g * G0 == pytest.approx(acc, rel=1e-6)
    # propellant: the integral of T / (Isp g0)
    t = burn.t.to_numpy()
    prop = np.trapezoid(burn.thrust.to_numpy(), t) / (350.0 * G0)
    assert res.summary["propellant"]["srp"] == pytest.approx(prop, rel=1e-3)
    assert "descent" in res.summary["propellant"]


def test_skip_out_and_impact_are_events_not_errors(msl):
    shallow = replace(msl, entry=replace(msl.entry, fpa_deg=-8.0),
                      bank=fly.BankProfile(bank_deg=(0.0,) * 8), decelerator=None)
    s = fly.fly(shallow, history=False).summary
    assert not s["feasible"] and "skip-out" in s["reason"]
    assert s["events"][-1]["name"] == "skip_out"
    heavy = replace(msl, mass=60000.0, decelerator=None)
    s = fly.fly(heavy, history=False).summary
    assert not s["feasible"] and "never reached Mach 0.8" in s["reason"]
    assert s["events"][-1]["name"] == "impact"


def test_infeasible_descent_is_reported_in_the_summary(msl):
    weak = replace(msl, descent=descent.GravityTurn(tw_max=0.5))
    s = fly.fly(weak, history=False).summary
    assert not s["feasible"] and "T/W 0.5" in s["reason"] and s["touchdown"] is None
