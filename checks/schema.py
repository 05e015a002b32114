"""A small declarative schema for the project's input files (case TOML, study TOML).

One implementation for every floor (it sits beside :mod:`aeroshell.checks.validate`, at the bottom
of the import graph): :class:`Setting` is one value's type and range, :class:`Table` a TOML table
of settings and sub-tables, :class:`Tables` an array of tables. :func:`check_tree` walks a
parsed file against a :class:`Table` and raises one :class:`ValueError` line naming the file,
the key path and the valid range; an unknown key or table gets a "did you mean" suggestion
(:mod:`difflib`). :func:`read_toml` parses a file's text with one-line errors (a deeply nested
file's ``RecursionError`` included).

Standard library only: a file is validated without importing numpy.
"""

from __future__ import annotations

import difflib
import math
import reprlib
import tomllib
from dataclasses import dataclass, field

#: A short, bounded repr of a value for a message (a deeply nested list stays one short line).
_REPR = reprlib.Repr()
_REPR.maxstring = 60
_REPR.maxother = 60
_REPR.maxlist = 6
_REPR.maxdict = 4
_REPR.maxlevel = 2


def short(v) -> str:
    """``repr(v)``, bounded in length and depth."""
    if isinstance(v, float):
        return repr(v)
    try:
        return _REPR.repr(v)
    except RecursionError:  # pragma: no cover - reprlib bounds the depth
        return type(v).__name__


@dataclass(frozen=True)
class Setting:
    """One setting: its type and range.

    Attributes
    ----------
    kind
        ``"number"`` (int or float), ``"integer"``, ``"bool"``, ``"string"``, ``"table"``,
        ``"choice"`` (a string of ``choices``), ``"choice|table"`` (a choice or a table with a
        ``label``), ``"scalar"`` (any string/number/bool), ``"numbers"`` (a list of numbers,
        each in the range, ``length`` elements), ``"path"`` (a file name ending in one of
        ``suffixes``); other ``|``-joined alternatives of these (``"choice|path|table"``)
        accept a value that any alternative accepts.
    low, high
        Closed range of a number or integer (``None``: unbounded on that side).
    low_open, high_open
        That bound is excluded.
    choices
        The strings a choice takes.
    unit
        The unit of a number (text, for the message).
    length
        ``(min, max)`` number of elements of ``"numbers"``.
    suffixes
        The suffixes a ``"path"`` takes (empty: any).
    allow_inf
        ``inf`` is accepted as the top of a range (a Mach table's free-molecular end).
    """

    kind: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple = ()
    unit: str = ""
    length: tuple = (1, 1000)
    suffixes: tuple = ()
    allow_inf: bool = False

    def _number_text(self, integer: bool = False) -> str:
        def fmt(x):
            return str(int(x)) if integer and abs(x) < 1e16 else f"{x:g}"

        lo = "-inf" if self.low is None else fmt(self.low)
        hi = "inf" if self.high is None else fmt(self.high)
        if self.low is None and self.high is None:
            text = f"{'an integer' if integer else 'a finite number'}"
        else:
            text = (f"{'an integer' if integer else 'a number'} in "
                    f"{'(' if self.low_open else '['}{lo}, {hi}"
                    f"{')' if self.high_open else ']'}")
        text += " (or inf)" if self.allow_inf and self.high is not None else ""
        return text + (f" {self.unit}" if self.unit else "")

    def _one_text(self, k: str) -> str:
        if k == "choice":
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if k in ("number", "integer"):
            return self._number_text(k == "integer")
        if k == "numbers":
            lo, hi = self.length
            n = f"{lo}" if lo == hi else f"{lo} to {hi}"
            return f"a list of {n} numbers, each {self._number_text().removeprefix('a number ')}"
        if k == "path":
            ends = (" ending in " + " or ".join(self.suffixes)) if self.suffixes else ""
            return f"a file name{ends}"
        return {"bool": "true or false", "string": "a string", "table": "a table",
                "scalar": "a string, number or boolean"}[k]

    def range_text(self) -> str:
        if self.kind == "choice|table":
            return self._one_text("choice") + " or a table with a label"
        return " or ".join(self._one_text(k) for k in self.kind.split("|"))


def suggestion(key: str, valid) -> str:
    """``"; did you mean X?"`` for the closest valid key, or the valid keys."""
    close = difflib.get_close_matches(str(key), [str(v) for v in valid], n=1, cutoff=0.6)
    if close:
        return f"; did you mean {close[0]}?"
    return f"; valid: {', '.join(sorted(str(v) for v in valid))}"


