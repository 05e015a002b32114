"""``python -m aeroshell.precompile``: its groups dealt over processes, and its bad input."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from aeroshell import precompile as pc

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.mark.parametrize("groups", [list(pc.GROUPS), ["guided", "flight"],
                                    ["crew", "guided", "flight", "surface"]])
@pytest.mark.parametrize("n", [1, 2, 3, 8])
def test_a_group_runs_after_its_prerequisite_in_its_process(groups, n):
    jobs = pc._jobs(groups, n)
    assert 1 <= len(jobs) <= n
    assert sorted(g for j in jobs for g in j) == sorted(groups)  # each group once
    for job in jobs:
        for g in job:
            before = pc._AFTER.get(g)
            if before in groups:
                assert before in job and job.index(before) < job.index(g)


def test_two_processes_balance_the_compile_seconds():
    jobs = pc._jobs(list(pc.GROUPS), 2)
    cost = [sum(pc._COST[g] for g in j) for j in jobs]
    # the flight chain alone is the longest; everything else goes to the other process
    assert jobs[0] == ["flight", "guided"]
    assert max(cost) == pc._COST["flight"] + pc._COST["guided"]


@pytest.mark.parametrize("argv, what", [(["bogus"], "GROUP must be one of"),
                                        (["--jobs", "0"], "--jobs must be 1..64")])
def test_bad_input_is_one_line_and_exit_2(argv, what):
    env = {**os.environ, "PYTHONPATH": ROOT + os.pathsep + os.environ.get("PYTHONPATH", "")}
    r = subprocess.run([sys.executable, "-m", "aeroshell.precompile", *argv],
                       capture_output=True, text=True, env=env, cwd=ROOT, timeout=120)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and what in lines[0] and "Traceback" not in r.stderr


def test_the_child_compiles_this_aeroshell_not_one_in_the_working_folder(tmp_path, monkeypatch):
    """numba keys its cache by the source path: a child that imported another copy (``-m``
    puts the working folder first, e.g. a checkout beside an installed aeroshell) would
    compile kernels the parent never loads."""
    fake = tmp_path / "aeroshell"
    fake.mkdir()
    (fake / "__init__.py").write_text("")
    (fake / "precompile.py").write_text("import sys; print('the other copy'); sys.exit(7)\n")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("NUMBA_CACHE_DIR", "relative_cache")
    import subprocess as sp

    p = pc._spawn(["bogus"], stdout=sp.PIPE, stderr=sp.PIPE, text=True)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 2 and "GROUP must be one of" in err, (out, err)
    assert "the other copy" not in out
