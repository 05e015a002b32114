"""Ctrl-C in the console: the processes this one started are killed (grandchildren too),
resource trackers excepted (they end by themselves once nobody holds their pipe and clean up
after the dead); their "leaked semaphore" warnings are filtered for the console's children."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from aeroshell.commands import _interrupt

pytestmark = pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="Linux /proc")


def _alive(proc: subprocess.Popen) -> bool:
    return proc.poll() is None


def test_kill_workers_kills_children_and_grandchildren_but_not_a_resource_tracker():
    child = subprocess.Popen(["sh", "-c", "sleep 60 & wait"])
    tracker = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)",
                                "resource_tracker"])
    try:
        deadline = time.monotonic() + 10
        while not _interrupt.descendants(child.pid) and time.monotonic() < deadline:
            time.sleep(0.01)
        grandchildren = set(_interrupt.descendants(child.pid))  # the sleep
        assert grandchildren and {child.pid, tracker.pid} <= set(_interrupt.descendants())
        assert _interrupt.kill_workers() >= 1 + len(grandchildren)
        child.wait(timeout=10)
        assert child.returncode == -9
        assert _alive(tracker)
        deadline = time.monotonic() + 10
        while set(_interrupt.descendants()) & grandchildren and time.monotonic() < deadline:
            time.sleep(0.01)  # killed; reaped by init once its parent is gone
        assert not set(_interrupt.descendants()) & grandchildren
    finally:
        for p in (child, tracker):
            if _alive(p):
                p.kill()
            p.wait()


def test_quiet_trackers_adds_its_filter_once_and_keeps_the_users(monkeypatch):
    monkeypatch.setenv("PYTHONWARNINGS", "error::DeprecationWarning")
    _interrupt.quiet_trackers()
    _interrupt.quiet_trackers()
    assert os.environ["PYTHONWARNINGS"] == f"error::DeprecationWarning,{_interrupt.TRACKER_FILTER}"
    out = subprocess.run([sys.executable, "-c",
                          "import warnings; warnings.warn('resource_tracker: There appear to "
                          "be 2 leaked semlock objects'); warnings.warn('other')"],
                         capture_output=True, text=True)
    assert "resource_tracker" not in out.stderr and "other" in out.stderr
