"""The heat-load gap, measured per trajectory. Run: ``python benchmarks/heat_load_gap.py
[--cases all|quick] [--edge newtonian|sonic-corner] [--envelope] [--json PATH]``,
``--max-load`` or ``--paper-implied``.

Re-flies optima stored in ``docs/studies_results/paper-trades.csv`` (their design vectors, the
``x_*`` columns, through the study's ``size`` problem,
:func:`aeroshell.studies.sizing_cases.problem`) and decomposes each heat load (J/cm^2, the ledger's,
integrated to the heatshield's sizing time):

- ``Q``: the ledger's heat load, re-flown (``Q_csv`` the stored one: they must agree);
- ``q_pk``: peak heat flux (W/cm^2); ``t10``: pulse length, time with q above 10 % of the peak
  (s); ``Q/q_pk``: the effective pulse duration (s);
- ``loft``: the largest altitude climb after the first altitude minimum of the entry (km) and
  ``skip``: whether the flight-path angle turns positive before the decelerator;
- ``lam %``, ``auto``: the same trajectory's heat load with the mesh model's ``laminar`` and
  ``auto`` (Re_theta transition) regimes, against the fully turbulent one (in %);
- ``SG``: the Sutton-Graves stagnation-point (laminar) heat load along the flown trajectory,
  ``k sqrt(rho/R_n) V^3`` with the vehicle's effective nose radius;
- ``where``: where on the body the peak sits over the pulse (share of the turbulent heat load
  with the peak on each region, from the surface solution at points of the pulse);
- ``AE``: the ballistic (Allen-Eggers) heat load of the flown model, ``Q = C (H/sin g)
  (2 beta sin g/H)^b V_e^(a-1) Gamma(b)/(a-1)^b`` for ``q = C rho^b V^a`` (``a, b, C`` fitted
  to the flown peak heat flux over the pulse, ``H`` the scale height over the pulse, ``beta =
  m/(C_D A)``, ``g`` the entry flight-path angle): what the vehicle would take without lift.

``--max-load`` maximises the heat load over the design space (entry angle and bank angles in
the study's bounds) by differential evolution among the trajectories that meet the flight
constraints: the largest heat load these vehicles can be made to take. ``--paper-implied``
inverts the paper's own Tables 4 and 6 heatshield masses (Eq. 1 + Eq. 2) for the heat load.

``--envelope`` flies a grid of entry angles and constant bank angles on three IAD cases and
prints the range of heat loads among the trajectories that meet the flight constraints (peak
deceleration, heat rate, skip altitude): whether 7-12 kJ/cm^2 is reachable at all.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

CSV = ROOT / "docs" / "studies_results" / "paper-trades.csv"
#: The representative set: both shapes, 20/60/100 t, orbit and direct, the 30 m IAD and SRP.
CASES = [(v, s, d, m) for v in ("sphere_cone_10m", "ellipsled_10x30") for s in ("4.0", "6.75")
         for d in ("iad30", "srp") for m in ("20", "60", "100")]
QUICK = [("sphere_cone_10m", s, "iad30", "60") for s in ("4.0", "6.75")]
#: Points of the pulse at which the surface solution locates the peak.
N_SAMPLES = 10


def _rows() -> dict:
    with CSV.open() as fh:
        return {(r["vehicle"], r["entry_velocity_kms"], r["decelerator"], r["entry_mass_t"]): r
                for r in csv.DictReader(fh)}


def _settings(row: dict) -> dict:
    return {"vehicle": row["vehicle"], "decelerator": row["decelerator"],
            "entry_velocity_kms": float(row["entry_velocity_kms"]),
            "entry_mass_t": float(row["entry_mass_t"])}


def _fly(problem, x):
    from aeroshell.sizing import flight_sizing as fs

    e = fs.evaluate_design(x, problem, keep=True)
    return e, e.info["flight"], e.info["ledger"]


def _heating_variant(problem, regime: str, edge: str):
    """The problem's flight with the mesh heating model in another regime / edge model."""
    import dataclasses

    from aeroshell.trajectory import flight_case

    f = problem.flight
    table = {"model": "mesh", "regime": regime}
    if edge != "newtonian":
        table["edge"] = edge
    grid = flight_case.heating_from_table(table, f.shape, f.alpha_deg)
    return dataclasses.replace(problem, flight=dataclasses.replace(f, heating=grid))


