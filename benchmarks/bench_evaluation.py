"""The sizing GA's evaluation of one MSL design, three ways in this process, and the import
cost of the flying and sizing modules (issue 20).

Prints, with the machine (CPU model, family, model) and its measured clock
(:mod:`roof`: integer xor-add chain), for 40 random designs of the built-in ``msl`` case:

* ``DataFrame history``: fly with the pandas history (the path before), size, constrain;
* ``columns history``: :func:`aeroshell.sizing.flight_sizing.evaluate_design` (numpy columns);
* ``fly, no history``: the flight alone without any history (the floor of the others);

each as best and median thread CPU per evaluation over ``--repeats`` passes (the three in
turn, so that load drifts hit all alike), their ratios, and cycles per evaluation at the
measured clock (the evaluation is one serial chain: the clock is its roof). Then the 360
designs that ``aeroshell size msl``'s GA (24 x 15, seed 1) evaluates, which fly further than
random ones (to touchdown, with the descent's thrust iteration): ``evaluate_design`` over them
and the part of it spent in the kernel calls (``eom.integrate``, numba's dispatch included),
the rest being Python around the kernel; and those designs' entry segments (each flight's
first kernel call) flown one call each and as one ``integrate_batch`` call on one and two
threads, with their final states compared bit for bit (the population as a batch). Then the
same over one GA run of every
``--trade-every``-th case of ``paper-trades`` (9 of its 81), and what it gives the whole study
(87 480 evaluations) on two cores: its wall at perfect efficiency, the kernel calls' alone,
and what the 60 s target leaves the Python; the crew limit's time above its levels on those
designs' histories against the form before (the baseline) and numpy's row sums alone.
Then the wall
time of a fresh ``python -c "import ..."`` of ``trajectory.flight_case`` and
``sizing.flight_sizing`` (best and median of ``--imports`` runs), and whether that import
pulls trimesh or scipy.interpolate.

Run: ``python benchmarks/bench_evaluation.py [--repeats 7] [--imports 5] [--trade-every 9]``
(about 70 s).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)
import roof  # noqa: E402  (benchmarks/roof.py)

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--imports", type=int, default=5)
    ap.add_argument("--trade-every", type=int, default=9,
                    help="every N-th paper-trades case, one GA each (0: none)")
    a = ap.parse_args(argv)

    import numpy as np
    from aeroshell.sizing import constraints as cs
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.sizing import ledger as lg
    from aeroshell.trajectory import fly as tfly

    print(machine.describe())
    clock = roof.measure(quick=True)["clock_Hz"]
    p = fs.load("msl")
    lo = np.array([v.lower for v in p.variables])
    hi = np.array([v.upper for v in p.variables])
    xs = list(lo + np.random.default_rng(0).random((40, lo.size)) * (hi - lo))

    def flight(x):
        f = fs.apply(p.flight, p.variables, x)
        return dataclasses.replace(f, jettison=lg.Jettison(p.sizing)) \
            if p.sizing.fly_jettisons else f

    def dataframe(x):  # the evaluation as it was: the pandas history
        res = tfly.fly(flight(x), history=True, stride=5)
        led = lg.size_flight(res, p.sizing)
        return led.payload, [c.value for c in cs.evaluate(res, led, crew=p.crew,
                                                           curve=p.curve, user=p.user)]

    def columns(x):
        e = fs.evaluate_design(x, p)
        return e.objective, [c.value for c in e.constraints]

    def bare(x):
        return tfly.fly(flight(x), history=False).summary["feasible"]

    same = all(dataframe(x) == columns(x) for x in xs)  # also the warm-up
    runs = {"DataFrame history": dataframe, "columns history": columns,
            "fly, no history": bare}
    times = {k: [] for k in runs}
    for _ in range(a.repeats):
        for name, fn in runs.items():
            t = time.thread_time()
            for x in xs:
                fn(x)
            times[name].append((time.thread_time() - t) / len(xs))
    base = min(times["fly, no history"])
    print(f"MSL GA evaluation, {len(xs)} designs x {a.repeats} passes (thread CPU; clock "
          f"{clock / 1e9:.2f} GHz measured); payloads and constraints identical: {same}")
    print(f"{'path':<20s} {'best ms':>8s} {'median ms':>10s} {'x fly alone':>12s} "
          f"{'Mcycles':>8s} {'eval/s/core':>12s}")
    for name, ts in times.items():
        b = min(ts)
        print(f"{name:<20s} {b * 1e3:8.3f} {statistics.median(ts) * 1e3:10.3f} "
              f"{b / base:12.2f} {b * clock / 1e6:8.2f} {1 / b:12.0f}")
    med = {k: statistics.median(v) for k, v in times.items()}
    df, col = min(times["DataFrame history"]), min(times["columns history"])
    print(f"columns against DataFrame: {df / col:.2f} x faster (best), "
          f"{med['DataFrame history'] / med['columns history']:.2f} x (median)")

    _size_msl_designs(fs, op_mod(), p, a.repeats)
    if a.trade_every:
        _trade_designs(fs, a.trade_every, max(1, a.repeats // 2))

    code = ("import sys, time; t = time.perf_counter(); "
            "import aeroshell.trajectory.flight_case, aeroshell.sizing.flight_sizing; "
            "import json; print(json.dumps([time.perf_counter() - t, "
            "'trimesh' in sys.modules, 'scipy.interpolate' in sys.modules]))")
    walls, heavy = [], None
    if a.imports < 1:
        return 0
    for _ in range(a.imports):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             cwd=ROOT, check=True).stdout
        w, tm, si = json.loads(out.strip().splitlines()[-1])
        walls.append(w)
        heavy = (tm, si)
    print(f"import trajectory.flight_case + sizing.flight_sizing: best {min(walls):.3f} s, "
          f"median {statistics.median(walls):.3f} s, max {max(walls):.3f} s over {a.imports} "
          f"fresh interpreters; trimesh imported {heavy[0]}, scipy.interpolate {heavy[1]}")
    return 0


def op_mod():
    from aeroshell.sizing import optimise

    return optimise


def ga_designs(fs, p, options) -> tuple[list, object]:
    """The designs one GA run of ``p`` evaluates (the last, the optimum flown again with its
    history, left out) and the run's ``SizeResult`` (also benchmarks/paper_trades_step.py)."""
    xs = []
    orig = fs.evaluate_design

    def spy(x, problem, keep=False, **kw):
        xs.append(x)
        return orig(x, problem, keep, **kw)

    fs.evaluate_design = spy
    try:
        result = fs.size_case(p, options)
    finally:
        fs.evaluate_design = orig
    return xs[:-1], result


