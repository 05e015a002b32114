"""Regenerate Table 4 with aeroshell's nominal and 3 sigma columns (docs/sizing.md, "Sizing to
percentiles"): the block between the BEGIN and END markers named after this script (not a
``generated:`` block: those are ``regenerate_studies.py``'s, from the stored study results)
and ``docs/table4_dispersed.json``.

``python docs/regenerate_table4_dispersed.py [--samples 1000] [--seed 1] [--robust-samples 16]
[--workers 1]``: the MSL case's nominal optimum (its GA, the case's seed), that optimum at the
99.87th percentile of ``--samples`` dispersed flights, the robust optimum (the GA under the
dispersed constraints on ``--robust-samples`` common-random-number samples) and it at the
99.87th percentile of the same ``--samples`` flights. The 3 sigma column is the robust
design's where the nominal optimum is not feasible at 3 sigma, else the nominal optimum's
(the block says which). The dispersed flights fly the Apollo entry guidance built on each
design's nominal (MSL flew it); the nominal column is the mass-optimal open-loop flight, as
the paper sizes. Then the human
case (its GA, the case's seed): the nominal optimum and the robust optimum, each with the
dispersed flights unguided and Apollo-guided (``--guidance``), at the 99.87th percentile: the
payload, the fraction that never lands softly, the probability of exceeding the crew limit,
the crew ratio at 3 sigma (the second block, ``BEGIN regenerate_table4_dispersed.py human``).
``--only table4`` or ``--only human`` regenerates one block.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "docs"))

from _blocks import cpu, write_block  # noqa: E402  (docs/_blocks.py)
from aeroshell.sizing import flight_sizing as fs  # noqa: E402
from aeroshell.sizing import optimise as op  # noqa: E402
from aeroshell.sizing import paper_tables as pt  # noqa: E402
from aeroshell.sizing import percentile_sizing as ps  # noqa: E402
from aeroshell.studies import dispersed_sizing as ds  # noqa: E402

DOC = ROOT / "docs" / "sizing.md"
OUT = ROOT / "docs" / "table4_dispersed.json"
BEGIN = "<!-- BEGIN regenerate_table4_dispersed.py -->"
END = "<!-- END regenerate_table4_dispersed.py -->"
HBEGIN = "<!-- BEGIN regenerate_table4_dispersed.py human -->"
HEND = "<!-- END regenerate_table4_dispersed.py human -->"


def compute(samples: int, seed: int, robust_samples: int, workers: int,
            guidance: str = "apollo") -> dict:
    problem = fs.load("msl")
    opts = op.GAOptions(**problem.ga, workers=workers, progress=False)
    t0 = time.perf_counter()
    res = fs.size_case(problem, opts)
    x_nom = [res.optimum.x[v.name] for v in problem.variables]
    t_ga = time.perf_counter() - t0
    nom3, t_nom3 = ds.size_dispersed(problem, x_nom, samples, ps.THREE_SIGMA, seed,
                                     workers=workers, guidance=guidance)
    t0 = time.perf_counter()
    best, x_rob = ds.size_robust(problem, op.GAOptions(**problem.ga, workers=workers,
                                                       progress=False, initial=(tuple(x_nom),)),
                                 n_samples=robust_samples, seed=seed, guidance=guidance)
    t_rob = time.perf_counter() - t0
    rob3, t_rob3 = ds.size_dispersed(problem, list(x_rob), samples, ps.THREE_SIGMA, seed,
                                     workers=workers, guidance=guidance)
    free3, _ = ds.size_dispersed(problem, x_nom, samples, ps.THREE_SIGMA, seed,
                                 workers=workers, guidance="none")

    def deploy(x, g="none"):
        summ = ps.fly(*ds.guided_problem(problem, x, g))[1].summary
        dep = summ.get("deploy") or {}
        td = summ.get("touchdown") or {}
        return {**{k: dep[k] for k in ("mach", "dynamic_pressure", "altitude_agl", "t")
                   if k in dep}, "touchdown_t": td.get("t")}

    # the 3 sigma column: the nominal optimum where it is feasible at 3 sigma, else the
    # robust optimum (the one designed for it)
    chosen = nom3 if nom3.feasible else rob3
    rows = pt.table4_columns(free3.nominal_ledger.rows(fold_propulsion=True),
                             chosen.ledger.rows(fold_propulsion=True))
    return {"samples": samples, "seed": seed, "robust_samples": robust_samples,
            "workers": workers, "cpu": cpu(), "guidance": guidance,
            "table": rows,
            "column_3sigma": "nominal optimum" if chosen is nom3 else "robust optimum",
            "chosen_nominal_rows": chosen.nominal_ledger.rows(fold_propulsion=True),
            "chosen_loads": {"loads_nominal": chosen.loads_nominal,
                             "loads_design": chosen.loads_design},
            "guided_nominal_rows": nom3.nominal_ledger.rows(fold_propulsion=True),
            "robust_nominal_rows": rob3.nominal_ledger.rows(fold_propulsion=True),
            "nominal_optimum_unguided_at_3sigma": {
                "payload": free3.payload, "feasible": free3.feasible,
                "binding": free3.as_dict()["binding"], "p_violation": free3.p_violation},
            "nominal_optimum_at_3sigma": {
                "payload": nom3.payload, "feasible": nom3.feasible,
                "binding": nom3.as_dict()["binding"], "p_violation": nom3.p_violation},
            "robust_at_3sigma": {"payload": rob3.payload, "feasible": rob3.feasible,
                                 "p_violation": rob3.p_violation,
                                 "loads_nominal": rob3.loads_nominal,
                                 "loads_design": rob3.loads_design},
            "seconds": {"nominal_ga": t_ga, "nominal_samples": t_nom3, "robust_ga": t_rob,
                        "robust_samples": t_rob3},
            "robust_ga_evaluations": best.n_evaluations,
            "design_nominal": dict(zip([v.name for v in problem.variables], x_nom, strict=True)),
            "design_robust": dict(zip([v.name for v in problem.variables], map(float, x_rob),
                                      strict=True)),
            "deploy_nominal": deploy(x_nom), "deploy_robust": deploy(list(x_rob)),
            "deploy_nominal_guided": deploy(x_nom, guidance),
            "deploy_robust_guided": deploy(list(x_rob), guidance)}


def _human_row(r) -> dict:
    crew = next((c for c in r.constraints if c.name == "crew_deceleration"), None)
    return {"payload_nominal": r.payload_nominal, "payload": r.payload,
            "feasible": r.feasible, "binding": r.as_dict()["binding"],
            "p_no_soft_touchdown": r.p_violation.get("terminal_descent", 0.0),
            "p_crew": r.p_violation.get("crew_deceleration", 0.0),
            "crew_ratio": None if crew is None else crew.value, "n": r.n}


def compute_human(samples: int, seed: int, robust_samples: int, workers: int) -> dict:
    """The human case's nominal and robust optima at 3 sigma, unguided and guided."""
    problem = fs.load("human")
    opts = op.GAOptions(**problem.ga, workers=workers, progress=False)
    t0 = time.perf_counter()
    res = fs.size_case(problem, opts)
    x_nom = [res.optimum.x[v.name] for v in problem.variables]
    rows, secs = {}, {"nominal_ga": time.perf_counter() - t0}
    for g in ds.GUIDANCE:
        r, dt = ds.size_dispersed(problem, x_nom, samples, ps.THREE_SIGMA, seed,
                                  workers=workers, guidance=g)
        rows[f"nominal optimum, {g}"] = _human_row(r)
        secs[f"nominal samples, {g}"] = dt
        t0 = time.perf_counter()
        best, x_rob = ds.size_robust(problem, dataclasses.replace(opts, initial=(tuple(x_nom),)),
                                     n_samples=robust_samples, seed=seed, guidance=g)
        secs[f"robust GA, {g}"] = time.perf_counter() - t0
        r, dt = ds.size_dispersed(problem, list(x_rob), samples, ps.THREE_SIGMA, seed,
                                  workers=workers, guidance=g)
        rows[f"robust optimum, {g}"] = _human_row(r)
    return {"samples": samples, "seed": seed, "robust_samples": robust_samples,
            "workers": workers, "cpu": cpu(), "rows": rows, "seconds": secs}


