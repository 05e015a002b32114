"""Print the case-file schema as Markdown tables: every table, key and valid range.

Run from the checkout: ``python docs/case_schema_table.py flight`` (the ``[flight]`` table,
docs/trajectory.md), ``sizing`` (``[sizing]`` and ``[optimisation]``, docs/sizing.md) or
``case`` (the top level and ``[vehicles.NAME]``). The tables are read from
:mod:`aeroshell.trajectory.flight_schema`, :mod:`aeroshell.sizing.case_schema` and
:mod:`aeroshell.case_schema`; ``tests/unit/test_case_file_schema.py`` checks that the docs hold what
this prints.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from aeroshell.checks.schema import Setting, Table, Tables  # noqa: E402
from aeroshell.sizing import case_schema as scs  # noqa: E402
from aeroshell.trajectory import flight_schema as fsch  # noqa: E402

from aeroshell import case_schema as acs  # noqa: E402


def _rows(path: str, t: Table, note: str = "") -> list[str]:
    out = []
    subs = []
    for key, s in t.keys.items():
        if isinstance(s, Setting):
            req = " (required)" if key in t.required else ""
            out.append(f"| `[{path}]`{note} | `{key}`{req} | {s.range_text()} |")
        else:
            subs.append((key, s))
    if t.values is not None:
        what = (t.values.range_text() if isinstance(t.values, Setting)
                else "a table (below)")
        out.append(f"| `[{path}]`{note} | any key | {what} |")
    if t.variant is not None:
        choices = ", ".join(repr(c) for c in t.variants)
        default = f" (default {t.default!r})" if t.default else " (required)"
        out.append(f"| `[{path}]`{note} | `{t.variant}`{default} | one of {choices} |")
        for name, v in t.variants.items():
            out += _rows(path, v, f" {t.variant} = {name!r}")
    for key, s in subs:
        if isinstance(s, Tables):
            out += _rows(f"{path}.{key}", s.table, " (each of the array)")
        elif s is fsch.SHAPE:
            out.append(f"| `[{path}]`{note} | `{key}` | a shape table: `type` "
                       f"{', '.join(repr(k) for k in s.variants)} and its parameters (as "
                       "`[vehicles.NAME]`) |")
        else:
            out += _rows(f"{path}.{key}", s, note if path.startswith("vehicles") else "")
    return out


def table(kind: str) -> str:
    """The Markdown table of one kind (``flight``, ``sizing`` or ``case``)."""
    rows = ["| table | key | valid |", "|---|---|---|"]
    if kind == "flight":
        rows += _rows("flight", fsch.FLIGHT)
        rows += _rows("flight.atmosphere", fsch.ATMOSPHERE, " (a table)")
    elif kind == "sizing":
        rows += _rows("sizing", scs.SIZING)
        rows += _rows("optimisation", scs.OPTIMISATION)
        fpa = fsch.ENTRY.keys["fpa_deg"].range_text()
        rows[-1] = (f"| `[optimisation.variables]` | any key (a dotted path into the flight) | "
                    f"`[lower, upper]`, lower < upper, within the range of the `[flight]` key "
                    f"the path names (e.g. `entry.fpa_deg`: {fpa}); a path it does not name: "
                    f"{scs.ANY_BOUNDS.range_text()} |")
    elif kind == "case":
        top = Table({k: v for k, v in acs.CASE.keys.items() if isinstance(v, Setting)})
        rows += [r.replace("`[]`", "top level") for r in _rows("", top)]
        rows += _rows("vehicles.NAME", acs.VEHICLE)
    else:
        raise SystemExit(f"usage: python docs/case_schema_table.py flight|sizing|case, "
                         f"got {kind!r}")
    return "\n".join(rows)


if __name__ == "__main__":
    print(table(sys.argv[1] if len(sys.argv) > 1 else "flight"))
