"""Wall time of the ``aeroshell`` commands users wait for, in fresh processes, beside the
interpreter's own start-up measured in the same run (issue 20).

Each round starts, in turn, ``python -c pass``, ``python -c "import numpy"`` and every
command of every aeroshell under test, each as a fresh process (output to /dev/null), and
times it by the wall clock of this process; after ``--rounds`` rounds it prints, per
command, the best and the median wall time with the spread (max - min), the ratio of the
best to the best ``import numpy`` (the floor every command pays) and the target of issue 20.
A third baseline, ``numba + one cached kernel`` (:mod:`_numba_floor`), is numba's own
start: its import and its CPU target's initialisation, which a kernel loaded from the cache
pays too, and in which numba's BLAS check imports ``scipy.linalg``; it ends with
``os._exit`` as the console does (the interpreter's teardown of numba is another 0.3-0.5 s).
The fourth, ``the same after import aeroshell``, is the floor of every command that runs a
kernel: the same kernel after the start of the last ``--exe``'s aeroshell
(:mod:`aeroshell.checks.numba_blas` serves numba's BLAS check without ``scipy.linalg``; the
arithmetic pinned). The ``/floor`` column is each line's best over this floor's best.
Interleaving the rounds makes a load change on a shared machine hit every line alike. One
untimed warm-up round first (the numba cache is loaded, not compiled, in the timed rounds:
run once before if the cache is cold). Then, per command, which of trimesh, pandas and
scipy.spatial and scipy.linalg the command imported (one run through ``aeroshell.cli.main``).

``--exe LABEL=COMMAND`` (repeatable) names the aeroshells to time: a console script
(``before=/path/venv/bin/aeroshell``) or ``python -m aeroshell.cli`` with the interpreter
and the ``PYTHONPATH`` of this process (the default, ``this``: the checkout this file is
in). Several give a before/after table in one run.

Run: ``python benchmarks/bench_commands.py [--rounds 9] [--exe before=...] [--exe after=...]``
(about 1 min with two aeroshells).
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)

ROOT = Path(__file__).resolve().parents[1]

#: The commands and their targets (s, warm numba cache; issue 20).
COMMANDS = (
    ("aero sphere_cone_10m", 1.2),
    ("fly pathfinder", 1.0),
    ("size msl", 1.5),
    ("--help", 0.5),
)

#: The floor of the ``/floor`` column.
FLOOR = "the same after import aeroshell"

HEAVY = ("trimesh", "pandas", "scipy.spatial", "scipy.linalg")

_IMPORTS = r"""
import contextlib, io, json, sys
from aeroshell import cli
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    try:
        rc = cli.main(sys.argv[1:])
    except SystemExit as exc:
        rc = exc.code
print(json.dumps([rc, [m for m in HEAVY if m in sys.modules]]))
""".replace("HEAVY", repr(HEAVY))


def _env(prefix: list[str]) -> dict:
    """``python -m aeroshell.cli``: this checkout first on ``PYTHONPATH``; a console script:
    no ``PYTHONPATH`` (it runs the aeroshell installed beside it)."""
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    if len(prefix) > 1:
        env["PYTHONPATH"] = str(ROOT)
    return env


def _python_of(prefix: list[str]) -> str:
    """The interpreter of ``python -m ...`` or of a console script (its ``#!`` line)."""
    if len(prefix) > 1:
        return prefix[0]
    with open(prefix[0]) as fh:
        return fh.readline()[2:].strip()


def _wall(argv: list[str], env: dict) -> float:
    t = time.perf_counter()
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                   cwd="/", check=False)
    return time.perf_counter() - t