def human_block(d: dict) -> str:
    n = d["samples"]
    lines = [HBEGIN, "",
             "| design, dispersed flights | payload, nominal sizing | payload at 3σ | feasible "
             "at 3σ | P(no soft touchdown) | P(crew limit exceeded) | crew ratio at 3σ |",
             "|---|---:|---:|---|---:|---:|---:|"]
    for name, r in d["rows"].items():
        crew = "—" if r["crew_ratio"] is None else f"{r['crew_ratio']:.2f}"
        lines.append(f"| {name} | {r['payload_nominal']:,.0f} kg | {r['payload']:,.0f} kg "
                     f"({r['payload'] - r['payload_nominal']:+,.0f}) | "
                     + ("yes" if r["feasible"] else f"no ({r['binding']})")
                     + f" | {r['p_no_soft_touchdown']:.1%} | {r['p_crew'] * n:.0f} of {n} | "
                     f"{crew} |")
    s = d["seconds"]
    lines += ["", f"Generated by `python docs/regenerate_table4_dispersed.py [--only human] "
              f"--samples {n} --seed {d['seed']} --robust-samples {d['robust_samples']} "
              f"--workers {d['workers']}` ({d['cpu']}); "
              + ", ".join(f"{k} {v:.1f} s" for k, v in s.items()) + ".", "", HEND]
    return "\n".join(lines)


def _pct(r: dict, key: str) -> str:
    a, b = r["loads_nominal"].get(key), r["loads_design"].get(key)
    return "n/a" if not a or b is None else f"{100 * (b / a - 1):+.1f} %"


def _dep(v: dict) -> str:
    if "dynamic_pressure" not in v:
        return "no deployment"
    alt = f", {v['altitude_agl'] / 1e3:.1f} km above the ground" if "altitude_agl" in v else ""
    return f"{v['dynamic_pressure']:.1f} Pa at Mach {v['mach']:.2f}{alt}"


