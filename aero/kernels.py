"""Numba kernels of the panel solver: arrays and floats only, nothing from the project.

Imported as ``aeroshell.aero.kernels`` (one import root). numba's on-disk cache keys a
kernel by its source file's time stamp and records the module's name: a cache written when
this module sat in a bare top-level ``aero`` package is refused because this file changed
with the rename (a file left untouched would have reloaded the old entries under the old
name).

Notation (all arrays C-contiguous float64 unless said otherwise)

``nt`` (3, F)
    Outward unit normals of the faces, one row per component (structure of arrays: the inner
    loops then read contiguous memory and vectorise).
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
pressure force is ``-q * sum_i Cp_i A_i n_i``.

How they are laid out, and why
------------------------------
* Faces are cut into fixed **blocks** of :data:`BLOCK` faces; every block sums all
  conditions into its own row of partial sums, and the rows are added in block order at the
  end. The blocks do not depend on the number of threads, so the sums are **bit-identical
  whatever the thread count** (``numba.set_num_threads``); a parallel (``prange`` over blocks)
  and a serial build of the same code are chosen by size (:data:`PARALLEL_MIN` face-conditions)
  so that small cases do not pay the thread start-up.
* Inside a block, faces are walked in **chunks** of :data:`CHUNK` (they stay in L1/L2 cache
  while every condition uses them), and the inner loops run over **per-chunk slices from 0**.
  A loop ``for i in range(f0, f1)`` indexing the full arrays with a signed index that does not
  start at 0 makes LLVM emit gather loads (``vgatherqpd``), microcoded and ~60 cycles per
  face-condition on CPUs or hypervisors with slow gathers; the slice form compiles to plain
  vector loads. ``tests/unit/test_kernel_assembly.py`` checks the assembly for gathers.
* The table lookup of :func:`table_sums` is a data-dependent load, which a vectoriser turns
  into a gather: it runs in its own scalar loop (kept scalar by an exit test that never
  fires), between two vectorised loops (inclination and interpolation weights, computed once
  for consecutive conditions of the same direction; sums).
* Occlusion corrections (sparse, indexed by face) run scalar, without fast-math reassociation
  (so no gathers either).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

#: Faces per cache chunk (inner loops).
CHUNK = 512
#: Faces per block of partial sums (the unit of parallel work; fixed, so the summation order
#: does not depend on the thread count).
BLOCK = 8192
#: Face-conditions (faces x conditions) from which the parallel build is used.
PARALLEL_MIN = 4_000_000


# --------------------------------------------------------------------------------------------
# Newtonian family: impact and shadow sums
# --------------------------------------------------------------------------------------------


@njit(cache=True, fastmath=True)
def _newtonian_block(nt, g, dirs, b0, b1, out):
    """Sums of faces ``b0:b1`` into ``out`` (D, 12): impact (0-5) and shadow (6-11)."""
    nd = dirs.shape[0]
    for f0 in range(b0, b1, CHUNK):
        f1 = min(f0 + CHUNK, b1)
        m = f1 - f0
        n0 = nt[0, f0:f1]
        n1 = nt[1, f0:f1]
        n2 = nt[2, f0:f1]
        g0 = g[0, f0:f1]
        g1 = g[1, f0:f1]
        g2 = g[2, f0:f1]
        g3 = g[3, f0:f1]
        g4 = g[4, f0:f1]
        g5 = g[5, f0:f1]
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
            for i in range(m):
                c = n0[i] * vx + n1[i] * vy + n2[i] * vz
                cn = min(c, 0.0)
                w = cn * cn
                sh = 1.0 if c >= 0.0 else 0.0
                i0 += w * g0[i]
                i1 += w * g1[i]
                i2 += w * g2[i]
                i3 += w * g3[i]
                i4 += w * g4[i]
                i5 += w * g5[i]
                s0 += sh * g0[i]
                s1 += sh * g1[i]
                s2 += sh * g2[i]
                s3 += sh * g3[i]
                s4 += sh * g4[i]
                s5 += sh * g5[i]
            out[d, 0] += i0
            out[d, 1] += i1
            out[d, 2] += i2
            out[d, 3] += i3
            out[d, 4] += i4
            out[d, 5] += i5
            out[d, 6] += s0
            out[d, 7] += s1
            out[d, 8] += s2
            out[d, 9] += s3
            out[d, 10] += s4
            out[d, 11] += s5


@njit(cache=True)
def _reduce_blocks(part):
    """Add the block partial sums in block order: ``(nb, C, n) -> (C, n)``."""
    out = np.zeros((part.shape[1], part.shape[2]))
    for b in range(part.shape[0]):
        for k in range(part.shape[1]):
            for j in range(part.shape[2]):
                out[k, j] += part[b, k, j]
    return out


@njit(cache=True, fastmath=True)
def newtonian_sums_serial(nt, g, dirs):
    """Impact (columns 0-5) and shadow (6-11) sums, no occlusion, one thread: ``(D, 12)``."""
    nf = nt.shape[1]
    nb = (nf + BLOCK - 1) // BLOCK
    part = np.zeros((nb, dirs.shape[0], 12))
    for b in range(nb):
        _newtonian_block(nt, g, dirs, b * BLOCK, min((b + 1) * BLOCK, nf), part[b])
    return _reduce_blocks(part)


@njit(cache=True, fastmath=True, parallel=True)
def newtonian_sums_parallel(nt, g, dirs):
    """As :func:`newtonian_sums_serial`, the blocks spread over the numba threads."""
    nf = nt.shape[1]
    nb = (nf + BLOCK - 1) // BLOCK
    part = np.zeros((nb, dirs.shape[0], 12))
    for b in prange(nb):
        _newtonian_block(nt, g, dirs, b * BLOCK, min((b + 1) * BLOCK, nf), part[b])
    return _reduce_blocks(part)


@njit(cache=True)
def _newtonian_occlusion(nt, g, dirs, occ_ptr, occ_idx, occ_frac, impact, shadow):
    """Move the hidden fraction of windward faces from the impact to the shadow sums
    (sparse; strict floating point so that nothing is reassociated into gathers)."""
    for d in range(dirs.shape[0]):
        vx = dirs[d, 0]
        vy = dirs[d, 1]
        vz = dirs[d, 2]
        for k in range(occ_ptr[d], occ_ptr[d + 1]):
            i = occ_idx[k]
            c = nt[0, i] * vx + nt[1, i] * vy + nt[2, i] * vz
            if c < 0.0:
                h = occ_frac[k]
                w = c * c * h
                for j in range(6):
                    impact[d, j] -= w * g[j, i]
                    shadow[d, j] += h * g[j, i]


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
    if nf * nd >= PARALLEL_MIN and nf > BLOCK:
        s = newtonian_sums_parallel(nt, g, dirs)
    else:
        s = newtonian_sums_serial(nt, g, dirs)
    impact = np.ascontiguousarray(s[:, :6])
    shadow = np.ascontiguousarray(s[:, 6:])
    if occ_idx.shape[0]:
        _newtonian_occlusion(nt, g, dirs, occ_ptr, occ_idx, occ_frac, impact, shadow)
    return impact, shadow


# --------------------------------------------------------------------------------------------
# table models: Cp(n.v) by linear interpolation in a uniform table
# --------------------------------------------------------------------------------------------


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
def _table_block(nt, g, dirs, cond_dir, cond_row, tables, b0, b1, out):
    """Table-model sums of faces ``b0:b1`` into ``out`` (C, 6)."""
    nc = cond_dir.shape[0]
    scale = 0.5 * (tables.shape[1] - 1)
    last = tables.shape[1] - 2
    jb = np.empty(CHUNK, dtype=np.int64)
    tb = np.empty(CHUNK)
    cp = np.empty(CHUNK)
    for f0 in range(b0, b1, CHUNK):
        f1 = min(f0 + CHUNK, b1)
        m = f1 - f0
        n0 = nt[0, f0:f1]
        n1 = nt[1, f0:f1]
        n2 = nt[2, f0:f1]
        g0 = g[0, f0:f1]
        g1 = g[1, f0:f1]
        g2 = g[2, f0:f1]
        g3 = g[3, f0:f1]
        g4 = g[4, f0:f1]
        g5 = g[5, f0:f1]
        for k in range(nc):
            d = cond_dir[k]
            tab = tables[cond_row[k]]
            vx = dirs[d, 0]
            vy = dirs[d, 1]
            vz = dirs[d, 2]
            # 1. inclination and interpolation weights (vectorised), once per direction:
            #    consecutive conditions of one direction (several Mach numbers) share them
            same = k > 0 and cond_dir[k - 1] == d
            for i in range(0 if same else m):
                c = n0[i] * vx + n1[i] * vy + n2[i] * vz
                x = (c + 1.0) * scale
                j = min(max(int(x), 0), last)
                jb[i] = j
                tb[i] = x - j
            # 2. the lookup (scalar: the exit test, never true, keeps the vectoriser, and so
            #    gathers, out of this loop)
            for i in range(m):
                j = jb[i]
                if j < 0:
                    break
                a = tab[j]
                cp[i] = a + tb[i] * (tab[j + 1] - a)
            # 3. the sums (vectorised)
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            a3 = 0.0
            a4 = 0.0
            a5 = 0.0
            for i in range(m):
                p = cp[i]
                a0 += p * g0[i]
                a1 += p * g1[i]
                a2 += p * g2[i]
                a3 += p * g3[i]
                a4 += p * g4[i]
                a5 += p * g5[i]
            out[k, 0] += a0
            out[k, 1] += a1
            out[k, 2] += a2
            out[k, 3] += a3
            out[k, 4] += a4
            out[k, 5] += a5


@njit(cache=True, fastmath=True)
def table_sums_serial(nt, g, dirs, cond_dir, cond_row, tables):
    """Table-model sums (no occlusion), one thread: ``(C, 6)``."""
    nf = nt.shape[1]
    nb = (nf + BLOCK - 1) // BLOCK
    part = np.zeros((nb, cond_dir.shape[0], 6))
    for b in range(nb):
        _table_block(nt, g, dirs, cond_dir, cond_row, tables, b * BLOCK,
                     min((b + 1) * BLOCK, nf), part[b])
    return _reduce_blocks(part)


@njit(cache=True, fastmath=True, parallel=True)
def table_sums_parallel(nt, g, dirs, cond_dir, cond_row, tables):
    """As :func:`table_sums_serial`, the blocks spread over the numba threads."""
    nf = nt.shape[1]
    nb = (nf + BLOCK - 1) // BLOCK
    part = np.zeros((nb, cond_dir.shape[0], 6))
    for b in prange(nb):
        _table_block(nt, g, dirs, cond_dir, cond_row, tables, b * BLOCK,
                     min((b + 1) * BLOCK, nf), part[b])
    return _reduce_blocks(part)


@njit(cache=True)
def _table_occlusion(nt, g, dirs, cond_dir, cond_row, tables, cp_shadow,
                     occ_ptr, occ_idx, occ_frac, out):
    """The hidden fraction of windward faces takes ``cp_shadow`` (sparse, strict fp)."""
    scale = 0.5 * (tables.shape[1] - 1)
    for k in range(cond_dir.shape[0]):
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
                for j in range(6):
                    out[k, j] += dcp * g[j, i]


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
    if nf * nc >= PARALLEL_MIN and nf > BLOCK:
        out = table_sums_parallel(nt, g, dirs, cond_dir, cond_row, tables)
    else:
        out = table_sums_serial(nt, g, dirs, cond_dir, cond_row, tables)
    if occ_idx.shape[0]:
        _table_occlusion(nt, g, dirs, cond_dir, cond_row, tables, cp_shadow,
                         occ_ptr, occ_idx, occ_frac, out)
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


#: The compiled hot kernels (for assembly checks): name -> dispatcher.
HOT_KERNELS = {
    "newtonian_sums_serial": newtonian_sums_serial,
    "newtonian_sums_parallel": newtonian_sums_parallel,
    "table_sums_serial": table_sums_serial,
    "table_sums_parallel": table_sums_parallel,
}
