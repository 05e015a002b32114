"""Shared test set-up: strict mesh checks on, a numba cache, no stray warnings, and the
``slow`` marker.

Tests marked ``@pytest.mark.slow`` (end-to-end runs of many seconds: the whole demo, a
headless browser, compiling the kernels afresh) are skipped by a plain ``python -m pytest``
and run with ``--run-slow`` (or ``AEROSHELL_RUN_SLOW=1``); ``.ci/run`` runs them.
"""

from __future__ import annotations

import os
import signal
import sys
import warnings

import pytest
from hypothesis import settings

import aeroshell  # noqa: F401 - pins the arithmetic before anything imports numpy

# CI runs the property tests on a fixed set of examples (reproducible landings); local runs
# explore new examples each time and keep failures in .hypothesis/.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(_ROOT, ".numba_cache"))
os.environ.setdefault("MPLBACKEND", "Agg")
warnings.filterwarnings("ignore", message=".*zmq.eventloop.*")

# A suite started as a background job of a non-interactive shell (``pytest ... &`` in a
# script) inherits SIGINT ignored, and so would every command the Ctrl-C tests start (an
# ignored signal stays ignored across exec, so the command rightly ignores it too): the tests
# play a user at a terminal, so this process takes SIGINT back, and its children start with
# the default.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


def pytest_addoption(parser):
    parser.addoption("--run-slow", action="store_true", default=False,
                     help="also run the tests marked slow (end-to-end; .ci/run does)")


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: end-to-end test of many seconds (--run-slow)")
    _write_bytecode()
    # pytest's rewritten test modules cached too: under PYTHONDONTWRITEBYTECODE=1 pytest reads
    # its cache (__pycache__/*-pytest-*.pyc) but never writes it, so every run (and every
    # xdist process) parsed and rewrote the asserts of all ~240 test modules again, ~4 s of
    # the collection. This process only: the commands the tests start keep the setting.
    sys.dont_write_bytecode = False


def _write_bytecode() -> None:
    """The sources' bytecode written once into their ``__pycache__`` (git-ignored) before the
    tests start their ~400 child processes (commands, examples, workers).

    With ``PYTHONDONTWRITEBYTECODE=1`` (this environment's setting) Python reads a ``.pyc``
    but never writes one, so every child compiled the sources it imports afresh, 0.1-0.3 s
    each (an installed aeroshell has its ``.pyc`` from pip). ``compileall`` writes them
    explicitly (0.6 s, then nothing while the sources are unchanged); Python checks each
    against its source's time stamp and size, so an edited source is compiled again."""
    import compileall

    for name in ("aeroshell", "checks", "geometry", "aero", "trajectory", "sizing",
                 "studies", "viewer", "tests", "benchmarks", "docs"):
        folder = os.path.join(_ROOT, name)
        if os.path.isdir(folder):
            compileall.compile_dir(folder, quiet=1)


def pytest_collection_modifyitems(config, items):
    if config.getoption("--run-slow") or os.environ.get("AEROSHELL_RUN_SLOW", "") not in ("",
                                                                                          "0"):
        return
    skip = pytest.mark.skip(reason="slow end-to-end test: run with --run-slow (.ci/run does)")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(autouse=True, scope="session")
def _strict_meshes():
    """Every mesh built during the tests passes the expensive validity checks."""
    import aeroshell.geometry.mesh as gmesh

    old = gmesh.STRICT
    gmesh.STRICT = True
    yield
    gmesh.STRICT = old


@pytest.fixture(scope="session")
def regen():
    """``docs/regenerate_studies.py`` as a module (the docs' generated blocks and the study
    regeneration pipeline)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "docs" / "regenerate_studies.py"
    spec = importlib.util.spec_from_file_location("regenerate_studies", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod
