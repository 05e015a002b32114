"""``aeroshell demo``: the main job a new user runs first.

It runs the pipeline on the paper's baseline vehicles: builds the meshes, calibrates the
ellipsled's nose to L/D 0.68 at 35°, makes aerodynamic databases (α −30…60°, Mach 10, 20, ∞),
CG trim lines with their plots, wetted/backshell areas and scale factors, packaging densities,
and a browser page of the vehicles at trim; then prints the paper's numbers beside its own.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from aeroshell import pipeline

BLUNT = "sphere_cone_10m"
SLENDER = "ellipsled_10x30"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="run the pipeline on the paper's baseline vehicles",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("-o", "--output", dest="output_dir", default="demo_out", metavar="DIR",
                   help="output folder [demo_out]")
    p.add_argument("--out", dest="output_dir", default=argparse.SUPPRESS,
                   help=argparse.SUPPRESS)  # the old spelling, kept for scripts
    p.add_argument("--case", default="baseline", help="built-in case [baseline]")
    p.add_argument("--no-page", action="store_true", help="skip the browser page")
    p.add_argument("--quiet", action="store_true", help="print only the final comparison")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from aeroshell import precompile
    from aeroshell.commands._outputs import plan_outputs

    outputs = plan_outputs(args)  # --output: a folder, written all at once at the end
    if "\x00" in str(args.case) or not str(args.case).strip():
        raise ValueError(f"--case must name a built-in case or a .toml file, got {args.case!r}")
    t0 = time.perf_counter()
    # on a new machine the flight kernel compiles in a second process meanwhile (precompile)
    with precompile.background(("flight",)) as compiling:
        from aeroshell import cases

        case = cases.load(args.case)
        if BLUNT not in case.vehicles or SLENDER not in case.vehicles:
            raise ValueError(f"--case {args.case!r} must define vehicles {BLUNT!r} and "
                             f"{SLENDER!r}")
        out = Path(args.output_dir)
        with outputs.commit():
            _run(args, out, outputs.folder("--output"), compiling)
    print(f"\naeroshell demo: wrote {out}/ in {time.perf_counter() - t0:.1f} s")
    return 0


def _run(args: argparse.Namespace, out: Path, stage: Path, compiling=None) -> None:
    """The pipeline, writing into the staging folder ``stage`` (renamed onto ``out``);
    ``compiling``: an :class:`aeroshell.precompile.Background` compiling the flight kernel,
    waited for before the first flight."""
    from tqdm import tqdm

    from aeroshell import pipeline
    from aeroshell.commands.mesh import format_summary
    from aeroshell.geometry import properties

    res = pipeline.DemoResult()
    say = (lambda *a, **k: None) if args.quiet else (lambda *a, **k: tqdm.write(*a, **k))
    steps = ["meshes", "calibration", "aero databases", "trim lines", "areas", "packaging",
             "heating", "browser page", "flights", "sizing"]
    bar = tqdm(total=len(steps), desc="demo", unit="step", file=sys.stderr,
               disable=args.quiet or None)

    def step(name: str) -> None:
        bar.set_postfix_str(name)

    step("meshes")
    built = pipeline.build_case(args.case, stage)
    if BLUNT not in built or SLENDER not in built:
        raise ValueError(f"case {args.case!r} must define vehicles {BLUNT!r} and {SLENDER!r}")
    for name, b in built.items():
        info = properties.summary(b.mesh)
        if hasattr(b.shape, "properties"):
            info["properties"] = b.shape.properties()
        say(format_summary(info, title=name) + "\n")
        res.meshes[name] = info
    bar.update()

    step("calibration")
    edge = built[SLENDER].shape.length / 120  # calibrate on the analysis mesh's resolution
    cal = pipeline.calibrate_ellipsled(built[SLENDER].shape, max_edge=edge)
    res.calibration = cal
    sled = cal.shape.build(edge)
    say(f"calibration: ellipsled nose_fineness = {cal.value:.4f} gives L/D {cal.ld:.4f} at "
        f"{cal.alpha_deg:g} deg (reachable {cal.reachable[0]:.3f}..{cal.reachable[1]:.3f})\n")
    bar.update()

    analysis = {BLUNT: built[BLUNT].mesh, SLENDER: sled}
    alphas = {BLUNT: built[BLUNT].alpha_trim_deg, SLENDER: built[SLENDER].alpha_trim_deg}

    step("aero databases")
    res.tables = pipeline.databases(analysis, stage)
    for name, t in res.tables.items():
        say(f"aero: {name}: {len(t)} rows -> {out / 'aero' / (name + '.parquet')}")
    bar.update()

    step("trim lines")
    res.trim = pipeline.trim_lines(analysis, alphas, stage)
    for name, line in res.trim.items():
        n_unstable = int((~line.stable).sum())
        say(f"trim: {name} at {line.alpha_deg:g} deg: L/D {line.coefficients['LD']:.4f}, "
            f"axis crossing x = {line.axis_crossing:.3f} m, {len(line.points)} CG points, "
            f"{n_unstable} statically unstable -> {out / 'trim' / (name + '.png')}")
    bar.update()

    step("areas")
    res.areas, res.scale_factors = pipeline.areas_and_factors(
        analysis[BLUNT], alphas[BLUNT], analysis[SLENDER], alphas[SLENDER])
    bar.update()

    step("packaging")
    res.packaging = pipeline.packaging(analysis[BLUNT], analysis[SLENDER], alphas[SLENDER])
    bar.update()

    step("heating")
    res.heating = pipeline.heating(analysis[BLUNT], alphas[BLUNT])
    h = res.heating
    say(f"heating: {BLUNT} at {alphas[BLUNT]:g} deg, turbulent, V = "
        f"{pipeline.FIGURE3_CONDITION[0]:g} m/s, rho = {pipeline.FIGURE3_CONDITION[1]:g} kg/m^3: "
        f"peak {h['peak_heat_flux'] / 1e4:.1f} W/cm^2 at x = {h['peak_point'][0]:.2f} m, "
        f"stagnation {h['stagnation_heat_flux'] / 1e4:.1f} W/cm^2")
    bar.update()

    step("browser page")
    if not args.no_page:
        views = [(name, analysis[name], alphas[name], res.trim[name]) for name in (BLUNT, SLENDER)]
        res.page = pipeline.page(views, stage)
        for line in getattr(res.page, "messages", []):
            say(f"view: {line}")
        say(f"view: open {out / 'vehicles.html'} in a browser (works offline)")
    bar.update()

    step("flights")
    if compiling is not None:  # the page was built while the flight kernel compiled
        compiling.wait()
    res.flights = pipeline.flights(stage)
    pf = res.flights["pathfinder"]
    say(f"fly: pathfinder: peak deceleration {pf['peak_deceleration']:.2f} m/s^2 at "
        f"{pf['peak_deceleration_time']:.2f} s -> {out / 'flights' / 'pathfinder.parquet'}")
    bar.update()

    step("sizing")
    res.sizing = pipeline.sizing(stage)
    ms = res.sizing["msl"]
    say("size: msl (short GA " + "x".join(str(v) for v in pipeline.DEMO_GA[:2]) + "): "
        + ", ".join(f"{k} {v:.0f}" for k, v in ms["masses"].items()) + " kg")
    bar.update()

    bar.close()

    rows = pipeline.comparison(res, BLUNT, SLENDER)
    print()
    print(f"{'quantity':<56} {'paper':>10} {'aeroshell':>11} {'diff':>8}")
    for q, paper, ours in rows:
        diff = (ours / paper - 1) * 100 if paper else math.nan
        diff = round(diff, 1) + 0.0 if math.isfinite(diff) else diff  # no "-0.0%"
        print(f"{q:<56} {paper:>10.4g} {ours:>11.4g} {diff:>+7.1f}%")
    print("(differences in areas, volume and k factors are definitions, see meshes/README.md "
          "and docs/trim_areas_sizing.md)")
    _write_summary(stage / "summary.json", res, rows)


def _write_summary(path: Path, res: pipeline.DemoResult, rows) -> None:
    from aeroshell.geometry.files import atomic_path

    data = {
        "meshes": res.meshes,
        "calibration": res.calibration.as_dict(),
        "trim": {k: v.as_dict() for k, v in res.trim.items()},
        "areas": {k: dataclasses.asdict(v) for k, v in res.areas.items()},
        "scale_factors": {"k_structure": res.scale_factors.k_structure,
                          "k_backshell": res.scale_factors.k_backshell},
        "volumes": res.packaging["volumes"],
        "ballistic": res.packaging["ballistic"],
        "heating": res.heating,
        "flights": res.flights,
        "sizing": res.sizing,
        "comparison": [{"quantity": q, "paper": p, "aeroshell": o} for q, p, o in rows],
    }
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=1, default=_json, allow_nan=False))


def _json(o):
    import numpy as np

    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    if dataclasses.is_dataclass(o):
        return dataclasses.asdict(o)
    return str(o)
