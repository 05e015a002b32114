"""The free-molecular kernels compile to vector code: packed FMAs, divisions and square roots,
no gathers and no libm calls in their face loops (``aero/free_molecular_kernels.py`` says how:
per-chunk slices from 0, polynomial exp and erfcx, ``error_model="numpy"`` so that a division
carries no zero test that stops the vectoriser).

Compiled afresh in a child process (numba keeps no assembly of cached code) for the Skylake
model, as ``tests/unit/test_kernel_assembly.py`` does: a model whose cost model gathers where
a loop's shape allows it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

pytestmark = pytest.mark.slow

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

_SNIPPET = r"""
import json, re, numpy as np
from aeroshell.aero import free_molecular_kernels as fmk
n = np.ones((3, 10)) / 3 ** 0.5
g = np.ones((6, 10))
h = np.ones((4, 10))
d = np.array([[1.0, 0.0, 0.0]])
i1 = np.zeros(1, dtype=np.int64)
one = np.ones(1)
fmk.fm_sums_serial(n, g, h, d, i1, one, one, 0.0 * one)
fmk.fm_sums_parallel(n, g, h, d, i1, one, one, 0.0 * one)
out = {}
for name, k in fmk.HOT_KERNELS.items():
    asm = k.inspect_asm(k.signatures[0])
    out[name] = {"gathers": sorted(set(re.findall(r"\bv\w*gather\w*", asm))),
                 "vector_fma": len(re.findall(r"\bvfn?m(?:add|sub)\w*pd\b", asm)),
                 "vector_div": len(re.findall(r"\bvdivpd\b", asm)),
                 "vector_sqrt": len(re.findall(r"\bvsqrtpd\b", asm)),
                 "libm": sorted(set(re.findall(r"\b(?:exp|erf|erfc)\b@?\w*", asm))),
                 "lines": asm.count("\n")}
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def assembly(tmp_path_factory):
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = str(tmp_path_factory.mktemp("numba_cache"))
    env["NUMBA_CPU_NAME"] = "skylake"
    env.pop("NUMBA_CPU_FEATURES", None)  # the host's features (the suite's pin sets "")
    env["PYTHONPATH"] = ROOT + os.pathsep + env.get("PYTHONPATH", "")
    r = subprocess.run([sys.executable, "-c", _SNIPPET], capture_output=True, text=True,
                       env=env, cwd=ROOT, timeout=600)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("name", ["fm_sums_serial", "fm_sums_parallel"])
def test_free_molecular_kernels_are_vector_code_without_gathers(assembly, name):
    info = assembly[name]
    assert info["lines"] > 100, f"{name}: no assembly returned"
    assert info["gathers"] == [], f"{name} gathers: {info['gathers']}"
    assert info["libm"] == [], f"{name} calls {info['libm']}"
    # exp (10) and erfcx (16) polynomials and ten sums per face loop, two loop variants
    assert info["vector_fma"] >= 40, f"{name}: {info['vector_fma']} packed FMAs"
    # t = 4/(4 + |x|) in both variants, E/chi and sqrt in the partial-accommodation one
    assert info["vector_div"] >= 3 and info["vector_sqrt"] >= 1, info
