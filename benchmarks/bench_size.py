"""Speed of `aeroshell size`: evaluations per second and where the time goes.

    python benchmarks/bench_size.py [--population 24 --generations 15]

For the MSL and human cases: the GA run serially (the in-process baseline) and on two worker
processes; prints evaluations per second, the parallel speed-up against the serial run, and
the share of the serial wall time spent in the trajectory, in the sizing (ledger and
constraints) and in the optimiser (pymoo and the bookkeeping around the evaluations).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)
from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import optimise as op


def run(case: str, workers: int, population: int, generations: int) -> dict:
    p = fs.load(case)
    t0 = time.perf_counter()
    r = op.optimise(__import__("functools").partial(fs.evaluate_design, problem=p),
                    [v.lower for v in p.variables], [v.upper for v in p.variables],
                    [v.name for v in p.variables],
                    op.GAOptions(population=population, generations=generations, seed=1,
                                 workers=workers, progress=False,
                                 initial=(tuple(p.flight.bank.bank_deg),)))
    wall = time.perf_counter() - t0
    return {"wall": wall, "evals": r.n_evaluations, "eval_time": r.evaluation_time,
            "traj": r.timing.get("t_trajectory", 0.0), "size": r.timing.get("t_sizing", 0.0),
            "payload": r.objective}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--population", type=int, default=24)
    ap.add_argument("--generations", type=int, default=15)
    a = ap.parse_args()
    print(f"{machine.describe()}; GA {a.population} x {a.generations}")
    # warm the numba caches and the worker pool
    fs.evaluate_design(tuple(fs.load("msl").flight.bank.bank_deg), fs.load("msl"))
    for case in ("msl", "human"):
        s = run(case, 1, a.population, a.generations)
        p = run(case, 2, a.population, a.generations)
        opt = max(s["wall"] - s["eval_time"], 0.0)
        other = max(s["eval_time"] - s["traj"] - s["size"], 0.0)
        print(f"{case}: serial {s['evals']} evaluations in {s['wall']:.1f} s "
              f"({s['evals'] / s['wall']:.1f}/s); 2 workers {p['wall']:.1f} s "
              f"({p['evals'] / p['wall']:.1f}/s, x{s['wall'] / p['wall']:.2f} the serial run)")
        print(f"  serial time shares: trajectory {s['traj'] / s['wall']:.1%}, sizing "
              f"{s['size'] / s['wall']:.1%}, design set-up {other / s['wall']:.1%}, optimiser "
              f"{opt / s['wall']:.1%}; payload serial {s['payload']:.1f} kg, "
              f"parallel {p['payload']:.1f} kg")


if __name__ == "__main__":
    main()
