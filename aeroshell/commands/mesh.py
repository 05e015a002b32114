"""``aeroshell mesh``: build, import, scale and export aeroshell meshes."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from aeroshell.commands import _defaults as defaults


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "mesh", help="build or import a mesh and print its summary",
        description="Build a parametric aeroshell mesh (or import one) and print its summary.",
    )
    kinds = p.add_subparsers(dest="kind", metavar="KIND", required=True)

    def common(q: argparse.ArgumentParser) -> None:
        q.add_argument("-o", "--output", help="write the mesh (.stl, .obj, .ply or .glb)")
        q.add_argument("--max-edge", type=float, help="longest edge, m (resolution knob)")
        q.add_argument("--faces", type=int, help="aim for about this many faces instead")
        q.add_argument("--scale", type=float, default=1.0,
                       help="photographic scale factor (lengths x s) [1]")
        q.add_argument("--json", action="store_true", help="print the summary as one JSON object")
        q.set_defaults(run=run)

    q = kinds.add_parser("sphere-cone", help="sphere-cone with toroidal shoulder and backshell")
    q.add_argument("--diameter", type=float, default=10.0, help="base diameter D, m [10]")
    q.add_argument("--half-angle", type=float, default=70.0, help="cone half-angle, deg [70]")
    q.add_argument("--nose-radius", type=float, help="nose radius, m [D/4]")
    q.add_argument("--shoulder-radius", type=float, default=0.0, help="shoulder radius, m [0]")
    q.add_argument("--backshell-half-angle", type=float,
                   default=defaults.PATHFINDER_BACKSHELL_HALF_ANGLE_DEG,
                   help="backshell cone half-angle, deg [46.63, Pathfinder]")
    q.add_argument("--backshell-top-ratio", type=float,
                   default=defaults.PATHFINDER_BACKSHELL_TOP_RATIO,
                   help="backshell closeout radius / (D/2) [0.275]")
    common(q)

    q = kinds.add_parser("ellipsled", help="ellipsled (ellipsoidal nose, cylinder, flat base)")
    q.add_argument("--length", type=float, default=30.0, help="length, m [30]")
    q.add_argument("--diameter", "--width", dest="width", type=float, default=10.0,
                   help="width (diameter), m [10]")
    q.add_argument("--height", type=float, help="height, m [= width]")
    q.add_argument("--nose-fineness", type=float, default=1.0,
                   help="nose length / half-width [1: hemisphere]")
    common(q)

    q = kinds.add_parser("tension-cone",
                         help="sphere-cone or ellipsled with a tension-cone IAD, or the IAD alone")
    q.add_argument("--diameter", type=float, default=30.0, help="deployed IAD diameter, m [30]")
    q.add_argument("--body", choices=["sphere-cone", "ellipsled"], default="sphere-cone",
                   help="rigid body: Pathfinder-like sphere-cone or round ellipsled [sphere-cone]")
    q.add_argument("--body-diameter", type=float, default=10.0,
                   help="rigid body diameter, m [10]")
    q.add_argument("--body-length", type=float, default=None,
                   help="ellipsled length, m [30] (with --body ellipsled)")
    q.add_argument("--nose-fineness", type=float, default=None,
                   help="ellipsled nose length / half-width [1] (with --body ellipsled)")
    q.add_argument("--attach-angle", type=float, default=defaults.IAD_ATTACH_ANGLE_DEG,
                   help="shell half-angle at the attachment, deg "
                        f"[{defaults.IAD_ATTACH_ANGLE_DEG:g}]")
    q.add_argument("--rim-angle", type=float, default=defaults.IAD_RIM_ANGLE_DEG,
                   help=f"shell half-angle at the torus, deg [{defaults.IAD_RIM_ANGLE_DEG:g}]")
    q.add_argument("--torus-ratio", type=float, default=defaults.IAD_TORUS_MINOR_RATIO,
                   help="torus minor radius / deployed diameter "
                        f"[{defaults.IAD_TORUS_MINOR_RATIO:g}]")
    q.add_argument("--alone", action="store_true", help="the IAD alone, without the rigid body")
    common(q)

    q = kinds.add_parser("case", help="every vehicle of a built-in case, into a folder")
    q.add_argument("name", help=f"case name ({', '.join(defaults.case_names())}) or a .toml file")
    q.add_argument("-o", "--output", "--out-dir", dest="out_dir", default="meshes",
                   metavar="DIR", help="folder for the meshes [meshes]")
    q.add_argument("--format", default="stl", choices=["stl", "obj", "ply", "glb"])
    q.add_argument("--json", action="store_true", help="print the summaries as one JSON object")
    q.set_defaults(run=run_case)

    q = kinds.add_parser("import", help="check, repair and summarise a user mesh")
    q.add_argument("file", help="STL, OBJ, PLY, GLB or OFF file in the body frame")
    q.add_argument("--no-repair", action="store_true",
                   help="refuse any defect instead of repairing it")
    common(q)


#: The option behind each shape field, per kind (for messages that name what the user typed).
_OPTIONS = {
    "sphere-cone": {"diameter": "--diameter", "half_angle_deg": "--half-angle",
                    "nose_radius": "--nose-radius", "shoulder_radius": "--shoulder-radius",
                    "backshell_half_angle_deg": "--backshell-half-angle",
                    "backshell_top_ratio": "--backshell-top-ratio"},
    "ellipsled": {"length": "--length", "width": "--diameter", "height": "--height",
                  "nose_fineness": "--nose-fineness"},
    "body": {"diameter": "--body-diameter", "width": "--body-diameter",
             "length": "--body-length", "nose_fineness": "--nose-fineness",
             "nose_radius": "--body-diameter"},
    "tension-cone": {"iad_diameter": "--diameter", "diameter": "--diameter",
                     "attach_angle_deg": "--attach-angle", "rim_angle_deg": "--rim-angle",
                     "torus_minor_ratio": "--torus-ratio", "attach_radius": "--body-diameter",
                     "shell_thickness": "--diameter"},
}


def _named(kind: str, make):
    """``make()``, with a ValueError prefixed by the option of the field it names first."""
    import re

    try:
        return make()
    except ValueError as exc:
        msg = str(exc)
        hits = [(m.start(), opt) for field, opt in _OPTIONS[kind].items()
                for m in [re.search(rf"\b{field}\b", msg)] if m]
        if not hits:
            raise
        raise ValueError(f"{min(hits)[1]}: {msg}") from None


def _check_numbers(args: argparse.Namespace) -> None:
    """Every numeric option finite (also the ones this kind does not use)."""
    from aeroshell.checks import validate

    for dest, value in vars(args).items():
        if isinstance(value, float):
            validate.number("--" + dest.replace("_", "-"), value)


def shape_from_args(args: argparse.Namespace):
    """The shape dataclass that the arguments describe (validated)."""
    from aeroshell.geometry import shapes

    _check_numbers(args)
    if args.kind == "sphere-cone":
        rn = args.nose_radius if args.nose_radius is not None else args.diameter / 4
        return _named("sphere-cone", lambda: shapes.SphereCone(
            diameter=args.diameter, half_angle_deg=args.half_angle, nose_radius=rn,
            shoulder_radius=args.shoulder_radius,
            backshell_half_angle_deg=args.backshell_half_angle,
            backshell_top_ratio=args.backshell_top_ratio,
        ))
    if args.kind == "ellipsled":
        return _named("ellipsled", lambda: shapes.Ellipsled(
            length=args.length, width=args.width, height=args.height,
            nose_fineness=args.nose_fineness,
        ))
    if args.kind == "tension-cone":
        if args.body == "ellipsled":
            body = _named("body", lambda: shapes.Ellipsled(
                length=30.0 if args.body_length is None else args.body_length,
                width=args.body_diameter,
                nose_fineness=1.0 if args.nose_fineness is None else args.nose_fineness))
        else:
            for opt, v in (("--body-length", args.body_length),
                           ("--nose-fineness", args.nose_fineness)):
                if v is not None:
                    raise ValueError(f"{opt} is for --body ellipsled, not --body sphere-cone")
            body = _named("body", lambda: shapes.pathfinder_like(args.body_diameter))
        vehicle = _named("tension-cone", lambda: shapes.IADVehicle(
            body=body, iad_diameter=args.diameter,
            attach_angle_deg=args.attach_angle, rim_angle_deg=args.rim_angle,
            torus_minor_ratio=args.torus_ratio,
        ))
        return vehicle.iad if args.alone else vehicle
    raise ValueError(f"unknown mesh kind {args.kind!r}")


def _scale(value: float) -> float:
    from aeroshell.checks import validate

    return validate.in_range("--scale", value, 1e-6, 1e6)


def run(args: argparse.Namespace) -> int:
    from aeroshell.checks import validate
    from aeroshell.commands import _args
    from aeroshell.commands._outputs import plan_outputs
    from aeroshell.geometry import exchange, properties, shapes

    scale = _scale(args.scale)
    edge = _args.max_edge(args.max_edge)
    if args.faces is not None:
        validate.integer("--faces (target_faces)", args.faces, 500, 20_000_000)
        _args.check_faces(args.faces, "--faces")
    inputs = [_args.path_text(args.file, "FILE")] if args.kind == "import" else []
    outputs = plan_outputs(args, inputs=inputs,
                           suffixes={"--output": tuple(exchange.EXPORT_FORMATS)})
    if args.kind == "import":
        for opt, v in (("--max-edge", args.max_edge), ("--faces", args.faces)):
            if v is not None:
                raise ValueError(f"{opt} is for a built shape; mesh import keeps the file's "
                                 "faces")
        shape = None
    else:
        shape = shape_from_args(args)
        if scale != 1.0:
            try:
                shape = shape.scaled(scale)
            except ValueError as exc:
                raise ValueError(f"--scale {scale:g}: {exc}") from None
        if args.faces is None:
            try:
                n = shapes.estimate_faces(shape, edge)
            except ValueError as exc:
                raise ValueError(f"--max-edge: {exc}") from None
            _args.check_faces(n, "--max-edge")
    with outputs.commit():
        if shape is None:
            mesh = exchange.load(args.file, repair=not args.no_repair, scale=scale)
            _args.check_faces(len(mesh.faces), "FILE")
        else:
            mesh = shapes.build(shape, max_edge=edge, target_faces=args.faces)
        info = properties.summary(mesh)
        if shape is not None and hasattr(shape, "properties"):
            info["properties"] = shape.properties()
        if args.output:
            exchange.export(mesh, outputs["--output"])
            info["output"] = str(args.output)
    if args.json:
        _args.print_json(info)
    else:
        print(format_summary(info, title=_title(args)))
    return 0


def run_case(args: argparse.Namespace) -> int:
    from aeroshell import cases
    from aeroshell.commands import _args
    from aeroshell.commands._outputs import plan_outputs
    from aeroshell.geometry import exchange, properties, shapes

    outputs = plan_outputs(args, inputs=[_args.path_text(args.name, "NAME")])
    case = cases.load(args.name)
    for name, v in case.vehicles.items():
        _args.check_faces(shapes.estimate_faces(v.shape, v.max_edge), f"case {name} max_edge")
    if not case.vehicles:
        raise ValueError(f"case {args.name!r} has no [vehicles] to mesh")
    out = Path(args.out_dir)
    result = {}
    with outputs.commit():
        stage = outputs.folder("--out-dir")
        for name, v in case.vehicles.items():
            mesh = shapes.build(v.shape, max_edge=v.max_edge)
            exchange.export(mesh, stage / f"{name}.{args.format}")
            info = properties.summary(mesh)
            info["output"] = str(out / f"{name}.{args.format}")
            result[name] = info
    if args.json:
        _args.print_json(result)
    else:
        for name, info in result.items():
            print(format_summary(info, title=name))
            print()
    return 0


def _title(args: argparse.Namespace) -> str:
    return args.file if args.kind == "import" else args.kind


def format_summary(info: dict, title: str = "mesh") -> str:
    """Human-readable summary (areas in m², volume in m³, lengths in m)."""
    c = info["centroid"]
    lines = [
        f"{title}",
        f"  faces          {info['faces']:>12,d}   watertight: "
        f"{'yes' if info['watertight'] else 'NO'}",
        f"  total area     {info['total_area']:>12.3f} m^2",
    ]
    for k, v in info["areas"].items():
        lines.append(f"    {k:<12} {v:>12.3f} m^2")
    lines += [
        f"  volume         {info['volume']:>12.3f} m^3",
        f"  projected area {info['projected_area']:>12.3f} m^2 (along x)",
        f"  centroid       ({c[0]:.4f}, {c[1]:.4f}, {c[2]:.4f}) m",
    ]
    ref = info.get("reference") or {}
    if ref:
        lines.append(f"  reference      S = {ref['area']:.4f} m^2, L = {ref['length']:.4f} m")
    for k, v in (info.get("properties") or {}).items():
        lines.append(f"  {k:<26} {float(v):.6g}")
    for r in info.get("repairs", []):
        lines.append(f"  repaired: {r}")
    if "output" in info:
        lines.append(f"  written to {info['output']}")
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(0)
