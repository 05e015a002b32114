"""``aeroshell calibrate``: one shape parameter for a target L/D at a target angle of attack.

``aeroshell calibrate ellipsled --parameter nose_fineness --target-ld 0.68 --alpha 35``

``FAMILY`` is a shape family (``ellipsled``, ``sphere-cone``, ``tension-cone``/``iad``) with
its default parameters, or a built-in vehicle name (``ellipsled_10x30``, ...) to start from
that vehicle; ``--set name=value`` changes other parameters first. ``--bracket LOW,HIGH``
is the interval searched (a default exists for the usual free parameters). A target no value
in the bracket reaches is refused with the reachable L/D range. ``-o FILE`` writes the
calibrated mesh (.stl, .obj, .ply, .glb).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys

from aeroshell.commands import _args
from aeroshell.commands import _defaults as defaults

#: Default brackets of the usual free parameters, per family.
DEFAULT_BRACKETS = {
    ("Ellipsled", "nose_fineness"): (0.5, 3.0),
    ("SphereCone", "half_angle_deg"): (50.0, 80.0),
    ("SphereCone", "nose_radius"): (0.5, 4.0),
    ("IADVehicle", "rim_angle_deg"): (65.0, 85.0),
}


def _families():
    from aeroshell.geometry import shapes

    return {
        "ellipsled": shapes.Ellipsled,
        "sphere-cone": shapes.pathfinder_like,
        "tension-cone": shapes.IADVehicle,
        "iad": shapes.IADVehicle,
    }


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "calibrate", help="find a shape parameter for a target L/D at a target alpha",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("family", metavar="FAMILY",
                   help="ellipsled | sphere-cone | tension-cone, or a built-in vehicle name")
    p.add_argument("--parameter", required=True, help="name of the shape field to vary")
    p.add_argument("--target-ld", type=float, required=True, help="target L/D")
    p.add_argument("--alpha", type=float, required=True, help="angle of attack, deg")
    p.add_argument("--bracket", default=None, help="LOW,HIGH values of the parameter")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="set another shape parameter first (repeatable)")
    p.add_argument("--max-edge", type=float, default=None, help="mesh resolution, m")
    p.add_argument("--samples", type=int, default=9, help="bracket samples [9]")
    p.add_argument("--model", default="modified-newtonian",
                   help=f"pressure model: {', '.join(defaults.MODELS)}")
    p.add_argument("--mach", default="inf", help="Mach number (default inf)")
    p.add_argument("-o", "--output", default=None, help="write the calibrated mesh")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.set_defaults(run=run)


def base_shape(family: str):
    """The starting shape of ``family`` (a family name or a built-in vehicle name)."""
    from aeroshell import cases

    fam = _families()
    if family in fam:
        return fam[family]()
    vehicles = cases.load("baseline").vehicles
    if family in vehicles:
        return vehicles[family].shape
    raise ValueError(f"unknown family {family!r}; valid: {', '.join(fam)} or a vehicle: "
                     f"{', '.join(vehicles)}")


def _apply_sets(shape, sets: list[str]):
    for item in sets:
        if "=" not in item:
            raise ValueError(f"--set must be NAME=VALUE, got {item!r}")
        name, value = (s.strip() for s in item.split("=", 1))
        names = [f.name for f in dataclasses.fields(shape)]
        if name not in names:
            raise ValueError(f"--set: {type(shape).__name__} has no parameter {name!r}; "
                             f"valid: {', '.join(names)}")
        v = _args.one_float(value, f"--set {name}")
        try:
            shape = dataclasses.replace(shape, **{name: v})
        except (TypeError, ValueError) as exc:
            raise ValueError(f"--set {name}={value}: {exc}") from None
    return shape


def run(args) -> int:
    from aeroshell.checks import validate
    from aeroshell.commands._outputs import plan_outputs
    from aeroshell.geometry import exchange, shapes

    validate.in_range("--alpha", args.alpha, -180.0, 180.0, "deg")
    validate.in_range("--target-ld", args.target_ld, -5.0, 5.0)
    validate.integer("--samples", args.samples, 2, 200)
    mach = float(_args.mach_numbers(str(args.mach), "--mach", one=True)[0])
    from aeroshell.aero import flow

    validate.choice("--model", args.model, flow.MODELS)
    edge = _args.max_edge(args.max_edge)
    outputs = plan_outputs(args, suffixes={"--output": tuple(exchange.EXPORT_FORMATS)})
    base = _apply_sets(base_shape(args.family), args.set)
    from aeroshell.aero import calibrate as cal

    try:
        cal._check_parameter(base, args.parameter)
    except ValueError as exc:
        raise ValueError(f"--parameter: {exc}") from None
    if args.bracket is None:
        key = (type(base).__name__, args.parameter)
        if key not in DEFAULT_BRACKETS:
            raise ValueError(f"give --bracket LOW,HIGH for {args.parameter!r} of "
                             f"{type(base).__name__}")
        bracket = DEFAULT_BRACKETS[key]
    else:
        b = _args.floats(args.bracket, "--bracket")
        if b.size != 2 or not b[1] > b[0]:
            raise ValueError(f"--bracket must be LOW,HIGH with LOW < HIGH, got {args.bracket!r}")
        bracket = (float(b[0]), float(b[1]))
    faces = 0
    for v in bracket:  # both ends must be valid shapes, of a size that can be meshed
        try:
            shape = dataclasses.replace(base, **{args.parameter: v})
            faces = max(faces, shapes.estimate_faces(shape, edge))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"--bracket {args.parameter}={v:g}: {exc}") from None
    _args.check_faces(faces, "--max-edge")
    with outputs.commit():
        res = cal.calibrate(base, args.parameter, args.target_ld, math.radians(args.alpha),
                            bracket, mach=mach, max_edge=edge, samples=args.samples,
                            model=args.model)
        if args.output:
            exchange.export(res.shape.build(edge), outputs["--output"])
    if args.output:
        print(f"wrote {args.output}", file=sys.stderr)
    if args.json:
        _args.print_json(res.as_dict())
    else:
        print(f"{type(res.shape).__name__}: {res.parameter} = {res.value:.6g} gives "
              f"L/D {res.ld:.5f} at alpha {res.alpha_deg:g} deg "
              f"(target {res.target_ld:g}; reachable {res.reachable[0]:.4g}..."
              f"{res.reachable[1]:.4g} over {res.parameter} in "
              f"[{res.bracket[0]:g}, {res.bracket[1]:g}]; {res.evaluations} meshes)")
    return 0
