"""Table lookups of the 3-DOF kernel (numba; arrays and floats only, no project imports):
the atmosphere (cubic Hermite in ln rho, ln p, T on a uniform altitude grid, exponential
beyond both ends), 1-D and 2-D interpolation from a remembered index, and the heating grid
(ln q over ln rho, ln V, bilinear with linear extrapolation). :mod:`aeroshell.trajectory.eom`
inlines them into its right-hand side (callers outside the kernel import them from here).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: fastmath without the no-NaN / no-Inf assumptions: the kernel tests NaN (events not yet
#: fired, failed steps) and Inf (the hypersonic-limit Mach row), which full fastmath removes.
_FM = {"nsz", "arcp", "contract", "afn", "reassoc"}


@njit(cache=True, fastmath=_FM, inline="always")
def _hermite(atm, i, u, dh, c):
    """Cubic Hermite interpolation of column ``c`` (values) and ``c + 1`` (their derivatives
    d/dh) of ``atm`` between rows ``i`` and ``i + 1``, at the fraction ``u`` of a step ``dh``."""
    u2 = u * u
    u3 = u2 * u
    return ((2.0 * u3 - 3.0 * u2 + 1.0) * atm[i, c] + (u3 - 2.0 * u2 + u) * dh * atm[i, c + 1]
            + (-2.0 * u3 + 3.0 * u2) * atm[i + 1, c] + (u3 - u2) * dh * atm[i + 1, c + 1])


@njit(cache=True, fastmath=_FM)
def atm_eval(h, atm, atmp, out):
    """Density, pressure, temperature, ln density at altitude ``h`` (m) into ``out[0:4]``.

    ``atm``: (n, 6) rows ``ln rho, dln rho/dh, ln p, dln p/dh, T, dT/dh`` on the grid
    ``h0 + i dh``; ``atmp``: ``h0, dh, n, slope_rho_top, slope_p_top, slope_rho_bottom,
    slope_p_bottom`` (d ln / dh beyond the ends; T held at the end value)."""
    h0 = atmp[0]
    dh = atmp[1]
    n = int(atmp[2])
    s = (h - h0) / dh
    if s <= 0.0:
        x = h - h0
        out[3] = atm[0, 0] + atmp[5] * x
        out[0] = math.exp(out[3])
        out[1] = math.exp(atm[0, 2] + atmp[6] * x)
        out[2] = atm[0, 4]
        return
    if s >= n - 1:
        x = h - (h0 + (n - 1) * dh)
        out[3] = atm[n - 1, 0] + atmp[3] * x
        out[0] = math.exp(out[3])
        out[1] = math.exp(atm[n - 1, 2] + atmp[4] * x)
        out[2] = atm[n - 1, 4]
        return
    i = int(s)
    out[3] = _hermite(atm, i, s - i, dh, 0)
    out[0] = math.exp(out[3])
    out[1] = math.exp(_hermite(atm, i, s - i, dh, 2))
    out[2] = _hermite(atm, i, s - i, dh, 4)


@njit(cache=True, fastmath=_FM, inline="always")
def atm_rho_t(h, atm, atmp, out):
    """:func:`atm_eval` without the pressure (the right-hand side does not need it): density,
    -, temperature, ln density into ``out``."""
    h0 = atmp[0]
    dh = atmp[1]
    n = int(atmp[2])
    s = (h - h0) / dh
    if s <= 0.0:
        out[3] = atm[0, 0] + atmp[5] * (h - h0)
        out[2] = atm[0, 4]
    elif s >= n - 1:
        out[3] = atm[n - 1, 0] + atmp[3] * (h - (h0 + (n - 1) * dh))
        out[2] = atm[n - 1, 4]
    else:
        i = int(s)
        out[3] = _hermite(atm, i, s - i, dh, 0)
        out[2] = _hermite(atm, i, s - i, dh, 4)
    out[0] = math.exp(out[3])


@njit(cache=True)
def atm_eval_many(h, atm, atmp):
    """:func:`atm_eval` over an array of altitudes: (n, 3) density, pressure, temperature."""
    res = np.empty((h.size, 3))
    tmp = np.empty(4)
    for k in range(h.size):
        atm_eval(h[k], atm, atmp, tmp)
        res[k, 0] = tmp[0]
        res[k, 1] = tmp[1]
        res[k, 2] = tmp[2]
    return res


@njit(cache=True, inline="always")
def runtime_int(k):
    """``k`` typed as a plain int64. numba types a constant integer argument (a table index
    such as ``H_MACH``, a row number) as that literal value and compiles the called function
    once per value: eight compiles of :func:`_hunt` and three each of ``eom._track`` and
    ``eom._refine``, 2.5 s of a cold start. ``k + 0`` has the same value and one type."""
    return k + 0


@njit(cache=True, fastmath=_FM)
def _hunt(x, grid, mem, k):
    """The index ``lo`` with ``grid[lo] <= x < grid[lo + 1]`` (ascending ``grid``, x inside),
    walked from the index this lookup found last (``mem[k]``, an int64 array, kept there for
    the next call). The condition has one solution in a non-decreasing grid, so the index,
    and every value interpolated with it, is the one a bisection finds whatever the starting
    index; a flight's state moves a node or less per evaluation, so the walk is mostly no
    step at all, where a bisection took log2(n) unpredictable branches. Called, not inlined
    like the lookups around it: inlined at the kernel's eight lookups, its two loops took the
    kernel's first compile from 13 s to 19 s of CPU, for no speed."""
    n = grid.size
    lo = mem[k]
    if lo < 0 or lo > n - 2:
        lo = 0
    if grid[lo] <= x:
        while grid[lo + 1] <= x:
            lo += 1
    else:
        while lo > 0 and grid[lo] > x:
            lo -= 1
    mem[k] = lo
    return lo