def _kernel_share(fs, runs, repeats: int) -> tuple[float, float, int]:
    """Best thread CPU of ``evaluate_design`` over every ``(problem, designs)`` of ``runs``
    in one pass, and the part of that pass spent in the kernel calls (``eom.integrate``,
    numba's dispatch included), over ``repeats`` passes: ``(total s, kernel s, designs)``."""
    from aeroshell.trajectory import eom

    kernel = [0.0]
    integrate = eom.integrate

    def timed(*args):
        t = time.thread_time()
        out = integrate(*args)
        kernel[0] += time.thread_time() - t
        return out

    best, share = math.inf, 0.0
    for _ in range(repeats):
        kernel[0] = 0.0
        eom.integrate = timed
        try:
            t = time.thread_time()
            for p, xs in runs:
                for x in xs:
                    fs.evaluate_design(x, p, frame=False)
            dt = time.thread_time() - t
        finally:
            eom.integrate = integrate
        if dt < best:
            best, share = dt, kernel[0]
    return best, share, sum(len(xs) for _, xs in runs)


def _size_msl_designs(fs, op, p, repeats: int) -> None:
    """``evaluate_design`` over the designs of ``size msl``'s own GA, and its kernel share."""
    xs, _ = ga_designs(fs, p, op.GAOptions(**p.ga, progress=False))
    best, share, n = _kernel_share(fs, [(p, xs)], repeats)
    print(f"size msl's GA designs ({n}): evaluate_design best {best / n * 1e3:.3f} ms "
          f"({n / best:.0f} evaluations/s), of which the kernel calls {share / n * 1e3:.3f} ms "
          f"({share / best:.0%}; timed in the same pass), Python around them "
          f"{(best - share) / n * 1e3:.3f} ms")
    _batch_population(fs, p, xs, repeats)


