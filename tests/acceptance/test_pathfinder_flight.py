"""Acceptance: Mars Pathfinder (1997) flown with the drag coefficient traced back from its
flight through the reconstructed atmosphere, from the planet-relative entry state
(trajectory/data/README.md). Targets: the measured peak deceleration 155.38 m/s^2 at 77.52 s
after entry; the reconstruction at the mortar fire (169.6 s): 1.677 km, 387.7 m/s."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from aeroshell.trajectory import aerodynamics, flight_case, fly, planet
from aeroshell.trajectory.flight_case import pathfinder_entry_latlon


@pytest.fixture(scope="module")
def flown():
    return fly.fly(flight_case.load("pathfinder"))


def test_entry_state_is_the_published_one():
    cfg = flight_case.load("pathfinder")
    lat, lon = pathfinder_entry_latlon()
    assert cfg.entry.lat_deg == pytest.approx(lat, abs=1e-6)
    assert cfg.entry.lon_deg == pytest.approx(lon, abs=1e-6)
    assert cfg.planet.radius + cfg.entry.altitude == pytest.approx(3522.2e3)
    # the relative state is the inertial one of Spencer et al. less the planet's rotation
    r = 3522.2e3
    v, g, psi = planet.inertial_to_relative(cfg.planet, r, math.radians(22.6303), 7264.2,
                                            math.radians(-14.0610), math.radians(253.1479))
    assert v == pytest.approx(cfg.entry.speed, abs=0.01)
    assert math.degrees(g) == pytest.approx(cfg.entry.fpa_deg, abs=1e-4)
    assert math.degrees(psi) == pytest.approx(cfg.entry.heading_deg, abs=1e-4)


def test_peak_deceleration_within_2_percent_and_1_s(flown):
    s = flown.summary
    assert s["peak_deceleration"] == pytest.approx(155.38, rel=0.02)
    assert s["peak_deceleration_time"] == pytest.approx(77.52, abs=1.0)
    # measured: 155.36 m/s^2 at 77.72 s (0.01 %, +0.2 s)
    assert s["peak_deceleration"] == pytest.approx(155.38, rel=0.002)


def test_state_at_mortar_fire(flown):
    m = flown.summary["mortar_fire"]
    assert m["t"] == pytest.approx(169.6, abs=1e-6)
    assert m["altitude"] == pytest.approx(1677.0, abs=300.0)
    assert m["speed"] == pytest.approx(387.7, rel=0.02)
    assert m["mach"] == pytest.approx(1.78, abs=0.05)


def test_history_agrees_with_the_reconstruction_altitudes(flown):
    """Altitude against time along the whole entry: the reconstruction's column 3 against the
    flown one (the two entry states differ by ~60 m in radius; Tacode: 47 m rms)."""
    from aeroshell.trajectory.atmosphere import pathfinder_data

    d = pathfinder_data()
    h = flown.history
    entry = h[h.phase == "entry"]
    t_file = entry.t.to_numpy() + 38.202
    ok = (t_file >= d[0, 0]) & (t_file <= d[-1, 0])
    ref = np.interp(t_file[ok], d[:, 0], d[:, 2] * 1e3)
    err = entry.altitude.to_numpy()[ok] - ref
    assert np.sqrt(np.mean(err**2)) < 150.0
    assert np.abs(err).max() < 300.0


def test_time_step_does_not_move_the_answer():
    """RK4 at 0.4, 0.2 and 0.1 s: the peak and the mortar-fire state move by far less than the
    tolerances (fourth order; see tests/unit/test_trajectory_eom.py for the order)."""
    base = flight_case.load("pathfinder")
    res = [fly.fly(replace(base, dt=dt), history=False).summary for dt in (0.4, 0.2, 0.1)]
    pk = [r["peak_deceleration"] for r in res]
    alt = [r["mortar_fire"]["altitude"] for r in res]
    assert np.ptp(pk) < 0.05
    assert np.ptp(alt) < 1.0


def _newtonian(gamma):
    from aeroshell.geometry import shapes

    # aeroshell's own modified-Newtonian CD on a Pathfinder-shaped mesh (2.65 m, shoulder
    # D/40) at alpha 0 over Mach, on the flight's reference area
    shape = shapes.pathfinder_like(2.65, shoulder=True)
    table = aerodynamics.panel_table(shape, mach=(2.0, 3.0, 5.0, 10.0, 20.0, np.inf),
                                     gamma=gamma, area=5.526, max_edge=0.05)
    return replace(aerodynamics.from_aero_table(table, 0.0), ref_length=1.325)


def test_modified_newtonian_drag_moves_the_peak_little(flown):
    """The same flight with aeroshell's own CD. Measured: with the effective shock-layer
    gamma 1.1 of test_pathfinder_drag.py, 153.47 m/s^2 at 77.74 s (-1.2 %, +0.04 s); with the
    cold-gas default 1.29, 152.11 m/s^2 at 77.91 s (-2.1 %, +0.21 s). Newtonian CD has no
    Knudsen and almost no Mach dependence and is low at the peak-deceleration Mach numbers
    (18-25), so the vehicle flies deeper before the drag builds: the peak comes later, and
    lower because the reconstructed atmosphere's scale height changes with altitude (in an
    exponential atmosphere the Allen-Eggers peak would not depend on CD at all)."""
    cfg = flight_case.load("pathfinder")
    s = flown.summary
    res = {g: fly.fly(replace(cfg, aero=_newtonian(g)), history=False).summary
           for g in (1.1, 1.29)}
    for r in res.values():
        assert abs(r["peak_deceleration"] / s["peak_deceleration"] - 1.0) < 0.025
        assert abs(r["peak_deceleration_time"] - s["peak_deceleration_time"]) < 1.0
    # the lower the drag coefficient, the lower and later the peak
    assert res[1.29]["peak_deceleration"] < res[1.1]["peak_deceleration"] < s["peak_deceleration"]
    assert res[1.29]["peak_deceleration_time"] > res[1.1]["peak_deceleration_time"]


def test_ballistic_helper_flies_the_same_entry():
    """fly_ballistic, the one-call ballistic entry (the AMAT comparison's aeroshell side),
    gives the case's answer."""
    lat, lon = pathfinder_entry_latlon()
    r = fly.fly_ballistic(585.3, 5.526, aerodynamics.pathfinder_flight(), 126.2e3, 7478.63,
                          -13.6499, lat_deg=lat, lon_deg=lon, heading_deg=253.6746,
                          planet=planet.MARS_PATHFINDER_FRAME, nose_radius=0.6625,
                          stop_time=169.6, ref_length=1.325)
    s = fly.fly(flight_case.load("pathfinder"), history=False).summary
    assert r.summary["peak_deceleration"] == pytest.approx(s["peak_deceleration"], rel=1e-9)
    assert r.summary["final"]["t"] == pytest.approx(169.6)
    assert r.summary["final"]["altitude"] == pytest.approx(s["mortar_fire"]["altitude"],
                                                           abs=1e-6)
