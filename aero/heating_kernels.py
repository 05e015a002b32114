"""Numba kernels of the aerothermal model: arrays and floats only, nothing from the project.

Notation (float64 arrays unless said otherwise; SI units)

``w`` (F,)
    Newtonian impact weight of each face, ``(n.v)^2`` on windward faces, 0 on shadowed ones, so
    that the surface pressure coefficient is ``Cp = Cp_max * w``.
``x`` (F,)
    Running length from the stagnation point (m), ``r`` (F,) distance of the face from the
    stagnation streamline (m).
``order`` (F,) int64, ``pred`` (F,) int64
    Faces in increasing running length, and each face's predecessor on its path from the
    stagnation face (``-1`` for the stagnation face and faces the path never reaches).

The physics is documented in :mod:`aeroshell.aero.heating` and ``docs/heating.md``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: Regime codes.
LAMINAR = 0
TURBULENT = 1
AUTO = 2


@njit(cache=True, fastmath=True)
def sutton_graves(rho, v, rn, k):
    """Stagnation-point convective heat flux ``k sqrt(rho/rn) v^3`` (W/m^2)."""
    return k * math.sqrt(rho / rn) * v * v * v


@njit(cache=True, fastmath=True)
def table_interp(xs, ys, x):
    """Piecewise-linear ``y(x)`` on increasing ``xs``; 0 below ``xs[0]``, ``ys[-1]`` above."""
    n = xs.shape[0]
    if x < xs[0]:
        return 0.0
    if x >= xs[n - 1]:
        return ys[n - 1]
    j = 0
    while xs[j + 1] <= x:
        j += 1
    t = (x - xs[j]) / (xs[j + 1] - xs[j])
    return ys[j] + t * (ys[j + 1] - ys[j])


@njit(cache=True, fastmath=True)
def sutherland(t, mu0, t0, s):
    """Sutherland viscosity ``mu0 (t/t0)^1.5 (t0 + s)/(t + s)`` (Pa s)."""
    y = t / t0
    return mu0 * y * math.sqrt(y) * (t0 + s) / (t + s)


@njit(cache=True, fastmath=True)
def _segment(x1, x2, g1, g2):
    """Integral of ``g`` from ``x1`` to ``x2`` for ``g`` a power of ``x`` through both ends
    (exact for the ``s^3`` growth near the stagnation point); trapezoidal otherwise."""
    if x1 > 0.0 and x2 > x1 * (1.0 + 1e-9) and g1 > 0.0 and g2 > 0.0:
        n = math.log(g2 / g1) / math.log(x2 / x1)
        if n > -0.9 and n < 8.0:
            return (x2 * g2 - x1 * g1) / (n + 1.0)
    return 0.5 * (g1 + g2) * (x2 - x1)


@njit(cache=True, fastmath=True)
def accumulate(order, pred, x, g, root_n):
    """``I[f] = I[pred[f]] + int_{x[pred[f]]}^{x[f]} g ds`` along the path tree: the integral of
    ``g`` from the stagnation point, power-law rule per segment (:func:`_segment`). A root of
    the tree
    (``pred = -1``, a face next to the stagnation point) gets ``g x / (root_n + 1)``, the
    integral from 0 to ``x`` of ``g ~ s^root_n``, its growth away from the stagnation point
    (``u_e ~ s``, ``r ~ s``: 3 for the Lees integrand, 2.25 for the turbulent one)."""
    nf = order.shape[0]
    out = np.zeros(nf)
    for k in range(nf):
        f = order[k]
        p = pred[f]
        if p >= 0:
            out[f] = out[p] + _segment(x[p], x[f], g[p], g[f])
        else:
            out[f] = g[f] * x[f] / (root_n + 1.0)
    return out


@njit(cache=True, fastmath=True)
def straighten(order, pred, centroids, normals, x, hops, max_chord, min_cos):
    """Shorten graph paths: each face (in increasing ``x``) takes the best of its ``hops``
    nearest ancestors ``a`` within ``max_chord`` (m) whose normal is within ``acos(min_cos)``
    of the face's (so that the chord is within ``(angle)^2/24`` of the arc),
    ``x = x_a + |c - c_a|`` (the tree ``pred`` is kept, so integrals along it keep short
    segments). Removes
    the zig-zag excess of a graph distance (second-order chord error on curved surfaces).
    Modifies ``x`` in place."""
    nf = order.shape[0]
    for k in range(nf):
        f = order[k]
        a = pred[f]
        best = x[f]
        n = 0
        while a >= 0 and n < hops:
            dx = centroids[f, 0] - centroids[a, 0]
            dy = centroids[f, 1] - centroids[a, 1]
            dz = centroids[f, 2] - centroids[a, 2]
            chord = math.sqrt(dx * dx + dy * dy + dz * dz)
            cosn = (normals[f, 0] * normals[a, 0] + normals[f, 1] * normals[a, 1]
                    + normals[f, 2] * normals[a, 2])
            if chord > max_chord or cosn < min_cos:
                break
            d = x[a] + chord
            if d < best:
                best = d
            a = pred[a]
            n += 1
        x[f] = best


@njit(cache=True, fastmath=True)
def edge_state(w, x, d_sonic, p_inf, q_inf, p_0, h_0, gamma, cp_max):
    """Edge pressure (Pa) and velocity (m/s) of every face: ``(p_e, u_e)``.

    Newtonian: ``p_e = p_inf + Cp_max w q_inf``, ``u_e`` by isentropic expansion of a perfect
    gas from the stagnation state ``(p_0, H_0)``, ``h_e = H_0 (p_e/p_0)^((gamma-1)/gamma)``.
    Sonic corner (faces with ``d_sonic >= 0``): ``u_e`` is the larger of the Newtonian value
    and ``u* x/(x + d_sonic)``, ``u*^2 = 2 (gamma-1)/(gamma+1) H_0`` (sonic on the sonic line,
    ``d_sonic = 0``; 0 at the stagnation point, ``x = 0``), and then ``p_e = p_0 (1 - u_e^2 /
    (2 H_0))^(gamma/(gamma-1))``.
    """
    nf = w.shape[0]
    ex = (gamma - 1.0) / gamma
    u_star = math.sqrt(2.0 * (gamma - 1.0) / (gamma + 1.0) * h_0)
    pe = np.empty(nf)
    ue = np.empty(nf)
    for i in range(nf):
        p = p_inf + cp_max * w[i] * q_inf
        ratio = min(p / p_0, 1.0)
        h_e = h_0 * ratio ** ex
        u = math.sqrt(max(2.0 * (h_0 - h_e), 0.0))
        d = d_sonic[i]
        if d >= 0.0 and w[i] > 0.0 and x[i] + d > 0.0:
            u_lin = u_star * x[i] / (x[i] + d)
            if u_lin > u:
                u = u_lin
                p = p_0 * (1.0 - 0.5 * u * u / h_0) ** (1.0 / ex)
        pe[i] = p
        ue[i] = u
    return pe, ue


@njit(cache=True, fastmath=True)
def face_heating(w, x, r, order, pred, rho, v, t_inf, gas_r, gamma, cp_max, t_wall,
                 prandtl, rn_eff, k_sg, mu0, t0, s_mu, regime, re_theta_crit, hot_wall,
                 d_sonic, q, q_lam, q_turb, re_theta):
    """Heat flux of every face at one condition (writes ``q``, ``q_lam``, ``q_turb``,
    ``re_theta``; W/m^2 and -). Returns the stagnation heat flux (W/m^2).

    Edge state: ``p_e = p_inf + Cp_max w q_inf``; isentropic expansion from the stagnation
    state (``p_0 = p_inf + Cp_max q_inf``, total enthalpy ``H_0``) of a perfect gas of ratio
    ``gamma`` and gas constant ``gas_r``. Laminar: Sutton-Graves at the stagnation point times
    the Lees local-similarity distribution along the path tree. Turbulent: Eckert reference
    enthalpy flat plate over the equivalent length of the axisymmetric analogue (the
    running-length integral of ``rho* u_e mu*^1/4 r^5/4``, Mangler-consistent: ``x/2.25`` on a
    cone); the laminar momentum thickness for ``Re_theta`` over the Lees equivalent length.
    ``regime``: 0 laminar, 1 turbulent, 2 turbulent where the laminar momentum-thickness
    Reynolds number reaches ``re_theta_crit``.

    ``d_sonic`` (F,): distance (m) of each face from the sonic line of the subsonic forebody
    (the corner, or where the Newtonian pressure falls to sonic), negative for the Newtonian
    edge state. Where it is >= 0 (sonic-corner edge model) the edge velocity is the larger of
    the Newtonian one and the ramp ``u* x / (x + d_sonic)`` from 0 at the stagnation point to
    sonic on the sonic line, the pressure from the isentropic relation ``p_e = p_0 (1 - u_e^2
    / (2 H_0))^(gamma/(gamma-1))``.
    """
    nf = w.shape[0]
    cp = gamma * gas_r / (gamma - 1.0)
    p_inf = rho * gas_r * t_inf
    q_inf = 0.5 * rho * v * v
    h_0 = cp * t_inf + 0.5 * v * v
    h_w = cp * t_wall
    p_0 = p_inf + cp_max * q_inf
    rho_0 = p_0 / (gas_r * h_0 / cp)
    beta = math.sqrt(2.0 * (p_0 - p_inf) / rho_0) / rn_eff
    q_0 = sutton_graves(rho, v, rn_eff, k_sg)
    if hot_wall:
        q_0 *= max(1.0 - h_w / h_0, 0.0)
    pr23 = prandtl ** (-2.0 / 3.0)
    rec = prandtl ** (1.0 / 3.0)
    # edge state and Lees integrand
    pe, ue = edge_state(w, x, d_sonic, p_inf, q_inf, p_0, h_0, gamma, cp_max)
    g = np.empty(nf)
    for i in range(nf):
        g[i] = pe[i] * ue[i] * r[i] * r[i] if w[i] > 0.0 else 0.0
    lees = accumulate(order, pred, x, g, 3.0)
    # turbulent axisymmetric analogue: equivalent flat-plate length
    # x_eq = int rho* u_e mu*^(1/4) r^(5/4) ds / (rho* u_e mu*^(1/4) r^(5/4))
    gt = np.zeros(nf)
    for i in range(nf):
        if w[i] > 0.0 and ue[i] > 0.0:
            u = ue[i]
            h_e = h_0 - 0.5 * u * u
            h_ref = 0.28 * h_e + 0.5 * h_w + 0.22 * (h_e + rec * 0.5 * u * u)
            t_ref = h_ref / cp
            gt[i] = (pe[i] / (gas_r * t_ref) * u * math.sqrt(math.sqrt(
                sutherland(t_ref, mu0, t0, s_mu))) * r[i] * math.sqrt(math.sqrt(r[i])))
    turb_int = accumulate(order, pred, x, gt, 2.25)
    norm = 1.0 / math.sqrt(2.0 * p_0 * beta)
    for i in range(nf):
        if w[i] <= 0.0:
            q[i] = 0.0
            q_lam[i] = 0.0
            q_turb[i] = 0.0
            re_theta[i] = 0.0
            continue
        u = ue[i]
        p = pe[i]
        if pred[i] >= 0 and lees[i] > 0.0:
            ql = q_0 * p * u * r[i] / math.sqrt(2.0 * lees[i]) * norm
        else:  # the faces around the stagnation point
            ql = q_0
        h_e = h_0 - 0.5 * u * u
        t_e = h_e / cp
        qt = 0.0
        rt = 0.0
        x_t = turb_int[i] / gt[i] if gt[i] > 0.0 else x[i]
        x_l = lees[i] / g[i] if g[i] > 0.0 else x[i]
        if x_t > 0.0 and u > 0.0:
            h_aw = h_e + rec * 0.5 * u * u
            h_ref = 0.28 * h_e + 0.5 * h_w + 0.22 * h_aw
            t_ref = h_ref / cp
            rho_ref = p / (gas_r * t_ref)
            mu_ref = sutherland(t_ref, mu0, t0, s_mu)
            re_x = rho_ref * u * x_t / mu_ref
            qt = 0.0296 * pr23 * rho_ref * u * max(h_aw - h_w, 0.0) * re_x ** (-0.2)
            theta = 0.664 * x_l / math.sqrt(rho_ref * u * x_l / mu_ref)
            rho_e = p / (gas_r * t_e)
            rt = rho_e * u * theta / sutherland(t_e, mu0, t0, s_mu)
        q_lam[i] = ql
        q_turb[i] = qt
        re_theta[i] = rt
        if regime == LAMINAR or (regime == AUTO and rt < re_theta_crit):
            q[i] = ql
        else:
            q[i] = max(ql, qt)
    return q_0


@njit(cache=True, fastmath=True)
def grid_heating(w, x, r, order, pred, rhos, vs, cp_maxs, t_inf, gas_r, gamma, t_wall,
                 prandtl, rn_eff, k_sg, mu0, t0, s_mu, regime, re_theta_crit, hot_wall,
                 d_sonic):
    """:func:`face_heating` over the grid ``rhos x vs`` (``cp_maxs`` per speed).

    Uses the exact density scaling of the relations at a fixed speed (the edge state depends
    on the speed only): ``q_0 ~ rho^0.5`` with the Lees distribution independent of
    density, ``q_turb ~ rho^0.8``, ``Re_theta ~ rho^0.5``; one full solution per speed.

    Returns ``(R, V, 3)``: stagnation heat flux, peak heat flux (W/m^2) and the face of the
    peak (as a float index).
    """
    nr = rhos.shape[0]
    nv = vs.shape[0]
    nf = w.shape[0]
    out = np.empty((nr, nv, 3))
    q = np.empty(nf)
    ql = np.empty(nf)
    qt = np.empty(nf)
    rt = np.empty(nf)
    for j in range(nv):
        q01 = face_heating(w, x, r, order, pred, 1.0, vs[j], t_inf, gas_r, gamma,
                           cp_maxs[j], t_wall, prandtl, rn_eff, k_sg, mu0, t0, s_mu, regime,
                           re_theta_crit, hot_wall, d_sonic, q, ql, qt, rt)
        for i in range(nf):
            ql[i] = ql[i] / q01
        for k in range(nr):
            s = rhos[k]
            q0 = q01 * math.sqrt(s)
            s8 = s ** 0.8
            crit = re_theta_crit / math.sqrt(s)
            best = -1.0
            face = 0
            for i in range(nf):
                lam = q0 * ql[i]
                if regime == LAMINAR or (regime == AUTO and rt[i] < crit):
                    v = lam
                else:
                    v = max(lam, qt[i] * s8)
                if v > best:
                    best = v
                    face = i
            out[k, j, 0] = q0
            out[k, j, 1] = best
            out[k, j, 2] = face
    return out


@njit(cache=True, fastmath=True)
def bilinear(xs, ys, table, x, y):
    """Bilinear interpolation of ``table[i, j]`` at ``(xs[i], ys[j])`` (uniform, increasing
    grids), extrapolated linearly outside them."""
    nx = xs.shape[0]
    ny = ys.shape[0]
    dx = (xs[nx - 1] - xs[0]) / (nx - 1)
    dy = (ys[ny - 1] - ys[0]) / (ny - 1)
    fx = (x - xs[0]) / dx
    fy = (y - ys[0]) / dy
    i = min(max(int(math.floor(fx)), 0), nx - 2)
    j = min(max(int(math.floor(fy)), 0), ny - 2)
    tx = fx - i
    ty = fy - j
    a = table[i, j] + tx * (table[i + 1, j] - table[i, j])
    b = table[i, j + 1] + tx * (table[i + 1, j + 1] - table[i, j + 1])
    return a + ty * (b - a)


@njit(cache=True, fastmath=True)
def bilinear_many(xs, ys, table, x, y):
    """:func:`bilinear` at many points (a loop standing in for a trajectory's steps)."""
    out = np.empty(x.shape[0])
    for k in range(x.shape[0]):
        out[k] = bilinear(xs, ys, table, x[k], y[k])
    return out
