"""Constraints: the crew g-duration limit, heat rate, skip altitude, T/W, user constraints."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from aeroshell.sizing import constraints as cs

DATA = Path(cs.__file__).parent / "data"
#: The built-in curve and the two other +Ax rows of the same table (NASA-STD-3001 Vol. 2).
CURVES = ["crew_gx_limit.csv", "crew_gx_limit_nondeconditioned.csv",
          "crew_gx_limit_emergency.csv"]


def _file_rows(name):
    return pd.read_csv(DATA / name, comment="#")


def test_builtin_curve_reads_the_file_and_is_monotone():
    d, g = cs.load_limit_curve()
    rows = _file_rows(cs.CREW_LIMIT_FILE)
    assert list(rows.columns) == ["duration_s", "limit_g"]
    np.testing.assert_array_equal(d, rows["duration_s"].to_numpy())
    np.testing.assert_array_equal(g, rows["limit_g"].to_numpy())
    assert np.all(np.diff(d) > 0) and np.all(np.diff(g) <= 0)


def _plateau(g_level, duration):
    """1 g, a step up to ``g_level`` held exactly ``duration`` s, a step back down to 1 g."""
    t = np.array([0.0, 10.0, 10.0, 10.0 + duration, 10.0 + duration, 20.0 + duration])
    return t, np.array([1.0, 1.0, g_level, g_level, 1.0, 1.0])


@pytest.mark.parametrize("name", CURVES)
def test_limit_is_one_at_each_tabulated_pair(name):
    """Allowed duration never grows with g, and a plateau held at a row's g for the row's
    duration scores 1 (5 % longer: over the limit). The last row is the curve's floor:
    below its g nothing is limited, so a plateau at exactly that g is free."""
    curve = cs.load_limit_curve(DATA / name)
    d, g = curve
    levels = np.linspace(0.5 * g[-1], 1.2 * g[0], 500)
    allowed = cs.allowed_duration(levels, curve)
    assert np.all(allowed[1:] <= allowed[:-1])
    for gi, di in zip(g[:-1], d[:-1], strict=True):
        c = cs.crew_deceleration(*_plateau(gi, di), curve)
        assert c.value == pytest.approx(1.0, rel=1e-6) and c.satisfied
        assert not cs.crew_deceleration(*_plateau(gi, 1.05 * di), curve).satisfied
    assert cs.crew_deceleration(*_plateau(g[-1], 1e4), curve).value == 0.0


def test_allowed_duration_log_log():
    curve = (np.array([100.0, 1000.0]), np.array([6.0, 4.0]))
    a = cs.allowed_duration(np.array([7.0, 6.0, 4.0, 3.0]), curve)
    assert a[0] == 0.0 and a[1] == pytest.approx(100.0) and a[2] == pytest.approx(1000.0)
    assert a[3] == np.inf
    # log-log midpoint: g = sqrt(24) at d = sqrt(1e5)
    assert cs.allowed_duration(np.array([24.0**0.5]), curve)[0] == pytest.approx(1e5**0.5)


def test_time_above_a_triangle():
    t = np.array([0.0, 100.0, 200.0])
    g = np.array([0.0, 10.0, 0.0])
    # above 5 g for half of the 200 s triangle
    assert cs.time_above(t, g, np.array([5.0]))[0] == pytest.approx(100.0)
    assert cs.time_above(t, g, np.array([10.0]))[0] == pytest.approx(0.0)


def _time_above_arrays(t, g, levels):
    """The (levels x samples) array form the kernel replaced (the same per-segment fractions)."""
    lv = levels[:, None]
    a, b = g[None, :-1] - lv, g[None, 1:] - lv
    pa, pb = a > 0, b > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(pa, a / (a - b), b / (b - a))
    frac = np.where(pa & pb, 1.0, np.where(pa ^ pb, f, 0.0))
    return np.sum(frac * np.diff(t)[None, :], axis=1)


def test_time_above_is_the_array_form_bit_for_bit_and_the_half_sine():
    rng = np.random.default_rng(7)
    t = np.cumsum(rng.uniform(0.01, 1.0, 700))
    g = np.abs(np.cumsum(rng.normal(0.0, 0.3, 700)))
    levels = np.linspace(0.0, g.max(), 201)
    # bit for bit: the optimiser compares these sums (its optima must not move)
    for n in (2, 7, 8, 9, 128, 129, 700):
        got = cs.time_above(t[:n], g[:n], levels)
        assert np.array_equal(got, _time_above_arrays(t[:n], g[:n], levels)), n
    # plateaus, samples exactly on a level and repeated times (a step's zero duration): the
    # kernel's branch-free selects and its one division for both crossings, bit for bit
    tq = np.repeat(t[:350], 2)
    gq = np.round(np.repeat(g[:350], 2) * 2.0) / 2.0
    lq = np.unique(np.concatenate([np.linspace(0.0, gq.max(), 41), gq[:50]]))
    for n in (2, 3, 16, 129, 700):
        assert np.array_equal(cs.time_above(tq[:n], gq[:n], lq),
                              _time_above_arrays(tq[:n], gq[:n], lq)), n
    # g = A sin(pi t / T) spends T (1 - 2 asin(L / A) / pi) above L; linear between samples:
    # the error falls as the square of the sample spacing
    A, T, L = 8.0, 120.0, np.array([1.0, 4.0, 7.5])
    exact = T * (1.0 - 2.0 * np.arcsin(L / A) / np.pi)
    errs = []
    for n in (101, 201, 401):
        tt = np.linspace(0.0, T, n)
        errs.append(np.max(np.abs(cs.time_above(tt, A * np.sin(np.pi * tt / T), L) - exact)))
    assert errs[-1] < 1e-3 * T
    assert errs[0] / errs[1] > 3.0 and errs[1] / errs[2] > 3.0


def test_time_above_is_numpys_sum_on_every_length_and_any_history():
    """The kernel replays numpy's pairwise sum (blocks of 128 in eight accumulators, halves
    split at multiples of eight) and skips the cells it knows: on every history length up to
    300 and a few past the block sizes, and on the histories it cannot take its short cut on
    (NaN samples, times that go back, repeated times, levels unsorted, repeated or not
    finite), each level's total is the array form's ``np.sum``, bit for bit."""
    rng = np.random.default_rng(11)
    for n in [*range(2, 301), 383, 1000, 1024, 1025, 2049, 4100]:
        t = np.cumsum(rng.uniform(0.05, 0.4, n))
        g = 6.0 * np.sin(np.pi * t / t[-1]) ** 2 + rng.uniform(0.0, 0.3, n)
        lv = np.linspace(0.0, g.max(), 37)
        assert np.array_equal(cs.time_above(t, g, lv), _time_above_arrays(t, g, lv)), n
    t = np.cumsum(rng.uniform(0.05, 0.4, 500))
    g = np.abs(np.cumsum(rng.normal(0.0, 0.4, 500)))
    lv = np.linspace(0.0, g.max(), 60)
    odd = {"a NaN sample": (t, np.where(np.arange(500) == 123, np.nan, g), lv),
           "an infinite sample": (t, np.where(np.arange(500) == 321, np.inf, g), lv),
           "time going back": (np.where(np.arange(500) == 200, t[198], t), g, lv),
           "repeated times": (np.repeat(t[:250], 2), np.repeat(g[:250], 2), lv),
           "levels unsorted and repeated": (t, g, rng.permutation(np.r_[lv, lv[:9]])),
           "levels not finite": (t, g, np.r_[lv[:30], np.inf, -np.inf, np.nan, lv[30:]])}
    for name, (tt, gg, ll) in odd.items():
        with np.errstate(invalid="ignore"):
            want = _time_above_arrays(tt, gg, ll)
        got = cs.time_above(tt, gg, ll)
        assert np.array_equal(got, want, equal_nan=True), name
    # the kernels index the values by the times' samples: other lengths are refused
    for bad in ((t, g[:-1]), (t[:, None], g[:, None])):
        with pytest.raises(ValueError, match="one length"):
            cs.time_above(*bad, lv)
        with pytest.raises(ValueError, match="one length"):
            cs.crew_deceleration(*bad, cs.load_limit_curve())


def _crew_array_form(t, g, curve):
    """The crew limit as numpy's array code computes it (the levels by ``np.unique`` of the
    curve's, a 200-level grid and one below the peak; the time above each by
    :func:`_time_above_arrays`): the numbers the kernel must give bit for bit."""
    gmax = float(np.nanmax(g)) if len(g) else 0.0
    if not np.isfinite(gmax):
        return np.inf
    levels = np.unique(np.concatenate([curve[1], np.linspace(0.0, gmax, 200)[1:],
                                       [gmax * (1.0 - 1.0e-9)]]))
    top = float(np.max(curve[1]))
    levels = levels[(levels < gmax) & (levels <= top)]
    ratio = 0.0
    if levels.size:
        with np.errstate(invalid="ignore"):
            above = (_time_above_arrays(t, g, levels) if len(t) > 1
                     else np.zeros(levels.size))
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = float(np.max(np.where(above > 0, above / cs.allowed_duration(levels, curve),
                                          0.0)))
    return max(ratio, 1.0 + (gmax - top) / top) if gmax > top else ratio


def test_crew_limit_is_its_array_form_bit_for_bit():
    """The crew limit's levels and times above come from one kernel call; its value is the
    array code's, bit for bit (the optimiser compares it), on flight-like pulses, noisy
    walks, plateaus, a peak over the curve's top, a peak below its floor, subnormal peaks
    (one whose grid step underflows: numpy's linspace divides first there), NaN samples and
    one- to three-sample histories."""
    from aeroshell.sizing._crew_kernel import crew_levels

    rng = np.random.default_rng(5)
    curve = cs.load_limit_curve()
    top = float(np.max(curve[1]))
    cases = []
    for n in (1, 2, 3, 9, 140, 600, 1300):
        t = np.cumsum(rng.uniform(0.1, 0.3, n))
        for peak in (0.5, 4.0, 0.9 * top, 1.3 * top):
            cases.append((t, peak * np.sin(np.pi * t / t[-1]) ** 2 + rng.uniform(0, 0.05, n)))
        cases.append((t, np.abs(np.cumsum(rng.normal(0.0, 0.5, n)))))
    cases += [_plateau(g, d) for g, d in zip(curve[1], curve[0], strict=True)]
    tt = np.linspace(0.0, 50.0, 400)
    cases += [(tt, 1e-310 * np.sin(np.pi * tt / 50.0)),  # a subnormal step
              (tt, 2e-322 * np.sin(np.pi * tt / 50.0)),  # a step that underflows
              (tt, np.where(np.arange(400) % 97 == 5, np.nan, 3.0 + np.sin(tt)))]
    for t, g in cases:
        assert cs.crew_deceleration(t, g, curve).value == _crew_array_form(t, g, curve)
        gmax = float(np.nanmax(g))
        want = np.unique(np.concatenate([curve[1], np.linspace(0.0, gmax, 200)[1:],
                                         [gmax * (1.0 - 1.0e-9)]]))
        want = want[(want < gmax) & (want <= top)]
        got = crew_levels(np.ascontiguousarray(curve[1]), gmax, 200)
        assert np.array_equal(got.view(np.int64), want.view(np.int64))


def test_crew_limit_binding_and_satisfied(tmp_path):
    curve = (np.array([100.0, 1000.0]), np.array([6.0, 4.0]))
    t = np.linspace(0, 400, 4001)
    ok = np.where((t > 100) & (t < 180), 5.0, 1.0)  # 80 s at 5 g: allowed ~316 s
    c = cs.crew_deceleration(t, ok, curve)
    assert c.satisfied and c.value == pytest.approx(80.0 / cs.allowed_duration(
        np.array([4.9999]), curve)[0], rel=0.02)
    bad = np.where((t > 100) & (t < 250), 6.0, 1.0)  # 150 s at 6 g: only 100 allowed
    c = cs.crew_deceleration(t, bad, curve)
    assert not c.satisfied and c.value == pytest.approx(1.5, rel=0.02)
    spike = np.where((t > 100) & (t < 101), 6.5, 1.0)  # above the curve's top: nothing allowed
    assert not cs.crew_deceleration(t, spike, curve).satisfied
    f = tmp_path / "mine.csv"
    f.write_text("# my curve\nduration_s,limit_g\n10,8\n")
    assert cs.load_limit_curve(f)[1][0] == 8.0
    f.write_text("duration_s,limit_g\n10,4\n100,8\n")
    with pytest.raises(ValueError, match="not increase"):
        cs.load_limit_curve(f)
    with pytest.raises(ValueError, match="does not exist"):
        cs.load_limit_curve(tmp_path / "none.csv")


def test_heat_rate_skip_tw_and_user():
    h = pd.DataFrame({"t": [0, 1, 2, 3, 4], "altitude": [125e3, 60e3, 40e3, 160e3, 100e3],
                      "heat_rate": [0, 1.3e7, 1e6, 0, 0], "deceleration_g": [0, 1, 2, 1, 0],
                      "mach": [30, 20, 10, 5, 2]})
    r = SimpleNamespace(history=h, summary={"feasible": False, "reason": "skipped out"})
    out = {c.name.split(" ")[0]: c for c in cs.evaluate(r, crew=False, user=[
        {"name": "final_mach", "column": "mach", "statistic": "final", "limit": 3.0}])}
    assert out["peak_heat_rate"].value == pytest.approx(1300.0)
    assert out["peak_heat_rate"].margin == pytest.approx(-100.0)
    assert out["skip_altitude"].value == pytest.approx(160e3)
    assert not out["terminal_descent"].satisfied
    assert out["final_mach"].satisfied and out["final_mach"].margin == pytest.approx(1.0)
    assert cs.binding(list(out.values())).name.startswith("terminal_descent")
    assert cs.thrust_to_weight(3.5).violation == pytest.approx(0.5 / 3.0)
    with pytest.raises(ValueError, match="column"):
        cs.user_constraint(h, {"name": "x", "column": "nope", "limit": 1})


def test_thrust_to_weight_uses_the_cases_limit():
    """The ledger's T/W is held to the case's own limit (3 by default; the paper's IV.B
    excursion to 6 must be allowed T/W 5 and refused T/W 7)."""
    from aeroshell.sizing import ledger as lg

    t = np.linspace(0.0, 10.0, 11)
    h = pd.DataFrame({"t": t, "deceleration_g": 0.0, "heat_rate": 0.0, "altitude": 1e4})
    res = SimpleNamespace(history=h, summary={"feasible": True})

    def tw(value, limit):
        led = SimpleNamespace(inputs={"thrust_to_weight_mars": value},
                              config=lg.SizingConfig(entry_mass=1e4,
                                                     thrust_to_weight_limit=limit))
        (c,) = [c for c in cs.evaluate(res, led, crew=False) if c.name == "thrust_to_weight"]
        return c.satisfied

    assert tw(2.9, 3.0) and not tw(3.1, 3.0)
    assert tw(5.0, 6.0) and not tw(7.0, 6.0)


def test_retropropulsion_accepts_the_papers_tw_6_excursion():
    from aeroshell.trajectory import decelerators as dc

    assert dc.Retropropulsion(tw=6.0).tw == 6.0
    with pytest.raises(ValueError, match="srp tw"):
        dc.Retropropulsion(tw=11.0)


def test_a_peak_above_the_curve_is_infeasible_but_finite_and_graded():
    """Above the curve's highest g nothing is allowed: infeasible, with a value that grows with
    the peak, so the GA can descend towards the curve rather than see one flat infinity."""
    curve = cs.load_limit_curve()
    top = float(np.max(curve[1]))
    values = [cs.crew_deceleration(*_plateau(g, 0.2), curve).value
              for g in (1.1 * top, 1.5 * top, 3.0 * top)]
    assert all(np.isfinite(values)) and all(v > 1.0 for v in values)
    assert values[0] < values[1] < values[2]
    assert values[1] == pytest.approx(1.5, rel=1e-6)
    assert cs.crew_deceleration(*_plateau(0.99 * top, 0.2), curve).satisfied
