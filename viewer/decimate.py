"""Display-only decimation of large meshes (vertex clustering).

The aerodynamics are always computed on the full mesh; only what is sent to the browser is
reduced. Each display face takes the value (e.g. Cp) of the full-mesh face nearest to it, so
the colours shown are the full mesh's values, sampled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DisplayMesh:
    """Vertices and faces to draw, and the full-mesh face each display face samples.

    Attributes
    ----------
    vertices : (n, 3) float array, m
    faces : (m, 3) int array
    source_face : (m,) int array
        Index of the full-mesh face whose value each display face shows.
    full_faces : int
        Face count of the full mesh.
    """

    vertices: np.ndarray
    faces: np.ndarray
    source_face: np.ndarray
    full_faces: int

    @property
    def decimated(self) -> bool:
        """True when fewer faces are drawn than the full mesh has."""
        return len(self.faces) < self.full_faces


def display_mesh(vertices: np.ndarray, faces: np.ndarray, max_faces: int) -> DisplayMesh:
    """Reduce a triangle mesh to at most ``max_faces`` faces for display.

    Parameters
    ----------
    vertices : (n, 3) float array, m
    faces : (m, 3) int array
    max_faces : int
        Largest face count drawn (>= 100).

    Returns
    -------
    DisplayMesh
        The mesh itself when it is small enough, else a vertex-clustered copy.
    """
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces, dtype=np.int64)
    n_full = len(f)
    if n_full <= max_faces:
        return DisplayMesh(v, f, np.arange(n_full), n_full)
    lo = v.min(axis=0)
    tri = v[f]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area = 0.5 * np.linalg.norm(cross, axis=1)
    # Vertex normals, binned to the nearest of +-x, +-y, +-z: vertices of the two sides of a
    # thin shell (an inflatable decelerator) never merge, so the back does not poke through.
    vn = np.zeros_like(v)
    for k in range(3):
        np.add.at(vn, f[:, k], cross)
    axis = np.argmax(np.abs(vn), axis=1)
    side = np.take_along_axis(vn, axis[:, None], axis=1)[:, 0] >= 0
    normal_bin = (2 * axis + side).astype(np.int64)
    # A cell of side h holds about h^2 of surface; a closed surface has ~2 faces per vertex.
    cell = np.sqrt(2.0 * area.sum() / max_faces)
    for _ in range(60):
        key = np.column_stack([np.floor((v - lo) / cell).astype(np.int64), normal_bin])
        _, inverse = np.unique(key, axis=0, return_inverse=True)
        inverse = inverse.ravel()
        nf = inverse[f]
        keep = (nf[:, 0] != nf[:, 1]) & (nf[:, 1] != nf[:, 2]) & (nf[:, 0] != nf[:, 2])
        nf, src = nf[keep], np.flatnonzero(keep)
        _, first = np.unique(np.sort(nf, axis=1), axis=0, return_index=True)
        first = np.sort(first)
        nf, src = nf[first], src[first]
        if len(nf) <= max_faces and len(nf) > 0:
            counts = np.bincount(inverse)
            nv = np.zeros((counts.size, 3))
            np.add.at(nv, inverse, v)
            nv /= np.maximum(counts, 1)[:, None]
            used, remap = np.unique(nf, return_inverse=True)
            return DisplayMesh(nv[used], remap.reshape(-1, 3), src, n_full)
        cell *= 1.08
    raise ValueError(f"max_faces={max_faces} is too small to draw this mesh")  # pragma: no cover
