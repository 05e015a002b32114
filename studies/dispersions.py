"""Monte Carlo dispersions of an optimised design (beyond the paper, which says uncertainties
"would further constrain predicted performance" but never computes them).

A dispersion study is an ordinary study (``evaluate = "dispersion"``) with one factor,
``sample = [0, 1, ..., N-1]``: each sample is a case, so it has its own seed spawned from the
study seed (the same draws on any executor, in any order), goes through the same executor
and lands in the same resumable store. The design is held fixed (the optimum of the size
case, given as ``design = {variable = value}`` or optimised once per worker with
``nominal_seed``); each sample draws

==================  =========================================================================
entry state         FPA + N(0, ``fpa_sigma_deg``) (default 0.0467 deg: 3 sigma = the paper's
                    0.14 deg), speed x (1 + N(0, ``speed_sigma``)) (default 0.001)
atmosphere          density + k x (the reconstruction's density_plus column, or density_minus
                    for k < 0), k ~ N(0, 1) clipped to +-3, one k per run (the whole profile
                    moves together: ``trajectory/data/pathfinder_atmosphere.dat``)
aerodynamics        CD x (1 + N(0, ``cd_sigma``)) (0.03), CL x (1 + N(0, ``cl_sigma``)) (0.05),
                    the IAD's CD x (1 + N(0, ``cd_iad_sigma``)) (0.05)
mass                entry mass x (1 + N(0, ``mass_sigma``)) (0.01)
==================  =========================================================================

and flies the design, sizes it as it flew and evaluates the constraints: the payload and
every margin become distributions (:func:`summary`: percentiles, the probability of violating
each constraint; :func:`plot`).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math

import numpy as np
from aeroshell.checks import validate

#: Dispersion settings and their defaults (1-sigma; relative unless the name has a unit).
SIGMAS = {"fpa_sigma_deg": 0.14 / 3.0, "speed_sigma": 0.001, "atmosphere_sigma": 1.0,
          "cd_sigma": 0.03, "cl_sigma": 0.05, "cd_iad_sigma": 0.05, "mass_sigma": 0.01}
#: Settings the dispersion evaluator reads besides the size case's.
_OWN = set(SIGMAS) | {"sample", "design", "nominal_seed"}


def draw(rng: np.random.Generator, sigmas: dict) -> dict:
    """One sample's perturbations (see the module doc), in a fixed order of draws."""
    z = rng.standard_normal(7)
    return {"d_fpa_deg": z[0] * sigmas["fpa_sigma_deg"],
            "speed_factor": 1.0 + z[1] * sigmas["speed_sigma"],
            "atmosphere_k": float(np.clip(z[2] * sigmas["atmosphere_sigma"], -3.0, 3.0)),
            "cd_factor": 1.0 + z[3] * sigmas["cd_sigma"],
            "cl_factor": 1.0 + z[4] * sigmas["cl_sigma"],
            "cd_iad_factor": 1.0 + z[5] * sigmas["cd_iad_sigma"],
            "mass_factor": 1.0 + z[6] * sigmas["mass_sigma"]}


@functools.lru_cache(maxsize=4)
def _dispersed_atmosphere(k: float):
    from aeroshell.trajectory import atmosphere as am
    from aeroshell.trajectory import dispersions as td

    return td.atmosphere(am.pathfinder(), k)


def atmosphere(k: float):
    """The Pathfinder reconstruction with its density moved by ``k`` of its +- columns
    (:func:`aeroshell.trajectory.dispersions.atmosphere`, which moves any case's own copy of
    it, on its own altitude datum)."""
    return _dispersed_atmosphere(round(float(k), 6))


@functools.lru_cache(maxsize=4)
def _nominal_design(settings_json: str, seed: int) -> tuple:
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.studies import sizing_cases

    problem = sizing_cases.problem(json.loads(settings_json))
    res = fs.size_case(problem, sizing_cases.ga_options(problem, seed), frame=False)
    return tuple(res.optimum.x[v.name] for v in problem.variables)


def perturbed(problem, x, d: dict):
    """The problem's flight with design ``x`` and the perturbations ``d`` (no variables)."""
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.trajectory import decelerators as dc
    from aeroshell.trajectory import dispersions as td

    fl = fs.apply(problem.flight, problem.variables, x)
    e = fl.entry
    entry = dataclasses.replace(e, fpa_deg=min(e.fpa_deg + d["d_fpa_deg"], -0.01),
                                speed=e.speed * d["speed_factor"])
    aero = dataclasses.replace(fl.aero, cd=np.asarray(fl.aero.cd) * d["cd_factor"],
                               cl=np.asarray(fl.aero.cl) * d["cl_factor"])
    dec = fl.decelerator
    if isinstance(dec, dc.IAD) and len(dec.cd):
        dec = dataclasses.replace(dec, cd=tuple(c * d["cd_iad_factor"] for c in dec.cd))
    # the case's own atmosphere moved by k of the Pathfinder +- columns when it is that
    # reconstruction, on its own altitude datum (a case with a [flight.site] has it moved onto
    # its sphere); k = 0 keeps it (a zero draw flies the nominal flight exactly)
    atm = fl.atmosphere
    if d["atmosphere_k"] != 0.0:
        atm = td.atmosphere(atm, round(float(d["atmosphere_k"]), 6))
    mass = fl.mass * d["mass_factor"]
    fl = dataclasses.replace(fl, entry=entry, aero=aero, decelerator=dec, atmosphere=atm,
                             mass=mass)
    cfg = dataclasses.replace(problem.sizing, entry_mass=mass,
                              arrival_mass=None if problem.sizing.arrival_mass is None
                              else max(problem.sizing.arrival_mass, mass))
    return dataclasses.replace(problem, flight=fl, sizing=cfg, variables=())


