"""A new user's first ``aeroshell demo`` and ``.ci/run``'s kernel compile, from an empty numba
cache, with and without the second process (issue 20: "a new user's first aeroshell demo
< 20 s ... the same saving in .ci/run").

Each round, in turn and each from its own empty ``NUMBA_CACHE_DIR``:

* ``demo``: ``aeroshell demo`` as a new user runs it (the flight kernel compiled in a second
  process while the demo builds its meshes, aerodynamics and heating: aeroshell.precompile);
* ``demo, one process``: the same with ``AEROSHELL_BACKGROUND_COMPILE=0`` (every kernel
  compiled where it is first called: the baseline);
* ``precompile --jobs 2``: ``python -m aeroshell.precompile --jobs 2``, what ``.ci/run`` runs
  before the suite (every kernel group, over two processes);
* ``precompile --jobs 1``: the same groups one after another (what the suite would compile).

Prints the wall time of each (best, median, spread over ``--rounds``) and the ratios against
its baseline of the same round. ``--exe`` is the aeroshell console script to time (default:
``aeroshell`` beside this interpreter; the README's first command installs it). The demo's
output goes to a temporary folder. Run: ``python benchmarks/bench_first_demo.py [--rounds 3]``
(about 2 min a round).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)


def _wall(argv: list[str], env: dict, cwd: str) -> float:
    t0 = time.perf_counter()
    r = subprocess.run(argv, env=env, cwd=cwd, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed ({r.returncode}): {r.stderr[-500:]}")
    return dt


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--exe", default=str(Path(sys.executable).with_name("aeroshell")),
                    help="the aeroshell console script [beside this python]")
    a = ap.parse_args(argv)
    python = str(Path(a.exe).with_name("python"))
    print(machine.describe())
    print(f"aeroshell: {a.exe}")
    runs = {"demo": ([a.exe, "demo", "--quiet", "-o", "out"], {}),
            "demo, one process": ([a.exe, "demo", "--quiet", "-o", "out"],
                                  {"AEROSHELL_BACKGROUND_COMPILE": "0"}),
            "precompile --jobs 2": ([python, "-m", "aeroshell.precompile", "--quiet", "--jobs",
                                     "2"], {}),
            "precompile --jobs 1": ([python, "-m", "aeroshell.precompile", "--quiet", "--jobs",
                                     "1"], {})}
    times: dict[str, list[float]] = {k: [] for k in runs}
    base = os.environ.copy()
    base.pop("PYTHONPATH", None)
    for _ in range(a.rounds):
        for k, (cmd, extra) in runs.items():
            work = tempfile.mkdtemp(prefix="aeroshell_first_")
            try:
                env = {**base, **extra, "NUMBA_CACHE_DIR": os.path.join(work, "cache")}
                times[k].append(_wall(cmd, env, work))
            finally:
                shutil.rmtree(work, ignore_errors=True)
    print(f"\nwall time from an empty numba cache, {a.rounds} rounds, interleaved (load "
          f"average after: {', '.join(f'{x:.1f}' for x in os.getloadavg())})")
    print(f"{'':24s} {'best':>7s} {'median':>7s} {'spread':>7s} "
          f"{'x baseline (median of rounds)':>30s}")
    pairs = {"demo": "demo, one process", "precompile --jobs 2": "precompile --jobs 1"}
    for k, v in times.items():
        ratio = ""
        if k in pairs:
            r = [x / y for x, y in zip(v, times[pairs[k]], strict=True)]
            ratio = f"{statistics.median(r):.2f} ({min(r):.2f}-{max(r):.2f})"
        print(f"{k:24s} {min(v):6.1f}s {statistics.median(v):6.1f}s {max(v) - min(v):6.1f}s "
              f"{ratio:>30s}")
    med = {k: statistics.median(v) for k, v in times.items()}
    met = "met" if max(times["demo"]) < 20 else "not met"
    print(f"\nfirst demo < 20 s (issue 20): {met} in every round (worst "
          f"{max(times['demo']):.1f} s); .ci/run's compile saves "
          f"{med['precompile --jobs 1'] - med['precompile --jobs 2']:.1f} s (medians)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
