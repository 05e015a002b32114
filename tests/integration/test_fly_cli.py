"""``aeroshell fly``: the built-in cases, JSON, files, and bad input (one line, exit 2, no file)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from aeroshell.trajectory import fly, result

from aeroshell import cases, cli


def _run(args, capsys):
    code = cli.main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_pathfinder_json_has_the_peak_and_the_mortar_fire(capsys, tmp_path):
    out_file = tmp_path / "run.parquet"
    code, out, err = _run(["fly", "pathfinder", "--json", "-o", str(out_file)], capsys)
    assert code == 0, err
    s = json.loads(out)
    assert s["peak_deceleration"] == pytest.approx(155.38, rel=0.02)
    assert s["peak_deceleration_time"] == pytest.approx(77.52, abs=1.0)
    assert s["mortar_fire"]["t"] == pytest.approx(169.6)
    for key in ("peak_heat_rate", "heat_load", "peak_dynamic_pressure", "events", "touchdown",
                "propellant", "feasible", "reason"):
        assert key in s
    back = result.read_flight(out_file)
    assert list(back.history.columns) == list(fly.HISTORY_COLUMNS)
    assert back.summary["peak_deceleration"] == pytest.approx(s["peak_deceleration"])
    assert set(back.history.phase) == {"entry", "parachute"}


def test_every_built_in_case_flies(capsys, tmp_path):
    """Both land, flown as they are sized (a [sizing] table: each mass leaves when it is
    jettisoned; the human case's design is its sized optimum: lift up and whole, it cannot stop
    from Mach 2.3 within T/W 3 at its 0 km MOLA site)."""
    for name in ("msl", "human"):
        csv = tmp_path / f"{name}.csv"
        code, out, err = _run(["fly", name, "--json", "-o", str(csv), "--plot",
                               str(tmp_path / name)], capsys)
        assert code == 0, err
        s = json.loads(out)
        assert sorted(p.name for p in (tmp_path / name).iterdir()) == [
            "altitude_velocity.png", "deceleration.png", "dynamic_pressure.png",
            "heat_rate.png"]
        assert s["feasible"], s["reason"]
        assert s["jettisons"], "a sized case loses its jettisoned masses in flight"
        assert s["touchdown"]["speed"] < 1.0
        hist = result.read_flight(csv).history
        assert hist.phase.iloc[-1] == "descent"
        target = {"msl": 0.0, "human": 50.0}[name]  # the human case stops 50 m up, then diverts
        assert hist.altitude_agl.iloc[-1] == pytest.approx(target, abs=0.05)


def test_mesh_case_still_works_and_a_flight_case_has_no_vehicles(tmp_path, capsys):
    assert "pathfinder" in cases.names()
    assert cases.load("pathfinder").vehicles == {}
    assert "flight" in cases.load("pathfinder").tables
    assert len(cases.load("baseline").vehicles) == 5
    code, _, err = _run(["mesh", "case", "pathfinder", "--out-dir", str(tmp_path)], capsys)
    assert code == 2 and "no [vehicles]" in err


BASE = """
[flight]
mass = {mass}
atmosphere = "{atm}"
[flight.entry]
altitude = {alt}
speed = 5000.0
fpa_deg = -12.0
[flight.aero]
model = "constant"
cd = 1.5
area = 15.9
[flight.bank]
mach = {mach}
bank_deg = [0, 0, 0, 0, 0, 0, 0, 0]
"""
GOOD = dict(mass=2000.0, atm="pathfinder", alt=125e3, mach="[30, 25, 20, 15, 10, 6, 4, 2]")


@pytest.mark.parametrize("change, message", [
    ({"alt": -100.0}, "[flight.entry] altitude must be a number in (0, 1e+06] m, got -100.0"),
    ({"mass": -5.0}, "[flight] mass must be a number in [0.1, 1e+07] kg, got -5.0"),
    ({"mach": "[30, 20, 10, 5, 2]"}, "[flight.bank] mach must be a list of 8 numbers"),
    ({"atm": "atm.csv"}, "strictly monotonic"),
])
def test_bad_input_is_one_line_exit_2_and_no_file(tmp_path, capsys, change, message):
    (tmp_path / "atm.csv").write_text("altitude,density,temperature\n0,0.02,210\n"
                                      "20000,0.003,190\n10000,0.008,200\n")
    case = tmp_path / "bad.toml"
    case.write_text(BASE.format(**{**GOOD, **change}))
    out = tmp_path / "run.parquet"
    code, _, err = _run(["fly", str(case), "-o", str(out)], capsys)
    assert code == 2
    assert err.startswith("aeroshell: error: ") and err.count("\n") == 1
    assert message in err
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == [
        "atm.csv", "bad.toml"]


def test_unknown_case_and_bad_output_paths(tmp_path, capsys):
    code, _, err = _run(["fly", "venus", "-o", str(tmp_path / "x.parquet")], capsys)
    assert code == 2 and "unknown flight case 'venus'" in err and err.count("\n") == 1
    (tmp_path / "afile").write_text("")
    code, _, err = _run(["fly", "pathfinder", "-o", str(tmp_path / "afile" / "x.parquet")],
                        capsys)
    assert code == 2 and "is a file, not a folder" in err and "--output" in err
    code, _, err = _run(["fly", "pathfinder", "-o", str(tmp_path / "x.txt")], capsys)
    assert code == 2 and "--output must end in .parquet or .csv" in err
    code, _, err = _run(["fly", "pathfinder", "--plot", str(tmp_path / "afile")], capsys)
    assert code == 2 and "--plot" in err and "not a folder" in err
    code, _, err = _run(["fly", "pathfinder", "--dt=nan"], capsys)
    assert code == 2 and "--dt must be a finite number" in err
    assert [p.name for p in tmp_path.iterdir()] == ["afile"]


def test_help_does_not_import_the_heavy_libraries():
    code = ("import sys; from aeroshell.commands import fly; "
            "print(any(m in sys.modules for m in ('numba', 'pandas', 'trimesh')))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "False"
