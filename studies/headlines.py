"""The paper's headline numbers (section IV, the issue's list) beside what a study computed.

Each headline is a paper value and a function of a study's results frame (the ``size``
evaluator's columns: ``vehicle``, ``entry_velocity_kms``, ``decelerator``, ``entry_mass_t``,
``payload_t``, ``payload_fraction``, ``feasible`` ...) that returns aeroshell's value, or
``None`` when the study does not hold the cases it needs (another study does: the table says
which). A case counts only when it is feasible and lands a positive payload.
"""

from __future__ import annotations

import math

BLUNT, SLENDER = "sphere_cone_10m", "ellipsled_10x30"
IADS = ("iad20", "iad30", "iad50")


def _ok_mask(frame):
    """The rows of :func:`_ok` as a boolean Series (none without the outcome columns)."""
    if "feasible" not in frame or "payload_t" not in frame:
        import pandas as pd

        return pd.Series(False, index=frame.index)
    return (frame["status"] == "ok") & frame["feasible"].astype(bool) & (frame["payload_t"] > 0)


def _ok(frame):
    return frame[_ok_mask(frame)]


#: Settings that make a case something other than a plain trade-study case.
_NOT_TRADES = ("scale", "fpa_offset_deg", "case_label", "perturb", "sample")


def _trades_mask(frame):
    """The rows of :func:`_trades` as a boolean Series; None without the trade columns. The
    conditions are combined before any row is taken: a results frame has ~100 columns, and
    each selection copies them all."""
    need = {"vehicle", "entry_velocity_kms", "decelerator", "entry_mass_t"}
    if not need <= set(frame.columns):
        return None
    mask = _ok_mask(frame)
    for col in _NOT_TRADES:
        if col in frame:
            mask &= frame[col].isna()
    return mask


def _trades(frame):
    """The plain trade cases (not scaled, perturbed, FPA-moved or single cases)."""
    mask = _trades_mask(frame)
    return None if mask is None else frame[mask]


def best(frame, vehicle: str, v: float, decelerators=None):
    """Best feasible payload per entry mass (t): ``{mass_t: (payload_t, fraction, dec)}``."""
    mask = _trades_mask(frame)
    if mask is None:
        return {}
    mask = mask & (frame["vehicle"] == vehicle) & (frame["entry_velocity_kms"] == v)
    if decelerators is not None:
        mask &= frame["decelerator"].isin(decelerators)
    # the rows and only the four columns read below
    f = frame.loc[mask, ["entry_mass_t", "payload_t", "payload_fraction", "decelerator"]]
    out = {}
    for m, g in f.groupby("entry_mass_t"):
        r = g.loc[g["payload_t"].idxmax()]
        out[float(m)] = (float(r["payload_t"]), float(r["payload_fraction"]), r["decelerator"])
    return out


def _mean_diff(a: dict, b: dict):
    common = sorted(set(a) & set(b))
    if not common:
        return None
    d = [a[m][1] - b[m][1] for m in common]
    return sum(d) / len(d), f"mean over {', '.join(f'{m:g}' for m in common)} t"


def _h_blunt_100(frame):
    b = best(frame, BLUNT, 4.0)
    return (b[100.0][0], f"{b[100.0][2]}") if 100.0 in b else None


def _h_slender_best(frame):
    b = best(frame, SLENDER, 4.0)
    if not b:
        return None
    m = max(b, key=lambda k: b[k][0])
    return b[m][0], f"at {m:g} t ({b[m][2]})"


def _h_shape_penalty(frame):
    return _mean_diff(best(frame, BLUNT, 4.0), best(frame, SLENDER, 4.0))


def _h_direct(vehicle):
    def f(frame):
        return _mean_diff(best(frame, vehicle, 4.0), best(frame, vehicle, 6.75))
    return f


def _h_srp(frame):
    out = []
    for v in (4.0, 6.75):
        iad, srp = best(frame, BLUNT, v, IADS), best(frame, BLUNT, v, ("srp",))
        out += [iad[m][1] - srp[m][1] for m in set(iad) & set(srp)]
    return (sum(out) / len(out), f"mean over {len(out)} cases") if out else None


def _h_iad20(frame):
    f = _trades(frame)
    if f is None:
        return None
    allm = frame[(frame.get("vehicle") == BLUNT) & (frame.get("entry_velocity_kms") == 4.0)
                 & (frame.get("decelerator") == "iad20")]
    if allm.empty:
        return None
    b = best(frame, BLUNT, 4.0, ("iad20",))
    top = max(b) if b else 0.0
    bad = sorted(float(m) for m in allm["entry_mass_t"] if float(m) not in b)
    return top, "infeasible at " + (", ".join(f"{m:g}" for m in bad) or "none") + " t"


