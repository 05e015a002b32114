"""`aeroshell study paper-trades --quick` then `aeroshell report`: the paper's figures and
headline table from a real (tiny) optimisation, through the command line."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "aeroshell.cli", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=900)


def test_study_help_lists_the_paper_studies_and_the_scheduler(tmp_path, capsys):
    from aeroshell import cli

    with pytest.raises(SystemExit) as stop:
        cli.main(["study", "--help"])
    assert stop.value.code == 0
    text = capsys.readouterr().out
    for name in ("paper-trades", "ellipsled-scaling", "sensitivity", "fpa-dispersion",
                 "monte-carlo", "--scheduler", "--quick"):
        assert name in text, name
    code = cli.main(["study", "paper-trades", "--executor", "serial", "--scheduler",
                     "tcp://x:1", "-o", str(tmp_path / "x")])
    assert code == 2
    assert capsys.readouterr().err.startswith("aeroshell: error: --scheduler needs")
    assert not (tmp_path / "x").exists()  # nothing written


@pytest.mark.slow
def test_quick_paper_trades_and_its_report(tmp_path):
    out = tmp_path / "pt"
    r = _cli("study", "paper-trades", "--quick", "--executor", "serial", "-o", str(out),
             "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert (summary["n_cases"], summary["computed"], summary["failed"]) == (2, 2, 0)
    rep = _cli("report", str(out), cwd=tmp_path)
    assert rep.returncode == 0, rep.stderr
    page = (out / "report.html").read_text()
    assert "headline results" in page and "37.3 t" in page
    assert (out / "fig08_payload_best.png").is_file() or "no feasible" not in page
    assert (out / "fig10_13_payload_by_decelerator.png").is_file()
    # the wide results table scrolls inside the page instead of running off it
    table = page.index("<table", page.index('<div class="results">'))
    assert page.index("</table>", table) < page.index("</div>", table)
    assert ".results{overflow-x:auto" in page
    # a rerun on the same folder computes nothing
    again = json.loads(_cli("study", "paper-trades", "--quick", "--executor", "serial", "-o",
                            str(out), "--json", cwd=tmp_path).stdout)
    assert (again["computed"], again["skipped"]) == (0, 2)


def test_study_help_text_does_not_import_the_heavy_libraries():
    code = ("import sys; from aeroshell.commands import study; study._epilog(); "
            "print(any(m in sys.modules for m in ('numpy', 'numba', 'pandas', 'trimesh', "
            "'dask')))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "False"


def test_a_builtin_name_is_not_the_folder_of_that_name(tmp_path, monkeypatch, capsys):
    """Rerun from the folder that holds an earlier run named like the study (its default
    output): the name is the built-in study, the folder its store, and the rerun resumes."""
    from aeroshell import cli

    monkeypatch.chdir(tmp_path)
    args = ["study", "table2-packaging", "--executor", "serial", "-o", "table2-packaging",
            "--json"]
    assert cli.main(args) == 0
    first = json.loads(capsys.readouterr().out)
    assert cli.main(args + ["--retry-failed"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["computed"] == 0 and again["skipped"] == first["computed"] > 0
