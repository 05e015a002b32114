"""How well a paper-trades optimum reproduces: the measurement behind the tolerances of
tests/acceptance/test_paper_trades_reproduce.py (docs/studies.md, "Reproduction test").

    python benchmarks/paper_trades_seed_spread.py [--csv PATH] [--workers 2] [--seeds 1 2]
                                                  [--case CASE_ID ...] [--no-ga]

1. Every stored case of the CSV (default docs/studies_results/paper-trades.csv) re-flown and
   re-sized at its stored design without the GA: the largest deviation of payload (in g and
   as a fraction of the entry mass), heat load and peak q.
2. The GA re-run for the given cases (default the test's four) with the study's case seed
   and with each of ``--seeds``: payload per seed, the stored payload, and the spread.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

#: The CI subset (tests/acceptance/test_paper_trades_reproduce.py: GA_CASES).
CASES = (
    "vehicle=sphere_cone_10m,entry_velocity_kms=4.0,decelerator=iad30,entry_mass_t=40",
    "vehicle=sphere_cone_10m,entry_velocity_kms=4.0,decelerator=srp,entry_mass_t=20",
    "vehicle=sphere_cone_10m,entry_velocity_kms=6.75,decelerator=iad20,entry_mass_t=20",
    "vehicle=ellipsled_10x30,entry_velocity_kms=4.0,decelerator=iad20,entry_mass_t=20",
)


def stored_designs(frame):
    """``(case, design)`` per stored row: the study's case (settings, seed) and its x."""
    from aeroshell.studies import study

    cases = {c.case_id: c for c in study.expand(study.load("paper-trades"))}
    for _, r in frame.iterrows():
        design = {c[2:]: float(r[c]) for c in frame.columns
                  if c.startswith("x_") and r[c] == r[c]}
        yield cases[r["case_id"]], r, design


def _ga(job):
    case_id, seed = job
    from aeroshell.studies import evaluators, study

    case = {c.case_id: c for c in study.expand(study.load("paper-trades"))}[case_id]
    if seed is not None:
        case = study.Case(case.index, case.case_id, case.settings, int(seed))
    t0 = time.perf_counter()
    out = evaluators.size(case)
    return case_id, seed, out["payload"], bool(out["feasible"]), time.perf_counter() - t0


def main(argv=None) -> None:
    import pandas as pd

    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csv", type=Path,
                    default=ROOT / "docs" / "studies_results" / "paper-trades.csv")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seeds", type=int, nargs="*", default=[1, 2])
    ap.add_argument("--case", action="append", help="a case id (default the CI four)")
    ap.add_argument("--no-ga", action="store_true", help="only the re-evaluation")
    a = ap.parse_args(argv)
    from aeroshell.studies import evaluators

    frame = pd.read_csv(a.csv)
    t0 = time.perf_counter()
    worst = {"payload_g": 0.0, "payload_of_m0": 0.0, "heat_load": 0.0,
             "peak_dynamic_pressure": 0.0}
    flips = 0
    for case, r, design in stored_designs(frame):
        out = evaluators.evaluate_stored_design(case.settings, design)
        d = abs(out["payload"] - r["payload"])
        worst["payload_g"] = max(worst["payload_g"], 1e3 * d)
        worst["payload_of_m0"] = max(worst["payload_of_m0"], d / (1e3 * r["entry_mass_t"]))
        for k in ("heat_load", "peak_dynamic_pressure"):
            worst[k] = max(worst[k], abs(out[k] - r[k]) / abs(r[k]))
        flips += bool(out["feasible"]) != bool(r["feasible"])
    print(f"re-evaluated {len(frame)} stored designs in {time.perf_counter() - t0:.1f} s: "
          f"largest payload deviation {worst['payload_g']:.2f} g ({worst['payload_of_m0']:.1e} "
          f"of the entry mass), heat load {worst['heat_load']:.1e} and peak q "
          f"{worst['peak_dynamic_pressure']:.1e} relative; {flips} feasibility flips")
    if a.no_ga:
        return
    from aeroshell.sizing import executors

    stored = frame.set_index("case_id")
    jobs = [(c, s) for c in (a.case or CASES) for s in (None, *a.seeds)]
    ex = executors.get("serial" if a.workers == 1 else "joblib", a.workers)
    got = {}
    try:
        for _, (cid, seed, p, feas, sec) in ex.map(_ga, jobs):
            got.setdefault(cid, {})[seed] = (p, feas, sec)
    finally:
        ex.close()
    print("| case | stored (kg) | study seed | " + " | ".join(f"seed {s}" for s in a.seeds)
          + " | spread | largest deviation from stored |")
    print("|---|---|---|" + "---|" * len(a.seeds) + "---|---|")
    for cid in a.case or CASES:
        ref = float(stored.loc[cid, "payload"]) if cid in stored.index else float("nan")
        ps = [got[cid][s][0] for s in (None, *a.seeds)]
        spread = max(ps) - min(ps)
        dev = max(abs(p - ref) for p in ps)
        print(f"| {cid} | {ref:.1f} | " + " | ".join(f"{p:.1f}" for p in ps)
              + f" | {spread:.0f} kg ({spread / ref:.2%}) | {dev:.0f} kg ({dev / ref:.2%}) |")
    print(json.dumps({k: {str(s): v for s, v in d.items()} for k, d in got.items()}))


if __name__ == "__main__":
    main()
