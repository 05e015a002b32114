"""The Apollo final-phase entry guidance (MSL's Entry Terminal Point Controller) inside the
numba flight loop (arrays and floats only; the friendly layer is
:mod:`aeroshell.trajectory.guidance`, the equations and sources are in docs/trajectory.md,
"Guidance").

:func:`fly_guided` flies one segment as :func:`aeroshell.trajectory.eom.integrate` does, in
guidance cycles of ``period`` seconds: at the start of each cycle the guidance reads the
state (navigation is perfect: the guidance sees the true state and the true drag
acceleration), computes a bank command, and the kernel flies the cycle with that bank held
(a zero-order hold; 1 Hz by default, MSL's rate as usually quoted, not verified). The kernel
itself is not touched: each cycle is one call of ``eom.integrate`` with a one-node bank table
(the held command), so a flight without guidance is the kernel's own, bit for bit, and its
compile is unchanged.

The guidance (per cycle; V the planet-relative speed, D the drag acceleration
q CD A / m, hdot = V sin(gamma), R the great-circle range to the target on the reference
sphere, xr the crossrange angle to it, positive with the target to the right):

* **pre-bank** until D exceeds ``D_SENS`` (MSL: 0.2 Earth g): the reference's bank;
* **range control** while V > ``V_HA``: the predicted range
  ``R_p = R_ref + F1 (D - D_ref) + F2 (hdot - hdot_ref)`` and the vertical L/D command
  ``(L/D)_c = (L/D)_ref + K3 (R - R_p) / F3`` (the reference quantities and F1-F3 looked up
  at V, linear, clamped); the bank magnitude ``acos((L/D)_c / (L/D))`` clamped to [0, 180]
  deg; the sign from the lateral logic: a reversal when ``-s xr`` exceeds the deadband
  ``c0 + c2 V^2`` (halved when the command is within ``LIM_MARGIN`` of full lift up or down,
  where the command is also capped to keep some lift towards a target on the lift's side);
  past the target (its bearing more than 90 deg off the heading) full lift down;
* **heading alignment** below ``V_HA``: ``bank = clamp(K_HA atan2(xr, theta), +-BANK_HA)``,
  theta the range angle, to the end of the segment (the decelerator's deployment).

Range control and the lateral logic are Apollo's final phase as its flight software has them
(Comanche 055, ``REENTRY_CONTROL.agc``, pp. 870-873: the predicted range, the command with the
over-control factor 4, the deadband ``KLAT V^2 + LATBIAS`` halved within 15 deg of full lift,
the cap that keeps lift towards a target on the lift's side). Heading alignment is MSL's
phase; its gain and limit, and the deadband's and speeds' defaults, are assumed (see
:class:`aeroshell.trajectory.guidance.Apollo`).
"""

from __future__ import annotations

import math

import numpy as np
from aeroshell.trajectory import eom
from aeroshell.trajectory.eom_tables import _FM, interp1_h, runtime_int
from numba import njit

# reference table columns (rows in ascending speed)
R_V, R_RANGE, R_DRAG, R_HDOT, R_LODV, R_F1, R_F2, R_F3 = range(8)
NREF = 8

# parameter vector
(G_K3, G_C0, G_C2, G_V_HA, G_K_HA, G_BANK_HA, G_D_SENS, G_LAT_T, G_LON_T, G_RADIUS,
 G_LIM_MARGIN, G_SIGN0) = range(12)
NGPAR = 12

# log vector (what the guidance did)
(L_REVERSALS, L_SIGN, L_PHASE, L_CYCLES, L_T_RANGE, L_T_HA, L_XR_RATIO, L_LAST_BANK,
 L_LODV_LAST) = range(9)
NLOG = 9

PH_PREBANK, PH_RANGE, PH_HA = 0, 1, 2


