"""One arithmetic on every x86-64 machine: the compiled code and numpy's vector loops pinned
to the x86-64-v3 instruction set (AVX2 and FMA), so that a study gives the same optima,
bit for bit, whichever machine runs it.

Why. numba compiles for the host CPU by default, and numpy picks its loops at run time by
the CPU's features. On a machine with AVX-512, numpy's ``exp``, ``log``, ``power`` and
others take their own AVX-512 loops, whose results differ from the AVX2 machines' in the
last bit for some arguments (``exp``: 4.6 % of 2 000 001 in [-30, 30]), and numba's fast-math
loops are vectorised at other widths (other summation orders). A GA compares payloads, so a
last bit can send it down another path: the 81 paper-trades optima made on an AMD Zen 3
(AVX2) came out with 12 payloads different in the last digits and two infeasible cases at
other optima (-211 t against 166 kg, -924 against -188 kg) on a Zen 5 (AVX-512), and all 81
equal with ``==`` once pinned (docs/studies.md, "One arithmetic").

What. :func:`pin` sets, where the user has not set them:

- ``NUMBA_CPU_NAME=x86-64-v3`` and ``NUMBA_CPU_FEATURES=""`` (numba's compile target: that
  CPU model's own features; the pair is left alone if the user set either);
- ``NPY_DISABLE_CPU_FEATURES`` to numpy's AVX-512 dispatch groups (numpy >= 2.4's names: an
  older numpy, which does not know them, is not told and runs its host loops;
  :func:`describe` says so).

numpy reads its variable when it is first imported and numba when it is first imported, so
:func:`pin` runs in ``aeroshell/__init__`` before anything of the project imports either; the
processes a study starts (loky, Dask) inherit the variables. A script that imports numpy
before aeroshell runs numpy on the host's loops: :func:`describe` tells. The pin applies where
the CPU is seen to run x86-64-v3 (Linux's ``/proc/cpuinfo`` flags: Intel since Haswell, AMD
since Zen; not some low-power Atom, Celeron and Pentium parts); the speed measured the same
as the host's code within a few per cent (benchmarks/README.md, "One arithmetic").
``AEROSHELL_ARITHMETIC=host`` keeps the host's code (the last bits then follow the machine).
Other architectures and systems are left alone.

Imports only the standard library (no numpy: it runs on every start, ``--help`` included).
"""

from __future__ import annotations

import os
import sys

#: The switch: ``portable`` (the default) or ``host``.
SWITCH = "AEROSHELL_ARITHMETIC"
#: numba's compile target (an LLVM CPU model) on x86-64.
NUMBA_TARGET = "x86-64-v3"
#: numpy's run-time dispatch groups above x86-64-v3 (numpy >= 2.4).
NUMPY_ABOVE_V3 = ("X86_V4", "AVX512_ICL", "AVX512_SPR")
_X86_64 = ("x86_64", "amd64")
#: The variables the pin sets (and :func:`shell_exports` writes).
VARIABLES = ("NUMBA_CPU_NAME", "NUMBA_CPU_FEATURES", "NPY_DISABLE_CPU_FEATURES")
#: The /proc/cpuinfo flags of x86-64-v3 (beyond v2): AVX, AVX2, BMI1/2, F16C, FMA, LZCNT
#: (``abm``), MOVBE, XSAVE.
V3_FLAGS = frozenset({"avx", "avx2", "bmi1", "bmi2", "f16c", "fma", "abm", "movbe", "xsave"})


def host_runs_v3(cpuinfo: str = "/proc/cpuinfo") -> bool:
    """Whether this CPU is seen to run x86-64-v3 code (False where ``cpuinfo`` can't be
    read: not Linux)."""
    try:
        with open(cpuinfo, encoding="ascii", errors="replace") as f:
            for line in f:
                if line.startswith("flags"):
                    return V3_FLAGS <= set(line.partition(":")[2].split())
    except OSError:
        return False
    return False


def _machine() -> str:
    if hasattr(os, "uname"):
        return os.uname().machine
    import platform  # Windows (costs a few ms)

    return platform.machine()


