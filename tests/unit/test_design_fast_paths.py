"""The optimiser's fast paths give what the validated constructors give, bit for bit.

An evaluation applies a design with ``BankProfile.with_bank_deg``,
``Retropropulsion.with_throttle`` and ``FlightConfig.with_design`` instead of
``dataclasses.replace`` (which re-checks and re-sorts what the design does not change), and the
flight reuses what depends only on the case (the descent's prepared segments, the unlifted and
deployed aerodynamics, the entry events) through identity caches. Each must equal the slow
path, reject what it rejects, and never serve one case's objects to another."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import ledger as lg
from aeroshell.trajectory import fly, reuse
from aeroshell.trajectory.decelerators import Retropropulsion

RNG = np.random.default_rng(7)


def _same(a, b):
    assert a == b
    assert [type(v) for v in a] == [type(v) for v in b]


def test_bank_with_bank_deg_is_replace():
    bank = fly.BankProfile(mach=(2.0, 30.0, 4.0, 25.0, 6.0, 20.0, 10.0, 15.0))  # unsorted
    for _ in range(20):
        b = tuple(RNG.uniform(-180, 180, 8))
        fast, slow = bank.with_bank_deg(b), dataclasses.replace(bank, bank_deg=b)
        _same(fast.mach, slow.mach)
        _same(fast.bank_deg, slow.bank_deg)
    for bad in [(0.0,) * 7 + (181.0,), (0.0,) * 7, (np.nan,) * 8]:
        _same_refusal(lambda b: bank.with_bank_deg(b),
                      lambda b: dataclasses.replace(bank, bank_deg=b), bad)


def _same_refusal(fast, slow, bad) -> None:
    """The fast path refuses ``bad`` with the replace path's own ValueError message."""
    with pytest.raises(ValueError) as s_err:
        slow(bad)
    with pytest.raises(ValueError) as f_err:
        fast(bad)
    assert str(f_err.value) == str(s_err.value)


def test_retropropulsion_with_throttle_is_replace():
    srp = Retropropulsion(tw=4.5, isp=330.0)
    th = tuple(RNG.uniform(0, 1, 10))
    fast, slow = srp.with_throttle(th), dataclasses.replace(srp, throttle=th)
    assert fast == slow
    _same(fast.throttle, slow.throttle)
    _same(fast.velocities, slow.velocities)
    for bad in [(0.5,) * 9 + (1.5,), (0.5,) * 9]:
        _same_refusal(srp.with_throttle, lambda b: dataclasses.replace(srp, throttle=b), bad)


def test_flight_with_design_is_replace():
    p = fs.load("msl")
    f = p.flight
    bank = f.bank.with_bank_deg(tuple(RNG.uniform(-90, 90, 8)))
    jet = lg.Jettison(p.sizing)
    fast = f.with_design(bank=bank, jettison=jet)
    slow = dataclasses.replace(f, bank=bank, jettison=jet)
    assert fast == slow and fast.__dict__.keys() == slow.__dict__.keys()
    for k in fast.__dict__:  # the same objects (a float the same value and type)
        a, b = getattr(fast, k), getattr(slow, k)
        assert a is b or (type(a) is type(b) is float and a == b), k
    with pytest.raises(ValueError, match="jettison must be None or a callable"):
        f.with_design(jettison=3.0)
    # another field, or a decelerator of another kind: the full checks of replace
    with pytest.raises(ValueError, match="mass must be > 0"):
        f.with_design(mass=-1.0)
    with pytest.raises(ValueError, match="decelerator must be None"):
        f.with_design(decelerator="chute")


def _digest(res):
    return (res.summary, {k: res.history[k].tolist() for k in res.history.columns})


@pytest.mark.parametrize("case", ["msl", "human"])
def test_case_caches_give_the_flight_of_empty_caches(case):
    """Two cases flown in turn through the identity caches equal each flown with the caches
    emptied first (nothing of one case is served to the other)."""
    other = "human" if case == "msl" else "msl"
    flights = {}
    for name in (case, other):
        p = fs.load(name)
        x = fs.centre(p)
        flights[name] = fs.apply(p.flight, p.variables, x, jettison=lg.Jettison(p.sizing))
    cached = {n: _digest(fly.fly(f, history="columns", stride=5)) for n, f in flights.items()}
    again = _digest(fly.fly(flights[case], history="columns", stride=5))
    for n, f in flights.items():
        reuse.clear()
        assert _digest(fly.fly(f, history="columns", stride=5)) == cached[n]
    assert again == cached[case]
    assert cached[case] != cached[other]


def test_descent_search_flight_is_run_prepared():
    """The descent's search flights (:func:`segment.end_state`, buffers made once) end where
    :func:`segment.run_prepared` ends, bit for bit, over thrusts that stop the vehicle and
    thrusts too small to (no event: the time limit), flown in one interleaved order so that
    a buffer left over from one flight would show in the next; a segment with a history is
    refused (its buffers would be the caller's)."""
    from aeroshell.trajectory import descent, eom, segment
    from aeroshell.trajectory.planet import MARS

    p = fs.load("msl")
    cfg = p.flight
    gt = dataclasses.replace(cfg.descent, dt=0.2)
    ctx = descent._Ctx(cfg.planet, cfg.atmosphere, cfg.aero, cfg.heating, np.ones(1),
                       np.zeros(1), 5, False)
    prep = descent._prepare(ctx, gt, descent.SEARCH_DT, 0.0)
    y0 = np.zeros(eom.NY)
    y0[0], y0[3], y0[4], y0[6] = MARS.radius + 3000.0, 90.0, -0.6, 1500.0
    fly_end = segment.end_state(prep)
    events = set()
    for thrust in RNG.permutation(np.linspace(0.0, 4.0e4, 17)):
        slow = segment.run_prepared(prep, y0, 5.0, 5.0 + 120.0, float(thrust))
        event, y_end = fly_end(y0, 5.0, 5.0 + 120.0, float(thrust))
        assert event == slow.event
        assert y_end.tobytes() == slow.y.tobytes()
        events.add(event)
    assert events == {"speed_zero", None}  # both endings were flown
    with pytest.raises(ValueError, match="without history"):
        segment.end_state(descent._prepare(ctx, gt, descent.SEARCH_DT, 0.0, history=True))
