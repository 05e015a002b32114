"""The portable arithmetic (:mod:`aeroshell.checks.arithmetic`): numba's target and numpy's
loops pinned to x86-64-v3 before either is imported, so that a study's optima are the same
bit for bit on every x86-64 machine (docs/studies.md, "One arithmetic")."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from aeroshell.checks import arithmetic

from tests.cli_helpers import switch_error

ROOT = Path(__file__).resolve().parents[2]
PINNED = arithmetic.VARIABLES
ON_V3 = (os.uname().machine.lower() in ("x86_64", "amd64") and arithmetic.host_runs_v3()
         and os.environ.get(arithmetic.SWITCH, "portable") == "portable")


def _fresh(snippet: str, **env) -> dict:
    """The JSON a fresh interpreter prints after ``import aeroshell`` and ``snippet``."""
    e = {k: v for k, v in os.environ.items() if k not in PINNED and k != arithmetic.SWITCH}
    e.update(env, PYTHONPATH=str(ROOT))
    code = "import aeroshell, json\n" + snippet
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=e,
                       cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_pin_sets_the_three_variables_on_a_v3_x86_64():
    env = {}
    assert arithmetic.pin(env, machine="x86_64", runs_v3=True) == {
        "NUMBA_CPU_NAME": "x86-64-v3", "NUMBA_CPU_FEATURES": "",
        "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"}
    assert env["NUMBA_CPU_NAME"] == "x86-64-v3"


def test_what_the_user_set_is_kept():
    env = {"NUMBA_CPU_FEATURES": "+avx2", "NPY_DISABLE_CPU_FEATURES": "AVX512_SPR"}
    assert arithmetic.pin(env, machine="x86_64", runs_v3=True) == {}
    assert env == {"NUMBA_CPU_FEATURES": "+avx2", "NPY_DISABLE_CPU_FEATURES": "AVX512_SPR"}
    # numba's pair goes together: a CPU name of the user's keeps the host's features
    env = {"NUMBA_CPU_NAME": "skylake"}
    assert "NUMBA_CPU_FEATURES" not in arithmetic.pin(env, machine="x86_64", runs_v3=True)


@pytest.mark.parametrize("machine, runs_v3, switch", [
    ("aarch64", True, "portable"),   # another architecture
    ("x86_64", False, "portable"),   # a CPU without AVX2/FMA: x86-64-v3 code would not run
    ("x86_64", True, "host"),        # the user's choice
    ("x86_64", True, " HOST "),
])
def test_left_alone_where_the_pin_does_not_apply(machine, runs_v3, switch):
    env = {arithmetic.SWITCH: switch}
    assert arithmetic.pin(env, machine=machine, runs_v3=runs_v3) == {}
    assert set(env) == {arithmetic.SWITCH}


def test_a_bad_switch_names_the_variable_and_its_values():
    with pytest.raises(ValueError, match="AEROSHELL_ARITHMETIC='fast': must be 'portable' "
                                         "or 'host'"):
        arithmetic.pin({arithmetic.SWITCH: "fast"}, machine="x86_64", runs_v3=True)


def test_a_bad_switch_is_the_command_lines_one_line_error():
    assert switch_error(arithmetic.SWITCH, "fast") == (
        "aeroshell: error: AEROSHELL_ARITHMETIC='fast': must be 'portable' or 'host'")


def test_cpuinfo_flags_decide_v3(tmp_path):
    v3 = "fpu sse2 avx avx2 bmi1 bmi2 f16c fma abm movbe xsave"
    (tmp_path / "v3").write_text(f"processor\t: 0\nflags\t\t: {v3} avx512f\n")
    (tmp_path / "v2").write_text(f"flags\t\t: {v3.replace(' avx2', '')}\n")
    assert arithmetic.host_runs_v3(str(tmp_path / "v3"))
    assert not arithmetic.host_runs_v3(str(tmp_path / "v2"))
    assert not arithmetic.host_runs_v3(str(tmp_path / "absent"))


@pytest.mark.skipif(not ON_V3, reason="the pin applies on an x86-64-v3 Linux machine only")
def test_this_suite_runs_the_portable_arithmetic():
    """The acceptance tests compare with ``==`` when it does (conftest imports aeroshell
    before numpy)."""
    import numba  # noqa: F401

    assert arithmetic.describe() == {"numba_target": "x86-64-v3", "numba_features": "",
                                     "numpy_above_v3_off": True, "portable": True}


@pytest.mark.skipif(not ON_V3, reason="the pin applies on an x86-64-v3 Linux machine only")
def test_a_fresh_process_computes_numpys_exp_as_the_c_library_does():
    """numpy's AVX-512 ``exp`` differs from the C library's in the last bit for ~5 % of
    arguments; pinned, numpy's loop is the C library's on every machine (here compared with
    ``math.exp``, element by element, on 200 001 arguments), and numba compiles for
    x86-64-v3."""
    out = _fresh(
        "import math, numpy as np, numba\n"
        "from numba.core import config\n"
        "x = np.linspace(-30.0, 30.0, 200001)\n"
        "same = bool(np.all(np.exp(x) == np.array([math.exp(v) for v in x])))\n"
        "print(json.dumps({'same': same, 'cpu': config.CPU_NAME,\n"
        "                  'features': config.CPU_FEATURES}))\n")
    assert out == {"same": True, "cpu": "x86-64-v3", "features": ""}


def test_host_keeps_the_hosts_code():
    out = _fresh("import os\nprint(json.dumps({k: os.environ.get(k) for k in "
                 f"{PINNED!r}}}))\n", AEROSHELL_ARITHMETIC="host")
    assert out == dict.fromkeys(PINNED)


@pytest.mark.skipif(not ON_V3, reason="the pin applies on an x86-64-v3 Linux machine only")
def test_exports_are_shell_lines_that_give_the_pin():
    """``eval "$(python -m aeroshell.checks.exports)"`` (what .ci/run does before it starts
    its Dask workers) sets what ``import aeroshell`` sets; nothing under the host's code."""
    e = {k: v for k, v in os.environ.items() if k not in PINNED and k != arithmetic.SWITCH}
    e["PYTHONPATH"] = str(ROOT)
    script = ('eval "$(' + sys.executable + ' -m aeroshell.checks.exports)"; '
              'printf "%s|%s|%s" "$NUMBA_CPU_NAME" "${NUMBA_CPU_FEATURES-unset}" '
              '"$NPY_DISABLE_CPU_FEATURES"')
    r = subprocess.run(["sh", "-c", script], capture_output=True, text=True, env=e, cwd=ROOT,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout == "x86-64-v3||X86_V4 AVX512_ICL AVX512_SPR"
    r = subprocess.run([sys.executable, "-m", "aeroshell.checks.exports"], capture_output=True,
                       text=True, env={**e, arithmetic.SWITCH: "host"}, cwd=ROOT, timeout=60)
    assert (r.returncode, r.stdout) == (0, "")


def test_numpys_version_is_read_without_importing_it():
    """The pin names numpy >= 2.4's dispatch groups; the version comes from numpy's
    ``version.py`` (numpy is not imported before the pin) and is the imported one's."""
    import numpy as np

    major, minor = (int(v) for v in np.__version__.split(".")[:2])
    assert arithmetic._numpy_version() == (major, minor)
    assert arithmetic.numpy_names_known((2, 4)) and arithmetic.numpy_names_known((3, 0))
    # an older numpy would warn about the names (an error under -W error): not told them
    assert not arithmetic.numpy_names_known((2, 3))
    assert not arithmetic.numpy_names_known((1, 26))
