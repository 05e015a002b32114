"""The viewer's scene building: frames, colours, decimation, what the scene contains, and the
self-contained page. No browser here (see tests/integration/test_viewer_browser.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from aeroshell.viewer import _meshcat as mc
from aeroshell.viewer import colours, drawing, frames, scene, views
from aeroshell.viewer.decimate import display_mesh


def _fake_view(trim: bool = True, label: str = "test body") -> views.VehicleView:
    """A capsule-like body with made-up Cp and coefficients (no aerodynamics run)."""
    body = trimesh.creation.capsule(height=4.0, radius=1.0, count=[16, 16])
    body.apply_transform(trimesh.transformations.rotation_matrix(math.pi / 2, [0, 1, 0]))
    body.apply_translation(-body.bounds[0] * [1, 0, 0])
    cp = np.clip(-body.face_normals[:, 0], 0, None) * 1.8
    coeffs = {"CA": 1.4, "CY": 0.0, "CN": -0.1, "CD": 1.35, "CL": 0.4, "Cl": 0.0,
              "Cm": 0.05, "Cn": 0.0, "LD": 0.296, "CS": 0.0}
    line = None
    if trim:
        x = np.linspace(0.5, 5.5, 21)
        line = views.TrimLine(points=np.column_stack([x, 0.1 * x - 0.3]),
                              cm_alpha=np.linspace(-0.4, 0.2, 21), alpha_deg=-19.3)
    return views.VehicleView(mesh=body, cp=cp, coefficients=coeffs, alpha_deg=-19.3,
                             reference_length=2.0, label=label, trim=line)


def _paths(summary) -> set[str]:
    return {c["path"] for c in summary.commands}


def test_wind_rotation_puts_flow_along_x_and_lift_up():
    for a, b in [(-19.3, 0.0), (35.0, 0.0), (10.0, 5.0)]:
        R = frames.wind_rotation(a, b)
        assert np.allclose(R @ R.T, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
        ar, br = math.radians(a), math.radians(b)
        v = [math.cos(ar) * math.cos(br), -math.sin(br), math.sin(ar) * math.cos(br)]
        assert np.allclose(R @ v, [1, 0, 0])
        assert np.allclose(R @ [-math.sin(ar), 0, math.cos(ar)], [0, 0, 1])


def test_line_of_action_point_has_no_moment():
    view = _fake_view()
    p = view.line_of_action_point()
    f = view.force()
    c = view.coefficients
    m0 = view.reference_length * np.array([-c["Cl"], c["Cm"], -c["Cn"]])
    # moment about p = moment about the moment point + (mp - p) x F
    m_p = m0 + np.cross(np.asarray(view.moment_point) - p, f)
    assert np.allclose(m_p, 0.0, atol=1e-12)


def test_face_colours_need_duplicated_vertices():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)
    f = np.array([[0, 1, 2], [1, 3, 2]])
    g = mc.face_coloured_geometry(v, f, np.array([[1, 0, 0], [0, 0, 1]], float))
    assert g.vertices.shape == (6, 3) and g.color.shape == (6, 3)
    assert np.allclose(g.color[:3], [1, 0, 0]) and np.allclose(g.color[3:], [0, 0, 1])


def test_cp_and_cm_alpha_colours():
    rgb = colours.cp_colours(np.array([0.0, 0.9, 1.8]), (0.0, 1.8))
    assert rgb.shape == (3, 3) and len({tuple(r) for r in rgb}) == 3
    cm = colours.cm_alpha_colours(np.array([-1.0, -0.1, 0.0, 0.3]), (-1.0, 0.0))
    assert np.allclose(cm[2:], colours.UNSTABLE_RGB)  # Cm_alpha >= 0: marked unstable
    assert cm[0][2] > cm[0][0]  # the most stable end is blue
    assert not np.allclose(cm[1], colours.UNSTABLE_RGB)


def test_display_decimation_keeps_small_meshes_and_reduces_large_ones():
    s = trimesh.creation.icosphere(subdivisions=5)  # 20480 faces
    same = display_mesh(s.vertices, s.faces, 50_000)
    assert not same.decimated and len(same.faces) == len(s.faces)
    small = display_mesh(s.vertices, s.faces, 2000)
    assert small.decimated and 100 < len(small.faces) <= 2000
    assert small.source_face.max() < len(s.faces) and len(small.source_face) == len(small.faces)
    assert small.faces.max() < len(small.vertices)


def test_scene_contains_every_element():
    summary = drawing.scene_commands([_fake_view()])
    paths = _paths(summary)
    group = "/aeroshell/0-test-body"
    for part in ["body/vehicle", "freestream", "forces/lift", "forces/drag", "forces/resultant",
                 "body/axes/x", "body/axes/y", "body/axes/z", "body/moment_point",
                 "body/trim_line/cm_alpha", "body/trim_line/unstable", "body/cg",
                 "labels/title", "labels/unstable"]:
        assert f"{group}/{part}" in paths, part
    assert {"/aeroshell/legend/cp", "/aeroshell/legend/cm_alpha"} <= paths
    assert "/Cameras/default/rotated" in paths
    assert summary.cp_range[0] == 0.0 and summary.cp_range[1] == pytest.approx(1.8, abs=0.01)
    assert "faces drawn" in summary.messages[0]


def test_side_by_side_and_no_trim_line():
    summary = drawing.scene_commands([_fake_view(label="a"), _fake_view(trim=False, label="b")])
    paths = _paths(summary)
    assert "/aeroshell/0-a/body/vehicle" in paths and "/aeroshell/1-b/body/vehicle" in paths
    assert "/aeroshell/1-b/body/trim_line/cm_alpha" not in paths
    groups = ("/aeroshell/0-a", "/aeroshell/1-b")
    offsets = [c["matrix"][12] for c in summary.commands
               if c["type"] == "set_transform" and c["path"] in groups]
    assert len(offsets) == 2 and offsets[1] > offsets[0]  # laid out along x


def test_large_mesh_is_decimated_for_display_only():
    view = _fake_view()
    summary = drawing.scene_commands([view], max_faces=200)
    assert "decimated for display only" in summary.messages[0]
    assert f"of {len(view.mesh.faces)} faces" in summary.messages[0]


def test_static_page_is_self_contained(tmp_path):
    out = tmp_path / "page.html"
    scene.write_html(_fake_view(), out, title="t")
    html = out.read_text()
    assert "MeshCat.Viewer" in html and "aeroshell_scene" in html
    assert 'src="http' not in html and "src='http" not in html  # nothing fetched from a network
    assert "aeroshell-info" in html  # the condition and Cp range overlay
    assert [p.name for p in tmp_path.iterdir()] == ["page.html"]  # no temporary file left


def test_bad_input_is_a_value_error():
    with pytest.raises(ValueError, match="alpha_deg"):
        views.check_alpha(200.0)
    with pytest.raises(ValueError, match="views"):
        drawing.scene_commands([])
    with pytest.raises(ValueError, match="max_faces"):
        drawing.scene_commands([_fake_view()], max_faces=10)
    view = _fake_view()
    view.cp = view.cp[:-1]
    with pytest.raises(ValueError, match="one value per face"):
        drawing.scene_commands([view])
    with pytest.raises(ValueError, match="trim line points"):
        views.TrimLine(points=np.zeros((1, 2)), cm_alpha=np.zeros(1), alpha_deg=0.0).xyz()


def test_attitude_playback_animates_body_and_forces():
    att = views.Attitude(time=[0.0, 50.0, 100.0], alpha_deg=[-19.3, -15.0, -10.0],
                         bank_deg=[0.0, 45.0, 90.0], duration=6.0)
    summary = drawing.scene_commands([_fake_view()], playback={0: att})
    anim = [c for c in summary.commands if c["type"] == "set_animation"]
    assert len(anim) == 1 and anim[0]["options"]["play"]
    paths = {a["path"] for a in anim[0]["animations"]}
    assert paths == {"/aeroshell/0-test-body/body", "/aeroshell/0-test-body/forces"}
    body = next(a for a in anim[0]["animations"] if a["path"].endswith("/body"))
    quat = next(t for t in body["clip"]["tracks"] if t["name"] == ".quaternion")["keys"]
    assert [k["time"] for k in quat] == [0.0, 90.0, 180.0]  # frames at 30 fps over 6 s
    # the last key: bank 90 deg about the flow, then alpha = -10 deg
    from scipy.spatial.transform import Rotation

    R = Rotation.from_quat(quat[-1]["value"]).as_matrix()
    expected = frames.bank_rotation(90.0) @ frames.wind_rotation(-10.0)
    assert np.allclose(R, expected, atol=1e-9)
    # bank +90 deg puts the lift (body l = (-sin a, 0, cos a)) on the vehicle's right (+y)
    a = np.radians(-10.0)
    assert np.allclose(R @ [-np.sin(a), 0.0, np.cos(a)], [0.0, 1.0, 0.0], atol=1e-9)
    with pytest.raises(ValueError, match="increasing"):
        views.Attitude(time=[0, 0], alpha_deg=[0, 0], bank_deg=[0, 0]).checked()


def test_write_html_from_meshes_with_labels(tmp_path):
    from aeroshell.geometry import shapes

    cone = shapes.pathfinder_like(10.0).build(max_edge=0.8)
    out = tmp_path / "demo" / "vehicles.html"
    summary = scene.write_html([cone], out, alpha_deg=-19.3, labels=["10 m sphere-cone"])
    assert out.exists() and summary.messages[0].startswith("10 m sphere-cone: alpha=-19.3 deg")
    assert "L/D=0.30" in summary.messages[0]  # the paper's 0.30 at -19.3 deg
    with pytest.raises(ValueError, match="labels"):
        scene.build_scene([cone], -19.3, labels=["a", "b"])


def test_nothing_below_the_viewer_imports_it():
    import re
    from pathlib import Path

    root = Path(scene.__file__).resolve().parents[1]
    pattern = re.compile(r"^\s*(from|import)\s+viewer\b", re.MULTILINE)
    for floor in ("geometry", "aero", "trajectory"):
        for path in (root / floor).rglob("*.py"):
            assert not pattern.search(path.read_text(encoding="utf-8")), path
