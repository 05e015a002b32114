"""``aeroshell size``: size as you fly and maximise the payload of a case (the paper's III.D).

``aeroshell size CASE [--generations N --population N --seed S --workers N] [--json] [-o DIR]
[--check] [--dispersed N [--percentile P] [--robust [--robust-samples M]]]``

``CASE`` is a built-in case (``msl``, ``human``) or a TOML file with ``[flight]``,
``[sizing]`` and ``[optimisation]`` tables (docs/sizing.md). A genetic algorithm (pymoo) varies
the case's design variables (bank angles, and the entry flight-path angle or retropropulsion
throttles where the case frees them), flies each design, sizes it as it flew and keeps the
design with the largest payload that meets every constraint. Prints the optimum design,
every constraint's value, limit and margin, and the mass breakdown laid out like the paper's
Tables 4 and 6. A case with no feasible design says so and names the binding constraint
(exit status 1). ``--json``: one object with ``payload`` (kg), ``masses`` (kg by component and
by table row, keys ``heatshield``, ``backshell``, ``payload``, ...), ``design``,
``constraints``, ``feasible``, ``binding``, ``convergence``, ``k_factors``. ``-o DIR`` writes
``trajectory.parquet``, ``ledger.csv``, ``breakdown.csv``, ``convergence.csv`` and
``convergence.png`` into a folder. The case file is checked whole before any work
(docs/sizing.md, "Case files"); ``--check`` stops after reading the sizing problem.

Sizing to percentiles (issue 22; docs/sizing.md, "Sizing to percentiles"): ``--dispersed N``
flies the optimum design N more times with the dispersions of
``aeroshell.trajectory.dispersions`` (the cited MSL delivery, atmosphere, aerodynamics, trim and
mass sigmas; seeds spawned from ``--seed``, default the case's), through the same ``--workers``,
with ``--guidance none`` (the design's open-loop bank profile, the default) or ``apollo`` (the
Apollo entry guidance built on the design's own nominal flight), and re-sizes it on the
``--percentile`` (default 99.87, 3 sigma) of the heat load (TPS), the peak dynamic pressure
(structure), the IAD's deployment q, the descent propellant and the thrust; the constraints
(crew limit, heat rate, T/W, touchdown, the parachute's Mach/q deployment window) at that
percentile. ``--robust`` makes the GA optimise that dispersed payload under the dispersed
constraints, each design flown on the same ``--robust-samples`` (default 16)
common-random-number samples (percentile = mean + k sigma, k the one-sided normal tolerance
factor at 90 % confidence: 4.00 for 16 samples at 99.87 %); it costs 1 + M flights per GA
evaluation. The JSON then has ``dispersed``: ``n``, ``n_failed``, ``percentile``, ``method``,
``seed``, ``payload_nominal``, ``payload``, ``payload_change`` (kg), ``feasible``, ``binding``,
``rows_nominal``/``rows`` and ``masses_nominal``/``masses`` (kg),
``loads_nominal``/``loads_percentile``/``loads_design`` (``heat_load_J_per_cm2``, ``q_max`` Pa,
``q_deploy`` Pa, ``propellant_fraction``, ``thrust_per_mass`` N/kg), ``constraints`` (at the
percentile), ``p_violation`` (fraction of samples violating each constraint, ``deploy_window``
and ``any``), ``sample_time`` (s); and ``robust``: ``samples``, ``evaluations``, ``flights``,
``wall_time`` (s) with ``--robust``. The exit status is then that of the dispersed sizing (1: a
constraint fails at the percentile).
"""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "size", help="size as you fly and maximise the payload (GA)", description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("case", metavar="CASE", help="built-in case or a .toml file")
    p.add_argument("--generations", type=int, default=None, help="GA generations (case default)")
    p.add_argument("--population", type=int, default=None, help="GA population (case default)")
    p.add_argument("--seed", type=int, default=None, help="random seed (case default)")
    p.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("-o", "--output", dest="output_dir", default=None, metavar="DIR",
                   help="folder for the trajectory, ledger and convergence plot")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--dispersed", type=int, default=None, metavar="N",
                   help="also fly N dispersed samples of the optimum and size it at --percentile")
    p.add_argument("--percentile", type=float, default=None, metavar="P",
                   help="percentile the dispersed sizing uses (default 99.87, 3 sigma)")
    p.add_argument("--robust", action="store_true",
                   help="optimise the design under the dispersed constraints (needs --dispersed)")
    p.add_argument("--robust-samples", type=int, default=None, metavar="M",
                   help="common-random-number samples per robust GA evaluation (default 16)")
    p.add_argument("--guidance", default=None, metavar="KIND",
                   help="none (default) or apollo: the entry guidance the dispersed flights fly "
                        "(needs --dispersed)")
    p.add_argument("--check", action="store_true",
                   help="check the case file and read its sizing problem, then exit: nothing "
                        "flown, nothing written")
    p.set_defaults(run=run)


