"""The lines ``aeroshell study`` ends with (aeroshell.studies.headlines.run_summary): the case
counts, the best feasible design with a positive payload, and the ranges of another study's
results."""

from __future__ import annotations

import pytest
from aeroshell.studies import headlines

pd = pytest.importorskip("pandas")


def _size_rows():
    base = {"status": "ok", "error": None, "vehicle": "sphere_cone_10m",
            "entry_velocity_kms": 4.0}
    return pd.DataFrame([
        {**base, "decelerator": "iad20", "entry_mass_t": 20.0, "payload_t": 9.0,
         "payload_fraction": 0.45, "feasible": True},
        {**base, "decelerator": "srp", "entry_mass_t": 20.0, "payload_t": 11.0,
         "payload_fraction": 0.55, "feasible": False},  # heavier, infeasible: not the best
        {**base, "decelerator": "iad30", "entry_mass_t": 40.0, "payload_t": 9.5,
         "payload_fraction": 0.2375, "feasible": True},
        {**base, "status": "failed", "error": "ValueError: x\nmore", "decelerator": "srp",
         "entry_mass_t": 40.0, "payload_t": None, "payload_fraction": None, "feasible": None},
    ])


def test_counts_and_the_best_feasible_design():
    lines = headlines.run_summary(_size_rows())
    assert lines[0] == "cases: 3 ok, 1 failed of 4 recorded"
    assert lines[1] == "  first failure: ValueError: x"
    assert lines[2].startswith("best design: payload 9.50 t, payload fraction 0.237")
    assert "decelerator=iad30" in lines[2] and "entry_mass_t=40" in lines[2]


def test_no_feasible_design_says_so():
    f = _size_rows()
    f["feasible"] = False
    assert "best design: none" in "\n".join(headlines.run_summary(f))


def test_another_evaluator_gets_the_range_of_its_results():
    f = pd.DataFrame({"status": ["ok", "ok", "failed"], "error": [None, None, "boom"],
                      "scale": [1.0, 0.6, 0.8], "packaging_density": [9.2, 42.4, None],
                      "label": ["a", "b", "c"]})
    lines = headlines.run_summary(f)
    assert lines[0] == "cases: 2 ok, 1 failed of 3 recorded"
    assert "  packaging_density: 9.2 .. 42.4 over 2 cases" in lines
    assert not any("scale" in line or "label" in line for line in lines)
