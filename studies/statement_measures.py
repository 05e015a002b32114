"""Measures of the paper's statements (:mod:`aeroshell.studies.paper_statements`) over a study's
results frame: each returns ``(value, detail)``, or ``None`` when the frame does not hold the
cases it needs; and the agreement tests the statements use.

A case counts as a solution only when it is feasible and lands a positive payload.
"""

from __future__ import annotations

import math

from aeroshell.studies import headlines as hl
from aeroshell.studies import tables

BLUNT, SLENDER = hl.BLUNT, hl.SLENDER
ORBIT, DIRECT = 4.0, 6.75
MASSES = (20.0, 40.0, 60.0, 80.0, 100.0)


# ---------------------------------------------------------------- helpers over a frame


def _solutions(frame, vehicle, v, decelerators=None):
    """``{mass_t: (payload_t, fraction, decelerator)}`` of the best solution per mass."""
    return hl.best(frame, vehicle, v, decelerators)


def _row(frame, vehicle, v, dec, mass):
    mask = hl._trades_mask(frame)
    if mask is None:
        return None
    f = frame[mask & (frame["vehicle"] == vehicle) & (frame["entry_velocity_kms"] == v)
              & (frame["decelerator"] == dec) & (frame["entry_mass_t"] == mass)]
    return None if f.empty else f.iloc[0]


def _ran(frame, vehicle, v, dec=None):
    """Whether the frame holds the trade cases of that vehicle and speed (any outcome)."""
    need = {"vehicle", "entry_velocity_kms", "decelerator", "entry_mass_t"}
    if frame is None or not need <= set(frame.columns):
        return False
    f = frame[(frame["vehicle"] == vehicle) & (frame["entry_velocity_kms"] == v)]
    if dec is not None:
        f = f[f["decelerator"] == dec]
    return not f.empty


def _feasible_masses(frame, vehicle, v, dec):
    return sorted(_solutions(frame, vehicle, v, (dec,)))


def _masses_text(masses) -> str:
    return ", ".join(f"{m:g}" for m in masses) + " t" if masses else "none"


def _vertex(points):
    """Peak of the least-squares parabola through ``[(x, y)]``: (x*, y*) or None if it opens
    upwards (no maximum) or there are fewer than three points."""
    import numpy as np

    if len(points) < 3:
        return None
    x, y = np.array(points, dtype=float).T
    a, b, c = np.polyfit(x, y, 2)
    if a >= 0:
        return None
    xs = -b / (2 * a)
    return float(xs), float(c - b * b / (4 * a))


