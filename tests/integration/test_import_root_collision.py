"""One import root (issue 19, item 4): aeroshell installs beside the PyPI distributions that
own the top-level names ``trajectory`` (a polyline codec, 0.1.1 wheel) and ``aero`` (0.3.6a,
an sdist) without touching them, and uninstalling aeroshell leaves them working.

A fresh venv; needs the package index (or a pip configured with a local one) and builds
aeroshell from this checkout (non-editable). aeroshell's own dependencies are not installed
again (a full install of them, ~1 GB, took 60 of the test's 90 s): the venv sees this
interpreter's installed distributions through a ``.pth`` file, after its own site-packages
and with aeroshell, the installers and any other ``.pth`` left out, so pip finds them
installed and puts aeroshell alone into the venv (the README's install, which fetches them,
is the fresh-clone CI run's). Slow: run with ``--run-slow``.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sysconfig
import textwrap
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow

# sweep: skip-file  (the bare names below are the PyPI packages', not aeroshell's floors)

#: The other distributions' own API, called to show they work: trajectory's polyline codec
#: encodes two (lat, lon, unix time) points to its docstring's example and decodes them back;
#: aero (a tornado app framework) imports its template loader and names its version.
POINTS = [[38.5, -120.2, 1582482601.0], [40.7, -120.95, 1582482611.0]]
OTHERS = textwrap.dedent("""
    import importlib.metadata as md, json
    import trajectory, aero
    import aero.template, aero.version
    pts = [(38.5, -120.2, 1582482601), (40.7, -120.95, 1582482611)]
    enc = trajectory.encode(pts)
    print(json.dumps({"trajectory_file": trajectory.__file__, "aero_file": aero.__file__,
                      "encoded": enc, "decoded": trajectory.decode(enc),
                      "aero_version": list(aero.version.__version__),
                      "aero_loader": aero.template.AppTemplateLoader.__name__,
                      "versions": [md.version("trajectory"), md.version("aero")]}))
""")


def _run(py, *args, cwd, check=True):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    r = subprocess.run([str(py), *args], capture_output=True, text=True, cwd=cwd, env=env,
                       timeout=1800)
    if check:
        assert r.returncode == 0, f"{args}: {r.stdout[-2000:]}\n{r.stderr[-3000:]}"
    return r


def _others(py, cwd):

    return json.loads(_run(py, "-c", OTHERS, cwd=cwd).stdout.strip().splitlines()[-1])

#: What the venv must not see of this interpreter's site-packages: aeroshell itself (the
#: test installs it), the PyPI names under test, the installers (the venv has its own) and
#: every ``.pth`` (an editable install's finder among them).
_LEFT_OUT = {"aeroshell", "trajectory", "aero", "pip", "setuptools", "wheel", "pkg_resources",
             "_distutils_hack", "__pycache__"}


def _dependencies_seen_by(env_dir: Path, py: Path, links: Path) -> None:
    """Make the venv at ``env_dir`` see this interpreter's installed distributions (but
    :data:`_LEFT_OUT`) through a folder of links to them, on its path after its own."""
    links.mkdir()
    ours = Path(sysconfig.get_paths()["purelib"])
    for entry in ours.iterdir():
        stem = re.split(r"[-.]", entry.name, maxsplit=1)[0].lower()
        if (stem in _LEFT_OUT or entry.name.endswith(".pth")
                or entry.name.startswith("__editable__")):
            continue
        (links / entry.name).symlink_to(entry)
    site = _run(py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])",
                cwd=env_dir).stdout.strip()
    (Path(site) / "zz_suite_dependencies.pth").write_text(f"{links}\n")


def test_aeroshell_installs_and_uninstalls_beside_pypi_trajectory_and_aero(tmp_path):
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True, system_site_packages=False).create(env_dir)
    py = env_dir / ("Scripts" if os.name == "nt" else "bin") / "python"
    _dependencies_seen_by(env_dir, py, tmp_path / "dependencies")
    work = tmp_path / "work"
    work.mkdir()
    _run(py, "-m", "pip", "install", "-q", "trajectory==0.1.1", "aero==0.3.6a", cwd=work)
    before = _others(py, work)
    assert before["encoded"] == "_p~iF~ps|U_ynpijgz~G_ulLnnqC_c`|@"  # trajectory's docstring
    assert before["decoded"] == POINTS
    assert before["aero_version"] == [0, 3, 6] and before["aero_loader"] == "AppTemplateLoader"
    assert before["versions"] == ["0.1.1", "0.3.6a0"]

    _run(py, "-m", "pip", "install", "-q", str(ROOT), cwd=work)
    assert _others(py, work) == before  # untouched: same files, same answers
    assert _run(py, "-m", "pip", "check", cwd=work).returncode == 0

    code = textwrap.dedent("""
        import importlib.util, json
        import aeroshell.trajectory, trajectory
        from aeroshell.trajectory import fly
        print(json.dumps({"ours": aeroshell.trajectory.__file__, "top": trajectory.__file__,
                          "fly": fly.__name__,
                          "floors": [importlib.util.find_spec(n) is None for n in
                                     ("geometry", "sizing", "studies", "viewer")]}))
    """)

    got = json.loads(_run(py, "-c", code, cwd=work).stdout.strip().splitlines()[-1])
    site = Path(before["trajectory_file"]).parents[1]
    assert Path(got["ours"]) == site / "aeroshell" / "trajectory" / "__init__.py"
    assert got["top"] == before["trajectory_file"]  # top-level trajectory is the PyPI one
    assert got["floors"] == [True] * 4  # no other top-level floor name installed

    # a flight, to show the installed floors and their package data are complete
    r = _run(env_dir / "bin" / "aeroshell", "fly", "pathfinder", cwd=work)
    assert "touchdown" in r.stdout.lower() or "landing" in r.stdout.lower(), r.stdout[-1500:]

    # a user's own geometry.py beside the notebook does not break the import
    (work / "geometry.py").write_text("raise RuntimeError('the user module was imported')\n")
    (work / "aero.py").write_text("raise RuntimeError('the user module was imported')\n")
    _run(py, "-c", "from aeroshell.trajectory import fly; from aeroshell.aero import panel",
         cwd=work)
    (work / "geometry.py").unlink()
    (work / "aero.py").unlink()

    _run(py, "-m", "pip", "uninstall", "-y", "-q", "aeroshell", cwd=work)
    assert _others(py, work) == before
    assert not (site / "aeroshell").exists()