#: Valid ranges of the GA options (those of :class:`aeroshell.sizing.optimise.GAOptions`).
GA_RANGES = {"--generations": (1, 100_000), "--population": (4, 100_000),
             "--seed": (0, 2**32 - 1), "--workers": (1, 1024), "--dispersed": (1, 1_000_000),
             "--robust-samples": (3, 10_000)}


def _check_dispersed(args) -> None:
    """The dispersed options: one line naming the option and its range, before any work."""
    from aeroshell.checks import validate

    if args.percentile is not None:
        validate.in_range("--percentile", args.percentile, 50.0, 100.0, "%")
    if args.guidance is not None:
        validate.choice("--guidance", args.guidance, ("none", "apollo"))
    if args.dispersed is None:
        for opt, given in (("--percentile", args.percentile is not None),
                           ("--guidance", args.guidance is not None),
                           ("--robust", args.robust),
                           ("--robust-samples", args.robust_samples is not None)):
            if given:
                raise ValueError(f"{opt} needs --dispersed N (N >= 1 samples)")
    if args.robust and args.percentile is not None and args.percentile >= 100.0:
        raise ValueError(f"--percentile must be below 100 with --robust (its tails are mean + "
                         f"k sigma), got {args.percentile:g}")
    if args.robust_samples is not None and not args.robust:
        raise ValueError("--robust-samples needs --robust")


