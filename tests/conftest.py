"""Shared test set-up: strict mesh checks on, a numba cache, no stray warnings."""

from __future__ import annotations

import os
import warnings

import pytest
from hypothesis import settings

# CI runs the property tests on a fixed set of examples (reproducible landings); local runs
# explore new examples each time and keep failures in .hypothesis/.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(_ROOT, ".numba_cache"))
os.environ.setdefault("MPLBACKEND", "Agg")
warnings.filterwarnings("ignore", message=".*zmq.eventloop.*")


@pytest.fixture(autouse=True, scope="session")
def _strict_meshes():
    """Every mesh built during the tests passes the expensive validity checks."""
    import geometry.mesh as gmesh

    old = gmesh.STRICT
    gmesh.STRICT = True
    yield
    gmesh.STRICT = old
