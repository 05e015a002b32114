"""What a case computes: functions ``evaluate(case) -> dict`` of JSON-ready numbers, by name.

A study names its evaluator with ``evaluate = "NAME"`` (one of :data:`EVALUATORS`) or
``evaluate = "package.module:function"`` for one of your own (importable in every worker).
An evaluator may raise: :func:`aeroshell.studies.run.evaluate_case` records the error in the store
and the study goes on.
"""

from __future__ import annotations

import functools
import importlib
import json
import math
from collections.abc import Callable

from aeroshell.studies import sizing_cases

#: Settings the packaging evaluator reads from a case's ``vehicle`` table (not shape params).
_VEHICLE_KEYS = ("label", "alpha_trim_deg", "max_edge")


def _number(summary: dict, key: str) -> float:
    """A number of a flight summary, NaN when absent or None (a peak no step reached)."""
    v = summary.get(key)
    return math.nan if v is None else float(v)


@functools.lru_cache(maxsize=8)
def _vehicle_properties(spec_items: tuple, scale: float, max_edge: float | None,
                        model: str) -> dict:
    from aeroshell.aero import panel
    from aeroshell.geometry import shapes
    from aeroshell.sizing import packaging

    spec = dict(spec_items)
    shape = shapes.from_spec(spec, ignore=_VEHICLE_KEYS)
    if scale != 1.0:
        shape = shape.scaled(scale)
    mesh = shapes.build(shape, max_edge=None if max_edge is None else max_edge * scale)
    alpha = math.radians(float(spec["alpha_trim_deg"]))
    ref = panel.reference_of(mesh)
    c = panel.coefficients(mesh, alpha, 0.0, math.inf, model=model, reference=ref)
    return {"volume": packaging.enclosed_volume(mesh), "CD": float(c["CD"]),
            "LD": float(c["LD"]), "reference_area": ref.area, "n_faces": len(mesh.faces)}


def packaging(case) -> dict:
    """Packaging density and ballistic coefficient of a vehicle at an entry mass.

    Settings
    --------
    vehicle
        Table: ``type`` and shape parameters (as in :func:`aeroshell.geometry.shapes.from_spec`),
        ``alpha_trim_deg`` (deg), optional ``max_edge`` (m, at scale 1).
    entry_mass_t
        Entry mass (t, > 0).
    scale
        Photographic scale factor (> 0, default 1).
    model
        Pressure model for CD (default ``newtonian``, the paper's).

    Returns
    -------
    dict
        ``packaging_density`` (kg/m³), ``volume`` (m³), ``ballistic_coefficient`` (kg/m²),
        ``CD``, ``LD`` and ``reference_area`` (m²) at the trim angle.
    """
    from aeroshell.checks import validate
    from aeroshell.sizing import packaging as pk

    s = case.settings
    vehicle = s.get("vehicle")
    if not isinstance(vehicle, dict) or "alpha_trim_deg" not in vehicle:
        raise ValueError("setting 'vehicle' must be a table with a type, shape parameters "
                         "and alpha_trim_deg")
    mass = validate.positive("entry_mass_t", s.get("entry_mass_t"), "t") * 1000.0
    scale = validate.positive("scale", s.get("scale", 1.0))
    props = _vehicle_properties(tuple(sorted(vehicle.items())), scale, vehicle.get("max_edge"),
                                str(s.get("model", "newtonian")))
    return {"packaging_density": pk.packaging_density(mass, props["volume"]),
            "ballistic_coefficient": pk.ballistic_coefficient(mass, props["CD"],
                                                              props["reference_area"]),
            **props}


def _constraint_key(name: str) -> str:
    return name.split(" (", 1)[0]