_VARIANTS: dict = {}


def _variant(problem, key, regime, edge):
    k = (key, regime, edge)
    if k not in _VARIANTS:
        _VARIANTS[k] = _heating_variant(problem, regime, edge).flight.heating
    import dataclasses

    return dataclasses.replace(problem, flight=dataclasses.replace(problem.flight,
                                                                   heating=_VARIANTS[k]))


_MESHES: dict = {}


def _mesh(shape):
    from aeroshell.geometry import shapes

    if shape not in _MESHES:
        _MESHES[shape] = shapes.build(shape, max_edge=shape.reference_length / 40.0)
    return _MESHES[shape]


def _load_until(h, t_end: float, rate) -> float:
    t = np.asarray(h["t"], float)
    sel = t <= t_end + 1e-9
    return float(np.trapezoid(rate[sel], t[sel]))


def decompose(row: dict, edge: str = "newtonian") -> dict:
    """The decomposition of one stored optimum's heat load (see the module doc)."""
    from aeroshell.aero import heating as ah
    from aeroshell.studies import sizing_cases

    problem = sizing_cases.problem(_settings(row))
    if edge != "newtonian":
        problem = _variant(problem, row["vehicle"], "turbulent", edge)
    x = [float(row[f"x_{v.name}"]) for v in problem.variables]
    _, res, led = _fly(problem, x)
    h = res.history
    Q = float(led.inputs["heat_load_J_per_cm2"])
    t = np.asarray(h["t"], float)
    q = np.asarray(h["heat_rate"], float)
    rho = np.asarray(h["density"], float)
    v = np.asarray(h["speed"], float)
    alt = np.asarray(h["altitude"], float)
    phase = np.asarray(h["phase"])
    hl = np.asarray(h["heat_load"], float)
    # the heatshield's sizing time: where the history's load reaches the ledger's
    t_hs = float(t[min(np.searchsorted(hl, Q * 1e4 * (1 - 1e-9)), len(t) - 1)])
    ent = phase == "entry"
    k_pk = int(np.argmax(q))
    qpk = float(q[k_pk])
    above = q >= 0.1 * qpk
    t10 = float(np.sum(np.diff(t)[above[:-1]])) if above.any() else 0.0
    # lofting: climb after the first altitude minimum of the entry phase
    a_e = alt[ent]
    dmin = np.flatnonzero((a_e[1:-1] < a_e[:-2]) & (a_e[1:-1] <= a_e[2:]))
    loft = float(a_e[dmin[0] + 1:].max() - a_e[dmin[0] + 1]) if dmin.size else 0.0
    skip = bool(np.any(np.asarray(h["fpa_deg"], float)[ent][5:] > 0.0))
    # Sutton-Graves stagnation load along the flown trajectory
    mesh = _mesh(problem.flight.shape)
    rn = ah.effective_nose_radius(mesh)
    sg = ah.K_SUTTON_GRAVES_MARS * np.sqrt(np.maximum(rho, 0.0) / rn) * v ** 3
    Q_sg = _load_until(h, t_hs, sg) / 1e4
    # laminar and auto regimes on the same trajectory
    loads = {}
    for regime in ("laminar", "auto"):
        pv = _variant(problem, row["vehicle"], regime, edge)
        _, _, lv = _fly(pv, x)
        loads[regime] = float(lv.inputs["heat_load_J_per_cm2"])
    # where the peak is over the pulse (surface solution at N_SAMPLES points of the pulse)
    alpha = math.radians(problem.flight.alpha_deg)
    idx = np.flatnonzero(above & (t <= t_hs))
    pick = idx[np.linspace(0, len(idx) - 1, min(N_SAMPLES, len(idx))).astype(int)]
    md = mesh.metadata
    regions: dict[str, float] = {}
    turb_auto = 0.0
    wsum = 0.0
    wauto = 0.0
    opt = ah.HeatingOptions(regime="auto", edge=edge) if edge != "newtonian" else \
        ah.HeatingOptions(regime="auto")
    for k in pick:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ah.HeatingWarning)
            s = ah.surface_heating(mesh, float(rho[k]), float(v[k]), alpha, options=opt,
                                   warn=False)
        qturb = np.maximum(s.q_laminar, s.q_turbulent)
        f = int(np.argmax(qturb))
        name = md["region_names"][int(md["face_region"][f])] if "face_region" in md else "?"
        w = float(qturb[f])
        regions[name] = regions.get(name, 0.0) + w
        fa = int(np.argmax(s.q))
        turb_auto += float(s.q[fa]) * float(bool(s.turbulent[fa]))
        wauto += float(s.q[fa])
        wsum += w
    where = {k2: round(100 * v2 / wsum) for k2, v2 in sorted(regions.items(),
                                                             key=lambda kv: -kv[1])}
    # Allen-Eggers ballistic estimate with the flown model's exponents
    fit = above & ent & (rho > 0)
    A = np.column_stack([np.ones(fit.sum()), np.log(rho[fit]), np.log(v[fit])])
    (lnC, b, a), *_ = np.linalg.lstsq(A, np.log(q[fit]), rcond=None)
    H = float(-np.polyfit(np.log(rho[fit]), alt[fit], 1)[0])
    f0 = problem.flight
    beta = float(np.ravel(f0.mass / (np.asarray(f0.aero.cd, float) * f0.aero.area))[0])
    g = abs(math.radians(float(h["fpa_deg"].iloc[0])))
    ve = float(v[0])
    Q_ae = (math.exp(lnC) * (H / math.sin(g)) * (2 * beta * math.sin(g) / H) ** b
            * ve ** (a - 1) * math.gamma(b) / (a - 1) ** b) / 1e4
    return {"vehicle": row["vehicle"], "v_kms": float(row["entry_velocity_kms"]),
            "decelerator": row["decelerator"], "mass_t": float(row["entry_mass_t"]),
            "feasible": row["feasible"] == "True", "fpa_deg": float(row["x_entry.fpa_deg"]),
            "Q": Q, "Q_csv": float(row["heat_load"]), "q_pk": qpk / 1e4,
            "t_pk": float(t[k_pk]), "t10": t10, "Q_over_qpk": Q / (qpk / 1e4),
            "loft_km": loft / 1e3, "skip": skip, "Q_laminar": loads["laminar"],
            "Q_auto": loads["auto"], "turbulent_share_auto": turb_auto / wauto,
            "Q_sutton_graves": Q_sg, "where": where, "fit_a": float(a), "fit_b": float(b),
            "H_km": H / 1e3, "beta": beta, "Q_allen_eggers": Q_ae}


