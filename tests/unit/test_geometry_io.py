"""Import of user meshes (checks and repairs) and export round trips."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from aeroshell.geometry import exchange, properties, shapes


@pytest.fixture
def sphere_file(tmp_path):
    path = tmp_path / "sphere.stl"
    trimesh.creation.icosphere(subdivisions=3, radius=2.0).export(path)
    return path


def test_import_good_mesh(sphere_file):
    m = exchange.load(sphere_file)
    assert m.is_watertight and m.volume > 0
    assert set(properties.face_regions(m)) == {"imported"}
    ref = m.metadata["reference"]
    assert ref["area"] == pytest.approx(properties.projected_area(m))
    assert ref["length"] == pytest.approx(4.0, rel=0.01)


def test_inverted_mesh_is_repaired_or_refused(tmp_path):
    m = trimesh.creation.icosphere(subdivisions=2)
    m.invert()
    path = tmp_path / "inverted.stl"
    m.export(path)
    fixed = exchange.load(path)
    assert fixed.volume > 0
    assert any("inverted" in r for r in fixed.metadata["repairs"])
    with pytest.raises(ValueError, match="inverted"):
        exchange.load(path, repair=False)


def test_open_mesh_is_refused_with_reason(tmp_path):
    m = trimesh.creation.icosphere(subdivisions=3)
    keep = m.triangles_center[:, 2] < 0.5  # cut the top off: a large hole
    open_mesh = trimesh.Trimesh(m.vertices, m.faces[keep])
    path = tmp_path / "open.stl"
    open_mesh.export(path)
    with pytest.raises(ValueError, match="not watertight"):
        exchange.load(path)


def test_small_hole_is_filled(tmp_path):
    m = trimesh.creation.icosphere(subdivisions=2)
    holed = trimesh.Trimesh(m.vertices, m.faces[1:])
    path = tmp_path / "holed.obj"
    holed.export(path)
    fixed = exchange.load(path)
    assert fixed.is_watertight
    assert "filled holes" in fixed.metadata["repairs"]
    with pytest.raises(ValueError, match="not watertight"):
        exchange.load(path, repair=False)


def test_degenerate_faces_are_removed(tmp_path):
    m = trimesh.creation.box()
    faces = np.vstack([m.faces, [[0, 0, 1]]])
    path = tmp_path / "degenerate.ply"
    trimesh.Trimesh(m.vertices, faces, process=False).export(path)
    fixed = exchange.load(path)
    assert any("degenerate" in r for r in fixed.metadata["repairs"])


def test_unreadable_and_missing_files(tmp_path):
    with pytest.raises(FileNotFoundError, match="not found"):
        exchange.load(tmp_path / "nope.stl")
    junk = tmp_path / "junk.stl"
    junk.write_text("this is not a mesh")
    with pytest.raises(ValueError, match="junk.stl"):
        exchange.load(junk)


@pytest.mark.parametrize("suffix", [".stl", ".obj", ".glb", ".ply"])
def test_export_round_trip(tmp_path, suffix):
    m = shapes.pathfinder_like(10.0).build(max_edge=0.5)
    path = exchange.export(m, tmp_path / f"body{suffix}")
    back = exchange.load(path)
    assert back.area == pytest.approx(m.area, rel=1e-5)
    assert back.volume == pytest.approx(m.volume, rel=1e-5)
    assert not list(tmp_path.glob(".body*"))  # no temporary file left


def test_export_refuses_unknown_format_and_leaves_nothing(tmp_path):
    m = shapes.pathfinder_like(2.0).build()
    with pytest.raises(ValueError, match=r"\.stl"):
        exchange.export(m, tmp_path / "body.xyz")
    assert list(tmp_path.iterdir()) == []


def test_scale_on_import(sphere_file):
    m = exchange.load(sphere_file, scale=0.5)
    assert m.volume == pytest.approx(exchange.load(sphere_file).volume / 8, rel=1e-12)
    with pytest.raises(ValueError, match="scale"):
        exchange.load(sphere_file, scale=0.0)
