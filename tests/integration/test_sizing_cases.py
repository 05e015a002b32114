"""The built-in sizing cases load, fly and size; the design-space case sizes its IAD at the
deployment dynamic pressure."""

from __future__ import annotations

import numpy as np
import pytest
from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import mass_models as mm


@pytest.mark.parametrize("case", ["msl", "human", "design_space_40t_iad30"])
def test_cases_load_with_their_variables(case):
    p = fs.load(case)
    assert p.variables and all(v.upper > v.lower for v in p.variables)
    assert p.flight.skip_altitude == 150e3


def test_design_space_case_sizes_the_iad_at_deployment():
    p = fs.load("design_space_40t_iad30")
    x = np.array([-12.0] + [0.0] * 8)
    e = fs.evaluate_design(x, p, keep=True)
    led, flight = e.info["ledger"], e.info["flight"]
    dep = next(ev for ev in flight.summary["events"] if ev["name"] == "iad_deploy")
    assert led.inputs["q_deploy"] == pytest.approx(dep["dynamic_pressure"], rel=0.02)
    iad = mm.iad_eq6(p.sizing.iad_properties, led.inputs["q_deploy"])
    got = sum(v for k, v in led.masses().items() if k.startswith("iad_"))
    assert got == pytest.approx(iad["total"])
    assert sum(led.rows().values()) == pytest.approx(40000.0)


def test_design_variables_reach_the_flight():
    p = fs.load("design_space_40t_iad30")
    x = [-13.0] + list(range(10, 90, 10))
    f = fs.apply(p.flight, p.variables, x)
    assert f.entry.fpa_deg == -13.0
    assert f.bank.bank_deg == tuple(float(v) for v in range(10, 90, 10))
    with pytest.raises(ValueError, match="bounds"):
        fs.variables_from({"entry.fpa_deg": [1.0]}, p.flight)
    with pytest.raises(ValueError, match="no 'nope'"):
        fs.variables_from({"entry.nope": [0.0, 1.0]}, p.flight)


def test_k_factors_from_the_vehicles_own_areas(tmp_path):
    from aeroshell.trajectory import flight_case

    text = (flight_case.CASES_DIR / "human.toml").read_text()
    text = text.replace('k_source = "blunt"', 'k_source = "vehicle"  #', 1)
    text = text.replace('alpha_deg = -19.3', 'alpha_deg = -19.3\nshape = { type = '
                        '"pathfinder_like", diameter = 10.0 }')
    f = tmp_path / "own.toml"
    f.write_text(text)
    p = fs.load(f)
    # the blunt vehicle against itself: both factors 1 (to the mesh resolution)
    assert p.sizing.k_structure == pytest.approx(1.0, abs=0.01)
    assert p.sizing.k_backshell == pytest.approx(1.0, abs=0.01)
    assert p.k_label == "vehicle areas"


def test_study_setting_landing_elevation_moves_the_ground_not_the_areoid():
    from aeroshell.studies import sizing_cases

    base = sizing_cases.problem({"case": "msl"}).flight
    low = sizing_cases.problem({"case": "msl", "landing_elevation_m": -3682.0}).flight
    assert base.datum.elevation_mola == 1000.0
    assert low.datum.elevation_mola == -3682.0
    assert low.datum.areoid_radius == base.datum.areoid_radius
    assert low.ground_altitude == pytest.approx(base.ground_altitude - 4682.0)
    assert "landing_elevation_m" in low.datum.source
    np.testing.assert_array_equal(low.atmosphere.altitude, base.atmosphere.altitude)
    with pytest.raises(ValueError, match="landing_elevation_m"):
        sizing_cases.problem({"case": "msl", "landing_elevation_m": 40e3})


def test_study_setting_dt_s_steps_every_phase_and_the_heat_load_converges():
    """``dt_s`` is the step of every phase; at the case files' 0.2 s it is the case itself, bit
    for bit; the heat load converges as the step shrinks (RK4, events located to 1e-6 s)."""
    from aeroshell.studies import sizing_cases
    from aeroshell.trajectory import fly as tfly

    s = {"vehicle": "sphere_cone_10m", "entry_velocity_kms": 4.0, "decelerator": "iad30",
         "entry_mass_t": 40}
    base = sizing_cases.problem(s)
    x = fs.centre(base)
    x[0] = -12.0  # deg: a steep entry through the IAD's deployment to impact
    assert (base.flight.dt, base.flight.descent.dt) == (0.2, 0.2)
    same = sizing_cases.problem({**s, "dt_s": 0.2})
    assert fs.evaluate_design(x, same).objective == fs.evaluate_design(x, base).objective
    heat = {}
    for dt in (0.4, 0.2, 0.1, 0.05):
        p = sizing_cases.problem({**s, "dt_s": dt})
        assert (p.flight.dt, p.flight.descent.dt) == (dt, dt)
        f = tfly.fly(fs.apply(p.flight, p.variables, x), history=False)
        assert [e["name"] for e in f.summary["events"]][:2] == ["mach_5", "iad_deploy"]
        heat[dt] = f.summary["heat_load_heatshield"]
    err = [abs(heat[dt] - heat[0.05]) for dt in (0.4, 0.2, 0.1)]
    assert err[0] > err[1] > err[2] > 0.0, err
    assert err[2] < 1e-7 * heat[0.05], err  # 0.1 s: within 0.1 ppm of the 0.05 s answer
    with pytest.raises(ValueError, match="dt_s"):
        sizing_cases.problem({**s, "dt_s": 0.0})
