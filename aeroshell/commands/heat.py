"""``aeroshell heat``: convective and radiative heat flux on a vehicle, or a heating database.

Examples::

    aeroshell heat sphere_cone_10m --velocity 5000 --density 3e-4 --alpha=-19.3 --json
    aeroshell heat ellipsled_10x30 --velocity 4000 --density 1e-3 --regime auto
    aeroshell heat sphere_cone_10m --database heat.parquet --alpha=-19.3

Flags
-----
``MESH``              mesh file (body frame, m) or built-in vehicle name (``--max-edge``).
``--velocity``        freestream speed, m/s (> 0).   ``--density`` freestream density, kg/m^3 (> 0).
``--alpha``           angle(s) of attack, deg (a built-in vehicle defaults to its trim angle);
                      a negative range or list needs the = form.  ``--beta`` sideslip, deg.
``--regime``          laminar | turbulent | auto [turbulent, the paper's assumption].
``--edge``            newtonian | sonic-corner edge state [newtonian] (docs/heating.md).
``--gamma-eff``       effective shock-layer ratio of specific heats [the gas's, 1.29].
``--temperature``     freestream temperature, K [180] (speed of sound, enthalpy).
``--wall-temperature`` K [300].  ``--hot-wall`` Tauber's (1 - h_w/H_0) factor at stagnation.
``--nose-radius``     effective nose radius, m [from the mesh].  ``--re-theta`` transition [200].
``--database PATH``   write a heating database (``.parquet``, or ``.csv`` + sidecar) over
                      ``--alpha`` x ``--density-range`` x ``--velocity-range`` instead of one
                      condition.
``--json``            one JSON object on stdout, SI with the unit in each name
                      (``peak_heat_flux_W_m2``, ``nose_radius_m``); the text output prints
                      heat fluxes in W/cm^2 (1 W/cm^2 = 1e4 W/m^2) and says so.
"""

from __future__ import annotations

import argparse
import math

#: The edge-state models of aeroshell.aero.heating (kept here so that --help does not import numba).
EDGE_MODELS = ("newtonian", "sonic-corner")
REGIMES = ("laminar", "turbulent", "auto")
#: ``--json`` names of the quantities that have a unit: SI, the unit in the name (the text
#: output prints heat fluxes in W/cm^2 and says so).
JSON_NAMES = {"stagnation_heat_flux": "stagnation_heat_flux_W_m2",
              "radiative_heat_flux": "radiative_heat_flux_W_m2",
              "peak_heat_flux": "peak_heat_flux_W_m2", "peak_point": "peak_point_m",
              "peak_running_length": "peak_running_length_m",
              "stagnation_point": "stagnation_point_m", "nose_radius": "nose_radius_m"}