@njit(cache=True, fastmath=_FM)
def target_geometry(lat, lon, psi, lat_t, lon_t):
    """Range angle theta (rad), crossrange angle xr (rad, positive with the target to the
    right of the heading psi) and the target's bearing off the heading (rad, in (-pi, pi])
    from (lat, lon) to (lat_t, lon_t), on a sphere."""
    dlon = lon_t - lon
    sl, cl = math.sin(lat), math.cos(lat)
    st, ct = math.sin(lat_t), math.cos(lat_t)
    x = cl * st - sl * ct * math.cos(dlon)
    yv = ct * math.sin(dlon)
    theta = math.atan2(math.sqrt(x * x + yv * yv), sl * st + cl * ct * math.cos(dlon))
    brg = math.atan2(yv, x)
    d = brg - psi
    while d > math.pi:
        d -= 2.0 * math.pi
    while d <= -math.pi:
        d += 2.0 * math.pi
    xr = math.asin(max(-1.0, min(1.0, math.sin(theta) * math.sin(d))))
    return theta, xr, d


@njit(cache=True, fastmath=_FM)
def _seg(ref, v):
    """Row index i and weight w of speed ``v`` in the reference (ascending speed; clamped at
    both ends), by bisection: the value of column c is ``ref[i, c] + w (ref[i+1, c] - ref[i,
    c])``."""
    n = ref.shape[0]
    if v <= ref[0, R_V]:
        return 0, 0.0
    if v >= ref[n - 1, R_V]:
        return n - 2, 1.0
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if ref[mid, R_V] <= v:
            lo = mid
        else:
            hi = mid
    return lo, (v - ref[lo, R_V]) / (ref[lo + 1, R_V] - ref[lo, R_V])


@njit(cache=True, fastmath=_FM, inline="always")
def _at(ref, i, w, col):
    return ref[i, col] + w * (ref[i + 1, col] - ref[i, col])


@njit(cache=True, fastmath=_FM)
def command(y, drag, lod, ref, g, log):
    """The bank command (rad) of one guidance cycle at state ``y`` with drag acceleration
    ``drag`` (m/s^2) and the vehicle's L/D ``lod``; updates ``log`` (phase, sign, reversals).
    """
    V = y[3]
    theta, xr, d = target_geometry(y[2], y[1], y[5], g[G_LAT_T], g[G_LON_T])
    s = log[L_SIGN]
    phase = int(log[L_PHASE])
    lodp = lod if lod > 1e-9 else 1e-9
    if phase == PH_PREBANK and drag > g[G_D_SENS]:
        phase = PH_RANGE
        log[L_T_RANGE] = 1.0
    if phase == PH_RANGE and V < g[G_V_HA]:
        phase = PH_HA
        log[L_T_HA] = 1.0
    log[L_PHASE] = phase
    if phase == PH_HA:
        b = g[G_K_HA] * math.atan2(xr, theta)
        bm = g[G_BANK_HA]
        b = bm if b > bm else (-bm if b < -bm else b)
        log[L_LODV_LAST] = lod * math.cos(b)
        return b
    i, w = _seg(ref, V)
    u_ref = _at(ref, i, w, R_LODV)
    if phase == PH_PREBANK:
        u = u_ref
    elif math.cos(d) < 0.0:  # the target is behind: full lift down
        u = -lod
    else:
        rp = (_at(ref, i, w, R_RANGE) + _at(ref, i, w, R_F1) * (drag - _at(ref, i, w, R_DRAG))
              + _at(ref, i, w, R_F2) * (V * math.sin(y[4]) - _at(ref, i, w, R_HDOT)))
        f3 = _at(ref, i, w, R_F3)
        f3 = f3 if f3 > 1.0 else 1.0
        u = u_ref + g[G_K3] * (theta * g[G_RADIUS] - rp) / f3
        # lateral logic
        db = g[G_C0] + g[G_C2] * V * V
        lim = lod * math.cos(g[G_LIM_MARGIN])
        if abs(u) < lim:
            ratio = -s * xr / db
            if ratio > log[L_XR_RATIO]:
                log[L_XR_RATIO] = ratio
            if -s * xr > db:
                s = -s
                log[L_REVERSALS] += 1.0
        else:
            db *= 0.5
            if s * xr < 0.0:
                if -s * xr > db:
                    s = -s
                    log[L_REVERSALS] += 1.0
            else:
                u = lim if u > 0.0 else -lim
    c = u / lodp
    c = 1.0 if c > 1.0 else (-1.0 if c < -1.0 else c)
    log[L_SIGN] = s
    log[L_LODV_LAST] = lod * c
    return s * math.acos(c)