def is_number(v) -> bool:
    """An int or float that is not a bool."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _in_range(s: Setting, v) -> bool:
    if not is_number(v) or math.isnan(v):
        return False
    if math.isinf(v):
        return s.allow_inf and v > 0
    if s.low is not None and (v < s.low or (s.low_open and v == s.low)):
        return False
    return not (s.high is not None and (v > s.high or (s.high_open and v == s.high)))


def _ok(k: str, s: Setting, v) -> bool:
    if k == "number":
        return _in_range(s, v)
    if k == "integer":
        return isinstance(v, int) and not isinstance(v, bool) and _in_range(s, v)
    if k == "bool":
        return isinstance(v, bool)
    if k == "string":
        return isinstance(v, str) and v.strip() != "" and "\x00" not in v
    if k == "table":
        return isinstance(v, dict)
    if k == "choice":
        return isinstance(v, str) and v in s.choices
    if k == "scalar":
        return isinstance(v, (str, bool)) or (is_number(v) and math.isfinite(v))
    if k == "numbers":
        return (isinstance(v, list) and s.length[0] <= len(v) <= s.length[1]
                and all(_in_range(s, x) for x in v))
    if k == "path":
        return (isinstance(v, str) and v.strip() != "" and "\x00" not in v
                and (not s.suffixes or v.lower().endswith(s.suffixes))
                and v not in s.choices)
    raise ValueError(f"unknown setting kind {k!r}")  # a schema's own mistake


def check_value(where: str, s: Setting, v) -> None:
    """Refuse ``v`` if it is not of the setting's type and range (``where``: the key path)."""
    if s.kind == "choice|table":
        ok = (isinstance(v, str) and v in s.choices) or (
            isinstance(v, dict) and isinstance(v.get("label"), str))
    else:
        ok = any(_ok(k, s, v) for k in s.kind.split("|"))
    if not ok:
        raise ValueError(f"{where} must be {s.range_text()}, got {short(v)}")


@dataclass(frozen=True)
class Table:
    """A TOML table: its keys (each a :class:`Setting`, :class:`Table` or :class:`Tables`).

    Attributes
    ----------
    keys
        The keys every table of this kind takes.
    required
        Keys that must be present.
    values
        The schema of any other key (e.g. ``[optimisation.variables]``: every key a dotted
        path); ``None``: other keys are refused.
    variant, variants
        A key (``"type"``, ``"model"``) whose choice adds the keys of ``variants[choice]``;
        ``default`` is the choice when the key is absent (``None``: required).
    """

    keys: dict
    required: tuple = ()
    values: object = None
    variant: str | None = None
    variants: dict = field(default_factory=dict)
    default: str | None = None


@dataclass(frozen=True)
class Tables:
    """An array of tables (``[[sizing.constraints]]``), each of ``table``."""

    table: Table


def _name(path: str) -> str:
    return f"[{path}]" if path else "the file"


def _prefix(path: str) -> str:
    return f"[{path}] " if path else ""


def check_tree(where: str, data, schema: Table, path: str = "") -> None:
    """Check a parsed TOML table against ``schema``.

    Parameters
    ----------
    where
        The file for the message, e.g. ``"case 'x.toml':"``.
    data
        The table (a dict).
    schema
        Its :class:`Table`.
    path
        Its dotted key path (``"flight.entry"``; ``""``: the top level).

    Raises
    ------
    ValueError
        One line: ``{where} [{path}] {key} must be ..., got ...``, or an unknown key with a
        suggestion.
    """
    keys = dict(schema.keys)
    if schema.variant is not None:
        choices = tuple(schema.variants)
        kind = data.get(schema.variant, schema.default)
        if kind is None:
            raise ValueError(f"{where} {_name(path)} needs {schema.variant}: one of "
                             f"{', '.join(repr(c) for c in choices)}")
        check_value(f"{where} {_name(path)} {schema.variant}", Setting("choice", choices=choices),
                    kind)
        keys[schema.variant] = Setting("choice", choices=choices)
        keys.update(schema.variants[kind].keys)
    for key, value in data.items():
        sub = keys.get(key, schema.values)
        inner = f"{path}.{key}" if path else key
        if sub is None:
            if isinstance(value, dict):
                text = f"[{inner}]: unknown table"
                valid = [f"[{path}.{k}]" if path else f"[{k}]" for k, s in keys.items()
                         if isinstance(s, Table | Tables)] or list(keys)
                hint = suggestion(f"[{inner}]", valid)
            else:
                text = f"{_prefix(path)}{key}: unknown key"
                hint = suggestion(key, keys)
            if schema.variant is not None and key in _all_variant_keys(schema):
                hint = (f"; {schema.variant} = {data.get(schema.variant, schema.default)!r} "
                        f"does not take it")
            raise ValueError(f"{where} {text}{hint}")
        if isinstance(sub, Table):
            if not isinstance(value, dict):
                raise ValueError(f"{where} {_prefix(path)}{key} must be a table [{inner}], got "
                                 f"{short(value)}")
            check_tree(where, value, sub, inner)
        elif isinstance(sub, Tables):
            if not isinstance(value, list) or not all(isinstance(c, dict) for c in value):
                raise ValueError(f"{where} {_prefix(path)}{key} must be an array of tables "
                                 f"[[{inner}]], got {short(value)}")
            for i, item in enumerate(value):
                check_tree(where, item, sub.table, f"{inner}[{i}]")
        else:
            check_value(f"{where} {_prefix(path)}{key}", sub, value)
    for key in schema.required:
        if key not in data:
            sub = keys[key]
            what = sub.range_text() if isinstance(sub, Setting) else "a table"
            raise ValueError(f"{where} {_name(path)} needs {key} ({what})")


def _all_variant_keys(schema: Table) -> set:
    return {k for v in schema.variants.values() for k in v.keys}


def read_toml(text: str, where: str) -> dict:
    """Parse TOML text; a syntax error or a nesting too deep for the parser is one line
    ``{where} is not valid TOML: ...``."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{where} is not valid TOML: {exc}") from None
    except RecursionError:
        raise ValueError(f"{where} is not valid TOML: nested too deeply") from None


def prefixed(where: str, exc: ValueError) -> ValueError:
    """``exc`` as one line that names the file (``where``), unless it names one already."""
    text = str(exc)
    if text.startswith(("case '", "study '", where)):
        return exc
    return ValueError(f"{where} {text}")
