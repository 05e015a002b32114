"""aeroshell.aero.flow: Cp_max, directions, wind axes, shock and expansion relations, validation."""

import math
import warnings

import numpy as np
import pytest
from aeroshell.aero import flow
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq


def _pitot_independent(m: float, g: float) -> float:
    """Normal shock (static ratio, downstream Mach) then isentropic to stagnation."""
    p2 = 1.0 + 2.0 * g / (g + 1.0) * (m * m - 1.0)
    m2sq = (1.0 + 0.5 * (g - 1.0) * m * m) / (g * m * m - 0.5 * (g - 1.0))
    p02 = p2 * (1.0 + 0.5 * (g - 1.0) * m2sq) ** (g / (g - 1.0))
    return (p02 - 1.0) / (0.5 * g * m * m)


def test_cp_max_air_limit_is_textbook_value():
    assert flow.cp_max(np.inf, 1.4) == pytest.approx(1.8394, abs=1e-4)


def test_cp_max_default_gas_documented_value():
    assert flow.Gas().gamma == 1.29
    assert flow.cp_max(np.inf, flow.Gas().gamma) == pytest.approx(1.877, abs=1e-3)


@given(m=st.floats(1.0, 50.0), g=st.floats(1.05, 1.66))
@settings(max_examples=60, deadline=None)
def test_cp_max_matches_normal_shock_plus_isentropic(m, g):
    assert flow.cp_max(m, g) == pytest.approx(_pitot_independent(m, g), rel=1e-10)


@given(g=st.floats(1.05, 1.66))
@settings(max_examples=20, deadline=None)
def test_cp_max_tends_to_limit(g):
    assert flow.cp_max(1e7, g) == pytest.approx(flow.cp_max(np.inf, g), rel=1e-9)


def test_cp_max_at_mach_one_is_isentropic_stagnation():
    g = 1.4
    expected = ((1 + 0.5 * (g - 1)) ** (g / (g - 1)) - 1) / (0.5 * g)
    assert flow.cp_max(1.0, g) == pytest.approx(expected, rel=1e-12)


@given(a=st.floats(-math.pi, math.pi), b=st.floats(-1.5, 1.5))
def test_freestream_direction_convention(a, b):
    v = flow.freestream_direction(a, b)
    assert np.linalg.norm(v) == pytest.approx(1.0)
    assert v[0] == pytest.approx(math.cos(a) * math.cos(b))
    assert v[1] == pytest.approx(-math.sin(b))
    assert v[2] == pytest.approx(math.sin(a) * math.cos(b))


def test_positive_alpha_means_flow_from_below_positive_beta_from_right():
    assert flow.freestream_direction(0.2, 0.0)[2] > 0
    assert flow.freestream_direction(0.0, 0.2)[1] < 0


@given(a=st.floats(-math.pi, math.pi), b=st.floats(-1.5, 1.5))
def test_wind_axes_orthonormal_and_side_is_right(a, b):
    v, s, l = flow.wind_axes(a, b)
    m = np.array([v, s, l])
    np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-12)
    if b == 0.0:
        np.testing.assert_allclose(s, [0, 1, 0], atol=1e-12)


def test_oblique_shock_textbook_case():
    # M = 2, theta = 10 deg, gamma 1.4: beta = 39.31 deg, p2/p1 = 1.7066 (NACA 1135)
    cp, det = flow.oblique_shock_cp(np.radians([10.0]), 2.0, 1.4)
    p_ratio = 1 + cp[0] * 0.7 * 4.0
    assert p_ratio == pytest.approx(1.7066, rel=2e-4)
    assert math.degrees(det) == pytest.approx(22.97, abs=0.02)


def test_oblique_shock_hypersonic_limit_and_continuity():
    d = np.radians(np.linspace(0, 90, 901))
    cp, det = flow.oblique_shock_cp(d, np.inf, 1.4)
    assert cp[0] == pytest.approx(0.0, abs=1e-9)
    assert cp[-1] == pytest.approx(flow.cp_max(np.inf, 1.4), rel=1e-9)
    assert np.all(np.diff(cp) >= -1e-12)  # monotone
    near = flow.oblique_shock_cp(np.array([det - 1e-9, det + 1e-9]), np.inf, 1.4)[0]
    assert abs(near[1] - near[0]) < 2e-3  # continuous at detachment (sqrt behaviour below)


