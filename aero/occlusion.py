"""The body's own shadow: which windward faces another part of the body hides from the
freestream, by trimesh ray casting (embree when installed, on a thread pool for many rays),
cached on the mesh per flow direction; with the per-face arrays the panel solver and the
rays share (:func:`_prepared`, cached on the mesh) and :func:`mesh_hash`.

A mesh that is convex cannot occlude itself: no rays are cast for it. The pressure models
and coefficients that use these are :mod:`aeroshell.aero.panel` (``shadow="occlusion"``).
"""

from __future__ import annotations

import hashlib
import os
import weakref
from collections import OrderedDict

import numpy as np

__all__ = ["mesh_hash", "occluded_faces"]

#: Barycentric sample points per face for the occlusion rays.
_SAMPLES = {
    1: np.array([[1 / 3, 1 / 3, 1 / 3]]),
    3: np.array([[2 / 3, 1 / 6, 1 / 6], [1 / 6, 2 / 3, 1 / 6], [1 / 6, 1 / 6, 2 / 3]]),
    4: np.array(
        [[1 / 3, 1 / 3, 1 / 3], [2 / 3, 1 / 6, 1 / 6], [1 / 6, 2 / 3, 1 / 6], [1 / 6, 1 / 6, 2 / 3]]
    ),
}
#: Occlusion cache bounds, per mesh: directions, and bytes of face indices and fractions.
_OCC_CACHE_SIZE = 65536
_OCC_CACHE_BYTES = 256 << 20


def _check_mesh(mesh) -> None:
    if not (hasattr(mesh, "faces") and hasattr(mesh, "vertices") and hasattr(mesh, "_cache")):
        raise ValueError(f"mesh must be a trimesh.Trimesh, got {type(mesh).__name__}")
    if len(mesh.faces) == 0:
        raise ValueError("mesh must have at least one face, got 0")
    if not np.all(np.isfinite(np.asarray(mesh.vertices))):
        raise ValueError("mesh vertices must be finite")


class _Prepared:
    """Arrays of a mesh used by the kernels (cached on the mesh)."""

    __slots__ = ("normals", "nt", "g", "areas", "centroids", "_convex", "_mesh", "scale")

    def __init__(self, mesh) -> None:
        self.areas = np.ascontiguousarray(mesh.area_faces, dtype=float)
        self.normals = np.ascontiguousarray(mesh.face_normals, dtype=float)
        self.centroids = np.ascontiguousarray(mesh.triangles_center, dtype=float)
        self.nt = np.ascontiguousarray(self.normals.T)  # (3, F) for the kernels
        rxn = np.cross(self.centroids, self.normals)
        self.g = np.ascontiguousarray(np.vstack([self.nt, rxn.T]) * self.areas[None, :])
        from aeroshell.geometry.properties import signed_volume

        if signed_volume(mesh) < 0.0 and mesh.is_watertight:
            raise ValueError(
                "mesh normals point inward (closed mesh with negative volume): invert its faces "
                "(trimesh: mesh.invert()) so that they point out of the body"
            )
        self._convex = None
        self._mesh = weakref.ref(mesh)
        self.scale = float(np.linalg.norm(np.ptp(np.asarray(mesh.vertices), axis=0)))

    @property
    def key(self) -> str:
        """:func:`mesh_hash` of the mesh (computed on use)."""
        return mesh_hash(self._mesh())

    @property
    def convex(self) -> bool:
        """Whether the mesh is convex (computed when first needed: occlusion)."""
        if self._convex is None:
            from aeroshell.geometry.properties import is_convex

            self._convex = is_convex(self._mesh())
        return self._convex


def _prepared(mesh) -> _Prepared:
    cache = getattr(mesh, "_cache", None)
    p = cache["aeroshell:prepared"] if cache is not None else None
    if p is None:
        _check_mesh(mesh)
        p = _Prepared(mesh)
        mesh._cache["aeroshell:prepared"] = p
    return p


