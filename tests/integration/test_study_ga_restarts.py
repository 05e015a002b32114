"""``restarts``: the size evaluator keeps the best of several GA runs, the first seeded as a
single run is, so it can never land less payload than that run."""

from __future__ import annotations

import pytest
from aeroshell.studies import evaluators
from aeroshell.studies.study import Case

SETTINGS = {"vehicle": "sphere_cone_10m", "entry_mass_t": 20, "entry_velocity_kms": 4.0,
            "decelerator": "iad30", "population": 6, "generations": 2}


def _size(**extra):
    return evaluators.size(Case(case_id="c", index=0, settings={**SETTINGS, **extra}, seed=7))


def test_best_of_restarts_is_at_least_the_single_run():
    one, three = _size(), _size(restarts=3)
    assert one["ga_restarts"] == 1 and one["restart_payload_spread"] == 0.0
    assert three["ga_restarts"] == 3
    assert three["n_evaluations"] == 3 * one["n_evaluations"]
    if one["feasible"]:
        assert three["feasible"] and three["payload"] >= one["payload"] - 1e-9
    assert three["restart_payload_spread"] >= 0.0
    # the kept optimum is a real design: flown again it gives its own payload
    design = {k[2:]: v for k, v in three.items() if k.startswith("x_")}
    again = evaluators.evaluate_stored_design(SETTINGS, design)
    assert again["payload"] == pytest.approx(three["payload"], abs=1e-3)


def test_restarts_out_of_range_is_refused():
    with pytest.raises(ValueError, match="restarts"):
        _size(restarts=0)
