"""``aeroshell trim``, ``areas`` and ``calibrate``: JSON, plots, one-line errors (exit 2)."""

from __future__ import annotations

import json

import pytest

from aeroshell import cli


def _run(capsys, *argv):
    rc = cli.main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


@pytest.fixture(scope="module")
def stl(tmp_path_factory):
    from aeroshell.geometry import shapes

    p = tmp_path_factory.mktemp("mesh") / "sc.stl"
    shapes.pathfinder_like(10.0).build(max_edge=0.5).export(p)
    return p


def test_trim_line_json_plot_and_csv(capsys, tmp_path):
    png, csv = tmp_path / "trim.png", tmp_path / "line.csv"
    rc, out, _ = _run(capsys, "trim", "sphere_cone_10m", "--alpha=-19.3", "--max-edge", "0.5",
                      "--json", "--plot", str(png), "--csv", str(csv))
    assert rc == 0
    d = json.loads(out)
    assert d["all_stable"] and d["axis_crossing"] == pytest.approx(10.35, abs=0.03)
    assert d["points"][0].keys() >= {"x", "z", "cm_alpha", "stable"}
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert csv.read_text().splitlines()[0] == "x,z,cm_alpha,stable"


def test_trim_line_from_a_file_text_output(capsys, stl):
    rc, out, _ = _run(capsys, "trim", str(stl), "--alpha", "-19.3")
    assert rc == 0 and "crosses the axis at x = 10.3" in out and "stable" in out


def test_trim_default_alpha_of_a_builtin_vehicle(capsys):
    rc, out, _ = _run(capsys, "trim", "ellipsled_10x30", "--max-edge", "1.0")
    assert rc == 0 and "alpha_T = 35" in out and "UNSTABLE" in out


def test_trim_angle_for_a_cg(capsys):
    rc, out, _ = _run(capsys, "trim", "sphere_cone_10m", "--cg", "2.0,0,0.35",
                      "--max-edge", "0.5", "--json")
    assert rc == 0
    d = json.loads(out)
    assert d["trim_alpha_deg"] == pytest.approx(-17.95, abs=0.1)
    assert any(t["stable"] for t in d["trims"])


def test_trim_with_a_table(capsys, stl, tmp_path):
    tab = tmp_path / "db.csv"
    assert cli.main(["aero", str(stl), "--alpha=-30:0:1", "-o", str(tab)]) == 0
    capsys.readouterr()
    rc, out, _ = _run(capsys, "trim", str(stl), "--cg", "2.0,0,0.35", "--table", str(tab),
                      "--json")
    assert rc == 0
    assert json.loads(out)["trim_alpha_deg"] == pytest.approx(-17.95, abs=0.1)
    rc, _, err = _run(capsys, "trim", str(stl), "--alpha", "20", "--table", str(tab))
    assert rc == 2 and "outside the table" in err and "Traceback" not in err
    rc, _, err = _run(capsys, "trim", str(stl), "--cg", "2,0,0.35", "--table", str(tab),
                      "--range=-45:0")
    assert rc == 2 and "outside the table" in err


def test_cg_outside_the_body(capsys, tmp_path):
    png = tmp_path / "no.png"
    rc, _, err = _run(capsys, "trim", "sphere_cone_10m", "--cg", "20,0,0", "--max-edge", "0.5")
    assert rc == 2 and "outside the vehicle" in err
    assert len(err.strip().splitlines()) == 1
    rc, _, err = _run(capsys, "trim", "no_such_vehicle", "--alpha", "0", "--plot", str(png))
    assert rc == 2 and "neither a mesh file nor a built-in vehicle" in err
    assert not png.exists()


def test_trim_bad_flags(capsys):
    rc, _, err = _run(capsys, "trim", "sphere_cone_10m", "--alpha", "1", "--cg", "1,0,0")
    assert rc == 2 and "not both" in err
    rc, _, err = _run(capsys, "trim", "sphere_cone_10m", "--alpha", "1", "--plot", "x.txt")
    assert rc == 2 and "--plot" in err


def test_areas_json(capsys):
    rc, out, _ = _run(capsys, "areas", "sphere_cone_10m", "--alpha=-19.3", "--max-edge", "0.5",
                      "--json")
    assert rc == 0
    d = json.loads(out)
    assert d.keys() >= {"wetted_area", "total_area", "backshell_area", "areas"}
    assert d["wetted_area"] == pytest.approx(83.5, rel=5e-3)
    assert d["backshell_area"] == pytest.approx(105.8, rel=5e-3)
    rc, out, _ = _run(capsys, "areas", "ellipsled_10x30", "--max-edge", "1.0")
    assert rc == 0 and "wetted" in out
    rc, _, err = _run(capsys, "areas", "sphere_cone_10m", "--alpha", "200")
    assert rc == 2 and "--alpha" in err


def test_calibrate(capsys, tmp_path):
    stl = tmp_path / "el.stl"
    rc, out, _ = _run(capsys, "calibrate", "ellipsled", "--parameter", "nose_fineness",
                      "--target-ld", "0.68", "--alpha", "35", "--max-edge", "1.0", "--json",
                      "-o", str(stl))
    assert rc == 0
    d = json.loads(out)
    assert d["ld"] == pytest.approx(0.68, abs=1e-4) and 1.2 < d["value"] < 1.4
    assert stl.exists()


def test_calibrate_errors(capsys, tmp_path):
    stl = tmp_path / "bad.stl"
    rc, _, err = _run(capsys, "calibrate", "ellipsled", "--parameter", "nose_fineness",
                      "--target-ld", "0.95", "--alpha", "35", "--max-edge", "2.0",
                      "--samples", "4", "-o", str(stl))
    assert rc == 2 and "reachable L/D range is [" in err
    assert not stl.exists()
    rc, _, err = _run(capsys, "calibrate", "ellipsled", "--parameter", "length",
                      "--target-ld", "0.6", "--alpha", "35")
    assert rc == 2 and "--bracket" in err
    rc, _, err = _run(capsys, "calibrate", "blimp", "--parameter", "x", "--target-ld", "1",
                      "--alpha", "0")
    assert rc == 2 and "unknown family" in err
