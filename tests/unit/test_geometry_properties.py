"""Invariants over the parameter ranges: scaling, watertightness, outward normals."""

from __future__ import annotations

import numpy as np
import pytest
from aeroshell.geometry import mesh as gmesh
from aeroshell.geometry import properties, shapes
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

FAST = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def outward(m) -> bool:
    """Normals point away from the axis on the lateral faces and forward on the nose."""
    c = m.triangles_center
    n = m.face_normals
    radial = np.column_stack([np.zeros(len(c)), c[:, 1], c[:, 2]])
    big = np.linalg.norm(radial, axis=1) > 1e-6 * np.abs(c).max()
    return bool(np.mean(np.einsum("ij,ij->i", radial[big], n[big]) > -1e-9) > 0.6)


@pytest.mark.parametrize(
    "shape",
    [shapes.pathfinder_like(10.0), shapes.Ellipsled(), shapes.IADVehicle(iad_diameter=20.0),
     shapes.TensionCone()],
    ids=["sphere-cone", "ellipsled", "iad-vehicle", "tension-cone"],
)
@pytest.mark.parametrize("s", [0.6, 0.8, 2.5])
def test_photographic_scaling_to_round_off(shape, s):
    base = shape.build(max_edge=0.5)
    scaled_mesh = gmesh.scaled(base, s)
    assert scaled_mesh.area == pytest.approx(base.area * s**2, rel=1e-12)
    assert scaled_mesh.volume == pytest.approx(base.volume * s**3, rel=1e-12)
    assert scaled_mesh.metadata["reference"]["area"] == pytest.approx(
        base.metadata["reference"]["area"] * s**2, rel=1e-12)
    # Scaling the parameters and the resolution gives the same mesh, scaled.
    rebuilt = shape.scaled(s).build(max_edge=0.5 * s)
    assert len(rebuilt.faces) == len(base.faces)
    assert rebuilt.area == pytest.approx(base.area * s**2, rel=1e-9)
    assert rebuilt.volume == pytest.approx(base.volume * s**3, rel=1e-9)


@FAST
@given(
    d=st.floats(0.5, 20.0),
    theta=st.floats(20.0, 80.0),
    rn_frac=st.floats(0.05, 0.9),
    rs_frac=st.floats(0.0, 0.08),
)
def test_sphere_cones_are_closed_bodies(d, theta, rn_frac, rs_frac):
    import math

    rb = d / 2
    rs = rs_frac * d
    t = math.radians(theta)
    rn_max = (rb - rs * (1 - math.cos(t))) / math.cos(t)
    body = shapes.SphereCone(
        diameter=d, half_angle_deg=theta, nose_radius=rn_frac * rn_max, shoulder_radius=rs
    )
    m = body.build(max_edge=d / 30)
    assert m.is_watertight and m.is_winding_consistent
    assert m.volume > 0
    assert outward(m)
    assert sum(properties.region_areas(m).values()) == pytest.approx(m.area, rel=1e-12)
    assert body.analytic()["total_area"] == pytest.approx(m.area, rel=0.01)
    bigger = body.scaled(1.1).build(max_edge=d / 30)
    assert bigger.area > m.area


@FAST
@given(
    length=st.floats(5.0, 40.0),
    width=st.floats(1.0, 12.0),
    aspect=st.floats(0.5, 1.0),
    fineness=st.floats(0.3, 2.0),
)
def test_ellipsleds_are_closed_bodies(length, width, aspect, fineness):
    if fineness * width / 2 > length:
        return
    e = shapes.Ellipsled(length=length, width=width, height=aspect * width, nose_fineness=fineness)
    m = e.build(max_edge=max(length, width) / 40)
    assert m.is_watertight and m.is_winding_consistent and m.volume > 0
    assert outward(m)
    if aspect == 1.0:
        assert e.analytic()["volume"] == pytest.approx(m.volume, rel=0.01)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(d_iad=st.floats(12.0, 60.0), attach=st.floats(30.0, 65.0), rim_extra=st.floats(3.0, 20.0),
       sled=st.booleans())
def test_iad_vehicles_are_closed_bodies(d_iad, attach, rim_extra, sled):
    rim = min(attach + rim_extra, 85.0)
    body = shapes.Ellipsled() if sled else shapes.pathfinder_like(10.0)
    v = shapes.IADVehicle(body=body, iad_diameter=d_iad, attach_angle_deg=attach,
                          rim_angle_deg=rim)
    m = v.build(max_edge=d_iad / 25)
    assert m.is_watertight and m.is_winding_consistent and m.volume > 0
    assert properties.projected_area(m) == pytest.approx(v.reference_area, rel=0.01)


def test_resolution_knob_target_faces():
    body = shapes.pathfinder_like(10.0)
    for n in (5_000, 40_000):
        m = shapes.build(body, target_faces=n)
        assert abs(len(m.faces) / n - 1) < 0.25
    with pytest.raises(ValueError, match="target_faces"):
        shapes.build(body, target_faces=10)
    with pytest.raises(ValueError, match="max_edge"):
        body.build(max_edge=-1.0)
