"""Start-up: ``aeroshell --help`` and ``aeroshell COMMAND --help`` import none of the heavy
libraries, and the ``--help`` defaults mirror the library's values."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from aeroshell import cli

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HEAVY = ("numpy", "trimesh", "numba", "pandas", "meshcat", "scipy", "shapely", "matplotlib",
         "aeroshell.viewer", "aeroshell.aero", "aeroshell.geometry.mesh")


def _under(module: str, names) -> bool:
    """``module`` is one of ``names`` or a submodule of one."""
    return any(module == n or module.startswith(n + ".") for n in names)

_SNIPPET = r"""
import json, sys
from aeroshell import cli
try:
    cli.main(sys.argv[1:] + ["--help"])
except SystemExit:
    pass
print(json.dumps(sorted(m for m in sys.modules)), file=sys.stderr)
"""


def _modules_after_help(args):
    env = dict(os.environ)
    env["PYTHONPATH"] = ROOT + os.pathsep + env.get("PYTHONPATH", "")
    r = subprocess.run([sys.executable, "-c", _SNIPPET, *args], capture_output=True,
                       text=True, env=env, cwd=ROOT, timeout=120)
    assert "usage: aeroshell" in r.stdout
    return set(json.loads(r.stderr.strip().splitlines()[-1]))


@pytest.mark.parametrize("command", [None, *cli.COMMANDS])
def test_help_imports_no_heavy_library(command):
    loaded = _modules_after_help([] if command is None else [command])
    heavy = sorted(m for m in loaded if _under(m, HEAVY))
    assert heavy == [], f"aeroshell {command or ''} --help imported {heavy}"


def test_help_defaults_mirror_the_library():
    from aeroshell.aero import database, flow
    from aeroshell.geometry import shapes
    from aeroshell.viewer import drawing, server

    from aeroshell import cases
    from aeroshell.commands import _defaults as d

    assert d.MODELS == flow.MODELS
    assert (d.GAS_GAMMA, d.GAS_NAME) == (flow.Gas().gamma, flow.Gas().name)
    assert (d.WALL_TEMPERATURE, d.FREESTREAM_TEMPERATURE, d.ACCOMMODATION, d.KN_PER_DECADE) == (
        database.WALL_TEMPERATURE, database.FREESTREAM_TEMPERATURE, database.ACCOMMODATION,
        database.KN_PER_DECADE)
    from aeroshell.aero import low_mach

    assert d.LOW_MACH_SOURCES == tuple(low_mach.SOURCES)
    assert (d.LOW_MACH_LO, d.LOW_MACH_HI) == (low_mach.MACH_LO, low_mach.MACH_HI)
    assert d.PATHFINDER_BACKSHELL_HALF_ANGLE_DEG == shapes.PATHFINDER_BACKSHELL_HALF_ANGLE_DEG
    assert d.PATHFINDER_BACKSHELL_TOP_RATIO == shapes.PATHFINDER_BACKSHELL_TOP_RATIO
    assert d.IAD_ATTACH_ANGLE_DEG == shapes.IAD_ATTACH_ANGLE_DEG
    assert d.IAD_RIM_ANGLE_DEG == shapes.IAD_RIM_ANGLE_DEG
    assert d.IAD_TORUS_MINOR_RATIO == shapes.IAD_TORUS_MINOR_RATIO
    assert d.VIEWER_MAX_FACES == drawing.DEFAULT_MAX_FACES
    assert d.VIEWER_PORT == server.DEFAULT_PORT
    assert d.case_names() == cases.names()


def test_a_non_viewer_command_does_not_import_the_viewer():
    code = r"""
import io, json, sys, contextlib
from aeroshell import cli
with contextlib.redirect_stdout(io.StringIO()):
    rc = cli.main(["areas", "sphere_cone_10m", "--max-edge", "1.0", "--json"])
print(json.dumps([rc, sorted(m for m in sys.modules)]), file=sys.stderr)
"""
    env = dict(os.environ)
    env["PYTHONPATH"] = ROOT + os.pathsep + env.get("PYTHONPATH", "")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                       cwd=ROOT, timeout=300)
    rc, loaded = json.loads(r.stderr.strip().splitlines()[-1])
    assert rc == 0
    assert "aeroshell.geometry.mesh" in loaded  # it did the work
    viewer = sorted(m for m in loaded if _under(m, ("aeroshell.viewer", "meshcat")))
    assert viewer == []


_RUN = r"""
import contextlib, io, json, sys
from aeroshell import cli
with contextlib.redirect_stdout(io.StringIO()):
    rc = cli.main(sys.argv[1:])