def _mean(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    return sum(values) / len(values) if values else None


def _best_rows(frame, vehicle, v):
    """The row of the best solution at each mass."""
    out = {}
    for m, (_, _, dec) in _solutions(frame, vehicle, v).items():
        out[m] = _row(frame, vehicle, v, dec, m)
    return out


def _ratio_of_best(frame, column, num, den):
    """Mean over the masses both solve of best(num)[column] / best(den)[column] - 1;
    ``num``/``den`` are (vehicle, speed)."""
    a, b = _best_rows(frame, *num), _best_rows(frame, *den)
    common = sorted(set(a) & set(b))
    r = [float(a[m][column]) / float(b[m][column]) - 1.0 for m in common
         if float(b[m][column]) > 0]
    if not r:
        return None
    return _mean(r), (f"mean over {_masses_text(common)}; range {min(r):+.2f} to {max(r):+.2f}")


def within(target, rel):
    return lambda x: x is not None and abs(x - target) <= rel * abs(target)


def near(target, tol):
    return lambda x: x is not None and abs(x - target) <= tol


def true(x):
    return bool(x)


# ---------------------------------------------------------------- the measures


def max_payload(frame):
    b = _solutions(frame, BLUNT, ORBIT)
    if not b:
        return None
    m = max(b, key=lambda k: b[k][0])
    return b[m][0], f"{b[m][0]:.1f} t at {m:g} t ({b[m][2]})"


def blunt_100(frame):
    b = _solutions(frame, BLUNT, ORBIT)
    if 100.0 not in b:
        return (None, "no solution at 100 t") if _ran(frame, BLUNT, ORBIT) else None
    return b[100.0][0], f"{b[100.0][2]}"


def monotonic(frame):
    if not _ran(frame, BLUNT, ORBIT):
        return None
    parts, ok = [], True
    for v in (ORBIT, DIRECT):
        b = _solutions(frame, BLUNT, v)
        ms = sorted(b)
        pay = [b[m][0] for m in ms]
        frac = [b[m][1] for m in ms]
        up = all(q > p for p, q in zip(pay[:-1], pay[1:], strict=True))
        down = all(q < p for p, q in zip(frac[:-1], frac[1:], strict=True))
        ok &= up and down and len(ms) == len(MASSES)
        parts.append(f"{'orbit' if v == ORBIT else 'direct'}: payload "
                     + " ".join(f"{p:.1f}" for p in pay) + " t, fraction "
                     + " ".join(f"{f:.2f}" for f in frac))
    return ok, "; ".join(parts)


def diminishing(frame):
    b = _solutions(frame, BLUNT, ORBIT)
    ms = sorted(b)
    if len(ms) < 3:
        return None
    inc = [b[q][0] - b[p][0] for p, q in zip(ms, ms[1:], strict=False)]
    ok = all(y <= x + 0.5 for x, y in zip(inc, inc[1:], strict=False))
    return ok, "increments " + ", ".join(f"{d:+.1f}" for d in inc) + " t per step"


def extrapolated(vehicle):
    def f(frame):
        b = _solutions(frame, vehicle, ORBIT)
        if not b:
            return None
        top = _vertex([(m, b[m][0]) for m in sorted(b)])
        if top is None:
            return None, "no maximum: the parabola through the best payloads opens upwards"
        return top[1], f"{top[1]:.1f} t at {top[0]:.0f} t entry mass (parabola through " \
                       f"{_masses_text(sorted(b))})"
    return f


def slender_best(frame):
    b = _solutions(frame, SLENDER, ORBIT)
    if not b:
        return (None, "no solution") if _ran(frame, SLENDER, ORBIT) else None
    m = max(b, key=lambda k: b[k][0])
    return b[m][0], f"at {m:g} t ({b[m][2]})"


def shape_ratio(column):
    def f(frame):
        out = {name: _ratio_of_best(frame, column, (SLENDER, v), (BLUNT, v))
               for name, v in (("orbit", ORBIT), ("direct", DIRECT))}
        out = {k: o for k, o in out.items() if o is not None}
        if not out:
            return None
        return _mean([o[0] for o in out.values()]), "; ".join(
            f"{name}: {o[0]:+.2f} ({o[1]})" for name, o in out.items())
    return f


def shape_penalty(frame):
    d = []
    for v in (ORBIT, DIRECT):
        a, b = _solutions(frame, BLUNT, v), _solutions(frame, SLENDER, v)
        d += [a[m][1] - b[m][1] for m in set(a) & set(b)]
    if not d:
        return None
    return _mean(d), f"mean over {len(d)} mass-speed pairs; range {min(d):.2f} to {max(d):.2f}"


def direct_penalty(vehicle, relative=False):
    def f(frame):
        a, b = _solutions(frame, vehicle, ORBIT), _solutions(frame, vehicle, DIRECT)
        common = sorted(set(a) & set(b))
        if not common:
            return None
        if relative:
            d = [(a[m][1] - b[m][1]) / a[m][1] for m in common]
        else:
            d = [a[m][1] - b[m][1] for m in common]
        return _mean(d), f"mean over {_masses_text(common)}"
    return f


def direct_relative(frame):
    parts = [direct_penalty(v, relative=True)(frame) for v in (BLUNT, SLENDER)]
    vals = [p[0] for p in parts if p is not None]
    if not vals:
        return None
    return _mean(vals), "; ".join(f"{n}: {p[0]:.2f} ({p[1]})" for n, p in
                                  zip(("blunt", "slender"), parts, strict=True) if p is not None)


def direct_ratio(column):
    def f(frame):
        out = [_ratio_of_best(frame, column, (veh, DIRECT), (veh, ORBIT))
               for veh in (BLUNT, SLENDER)]
        vals = [o[0] for o in out if o is not None]
        if not vals:
            return None
        return _mean(vals), "; ".join(f"{n}: {o[0]:+.2f} ({o[1]})" for n, o in
                                      zip(("blunt", "slender"), out, strict=True) if o is not None)
    return f


def direct_q_range(frame):
    r = []
    for veh in (BLUNT, SLENDER):
        a, b = _best_rows(frame, veh, DIRECT), _best_rows(frame, veh, ORBIT)
        r += [float(a[m]["peak_dynamic_pressure"]) / float(b[m]["peak_dynamic_pressure"])
              for m in set(a) & set(b)]
    if not r:
        return None
    return (min(r), max(r)), f"{min(r):.2f} to {max(r):.2f} x over {len(r)} pairs"


def slender_direct_limit(frame):
    if not _ran(frame, SLENDER, DIRECT):
        return None
    b = _solutions(frame, SLENDER, DIRECT)
    top = max(b) if b else 0.0
    return top, "solutions at " + _masses_text(sorted(b))


def iad20_vs_30(frame):
    d = []
    for m in (20.0, 40.0):
        a, b = _row(frame, BLUNT, ORBIT, "iad20", m), _row(frame, BLUNT, ORBIT, "iad30", m)
        if a is None or b is None or not (bool(a["feasible"]) and bool(b["feasible"])):
            d.append(None)
            continue
        d.append(float(a["payload_fraction"]) - float(b["payload_fraction"]))
    if not _ran(frame, BLUNT, ORBIT, "iad20"):
        return None
    if any(x is None for x in d):
        return None, "20 m or 30 m IAD without a solution at " + ", ".join(
            f"{m:g} t" for m, x in zip((20, 40), d, strict=True) if x is None)
    return max(abs(x) for x in d), "payload fraction 20 m - 30 m: " + ", ".join(
        f"{m:g} t {x:+.3f}" for m, x in zip((20, 40), d, strict=True))


def largest(vehicle, v, dec):
    def f(frame):
        if not _ran(frame, vehicle, v, dec):
            return None
        ms = _feasible_masses(frame, vehicle, v, dec)
        return (max(ms) if ms else 0.0), "solutions at " + _masses_text(ms)
    return f


def iads_at(vehicle, v, masses):
    def f(frame):
        if not _ran(frame, vehicle, v):
            return None
        out = {m: [d for d in hl.IADS if m in _feasible_masses(frame, vehicle, v, d)]
               for m in masses}
        ok = all(ds == ["iad50"] for ds in out.values())
        return ok, "; ".join(f"{m:g} t: {', '.join(ds) or 'none'}" for m, ds in out.items())
    return f


def iad20_direct(frame):
    if not _ran(frame, BLUNT, DIRECT, "iad20"):
        return None
    ms = _feasible_masses(frame, BLUNT, DIRECT, "iad20")
    return ms == [20.0], "20 m IAD solutions at " + _masses_text(ms)


def srp_penalty(frame):
    d = []
    for v in (ORBIT, DIRECT):
        iad, srp = _solutions(frame, BLUNT, v, hl.IADS), _solutions(frame, BLUNT, v, ("srp",))
        d += [iad[m][1] - srp[m][1] for m in set(iad) & set(srp)]
    if not d:
        return None
    return _mean(d), f"mean over {len(d)} cases; range {min(d):+.3f} to {max(d):+.3f}"


def srp_propellant_ratio(frame):
    r = []
    for v in (ORBIT, DIRECT):
        iad = _solutions(frame, BLUNT, v, hl.IADS)
        for m, (_, _, dec) in iad.items():
            a, b = _row(frame, BLUNT, v, "srp", m), _row(frame, BLUNT, v, dec, m)
            if a is None or b is None or not bool(a["feasible"]):
                continue
            mi = tables.iad_mass(b)
            if mi > 0:
                r.append(float(a["mass_descent_propellant"]) / mi)
    if not r:
        return None
    return _mean(r), (f"SRP propellant / the best IAD's mass, mean over {len(r)} blunt cases; "
                      f"range {min(r):.1f} to {max(r):.1f}")


def slender_srp(frame):
    if not _ran(frame, SLENDER, ORBIT, "srp"):
        return None
    n = sum(len(_feasible_masses(frame, SLENDER, v, "srp")) for v in (ORBIT, DIRECT))
    return n, f"{n} of 10 slender retropropulsion cases land payload"


def srp_tw6(frame):
    if "case_label" not in frame:
        return None
    f = frame[(frame["status"] == "ok") & (frame["case_label"] == "srp_100t_tw6")]
    if f.empty:
        return None
    r = f.iloc[0]
    if not bool(r["feasible"]) or float(r["payload_t"]) <= 0:
        return None, f"infeasible ({r['binding']})"
    return float(r["payload_t"]), f"T/W limit 6, payload fraction {r['payload_fraction']:.2f}"


def srp_direct_all(frame):
    if not _ran(frame, BLUNT, DIRECT, "srp"):
        return None
    ms = _feasible_masses(frame, BLUNT, DIRECT, "srp")
    return len(ms) == len(MASSES), "solutions at " + _masses_text(ms)


def iad_beats_srp(frame):
    if not _ran(frame, BLUNT, ORBIT, "srp"):
        return None
    wins, lost = 0, []
    for veh in (BLUNT, SLENDER):
        for v in (ORBIT, DIRECT):
            iad = _solutions(frame, veh, v, hl.IADS)
            srp = _solutions(frame, veh, v, ("srp",))
            for m in sorted(set(iad) | set(srp)):
                if m in iad and (m not in srp or iad[m][0] > srp[m][0]):
                    wins += 1
                else:
                    lost.append(f"{'blunt' if veh == BLUNT else 'slender'} "
                                f"{'orbit' if v == ORBIT else 'direct'} {m:g} t")
    total = wins + len(lost)
    return len(lost) == 0, (f"IAD ahead in {wins} of {total} solved cases"
                            + (f"; retropropulsion ahead or alone: {', '.join(lost)}"
                               if lost else ""))


def _any_row(frame, vehicle, v, dec, mass):
    """The case's row whatever its outcome (None if the study did not run it)."""
    f = frame[(frame["status"] == "ok") & (frame["vehicle"] == vehicle)
              & (frame["entry_velocity_kms"] == v) & (frame["decelerator"] == dec)
              & (frame["entry_mass_t"] == mass)]
    return None if f.empty else f.iloc[0]


def fig14(frame):
    if not _ran(frame, BLUNT, ORBIT):
        return None
    q = {}
    for d in hl.IADS:
        r = _any_row(frame, BLUNT, ORBIT, d, 20.0)
        if r is None:
            return None
        if not bool(r["feasible"]) or float(r["payload_t"]) <= 0:
            return None, f"{d} has no solution at 20 t"
        q[d] = float(r["q_deploy"])
    ok = q["iad20"] > max(q["iad30"], q["iad50"]) and \
        abs(q["iad30"] - q["iad50"]) <= 0.3 * max(q["iad30"], q["iad50"])
    return ok, "deployment q " + ", ".join(f"{d} {q[d]:.0f} Pa" for d in hl.IADS)


def _scaling(frame):
    return hl._scaling(frame)


def scaling_fractions(frame):
    s = _scaling(frame)
    if not s or 1.0 not in s or 0.8 not in s:
        return None
    a, b = s[1.0], s[0.8]
    return (float(a["payload_fraction"]), float(b["payload_fraction"])), \
        f"{a['payload_fraction']:.2f} -> {b['payload_fraction']:.2f}"


def best_size(frame):
    s = _scaling(frame)
    if not s:
        return None
    k = max(s, key=lambda x: s[x]["payload_t"])
    interior = k != min(s) and k != max(s)
    return k, (f"{10 * k:g} x {30 * k:g} m, {s[k]['payload_t']:.2f} t; payload "
               + " -> ".join(f"{s[x]['payload_t']:.2f}" for x in sorted(s, reverse=True))
               + (" t (an interior optimum)" if interior else " t (no interior optimum)"))


def structure_constant(frame):
    s = _scaling(frame)
    if not s or 0.8 not in s or 0.6 not in s:
        return None
    a = float(s[0.8]["component_heatshield_structure"]) / 20e3
    b = float(s[0.6]["component_heatshield_structure"]) / 20e3
    return b / a - 1.0, (f"structure fraction {a:.3f} -> {b:.3f}; peak q "
                         f"{s[0.8]['peak_dynamic_pressure'] / 1e3:.1f} -> "
                         f"{s[0.6]['peak_dynamic_pressure'] / 1e3:.1f} kPa")


def _packaging(frame, column, scale=None, vehicle=None, mass=None):
    if frame is None or column not in frame:
        return None
    f = frame[frame["status"] == "ok"]
    if scale is not None and "scale" in f:
        f = f[f["scale"] == scale]
    if vehicle is not None and "vehicle" in f:
        f = f[f["vehicle"].astype(str).str.contains(vehicle)]
    if mass is not None and "entry_mass_t" in f:
        f = f[f["entry_mass_t"] == mass]
    return None if f.empty else float(f.iloc[0][column])


def _scaled_pair(frame, column, scales, text):
    a, b = (_packaging(frame, column, scale=s) for s in scales)
    return None if a is None or b is None else (b, text(a, b))


def beta_scaled(frame):
    return _scaled_pair(frame, "ballistic_coefficient", (1.0, 0.6),
                        lambda a, b: f"{a:.0f} -> {b:.0f} kg/m² (x{b / a:.2f})")


def density_scaled(frame):
    return _scaled_pair(frame, "packaging_density", (0.8, 0.6),
                        lambda a, b: f"8 x 24 m {a:.1f}, 6 x 18 m {b:.1f} kg/m³")


def density_37t(frame):
    rho = _packaging(frame, "packaging_density", vehicle="sphere_cone", mass=100.0)
    if rho is None:
        return None
    return rho, f"{rho:.1f} kg/m³, {rho / 350.0 - 1:+.0%} against Apollo's 350 kg/m³"


def table7_20t(frame):
    if not _ran(frame, BLUNT, ORBIT):
        return None
    ms = [m for veh in (BLUNT, SLENDER) for v in (ORBIT, DIRECT)
          for m, (p, _, _) in _solutions(frame, veh, v).items() if p >= 20.0]
    if not ms:
        return None, "no case lands 20 t"
    return min(ms), f"smallest entry mass landing >= 20 t: {min(ms):g} t"


def table7_40t(frame):
    if not _ran(frame, BLUNT, ORBIT):
        return None
    top = max((p for veh in (BLUNT, SLENDER) for v in (ORBIT, DIRECT)
               for p, _, _ in _solutions(frame, veh, v).values()), default=0.0)
    return top < 40.0, f"largest payload of any case at <= 100 t: {top:.1f} t"


def blunt_all_masses(frame):
    if not _ran(frame, BLUNT, ORBIT):
        return None
    out = {v: sorted(_solutions(frame, BLUNT, v)) for v in (ORBIT, DIRECT)}
    ok = all(len(ms) == len(MASSES) for ms in out.values())
    return ok, "; ".join(f"{'orbit' if v == ORBIT else 'direct'}: {_masses_text(ms)}"
                         for v, ms in out.items())


def _sens_rows(frame):
    if "perturb" not in frame or "vehicle" not in frame:
        return None
    f = frame[(frame["status"] == "ok") & frame["perturb"].notna()]
    if "case_label" in f:
        f = f[f["case_label"].isna()]
    return {(r["vehicle"], r["perturb"]): r for _, r in f.iterrows()}


def slender_payload_share(frame):
    s = _sens_rows(frame)
    if not s or (BLUNT, "nominal") not in s or (SLENDER, "nominal") not in s:
        return None
    a, b = float(s[(BLUNT, "nominal")]["payload_t"]), float(s[(SLENDER, "nominal")]["payload_t"])
    return 1.0 - b / a, f"{b:.2f} t against {a:.2f} t"


def _sens_rel(frame, vehicle):
    s = _sens_rows(frame)
    if not s or (vehicle, "nominal") not in s:
        return None
    nom = float(s[(vehicle, "nominal")]["payload"])
    return {p: (float(r["payload"]) - nom) / nom for (veh, p), r in s.items()
            if veh == vehicle and p != "nominal"}


def sens_ratio(frame):
    a, b = _sens_rel(frame, BLUNT), _sens_rel(frame, SLENDER)
    if not a or not b:
        return None
    sa, sb = sum(abs(x) for x in a.values()), sum(abs(x) for x in b.values())
    if sa == 0:
        return None
    return sb / sa, f"summed relative payload change {sb:.1%} (slender) against {sa:.1%} (blunt)"


def sens_top(frame):
    b = _sens_rel(frame, SLENDER)
    if not b:
        return None
    order = sorted(b, key=lambda k: b[k])
    top = order[:3]
    return set(top) == {"backshell", "structure", "propulsion"}, \
        "slender, largest losses first: " + ", ".join(f"{k} {b[k]:+.1%}" for k in order)


def sens_iad_tps(frame):
    b = _sens_rel(frame, SLENDER)
    if not b or "iad" not in b or "tps" not in b:
        return None
    order = sorted(b, key=lambda k: b[k])
    rank = {k: i + 1 for i, k in enumerate(order)}
    return rank["iad"] > 3 and rank["tps"] > 3, \
        f"slender ranks (1 = largest loss): iad {rank['iad']}, tps {rank['tps']} of {len(order)}"


def k_unity(frame):
    got = hl._h_k_unity(frame)
    if got is None:
        return None
    f = frame[(frame["status"] == "ok") & (frame["case_label"] == "slender_100t_k_unity")]
    if not bool(f.iloc[0]["feasible"]) or float(f.iloc[0]["payload_t"]) <= 0:
        return None, got[1]
    return got


def range_overlaps(lo, hi):
    return lambda x: x is not None and x[0] <= hi and x[1] >= lo


def pair_near(a, b, tol):
    return lambda x: x is not None and abs(x[0] - a) <= tol and abs(x[1] - b) <= tol