def run(args) -> int:
    import json
    import sys

    from aeroshell.checks import validate
    from aeroshell.commands import _args
    from aeroshell.commands._outputs import plan_outputs

    # every option is checked, and the output folder planned, before the case is loaded
    case = _args.path_text(args.case, "CASE")
    for opt, (lo, hi) in GA_RANGES.items():
        value = getattr(args, opt[2:].replace("-", "_"))
        if value is not None:
            validate.integer(opt, value, lo, hi)
    _check_dispersed(args)
    # the case file is checked whole, and the files it names are inputs too
    from aeroshell import case_schema

    checked = case_schema.check_case(case)
    outputs = plan_outputs(args, inputs=[*checked.inputs[:1], case, *checked.named])
    _check_named_inputs(outputs.target("--output"), checked.named)
    if args.check:
        from aeroshell.commands.fly import check_only

        return check_only(case, checked)

    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.sizing import optimise as op
    from aeroshell.trajectory import result as tres

    problem = fs.load(case)
    ga = dict(problem.ga)
    for k in ("generations", "population", "seed"):
        if getattr(args, k) is not None:
            ga[k] = getattr(args, k)
    opts = op.GAOptions(**ga, workers=args.workers,
                        progress=not (args.json or args.no_progress) and sys.stderr.isatty())
    res = fs.size_case(problem, opts, frame=bool(outputs))  # pandas only for -o
    dispersed = None
    if args.dispersed is not None:
        from aeroshell.commands import _dispersed

        dispersed = _dispersed.run(args, problem, res, opts, int(ga.get("seed", 1)))
    led = res.ledger
    fold = problem.sizing.arrival_mass is None  # Table 4 layout without an arrival mass
    doc = {
        "case": problem.name, "feasible": res.feasible,
        "binding": None if res.feasible else res.binding().name,
        "payload": led.payload if res.feasible else None,
        "masses": {**led.masses(), **{f"row_{k}": v for k, v in led.rows().items()}},
        "design": res.optimum.x,
        "constraints": [c.as_dict() for c in res.constraints],
        "k_factors": {"k_structure": problem.sizing.k_structure,
                      "k_backshell": problem.sizing.k_backshell, "source": problem.k_label},
        "entry_mass": problem.sizing.entry_mass, "arrival_mass": problem.sizing.arrival_mass,
        "evaluations": res.optimum.n_evaluations, "wall_time": res.optimum.wall_time,
        "startup_time": res.optimum.startup_time,
        "sizing_inputs": led.inputs,
        "convergence": res.optimum.convergence(),  # no pandas unless a frame is written
    }
    if dispersed is not None:
        doc["dispersed"] = dispersed
    if outputs:
        with outputs.commit():
            _write(outputs.folder("--output"), res, fold)
        doc["output"] = str(args.output_dir)
    if args.json:
        print(json.dumps(tres.clean_json(doc), allow_nan=False))
    else:
        text = _format(doc, res, fold)
        if dispersed is not None:
            from aeroshell.commands import _dispersed

            text += "\n" + _dispersed.format_text(dispersed)
        print(_args.no_negative_zero(text))
    if dispersed is not None:
        return 0 if dispersed["feasible"] else 1
    return 0 if res.feasible else 1


#: The files ``-o DIR`` writes into its folder (an existing folder keeps its other files).
FILES = ("trajectory.parquet", "ledger.csv", "breakdown.csv", "convergence.csv",
         "convergence.png")


def _check_named_inputs(folder: Path | None, named) -> None:
    """Refuse an output folder where a file this command writes is a file the case names
    (``atmosphere = "out/ledger.csv"`` with ``-o out``)."""
    import os

    from aeroshell.commands._outputs import OutputError

    if folder is None:
        return
    for f in named:
        p = Path(str(f))
        if p.name in FILES and os.path.abspath(p.parent) == os.path.abspath(folder):
            raise OutputError(f"--output {str(folder)!r} would replace {str(p)!r}, an input of "
                              f"this command ({f.why}); give another folder")


def _write(d: Path, res, fold: bool) -> None:
    from aeroshell.geometry.files import atomic_path

    d.mkdir(exist_ok=True)
    if res.flight.history is not None:
        res.flight.write(d / "trajectory.parquet")
    for name, frame in (("ledger.csv", res.ledger.frame()),
                        ("breakdown.csv", res.ledger.table(fold_propulsion=fold))):
        with atomic_path(d / name) as tmp:
            frame.to_csv(tmp, index=False)
    if res.optimum.history is not None:
        with atomic_path(d / "convergence.csv") as tmp:
            res.optimum.history.to_csv(tmp, index=False)
        res.optimum.plot(d / "convergence.png", ylabel="payload (kg)")


#: A GA whose best payload rose by more than this fraction over its last generations is
#: reported as still climbing (the default MSL GA rose 802 -> 808 kg in its last one).
CLIMB_FRACTION = 0.002
CLIMB_GENERATIONS = 3


