"""The IAD mass two ways (elements, paper-implied), the one engine rule, and the settings that
choose them reaching the ledger."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import ledger as lg
from aeroshell.sizing import mass_models as mm

#: A synthetic tension cone (m, m², m³): round numbers for a hand calculation.
PROPS = {"shell_area": 500.0, "torus_major_radius": 15.0, "torus_minor_radius": 0.5,
         "torus_volume": 2 * math.pi**2 * 15.0 * 0.25, "stress_per_pressure_attach": 4.0,
         "ring_compression_per_pressure": 60.0}


def test_elements_model_by_hand():
    q = 1000.0
    m = mm.iad_eq6(PROPS, q)
    p_ref = 2.0 * q                                 # Newtonian Cp_max 2
    specific = 3.2e9 / 1410.0 * 0.5                 # Vectran fibre x fabric efficiency, N m/kg
    rho_shell = max(0.10, 3.0 * 4.0 * p_ref / specific)   # SF 3 on N_s = 4 m x p_ref
    assert m["tension_shell"] == pytest.approx(rho_shell * 500.0, rel=1e-12)
    p_i = 1.5 * 60.0 * p_ref / (math.pi * 0.25)     # 1.5 x F / (pi a^2)
    assert m["inflation_pressure"] == pytest.approx(p_i, rel=1e-12)
    rho_ring = max(0.10, 3.0 * p_i * 0.5 / specific)
    assert m["compression_ring"] == pytest.approx(rho_ring * 4 * math.pi**2 * 15.0 * 0.5)
    gas = p_i * PROPS["torus_volume"] * 0.0280134 / (8.314462618 * 300.0)
    assert m["inflation_gas"] == pytest.approx(gas, rel=1e-12)
    assert m["inflation_system"] == pytest.approx(1.5 * gas, rel=1e-12)


def test_paper_implied_derivation_arithmetic():
    f = mm.paper_implied_iad_fraction()
    assert f == pytest.approx(0.25 / 7.0) and f == mm.PAPER_IMPLIED_IAD_FRACTION
    # the statement it is derived from: SRP propellant = 8 m_IAD replaces the IAD, and the
    # payload falls by 0.25 m0
    m0 = 40_000.0
    m_iad = mm.iad_paper_implied(m0)["total"]
    assert 8.0 * m_iad - m_iad == pytest.approx(0.25 * m0)
    assert m_iad == pytest.approx(1428.57, abs=0.01)
    # the general form
    assert mm.paper_implied_iad_fraction(0.3, 4.0) == pytest.approx(0.1)
    with pytest.raises(ValueError, match="ratio"):
        mm.paper_implied_iad_fraction(0.25, 1.0)
    with pytest.raises(ValueError, match="iad_mass_fraction"):
        mm.iad_paper_implied(m0, 1.5)


def _iad_flight(m0=40_000.0, q_dep=800.0):
    """IAD deployed at t = 150 s (q there = q_dep), jettisoned at 250 s, thrust from 260 s."""
    t = np.linspace(0.0, 300.0, 3001)
    on = t >= 260.0
    h = pd.DataFrame({"t": t, "mass": np.where(on, m0 * (1 - 0.1 * (t - 260) / 40), m0),
                      "thrust": np.where(on, 2.0e5, 0.0), "heat_load": t * 1.0e5,
                      "dynamic_pressure": np.where(t < 150, 1e4 * t / 150, q_dep),
                      "deceleration_g": np.zeros_like(t)})
    ev = [{"name": "iad_deploy", "t": 150.0}, {"name": "iad_jettison", "t": 250.0},
          {"name": "touchdown", "t": 300.0}]
    return SimpleNamespace(history=h, summary={"events": ev})


@pytest.mark.parametrize("model", ["elements", "paper-implied"])
def test_the_ledger_books_the_chosen_iad_model(model):
    m0 = 40_000.0
    cfg = lg.SizingConfig(entry_mass=m0, iad_properties=PROPS, iad_mass_model=model)
    led = lg.size_flight(_iad_flight(m0), cfg)
    iad = {k: v for k, v in led.masses().items() if k.startswith("iad_")}
    if model == "paper-implied":
        assert iad == {"iad_paper_implied": pytest.approx(0.25 / 7 * m0)}
    else:
        assert set(iad) == {f"iad_{p}" for p in lg.IAD_PARTS}
        assert sum(iad.values()) == pytest.approx(mm.iad_eq6(PROPS, 800.0)["total"], rel=1e-6)
    # the IAD is dry mass (15 % margin) and the trajectory's jettison hook drops the same mass
    hook = lg.Jettison(cfg)(("decelerator_jettison"), 250.0, {"q_deploy": 800.0})
    assert hook == pytest.approx(sum(iad.values()))
    assert led.inputs["iad_mass_model"] == model
    # the +10 % IAD sensitivity multiplies either model
    led2 = lg.size_flight(_iad_flight(m0), dataclasses.replace(cfg, multipliers=(("iad", 1.1),)))
    iad2 = sum(v for k, v in led2.masses().items() if k.startswith("iad_"))
    assert iad2 == pytest.approx(1.1 * sum(iad.values()))


def test_bad_iad_model_names_the_setting():
    with pytest.raises(ValueError, match="iad_mass_model must be one of"):
        lg.SizingConfig(entry_mass=1.0, iad_mass_model="guess")


def test_engine_flown_is_eq8_at_the_peak_thrust_flown():
    m0 = 40_000.0
    led = lg.size_flight(_iad_flight(m0), lg.SizingConfig(entry_mass=m0,
                                                         iad_properties=PROPS))
    scale = led.inputs["ignition_mass"] / m0          # the ledger's ignition mass / flown
    assert led.masses()["engines"] == pytest.approx(0.00144 * 2.0e5 * scale + 49.6)
    tw = lg.size_flight(_iad_flight(m0), lg.SizingConfig(
        entry_mass=m0, iad_properties=PROPS, engine_sizing="tw_limit"))
    assert tw.masses()["engines"] == pytest.approx(0.00144 * 3 * m0 * lg.MARS_G + 49.6)


@pytest.mark.parametrize("case", ["msl", "human"])
def test_one_engine_rule_on_both_validation_cases(case):
    p = fs.load(case)
    assert (p.sizing.n_engines, p.sizing.engine_sizing) == (fs.N_ENGINES, fs.ENGINE_SIZING)
    assert (fs.N_ENGINES, fs.ENGINE_SIZING) == (1, "flown")
    assert p.sizing.thrust_to_weight_limit == 3.0
