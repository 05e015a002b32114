"""What the trajectory's fixed step costs ``paper-trades``, and what a coarser one would change
(issue 20: "paper-trades < 60 s on 2 cores, with identical optima").

    python benchmarks/paper_trades_step.py [--dt 0.2 0.4] [--every 9] [--rounds 2]
                                           [--study DT [--workers 2]] [--csv PATH]

The paper's case files fly RK4 at a fixed 0.2 s (``dt`` in ``studies/cases/paper_*.toml``; the
gravity turn's own default is 0.2 s too), and the steps are most of an evaluation's kernel
time, which alone is about the 60 s (``bench_evaluation.py``). For each step of ``--dt``
(seconds: the study setting ``dt_s``, given to the flight and to its gravity turn), in one
process with the CPU named:

1. **the step's own effect on the answer**: every stored optimum of the CSV (default
   ``docs/studies_results/paper-trades.csv``) flown and sized again at its stored design, no
   GA. The payload's largest and median change from the stored one (kg, and as a fraction of
   the entry mass), the cases whose change exceeds 0.1 % of the entry mass, and feasibility
   flips. At the case files' 0.2 s this is the reproduction check (0 kg, none).
2. **the step's cost and its effect through the GA**: one GA run (the case's own seed) of
   every ``--every``-th case (9 of the 81 by default) at each step. The cost on the same
   designs at every step (those the first step's GA runs evaluated, flown at each step,
   ``--rounds`` rounds with the steps in turn, the best of each): the thread CPU a design,
   its speed against the first step's and the whole study's wall at perfect efficiency on
   two cores (its 87 480 evaluations: three restarts of 24 x 15 per case). Then each
   optimum's payload against the first step's, as a fraction of the entry mass. A GA
   compares payloads, so a change in the last bits can send it down another path and land
   it like another seed (docs/studies.md, "Reproduction test": seeds spread by up to 3 %):
   this column says how far the optima move, not how wrong either is.
3. with ``--study DT``: the whole study at that step (the study setting ``dt_s``) on
   ``--workers`` loky workers from an empty temporary folder, its wall as ``aeroshell
   study`` would take it, and every optimum against the stored one.

It changes no file: the steps are the study setting ``dt_s``. The shipped study keeps 0.2 s
(its results are the stored ones); this benchmark measures the trade a coarser step would make.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)

TARGET_S, CORES = 60.0, 2
BASE_DT = 0.2  # s: the case files' step, the stored results'


def problems_at(cases, dt: float) -> dict:
    """Every case's problem flown at ``dt`` (s): the study setting ``dt_s``, the flight's and
    the gravity turn's step (:func:`aeroshell.studies.sizing_cases.problem`); at
    :data:`BASE_DT` the case files' own problem (bit for bit the stored results)."""
    from aeroshell.studies import sizing_cases

    out = {}
    for c in cases:
        s = dict(c.settings)
        s.pop("restarts", None)
        if dt != BASE_DT:
            s["dt_s"] = dt
        out[c.case_id] = sizing_cases.problem(s)
    return out


def _fly_stored(problems: dict, rows, dt: float) -> list[tuple]:
    """``(case_id, payload kg, feasible, entry mass kg, stored payload, stored feasible)`` of
    each stored design flown at ``dt``."""
    import numpy as np
    from aeroshell.sizing import flight_sizing as fs

    out = []
    for case, r, design in rows:
        p = problems[dt][case.case_id]
        x = np.array([design[v.name] for v in p.variables])
        e = fs.evaluate_design(x, p, keep=True, frame=False)
        pay = float(e.info["ledger"].payload)
        ok = all(c.satisfied for c in e.constraints) and pay > 0
        out.append((case.case_id, pay, ok, float(e.info["ledger"].config.entry_mass),
                    float(r["payload"]), bool(r["feasible"])))
    return out