print(json.dumps([rc, sorted(m for m in sys.modules)]), file=sys.stderr)
"""

#: What a command that does not build, load, draw or show a mesh must not import (trimesh
#: and its scipy.spatial, shapely, rtree and networkx; the plotting and viewer libraries).
MESHLESS = ("trimesh", "shapely", "rtree", "networkx", "matplotlib", "meshcat", "aeroshell.viewer",
            "scipy.interpolate")


def _modules_after(argv, cwd=ROOT):
    env = dict(os.environ)
    env["PYTHONPATH"] = ROOT + os.pathsep + env.get("PYTHONPATH", "")
    r = subprocess.run([sys.executable, "-c", _RUN, *argv], capture_output=True, text=True,
                       env=env, cwd=cwd, timeout=600)
    rc, loaded = json.loads(r.stderr.strip().splitlines()[-1])
    assert rc == 0, r.stderr[-2000:]
    return set(loaded)


def test_the_mesh_heating_model_flies_without_pandas():
    """``fly human`` builds its vehicle's mesh for the ``"mesh"`` heating model (trimesh: it
    needs it) and its heating grid without the heating database's pandas frame."""
    loaded = _modules_after(["fly", "human"])
    assert "trimesh" in loaded and "aeroshell.aero.heating_kernels" in loaded  # it built it
    assert "pandas" not in loaded


@pytest.mark.parametrize("argv", [["fly", "pathfinder"], ["fly", "msl"],
                                  ["size", "msl", "--population", "4", "--generations", "1"]])
def test_flying_and_sizing_import_no_mesh_library(argv):
    loaded = _modules_after(argv)
    heavy = sorted(m for m in loaded if _under(m, MESHLESS))
    assert heavy == [], f"aeroshell {' '.join(argv)} imported {heavy}"
    # pymoo's duplicate elimination runs on numpy distances (sizing.optimise._duplicates)
    assert "scipy.spatial" not in loaded
    assert "aeroshell.trajectory.eom" in loaded  # it did fly


#: What a command that only prints must not import (``aeroshell COMMAND`` without ``-o``;
#: scipy.linalg: numba starts without it, aeroshell.checks.numba_blas).
PRINT_ONLY = ("trimesh", "pandas", "pyarrow", "scipy.spatial", "scipy.linalg")


@pytest.mark.parametrize("argv", [
    ["fly", "pathfinder"],  # the Pathfinder drag table as arrays, the history as columns
    ["aero", "sphere_cone_10m", "--max-edge", "1.0", "--alpha", "0:20:10"],  # ArrayMesh
    ["aero", "ellipsled_10x30", "--max-edge", "2.0", "--alpha", "0,10", "--json"],
    # the GA's convergence as rows, the optimum's history as columns, the breakdown's text
    # without pandas (aeroshell.commands.size.text_table)
    ["size", "msl", "--population", "4", "--generations", "2"],
    ["size", "msl", "--population", "4", "--generations", "2", "--json"],
])
def test_a_printing_command_imports_no_table_or_mesh_library(argv):
    loaded = _modules_after(argv)
    heavy = [n for n in PRINT_ONLY if n in loaded]
    assert heavy == [], f"aeroshell {' '.join(argv)} imported {heavy}"
    assert "numba" in loaded  # it did the work


@pytest.mark.parametrize("argv", [
    ["fly", "pathfinder", "-o", "{}/run.csv"],
    ["aero", "sphere_cone_10m", "--max-edge", "1.0", "--alpha", "0", "-o", "{}/db.csv"],
    ["size", "msl", "--population", "4", "--generations", "1", "-o", "{}/sized"],
])
def test_a_command_that_writes_a_table_imports_pandas(tmp_path, argv):
    """The same commands with ``-o`` write through pandas: the test above sees imports."""
    loaded = _modules_after([a.format(tmp_path) for a in argv])
    assert "pandas" in loaded
    assert "trimesh" not in loaded
    assert any(p.suffix == ".csv" for p in tmp_path.rglob("*"))


def test_the_console_collects_less_often_and_main_leaves_its_caller_alone():
    """The console process raises the first-generation threshold (fewer cycle collections
    over the ~120 000 objects the libraries make while they import); ``main(argv)`` called
    from Python leaves the caller's garbage-collection settings as they were."""
    snippet = ("import gc, sys\n"
               "from aeroshell import cli\n"
               "before = gc.get_threshold()\n"
               "try:\n    cli.main(['--version'])\nexcept SystemExit:\n    pass\n"
               "after_main = gc.get_threshold()\n"
               "cli._collect_less()\n"
               "print(before == after_main, before[1:] == gc.get_threshold()[1:],"
               " gc.get_threshold()[0])\n")
    out = subprocess.run([sys.executable, "-c", snippet], capture_output=True, text=True,
                         cwd=ROOT, check=True).stdout.splitlines()[-1].split()
    assert out == ["True", "True", str(cli.GC_THRESHOLD)]  # (the first line: --version)
    assert cli.GC_THRESHOLD > 700  # CPython's default: the console collects less often