def _convergence_note(history) -> list[str]:
    """One line on the GA's convergence: the best payload's rise over its last
    :data:`CLIMB_GENERATIONS` generations, and a hint when it is still climbing.
    ``history``: ``{column: list}``
    (:meth:`aeroshell.sizing.optimise.OptimisationResult.convergence`) or None."""
    import math

    if history is None or len(history["best"]) < 2:
        return []
    best = [float(b) for b in history["best"]]
    k = min(CLIMB_GENERATIONS, len(best) - 1)
    a, b = best[-1 - k], best[-1]
    if not (math.isfinite(a) and math.isfinite(b)):
        return ["  GA: no feasible design in every one of the last generations"]
    rise = b - a
    line = (f"  GA: best payload {a:.6g} -> {b:.6g} kg over the last {k} generation(s)"
            f" ({rise:+.4g} kg)")
    if rise > CLIMB_FRACTION * max(abs(b), 1.0):
        line += ": still climbing; --generations (or --population) larger may find more"
    else:
        line += ": settled"
    return [line]


def text_table(rows: list[dict], float_format) -> str:
    """``pandas.DataFrame(rows).to_string(index=False, float_format=float_format)`` without
    pandas, for rows of strings and floats (the mass breakdown; checked against pandas in
    tests/unit/test_size_text_table.py): a string column right-justified under its name; a
    number column's cells ``float_format(x)`` ("NaN" for NaN) right-justified under its name
    with a leading space (pandas' sign column); wide cells whole; the columns one space
    apart. A table with other cells (an all-integer column, a bool) is
    left to pandas."""
    import math

    names = list(rows[0]) if rows else []
    cols = []
    for name in names:
        vals = [r[name] for r in rows]
        if all(type(v) is str for v in vals):
            head, cells = name, vals
        elif (all(type(v) in (float, int) for v in vals)
              and any(type(v) is float for v in vals)):
            head = " " + name
            cells = ["NaN" if math.isnan(v) else str(float_format(float(v))) for v in vals]
        else:
            import pandas as pd

            return pd.DataFrame(rows).to_string(index=False, float_format=float_format)
        width = max(len(head), *(len(c) for c in cells))
        cols.append([head.rjust(width)] + [c.rjust(width) for c in cells])
    return "\n".join(" ".join(line) for line in zip(*cols, strict=True))


def _format(doc: dict, res, fold: bool) -> str:
    import textwrap

    from aeroshell.sizing import constraints

    p = res.problem
    lines = [f"size {doc['case']}: " + ("feasible" if doc["feasible"] else
                                         f"NO feasible design (binding: {doc['binding']})")]
    lines.append(f"  k_structure {p.sizing.k_structure:.4g}, k_backshell "
                 f"{p.sizing.k_backshell:.4g} ({p.k_label})")
    lines.append(f"  {doc['evaluations']} evaluations in {doc['wall_time']:.1f} s"
                 + (f" (of which {doc['startup_time']:.1f} s starting the workers)"
                    if doc["startup_time"] > 0 else ""))
    lines.append("  design:")
    for k, v in doc["design"].items():
        lines.append(f"    {k:<22s} {v:10.4g}")
    lines.append("  constraints (value, limit, margin; what each measures below it):")
    for c in res.constraints:
        if c.name.startswith("terminal_descent"):  # a pass/fail check, not a margin
            state = ("reached: a soft touchdown" if c.satisfied else
                     f"NOT reached{c.name.removeprefix('terminal_descent')}")
            lines.append(f"    {'terminal_descent':<28s} {state}")
        else:
            lines.append(f"    {c.name:<28s} {c.value:12.5g} "
                         f"{'<=' if c.kind == 'upper' else '>='} {c.limit:<10.5g} margin "
                         f"{c.margin:11.4g} {c.unit}"
                         + ("" if c.satisfied else "  VIOLATED"))
        lines.extend(textwrap.wrap(constraints.meaning(c.name), 96,
                                   initial_indent="      ", subsequent_indent="      "))
    lines.extend(_convergence_note(doc["convergence"]))
    lines.append("  mass breakdown:")
    lines.append("    " + text_table(res.ledger.table_rows(fold_propulsion=fold),
                                     lambda x: f"{x:.4g}").replace("\n", "\n    "))
    if doc.get("output"):
        lines.append(f"  wrote {doc['output']}/")
    return "\n".join(lines)
