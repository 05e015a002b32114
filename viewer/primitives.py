"""Drawing primitives of the viewer scenes: tubes, arrows, balls and camera-facing labels,
as meshcat commands (see :mod:`aeroshell.viewer._meshcat`). Lengths in metres, colours RGB in [0,
1]."""

from __future__ import annotations

import numpy as np
from aeroshell.viewer import _meshcat as mc
from aeroshell.viewer import colours

VIEW_DIRECTION = np.array([-0.38, -1.0, -0.1]) / np.linalg.norm([-0.38, -1.0, -0.1])
"""Unit vector from the camera towards the scene (labels face against it)."""


def unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return np.asarray(v, dtype=float) / n if n > 0 else np.zeros(3)


def translation(t) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = np.asarray(t, dtype=float)
    return m


def tube_mesh(points: np.ndarray, radius: float, sides: int = 10):
    """Vertices, faces and the segment index of each face of a tube along a polyline."""
    pts = np.asarray(points, dtype=float)
    verts, faces, seg = [], [], []
    ang = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    n0 = 0
    for i in range(len(pts) - 1):
        a, b = pts[i], pts[i + 1]
        axis = b - a
        length = float(np.linalg.norm(axis))
        if length == 0:
            continue
        axis /= length
        ref = np.array([0.0, 1.0, 0.0]) if abs(axis[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
        u = np.cross(axis, ref)
        u /= np.linalg.norm(u)
        w = np.cross(axis, u)
        ring = radius * (np.cos(ang)[:, None] * u + np.sin(ang)[:, None] * w)
        verts += [a + ring, b + ring]
        j = np.arange(sides)
        jn = (j + 1) % sides
        quad = np.stack([np.column_stack([j, jn, sides + j]),
                         np.column_stack([jn, sides + jn, sides + j])], axis=1).reshape(-1, 3)
        faces.append(quad + n0)
        seg += [i] * len(quad)
        n0 += 2 * sides
    return np.vstack(verts), np.vstack(faces), np.asarray(seg)


def tube_object(points: np.ndarray, point_rgb: np.ndarray, radius: float):
    """A tube drawn on top; segment i takes the colour of point i (NaN rows are skipped)."""
    pts = np.asarray(points, dtype=float)
    rgb = np.asarray(point_rgb, dtype=float)
    keep = ~np.isnan(rgb[:-1]).any(axis=1) & ~np.isnan(rgb[1:]).any(axis=1)
    step = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    if len(step) > 2:  # a line in several pieces (it leaves and re-enters the body)
        keep &= step <= 3.0 * max(float(np.median(step)), 1e-12)
    v, f, seg = tube_mesh(pts, radius)
    mask = keep[seg]
    geom = mc.face_coloured_geometry(v, f[mask], rgb[seg[mask]])
    return mc.mesh_object(geom, vertex_colors=True, on_top=True)


def arrow(path: str, start, end, radius: float, rgb, *, on_top: bool = False,
           lit: bool = False) -> dict:
    import trimesh

    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    axis = end - start
    length = float(np.linalg.norm(axis))
    head = min(0.3 * length, 6.0 * radius)
    shaft_end = start + axis * (1 - head / length)
    shaft = trimesh.creation.cylinder(radius=radius, segment=np.array([start, shaft_end]),
                                      sections=12)
    cone = trimesh.creation.cone(radius=2.6 * radius, height=head, sections=16)
    cone.apply_transform(align_z(axis / length, shaft_end))
    m = trimesh.util.concatenate([shaft, cone])
    rgb_f = np.tile(np.asarray(rgb, dtype=float), (len(m.faces), 1))
    geom = mc.face_coloured_geometry(m.vertices, m.faces, rgb_f)
    obj = mc.mesh_object(geom, vertex_colors=True, lit=lit and not on_top, on_top=on_top)
    return mc.set_object(path, obj)


def align_z(direction: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """4 x 4 matrix taking +z to ``direction`` and the origin to ``origin``."""
    z = np.asarray(direction, dtype=float)
    ref = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(ref, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, origin
    return m


def ball(path: str, centre, radius: float, rgb) -> dict:
    import trimesh

    s = trimesh.creation.icosphere(subdivisions=2, radius=radius)
    s.apply_translation(np.asarray(centre, dtype=float))
    geom = mc.face_coloured_geometry(s.vertices, s.faces,
                                     np.tile(np.asarray(rgb, dtype=float), (len(s.faces), 1)))
    return mc.set_object(path, mc.mesh_object(geom, vertex_colors=True, on_top=True))


def facing(centre) -> np.ndarray:
    """4 x 4 pose of a label at ``centre`` whose face (local -y) looks at the camera."""
    y = -VIEW_DIRECTION
    z = np.array([0.0, 0.0, 1.0]) - y[2] * y
    z /= np.linalg.norm(z)
    x = np.cross(y, z)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, np.asarray(centre, dtype=float)
    return m


def label(path: str, text: str, centre, height: float, rgb) -> list:
    """A text label facing the camera, centred at ``centre``; ``height`` per line (m)."""
    pic = colours.text_picture(text, rgb, background=(1.0, 1.0, 1.0))
    h = height * (text.count("\n") + 1)
    return picture(path, pic, np.asarray(centre, dtype=float), h * pic.aspect, h)


def picture(path: str, pic: colours.Picture, centre, width: float, height: float) -> list:
    quad = mc.TexturedQuad(width, height)
    obj = mc.mesh_object(quad, texture=mc.image_texture(pic.png), on_top=True)
    return [mc.set_object(path, obj), mc.set_transform(path, facing(centre))]