def _batch_population(fs, p, xs, repeats: int) -> None:
    """The entry segments of ``xs`` (one flight's first kernel call each, caught on its way to
    ``eom.integrate``) flown one call each, as the evaluations fly them, and as one
    :func:`aeroshell.trajectory.eom_batch.integrate_batch` call on one and on two threads; no
    history either way (the batch keeps none). The issue's "the population flown as a batch
    where that is faster"."""
    import numba
    import numpy as np
    from aeroshell.trajectory import eom
    from aeroshell.trajectory.eom_batch import integrate_batch

    calls = []
    integrate = eom.integrate
    want = [False]  # the next kernel call is an evaluation's first

    def first(*args):
        if want[0]:
            calls.append(args)
            want[0] = False
        return integrate(*args)

    eom.integrate = first
    try:
        for x in xs:
            want[0] = True
            fs.evaluate_design(x, p, frame=False)
    finally:
        eom.integrate = integrate

    def common(c):  # what a batch shares: t0, t_end, dt, the tables and the events
        return c[1:4] + c[5:18] + c[19:26]

    shared = common(calls[0])
    same = [c for c in calls if len(c[18]) == len(calls[0][18]) and all(
        np.array_equal(a, b) for a, b in zip(common(c), shared, strict=True))]
    y0s = np.array([c[0] for c in same])
    ps = np.array([c[4] for c in same])
    banks = np.array([c[18] for c in same])
    t0, t_end, dt = shared[0], shared[1], shared[2]
    tables, heat, events = shared[3:16], shared[16:19], shared[19:23]

    def one_by_one():
        ends = np.empty((len(same), eom.NY))
        out, stats = np.empty((2, eom.NOUT)), np.empty(eom.NSTATS)
        for k in range(len(same)):
            ev_y = np.full((events[0].size, eom.NY + 1), np.nan)
            integrate(y0s[k], t0, t_end, dt, ps[k], *tables, banks[k], *heat, *events, ev_y,
                      out, 1 << 60, stats, ends[k])
        return ends

    def batch():
        return integrate_batch(y0s, t0, t_end, dt, ps, *tables, banks, *heat, *events)[0]

    ref = one_by_one()
    threads = numba.get_num_threads()
    runs = {"one call each": (one_by_one, threads), "batch, 1 thread": (batch, 1),
            "batch, 2 threads": (batch, min(2, threads))}
    times = {name: [] for name in runs}
    ok = True
    try:
        for _ in range(repeats):
            for name, (fn, n_threads) in runs.items():
                numba.set_num_threads(n_threads)
                t = time.perf_counter()
                got = fn()
                times[name].append((time.perf_counter() - t) / len(same))
                ok &= bool(np.array_equal(got, ref))
    finally:
        numba.set_num_threads(threads)
    base = min(times["one call each"])
    print(f"the population as a batch: the entry segments of {len(same)} of size msl's GA "
          f"designs (no history), wall per design, best of {repeats}; the same final states "
          f"bit for bit: {ok}")
    for name, ts in times.items():
        print(f"  {name:<18s} {min(ts) * 1e6:8.1f} us  ({base / min(ts):.2f} x one call each)")


#: ``aeroshell study paper-trades``: its target (s on two cores) and its evaluations (81 cases,
#: each the best of three 24 x 15 GA runs: 87 480, as its results' n_evaluations sum).
TRADES_TARGET_S = 60.0
TRADES_CORES = 2


def _trade_designs(fs, every: int, repeats: int) -> None:
    """The same over one GA run (the case's first seed) of every ``every``-th case of the
    built-in ``paper-trades`` study, and what that gives the whole study on two cores: its
    wall at perfect worker efficiency and the kernel calls' alone, against the 60 s target."""
    from aeroshell.studies import sizing_cases
    from aeroshell.studies import study as st

    s = st.load("paper-trades")
    cases = st.expand(s)
    runs, n_study = [], 0
    for case in cases:
        settings = dict(case.settings)
        n_study += int(settings.pop("restarts", 1)) * int(settings["population"]) * int(
            settings["generations"])
    for case in cases[::every]:
        settings = dict(case.settings)
        settings.pop("restarts", None)
        p = sizing_cases.problem(settings)
        runs.append((p, ga_designs(fs, p, sizing_cases.ga_options(p, case.seed))[0]))
    best, share, n = _kernel_share(fs, runs, repeats)
    per, kern = best / n, share / n
    budget = TRADES_TARGET_S * TRADES_CORES / n_study
    print(f"paper-trades, {len(runs)} of its {len(cases)} cases (every {every}th, one GA "
          f"each, {n} designs): evaluate_design best {per * 1e3:.3f} ms, of which the kernel "
          f"calls {kern * 1e3:.3f} ms ({share / best:.0%}), Python around them "
          f"{(per - kern) * 1e3:.3f} ms")
    left = (f"{(budget - kern) * 1e3:.3f} ms of it for the Python "
            f"({(budget - kern) / (per - kern):.0%} of today's)" if budget > kern else
            "less than the kernel calls alone take")
    print(f"  the whole study ({n_study} evaluations) on {TRADES_CORES} cores at perfect "
          f"efficiency: {n_study * per / TRADES_CORES:.0f} s; the kernel calls alone "
          f"{n_study * kern / TRADES_CORES:.0f} s; the {TRADES_TARGET_S:.0f} s target leaves "
          f"{budget * 1e3:.3f} ms an evaluation, {left}")
    _crew_kernel(fs, runs, repeats)


