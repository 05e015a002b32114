"""Ctrl-C and SIGKILL with worker processes (``--workers 2``): exit 130, one line, no
traceback, no worker or resource tracker left (docs/robustness.md, "Ctrl-C and SIGKILL with
workers"; the full sweep is docs/robustness_edges.py).

Each command runs in a session of its own, so every process it starts, orphaned or not, is
found afterwards by its session id. The Ctrl-C goes to the whole process group, as a
terminal's does.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from aeroshell.commands import _interrupt

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(not os.path.isdir("/proc/self"),
                                reason="counts processes with Linux /proc")

#: A tiny GA on two workers: the pool starts, a few generations run.
SIZE = ["size", "msl", "--workers", "2", "--population", "4", "--generations", "3",
        "--no-progress", "-o", "out"]

#: Four small GA cases on two workers (the quick settings of paper-trades).
STUDY = """\
name = "edges-test"
evaluate = "size"
seed = 18

[fixed]
vehicle = "sphere_cone_10m"
entry_velocity_kms = 4.0
decelerator = "iad30"
population = 4
generations = 2

[factors]
entry_mass_t = [20, 30, 40, 50]
"""

#: Seconds a process may take to end once its parent is gone (the workers look every 0.2 s)
#: or once the command has exited (the resource tracker's end).
GONE_WITHIN = 5.0


def _session(sid: int) -> list[int]:
    return _interrupt.session_processes(sid)


def _cmdline(pid: int) -> str:
    try:
        return (Path("/proc") / str(pid) / "cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def _workers(sid: int) -> list[int]:
    return [p for p in _session(sid) if p != sid and "popen_loky" in _cmdline(p)]


def _wait_empty(sid: int, within: float) -> list[int]:
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        left = _session(sid)
        if not left:
            return []
        time.sleep(0.05)
    return [f"{p}: {_cmdline(p)[:80]}" for p in _session(sid)]


class _Run:
    """A command in a session and a folder of its own, stdout and stderr in files."""

    def __init__(self, tmp_path: Path, args: list[str]) -> None:
        self.cwd = tmp_path / "run"
        self.cwd.mkdir()
        (self.cwd / "study.toml").write_text(STUDY)
        self.out, self.err = tmp_path / "stdout", tmp_path / "stderr"
        # unbuffered: the result is on stdout at the moment it is printed (the teardown starts)
        env = {**os.environ, "PYTHONUNBUFFERED": "1", "PYTHONPATH": os.pathsep.join(
            p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p)}
        with open(self.out, "wb") as o, open(self.err, "wb") as e:
            self.proc = subprocess.Popen([sys.executable, "-m", "aeroshell.cli", *args],
                                         cwd=self.cwd, env=env, stdout=o, stderr=e,
                                         stdin=subprocess.DEVNULL, start_new_session=True)
        self.sid = self.proc.pid

    def wait_for(self, condition, timeout: float = 120.0) -> None:
        deadline = time.monotonic() + timeout
        while not condition():
            assert self.proc.poll() is None, f"ended first: {self.err.read_text()[-800:]}"
            assert time.monotonic() < deadline, "timed out waiting"
            time.sleep(0.001)

    def ctrl_c(self) -> None:
        os.killpg(self.sid, signal.SIGINT)

    def finish(self) -> tuple[int, str]:
        try:
            rc = self.proc.wait(timeout=60)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
                self.proc.wait()
        return rc, self.err.read_text(errors="replace")

    def cleanup(self) -> None:
        for pid in _session(self.sid):
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass


def _assert_interrupted(rc: int, err: str) -> None:
    assert rc == 130, err[-1500:]
    assert "Traceback" not in err, err[-3000:]
    lines = [ln.strip() for ln in err.replace("\r", "\n").splitlines() if ln.strip()]
    assert lines and lines[-1] == "aeroshell: interrupted", err[-800:]
    assert sum(ln == "aeroshell: interrupted" for ln in lines) == 1, err[-800:]


def test_ctrl_c_while_the_workers_compute_leaves_no_process_and_no_file(tmp_path):
    run = _Run(tmp_path, SIZE)
    try:
        run.wait_for(lambda: len(_workers(run.sid)) == 2)
        time.sleep(0.5)  # the generations are running
        run.ctrl_c()
        rc, err = run.finish()
        _assert_interrupted(rc, err)
        assert _wait_empty(run.sid, GONE_WITHIN) == []
        assert sorted(p.name for p in run.cwd.iterdir()) == ["study.toml"]
        shm = Path("/dev/shm")  # joblib's memmapping folders, loky's semaphores: named by pid
        if shm.is_dir():
            assert [n.name for n in shm.iterdir()
                    if f"_{run.sid}_" in n.name or f"-{run.sid}-" in n.name] == []
    finally:
        run.cleanup()


def test_ctrl_c_in_the_teardown_after_the_result_is_still_an_interrupt(tmp_path):
    """The result is printed and the pool is being closed (its workers are ending): the Ctrl-C
    is not a KeyboardInterrupt traceback from loky's exit handler with exit 0 (issue 18, row
    10), and the output folder committed before stays whole."""
    run = _Run(tmp_path, SIZE)
    try:
        run.wait_for(lambda: run.out.stat().st_size > 0)
        run.wait_for(lambda: len(_workers(run.sid)) < 2)
        run.ctrl_c()
        rc, err = run.finish()
        _assert_interrupted(rc, err)
        assert _wait_empty(run.sid, GONE_WITHIN) == []
        assert "size msl:" in run.out.read_text()
        assert {p.name for p in (run.cwd / "out").iterdir()} == {
            "trajectory.parquet", "ledger.csv", "breakdown.csv", "convergence.csv",
            "convergence.png"}
    finally:
        run.cleanup()


def test_sigkill_of_a_study_takes_its_workers_down(tmp_path):
    """Issue 18, row 11: the loky workers of a killed study lived on >= 60 s."""
    run = _Run(tmp_path, ["study", "study.toml", "--workers", "2", "-o", "out"])
    try:
        run.wait_for(lambda: len(_workers(run.sid)) == 2)
        time.sleep(0.5)  # the workers have their cases
        run.proc.kill()
        run.proc.wait()
        assert _wait_empty(run.sid, GONE_WITHIN) == []
    finally:
        run.cleanup()


@pytest.mark.slow
@pytest.mark.parametrize("executor", ["joblib", "dask"])
def test_ctrl_c_of_a_study_mid_run_and_in_its_teardown(tmp_path, executor):
    for phase in ("mid-run", "teardown"):
        base = tmp_path / phase
        base.mkdir()
        run = _Run(base, ["study", "study.toml", "--workers", "2", "--executor", executor,
                          "-o", "out"])
        try:
            if phase == "mid-run":
                store = run.cwd / "out" / "results.sqlite"
                run.wait_for(store.exists)
                time.sleep(1.0)
            else:
                out = run.out
                run.wait_for(lambda: out.stat().st_size > 0)  # noqa: B023 - used at once
            run.ctrl_c()
            rc, err = run.finish()
            if phase == "teardown" and rc == 0:  # Dask's teardown is over before the print
                assert "Traceback" not in err
            else:
                _assert_interrupted(rc, err)
            assert _wait_empty(run.sid, GONE_WITHIN) == []
        finally:
            run.cleanup()