def envelope(edge: str = "newtonian") -> list[dict]:
    """Heat loads over a grid of entry angles x constant banks that meet the flight
    constraints (deceleration, heat rate, skip altitude; the flight reaching the decelerator)."""
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.studies import sizing_cases

    out = []
    for veh, vk, m in (("sphere_cone_10m", 4.0, 60), ("sphere_cone_10m", 6.75, 60),
                       ("ellipsled_10x30", 4.0, 60)):
        p = sizing_cases.problem({"vehicle": veh, "entry_velocity_kms": vk,
                                  "decelerator": "iad30", "entry_mass_t": m})
        if edge != "newtonian":
            p = _variant(p, veh, "turbulent", edge)
        loads = []
        for fpa in np.arange(-20.0, -8.9, 1.0):
            for bank in (0.0, 45.0, 90.0, 135.0, 180.0):
                e = fs.evaluate_design([fpa] + [bank] * 8, p, keep=True)
                ok = e.info["feasible_flight"] and all(
                    c.satisfied for c in e.constraints
                    if c.name.split(" (")[0] in ("crew_deceleration", "peak_heat_rate",
                                                 "skip_altitude"))
                if ok:
                    loads.append((float(e.info["ledger"].inputs["heat_load_J_per_cm2"]),
                                  float(fpa), bank))
        loads.sort()
        out.append({"vehicle": veh, "v_kms": vk, "mass_t": m, "n_ok": len(loads),
                    "Q_min": loads[0] if loads else None, "Q_max": loads[-1] if loads else None})
    return out


