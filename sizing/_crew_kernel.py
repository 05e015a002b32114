"""The crew limit's levels and the time a deceleration history spends above them (numba;
arrays and floats only, no project imports).

:func:`crew_levels` and :func:`time_above_sorted` are the loops behind
:func:`aeroshell.sizing.constraints.crew_deceleration` (and the second behind
:func:`aeroshell.sizing.constraints.time_above`). Their numbers are numpy's array form's bit
for bit, since the optimiser compares them (so its optima do not move;
``tests/unit/test_sizing_constraints.py`` holds both):

* the levels are ``np.unique`` of the curve's levels, ``np.linspace(0, gmax, n)[1:]`` (numpy's
  arithmetic: ``i * (gmax / (n - 1)) + 0``, the last exactly ``gmax``) and ``gmax (1 - 1e-9)``,
  kept below the peak and at most the curve's top;
* a segment's time above a level is the array form's cell: its duration ``dt`` when both ends
  are above, ``0 * dt`` when neither is, and ``(a if a > 0 else -b) / (a - b) * dt`` when one
  is (``a``, ``b`` the ends less the level; ``-b / (a - b)`` is ``b / (b - a)`` exactly);
* each level's total is ``np.sum`` of its row of cells: numpy's pairwise order
  (``numpy/_core/src/umath/loops_utils.h.src``: in order below eight cells; up to 128 in eight
  interleaved accumulators, combined ``((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))``,
  the rest added in order; a longer run split at ``n // 2`` less its remainder by eight, the
  halves added), after numpy's start value 0.

How it is faster than the array form (and the kernel it replaces, which filled the whole
levels x segments array, a division a cell, for numpy to sum): the levels are sorted, so a
segment's cells are its duration for the levels below its lower end, crossings between its
ends and zero above; each sample's place among the levels is walked from the previous one's,
and only the crossings divide. The segments are added for all the levels at once, the levels
being the vector lanes: each lane adds in numpy's order, so vector code keeps the bits. A
block's first eight cells are added onto zeros and the zeros above a segment are not added
(``0.0 + x`` and ``x + 0.0`` are ``x`` for the non-negative cells and sums). That short cut
needs finite samples and levels and times that do not decrease; any other history takes every
cell from the full formula (the same sums). No (levels x segments) array is made. Compiled
without fast-math; from an empty cache the two kernels compile in 3-4 s (the form before in
about 1 s: ``aeroshell.precompile``'s crew group).
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: numpy's pairwise block: up to this many cells are summed in eight accumulators.
PAIRWISE_BLOCK = 128


@njit(cache=True, error_model="numpy")
def _crossing(a, b, d):
    """The time above a level of a segment of duration ``d`` whose ends are ``a`` and ``b``
    above it, one of them above and one not (``-b / (a - b)`` is ``b / (b - a)`` exactly)."""
    return (a if a > 0.0 else -b) / (a - b) * d


@njit(cache=True, error_model="numpy")
def _cells(i, t, g, levels, row):
    """Segment ``i``'s cells for every level into ``row``, by the array form's formula."""
    d = t[i + 1] - t[i]
    for k in range(levels.size):
        a = g[i] - levels[k]
        b = g[i + 1] - levels[k]
        part = _crossing(a, b, d)
        above = d if b > 0.0 else part  # a > 0: wholly above, or falling through
        below = part if b > 0.0 else 0.0 * d  # a <= 0: rising through, or wholly below
        row[k] = above if a > 0.0 else below


@njit(cache=True, error_model="numpy")
def _combine(acc, nl):
    """numpy's eight accumulators into one: ``acc[8] = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) +
    (r6 + r7))`` for every level."""
    for k in range(nl):
        acc[8, k] = ((acc[0, k] + acc[1, k]) + (acc[2, k] + acc[3, k])) + \
            ((acc[4, k] + acc[5, k]) + (acc[6, k] + acc[7, k]))


@njit(cache=True, error_model="numpy")
def time_above_sorted(t, g, levels):
    """Seconds the samples ``g(t)`` spend above each of ``levels`` (ascending), linear
    between samples: each level's ``np.sum`` of the array form's cells, bit for bit."""
    nl = levels.size
    ns = max(t.size - 1, 0)
    out = np.zeros(nl)
    if ns == 0 or nl == 0:
        return out
    short = True
    for i in range(ns + 1):
        if not (np.isfinite(g[i]) and np.isfinite(t[i])):
            short = False
    for i in range(ns):
        if not t[i + 1] >= t[i]:
            short = False
    for k in range(nl):
        if not np.isfinite(levels[k]):
            short = False
    place = np.zeros(ns + 1, np.int64)  # levels below each sample (searchsorted, left)
    if short:
        p = 0
        for i in range(ns + 1):
            x = g[i]
            while p > 0 and levels[p - 1] >= x:
                p -= 1
            while p < nl and levels[p] < x:
                p += 1
            place[i] = p
    # numpy recurses over the halves; this walks the same tree with a stack (numba does not
    # load a self-recursive function from its cache). A frame: its first segment, its
    # length, and 0 (new), 1 (left half pending) or 2 (right half pending, left[f] its sum)
    depth, m = 1, ns
    while m > PAIRWISE_BLOCK:
        m -= m // 2 - (m // 2) % 8
        depth += 1
    los = np.empty(depth, np.int64)
    lens = np.empty(depth, np.int64)
    stage = np.empty(depth, np.int64)
    left = np.empty((depth, nl))
    acc = np.empty((9, nl))
    row = np.empty(nl)
    los[0], lens[0], stage[0] = 0, ns, 0
    sp = 1
    while sp > 0:
        f = sp - 1
        if lens[f] > PAIRWISE_BLOCK:
            stage[f] = 1
            half = lens[f] // 2 - (lens[f] // 2) % 8
            los[sp], lens[sp], stage[sp] = los[f], half, 0
            sp += 1
            continue
        # a block: its first eight segments start the accumulators acc[0..7] (the short
        # cut's onto zeros), the next ones add onto acc[q % 8], combined into acc[8] after
        # the last multiple of eight, the rest added onto that; a block under eight adds its
        # segments onto acc[8] = 0
        lo, n = los[f], lens[f]
        m = n - n % 8
        j0, j1 = (8, 9) if n < 8 else (0, 8) if short else (0, 0)
        for j in range(j0, j1):  # zeros to add onto (the short cut's cells: module doc)
            for k in range(nl):
                acc[j, k] = 0.0
        for q in range(n):
            if n >= 8 and q == m:
                _combine(acc, nl)
            j = 8 if (n < 8 or q >= m) else q % 8
            i = lo + q
            d = t[i + 1] - t[i]
            if short:
                p0 = min(place[i], place[i + 1])
                p1 = max(place[i], place[i + 1])
                for k in range(p0):
                    acc[j, k] += d
                for k in range(p0, p1):  # the crossings
                    acc[j, k] += _crossing(g[i] - levels[k], g[i + 1] - levels[k], d)
            else:
                _cells(i, t, g, levels, row)
                if n >= 8 and q < 8:
                    for k in range(nl):
                        acc[j, k] = row[k]
                else:
                    for k in range(nl):
                        acc[j, k] += row[k]
        if n >= 8 and m == n:
            _combine(acc, nl)
        sp -= 1
        while sp > 0:  # hand the sum up: a left half waits for its right one
            f = sp - 1
            if stage[f] == 1:
                for k in range(nl):
                    left[f, k] = acc[8, k]
                stage[f] = 2
                half = lens[f] // 2 - (lens[f] // 2) % 8
                los[sp], lens[sp], stage[sp] = los[f] + half, lens[f] - half, 0
                sp += 1
                break
            for k in range(nl):
                acc[8, k] = left[f, k] + acc[8, k]
            sp -= 1
    for k in range(nl):
        out[k] = 0.0 + acc[8, k]
    return out


@njit(cache=True, error_model="numpy")
def crew_levels(curve_g, gmax, n_grid):
    """The levels the crew limit is checked at, ascending: ``np.unique`` of ``curve_g``,
    ``np.linspace(0.0, gmax, n_grid)[1:]`` and ``gmax * (1 - 1e-9)``, those below ``gmax``
    and at most ``max(curve_g)`` (``gmax`` finite, ``n_grid`` >= 2, ``curve_g`` finite)."""
    nc = curve_g.size
    v = np.empty(nc + n_grid)
    for i in range(nc):
        v[i] = curve_g[i]
    step = gmax / (n_grid - 1)
    for i in range(1, n_grid - 1):
        if step == 0.0:  # numpy's branch for a step that underflows: divide, then scale
            v[nc + i - 1] = float(i) / (n_grid - 1) * gmax + 0.0
        else:
            v[nc + i - 1] = float(i) * step + 0.0
    v[nc + n_grid - 2] = gmax
    v[nc + n_grid - 1] = gmax * (1.0 - 1.0e-9)
    for i in range(1, v.size):  # insertion sort: the grid is in order, the curve's few not
        x = v[i]
        j = i - 1
        while j >= 0 and v[j] > x:
            v[j + 1] = v[j]
            j -= 1
        v[j + 1] = x
    top = -np.inf
    for i in range(nc):
        top = max(top, curve_g[i])
    out = np.empty(v.size)
    n = 0
    for i in range(v.size):
        x = v[i]
        if (i == 0 or x != v[i - 1]) and x < gmax and x <= top:
            out[n] = x
            n += 1
    return out[:n]
