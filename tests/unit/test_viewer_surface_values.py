"""Colouring a vehicle by other per-face values (heat flux): the colour bar names them."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from aeroshell.viewer import drawing, views


@pytest.fixture(scope="module")
def view():
    mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    return views.vehicle_view(mesh, 0.0, trim=None, label="sphere")


def test_values_and_label_replace_cp(view):
    q = np.linspace(0.0, 120.0, len(view.mesh.faces))
    heat = views.with_surface_values(view, q, "heat flux (W/cm²)")
    assert heat.surface_label == "heat flux (W/cm²)" and view.surface_label == ""
    np.testing.assert_array_equal(heat.cp, q)
    s = drawing.scene_commands([heat], max_faces=1000)
    assert s.cp_range == (0.0, 120.0)
    assert "heat flux (W/cm²)" in s.overlay_html


@pytest.mark.parametrize("values, label, words", [
    (np.zeros(3), "q (W/cm²)", "one per face"),
    (None, "", "label"),
])
def test_bad_values_or_label(view, values, label, words):
    vals = np.zeros(len(view.mesh.faces)) if values is None else values
    with pytest.raises(ValueError, match=words):
        views.with_surface_values(view, vals, label)
