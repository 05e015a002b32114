"""The ellipsled's peak dynamic pressure and its scaling optimum (paper IV.A, IV.C; issue 17/4).

Prints Markdown tables (docs/ellipsled_trades.md quotes them):

1. ``optima``: the stored paper-trades optima (``docs/studies_results/paper-trades.csv``, the
   best feasible decelerator per entry mass and speed where both vehicles have one) re-flown:
   FPA, bank profile, where the peak q occurs (phase, Mach, altitude), heat load, constraints.
2. ``common``: both vehicles flown on the same designs (the blunt optimum's FPA and banks, the
   slender optimum's, lift-up at the blunt's FPA), and the slender body with its L/D or its
   ballistic coefficient set to the blunt's: vehicle physics apart from the optimiser.
3. ``scaling``: the ellipsled at scale 1.0 ... 0.5 (20 t, 20 m IAD, orbit), a small GA
   (12 x 8, seeded with the stored optimum of the nearest scale): mass fractions, peak q, heat
   load, beta; then each optimum re-sized under other readings of Eqs. 3 and 5.
4. ``weights``: both vehicles re-optimised (12 x 8) as shipped and with the TPS doubled (Eq. 1
   at ~3.8 x the heat load): how the optimum's peak q answers the price of heat load.
5. ``frontier``: an FPA x constant-bank grid per vehicle: the spread of peak q among designs
   within 0.01 and 0.02 m0 of the best payload.
6. ``seeds``: the IAD pairs of part 1 re-optimised with four GA seeds (12 x 8 each).

Run from the worktree root: ``python benchmarks/ellipsled_trades.py [PART ...]`` with PART one
of optima, common, scaling, weights, frontier, seeds (all by default; about 6 min on one core;
part ``optima`` writes ``docs/ellipsled_trades_hv.png``). SI inside; q in kPa, heat load in
J/cm^2 in the tables.
"""

from __future__ import annotations

import csv
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from aeroshell.sizing import flight_sizing as fs  # noqa: E402
from aeroshell.sizing import optimise as op  # noqa: E402
from aeroshell.studies import sizing_cases as sc  # noqa: E402

RESULTS = ROOT / "docs" / "studies_results"
BLUNT, SLENDER = "sphere_cone_10m", "ellipsled_10x30"
DECS = ("iad20", "iad30", "iad50", "srp")
#: Paper IV.A: the ellipsled's peak q ~5 % and heat load ~7 % below the blunt body's.
PAPER_Q, PAPER_HEAT = -0.05, -0.07


def _stored(name: str) -> list[dict]:
    with open(RESULTS / name, newline="") as fh:
        return list(csv.DictReader(fh))


def _x(row: dict, problem) -> list[float]:
    return [float(row[f"x_{v.name}"]) for v in problem.variables]


def probe(problem, x) -> dict:
    """Fly and size ``problem`` at design ``x``: payload, feasibility and where the peak q is."""
    e = fs.evaluate_design(list(x), problem, keep=True)
    f, led = e.info["flight"], e.info["ledger"]
    s, h = f.summary, f.history
    i = int(np.argmax(h["dynamic_pressure"].to_numpy()))
    at = h.iloc[i]
    entry = next(p for p in s["phases"] if p["phase"] == "entry")
    cons = {c.name.split(" (", 1)[0]: c for c in e.constraints}
    return {"payload": float(led.payload), "feasible": all(c.satisfied for c in e.constraints),
            "binding": min(cons.values(), key=lambda c: c.margin).name.split(" (", 1)[0],
            "q_max": float(s["peak_dynamic_pressure"]), "q_phase": str(at["phase"]),
            "q_mach": float(at["mach"]), "q_alt": float(at["altitude"]),
            "q_entry": float(entry["peak_dynamic_pressure"]),
            "q_sized": float(led.inputs["q_max"]),
            "t_entry": float(entry["t_end"] - entry["t_start"]),
            "heat_load": float(led.inputs["heat_load_J_per_cm2"]),
            "g": float(s["peak_deceleration_g"]), "reason": s.get("reason", ""),
            "crew": float(cons["crew_deceleration"].margin) if "crew_deceleration" in cons
            else math.nan,
            "q_heat": float(s["peak_heat_rate"]) / 1e4, "history": h,
            "rows": led.rows(), "masses": led.masses(), "q_deploy":
            float(led.inputs.get("q_deploy", math.nan))}


