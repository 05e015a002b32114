"""The paper's IV.E flight-path-angle study flown with entry guidance instead of re-optimised
bank angles (the ``size`` evaluator with ``fpa_offset_deg`` and ``guidance = "apollo"``; the
built-in study ``fpa-guided``).

The paper moves the optimum's entry FPA by +-0.14 deg and re-optimises the bank angles, which
"simulates an on-board guidance system" (IV.E; payload varies by 18 kg). Here the guidance is
real:

1. the nominal design is optimised once per process, exactly as ``fpa-dispersion`` does it
   (:func:`aeroshell.studies.evaluators._nominal_optimum`, the same settings and
   ``nominal_seed``: the same optimum), or given (``design = {variable = value}``);
2. the Apollo final-phase entry guidance is built ONCE on that optimum's flight
   (:func:`aeroshell.trajectory.guidance.apollo_for`): its reference is the optimum's own
   open-loop entry and its target the optimum's end of guidance (the IAD's deployment);
3. each offset flies the nominal design with the entry FPA moved, twice: under that guidance
   (the guidance flies the bank from the pre-bank's end to the end of guidance; the bank
   profile before and after is the optimum's) and open loop with the optimum's bank profile
   unchanged; each is sized as it flew with the same mass models
   (:func:`aeroshell.sizing.flight_sizing.size_case` of the design with no variables). Nothing
   is re-optimised.

Result keys: those of :func:`aeroshell.studies.evaluators.summarise` for the guided flight
(``payload``, the masses, margins, ...; ``x_*`` the flown design: the nominal's bank angles and
the moved FPA), and ``guidance`` (``"apollo"``), ``nominal_payload``, ``nominal_fpa_deg``,
``fpa_deg``, ``delta_payload`` (kg, guided minus nominal), ``miss_m``, ``range_error_m``,
``crossrange_m`` (m, at the end of guidance, from the target; the guidance's summary),
``guidance_reversals``, ``open_loop_payload``, ``open_loop_delta_payload``,
``open_loop_feasible``, ``open_loop_binding``, ``open_loop_miss_m`` (the open-loop flight's
great-circle distance from the target at the same event), ``open_loop_peak_dynamic_pressure``
(Pa), ``open_loop_heat_load`` (J/cm²).

The guidance's deviation from payload optimality is second order only about an optimum: for a
design that is not one (a hand-made bank profile), the guided flight to the same target can lose
more payload than the open-loop one, and a nominal flown at full lift up or down (the GA's
``--quick`` 6 x 2 optimum is full lift up) leaves the guidance no margin to correct the range.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math

#: The guidance kinds of the ``guidance`` setting.
KINDS = ("none", "apollo")


@functools.lru_cache(maxsize=4)
def nominal_flights(key: str, design: str | None, optimum):
    """``(problem, nominal, x, open_loop, guided)`` of a size case's settings, once per
    process.

    ``key``: the settings as JSON (without ``fpa_offset_deg``, ``guidance``, ``design``);
    ``design``: ``None`` (the nominal optimum: ``optimum(key)``,
    :func:`aeroshell.studies.evaluators._nominal_optimum`, the one ``fpa-dispersion``
    re-optimises from) or a JSON ``{variable: value}`` design given instead. Returns the
    sizing problem, the nominal (:class:`aeroshell.sizing.flight_sizing.SizeResult`: the
    optimum, or the given design sized as it flew), the design ``{variable name: value}``
    (deg for angles), its flight (a ``FlightConfig`` with the size-as-you-fly jettison hook)
    and that flight with the Apollo guidance whose reference and target are built from it."""
    import numpy as np
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.sizing import ledger as lg
    from aeroshell.studies import sizing_cases
    from aeroshell.trajectory import guidance

    if design is None:
        nominal = optimum(key)
        p = nominal.problem
        x = {v.name: float(nominal.optimum.x[v.name]) for v in p.variables}
    else:
        p = sizing_cases.problem(json.loads(key))
        given = json.loads(design)
        missing = [v.name for v in p.variables if v.name not in given]
        if missing:
            raise ValueError(f"design lacks the variables {', '.join(missing)}")
        x = {v.name: float(given[v.name]) for v in p.variables}
        nominal = None
    top = {"jettison": lg.Jettison(p.sizing)} if p.sizing.fly_jettisons else {}
    flight = fs.apply(p.flight, p.variables, np.array([x[v.name] for v in p.variables]), **top)
    if nominal is None:
        nominal = fly_sized(p, flight)
    return p, nominal, x, flight, guidance.apollo_for(flight)


def moved(flight, fpa_deg: float):
    """``flight`` with its entry FPA (deg) set: every other field, its guidance (the reference
    built on the nominal) included, kept."""
    return dataclasses.replace(flight, entry=dataclasses.replace(flight.entry, fpa_deg=fpa_deg))


def fly_sized(problem, flight):
    """``flight`` (a design with no free variables) flown and sized as it flew with the
    problem's mass models and constraints: a ``SizeResult``."""
    from aeroshell.sizing import flight_sizing as fs

    return fs.size_case(dataclasses.replace(problem, flight=flight, variables=()), frame=False)


def _key(constraint_name: str) -> str:
    return constraint_name.split(" (", 1)[0]


def evaluate(key: str, offset_deg: float, design: str | None, optimum, summarise) -> dict:
    """One FPA offset (deg) of the guided IV.E study (see the module doc; ``key``,
    ``design`` and ``optimum`` as for :func:`nominal_flights`; ``summarise`` a
    ``SizeResult`` -> dict, :func:`aeroshell.studies.evaluators.summarise`)."""
    from aeroshell.trajectory import guidance

    problem, nominal, x, flight, guided = nominal_flights(key, design, optimum)
    fpa0 = float(flight.entry.fpa_deg)
    fpa = fpa0 + float(offset_deg)
    g = fly_sized(problem, moved(guided, fpa))
    o = fly_sized(problem, moved(flight, fpa))
    ref = guided.guidance.reference
    info = g.flight.summary.get("guidance") or {}
    p0 = float(nominal.ledger.payload)
    out = summarise(g)
    for k, v in x.items():
        out[f"x_{k}"] = float(v)
    if "entry.fpa_deg" in x:
        out["x_entry.fpa_deg"] = fpa
    osum = o.flight.summary
    out.update(
        guidance="apollo", nominal_payload=p0, nominal_fpa_deg=fpa0, fpa_deg=fpa,
        delta_payload=float(g.ledger.payload) - p0,
        miss_m=float(info.get("miss_m", math.nan)),
        range_error_m=float(info.get("range_error_m", math.nan)),
        crossrange_m=float(info.get("crossrange_m", math.nan)),
        guidance_reversals=int(info.get("reversals", 0)),
        open_loop_payload=float(o.ledger.payload),
        open_loop_delta_payload=float(o.ledger.payload) - p0,
        open_loop_feasible=bool(o.feasible),
        open_loop_binding=_key(o.binding().name),
        open_loop_miss_m=guidance.miss_from_target(flight.planet, osum, ref),
        open_loop_peak_dynamic_pressure=float(osum.get("peak_dynamic_pressure") or math.nan),
        open_loop_heat_load=float(o.ledger.inputs.get("heat_load_J_per_cm2", math.nan)))
    return out
