"""What the commands print, run as a user runs them (a subprocess whose stderr is a pipe, not a
terminal): no progress bar off a terminal, no ``-0`` and no ``1e-18`` noise in the tables, and
``study`` ends with its headline results."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from cli_helpers import packaging_study

ROOT = Path(__file__).resolve().parents[2]
NEG_ZERO = re.compile(r"(?<![\w.])-0(\.0*)?(?![\w.])")
STUDY = packaging_study("text-check", (1.0, 0.8), max_edge=1.5)


def _cli(*argv, cwd):
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "aeroshell.cli", *argv], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=600)


def test_aero_table_has_no_noise_and_no_bar_off_a_terminal(tmp_path):
    # 2001 conditions: above the bar's threshold (2000), but stderr is not a terminal
    r = _cli("aero", "sphere_cone_10m", "--max-edge", "1.5", "--alpha=-45:45:0.045",
             cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    rows = r.stdout.splitlines()
    assert len(rows) == 2002
    assert not re.search(r"e-\d", r.stdout) and not NEG_ZERO.search(r.stdout)
    head = rows[0].split()
    at0 = dict(zip(head, rows[1 + 1000].split(), strict=True))
    # alpha = 0 on an axisymmetric body: no lift, no side force, no moment, printed as 0
    assert at0["alpha_deg"] == "0" and at0["CL"] == at0["CY"] == at0["Cm"] == "0"


def test_fly_prints_no_negative_zero(tmp_path):
    r = _cli("fly", "pathfinder", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    impact = next(line for line in r.stdout.splitlines() if line.strip().startswith("impact"))
    assert not NEG_ZERO.search(r.stdout) and " 0.000 AGL" in impact


def test_study_ends_with_its_headline_results(tmp_path):
    (tmp_path / "s.toml").write_text(STUDY)
    r = _cli("study", "s.toml", "-o", "run", "--executor", "serial", "--workers", "1",
             cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].startswith("study text-check: 2 cases, 0 already done, 2 computed")
    assert lines[1] == "cases: 2 ok, 0 failed of 2 recorded"
    assert any(line.startswith("  packaging_density: ") for line in lines)
    assert lines[-1] == "plots and the full tables: aeroshell report run"
    assert "it/s" not in r.stderr and "%|" not in r.stderr  # no bar off a terminal
