"""Planet constants and frames, atmospheres, heating grids: analytic checks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.trajectory import atmosphere, heating, planet


def test_mars_constants_and_surface_gravity():
    m = planet.MARS
    assert m.mu == pytest.approx(4.2828375e13, rel=1e-7)
    assert m.radius == 3396.19e3
    assert m.omega == pytest.approx(2 * math.pi / 88642.663, rel=1e-6)  # sidereal day
    # J2 R^2 is the same whichever reference radius carries it
    f = planet.MARS_PATHFINDER_FRAME
    assert m.j2 * m.radius**2 == pytest.approx(f.j2 * f.radius**2, rel=1e-12)
    assert m.surface_gravity == pytest.approx(3.713, abs=1e-3)
    s = m.spherical()
    assert s.omega == 0.0 and s.j2 == 0.0 and s.mu == m.mu


def test_j2_gravity_pulls_towards_the_equator_and_is_stronger_over_it():
    """Potential mu/r (1 - J2 (R/r)^2 P2(sin lat)): at one radius the radial pull is
    mu/r^2 (1 + 3/2 J2) over the equator and mu/r^2 (1 - 3 J2) over the poles."""
    m = planet.MARS
    r = m.radius
    gr0, gn0 = m.gravity(r, 0.0)
    gr90, _ = m.gravity(r, math.pi / 2)
    assert gn0 == 0.0
    _, gn45 = m.gravity(r, math.radians(45))
    assert gn45 < 0.0  # northern hemisphere: pulled south, towards the bulge
    assert gn45 == pytest.approx(-1.5 * m.mu * m.j2 / r**2, rel=1e-12)
    assert -gr0 == pytest.approx(m.mu / r**2 * (1 + 1.5 * m.j2), rel=1e-12)
    assert -gr90 == pytest.approx(m.mu / r**2 * (1 - 3 * m.j2), rel=1e-12)


def test_inertial_relative_round_trip_and_the_pathfinder_numbers():
    p = planet.MARS_PATHFINDER_FRAME
    lat = math.radians(22.6303)
    v, g, psi = planet.inertial_to_relative(p, 3522.2e3, lat, 7264.2, math.radians(-14.0610),
                                            math.radians(253.1479))
    # trajectory/data/README.md: 7478.63 m/s at -13.6499 deg relative to the planet
    assert v == pytest.approx(7478.63, abs=0.01)
    assert math.degrees(g) == pytest.approx(-13.6499, abs=1e-4)
    back = planet.relative_to_inertial(p, 3522.2e3, lat, v, g, psi)
    assert back[0] == pytest.approx(7264.2, abs=1e-8)
    assert math.degrees(back[2]) == pytest.approx(253.1479, abs=1e-10)
    # eastward flight over the equator: exactly omega r slower relative to the ground
    v, g, psi = planet.inertial_to_relative(p, 3500e3, 0.0, 4000.0, 0.0, math.pi / 2)
    assert v == pytest.approx(4000.0 - p.omega * 3500e3, rel=1e-12)


def test_pathfinder_atmosphere_reproduces_its_table():
    a = atmosphere.pathfinder()
    d = atmosphere.pathfinder_data()
    h = d[:, 2] * 1e3
    got = a.at(h)
    assert np.allclose(got["density"], d[:, 5], rtol=2e-3)
    assert np.allclose(got["pressure"], d[:, 8], rtol=2e-3)
    assert np.allclose(got["temperature"], d[:, 9], atol=0.3)
    # between points: monotone cubic, no overshoot beyond the neighbours (ln rho)
    mid = 0.5 * (h[1:] + h[:-1])
    rho = a.at(mid)["density"]
    lo = np.minimum(d[1:, 5], d[:-1, 5]) * (1 - 2e-3)
    hi = np.maximum(d[1:, 5], d[:-1, 5]) * (1 + 2e-3)
    assert np.all((rho >= lo) & (rho <= hi))


def test_extension_beyond_the_table_is_exponential_and_continuous():
    a = atmosphere.pathfinder()
    atm, atmp = a.kernel_arrays
    top = a.altitude[-1]
    bot = a.altitude[0]
    for edge, s_rho in ((top, atmp[3]), (bot, atmp[5])):
        inside = a.at(edge)["density"][0]
        eps = a.at(edge + 1e-3 * np.sign(edge - 50e3))["density"][0]
        assert eps == pytest.approx(inside, rel=1e-6)
        x = 10e3 * np.sign(edge - 50e3)
        far = a.at(edge + x)["density"][0]
        assert math.log(far / inside) == pytest.approx(s_rho * x, rel=1e-9)
        assert -1 / s_rho == pytest.approx(8e3, rel=0.5)  # scale height a few km
    assert a.at(top + 50e3)["temperature"][0] == pytest.approx(a.temperature[-1])


def test_exponential_model_is_exact_and_speed_of_sound():
    e = atmosphere.exponential(0.02, 11.1e3, 210.0)
    h = np.array([-5e3, 0.0, 33.3e3, 150e3, 300e3])
    got = e.at(h)
    assert np.allclose(got["density"], 0.02 * np.exp(-h / 11.1e3), rtol=1e-10)
    rs = atmosphere.R_UNIVERSAL / atmosphere.MARS_MOLAR_MASS
    assert np.allclose(got["pressure"], got["density"] * rs * 210.0, rtol=1e-10)
    assert np.allclose(got["speed_of_sound"], math.sqrt(1.335 * rs * 210.0))


def test_user_table_from_csv_and_its_validation(tmp_path):
    f = tmp_path / "atm.csv"
    f.write_text("# test\naltitude,density,temperature\n0,0.02,210\n10000,0.008,200\n"
                 "20000,0.003,190\n")
    a = atmosphere.read_csv(f)
    assert a.at(10000.0)["density"][0] == pytest.approx(0.008)
    rs = atmosphere.R_UNIVERSAL / atmosphere.MARS_MOLAR_MASS
    assert a.at(0.0)["pressure"][0] == pytest.approx(0.02 * rs * 210, rel=1e-9)
    # a table given from the top down is accepted (strictly monotonic)
    g = tmp_path / "down.csv"
    g.write_text("altitude,density,pressure\n20000,0.003,100\n0,0.02,600\n")
    assert atmosphere.read_csv(g).altitude[0] == 0.0
    bad = tmp_path / "bad.csv"
    bad.write_text("altitude,density,temperature\n0,0.02,210\n10000,0.008,200\n5000,0.01,205\n")
    with pytest.raises(ValueError, match="strictly monotonic"):
        atmosphere.read_csv(bad)
    with pytest.raises(ValueError, match="temperature .* or pressure"):
        atmosphere.from_table([0, 1], [1, 2])
    with pytest.raises(ValueError, match="density must be > 0"):
        atmosphere.from_table([0, 1], [1, -2], temperature=[200, 200])


def test_sutton_graves_grid_is_exact_everywhere():
    g = heating.sutton_graves(0.6625)
    rho = np.array([1e-13, 1e-6, 3e-4, 0.02, 5.0])
    v = np.array([50.0, 800.0, 3000.0, 7500.0, 15000.0])
    exact = heating.K_MARS * np.sqrt(rho / 0.6625) * v**3
    assert np.allclose(g.rate(rho, v), exact, rtol=1e-12)
    assert g.rate([1e-15], [7000.0])[0] == 0.0  # below RHO_MIN


def test_heating_grid_from_a_database_by_duck_typing():
    class FakeDatabase:
        def flight_grid(self, alpha_deg, quantity="peak"):
            r = np.log([1e-5, 1e-3, 1e-1])
            v = np.log([1e3, 3e3, 7e3])
            q = 1.0 * r[:, None] * 0.5 + 3.0 * v[None, :] - 9.0 + alpha_deg * 0
            return r, v, q

    g = heating.from_database(FakeDatabase(), -16.0)
    assert "FakeDatabase" in g.label and g.ln_q.shape == (3, 3)
    # bilinear with linear extrapolation: exact for a plane in (ln rho, ln V)
    assert g.rate([1e-7], [9e3])[0] == pytest.approx(math.exp(0.5 * math.log(1e-7)
                                                             + 3 * math.log(9e3) - 9.0))
    with pytest.raises(ValueError, match="flight_grid"):
        heating.from_database(object(), 0.0)
    with pytest.raises(ValueError, match="shape"):
        heating.HeatingGrid(np.log([1e-5, 1e-3]), np.log([1e3, 2e3]), np.zeros((3, 2)))


def test_pchip_is_scipys_to_the_bit():
    """The kernel's atmosphere grid comes from aeroshell's own PCHIP (no scipy.interpolate
    import when a case is flown): values and derivatives equal scipy's PchipInterpolator
    exactly, on the Pathfinder table and on random tables with flat runs and sign changes."""
    from scipy.interpolate import PchipInterpolator

    pf = atmosphere.pathfinder()
    tables = [(pf.altitude, np.log(pf.density)), (pf.altitude, pf.temperature)]
    rng = np.random.default_rng(7)
    for _ in range(40):
        x = np.unique(rng.random(int(rng.integers(2, 50))) * 1e5)
        y = rng.normal(size=x.size)
        y[rng.random(y.size) < 0.25] = 0.0
        tables.append((x, np.repeat(y[::2], 2)[: x.size] if x.size > 3 else y))
    for x, y in tables:
        xi = np.concatenate([x, np.linspace(x[0], x[-1], 997)])
        v, d = atmosphere.pchip(x, y, xi)
        f = PchipInterpolator(x, y)
        assert np.array_equal(v, f(xi)) and np.array_equal(d, f(xi, 1))


def test_an_atmosphere_pickles_as_its_columns_and_rebuilds_its_grid_to_the_bit():
    """A worker receives the columns, not the kernel's 25 m grid, and rebuilds the same grid:
    a flight there is the flight here (the table, a reused-column copy, a shifted and an
    exponential one)."""
    import pickle

    base = atmosphere.pathfinder("areoid")
    for atm in (base, base.with_density(base.density * 1.1, "denser"),
                base.shifted(250.0), atmosphere.exponential()):
        data = pickle.dumps(atm)
        grid = atm.kernel_arrays[0]
        assert len(data) < grid.nbytes / 4  # the grid does not travel
        back = pickle.loads(data)
        assert back.name == atm.name and (back.gamma, back.molar_mass) == (atm.gamma,
                                                                             atm.molar_mass)
        for got, want in zip(back.kernel_arrays, atm.kernel_arrays, strict=True):
            assert got.dtype == want.dtype and got.shape == want.shape
            assert np.array_equal(got.view(np.int64), want.view(np.int64))
        for col in ("altitude", "density", "pressure", "temperature"):
            assert np.array_equal(getattr(back, col), getattr(atm, col))
