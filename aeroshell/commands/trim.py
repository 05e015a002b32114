"""``aeroshell trim``: CG trim line for a trim angle, or trim angles for a CG.

``aeroshell trim MESH --alpha=-19.3 [--json] [--plot trim.png] [--csv line.csv]``
    The CG trim line at ``--alpha`` (deg): CG positions ``(x, z)`` (m) in the symmetry plane,
    inside the body, that trim there, with ``Cm_alpha`` (per rad) and the stable segment.
``aeroshell trim MESH --cg 2.0,0,0.35 [--range -90:90] [--json]``
    Every trim angle of attack of that CG in the range (deg), with ``Cm_alpha`` and the
    stability flag (a CG with ``y != 0`` also trims in sideslip).

``MESH`` is a mesh file or a built-in vehicle name (``sphere_cone_10m``, ``ellipsled_10x30``,
...); for a built-in vehicle without ``--alpha`` or ``--cg`` its design trim angle is used.
``--table FILE`` takes the coefficients from an aerodynamic table (``aeroshell aero -o``)
instead of the panel solver; an angle outside the table is refused.
"""

from __future__ import annotations

import math
import sys

from aeroshell.commands import _args
from aeroshell.commands import _defaults as defaults


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "trim", help="CG trim line for a trim angle, or trim angles for a CG",
        description=__doc__, formatter_class=__import__("argparse").RawDescriptionHelpFormatter,
    )
    p.add_argument("mesh", metavar="MESH", help="mesh file or built-in vehicle name")
    p.add_argument("--alpha", default=None, help="trim angle of attack, deg (trim line)")
    p.add_argument("--cg", default=None, help="centre of gravity x,y,z, m (trim angles)")
    p.add_argument("--range", default="-90:90",
                   help="alpha range for --cg, deg, written --range=LOW:HIGH "
                   "(default -90:90, or the whole table)")
    p.add_argument("--beta", type=float, default=0.0, help="sideslip, deg (default 0)")
    p.add_argument("--mach", default="inf", help="Mach number (default inf)")
    p.add_argument("--model", default="modified-newtonian",
                   help=f"pressure model: {', '.join(defaults.MODELS)}")
    p.add_argument("--shadow", default="occlusion", help="occlusion | backface")
    p.add_argument("--table", default=None, help="aerodynamic table file (.csv or .parquet)")
    p.add_argument("--points", type=int, default=101, help="points along the trim line [101]")
    p.add_argument("--max-edge", type=float, default=None,
                   help="mesh resolution for a built-in vehicle, m")
    p.add_argument("--plot", default=None, help="write the trim-line figure (.png)")
    p.add_argument("--csv", default=None, help="write the trim-line points (.csv)")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.set_defaults(run=run)


