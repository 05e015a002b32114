"""Closed-form heating relations: Sutton-Graves, Tauber-Sutton, Sutherland, the kernels'
quadrature and interpolation, option validation."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from aeroshell.aero import heating as ht
from aeroshell.aero import heating_kernels as hk


@pytest.mark.parametrize("rho, v, rn", [(3e-4, 5000.0, 2.5), (1e-6, 7500.0, 0.66),
                                        (2e-2, 600.0, 11.0)])
def test_sutton_graves_is_the_closed_form_to_round_off(rho, v, rn):
    exact = 1.9027e-4 * math.sqrt(rho / rn) * v ** 3
    assert ht.sutton_graves_mars(rho, v, rn) == pytest.approx(exact, rel=1e-14)
    assert hk.sutton_graves(rho, v, rn, ht.K_SUTTON_GRAVES_MARS) == pytest.approx(exact,
                                                                                   rel=1e-14)


def test_sutton_graves_scalings():
    q = ht.sutton_graves_mars(1e-3, 4000.0, 1.0)
    assert ht.sutton_graves_mars(4e-3, 4000.0, 1.0) == pytest.approx(2 * q, rel=1e-14)
    assert ht.sutton_graves_mars(1e-3, 8000.0, 1.0) == pytest.approx(8 * q, rel=1e-14)
    assert ht.sutton_graves_mars(1e-3, 4000.0, 4.0) == pytest.approx(q / 2, rel=1e-14)


@pytest.mark.parametrize("name, args", [("density", (-1e-3, 5000.0, 1.0)),
                                        ("velocity", (1e-3, 0.0, 1.0)),
                                        ("nose radius", (1e-3, 5000.0, float("nan")))])
def test_bad_input_names_the_parameter(name, args):
    with pytest.raises(ValueError, match=name):
        ht.sutton_graves_mars(*args)
    with pytest.raises(ValueError, match=name):
        ht.tauber_sutton_mars(*args)


def test_tauber_sutton_table_nodes_and_interpolation():
    rho, rn = 5e-4, 2.5
    scale = 1e4 * 2.35e4 * rn ** 0.526 * rho ** 1.19  # W/m^2 per unit f(V)
    assert ht.tauber_sutton_mars(rho, 7000.0, rn) == pytest.approx(8.1 * scale, rel=1e-12)
    assert ht.tauber_sutton_mars(rho, 6750.0, rn) == pytest.approx(
        (5.1 + (7.1 - 5.1) * 50 / 200) * scale, rel=1e-12)
    assert ht.tauber_sutton_mars(rho, 5900.0, rn) == 0.0
    with pytest.warns(ht.HeatingWarning, match="9000"):
        ht.tauber_sutton_mars(rho, 9500.0, rn)
    vs, fs = ht._tauber_sutton_table()
    assert len(vs) == 17 and np.all(np.diff(vs) > 0) and np.all(np.diff(fs) > 0)


def test_sutherland_co2():
    mu0, t0, s = ht.SUTHERLAND_CO2
    assert hk.sutherland(t0, mu0, t0, s) == pytest.approx(mu0, rel=1e-14)
    # CO2 at 300 K: 1.49e-5 Pa s (White, Viscous Fluid Flow, Table 1-2 data), within 2 %
    assert hk.sutherland(300.0, mu0, t0, s) == pytest.approx(1.49e-5, rel=0.02)


def test_power_law_quadrature_is_exact_for_the_stagnation_growth():
    x = np.linspace(0.0, 2.0, 9)[1:]
    g = x ** 3
    order = np.arange(x.size, dtype=np.int64)
    pred = np.arange(-1, x.size - 1, dtype=np.int64)
    out = hk.accumulate(order, pred, x, g, 3.0)
    np.testing.assert_allclose(out, x ** 4 / 4, rtol=1e-12)


def test_bilinear_is_exact_for_bilinear_functions_and_extrapolates_linearly():
    xs = np.linspace(-3.0, 2.0, 6)
    ys = np.linspace(1.0, 4.0, 4)
    f = lambda x, y: 1.5 + 2 * x - 0.5 * y + 0.25 * x * y  # noqa: E731
    tab = np.ascontiguousarray(f(xs[:, None], ys[None, :]))
    pts = np.array([[-2.7, 1.3], [1.9, 3.99], [-5.0, 0.0], [4.0, 6.0]])
    for x, y in pts:
        assert hk.bilinear(xs, ys, tab, x, y) == pytest.approx(f(x, y), rel=1e-12)


def test_options_are_validated_where_declared():
    with pytest.raises(ValueError, match="regime"):
        ht.HeatingOptions(regime="transitional")
    with pytest.raises(ValueError, match="gamma_eff"):
        ht.HeatingOptions(gamma_eff=0.9)
    with pytest.raises(ValueError, match="nose_radius"):
        ht.HeatingOptions(nose_radius=-1.0)
    assert ht.HeatingOptions(gamma_eff=1.15).gamma == 1.15
    assert ht.HeatingOptions().gamma == 1.29


def test_condition_checks_and_validity_notes():
    opt = ht.HeatingOptions()
    with pytest.raises(ValueError, match="density"):
        ht.check_condition(-1.0, 5000.0, opt)
    with pytest.raises(ValueError, match="velocity"):
        ht.check_condition(1e-3, -1.0, opt)
    with pytest.raises(ValueError, match="velocity"):
        ht.check_condition(1e-3, float("nan"), opt)
    _, _, notes = ht.check_condition(1e-8, 5000.0, opt)
    assert any("rarefied" in n for n in notes)
    _, _, notes = ht.check_condition(1e-3, 800.0, opt)
    assert any("hypersonic" in n for n in notes)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert ht.check_condition(1e-3, 5000.0, opt)[2] == []
