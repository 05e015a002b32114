"""``aeroshell heat``: the condition and model options held to their physical ranges before any
work, and a result reported only when it is physical (finite, 0 <= q <= HEAT_FLUX_MAX); JSON is
printed whole or not at all.

Before: ``--nose-radius=1e-300`` gave 2.4e155 W/m^2 with exit 0, ``--json --density=1e-300``
printed half a JSON object then exited 2, ``--velocity=1e-300`` raised ZeroDivisionError.
"""

from __future__ import annotations

import json

import pytest
from aeroshell.aero import heating as ht

from aeroshell.commands import heat
from tests.cli_helpers import one_line_error, run

BASE = ["heat", "sphere_cone_10m", "--max-edge", "1", "--alpha=-19.3"]
COND = ["--velocity", "5000", "--density", "3e-4"]


@pytest.mark.parametrize(("flag", "value", "named"), [
    ("--nose-radius", "1e-300", "[0.001, 1000] (in m)"),
    ("--density", "1e-300", "[1e-12, 100] (in kg/m^3)"),
    ("--velocity", "1e-300", "[1, 20000] (in m/s)"),
    ("--re-theta", "1e300", "[10, 10000]"),
    ("--temperature", "1e-300", "[50, 1000] (in K)"),
    ("--gamma-eff", "1e300", "(1, 1.66667]"),
])
@pytest.mark.parametrize("json_flag", [[], ["--json"]])
def test_an_option_outside_its_physical_range_is_one_line_and_prints_nothing(
        capsys, flag, value, named, json_flag):
    rc, out, err = run(capsys, *BASE, *COND, f"{flag}={value}", *json_flag)
    one_line_error(rc, err, flag, named, f"got {float(value):g}")
    assert out == ""


def test_the_database_ranges_are_held_to_the_same_bounds(capsys, tmp_path):
    db = tmp_path / "heat.parquet"
    rc, out, err = run(capsys, *BASE, "--database", db, "--density-range", "1e-300:1e-2")
    one_line_error(rc, err, "--density-range", "1e-12 <= LOW")
    rc, out, err = run(capsys, *BASE, "--database", db, "--velocity-range", "1e-300:7000")
    one_line_error(rc, err, "--velocity-range", "1 <= LOW")
    assert not db.exists()


@pytest.mark.parametrize("json_flag", [[], ["--json"]])
def test_a_result_above_the_physical_ceiling_is_an_error_not_a_number(capsys, json_flag):
    # every option inside its range, but together: Sutton-Graves at 100 kg/m^3, 20 km/s and a
    # 1 mm nose is k sqrt(rho / R_n) V^3 = 4.8e11 W/m^2, above HEAT_FLUX_MAX
    expected = ht.sutton_graves_mars(100.0, 20000.0, 1e-3)
    assert expected > heat.HEAT_FLUX_MAX
    rc, out, err = run(capsys, *BASE, "--velocity", "20000", "--density", "100",
                       "--nose-radius", "1e-3", *json_flag)
    line = one_line_error(rc, err, "stagnation heat flux", f"{expected:.4g} W/m^2",
                          "--nose-radius")
    assert "warning" not in line
    assert out == ""


def test_the_smallest_nose_radius_gives_the_sutton_graves_value(capsys):
    rc, out, err = run(capsys, *BASE, *COND, "--nose-radius", "1e-3", "--json")
    assert rc == 0, err
    d = json.loads(out)  # the whole object, one line
    assert out.count("\n") == 1
    # q = k sqrt(rho / R_n) V^3 (Sutton and Graves, Mars constant)
    q = ht.K_SUTTON_GRAVES_MARS * (3e-4 / 1e-3) ** 0.5 * 5000.0 ** 3
    assert d["stagnation_heat_flux_W_m2"] == pytest.approx(q, rel=1e-12)
    assert d["nose_radius_m"] == 1e-3


def test_the_lowest_density_and_speed_give_finite_tiny_fluxes(capsys):
    rc, out, err = run(capsys, *BASE, "--velocity", "1", "--density", "1e-12", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert 0.0 <= d["peak_heat_flux_W_m2"] < 1e-6
    assert d["stagnation_heat_flux_W_m2"] == pytest.approx(
        ht.sutton_graves_mars(1e-12, 1.0, d["nose_radius_m"]), rel=1e-12)


def test_check_result_refuses_non_finite_and_negative_fluxes():
    good = {"stagnation_heat_flux": 1e5, "radiative_heat_flux": 0.0, "peak_heat_flux": 2e5,
            "peak_point": [0.0, 0.0, 0.0], "stagnation_point": [0.0, 0.0, 0.0],
            "nose_radius": 2.5, "mach": 20.0, "peak_running_length": 1.0,
            "turbulent_area_fraction": None}
    heat.check_result(good)
    for key, bad in (("peak_heat_flux", float("nan")), ("radiative_heat_flux", -1.0),
                     ("stagnation_heat_flux", float("inf")),
                     ("peak_point", [0.0, float("nan"), 0.0])):
        with pytest.raises(ValueError, match=key.replace("_", " ")):
            heat.check_result({**good, key: bad})


def test_view_heat_holds_the_same_condition_ranges(capsys, tmp_path):
    rc, out, err = run(capsys, "view", "sphere_cone_10m", "--max-edge", "1", "--heat",
                       "--velocity=1e-300", "--density", "3e-4", "--html", tmp_path / "p.html")
    one_line_error(rc, err, "--velocity", "[1, 20000]")
    assert not (tmp_path / "p.html").exists()


def test_view_heat_refuses_a_result_above_the_ceiling_before_drawing(capsys, tmp_path):
    # the radiative term held at its 9 km/s table end, times 100 kg/m^3: far above the ceiling
    page = tmp_path / "p.html"
    rc, out, err = run(capsys, "view", "sphere_cone_10m", "--max-edge", "1.5", "--heat",
                       "--velocity", "20000", "--density", "100", "--html", page)
    line = one_line_error(rc, err, "W/m^2, outside [0, 1e+10] W/m^2",
                          "--density and --velocity give")
    assert "--nose-radius" not in line and not page.exists()