def _where(prefix: list[str]) -> str:
    """The aeroshell package a command prefix runs (its ``__file__``)."""
    out = subprocess.run([_python_of(prefix), "-c", "import aeroshell; print(aeroshell.__file__)"],
                         capture_output=True, text=True, env=_env(prefix), cwd="/")
    return out.stdout.strip() or out.stderr.strip()[-200:]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--exe", action="append", default=[], metavar="LABEL=COMMAND")
    ap.add_argument("--json", default=None, metavar="PATH", help="write the figures here")
    a = ap.parse_args(argv)
    exes = {}
    for item in a.exe or ["this=" + f"{sys.executable} -m aeroshell.cli"]:
        label, _, command = item.partition("=")
        exes[label] = shlex.split(command)
    print(machine.describe())
    for label, prefix in exes.items():
        print(f"{label}: {' '.join(prefix)} -> {_where(prefix)}")
    bare = {"PATH": os.environ.get("PATH", "")}
    floor = (f"import sys; sys.path.insert(0, {str(Path(__file__).resolve().parent)!r}); "
             "import _numba_floor, os; _numba_floor.one(1.0); os._exit(0)")
    last = list(exes.values())[-1]  # the floor after the last aeroshell's start
    lines = {"python -c pass": ([sys.executable, "-c", "pass"], bare),
             "python -c 'import numpy'": ([sys.executable, "-c", "import numpy"], bare),
             "numba + one cached kernel": ([sys.executable, "-c", floor], dict(os.environ)),
             FLOOR: ([_python_of(last), "-c", "import aeroshell; " + floor], _env(last))}
    for label, prefix in exes.items():
        for cmd, _ in COMMANDS:
            lines[f"{label}: aeroshell {cmd}"] = ([*prefix, *cmd.split()], _env(prefix))
    for argv_, env in lines.values():  # warm-up: caches, page cache, .pyc
        _wall(argv_, env)
    times: dict[str, list[float]] = {k: [] for k in lines}
    for _ in range(a.rounds):
        for k, (argv_, env) in lines.items():
            times[k].append(_wall(argv_, env))
    numpy_best = min(times["python -c 'import numpy'"])
    floor_best = min(times[FLOOR])
    targets = {f"{label}: aeroshell {cmd}": t for label in exes for cmd, t in COMMANDS}
    print(f"\nwall time of a fresh process, {a.rounds} rounds, interleaved "
          f"(load average after: {', '.join(f'{x:.1f}' for x in os.getloadavg())})")
    print(f"{'':44s} {'best':>7s} {'median':>7s} {'spread':>7s} {'/numpy':>7s} {'/floor':>7s} "
          f"{'target':>8s}")
    figures = {}
    for k, v in times.items():
        best, med, spread = min(v), statistics.median(v), max(v) - min(v)
        tgt = targets.get(k)
        mark = "" if tgt is None else (f"< {tgt:.1f}" if best < tgt else f"MISS {tgt:.1f}")
        print(f"{k:44s} {best:6.3f}s {med:6.3f}s {spread:6.3f}s {best / numpy_best:6.2f}x "
              f"{best / floor_best:6.2f}x {mark:>8s}")
        figures[k] = {"best": best, "median": med, "max": max(v), "min": min(v),
                      "target": tgt, "runs": v}
    print("\nheavy modules imported (one run through aeroshell.cli.main):")
    for label, prefix in exes.items():
        python = _python_of(prefix)
        for cmd, _ in COMMANDS:
            if cmd == "--help":
                continue
            out = subprocess.run([python, "-c", _IMPORTS, *cmd.split()], capture_output=True,
                                 text=True, env=_env(prefix), cwd="/")
            try:
                rc, heavy = json.loads(out.stdout.strip().splitlines()[-1])
            except (ValueError, IndexError):
                rc, heavy = "?", [out.stderr.strip()[-200:]]
            print(f"  {label}: aeroshell {cmd:24s} exit {rc}: {', '.join(heavy) or 'none'}")
            figures[f"{label}: aeroshell {cmd}"]["heavy"] = heavy
    if a.json:
        Path(a.json).write_text(json.dumps({"machine": machine.describe(), "rounds": a.rounds,
                                            "figures": figures}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
