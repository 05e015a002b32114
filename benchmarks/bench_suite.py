"""Where the test suite's time goes: the README's test command (``python -m pytest --run-slow
-n 2 --dist worksteal``) run once with the ``_suite_probe`` plugin, which records each test's
own wall time (set-up, call, teardown) and whether it started a process (issue 20: "the test
suite < 60 s warm with --run-slow, nothing weakened").

Prints the machine, the suite's wall and result line, each pytest process's busy time and when
it ended, and the tests' time split in two: the tests that start a process (a command in a
fresh interpreter, pip, Chromium, a worker pool or Dask cluster, a cold compile in a child) and
those that run wholly in the pytest process. The second sum over two processes is a floor:
the suite on two cores could not be faster than it even if every process-starting test took
no time. The largest files of each kind follow.

Run from the repository root, in the venv the README's second command installs:
``python benchmarks/bench_suite.py [-- PYTEST ARGS]`` (PYTEST ARGS replace ``--run-slow``; the
suite runs once, 3-5 min here).
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import machine  # noqa: E402  (benchmarks/machine.py)

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
WORKERS = 2


def run_suite(extra: list[str], folder: Path) -> tuple[float, str, list[dict]]:
    """The suite once with the probe: (wall s, pytest's last line, one record per test)."""
    env = {**os.environ, "AEROSHELL_SUITE_PROBE": str(folder),
           "PYTHONPATH": os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")])}
    cmd = [sys.executable, "-m", "pytest", "-n", str(WORKERS), "--dist", "worksteal", "-q",
           "-p", "_suite_probe", *(extra or ["--run-slow"])]
    t0 = time.time()
    r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.time() - t0
    last = (r.stdout.strip().splitlines() or ["(no output)"])[-1]
    if r.returncode != 0:
        sys.exit(f"the suite failed (exit {r.returncode}): {last}\n{r.stdout[-3000:]}")
    records = []
    for f in sorted(folder.glob("*.jsonl")):
        for line in f.read_text().splitlines():
            records.append({**json.loads(line), "process": f.stem})
    return wall, last, records


def split(records: list[dict]) -> dict:
    """Seconds and counts of the process-starting and in-process tests, with their files."""
    out = {k: {"seconds": 0.0, "tests": 0, "files": collections.Counter()}
           for k in ("starts a process", "in-process")}
    for r in records:
        part = out["starts a process" if r["spawned"] else "in-process"]
        part["seconds"] += r["seconds"]
        part["tests"] += 1
        part["files"][r["test"].split("::")[0]] += r["seconds"]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--top", type=int, default=6, help="files listed of each kind")
    ap.add_argument("pytest_args", nargs="*", help="after --: instead of --run-slow")
    a = ap.parse_args()
    print(machine.describe())
    with tempfile.TemporaryDirectory() as tmp:
        wall, last, records = run_suite(a.pytest_args, Path(tmp))
    t0 = min(r["start"] for r in records)
    print(f"suite: {wall:.1f} s wall ({last})")
    for proc in sorted({r["process"] for r in records}):
        mine = [r for r in records if r["process"] == proc]
        end = max(r["start"] + r["seconds"] for r in mine) - t0
        print(f"  {proc}: {len(mine)} tests, busy {sum(r['seconds'] for r in mine):.1f} s, "
              f"last test ended {end:.1f} s after the first began")
    parts = split(records)
    total = sum(p["seconds"] for p in parts.values())
    for name, p in parts.items():
        print(f"{name:>17s}: {p['tests']:5d} tests, {p['seconds']:7.1f} s "
              f"({p['seconds'] / total:.0%}), {p['seconds'] / WORKERS:6.1f} s on {WORKERS} "
              f"processes")
    print(f"floor: the in-process tests alone, {parts['in-process']['seconds'] / WORKERS:.1f} s "
          f"on {WORKERS} processes (every process-starting test taking no time)")
    for name, p in parts.items():
        print(f"largest files, {name}:")
        for f, s in p["files"].most_common(a.top):
            print(f"  {s:6.1f} s  {f}")


if __name__ == "__main__":
    main()
