"""A flight's summary never reports the peak tracker's start value as a peak: a peak that no
step of the flight reached (a flight that failed before its first finite sample) is None in
the JSON and "none" in the text, and a failed flight stays a result (feasible false, reason).

Before: ``entry.altitude = 1e300`` gave "integration failed" with ``peak_deceleration: -1.0``
(and ``-1e+300`` in the phase ledger), exit 0."""

from __future__ import annotations

import argparse
import math

import numpy as np
from aeroshell.trajectory import eom, flight_case, fly
from aeroshell.trajectory.segment import Segment

from aeroshell.commands import fly as fly_cmd

START = -1e300  # what aeroshell.trajectory.eom's peak trackers hold before their first sample


def _segment(acc, acc_t, heat, heat_t, q, q_t, t_end=0.0) -> Segment:
    stats = np.empty(eom.NSTATS)
    stats[[eom.S_ACC, eom.S_ACC_T, eom.S_HEAT, eom.S_HEAT_T, eom.S_QDYN, eom.S_QDYN_T]] = (
        acc, acc_t, heat, heat_t, q, q_t)
    y = np.zeros(eom.NY)
    y[6] = 1000.0
    return Segment(out=np.zeros((0, eom.NOUT)), events={}, status="fail", event=None,
                   stats=stats, y=y, t=t_end)


def _summary(*segments):
    cfg = flight_case.load("pathfinder")
    phases = [fly._Phase(f"p{i}", s, 0.0) for i, s in enumerate(segments)]
    return fly._summary(cfg, phases, [], None, False, "integration failed at t = 0.0 s", None,
                        None, 0.0)


def test_a_flight_that_reached_no_peak_reports_none():
    s = _summary(_segment(START, START, 0.0, 0.0, float("nan"), START))
    assert s["peak_deceleration"] is None and s["peak_deceleration_time"] is None
    assert s["peak_deceleration_g"] is None
    assert s["peak_dynamic_pressure"] is None and s["peak_dynamic_pressure_time"] is None
    assert s["peak_heat_rate"] == 0.0  # a real sample (0 W/m^2 at t = 0) stays a number
    assert s["phases"][0]["peak_deceleration"] is None
    assert s["phases"][0]["peak_dynamic_pressure"] is None
    assert s["feasible"] is False and s["reason"].startswith("integration failed")
    text = fly_cmd._format(s, argparse.Namespace())
    assert "-1.00" not in text and "e+300" not in text and "e300" not in text
    assert "peak deceleration  none" in text and "peak dyn. pressure none" in text


def test_the_largest_reached_peak_wins_over_an_unreached_phase():
    s = _summary(_segment(42.0, 10.0, 5e5, 9.0, 3e3, 11.0),
                 _segment(START, START, START, START, START, START, t_end=12.0))
    assert s["peak_deceleration"] == 42.0 and s["peak_deceleration_time"] == 10.0
    assert math.isclose(s["peak_deceleration_g"], 42.0 / fly.G0)
    assert s["peak_heat_rate"] == 5e5 and s["peak_dynamic_pressure"] == 3e3
    assert [p["peak_deceleration"] for p in s["phases"]] == [42.0, None]


def test_a_real_peak_of_zero_or_below_one_is_kept():
    # the old sentinel was -1.0: a peak between -1 and 0 was impossible to tell from none;
    # a real peak of 0 (a vacuum sample) must stay 0, not vanish
    s = _summary(_segment(0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    assert s["peak_deceleration"] == 0.0 and s["peak_dynamic_pressure"] == 0.0