#: Cases of the heat-load maximisation (vehicle, entry speed km/s, entry mass t; 30 m IAD).
MAX_CASES = (("sphere_cone_10m", 4.0, 20), ("sphere_cone_10m", 4.0, 60),
             ("sphere_cone_10m", 4.0, 100), ("ellipsled_10x30", 4.0, 60),
             ("sphere_cone_10m", 6.75, 60))
#: Constraints a trajectory must meet to count (the flight's; ``all`` adds the descent's).
FLIGHT_CONSTRAINTS = ("crew_deceleration", "peak_heat_rate", "skip_altitude")


def max_load(seed: int = 1, maxiter: int = 15, popsize: int = 10) -> list[dict]:
    """The largest heat load over the design space (entry angle and the eight bank angles, the
    study's bounds) among trajectories meeting the flight constraints, by differential
    evolution (scipy; infeasible designs rejected), with the 30 m IAD."""
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.studies import sizing_cases
    from scipy.optimize import differential_evolution

    out = []
    for veh, vk, m in MAX_CASES:
        p = sizing_cases.problem({"vehicle": veh, "entry_velocity_kms": vk,
                                  "decelerator": "iad30", "entry_mass_t": m})
        best = {"flight": (0.0, None), "all": (0.0, None)}

        def f(x, p=p, best=best):
            e = fs.evaluate_design(list(x), p, keep=True)
            if not e.info["feasible_flight"]:
                return 1e9
            ok = all(c.satisfied for c in e.constraints
                     if c.name.split(" (")[0] in FLIGHT_CONSTRAINTS)
            if not ok:
                return 1e9
            q = float(e.info["ledger"].inputs["heat_load_J_per_cm2"])
            for key, cond in (("flight", True),
                              ("all", all(c.satisfied for c in e.constraints))):
                if cond and q > best[key][0]:
                    best[key] = (q, [round(float(v), 2) for v in x])
            return -q

        bounds = [(v.lower, v.upper) for v in p.variables]
        differential_evolution(f, bounds, seed=seed, maxiter=maxiter, popsize=popsize,
                               polish=False, tol=0.0)
        out.append({"vehicle": veh, "v_kms": vk, "mass_t": m,
                    "Q_max_flight": best["flight"][0], "x_flight": best["flight"][1],
                    "Q_max_all": best["all"][0], "x_all": best["all"][1]})
        print(f"  {veh[:7]} {vk:4.2f} km/s {m:3d} t: max Q {best['flight'][0]:7.0f} J/cm^2 "
              f"(flight constraints), {best['all'][0]:7.0f} (every constraint)", flush=True)
    return out


def paper_implied() -> list[dict]:
    """Heat loads implied by the paper's own validation tables: the heatshield row (Eq. 1 +
    Eq. 2, the reading that reproduces Table 4, docs/sizing.md) inverted for Q over a range
    of peak dynamic pressures (Eq. 2's argument, which the paper does not list)."""
    from aeroshell.sizing import mass_models as mm

    out = []
    for name, m_hs, m0, qs in (("Table 4 (MSL class, 6.3 km/s, laminar)", 476.0, 2616.0,
                                (8e3, 9.1e3, 12e3)),
                               ("Table 6 (human class, 4 km/s, turbulent)", 6341.0, 36600.0,
                                (8e3, 12e3, 15.6e3))):
        for qmax in qs:
            tps = m_hs - mm.forebody_structure_eq2(qmax, m0)
            q = (tps / m0 / 0.00091) ** (1.0 / 0.51575) if tps > 0 else math.nan
            out.append({"table": name, "q_max_Pa": qmax, "Q": q})
    return out