def test_prandtl_meyer_textbook_and_vacuum():
    assert math.degrees(float(flow.prandtl_meyer(np.array(2.0), 1.4))) == pytest.approx(
        26.38, abs=0.01)
    # expansion from M = 2 through 10 deg: nu(M2) = 36.38 deg, solved independently
    g = 1.4
    k = math.sqrt((g + 1) / (g - 1))

    def nu(m):
        return k * math.atan(math.sqrt(m * m - 1) / k) - math.atan(math.sqrt(m * m - 1))

    m2 = brentq(lambda m: nu(m) - nu(2.0) - math.radians(10.0), 1.0, 10.0, xtol=1e-14)
    assert m2 == pytest.approx(2.385, abs=2e-3)
    expected = ((1 + 0.2 * 4.0) / (1 + 0.2 * m2 * m2)) ** 3.5
    cp = flow.prandtl_meyer_cp(np.radians([10.0]), 2.0, 1.4)[0]
    assert 1 + cp * 0.7 * 4.0 == pytest.approx(expected, rel=1e-9)
    vac = flow.prandtl_meyer_cp(np.radians([89.0]), 10.0, 1.4)[0]
    assert vac == pytest.approx(-2 / (1.4 * 100), rel=1e-12)
    assert np.all(flow.prandtl_meyer_cp(np.radians([5.0, 60.0]), np.inf, 1.4) == 0.0)


def test_tangent_wedge_table_endpoints():
    t = flow.tangent_wedge_table(10.0, 1.29)
    assert t[0] == pytest.approx(flow.cp_max(10.0, 1.29), rel=1e-9)
    assert t[-1] == pytest.approx(-2 / (1.29 * 100))
    assert t[t.size // 2] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("bad", [float("nan"), 0.5, -3.0, "fast"])
def test_bad_mach_raises_naming_parameter(bad):
    with pytest.raises(ValueError, match="mach"):
        flow.check_mach(bad)


def test_low_mach_warns_and_hypersonic_does_not():
    with pytest.warns(flow.HypersonicWarning, match="below 5"):
        flow.check_mach(3.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        flow.check_mach(5.0)
        flow.check_mach(np.inf)


@pytest.mark.parametrize("g", [1.0, 0.9, 2.0, float("nan")])
def test_bad_gamma(g):
    with pytest.raises(ValueError, match="gamma"):
        flow.Gas(gamma=g)
    with pytest.raises(ValueError, match="gamma"):
        flow.cp_max(10.0, g)


def test_unknown_model_and_base():
    with pytest.raises(ValueError, match="model must be one of"):
        flow.model_code("vortex-lattice")
    with pytest.raises(ValueError, match="base must be one of"):
        flow.base_cp(10.0, 1.3, "guess")
    assert flow.base_cp(10.0, 1.3, "vacuum") == pytest.approx(-2 / 130)
    assert flow.base_cp(10.0, 1.3, "one-over-m2") == pytest.approx(-0.01)
    assert flow.base_cp(np.inf, 1.3, "vacuum") == 0.0


def test_taylor_maccoll_textbook_cone():
    # M = 2, gamma 1.4, 10 deg cone: shock at 31.2 deg (NACA 1135); detachment at 40.7 deg
    beta, cone, cp = flow.taylor_maccoll(2.0, 1.4)
    assert math.degrees(np.interp(math.radians(10.0), cone, beta)) == pytest.approx(31.2, abs=0.05)
    assert math.degrees(cone[-1]) == pytest.approx(40.7, abs=0.1)
    # hypersonic limit: detachment near 57.8 deg for gamma 1.4
    assert math.degrees(flow.taylor_maccoll(np.inf, 1.4)[1][-1]) == pytest.approx(57.8, abs=0.3)


@pytest.mark.parametrize("mach", [10.0, 20.0, np.inf])
@pytest.mark.parametrize("deg", [5.0, 10.0, 20.0])
def test_tangent_cone_agrees_with_rasmussen_similarity(mach, deg):
    """Rasmussen's hypersonic small-disturbance cone pressure, an independent theory."""
    g = 1.4
    d = math.radians(deg)
    k2 = (1e12 if math.isinf(mach) else mach * mach) * math.sin(d) ** 2
    ras = math.sin(d) ** 2 * (1 + ((g + 1) * k2 + 2) / ((g - 1) * k2 + 2)
                              * math.log((g + 1) / 2 + 1 / k2))
    cp = flow.tangent_cone_cp(np.array([d]), mach, g)[0][0]
    assert cp == pytest.approx(ras, rel=0.03)


def test_tangent_cone_below_wedge_and_continuous_to_cp_max():
    d = np.radians(np.linspace(0.5, 90, 400))
    cone, det = flow.tangent_cone_cp(d, 10.0, 1.29)
    wedge, _ = flow.oblique_shock_cp(d, 10.0, 1.29)
    att = d < det
    assert np.all(cone[att] < wedge[att])  # 3-D relief
    assert cone[-1] == pytest.approx(flow.cp_max(10.0, 1.29), rel=1e-9)
    assert np.all(np.diff(cone) > -1e-9)
