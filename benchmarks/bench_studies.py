"""Study scaling: one fixed small study on 1 and 2 local workers (joblib) and on a 2-worker
Dask LocalCluster, in one process (ratios against the 1-worker run of the same process).

    python benchmarks/bench_studies.py [--cases 8] [--population 8] [--generations 3]
                                       [--json out.json]

The study: the ``size`` evaluator (retropropulsion, so no panel solution in the setup) on
the blunt body from orbit at ``--cases`` entry masses, each a small GA. Every executor runs
it into a fresh folder; a warm-up case first loads numba's cache and the imports in this
process, and the worker pools' own start-up is part of their wall time (as a user sees it).
Prints wall time, speed-up and efficiency (speed-up / workers), the mean seconds per case
inside the workers, and what a 1000-case study of such cases and of full paper-trades
optimisations (``--case-seconds``, measured by ``aeroshell study paper-trades``) would cost
on N workers at the measured 2-worker efficiency.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)


def _study(n: int, population: int, generations: int):
    from aeroshell.studies import study as st

    masses = [20 + 10 * i for i in range(n)]
    return st.Study(name="bench", evaluate="size", seed=1,
                    fixed={"vehicle": "sphere_cone_10m", "decelerator": "srp",
                           "entry_velocity_kms": 4.0, "population": population,
                           "generations": generations},
                    factors={"entry_mass_t": masses})


def _run(study, kind: str, workers: int, folder: Path) -> dict:
    from aeroshell.sizing import executors
    from aeroshell.studies import run as srun
    from aeroshell.studies.store import Store

    t0 = time.perf_counter()
    ex = executors.get(kind, workers)
    try:
        summary = srun.run(study, folder, ex, progress=False)
    finally:
        ex.close()
    wall = time.perf_counter() - t0
    with Store(folder, study.as_dict()) as store:
        rows = store.rows()
    return {"executor": kind, "workers": workers, "wall": wall, "failed": summary.failed,
            "case_seconds": sum(r["seconds"] for r in rows) / len(rows),
            "payloads": {r["case_id"]: (r["result"] or {}).get("payload") for r in rows}}


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=8)
    ap.add_argument("--population", type=int, default=8)
    ap.add_argument("--generations", type=int, default=3)
    ap.add_argument("--case-seconds", type=float, default=None,
                    help="seconds of one full paper-trades optimisation (for the estimate)")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)

    from aeroshell.studies import evaluators
    from aeroshell.studies import executors as _dask  # noqa: F401 - registers "dask"
    from aeroshell.studies import study as st

    print(machine.describe())
    study = _study(args.cases, args.population, args.generations)
    t0 = time.perf_counter()
    evaluators.size(st.expand(study)[0])  # warm-up: numba cache and imports in this process
    warm = time.perf_counter() - t0
    out = {"warm_up": warm, "runs": []}
    with tempfile.TemporaryDirectory() as tmp:
        for kind, workers in (("serial", 1), ("joblib", 1), ("joblib", 2), ("dask", 2)):
            r = _run(study, kind, workers, Path(tmp) / f"{kind}{workers}")
            out["runs"].append(r)
            print(f"{kind:7s} x{workers}: {r['wall']:7.2f} s wall, {r['case_seconds']:.2f} s "
                  f"per case in the worker, {r['failed']} failed", flush=True)
    base = out["runs"][0]
    same = all(r["payloads"] == base["payloads"] for r in out["runs"])
    print(f"\nsame payloads on every executor: {same}")
    print(f"{'executor':10s} {'workers':>7s} {'wall s':>8s} {'speed-up':>9s} {'efficiency':>10s}")
    for r in out["runs"]:
        r["speedup"] = base["wall"] / r["wall"]
        r["efficiency"] = r["speedup"] / r["workers"]
        print(f"{r['executor']:10s} {r['workers']:7d} {r['wall']:8.2f} {r['speedup']:9.2f} "
              f"{r['efficiency']:10.2f}")
    eff = {r["executor"]: r["efficiency"] for r in out["runs"] if r["workers"] == 2}
    per_case = base["wall"] / args.cases
    print(f"\n1000 cases like these ({per_case:.2f} s each serial), at the measured 2-worker "
          f"efficiency (joblib {eff['joblib']:.2f}, dask {eff['dask']:.2f}; assumed to hold):")
    costs = {}
    for n in (1, 2, 8, 32, 128):
        e = 1.0 if n == 1 else eff["dask"]
        costs[n] = 1000 * per_case / (n * e)
        line = (f"  N = {n:4d}: {costs[n] / 60:8.1f} min (ideal, efficiency 1: "
                f"{1000 * per_case / n / 60:7.1f} min)")
        if args.case_seconds:
            line += f"; 1000 paper-trades optimisations: " \
                    f"{1000 * args.case_seconds / (n * e) / 3600:7.2f} h"
        print(line)
    out.update(same_results=same, cost_1000_cases_s=costs, per_case_serial=per_case)
    for r in out["runs"]:
        r.pop("payloads")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main()
