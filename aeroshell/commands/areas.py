"""``aeroshell areas``: wetted, total, backshell (non-wetted) and per-region areas at an attitude.

``aeroshell areas MESH --alpha=-19.3 [--beta 0] [--json]``

*Wetted* is the area the freestream impacts (windward faces, ``n . v < 0``, not screened by
another part of the body; see :mod:`aeroshell.aero.areas`); ``backshell_area`` is ``total - wetted``
(the paper's non-wetted, effective backshell area of Eq. 5). ``MESH`` is a mesh file or a
built-in vehicle name; without ``--alpha`` a built-in vehicle's design trim angle is used.
JSON keys: ``wetted_area``, ``total_area``, ``backshell_area``, ``geometric_backshell_area``,
``areas`` and ``wetted`` (per region, m²), ``alpha_deg``, ``beta_deg``.
"""

from __future__ import annotations

import argparse
import math

from aeroshell.commands import _args


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "areas", help="wetted, total and backshell areas at an attitude",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("mesh", metavar="MESH", help="mesh file or built-in vehicle name")
    p.add_argument("--alpha", default=None, help="angle of attack, deg")
    p.add_argument("--beta", type=float, default=0.0, help="sideslip, deg (default 0)")
    p.add_argument("--shadow", default="occlusion", help="occlusion | backface")
    p.add_argument("--min-inclination", type=float, default=0.0,
                   help="count only faces inclined more than this to the flow, deg (default 0)")
    p.add_argument("--max-edge", type=float, default=None,
                   help="mesh resolution for a built-in vehicle, m")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.set_defaults(run=run)


def run(args) -> int:
    from aeroshell.checks import validate

    if args.alpha is not None:
        validate.in_range("--alpha", _args.one_float(args.alpha, "--alpha", "deg"),
                          -180.0, 180.0, "deg")
    validate.in_range("--beta", args.beta, -90.0, 90.0, "deg")
    validate.in_range("--min-inclination", args.min_inclination, 0.0, 90.0, "deg",
                      high_open=True)
    validate.choice("--shadow", args.shadow, ("occlusion", "backface"))
    edge = _args.max_edge(args.max_edge)
    _args.check_mesh_size(args.mesh, edge)
    from aeroshell.aero import areas

    body, vehicle = _args.resolve_mesh(args.mesh, edge)
    alpha_deg = _args.alpha_deg_or_trim(args.alpha, vehicle)
    res = areas.areas_at(body, math.radians(alpha_deg), math.radians(args.beta),
                         shadow=args.shadow, min_inclination=math.radians(args.min_inclination))
    if args.json:
        _args.print_json(res.as_dict())
        return 0
    print(f"areas at alpha {alpha_deg:g} deg, beta {args.beta:g} deg (m^2)")
    print(f"  wetted    {res.wetted_area:10.3f}")
    print(f"  total     {res.total_area:10.3f}")
    print(f"  backshell {res.backshell_area:10.3f}  (total - wetted)")
    if res.geometric_backshell_area is not None:
        print(f"  geometric backshell regions {res.geometric_backshell_area:10.3f}")
    for name, a in res.areas.items():
        print(f"  {name:<14s} {a:10.3f}  wetted {res.wetted[name]:10.3f}")
    return 0
