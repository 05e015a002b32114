"""The example notebooks (examples/*.ipynb) run top to bottom in a fresh Jupyter kernel and
print physics: the sphere-cone's Newtonian axial force against its closed form, Mars
Pathfinder's measured peak deceleration, a positive MSL payload whose ledger adds up to the
entry mass, Table 2's ellipsled packaging density. Each runs in a temporary copy with the
worktree first on the kernel's ``PYTHONPATH``; none may import pyplot or change the backend
(the library's Figures are shown through IPython's display formatter)."""

from __future__ import annotations

import json
import math
import os
import re
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
NOTEBOOKS = ("01_vehicle_and_aero_database.ipynb", "02_fly_pathfinder.ipynb",
             "03_size_msl.ipynb", "04_small_study.ipynb")
#: Appended to each notebook run: what the session's matplotlib looks like at its end.
_PROBE = ("import json, sys, matplotlib\n"
          "print('PROBE ' + json.dumps({'pyplot': 'matplotlib.pyplot' in sys.modules,"
          " 'backend': matplotlib.get_backend()}))")

#: What a notebook must not do to its session's matplotlib.
_SWITCH = re.compile(r"matplotlib\.use\(|import pyplot|matplotlib\.pyplot|%matplotlib|"
                     r"switch_backend|%pylab")


def test_every_example_is_listed_and_committed_without_outputs():
    nbformat = pytest.importorskip("nbformat")
    assert sorted(p.name for p in EXAMPLES.glob("*.ipynb")) == sorted(NOTEBOOKS)
    for name in NOTEBOOKS:
        nb = nbformat.read(EXAMPLES / name, as_version=4)
        nbformat.validate(nb)
        assert nb.nbformat == 4
        assert nb.metadata["kernelspec"]["name"] == "python3"
        for cell in nb.cells:
            if cell.cell_type == "code":
                assert cell.outputs == [] and cell.execution_count is None, name
                assert not _SWITCH.search(cell.source), (name, cell.source)


def _execute(name: str, tmp_path: Path):
    """Run a temporary copy of ``examples/NAME`` in a ``python3`` kernel (ipykernel of this
    interpreter); returns the executed notebook."""
    nbclient = pytest.importorskip("nbclient")
    nbformat = pytest.importorskip("nbformat")
    pytest.importorskip("ipykernel")
    work = tmp_path / "work"
    work.mkdir()
    copy = work / name
    shutil.copy(EXAMPLES / name, copy)
    nb = nbformat.read(copy, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(_PROBE))
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in
                                                       env.get("PYTHONPATH", "").split(os.pathsep)
                                                       if p])
    env["TMPDIR"] = str(tmp_path)  # the notebooks' tempfile folders land in the test's
    env.pop("MPLBACKEND", None)
    client = nbclient.NotebookClient(nb, kernel_name="python3", timeout=600,
                                     resources={"metadata": {"path": str(work)}})
    # jupyter_client starts the "python3" kernel with sys.executable (this interpreter)
    client.execute(env=env)
    return nb


def _outputs(nb) -> tuple[str, int]:
    """All printed and displayed text of ``nb``, and the number of PNG images shown."""
    text, pngs = [], 0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            assert out.output_type != "error", f"{out.get('ename')}: {out.get('evalue')}"
            if out.output_type == "stream":
                text.append(out.text)
            elif out.output_type in ("execute_result", "display_data"):
                text.append(out.data.get("text/plain", ""))
                pngs += "image/png" in out.data
    return "\n".join(text), pngs


def _number(text: str, pattern: str) -> float:
    m = re.search(pattern, text)
    assert m, f"no match for {pattern!r} in the notebook's output"
    return float(m.group(1))


def _check_session(text: str) -> None:
    """Nothing imported pyplot; the kernel's own (inline) backend is still the backend."""
    probe = json.loads(re.search(r"PROBE (\{.*\})", text).group(1))
    assert probe == {"pyplot": False, "backend": "module://matplotlib_inline.backend_inline"}


@pytest.mark.slow
def test_vehicle_and_aero_database(tmp_path):
    text, pngs = _outputs(_execute("01_vehicle_and_aero_database.ipynb", tmp_path))
    _check_session(text)
    assert pngs == 2  # the CL/CD/LD Figure and the trim-line Figure
    # Newtonian CA at alpha 0 of a 70 deg sphere-cone with Rn/Rb = 0.5, closed form
    th, k = math.radians(70.0), 0.5
    exact = ((k**2 / 2) * (1 - math.sin(th) ** 4)
             + math.sin(th) ** 2 * (1 - k**2 * math.cos(th) ** 2))
    assert exact == pytest.approx(0.8847, abs=1e-4)
    mesh = _number(text, r"CA/Cp_max at alpha 0, Mach inf: mesh ([\d.]+)")
    assert mesh == pytest.approx(exact, rel=5e-3)
    # the paper's wetted area of the blunt body (83.5 m^2) and its L/D 0.30 at -19.3 deg
    assert _number(text, r"mesh wetted at -19.3 deg ([\d.]+) m") == pytest.approx(83.5, rel=0.01)
    assert _number(text, r"L/D there ([\d.]+)") == pytest.approx(0.30, abs=0.005)
    assert _number(text, r"crosses the axis at x = ([\d.]+) m") == pytest.approx(10.35, rel=0.01)


@pytest.mark.slow
def test_fly_pathfinder(tmp_path):
    text, pngs = _outputs(_execute("02_fly_pathfinder.ipynb", tmp_path))
    _check_session(text)
    assert pngs == 2
    # Mars Pathfinder's measured peak deceleration: 155.38 m/s^2 at 77.52 s after entry
    assert _number(text, r"peak deceleration: ([\d.]+) m/s") == pytest.approx(155.38, rel=0.02)
    assert _number(text, r"\(\S+ g\) at ([\d.]+) s") == pytest.approx(77.52, abs=1.0)
    assert "same history: True" in text


@pytest.mark.slow
def test_size_msl(tmp_path):
    text, pngs = _outputs(_execute("03_size_msl.ipynb", tmp_path))
    _check_session(text)
    assert pngs == 2  # the GA's convergence and the optimum's flight
    payload = _number(text, r"payload: ([-\d.]+) kg")
    assert 0.0 < payload < 2616.0
    assert "feasible: True" in text
    total = _number(text, r"the rows add up to ([\d.]+) kg")
    assert total == pytest.approx(_number(text, r"entry mass ([\d.]+) kg;"), abs=0.1)
    assert total == pytest.approx(2616.0, abs=0.1)


@pytest.mark.slow
def test_small_study_and_report(tmp_path):
    text, pngs = _outputs(_execute("04_small_study.ipynb", tmp_path))
    _check_session(text)
    assert pngs == 1
    assert "4 of 4 cases ok" in text and "4 ok, 0 failed" in text
    # paper Table 2: the 10 x 30 m ellipsled at 20 t packs 9.0 kg/m^3
    assert _number(text, r"ellipsled_10x30 at 20 t: ([\d.]+) kg/m") == pytest.approx(9.0,
                                                                                     rel=0.03)
    html = Path(re.search(r"(\S+report\.html)", text).group(1))
    assert html.is_file() and tmp_path in html.parents
    assert "4 cases ok, 0 failed" in html.read_text(encoding="utf-8")
