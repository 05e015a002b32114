"""``aeroshell.studies.evaluators.evaluate_stored_design``: a GA optimum's design, flown and sized
again without the GA, gives back the optimum's own numbers (the reproduction test's premise)."""

from __future__ import annotations

import pytest
from aeroshell.studies import evaluators
from aeroshell.studies.study import Case

SETTINGS = {"vehicle": "sphere_cone_10m", "entry_velocity_kms": 4.0, "decelerator": "srp",
            "entry_mass_t": 20, "population": 6, "generations": 2}


@pytest.fixture(scope="module")
def optimum():
    return evaluators.size(Case(0, "t", dict(SETTINGS), 7))


def test_stored_design_gives_back_the_optimum(optimum):
    design = {k[2:]: v for k, v in optimum.items() if k.startswith("x_")}
    assert len(design) == 1 + 8 + 10  # FPA, eight bank angles, ten throttles
    out = evaluators.evaluate_stored_design(SETTINGS, design)
    for k in ("payload", "payload_fraction", "heat_load", "peak_dynamic_pressure",
              "peak_heat_rate"):
        assert out[k] == pytest.approx(optimum[k], rel=1e-12, abs=1e-9), k
    assert out["feasible"] == optimum["feasible"]


def test_another_design_gives_another_payload(optimum):
    design = {k[2:]: v for k, v in optimum.items() if k.startswith("x_")}
    design["entry.fpa_deg"] += 0.5
    out = evaluators.evaluate_stored_design(SETTINGS, design)
    assert out["payload"] != pytest.approx(optimum["payload"], rel=1e-6)


def test_incomplete_design_and_nominal_dependent_cases_are_refused(optimum):
    design = {k[2:]: v for k, v in optimum.items() if k.startswith("x_")}
    design.pop("entry.fpa_deg")
    with pytest.raises(ValueError, match="lacks the variables entry.fpa_deg"):
        evaluators.evaluate_stored_design(SETTINGS, design)
    with pytest.raises(ValueError, match="fpa_offset_deg"):
        evaluators.evaluate_stored_design({**SETTINGS, "fpa_offset_deg": 0.14}, {})
