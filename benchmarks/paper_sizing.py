"""aeroshell beside the paper's Tables 4 and 6 ("This Investigation"): prints the markdown
table of docs/sizing.md.

    python benchmarks/paper_sizing.py [--workers 2] [--n-engines N] [--engine-sizing flown|tw_limit]

The cases' own engine rule (one engine for the thrust flown, docs/sizing.md "One engine rule")
unless ``--n-engines``/``--engine-sizing`` name a labelled alternative (e.g. MSL's eight
engines at T/W 3: ``--n-engines 8 --engine-sizing tw_limit``).
"""

from __future__ import annotations

import argparse
import dataclasses

from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import optimise as op
from aeroshell.sizing import paper_tables as pt

WHY = {
    ("msl", "descent_propellant"): "site +1 km MOLA: from Mach 0.8 at 2.1 km AGL, Δv ≈ 260 m/s",
    ("human", "other"): "~4.7 t in the paper's other systems no equation accounts for",
    ("human", "payload"): "what is left: follows the other-systems gap",
    ("human", "heatshield"): "turbulent peak flux on the mesh (Table 5), Eq. 1 + Eq. 2",
    ("human", "propulsion"): "the case's engine rule (Eq. 8) + Eq. 9 tanks",
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--n-engines", type=int, default=None)
    ap.add_argument("--engine-sizing", choices=("flown", "tw_limit"), default=None)
    a = ap.parse_args()
    over = {k: v for k, v in (("n_engines", a.n_engines), ("engine_sizing", a.engine_sizing))
            if v is not None}
    print("| case | row | paper, kg | aeroshell, kg | difference | note |")
    print("|---|---|---|---|---|---|")
    for case, paper, fold in (("msl", pt.TABLE4, True), ("human", pt.TABLE6, False)):
        p = fs.load(case)
        if over:
            p = dataclasses.replace(p, sizing=dataclasses.replace(p.sizing, **over))
        r = fs.size_case(p, op.GAOptions(**{**p.ga, "workers": a.workers, "progress": False}))
        rows = r.ledger.rows(fold_propulsion=fold)
        for k, v in paper.items():
            d = rows[k] - v
            print(f"| {case} | {k} | {v:.0f} | {rows[k]:.0f} | {d:+.0f} ({d / v:+.1%}) | "
                  f"{WHY.get((case, k), '')} |")
        inp = r.ledger.inputs
        print(f"| {case} | (inputs) | | Q {inp['heat_load_J_per_cm2']:.0f} J/cm², q_max "
              f"{inp['q_max']:.0f} Pa, T/W flown {inp.get('thrust_to_weight_mars', 0):.2f}, "
              f"{p.sizing.n_engines} engine(s) {p.sizing.engine_sizing}, engines "
              f"{r.ledger.masses().get('engines', 0):.0f} kg | "
              f"| {r.optimum.n_evaluations} evaluations, {r.optimum.wall_time:.0f} s |")


if __name__ == "__main__":
    main()
