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
