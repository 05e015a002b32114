"""The sizing loop's history as numpy columns (``fly(history="columns")``): the same numbers as
the DataFrame history, and the same payload and constraints when a design is sized on it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from aeroshell.sizing import constraints as cs
from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import ledger as lg
from aeroshell.trajectory import flight_case
from aeroshell.trajectory import fly as tfly


@pytest.mark.parametrize("case", ["pathfinder", "msl"])
def test_columns_hold_the_dataframe_history_exactly(case):
    cfg = flight_case.load(case)
    frame = tfly.fly(cfg, history=True, stride=3).history
    cols = tfly.fly(cfg, history="columns", stride=3).history
    assert cols.columns == list(frame.columns) == list(tfly.HISTORY_COLUMNS)
    assert len(cols) == len(frame) > 100
    for k in tfly.HISTORY_COLUMNS:
        if k == "phase":
            assert list(cols[k]) == list(frame[k])
        else:
            assert np.array_equal(cols[k], frame[k].to_numpy(), equal_nan=True), k
    assert cols.frame().equals(frame)


def test_a_design_sized_on_columns_matches_the_dataframe_one():
    p = fs.load("msl")
    lo = np.array([v.lower for v in p.variables])
    hi = np.array([v.upper for v in p.variables])
    for x in lo + np.random.default_rng(3).random((4, len(lo))) * (hi - lo):
        flight = fs.apply(p.flight, p.variables, x)
        if p.sizing.fly_jettisons:
            flight = dataclasses.replace(flight, jettison=lg.Jettison(p.sizing))
        res = tfly.fly(flight, history=True, stride=5)
        led = lg.size_flight(res, p.sizing)
        want = [c.value for c in cs.evaluate(res, led, crew=p.crew, curve=p.curve,
                                             user=p.user)]
        e = fs.evaluate_design(x, p)
        assert e.objective == led.payload
        assert [c.value for c in e.constraints] == want
