"""Inputs named inside files are inputs: an output that is a file a case names (an atmosphere
table, a heating database), or that a study's case names, is refused before any work, one
line, exit 2, and the file is kept."""

from __future__ import annotations

from pathlib import Path

from aeroshell import cli

ROOT = Path(__file__).resolve().parents[2]
TABLE = "altitude,density,temperature\n0,0.02,210\n10000,0.008,200\n20000,0.003,190\n"


def _case(tmp_path: Path) -> Path:
    text = (ROOT / "aeroshell" / "cases" / "msl.toml").read_text()
    case = tmp_path / "c.toml"
    case.write_text(text.replace('atmosphere = "pathfinder"', 'atmosphere = "atm.csv"'))
    (tmp_path / "atm.csv").write_text(TABLE)
    return case


def _run(argv, capsys):
    capsys.readouterr()
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_fly_does_not_overwrite_the_atmosphere_its_case_names(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    case = _case(tmp_path)
    for out in ("atm.csv", str(tmp_path / "atm.csv"), "./atm.csv"):
        code, _, err = _run(["fly", str(case), "-o", out], capsys)
        assert code == 2 and err.count("\n") == 1
        assert ("is also an input of this command (case " in err
                and "names it in [flight] atmosphere); write to another file" in err), err
        assert (tmp_path / "atm.csv").read_text() == TABLE


def test_the_atmosphere_is_found_beside_the_case_not_in_the_working_folder(tmp_path, capsys,
                                                                           monkeypatch):
    """A relative path in a case is relative to the case file's folder, as the flight reads
    it: run from another folder (which has no atm.csv), the case's own table is protected."""
    sub = tmp_path / "cases"
    sub.mkdir()
    case = _case(sub)
    monkeypatch.chdir(tmp_path)
    code, _, err = _run(["fly", str(case), "-o", str(sub / "atm.csv")], capsys)
    assert code == 2 and "also an input" in err
    code, _, err = _run(["fly", str(case), "--check"], capsys)
    assert code == 0, err


def test_fly_does_not_overwrite_the_heating_database_its_case_names(tmp_path, capsys):
    text = (ROOT / "aeroshell" / "cases" / "msl.toml").read_text()
    text = text.replace('model = "sutton-graves"\nnose_radius = 1.125',
                        'model = "database"\ndatabase = "heat.csv"\nalpha_deg = -14.0')
    assert 'database = "heat.csv"' in text
    case = tmp_path / "c.toml"
    case.write_text(text)
    (tmp_path / "heat.csv").write_text("not a database\n")
    code, _, err = _run(["fly", str(case), "-o", str(tmp_path / "heat.csv")], capsys)
    assert code == 2 and "names it in [flight.heating] database" in err, err
    assert (tmp_path / "heat.csv").read_text() == "not a database\n"


def test_a_study_refuses_a_bad_case_file_it_names_before_any_case(tmp_path, capsys,
                                                                  monkeypatch):
    monkeypatch.chdir(tmp_path)
    bad = (ROOT / "aeroshell" / "cases" / "msl.toml").read_text().replace(
        "[optimisation]", "[optimization]")
    (tmp_path / "bad.toml").write_text(bad)
    (tmp_path / "s.toml").write_text('name = "s"\nevaluate = "size"\n[fixed]\n'
                                     'case = "bad.toml"\npopulation = 4\ngenerations = 1\n')
    code, _, err = _run(["study", "s.toml", "-o", "out"], capsys)
    assert code == 2 and err.count("\n") == 1
    assert err.startswith("aeroshell: error: study 's.toml': case 'bad.toml': [optimization]: "
                          "unknown table; did you mean [optimisation]?")
    assert not (tmp_path / "out").exists() and not (tmp_path / "runs").exists()
    code, out, err = _run(["study", "s.toml", "--check"], capsys)
    assert code == 2
    (tmp_path / "bad.toml").write_text(bad.replace("[optimization]", "[optimisation]"))
    code, out, err = _run(["study", "s.toml", "--check"], capsys)
    assert code == 0 and "valid" in out, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml", "s.toml"]


def test_size_does_not_overwrite_a_named_input_inside_its_output_folder(tmp_path, capsys,
                                                                       monkeypatch):
    """``size -o out`` writes ledger.csv into out/ (an existing folder keeps its other files):
    a case whose atmosphere is out/ledger.csv is refused before any work."""
    monkeypatch.chdir(tmp_path)
    text = (ROOT / "aeroshell" / "cases" / "msl.toml").read_text()
    (tmp_path / "c.toml").write_text(
        text.replace('atmosphere = "pathfinder"', 'atmosphere = "out/ledger.csv"'))
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "ledger.csv").write_text(TABLE)
    code, _, err = _run(["size", "c.toml", "-o", "out"], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "would replace" in err and "names it in [flight] atmosphere" in err, err
    assert (tmp_path / "out" / "ledger.csv").read_text() == TABLE
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["ledger.csv"]