def _ga(problems: dict, cases, dt: float, designs: list | None = None) -> dict:
    """One GA run per case at ``dt``: ``{case_id: (payload kg, feasible, entry mass kg)}``;
    the designs each GA evaluates appended to ``designs`` as ``(case_id, [x, ...])``."""
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.studies import sizing_cases
    from bench_evaluation import ga_designs  # benchmarks/, on the path

    got = {}
    for case in cases:
        p = problems[dt][case.case_id]
        xs, r = ga_designs(fs, p, sizing_cases.ga_options(p, case.seed))
        if designs is not None:
            designs.append((case.case_id, xs))
        feas = r.optimum.feasible and r.ledger.payload > 0
        got[case.case_id] = (float(r.ledger.payload), bool(feas), float(p.flight.mass))
    return got


def _cpu(problems: dict, designs: list, dt: float) -> tuple[float, int]:
    """Thread CPU (s) of ``evaluate_design`` over ``designs`` flown at ``dt``, and how many
    failed (an error the GA records as a failed design, e.g. a flight that diverged)."""
    from aeroshell.sizing import flight_sizing as fs

    runs = [(problems[dt][cid], xs) for cid, xs in designs]
    failed = 0
    t = time.thread_time()
    for p, xs in runs:
        for x in xs:
            try:
                fs.evaluate_design(x, p, frame=False)
            except (ValueError, ArithmeticError, RuntimeError):
                failed += 1
    return time.thread_time() - t, failed


