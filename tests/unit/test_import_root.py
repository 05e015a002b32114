"""One import root (issue 19): in a source checkout (only the repository root on
``sys.path``) the floors import as ``aeroshell.<floor>`` from their top-level folders, each
module under one name only: the bare top-level names refuse to import, and no other folder
of the repository is reachable through ``aeroshell``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FLOORS = ("checks", "geometry", "aero", "trajectory", "sizing", "studies", "viewer")

_PROBE = r"""
import importlib, json, sys
# the cwd (a user's own modules) first, then the checkout's root, then the interpreter's own
sys.path[:] = ["", sys.argv[1]] + [p for p in sys.path if "site-packages" in p or "lib/py" in p]
out = {}
for name in sys.argv[2:]:
    try:
        m = importlib.import_module(name)
        out[name] = getattr(m, "__file__", None) or "namespace"
    except ImportError as exc:
        out[name] = "ImportError: " + str(exc)
print(json.dumps(out))
"""


def _probe(*names, cwd):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = subprocess.run([sys.executable, "-c", _PROBE, str(ROOT), *names], capture_output=True,
                       text=True, env=env, cwd=cwd, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_the_floors_import_from_their_folders_under_aeroshell(tmp_path):
    names = [f"aeroshell.{f}" for f in FLOORS] + ["aeroshell.trajectory.flight_case"]
    got = _probe(*names, cwd=tmp_path)
    for f in FLOORS:
        assert got[f"aeroshell.{f}"] == str(ROOT / f / "__init__.py")
    assert got["aeroshell.trajectory.flight_case"] == str(ROOT / "trajectory" / "flight_case.py")


def test_no_module_imports_under_a_second_name(tmp_path):
    # the bare floor names resolve to the repository's folders (the root is on sys.path)
    # and refuse; nothing else of the root is a subpackage of aeroshell
    names = [*FLOORS, "geometry.shapes"]  # sweep: skip
    got = _probe(*names, "aeroshell.aeroshell", "aeroshell.tests", "aeroshell.docs",
                 "aeroshell.meshes", cwd=tmp_path)
    for name, where in got.items():
        assert where.startswith("ImportError"), (name, where)
    for f in FLOORS:
        assert f"aeroshell.{f}" in got[f], got[f]  # the message names the one import path


def test_a_users_geometry_module_does_not_shadow_a_floor(tmp_path):
    (tmp_path / "geometry.py").write_text("RAISE = 1 / 0\n")
    (tmp_path / "trajectory.py").write_text("RAISE = 1 / 0\n")
    got = _probe("aeroshell.trajectory.fly", "aeroshell.geometry.shapes", cwd=tmp_path)
    assert got["aeroshell.trajectory.fly"] == str(ROOT / "trajectory" / "fly.py")
    assert got["aeroshell.geometry.shapes"] == str(ROOT / "geometry" / "shapes.py")