#: Physical ranges of the heating condition and model options, checked before any work.
#: Densities: six decades below the continuum limit (aeroshell.aero.heating.RHO_CONTINUUM, 1e-6
#: kg/m^3,
#: where a note already says the relations overpredict) up to the flight-condition maximum;
#: below that the products of the boundary-layer relations underflow (1e-300 gave NaN).
HEAT_DENSITY_RANGE = (1e-12, 100.0)  # kg/m^3
#: Speeds: 1 m/s (the models' hypersonic range starts at aeroshell.aero.heating.V_MIN_VALID, a note
#: below it) up to the flight-condition maximum; 1e-300 m/s divided by zero.
HEAT_VELOCITY_RANGE = (1.0, 20000.0)  # m/s
#: Effective nose radius: a 1 mm leading edge to a 1 km body (Sutton-Graves goes as
#: 1/sqrt(R_n): 1e-300 m gave 2.4e155 W/m^2).
NOSE_RADIUS_RANGE = (1e-3, 1e3)  # m
#: Momentum-thickness Reynolds number of transition: the values in use lie between about 100
#: and 1000 (the default 200); one decade either side is accepted.
RE_THETA_RANGE = (10.0, 1e4)
#: Largest heat flux reported as a result (W/m^2), 1 MW/cm^2: over 800 times the peak heat-rate
#: limit the sizing holds designs to (aeroshell.sizing.constraints.PEAK_HEAT_RATE_LIMIT, 1200
#: W/cm^2).
#: Above it the condition is outside what the relations describe and the result is an error,
#: not a number.
HEAT_FLUX_MAX = 1e10


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "heat", help="heat flux on a vehicle (stagnation, acreage, peak) or a heating database",
        description="Stagnation (Sutton-Graves, Tauber-Sutton radiative) and acreage (Lees "
                    "laminar, Eckert turbulent) heat flux on a mesh at one condition, or a "
                    "heating database over density x speed x alpha (docs/heating.md).",
        epilog="A range or list starting with a negative angle needs the = form: "
               "--alpha=-25:-15:5 (a plain --alpha -19.3 works)",
    )
    p.add_argument("mesh", metavar="MESH", help="mesh file or built-in vehicle name")
    p.add_argument("--velocity", type=float, default=None, help="freestream speed, m/s")
    p.add_argument("--density", type=float, default=None, help="freestream density, kg/m^3")
    p.add_argument("--alpha", default=None,
                   help="angle of attack, deg (database: a list or START:STOP:STEP)")
    p.add_argument("--beta", type=float, default=0.0, help="sideslip, deg [0]")
    p.add_argument("--regime", default="turbulent", help="laminar | turbulent | auto")
    p.add_argument("--edge", default="newtonian",
                   help="edge state: newtonian | sonic-corner [newtonian]")
    p.add_argument("--gamma", type=float, default=1.29,
                   help="freestream ratio of specific heats [1.29, cold CO2]")
    p.add_argument("--gamma-eff", type=float, default=None,
                   help="effective shock-layer ratio of specific heats [--gamma]")
    p.add_argument("--temperature", type=float, default=180.0, help="freestream T, K [180]")
    p.add_argument("--wall-temperature", type=float, default=300.0, help="wall T, K [300]")
    p.add_argument("--hot-wall", action="store_true",
                   help="apply (1 - h_w/H_0) to the stagnation heating")
    p.add_argument("--nose-radius", type=float, default=None,
                   help="effective nose radius, m [from the mesh]")
    p.add_argument("--re-theta", type=float, default=200.0,
                   help="momentum-thickness Reynolds number of transition (auto) [200]")
    p.add_argument("--max-edge", type=float, default=None, help="mesh size of a built-in, m")
    p.add_argument("--database", default=None, metavar="PATH",
                   help="write a heating database (.parquet or .csv) instead of one condition")
    p.add_argument("--density-range", default="1e-7:1e-1",
                   help="database densities LOW:HIGH, kg/m^3 [1e-7:1e-1]")
    p.add_argument("--velocity-range", default="500:7500",
                   help="database speeds LOW:HIGH, m/s [500:7500]")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _range(text: str, name: str, low: float, high: float, unit: str) -> tuple[float, float]:
    from aeroshell.commands import _args

    parts = str(text).split(":")
    if len(parts) != 2:
        raise ValueError(f"{name} must be LOW:HIGH (two numbers, {unit}), got {text!r}")
    lo, hi = (_args.one_float(x, name, unit) for x in parts)
    if not (low <= lo < hi <= high):
        raise ValueError(f"{name} must be LOW:HIGH with {low:g} <= LOW < HIGH <= {high:g} "
                         f"{unit}, got {text!r}")
    return lo, hi