def summarise(res) -> dict:
    """A :class:`aeroshell.sizing.flight_sizing.SizeResult` as flat, JSON-ready numbers.

    Keys: ``payload`` (kg), ``payload_t``, ``payload_fraction`` (of the entry mass),
    ``feasible``, ``binding`` (the most violated constraint, or the one with the least margin),
    ``mass_<row>`` (kg, Table 4/6 rows) and ``fraction_<row>``, ``mass_iad`` (kg, the IAD's
    parts) and ``iad_mass_model``, ``component_<name>`` (kg, each
    ledger entry: ``heatshield_tps``, ``heatshield_structure``, ...), ``margin_<constraint>`` and
    ``value_<constraint>``, the design (``x_<variable>``), ``k_structure``, ``k_backshell``,
    flight figures (``peak_dynamic_pressure`` Pa, ``heat_load`` J/cm², ``peak_heat_rate``
    W/cm², ``peak_deceleration_g``, ``q_deploy`` Pa) and the GA's cost
    (``n_evaluations``, ``ga_seconds``, ``seconds_per_evaluation``).
    """
    led = res.ledger
    m0 = led.config.entry_mass
    payload = float(led.payload)
    feasible = bool(res.feasible and payload > 0)
    out = {"payload": payload, "payload_t": payload / 1000.0, "payload_fraction": payload / m0,
           "feasible": feasible, "binding": _constraint_key(res.binding().name),
           "k_structure": led.config.k_structure, "k_backshell": led.config.k_backshell}
    for row, m in led.rows().items():
        out[f"mass_{row}"] = float(m)
        out[f"fraction_{row}"] = float(m) / m0
    for name, m in led.masses().items():
        if name != "payload":
            out[f"component_{name}"] = float(m)
    out["mass_iad"] = float(sum(m for n, m in led.masses().items() if n.startswith("iad_")))
    out["iad_mass_model"] = led.config.iad_mass_model
    for c in res.constraints:
        key = _constraint_key(c.name)
        out[f"margin_{key}"] = float(c.margin)
        out[f"value_{key}"] = float(c.value)
    for k, v in res.optimum.x.items():
        out[f"x_{k}"] = float(v)
    summ = res.flight.summary
    out.update(peak_dynamic_pressure=_number(summ, "peak_dynamic_pressure"),
               heat_load=float(led.inputs.get("heat_load_J_per_cm2", math.nan)),
               peak_heat_rate=_number(summ, "peak_heat_rate") / 1.0e4,
               peak_deceleration_g=_number(summ, "peak_deceleration_g"),
               q_deploy=float(led.inputs.get("q_deploy", math.nan)),
               reason=str(summ.get("reason", "")))
    opt = res.optimum
    out.update(n_evaluations=int(opt.n_evaluations), ga_seconds=float(opt.wall_time),
               seconds_per_evaluation=float(opt.wall_time) / max(int(opt.n_evaluations), 1))
    return out


def size(case) -> dict:
    """Optimise a sizing case for payload (the paper's III.D loop) with the study's overrides.

    The case is a sizing case file changed by the settings (:mod:`aeroshell.studies.sizing_cases`:
    vehicle, scale, entry mass and speed, decelerator, fixed FPA, k factors, model
    multipliers, GA size). The GA runs single-threaded in this worker (the executor's
    processes are the parallelism), seeded from ``case.seed``.

    With ``from_nominal = true`` (the paper's Figure 16 sensitivity): the unperturbed case
    (without ``perturb``, ``multipliers``, ``k_structure``, ``k_backshell``) is optimised
    first, seeded with ``nominal_seed`` (once per process), then the case itself is
    re-optimised from that optimum with the same seed (common random numbers), so the change
    is the model's and not the GA's; adds ``nominal_payload`` and ``delta_payload`` (kg).

    With ``restarts = N`` (default 1) the GA runs N times, seeded with ``case.seed`` and then
    with seeds spawned from it, and the best optimum is kept (a feasible one with the most
    payload, else the least violating): the paper gives neither its GA's size nor how often it
    ran it, and one 24 x 15 run of the heavier cases lands anywhere within ~10 % of payload
    (docs/studies.md, "Reproduction test"). Adds ``ga_restarts`` and ``restart_payload_spread``
    (kg, largest minus smallest payload of the feasible restarts; 0 with one).

    With ``fpa_offset_deg`` (the paper's IV.E): the nominal design is optimised first (seeded
    with ``nominal_seed``, the same for every offset), then its flight-path angle is moved by
    the offset and the bank angles re-optimised from the nominal ones; the result adds
    ``nominal_payload``, ``nominal_fpa_deg`` and ``delta_payload`` (kg).

    With ``fpa_offset_deg`` and ``guidance = "apollo"`` (IV.E with real guidance): the same
    nominal optimum (or ``design = {variable = value}``, a nominal design given instead), the
    Apollo entry guidance built once on its flight, and the design flown at the offset under
    that guidance and open loop, nothing re-optimised (:mod:`aeroshell.studies.fpa_guided`,
    whose keys the result has). ``guidance = "none"`` (the default) is the paper's
    re-optimisation.

    Returns :func:`summarise` of the optimum.
    """
    from aeroshell.checks import validate
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.studies import fpa_guided

    s = dict(case.settings)
    offset = s.pop("fpa_offset_deg", None)
    restarts = s.pop("restarts", 1)
    guided = validate.choice("guidance", s.pop("guidance", "none"), fpa_guided.KINDS)
    from_nominal = s.pop("from_nominal", False)
    design = s.pop("design", None)
    if guided != "none":
        if offset is None:
            raise ValueError("guidance 'apollo' flies the nominal optimum at the FPA offsets: "
                             "it needs fpa_offset_deg (the built-in study fpa-guided)")
        offset = validate.in_range("fpa_offset_deg", offset, -5.0, 5.0, "deg")
        if design is not None and not isinstance(design, dict):
            raise ValueError("design must be a table {variable = value}")
        return fpa_guided.evaluate(
            json.dumps(s, sort_keys=True, default=str), offset,
            None if design is None else json.dumps(design, sort_keys=True),
            _nominal_optimum, summarise)
    if design is not None:
        raise ValueError("design (a given nominal design) is read with guidance = 'apollo' "
                         "only; the re-optimising studies optimise their nominal")
    if from_nominal and offset is None:
        return _from_nominal(s)
    problem = sizing_cases.problem(s)
    if offset is None:
        return _best_of_restarts(problem, case.seed, restarts)
    offset = validate.in_range("fpa_offset_deg", offset, -5.0, 5.0, "deg")
    nominal = _nominal_optimum(json.dumps(s, sort_keys=True, default=str))  # once per worker
    fpa0 = nominal.optimum.x["entry.fpa_deg"]
    fixed = sizing_cases.problem({**s, "fpa_deg": fpa0 + offset})
    start = [nominal.optimum.x[v.name] for v in fixed.variables]
    res = fs.size_case(fixed, sizing_cases.ga_options(fixed, case.seed, initial=(tuple(start),)),
                      frame=False)
    out = summarise(res)
    out.update(nominal_payload=float(nominal.ledger.payload), nominal_fpa_deg=float(fpa0),
               fpa_deg=float(fpa0 + offset),
               delta_payload=float(res.ledger.payload - nominal.ledger.payload))
    return out


