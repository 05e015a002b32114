"""Size as you fly: the ledger on small synthetic flights (FlightResult-like objects)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from aeroshell.geometry import shapes
from aeroshell.sizing import ledger as lg
from aeroshell.sizing import mass_models as mm


def flight(m0=2616.0, burned=0.08, thrust=3.0e4, events=None, t_ign=300.0, t_td=340.0):
    """Heat load rising linearly to 6000 J/cm^2 at t = 200 s, q peaking at 10 kPa at 100 s,
    constant thrust from t_ign to touchdown burning ``burned`` of the ignition mass."""
    t = np.linspace(0.0, t_td, 3401)
    Q = np.clip(t / 200.0, 0, 1) * 6000.0e4  # J/m^2
    q = 1.0e4 * np.exp(-(((t - 100.0) / 30.0) ** 2))
    on = t >= t_ign
    m = np.where(on, m0 * (1 - burned * (t - t_ign) / (t_td - t_ign)), m0)
    h = pd.DataFrame({"t": t, "mass": m, "thrust": np.where(on, thrust, 0.0), "heat_load": Q,
                      "dynamic_pressure": q, "deceleration_g": q / 1000.0})
    ev = events if events is not None else [{"name": "touchdown", "t": t_td}]
    return SimpleNamespace(history=h, summary={"events": ev})


def test_msl_like_ledger_by_hand():
    m0 = 2616.0
    cfg = lg.SizingConfig(entry_mass=m0, parachute_diameter=19.7, n_engines=8,
                          backshell_jettison_at_ignition=True)
    led = lg.size_flight(flight(), cfg)
    ms = led.masses()
    # heatshield sized at ignition (no jettison event): Q = 6000 J/cm^2, q_max = 10 kPa
    assert ms["heatshield_tps"] == pytest.approx(mm.heatshield_tps_eq1(6000.0, m0))
    assert ms["heatshield_structure"] == pytest.approx(mm.forebody_structure_eq2(1.0e4, m0),
                                                       rel=1e-6)
    assert ms["backshell"] == pytest.approx(0.14 * m0)
    # at ignition heatshield, backshell, parachute and RCS propellant are gone
    gone = (ms["heatshield_tps"] + ms["heatshield_structure"] + ms["backshell"]
            + ms["parachute"] + ms["rcs_propellant"])
    m_ign = m0 - gone
    assert led.inputs["ignition_mass"] == pytest.approx(m_ign)
    assert ms["descent_propellant"] == pytest.approx(0.08 * m_ign, rel=1e-6)
    assert ms["propellant_margin"] == pytest.approx(0.008 * m_ign, rel=1e-6)
    # thrust scaled to the ledger's ignition mass (same T/m as flown)
    T = 3.0e4 * m_ign / m0
    assert ms["engines"] == pytest.approx(8 * 49.6 + 0.00144 * T)
    assert ms["tanks"] == pytest.approx(mm.propellant_tanks_eq9(0.088 * m_ign)["total"],
                                        rel=1e-6)
    dry = (ms["heatshield_tps"] + ms["heatshield_structure"] + ms["backshell"]
           + ms["parachute"] + ms["engines"] + ms["tanks"] + ms["rcs_engines"])
    assert ms["dry_margin"] == pytest.approx(0.15 * dry)
    # payload is what is left, and every kilogram is accounted for
    assert led.payload == pytest.approx(m0 - sum(v for k, v in ms.items() if k != "payload"))
    assert sum(led.rows().values()) == pytest.approx(m0)
    assert sum(led.rows(fold_propulsion=True).values()) == pytest.approx(m0)


def test_heatshield_sized_from_the_heat_load_so_far():
    ev = [{"name": "heatshield_jettison", "t": 100.0}, {"name": "touchdown", "t": 340.0}]
    led = lg.size_flight(flight(events=ev), lg.SizingConfig(entry_mass=2616.0))
    # half the heat load (3000 J/cm^2) at t = 100 s; q_max so far is the peak (t = 100)
    assert led.inputs["heat_load_J_per_cm2"] == pytest.approx(3000.0, rel=1e-3)
    tps = led.masses()["heatshield_tps"]
    assert tps == pytest.approx(mm.heatshield_tps_eq1(3000.0, 2616.0), rel=1e-3)
    # it leaves the vehicle then
    before, after = led.on_board(99.0), led.on_board(101.0)
    assert before - after == pytest.approx(tps + led.masses()["heatshield_structure"])


def test_events_as_tuples_and_objects():
    evs = [("Heatshield_Jettison", 150.0), SimpleNamespace(name="touchdown", t=340.0)]
    led = lg.size_flight(flight(events=evs), lg.SizingConfig(entry_mass=2616.0))
    assert led.inputs["heat_load_J_per_cm2"] == pytest.approx(4500.0, rel=1e-3)


def test_divert_and_arrival_fractions():
    cfg = lg.SizingConfig(entry_mass=36600.0, arrival_mass=40000.0, divert_delta_v=265.0)
    led = lg.size_flight(flight(m0=36600.0, thrust=4.0e5), cfg)
    ms = led.masses()
    m_after = led.inputs["ignition_mass"] - ms["descent_propellant"]
    assert ms["divert_propellant"] == pytest.approx(
        m_after * (1 - math.exp(-265.0 / (9.806 * 350.0))))
    tab = led.table()
    assert list(tab["component"])[:6] == ["Heatshield", "Backshell", "Propulsion System",
                                          "Descent Propellant", "Payload", "Other Systems"]
    row = tab.set_index("component").loc["Payload"]
    assert row["fraction_of_arrival"] == pytest.approx(row["mass_kg"] / 40000.0)
    assert row["fraction_of_entry"] == pytest.approx(row["mass_kg"] / 36600.0)


def test_iad_sized_at_deployment_q():
    props = shapes.TensionCone(diameter=20.0).properties()
    ev = [{"name": "iad_deploy", "t": 130.0}, {"name": "iad_jettison", "t": 250.0},
          {"name": "touchdown", "t": 340.0}]
    led = lg.size_flight(flight(m0=20000.0, events=ev),
                         lg.SizingConfig(entry_mass=20000.0, iad_properties=props))
    q = 1.0e4 * math.exp(-1.0)
    assert led.inputs["q_deploy"] == pytest.approx(q, rel=1e-3)
    iad = mm.iad_eq6(props, led.inputs["q_deploy"])
    got = sum(v for k, v in led.masses().items() if k.startswith("iad_"))
    assert got == pytest.approx(iad["total"])
    assert led.on_board(249.0) - led.on_board(251.0) == pytest.approx(iad["total"])
    with pytest.raises(ValueError, match="deployment"):
        lg.size_flight(flight(), lg.SizingConfig(entry_mass=2616.0, iad_properties=props))


def test_config_validation():
    with pytest.raises(ValueError, match="arrival_mass"):
        lg.SizingConfig(entry_mass=2.0, arrival_mass=1.0)
    with pytest.raises(ValueError, match="entry_mass"):
        lg.SizingConfig(entry_mass=-1.0)
    bad = flight()
    bad.history = bad.history.drop(columns=["heat_load"])
    with pytest.raises(ValueError, match="heat_load"):
        lg.size_flight(bad, lg.SizingConfig(entry_mass=2616.0))


def test_engines_at_the_tw_limit():
    led = lg.size_flight(flight(), lg.SizingConfig(entry_mass=2616.0, n_engines=8,
                                                   engine_sizing="tw_limit"))
    assert led.masses()["engines"] == pytest.approx(8 * 49.6 + 0.00144 * 3 * 2616 * 3.711)


def test_heatshield_row_is_bookkeeping_only():
    a = lg.size_flight(flight(), lg.SizingConfig(entry_mass=2616.0))
    b = lg.size_flight(flight(), lg.SizingConfig(entry_mass=2616.0, heatshield_row="tps"))
    assert a.payload == pytest.approx(b.payload)
    s = a.masses()["heatshield_structure"]
    assert a.rows()["heatshield"] - b.rows()["heatshield"] == pytest.approx(s)
    assert b.rows()["other"] - a.rows()["other"] == pytest.approx(s)


def test_dry_margin_on_the_whole_dry_vehicle():
    led = lg.size_flight(flight(), lg.SizingConfig(entry_mass=2616.0, dry_margin_basis="dry"))
    ms = led.masses()
    dry = (ms["heatshield_tps"] + ms["heatshield_structure"] + ms["backshell"]
           + ms["engines"] + ms["tanks"] + ms["rcs_engines"])
    assert ms["dry_margin"] == pytest.approx(0.15 * (dry + led.payload))


def test_a_diverged_flight_is_not_sized():
    """A phase whose peak q is not finite (JSON null: the integration diverged) is refused,
    so the optimiser records the design as failed rather than sizing a structure on it."""
    import pandas as pd
    from aeroshell.sizing import ledger

    history = pd.DataFrame({"t": [0.0, 1.0], "dynamic_pressure": [0.0, 10.0]})
    ok = {"phases": [{"t_start": 0.0, "peak_dynamic_pressure": 12.0}]}
    assert ledger._q_max_until(ok, history, 1.0) == 12.0
    bad = {"phases": [{"t_start": 0.0, "peak_dynamic_pressure": None}]}
    with pytest.raises(ValueError, match="not finite"):
        ledger._q_max_until(bad, history, 1.0)