def _settings(vehicle, mass, vel, dec) -> dict:
    return {"vehicle": vehicle, "entry_mass_t": int(mass), "entry_velocity_kms": float(vel),
            "decelerator": dec}


def _best_pairs() -> list[tuple]:
    d = {(r["vehicle"], r["entry_mass_t"], r["entry_velocity_kms"], r["decelerator"]): r
         for r in _stored("paper-trades.csv")}

    def best(v, m, vel):
        c = [d[(v, m, vel, k)] for k in DECS if d[(v, m, vel, k)]["feasible"] == "True"]
        return max(c, key=lambda r: float(r["payload"])) if c else None

    out = []
    for vel in ("4.0", "6.75"):
        for m in ("20", "40", "60", "80", "100"):
            b, s = best(BLUNT, m, vel), best(SLENDER, m, vel)
            if b is not None and s is not None:
                out.append((m, vel, b, s))
    return out


def _banks(row) -> str:
    keys = ("30", "25", "20", "15", "10", "6", "4", "2")
    return "/".join(f"{float(row[f'x_bank_deg_mach_{k}']):.0f}" for k in keys)


def optima() -> None:
    print("## 1. The stored optima re-flown (best feasible decelerator per case)\n")
    print("| case | vehicle | dec. | FPA (deg) | bank M30..M2 (deg) | payload (t) | peak q (kPa) "
          "| q in phase | at Mach | at h (km) | entry (s) | Q (J/cm²) | q̇ (W/cm²) | peak g "
          "| crew margin |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    rq, rh, hv = [], [], {}
    for m, vel, b, s in _best_pairs():
        res = {}
        for row in (b, s):
            p = sc.problem(_settings(row["vehicle"], m, vel, row["decelerator"]))
            r = probe(p, _x(row, p))
            res[row["vehicle"]] = r
            print(f"| {m} t, {vel} km/s | {row['vehicle'][:9]} | {row['decelerator']} | "
                  f"{float(row['x_entry.fpa_deg']):.2f} | {_banks(row)} | "
                  f"{r['payload'] / 1e3:.2f} | {r['q_max'] / 1e3:.2f} | {r['q_phase']} | "
                  f"{r['q_mach']:.1f} | {r['q_alt'] / 1e3:.1f} | {r['t_entry']:.0f} | "
                  f"{r['heat_load']:.0f} | {r['q_heat']:.0f} | {r['g']:.2f} | {r['crew']:.2f} |")
            if vel == "4.0" and m in ("20", "40"):
                hv[(m, row["vehicle"], row["decelerator"])] = r["history"]
        rq.append(res[SLENDER]["q_max"] / res[BLUNT]["q_max"] - 1.0)
        rh.append(res[SLENDER]["heat_load"] / res[BLUNT]["heat_load"] - 1.0)
    print(f"\nMean slender/blunt - 1 over {len(rq)} cases: peak q {np.mean(rq):+.1%} "
          f"(paper {PAPER_Q:+.0%}), heat load {np.mean(rh):+.1%} (paper {PAPER_HEAT:+.0%}); "
          f"peak q per case: {', '.join(f'{v:+.0%}' for v in rq)}\n")
    _averages()
    _figure(hv, ROOT / "docs" / "ellipsled_trades_hv.png")


def _averages() -> None:
    """The mean slender/blunt peak-q and heat-load ratios over other sets of the stored cases
    (the paper does not say over which cases its "on average" runs)."""
    d = {(r["vehicle"], r["entry_mass_t"], r["entry_velocity_kms"], r["decelerator"]): r
         for r in _stored("paper-trades.csv")}
    sets = {"every pair, same decelerator (40)": lambda b, s: True,
            "both feasible, same decelerator": lambda b, s: b["feasible"] == s["feasible"]
            == "True",
            "both feasible, IAD": lambda b, s: b["feasible"] == s["feasible"] == "True"
            and b["decelerator"] != "srp",
            "both feasible, retropropulsion": lambda b, s: b["feasible"] == s["feasible"]
            == "True" and b["decelerator"] == "srp"}
    print("| stored pairs (docs/studies_results/paper-trades.csv) | n | peak q | heat load |")
    print("|---|---|---|---|")
    for name, keep in sets.items():
        rq, rh = [], []
        for (v, m, vel, dec), s in d.items():
            if v != SLENDER:
                continue
            b = d[(BLUNT, m, vel, dec)]
            if keep(b, s):
                rq.append(float(s["peak_dynamic_pressure"]) / float(b["peak_dynamic_pressure"]))
                rh.append(float(s["heat_load"]) / float(b["heat_load"]))
        print(f"| {name} | {len(rq)} | {np.mean(rq) - 1:+.1%} | {np.mean(rh) - 1:+.1%} |")
    print()


def _figure(hv: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    styles = {BLUNT: "-", SLENDER: "--"}
    colours = {"20": "tab:blue", "40": "tab:red"}
    for (m, veh, dec), h in hv.items():
        i = int(np.argmax(h["dynamic_pressure"].to_numpy()))
        ax.plot(h["speed"] / 1e3, h["altitude"] / 1e3, styles[veh], color=colours[m],
                label=f"{m} t {'sphere-cone' if veh == BLUNT else 'ellipsled'} ({dec})")
        ax.plot(h["speed"].iloc[i] / 1e3, h["altitude"].iloc[i] / 1e3, "o", color=colours[m])
    ax.set_xlabel("speed (km/s)")
    ax.set_ylabel("altitude above the 3396 km sphere (km)")
    ax.set_title("Stored optima from orbit (4 km/s); dots: peak dynamic pressure")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"(altitude-speed profiles: {path.relative_to(ROOT)})\n")


def _with_aero(problem, cd_factor=1.0, ld=None):
    a = problem.flight.aero
    cd = np.asarray(a.cd) * cd_factor
    lod = float(np.asarray(a.cl)[0] / np.asarray(a.cd)[0, 0]) if ld is None else ld
    aero = dataclasses.replace(a, cd=cd, cl=np.full_like(np.asarray(a.cl), lod * cd[0, 0]))
    return dataclasses.replace(problem, flight=dataclasses.replace(problem.flight, aero=aero))


def _beta(problem) -> float:
    a = problem.flight.aero
    return problem.flight.mass / (float(np.asarray(a.cd)[0, 0]) * a.area)


def common() -> None:
    print("## 2. The same designs on both vehicles\n")
    print("Peak q in kPa (phase of the peak); `lift-up`: all banks 0 at the blunt optimum's "
          "FPA; slender* rows: the ellipsled with its L/D set to the blunt's 0.30, or its "
          "CD scaled to the blunt's beta.\n")
    pairs = {(m, vel): (b, s) for m, vel, b, s in _best_pairs()}
    cases = [("20", "4.0"), ("40", "4.0"), ("60", "4.0"), ("20", "6.75")]
    print("| case | design | sphere-cone | ellipsled | slender/blunt − 1 | ellipsled L/D 0.30 "
          "| ellipsled at the blunt's β |")
    print("|---|---|---|---|---|---|---|")
    for m, vel in cases:
        b, s = pairs[(m, vel)]
        dec = b["decelerator"]
        pb = sc.problem(_settings(BLUNT, m, vel, dec))
        ps = sc.problem(_settings(SLENDER, m, vel, dec))
        ps_ld = _with_aero(ps, ld=0.30)
        ps_b = _with_aero(ps, cd_factor=_beta(ps) / _beta(pb))
        fpa_b = float(b["x_entry.fpa_deg"])
        designs = {"blunt optimum": _x(b, pb), "slender optimum": _x(s, ps),
                   "lift-up": [fpa_b] + [0.0] * 8, "lift-up, −14°": [-14.0] + [0.0] * 8}
        for name, x in designs.items():
            rb, rs, rl, rbeta = (probe(p, x) for p in (pb, ps, ps_ld, ps_b))

            def cell(r):
                why = r["reason"].split(":", 1)[0].split(" (", 1)[0]
                tag = "" if r["feasible"] or not why else f", {why}"
                return f"{r['q_max'] / 1e3:.2f} ({r['q_phase']}{tag})"

            print(f"| {m} t, {vel} km/s, {dec} | {name} | {cell(rb)} | {cell(rs)} | "
                  f"{rs['q_max'] / rb['q_max'] - 1:+.0%} | {cell(rl)} "
                  f"({rl['q_max'] / rb['q_max'] - 1:+.0%}) | {cell(rbeta)} "
                  f"({rbeta['q_max'] / rb['q_max'] - 1:+.0%}) |")
    a_b, a_s = pb.flight.aero, ps.flight.aero
    cla_b = float(np.asarray(a_b.cl)[0]) * a_b.area
    cla_s = float(np.asarray(a_s.cl)[0]) * a_s.area
    cda_b = float(np.asarray(a_b.cd)[0, 0]) * a_b.area
    cda_s = float(np.asarray(a_s.cd)[0, 0]) * a_s.area
    print(f"\nAnalytic: ballistic pulse at one FPA, q_max ∝ β: {cda_b / cda_s - 1:+.0%} "
          f"(β {20e3 / cda_s:.0f} against {20e3 / cda_b:.0f} kg/m² at 20 t); equilibrium glide, "
          f"q = (m/(C_L A))(g − V²/r): {cla_b / cla_s - 1:+.0%} (C_L A {cla_s:.1f} against "
          f"{cla_b:.1f} m²)\n")


#: The paper's k factors at scale 1 (III.C.2, areas 349.1/83.5 and 593.4/105.8).
K_S, K_B = 2.0447, 2.3683


def _ga(problem, seed, start):
    opts = op.GAOptions(population=12, generations=8, seed=seed, workers=1,
                        executor="serial", progress=False, initial=(tuple(start),))
    return fs.size_case(problem, opts)


def _fractions(r: dict, m0: float) -> dict:
    ms = r["masses"]
    iad = sum(v for k, v in ms.items() if k.startswith("iad_"))
    prop = ms.get("descent_propellant", 0.0) + ms.get("propellant_margin", 0.0)
    return {"structure": ms["heatshield_structure"] / m0, "tps": ms["heatshield_tps"] / m0,
            "backshell": ms["backshell"] / m0, "iad": iad / m0, "propellant": prop / m0,
            "payload": r["payload"] / m0}


def scaling() -> None:
    print("## 3. Photographic scaling (20 t, 20 m IAD, orbit; GA 12 x 8 per scale)\n")
    stored = {float(r["scale"]): r for r in _stored("ellipsled-scaling.csv")}
    scales = (1.0, 0.9, 0.8, 0.7, 0.6, 0.5)
    base = {"vehicle": SLENDER, "entry_mass_t": 20, "entry_velocity_kms": 4.0,
            "decelerator": "iad20"}
    print("| size (m) | k_s | k_b | β (kg/m²) | FPA (deg) | peak q (kPa) | q in phase | "
          "Q (J/cm²) | structure | TPS | backshell | IAD | propellant | payload | payload (t) "
          "| binding |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    optimum, implied = {}, {}
    for s in scales:
        p = sc.problem({**base, "scale": s})
        near = stored[min(stored, key=lambda k: abs(k - s))]
        res = _ga(p, 17, _x(near, p))
        x = [res.optimum.x[v.name] for v in p.variables]
        r = probe(p, x)
        optimum[s] = x
        if s in (1.0, 0.8, 0.6):
            # kg of payload per kg of heatshield (the dry margin): TPS x 1.1 at this design
            bump = probe(sc.problem({**base, "scale": s, "multipliers": {"tps": 1.1}}), x)
            per_kg = (r["payload"] - bump["payload"]) / (0.1 * r["masses"]["heatshield_tps"])
            implied[s] = (r, per_kg)
        f = _fractions(r, 20e3)
        print(f"| {10 * s:g} × {30 * s:g} | {p.sizing.k_structure:.3f} | "
              f"{p.sizing.k_backshell:.3f} | {_beta(p):.0f} | {x[0]:.2f} | "
              f"{r['q_sized'] / 1e3:.2f} | {r['q_phase']} | {r['heat_load']:.0f} | "
              f"{f['structure']:.3f} | {f['tps']:.3f} | {f['backshell']:.3f} | {f['iad']:.3f} | "
              f"{f['propellant']:.3f} | {f['payload']:.3f} | {r['payload'] / 1e3:.2f} | "
              f"{r['binding']}{'' if r['feasible'] else ' (infeasible)'} |")

    print("\nThe same optima re-sized (re-flown: the jettisons follow the masses) under other "
          "readings of Eqs. 3 and 5; payload (t):\n")
    readings = {
        "shipped: k ∝ s (areas ∝ s², the square root)": lambda s: (K_S * s, K_B * s),
        "k fixed at the 10 × 30 m values": lambda s: (K_S, K_B),
        "k ∝ s² (area ratio, no square root)": lambda s: (K_S * s * s, K_B * s * s),
        "k_structure ∝ s, k_backshell fixed": lambda s: (K_S * s, K_B),
        "k_structure ∝ s, k_backshell ∝ s²": lambda s: (K_S * s, K_B * s * s),
    }
    print("| reading | " + " | ".join(f"{10 * s:g} × {30 * s:g}" for s in scales)
          + " | best |")
    print("|---|" + "---|" * (len(scales) + 1))
    for name, k in readings.items():
        pay = []
        for s in scales:
            ks, kb = k(s)
            p = sc.problem({**base, "scale": s, "k_structure": ks, "k_backshell": kb})
            pay.append(probe(p, optimum[s])["payload"] / 1e3)
        best = scales[int(np.argmax(pay))]
        print(f"| {name} | " + " | ".join(f"{v:.2f}" for v in pay)
              + f" | {10 * best:g} × {30 * best:g} |")
    print("\nPaper-implied (IV.C: 4.2 t, 21 %, at 10 × 30 m; 8.4 t, 42 %, read at 8 × 24 m and, "
          "as a check, at 6 × 18 m), with aeroshell's other masses (IAD, propulsion, RCS) "
          "and the payload lost per kg of heatshield measured at each optimum:\n")
    print("| size | aeroshell payload (t) | paper (t) | payload per kg heatshield | "
          "heatshield (S + T) aeroshell | S + T the paper's payload needs | reading |")
    print("|---|---|---|---|---|---|---|")
    for s, paper in ((1.0, 4.2), (0.8, 8.4), (0.6, 8.4)):
        r, per_kg = implied[s]
        st = r["masses"]["heatshield_structure"] + r["masses"]["heatshield_tps"]
        need = st - (paper * 1e3 - r["payload"]) / per_kg
        tps = need - r["masses"]["heatshield_structure"]
        if tps > 0:
            q_tps = (tps / 20e3 / 0.00091) ** (1.0 / 0.51575)
            note = (f"TPS {tps / 20e3:.3f} m0 with aeroshell's structure: Eq. 1 at "
                    f"Q = {q_tps:.0f} J/cm²")
        else:
            s_min = r["masses"]["heatshield_structure"] + tps
            q_s = (s_min / 20e3 / (0.0232 * K_S * s)) ** (1 / 0.1708)
            note = (f"below aeroshell's structure alone: with no TPS, Eq. 3 at "
                    f"q = {q_s:.0f} Pa")
        print(f"| {10 * s:g} × {30 * s:g} | {r['payload'] / 1e3:.2f} | {paper:.1f} | "
              f"{per_kg:.3f} | {st / 20e3:.3f} m0 | {need / 20e3:.3f} m0 | {note} |")
    r1, k1 = implied[1.0]
    need1 = (r1["payload"] - 4.2e3) / k1
    tps_mult = (r1["masses"]["heatshield_tps"] + need1) / r1["masses"]["heatshield_tps"]
    for s_ in (0.8, 0.6):
        r_, k_ = implied[s_]
        rest = 20e3 - r_["payload"] - k_ * sum(r_["masses"][k] for k in (
            "heatshield_structure", "heatshield_tps", "backshell"))
        print(f"\nAt {10 * s_:g} × {30 * s_:g} m everything but the heatshield, the backshell "
              f"and the payload (IAD, propulsion, RCS and their margins) is {rest / 20e3:.3f} m0.")
    print(f"\nPaper-implied TPS reading (calibrated to the paper's 4.2 t at 10 × 30 m): TPS x "
          f"{tps_mult:.2f} (Eq. 1 at Q x {tps_mult ** (1 / 0.51575):.1f}) at every scale, "
          "re-optimised (GA 12 x 8 from the shipped optimum):\n")
    print("| size (m) | FPA (deg) | peak q (kPa) | Q (J/cm², before x) | structure | TPS | "
          "backshell | payload | payload (t) |")
    print("|---|---|---|---|---|---|---|---|---|")
    pay = {}
    for s in scales:
        p = sc.problem({**base, "scale": s, "multipliers": {"tps": tps_mult}})
        res = _ga(p, 17, optimum[s])
        x = [res.optimum.x[v.name] for v in p.variables]
        r = probe(p, x)
        f = _fractions(r, 20e3)
        pay[s] = r["payload"]
        print(f"| {10 * s:g} × {30 * s:g} | {x[0]:.2f} | {r['q_sized'] / 1e3:.2f} | "
              f"{r['heat_load']:.0f} | {f['structure']:.3f} | {f['tps']:.3f} | "
              f"{f['backshell']:.3f} | {f['payload']:.3f} | {r['payload'] / 1e3:.2f}"
              f"{'' if r['feasible'] else ' (infeasible)'} |")
    top = max(pay, key=pay.get)
    print(f"\nBest size under that reading: {10 * top:g} × {30 * top:g} m.")
    # what the paper's own Figure 15 numbers need of Eqs. 1, 3, 5
    st1 = r1["masses"]["heatshield_structure"] / 20e3
    free = k1 * (0.14 * K_B * 0.2 + st1 * 0.2)
    print(f"\nFrom 10 × 30 to 8 × 24 m, shrinking k_structure and k_backshell by 0.8 at the "
          f"10 × 30 m optimum's q and Q frees at most {k1:.3f} × (0.14 × {K_B:.3f} × 0.2 + "
          f"{st1:.3f} × 0.2) = {free:.3f} m0 = {free * 20:.2f} t: from the paper's 4.2 t that "
          f"is {4.2 + free * 20:.2f} t, not 8.4 t; the other {(8.4 - 4.2) / 20 - free:.3f} m0 "
          "would have to come from a heatshield lighter at 8 × 24 than at 10 × 30 m (TPS or "
          "structure), where the paper has both heat load and peak q rising as the size falls.")
    s6 = pay[0.6]
    s8 = pay[0.8]
    r8t = probe(sc.problem({**base, "scale": 0.8, "multipliers": {"tps": tps_mult}}),
                optimum[0.8])
    r6t = probe(sc.problem({**base, "scale": 0.6, "multipliers": {"tps": tps_mult}}),
                optimum[0.6])
    t8, t6 = r8t["masses"]["heatshield_tps"], r6t["masses"]["heatshield_tps"]
    need6 = t6 + (s6 - s8) / implied[0.6][1]
    print(f"Under the TPS x {tps_mult:.2f} reading, 6 × 18 m lands no more than 8 × 24 m when "
          f"its TPS is {need6 / 20e3:.3f} m0 (8 × 24 m: {t8 / 20e3:.3f}): a TPS ratio "
          f"{need6 / t8:.2f}, Eq. 1 at a heat-load ratio {(need6 / t8) ** (1 / 0.51575):.2f} "
          f"between the two sizes (aeroshell's optima: {r6t['heat_load'] / r8t['heat_load']:.2f}; "
          f"the paper's 'heat rate ~ beta / sqrt(R_n)' at one trajectory shape: "
          f"{(0.8 / 0.6) ** 2.5:.2f}; sqrt(beta / R_n): {(0.8 / 0.6) ** 1.5:.2f}).")
    r8, k8 = implied[0.8]
    r6, k6 = implied[0.6]
    gap = (r6["payload"] - r8["payload"]) / k6
    tps6 = r6["masses"]["heatshield_tps"] + gap
    q_tps6 = (tps6 / 20e3 / 0.00091) ** (1.0 / 0.51575)
    st6 = r6["masses"]["heatshield_structure"] + gap
    q_st6 = (st6 / 20e3 / (0.0232 * K_S * 0.6)) ** (1 / 0.1708)
    print(f"\nFor 6 × 18 m to land no more than 8 × 24 m ({r8['payload'] / 1e3:.2f} t), it "
          f"needs {gap:.0f} kg ({gap / 20e3:.3f} m0) more heatshield: as TPS, Eq. 1 at "
          f"Q = {q_tps6:.0f} J/cm² (aeroshell {r6['heat_load']:.0f}; "
          f"{q_tps6 / r6['heat_load']:.1f} x), or as structure, Eq. 3 at "
          f"q = {q_st6 / 1e3:.0f} kPa (aeroshell {r6['q_sized'] / 1e3:.1f}).")
    n = 0.1708
    print(f"\nEq. 3 keeps the structure fraction between 8 × 24 and 6 × 18 m when "
          f"(q6/q8)^{n} = 1.63/1.23: q6/q8 = {(1.63 / 1.23) ** (1 / n):.2f}; the backshell "
          f"alone frees 0.14 × {K_B:.3f} × 0.2 = {0.14 * K_B * 0.2:.3f} of m0 over that step.\n")


def weights() -> None:
    print("## 4. The optimiser's trade of peak q against heat load (GA 12 x 8 per row)\n")
    print("Each vehicle re-optimised from its stored optimum, as shipped and with the TPS "
          "(Eq. 1) x 2, which is Eq. 1 at a heat load 2^(1/0.51575) = "
          f"{2 ** (1 / 0.51575):.1f} x aeroshell's (the paper's 7-12 kJ/cm² against "
          "aeroshell's 1.5-5.4): a sensitivity of the optimum's peak q to the price of heat "
          "load, not a calibration.\n")
    print("| case | TPS | vehicle | FPA (deg) | payload (t) | peak q (kPa) | Q (J/cm²) | "
          "entry (s) | slender/blunt − 1: q, Q |")
    print("|---|---|---|---|---|---|---|---|---|")
    pairs = {(m, vel): (b, s) for m, vel, b, s in _best_pairs()}
    for m, vel in (("20", "4.0"), ("40", "4.0")):
        b, s = pairs[(m, vel)]
        for tps in (1.0, 2.0):
            out = {}
            for row in (b, s):
                st = _settings(row["vehicle"], m, vel, row["decelerator"])
                if tps != 1.0:
                    st["multipliers"] = {"tps": tps}
                p = sc.problem(st)
                res = _ga(p, 23, _x(row, p))
                r = probe(p, [res.optimum.x[v.name] for v in p.variables])
                out[row["vehicle"]] = r
                x0 = res.optimum.x["entry.fpa_deg"]
                tail = ""
                if row is s:
                    rb = out[BLUNT]
                    tail = (f"{r['q_max'] / rb['q_max'] - 1:+.0%}, "
                            f"{r['heat_load'] / rb['heat_load'] - 1:+.0%}")
                print(f"| {m} t, {vel} km/s, {row['decelerator']} | x {tps:g} | "
                      f"{row['vehicle'][:9]} | {x0:.2f} | {r['payload'] / 1e3:.2f}"
                      f"{'' if r['feasible'] else ' (infeasible)'} | {r['q_max'] / 1e3:.2f} | "
                      f"{r['heat_load']:.0f} | {r['t_entry']:.0f} | {tail} |")
    print()


def frontier(tols: tuple = (0.01, 0.02)) -> None:
    print("## 5. How well the optimum fixes its peak q: FPA x constant-bank grid\n")
    print("FPA -8 ... -16 deg (1 deg) x one bank angle for all eight segments (0 ... 90 deg); "
          "the stored optimum added. Near-optimal: feasible and within tol x m0 of the best "
          "payload found.\n")
    print("| case | vehicle | best payload (t) | its peak q (kPa) | tol | near-optimal designs "
          "| their peak q (kPa) |")
    print("|---|---|---|---|---|---|---|")
    pairs = {(m, vel): (b, s) for m, vel, b, s in _best_pairs()}
    for m, vel in (("20", "4.0"), ("40", "4.0")):
        span = {}
        for row in pairs[(m, vel)]:
            p = sc.problem(_settings(row["vehicle"], m, vel, row["decelerator"]))
            pts = [probe(p, _x(row, p))]
            for fpa in np.arange(-8.0, -16.5, -1.0):
                for bank in (0.0, 30.0, 45.0, 60.0, 75.0, 90.0):
                    pts.append(probe(p, [float(fpa)] + [bank] * 8))
            ok = [r for r in pts if r["feasible"]]
            best = max(ok, key=lambda r: r["payload"])
            for tol in tols:
                near = [r for r in ok if r["payload"] >= best["payload"] - tol * float(m) * 1e3]
                qs = [r["q_max"] / 1e3 for r in near]
                span[(row["vehicle"], tol)] = (min(qs), max(qs), best["q_max"] / 1e3)
                print(f"| {m} t, {vel} km/s, {row['decelerator']} | {row['vehicle'][:9]} | "
                      f"{best['payload'] / 1e3:.2f} | {best['q_max'] / 1e3:.2f} | {tol:g} | "
                      f"{len(near)} of {len(pts)} | {min(qs):.2f} ... {max(qs):.2f} |")
        for tol in tols:
            b, e = span[(BLUNT, tol)], span[(SLENDER, tol)]
            print(f"| {m} t | slender/blunt − 1 | | {e[2] / b[2] - 1:+.0%} | {tol:g} | "
                  f"near-optimal pairs | {e[0] / b[1] - 1:+.0%} ... {e[1] / b[0] - 1:+.0%} |")
    print()


def seeds(n: int = 4) -> None:
    print(f"## 6. The GA optimum's peak q from run to run ({n} seeds, 12 x 8, each from the "
          "stored optimum; the IAD pairs of part 1)\n")
    print("| case | vehicle | payload (t) over seeds | peak q (kPa) over seeds | best: FPA (deg), "
          "banks M30..M2 (deg) |")
    print("|---|---|---|---|---|")
    stored_ratio, best_ratio = [], []
    for m, vel, b, s in _best_pairs():
        if b["decelerator"] == "srp" or s["decelerator"] == "srp":
            stored_ratio.append(float(s["peak_dynamic_pressure"])
                                / float(b["peak_dynamic_pressure"]))
            best_ratio.append(stored_ratio[-1])
            continue
        out = {}
        for row in (b, s):
            p = sc.problem(_settings(row["vehicle"], m, vel, row["decelerator"]))
            rs, xs = [], []
            for seed in range(1, n + 1):
                res = _ga(p, 100 + seed, _x(row, p))
                xs.append([res.optimum.x[v.name] for v in p.variables])
                rs.append(probe(p, xs[-1]))
            ok = [i for i, r in enumerate(rs) if r["feasible"]] or list(range(n))
            i = max(ok, key=lambda k: rs[k]["payload"])
            out[row["vehicle"]] = rs[i]
            print(f"| {m} t, {vel} km/s, {row['decelerator']} | {row['vehicle'][:9]} | "
                  + ", ".join(f"{r['payload'] / 1e3:.2f}" for r in rs) + " | "
                  + ", ".join(f"{r['q_max'] / 1e3:.2f}" for r in rs) + f" | {xs[i][0]:.2f}, "
                  + "/".join(f"{v:.0f}" for v in xs[i][:0:-1]) + " |")
        stored_ratio.append(float(s["peak_dynamic_pressure"]) / float(b["peak_dynamic_pressure"]))
        best_ratio.append(out[SLENDER]["q_max"] / out[BLUNT]["q_max"])
        print(f"| {m} t, {vel} km/s | slender/blunt − 1 | stored {stored_ratio[-1] - 1:+.0%} | "
              f"best over seeds {best_ratio[-1] - 1:+.0%} | |")
    print(f"\nMean slender/blunt − 1 over the {len(best_ratio)} pairs of part 1 (the "
          f"retropropulsion pairs as stored): stored optima {np.mean(stored_ratio) - 1:+.1%}, "
          f"best over seeds {np.mean(best_ratio) - 1:+.1%} (paper {PAPER_Q:+.0%}).\n")


def main(argv: list[str]) -> None:
    parts = argv or ["optima", "common", "scaling", "weights", "frontier", "seeds"]
    for part in parts:
        {"optima": optima, "common": common, "scaling": scaling, "weights": weights,
         "frontier": frontier, "seeds": seeds}[part]()


if __name__ == "__main__":
    main(sys.argv[1:])
