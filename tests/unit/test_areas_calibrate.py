"""Wetted/backshell areas (aeroshell.aero.areas) and shape calibration
(aeroshell.aero.calibrate)."""

from __future__ import annotations

import math

import pytest
from aeroshell.aero import areas, calibrate
from aeroshell.geometry import shapes


@pytest.fixture(scope="module")
def sphere_cone():
    return shapes.pathfinder_like(10.0).build(0.5)


@pytest.fixture(scope="module")
def ellipsled():
    return shapes.Ellipsled().build(0.5)


def test_sphere_cone_wetted_is_the_forebody(sphere_cone):
    exact = shapes.pathfinder_like(10.0).analytic()
    for a in (-19.3, 0.0, -40.0, 19.3):
        res = areas.areas_at(sphere_cone, math.radians(a))
        assert res.wetted_area == pytest.approx(exact["forebody_area"], rel=5e-3)
        assert res.backshell_area == pytest.approx(exact["backshell_area"], rel=5e-3)
        assert res.geometric_backshell_area == pytest.approx(res.backshell_area, rel=1e-12)
        assert res.wetted["backshell"] == 0.0 and res.wetted["backshell_cap"] == 0.0
    # past the backshell half-angle (46.63 deg) part of the backshell is windward
    res = areas.areas_at(sphere_cone, math.radians(-60.0))
    assert res.wetted["backshell"] > 0.0


def test_areas_add_up(ellipsled):
    res = areas.areas_at(ellipsled, math.radians(35.0))
    assert res.wetted_area + res.backshell_area == pytest.approx(res.total_area)
    assert sum(res.areas.values()) == pytest.approx(res.total_area)
    assert sum(res.wetted.values()) == pytest.approx(res.wetted_area)
    assert set(res.as_dict()) >= {"wetted_area", "total_area", "backshell_area", "areas"}


def test_windward_half_of_a_cylinder(ellipsled):
    res = areas.areas_at(ellipsled, math.radians(35.0))
    assert res.wetted["body"] == pytest.approx(0.5 * res.areas["body"], rel=1e-2)
    assert res.wetted["body"] == pytest.approx(392.7, rel=1e-2)
    assert res.wetted["base"] == 0.0
    # hemispherical nose: the lune of two hemispheres 35 deg apart, 2 (pi - 35 deg) R^2
    assert res.wetted["nose"] == pytest.approx(2 * (math.pi - math.radians(35)) * 25, rel=1e-2)


def test_sideslip_is_symmetric_and_threshold_reduces(ellipsled):
    a = areas.areas_at(ellipsled, math.radians(10.0), math.radians(5.0))
    b = areas.areas_at(ellipsled, math.radians(10.0), math.radians(-5.0))
    assert a.wetted_area == pytest.approx(b.wetted_area, rel=1e-9)
    c = areas.areas_at(ellipsled, math.radians(35.0), min_inclination=math.radians(15.0))
    assert c.wetted_area < areas.areas_at(ellipsled, math.radians(35.0)).wetted_area


def test_area_bad_input(ellipsled):
    with pytest.raises(ValueError, match="alpha"):
        areas.areas_at(ellipsled, 7.0)
    with pytest.raises(ValueError, match="shadow"):
        areas.areas_at(ellipsled, 0.1, shadow="none")


def test_calibrate_ellipsled_to_paper_ld():
    res = calibrate.calibrate(shapes.Ellipsled(), "nose_fineness", 0.68, math.radians(35.0),
                              (0.5, 3.0), max_edge=1.0)
    assert res.ld == pytest.approx(0.68, abs=1e-4)
    assert 1.2 < res.value < 1.4
    assert res.shape.nose_fineness == res.value
    assert res.reachable[0] < 0.68 < res.reachable[1]


def test_calibrate_another_family_recovers_70_deg():
    # the paper's sphere-cone gives L/D 0.30 at -19.3 deg: calibrating its half-angle
    # for that target recovers 70 deg
    res = calibrate.calibrate(shapes.pathfinder_like(10.0), "half_angle_deg", 0.3002,
                              math.radians(-19.3), (60.0, 80.0), max_edge=1.0, samples=5)
    assert res.value == pytest.approx(70.0, abs=0.3)


def test_unreachable_target_says_the_range():
    with pytest.raises(ValueError, match=r"reachable L/D range is \[0\.4\d+, 0\.8\d+\]"):
        calibrate.calibrate(shapes.Ellipsled(), "nose_fineness", 0.95, math.radians(35.0),
                            (0.5, 3.0), max_edge=2.0, samples=4)


def test_calibrate_bad_parameters():
    with pytest.raises(ValueError, match="no parameter 'fineness'"):
        calibrate.calibrate(shapes.Ellipsled(), "fineness", 0.68, 0.6, (0.5, 3.0))
    with pytest.raises(ValueError, match="not a number"):
        calibrate.calibrate(shapes.IADVehicle(), "body", 0.3, 0.3, (0.5, 3.0))
    with pytest.raises(ValueError, match="low < high"):
        calibrate.calibrate(shapes.Ellipsled(), "nose_fineness", 0.68, 0.6, (3.0, 0.5))
    with pytest.raises(ValueError, match="nose_fineness"):  # outside the family's range
        calibrate.calibrate(shapes.Ellipsled(), "nose_fineness", 0.68, 0.6, (0.5, 9.0),
                            max_edge=2.0)