def _print(rows: list[dict]) -> None:
    hdr = ("vehicle  V   dec    m  feas  FPA    Q(csv)   Q      q_pk  t10  Q/q_pk loft skip "
           "lam%  auto% turb SG     AE     a    b    where (share of pulse)")
    print(hdr)
    for r in rows:
        print(f"{r['vehicle'][:7]:7s} {r['v_kms']:4.2f} {r['decelerator']:5s} {r['mass_t']:4.0f} "
              f"{'y' if r['feasible'] else 'n':>3s} {r['fpa_deg']:6.2f} {r['Q_csv']:7.0f} "
              f"{r['Q']:7.0f} {r['q_pk']:6.1f} {r['t10']:5.0f} {r['Q_over_qpk']:5.0f} "
              f"{r['loft_km']:5.1f} {'y' if r['skip'] else 'n':>3s} "
              f"{100 * r['Q_laminar'] / r['Q']:5.0f} {100 * r['Q_auto'] / r['Q']:5.0f} "
              f"{r['Q_sutton_graves']:6.0f} {r['Q_allen_eggers']:6.0f} {r['fit_a']:4.2f} "
              f"{r['fit_b']:4.2f}  {r['where']}")
    pairs = {}
    for r in rows:
        pairs.setdefault((r["vehicle"], r["decelerator"], r["mass_t"]), {})[r["v_kms"]] = r
    print("\ndirect / orbit heat load (same vehicle, decelerator, mass):")
    for k, d in pairs.items():
        if 4.0 in d and 6.75 in d:
            o, di = d[4.0], d[6.75]
            print(f"  {k[0][:7]} {k[1]:5s} {k[2]:4.0f} t: Q {di['Q'] / o['Q']:.2f}, peak "
                  f"{di['q_pk'] / o['q_pk']:.2f}, t10 {di['t10'] / o['t10']:.2f}, SG "
                  f"{di['Q_sutton_graves'] / o['Q_sutton_graves']:.2f}, AE "
                  f"{di['Q_allen_eggers'] / o['Q_allen_eggers']:.2f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", choices=("all", "quick"), default="all")
    ap.add_argument("--edge", default="newtonian",
                    help="heating edge model of the re-flight (newtonian, sonic-corner)")
    ap.add_argument("--envelope", action="store_true")
    ap.add_argument("--max-load", action="store_true",
                    help="maximise the heat load over the design space (differential evolution)")
    ap.add_argument("--paper-implied", action="store_true",
                    help="only the heat loads implied by the paper's Tables 4 and 6")
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    if a.paper_implied:
        print("heat load implied by the paper's heatshield rows (Eq. 1 + Eq. 2 inverted):")
        for r in paper_implied():
            print(f"  {r['table']}: q_max {r['q_max_Pa'] / 1e3:5.1f} kPa -> Q {r['Q']:6.0f} "
                  "J/cm^2")
        return 0
    if a.max_load:
        print("largest heat load over the design space (30 m IAD, differential evolution):")
        res = max_load()
        if a.json:
            a.json.write_text(json.dumps({"max_load": res}, indent=1))
        return 0
    table = _rows()
    rows = [decompose(table[c], a.edge) for c in (CASES if a.cases == "all" else QUICK)]
    _print(rows)
    env = envelope(a.edge) if a.envelope else None
    if env:
        print("\nheat-load envelope (FPA -20..-9 deg x constant bank 0..180 deg, 30 m IAD):")
        for e in env:
            print(f"  {e['vehicle'][:7]} {e['v_kms']:4.2f} km/s {e['mass_t']} t: {e['n_ok']} "
                  f"trajectories meet the constraints; Q {e['Q_min']} .. {e['Q_max']} "
                  "(J/cm^2, FPA, bank)")
    if a.json:
        a.json.write_text(json.dumps({"rows": rows, "envelope": env}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
