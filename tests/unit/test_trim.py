"""Trim angles, CG trim lines and moment transfer (aeroshell.aero.trim)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.aero import panel, table, trim
from aeroshell.geometry import shapes

A_SC = math.radians(-19.3)


@pytest.fixture(scope="module")
def sphere_cone():
    return shapes.pathfinder_like(10.0).build(0.5)


@pytest.fixture(scope="module")
def ellipsled():
    return shapes.Ellipsled(nose_fineness=1.2844).build(1.0)


@pytest.fixture(scope="module")
def sc_line(sphere_cone):
    return trim.trim_line(sphere_cone, A_SC, n=41)


def test_every_point_of_the_sphere_cone_line_trims(sphere_cone, sc_line):
    ref = panel.reference_of(sphere_cone)
    for x, z in sc_line.points:
        c = panel.coefficients(sphere_cone, A_SC, reference=ref.with_moment_point((x, 0.0, z)))
        assert abs(c["Cm"]) < 1e-6
    assert np.allclose(sc_line.cm_at(sc_line.points[:, 0], sc_line.points[:, 1]), 0.0,
                       atol=1e-12)


def test_sphere_cone_line_crosses_axis_at_newtonian_cp(sc_line):
    # 10.35 m = 1.035 D aft of the nose (converged 10.3518; coarse mesh within 2 cm)
    assert sc_line.axis_crossing == pytest.approx(10.35, abs=0.025)
    assert sc_line.neutral_point[0] == pytest.approx(sc_line.axis_crossing, abs=1e-9)


@pytest.mark.parametrize("alpha_deg", [-1.0, -5.0, -12.0, -20.0, -30.0, -45.0])
def test_axis_crossing_is_the_same_while_no_face_changes_side(sphere_cone, sc_line, alpha_deg):
    line = trim.trim_line(sphere_cone, math.radians(alpha_deg), n=2)
    assert line.axis_crossing == pytest.approx(sc_line.axis_crossing, rel=1e-9)


def test_axis_crossing_moves_once_the_backshell_is_windward(sphere_cone, sc_line):
    line = trim.trim_line(sphere_cone, math.radians(-55.0), n=2)
    assert abs(line.axis_crossing - sc_line.axis_crossing) > 0.05


def test_sphere_cone_line_is_all_stable_and_inside(sphere_cone, sc_line):
    assert sc_line.stable.all() and (sc_line.cm_alpha < 0).all()
    assert sc_line.unstable_segments() == []
    assert sphere_cone.contains(np.column_stack(
        [sc_line.points[1:-1, 0], np.zeros(len(sc_line.points) - 2), sc_line.points[1:-1, 1]]
    )).all()
    assert len(sc_line.chords) == 1
    assert sc_line.coefficients["LD"] == pytest.approx(0.30, abs=0.002)


def test_cm_alpha_along_the_line_matches_finite_differences(sphere_cone, sc_line):
    ref = panel.reference_of(sphere_cone)
    h = math.radians(0.5)
    for k in (0, len(sc_line.points) // 2, -1):
        x, z = sc_line.points[k]
        r = ref.with_moment_point((x, 0.0, z))
        cp = panel.coefficients(sphere_cone, A_SC + h, reference=r)["Cm"]
        cm = panel.coefficients(sphere_cone, A_SC - h, reference=r)["Cm"]
        assert sc_line.cm_alpha[k] == pytest.approx((cp - cm) / (2 * h), rel=2e-3)


def test_ellipsled_line_has_an_unstable_part(ellipsled):
    line = trim.trim_line(ellipsled, math.radians(35.0), n=101)
    assert line.stable.any() and (~line.stable).any()
    (a, b), = line.unstable_segments()
    assert line.cm_alpha_at(*line.neutral_point) == pytest.approx(0.0, abs=1e-12)
    # the unstable CGs are the high (leeward) ones
    assert min(a[1], b[1]) >= line.neutral_point[1] - 1e-9
    seg = np.array(line.stable_segments()).reshape(-1, 2)
    assert seg[:, 1].min() < 0.0
    assert line.coefficients["LD"] == pytest.approx(0.68, abs=0.003)


def test_trim_points_for_a_cg_on_the_line(sphere_cone, sc_line):
    x, z = sc_line.points[len(sc_line.points) // 2]
    pts = trim.trim_points(sphere_cone, (x, 0.0, z))
    stable = [p for p in pts if p.stable]
    assert len(stable) == 1
    assert stable[0].alpha_deg == pytest.approx(-19.3, abs=1e-6)
    assert stable[0].cm_alpha < 0
    assert abs(stable[0].coefficients["Cm"]) < 1e-9
    best = trim.trim_angle(sphere_cone, (x, 0.0, z))
    assert best.alpha == pytest.approx(stable[0].alpha)
    for p in pts:
        if not p.stable:
            assert p.cm_alpha >= 0


def test_offset_cg_trims_in_sideslip(sphere_cone):
    tp = trim.trim_angle(sphere_cone, (2.0, 0.1, 0.35))
    assert tp.beta != 0.0
    assert abs(tp.coefficients["Cm"]) < 1e-8 and abs(tp.coefficients["Cn"]) < 1e-8
    assert tp.stable and tp.cn_beta > 0


def test_cg_outside_the_body_is_refused(sphere_cone):
    with pytest.raises(ValueError, match="outside the vehicle"):
        trim.trim_points(sphere_cone, (20.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="cg must be three"):
        trim.trim_points(sphere_cone, (1.0, 0.0))


def test_table_source_and_alpha_outside_the_table(sphere_cone, sc_line):
    tab = table.build_table(sphere_cone, np.arange(-30.0, 1.0, 1.0))
    x, z = sc_line.points[10]
    (tp,) = trim.trim_points(tab, (x, 0.0, z), mesh=sphere_cone)
    assert tp.alpha_deg == pytest.approx(-19.3, abs=0.01)
    with pytest.raises(ValueError, match="outside the table"):
        trim.trim_points(tab, (x, 0.0, z), (math.radians(-40), math.radians(0)))
    with pytest.raises(ValueError, match="outside the table"):
        trim.trim_line(sphere_cone, math.radians(20.0), table=tab)
    with pytest.raises(ValueError, match="outside the vehicle"):
        trim.trim_points(tab, (-3.0, 0.0, 0.0), mesh=sphere_cone)
    with pytest.raises(ValueError, match="off the symmetry plane"):
        trim.trim_points(tab, (x, 0.2, z))
    line = trim.trim_line(sphere_cone, A_SC, table=tab)
    assert line.axis_crossing == pytest.approx(sc_line.axis_crossing, rel=1e-6)


def test_moments_about_matches_the_solver(sphere_cone):
    ref = panel.reference_of(sphere_cone)
    c0 = panel.coefficients(sphere_cone, A_SC, reference=ref)
    moved = trim.moments_about(c0, ref, (1.5, 0.2, -0.3))
    c1 = panel.coefficients(sphere_cone, A_SC, reference=ref.with_moment_point((1.5, 0.2, -0.3)))
    for k in ("Cl", "Cm", "Cn"):
        assert moved[k] == pytest.approx(c1[k], abs=1e-12)


def test_line_as_frame_and_dict(sc_line):
    f = sc_line.as_frame()
    assert list(f.columns) == ["x", "z", "cm_alpha", "stable"]
    d = sc_line.as_dict()
    assert d["all_stable"] and d["alpha_deg"] == pytest.approx(-19.3)
    assert len(d["points"]) == len(sc_line.points)


def test_bad_arguments(sphere_cone):
    with pytest.raises(ValueError, match="alpha"):
        trim.trim_line(sphere_cone, 4.0)
    with pytest.raises(ValueError, match="unknown aerodynamic option"):
        trim.trim_line(sphere_cone, A_SC, colour="red")
    # a line that misses the body has no inside interval
    assert trim._inside_intervals(sphere_cone, np.array([0.0, 50.0]), np.array([1.0, 0.0])) == []
