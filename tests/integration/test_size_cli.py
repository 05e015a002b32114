"""``aeroshell size`` end to end on a small GA."""

from __future__ import annotations

import json

import pytest

from aeroshell import cli


def test_size_msl_json_and_outputs(tmp_path, capsys):
    out = tmp_path / "run"
    rc = cli.main(["size", "msl", "--generations", "2", "--population", "6", "--json",
                   "-o", str(out)])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["feasible"]
    m = d["masses"]
    assert {"backshell", "heatshield_tps", "heatshield_structure", "payload"} <= set(m)
    assert d["payload"] == pytest.approx(m["payload"])
    rows = [m[f"row_{k}"] for k in ("heatshield", "backshell", "propulsion",
                                    "descent_propellant", "payload", "other")]
    assert sum(rows) == pytest.approx(2616.0)
    assert set(d["design"]) == {f"bank_deg_mach_{x:g}" for x in (2, 4, 6, 10, 15, 20, 25, 30)}
    names = {c["name"] for c in d["constraints"]}
    assert {"peak_heat_rate", "skip_altitude", "thrust_to_weight", "terminal_descent"} <= names
    assert d["k_factors"]["source"].startswith("blunt")
    for f in ("trajectory.parquet", "ledger.csv", "breakdown.csv", "convergence.csv",
              "convergence.png"):
        assert (out / f).is_file()


def test_size_errors(tmp_path, capsys):
    assert cli.main(["size", "nope"]) == 2
    assert "unknown case" in capsys.readouterr().err
    f = tmp_path / "x.txt"
    f.write_text("")
    assert cli.main(["size", "msl", "-o", str(f)]) == 2
    assert "not a folder" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text((__import__("aeroshell.trajectory.flight_case", fromlist=["x"]).CASES_DIR
                    / "msl.toml").read_text() + "\n[extra]\n")
    text = bad.read_text().replace("n_engines = 1", "n_engines = 1\nbogus = 1")
    bad.write_text(text)
    assert cli.main(["size", str(bad)]) == 2
    assert "bogus" in capsys.readouterr().err


def _size_changed_msl(tmp_path, capsys, *changes):
    """``aeroshell size --json`` on the MSL case with text replacements, a tiny GA: the JSON."""
    from aeroshell.trajectory import flight_case

    text = (flight_case.CASES_DIR / "msl.toml").read_text()
    for old, new in changes:
        assert old in text
        text = text.replace(old, new)
    f = tmp_path / "changed.toml"
    f.write_text(text)
    rc = cli.main(["size", str(f), "--generations", "2", "--population", "6", "--json"])
    return rc, json.loads(capsys.readouterr().out)


def test_infeasible_case_names_the_binding_constraint(tmp_path, capsys):
    rc, d = _size_changed_msl(tmp_path, capsys, (
        "crew = false", "crew = false\n\n[[sizing.constraints]]\n"
        'name = "max_heat_load"\ncolumn = "heat_load"\nstatistic = "max"\nlimit = 1.0e3\n'))
    assert rc == 1 and not d["feasible"] and d["payload"] is None
    assert d["binding"] == "max_heat_load"


def test_a_design_that_lands_no_payload_is_not_feasible(tmp_path, capsys):
    """A 100 % dry margin (inside its documented range) on MSL's eight engines at T/W 3 (the
    labelled alternative) leaves nothing to land: every flight constraint is met, but a
    negative payload is no solution, and the payload is named."""
    rc, d = _size_changed_msl(tmp_path, capsys, ("crew = false", "crew = false\ndry_margin = 1.0"),
                              ("n_engines = 1", "n_engines = 8"),
                              ('engine_sizing = "flown"', 'engine_sizing = "tw_limit"'))
    assert rc == 1 and not d["feasible"] and d["payload"] is None
    assert d["binding"] == "payload"


def test_size_text_explains_its_constraints_and_convergence(capsys):
    """The text output says what each constraint measures (the T/W basis among them), shows
    the touchdown as a pass/fail check rather than a zero margin, and says whether the GA
    was still climbing; its T/W equals the JSON's, which is on fly's basis (entry weight)."""
    from aeroshell.sizing import constraints as cs

    argv = ["size", "msl", "--generations", "2", "--population", "6"]
    assert cli.main(argv) == 0
    text = capsys.readouterr().out
    assert "terminal_descent             reached: a soft touchdown" in text
    assert "margin           0" not in text
    flat = " ".join(text.split())
    for name in ("peak_heat_rate", "skip_altitude", "thrust_to_weight", "terminal_descent"):
        assert " ".join(cs.meaning(name).split()) in flat, name
    assert "over the ENTRY weight in Mars gravity" in flat
    assert "GA: best payload" in text and ("still climbing" in text or "settled" in text)
    assert cli.main([*argv, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    tw = next(c for c in d["constraints"] if c["name"] == "thrust_to_weight")
    thrust = d["sizing_inputs"]["thrust"]
    assert tw["value"] == pytest.approx(thrust / (d["entry_mass"] * 3.711), rel=1e-12)