def options_from(args):
    """:class:`aeroshell.aero.heating.HeatingOptions` from the parsed flags (validated)."""
    from aeroshell.aero.flow import Gas
    from aeroshell.aero.heating import HeatingOptions
    from aeroshell.checks import validate

    validate.choice("--regime", args.regime, REGIMES)
    validate.choice("--edge", args.edge, EDGE_MODELS)
    if args.nose_radius is not None:
        validate.in_range("--nose-radius", args.nose_radius, *NOSE_RADIUS_RANGE, "m")
    validate.in_range("--re-theta", args.re_theta, *RE_THETA_RANGE)
    if args.gamma_eff is not None:
        validate.in_range("--gamma-eff", args.gamma_eff, 1.0, 5.0 / 3.0, low_open=True)
    validate.in_range("--temperature", args.temperature, 50.0, 1000.0, "K")
    validate.in_range("--wall-temperature", args.wall_temperature, 100.0, 4000.0, "K")
    return HeatingOptions(
        regime=args.regime, gas=Gas(gamma=validate.number("--gamma", args.gamma)),
        gamma_eff=args.gamma_eff, temperature=args.temperature,
        wall_temperature=args.wall_temperature, hot_wall=bool(args.hot_wall),
        re_theta_transition=args.re_theta,
        nose_radius=args.nose_radius, edge=args.edge)


def heat_condition(density, velocity) -> None:
    """``--density`` (kg/m^3) and ``--velocity`` (m/s), when given, within the physical ranges
    of the heating relations (:data:`HEAT_DENSITY_RANGE`, :data:`HEAT_VELOCITY_RANGE`)."""
    from aeroshell.checks import validate

    if density is not None:
        validate.in_range("--density", density, *HEAT_DENSITY_RANGE, "kg/m^3")
    if velocity is not None:
        validate.in_range("--velocity", velocity, *HEAT_VELOCITY_RANGE, "m/s")


def check_result(out: dict, options: str = "--density, --velocity and --nose-radius") -> None:
    """A heating result is reported only when it is physical: every heat flux finite, >= 0 and
    at most :data:`HEAT_FLUX_MAX`, every length finite. Raises ``ValueError`` (one line naming
    the quantity and the ``options`` that set it) otherwise."""
    fluxes = ("stagnation_heat_flux", "radiative_heat_flux", "peak_heat_flux")
    for key in fluxes:
        v = out.get(key)
        if v is None or not math.isfinite(v) or not 0.0 <= v <= HEAT_FLUX_MAX:
            raise ValueError(
                f"the {key.replace('_', ' ')} came out {_num(v)} W/m^2, outside [0, "
                f"{HEAT_FLUX_MAX:g}] W/m^2: {options} give a condition outside what the "
                "heating relations describe")
    for key in ("peak_point", "stagnation_point", "nose_radius", "mach",
                "peak_running_length", "turbulent_area_fraction"):
        v = out.get(key)
        vals = v if isinstance(v, list) else [v]
        if any(x is not None and not math.isfinite(float(x)) for x in vals):
            raise ValueError(f"the {key.replace('_', ' ')} came out non-finite ({v!r}): "
                             f"{options} give a condition outside what the heating relations "
                             "describe")


def checked_heating(mesh, rho: float, v: float, alpha_deg: float, beta_deg: float, opt,
                    options: str = "--density, --velocity and --nose-radius"):
    """``aeroshell.aero.heating.surface_heating`` and its summary, checked by :func:`check_result`;
    the model's warnings are shown only for a result that passes (one line for one that does not).
    Returns ``(result, summary)``."""
    import warnings

    from aeroshell.aero import heating

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = heating.surface_heating(mesh, rho, v, math.radians(alpha_deg),
                                      math.radians(beta_deg), opt)
        out = res.summary(mesh)
    check_result(out, options)
    for w in caught:
        warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    return res, out


def _num(v) -> str:
    return "none" if v is None else f"{float(v):.4g}"


