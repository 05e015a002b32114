"""The settings each built-in evaluator reads, in one place: name, type, range (units in the
name at the edge, SI inside the evaluators).

A study file's ``[fixed]`` keys, factor names and ``[[cases]]`` keys are checked against
:data:`SCHEMAS` before any case runs (:func:`check_table`): an unknown key is one line naming
the key path with a "did you mean" suggestion (``difflib``), a value of the wrong type or out
of range one line with the valid range. A custom evaluator (``"module:function"``) has no
schema: its settings are its own.

The settings of ``size`` and ``dispersion`` are those of :mod:`aeroshell.studies.sizing_cases` (read
from its docstring and code, not restructured here), :func:`aeroshell.studies.evaluators.size` and
:mod:`aeroshell.studies.dispersions`; ``packaging`` those of
:func:`aeroshell.studies.evaluators.packaging`. The ranges are the physical ones the evaluators
themselves enforce where they do (e.g. ``fpa_deg`` in (-90, 0) deg, ``fpa_offset_deg`` in [-5, 5]
deg, ``population`` in [4, 100000]); elsewhere a generous bound that only refuses nonsense (an entry
mass of 1e300 t), never a design.

Work estimate (:func:`flights_per_case`): the number of trajectory integrations one case
costs, for the up-front work limit of :func:`aeroshell.studies.study.check_limits`.

The generic part (:class:`Setting`, the range text, "did you mean", the check of one value)
is :mod:`aeroshell.checks.schema`, shared with the case files. Standard library only (``aeroshell
study`` validates a file without loading numpy).
"""

from __future__ import annotations

import math

from aeroshell.checks.schema import Setting, check_value, is_number, suggestion

__all__ = ["SCHEMAS", "Setting", "check_table", "check_value", "flights_per_case",
           "suggestion"]


def _pos(unit: str = "", high: float | None = None) -> Setting:
    return Setting("number", 0.0, high, low_open=True, unit=unit)


#: Decelerators of :data:`aeroshell.studies.sizing_cases.DECELERATORS` and vehicles of ``VEHICLES``
#: (copied: this module must not import numpy through sizing_cases; a unit test compares).
DECELERATORS = ("iad20", "iad30", "iad50", "srp", "none")
VEHICLES = ("sphere_cone_10m", "ellipsled_10x30")
#: :data:`aeroshell.sizing.ledger.MULTIPLIER_GROUPS` and ``nominal`` (compared by a unit test).
PERTURB = ("nominal", "tps", "structure", "backshell", "iad", "parachute", "propulsion", "rcs",
           "propellant")

#: Settings of a sizing case (aeroshell.studies.sizing_cases.problem and evaluators.size).
SIZE = {
    "case": Setting("string"),
    "vehicle": Setting("choice|table", choices=VEHICLES),
    "scale": _pos(high=100.0),
    "entry_mass_t": _pos("t", 1.0e4),
    "entry_velocity_kms": _pos("km/s", 30.0),
    "fpa_deg": Setting("number", -90.0, 0.0, low_open=True, high_open=True, unit="deg"),
    "decelerator": Setting("choice|table", choices=DECELERATORS),
    "k_structure": _pos(high=1.0e3),
    "k_backshell": _pos(high=1.0e3),
    "perturb": Setting("choice", choices=PERTURB),
    "perturb_factor": _pos(high=1.0e3),
    "multipliers": Setting("table"),
    "tw_limit": _pos(high=1.0e3),
    "population": Setting("integer", 4, 100_000),
    "generations": Setting("integer", 1, 100_000),
    "fpa_offset_deg": Setting("number", -5.0, 5.0, unit="deg"),
    "from_nominal": Setting("bool"),
    # IV.E flown under Apollo entry guidance (aeroshell.studies.fpa_guided)
    "guidance": Setting("choice", choices=("none", "apollo")),
    "design": Setting("table"),  # with guidance: the nominal design given, not optimised
    "nominal_seed": Setting("integer", 0, 2**63 - 1),
    # the landing site's elevation
    # (MOLA: Hellas ~ -8.2 km to Olympus Mons ~ +21.2 km) and the IAD mass reading
    "landing_elevation_m": Setting("number", -9.0e3, 22.0e3, unit="m"),
    # the trajectory's fixed RK4 step, every phase (the case files' 0.2 s when not given)
    "dt_s": Setting("number", 1.0e-3, 5.0, unit="s"),
    "iad_mass_model": Setting("choice", choices=("elements", "paper-implied")),
    "iad_mass_fraction": Setting("number", 0.0, 1.0, low_open=True, high_open=True),
    "restarts": Setting("integer", 1, 20),  # best of N GA runs (aeroshell.studies.evaluators.size)
    "case_label": Setting("string"),  # set by [[cases]] (its label)
}

