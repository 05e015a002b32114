"""How far the stored paper-trades results move with the arithmetic (docs/studies.md, "One
arithmetic"): the host's compiled code and numpy loops against the portable x86-64-v3 ones
(:mod:`aeroshell.checks.arithmetic`).

    python benchmarks/arithmetic_spread.py [--arithmetic host|portable|both] [--no-ga]

For each arithmetic, in fresh processes (numpy and numba read it when first imported):

* numpy's ``exp`` on 2 000 001 arguments in [-30, 30] against the C library's ``math.exp``:
  how many differ in the last bit;
* the 81 stored designs of ``docs/studies_results/paper-trades.csv`` flown and sized again
  (no GA): how many give another payload, heat load or peak dynamic pressure (``!=``);
* unless ``--no-ga``: the whole study, ``aeroshell study paper-trades --workers 2`` into a
  temporary folder (about 2 min a run on two cores): how many of the 81 optima's payloads are
  ``==`` the stored ones, how many differ in the last digits (within 1e-6 relative) and which
  land at other optima.

Prints the machine line (:mod:`machine`) and one line per arithmetic.
"""

from __future__ import annotations

import argparse
import json
import os
import sqlite3
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402
from aeroshell.checks.arithmetic import VARIABLES  # noqa: E402  (the pin's variables)

CSV = ROOT / "docs" / "studies_results" / "paper-trades.csv"
#: A payload further than this (relative) from the stored one is at another optimum; nearer,
#: it differs in the last digits.
MOVED = 1.0e-6

_CHILD = r"""
import json, math, sys
import aeroshell
import numpy as np
import pandas as pd
from aeroshell.checks import arithmetic
from aeroshell.studies import evaluators, study

x = np.linspace(-30.0, 30.0, 2000001)
exp_differ = int(np.sum(np.exp(x) != np.array([math.exp(v) for v in x])))
stored = pd.read_csv(sys.argv[1])
cases = {c.case_id: c for c in study.expand(study.load("paper-trades"))}
differ = 0
for _, r in stored.iterrows():
    design = {c[2:]: float(r[c]) for c in stored.columns if c.startswith("x_") and r[c] == r[c]}
    out = evaluators.evaluate_stored_design(cases[r["case_id"]].settings, design)
    differ += any(out[k] != r[k] for k in ("payload", "heat_load", "peak_dynamic_pressure"))
print(json.dumps({"arithmetic": arithmetic.describe(), "exp_differ": exp_differ,
                  "n": int(x.size), "refly_differ": differ, "cases": len(stored)}))
"""


def _env(mode: str) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in VARIABLES}
    env["AEROSHELL_ARITHMETIC"] = mode
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def refly(mode: str) -> dict:
    """numpy's exp and the stored designs re-flown, in a fresh process with ``mode``."""
    r = subprocess.run([sys.executable, "-c", _CHILD, str(CSV)], capture_output=True,
                       text=True, env=_env(mode), cwd=ROOT, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


def ga(mode: str) -> dict:
    """The whole study with ``mode``: payloads ``==`` the stored ones, those in the last digits
    (and the largest relative difference among them) and those at other optima."""
    import pandas as pd

    stored = pd.read_csv(CSV).set_index("case_id")["payload"]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        subprocess.run([sys.executable, "-m", "aeroshell.cli", "study", "paper-trades",
                        "--workers", "2", "-o", str(out)], env=_env(mode), cwd=ROOT,
                       check=True, capture_output=True, text=True)
        con = sqlite3.connect(out / "results.sqlite")
        rows = con.execute("select case_id, result from results").fetchall()
        con.close()
    got = {cid: json.loads(res)["payload"] for cid, res in rows}
    equal = sum(got[c] == stored[c] for c in got)
    rel = sorted((abs(got[c] - stored[c]) / max(abs(stored[c]), 1.0), c)
                 for c in got if got[c] != stored[c])
    last = [r for r, c in rel if r <= MOVED]
    return {"equal": int(equal), "cases": len(got), "last_digits": len(last),
            "largest": max(last, default=0.0),
            "moved": [(c, got[c], float(stored[c])) for r, c in rel if r > MOVED]}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arithmetic", choices=("host", "portable", "both"), default="both")
    ap.add_argument("--no-ga", action="store_true", help="skip the whole study (2 min each)")
    args = ap.parse_args(argv)
    print(machine.describe().rsplit(", aeroshell compiled for", 1)[0])
    modes = ("host", "portable") if args.arithmetic == "both" else (args.arithmetic,)
    for mode in modes:
        r = refly(mode)
        line = (f"{mode:8s} ({r['arithmetic']['numba_target']}, numpy above v3 off: "
                f"{r['arithmetic']['numpy_above_v3_off']}): numpy exp differs from the C "
                f"library's at {r['exp_differ']} of {r['n']} arguments "
                f"({100 * r['exp_differ'] / r['n']:.2f} %); stored designs re-flown: "
                f"{r['refly_differ']} of {r['cases']} differ")
        if not args.no_ga:
            g = ga(mode)
            line += (f"; GA optima: {g['equal']} of {g['cases']} payloads ==, "
                     f"{g['last_digits']} in the last digits (up to {g['largest']:.1g} "
                     f"relative), {len(g['moved'])} at other optima")
            for c, got, st in g["moved"]:
                line += f"\n    moved: {c}: {got:.1f} kg against the stored {st:.1f} kg"
        print(line, flush=True)


if __name__ == "__main__":
    main()
