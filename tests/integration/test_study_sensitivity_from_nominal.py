"""The sensitivity evaluator (paper Figure 16): a perturbed case re-optimised from the nominal
optimum with the same GA seed is at least as good as the nominal design re-sized under the
perturbed model, and the nominal case is the nominal optimum."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from aeroshell.sizing import flight_sizing as fs
from aeroshell.studies import evaluators, sizing_cases

BASE = {"vehicle": "sphere_cone_10m", "entry_mass_t": 20, "entry_velocity_kms": 4.0,
        "decelerator": "iad30", "population": 6, "generations": 2, "from_nominal": True,
        "nominal_seed": 3}


def _size(**kw):
    return evaluators.size(SimpleNamespace(settings={**BASE, **kw}, seed=12345))


@pytest.fixture(scope="module")
def nominal():
    return _size(perturb="nominal")


def test_the_nominal_case_is_the_nominal_optimum(nominal):
    assert nominal["delta_payload"] == 0.0
    assert nominal["payload"] == nominal["nominal_payload"]
    again = _size(perturb="nominal")  # seeded: the same answer
    assert again["payload"] == nominal["payload"]


@pytest.mark.parametrize("model", ["backshell", "structure"])
def test_a_perturbed_case_starts_from_the_nominal_optimum(nominal, model):
    got = _size(perturb=model)
    assert got["nominal_payload"] == nominal["payload"]
    # the nominal optimum re-sized with the model +10 %: the GA keeps it (elitism)
    s = {k: v for k, v in {**BASE, "perturb": model}.items()
         if k not in ("from_nominal", "nominal_seed")}
    p = sizing_cases.problem(s)
    x = [nominal[f"x_{v.name}"] for v in p.variables]
    resized = fs.evaluate_design(x, p)
    assert got["payload"] >= resized.objective - 1e-6
    # and at the same design the heavier model lands less (the re-optimised payload itself
    # may beat a 6 x 2 GA's nominal: the search goes on from it)
    assert resized.objective < nominal["payload"]
