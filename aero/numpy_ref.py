"""A plain numpy implementation of the Newtonian sums, for tests and benchmarks.

Same inputs and outputs as :func:`aeroshell.aero.kernels.newtonian_sums`, vectorised over faces and
directions (directions in blocks, so that the ``D x F`` work array stays below ~64 MB).
"""

from __future__ import annotations

import numpy as np


def newtonian_sums(nt, g6, dirs, occ_ptr, occ_idx, occ_frac, block_bytes=64 << 20):
    """See :func:`aeroshell.aero.kernels.newtonian_sums`."""
    normals = nt.T
    g = g6.T  # (F, 6) views
    nf = normals.shape[0]
    nd = dirs.shape[0]
    impact = np.empty((nd, 6))
    shadow = np.empty((nd, 6))
    step = max(1, int(block_bytes // (8 * max(nf, 1))))
    for d0 in range(0, nd, step):
        c = dirs[d0:d0 + step] @ normals.T  # (d, F)
        w = np.minimum(c, 0.0) ** 2
        impact[d0:d0 + step] = w @ g
        shadow[d0:d0 + step] = (c >= 0.0).astype(float) @ g
    for d in range(nd):
        sl = slice(occ_ptr[d], occ_ptr[d + 1])
        i, h = occ_idx[sl], occ_frac[sl]
        c = normals[i] @ dirs[d]
        h = np.where(c < 0.0, h, 0.0)
        impact[d] -= (c * c * h) @ g[i]
        shadow[d] += h @ g[i]
    return impact, shadow
