"""Monte Carlo dispersions: seeded draws, the atmosphere's +- columns, the distributions."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from aeroshell.studies import dispersions as dp
from aeroshell.trajectory import atmosphere as am


def test_draws_are_the_case_seed_and_have_the_stated_sigmas():
    a = dp.draw(np.random.default_rng(7), dp.SIGMAS)
    assert a == dp.draw(np.random.default_rng(7), dp.SIGMAS)
    many = [dp.draw(np.random.default_rng(s), dp.SIGMAS) for s in range(4000)]
    fpa = np.array([d["d_fpa_deg"] for d in many])
    assert fpa.std() == pytest.approx(0.14 / 3, rel=0.05)  # 3 sigma = the paper's 0.14 deg
    assert abs(fpa.mean()) < 0.003
    k = np.array([d["atmosphere_k"] for d in many])
    assert k.min() >= -3 and k.max() <= 3 and k.std() == pytest.approx(1.0, rel=0.05)
    m = np.array([d["mass_factor"] for d in many])
    assert m.std() == pytest.approx(0.01, rel=0.05)


def test_the_atmosphere_moves_by_its_reconstruction_columns():
    d = am.pathfinder_data()
    d = d[np.argsort(d[:, 2])]  # the atmosphere holds its table by increasing altitude
    rho, plus, minus = d[:, 5], d[:, 6], d[:, 7]
    np.testing.assert_allclose(dp.atmosphere(0.0).density, rho)
    np.testing.assert_allclose(dp.atmosphere(1.0).density, rho + plus)
    np.testing.assert_allclose(dp.atmosphere(-2.0).density, np.maximum(rho + 2 * minus,
                                                                         0.05 * rho))
    assert np.all(minus <= 0) and np.all(plus >= 0)
    assert np.all(dp.atmosphere(-3.0).density > 0)


def test_summary_percentiles_and_violation_probabilities():
    rng = np.random.default_rng(1)
    n = 2000
    f = pd.DataFrame({"status": "ok", "payload": rng.normal(10e3, 100.0, n),
                      "margin_heat": rng.normal(1.0, 1.0, n), "feasible": True})
    f.loc[:9, "status"] = "failed"  # failed samples are left out
    s = dp.summary(f)
    assert s["n"] == n - 10
    assert s["payload"]["p50"] == pytest.approx(10e3, abs=10)
    assert s["payload"]["p95"] - s["payload"]["p5"] == pytest.approx(2 * 1.645 * 100, rel=0.1)
    # P(N(1, 1) < 0) = 0.1587
    assert s["margin_heat"]["p_violation"] == pytest.approx(0.1587, abs=0.025)
    assert s["p_infeasible"] == 0.0
    png = dp.png(f)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
