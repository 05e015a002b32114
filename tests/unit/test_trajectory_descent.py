"""The constant-thrust gravity turn: soft landing, the thrust iteration, infeasible cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.trajectory import aerodynamics, atmosphere, descent, heating, planet
from aeroshell.trajectory.planet import G0

ATM = atmosphere.exponential(0.02, 11.1e3, 210.0)
HEAT = heating.sutton_graves(1.0)
AERO = aerodynamics.constant(1.5, 0.0, 15.9)


def _state(pl, h, v, fpa_deg, m):
    return np.array([pl.radius + h, 0.0, 0.1, v, math.radians(fpa_deg), 1.0, m, 0.0])


def test_gravity_turn_lands_softly_on_target():
    """An MSL-sized vehicle at Mach 0.8 (180 m/s) and 3 km, -30 deg: lands at V < 1 m/s
    within 1 m of the target altitude, thrust within T/W 3, propellant = T t / (Isp g0)."""
    pl = planet.MARS
    y0 = _state(pl, 3000.0, 180.0, -30.0, 2400.0)
    gt = descent.GravityTurn()
    r = descent.solve(pl, ATM, AERO, HEAT, y0, 100.0, 2616.0, gt, ground_altitude=0.0)
    assert r.feasible, r.reason
    h_end = r.segment.y[0] - pl.radius
    assert abs(h_end) < 1.0 and r.segment.y[3] < 1.0
    assert r.thrust <= 3.0 * 2616.0 * pl.surface_gravity
    burn = r.segment.t - 100.0
    assert r.propellant == pytest.approx(r.thrust * burn / (350.0 * G0), rel=1e-9)
    # the speed falls monotonically to zero and the path steepens to the vertical
    o = r.segment.out
    assert np.all(np.diff(o[:, 4]) < 0)
    assert math.degrees(o[-1, 5]) < -85.0


def test_thrust_iteration_converges_fast():
    """The miss h(V=0) - h_target is driven below 1 cm in few evaluations, the last secant
    steps shrinking it superlinearly."""
    pl = planet.MARS
    y0 = _state(pl, 4000.0, 200.0, -40.0, 2400.0)
    r = descent.solve(pl, ATM, AERO, HEAT, y0, 0.0, 2616.0, descent.GravityTurn(tol=0.01))
    assert r.feasible
    miss = np.array([abs(f) for _, f in r.iterations])
    assert miss[-1] < 0.01
    assert len(miss) <= 12
    assert miss[-1] < 1e-2 * miss[-3]


def test_vertical_descent_in_vacuum_matches_the_constant_deceleration_thrust():
    """No air, no rotation, vertical from 2 km at 100 m/s, Isp so large the mass is constant:
    the thrust is m (g + V^2 / 2h) to the accuracy of the gravity's change with height."""
    pl = planet.MARS.spherical()
    vac = atmosphere.exponential(1e-250, 11.1e3, 210.0)
    y0 = _state(pl, 2000.0, 100.0, -90.0, 1000.0)
    gt = descent.GravityTurn(isp=1e12, dt=0.02, tol=1e-3)
    r = descent.solve(pl, vac, AERO, HEAT, y0, 0.0, 1000.0, gt)
    g_mid = pl.mu / (pl.radius + 1000.0) ** 2
    assert r.thrust == pytest.approx(1000.0 * (g_mid + 100.0**2 / 4000.0), rel=2e-4)


def test_a_vehicle_that_cannot_stop_within_tw_3_is_reported_not_crashed():
    pl = planet.MARS
    y0 = _state(pl, 800.0, 500.0, -60.0, 30000.0)
    r = descent.solve(pl, ATM, AERO, HEAT, y0, 0.0, 30000.0, descent.GravityTurn())
    assert not r.feasible
    assert "T/W 3" in r.reason and r.segment is None


def test_target_altitude_and_divert_from_the_rocket_equation():
    pl = planet.MARS
    y0 = _state(pl, 5000.0, 400.0, -35.0, 30000.0)
    gt = descent.GravityTurn(target_altitude=50.0, divert_dv=265.0)
    r = descent.solve(pl, ATM, aerodynamics.constant(1.4, 0.0, 78.5), HEAT, y0, 0.0, 36600.0,
                      gt, ground_altitude=-1000.0)
    assert r.feasible, r.reason
    assert r.segment.y[0] - pl.radius == pytest.approx(-950.0, abs=1.0)
    m_end = r.segment.y[6]
    assert r.divert_propellant == pytest.approx(m_end * (1 - math.exp(-265.0 / (350 * G0))),
                                                rel=1e-12)


def test_bad_descent_parameters():
    with pytest.raises(ValueError, match="target_altitude"):
        descent.GravityTurn(target_altitude=-5.0)
    with pytest.raises(ValueError, match="tw_max"):
        descent.GravityTurn(tw_max=0.0)
