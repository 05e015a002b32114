"""The slender body's peak dynamic pressure against the blunt body's: vehicle physics.

At one entry state and one lift-up design, two point masses with the same L/D but different
ballistic coefficients fly the same trajectory in rho/beta (the equations of motion see the
density only through rho V^2 / (2 beta)); in a near-exponential atmosphere their peak q then
scales as beta. The ellipsled's own L/D (0.68 against 0.30) holds it higher still. The case
file's constant aerodynamics are the paper's (beta 149 kg/m^2 at 20 t, L/D 0.68 at 35 deg) and
aeroshell's Newtonian panel solution of the case's shape gives the same (docs/ellipsled_trades.md).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from aeroshell.sizing import flight_sizing as fs
from aeroshell.studies import sizing_cases as sc
from aeroshell.trajectory import fly as tfly

SETTINGS = {"entry_mass_t": 20, "entry_velocity_kms": 4.0, "decelerator": "none"}
LIFT_UP = [-12.0] + [0.0] * 8


def _peak_q(problem) -> float:
    flight = fs.apply(problem.flight, problem.variables, LIFT_UP)
    return float(tfly.fly(flight, history=False).summary["peak_dynamic_pressure"])


def _with_ld(problem, ld: float):
    a = problem.flight.aero
    aero = dataclasses.replace(a, cl=np.full_like(np.asarray(a.cl), ld * a.cd[0, 0]))
    return dataclasses.replace(problem, flight=dataclasses.replace(problem.flight, aero=aero))


def _beta(problem) -> float:
    a = problem.flight.aero
    return problem.flight.mass / (float(a.cd[0, 0]) * a.area)


@pytest.fixture(scope="module")
def vehicles():
    blunt = sc.problem({"vehicle": "sphere_cone_10m", **SETTINGS})
    slender = sc.problem({"vehicle": "ellipsled_10x30", **SETTINGS})
    return blunt, slender


def test_case_aerodynamics_are_the_panel_solutions_and_the_papers(vehicles):
    from aeroshell.studies import evaluators as ev

    _, slender = vehicles
    a = slender.flight.aero
    shape = {"label": "ellipsled", "type": "Ellipsled", "length": 30.0, "width": 10.0,
             "nose_fineness": 1.2844, "alpha_trim_deg": 35.0, "max_edge": 0.6}

    class _Case:
        settings = {"model": "newtonian", "entry_mass_t": 20, "vehicle": shape}

    panel = ev.packaging(_Case())
    assert panel["reference_area"] == pytest.approx(a.area, rel=1e-3)
    assert panel["CD"] == pytest.approx(float(a.cd[0, 0]), rel=0.01)
    assert panel["LD"] == pytest.approx(float(a.cl[0] / a.cd[0, 0]), rel=0.005)
    # the paper's ballistic coefficient of the 20 t 10 x 30 m ellipsled (IV.C): 149 kg/m^2
    assert panel["ballistic_coefficient"] == pytest.approx(149.0, rel=0.01)
    assert _beta(slender) == pytest.approx(149.0, rel=0.002)


def test_same_ld_peak_q_scales_with_the_ballistic_coefficient(vehicles):
    blunt, slender = vehicles
    q_b = _peak_q(blunt)
    q_s = _peak_q(_with_ld(slender, float(blunt.flight.aero.cl[0] / blunt.flight.aero.cd[0, 0])))
    assert q_s / q_b == pytest.approx(_beta(slender) / _beta(blunt), rel=0.03)


def test_more_lift_lowers_the_peak_q_on_one_design(vehicles):
    blunt, slender = vehicles
    q_b = _peak_q(blunt)
    ld_b = float(blunt.flight.aero.cl[0] / blunt.flight.aero.cd[0, 0])
    qs = [_peak_q(_with_ld(slender, ld)) for ld in (ld_b, 0.45, 0.68)]
    assert qs[0] > qs[1] > qs[2]
    # the L/D 0.68 ellipsled: well below what its ballistic coefficient alone gives, and far
    # below the paper's -5 % (the paper's optima, not the vehicles, set that number)
    assert qs[2] / q_b < _beta(slender) / _beta(blunt) - 0.15
    assert math.isfinite(qs[2]) and qs[2] > 0