def evaluate_stored_design(settings: dict, design: dict) -> dict:
    """Fly and size a stored optimum again, without the GA: the check that a stored result
    still follows from the code.

    Parameters
    ----------
    settings
        A plain ``size`` case's settings (vehicle, entry mass and speed, decelerator, ...;
        not ``fpa_offset_deg`` or ``from_nominal``, whose designs depend on a nominal run).
    design
        ``{variable name: value}`` in the variables' units (deg for the FPA and bank angles,
        0-1 throttles): the ``x_*`` columns of :func:`summarise` without the ``x_`` prefix.
        Every design variable of the case must be given.

    Returns
    -------
    dict
        ``payload`` (kg), ``payload_t``, ``payload_fraction``, ``feasible`` (every constraint
        met and a positive payload), ``heat_load`` (J/cm²), ``peak_dynamic_pressure`` (Pa),
        ``peak_heat_rate`` (W/cm²): the same keys and definitions as :func:`summarise`.
    """
    import numpy as np
    from aeroshell.sizing import flight_sizing as fs

    s = dict(settings)
    if s.get("fpa_offset_deg") is not None or s.get("from_nominal"):
        raise ValueError("evaluate_stored_design takes plain size cases, not fpa_offset_deg "
                         "or from_nominal ones")
    problem = sizing_cases.problem(s)
    missing = [v.name for v in problem.variables if v.name not in design]
    if missing:
        raise ValueError(f"design lacks the variables {', '.join(missing)}")
    x = np.array([float(design[v.name]) for v in problem.variables])
    e = fs.evaluate_design(x, problem, keep=True)
    led, flight = e.info["ledger"], e.info["flight"]
    payload = float(led.payload)
    m0 = led.config.entry_mass
    met = all(c.satisfied for c in e.constraints)
    summ = flight.summary
    return {"payload": payload, "payload_t": payload / 1000.0, "payload_fraction": payload / m0,
            "feasible": bool(met and payload > 0),
            "heat_load": float(led.inputs.get("heat_load_J_per_cm2", math.nan)),
            "peak_dynamic_pressure": _number(summ, "peak_dynamic_pressure"),
            "peak_heat_rate": _number(summ, "peak_heat_rate") / 1.0e4}


def _violation(res) -> float:
    return float(sum(max(0.0, float(c.violation)) for c in res.constraints))


