"""``aeroshell heat`` and ``aeroshell view --heat``: JSON, database file, one-line errors with
exit status 2 and no file, and a light ``--help``."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from aeroshell.aero import heating as ht
from aeroshell.aero import heating_table as htab

from aeroshell import cli


def _run(capsys, argv):
    rc = cli.main(argv)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def test_issue_example_json(capsys):
    rc, out, _ = _run(capsys, ["heat", "sphere_cone_10m", "--velocity", "5000", "--density",
                               "3e-4", "--alpha=-19.3", "--json"])
    assert rc == 0
    d = json.loads(out)  # strict JSON (no NaN)
    assert d["stagnation_heat_flux_W_m2"] == pytest.approx(
        ht.sutton_graves_mars(3e-4, 5000, 2.5), rel=1e-12)
    assert d["peak_heat_flux_W_m2"] >= d["stagnation_heat_flux_W_m2"]
    assert len(d["peak_point_m"]) == 3 and d["peak_region"] in ("nose", "forebody")
    assert d["nose_radius_m"] == pytest.approx(2.5)
    assert d["condition"]["regime"] == "turbulent"
    # the text output: the same numbers in W/cm^2, and it says so (1 W/cm^2 = 1e4 W/m^2)
    rc, text, _ = _run(capsys, ["heat", "sphere_cone_10m", "--velocity", "5000", "--density",
                                "3e-4", "--alpha=-19.3"])
    import re

    got = float(re.search(r"peak heat flux\s+([0-9.]+) W/cm\^2", text).group(1))
    assert rc == 0 and got == pytest.approx(d["peak_heat_flux_W_m2"] / 1e4, abs=0.006)


def test_edge_model_flag(capsys):
    """--edge sonic-corner reaches the model: the same stagnation value, a peak no lower."""
    base = ["heat", "ellipsled_10x30", "--velocity", "5000", "--density", "1e-3", "--json"]
    rc, out, _ = _run(capsys, base)
    rc2, out2, _ = _run(capsys, [*base, "--edge", "sonic-corner"])
    a, b = json.loads(out), json.loads(out2)
    assert rc == rc2 == 0 and b["condition"]["edge"] == "sonic-corner"
    assert b["stagnation_heat_flux_W_m2"] == pytest.approx(a["stagnation_heat_flux_W_m2"],
                                                          rel=1e-12)
    assert b["peak_heat_flux_W_m2"] >= a["peak_heat_flux_W_m2"]


def test_text_summary_and_regimes(capsys):
    rc, out, _ = _run(capsys, ["heat", "ellipsled_10x30", "--velocity", "4000", "--density",
                               "1e-3", "--regime", "laminar"])
    assert rc == 0 and "W/cm^2" in out and "alpha=35" in out


@pytest.mark.parametrize("argv, words", [
    (["--velocity", "5000", "--density=-3e-4"], "density"),
    (["--velocity", "0", "--density", "3e-4"], "velocity"),
    (["--velocity", "5000", "--density", "3e-4", "--regime", "transitional"], "--regime"),
    (["--velocity", "5000"], "--density"),
    (["--velocity", "5000", "--density", "3e-4", "--gamma-eff", "2"], "--gamma-eff"),
    (["--velocity", "5000", "--density", "3e-4", "--edge", "prandtl"], "--edge"),
])
def test_bad_input_is_one_line_and_status_2(capsys, argv, words):
    rc, out, err = _run(capsys, ["heat", "sphere_cone_10m", *argv])
    assert rc == 2 and out == ""
    assert err.startswith("aeroshell: error:") and words in err and err.count("\n") == 1


def test_database_mode_writes_a_readable_file(capsys, tmp_path):
    path = tmp_path / "heat.parquet"
    rc, out, _ = _run(capsys, ["heat", "sphere_cone_10m", "--database", str(path),
                               "--density-range", "1e-5:1e-2", "--velocity-range", "2000:7000",
                               "--json"])
    assert rc == 0
    d = json.loads(out)
    db = htab.read_database(path)
    assert len(db) == d["rows"] and list(db.alphas_deg) == [-19.3]
    lr, lv, lq = db.flight_grid(-19.3)
    assert lq.shape == (lr.size, lv.size)


@pytest.mark.parametrize("name, extra", [("heat.txt", []),
                                         ("heat.parquet", ["--density-range", "1e-2:1e-5"])])
def test_bad_database_request_writes_nothing(capsys, tmp_path, name, extra):
    path = tmp_path / name
    rc, _, err = _run(capsys, ["heat", "sphere_cone_10m", "--database", str(path), *extra])
    assert rc == 2 and "aeroshell: error:" in err
    assert not path.exists() and list(tmp_path.iterdir()) == []


def test_view_heat_page(capsys, tmp_path):
    page = tmp_path / "heat.html"
    rc, out, _ = _run(capsys, ["view", "sphere_cone_10m", "--heat", "--velocity", "5000",
                               "--density", "1e-3", "--no-trim", "--max-faces", "2000",
                               "--html", str(page)])
    assert rc == 0 and page.exists()
    assert "peak heat flux" in out
    assert "heat flux (W/cm" in page.read_text(encoding="utf-8")
    rc, _, err = _run(capsys, ["view", "sphere_cone_10m", "--heat", "--html",
                               str(tmp_path / "x.html")])
    assert rc == 2 and "--velocity" in err and not (tmp_path / "x.html").exists()
    rc, _, err = _run(capsys, ["view", "sphere_cone_10m", "--heat", "--velocity", "5000",
                               "--density", "1e-3", "--edge", "prandtl", "--html",
                               str(tmp_path / "y.html")])
    assert rc == 2 and "--edge" in err and not (tmp_path / "y.html").exists()


def test_heat_module_import_is_light():
    code = ("import sys, aeroshell.commands.heat; "
            "print(sorted(m for m in ('numpy', 'pandas', 'numba', 'trimesh') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"