def portable_environment(environ=None, machine: str | None = None,
                         runs_v3: bool | None = None) -> dict[str, str]:
    """The variables :func:`pin` would set in ``environ`` (default ``os.environ``) on
    ``machine`` (default this one's; ``runs_v3``: whether its CPU runs x86-64-v3, default
    :func:`host_runs_v3`): empty off x86-64 or v3, with ``AEROSHELL_ARITHMETIC=host``, or
    where the user has set them."""
    environ = os.environ if environ is None else environ
    machine = (_machine() if machine is None else machine).lower()
    mode = environ.get(SWITCH, "portable").strip().lower()
    if mode not in ("portable", "host"):
        raise ValueError(f"{SWITCH}={environ[SWITCH]!r}: must be 'portable' or 'host'")
    if mode == "host" or machine not in _X86_64:
        return {}
    if not (host_runs_v3() if runs_v3 is None else runs_v3):
        return {}
    out = {}
    if "NUMBA_CPU_NAME" not in environ and "NUMBA_CPU_FEATURES" not in environ:
        out.update(NUMBA_CPU_NAME=NUMBA_TARGET, NUMBA_CPU_FEATURES="")
    if "NPY_DISABLE_CPU_FEATURES" not in environ and numpy_names_known():
        out["NPY_DISABLE_CPU_FEATURES"] = " ".join(NUMPY_ABOVE_V3)
    return out


def numpy_names_known(version: tuple[int, int] | None = None) -> bool:
    """Whether the numpy that will be imported (``version``: default read from its
    ``version.py``, without importing it) names its dispatch groups as :data:`NUMPY_ABOVE_V3`
    (numpy >= 2.4). An older numpy would warn about the unknown names (an ImportWarning, an
    error under ``-W error``) and run its host loops anyway, so it is not told them; True
    where the version cannot be read."""
    version = _numpy_version() if version is None else version
    return version is None or version >= (2, 4)


def _numpy_version() -> tuple[int, int] | None:
    """numpy's (major, minor) from its ``version.py`` (not imported), or None."""
    import importlib.util

    try:
        spec = importlib.util.find_spec("numpy")
        folder = spec.submodule_search_locations[0]
        with open(os.path.join(folder, "version.py"), encoding="utf-8") as f:
            for line in f:
                name, eq, value = line.partition("=")
                if eq and name.split(":")[0].strip() == "version":
                    major, minor = value.strip().strip("\"'").split(".")[:2]
                    return int(major), int(minor)
    except (ImportError, AttributeError, TypeError, IndexError, OSError, ValueError):
        return None
    return None


def pin(environ=None, machine: str | None = None,
        runs_v3: bool | None = None) -> dict[str, str]:
    """Set the portable arithmetic's variables (:func:`portable_environment`) in ``environ``
    (default ``os.environ``); returns what it set."""
    environ = os.environ if environ is None else environ
    out = portable_environment(environ, machine, runs_v3)
    environ.update(out)
    return out


def describe() -> dict:
    """What this process computes with: numba's target (``"host"`` where unset) and whether
    numpy's loops above x86-64-v3 are off, and ``portable`` when both are pinned (numpy or
    numba not yet imported count as what their variables say)."""
    numba_cfg = sys.modules.get("numba.core.config")
    cpu = (getattr(numba_cfg, "CPU_NAME", None) if numba_cfg is not None
           else os.environ.get("NUMBA_CPU_NAME"))
    features = (getattr(numba_cfg, "CPU_FEATURES", None) if numba_cfg is not None
                else os.environ.get("NUMBA_CPU_FEATURES"))
    if "numpy" in sys.modules:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

        # any loop above x86-64-v3 in use (numpy >= 2.4: X86_V4, ...; older: AVX512*)
        numpy_v3 = not any(__cpu_features__.get(g, False) for g in __cpu_dispatch__
                           if g in NUMPY_ABOVE_V3 or g.startswith("AVX512"))
    else:
        off = os.environ.get("NPY_DISABLE_CPU_FEATURES", "").replace(",", " ").split()
        numpy_v3 = all(g in off for g in NUMPY_ABOVE_V3)
    numba_target = cpu or "host"
    return {"numba_target": numba_target, "numba_features": features,
            "numpy_above_v3_off": numpy_v3,
            "portable": numba_target == NUMBA_TARGET and features == "" and numpy_v3}


def shell_exports(environ=None) -> str:
    """The arithmetic's variables of ``environ`` (default ``os.environ``, which
    ``import aeroshell`` has pinned) as POSIX shell ``export`` lines: for processes that import
    numpy before aeroshell can pin it, such as ``dask worker``:
    ``eval "$(python -m aeroshell.checks.exports)"`` in the shell that starts them."""
    import shlex

    environ = os.environ if environ is None else environ
    return "".join(f"export {k}={shlex.quote(environ[k])}\n"
                   for k in VARIABLES if k in environ)