def _best_of_restarts(problem, seed: int, restarts) -> dict:
    """:func:`summarise` of the best of ``restarts`` GA runs (seeds: ``seed``, then spawned)."""
    import numpy as np
    from aeroshell.checks import validate
    from aeroshell.sizing import flight_sizing as fs

    n = validate.integer("restarts", restarts, 1, 20)
    seeds = [seed] + [int(c.generate_state(1)[0])
                      for c in np.random.SeedSequence(seed).spawn(n - 1)]
    runs = [fs.size_case(problem, sizing_cases.ga_options(problem, k), frame=False)
            for k in seeds]

    def rank(res):
        ok = bool(res.feasible and res.ledger.payload > 0)
        return (ok, float(res.ledger.payload) if ok else -_violation(res))
    best = max(runs, key=rank)
    out = summarise(best)
    good = [float(r.ledger.payload) for r in runs if rank(r)[0]]
    out.update(ga_restarts=n, restart_payload_spread=(max(good) - min(good)) if good else 0.0,
               n_evaluations=sum(int(r.optimum.n_evaluations) for r in runs),
               ga_seconds=sum(float(r.optimum.wall_time) for r in runs))
    out["seconds_per_evaluation"] = out["ga_seconds"] / max(out["n_evaluations"], 1)
    return out


_PERTURBATIONS = ("perturb", "perturb_factor", "multipliers", "k_structure", "k_backshell")


def _from_nominal(s: dict) -> dict:
    from aeroshell.sizing import flight_sizing as fs

    seed = int(s.get("nominal_seed", 1))
    base = {k: v for k, v in s.items() if k not in _PERTURBATIONS}
    nominal = _nominal_optimum(json.dumps(base, sort_keys=True, default=str))
    problem = sizing_cases.problem(s)
    start = tuple(nominal.optimum.x[v.name] for v in problem.variables)
    perturbed = (s.get("perturb", "nominal") != "nominal"
                 or any(k in s for k in _PERTURBATIONS if k not in ("perturb", "perturb_factor")))
    res = (fs.size_case(problem, sizing_cases.ga_options(problem, seed, initial=(start,)),
                       frame=False)
           if perturbed
           else nominal)
    out = summarise(res)
    out.update(nominal_payload=float(nominal.ledger.payload),
               delta_payload=float(res.ledger.payload - nominal.ledger.payload))
    return out


@functools.lru_cache(maxsize=8)
def _nominal_optimum(key: str):
    """The unperturbed case's optimum, once per process (``key``: its settings as JSON)."""
    from aeroshell.sizing import flight_sizing as fs

    s = json.loads(key)
    problem = sizing_cases.problem(s)
    return fs.size_case(problem, sizing_cases.ga_options(problem, int(s.get("nominal_seed", 1))),
                        frame=False)


def dispersion(case) -> dict:
    """One Monte Carlo sample of an optimised design:
    :func:`aeroshell.studies.dispersions.evaluate`."""
    from aeroshell.studies import dispersions

    return dispersions.evaluate(case)


def landing(case) -> dict:
    """One dispersed flight of a flight case (its landing point from the target, its peak
    loads): :func:`aeroshell.studies.landing_study.evaluate`."""
    from aeroshell.studies import landing_study

    return landing_study.evaluate(case)


#: Built-in evaluators by name.
EVALUATORS: dict[str, Callable] = {"packaging": packaging, "size": size,
                                   "dispersion": dispersion, "landing": landing}


def _prepare_size(vehicles: list[dict]) -> int:
    """A size study's warm-up in a worker: its shared vehicles built
    (:func:`aeroshell.studies.sizing_cases.prepare`), then a case's path run once on the first
    of them (a 4 x 1 GA: the optimiser imported, the optimum flown and summarised), so that no
    case pays for either. Returns how many vehicles were built."""
    import dataclasses

    from aeroshell.sizing import flight_sizing as fs

    built = sizing_cases.prepare(vehicles)
    if built:
        p = dataclasses.replace(built[0], ga={"population": 4, "generations": 1})
        summarise(fs.size_case(p, sizing_cases.ga_options(p, 0), frame=False))
    return len(built)


#: What the workers of a study build before its first case, by built-in evaluator: the
#: work a study's cases share, from their settings (in the parent), and the function that
#: builds it in a worker (:func:`aeroshell.studies.run.warm_worker`).
PREPARE: dict[str, tuple[Callable, Callable]] = {
    "size": (sizing_cases.shared_vehicles, _prepare_size)}


def resolve(name: str) -> Callable:
    """The evaluator a study names: a key of :data:`EVALUATORS` or ``"module:function"``."""
    if name in EVALUATORS:
        return EVALUATORS[name]
    if ":" in name:
        module, _, attr = name.partition(":")
        try:
            fn = getattr(importlib.import_module(module), attr)
        except (ImportError, AttributeError) as exc:
            raise ValueError(f"evaluator {name!r} cannot be imported: {exc}") from None
        if not callable(fn):
            raise ValueError(f"evaluator {name!r} is not a function")
        return fn
    raise ValueError(f"unknown evaluator {name!r}; built-in: {', '.join(EVALUATORS)} "
                     f"(or 'package.module:function')")