def _study(dt: float, csv: Path, workers: int) -> None:
    """The whole study at ``dt`` (the study setting ``dt_s``) on ``workers`` loky workers
    from an empty folder: its wall, and every optimum against the stored CSV."""
    import tempfile

    import pandas as pd
    from aeroshell.sizing import executors as ex
    from aeroshell.studies import run as srun
    from aeroshell.studies import study as st
    from aeroshell.studies.store import Store

    base = st.load("paper-trades")
    study = dataclasses.replace(base, fixed={**base.fixed, "dt_s": dt})
    stored = pd.read_csv(csv).set_index("case_id")
    executor = ex.get("joblib", workers)
    with tempfile.TemporaryDirectory(prefix="paper-trades-step-") as tmp:
        t = time.perf_counter()
        try:
            summary = srun.run(study, Path(tmp), executor, progress=False)
        finally:
            executor.close()
        wall = time.perf_counter() - t
        with Store(Path(tmp), study.as_dict()) as store:
            rows = store.rows()
    moves, flips, secs, worst = [], 0, 0.0, None
    for r in rows:
        res, ref = r["result"] or {}, stored.loc[r["case_id"]]
        secs += float(r["seconds"])
        m0 = 1e3 * float(ref["entry_mass_t"])
        pay = float(res.get("payload", math.nan))
        moves.append(abs(pay - float(ref["payload"])) / m0)
        if worst is None or moves[-1] > worst[0]:
            worst = (moves[-1], r["case_id"], pay, float(ref["payload"]))
        flips += bool(res.get("feasible")) != bool(ref["feasible"])
    print(f"\n3. the whole study at dt {dt:g} s (study setting dt_s) on {workers} loky workers "
          f"from an empty folder: {wall:.1f} s wall ({summary.startup_seconds:.1f} s of it "
          f"starting the workers; {secs:.1f} s of case time), {len(rows)} cases, "
          f"{summary.failed} failed; against the stored optima: payload moves of the entry "
          f"mass largest {max(moves):.2%}, median {statistics.median(moves):.2%}, "
          f"{sum(m > 0.01 for m in moves)} above 1 %, {flips} feasibility flips; the largest "
          f"{worst[1]}: {worst[2]:.1f} kg against the stored {worst[3]:.1f} kg")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dt", type=float, nargs="+", default=[BASE_DT, 0.4],
                    help="steps to compare (s; the first is the GA's reference)")
    ap.add_argument("--every", type=int, default=9, help="every N-th case, one GA each")
    ap.add_argument("--rounds", type=int, default=2, help="GA rounds, the steps in turn")
    ap.add_argument("--study", type=float, metavar="DT",
                    help="also run the whole study at this step (s) on --workers workers")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--csv", type=Path,
                    default=ROOT / "docs" / "studies_results" / "paper-trades.csv")
    a = ap.parse_args(argv)
    steps = a.dt + ([a.study] if a.study is not None else [])
    bad = [d for d in steps if not (math.isfinite(d) and 1e-3 <= d <= 5.0)]
    if bad or min(a.every, a.rounds, a.workers) < 1:
        print(f"paper_trades_step: --dt and --study must be in [0.001, 5] s (got {bad}), "
              f"--every, --rounds and --workers >= 1", file=sys.stderr)
        return 2
    from aeroshell.studies import study as st

    print(machine.describe())
    cases = st.expand(st.load("paper-trades"))
    n_study = sum(int(c.settings.get("restarts", 1)) * int(c.settings["population"])
                  * int(c.settings["generations"]) for c in cases)
    problems = {dt: problems_at(cases, dt) for dt in a.dt}
    import pandas as pd
    from paper_trades_seed_spread import stored_designs  # benchmarks/, on the path

    rows = list(stored_designs(pd.read_csv(a.csv)))

    print(f"\n1. the {len(rows)} stored optima flown again at their designs (no GA), "
          f"against the stored payloads")
    print(f"{'dt s':>6s} {'largest kg':>11s} {'median kg':>10s} {'largest of m0':>14s} "
          f"{'> 0.1 % of m0':>14s} {'flips':>6s}")
    for dt in a.dt:
        res = _fly_stored(problems, rows, dt)
        d = [abs(p - ps) for _, p, _, _, ps, _ in res]
        rel = [abs(p - ps) / m0 for _, p, _, m0, ps, _ in res]
        flips = sum(ok != oks for _, _, ok, _, _, oks in res)
        print(f"{dt:6.3g} {max(d):11.2f} {statistics.median(d):10.3f} {max(rel):14.1e} "
              f"{sum(r > 1e-3 for r in rel):14d} {flips:6d}")

    sub = cases[::a.every]
    print(f"\n2. one GA run of every {a.every}th case ({len(sub)} of {len(cases)}); the whole "
          f"study: {n_study} evaluations on {CORES} cores at perfect efficiency")
    designs: list = []
    optima = {a.dt[0]: _ga(problems, sub, a.dt[0], designs)}
    for dt in a.dt[1:]:
        optima[dt] = _ga(problems, sub, dt)
    n = sum(len(xs) for _, xs in designs)
    cpu: dict = {}
    failed: dict = {}
    for _ in range(a.rounds):  # the steps in turn, so that the host's drift hits each alike
        for dt in a.dt:
            c, failed[dt] = _cpu(problems, designs, dt)
            cpu[dt] = min(cpu.get(dt, math.inf), c)
    print(f"{'dt s':>6s} {'ms a design':>12s} {'x speed':>8s} {'study s':>8s} {'< 60 s':>7s} "
          f"{'failed':>7s} {'largest move':>13s} {'median move':>12s} {'flips':>6s}")
    ref = optima[a.dt[0]]
    for dt in a.dt:
        per = cpu[dt] / n
        got = optima[dt]
        moves = [abs(got[k][0] - ref[k][0]) / ref[k][2] for k in got]
        flips = sum(got[k][1] != ref[k][1] for k in got)
        study_s = n_study * per / CORES
        print(f"{dt:6.3g} {per * 1e3:12.3f} {cpu[a.dt[0]] / cpu[dt]:8.2f} {study_s:8.0f} "
              f"{'yes' if study_s < TARGET_S else 'no':>7s} {failed[dt]:7d} {max(moves):12.2%} "
              f"{statistics.median(moves):11.2%} {flips:6d}")
    print(f"ms a design: evaluate_design over the {n} designs the first step's GA runs "
          f"evaluated, flown at each step (thread CPU, best of {a.rounds} rounds in turn; "
          "failed: designs whose evaluation raised, which the GA records as failed); "
          "the move: |the GA optimum's payload - the first step's| / the entry mass, per case "
          "(a path the last bits can change: docs/studies.md, seeds spread up to 3 % of the "
          "payload)")
    if a.study is not None:
        _study(a.study, a.csv, a.workers)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