def _crew_reference_kernels():
    """The crew limit's time above each level as it was computed before the twelfth pass (the
    baseline): every (levels x segments) cell filled branch-free, a division a cell (the
    eighth pass's kernel, vector code), and numpy's row sums of that array."""
    import numpy as np
    from numba import njit

    @njit(cache=False, error_model="numpy")
    def rows(t, g, levels):
        out = np.empty((levels.size, t.size - 1))
        for k in range(levels.size):
            lv = levels[k]
            for i in range(t.size - 1):
                a = g[i] - lv
                b = g[i + 1] - lv
                dt = t[i + 1] - t[i]
                part = (a if a > 0.0 else -b) / (a - b) * dt
                above = dt if b > 0.0 else part
                below = part if b > 0.0 else 0.0 * dt
                out[k, i] = above if a > 0.0 else below
        return out

    def baseline(t, g, levels):
        return np.sum(rows(t, g, levels), axis=1)

    return rows, baseline


def _crew_kernel(fs, runs, repeats: int) -> None:
    """The crew limit's time above its levels (``sizing._crew_kernel.time_above_sorted``) on
    the histories the trade designs above hand it (the first 40 designs of each run), against
    the form before (the baseline: :func:`_crew_reference_kernels`) and against numpy's row
    sums alone of the baseline's cells, each timed just after its cells are made (one add a
    cell: what summing every cell costs, however the cells are made), the three in turn in
    this process; the shipped totals must be the baseline's bit for bit."""
    import numpy as np
    from aeroshell.sizing import _crew_kernel as ck

    calls = []
    shipped = ck.time_above_sorted

    def spy(t, g, levels):
        calls.append((t.copy(), g.copy(), levels.copy()))
        return shipped(t, g, levels)

    ck.time_above_sorted = spy
    try:
        for p, xs in runs:
            for x in xs[:40]:
                fs.evaluate_design(x, p, frame=False)
    finally:
        ck.time_above_sorted = shipped
    if not calls:
        print("crew limit kernel: no trade design has the crew limit")
        return
    rows, baseline = _crew_reference_kernels()
    same = all(np.array_equal(shipped(*c).view(np.int64), baseline(*c).view(np.int64))
               for c in calls)  # also the compile
    n_cells = sum(c[2].size * (c[0].size - 1) for c in calls)

    def sums_alone() -> float:
        """numpy's row sums of each call's cells, timed alone, just after they are made."""
        dt = 0.0
        for c in calls:
            cells = rows(*c)
            t = time.thread_time()
            np.sum(cells, axis=1)
            dt += time.thread_time() - t
        return dt

    def timed(fn):
        def run() -> float:
            t = time.thread_time()
            for c in calls:
                fn(*c)
            return time.thread_time() - t
        return run

    kinds = {"shipped (crossings divide)": timed(shipped), "baseline (before)": timed(baseline),
             "numpy's sums alone": sums_alone}
    times = {k: [] for k in kinds}
    for _ in range(max(3, repeats)):
        for name, fn in kinds.items():
            times[name].append(fn())
    clock = roof.measure(quick=True)["clock_Hz"]
    best = {k: min(v) for k, v in times.items()}
    print(f"crew limit's time above, {len(calls)} calls of the trade designs "
          f"({n_cells / len(calls):.0f} cells each, levels x segments; thread CPU, best of "
          f"{max(3, repeats)}, clock {clock / 1e9:.2f} GHz); the shipped totals the "
          f"baseline's bit for bit: {same}")
    for name, b in best.items():
        print(f"  {name:<28s} {b / len(calls) * 1e6:8.1f} us a call  "
              f"{b * clock / n_cells:5.2f} cycles a cell  "
              f"{best['baseline (before)'] / b:5.2f} x the baseline")


if __name__ == "__main__":
    raise SystemExit(main())