@njit(cache=True, fastmath=_FM, inline="always")
def _seg_h(x, grid, mem, k):
    """Index i and weight w of ``x`` in the ascending ``grid`` (clamped at both ends; a last
    node ``inf`` is reached linearly in 1/x), the index found by :func:`_hunt` from
    ``mem[k]``."""
    n = grid.size
    if n == 1 or x <= grid[0]:
        return 0, 0.0
    if x >= grid[n - 1]:
        return n - 2, 1.0
    lo = _hunt(x, grid, mem, runtime_int(k))
    hi = lo + 1
    g1 = grid[hi]
    if math.isinf(g1):
        return lo, 1.0 - grid[lo] / x
    return lo, (x - grid[lo]) / (g1 - grid[lo])


@njit(cache=True, fastmath=_FM, inline="always")
def interp1_h(x, grid, vals, mem, k):
    """Linear interpolation of ``vals`` over ``grid`` (see :func:`_seg_h`)."""
    if grid.size == 1:
        return vals[0]
    i, w = _seg_h(x, grid, mem, k)
    return vals[i] + w * (vals[i + 1] - vals[i])


@njit(cache=True, fastmath=_FM, inline="always")
def _interp2_h(x, y, gx, gy, v, mem, kx, ky):
    """Bilinear in (x over gx, y over gy), both clamped (see :func:`_seg_h`)."""
    if gx.size == 1:
        i, wx = 0, 0.0
    else:
        i, wx = _seg_h(x, gx, mem, kx)
    if gy.size == 1:
        j, wy = 0, 0.0
    else:
        j, wy = _seg_h(y, gy, mem, ky)
    i1 = i + 1 if gx.size > 1 else i
    j1 = j + 1 if gy.size > 1 else j
    a = v[i, j] + wy * (v[i, j1] - v[i, j])
    b = v[i1, j] + wy * (v[i1, j1] - v[i1, j])
    return a + wx * (b - a)


@njit(cache=True, fastmath=_FM, inline="always")
def _lin_extrap_seg_h(x, grid, mem, k):
    """Index and (unclamped) weight for linear interpolation with linear extrapolation."""
    n = grid.size
    if n == 1:
        return 0, 0.0
    if x <= grid[1]:
        lo = 0
    elif x >= grid[n - 2]:
        lo = n - 2
    else:
        lo = _hunt(x, grid, mem, runtime_int(k))
    return lo, (x - grid[lo]) / (grid[lo + 1] - grid[lo])


@njit(cache=True, fastmath=_FM, inline="always")
def heat_rate_ln_h(x, v, hr, hv, hq, mem, kr, kv):
    """:func:`heat_rate_ln` with remembered indices (the same result)."""
    y = math.log(v)
    i, wx = _lin_extrap_seg_h(x, hr, mem, kr)
    j, wy = _lin_extrap_seg_h(y, hv, mem, kv)
    i1 = i + 1 if hr.size > 1 else i
    j1 = j + 1 if hv.size > 1 else j
    a = hq[i, j] + wy * (hq[i, j1] - hq[i, j])
    b = hq[i1, j] + wy * (hq[i1, j1] - hq[i1, j])
    return math.exp(a + wx * (b - a))


@njit(cache=True, fastmath=_FM)
def heat_rate(rho, v, hr, hv, hq, rho_min):
    """Heat flux (W/m^2): exp of the bilinear (linearly extrapolated) ln q over (ln rho, ln V)
    (:func:`heat_rate_ln_h`, for one call: no index to remember)."""
    if rho < rho_min or v <= 0.0:
        return 0.0
    return heat_rate_ln_h(math.log(rho), v, hr, hv, hq, np.zeros(2, np.int64), 0, 1)


@njit(cache=True, fastmath=_FM)
def interp1(x, grid, vals):
    """Linear interpolation of ``vals`` over ``grid`` (:func:`interp1_h`, for one call)."""
    return interp1_h(x, grid, vals, np.zeros(1, np.int64), 0)
