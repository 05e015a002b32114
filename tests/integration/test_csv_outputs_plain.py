"""The CSVs aeroshell writes are plain CSVs (``pandas.read_csv(path)`` gives their columns and
dtypes), their metadata in the sidecar ``NAME.csv.json``; every aeroshell reader of such a file
reads it back (``view --trajectory``, ``trim --table``, ``[flight.heating] database``), and a
CSV without its sidecar is refused in one line. Each file here is written by the command a user
runs, not built by hand."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from aeroshell import cli

SC = ["sphere_cone_10m", "--max-edge", "1.0"]


def _run(capsys, argv):
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def _plain(path):
    """``pandas.read_csv`` of an aeroshell CSV: a header row of names, no comment line."""
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert not first.startswith("#")
    side = json.loads((path.parent / (path.name + ".json")).read_text(encoding="utf-8"))
    frame = pd.read_csv(path)
    assert side["rows"] == len(frame) and list(side["dtypes"]) == list(frame.columns)
    return frame, side


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    d = tmp_path_factory.mktemp("fly")
    assert cli.main(["fly", "pathfinder", "-o", str(d / "pf.csv"), "--json"]) == 0
    return d


def test_fly_csv_reads_with_pandas_and_its_summary_is_in_the_sidecar(flight, capsys):
    from aeroshell.trajectory.fly import HISTORY_COLUMNS
    from aeroshell.trajectory.result import read_flight

    capsys.readouterr()
    frame, side = _plain(flight / "pf.csv")
    assert list(frame.columns) == list(HISTORY_COLUMNS)
    numeric = frame.drop(columns=["phase"])
    assert all(t == np.float64 for t in numeric.dtypes)  # 0.0 is written "0.0", not "0"
    assert np.isfinite(numeric.to_numpy()).all() and len(frame) > 100
    assert side["kind"] == "aeroshell-flight"
    # the sidecar's summary is the flight's: the impact is the last row of the history
    s = read_flight(flight / "pf.csv").summary
    assert s == side["metadata"]["summary"]
    assert math.isclose(s["touchdown"]["t"], frame["t"].iloc[-1], rel_tol=1e-9)
    assert frame["t"].is_monotonic_increasing


def test_view_plays_back_a_csv_written_by_fly(flight, capsys):
    page = flight / "pf.html"
    rc, _, err = _run(capsys, ["view", *SC, "--trajectory", flight / "pf.csv",
                               "--no-trim", "--max-faces", "2000", "--html", page])
    assert rc == 0, err
    assert 'id="aeroshell-flight"' in page.read_text(encoding="utf-8")


def test_aero_csv_reads_with_pandas_and_trims_as_its_parquet_twin(tmp_path, capsys):
    from aeroshell.aero.table import COLUMNS

    for name in ("db.csv", "db.parquet"):
        rc, _, err = _run(capsys, ["aero", *SC, "--alpha=-30:0:2", "--mach", "5,10",
                                   "-o", tmp_path / name])
        assert rc == 0, err
    frame, side = _plain(tmp_path / "db.csv")
    assert list(frame.columns) == list(COLUMNS) and frame.shape == (16 * 2, len(COLUMNS))
    assert all(t == np.float64 for t in frame.dtypes)
    assert np.isfinite(frame.to_numpy()).all()
    assert side["kind"] == "aeroshell-table" and "reference" in side["metadata"]
    twin = pd.read_parquet(tmp_path / "db.parquet")
    np.testing.assert_array_equal(frame.to_numpy(), twin.to_numpy())  # %.17g: exact
    outs = []
    for name in ("db.csv", "db.parquet"):
        rc, out, err = _run(capsys, ["trim", *SC, "--cg", "2,0,0.3", "--mach", "10",
                                     "--table", tmp_path / name, "--json"])
        assert rc == 0, err
        outs.append(json.loads(out))
    assert outs[0] == outs[1]


def test_a_csv_without_its_sidecar_is_one_line(tmp_path, capsys):
    rc, _, err = _run(capsys, ["aero", *SC, "--alpha=-10:0:5", "--mach", "10",
                               "-o", tmp_path / "db.csv"])
    assert rc == 0, err
    (tmp_path / "db.csv.json").unlink()
    rc, out, err = _run(capsys, ["trim", *SC, "--cg", "2,0,0.3", "--mach", "10",
                                 "--table", tmp_path / "db.csv"])
    assert rc == 2 and out == "" and err.count("\n") == 1
    assert "db.csv.json" in err and "missing" in err


def test_heat_csv_database_reads_with_pandas_and_in_a_flight_case(tmp_path, capsys):
    from aeroshell.aero import heating_table as htab
    from aeroshell.trajectory import flight_case as fc

    for name in ("h.csv", "h.parquet"):
        rc, _, err = _run(capsys, ["heat", *SC, "--database", tmp_path / name, "--alpha=-19.3",
                                   "--density-range", "1e-5:1e-3", "--velocity-range",
                                   "2000:5000"])
        assert rc == 0, err
    frame, side = _plain(tmp_path / "h.csv")
    assert list(frame.columns) == list(htab.COLUMNS) and side["kind"] == "aeroshell-heating"
    assert frame["valid"].dtype == bool and frame["peak_face"].dtype == np.int64
    assert np.isfinite(frame.drop(columns=["valid"]).to_numpy(dtype=float)).all()
    case = {"mass": 585.0, "entry": {"altitude": 125e3, "speed": 4000.0, "fpa_deg": -14.5},
            "aero": {"model": "constant", "cd": 1.43, "ld": 0.3, "area": 78.5,
                     "alpha_deg": -19.3}}
    rates = []
    for name in ("h.csv", "h.parquet"):
        g = fc.from_dict({**case, "heating": {"model": "database", "database": name}},
                         base=tmp_path).heating
        rates.append(g.rate(np.array([3e-5, 3e-4]), np.array([3000.0, 4500.0])))
    np.testing.assert_array_equal(rates[0], rates[1])
    assert np.all(np.asarray(rates[0]) > 0)
