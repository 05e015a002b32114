"""Numba kernels of the panel solver: arrays and floats only, nothing from the project.

Notation (all arrays C-contiguous float64 unless said otherwise)

``nt`` (3, F)
    Outward unit normals of the faces, one row per component (structure of arrays: the inner
    loops then read contiguous memory and vectorise; ~1.4x faster than ``(F, 3)``).
``g`` (6, F)
    ``A_i n_i`` (rows 0-2, m^2) and ``A_i (r_i x n_i)`` (rows 3-5, m^3): area-weighted normals
    and their moment about the body origin, ``r_i`` the face centroid.
``dirs`` (D, 3)
    Unit freestream directions (air velocity relative to the body).
``occ_ptr`` (D + 1,) int64, ``occ_idx`` (K,) int64, ``occ_frac`` (K,)
    Occlusion, in compressed rows: for direction ``d`` the faces
    ``occ_idx[occ_ptr[d]:occ_ptr[d+1]]`` are hidden from the freestream by the fraction
    ``occ_frac`` of their area (0 < frac <= 1). Faces not listed are fully exposed.

The kernels return sums ``sum_i Cp_i (A n, A r x n)_i`` (6 numbers per condition); the
pressure force is ``-q * sum_i Cp_i A_i n_i``. Faces are walked in chunks (outer loop) and the
conditions inside, so a chunk stays in cache while all conditions use it: on two cores this
serial order beats a ``prange`` over conditions.
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: Faces per cache block.
CHUNK = 2048


@njit(cache=True, fastmath=True)
def newtonian_sums(nt, g, dirs, occ_ptr, occ_idx, occ_frac):
    """Unit-scale Newtonian sums for each direction.

    Returns
    -------
    impact : (D, 6)
        ``sum (n.v)^2 * exposed * (A n, A r x n)`` over windward faces (``n.v < 0``).
        Multiply by ``Cp_max`` (2 for plain Newtonian).
    shadow : (D, 6)
        ``sum shadowed * (A n, A r x n)``: back faces (``n.v >= 0``) and the hidden part of
        windward faces. Multiply by the shadow pressure coefficient.
    """
    nf = nt.shape[1]
    nd = dirs.shape[0]
    impact = np.zeros((nd, 6))
    shadow = np.zeros((nd, 6))
    for f0 in range(0, nf, CHUNK):
        f1 = min(f0 + CHUNK, nf)
        for d in range(nd):
            vx = dirs[d, 0]
            vy = dirs[d, 1]
            vz = dirs[d, 2]
            i0 = 0.0
            i1 = 0.0
            i2 = 0.0
            i3 = 0.0
            i4 = 0.0
            i5 = 0.0
            s0 = 0.0
            s1 = 0.0
            s2 = 0.0
            s3 = 0.0
            s4 = 0.0
            s5 = 0.0
            for i in range(f0, f1):
                c = nt[0, i] * vx + nt[1, i] * vy + nt[2, i] * vz
                cn = min(c, 0.0)
                w = cn * cn
                sh = 1.0 if c >= 0.0 else 0.0
                i0 += w * g[0, i]
                i1 += w * g[1, i]
                i2 += w * g[2, i]
                i3 += w * g[3, i]
                i4 += w * g[4, i]
                i5 += w * g[5, i]
                s0 += sh * g[0, i]
                s1 += sh * g[1, i]
                s2 += sh * g[2, i]
                s3 += sh * g[3, i]
                s4 += sh * g[4, i]
                s5 += sh * g[5, i]
            impact[d, 0] += i0
            impact[d, 1] += i1
            impact[d, 2] += i2
            impact[d, 3] += i3
            impact[d, 4] += i4
            impact[d, 5] += i5
            shadow[d, 0] += s0
            shadow[d, 1] += s1
            shadow[d, 2] += s2
            shadow[d, 3] += s3
            shadow[d, 4] += s4
            shadow[d, 5] += s5
    # occlusion corrections: move the hidden fraction of windward faces to the shadow sums
    for d in range(nd):
        vx = dirs[d, 0]
        vy = dirs[d, 1]
        vz = dirs[d, 2]
        for k in range(occ_ptr[d], occ_ptr[d + 1]):
            i = occ_idx[k]
            c = nt[0, i] * vx + nt[1, i] * vy + nt[2, i] * vz
            if c < 0.0:
                h = occ_frac[k]
                w = c * c * h
                for j in range(3):
                    impact[d, j] -= w * g[j, i]
                    impact[d, 3 + j] -= w * g[3 + j, i]
                    shadow[d, j] += h * g[j, i]
                    shadow[d, 3 + j] += h * g[3 + j, i]
    return impact, shadow


@njit(cache=True, fastmath=True)
def _lookup(table, row, c, scale):
    x = (c + 1.0) * scale
    j = int(x)
    last = table.shape[1] - 2
    if j > last:
        j = last
    if j < 0:
        j = 0
    t = x - j
    return table[row, j] + t * (table[row, j + 1] - table[row, j])


@njit(cache=True, fastmath=True)
def table_sums(nt, g, dirs, cond_dir, cond_row, tables, cp_shadow,
               occ_ptr, occ_idx, occ_frac):
    """Sums for a general local-inclination model given as lookup tables of Cp(n.v).

    Parameters
    ----------
    cond_dir, cond_row : (C,) int64
        Direction index and table row of each condition.
    tables : (R, P)
        ``Cp`` at ``n.v = -1 ... 1`` on ``P`` uniform points (linear interpolation).
    cp_shadow : (C,)
        Pressure coefficient on the hidden part of occluded faces.

    Returns
    -------
    (C, 6)
        ``sum Cp (A n, A r x n)``.
    """
    nf = nt.shape[1]
    nc = cond_dir.shape[0]
    scale = 0.5 * (tables.shape[1] - 1)
    out = np.zeros((nc, 6))
    for f0 in range(0, nf, CHUNK):
        f1 = min(f0 + CHUNK, nf)
        for k in range(nc):
            d = cond_dir[k]
            r = cond_row[k]
            vx = dirs[d, 0]
            vy = dirs[d, 1]
            vz = dirs[d, 2]
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            a3 = 0.0
            a4 = 0.0
            a5 = 0.0
            for i in range(f0, f1):
                c = nt[0, i] * vx + nt[1, i] * vy + nt[2, i] * vz
                cp = _lookup(tables, r, c, scale)
                a0 += cp * g[0, i]
                a1 += cp * g[1, i]
                a2 += cp * g[2, i]
                a3 += cp * g[3, i]
                a4 += cp * g[4, i]
                a5 += cp * g[5, i]
            out[k, 0] += a0
            out[k, 1] += a1
            out[k, 2] += a2
            out[k, 3] += a3
            out[k, 4] += a4
            out[k, 5] += a5
    for k in range(nc):
        d = cond_dir[k]
        r = cond_row[k]
        vx = dirs[d, 0]
        vy = dirs[d, 1]
        vz = dirs[d, 2]
        for m in range(occ_ptr[d], occ_ptr[d + 1]):
            i = occ_idx[m]
            c = nt[0, i] * vx + nt[1, i] * vy + nt[2, i] * vz
            if c < 0.0:
                dcp = occ_frac[m] * (cp_shadow[k] - _lookup(tables, r, c, scale))
                for j in range(3):
                    out[k, j] += dcp * g[j, i]
                    out[k, 3 + j] += dcp * g[3 + j, i]
    return out


@njit(cache=True, fastmath=True)
def face_cp_table(nt, v, tables, row):
    """Per-face Cp from a lookup table for one direction ``v`` (3,) (no occlusion)."""
    nf = nt.shape[1]
    scale = 0.5 * (tables.shape[1] - 1)
    out = np.empty(nf)
    for i in range(nf):
        c = nt[0, i] * v[0] + nt[1, i] * v[1] + nt[2, i] * v[2]
        out[i] = _lookup(tables, row, c, scale)
    return out
