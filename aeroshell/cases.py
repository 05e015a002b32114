"""Built-in cases: TOML files in ``aeroshell/cases/`` that name vehicles and conditions."""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from aeroshell import case_schema
from aeroshell.checks import schema
from aeroshell.geometry import shapes

#: Shape types a case may name, and how to make them from the TOML parameters.
SHAPE_TYPES = {
    "SphereCone": shapes.SphereCone,
    "pathfinder_like": shapes.pathfinder_like,
    "Ellipsled": shapes.Ellipsled,
    "TensionCone": shapes.TensionCone,
    "IADVehicle": shapes.IADVehicle,
}

#: Keys of a vehicle table that are not shape parameters.
_NON_SHAPE_KEYS = {"type", "alpha_trim_deg", "max_edge", "body"}


@dataclass(frozen=True)
class Vehicle:
    """A named vehicle of a case: its shape, resolution (m) and design trim angle (deg)."""

    name: str
    shape: object
    max_edge: float | None = None
    alpha_trim_deg: float | None = None


@dataclass(frozen=True)
class Case:
    """A case: its vehicles (may be none) and its other tables as read (``flight``, later
    ``sizing``; the flight table is read by :func:`aeroshell.trajectory.flight_case.load`)."""

    name: str
    description: str
    vehicles: dict[str, Vehicle] = field(default_factory=dict)
    tables: dict = field(default_factory=dict)


def names() -> list[str]:
    """Names of the built-in cases."""
    folder = resources.files("aeroshell") / "cases"
    return sorted(Path(str(p)).stem for p in folder.iterdir() if str(p).endswith(".toml"))


def load(name_or_path: str) -> Case:
    """Load a built-in case by name, or a case file by path.

    Raises ``ValueError`` naming the valid cases for an unknown name.
    """
    p = Path(name_or_path)
    if p.suffix == ".toml" and p.exists():
        text = p.read_text()
        name = p.stem
    else:
        valid = names()
        if name_or_path not in valid:
            raise ValueError(f"unknown case {name_or_path!r}; valid cases: {', '.join(valid)}")
        text = (resources.files("aeroshell") / "cases" / f"{name_or_path}.toml").read_text()
        name = name_or_path
    where = f"case {str(name_or_path)!r}:"
    data = schema.read_toml(text, where[:-1])
    case_schema.check_data(where, data)  # every table, key, type and range, before any work
    default_edge = data.get("max_edge")
    vehicles = {}
    for vname, spec in data.get("vehicles", {}).items():
        try:
            vehicles[vname] = _vehicle(vname, dict(spec), default_edge)
        except ValueError as exc:  # what only the shape knows (its parts' proportions)
            raise schema.prefixed(where, exc) from None
    tables = {k: v for k, v in data.items() if isinstance(v, dict) and k != "vehicles"}
    return Case(name=name, description=str(data.get("description", "")), vehicles=vehicles,
                tables=tables)


def _vehicle(name: str, spec: dict, default_edge: float | None) -> Vehicle:
    kind = spec.get("type")
    if kind not in SHAPE_TYPES:
        raise ValueError(
            f"vehicle {name!r}: type must be one of {', '.join(SHAPE_TYPES)}, got {kind!r}"
        )
    params = {k: v for k, v in spec.items() if k not in _NON_SHAPE_KEYS}
    if kind == "IADVehicle" and "body" in spec:
        params["body"] = _vehicle(f"{name}.body", dict(spec["body"]), None).shape
    try:
        shape = SHAPE_TYPES[kind](**params)
    except TypeError as exc:
        raise ValueError(f"vehicle {name!r}: {exc}") from None
    return Vehicle(
        name=name, shape=shape, max_edge=spec.get("max_edge", default_edge),
        alpha_trim_deg=spec.get("alpha_trim_deg"),
    )
