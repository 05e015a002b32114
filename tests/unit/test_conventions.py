"""The README's conventions, checked once: body frame, α/β signs, force and moment signs,
reference values. If one of these fails, the README or the code is wrong."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.aero import flow, panel
from aeroshell.geometry import shapes


@pytest.fixture(scope="module")
def blunt():
    return shapes.pathfinder_like(10.0).build(max_edge=0.4)


def test_body_frame_is_right_handed_nose_at_origin_x_aft(blunt):
    x, z = np.array([1.0, 0, 0]), np.array([0, 0, 1.0])
    y = np.cross(z, x)
    assert np.allclose(y, [0, 1, 0])  # y = z × x
    assert np.allclose(np.cross(x, y), z)  # right-handed
    lo, hi = blunt.bounds
    assert lo[0] == pytest.approx(0.0, abs=1e-12) and hi[0] > 0  # nose at x = 0, body aft
    nose = blunt.vertices[np.argmin(blunt.vertices[:, 0])]
    assert np.allclose(nose[1:], 0.0, atol=1e-12)  # on the axis


def test_freestream_direction_signs():
    a = math.radians(10.0)
    v = flow.freestream_direction(a, 0.0)
    assert v[0] > 0 and v[2] > 0  # α > 0: the air moves aft and up (comes from below)
    v = flow.freestream_direction(0.0, a)
    assert v[1] < 0  # β > 0: the air comes from the right (+y)
    v = flow.freestream_direction(0.3, -0.2)
    expected = [math.cos(0.3) * math.cos(-0.2), -math.sin(-0.2), math.sin(0.3) * math.cos(-0.2)]
    assert np.allclose(v, expected) and np.linalg.norm(v) == pytest.approx(1.0)


def test_wind_and_body_coefficients_relation(blunt):
    for a_deg in (-25.0, -19.3, 7.0):
        a = math.radians(a_deg)
        c = panel.coefficients(blunt, a)
        assert c["CL"] == pytest.approx(c["CN"] * math.cos(a) - c["CA"] * math.sin(a), abs=1e-12)
        assert c["CD"] == pytest.approx(c["CA"] * math.cos(a) + c["CN"] * math.sin(a), abs=1e-12)
        assert c["LD"] == pytest.approx(c["CL"] / c["CD"])
        assert c["CA"] > 0  # axial force points aft


def test_blunt_body_lift_positive_at_negative_alpha(blunt):
    up = panel.coefficients(blunt, math.radians(-19.3))
    down = panel.coefficients(blunt, math.radians(19.3))
    assert up["CL"] > 0 and down["CL"] < 0
    assert up["CL"] == pytest.approx(-down["CL"], rel=1e-9)
    assert down["CN"] > 0  # flow from below pushes the windward (lower) cone up


def test_moment_signs_for_a_cg_ahead_of_the_centre_of_pressure(blunt):
    """CG on the axis 2 m aft of the nose, ahead of the Newtonian centre of pressure:
    statically stable in pitch (Cm_α < 0) and yaw (Cn_β > 0)."""
    ref = panel.reference_of(blunt).with_moment_point((2.0, 0.0, 0.0))
    d = math.radians(5.0)
    assert panel.coefficients(blunt, d, reference=ref)["Cm"] < 0  # nose pushed down
    assert panel.coefficients(blunt, -d, reference=ref)["Cm"] > 0  # nose pushed up
    side = panel.coefficients(blunt, 0.0, d, reference=ref)
    assert side["CY"] < 0  # wind from the right pushes the body left
    assert side["Cn"] > 0  # and turns the nose into the wind (right)


def test_roll_sign_with_the_cg_below_the_axis(blunt):
    """Wind from the right acting above a low CG rolls the right side up: Cl < 0."""
    ref = panel.reference_of(blunt).with_moment_point((2.0, 0.0, -0.5))
    c = panel.coefficients(blunt, 0.0, math.radians(5.0), reference=ref)
    assert c["Cl"] < 0


def test_reference_values_of_the_shapes():
    assert shapes.pathfinder_like(10).reference_area == pytest.approx(math.pi * 25)
    assert shapes.pathfinder_like(10).reference_length == 10.0
    e = shapes.Ellipsled(length=30, width=10, height=8)
    assert e.reference_area == pytest.approx(math.pi * 5 * 4)
    assert e.reference_length == pytest.approx(2 * math.sqrt(5 * 4))
    v = shapes.IADVehicle(iad_diameter=30.0)
    assert v.reference_area == pytest.approx(math.pi * 15**2) and v.reference_length == 30.0
    m = shapes.pathfinder_like(10).build(max_edge=1.0)
    assert panel.reference_of(m) == panel.Reference(math.pi * 25, 10.0, (0.0, 0.0, 0.0))


# ---------------------------------------------------------------- flight conventions (README)
def _flight(bank_deg: float, heading_deg: float = 0.0, fpa_deg: float = -12.0):
    from aeroshell.trajectory import aerodynamics, atmosphere, fly, planet

    mars = planet.MARS.spherical()
    return fly.fly(fly.FlightConfig(
        name="conventions", mass=3000.0, planet=mars, atmosphere=atmosphere.exponential(),
        aero=aerodynamics.lift_to_drag(1.6, 0.3, 15.9),
        entry=fly.EntryState(100e3, 0.0, 0.0, 5000.0, fpa_deg, heading_deg, "relative"),
        bank=fly.BankProfile(bank_deg=(bank_deg,) * 8), stop_time=120.0))


def test_bank_zero_is_lift_up_and_positive_bank_turns_right():
    """Bank 0: the lift is up (the flight-path angle rises above the ballistic one) and the
    heading holds; bank +90: the lift points to the vehicle's right, so the heading (clockwise
    from north) grows; bank -90 turns left by the same amount."""
    up, right, left = (_flight(b).history for b in (0.0, 90.0, -90.0))
    assert up["heading_deg"].abs().max() < 1e-6
    assert up["fpa_deg"].iloc[-1] > right["fpa_deg"].iloc[-1]  # lift up holds the path up
    turn = right["heading_deg"].iloc[-1]
    assert turn > 1.0
    assert left["heading_deg"].iloc[-1] == pytest.approx(360.0 - turn, rel=1e-9)  # [0, 360)
    # the turn to the right of a flight heading north is towards the east: longitude grows
    assert right["lon_deg"].iloc[-1] > 1e-3 and left["lon_deg"].iloc[-1] < -1e-3


def test_heading_is_clockwise_from_north_and_fpa_negative_descending():
    """Heading 90 deg flies east (longitude grows at constant latitude); a negative flight-path
    angle descends; time counts from the entry state."""
    h = _flight(0.0, heading_deg=90.0).history
    assert h["t"].iloc[0] == 0.0
    assert h["lon_deg"].iloc[-1] > 0.5 and abs(h["lat_deg"].iloc[-1]) < 1e-9
    assert h["altitude"].iloc[-1] < h["altitude"].iloc[0]
    assert h["fpa_deg"].iloc[0] == pytest.approx(-12.0)
