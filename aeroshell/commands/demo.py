"""``aeroshell demo``: the main job a new user runs first.

It builds the paper's baseline vehicles into a folder and prints their summaries. Later
stages (aerodynamic database, trim, sizing, the viewer page) add their steps here.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tqdm import tqdm

from aeroshell import cases
from aeroshell.commands.mesh import format_summary
from geometry import mesh as gmesh
from geometry import shapes


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="build the baseline vehicles and print their summaries",
                       description=__doc__)
    p.add_argument("--out", default="demo_out", help="output folder [demo_out]")
    p.add_argument("--case", default="baseline", help="built-in case [baseline]")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    case = cases.load(args.case)
    out = Path(args.out)
    print(f"aeroshell demo: case {case.name!r} — {case.description}")
    for name, v in tqdm(case.vehicles.items(), desc="meshes", unit="vehicle", file=sys.stderr):
        mesh = shapes.build(v.shape, max_edge=v.max_edge)
        path = gmesh.export(mesh, out / "meshes" / f"{name}.stl")
        info = gmesh.summary(mesh)
        if hasattr(v.shape, "properties"):
            info["properties"] = v.shape.properties()
        info["output"] = str(path)
        tqdm.write(format_summary(info, title=name) + "\n", file=sys.stdout)
    print(f"aeroshell demo: wrote {out}/")
    return 0
