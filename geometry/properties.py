"""Properties of a mesh: region tags and areas, enclosed volume and centroid, the shadow
(projected) area, edge twins, convexity, whether it is a valid closed body, and its summary.

The region tags and reference values these read are those of ``mesh.metadata``
(:mod:`aeroshell.geometry.mesh`). Expensive results are cached on the mesh (``mesh._cache``), so
they follow it and are dropped when it changes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from aeroshell.geometry._lazy import trimesh

__all__ = [
    "check",
    "default_reference",
    "edge_twins",
    "face_regions",
    "is_convex",
    "problems",
    "projected_area",
    "region_areas",
    "signed_volume",
    "summary",
    "volume_and_centroid",
]


def face_regions(mesh: trimesh.Trimesh) -> np.ndarray:
    """Region name of every face (``"untagged"`` when the mesh carries no tags)."""
    names = mesh.metadata.get("region_names")
    codes = mesh.metadata.get("face_region")
    if names is None or codes is None or len(codes) != len(mesh.faces):
        return np.full(len(mesh.faces), "untagged", dtype=object)
    return np.asarray(names, dtype=object)[np.asarray(codes)]


def region_areas(mesh: trimesh.Trimesh) -> dict[str, float]:
    """Surface area (m²) of each region."""
    names = mesh.metadata.get("region_names")
    codes = mesh.metadata.get("face_region")
    a = np.asarray(mesh.area_faces)
    if names is not None and codes is not None and len(codes) == len(mesh.faces):
        sums = np.bincount(np.asarray(codes), weights=a, minlength=len(names))
        return {str(n): float(sums[i]) for i, n in enumerate(names)}
    regions = face_regions(mesh)
    return {str(n): float(a[regions == n].sum()) for n in (names or sorted(set(regions)))}


def projected_area(mesh: trimesh.Trimesh, direction: Sequence[float] = (1.0, 0.0, 0.0)) -> float:
    """Area (m²) of the shadow of ``mesh`` on a plane normal to ``direction``.

    Exact for any closed mesh: the union of the projected front-facing triangles (a closed
    surface's shadow is covered by its faces that face the light). Cached on the mesh per
    direction.

    Two methods give it:

    * **The silhouette** (numpy speed, no union of triangles) for a watertight mesh: the
      number of front faces over a point of the plane is the winding number, around that
      point, of the projected boundary of the front region (projection commutes with the
      boundary of a 2-chain). That boundary is a few loops of edges (the silhouette; ~10^3
      edges for 10^6 faces); the plane cells they cut out are found with shapely, the winding
      number at a point of each cell is counted, and the shadow is the area of the cells
      covered at least once. Checked: sum(winding x cell area) must equal the summed
      projected area of the front faces, to 1e-8. Faces seen edge-on (``|n.d| <= 1e-12``) are
      left out of the front region; they shadow at most 1e-12 of their area.
    * otherwise (an open mesh, a failed check, more than 2e5 silhouette edges) **the union**
      of the projected front triangles (shapely ``union_all``; slow at 10^5-10^6 faces).
    """
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    key = "aeroshell:projected_area:" + ",".join(f"{x:.15g}" for x in d)
    hit = mesh._cache[key]
    if hit is not None:
        return float(hit)
    value = _silhouette_area(mesh, d)
    if value is None:
        value = _union_area(mesh, d)
    mesh._cache[key] = float(value)
    return float(value)


def _plane_basis(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    helper = np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e1 = np.cross(d, helper)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(d, e1)


def _union_area(mesh: trimesh.Trimesh, d: np.ndarray) -> float:
    import shapely

    front = mesh.face_normals @ d < 0.0
    if not front.any():
        return 0.0
    e1, e2 = _plane_basis(d)
    tri = mesh.triangles[front]
    uv = np.stack([tri @ e1, tri @ e2], axis=-1)
    polys = shapely.polygons(np.concatenate([uv, uv[:, :1]], axis=1))
    return float(shapely.union_all(polys).area)


def _silhouette_area(mesh: trimesh.Trimesh, d: np.ndarray) -> float | None:
    """The shadow area from the front region's boundary, or ``None`` when the method does
    not hold (see :func:`projected_area`)."""
    twin = edge_twins(mesh)
    if twin is None:
        return None
    import shapely

    faces = np.asarray(mesh.faces, dtype=np.int64)
    cos = np.asarray(mesh.face_normals) @ d
    front = cos < -1e-12
    if not front.any():
        return 0.0
    # directed edges a -> b of the front faces whose twin is on a face not in front
    edge_front = np.repeat(front, 3)
    boundary = edge_front & ~edge_front[twin]
    ba = faces.ravel()[boundary]
    bb = np.roll(faces, -1, axis=1).ravel()[boundary]
    if ba.size < 3 or ba.size > 200_000:
        return None
    e1, e2 = _plane_basis(d)
    verts = np.asarray(mesh.vertices)
    uv = np.column_stack([verts @ e1, verts @ e2])
    p0, p1 = uv[ba], uv[bb]  # the projected boundary chain, as directed segments
    # the faces of the plane that the projected chain cuts out, and the winding number of
    # the chain (= the number of front faces over them) at a point inside each
    lines = shapely.multilinestrings(np.stack([p0, p1], axis=1))
    cells = shapely.get_parts(shapely.polygonize(shapely.get_parts(shapely.union_all(lines))))
    if cells.size == 0:
        return None
    pts = shapely.get_coordinates(shapely.point_on_surface(cells))
    x0, y0, x1, y1 = p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1]
    wind = np.empty(len(pts))
    for k, (px, py) in enumerate(pts):
        side = (x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)
        up = (y0 <= py) & (y1 > py) & (side > 0.0)
        down = (y1 <= py) & (y0 > py) & (side < 0.0)
        wind[k] = float(up.sum()) - float(down.sum())
    areas = shapely.area(cells)
    summed = float(-(np.asarray(mesh.area_faces)[front] * cos[front]).sum())
    if not abs(float(np.abs(wind) @ areas) - summed) <= 1e-8 * max(summed, 1e-300):
        return None  # the cells do not account for the front faces: use the union
    return float(areas[np.abs(wind) >= 0.5].sum())


def signed_volume(mesh: trimesh.Trimesh) -> float:
    """Enclosed volume (m³) of a closed mesh, negative when its normals point inward:
    ``sum v0 . (v1 x v2) / 6`` (numpy only; trimesh's ``volume`` computes every mass
    property)."""
    return volume_and_centroid(mesh)[0]


def volume_and_centroid(mesh: trimesh.Trimesh) -> tuple[float, np.ndarray]:
    """Signed enclosed volume (m³) and the centroid of that volume (m) of a closed mesh:
    the tetrahedra (origin, face) summed; numpy only, cached on the mesh."""
    hit = mesh._cache["aeroshell:volume_centroid"]
    if hit is not None:
        return float(hit[0]), np.array(hit[1:])
    vol, centre = _volume_and_centroid(np.asarray(mesh.vertices, dtype=float),
                                       np.asarray(mesh.faces))
    mesh._cache["aeroshell:volume_centroid"] = np.concatenate([[vol], centre])
    return vol, centre


def _volume_and_centroid(v: np.ndarray, f: np.ndarray) -> tuple[float, np.ndarray]:
    v0, v1, v2 = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    six = np.einsum("ij,ij->i", v0, np.cross(v1, v2))  # 6 x tetrahedron volumes
    vol = float(six.sum()) / 6.0
    centre = ((v0 + v1 + v2).T @ six) / (4.0 * six.sum()) if vol != 0.0 else np.zeros(3)
    return vol, np.asarray(centre, dtype=float)


def edge_twins(mesh: trimesh.Trimesh) -> np.ndarray | None:
    """For every directed face edge ``3 i + k`` (face ``i``, edge ``faces[i, k] ->
    faces[i, (k+1) % 3]``) the index of its reversed twin in the neighbouring face, or
    ``None`` when the mesh is not closed and consistently wound (an edge without exactly one
    twin). Cached on the mesh; one sort of the 3F edge keys."""
    hit = mesh._cache["aeroshell:edge_twins"]
    if hit is not None:
        return hit if hit.size else None
    f = np.asarray(mesh.faces, dtype=np.int64)
    nv = np.int64(len(mesh.vertices))
    a = f.ravel()
    b = np.roll(f, -1, axis=1).ravel()
    key = a * nv + b
    order = np.argsort(key)
    skey = key[order]
    rev = b * nv + a
    twin = None
    if not np.any(skey[1:] == skey[:-1]):  # else a directed edge used twice
        pos = np.searchsorted(skey, rev)
        pos[pos >= skey.size] = 0
        cand = order[pos]
        if np.array_equal(key[cand], rev):
            twin = cand
    mesh._cache["aeroshell:edge_twins"] = twin if twin is not None else np.zeros(0, np.int64)
    return twin



def _convex_closed(mesh: trimesh.Trimesh) -> bool | None:
    """Convexity of a closed, consistently wound mesh at numpy speed, or ``None`` when the
    mesh is not one (every directed edge must have exactly one reversed twin).

    The test is trimesh's: every pair of adjacent (non-degenerate) faces is locally convex
    (the far vertex of one lies behind the other's plane, within ``tol.planar`` x the mesh
    scale). A closed surface that is locally convex everywhere bounds a convex body in each
    of its components, which are then topological spheres: one body when the Euler
    characteristic ``V - E + F`` is 2 (in place of trimesh's connected-component count).
    """
    twin = edge_twins(mesh)
    if twin is None:
        return None  # open, or inconsistent winding
    f = np.asarray(mesh.faces, dtype=np.int64)
    verts = np.asarray(mesh.vertices, dtype=float)
    a = f.ravel()
    far = np.roll(f, -2, axis=1).ravel()  # the face's vertex opposite edge a -> b
    seen = np.zeros(len(verts), dtype=bool)
    seen[a] = True
    used = int(seen.sum())
    if used - a.size // 2 + len(f) != 2:
        return False  # not a single sphere-like surface (several bodies, or a handle)
    area = np.asarray(mesh.area_faces)
    normals = np.asarray(mesh.face_normals)
    face = np.repeat(np.arange(len(f)), 3)
    ok = (area[face] > trimesh.tol.zero) & (area[twin // 3] > trimesh.tol.zero)
    if not ok.any():
        return False
    proj = np.einsum("ij,ij->i", normals[face[ok]], verts[far[twin[ok]]] - verts[a[ok]])
    return bool(proj.max() < trimesh.tol.planar * mesh.scale)



def is_convex(mesh: trimesh.Trimesh) -> bool:
    """Whether ``mesh`` is a convex closed body (cached on the mesh).

    Closed meshes: trimesh's local test at numpy speed (:func:`_convex_closed`). Others:
    trimesh's ``is_convex``, or, for a triangle soup whose corners are not shared (an STL
    read with ``process=False``), the test on a copy with coincident vertices merged: such a
    file is convex when its merged surface is.
    """
    hit = mesh._cache["aeroshell:is_convex"]
    if hit is not None:
        return bool(hit)
    out = _convex_closed(mesh)
    if out is not None:
        pass
    elif mesh.is_watertight:
        out = bool(mesh.is_convex)
    else:
        merged = trimesh.Trimesh(vertices=np.asarray(mesh.vertices),
                                 faces=np.asarray(mesh.faces), process=False)
        merged.merge_vertices()
        out = bool(merged.is_watertight and merged.is_convex)
    mesh._cache["aeroshell:is_convex"] = out
    return out



def _projected_area_or_fail(mesh: trimesh.Trimesh) -> float:
    """:func:`projected_area`, with a geometry-library failure as a one-line ValueError."""
    try:
        return projected_area(mesh)
    except (ValueError, MemoryError):
        raise
    except Exception as exc:  # shapely.errors.GEOSException on near-degenerate shadows
        raise ValueError(f"the projected area of this mesh ({len(mesh.faces):,} faces) could "
                         f"not be computed ({type(exc).__name__}: {str(exc)[:80]}); try "
                         "another --max-edge") from None


def summary(mesh: trimesh.Trimesh) -> dict:
    """Summary of a mesh: faces, watertight, areas (m²), volume (m³), projected area, centroid.

    Keys: ``faces``, ``vertices``, ``watertight``, ``total_area``, ``areas`` (per region),
    ``volume``, ``projected_area``, ``centroid`` (of the enclosed volume), ``bounds``,
    ``reference`` and, for imported meshes, ``repairs``.
    """
    closed = edge_twins(mesh) is not None or mesh.is_watertight
    if closed:
        volume, centre = volume_and_centroid(mesh)
    else:
        volume, centre = float(mesh.volume), np.asarray(mesh.centroid)
    out = {
        "faces": int(len(mesh.faces)),
        "vertices": int(len(mesh.vertices)),
        "watertight": bool(closed),
        "total_area": float(mesh.area),
        "areas": region_areas(mesh),
        "volume": volume,
        "projected_area": _projected_area_or_fail(mesh),
        "centroid": [float(c) for c in centre],
        "bounds": np.asarray(mesh.bounds, float).tolist(),
        "reference": mesh.metadata.get("reference"),
    }
    if "shape" in mesh.metadata:
        out["shape"] = mesh.metadata["shape"]
    if "repairs" in mesh.metadata:
        out["repairs"] = list(mesh.metadata["repairs"])
    for k, v in mesh.metadata.get("properties", {}).items():
        out.setdefault("properties", {})[k] = v
    return out



def default_reference(mesh: trimesh.Trimesh) -> dict:
    """Reference values for a mesh without its own: frontal area (projection on the y-z
    plane) and the equivalent diameter ``sqrt(4 S / pi)``, moment point at the origin."""
    s = _projected_area_or_fail(mesh)
    return {"area": s, "length": math.sqrt(4.0 * s / math.pi), "moment_point": [0.0, 0.0, 0.0]}



def problems(mesh: trimesh.Trimesh) -> list[str]:
    """What is wrong with ``mesh`` as a closed body (empty list when it is fine)."""
    out = []
    if len(mesh.faces) == 0:
        return ["mesh has no faces"]
    if not np.all(np.isfinite(mesh.vertices)):
        out.append("mesh has non-finite vertex coordinates")
    n_degenerate = int(len(mesh.faces) - mesh.nondegenerate_faces().sum())
    if n_degenerate:
        out.append(f"{n_degenerate} degenerate (zero-area) faces")
    if edge_twins(mesh) is not None:  # closed and consistently wound (one sort of the edges)
        vol = signed_volume(mesh)
        if vol <= 0:
            out.append(f"mesh is inverted (normals point inward: volume {vol:.6g} m^3)")
    elif not mesh.is_watertight:
        edges = mesh.edges_sorted
        groups = trimesh.grouping.group_rows(edges, require_count=1)
        if len(groups):
            out.append(f"mesh is not watertight ({len(groups)} open edges)")
        else:
            _, counts = np.unique(edges, axis=0, return_counts=True)
            out.append(f"mesh is not a closed manifold ({int((counts > 2).sum())} edges shared "
                       "by more than two faces)")
    elif not mesh.is_winding_consistent:
        out.append("face winding is inconsistent (normals do not all point the same way)")
    elif mesh.volume <= 0:
        out.append(f"mesh is inverted (normals point inward: volume {mesh.volume:.6g} m^3)")
    return out


def check(mesh: trimesh.Trimesh) -> None:
    """Raise ``ValueError`` if ``mesh`` is not a valid closed body with outward normals."""
    issues = problems(mesh)
    if issues:
        raise ValueError("invalid mesh: " + "; ".join(issues))
    fr = mesh.metadata.get("face_region")
    if fr is not None and len(fr) != len(mesh.faces):
        raise ValueError("invalid mesh: face_region has a different length than faces")