@njit(cache=True, fastmath=_FM)
def fly_guided(y0, t0, t_end, dt, period, p, atm, atmp, am, cd, lnkn, cl, d2m, d2cd, srp_ct,
               srp_frac, thr_v, thr_val, hr, hv, hq, ev_kind, ev_val, ev_dir, ev_term, ev_y, out,
               stride, history, stats, yend, ref, g, log):
    """:func:`aeroshell.trajectory.eom.integrate` under guidance: the same arguments but the
    bank table (replaced by the guidance's held command), plus ``period`` (s, the guidance
    cycle), ``history`` (1: ``out`` holds the whole history, 0: two rows), the reference
    table ``ref`` (rows of :data:`NREF` columns, ascending speed), the parameters ``g`` and
    the log ``log`` (:data:`NLOG`; ``log[L_SIGN]`` the initial bank sign on entry).

    Returns ``(n_rows, status, event_index, t_final)`` as ``integrate`` does. The peaks in
    ``stats`` are the largest over the cycles (each refined within its cycle)."""
    bank_m = np.ones(1)
    bank_v = np.zeros(1)
    st = np.empty(eom.NSTATS)
    y = np.empty(eom.NY)
    for i in range(eom.NY):
        y[i] = y0[i]
    for k in range(eom.NSTATS):
        stats[k] = -1e300
    nmax = out.shape[0]
    # one cycle's rows: a contiguous scratch block, so that every call of the kernel has the
    # argument types of the unguided flights' (and reuses their compiled code)
    nb = int(math.ceil(period / dt)) + 4
    buf = np.empty((nb, eom.NOUT))
    no_kind = np.empty(0, np.int64)
    no_val = np.empty(0)
    no_y = np.empty((0, eom.NY + 1))
    mem = np.zeros(1, np.int64)  # the CL lookup's remembered index
    # the aerodynamics at the start: one right-hand-side evaluation (a run of zero length)
    eom.integrate(y, t0, t0, dt, p, atm, atmp, am, cd, lnkn, cl, d2m, d2cd, srp_ct, srp_frac,
                  thr_v, thr_val, bank_m, bank_v, hr, hv, hq, no_kind, no_val, no_kind,
                  no_kind, no_y, buf, runtime_int(1), st, yend)
    t = t0
    last = 0  # the row of out holding the state the next cycle starts from
    for j in range(eom.NOUT):
        out[0, j] = buf[0, j]
    status = eom.ST_TEND
    which = -1
    while True:
        cdr = out[last, eom.C_CD]
        drag = out[last, eom.C_QDYN] * cdr * p[eom.P_AREA] / y[6]
        lod = interp1_h(out[last, eom.C_MACH], am, cl, mem, 0) / cdr if cdr > 0.0 else 0.0
        bank_v[0] = command(y, drag, lod, ref, g, log)
        log[L_LAST_BANK] = bank_v[0]
        log[L_CYCLES] += 1.0
        t_stop = t + period
        if t_stop > t_end:
            t_stop = t_end
        m, status, which, t = eom.integrate(
            y, t, t_stop, dt, p, atm, atmp, am, cd, lnkn, cl, d2m, d2cd, srp_ct, srp_frac,
            thr_v, thr_val, bank_m, bank_v, hr, hv, hq, ev_kind, ev_val, ev_dir, ev_term, ev_y,
            buf, stride, st, yend)
        for k in range(0, eom.NSTATS, 2):
            if st[k] > stats[k]:
                stats[k] = st[k]
                stats[k + 1] = st[k + 1]
        for i in range(eom.NY):
            y[i] = yend[i]
        # a cycle's first row is its predecessor's last (overwritten: the new bank's row)
        start = 0 if history == 0 else last
        if start + m > nmax:
            m = nmax - start
        for r in range(m):
            for j in range(eom.NOUT):
                out[start + r, j] = buf[r, j]
        last = start + m - 1
        if status != eom.ST_TEND or t >= t_end - 1e-12 or (history != 0 and last >= nmax - 1):
            break
    return last + 1, status, which, t
