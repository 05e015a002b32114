"""Compiling the numba kernels before the command that calls them, in a second process.

Every kernel is compiled the first time it is called and kept in numba's cache
(``NUMBA_CACHE_DIR``, else ``__pycache__`` beside the sources); later runs load it in a
fraction of a second. On a new machine the first command pays the compile: the flight
kernel (:func:`aeroshell.trajectory.eom.integrate`, one large function with the right-hand
side inlined) takes 13 s of one core, the guided flight's loop 4 s more, the panel and heating
kernels 2 s each. A single process compiles them one after the other while the second core
idles.

``aeroshell demo`` therefore starts a child process at its start (:func:`background`) that
compiles the flight kernel when the cache lacks it (and ends at once when it has it), builds
its meshes, aerodynamics, trim lines, heating and browser page meanwhile, and waits for the
child before its first flight, which then loads the kernel from the cache. ``.ci/run`` runs
``python -m aeroshell.precompile --jobs 2`` before the suite: the groups below over two
processes.

Each group compiles its kernels by calling them as the commands do (the same argument
types, so the same cached specialisations); a group that fails only costs the command its
own compile later, so a failure here is reported and never fatal.

    python -m aeroshell.precompile [--jobs N] [GROUP ...]

(groups: flight, guided, surface, free-molecular, crew; all by default)
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from collections.abc import Callable


def _flight() -> None:
    """The flight kernel and the atmosphere's table evaluation (``fly pathfinder``)."""
    from aeroshell.trajectory import flight_case, fly

    fly.fly(flight_case.load("pathfinder"), history="columns")


def _guided() -> None:
    """The guided flight's loop (``fly msl --guidance apollo``; the flight kernel first)."""
    from aeroshell.studies import landing
    from aeroshell.trajectory import flight_case, fly

    fly.fly(landing.guided(flight_case.load("msl"), "apollo"), history="columns")


def _baseline_mesh():
    """The baseline case's 10 m sphere-cone, coarse (1 m edges): a mesh to call kernels on."""
    from aeroshell import cases
    from aeroshell.geometry import shapes

    return shapes.build(cases.load("baseline").vehicles["sphere_cone_10m"].shape, max_edge=1.0)


def _surface() -> None:
    """The panel and surface-heating kernels on the baseline sphere-cone (``demo``'s calls)."""
    import math

    from aeroshell.aero import heating as ht
    from aeroshell.aero.table import build_table

    mesh = _baseline_mesh()
    build_table(mesh, (0.0, 10.0), (0.0,), (10.0, math.inf))
    ht.surface_heating(mesh, 1.0e-3, 5000.0, math.radians(-19.3), 0.0,
                       ht.HeatingOptions(regime="turbulent"), warn=False)


def _free_molecular() -> None:
    """The free-molecular face sums (``view --model free-molecular``, the databases' Kn axis)."""
    import math

    from aeroshell.aero import free_molecular as fm

    fm.sweep(_baseline_mesh(), [0.0, math.radians(10.0)], flows=(fm.FreeMolecularFlow(20.0),))


def _crew() -> None:
    """The crew limit's levels and time-above kernels (``size human``)."""
    import numpy as np

    from aeroshell.sizing import constraints

    constraints.crew_deceleration(np.array([0.0, 1.0, 2.0]), np.array([0.0, 3.0, 0.0]))


#: Group name -> the function that compiles its kernels by calling them.
GROUPS: dict[str, Callable[[], None]] = {"flight": _flight, "guided": _guided,
                                         "surface": _surface, "free-molecular": _free_molecular,
                                         "crew": _crew}
#: Groups that must run after another in the same process (they call its kernel).
_AFTER = {"guided": "flight"}
#: Rough compile seconds of each group from an empty cache (AMD EPYC Zen 3; the crew group's
#: kernels since the twelfth pass: 3.1-4.3 s on Zen 5), to deal the groups over the processes.
_COST = {"flight": 14.0, "guided": 4.0, "surface": 5.0, "free-molecular": 3.0, "crew": 4.0}


def flight_kernel_cached() -> bool:
    """Whether numba's cache holds a compiled flight kernel for these sources (True when it
    cannot tell: then nothing is started that might only repeat the work)."""
    try:
        from aeroshell.trajectory import eom

        return bool(eom.integrate._cache._cache_file._load_index())  # numba's own index
    except Exception:  # noqa: BLE001 - numba internals moved: assume cached
        return True


