"""The hot kernels compile to plain vector loads: no gather instructions in their assembly.

A gather (``vgatherqpd``, ``vpgatherqq``...) is microcoded on many x86 CPUs and hypervisors
(~60 cycles per face-condition in these kernels), so the speed of a kernel that gathers
depends on the machine; ``aero/kernels.py`` says how the loops avoid them. numba does not keep
the assembly of code loaded from its cache, so the kernels are compiled afresh in a child
process with an empty cache directory. LLVM's cost model decides whether a loop gathers:
for AMD Zen 3 it never does, for Intel Skylake it does, so the child compiles for the Skylake
model (``NUMBA_CPU_NAME``, the host's instruction set kept): the check then holds the code's
shape on any machine, not only on one whose model likes gathers.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

#: Compiling the four kernels afresh takes several seconds: run with --run-slow (CI does).
pytestmark = pytest.mark.slow

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

_SNIPPET = r"""
import json, re, numpy as np
from aeroshell.aero import kernels
n = np.ones((3, 10)) / 3 ** 0.5
g = np.ones((6, 10))
d = np.array([[1.0, 0.0, 0.0]])
i1 = np.zeros(1, dtype=np.int64)
tab = np.zeros((1, 5))
kernels.newtonian_sums_serial(n, g, d)
kernels.newtonian_sums_parallel(n, g, d)
kernels.table_sums_serial(n, g, d, i1, i1, tab)
kernels.table_sums_parallel(n, g, d, i1, i1, tab)
out = {}
for name, k in kernels.HOT_KERNELS.items():
    asm = k.inspect_asm(k.signatures[0])
    out[name] = {"gathers": sorted(set(re.findall(r"\bv\w*gather\w*", asm))),
                 "vector_fma": len(re.findall(r"\bvfmadd\w*pd\b", asm)),
                 "lines": asm.count("\n")}
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def assembly(tmp_path_factory):
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = str(tmp_path_factory.mktemp("numba_cache"))  # compile afresh
    return _compile_in_child(_SNIPPET, env)


#: The CPU model the child compiles for: one whose cost model emits gathers where a loop's
#: shape allows them (see the module doc).
GATHER_MODEL = "skylake"


def _compile_in_child(snippet: str, env: dict) -> dict:
    env = {**env, "NUMBA_CPU_NAME": GATHER_MODEL}
    env.pop("NUMBA_CPU_FEATURES", None)  # the host's instruction set (the suite's pin sets "")
    env["PYTHONPATH"] = ROOT + os.pathsep + env.get("PYTHONPATH", "")
    r = subprocess.run([sys.executable, "-c", snippet], capture_output=True, text=True,
                       env=env, cwd=ROOT, timeout=600)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_every_hot_kernel_was_inspected(assembly):
    from aeroshell.aero import kernels

    assert set(assembly) == set(kernels.HOT_KERNELS)
    for name, info in assembly.items():
        assert info["lines"] > 100, f"{name}: no assembly returned"


@pytest.mark.parametrize("name", ["newtonian_sums_serial", "newtonian_sums_parallel",
                                  "table_sums_serial", "table_sums_parallel"])
def test_hot_kernels_have_no_gathers(assembly, name):
    info = assembly[name]
    assert info["gathers"] == [], f"{name} gathers: {info['gathers']}"
    # and the sums are vectorised (packed FMAs), so the test is not passing on scalar code
    assert info["vector_fma"] >= 6, f"{name}: {info['vector_fma']} packed FMAs"


_STRIDED = r"""
import json, re, numpy as np
from numba import njit

@njit(fastmath=True)
def strided(nt, f0, f1):
    s = 0.0
    for i in range(f0, f1):
        s += nt[0, i] * nt[1, i] + nt[2, i]
    return s

strided(np.ones((3, 64)), 3, 60)
asm = strided.inspect_asm(strided.signatures[0])
print(json.dumps({"gathers": sorted(set(re.findall(r"\bv\w*gather\w*", asm)))}))
"""


def test_the_check_sees_a_gather(tmp_path):
    """The pattern this test guards against (a loop from f0 over full arrays) does gather,
    compiled for the same CPU model as the kernels."""
    import llvmlite.binding as llvm

    if "+avx2" not in llvm.get_host_cpu_features().flatten():
        pytest.skip("no gather instructions on this CPU (no AVX2)")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    assert _compile_in_child(_STRIDED, env)["gathers"], "expected gathers in the f0-based loop"
