"""A study's settings -> a sizing problem: a sizing case file with the study's overrides.

A case of the ``size`` evaluator is a sizing case (the format of ``aeroshell/cases/*.toml``:
``[flight]``, ``[sizing]``, ``[optimisation]``, read by :func:`aeroshell.sizing.flight_sizing.load`)
changed by the study's settings. The paper's two trade vehicles ship as
``studies/cases/paper_blunt.toml`` and ``paper_slender.toml``.

Settings (all optional; SI inside, the unit in the name at the edge)
--------------------------------------------------------------------
case
    A case file path, a built-in flight case name (``human``, ``msl``) or ``paper_blunt`` /
    ``paper_slender``; default from ``vehicle``.
vehicle
    ``sphere_cone_10m`` (paper_blunt) or ``ellipsled_10x30`` (paper_slender).
scale
    Photographic scale of the vehicle (> 0; the paper's 8 x 24 and 6 x 18 m ellipsleds are
    0.8 and 0.6): area x s², lengths and nose radius x s, the slender k factors x s (their
    areas scale with s², the factors with its square root), the aerodynamic coefficients kept.
entry_mass_t, entry_velocity_kms
    Entry mass (t) and inertial entry speed (km/s).
fpa_deg
    A fixed entry flight-path angle (deg): removed from the design variables.
decelerator
    ``iad20`` / ``iad30`` / ``iad50`` (tension-cone IAD of that diameter, deployed at Mach 5,
    jettisoned at Mach 0.8 where the terminal descent starts),
    ``srp`` (supersonic retropropulsion, the ten throttle settings become design variables),
    ``none``, or a table ``{label, type = "iad", diameter = ...}``.
k_structure, k_backshell
    The slender-body factors (Eqs. 3 and 5), replacing the case's.
perturb, perturb_factor
    A sizing-model group (:data:`aeroshell.sizing.ledger.MULTIPLIER_GROUPS`, or ``nominal``)
    multiplied by ``perturb_factor`` (default 1.1: the paper's +10 %).
multipliers
    ``{group: factor}``, more than one at once.
iad_mass_model, iad_mass_fraction
    The IAD mass model (``elements``: Eq. 6 from aeroshell's element models; ``paper-implied``:
    ``iad_mass_fraction x m0``, calibrated to the paper's text, default 0.25/7 = 0.0357;
    :class:`aeroshell.sizing.ledger.SizingConfig`), replacing the case's ``[sizing]`` keys.
tw_limit
    Thrust-to-weight limit of the descent and the retropropulsion (Mars weight, default 3).
landing_elevation_m
    The landing site's elevation above the MOLA areoid (m, -9000 to 22000), replacing the
    case's ``[flight.site] elevation_mola`` (the areoid is kept; docs/trajectory.md, "Where the
    ground is"). The trade cases' default is 0 m (aeroshell's choice, the paper is silent).
dt_s
    The trajectory's fixed RK4 step (s, 0.001 to 5), given to every phase: the flight's
    ``dt`` and the gravity turn's (the paper's case files fly 0.2 s in both). For a step
    convergence study; a GA's optima follow the last bits of its flights, so another step
    lands the GA elsewhere (``benchmarks/paper_trades_step.py``).
population, generations
    The GA's size (default the case's ``[optimisation]``).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from importlib import resources
from pathlib import Path

from aeroshell.checks import validate

#: The vehicles of the paper's trades and their case files.
VEHICLES = {"sphere_cone_10m": "paper_blunt", "ellipsled_10x30": "paper_slender"}
#: Decelerators by name.
DECELERATORS = {"iad20": 20.0, "iad30": 30.0, "iad50": 50.0, "srp": None, "none": None}


def case_path(name: str) -> str:
    """The file (or built-in flight case name) a ``case`` setting names."""
    own = resources.files("aeroshell.studies") / "cases" / f"{name}.toml"
    if own.is_file():
        return str(own)
    return name


@functools.lru_cache(maxsize=16)
def _base(case: str):
    """The case's SizingProblem, read once per process (a mesh heating model solves the
    vehicle's aerothermal database when the case is read)."""
    from aeroshell.sizing import flight_sizing

    return flight_sizing.load(case_path(case))


