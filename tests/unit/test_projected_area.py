"""The fast projected area (silhouette winding numbers) equals the union of the projected
front triangles, on convex and concave bodies, along and across their axis; convexity of a
triangle soup (an STL read without merging vertices)."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from aeroshell.geometry import mesh as gmesh
from aeroshell.geometry import properties, shapes

DIRECTIONS = [(1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.3, 0.2, 0.9), (-1.0, 0.0, 0.0)]


def _bodies():
    boxes = trimesh.util.concatenate([trimesh.creation.box((1, 1, 1)),
                                      trimesh.creation.box((1, 1, 1)).apply_translation(
                                          (2.0, 0.3, 0.0))])
    return {
        "sphere_cone": shapes.pathfinder_like(10.0).build(max_edge=1.0),
        "ellipsled": shapes.Ellipsled().build(max_edge=2.0),
        # a ring seen along its axis and across it: lines cross it four times
        "torus": trimesh.creation.torus(2.0, 0.5, major_sections=48, minor_sections=16)
        .apply_transform(trimesh.transformations.rotation_matrix(0.5 * np.pi, (0, 1, 0))),
        "two_boxes": boxes,  # two bodies: a line along x crosses four faces
    }


@pytest.fixture(scope="module")
def bodies():
    return _bodies()


@pytest.mark.parametrize("name", ["sphere_cone", "ellipsled", "torus", "two_boxes"])
@pytest.mark.parametrize("direction", DIRECTIONS)
def test_silhouette_area_equals_the_union(bodies, name, direction):
    m = bodies[name]
    d = np.asarray(direction) / np.linalg.norm(direction)
    fast = properties._silhouette_area(m, d)
    assert fast is not None, "the silhouette method should hold on a closed mesh"
    assert fast == pytest.approx(properties._union_area(m, d), rel=1e-9)


def test_overlap_is_counted_once():
    """Two unit cubes one behind the other along x: the shadow is one square, not two."""
    m = trimesh.util.concatenate([trimesh.creation.box((1, 1, 1)),
                                  trimesh.creation.box((1, 1, 1)).apply_translation((3, 0, 0))])
    assert properties.projected_area(m, (1, 0, 0)) == pytest.approx(1.0, rel=1e-12)
    assert properties.projected_area(m, (0, 0, 1)) == pytest.approx(2.0, rel=1e-12)


def test_projected_area_is_cached_per_direction(bodies):
    m = bodies["sphere_cone"].copy()
    a = properties.projected_area(m)
    assert m._cache["aeroshell:projected_area:1,0,0"] == a
    m.apply_scale(2.0)  # the cache follows the mesh
    assert properties.projected_area(m) == pytest.approx(4.0 * a, rel=1e-12)


def test_open_mesh_falls_back_to_the_union():
    m = trimesh.creation.box((1, 2, 3))
    back = int(np.flatnonzero(m.face_normals[:, 0] > 0.5)[0])
    m.update_faces(np.arange(len(m.faces)) != back)  # a back face removed: open
    assert properties._silhouette_area(m, np.array([1.0, 0, 0])) is None
    assert properties.projected_area(m, (1, 0, 0)) == pytest.approx(6.0)


def test_convex_triangle_soup_is_convex(tmp_path):
    """An STL read with process=False shares no vertices (not watertight as it stands): it
    is convex when its merged surface is, so occlusion casts no rays for it."""
    body = shapes.pathfinder_like(10.0).build(max_edge=1.0)
    body.export(tmp_path / "sc.stl")
    soup = trimesh.load(tmp_path / "sc.stl", process=False)
    assert not soup.is_watertight
    assert properties.is_convex(soup)
    ring = trimesh.creation.torus(2.0, 0.5, major_sections=24, minor_sections=8)
    ring.export(tmp_path / "ring.stl")
    assert not properties.is_convex(trimesh.load(tmp_path / "ring.stl", process=False))


@pytest.mark.parametrize("shape", [
    shapes.pathfinder_like(10.0), shapes.pathfinder_like(10.0, shoulder=True),
    shapes.Ellipsled(), shapes.Ellipsled(nose_fineness=2.5), shapes.Ellipsled(height=6.0),
    shapes.IADVehicle(), shapes.IADVehicle(body=shapes.Ellipsled(width=10.0)),
])
def test_convexity_from_the_meridian_agrees_with_the_mesh_test(shape):
    m = shape.build(max_edge=1.5)
    known = m._cache["aeroshell:is_convex"]  # set by from_profile from the meridian
    fresh = m.copy()  # no cached convexity
    assert fresh._cache["aeroshell:is_convex"] is None
    general = properties._convex_closed(fresh)
    assert general == fresh.is_convex  # trimesh's own test
    if isinstance(shape, shapes.IADVehicle):
        assert known is None and not general
    else:
        assert known is True and general
    assert properties.is_convex(m) == general


def test_a_concave_meridian_is_not_taken_as_convex():
    from aeroshell.geometry.profiles import Segment

    wavy = np.array([[0.0, 0.0], [1.0, 0.5], [0.6, 1.0], [1.0, 1.5], [0.0, 2.0]])  # (r, x)
    assert not gmesh._convex_meridian([Segment("body", wavy)])
    assert gmesh._convex_meridian([Segment("body", wavy[[0, 1, 3, 4]])])