def run(args: argparse.Namespace) -> int:
    from aeroshell.checks import validate
    from aeroshell.commands import _args
    from aeroshell.commands._outputs import plan_outputs

    # every option is checked, and the database file planned, before any mesh is built
    opt = options_from(args)
    validate.in_range("--beta", args.beta, -90.0, 90.0, "deg")
    _args.condition(args.density, args.velocity)
    heat_condition(args.density, args.velocity)
    alphas = None
    if args.alpha is not None:
        alphas = _args.floats(args.alpha, "--alpha")
        for a in alphas:
            validate.in_range("--alpha", a, -180.0, 180.0, "deg")
    rho_rng = _range(args.density_range, "--density-range", *HEAT_DENSITY_RANGE, "kg/m^3")
    v_rng = _range(args.velocity_range, "--velocity-range", *HEAT_VELOCITY_RANGE, "m/s")
    edge = _args.max_edge(args.max_edge)
    mesh_text = _args.path_text(args.mesh, "MESH")
    outputs = plan_outputs(args, inputs=[mesh_text], files={"--database": args.database},
                           suffixes={"--database": (".parquet", ".csv")})
    if args.database is None:
        if args.velocity is None or args.density is None:
            raise ValueError("give --velocity (m/s) and --density (kg/m^3), or --database PATH")
        if alphas is not None and alphas.size != 1:
            raise ValueError(f"--alpha takes one value at one condition (a list is for "
                             f"--database), got {alphas.size}: {args.alpha!r}")
    _args.check_mesh_size(mesh_text, edge)
    if args.database is not None:
        return _database(args, opt, alphas, rho_rng, v_rng, edge, outputs)
    from aeroshell.aero import heating

    rho, v, _ = heating.check_condition(args.density, args.velocity, opt)
    mesh, vehicle = _args.resolve_mesh(mesh_text, edge)
    alpha = float(alphas[0]) if alphas is not None else _args.alpha_deg_or_trim(
        None, vehicle, f"--alpha is required for {args.mesh!r} (no design trim angle)")
    res, summary = checked_heating(mesh, rho, v, alpha, args.beta, opt)
    out = {JSON_NAMES.get(k, k): v for k, v in summary.items()}
    out["mesh"] = str(args.mesh)
    if args.json:
        _args.print_json(out)  # the whole string is built before anything is printed
        return 0
    p = summary["peak_point"]
    print(f"{args.mesh}: rho={rho:g} kg/m^3, V={v:g} m/s (Mach {res.mach:.1f}), "
          f"alpha={alpha:g} deg, regime {opt.regime}, nose radius {res.nose_radius:.3g} m")
    print(f"  stagnation heat flux  {res.stagnation_heat_flux / 1e4:9.2f} W/cm^2 (convective, "
          f"Sutton-Graves) + {res.radiative_heat_flux / 1e4:.2f} W/cm^2 radiative "
          "(Tauber-Sutton)")
    print(f"  peak heat flux        {res.peak_heat_flux / 1e4:9.2f} W/cm^2 at x={p[0]:.3f} "
          f"y={p[1]:.3f} z={p[2]:.3f} m ({out.get('peak_region', 'surface')}, "
          f"{'turbulent' if out['peak_turbulent'] else 'laminar'}, running length "
          f"{summary['peak_running_length']:.2f} m)")
    return 0


def _database(args, opt, alphas, rho_rng, v_rng, edge, outputs) -> int:
    from aeroshell.aero import heating_table
    from aeroshell.commands import _args

    rho, vel = heating_table.default_grid(rho_rng, v_rng)
    with outputs.commit():
        mesh, vehicle = _args.resolve_mesh(args.mesh, edge)
        if alphas is None:
            alphas = [_args.alpha_deg_or_trim(None, vehicle, f"--alpha is required for "
                                              f"{args.mesh!r} (no design trim angle)")]
        db = heating_table.build_database(mesh, alphas, rho, vel, args.beta, opt)
        db.meta["source"] = str(args.mesh)
        db.write(outputs["--database"])
    summary = {"database": str(args.database), "rows": len(db), "alpha_deg": list(alphas),
               "density": [rho[0], rho[-1], int(rho.size)],
               "velocity": [vel[0], vel[-1], int(vel.size)], "meta": db.meta}
    if args.json:
        _args.print_json(summary)
    else:
        print(f"wrote {len(db)} rows to {args.database}{_args.sidecar_note(args.database)} "
              f"({rho.size} densities x {vel.size} "
              f"speeds x {len(alphas)} angles)")
    return 0