def run(args) -> int:
    from aeroshell.checks import validate
    from aeroshell.commands._outputs import plan_outputs

    if args.alpha is not None and args.cg is not None:
        raise ValueError("give either --alpha (trim line) or --cg (trim angles), not both")
    if args.cg is not None and (args.plot is not None or args.csv is not None):
        raise ValueError("--plot and --csv are for a trim line (--alpha), not for --cg")
    if args.alpha is not None:
        validate.in_range("--alpha", _args.one_float(args.alpha, "--alpha", "deg"),
                          -180.0, 180.0, "deg")
    cg = _args.vector3(args.cg, "--cg") if args.cg is not None else None
    rng = _range(args.range)
    validate.in_range("--beta", args.beta, -90.0, 90.0, "deg")
    mach = float(_args.mach_numbers(str(args.mach), "--mach", one=True)[0])
    from aeroshell.aero import flow

    validate.choice("--model", args.model, flow.MODELS)
    validate.choice("--shadow", args.shadow, ("occlusion", "backface"))
    validate.integer("--points", args.points, 3, 100_000)
    edge = _args.max_edge(args.max_edge)
    if args.table is not None:
        _args.path_text(args.table, "--table")
    outputs = plan_outputs(args, inputs=[args.mesh, args.table],
                           suffixes={"--plot": (".png", ".pdf", ".svg"), "--csv": (".csv",)})
    _args.check_mesh_size(args.mesh, edge)

    from aeroshell.aero import table as atable
    from aeroshell.aero import trim

    tab = atable.read_table(args.table) if args.table else None
    kw = {"model": args.model, "shadow": args.shadow}
    beta = math.radians(args.beta)

    if cg is not None:
        with outputs.commit():
            body, vehicle = _args.resolve_mesh(args.mesh, edge)
            if tab is None or args.range != "-90:90":
                rad = (math.radians(rng[0]), math.radians(rng[1]))
            else:
                rad = None
            if tab is not None:
                pts = trim.trim_points(tab, cg, rad, beta, mach, mesh=body)
            else:
                pts = trim.trim_points(body, cg, rad, beta, mach, **kw)
        stable = [t for t in pts if t.stable]
        out = {"cg": [float(c) for c in cg], "trims": [t.as_dict() for t in pts],
               "trim_alpha_deg": min(stable, key=lambda t: abs(t.alpha)).alpha_deg
               if stable else None}
        if args.json:
            _args.print_json(out)
        else:
            if not pts:
                print(f"no trim angle for CG {tuple(float(c) for c in cg)} m in the range")
            for t in pts:
                c = t.coefficients
                print(f"trim alpha {t.alpha_deg:9.4f} deg  beta {t.beta_deg:7.4f} deg  "
                      f"Cm_alpha {t.cm_alpha:+.5f} /rad  {'stable' if t.stable else 'UNSTABLE'}"
                      f"  L/D {c['LD']:.4f}  CD {c['CD']:.4f}")
        return 0

    with outputs.commit():
        body, vehicle = _args.resolve_mesh(args.mesh, edge)
        alpha_deg = _args.alpha_deg_or_trim(args.alpha, vehicle,
                                            "give --alpha (trim line) or --cg (trim angles)")
        line = trim.trim_line(body, math.radians(alpha_deg), beta, mach, n=args.points,
                              table=tab, **({} if tab is not None else kw))
        if args.csv:
            line.as_frame().to_csv(outputs["--csv"], index=False, float_format="%.10g")
        if args.plot:
            from aeroshell.aero.trim_plot import plot_trim_line

            plot_trim_line(body, line, outputs["--plot"],
                           title=f"{args.mesh}: CG trim line at alpha_T = {alpha_deg:g} deg")
    if args.csv:
        print(f"wrote {len(line.points)} trim-line points to {args.csv}", file=sys.stderr)
    if args.plot:
        print(f"wrote {args.plot}", file=sys.stderr)
    if args.json:
        _args.print_json(line.as_dict())
    else:
        _print_line(line)
    return 0


def _range(text: str) -> tuple[float, float]:
    parts = str(text).split(":")
    if len(parts) != 2:
        raise ValueError(f"--range must be LOW:HIGH in deg, got {text!r}")
    lo, hi = (_args.one_float(x, "--range", "deg") for x in parts)
    for v in (lo, hi):
        if not -180.0 <= v <= 180.0:
            raise ValueError(f"--range must be within [-180, 180] deg, got {text!r}")
    if hi <= lo:
        raise ValueError(f"--range must have LOW < HIGH, got {text!r}")
    return lo, hi


def _print_line(line) -> None:
    def _say(text: str) -> None:
        print(_args.no_negative_zero(text))

    c = line.coefficients
    _say(f"CG trim line at alpha_T = {line.alpha_deg:g} deg  (L/D {c['LD']:.4f}, "
          f"CD {c['CD']:.4f}, CL {c['CL']:.4f})")
    ax = "none" if line.axis_crossing is None else f"{line.axis_crossing:.4f} m"
    _say(f"  crosses the axis at x = {ax}; direction (x, z) = "
          f"({line.direction[0]:.4f}, {line.direction[1]:.4f})")
    if line.neutral_point is not None:
        _say(f"  neutral point (Cm_alpha = 0) at (x, z) = ({line.neutral_point[0]:.4f}, "
              f"{line.neutral_point[1]:.4f}) m")
    for a, b in line.stable_segments():
        _say(f"  stable   ({a[0]:8.4f}, {a[1]:8.4f}) -> ({b[0]:8.4f}, {b[1]:8.4f}) m")
    for a, b in line.unstable_segments():
        _say(f"  UNSTABLE ({a[0]:8.4f}, {a[1]:8.4f}) -> ({b[0]:8.4f}, {b[1]:8.4f}) m")
    _say(f"  Cm_alpha along the line: {min(line.cm_alpha):+.5f} .. "
          f"{max(line.cm_alpha):+.5f} /rad")
