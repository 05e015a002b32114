"""A pytest plugin for ``bench_suite.py``: each test's own time (set-up, call and teardown,
wall-clock) and whether it started a process, one JSON line per test into
``$AEROSHELL_SUITE_PROBE`` (a folder; one file per pytest process).

"Started a process" is any ``fork`` or ``exec`` this process made while the test ran:
``subprocess`` (commands, pip, Chromium), ``multiprocessing`` and loky (worker pools) and
Dask's nanny all end in ``_posixsubprocess.fork_exec`` (``subprocess`` holds it as
``_fork_exec``), ``os.posix_spawn`` or ``os.fork``, which the plugin wraps. A session fixture
that starts a process counts in the test whose set-up made it. Loaded by ``bench_suite.py``
with ``-p _suite_probe`` (benchmarks/ on ``PYTHONPATH``); the suite itself never loads it.
"""

from __future__ import annotations

import _posixsubprocess
import json
import os
import subprocess
import time

import pytest

_state = {"spawned": False}


def _wrap(fn):
    def spawning(*args, **kwargs):
        _state["spawned"] = True
        return fn(*args, **kwargs)

    spawning.__wrapped__ = fn
    return spawning


def pytest_configure(config):
    folder = os.environ.get("AEROSHELL_SUITE_PROBE")
    if not folder or getattr(config, "_suite_probe", None):
        return
    _posixsubprocess.fork_exec = _wrap(_posixsubprocess.fork_exec)
    subprocess._fork_exec = _wrap(subprocess._fork_exec)
    os.fork = _wrap(os.fork)
    if hasattr(os, "posix_spawn"):
        os.posix_spawn = _wrap(os.posix_spawn)
    worker = os.environ.get("PYTEST_XDIST_WORKER", "main")
    config._suite_probe = open(os.path.join(folder, f"{worker}.jsonl"), "a")  # noqa: SIM115


def pytest_unconfigure(config):
    fh = getattr(config, "_suite_probe", None)
    if fh is not None:
        fh.close()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    fh = getattr(item.config, "_suite_probe", None)
    _state["spawned"] = False
    t0 = time.time()
    yield
    if fh is not None:
        fh.write(json.dumps({"test": item.nodeid, "start": t0, "seconds": time.time() - t0,
                             "spawned": _state["spawned"]}) + "\n")
        fh.flush()