def _scaling(frame):
    if "scale" not in frame or "payload_t" not in frame:
        return None
    f = frame[(frame["status"] == "ok") & frame["scale"].notna()]
    return {float(r["scale"]): r for _, r in f.iterrows()}


def _h_scaling_gain(frame):
    s = _scaling(frame)
    if not s or 1.0 not in s or 0.8 not in s:
        return None
    return (float(s[0.8]["payload_t"]) / float(s[1.0]["payload_t"]),
            f"{s[1.0]['payload_t']:.2f} -> {s[0.8]['payload_t']:.2f} t")


def _h_best_size(frame):
    s = _scaling(frame)
    if not s:
        return None
    k = max(s, key=lambda x: s[x]["payload_t"])
    return k, f"{10 * k:g} x {30 * k:g} m, {s[k]['payload_t']:.2f} t"


def _h_k(frame):
    s = _scaling(frame)
    if not s or 0.8 not in s or 0.6 not in s:
        return None
    return (float(s[0.6]["k_structure"]),
            f"{s[0.8]['k_structure']:.3g} -> {s[0.6]['k_structure']:.3g}; structure fraction "
            f"{s[0.8].get('component_heatshield_structure', math.nan) / 20e3:.3f} -> "
            f"{s[0.6].get('component_heatshield_structure', math.nan) / 20e3:.3f}")


def _h_k_unity(frame):
    if "case_label" not in frame:
        return None
    f = frame[(frame["status"] == "ok") & frame["case_label"].notna()]
    f = f.drop_duplicates("case_label").set_index("case_label")
    if "slender_100t_k_unity" not in f.index or "slender_100t_k_paper" not in f.index:
        return None
    a = f.loc["slender_100t_k_paper"]
    b = f.loc["slender_100t_k_unity"]
    tag = lambda r: "" if bool(r["feasible"]) else " (infeasible)"  # noqa: E731
    return (float(b["payload_t"]), f"{a['payload_t']:.2f}{tag(a)} -> "
            f"{b['payload_t']:.2f}{tag(b)} t")


def _h_fpa(frame):
    if "delta_payload" not in frame or "fpa_offset_deg" not in frame:
        return None  # delta_payload alone is a sensitivity study's (from_nominal)
    f = frame[(frame["status"] == "ok") & frame["delta_payload"].notna()
              & frame["fpa_offset_deg"].notna()]
    if "guidance" in f:  # the re-optimised study's headline, not the guided one's
        f = f[f["guidance"].isna() | (f["guidance"] == "none")]
    if f.empty:
        return None
    spread = float(f["payload"].max() - f["payload"].min())
    deltas = ", ".join(f"{o:+g}: {d:+.0f}" for o, d in zip(f["fpa_offset_deg"],
                                                            f["delta_payload"], strict=True))
    return spread, (f"spread over the offsets; nominal {f['nominal_payload'].iloc[0]:.0f} kg "
                    f"at {f['nominal_fpa_deg'].iloc[0]:.2f} deg; change vs nominal (deg: kg) "
                    f"{deltas}")


#: (key, what, paper value, paper text, unit, study that computes it, function)
HEADLINES = [
    ("blunt_100t", "100 t blunt body from orbit: payload", 37.3, "37.3 t", "t",
     "paper-trades", _h_blunt_100),
    ("slender_best", "ellipsled from orbit: best payload", 10.8, "10.8 t at 80 t", "t",
     "paper-trades", _h_slender_best),
    ("shape_penalty", "payload-fraction penalty of the slender body (orbit)", 0.3, "~0.3", "-",
     "paper-trades", _h_shape_penalty),
    ("direct_blunt", "direct-entry payload-fraction penalty, blunt", 0.05, "~0.05", "-",
     "paper-trades", _h_direct(BLUNT)),
    ("direct_slender", "direct-entry payload-fraction penalty, slender", 0.10, "~0.10", "-",
     "paper-trades", _h_direct(SLENDER)),
    ("srp_penalty", "retropropulsion vs IAD payload fraction, blunt", 0.25, "~0.25", "-",
     "paper-trades", _h_srp),
    ("iad20_limit", "20 m IAD, blunt from orbit: largest feasible entry mass", 60.0,
     "60 t (insufficient above)", "t", "paper-trades", _h_iad20),
    ("scaling_gain", "ellipsled 10 x 30 -> 8 x 24 m payload ratio", 2.0, "4.2 -> 8.4 t", "-",
     "ellipsled-scaling", _h_scaling_gain),
    ("best_size", "best ellipsled scale (20 t, 20 m IAD)", 0.8, "8 x 24 m", "-",
     "ellipsled-scaling", _h_best_size),
    ("k_structure", "k_structure 8 x 24 -> 6 x 18 m", 1.23, "1.63 -> 1.23", "-",
     "ellipsled-scaling", _h_k),
    ("k_unity", "100 t slender, 30 m IAD, orbit, k factors = 1: payload", 40.4,
     "10.7 -> 40.4 t", "t", "sensitivity", _h_k_unity),
    ("fpa", "FPA +-0.14 deg: payload variation", 18.0, "18 kg", "kg", "fpa-dispersion",
     _h_fpa),
]