@functools.lru_cache(maxsize=32)
def _iad_table(shape, diameter: float) -> tuple[tuple, tuple]:
    """(mach, CD on pi D²/4) of the vehicle with a tension cone: aeroshell's panel solution,
    once per process (the flight would otherwise mesh and solve it on every trajectory)."""
    import numpy as np
    from aeroshell.trajectory import decelerators

    a = decelerators.iad_aero(shape, diameter)
    cd = np.asarray(a.cd)[:, 0] * a.area / (math.pi * diameter**2 / 4.0)
    return tuple(float(m) for m in a.mach), tuple(float(c) for c in cd)


@functools.lru_cache(maxsize=32)
def _iad_properties(shape, diameter: float) -> dict:
    from aeroshell.geometry import shapes

    return shapes.IADVehicle(body=shape, iad_diameter=diameter).properties()


def _decelerator(spec, flight, tw: float):
    from aeroshell.trajectory import decelerators as dc

    if spec is None:
        return flight.decelerator
    if isinstance(spec, dict):
        kind = validate.choice("decelerator type", spec.get("type", "iad"), ("iad", "srp"))
        diameter = spec.get("diameter")
        spec = "srp" if kind == "srp" else ("iad", validate.positive(
            "decelerator diameter", diameter, "m"))
    elif spec in DECELERATORS:
        spec = "srp" if spec == "srp" else ("none" if spec == "none" else
                                            ("iad", DECELERATORS[spec]))
    else:
        raise ValueError(f"decelerator must be one of {', '.join(DECELERATORS)} or a table "
                         f"{{type = 'iad', diameter = ...}}, got {spec!r}")
    if spec == "none":
        return None
    if spec == "srp":
        return dc.Retropropulsion(tw=tw)
    diameter = float(spec[1])
    if flight.shape is None:
        raise ValueError("an IAD needs the case's vehicle shape ([flight.aero] shape)")
    mach, cd = _iad_table(flight.shape, diameter)
    deploy = getattr(flight.decelerator, "deploy_mach", 5.0) if isinstance(
        flight.decelerator, dc.IAD) else 5.0
    # jettisoned at Mach 0.8: the terminal descent follows directly (paper III.C.3, "once a
    # subsonic speed is reached"; a bare capsule of beta ~ 200-400 kg/m² would otherwise
    # accelerate back above Mach 1 and never stage)
    return dc.IAD(diameter=diameter, deploy_mach=deploy, jettison_mach=0.8, mach=mach, cd=cd)


def _scaled_heating(case: str, flight, shape, sc: float):
    """The case's heating on the vehicle scaled by ``sc``: Sutton-Graves (q ~ R_n^-1/2) moves
    its grid by ``-ln(sc)/2``; a mesh model is solved again on the scaled shape (turbulent
    acreage heating scales otherwise, about as the running length^-1/5)."""
    from aeroshell.trajectory import heating

    grid = _mesh_heating(case, flight.alpha_deg, shape, sc)
    if grid is not None:
        return grid
    h = flight.heating
    return heating.HeatingGrid(h.ln_rho, h.ln_v, h.ln_q - 0.5 * math.log(sc),
                               f"{h.label} x scale {sc:g}")


@functools.lru_cache(maxsize=32)
def _mesh_heating(case: str, alpha_deg: float, shape, sc: float):
    """A mesh heating model of ``case`` solved on the scaled ``shape`` (None: Sutton-Graves)."""
    import tomllib

    from aeroshell.trajectory import flight_case

    table = dict(tomllib.loads(Path(case_path(case)).read_text()).get("flight", {})
                 .get("heating", {}))
    model = table.get("model", "sutton-graves")
    if model == "sutton-graves":
        return None
    if model != "mesh":
        raise ValueError(f"scale: the heating model {model!r} of {case} cannot be scaled "
                         "(use sutton-graves or mesh)")
    if "shape" in table:
        from aeroshell.geometry import shapes

        shape = shapes.from_spec(table.pop("shape")).scaled(sc)
    for key in ("max_edge", "nose_radius"):
        if key in table:
            table[key] = float(table[key]) * sc
    return flight_case.heating_from_table(table, shape, alpha_deg)


