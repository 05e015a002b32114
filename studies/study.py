"""The study file: fixed settings, factors and levels, expanded into cases.

A study is a TOML file::

    name = "table2-packaging"
    description = "Paper Table 2 and section IV.C through the study machinery"
    evaluate = "packaging"         # a built-in evaluator, or "package.module:function"
    seed = 2009                    # the study seed (non-negative integer)

    [fixed]                        # settings every case gets
    model = "newtonian"

    [factors]                      # each a non-empty list of levels; cases = full factorial
    entry_mass_t = [20, 40, 60, 80, 100]
    vehicle = [                    # a level may be a table with a unique string `label`
      {label = "sphere_cone_10m", type = "pathfinder_like", diameter = 10.0},
      {label = "ellipsled_10x30", type = "Ellipsled", length = 30.0, width = 10.0},
    ]

Cases are the full factorial of the factors, the first factor varying slowest. A case's
``case_id`` is made from its factor levels (``entry_mass_t=20,vehicle=ellipsled_10x30``; a
table level by its ``label``), so
it names the same case whatever the order of the levels, and a rerun of an extended study on the
same folder computes only the new cases. Each case's seed is spawned from the study seed
(``numpy.random.SeedSequence(seed, spawn_key=(k,))`` with ``k`` a hash of the ``case_id``): the
same case gets the same random stream on any executor, in any order, and adding levels does not
change the seeds of the cases already there.

This module imports only the standard library (``aeroshell study --help`` lists the built-in
studies without loading numpy).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

#: A study's name: it names its default folder ``runs/NAME``, so it is one plain path
#: component (no separator, no ``..``, no NUL, ASCII only).
NAME_FORM = r"[A-Za-z0-9][A-Za-z0-9._-]{0,99}"
#: A custom evaluator: ``package.module:function``.
CUSTOM_FORM = r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*:[A-Za-z_][A-Za-z0-9_]*"
#: Default work limits of a study (environment ``AEROSHELL_MAX_CASES``,
#: ``AEROSHELL_MAX_STUDY_FLIGHTS``). 2e6 flights are ~70 x paper-trades (28,800 flights in
#: 553 s of case time on this machine, docs/studies.md "Cost": ~0.02 s a flight), about
#: 10 h of CPU; 1e5 cases, ~1,200 x the largest built-in study.
DEFAULT_MAX_CASES = 100_000
DEFAULT_MAX_STUDY_FLIGHTS = 2_000_000

#: Top-level keys a study file may have.
_KEYS = {"name", "description", "evaluate", "seed", "fixed", "factors", "cases", "quick",
         "readings"}


@dataclass(frozen=True)
class Case:
    """One case of a study.

    Attributes
    ----------
    index
        Position in the full-factorial order (0-based).
    case_id
        ``factor=level`` pairs joined by commas: stable, unique within the study.
    settings
        The fixed settings updated with this case's factor levels.
    seed
        A 64-bit integer spawned from the study seed for this case.
    """

    index: int
    case_id: str
    settings: dict
    seed: int


@dataclass(frozen=True)
class Study:
    """A study: what each case computes, the fixed settings and the factors.

    Parameters
    ----------
    name
        Label of :data:`NAME_FORM` (1-100 ASCII letters, digits, ``.``, ``_``, ``-``, not
        starting with ``.``/``-``): it names the default folder ``runs/NAME``, so it is one
        plain path component; the store refuses to mix two studies of different names.
    evaluate
        A built-in evaluator name (:data:`aeroshell.studies.evaluators.EVALUATORS`) or
        ``"package.module:function"`` taking a :class:`Case` and returning a dict of numbers.
    seed
        Non-negative integer; per-case seeds are spawned from it.
    fixed
        Settings shared by every case.
    factors
        ``{name: [levels...]}``; each list non-empty, each level a scalar (str, int, float,
        bool) or a table (dict) with a unique string ``label``; no name both fixed and a
        factor.
    description
        Free text.
    cases
        Single cases after the factorial (``[[cases]]`` tables): each a table of settings
        with a unique string ``label`` (its case id is ``case=LABEL``), on top of ``fixed``.
    """

    name: str
    evaluate: str
    seed: int = 0
    fixed: dict = field(default_factory=dict)
    factors: dict = field(default_factory=dict)
    description: str = ""
    cases: tuple = ()

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ValueError(f"study name must be a non-empty string, got {self.name!r}")
        if not re.fullmatch(NAME_FORM, self.name):
            raise ValueError(f"study name must be 1-100 ASCII letters, digits, '.', '_' or "
                             f"'-', starting with a letter or digit (it names the folder "
                             f"runs/NAME), got {self.name!r}")
        if not isinstance(self.evaluate, str) or not self.evaluate.strip():
            raise ValueError(f"study {self.name!r}: evaluate must name an evaluator "
                             f"(e.g. 'packaging' or 'package.module:function')")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ValueError(f"study {self.name!r}: seed must be an integer >= 0, "
                             f"got {self.seed!r}")
        if not isinstance(self.fixed, dict) or not isinstance(self.factors, dict):
            raise ValueError(f"study {self.name!r}: [fixed] and [factors] must be tables")
        for name, levels in self.factors.items():
            if not isinstance(levels, list) or not levels:
                raise ValueError(f"study {self.name!r}: factor {name!r} must be a non-empty "
                                 f"list of levels, got {levels!r}")
            for v in levels:
                _check_level(self.name, name, v)
            if len({_level_text(v) for v in levels}) != len(levels):
                raise ValueError(f"study {self.name!r}: factor {name!r} repeats a level")
        both = sorted(set(self.fixed) & set(self.factors))
        if both:
            raise ValueError(f"study {self.name!r}: {', '.join(both)} both fixed and a factor")
        object.__setattr__(self, "cases", tuple(self.cases))
        labels = []
        for c in self.cases:
            if not isinstance(c, dict) or not isinstance(c.get("label"), str) \
                    or not c["label"].strip():
                raise ValueError(f"study {self.name!r}: each [[cases]] table needs a string "
                                 f"'label', got {c!r}")
            labels.append(c["label"])
        if len(set(labels)) != len(labels):
            raise ValueError(f"study {self.name!r}: [[cases]] labels must be unique")

    @property
    def n_cases(self) -> int:
        """Number of cases: the full factorial (1 with no factors, 0 with no factors but
        single cases) plus the single cases."""
        full = math.prod(len(v) for v in self.factors.values())
        return (full if self.factors or not self.cases else 0) + len(self.cases)

    def as_dict(self) -> dict:
        """The study as plain data (what the store keeps)."""
        return {"name": self.name, "description": self.description, "evaluate": self.evaluate,
                "seed": self.seed, "fixed": self.fixed, "factors": self.factors,
                "cases": list(self.cases)}


def _check_level(study: str, factor: str, v: object) -> None:
    if isinstance(v, dict):
        if not isinstance(v.get("label"), str) or not v["label"].strip():
            raise ValueError(f"study {study!r}: factor {factor!r}: a table level needs a "
                             f"string 'label', got {v!r}")
        return
    if isinstance(v, float) and not math.isfinite(v):
        raise ValueError(f"study {study!r}: factor {factor!r} has a non-finite level {v!r}")
    if not isinstance(v, (str, int, float, bool)):
        raise ValueError(f"study {study!r}: factor {factor!r} levels must be strings, "
                         f"numbers or labelled tables, got {v!r}")


def _level_text(v: object) -> str:
    if isinstance(v, dict):
        return v["label"]
    return v if isinstance(v, str) else json.dumps(v)


def case_seed(study_seed: int, case_id: str) -> int:
    """The 64-bit seed of a case, spawned from the study seed and keyed by its ``case_id``."""
    import numpy as np

    key = int.from_bytes(hashlib.sha256(case_id.encode()).digest()[:8], "little")
    ss = np.random.SeedSequence(study_seed, spawn_key=(key,))
    return int(ss.generate_state(1, dtype=np.uint64)[0])


def _case_specs(study: Study):
    """``(case_id, settings, origin)`` of every case, in order (``origin`` says where it comes
    from, for a collision message)."""
    names = list(study.factors)
    if study.factors or not study.cases:
        for levels in itertools.product(*(study.factors[n] for n in names)):
            pairs = dict(zip(names, levels, strict=True))
            case_id = ",".join(f"{n}={_level_text(v)}" for n, v in pairs.items()) or "base"
            origin = ("the levels " + ", ".join(
                f"{n} = {v['label'] if isinstance(v, dict) else v!r}" for n, v in pairs.items())
                      if pairs else "the base case")
            yield case_id, {**study.fixed, **pairs}, origin
    for extra in study.cases:
        settings = {**study.fixed, **{k: v for k, v in extra.items() if k != "label"},
                    "case_label": extra["label"]}
        yield f"case={extra['label']}", settings, f"the [[cases]] label {extra['label']!r}"


def expand(study: Study) -> list[Case]:
    """The cases of ``study``: its full factorial, the first factor varying slowest, then its
    single cases.

    Raises
    ------
    ValueError
        Two cases that would share a case id (a level ``"p,b=q"``, a factor named ``case``
        beside a ``[[cases]]`` label): one line naming both, before any case runs.
    """
    specs = check_case_ids(study)
    return [Case(i, cid, settings, case_seed(study.seed, cid))
            for i, (cid, settings, _) in enumerate(specs)]


def check_case_ids(study: Study, where: str | None = None) -> list:
    """Refuse two cases that would share a case id (one line naming both); the cases'
    ``(case_id, settings, origin)`` otherwise. ``where`` starts the message (default
    ``study NAME:``)."""
    where = f"study {study.name!r}:" if where is None else where
    specs = list(_case_specs(study))
    seen: dict[str, str] = {}
    for case_id, _, origin in specs:
        if case_id in seen:
            raise ValueError(f"{where} {seen[case_id]} and {origin} both give the case id "
                             f"{case_id!r}; rename a level or a label")
        seen[case_id] = origin
    return specs


def estimated_flights(study: Study) -> int:
    """Trajectory integrations the study would cost (cases x
    :func:`aeroshell.studies.settings_schema.flights_per_case`, the most expensive level of each
    factor counted for every case): an upper bound, computed without expanding the cases."""
    from aeroshell.studies import settings_schema as sch

    worst = dict(study.fixed)
    for name, levels in study.factors.items():
        nums = [v for v in levels if isinstance(v, (int, float)) and not isinstance(v, bool)]
        worst[name] = max(nums) if nums and name in ("population", "generations") else \
            levels[0]
        if name in ("from_nominal",) and any(levels):
            worst[name] = True
    full = math.prod(len(v) for v in study.factors.values())
    n_full = full if study.factors or not study.cases else 0
    total = n_full * sch.flights_per_case(study.evaluate, worst)
    for extra in study.cases:
        total += sch.flights_per_case(study.evaluate, {**study.fixed, **extra})
    return total


def check_limits(study: Study, where: str | None = None) -> None:
    """Refuse, before anything is expanded or stored, a study of more cases than
    ``AEROSHELL_MAX_CASES`` (default :data:`DEFAULT_MAX_CASES`) or of more estimated
    flights (:func:`estimated_flights`) than ``AEROSHELL_MAX_STUDY_FLIGHTS`` (default
    :data:`DEFAULT_MAX_STUDY_FLIGHTS`). ``where`` starts the message (default ``study
    NAME``)."""
    from aeroshell.checks import validate

    where = f"study {study.name!r}" if where is None else where
    n = study.n_cases
    limit = validate.env_limit("AEROSHELL_MAX_CASES", DEFAULT_MAX_CASES)
    if n > limit:
        raise ValueError(f"{where} has {n:,} cases, more than the limit {limit:,}; "
                         f"give fewer levels, or raise the limit with "
                         f"AEROSHELL_MAX_CASES={min(n, 10**15):d}")
    flights = estimated_flights(study)
    limit = validate.env_limit("AEROSHELL_MAX_STUDY_FLIGHTS", DEFAULT_MAX_STUDY_FLIGHTS)
    if flights > limit:
        raise ValueError(f"{where}: {n:,} cases x about {flights / max(n, 1):,.0f} "
                         f"flights each = {flights:.3g} flights, more than the limit "
                         f"{limit:.3g}; give fewer cases or a smaller GA (population, "
                         f"generations), or raise the limit with "
                         f"AEROSHELL_MAX_STUDY_FLIGHTS={min(flights, 10**15):d}")


def names() -> list[str]:
    """Names of the built-in studies (``studies/builtin/*.toml``)."""
    folder = resources.files("aeroshell.studies") / "builtin"
    return sorted(Path(str(p)).stem for p in folder.iterdir() if str(p).endswith(".toml"))


def readings(name_or_path: str) -> dict[str, dict]:
    """The named readings a study file offers (its ``[readings.NAME]`` tables)."""
    return dict(_data(name_or_path).get("readings", {}))


def _data(name_or_path: str) -> dict:
    p = Path(str(name_or_path))
    if p.suffix == ".toml":
        if not p.is_file():
            raise ValueError(f"study file {str(p)!r} does not exist")
        text = p.read_text(encoding="utf-8")
    else:
        valid = names()
        if name_or_path not in valid:
            raise ValueError(f"unknown study {name_or_path!r}; built-in studies: "
                             f"{', '.join(valid)} (or give a .toml file)")
        builtin = resources.files("aeroshell.studies") / "builtin"
        text = (builtin / f"{name_or_path}.toml").read_text()
    from aeroshell.checks.schema import read_toml

    return read_toml(text, f"study {str(name_or_path)!r}")  # a syntax error or deep nesting


def _apply_reading(name_or_path, data: dict, reading: str, fixed: dict) -> None:
    table = data.get("readings", {})
    if not isinstance(table, dict) or reading not in table:
        offered = ", ".join(sorted(table)) if isinstance(table, dict) and table else "none"
        raise ValueError(f"study {str(name_or_path)!r} has no reading {reading!r}; "
                         f"its readings: {offered}")
    r = table[reading]
    bad = sorted(set(r) - {"fixed", "description"}) if isinstance(r, dict) else ["(not a table)"]
    if bad:
        raise ValueError(f"study {str(name_or_path)!r}: [readings.{reading}] keys must be "
                         f"fixed, description; got {', '.join(bad)}")
    fixed.update(r.get("fixed", {}))


def load(name_or_path: str, quick: bool = False, reading: str | None = None) -> Study:
    """A built-in study by name, or a study file by path.

    ``quick`` applies the file's ``[quick]`` table (``[quick.fixed]`` settings and
    ``[quick.factors]`` levels replacing the study's; e.g. a tiny GA and fewer levels for a
    test or a first look) and names the study ``NAME-quick`` (its own store).

    ``reading`` applies the file's ``[readings.READING]`` table: ``fixed`` settings that
    replace where the paper is silent one of aeroshell's own choices by another named reading
    (e.g. ``paper-implied``: the IAD mass calibrated to the paper's own text), naming the
    study ``NAME-READING`` (its own store; ``NAME-READING-quick`` with ``quick``).

    Raises
    ------
    ValueError
        An unknown name (the message lists the built-in studies), a file that is not valid
        TOML, an unknown key, a table of the wrong type, an unknown setting or a value out
        of range for a built-in evaluator (:mod:`aeroshell.studies.settings_schema`, with a "did you
        mean"), a malformed ``evaluate``, or a study that fails :class:`Study` validation.
        A custom evaluator is never imported here.
    """
    p = Path(str(name_or_path))
    data = _data(name_or_path)
    where = f"study {str(name_or_path)!r}:"
    unknown = sorted(set(data) - _KEYS)
    if unknown:
        from aeroshell.studies.settings_schema import suggestion

        raise ValueError(f"{where} unknown keys {', '.join(unknown)}"
                         f"{suggestion(unknown[0], _KEYS) if len(unknown) == 1 else ''}; "
                         f"valid keys: {', '.join(sorted(_KEYS))}")
    if not isinstance(data.get("description", ""), str):
        from aeroshell.checks.schema import short

        raise ValueError(f"{where} description must be a string, got "
                         f"{short(data['description'])}")
    evaluate = data.get("evaluate", "")
    _check_evaluate(where, evaluate)
    name = data.get("name", p.stem)
    fixed = dict(_table(where, "[fixed]", data.get("fixed", {})))
    factors = dict(_table(where, "[factors]", data.get("factors", {})))
    cases = _case_list(where, "[[cases]]", data.get("cases", []))
    _check_settings(where, evaluate, fixed, factors, cases, "")
    if reading is not None:
        _apply_reading(name_or_path, data, reading, fixed)
        _check_settings(where, evaluate, fixed, {}, [], f"readings.{reading}.")
        name = f"{name}-{reading}"
    if quick:
        q = data.get("quick")
        if not isinstance(q, dict):
            raise ValueError(f"study {str(name_or_path)!r} has no [quick] table")
        bad = sorted(set(q) - {"fixed", "factors", "cases"})
        if bad:
            raise ValueError(f"study {str(name_or_path)!r}: [quick] keys must be fixed, "
                             f"factors, cases; got {', '.join(bad)}")
        qf = _table(where, "[quick.fixed]", q.get("fixed", {}))
        qa = _table(where, "[quick.factors]", q.get("factors", {}))
        qc = _case_list(where, "[[quick.cases]]", q.get("cases", []))
        _check_settings(where, evaluate, qf, qa, qc, "quick.")
        fixed.update(qf)
        factors.update(qa)
        if "cases" in q:
            cases = qc
        name = f"{name}-quick"
    try:
        return Study(name=name, evaluate=evaluate, seed=data.get("seed", 0),
                     fixed=fixed, factors=factors, cases=tuple(cases),
                     description=str(data.get("description", "")))
    except ValueError as exc:
        if p.suffix == ".toml":
            text = str(exc).removeprefix(f"study {name!r}: ")
            raise ValueError(f"{where} {text}") from None
        raise


def _check_evaluate(where: str, evaluate) -> None:
    from aeroshell.studies.evaluators import EVALUATORS

    if isinstance(evaluate, str) and (evaluate in EVALUATORS
                                      or re.fullmatch(CUSTOM_FORM, evaluate)):
        return
    raise ValueError(f"{where} evaluate must be a built-in evaluator ({', '.join(EVALUATORS)}) "
                     f"or 'package.module:function', got {evaluate!r}")


def _table(where: str, path: str, v) -> dict:
    if not isinstance(v, dict):
        raise ValueError(f"{where} {path} must be a table, got {type(v).__name__} {v!r:.60}")
    return v


def _case_list(where: str, path: str, v) -> list:
    if not isinstance(v, list) or not all(isinstance(c, dict) for c in v):
        raise ValueError(f"{where} {path} must be an array of tables, got {v!r:.60}")
    return list(v)


def _check_settings(where: str, evaluate: str, fixed: dict, factors: dict, cases: list,
                    prefix: str) -> None:
    """Every key of a built-in evaluator's tables is one of its settings, of its type and
    range (:mod:`aeroshell.studies.settings_schema`)."""
    from aeroshell.studies import settings_schema as sch

    sch.check_table(f"{where} [{prefix}fixed]", evaluate, fixed)
    for name, levels in factors.items():
        if not isinstance(levels, list) or not levels:
            raise ValueError(f"{where} [{prefix}factors] {name} must be a non-empty list of "
                             f"levels, got {levels!r:.60}")
    sch.check_table(f"{where} [{prefix}factors]", evaluate, factors, levels=True)
    for c in cases:
        label = c.get("label")
        sch.check_table(f"{where} [[{prefix}cases]] {label!r}", evaluate,
                        {k: v for k, v in c.items() if k != "label"})
