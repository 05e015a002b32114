"""The schema of a case file's ``[sizing]`` and ``[optimisation]`` tables (docs/sizing.md,
"Case file"): every key, its type and physical range, checked before any work (:func:`check`).

The ranges are those :class:`aeroshell.sizing.ledger.SizingConfig` and
:class:`aeroshell.sizing.optimise.GAOptions` enforce; a design variable's bounds must lie in the
range of the ``[flight]`` key they free (:mod:`aeroshell.trajectory.flight_schema`: an entry
flight-path angle in (-90, 90) deg, a bank angle in [-180, 180] deg, a throttle in [0, 1]).

:func:`named_inputs` lists the files these tables name (``crew_limit_file``).

Standard library only (a case is validated without numpy).
"""

from __future__ import annotations

from pathlib import Path

from aeroshell.checks.schema import Setting, Table, Tables, check_tree, check_value, short
from aeroshell.trajectory import flight_schema as fsch

#: :data:`aeroshell.sizing.scale_factors.K_SOURCES` and
#: :data:`aeroshell.sizing.mass_models.IAD_MASS_MODELS`
#: (copied without numpy; a unit test compares).
K_SOURCES = ("vehicle", "paper", "blunt")
IAD_MASS_MODELS = ("elements", "paper-implied")
FRACTION = Setting("number", 0.0, 1.0)

CONSTRAINT = Table({  # aeroshell.sizing.constraints.user_constraint
    "name": Setting("string"), "column": Setting("string"),
    "statistic": Setting("choice", choices=("max", "min", "final")),
    "kind": Setting("choice", choices=("upper", "lower")),
    "limit": Setting("number"), "unit": Setting("string"),
}, required=("column", "limit"))

SIZING = Table({  # aeroshell.sizing.ledger.SizingConfig
    # 1e4 t: the [flight] mass bound (an arrival mass is at least the entry mass)
    "arrival_mass": Setting("number", 0.0, 1.0e7, low_open=True, unit="kg"),
    "n_engines": Setting("integer", 1, 1000),
    "k_source": Setting("choice", choices=K_SOURCES),
    # Eqs. 3 and 5's slender factors are ~1-3; 1000 refuses nonsense (the studies' bound)
    "k_structure": Setting("number", 0.0, 1.0e3, low_open=True),
    "k_backshell": Setting("number", 0.0, 1.0e3, low_open=True),
    "heatshield_row": Setting("choice", choices=("tps+structure", "tps")),
    "engine_sizing": Setting("choice", choices=("flown", "tw_limit")),
    "backshell_jettison_at_ignition": Setting("bool"),
    "heatshield_jettison_at_ignition": Setting("bool"),
    "fly_jettisons": Setting("bool"),
    "crew": Setting("bool"),
    "crew_limit_file": Setting("path"),
    "dry_margin": FRACTION,
    "dry_margin_basis": Setting("choice", choices=("systems", "dry")),
    "propellant_margin": FRACTION,
    "constraints": Tables(CONSTRAINT),
    "iad_mass_model": Setting("choice", choices=IAD_MASS_MODELS),
    "iad_mass_fraction": FRACTION,
    "description": Setting("string"),
})

#: Bounds of a design variable whose path the flight schema does not know: finite numbers.
ANY_BOUNDS = Setting("numbers", -1.0e9, 1.0e9, length=(2, 2))

OPTIMISATION = Table({  # aeroshell.sizing.optimise.GAOptions
    "population": Setting("integer", 4, 100_000),
    "generations": Setting("integer", 1, 100_000),
    "seed": Setting("integer", 0, 2**32 - 1),
    "descent_dt": Setting("number", 1e-4, 1.0, unit="s"),
    "variables": Table(keys={}, values=ANY_BOUNDS),
    "description": Setting("string"),
})


def _field(path: str) -> Setting | None:
    """The flight schema's setting of a design variable's dotted path (``None``: unknown)."""
    table: object = fsch.FLIGHT
    for part in path.split("."):
        if not isinstance(table, Table):
            return None
        keys = dict(table.keys)
        for v in table.variants.values():
            for k, s in v.keys.items():
                keys.setdefault(k, s)
        table = keys.get(part)
    return table if isinstance(table, Setting) and table.kind in ("number", "numbers") else None


def _bounds(path: str) -> Setting:
    f = _field(path)
    if f is None:
        return ANY_BOUNDS
    return Setting("numbers", f.low, f.high, low_open=f.low_open, high_open=f.high_open,
                   unit=f.unit, length=(2, 2))


def check(where: str, data: dict) -> None:
    """Check a case's ``[sizing]`` and ``[optimisation]`` tables (``where``: ``"case
    'x.toml':"``); the other tables are not looked at.

    Raises
    ------
    ValueError
        One line naming the file, the key path and the valid range (or a suggestion).
    """
    part = {k: data[k] for k in ("sizing", "optimisation") if k in data}
    check_tree(where, part, Table({"sizing": SIZING, "optimisation": OPTIMISATION}))
    for path, bounds in part.get("optimisation", {}).get("variables", {}).items():
        check_value(f"{where} [optimisation.variables] {path!r}", _bounds(path), bounds)
        if not bounds[1] > bounds[0]:
            raise ValueError(f"{where} [optimisation.variables] {path!r}: upper {bounds[1]:g} "
                             f"must exceed lower {bounds[0]:g}, got {short(bounds)}")


def named_inputs(data: dict) -> list[tuple[Path, str]]:
    """The files a (checked) case's ``[sizing]`` names, as :mod:`aeroshell.sizing.constraints` reads
    them (``crew_limit_file``: relative to the working folder), each with its key."""
    s = data.get("sizing", {})
    f = s.get("crew_limit_file")
    return [(Path(f), "[sizing] crew_limit_file")] if isinstance(f, str) else []