def _spawn(args: list[str], **kw) -> subprocess.Popen:
    """``python -m aeroshell.precompile ARGS`` compiling the kernels of *this* aeroshell.

    numba keys its cache by the source file's path, so the child must import the same copy:
    ``-m`` puts the working folder first on ``sys.path``, and a user in a source checkout with
    aeroshell installed (the README's commands) would have the child compile the checkout's
    kernels while the parent runs the installed ones. The child runs in the folder holding
    this package (``site-packages`` or the checkout), with ``NUMBA_CACHE_DIR`` made absolute."""
    import aeroshell

    env = os.environ.copy()
    if env.get("NUMBA_CACHE_DIR"):
        env["NUMBA_CACHE_DIR"] = os.path.abspath(env["NUMBA_CACHE_DIR"])
    root = os.path.dirname(os.path.dirname(os.path.abspath(aeroshell.__file__)))
    return subprocess.Popen([sys.executable, "-m", "aeroshell.precompile", *args], cwd=root,
                            env=env, **kw)


class Background:
    """A child process compiling ``groups`` (:func:`background`); :meth:`wait` blocks until it
    ends (its output is discarded: a failure only means the caller compiles for itself).
    Used as a context manager, a child still running at the exit is stopped."""

    def __init__(self, groups: tuple[str, ...]):
        self.groups = groups
        self.proc = None
        if groups:
            self.proc = _spawn(["--quiet", "--if-cold", *groups], stdin=subprocess.DEVNULL,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def wait(self) -> None:
        if self.proc is not None:
            self.proc.wait()

    def __enter__(self) -> Background:
        return self

    def __exit__(self, *exc) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


def background(groups: tuple[str, ...] = ("flight",)) -> Background:
    """Start a child process that compiles ``groups`` if the flight kernel is not cached (it
    looks, and ends at once if it is): ``with background() as bg: ...; bg.wait(); <fly>``.
    The child starts before this process has imported numba, so the look costs this process
    nothing. ``AEROSHELL_BACKGROUND_COMPILE=0`` in the environment starts nothing (each kernel
    then compiles where it is first called: ``benchmarks/bench_first_demo.py``'s baseline)."""
    if os.environ.get("AEROSHELL_BACKGROUND_COMPILE", "1") == "0":
        return Background(())
    return Background(tuple(groups))


def _run_groups(groups: list[str], quiet: bool) -> int:
    failed = 0
    for name in groups:
        t0 = time.perf_counter()
        try:
            GROUPS[name]()
        except Exception as exc:  # noqa: BLE001 - reported; the command compiles for itself
            failed += 1
            print(f"precompile: {name} failed ({type(exc).__name__}: {exc})", file=sys.stderr)
            continue
        if not quiet:
            print(f"precompile: {name} in {time.perf_counter() - t0:.1f} s", flush=True)
    return 1 if failed else 0


def _jobs(groups: list[str], n: int) -> list[list[str]]:
    """``groups`` dealt over at most ``n`` processes: a group in the process of its
    prerequisite, after it; the costliest chain first, each to the least loaded process."""
    chains: list[list[str]] = []
    for g in sorted(groups, key=lambda g: g in _AFTER):  # prerequisites first
        before = _AFTER.get(g)
        chain = next((c for c in chains if before in c), None)
        if chain is not None:
            chain.append(g)
        else:
            chains.append([g])
    chains.sort(key=lambda c: sum(_COST[g] for g in c), reverse=True)
    jobs: list[list[str]] = [[] for _ in range(max(1, min(n, len(chains))))]
    load = [0.0] * len(jobs)
    for c in chains:
        k = load.index(min(load))
        jobs[k].extend(c)
        load[k] += sum(_COST[g] for g in c)
    return jobs


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m aeroshell.precompile",
                                 description="compile aeroshell's numba kernels into the cache")
    ap.add_argument("groups", nargs="*", metavar="GROUP",
                    help=f"what to compile: {', '.join(GROUPS)} [all]")
    ap.add_argument("--jobs", type=int, default=1, help="processes [1]")
    ap.add_argument("--quiet", action="store_true", help="print nothing but failures")
    ap.add_argument("--if-cold", action="store_true",
                    help="do nothing if the flight kernel is already cached")
    args = ap.parse_args(argv)
    groups = args.groups or list(GROUPS)
    bad = [g for g in groups if g not in GROUPS]
    if bad or not 1 <= args.jobs <= 64:
        what = (f"GROUP must be one of {', '.join(GROUPS)}, got {bad[0]!r}" if bad
                else f"--jobs must be 1..64, got {args.jobs}")
        print(f"precompile: {what}", file=sys.stderr)
        return 2
    if args.if_cold and flight_kernel_cached():
        return 0
    for g in list(groups):  # a group's prerequisite comes with it
        if _AFTER.get(g) and _AFTER[g] not in groups:
            groups.insert(groups.index(g), _AFTER[g])
    jobs = _jobs(groups, args.jobs)
    if len(jobs) == 1:
        return _run_groups(jobs[0], args.quiet)
    flag = ["--quiet"] if args.quiet else []
    procs = [_spawn([*flag, *j]) for j in jobs]
    return max(p.wait() for p in procs)


if __name__ == "__main__":
    sys.exit(main())
