"""The stored paper-trades results (docs/studies_results/paper-trades.csv, the numbers the docs
quote) still follow from the code.

1. Every stored case: its optimum design (the ``x_*`` columns) flown and sized again without
   the GA gives the stored payload, heat load and peak dynamic pressure, and the same
   feasibility.
2. Four cases (blunt and slender, IAD and retropropulsion, orbit and direct) re-optimised by
   the GA with their study seed (best of three runs, as stored) give the stored payload.

The stored results were computed with the portable arithmetic (x86-64-v3,
:mod:`aeroshell.checks.arithmetic`), which this process runs with on an x86-64 machine: then
both must come back **bit for bit** (``==``), whatever the CPU. Where the arithmetic is the
host's (another architecture, ``AEROSHELL_ARITHMETIC=host``) the evaluation differs in the
last bits (seen: 6e-16 in heat load and peak q, 8.1 g of payload), so 1. allows 1e-6, and a
last bit can send the GA down another path, which lands like another seed: 2. allows 2 %
(seeds 1 and 2 land at most 1.56 % from the stored optima,
`python benchmarks/paper_trades_seed_spread.py`).

The first test also checks ``paper-trades-paper-implied`` (the same factorial under the
paper-implied IAD mass, ``--reading paper-implied``). ``AEROSHELL_PAPER_TRADES_CSV`` points
the tests at another paper-trades CSV (a regenerated subset, say: the second test needs its
four cases).
The tolerances and their measurement are in docs/studies.md ("Reproduction test").
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from aeroshell.checks import arithmetic

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "studies_results"
CSV = Path(os.environ.get("AEROSHELL_PAPER_TRADES_CSV", RESULTS / "paper-trades.csv"))
#: The stored factorials the first test re-flies: study name -> CSV.
#: (study file, reading, CSV).
STORED = {"paper-trades": ("paper-trades", None, CSV),
          "paper-trades-paper-implied": ("paper-trades", "paper-implied",
                                         RESULTS / "paper-trades-paper-implied.csv")}

#: The portable arithmetic (the stored results' own): every number must come back with ``==``.
EXACT = arithmetic.describe()["portable"]
#: Re-evaluation tolerances on the host's arithmetic: heat load and peak q relative; payload
#: as a fraction of m0 (0 with the portable arithmetic).
REL_FLIGHT = 0.0 if EXACT else 1.0e-6
PAYLOAD_OF_ENTRY_MASS = 0.0 if EXACT else 1.0e-6
#: GA re-run tolerance, relative to the stored payload (1.3 x the largest deviation of another
#: seed from the stored optimum, 1.56 %: benchmarks/paper_trades_seed_spread.py; 0 with the
#: portable arithmetic).
GA_REL = 0.0 if EXACT else 0.02

#: The GA subset: the cases whose optima spread least over seeds (docs/studies.md).
GA_CASES = (
    "vehicle=sphere_cone_10m,entry_velocity_kms=4.0,decelerator=iad30,entry_mass_t=40",
    "vehicle=sphere_cone_10m,entry_velocity_kms=4.0,decelerator=srp,entry_mass_t=20",
    "vehicle=sphere_cone_10m,entry_velocity_kms=6.75,decelerator=iad20,entry_mass_t=20",
    "vehicle=ellipsled_10x30,entry_velocity_kms=4.0,decelerator=iad20,entry_mass_t=20",
)


def _read(path):
    pd = pytest.importorskip("pandas")
    assert path.is_file(), f"no stored results at {path}"
    frame = pd.read_csv(path)
    assert len(frame) and (frame["status"] == "ok").all(), "the stored study has failed cases"
    return frame


def _cases(name, reading=None):
    from aeroshell.studies import study

    return {c.case_id: c for c in study.expand(study.load(name, reading=reading))}


@pytest.fixture(scope="module")
def stored():
    return _read(CSV)


@pytest.fixture(scope="module")
def cases():
    return _cases("paper-trades")


@pytest.mark.parametrize("name", list(STORED))
def test_stored_optima_refly_to_the_stored_numbers(name):
    from aeroshell.studies import evaluators

    base, reading, path = STORED[name]
    stored, cases = _read(path), _cases(base, reading)
    bad = []
    for _, r in stored.iterrows():
        assert r["case_id"] in cases, f"{r['case_id']} is not a case of {name}"
        design = {c[2:]: float(r[c]) for c in stored.columns
                  if c.startswith("x_") and r[c] == r[c]}
        out = evaluators.evaluate_stored_design(cases[r["case_id"]].settings, design)
        m0 = 1e3 * float(r["entry_mass_t"])
        why = []
        if abs(out["payload"] - r["payload"]) > PAYLOAD_OF_ENTRY_MASS * m0:
            why.append(f"payload {r['payload']:.1f} -> {out['payload']:.1f} kg")
        for k in ("heat_load", "peak_dynamic_pressure"):
            if abs(out[k] - r[k]) > REL_FLIGHT * abs(r[k]):
                why.append(f"{k} {r[k]:.6g} -> {out[k]:.6g}")
        if bool(out["feasible"]) != bool(r["feasible"]):
            why.append(f"feasible {bool(r['feasible'])} -> {out['feasible']}")
        if why:
            bad.append(f"{r['case_id']}: " + ", ".join(why))
    assert not bad, (f"{len(bad)} of {len(stored)} stored cases no longer follow from the code "
                     f"(python docs/regenerate_studies.py --only {name}):\n"
                     + "\n".join(bad))


@pytest.mark.parametrize("case_id", GA_CASES, ids=lambda c: c.replace("vehicle=", "")
                         .replace("entry_velocity_kms=", "v").replace("decelerator=", "")
                         .replace("entry_mass_t=", "m"))
def test_ga_reoptimises_to_the_stored_payload(stored, cases, case_id):
    from aeroshell.studies import evaluators

    rows = stored[stored["case_id"] == case_id]
    assert len(rows) == 1, f"{case_id} is not in {CSV}"
    r = rows.iloc[0]
    out = evaluators.size(cases[case_id])
    assert bool(out["feasible"]) == bool(r["feasible"])
    if EXACT:
        assert out["payload"] == float(r["payload"])
    else:
        assert out["payload"] == pytest.approx(float(r["payload"]), rel=GA_REL)
