"""Fly, size as you fly, constrain and optimise one case (the paper's III.D loop).

A case file holds one ``[flight]`` table (read by :func:`aeroshell.trajectory.flight_case.load`)
and, for sizing, two more tables (documented in docs/sizing.md):

``[sizing]``
    ``arrival_mass`` (kg), ``n_engines`` (default 1), ``k_source`` (``blunt`` | ``paper`` |
    ``vehicle``, or ``k_structure``/``k_backshell`` numbers), ``heatshield_row``,
    ``engine_sizing`` (``flown``, the default: the engine for the peak thrust flown, T/W <= 3 a
    constraint | ``tw_limit``: for T/W 3 on the entry weight; docs/sizing.md, "One engine
    rule"), ``iad_mass_model`` (``elements`` | ``paper-implied``), ``iad_mass_fraction``
    (the paper-implied reading's m_IAD/m0, default 0.0357), ``backshell_jettison_at_ignition``,
    ``heatshield_jettison_at_ignition``, ``fly_jettisons``, ``crew`` (apply the crew
    g limit), ``crew_limit_file``, ``dry_margin``, ``propellant_margin``,
    ``[[sizing.constraints]]`` (user constraints, see :mod:`aeroshell.sizing.constraints`).
``[optimisation]``
    ``population``, ``generations``, ``seed``, ``descent_dt`` (the gravity turn's time step
    while optimising, s; RK4 at 0.2 s gives the 0.05 s propellant to 1e-8) and
    ``[optimisation.variables]``: each key a
    dotted path into the :class:`aeroshell.trajectory.fly.FlightConfig` (``"entry.fpa_deg"``,
    ``"bank.bank_deg"``, ``"decelerator.throttle"``), each value ``[lower, upper]`` (the same
    bounds for every element of a vector field).

The objective flies the case with the design variables, sizes it as it flew
(:func:`aeroshell.sizing.ledger.size_flight`), evaluates the constraints and returns the payload.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from aeroshell.checks import schema, validate
from aeroshell.sizing import case_schema
from aeroshell.sizing import constraints as cs
from aeroshell.sizing import ledger as lg
from aeroshell.sizing import mass_models as mm
from aeroshell.sizing import optimise as op
from aeroshell.sizing import scale_factors as sf

_SIZING_KEYS = {"arrival_mass", "n_engines", "k_source", "k_structure", "k_backshell",
                "heatshield_row", "engine_sizing", "backshell_jettison_at_ignition",
                "heatshield_jettison_at_ignition", "fly_jettisons", "crew",
                "crew_limit_file", "dry_margin", "dry_margin_basis", "propellant_margin",
                "constraints", "iad_mass_model", "iad_mass_fraction",
                "description"}
#: The one engine rule of every built-in case (docs/sizing.md, "One engine rule"): one engine
#: (Eq. 8 is written for "the engine", III.C.4) sized for the thrust it flies (III.E.2: "the
#: trade between thrust level (engine mass) and burn time"), the thrust-to-weight ratio on the
#: entry weight <= 3 a constraint (III.C.4: "constrained to be less than three").
ENGINE_SIZING = "flown"
N_ENGINES = 1
_OPT_KEYS = {"population", "generations", "seed", "variables", "descent_dt", "description"}


@dataclass(frozen=True)
class Variable:
    """A design variable: a dotted path into the FlightConfig, its bounds and, for a vector
    field, the element index."""

    path: str
    lower: float
    upper: float
    index: int | None = None
    label: str = ""

    @property
    def name(self) -> str:
        if self.label:
            return self.label
        return self.path if self.index is None else f"{self.path}[{self.index}]"


@dataclass(frozen=True)
class SizingProblem:
    """A case ready to optimise: its flight, sizing settings, constraints and variables."""

    name: str
    flight: object
    sizing: lg.SizingConfig
    variables: tuple
    crew: bool = False
    curve: tuple | None = field(default=None, compare=False)
    user: tuple = ()
    ga: dict = field(default_factory=dict, compare=False)
    k_label: str = ""


def _read(name_or_path) -> tuple[dict, str]:
    from aeroshell.trajectory import flight_case

    p = Path(str(name_or_path))
    where = f"case {str(name_or_path)!r}:"
    if p.suffix == ".toml":
        if not p.is_file():
            raise ValueError(f"case file {str(p)!r} does not exist or is not a file")
        text, name = p.read_text(), p.stem
    else:
        valid = flight_case.names()
        if str(name_or_path) not in valid:
            raise ValueError(f"unknown case {str(name_or_path)!r}; valid cases: "
                             f"{', '.join(valid)} (or a .toml file)")
        text = (flight_case.CASES_DIR / f"{name_or_path}.toml").read_text()
        name = str(name_or_path)
    data = schema.read_toml(text, where[:-1])
    case_schema.check(where, data)  # [sizing], [optimisation]: keys, types, ranges
    return data, name


def sized_flight(name_or_path):
    """The case's flight with the size-as-you-fly jettison hook
    (:class:`aeroshell.sizing.ledger.Jettison`) when the case has a ``[sizing]`` table that flies
    its jettisons; ``None`` otherwise (a plain flight case, or one
    :func:`aeroshell.trajectory.flight_case.load` will refuse with its reason)."""
    from aeroshell.trajectory import flight_case

    p = Path(str(name_or_path))
    if (p.suffix == ".toml" and not p.is_file()) or (
            p.suffix != ".toml" and str(name_or_path) not in flight_case.names()):
        return None
    data, _ = _read(name_or_path)  # a file that is not TOML or fails the schema: one line
    if "sizing" not in data:
        return None
    problem = load(name_or_path)
    if not problem.sizing.fly_jettisons:
        return None
    return dataclasses.replace(problem.flight, jettison=lg.Jettison(problem.sizing))


def _get(obj, path: str):
    for part in path.split("."):
        if obj is None or not hasattr(obj, part):
            raise ValueError(f"design variable {path!r}: the flight has no {part!r} there")
        obj = getattr(obj, part)
    return obj


#: Fields whose dataclass has a ``with_<field>`` equal to its ``replace`` (see :func:`_set`).
_FAST_SET = ("bank_deg", "throttle")


def _set(obj, path: str, value):
    head, _, rest = path.partition(".")
    if not rest:
        fast = getattr(obj, f"with_{head}", None) if head in _FAST_SET else None
        if fast is not None:
            # the replace, bit for bit, without re-checking what the design does not change
            # (trajectory.fly.BankProfile.with_bank_deg, decelerators.Retropropulsion.
            # with_throttle: the Mach breakpoints' sort, the burn's velocities)
            return fast(value)
        return dataclasses.replace(obj, **{head: value})
    return dataclasses.replace(obj, **{head: _set(getattr(obj, head), rest, value)})


def variables_from(table: dict, flight) -> tuple:
    """The design variables of an ``[optimisation.variables]`` table (see the module doc)."""
    out = []
    for path, bounds in table.items():
        if not (isinstance(bounds, list | tuple) and len(bounds) == 2):
            raise ValueError(f"design variable {path!r}: bounds must be [lower, upper], "
                             f"got {bounds!r}")
        lo = validate.number(f"{path} lower", bounds[0])
        hi = validate.number(f"{path} upper", bounds[1])
        if not hi > lo:
            raise ValueError(f"design variable {path!r}: upper {hi:g} must exceed lower {lo:g}")
        cur = _get(flight, path)
        if isinstance(cur, tuple | list | np.ndarray):
            labels = [""] * len(cur)
            if path == "bank.bank_deg":  # the profile keeps its Mach breakpoints ascending
                labels = [f"bank_deg_mach_{m:g}" for m in flight.bank.mach]
            elif path == "decelerator.throttle":
                labels = [f"throttle_{v:.0f}_m_per_s" for v in flight.decelerator.velocities]
            out.extend(Variable(path, lo, hi, i, labels[i]) for i in range(len(cur)))
        else:
            out.append(Variable(path, lo, hi))
    return tuple(out)


def apply(flight, variables, x, **top):
    """The flight with the design vector ``x`` applied (vector fields as tuples), and the
    top-level fields ``top`` replaced too (e.g. ``jettison``): one replace of the flight
    (one validation of the whole configuration), not one per variable."""
    vec: dict[str, list] = {}
    sub: dict[str, object] = {}  # top-level field -> its new value
    for v, xi in zip(variables, x, strict=True):
        head, _, rest = v.path.partition(".")
        if v.index is None:
            if rest:
                sub[head] = _set(sub.get(head, getattr(flight, head)), rest, float(xi))
            else:
                sub[head] = float(xi)
        else:
            if v.path not in vec:  # the field's current values, read once per vector
                vec[v.path] = list(_get(flight, v.path))
            vec[v.path][v.index] = float(xi)
    for path, vals in vec.items():
        head, _, rest = path.partition(".")
        sub[head] = (_set(sub.get(head, getattr(flight, head)), rest, tuple(vals)) if rest
                     else tuple(vals))
    sub.update(top)
    if not sub:
        return flight
    with_design = getattr(flight, "with_design", None)  # FlightConfig: the design's fields
    return with_design(**sub) if with_design is not None else dataclasses.replace(flight, **sub)


def load(name_or_path, k_areas: sf.ScaleFactors | None = None) -> SizingProblem:
    """A :class:`SizingProblem` from a built-in case name or a case file (a bad one: one
    ``ValueError`` line naming the file)."""
    try:
        return _load(name_or_path, k_areas)
    except ValueError as exc:
        raise schema.prefixed(f"case {str(name_or_path)!r}:", exc) from None


def _load(name_or_path, k_areas: sf.ScaleFactors | None = None) -> SizingProblem:
    from aeroshell.trajectory import decelerators, flight_case

    data, name = _read(name_or_path)
    flight = flight_case.load(name_or_path)
    s = dict(data.get("sizing", {}))
    bad = sorted(set(s) - _SIZING_KEYS)
    if bad:
        raise ValueError(f"[sizing]: unknown key(s) {', '.join(bad)}; valid: "
                         f"{', '.join(sorted(_SIZING_KEYS))}")
    o = dict(data.get("optimisation", {}))
    bad = sorted(set(o) - _OPT_KEYS)
    if bad:
        raise ValueError(f"[optimisation]: unknown key(s) {', '.join(bad)}; valid: "
                         f"{', '.join(sorted(_OPT_KEYS))}")
    if "k_structure" in s or "k_backshell" in s:
        k = {"k_structure": float(s.get("k_structure", 1.0)),
             "k_backshell": float(s.get("k_backshell", 1.0)), "source": "case file"}
    else:
        source = s.get("k_source", "blunt")
        if source == "vehicle" and k_areas is None:
            k_areas = vehicle_areas(flight)
        k = sf.k_factors(source, k_areas)
    dec = flight.decelerator
    chute = dec.diameter if isinstance(dec, decelerators.Parachute) else None
    iad_props = None
    if isinstance(dec, decelerators.IAD):
        iad_props = dec.tension_cone(flight.shape).properties() if hasattr(
            dec, "tension_cone") else _iad_properties(flight.shape, dec.diameter)
    divert = flight.descent.divert_dv if flight.descent is not None else 0.0
    cfg = lg.SizingConfig(
        entry_mass=flight.mass, arrival_mass=s.get("arrival_mass"),
        k_structure=k["k_structure"], k_backshell=k["k_backshell"], k_source=k["source"],
        n_engines=int(s.get("n_engines", N_ENGINES)), parachute_diameter=chute,
        iad_properties=iad_props, divert_delta_v=divert,
        backshell_jettison_at_ignition=bool(s.get("backshell_jettison_at_ignition", False)),
        heatshield_jettison_at_ignition=bool(s.get("heatshield_jettison_at_ignition", True)),
        fly_jettisons=bool(s.get("fly_jettisons", True)),
        heatshield_row=s.get("heatshield_row", "tps+structure"),
        engine_sizing=s.get("engine_sizing", ENGINE_SIZING),
        iad_mass_model=s.get("iad_mass_model", "elements"),
        iad_mass_fraction=float(s.get("iad_mass_fraction", mm.PAPER_IMPLIED_IAD_FRACTION)),
        isp=flight.descent.isp if flight.descent is not None else 350.0,
        dry_margin=float(s.get("dry_margin", 0.15)),
        dry_margin_basis=s.get("dry_margin_basis", "systems"),
        propellant_margin=float(s.get("propellant_margin", 0.10)))
    crew = bool(s.get("crew", False))
    curve = cs.load_limit_curve(s.get("crew_limit_file")) if crew else None
    user = tuple(dict(c) for c in s.get("constraints", []))
    if flight.skip_altitude is None:
        flight = dataclasses.replace(flight, skip_altitude=cs.SKIP_ALTITUDE_LIMIT)
    if "descent_dt" in o and flight.descent is not None:
        flight = dataclasses.replace(flight, descent=dataclasses.replace(
            flight.descent, dt=validate.in_range("[optimisation] descent_dt", o["descent_dt"],
                                                 1e-4, 1.0, "s")))
    variables = variables_from(dict(o.get("variables", {})), flight)
    ga = {k2: o[k2] for k2 in ("population", "generations", "seed") if k2 in o}
    return SizingProblem(name, flight, cfg, variables, crew, curve, user, ga, k["source"])


#: The blunt reference of the k factors: the paper's 10 m sphere-cone at its trim angle.
BLUNT_REFERENCE_ALPHA_DEG = -19.3


def vehicle_areas(flight, max_edge: float | None = None) -> sf.ScaleFactors:
    """The k-factor areas of the flight's own vehicle (``[flight.aero] shape`` at its
    ``alpha_deg``) against the paper's blunt reference (``pathfinder_like(10)`` at -19.3 deg),
    with the definitions of :mod:`aeroshell.aero.areas`."""
    from aeroshell.geometry import shapes

    if flight.shape is None:
        raise ValueError("[sizing] k_source = 'vehicle' needs the vehicle's shape "
                         "([flight.aero] shape); or choose k_source 'paper' or 'blunt'")
    edge = max_edge if max_edge is not None else 0.25
    return sf.scale_factors(flight.shape.build(max_edge=edge), math.radians(flight.alpha_deg),
                            shapes.pathfinder_like(10.0).build(max_edge=edge),
                            math.radians(BLUNT_REFERENCE_ALPHA_DEG))


def _iad_properties(shape, diameter: float) -> dict:
    from aeroshell.geometry import shapes

    body = shape if shape is not None else shapes.pathfinder_like(10.0)
    return shapes.IADVehicle(body=body, iad_diameter=diameter).properties()


def evaluate_design(x, problem: SizingProblem, keep: bool = False,
                    frame: bool = True) -> op.Evaluation:
    """Fly ``problem`` with design ``x``, size it, constrain it: the payload (kg).

    ``keep`` puts the ledger and the flight in ``info``; the flight's history is a pandas
    DataFrame when ``frame`` (the default), else numpy columns
    (:class:`aeroshell.trajectory.result.HistoryColumns`: the same numbers, no pandas)."""
    from aeroshell.trajectory import fly as tfly

    t0 = time.perf_counter()
    top = {"jettison": lg.Jettison(problem.sizing)} if problem.sizing.fly_jettisons else {}
    flight = apply(problem.flight, problem.variables, x, **top)
    # the loop reads columns only: numpy columns, no DataFrame; the kept flight (the optimum,
    # written by `size -o`) has its DataFrame
    res = tfly.fly(flight, history=True if keep and frame else "columns", stride=5)
    t1 = time.perf_counter()
    led = lg.size_flight(res, problem.sizing)
    cons = tuple(cs.evaluate(res, led, crew=problem.crew, curve=problem.curve,
                             user=problem.user))
    t2 = time.perf_counter()
    info = {"t_trajectory": t1 - t0, "t_sizing": t2 - t1, "rows": led.rows(),
            "feasible_flight": bool(res.summary.get("feasible", False)),
            "reason": res.summary.get("reason", "")}
    if keep:
        info.update(ledger=led, flight=res)
    payload = led.payload
    return op.Evaluation(payload if math.isfinite(payload) else -math.inf, cons, info)


@dataclass
class SizeResult:
    """An optimised case: the GA's result, the optimum's flight, ledger and constraints."""

    problem: SizingProblem
    optimum: op.OptimisationResult
    ledger: lg.Ledger
    flight: object
    constraints: list

    @property
    def feasible(self) -> bool:
        """Every constraint met and a positive payload: a design that lands nothing (its
        subsystems outweigh the entry mass, e.g. a large dry margin) is not a solution."""
        return (self.optimum.feasible and all(c.satisfied for c in self.constraints)
                and self.ledger.payload > 0.0)

    def binding(self) -> cs.Constraint:
        """The most violated constraint; ``payload`` (kg, > 0) when only the payload fails."""
        if all(c.satisfied for c in self.constraints) and not self.ledger.payload > 0.0:
            m0 = self.ledger.config.entry_mass
            return cs.Constraint("payload", float(self.ledger.payload), 0.0, kind="lower",
                                 unit="kg", scale=m0)
        return cs.binding(self.constraints)


def size_case(problem: SizingProblem, options: op.GAOptions | None = None,
              frame: bool = True) -> SizeResult:
    """Maximise the payload of ``problem`` (a fixed design is flown once if it has no
    variables). ``frame``: the optimum's flight history as a pandas DataFrame (False: numpy
    columns, for a caller that writes no frame: ``aeroshell size`` without ``-o``)."""
    if options is None:
        options = op.GAOptions(**problem.ga)
    if problem.variables and not options.initial:
        nominal = [_get(problem.flight, v.path) if v.index is None
                   else _get(problem.flight, v.path)[v.index] for v in problem.variables]
        options = dataclasses.replace(options, initial=(tuple(nominal),))
    fn = functools.partial(evaluate_design, problem=problem)
    if problem.variables:
        lo = [v.lower for v in problem.variables]
        hi = [v.upper for v in problem.variables]
        best = op.optimise(fn, lo, hi, [v.name for v in problem.variables], options)
        x = np.array([best.x[v.name] for v in problem.variables])
    else:
        x = np.zeros(0)
        e = fn(x)
        best = op.OptimisationResult({}, e.objective, all(c.violation <= 0
                                                            for c in e.constraints), e,
                                     None, 1, 0.0, 0.0)
    final = evaluate_design(x, problem, keep=True, frame=frame)
    return SizeResult(problem, best, final.info["ledger"], final.info["flight"],
                      list(final.constraints))


def centre(problem: SizingProblem) -> np.ndarray:
    """The design at the centre of ``problem``'s box: each variable halfway between its
    bounds (in the variable's own units)."""
    return np.array([0.5 * (v.lower + v.upper) for v in problem.variables])


def fly_centre(problem: SizingProblem) -> op.Evaluation:
    """Evaluate ``problem``'s box-centre design (:func:`centre`): the flight that loads a
    vehicle's kernels from numba's cache."""
    return evaluate_design(centre(problem), problem)


def warm_up(_=None) -> int:
    """In a worker: import the flying and sizing modules and fly the built-in ``msl`` case's
    middle design once, so that the kernels are loaded from numba's cache before the first
    real item (a fresh worker's first case took 5 s where a warm one took 0.25 s); the
    executors' ``warm`` runs it. Returns the worker's pid."""
    import os

    fly_centre(load("msl"))
    return os.getpid()