def table(frame) -> list[dict]:
    """Every headline: ``key, what, paper, aeroshell, detail, difference, study``."""
    rows = []
    for key, what, paper, paper_text, unit, study, fn in HEADLINES:
        try:
            got = fn(frame)
        except (KeyError, ValueError, TypeError):
            got = None
        value, detail = (None, f"run `{study}`") if got is None else got
        diff = None if value is None else value - paper
        rows.append({"key": key, "what": what, "unit": unit, "paper": paper_text,
                     "aeroshell": value, "detail": detail, "difference": diff,
                     "study": study})
    return rows


#: Settings that name a case in :func:`run_summary` (those present, in this order).
_CASE_KEYS = ("vehicle", "entry_velocity_kms", "decelerator", "entry_mass_t", "scale",
              "fpa_offset_deg", "case_label")


def _case_text(row) -> str:
    import pandas as pd

    parts = []
    for k in _CASE_KEYS:
        if k in row and not (isinstance(row[k], float) and pd.isna(row[k])):
            v = row[k]
            parts.append(f"{k}={v:g}" if isinstance(v, float | int) else f"{k}={v}")
    return ", ".join(parts) or f"case {row.get('case_id', '?')}"


def run_summary(frame, limit: int = 4) -> list[str]:
    """The headline results of a study's store frame (:meth:`aeroshell.studies.store.Store.frame`),
    as a few lines for the end of ``aeroshell study``: cases ok and failed; the best feasible
    positive payload and its case (a ``size`` study); the paper's headlines the study holds
    (at most ``limit``, aeroshell's value beside the paper's); otherwise the range of each
    numeric result (at most ``limit`` of them)."""
    import numpy as np
    import pandas as pd

    if frame is None or len(frame) == 0:
        return ["no case recorded yet"]
    status = frame["status"] if "status" in frame else None
    n_ok = int((status == "ok").sum()) if status is not None else len(frame)
    n_failed = int((status == "failed").sum()) if status is not None else 0
    lines = [f"cases: {n_ok} ok, {n_failed} failed of {len(frame)} recorded"]
    if n_failed and "error" in frame:
        first = frame.loc[frame["status"] == "failed", "error"].dropna()
        if len(first):
            lines.append(f"  first failure: {str(first.iloc[0]).splitlines()[0][:120]}")
    ok = _ok(frame)
    if "payload_t" in frame:
        if len(ok):
            r = ok.loc[ok["payload_t"].idxmax()]
            frac = (f", payload fraction {float(r['payload_fraction']):.3f}"
                    if "payload_fraction" in r else "")
            lines.append(f"best design: payload {float(r['payload_t']):.2f} t{frac} "
                         f"({_case_text(r)})")
        else:
            lines.append("best design: none (no case is feasible with a positive payload)")
        shown = [h for h in table(frame) if h["aeroshell"] is not None][:limit]
        for h in shown:
            lines.append(f"  {h['what']}: {h['aeroshell']:.3g} {h['unit']} (paper "
                         f"{h['paper']}; {h['detail']})")
        return lines
    done = frame[status == "ok"] if status is not None else frame
    skip = {"case_id", "index", "status", "error", "seconds", "seed", *_CASE_KEYS}
    numeric = [c for c in done.columns if c not in skip
               and pd.api.types.is_numeric_dtype(done[c])
               and not pd.api.types.is_bool_dtype(done[c]) and done[c].notna().any()]
    for c in numeric[:limit]:
        v = done[c].to_numpy(dtype=float)
        v = v[np.isfinite(v)]
        if v.size:
            lines.append(f"  {c}: {v.min():.4g} .. {v.max():.4g} over {v.size} cases")
    return lines
