"""Trim, areas, scale factors and Table 2 against the paper's published numbers (Steinfeldt
et al., AIAA 2009-6684).

Sections III.A (trim, Figure 2), III.C.2 (areas and scale factors, Eqs. 3 and 5), II (Table 2)
and IV.C (scaled ellipsleds, ballistic coefficients). Where our definition makes a number
differ, the test pins our value and the reason is in the docstring.
"""

from __future__ import annotations

import math

import pytest
from aeroshell.aero import areas, calibrate, panel, trim
from aeroshell.geometry import shapes
from aeroshell.sizing import packaging as pk
from aeroshell.sizing import scale_factors as sf

A_SC, A_EL = math.radians(-19.3), math.radians(35.0)


@pytest.fixture(scope="module")
def sphere_cone():
    return shapes.pathfinder_like(10.0).build(0.2)


@pytest.fixture(scope="module")
def calibrated():
    return calibrate.calibrate(shapes.Ellipsled(), "nose_fineness", 0.68, A_EL, (0.5, 3.0),
                               max_edge=0.5)


@pytest.fixture(scope="module")
def ellipsled(calibrated):
    return calibrated.shape.build(0.4)


def test_sphere_cone_ld_and_trim_line(sphere_cone):
    """L/D 0.30 at -19.3 deg; the trim line crosses the axis at 10.35 m = 1.035 D and every
    CG on it inside the body is statically stable (Figure 2a)."""
    line = trim.trim_line(sphere_cone, A_SC, n=51)
    assert line.coefficients["LD"] == pytest.approx(0.30, abs=0.001)
    assert line.axis_crossing == pytest.approx(10.35, abs=0.005)
    assert line.axis_crossing / 10.0 == pytest.approx(1.035, abs=0.0005)
    ref = panel.reference_of(sphere_cone)
    for x, z in line.points[::5]:
        c = panel.coefficients(sphere_cone, A_SC, reference=ref.with_moment_point((x, 0, z)))
        assert abs(c["Cm"]) < 1e-6
    assert line.stable.all()
    for a in (-2.0, -10.0, -20.0):
        other = trim.trim_line(sphere_cone, math.radians(a), n=2)
        assert other.axis_crossing == pytest.approx(line.axis_crossing, rel=1e-9)


def test_ellipsled_calibrated_and_its_unstable_cgs(calibrated, ellipsled):
    """L/D 0.68 at 35 deg by calibrating the nose fineness; some ellipsled CGs on the trim
    line are statically unstable (Figure 2b), none of the sphere-cone's."""
    assert calibrated.ld == pytest.approx(0.68, abs=1e-4)
    assert calibrated.value == pytest.approx(1.284, abs=0.01)
    line = trim.trim_line(ellipsled, A_EL, n=201)
    assert line.coefficients["LD"] == pytest.approx(0.68, abs=1e-3)
    assert (~line.stable).any() and line.stable.any()


def test_blunt_areas_match_the_paper(sphere_cone):
    """Wetted area at trim 83.5 m² (= forebody) and backshell 105.8 m²."""
    res = areas.areas_at(sphere_cone, A_SC)
    assert res.wetted_area == pytest.approx(83.5, abs=0.1)
    assert res.backshell_area == pytest.approx(105.8, abs=0.1)
    assert res.geometric_backshell_area == pytest.approx(105.8, abs=0.1)


def test_slender_areas_and_the_definition_gap():
    """The paper's 349.1 + 593.4 = 942.5 m² = pi 10 30, the lateral area of the 10 x 30 m
    hemisphere-cylinder (no base). Its windward area at 35 deg is 519 m² (the body alone,
    half a cylinder, is 392.7 m²): larger than 349.1 by the definition of "wetted"."""
    el = shapes.Ellipsled()
    assert el.analytic()["lateral_area"] == pytest.approx(349.1 + 593.4, abs=0.05)
    res = areas.areas_at(el.build(0.4), A_EL)
    assert res.wetted["body"] == pytest.approx(392.7, rel=2e-3)
    assert res.wetted_area == pytest.approx(519.2, rel=3e-3)
    assert res.wetted_area > 349.1


