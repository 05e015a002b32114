"""The 3-DOF kernel: conservation over an orbit, RK4's order, the rotating oblate planet
against an independent Cartesian integration, events located to their tolerance."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.trajectory import aerodynamics, atmosphere, eom, eom_tables, heating, planet, segment
from aeroshell.trajectory.segment import Event, Thrust

VACUUM = atmosphere.exponential(surface_density=1e-250, scale_height=11.1e3)
HEAT = heating.sutton_graves(1.0)
BANK = (np.array([1.0]), np.zeros(1))


def _orbit_state(pl, rp=3700e3, ra=5000e3, heading_deg=60.0):
    a = 0.5 * (rp + ra)
    vp = math.sqrt(pl.mu * (2 / rp - 1 / a))
    return np.array([rp, 0.3, 0.0, vp, 0.0, math.radians(heading_deg), 1000.0, 0.0]), a


def _invariants(pl, y):
    r, lon, lat, v, g, psi = y[:6]
    energy = 0.5 * v * v - pl.mu / r
    h = r * v * math.cos(g)
    hz = r * v * math.cos(g) * math.sin(psi) * math.cos(lat)
    return energy, h, hz


def _fly_orbit(dt, periods=1.0):
    pl = planet.MARS.spherical()
    y0, a = _orbit_state(pl)
    period = 2 * math.pi * math.sqrt(a**3 / pl.mu)
    aero = aerodynamics.constant(1.0, 0.0, 1.0)
    s = segment.run(pl, VACUUM, aero, Thrust(), *BANK, HEAT, y0, 0.0, periods * period, dt, [],
                    history=False)
    return pl, y0, s


def test_energy_and_angular_momentum_conserved_over_an_orbit():
    """No atmosphere, no rotation, point-mass gravity: an eccentric (3700 x 5000 km),
    30-degree-inclined orbit flown once at dt = 1 s keeps the energy, the angular momentum and
    its polar component to 1e-9 relative, and comes back to its periapsis."""
    pl, y0, s = _fly_orbit(1.0)
    e0, h0, hz0 = _invariants(pl, y0)
    e1, h1, hz1 = _invariants(pl, s.y)
    assert abs(e1 / e0 - 1) < 1e-9
    assert abs(h1 / h0 - 1) < 1e-9
    assert abs(hz1 / hz0 - 1) < 1e-9
    assert s.y[0] == pytest.approx(y0[0], rel=1e-7)
    assert abs(s.y[4]) < 1e-6


def test_rk4_is_fourth_order():
    """Step-size convergence: the state after 0.6 of an orbit at dt = 40, 20, 10 s against a
    dt = 2.5 s run; the error falls by ~16 per halving (order 4). (The energy after a whole
    orbit converges faster, ~h^5, by the symmetry of the orbit.)"""
    ref = _fly_orbit(2.5, 0.6)[2].y
    errs = []
    for dt in (40.0, 20.0, 10.0):
        y = _fly_orbit(dt, 0.6)[2].y
        errs.append(abs(y[0] - ref[0]) + 1000.0 * abs(y[3] - ref[3]))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 3.6) & (orders < 4.4)), orders


def _cartesian_reference(pl, atm, cd, cl, area, mass, bank, y0, t_end):
    """The same flight in planet-fixed Cartesian coordinates (rotating frame: Coriolis and
    centripetal terms, J2 gravity), scipy solve_ivp at rtol 1e-11."""
    from scipy.integrate import solve_ivp

    r, lon, lat, v, g, psi = y0[:6]
    up = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    east = np.array([-math.sin(lon), math.cos(lon), 0.0])
    north = np.cross(up, east)
    vel = v * (math.cos(g) * (math.sin(psi) * east + math.cos(psi) * north) + math.sin(g) * up)
    w = np.array([0.0, 0.0, pl.omega])

    def f(t, s):
        x, u = s[:3], s[3:]
        rr = np.linalg.norm(x)
        z2 = (x[2] / rr) ** 2
        k = 1.5 * pl.j2 * pl.mu * pl.radius**2 / rr**5
        grav = -pl.mu / rr**3 * x - k * x * np.array([1 - 5 * z2, 1 - 5 * z2, 3 - 5 * z2])
        rho = atm.at(rr - pl.radius)["density"][0]
        sp = np.linalg.norm(u)
        q = 0.5 * rho * sp * sp
        vh = u / sp
        upv = x / rr
        eg = upv - np.dot(upv, vh) * vh
        eg /= np.linalg.norm(eg)
        ep = np.cross(vh, eg)
        lift_dir = math.cos(bank) * eg + math.sin(bank) * ep
        acc = grav - q * area / mass * (cd * vh - cl * lift_dir) - 2 * np.cross(w, u) \
            - np.cross(w, np.cross(w, x))
        return np.concatenate([u, acc])

    sol = solve_ivp(f, (0, t_end), np.concatenate([r * up, vel]), rtol=1e-11, atol=1e-6,
                    method="DOP853")
    x, u = sol.y[:3, -1], sol.y[3:, -1]
    return x, np.linalg.norm(u)


def test_rotating_oblate_planet_matches_a_cartesian_integration():
    """Lifting, banked flight for 150 s through an exponential atmosphere over the rotating
    J2 planet: the spherical-coordinate kernel and an independent Cartesian integration in
    the rotating frame agree to metres in position and mm/s in speed."""
    pl = planet.MARS
    atm = atmosphere.exponential(0.02, 11.1e3, 210.0)
    cd, cl, area, mass, bank = 1.5, 0.4, 15.9, 2600.0, math.radians(35.0)
    y0 = np.array([pl.radius + 80e3, math.radians(30.0), math.radians(40.0), 5000.0,
                   math.radians(-8.0), math.radians(20.0), mass, 0.0])
    aero = aerodynamics.constant(cd, cl, area)
    bm, br = np.array([1.0]), np.array([bank])
    s = segment.run(pl, atm, aero, Thrust(), bm, br, HEAT, y0, 0.0, 150.0, 0.05, [],
                    history=False)
    x_ref, v_ref = _cartesian_reference(pl, atm, cd, cl, area, mass, bank, y0, 150.0)
    r, lon, lat = s.y[0], s.y[1], s.y[2]
    x = r * np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon),
                      math.sin(lat)])
    assert np.linalg.norm(x - x_ref) < 5.0
    assert s.y[3] == pytest.approx(v_ref, abs=0.01)
    # and the flight really was shaped by all of it: it turned and decelerated
    assert abs(s.y[5] - y0[5]) > 0.05 and s.y[3] < 0.8 * y0[3]


def test_events_are_located_to_their_tolerance():
    """Altitude, speed and Mach crossings of an exponential-atmosphere ballistic entry:
    the event time is within EVENT_TOL of where the interpolated history crosses, and the
    located state is on the threshold."""
    pl = planet.MARS.spherical()
    atm = atmosphere.exponential(0.02, 11.1e3, 210.0)
    aero = aerodynamics.constant(1.6, 0.0, 5.5)
    y0 = np.array([pl.radius + 120e3, 0.0, 0.0, 6000.0, math.radians(-15.0), 1.0, 600.0, 0.0])
    ev = [Event("alt_40", "altitude", 40e3, -1, False), Event("v_3000", "speed", 3000.0, -1,
                                                             False),
          Event("mach_2", "mach", 2.0, -1, False), Event("alt_10", "altitude", 10e3, -1, True)]
    s = segment.run(pl, atm, aero, Thrust(), *BANK, HEAT, y0, 0.0, 500.0, 0.5, ev)
    assert s.event == "alt_10"
    assert s.y[0] - pl.radius == pytest.approx(10e3, abs=1e-3)
    t40, y40 = s.events["alt_40"]
    assert y40[0] - pl.radius == pytest.approx(40e3, abs=1e-3)
    tv, yv = s.events["v_3000"]
    assert yv[3] == pytest.approx(3000.0, abs=1e-3)
    tm, ym = s.events["mach_2"]
    a = atm.at(ym[0] - pl.radius)["speed_of_sound"][0]
    assert ym[3] / a == pytest.approx(2.0, abs=1e-5)
    # the same run at a 10x smaller step puts the events at the same times
    s2 = segment.run(pl, atm, aero, Thrust(), *BANK, HEAT, y0, 0.0, 500.0, 0.05, ev)
    for name in ("alt_40", "v_3000", "mach_2", "alt_10"):
        t_a = s.events[name][0] if name != "alt_10" else s.t
        t_b = s2.events[name][0] if name != "alt_10" else s2.t
        assert t_a == pytest.approx(t_b, abs=1e-4)


def test_kernel_interpolation_of_the_hypersonic_limit_row():
    """A table ending at mach = inf is approached linearly in 1/Mach."""
    grid = np.array([2.0, 10.0, np.inf])
    vals = np.array([1.4, 1.6, 1.7])
    assert eom_tables.interp1(20.0, grid, vals) == pytest.approx(1.6 + 0.1 * (1 - 10 / 20))
    assert eom_tables.interp1(1e9, grid, vals) == pytest.approx(1.7, abs=1e-7)
    assert eom_tables.interp1(6.0, grid, vals) == pytest.approx(1.5)
    assert eom_tables.interp1(1.0, grid, vals) == 1.4


def test_batch_kernel_gives_the_single_runs_answers():
    """integrate_batch over several entry angles equals one integrate call per trajectory."""
    from aeroshell.trajectory.eom_batch import integrate_batch

    pl = planet.MARS
    atm = atmosphere.exponential(0.02, 11.1e3, 210.0)
    aero = aerodynamics.constant(1.5, 0.3, 15.9)
    th = Thrust()
    p = segment.params(pl, atm, aero, th)
    y0 = np.array([pl.radius + 125e3, 0.0, 0.2, 5500.0, math.radians(-12.0), 1.2, 2600.0, 0.0])
    y0s = np.repeat(y0[None, :], 4, axis=0)
    y0s[:, 4] = np.radians([-10.0, -12.0, -14.0, -16.0])
    ps = np.repeat(p[None, :], 4, axis=0)
    bm = np.array([2.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0])
    banks = np.radians(np.outer([0.0, 30.0, 60.0, 90.0], np.ones(8)))
    kind = np.array([eom.EV_ALT], np.int64)
    val, d, term = np.array([10e3]), np.array([-1], np.int64), np.array([1], np.int64)
    atm_a, atmp = atm.kernel_arrays
    yend, status, which, tf, ev_y, stats = integrate_batch(
        y0s, 0.0, 1000.0, 0.5, ps, atm_a, atmp, aero.mach, aero.cd, aero.ln_kn, aero.cl,
        aero.mach2, aero.cd2, th.srp_ct, th.srp_frac, th.throttle_v, th.throttle, bm, banks,
        HEAT.ln_rho, HEAT.ln_v, HEAT.ln_q, kind, val, d, term)
    for k in range(4):
        s = segment.run(pl, atm, aero, th, bm, banks[k], HEAT, y0s[k], 0.0, 1000.0, 0.5,
                        [Event("alt_10", "altitude", 10e3)], history=False)
        assert np.allclose(yend[k], s.y, rtol=1e-12, atol=1e-9)
        assert np.allclose(stats[k], s.stats, rtol=1e-12)
        assert {eom.ST_TEND: "end", eom.ST_EVENT: "event"}[status[k]] == s.status
        assert tf[k] == pytest.approx(s.t, abs=1e-12)
    assert (status == eom.ST_EVENT).sum() >= 2  # the steeper ones reach 10 km


def test_borrowed_views_see_the_same_data_and_take_no_reference():
    """``eom._borrowed`` (a numba intrinsic: the array without its memory owner) reads the
    caller's data in place and neither takes nor drops a reference, on the numba this runs
    (pyproject pins the versions it is tested on: 0.59.1 and 0.68.1)."""
    import sys

    from numba import njit

    @njit
    def through_borrowed(a, out):
        b = eom._borrowed(a)
        s = 0.0
        for i in range(b.shape[0]):
            s += b[i] * (i + 1)
        c = eom._borrowed(out)
        c[0] = s  # a write through the view lands in the caller's array
        return s

    a = np.linspace(0.5, 3.0, 11)
    out = np.zeros(1)
    expected = float(np.sum(a * np.arange(1, 12)))
    through_borrowed(a, out)
    before = sys.getrefcount(a), sys.getrefcount(out)
    for _ in range(2000):
        s = through_borrowed(a, out)
    assert (sys.getrefcount(a), sys.getrefcount(out)) == before
    assert s == pytest.approx(expected, rel=1e-15) and out[0] == s
