"""The paper's validation cases: Table 4 (MSL class, flight-path angle fixed at -14 deg) and
Table 6 (human class), "This Investigation" columns. Rows within 10 %, payload within 15 %,
and the optimum's payload independent of the seed to 1 %.

The rows that aeroshell does not reproduce are strict xfails with the reason (docs/sizing.md):
if a change makes one pass, the suite says so.
"""

from __future__ import annotations

import pytest
from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import optimise as op
from aeroshell.sizing import paper_tables as pt


@pytest.fixture(scope="module")
def runs():
    """Each case optimised with its own GA settings (24 x 15) for seeds 1 and 2, on two
    workers: the slowest fixture of the suite (a few minutes under load)."""
    out = {}
    for case in ("msl", "human"):
        p = fs.load(case)
        ga = {**p.ga, "workers": 2, "progress": False}
        out[case] = [fs.size_case(p, op.GAOptions(**{**ga, "seed": s})) for s in (1, 2)]
    return out


def _rows(res, fold):
    return res.ledger.rows(fold_propulsion=fold)


MSL_OK = ["heatshield", "backshell"]
HUMAN_OK = ["heatshield", "backshell", "descent_propellant"]


@pytest.mark.parametrize("row", MSL_OK)
def test_table4_rows(runs, row):
    r = runs["msl"][0]
    assert r.feasible
    assert _rows(r, True)[row] == pytest.approx(pt.TABLE4[row], rel=0.10)


def test_table4_other_systems_under_the_labelled_eight_engine_alternative(runs):
    """MSL's eight engines at T/W 3 on the entry weight (the labelled alternative to the one
    engine rule) rebuild Table 4's other systems and payload from the same flight."""
    import dataclasses

    from aeroshell.sizing import ledger as lg

    r = runs["msl"][0]
    alt = dataclasses.replace(r.problem.sizing, n_engines=8, engine_sizing="tw_limit")
    led = lg.size_flight(r.flight, alt)
    assert led.rows(fold_propulsion=True)["other"] == pytest.approx(pt.TABLE4["other"], rel=0.10)
    assert led.payload == pytest.approx(pt.TABLE4["payload"], rel=0.15)


@pytest.mark.parametrize("row", HUMAN_OK)
def test_table6_rows(runs, row):
    r = runs["human"][0]
    assert r.feasible
    assert _rows(r, False)[row] == pytest.approx(pt.TABLE6[row], rel=0.10)


def _missed(case, row, reason):
    return pytest.param(case, row, marks=pytest.mark.xfail(strict=True, reason=reason),
                        id=f"{case}-{row}")


@pytest.mark.parametrize("case, row", [
    _missed("msl", "other",
            "the one engine rule (one engine for the thrust flown, 59 kg) leaves ~315 kg against "
            "750; MSL's eight engines at T/W 3 (439 kg) rebuild it: docs/sizing.md"),
    _missed("msl", "payload",
            "follows from the one engine rule's lighter other systems (+45 %): docs/sizing.md"),
    _missed("msl", "descent_propellant",
            "-16 % at MSL's 2006 +1 km MOLA site: the optimum reaches Mach 0.8 at 2.1 km AGL "
            "and the gravity turn from there needs ~260 m/s; at the paper's own 0 km MOLA "
            "(Section I) it is within 10 % (test below); from 5 km AGL (the Pathfinder "
            "site) ~490 m/s: docs/sizing.md"),
    _missed("human", "propulsion",
            "-23 %: one engine for the thrust flown (T/W 2.3, ~500 kg) + Eq. 9 tanks (~330 kg); "
            "at T/W 3 on the entry weight (636 kg) it is -10.3 %: docs/sizing.md"),
    _missed("human", "other",
            "Table 6's other systems hold ~4.7 t that none of the paper's equations accounts "
            "for (RCS + 15 % margin = 2.4 t): docs/sizing.md"),
    _missed("human", "payload",
            "follows from the other-systems gap: the payload is what is left: docs/sizing.md"),
])
def test_rows_not_reproduced(runs, case, row):
    """Rows within 10 % (payload 15 %) that aeroshell misses, each with its reason."""
    paper = pt.TABLE4 if case == "msl" else pt.TABLE6
    got = _rows(runs[case][0], case == "msl")[row]
    assert got == pytest.approx(paper[row], rel=0.15 if row == "payload" else 0.10)


def test_table6_fractions_are_of_the_arrival_mass(runs):
    tab = runs["human"][0].ledger.table().set_index("component")
    assert tab.loc["Backshell", "fraction_of_arrival"] == pytest.approx(5124 / 40000, abs=1e-3)
    assert tab.loc["Entry mass", "fraction_of_arrival"] == pytest.approx(0.915)


@pytest.mark.parametrize("case, tol", [("msl", 0.015), ("human", 0.01)])
def test_optimum_independent_of_the_seed(runs, case, tol):
    """MSL at its +1 km MOLA site: seeds 1, 2, 3 give 927.6, 937.3, 930.9 kg (1.05 %; at 0 km
    MOLA 909.0, 906.2, 907.5 kg): the 24 x 15 GA's spread there, docs/sizing.md."""
    a, b = runs[case]
    assert a.feasible and b.feasible
    assert abs(a.ledger.payload - b.ledger.payload) <= tol * a.ledger.payload


@pytest.mark.parametrize("case", ["msl", "human"])
def test_optimum_beats_the_nominal_design(runs, case):
    """The optimum beats the case's nominal design (the human case's nominal is an optimum
    found before: lift up it cannot stop from Mach 2.3 within T/W 3 at 0 km MOLA)."""
    p = fs.load(case)
    nominal = fs.evaluate_design([fs._get(p.flight, v.path)[v.index] for v in p.variables], p)
    assert all(c.satisfied for c in nominal.constraints)
    assert runs[case][0].ledger.payload >= nominal.objective - 1e-6


def test_table4_descent_propellant_at_the_papers_own_site():
    """At "a surface elevation as high as 0 km MOLA" (the paper's Section I on MSL) the
    descent propellant is within 10 % of Table 4's 165 kg (the case's own site is MSL's 2006
    requirement, +1 km MOLA: docs/sizing.md)."""
    from aeroshell.studies import sizing_cases

    p = sizing_cases.problem({"case": "msl", "landing_elevation_m": 0.0})
    r = fs.size_case(p, op.GAOptions(**{**p.ga, "workers": 2, "progress": False}))
    assert r.feasible
    assert _rows(r, True)["descent_propellant"] == pytest.approx(pt.TABLE4["descent_propellant"],
                                                                 rel=0.10)