def test_windward_area_hemisphere_cylinder_against_calibrated_nose():
    """README's numbers at 35 deg: 519.2 m² for the hemisphere-cylinder, 511.8 m² for the
    ellipsled with the calibrated nose (fineness 1.2844); the same 0.2 m meshes."""
    hc = areas.areas_at(shapes.Ellipsled().build(0.2), A_EL).wetted_area
    cal = areas.areas_at(shapes.Ellipsled(nose_fineness=1.2844).build(0.2), A_EL).wetted_area
    assert hc == pytest.approx(519.2, rel=1e-3)
    assert cal == pytest.approx(511.8, rel=1e-3)


def test_scale_factors(sphere_cone, ellipsled):
    """k_structure 2.04 and k_backshell 2.37 from the paper's areas; ours from our areas."""
    p = sf.paper_scale_factors()
    assert p.k_structure == pytest.approx(2.04, abs=0.005)
    assert p.k_backshell == pytest.approx(2.37, abs=0.005)
    ours = sf.scale_factors(ellipsled, A_EL, sphere_cone, A_SC)
    assert ours.k_structure == pytest.approx(2.48, abs=0.02)
    assert ours.k_backshell == pytest.approx(2.16, abs=0.02)


def test_table2_ellipsled_column():
    """The ellipsled column implies 2222 m³; the hemisphere-cylinder encloses 2225.3 m³.
    The 60 t entry (26.0) is out of line: 2222-2225 m³ give 27.0."""
    v = shapes.Ellipsled().analytic()["volume"]
    assert v == pytest.approx(2225.3, abs=0.05)
    t = pk.table2({"ellipsled": v})
    for _, row in t.iterrows():
        assert row["paper_volume_ellipsled"] == pytest.approx(2222, rel=0.04)
        if row["mass_t"] != 60:
            assert row["ellipsled"] == pytest.approx(row["paper_ellipsled"], abs=0.06)
    assert t.set_index("mass_t").loc[60, "ellipsled"] == pytest.approx(27.0, abs=0.05)


def test_table2_sphere_cone_column(sphere_cone):
    """The sphere-cone column implies 247.2 m³; our Pathfinder-like body encloses 168.6 m³, and
    no backshell of the paper's 105.8 m² can close this forebody around more than ~177 m³
    (a spherical cap); 247.2 m³ would need at least 132 m² of backshell."""
    t = pk.table2({"sphere_cone": pk.enclosed_volume(sphere_cone)})
    assert (t["paper_volume_sphere_cone"] - 247.2).abs().max() < 0.1
    assert pk.enclosed_volume(sphere_cone) == pytest.approx(168.6, abs=0.2)
    bound = pk.max_volume_with_backshell(sphere_cone, 105.8)
    assert bound["max_volume"] < 247.2
    assert pk.min_backshell_area(sphere_cone, 247.2) == pytest.approx(132.3, abs=0.5)


def test_scaled_ellipsleds_at_20_t():
    """8 x 24 and 6 x 18 m ellipsleds at 20 t: 17.6 and 41.6 kg/m³ (hemisphere-cylinders)."""
    el = shapes.Ellipsled()
    for s, paper in ((0.8, 17.6), (0.6, 41.6)):
        rho = pk.packaging_density(20000.0, el.scaled(s).analytic()["volume"])
        assert rho == pytest.approx(paper, rel=5e-3)


def test_ballistic_coefficients(calibrated):
    """149 and 413 kg/m² for the 20 t 10 x 30 and 6 x 18 m ellipsleds at trim (Newtonian,
    Cp_max = 2, the paper's model; A_ref = the largest cross-section)."""
    for s, paper in ((1.0, 149.0), (0.6, 413.0)):
        shape = calibrated.shape.scaled(s)
        b = pk.ballistic_coefficient_at(shape.build(0.5 * s), 20000.0, A_EL)
        assert b["ballistic_coefficient"] == pytest.approx(paper, rel=0.02)
