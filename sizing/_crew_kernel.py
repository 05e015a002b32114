"""The crew limit's time-above-level terms (numba; arrays and floats only, no project
imports).

:func:`time_above_rows` is the loop behind :func:`aeroshell.sizing.constraints.time_above`:
each segment's time above each level, the array code's arithmetic (the same fraction times the
same duration), into one (levels x segments) array in one pass, without the array code's ten
temporaries. The caller sums the rows with numpy, so the totals are numpy's pairwise sums, bit
for bit the array code's: the optimiser's comparisons, and so its optima, are unchanged.
Compiled without fast-math (the fractions' divisions as written).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def time_above_rows(t, g, levels):
    """(levels x segments) seconds each segment of the samples ``g(t)`` spends above each of
    ``levels`` (linear between samples; ``t`` increasing, at least two samples).

    Written without branches, so that the compiler can make vector code of the inner loop
    (at x86-64-v3 it divides four cells at once, ``vdivpd`` on ``ymm``): each cell computes the
    crossing fraction and selects. The values are the array form's bit for bit
    (``tests/unit/test_sizing_constraints.py``): the fraction ``b / (b - a)`` of a segment that
    rises through the level is computed as ``-b / (a - b)``, the same number, since IEEE
    negation is exact (``b - a == -(a - b)`` whenever ``a < b``), so one division serves both
    crossings; ``error_model="numpy"`` lets the unselected cells divide by zero quietly."""
    nl = levels.size
    ns = t.size - 1
    out = np.empty((nl, ns))
    for k in range(nl):
        lv = levels[k]
        for i in range(ns):
            a = g[i] - lv
            b = g[i + 1] - lv
            dt = t[i + 1] - t[i]
            part = (a if a > 0.0 else -b) / (a - b) * dt  # the crossing segment's share
            above = dt if b > 0.0 else part  # a > 0: wholly above, or falling through
            below = part if b > 0.0 else 0.0 * dt  # a <= 0: rising through, or wholly below
            out[k, i] = above if a > 0.0 else below
    return out