def _at3(label: str, n: dict) -> str:
    return (f"- {label} at 3σ: payload {n['payload']:.0f} kg, "
            + ("feasible" if n["feasible"] else f"**not feasible** (binding {n['binding']})")
            + f"; {n['p_violation'].get('any', 0):.1%} of its dispersed flights violate a "
            f"constraint ({n['p_violation'].get('terminal_descent', 0):.1%} never reach a "
            "soft touchdown).")


def block(d: dict) -> str:
    n = d["nominal_optimum_at_3sigma"]
    g = d.get("guidance", "none")
    flown = "Apollo-guided" if g == "apollo" else "unguided"
    r = d["robust_at_3sigma"]
    rn = d["robust_nominal_rows"]
    gn, cn = d["guided_nominal_rows"], d["chosen_nominal_rows"]
    c = d["chosen_loads"]
    s = d["seconds"]
    lines = [BEGIN, "",
             pt.table4_markdown(d["table"], "aeroshell nominal (mass-optimal, open loop)",
                                f"aeroshell 3σ ({d['column_3sigma']} at 99.87 %, {flown})"),
             "",
             f"Generated by `python docs/regenerate_table4_dispersed.py --samples "
             f"{d['samples']} --seed {d['seed']} --robust-samples {d['robust_samples']} "
             f"--workers {d['workers']}` ({d['cpu']}; the dispersed flights {flown}, the "
             f"dispersions of docs/studies.md): the nominal GA {s['nominal_ga']:.1f} s, "
             f"{d['samples']} dispersed flights of it {s['nominal_samples']:.1f} s, the robust "
             f"GA ({d['robust_ga_evaluations']} evaluations x {1 + d['robust_samples']} "
             f"flights) {s['robust_ga']:.1f} s, {d['samples']} flights of the robust optimum "
             f"{s['robust_samples']:.1f} s.", "",
             _at3(f"The nominal optimum, {flown},", n),
             _at3("The nominal optimum, unguided (its open-loop bank profile),",
                  d["nominal_optimum_unguided_at_3sigma"]),
             f"- The robust optimum sized nominally: heatshield {rn['heatshield']:.0f}, "
             f"descent propellant {rn['descent_propellant']:.0f}, payload {rn['payload']:.0f}, "
             f"other {rn['other']:.0f} kg; at 3σ {r['payload']:.0f} kg, "
             + ("feasible" if r["feasible"] else "not feasible")
             + f", {r['p_violation'].get('any', 0):.1%} of its {d['samples']} flights "
             "violate a constraint.",
             f"- Design loads ({d['column_3sigma']}, nominal -> 3σ): heat load "
             f"{c['loads_nominal']['heat_load_J_per_cm2']:.0f} -> "
             f"{c['loads_design']['heat_load_J_per_cm2']:.0f} J/cm² "
             f"({_pct(c, 'heat_load_J_per_cm2')}), "
             f"q_max {c['loads_nominal']['q_max']:.0f} -> {c['loads_design']['q_max']:.0f} Pa "
             f"({_pct(c, 'q_max')}), propellant fraction "
             f"{c['loads_nominal'].get('propellant_fraction', 0):.4f} -> "
             f"{c['loads_design'].get('propellant_fraction', 0):.4f}.",
             f"- Parachute deployment (nominal flights, open loop / {flown}): nominal optimum "
             f"{_dep(d['deploy_nominal'])} / {_dep(d['deploy_nominal_guided'])}; robust optimum "
             f"{_dep(d['deploy_robust'])} / {_dep(d['deploy_robust_guided'])}.",
             f"- Each row's change, split into the guidance's (the nominal optimum flown "
             f"{flown}, sized nominally), the design's (the {d['column_3sigma']} against it, "
             "sized nominally) and the 3σ sizing's: " + "; ".join(
                 f"{t['component'].replace('_', ' ')} {t['dispersed'] - t['nominal']:+.0f} kg "
                 f"(guidance {gn[t['component']] - t['nominal']:+.0f}, design "
                 f"{cn[t['component']] - gn[t['component']]:+.0f}, 3σ "
                 f"{t['dispersed'] - cn[t['component']]:+.0f})" for t in d["table"]) + ".",
             "", END]
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--samples", type=int, default=1000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--robust-samples", type=int, default=ds.ROBUST_SAMPLES)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--only", choices=("table4", "human"), default=None)
    a = p.parse_args(argv)
    stored = json.loads(OUT.read_text()) if OUT.exists() else {}
    if a.only in (None, "table4"):
        d = compute(a.samples, a.seed, a.robust_samples, a.workers)
        stored = {**d, "human": stored.get("human")}
        write_block(DOC, BEGIN, END, block(d))
        print(block(d))
    if a.only in (None, "human"):
        h = compute_human(a.samples, a.seed, a.robust_samples, a.workers)
        stored["human"] = h
        write_block(DOC, HBEGIN, HEND, human_block(h))
        print(human_block(h))
    OUT.write_text(json.dumps(stored, indent=1, default=float) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