def mesh_hash(mesh) -> str:
    """SHA-256 (hex, first 16 characters) of the vertices and faces of a mesh."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    return h.hexdigest()[:16]


def occluded_faces(mesh, direction, samples: int = 4, use_hull: bool = True):
    """Windward faces hidden from the freestream ``direction`` by another part of the body.

    Parameters
    ----------
    mesh
        The body.
    direction
        Unit freestream direction (3,) in body axes.
    samples
        Ray origins per face: 1 (centroid), 3 or 4 (centroid and three inner points).
    use_hull
        Skip the rays for a convex mesh (it cannot occlude itself). ``False`` forces them.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Indices of the faces with hidden area (int64) and the hidden fraction of each
        (``k/samples``, 0 < frac <= 1). Cached on the mesh per direction.
    """
    if isinstance(samples, bool) or samples not in _SAMPLES:
        raise ValueError(f"samples must be one of 1, 3, 4; got {samples!r}")
    prep = _prepared(mesh)
    v = np.asarray(direction, dtype=float).reshape(3)
    if use_hull and prep.convex:
        return np.zeros(0, dtype=np.int64), np.zeros(0)
    cache = mesh._cache["aeroshell:occlusion"]
    if cache is None:
        cache = _OcclusionCache()
        mesh._cache["aeroshell:occlusion"] = cache
    key = (tuple(np.round(v, 12)), samples)
    hit = cache.get(key)
    if hit is not None:
        return hit
    c = prep.normals @ v
    wind = np.flatnonzero(c < 0.0)
    if wind.size == 0:
        out = (np.zeros(0, dtype=np.int64), np.zeros(0))
    else:
        pts = _ray_origins(mesh, prep, samples)[wind].reshape(-1, 3)
        dirs = np.broadcast_to((-v).astype(np.float32), pts.shape)
        blocked = _any_hit(mesh, pts, dirs)
        frac = blocked.reshape(-1, samples).mean(axis=1)
        sel = frac > 0.0
        out = (wind[sel].astype(np.int64), frac[sel].astype(float))
    cache.put(key, out)
    return out


class _OcclusionCache:
    """Occluded faces per flow direction, bounded by memory (:data:`_OCC_CACHE_BYTES`) and by
    count (:data:`_OCC_CACHE_SIZE`).

    Least-recently-used entries go first, but never the entries of the sweep that is running
    (:func:`_occlusion_rows` opens a new one each call): when a sweep alone fills the cache,
    new directions are not kept. So a sweep over more directions than fit, repeated, finds
    the first ones cached each time instead of evicting every entry just before its use (the
    LRU thrash of a cyclic scan longer than the cache).
    """

    generation = 0  # class-wide: one sweep at a time per process is the common case

    def __init__(self) -> None:
        self._d: OrderedDict = OrderedDict()  # key -> (value, generation)
        self.nbytes = 0

    def __len__(self) -> int:
        return len(self._d)

    def get(self, key):
        item = self._d.get(key)
        if item is None:
            return None
        self._d[key] = (item[0], _OcclusionCache.generation)
        self._d.move_to_end(key)
        return item[0]

    def put(self, key, value) -> None:
        size = int(value[0].nbytes + value[1].nbytes) + 200
        while self._d and (len(self._d) >= _OCC_CACHE_SIZE
                           or self.nbytes + size > _OCC_CACHE_BYTES):
            old_key, (old, gen) = next(iter(self._d.items()))
            if gen == _OcclusionCache.generation:
                return  # the cache holds only this sweep's directions: keep them
            del self._d[old_key]
            self.nbytes -= int(old[0].nbytes + old[1].nbytes) + 200
        self._d[key] = (value, _OcclusionCache.generation)
        self.nbytes += size

    @classmethod
    def new_sweep(cls) -> None:
        cls.generation += 1


def _ray_origins(mesh, prep: _Prepared, samples: int) -> np.ndarray:
    """Sample points of every face, lifted off it along its normal by 1e-6 of the body size
    (so a ray never hits its own face), ``(F, samples, 3)`` float32, cached on the mesh."""
    key = f"aeroshell:ray_origins:{samples}"
    pts = mesh._cache[key]
    if pts is None:
        tri = np.asarray(mesh.triangles)
        pts = np.einsum("sk,fkj->fsj", _SAMPLES[samples], tri)
        pts += prep.normals[:, None, :] * (1e-6 * max(prep.scale, 1e-12))
        pts = pts.astype(np.float32)
        mesh._cache[key] = pts
    return pts


#: Rays per thread below which the occlusion query runs in the calling thread.
_RAYS_PER_THREAD = 32_768
_POOL = None


def _ray_pool():
    """A thread pool for embree queries (embree runs without the GIL), made on first use."""
    global _POOL
    if _POOL is None:
        from concurrent.futures import ThreadPoolExecutor

        _POOL = ThreadPoolExecutor(max_workers=max(1, min(os.cpu_count() or 1, 8)),
                                   thread_name_prefix="aeroshell-rays")
    return _POOL


def _any_hit(mesh, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """Whether each ray hits the mesh: trimesh's embree scene with an occlusion query (3x
    faster than ``intersects_any``, which finds the first hit) when available, in chunks on
    a thread pool for many rays (2x on two cores), else ``mesh.ray.intersects_any``
    (trimesh's own ray caster)."""
    scene = getattr(mesh.ray, "_scene", None)
    if scene is not None and hasattr(scene, "run"):
        o = np.ascontiguousarray(origins, dtype=np.float32)
        d = np.ascontiguousarray(directions, dtype=np.float32)
        try:
            n = len(o)
            workers = _ray_pool()._max_workers if n >= 2 * _RAYS_PER_THREAD else 1
            if workers == 1:
                r = scene.run(o, d, query="OCCLUDED")
            else:
                edges = np.linspace(0, n, workers + 1).astype(int)
                parts = _ray_pool().map(
                    lambda ab: scene.run(o[ab[0]:ab[1]], d[ab[0]:ab[1]], query="OCCLUDED"),
                    list(zip(edges[:-1], edges[1:], strict=True)))
                r = np.concatenate([np.asarray(x) for x in parts])
            return np.asarray(r) != -1
        except TypeError:  # an embree wrapper without the occlusion query
            pass
    return np.asarray(mesh.ray.intersects_any(ray_origins=origins, ray_directions=directions))


def _occlusion_rows(mesh, dirs: np.ndarray, shadow: str, samples: int, progress=None):
    nd = dirs.shape[0]
    ptr = np.zeros(nd + 1, dtype=np.int64)
    if shadow == "backface":
        return ptr, np.zeros(0, dtype=np.int64), np.zeros(0)
    idx, frac = [], []
    _OcclusionCache.new_sweep()
    for d in range(nd):
        i, f = occluded_faces(mesh, dirs[d], samples=samples)
        idx.append(i)
        frac.append(f)
        ptr[d + 1] = ptr[d] + i.size
        if progress is not None:
            progress.update(1)
    return ptr, np.concatenate(idx).astype(np.int64), np.concatenate(frac).astype(float)
