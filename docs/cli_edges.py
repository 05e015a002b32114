"""What the command line prints at its edges (issue 19, items 2, 6 and 9), run on the shipped
code: each command is run in a fresh temporary folder and its output shown as a user sees it
(stdout and stderr, stderr a pipe and not a terminal).

    python docs/cli_edges.py            # print the Markdown
    python docs/cli_edges.py --write    # and replace the block of docs/cli.md with it

Takes about a minute (one flight, a few small tables, a two-case study).
"""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "cli.md"
BEGIN, END = "<!-- BEGIN cli_edges.py -->", "<!-- END cli_edges.py -->"
SC = "sphere_cone_10m --max-edge 1.5"
STUDY = """name = "two-scales"
evaluate = "packaging"
seed = 3
[fixed]
model = "newtonian"
entry_mass_t = 20
[fixed.vehicle]
label = "ellipsled"
type = "Ellipsled"
length = 30.0
width = 10.0
nose_fineness = 1.2844
alpha_trim_deg = 35.0
max_edge = 1.5
[factors]
scale = [1.0, 0.8]
"""
PANDAS = ("import pandas as pd; f = pd.read_csv({0!r}); print(f.shape, "
          "{{k: int(v) for k, v in f.dtypes.astype(str).value_counts().items()}}); "
          "print(f.iloc[0, :4].to_dict())")


def _env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env["COLUMNS"] = "100"  # argparse wraps --help at this width
    return env


def run(cmd: str, cwd: Path, keep=None) -> str:
    """``$ cmd`` and what it prints (``keep(lines)`` selects lines), with its exit status."""
    argv = shlex.split(cmd)
    if argv[0] == "aeroshell":
        argv = [sys.executable, "-m", "aeroshell.cli", *argv[1:]]
    elif argv[0] == "python":
        argv = [sys.executable, *argv[1:]]
    p = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, env=_env(), timeout=900)
    lines = (p.stdout + p.stderr).rstrip("\n").splitlines()
    if keep is not None:
        lines = keep(lines)
    status = "" if p.returncode == 0 else f"   [exit {p.returncode}]"
    return "\n".join([f"$ {cmd}{status}", *lines])


def _grep(*words):
    return lambda lines: [x for x in lines if any(w in x for w in words)]


def _json_units(lines):
    """The ``heat --json`` numbers that carry a unit in their name (rounded for the page)."""
    import json

    d = json.loads(lines[0])
    return [json.dumps({k: round(v, 1) for k, v in d.items()
                        if k.endswith(("_W_m2", "_m")) and isinstance(v, float)})]


def _block(title: str, texts: list[str]) -> str:
    return f"**{title}**\n\n```\n" + "\n\n".join(texts) + "\n```\n"


def markdown() -> str:
    d = Path(tempfile.mkdtemp(prefix="aeroshell-edges-"))
    (d / "s.toml").write_text(STUDY)
    out = []
    out.append(_block("Item 2: a CSV any tool reads, its metadata in a sidecar", [
        run("aeroshell fly pathfinder -o pf.csv", d, _grep("wrote")),
        run("ls", d, _grep("pf.")),
        run(f"python -c {shlex.quote(PANDAS.format('pf.csv'))}", d),
        run("python -c \"import json; s = json.load(open('pf.csv.json')); "
            "print(list(s), s['kind'], s['rows'])\"", d),
        run(f"aeroshell view {SC} --trajectory pf.csv --no-trim --html pf.html", d),
        run(f"aeroshell aero {SC} --alpha=-30:0:5 --mach 10 -o db.csv", d),
        run(f"python -c {shlex.quote(PANDAS.format('db.csv'))}", d),
        run(f"aeroshell trim {SC} --cg 2,0,0.3 --mach 10 --table db.csv", d,
            lambda lines: lines[:2]),
        run(f"aeroshell heat {SC} --alpha=-19.3 --density-range 1e-5:1e-3 "
            "--velocity-range 2000:5000 --database h.csv", d),
        run(f"python -c {shlex.quote(PANDAS.format('h.csv'))}", d),
        run("mv db.csv.json elsewhere.json", d),
        run(f"aeroshell trim {SC} --cg 2,0,0.3 --mach 10 --table db.csv", d),
    ]))
    out.append(_block("Item 6: the command line", [
        run("aeroshell --version", d),
        run("aeroshell --bogus", d),
        run("aeroshell aero x --alpha -30:60:1", d),
        run("aeroshell aero --help", d, _grep("--model", "newtonian", "--shadow", "--base",
                                              "--samples")),
        run("aeroshell trim --help", d, _grep("--model", "newtonian]")),
        run("aeroshell heat --help", d, _grep("--regime")),
        run("aeroshell demo --help", d, _grep("-o DIR", "usage")),
        run("aeroshell study --help", d, _grep("-o DIR", "resumed")),
        run(f"aeroshell aero {SC} --alpha=-10:10:10 --mach 10", d),
        run("aeroshell fly pathfinder", d, _grep("impact", "touchdown")),
        run(f"aeroshell aero {SC} --alpha=-45:45:0.045 -o big.parquet", d),
        run("aeroshell study s.toml -o run --executor serial --workers 1", d),
    ]))
    out.append(_block("Item 9: what the README says, as the code does it", [
        run(f"aeroshell heat {SC} --velocity 5000 --density 3e-4 --alpha=-19.3", d,
            _grep("heat flux")),
        run(f"aeroshell heat {SC} --velocity 5000 --density 3e-4 --alpha=-19.3 --json", d,
            _json_units),
        run("aeroshell aero --help", d, lambda lines: next(
            lines[i:i + 2] for i, x in enumerate(lines) if "pressure model" in x)),
        run(f"aeroshell areas {SC} --alpha -19.3", d, lambda lines: lines[:1]),
        run(f"aeroshell aero {SC} --alpha -30:60:1", d),
    ]))
    return "\n".join(out)


def main(argv: list[str]) -> int:
    text = markdown()
    print(text)
    if "--write" in argv:
        doc = DOC.read_text(encoding="utf-8")
        head, rest = doc.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        DOC.write_text(f"{head}{BEGIN}\n{text}{END}{tail}", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
