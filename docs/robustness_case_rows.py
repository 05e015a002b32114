"""Re-run the case-file rows of the second robustness review (issue 18: #1, #5 for case files,
#16, #17, the ``entry.altitude = 1e300`` part of #18 and #3, a design that lands no payload)
and print them as a Markdown table.

Run from the checkout: ``python docs/robustness_case_rows.py``. Each row copies the built-in
``msl`` case into a fresh temporary folder, changes one line, and runs the command that reads
it in full (``fly c.toml -o run.csv`` or ``size c.toml -o out``, no ``--check``: the refusal
comes before any work); the table shows the exit status, the last ``aeroshell:`` line on
stderr (or stdout), whether a traceback was printed and which files the command left besides
its inputs.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MSL = (ROOT / "aeroshell" / "cases" / "msl.toml").read_text()
TABLE = "altitude,density,temperature\n0,0.02,210\n10000,0.008,200\n20000,0.003,190\n"


def sh(cmd: str, cwd: Path, first: bool = False) -> tuple[int, str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    try:
        p = subprocess.run(cmd, shell=True, cwd=cwd, capture_output=True, text=True, env=env,
                           timeout=300)
    except subprocess.TimeoutExpired:
        return -9, "(ran for 300 s: NOT refused)"
    lines = [x for x in p.stderr.strip().splitlines() if x.startswith("aeroshell:")]
    out = p.stdout.strip().splitlines()
    lines = lines or (out[:1] if first else out) or [""]
    tb = " (TRACEBACK)" if "Traceback" in p.stderr else ""
    return p.returncode, lines[-1].strip() + tb


def mutate(old: str, new: str) -> str:
    """The msl case with the first line matching ``old`` (a regex) replaced by ``new``."""
    text, n = re.subn(old, new, MSL, count=1, flags=re.M)
    if n != 1:
        raise SystemExit(f"robustness_case_rows: {old!r} is not in msl.toml")
    return text


def main() -> None:
    a = f"{sys.executable} -m aeroshell.cli"
    rows: list[tuple[str, str, int, str]] = []

    def row(label: str, shown: str, text: str, cmd: str, extra: dict | None = None,
            keep: str | None = None, first_stdout: bool = False) -> None:
        d = Path(tempfile.mkdtemp(prefix="aeroshell-case-rows-"))
        (d / "c.toml").write_text(text)
        for name, body in (extra or {}).items():
            (d / name).parent.mkdir(parents=True, exist_ok=True)
            (d / name).write_text(body)
        before = {str(p.relative_to(d)) for p in d.rglob("*")}
        rc, line = sh(cmd, d, first_stdout)
        left = sorted({str(p.relative_to(d)) for p in d.rglob("*")} - before)
        note = f"; written: {', '.join(left) or 'nothing'}"
        if keep is not None:
            same = (d / keep).read_text() == (extra or {})[keep]
            note += f"; {keep} {'kept' if same else 'REPLACED'}"
        rows.append((label, shown, rc, line + note))

    fly = f"{a} fly c.toml -o run.csv"
    size = f"{a} size c.toml -o out"
    # 1: inputs named inside the case
    row("1 inputs", '`atmosphere = "atm.csv"`, `A fly c.toml -o atm.csv`',
        mutate(r'^atmosphere = "pathfinder"', 'atmosphere = "atm.csv"'),
        f"{a} fly c.toml -o atm.csv", {"atm.csv": TABLE}, keep="atm.csv")
    row("1 inputs", '`[flight.heating] database = "heat.csv"`, `A fly c.toml -o heat.csv`',
        mutate(r'^model = "sutton-graves"\nnose_radius = 1.125',
               'model = "database"\ndatabase = "heat.csv"\nalpha_deg = -14.0'),
        f"{a} fly c.toml -o heat.csv", {"heat.csv": "a heating database\n"}, keep="heat.csv")
    row("1 inputs", '`crew_limit_file = "crew.csv"`, `A fly c.toml -o crew.csv`',
        mutate(r"^crew = false", 'crew = true\ncrew_limit_file = "crew.csv"'),
        f"{a} fly c.toml -o crew.csv", {"crew.csv": "duration_s,limit_g\n1,10\n"},
        keep="crew.csv")
    row("1 inputs", '`atmosphere = "out/ledger.csv"`, `A size c.toml -o out`',
        mutate(r'^atmosphere = "pathfinder"', 'atmosphere = "out/ledger.csv"'),
        size, {"out/ledger.csv": TABLE}, keep="out/ledger.csv")
    # 5: misspelled tables and keys
    for old, new, shown in ((r"^\[optimisation\]$", "[optimization]", "`[optimization]`"),
                            (r"^\[sizing\]$", "[sizng]", "`[sizng]`"),
                            (r"^description = ", "descripton = ", "top-level `descripton`"),
                            (r"^speed = 6300.0", "sped = 6300.0", "`[flight.entry] sped`"),
                            (r"^n_engines = 1 ", "n_engine = 1 ", "`[sizing] n_engine`")):
        row("5 keys", shown, mutate(old, new), size)
    # 16: wrong types
    row("16 types", "`flight = 5`", "flight = 5\n", fly)
    for table, shown_as in (("entry", "5"), ("entry", "[1, 2]"), ("aero", "5"),
                            ("bank", "[1]"), ("descent", "5")):
        text = re.sub(rf"^\[flight\.{table}\]\n(?:(?!\[)[^\n]*\n)*", "", MSL, flags=re.M)
        text = text.replace("[flight]\n", f"[flight]\n{table} = {shown_as}\n", 1)
        row("16 types", f"`{table} = {shown_as}`", text, fly)
    for old, new, shown, cmd in (
            (r"^ld = 0.21", "ld = [0.21]", "`ld = [0.21]`", fly),
            (r"^alpha_deg = -14.0", "alpha_deg = [-14.0]", "`alpha_deg = [-14.0]`", fly),
            (r"^dt = 0.5 ", 'skip_altitude = "abc"\ndt = 0.5 ', '`skip_altitude = "abc"`', fly),
            (r"^diameter = 19.7", "diameter = 1e300", "`decelerator.diameter = 1e300`", fly),
            (r"^n_engines = 1 ", "n_engines = inf ", "`n_engines = inf`", size),
            (r"^seed = 1", "seed = 0.0", "`optimisation.seed = 0.0`", size),
            (r"^crew = false", "crew = false\nconstraints = 5", "`constraints = 5`", size)):
        row("16 types", shown, mutate(old, new), cmd)
    row("16 types", "20 000 nested arrays", "x = " + "[" * 20000 + "]" * 20000 + "\n", fly)
    # 17: invalid values
    for old, new, shown, cmd in (
            (r"^alpha_deg = -14.0", "alpha_deg = nan", "`alpha_deg = nan`", fly),
            (r"^alpha_deg = -14.0", "alpha_deg = inf", "`alpha_deg = inf`", fly),
            (r"^alpha_deg = -14.0", "alpha_deg = true", "`alpha_deg = true`", fly),
            (r"^dt = 0.5 ", "skip_altitude = nan\ndt = 0.5 ", "`skip_altitude = nan`", fly),
            (r"^dt = 0.5 ", "skip_altitude = true\ndt = 0.5 ", "`skip_altitude = true`", fly),
            (r"^crew = false", 'crew = "abc"', '`crew = "abc"`', size),
            (r"^crew = false", "crew = nan", "`crew = nan`", size),
            (r"^crew = false", "crew = [false]", "`crew = [false]`", size),
            (r"^mass = 2616.0", "mass = true", "`mass = true`", fly),
            (r"^n_engines = 1 ", "n_engines = 2.7 ", "`n_engines = 2.7`", size),
            (r"^diameter = 19.7", 'diameter = "4.5"', '`diameter = "4.5"`', fly),
            (r'^"bank.bank_deg" = \[0.0, 180.0\]', '"entry.fpa_deg" = [-200.0, 200.0]',
             '`"entry.fpa_deg" = [-200.0, 200.0]`', size)):
        row("17 values", shown, mutate(old, new), cmd)
    # 18: the entry altitude
    row("18 results", "`entry.altitude = 1e300`",
        mutate(r"^altitude = 125.0e3", "altitude = 1e300"), fly)
    # 3: a design that lands no payload is not feasible (a 100 % dry margin, in its range, on
    # MSL's eight engines sized at T/W 3: the review's case)
    three = re.sub(r"^crew = false", "crew = false\ndry_margin = 1.0",
                   mutate(r"^n_engines = 1 ", "n_engines = 8 "), count=1, flags=re.M)
    three = re.sub(r'^engine_sizing = "flown"', 'engine_sizing = "tw_limit"', three, count=1,
                   flags=re.M)
    row("3 payload", "`dry_margin = 1.0`, `n_engines = 8`, `engine_sizing = \"tw_limit\"`, "
        "`A size c.toml --generations 2 --population 6`", three,
        f"{a} size c.toml --generations 2 --population 6", first_stdout=True)
    print("| row | what (A = aeroshell; the msl case with one line changed) | exit | prints |")
    print("|---|---|---|---|")
    for label, shown, rc, text in rows:
        print(f"| {label} | {shown} | {rc} | {text.replace('|', '/')} |")


if __name__ == "__main__":
    main()
