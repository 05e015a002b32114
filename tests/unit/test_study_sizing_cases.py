"""Study settings -> sizing problems: the overrides land where the physics says they should."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.studies import sizing_cases as sc
from aeroshell.trajectory import decelerators as dc


def _p(**kw):
    return sc.problem({"vehicle": "sphere_cone_10m", "decelerator": "srp", **kw})


def test_mass_speed_and_fixed_fpa():
    p = _p(entry_mass_t=60, entry_velocity_kms=6.75)
    assert p.flight.mass == p.sizing.entry_mass == 60e3
    assert p.flight.entry.speed == 6750.0
    names = [v.name for v in p.variables]
    assert "entry.fpa_deg" in names
    # retropropulsion: the ten throttle settings are design variables (paper III.D.2)
    assert sum(n.startswith("throttle_") for n in names) == 10
    assert isinstance(p.flight.decelerator, dc.Retropropulsion)
    assert p.sizing.iad_properties is None
    q = _p(fpa_deg=-11.0)
    assert q.flight.entry.fpa_deg == -11.0
    assert "entry.fpa_deg" not in [v.name for v in q.variables]


def test_photographic_scale_of_the_ellipsled():
    base = sc.problem({"vehicle": "ellipsled_10x30", "decelerator": "srp"})
    s = 0.6
    p = sc.problem({"vehicle": "ellipsled_10x30", "decelerator": "srp", "scale": s})
    assert p.flight.aero.area == pytest.approx(base.flight.aero.area * s * s)
    np.testing.assert_allclose(p.flight.aero.cd, base.flight.aero.cd)  # shape kept
    # k factors are square roots of area ratios: they scale with s (paper: 2.045 -> 1.23)
    assert p.sizing.k_structure == pytest.approx(2.045 * s, rel=2e-3)
    assert p.sizing.k_backshell == pytest.approx(base.sizing.k_backshell * s)
    assert p.sizing.k_structure == pytest.approx(1.23, abs=0.01)
    # the turbulent mesh heating solved again on the scaled vehicle: the peak goes as
    # R_n^-1/2 where the (laminar) stagnation point carries it, as the running length^-1/5
    # where the turbulent acreage does (Eckert flat plate), and between the two in between
    rho = np.geomspace(1e-6, 1e-2, 9)
    v = np.full(rho.size, 3500.0)
    ratio = p.flight.heating.rate(rho, v) / base.flight.heating.rate(rho, v)
    assert ratio[0] == pytest.approx(s**-0.5, rel=1e-3)
    assert ratio[-1] == pytest.approx(s**-0.2, rel=1e-3)
    assert np.all((ratio > s**-0.2 * (1 - 1e-3)) & (ratio < s**-0.5 * (1 + 1e-3)))
    # ballistic coefficient of the 20 t vehicle: 149 -> 149 / 0.36 (paper: 413 kg/m^2)
    beta = 20e3 / (base.flight.aero.cd[-1, 0] * base.flight.aero.area)
    assert beta == pytest.approx(149.0, rel=2e-3)
    assert 20e3 / (p.flight.aero.cd[-1, 0] * p.flight.aero.area) == pytest.approx(
        149.0 / s**2, rel=2e-3)


def test_k_factors_multipliers_and_tw():
    p = sc.problem({"vehicle": "ellipsled_10x30", "decelerator": "none", "k_structure": 1.0,
                    "k_backshell": 1.0, "perturb": "tps", "tw_limit": 2.5})
    assert (p.sizing.k_structure, p.sizing.k_backshell) == (1.0, 1.0)
    assert dict(p.sizing.multipliers) == {"tps": pytest.approx(1.1)}
    assert p.sizing.thrust_to_weight_limit == p.flight.descent.tw_max == 2.5
    assert p.flight.decelerator is None


def test_iad_gets_its_table_properties_and_hands_over_to_the_descent():
    p = _p(decelerator="iad30")
    dec = p.flight.decelerator
    assert isinstance(dec, dc.IAD) and dec.diameter == 30.0 and dec.deploy_mach == 5.0
    assert dec.jettison_mach == 0.8
    # Newtonian CD of the tension-cone vehicle on pi D^2/4: blunt, between 1.2 and 2
    assert all(1.2 < c < 2.0 for c in dec.cd)
    assert p.sizing.iad_properties is not None


@pytest.mark.parametrize("kw, match", [
    ({"vehicle": "biconic"}, "vehicle must be one of"),
    ({"decelerator": "iad40"}, "decelerator must be one of"),
    ({"entry_mass_t": -1}, "entry_mass_t"),
    ({"perturb": "paint"}, "perturb must be one of"),
    ({"scale": 0}, "scale"),
    ({"fpa_deg": 3.0}, "fpa_deg"),
])
def test_bad_settings_name_the_setting(kw, match):
    with pytest.raises(ValueError, match=match):
        _p(**kw)


def test_sutton_graves_heating_scales_as_the_inverse_root_of_the_nose_radius(tmp_path):
    src = sc.case_path("paper_blunt")
    text = open(src).read()
    i, j = text.index("[flight.heating]"), text.index("[flight.bank]")
    case = tmp_path / "blunt_sg.toml"
    case.write_text(text[:i] + '[flight.heating]\nmodel = "sutton-graves"\nnose_radius = 2.5\n\n'
                    + text[j:])
    base = sc.problem({"case": str(case), "decelerator": "srp"})
    p = sc.problem({"case": str(case), "decelerator": "srp", "scale": 0.6})
    np.testing.assert_allclose(p.flight.heating.ln_q - base.flight.heating.ln_q,
                               -0.5 * math.log(0.6))


def test_iad_mass_model_setting_reaches_the_ledger():
    from types import SimpleNamespace

    import pandas as pd
    from aeroshell.sizing import ledger as lg

    p = _p(decelerator="iad30", entry_mass_t=40, iad_mass_model="paper-implied")
    assert p.sizing.iad_mass_model == "paper-implied"
    assert _p(decelerator="iad30").sizing.iad_mass_model == "elements"  # the case's default
    t = np.linspace(0.0, 10.0, 11)
    h = pd.DataFrame({"t": t, "mass": 4e4, "thrust": 0.0, "heat_load": 0.0,
                      "dynamic_pressure": 500.0, "deceleration_g": 0.0})
    ev = [{"name": "iad_deploy", "t": 2.0}, {"name": "touchdown", "t": 10.0}]
    led = lg.size_flight(SimpleNamespace(history=h, summary={"events": ev}), p.sizing)
    assert led.masses()["iad_paper_implied"] == pytest.approx(40e3 * 0.25 / 7)
    q = _p(decelerator="iad30", iad_mass_model="paper-implied", iad_mass_fraction=0.05)
    assert q.sizing.iad_mass_fraction == 0.05
    with pytest.raises(ValueError, match="iad_mass_model must be one of"):
        _p(iad_mass_model="guess")