#: The dispersion evaluator: a size case plus its 1-sigma spreads
#: (aeroshell.studies.dispersions.SIGMAS).
DISPERSION = {
    **SIZE,
    **{k: Setting("number", 0.0, 10.0) for k in
       ("speed_sigma", "atmosphere_sigma", "cd_sigma", "cl_sigma", "cd_iad_sigma",
        "mass_sigma")},
    "fpa_sigma_deg": Setting("number", 0.0, 10.0, unit="deg"),
    "sample": Setting("scalar"),
    "design": Setting("table"),
}

#: The packaging evaluator (aeroshell.studies.evaluators.packaging).
PACKAGING = {
    "vehicle": Setting("table"),
    "entry_mass_t": _pos("t", 1.0e4),
    "scale": _pos(high=100.0),
    "model": Setting("string"),
    "case_label": Setting("string"),
}

#: The landing evaluator (aeroshell.studies.landing_study.evaluate): one dispersed flight of a
#: flight case; ``dispersions`` a table of aeroshell.trajectory.dispersions.Dispersions fields.
LANDING = {
    "case": Setting("string"),
    "guidance": Setting("choice", choices=("none", "apollo")),
    "sample": Setting("scalar"),
    "dispersions": Setting("table"),
    "case_label": Setting("string"),
}

#: Settings by built-in evaluator name.
SCHEMAS: dict[str, dict[str, Setting]] = {"size": SIZE, "dispersion": DISPERSION,
                                          "packaging": PACKAGING, "landing": LANDING}


_is_number = is_number


def check_table(where: str, evaluate: str, table: dict, levels: bool = False) -> None:
    """Check the keys (and values) of a settings table of a built-in evaluator.

    Parameters
    ----------
    where
        The file and table for the message, e.g. ``"study 'x.toml': [fixed]"``.
    evaluate
        The evaluator name; a custom one (not in :data:`SCHEMAS`) is not checked.
    table
        ``{key: value}``, or ``{factor: [levels]}`` with ``levels``.

    Raises
    ------
    ValueError
        One line: the key path, and a suggestion or the valid range.
    """
    schema = SCHEMAS.get(evaluate)
    if schema is None:
        return
    for key, value in table.items():
        if key not in schema:
            raise ValueError(f"{where} {key}: not a setting of the {evaluate!r} evaluator"
                             f"{suggestion(key, schema)}")
        for v in (value if levels and isinstance(value, list) else [value]):
            check_value(f"{where} {key}", schema[key], v)


def flights_per_case(evaluate: str, settings: dict) -> int:
    """Trajectory integrations one case costs (the work estimate; a custom evaluator or
    ``packaging``, which flies nothing, counts 1).

    ``size``: the GA's population x generations (x 2 with ``from_nominal`` or
    ``fpa_offset_deg``: the nominal optimum is computed too, once per worker);
    ``dispersion``: one flight (its nominal optimum, once per worker, is not counted per case).
    """
    if evaluate != "size":
        return 1
    pop = settings.get("population", 24)
    gen = settings.get("generations", 15)
    pop = pop if _is_number(pop) and math.isfinite(pop) else 24
    gen = gen if _is_number(gen) and math.isfinite(gen) else 15
    twice = bool(settings.get("from_nominal")) or "fpa_offset_deg" in settings
    return int(max(pop, 1) * max(gen, 1) * (2 if twice else 1))