def evaluate(case) -> dict:
    """One Monte Carlo sample of a fixed design (the ``dispersion`` evaluator)."""
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.studies import sizing_cases

    s = dict(case.settings)
    sigmas = {k: validate.non_negative(k, s.get(k, v)) for k, v in SIGMAS.items()}
    base = {k: v for k, v in s.items() if k not in _OWN}
    problem = sizing_cases.problem(base)
    names = [v.name for v in problem.variables]
    if "design" in s:
        given = dict(s["design"])
        missing = sorted(set(names) - set(given))
        if missing:
            raise ValueError(f"design lacks the variables {', '.join(missing)}")
        x = tuple(float(given[n]) for n in names)
    else:
        x = _nominal_design(json.dumps(base, sort_keys=True), int(s.get("nominal_seed", 1)))
    d = draw(np.random.default_rng(case.seed), sigmas)
    e = fs.evaluate_design(np.zeros(0), perturbed(problem, np.array(x), d))
    payload = float(e.objective)
    out = {"payload": payload,
           "payload_fraction": float(payload / (problem.flight.mass * d["mass_factor"])),
           "feasible": bool(all(c.violation <= 0 for c in e.constraints) and payload > 0),
           **{k: float(v) for k, v in d.items()}}
    for c in e.constraints:
        key = c.name.split(" (", 1)[0]
        out[f"margin_{key}"] = float(c.margin) if math.isfinite(c.margin) else -1.0e30
    for k, v in (e.info.get("rows") or {}).items():
        out[f"mass_{k}"] = float(v)
    return out


def summary(frame) -> dict:
    """Percentiles (5, 50, 95), mean and standard deviation of the payload and every margin,
    and the probability of violating each constraint (and of any), over the ``ok`` samples."""
    ok = frame[frame["status"] == "ok"] if "status" in frame else frame
    out = {"n": int(len(ok))}
    cols = ["payload"] + sorted(c for c in ok.columns if str(c).startswith("margin_"))
    for c in cols:
        v = np.asarray(ok[c], dtype=float)
        v = v[np.isfinite(v)]
        if not v.size:
            continue
        p5, p50, p95 = np.percentile(v, [5, 50, 95])
        w = v[v > -1.0e29]  # the stand-in for an infinite violation counts, but not in moments
        out[c] = {"p5": float(p5), "p50": float(p50), "p95": float(p95),
                  "mean": float(w.mean()) if w.size else float("nan"),
                  "std": float(w.std(ddof=1)) if w.size > 1 else 0.0}
        if c.startswith("margin_"):
            out[c]["p_violation"] = float(np.mean(v < 0))
    if "feasible" in ok:
        out["p_infeasible"] = float(1.0 - np.mean(ok["feasible"].astype(bool)))
    return out


def plot(frame, path) -> None:
    """Write :func:`png` to ``path`` (atomically)."""
    from pathlib import Path

    from aeroshell.geometry.files import atomic_path

    data = png(frame)
    with atomic_path(path) as tmp:
        Path(tmp).write_bytes(data)


def figure(frame):
    """Payload histogram and the probability of violating each constraint, as a matplotlib
    Figure (made without pyplot)."""
    from aeroshell.geometry.plotting import subplots

    s = summary(frame)
    ok = frame[frame["status"] == "ok"] if "status" in frame else frame
    fig, (a, b) = subplots(1, 2, figsize=(9, 3.6), dpi=110)
    a.hist(np.asarray(ok["payload"], float) / 1e3, bins=max(5, int(np.sqrt(len(ok)))),
           color="0.6", edgecolor="k")
    if "payload" in s:
        for q, ls in (("p5", "--"), ("p50", "-"), ("p95", "--")):
            a.axvline(s["payload"][q] / 1e3, color="k", ls=ls, lw=1)
    a.set_xlabel("payload (t)")
    a.set_ylabel("samples")
    a.set_title(f"{s['n']} samples; 5/50/95 %")
    names = [c for c in s if c.startswith("margin_")]
    b.barh([n.removeprefix("margin_") for n in names],
           [s[n]["p_violation"] for n in names], color="0.4")
    b.set_xlim(0, 1)
    b.set_xlabel("probability of violation")
    fig.tight_layout()
    return fig


def png(frame) -> bytes:
    """:func:`figure` as PNG bytes."""
    from aeroshell.geometry.plotting import png_bytes

    return png_bytes(figure(frame))