def ga_options(problem, seed: int, initial=()):
    """The GA options of a sizing problem's ``ga`` settings (population, generations; default
    24 and 15) for one serial run from ``seed`` (reduced mod 2**32), optionally seeded with
    ``initial`` designs."""
    from aeroshell.sizing import optimise as op

    ga = dict(problem.ga)
    return op.GAOptions(population=int(ga.get("population", 24)),
                        generations=int(ga.get("generations", 15)), seed=seed % 2**32,
                        workers=1, executor="serial", progress=False, initial=tuple(initial))


def problem(settings: dict):
    """The :class:`aeroshell.sizing.flight_sizing.SizingProblem` of a study case (see the module
    doc)."""
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.sizing import ledger as lg
    from aeroshell.trajectory import decelerators as dc

    s = dict(settings)
    vehicle = s.get("vehicle")
    if isinstance(vehicle, dict):
        vehicle = vehicle.get("label")
    if "case" in s:
        case = str(s["case"])
    elif vehicle is not None:
        case = VEHICLES.get(vehicle)
        if case is None:
            raise ValueError(f"vehicle must be one of {', '.join(VEHICLES)} (or give a case), "
                             f"got {vehicle!r}")
    else:
        case = "paper_blunt"
    base = _base(case)
    flight, cfg = base.flight, base.sizing
    tw = validate.positive("tw_limit", s.get("tw_limit", cfg.thrust_to_weight_limit))

    # vehicle scale (photographic: the coefficients kept, areas x s^2, lengths x s)
    sc = validate.positive("scale", s.get("scale", 1.0))
    k_s, k_b = cfg.k_structure, cfg.k_backshell
    if sc != 1.0:
        aero = dataclasses.replace(flight.aero, area=flight.aero.area * sc * sc,
                                   ref_length=flight.aero.ref_length * sc)
        shape = None if flight.shape is None else flight.shape.scaled(sc)
        flight = dataclasses.replace(flight, aero=aero, shape=shape,
                                     heating=_scaled_heating(case, flight, shape, sc))
        if k_s != 1.0 or k_b != 1.0:
            k_s, k_b = k_s * sc, k_b * sc
    k_s = validate.positive("k_structure", s.get("k_structure", k_s))
    k_b = validate.positive("k_backshell", s.get("k_backshell", k_b))

    mass = (validate.positive("entry_mass_t", s["entry_mass_t"], "t") * 1000.0
            if "entry_mass_t" in s else flight.mass)
    entry = flight.entry
    if "entry_velocity_kms" in s:
        entry = dataclasses.replace(entry, speed=validate.positive(
            "entry_velocity_kms", s["entry_velocity_kms"], "km/s") * 1000.0)
    fixed_fpa = "fpa_deg" in s and s["fpa_deg"] is not None
    if fixed_fpa:
        entry = dataclasses.replace(entry, fpa_deg=validate.in_range(
            "fpa_deg", s["fpa_deg"], -90.0, 0.0, "deg", low_open=True, high_open=True))
    if s.get("landing_elevation_m") is not None:
        elev = validate.in_range("landing_elevation_m", s["landing_elevation_m"], -9000.0,
                                 22000.0, "m")
        flight = dataclasses.replace(flight, datum=flight.datum.with_elevation(
            elev, "study setting landing_elevation_m"))
    dec = _decelerator(s.get("decelerator"), dataclasses.replace(flight, mass=mass), tw)
    descent = flight.descent
    if descent is not None and tw != descent.tw_max:
        descent = dataclasses.replace(descent, tw_max=tw)
    step = {}
    if s.get("dt_s") is not None:
        step["dt"] = validate.in_range("dt_s", s["dt_s"], 1.0e-3, 5.0, "s")
        if descent is not None:
            descent = dataclasses.replace(descent, dt=step["dt"])
    flight = dataclasses.replace(flight, mass=mass, entry=entry, decelerator=dec,
                                 descent=descent, **step)

    mult = dict(s.get("multipliers", {}))
    perturb = s.get("perturb", "nominal")
    if perturb != "nominal":
        validate.choice("perturb", perturb, ("nominal", *lg.MULTIPLIER_GROUPS))
        mult[perturb] = mult.get(perturb, 1.0) * validate.positive(
            "perturb_factor", s.get("perturb_factor", 1.1))
    iad_props = (_iad_properties(flight.shape, dec.diameter) if isinstance(dec, dc.IAD)
                 else None)
    arrival = cfg.arrival_mass if cfg.arrival_mass is not None and cfg.arrival_mass >= mass \
        else None
    iad_model = validate.choice("iad_mass_model", s.get("iad_mass_model", cfg.iad_mass_model),
                                ("elements", "paper-implied"))
    iad_fraction = validate.in_range("iad_mass_fraction",
                                     s.get("iad_mass_fraction", cfg.iad_mass_fraction), 0, 1)
    cfg = dataclasses.replace(cfg, iad_mass_model=iad_model, iad_mass_fraction=iad_fraction)
    cfg = dataclasses.replace(cfg, entry_mass=mass, arrival_mass=arrival, k_structure=k_s,
                              k_backshell=k_b, iad_properties=iad_props,
                              parachute_diameter=(dec.diameter if isinstance(dec, dc.Parachute)
                                                  else None),
                              thrust_to_weight_limit=tw, multipliers=tuple(mult.items()))

    table = {}
    for v in base.variables:
        table.setdefault(v.path, [v.lower, v.upper])
    if fixed_fpa:
        table.pop("entry.fpa_deg", None)
    if isinstance(dec, dc.Retropropulsion):
        table["decelerator.throttle"] = [0.0, 1.0]
    else:
        table.pop("decelerator.throttle", None)
    variables = fs.variables_from(table, flight)
    ga = dict(base.ga)
    for key in ("population", "generations"):
        if key in s:
            ga[key] = validate.integer(key, s[key], 4 if key == "population" else 1, 100_000)
    name = Path(case).stem
    return dataclasses.replace(base, name=name, flight=flight, sizing=cfg,
                               variables=variables, ga=ga,
                               k_label=f"{base.k_label}" + (f" x scale {sc:g}" if sc != 1 else ""))


