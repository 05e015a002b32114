"""numba's start without ``scipy.linalg`` (:mod:`aeroshell.checks.numba_blas`): numba's BLAS
check finds ``scipy.linalg.cython_blas`` loaded alone, a kernel that calls BLAS gets the
same answers, and ``scipy.linalg`` imported afterwards is the package a plain import gives."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from aeroshell.checks import numba_blas

from tests.cli_helpers import switch_error

ROOT = Path(__file__).resolve().parents[2]

#: After ``import aeroshell`` (and ``BEFORE``): a numba kernel that calls BLAS (``np.dot``:
#: numba's CPU target starts with it), one that calls LAPACK (which imports the
#: ``scipy.linalg`` package), then ``scipy.linalg`` and its BLAS.
_SNIPPET = r"""
import sys, json
BEFORE
import aeroshell
from aeroshell.checks import numba_blas
installed = numba_blas.installed()
import numpy as np
import blas_kernels  # tests/blas_kernels.py: numba's CPU target starts with its first kernel

a = np.arange(9.0).reshape(3, 3) + np.eye(3) * 10.0
out = {"installed": installed, "dot": bool(np.array_equal(blas_kernels.dot(a, a), a @ a)),
       "linalg_at_numba_start": "scipy.linalg" in sys.modules,
       "cython_blas": "scipy.linalg.cython_blas" in sys.modules}
# LAPACK: numba's helper imports scipy.linalg.cython_lapack (the package with it) at the call
x = blas_kernels.solve(a, np.ones(3))
out["lapack"] = bool(np.allclose(a @ x, 1.0, rtol=0, atol=1e-12))
import scipy.linalg
from scipy.linalg import cython_blas
blas = sys.modules["scipy.linalg.cython_blas"]
out.update(attribute=scipy.linalg.cython_blas is blas, from_import=cython_blas is blas,
           loader=type(scipy.linalg.__loader__).__name__,
           dgemm=bool(np.array_equal(scipy.linalg.blas.dgemm(1.0, a, a), a @ a)),
           solve=bool(np.allclose(a @ scipy.linalg.solve(a, np.ones(3)), 1.0, rtol=0, atol=1e-12)),
           left=numba_blas.installed())
print(json.dumps(out))
"""


def _fresh(before: str = "", **env) -> dict:
    e = {k: v for k, v in os.environ.items() if k != numba_blas.SWITCH}
    e.update(env, PYTHONPATH=os.pathsep.join((str(ROOT), str(ROOT / "tests"))))
    r = subprocess.run([sys.executable, "-c", _SNIPPET.replace("BEFORE", before)],
                       capture_output=True, text=True, env=e, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


# every case: numba's BLAS kernel right, scipy.linalg complete afterwards, the finder gone
SAME = {"dot": True, "lapack": True, "cython_blas": True, "attribute": True, "from_import": True,
        "loader": "SourceFileLoader", "dgemm": True, "solve": True, "left": False}


@pytest.mark.parametrize("case, before, env, installed, linalg", [
    ("served", "", {}, True, False),  # numba starts without importing scipy.linalg
    ("switched off", "", {numba_blas.SWITCH: "scipy"}, False, True),  # numba's own import
    ("scipy.linalg first", "import scipy.linalg", {}, False, True),  # nothing to serve
])
def test_numba_starts_without_scipy_linalg_and_scipy_linalg_is_whole_after(case, before, env,
                                                                          installed, linalg):
    got = _fresh(before, **env)
    assert got == {**SAME, "installed": installed, "linalg_at_numba_start": linalg}, case


def test_loading_refuses_where_scipy_linalg_or_its_blas_is_already_there():
    import scipy.linalg.cython_blas  # noqa: F401  (as the suite's process may have it)

    before = dict(sys.modules)
    assert numba_blas.load_cython_blas() is False
    assert sys.modules == before


def test_the_finder_leaves_sys_meta_path_alone_while_an_import_runs():
    """Done, the finder turns inactive in place: taking itself off the list the import system
    is iterating would make it skip the next finder."""
    import scipy.linalg.cython_blas  # noqa: F401  (loading refuses: nothing to do)

    for name in (numba_blas.TRIGGER, numba_blas.PACKAGE):
        finder = numba_blas.Finder()
        sys.meta_path.insert(0, finder)  # where install puts it
        try:
            before = list(sys.meta_path)
            finder.find_spec(name)
            assert sys.meta_path == before and not finder.active, name
            assert finder.find_spec(name) is None  # inactive: finds nothing
        finally:
            sys.meta_path.remove(finder)
    assert type(scipy.linalg.__spec__.loader).__name__ == "SourceFileLoader"  # not wrapped


def test_the_extension_is_a_file_in_scipy_linalg():
    path = numba_blas.extension_path()
    assert path is not None and Path(path).parent.name == "linalg"
    assert Path(path).name.startswith("cython_blas.")


def test_a_bad_switch_is_refused_and_is_the_command_lines_one_line_error():
    with pytest.raises(ValueError, match="AEROSHELL_NUMBA_BLAS='eager': must be 'direct' or "
                                         "'scipy'"):
        numba_blas.install({numba_blas.SWITCH: "eager"})
    assert switch_error(numba_blas.SWITCH, "eager") == (
        "aeroshell: error: AEROSHELL_NUMBA_BLAS='eager': must be 'direct' or 'scipy'")
