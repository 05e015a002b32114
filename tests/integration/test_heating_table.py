"""Heating database: nodes equal direct solutions, bilinear ln q off the nodes within the
stated tolerance, the trajectory's flight_grid interface, Parquet round trip."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.aero import heating as ht
from aeroshell.aero import heating_kernels as hk
from aeroshell.aero import heating_table as htab

from aeroshell.commands import _args

ALPHA = -19.3


@pytest.fixture(scope="module")
def cone():
    return _args.resolve_mesh("sphere_cone_10m")[0]


@pytest.fixture(scope="module")
def db(cone):
    return htab.build_database(cone, [ALPHA, -10.0])


def test_default_grid_covers_the_flight_range(db):
    lr, lv, lq = db.flight_grid(ALPHA)
    assert math.exp(lr[0]) <= 1e-7 * 1.0001 and math.exp(lr[-1]) >= 1e-1 * 0.9999
    assert math.exp(lv[0]) <= 500.0 * 1.0001 and math.exp(lv[-1]) >= 7500.0 * 0.9999
    assert lq.shape == (lr.size, lv.size) and lq.flags["C_CONTIGUOUS"]
    assert np.all(np.diff(lr) > 0) and np.all(np.diff(lv) > 0)
    assert np.allclose(np.diff(lr), lr[1] - lr[0]) and np.allclose(np.diff(lv), lv[1] - lv[0])
    assert np.all(np.isfinite(lq))


def test_nodes_are_direct_solutions(db, cone):
    f = db.frame[np.isclose(db.frame["alpha_deg"], ALPHA)]
    for k in (17, 1234, 2900):
        row = f.iloc[k]
        r = ht.surface_heating(cone, row["density"], row["velocity"], math.radians(ALPHA),
                               warn=False)
        assert row["q_peak"] == pytest.approx(r.peak_heat_flux, rel=1e-9)
        assert row["q_stagnation"] == pytest.approx(r.stagnation_heat_flux, rel=1e-12)
        assert row["q_radiative"] == pytest.approx(r.radiative_heat_flux, rel=1e-12)


def test_bilinear_ln_q_is_within_tolerance_off_the_nodes(db, cone):
    rng = np.random.default_rng(7)
    lr = rng.uniform(math.log(1e-6), math.log(1e-1), 30)
    lv = rng.uniform(math.log(1500.0), math.log(7500.0), 30)
    worst = {"peak": 0.0, "stagnation": 0.0}
    for a, b in zip(lr, lv, strict=True):
        r = ht.surface_heating(cone, math.exp(a), math.exp(b), math.radians(ALPHA), warn=False)
        for quantity, direct in (("peak", r.peak_heat_flux),
                                 ("stagnation", r.stagnation_heat_flux)):
            e = abs(math.log(db.evaluate(math.exp(a), math.exp(b), ALPHA, quantity) / direct))
            worst[quantity] = max(worst[quantity], e)
    assert worst["peak"] < htab.INTERPOLATION_TOLERANCE        # measured 0.009
    assert worst["stagnation"] < 1e-12                           # ln q is linear: exact


def test_flight_grid_interpolates_alpha_linearly(db):
    _, _, a = db.flight_grid(-19.3)
    _, _, b = db.flight_grid(-10.0)
    _, _, m = db.flight_grid(-14.65)
    np.testing.assert_allclose(m, 0.5 * (a + b), rtol=1e-12)
    with pytest.raises(ValueError, match="alpha_deg"):
        db.flight_grid(5.0)
    with pytest.raises(ValueError, match="quantity"):
        db.flight_grid(ALPHA, "maximum")


def test_the_trajectory_can_evaluate_it_in_numba(db):
    lr, lv, lq = db.flight_grid(ALPHA, "peak")
    x = np.log(np.array([3e-4, 1e-3]))
    y = np.log(np.array([5000.0, 4000.0]))
    out = np.exp(hk.bilinear_many(lr, lv, lq, x, y))
    np.testing.assert_allclose(out, db.evaluate(np.exp(x), np.exp(y), ALPHA), rtol=1e-12)
    # extrapolation is linear in the logs: a density 10x below the grid
    q_lo = db.evaluate(1e-8, 5000.0, ALPHA, "stagnation")
    assert q_lo == pytest.approx(ht.sutton_graves_mars(1e-8, 5000.0, 2.5), rel=1e-9)


def test_parquet_round_trip_is_exact(db, tmp_path):
    path = db.write(tmp_path / "heat.parquet")
    back = htab.read_database(path)
    assert back.frame.equals(db.frame)
    assert back.meta == db.meta
    # a plain CSV with its sidecar reads back the same numbers; another suffix is refused
    csv = htab.read_database(db.write(tmp_path / "heat.csv"))
    assert csv.meta == db.meta
    assert np.array_equal(csv.frame.to_numpy(float), db.frame.to_numpy(float))
    with pytest.raises(ValueError, match="parquet"):
        db.write(tmp_path / "heat.txt")
    (tmp_path / "junk.parquet").write_bytes(b"not parquet")
    with pytest.raises(ValueError, match="junk.parquet"):
        htab.read_database(tmp_path / "junk.parquet")


def test_bad_grids_are_refused(cone):
    with pytest.raises(ValueError, match="uniform"):
        htab.build_database(cone, [ALPHA], density=[1e-4, 2e-4, 1e-3], velocity=[4e3, 5e3])
    with pytest.raises(ValueError, match="density"):
        htab.build_database(cone, [ALPHA], density=[-1e-4, 1e-3], velocity=[4e3, 5e3])


@pytest.mark.parametrize("regime", ["laminar", "turbulent"])
def test_the_mesh_models_grid_is_the_databases_flight_grid(cone, regime):
    """The ``"mesh"`` heating model's grid, made without the database
    (:func:`htab.flight_grid_of_mesh`: no pandas frame), is the database's
    :meth:`~htab.HeatingDatabase.flight_grid` bit for bit for every quantity (the radiative
    ones above 6 km/s differ from the convective ones, so each is its own sum), at an angle
    and sideslip-free, with the module importing no pandas of its own."""
    import subprocess
    import sys

    opt = ht.HeatingOptions(regime=regime)
    rho, vel = htab.default_grid(d_ln_rho=1.0, d_ln_v=0.2)
    db = htab.build_database(cone, [-11.0], rho, vel, options=opt)
    for quantity in htab.QUANTITIES:
        want = db.flight_grid(-11.0, quantity)
        got = htab.flight_grid_of_mesh(cone, -11.0, quantity, options=opt, density=rho,
                                       velocity=vel)
        for w, g in zip(want, got, strict=True):
            assert g.flags.c_contiguous and w.shape == g.shape
            assert g.tobytes() == w.tobytes(), quantity
    assert not np.array_equal(db.flight_grid(-11.0, "peak")[2],
                              db.flight_grid(-11.0, "peak+radiative")[2])
    with pytest.raises(ValueError, match="quantity"):
        htab.flight_grid_of_mesh(cone, -11.0, "total", options=opt)
    code = "import sys, aeroshell.aero.heating_table; print('pandas' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True).stdout.strip() == "False"
