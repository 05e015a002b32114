"""The bad-input promise for files, driven by hypothesis over every leaf of every built-in case
file and of a small study file: each leaf replaced by nan, inf, -inf, -1, 0, 1e300, 1e-300, a
string, a boolean, a list or a table (and each table by all but a table), and the file run
in-process through ``aeroshell.cli.main`` with the command that reads it whole
(``size CASE --check``: schema, vehicles, flight and sizing problem read, nothing flown;
``study FILE --check``). The promise: exit 0, or exit 2 with one line ``aeroshell: error:``
naming the file and the mutated key; no traceback; nothing written.

The fast test samples the (file, leaf, mutation) triples (hypothesis); the exhaustive one over
every triple is marked slow.
"""

from __future__ import annotations

import copy
import json
import math
import re
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aeroshell import cli

ROOT = Path(__file__).resolve().parents[2]
CASE_FILES = sorted([*(ROOT / "aeroshell" / "cases").glob("*.toml"),
                     *(ROOT / "studies" / "cases").glob("*.toml")])

#: A small study like the built-in ones: the size evaluator on a built-in case, fixed
#: settings, factors and a labelled case.
STUDY = """
name = "fuzz"
description = "a small size study"
evaluate = "size"
seed = 7

[fixed]
case = "msl"
population = 6
generations = 2
entry_mass_t = 2.6
perturb_factor = 1.1

[factors]
decelerator = ["none", "iad20"]
fpa_deg = [-14.0, -12.0]

[[cases]]
label = "steep"
fpa_deg = -15.0
entry_velocity_kms = 6.3
"""

MUTATIONS = [math.nan, math.inf, -math.inf, -1, 0, 1e300, 1e-300, "abc", True, [1.0],
             {"x": 1.0}]


def _leaves(d, path=()):
    """Key paths of every non-table value (arrays of tables are walked into)."""
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _leaves(v, (*path, k))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for i, x in enumerate(v):
                yield from _leaves(x, (*path, k, i))
        else:
            yield (*path, k)


def _tables(d, path=()):
    """Key paths of every table (``[flight.entry]`` given a number, a list, ...)."""
    for k, v in d.items():
        if isinstance(v, dict):
            yield (*path, k)
            yield from _tables(v, (*path, k))


def _set(d, path, value):
    out = copy.deepcopy(d)
    t = out
    for k in path[:-1]:
        t = t[k]
    t[path[-1]] = value
    return out


_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k) -> str:
    return k if _BARE.match(k) else json.dumps(k)


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) \
            else repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def dump(d: dict) -> str:
    """A small TOML writer (tables as [a.b], arrays of tables as [[a.b]])."""
    lines: list[str] = []

    def table(t: dict, path: tuple) -> None:
        subs = []
        for k, v in t.items():
            if isinstance(v, dict):
                subs.append((k, v, False))
            elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
                subs.append((k, v, True))
            else:
                lines.append(f"{_key(k)} = {_value(v)}")
        for k, v, many in subs:
            name = ".".join(_key(p) for p in (*path, k))
            for item in (v if many else [v]):
                lines.append(f"\n[[{name}]]" if many else f"\n[{name}]")
                table(item, (*path, k))

    table(d, ())
    return "\n".join(lines) + "\n"


def _triples():
    out = []
    not_tables = [m for m, v in enumerate(MUTATIONS) if not isinstance(v, dict)]
    files = [("case", f.name, tomllib.loads(f.read_text())) for f in CASE_FILES]
    for kind, name, data in [*files, ("study", "s.toml", tomllib.loads(STUDY))]:
        out += [(kind, name, data, p, m) for p in _leaves(data) for m in range(len(MUTATIONS))]
        out += [(kind, name, data, p, m) for p in _tables(data) for m in not_tables]
    return out


TRIPLES = _triples()


def _check(tmp: Path, capsys, kind, name, data, path, m) -> None:
    capsys.readouterr()
    f = tmp / f"fuzz_{name}"
    f.write_text(dump(_set(data, path, MUTATIONS[m])))
    before = sorted(p.name for p in tmp.rglob("*"))
    argv = ["size", str(f), "--check"] if kind == "case" else ["study", str(f), "--check"]
    code = cli.main(argv)
    out, err = capsys.readouterr()
    what = f"{name} {'.'.join(map(str, path))} = {MUTATIONS[m]!r}: exit {code}, {err!r}"
    assert "Traceback" not in err, what
    assert sorted(p.name for p in tmp.rglob("*")) == before, what  # nothing written
    assert code in (0, 2), what
    if code == 2:
        assert err.startswith("aeroshell: error: ") and err.count("\n") == 1, what
        assert str(f) in err, what  # the file
        key = next(k for k in reversed(path) if isinstance(k, str))
        assert key in err, what  # the mutated key
    else:
        assert err == "" or err.startswith("aeroshell: warning:"), what


def _fresh(tmp_path_factory, monkeypatch) -> Path:
    tmp = tmp_path_factory.mktemp("fuzz")
    monkeypatch.chdir(tmp)
    return tmp


@settings(max_examples=120, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture,
                                 HealthCheck.too_slow])
@given(st.sampled_from(range(len(TRIPLES))))
def test_a_mutated_file_leaf_keeps_the_promise(tmp_path_factory, monkeypatch, capsys, i):
    _check(_fresh(tmp_path_factory, monkeypatch), capsys, *TRIPLES[i])


def test_every_leaf_is_mutated():
    """The fuzz reaches every leaf and table of every built-in case file and of the study."""
    files = {name for _, name, *_ in TRIPLES}
    assert files == {f.name for f in CASE_FILES} | {"s.toml"}
    paths = {(name, p) for _, name, _, p, _ in TRIPLES}
    for leaf in [("flight", "entry", "altitude"), ("flight", "decelerator", "diameter"),
                 ("sizing", "n_engines"), ("optimisation", "seed"),
                 ("optimisation", "variables", "bank.bank_deg")]:
        assert ("msl.toml", leaf) in paths
    assert ("baseline.toml", ("vehicles", "ellipsled_10x30", "nose_fineness")) in paths
    assert ("s.toml", ("cases", 0, "fpa_deg")) in paths
    assert ("msl.toml", ("flight", "entry")) in paths  # a table given a number, a list, ...
    assert ("s.toml", ("fixed",)) in paths


@pytest.mark.slow
def test_every_mutation_of_every_leaf_keeps_the_promise(tmp_path, monkeypatch, capsys):
    # each triple in an empty folder of its own, made directly: pytest's numbered folders
    # (tmp_path_factory.mktemp) list their parent to number the next, 8.7 s for 4221
    for k, t in enumerate(TRIPLES):
        tmp = tmp_path / f"t{k}"
        tmp.mkdir()
        monkeypatch.chdir(tmp)
        _check(tmp, capsys, *t)
