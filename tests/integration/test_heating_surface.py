"""Heating on meshes: the sphere against Lees' published distribution, stagnation point,
running length against the exact geodesic and traced streamlines, mesh convergence, the
turbulent peak's side, scalings and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from aeroshell.aero import heating as ht

from aeroshell.commands import _args

LAM = ht.HeatingOptions(regime="laminar", nose_radius=1.0)


@pytest.fixture(scope="module")
def sphere():
    return trimesh.creation.icosphere(subdivisions=5, radius=1.0)  # 20480 faces


def lees_hemisphere(theta):
    """Lees (1956) laminar heating on a hemisphere, hypersonic limit (Newtonian pressure):
    q/q0 = 2 th sin th cos^2 th / sqrt(th^2 - th sin 4th / 2 + (1 - cos 4th)/8)
    (Anderson, Hypersonic and High-Temperature Gas Dynamics, section 6.x)."""
    t = np.asarray(theta)
    d = t ** 2 - t * np.sin(4 * t) / 2 + (1 - np.cos(4 * t)) / 8
    return 2 * t * np.sin(t) * np.cos(t) ** 2 / np.sqrt(d)


@pytest.mark.parametrize("alpha_deg", [0.0, 30.0])
def test_sphere_stagnation_point_faces_the_flow(sphere, alpha_deg):
    a = math.radians(alpha_deg)
    geo = ht.flow_geometry(sphere, a)
    expected = -geo.direction  # unit sphere: the point whose normal is -v
    h = math.sqrt(float(np.mean(sphere.area_faces)))
    assert np.linalg.norm(geo.stagnation_point - expected) < 0.5 * h


def test_sphere_laminar_distribution_follows_lees(sphere):
    res = ht.surface_heating(sphere, 1e-3, 5000.0, 0.0, options=LAM)
    c = sphere.triangles_center
    th = np.arccos(np.clip(-c[:, 0] / np.linalg.norm(c, axis=1), -1, 1))
    sel = (th > 0.05) & (th < math.radians(80))
    err = res.q[sel] / res.stagnation_heat_flux - lees_hemisphere(th[sel])
    assert np.sqrt(np.mean(err ** 2)) < 0.03  # measured 0.014 of q0
    for band in (10, 30, 50, 70):
        b = np.abs(np.degrees(th[sel]) - band) < 1.0
        assert abs(err[b].mean()) < 0.03, band  # measured <= 0.014
    assert res.peak_heat_flux == pytest.approx(res.stagnation_heat_flux, rel=0.02)


def test_sphere_running_length_is_the_geodesic(sphere):
    geo = ht.flow_geometry(sphere, 0.0)
    c = sphere.triangles_center
    th = np.arccos(np.clip(-c[:, 0] / np.linalg.norm(c, axis=1), -1, 1))
    sel = (th > 0.2) & (th < 1.4)  # the windward region
    rel = geo.x[sel] / th[sel] - 1.0
    assert np.median(np.abs(rel)) < 0.02          # measured 0.013
    assert abs(rel.mean()) < 0.02                 # measured -0.012
    assert np.percentile(np.abs(rel), 90) < 0.03  # measured 0.016


@pytest.mark.parametrize("name, alpha_deg, median, p90", [
    ("sphere_cone_10m", -19.3, 0.05, 0.25),   # measured 0.030, 0.23
    ("ellipsled_10x30", 35.0, 0.03, 0.06),    # measured 0.011, 0.020
])
def test_geodesic_running_length_agrees_with_traced_streamlines(name, alpha_deg, median, p90):
    mesh, _ = _args.resolve_mesh(name)
    a = math.radians(alpha_deg)
    geo = ht.flow_geometry(mesh, a)
    rng = np.random.default_rng(0)
    faces = rng.choice(np.flatnonzero((geo.w > 0.05) & (geo.x > 1.0)), 24, replace=False)
    traced = ht.trace_streamlines(mesh, a, 0.0, faces)
    rel = np.abs(geo.x[faces] / traced - 1.0)
    assert np.median(rel) < median
    assert np.percentile(rel, 90) < p90


def test_peak_and_running_length_converge_with_the_mesh():
    out, traced, geodesic = [], [], []
    points = np.array([[1.4, 0.0, -4.0], [1.0, 2.8, -1.0], [0.5, -1.5, 1.0]])  # m, forebody
    for h in (0.4, 0.2, 0.1):
        mesh, _ = _args.resolve_mesh("sphere_cone_10m", h)
        a = math.radians(-19.3)
        r = ht.surface_heating(mesh, 1e-3, 5000.0, a, warn=False)
        out.append((r.peak_heat_flux, r.running_length[r.peak_face]))
        faces = [int(np.argmin(np.linalg.norm(mesh.triangles_center - p, axis=1)))
                 for p in points]
        traced.append(ht.trace_streamlines(mesh, a, 0.0, faces))
        geodesic.append(r.running_length[faces])
    for lengths in (traced, geodesic):  # measured: streamlines 5.52 5.27 5.14, 3.89 3.69
        l1, l2, l3 = lengths            # 3.83, 1.63 1.83 1.94 m; geodesics within 2.4 %
        assert np.all(np.abs(l3 - l2) < np.abs(l2 - l1))
        assert np.all(np.abs(l3 / l2 - 1) < 0.08)
    (q1, x1), (q2, x2), (q3, x3) = out
    assert abs(q2 - q3) < abs(q1 - q3)          # measured 77.7, 78.6, 79.2 W/cm^2
    assert abs(q2 / q3 - 1) < 0.02
    assert abs(x2 - x3) < 0.2                    # m; measured 1.82, 1.56, 1.44


def test_turbulent_peak_is_on_the_leeward_side_of_the_sphere_cone():
    mesh, _ = _args.resolve_mesh("sphere_cone_10m")
    r = ht.surface_heating(mesh, 1e-3, 5000.0, math.radians(-19.3), warn=False)
    assert r.stagnation_point[2] > 0.5      # windward: the flow comes from above (alpha < 0)
    assert r.peak_point[2] < 0.0            # the turbulent peak is leeward of the axis
    assert r.turbulent[r.peak_face]
    assert r.peak_heat_flux > 1.3 * r.stagnation_heat_flux
    lam = ht.surface_heating(mesh, 1e-3, 5000.0, math.radians(-19.3), warn=False,
                             options=ht.HeatingOptions(regime="laminar"))
    assert lam.peak_heat_flux == pytest.approx(lam.stagnation_heat_flux, rel=1e-9)


def test_density_scalings_are_those_of_the_relations():
    mesh, _ = _args.resolve_mesh("sphere_cone_10m")
    a = math.radians(-19.3)
    lo = ht.surface_heating(mesh, 1e-3, 5000.0, a, options=ht.HeatingOptions(regime="laminar"))
    hi = ht.surface_heating(mesh, 4e-3, 5000.0, a, options=ht.HeatingOptions(regime="laminar"))
    np.testing.assert_allclose(hi.q, 2.0 * lo.q, rtol=1e-9)
    tlo = ht.surface_heating(mesh, 1e-3, 5000.0, a)
    thi = ht.surface_heating(mesh, 4e-3, 5000.0, a)
    np.testing.assert_allclose(thi.q_turbulent, 4.0 ** 0.8 * tlo.q_turbulent, rtol=1e-9)


def test_auto_regime_goes_turbulent_with_reynolds_number():
    mesh, _ = _args.resolve_mesh("sphere_cone_10m")
    a = math.radians(-19.3)
    auto = ht.HeatingOptions(regime="auto")
    low = ht.surface_heating(mesh, 1e-4, 5000.0, a, options=auto).summary(mesh)
    high = ht.surface_heating(mesh, 1e-2, 5000.0, a, options=auto).summary(mesh)
    assert low["turbulent_area_fraction"] == 0.0
    assert high["turbulent_area_fraction"] > 0.5
    assert high["peak_turbulent"]


def test_no_windward_face_is_a_clear_error():
    plate = trimesh.Trimesh(vertices=[[0, 0, 0], [0, 1, 0], [0, 0, 1]], faces=[[0, 1, 2]],
                            process=False)
    assert plate.face_normals[0][0] > 0  # faces downstream (+x) when the flow goes +x
    with pytest.raises(ValueError, match="no windward face"):
        ht.surface_heating(plate, 1e-3, 5000.0, 0.0, options=LAM)


def test_below_validity_warns():
    mesh, _ = _args.resolve_mesh("sphere_cone_10m")
    with pytest.warns(ht.HeatingWarning, match="rarefied"):
        ht.surface_heating(mesh, 1e-8, 5000.0, 0.0)
    with pytest.raises(ValueError, match="density"):
        ht.surface_heating(mesh, -1e-3, 5000.0, 0.0)


def test_nose_radius_of_a_mesh_without_shape_is_fitted():
    ball = trimesh.creation.icosphere(subdivisions=4, radius=2.0)
    r = ht.surface_heating(ball, 1e-3, 5000.0, 0.3, options=ht.HeatingOptions(regime="laminar"))
    assert r.nose_radius == pytest.approx(2.0, rel=0.01)  # measured 1.996
    cone, _ = _args.resolve_mesh("sphere_cone_10m")
    assert ht.effective_nose_radius(cone) == 2.5           # the cap radius (docs/heating.md)
    sled, _ = _args.resolve_mesh("ellipsled_10x30")
    assert ht.effective_nose_radius(sled) == 5.0           # hemispherical nose
