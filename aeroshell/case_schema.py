"""The schema of a whole case file (``aeroshell/cases/*.toml`` and a user's case TOML), and
its check before any work (docs/trajectory.md and docs/sizing.md, "Case files").

The top level takes ``description``, ``max_edge`` (m, the meshes' default resolution),
``[vehicles.NAME]`` (a shape type and its parameters, ``alpha_trim_deg``, ``max_edge``; an
``IADVehicle``'s rigid ``body``), ``[flight]`` (:mod:`aeroshell.trajectory.flight_schema`),
``[sizing]`` and ``[optimisation]`` (:mod:`aeroshell.sizing.case_schema`). An unknown table or key
is one line with a "did you mean" (``[optimization]`` -> ``[optimisation]``), a wrong type or a
value out of its physical range one line naming the file, the key path and the range::

    aeroshell: error: case 'x.toml': [flight.entry] altitude must be a number in
    (0, 1e+06] m, got 1e+300

(one line on the terminal).

:func:`check_case` also returns the files the case names (an atmosphere ``.csv``, a heating
``database``, a ``crew_limit_file``): the commands make them inputs, so no output replaces them.

Standard library only (``fly``, ``size``, ``study`` validate a case without numpy).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from aeroshell.checks.schema import Setting, Table, check_tree, read_toml
from aeroshell.sizing import case_schema as ssch
from aeroshell.trajectory import flight_schema as fsch

#: The shapes a ``[vehicles.NAME]`` table may name (aeroshell.cases.SHAPE_TYPES), and their
#: parameters (aeroshell.geometry.shapes; the ranges are the shapes' own).
VEHICLE_SHAPES = {
    **fsch.SHAPE_PARAMS,
    "TensionCone": {"diameter": fsch.LENGTH, "attach_radius": fsch.LENGTH,
                    "attach_x": Setting("number", -1e4, 1e4, unit="m"),
                    "attach_angle_deg": fsch.CONE_ANGLE, "rim_angle_deg": fsch.CONE_ANGLE,
                    "torus_minor_ratio": Setting("number", 0.0, 0.2, low_open=True,
                                                 high_open=True),
                    "shell_thickness": fsch.LENGTH},
    "IADVehicle": {"body": fsch.SHAPE, "iad_diameter": fsch.LENGTH,
                   "attach_angle_deg": fsch.CONE_ANGLE, "rim_angle_deg": fsch.CONE_ANGLE,
                   "torus_minor_ratio": Setting("number", 0.0, 0.2, low_open=True,
                                                high_open=True),
                   "shell_thickness": fsch.LENGTH},
}

VEHICLE = fsch.shape_table(VEHICLE_SHAPES, extra={
    "alpha_trim_deg": fsch.ALPHA, "max_edge": fsch.LENGTH})

CASE = Table({
    "description": Setting("string"),
    "max_edge": fsch.LENGTH,
    "vehicles": Table(keys={}, values=VEHICLE),
    "flight": fsch.FLIGHT,
    "sizing": ssch.SIZING,
    "optimisation": ssch.OPTIMISATION,
})


class NamedInput(str):
    """A path a case file names, with why it is an input (for the output-is-an-input
    message of :func:`aeroshell.commands._outputs.plan_outputs`)."""

    why: str

    def __new__(cls, path, why: str) -> NamedInput:
        s = super().__new__(cls, str(path))
        s.why = why
        return s


@dataclass(frozen=True)
class CheckedCase:
    """A case file that passed :func:`check_case`: its text parsed, and the files it reads
    (itself first), and the files it names with the key that names each."""

    where: str
    data: dict
    inputs: list = field(default_factory=list)
    named: list = field(default_factory=list)


def check_data(where: str, data: dict, base: Path = Path(".")) -> list[tuple[Path, str]]:
    """Check a parsed case; the files it names (relative ones resolved against ``base``, the
    case file's folder, as the flight reads them), each with the key that names it."""
    check_tree(where, data, CASE)
    named: list[tuple[Path, str]] = []
    if "flight" in data:
        fsch.check(where, data["flight"])
        named += fsch.named_inputs(data["flight"], base)
    ssch.check(where, data)
    named += ssch.named_inputs(data)
    return named


def _builtin(name: str) -> Path | None:
    p = Path(str(resources.files("aeroshell") / "cases" / f"{name}.toml"))
    return p if p.is_file() else None


def check_case(name_or_path: str) -> CheckedCase:
    """Read and check a case by built-in name or ``.toml`` path, before any work.

    A name that is neither is left to the command's loader (its message lists the valid
    cases): nothing is checked and no input is returned.

    Raises
    ------
    ValueError
        One line: ``case 'FILE': [table] key must be ..., got ...`` (or not valid TOML, or
        an unknown table or key with a suggestion).
    """
    text = str(name_or_path)
    where = f"case {text!r}:"
    p = Path(text)
    if p.suffix == ".toml" and p.is_file():
        path = p
    else:
        path = _builtin(text) if p.suffix != ".toml" and "/" not in text else None
        if path is None:
            return CheckedCase(where, {}, [])
    data = read_toml(path.read_text(), where[:-1])
    named = check_data(where, data, path.parent)
    return CheckedCase(where, data, [path, *(p for p, _ in named)],
                       [NamedInput(p, f"{where[:-1]} names it in {key}") for p, key in named])


def check_study_cases(study, where: str) -> list[Path]:
    """Check every case file a study's ``size``/``dispersion`` cases read (its ``case``
    settings, or the ``vehicle``'s trade case), before any case runs; the files they read.

    Parameters
    ----------
    study
        A loaded :class:`aeroshell.studies.study.Study`.
    where
        The study for the message, e.g. ``"study 's.toml':"``.
    """
    if study.evaluate not in ("size", "dispersion"):
        return []
    from aeroshell.studies import sizing_cases

    names: list = []
    for table in (study.fixed, *study.cases):
        names += [table[k] for k in ("case",) if k in table]
        if "case" not in table and isinstance(table.get("vehicle"), str):
            names.append(sizing_cases.VEHICLES.get(table["vehicle"]))
    names += list(study.factors.get("case", []))
    names += [sizing_cases.VEHICLES.get(v) for v in study.factors.get("vehicle", [])
              if isinstance(v, str)]
    inputs: list[Path] = []
    for name in dict.fromkeys(n for n in names if isinstance(n, str)):
        try:
            checked = check_case(sizing_cases.case_path(name))
        except ValueError as exc:
            raise ValueError(f"{where} {exc}") from None
        if not checked.inputs:  # neither a file nor a built-in: every case would fail
            own = sorted(p.stem for p in Path(str(resources.files("aeroshell.studies") / "cases"))
                         .glob("*.toml"))
            flights = sorted(p.stem for p in Path(str(resources.files("aeroshell") / "cases"))
                             .glob("*.toml") if p.stem != "baseline")
            raise ValueError(f"{where} case {name!r} is not a case file or a built-in case; "
                             f"valid: {', '.join(own + flights)} (or a .toml file)")
        inputs += [checked.inputs[0], *checked.named]
    return inputs
