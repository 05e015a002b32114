"""The occlusion cache: a repeated sweep over more directions than the cache holds still
finds directions cached (no LRU thrash), and cached answers equal fresh ones; a convex
triangle soup casts no rays."""

from __future__ import annotations

import numpy as np
import trimesh
from aeroshell.aero import flow, occlusion, panel


def _concave():
    """Two boxes, one shielding the other along x (occlusion is not back-face)."""
    return trimesh.util.concatenate([
        trimesh.creation.box((1, 1, 1)),
        trimesh.creation.box((1, 1, 1)).apply_translation((2.0, 0.25, 0.0))])


def _count_rays(monkeypatch):
    calls = []
    real = occlusion._any_hit

    def counting(mesh, o, d):
        calls.append(len(o))
        return real(mesh, o, d)

    monkeypatch.setattr(occlusion, "_any_hit", counting)
    return calls


def test_sweep_longer_than_the_cache_does_not_thrash(monkeypatch):
    monkeypatch.setattr(occlusion, "_OCC_CACHE_SIZE", 16)
    mesh = _concave()
    calls = _count_rays(monkeypatch)
    alpha = np.radians(np.linspace(-20.0, 20.0, 24))  # 24 directions, 16 fit
    first = panel.sweep(mesh, alpha, model="newtonian", shadow="occlusion")
    n_first = len(calls)
    assert n_first == 24
    again = panel.sweep(mesh, alpha, model="newtonian", shadow="occlusion")
    assert len(calls) - n_first == 24 - 16  # the 16 kept are hits; LRU would miss all 24
    for k in panel.COEFFICIENTS:
        np.testing.assert_array_equal(first[k], again[k])
    assert len(mesh._cache["aeroshell:occlusion"]) == 16


def test_cached_occlusion_equals_fresh(monkeypatch):
    mesh = _concave()
    v = flow.freestream_direction(0.1, 0.05)
    i1, f1 = occlusion.occluded_faces(mesh, v)
    assert i1.size > 0  # the front box hides part of the rear one
    fresh = _concave()
    i2, f2 = occlusion.occluded_faces(fresh, v)
    np.testing.assert_array_equal(i1, i2)
    np.testing.assert_array_equal(f1, f2)


def test_memory_bound_evicts_older_sweeps(monkeypatch):
    mesh = _concave()
    panel.sweep(mesh, np.radians([0.0, 1.0, 2.0]), model="newtonian")
    cache = mesh._cache["aeroshell:occlusion"]
    per = cache.nbytes / len(cache)
    monkeypatch.setattr(occlusion, "_OCC_CACHE_BYTES", int(3.5 * per))
    panel.sweep(mesh, np.radians([5.0, 6.0, 7.0]), model="newtonian")
    assert len(cache) == 3 and cache.nbytes <= 3.5 * per  # the old sweep made room


def test_convex_soup_casts_no_rays(monkeypatch, tmp_path):
    from aeroshell.geometry import shapes

    shapes.pathfinder_like(10.0).build(max_edge=1.5).export(tmp_path / "sc.stl")
    soup = trimesh.load(tmp_path / "sc.stl", process=False)
    calls = _count_rays(monkeypatch)
    panel.sweep(soup, np.radians([-10.0, 0.0, 10.0]), model="newtonian", shadow="occlusion")
    assert calls == []
