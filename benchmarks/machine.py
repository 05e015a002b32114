"""The machine a benchmark ran on, in one line (standard library only, so a peer's venv can
import it too): the CPU's model name with its family and model numbers, cores, Python and
the load average, and the target aeroshell's kernels compile for on this machine
(``x86-64-v3`` where its portable arithmetic applies, ``host`` otherwise:
``checks/arithmetic.py``, loaded from its file, so a peer's venv reads it too, and a
benchmark that only times aeroshell's commands says what they run with). Every timed
benchmark prints it (benchmarks/README.md)."""

from __future__ import annotations

import importlib.util
import os
import platform
from pathlib import Path


def cpu_model() -> str:
    """The CPU's model name with its family and model numbers (a cloud VM's name alone,
    e.g. "AMD EPYC", does not tell a Zen 4 from a Zen 5: AMD family 25 is Zen 3/4, 26 Zen 5;
    Intel family 6 with the model number telling Skylake-SP (85) from Sapphire Rapids
    (143))."""
    info: dict[str, str] = {}
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if not line.strip():
                    if info:
                        break
                    continue
                key, _, val = line.partition(":")
                key = key.strip()
                if key in ("model name", "cpu family", "model") and key not in info:
                    info[key] = val.strip()
    except OSError:
        pass
    if "model name" not in info:
        return platform.processor() or platform.machine() or "unknown"
    extra = ", ".join(f"{k} {info[k]}" for k in ("cpu family", "model") if k in info)
    return f"{info['model name']} ({extra})" if extra else info["model name"]


def aeroshell_target() -> str:
    """numba's target for aeroshell's kernels here: the environment's ``NUMBA_CPU_NAME``, else
    what aeroshell's pin sets (``checks/arithmetic.py``), else ``host``."""
    if os.environ.get("NUMBA_CPU_NAME"):
        return os.environ["NUMBA_CPU_NAME"]
    path = Path(__file__).resolve().parents[1] / "checks" / "arithmetic.py"
    spec = importlib.util.spec_from_file_location("_aeroshell_arithmetic", path)
    if spec is None or not path.is_file():
        return "host"
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    try:
        return mod.portable_environment().get("NUMBA_CPU_NAME", "host")
    except ValueError:  # a bad AEROSHELL_ARITHMETIC: aeroshell itself refuses to run
        return "host"


def describe() -> str:
    """``machine: MODEL (cpu family F, model M), N cores, python X.Y.Z, load average a, b, c,
    aeroshell compiled for TARGET``."""
    try:
        la = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    except OSError:
        la = "unknown"
    return (f"machine: {cpu_model()}, {os.cpu_count()} cores, python "
            f"{platform.python_version()}, load average {la}, aeroshell compiled for "
            f"{aeroshell_target()}")


if __name__ == "__main__":
    print(describe())
