"""The landing-site datum: the areoid model against the analytic flattening and a published
areoid radius, the sphere / areoid / ground conversions, the Pathfinder profile referenced
through its site, and the ``[flight.site]`` table (docs/trajectory.md, "Where the ground is")."""

from __future__ import annotations

import math
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from aeroshell.trajectory import atmosphere, datum, flight_case, planet


def test_areoid_is_the_mola_equator_and_has_the_rotating_j2_flattening():
    m = planet.MARS
    a = datum.MOLA_EQUATORIAL_RADIUS
    assert datum.areoid_radius(0.0) == pytest.approx(a, abs=1e-3)
    # first-order equipotential flattening f = 3/2 J2 (R/a)^2 + 1/2 omega^2 a^3 / GM;
    # the second-order terms are ~ f^2 a ~ 0.1 km
    f = 1.5 * m.j2 * (m.radius / a) ** 2 + 0.5 * m.omega**2 * a**3 / m.mu
    assert datum.areoid_radius(90.0) == pytest.approx(a * (1.0 - f), abs=200.0)
    assert datum.areoid_radius(-30.0) == pytest.approx(datum.areoid_radius(30.0), abs=1e-6)
    lat = 35.0
    assert datum.areoid_radius(lat) == pytest.approx(
        a * (1.0 - f * math.sin(math.radians(lat)) ** 2), abs=200.0)


def test_areoid_at_the_pathfinder_site_within_the_stated_accuracy():
    """Published: radius 3389.72 km at -3.682 km MOLA -> local areoid 3393.402 km."""
    published = datum.PATHFINDER_SITE_RADIUS - datum.PATHFINDER_ELEVATION_MOLA
    model = datum.areoid_radius(datum.PATHFINDER_SITE_LAT_DEG)
    assert abs(model - published) < datum.AREOID_MODEL_ACCURACY
    # and it is not trivially so: the sphere of 3396 km would miss by 2.6 km
    assert abs(datum.MOLA_EQUATORIAL_RADIUS - published) > 2 * datum.AREOID_MODEL_ACCURACY


def test_a_point_on_the_ground_has_agl_zero_and_the_site_elevation_above_the_areoid():
    site = datum.site_datum(planet.MARS_PATHFINDER_FRAME, 1000.0, "test", -4.6)
    h = site.ground_altitude
    assert site.agl(h) == pytest.approx(0.0, abs=1e-9)
    assert site.areoid_height(h) == pytest.approx(1000.0, abs=1e-9)
    assert site.ground_radius == pytest.approx(datum.areoid_radius(-4.6) + 1000.0)
    hs = np.array([h, h + 5000.0])
    np.testing.assert_allclose(site.agl(hs), [0.0, 5000.0], atol=1e-9)
    other = site.with_elevation(-2000.0, "other")
    assert other.areoid_radius == site.areoid_radius
    assert other.ground_altitude == pytest.approx(site.ground_altitude - 3000.0)


def test_the_pathfinder_case_keeps_its_frame_exactly():
    """Its own site in its own frame: ground at -7.482 km on column 3, the profile on the
    sphere unchanged, the ground at -3.682 km above the areoid."""
    cfg = flight_case.load("pathfinder")
    assert cfg.ground_altitude == pytest.approx(atmosphere.PATHFINDER_GROUND_COLUMN3, abs=1e-9)
    assert cfg.datum.areoid_height(cfg.ground_altitude) == pytest.approx(-3682.0, abs=1e-9)
    np.testing.assert_array_equal(cfg.atmosphere.altitude, atmosphere.pathfinder().altitude)


def test_the_pathfinder_profile_above_the_areoid_is_the_one_above_its_site():
    sph = atmosphere.pathfinder()
    are = atmosphere.pathfinder("areoid")
    h_site = np.array([2000.0, 10e3, 40e3])  # above the landing site
    a = sph.at(atmosphere.PATHFINDER_GROUND_COLUMN3 + h_site)
    b = are.at(datum.PATHFINDER_ELEVATION_MOLA + h_site)
    np.testing.assert_allclose(a["density"], b["density"], rtol=1e-12)
    np.testing.assert_allclose(a["temperature"], b["temperature"], rtol=1e-12)


def test_another_site_sees_the_profile_by_height_above_the_areoid():
    cfg = flight_case.load("msl")
    are = atmosphere.pathfinder("areoid")
    h_mola = np.array([3000.0, 20e3])
    flown = cfg.atmosphere.at(h_mola + cfg.datum.areoid_offset)["density"]
    np.testing.assert_allclose(flown, are.at(h_mola)["density"], rtol=1e-9)


def _flight_table(**extra):
    text = (resources.files("aeroshell") / "cases" / "msl.toml").read_text()
    f = tomllib.loads(text)["flight"]
    f.pop("site")
    f.update(extra)
    return f


def test_a_case_without_a_site_gets_the_documented_sphere_default():
    cfg = flight_case.from_dict(_flight_table(), "nosite")
    assert cfg.ground_altitude == 0.0
    assert cfg.datum.areoid_offset == 0.0
    assert "no [flight.site]" in cfg.datum.source
    cfg = flight_case.from_dict(_flight_table(ground_altitude=-1000.0), "legacy")
    assert cfg.ground_altitude == -1000.0
    assert cfg.datum.agl(-1000.0) == 0.0


@pytest.mark.parametrize("site, match", [
    ({"source": "x"}, "needs elevation_mola"),
    ({"elevation_mola": 0.0}, "needs source"),
    ({"elevation_mola": 0.0, "source": "  "}, "needs source"),
    ({"elevation_mola": 30e3, "source": "x"}, "elevation_mola"),
    ({"elevation_mola": 0.0, "source": "x", "height": 1.0}, "unknown key"),
    ({"elevation_mola": 0.0, "source": "x", "lat_deg": 95.0}, "lat_deg"),
])
def test_bad_site_tables_name_the_key(site, match):
    with pytest.raises(ValueError, match=match):
        flight_case.from_dict(_flight_table(site=site), "bad")


def test_site_and_ground_altitude_together_are_refused():
    with pytest.raises(ValueError, match="not both"):
        flight_case.from_dict(_flight_table(site={"elevation_mola": 0.0, "source": "x"},
                                            ground_altitude=0.0), "both")


def test_every_built_in_case_names_its_site_and_source():
    files = [flight_case.CASES_DIR / f"{n}.toml" for n in flight_case.names()]
    studies_cases = Path(str(resources.files("aeroshell.studies").joinpath("cases")))
    files += sorted(studies_cases.glob("*.toml"))
    assert len(files) >= 6
    for p in files:
        f = tomllib.loads(p.read_text())["flight"]
        assert "ground_altitude" not in f, p.name
        assert f["site"]["source"].strip(), p.name
        cfg = flight_case.load(str(p))
        assert cfg.datum.elevation_mola == f["site"]["elevation_mola"]
