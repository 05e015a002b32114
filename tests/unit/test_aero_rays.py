"""The threaded embree occlusion query gives the same answers as one thread."""

from __future__ import annotations

import numpy as np
from aeroshell.aero import occlusion
from aeroshell.geometry import shapes


def test_threaded_ray_batches_equal_one_batch(monkeypatch):
    mesh = shapes.IADVehicle(iad_diameter=20.0).build(max_edge=1.0)
    rng = np.random.default_rng(7)
    n = 70_000
    origins = mesh.bounds[0] + rng.random((n, 3)) * (mesh.bounds[1] - mesh.bounds[0])
    dirs = rng.normal(size=(n, 3))
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    monkeypatch.setattr(occlusion, "_RAYS_PER_THREAD", 10**9)  # one batch
    single = occlusion._any_hit(mesh, origins, dirs)
    monkeypatch.setattr(occlusion, "_RAYS_PER_THREAD", 1000)  # split over the pool
    threaded = occlusion._any_hit(mesh, origins, dirs)
    assert 0.05 < single.mean() < 0.95  # a mix of hits and misses
    assert np.array_equal(single, threaded)