#: The settings that decide what a process builds once per vehicle and keeps: the case read
#: (with a ``"mesh"`` heating model, its mesh and heating grid), an IAD's panel table and
#: element properties, a scaled vehicle's heating (:func:`shared_vehicles`).
VEHICLE_KEYS = ("case", "vehicle", "decelerator", "scale")


def shared_vehicles(settings: list[dict]) -> list[dict]:
    """The vehicles that two or more of ``settings`` fly: each one's :data:`VEHICLE_KEYS`
    settings, in first-seen order.

    What every worker of a study meets again and again, so it may build them while it starts
    (:func:`prepare`, the study runner's warm-up) rather than in its first case of each. A
    vehicle of one case alone is left to that case: built in one worker, not in every one.
    """
    import json

    seen: dict[str, list] = {}
    for s in settings:
        v = {k: s[k] for k in VEHICLE_KEYS if k in s}
        entry = seen.setdefault(json.dumps(v, sort_keys=True, default=str), [v, 0])
        entry[1] += 1
    return [v for v, n in seen.values() if n >= 2]


def prepare(vehicles: list[dict]) -> list:
    """In a worker: build each of ``vehicles`` (:func:`shared_vehicles`) into this process's
    caches, through :func:`problem` of its settings alone, and fly its box-centre design once
    (the kernels its flight needs, e.g. the retropropulsion's, loaded from numba's cache). A
    vehicle that does not build is skipped: its cases fail in their own evaluation, with the
    error recorded there. Returns the sizing problems built."""
    from aeroshell.sizing import flight_sizing

    built = []
    for v in vehicles:
        try:
            p = problem(v)
            flight_sizing.fly_centre(p)
        except Exception:  # noqa: BLE001 - each case records its own error
            continue
        built.append(p)
    return built
