"""The 3-DOF point-mass kernel (numba; arrays and floats only; it imports nothing of the
project but its own table lookups, :mod:`aeroshell.trajectory.eom_tables`).

State ``y`` (:data:`NY` = 8): radius r (m), east longitude (rad), planetocentric latitude
(rad), speed relative to the rotating planet V (m/s), flight-path angle gamma (rad, positive
up), heading psi (rad, clockwise from north), mass m (kg), stagnation heat load Q (J/m^2).

Equations (planet-relative, rotating oblate planet; e, n, u the local east, north, up axes)::

    dr/dt   = V sin(g)
    dlon/dt = V cos(g) sin(psi) / (r cos(lat))
    dlat/dt = V cos(g) cos(psi) / r
    dV/dt   = f.v  - (D + T)/m
    dg/dt   = (f.e_g + L cos(bank)/m)/V + V cos(g)/r
    dpsi/dt = (f.e_psi + L sin(bank)/m)/(V cos(g)) + V cos(g) sin(psi) tan(lat)/r
    dm/dt   = -T/(Isp g0),   dQ/dt = qdot

with ``v = (cos g sin psi, cos g cos psi, sin g)``, ``e_g = dv/dg``, ``e_psi`` = (cos psi,
-sin psi, 0) (to the right), and ``f`` the specific force of gravity (J2: radial
``-mu/r^2 + 3/2 mu J2 R^2 (3 sin^2 lat - 1)/r^4``, northward ``-3 mu J2 R^2 sin lat cos lat /
r^4``), Coriolis ``-2 w x v`` and centripetal ``-w x (w x r)``. Drag and thrust act along
``-v``; lift is normal to ``v``, tilted by the bank angle (positive bank turns right). The
air rotates with the planet (no wind).

Integrator: classical fixed-step RK4. Events (altitude, Mach, speed, time, dynamic pressure
crossings) are located by re-stepping RK4 from the start of the step over a shorter substep,
the substep length found by the Illinois method to ``EVENT_TOL`` = 1e-6 s; the state at an
event therefore carries the truncation error of one RK4 step, nothing more. Peaks of the
deceleration, heat rate and dynamic pressure are refined by the vertex of the parabola
through the three samples around the largest one.

The small helpers (the table lookups of :mod:`aeroshell.trajectory.eom_tables`, the event functions)
are inlined at the numba level (``inline="always"``): called as functions, each of their array
arguments costs a reference-count update, which measured 40 % of the right-hand side. The
right-hand side :func:`_rhs` is inlined too, into the one place that evaluates it: an RK4
stage loop in :func:`integrate`, through which every evaluation of a run goes (the start, the
steps, the event search's substeps; see :func:`integrate`). Called once per stage, its 23
array arguments cost more than its physics (a step took 1.6-1.9 x the time;
``benchmarks/bench_step.py`` measures the kernel against a reference written for the
purpose), and inlined at several
call sites it took the compile from ~20 s to 11 min. The table lookups remember the index
they found last (``ix``, :func:`aeroshell.trajectory.eom_tables._hunt`) and walk from it
instead of bisecting: the same index, so the same numbers, without the unpredictable
branches. Both changes leave every state bit for bit the same.

Tables: atmosphere on a uniform altitude grid (cubic Hermite in ln rho, ln p, T with the
node derivatives; exponential beyond both ends with the slopes in ``atmp``); CD over Mach x
ln Kn, CL over Mach (linear; a last Mach of ``inf`` is the hypersonic limit, approached
linearly in 1/Mach; clamped below the first Mach); bank over eight Mach breakpoints; heating
ln q over (ln rho, ln V), bilinear with linear extrapolation, q = 0 when rho < 1e-14.
"""

from __future__ import annotations

import math

import numpy as np
from aeroshell.trajectory.eom_tables import (
    _FM,
    _interp2_h,
    atm_rho_t,
    heat_rate_ln_h,
    interp1_h,
    runtime_int,
)
from numba import njit
from numba.core import cgutils
from numba.extending import intrinsic

NY = 8
# parameter vector indices
P_MU, P_RP, P_OM, P_J2 = 0, 1, 2, 3
P_GAMMA, P_RSPEC = 4, 5
P_AREA, P_AREA2, P_KN_C = 6, 7, 8
P_THRUST_MODE, P_THRUST, P_TMAX, P_MDOT_C, P_SRP = 9, 10, 11, 12, 13
P_RHO_HEAT_MIN = 14
P_ALT_FLOOR = 15  # altitudes below this stop the run as a failure (runaway guard)
P_LN_KN_C = 16  # ln of P_KN_C
NP = 17

# history columns
(C_T, C_R, C_LON, C_LAT, C_V, C_GAM, C_PSI, C_M, C_Q, C_MACH, C_RHO, C_QDYN, C_ACC, C_HEAT,
 C_THRUST, C_BANK, C_ALT, C_CD) = range(18)
NOUT = 18
# aux layout (from the right-hand side)
A_MACH, A_RHO, A_QDYN, A_ACC, A_HEAT, A_THRUST, A_BANK, A_ALT, A_CD, A_TEMP = range(10)
NAUX = 10

# ``ix`` layout: the table index each lookup found last (eom_tables._hunt)
H_MACH, H_KN, H_THR, H_SRP, H_MACH2, H_BANK, H_RHO, H_V = range(8)
NIX = 8

# event kinds
EV_ALT, EV_MACH, EV_SPEED, EV_TIME, EV_QDYN = 0, 1, 2, 3, 4
EVENT_TOL = 1e-6

# stats layout
S_ACC, S_ACC_T, S_HEAT, S_HEAT_T, S_QDYN, S_QDYN_T = range(6)
NSTATS = 6

# run status
ST_TEND, ST_EVENT, ST_FAIL = 0, 1, 2


@intrinsic
def _borrowed(typingctx, arr):
    """The same array without its memory owner (a borrowed view, nothing to reference-count).

    Every array argument of a non-inlined kernel function is reference-counted on entry and
    exit, an atomic increment and decrement each: with the ~20 tables of the right-hand side,
    when it was a called function, that was about half of its time. :func:`integrate` works
    on borrowed views of the tables its caller owns (alive for the whole call) and passes
    them to the functions below it."""
    def codegen(context, builder, sig, args):
        src = context.make_array(sig.args[0])(context, builder, value=args[0])
        dst = context.make_array(sig.return_type)(context, builder)
        dst.meminfo = cgutils.get_null_value(src.meminfo.type)
        dst.parent = src.parent
        dst.nitems = src.nitems
        dst.itemsize = src.itemsize
        dst.data = src.data
        dst.shape = src.shape
        dst.strides = src.strides
        return dst._getvalue()

    return arr(arr), codegen


@njit(cache=True, fastmath=_FM, inline="always")
def _rhs(t, y, p, atm, atmp, am, cd, lnkn, cl, d2m, d2cd, srp_ct, srp_frac, thr_v, thr_val,
         bank_m, bank_val, hr, hv, hq, dy, aux, tmp, ix):
    """Time derivative of the state into ``dy``; Mach, density, q, acceleration, heat rate,
    thrust, bank, altitude, CD, temperature into ``aux`` (inlined into :func:`integrate`'s
    stage loop, its one call site); ``ix`` the lookups' remembered table indices."""
    r = y[0]
    lat = y[2]
    V = y[3]
    gam = y[4]
    psi = y[5]
    m = y[6]
    h = r - p[P_RP]
    atm_rho_t(h, atm, atmp, tmp)
    rho = tmp[0]
    temp = tmp[2]
    a_snd = math.sqrt(p[P_GAMMA] * p[P_RSPEC] * temp)
    Vs = V if V > 1e-6 else 1e-6
    mach = Vs / a_snd
    q = 0.5 * rho * V * V
    ln_rho = tmp[3]
    # ln Kn = ln C - ln rho (no logarithm needed); C = p[P_KN_C] > 0
    c_d = _interp2_h(mach, p[P_LN_KN_C] - ln_rho, am, lnkn, cd, ix, H_MACH, H_KN)
    c_l = interp1_h(mach, am, cl, ix, H_MACH)
    # thrust (along -V relative)
    mode = int(p[P_THRUST_MODE])
    thrust = 0.0
    if mode == 1:
        thrust = p[P_THRUST]
    elif mode == 2:
        thrust = p[P_TMAX] * interp1_h(Vs, thr_v, thr_val, ix, H_THR)
    if p[P_SRP] > 0.0 and thrust > 0.0:
        ct = thrust / (q * p[P_AREA]) if q > 0.0 else 1e30
        c_d = c_d * interp1_h(ct, srp_ct, srp_frac, ix, H_SRP)
    drag = q * (c_d * p[P_AREA])
    if p[P_AREA2] > 0.0:
        drag += q * p[P_AREA2] * interp1_h(mach, d2m, d2cd, ix, H_MACH2)
    lift = q * c_l * p[P_AREA]
    bank = interp1_h(mach, bank_m, bank_val, ix, H_BANK)
    # gravity, Coriolis, centripetal in local (e, n, u)
    mu = p[P_MU]
    om = p[P_OM]
    s = math.sin(lat)
    c = math.cos(lat)
    k = mu * p[P_J2] * p[P_RP] * p[P_RP] / (r * r * r * r)
    gr = -mu / (r * r) + 1.5 * k * (3.0 * s * s - 1.0)
    gn = -3.0 * k * s * c
    cg = math.cos(gam)
    sg = math.sin(gam)
    cp = math.cos(psi)
    sp = math.sin(psi)
    ve = V * cg * sp
    vn = V * cg * cp
    vu = V * sg
    fe = -2.0 * om * (c * vu - s * vn)
    fn = gn - 2.0 * om * s * ve - om * om * r * s * c
    fu = gr + 2.0 * om * c * ve + om * om * r * c * c
    f_v = fe * cg * sp + fn * cg * cp + fu * sg
    f_g = fu * cg - sg * (fe * sp + fn * cp)
    f_p = fe * cp - fn * sp
    cgs = cg if cg > 1e-9 else 1e-9
    cs = c if c > 1e-9 else 1e-9
    dy[0] = V * sg
    dy[1] = V * cg * sp / (r * cs)
    dy[2] = V * cg * cp / r
    dy[3] = f_v - (drag + thrust) / m
    dy[4] = (f_g + lift * math.cos(bank) / m) / Vs + V * cg / r
    dy[5] = (f_p + lift * math.sin(bank) / m) / (Vs * cgs) + V * cg * sp * (s / cs) / r
    dy[6] = -thrust * p[P_MDOT_C]
    qdot = (heat_rate_ln_h(ln_rho, Vs, hr, hv, hq, ix, H_RHO, H_V)
            if rho >= p[P_RHO_HEAT_MIN] else 0.0)
    dy[7] = qdot
    aux[A_MACH] = mach
    aux[A_RHO] = rho
    aux[A_QDYN] = q
    aux[A_ACC] = math.sqrt((drag + thrust) ** 2 + lift * lift) / m
    aux[A_HEAT] = qdot
    aux[A_THRUST] = thrust
    aux[A_BANK] = bank
    aux[A_ALT] = h
    aux[A_CD] = c_d
    aux[A_TEMP] = temp


@njit(cache=True, fastmath=_FM, inline="always")
def _event_value(kind, val, t, y, aux, p):
    if kind == EV_ALT:
        return y[0] - p[P_RP] - val
    if kind == EV_MACH:
        return aux[A_MACH] - val
    if kind == EV_SPEED:
        return y[3] - val
    if kind == EV_TIME:
        return t - val
    return aux[A_QDYN] - val


@njit(cache=True, fastmath=_FM, inline="always")
def _crossed(g0, g1, direction):
    if direction <= 0 and g0 > 0.0 and g1 <= 0.0:
        return True
    if direction >= 0 and g0 < 0.0 and g1 >= 0.0:
        return True
    return False


@njit(cache=True, fastmath=_FM)
def _write_row(out, n, t, y, aux):
    out[n, C_T] = t
    for i in range(NY):
        out[n, 1 + i] = y[i]
    out[n, C_MACH] = aux[A_MACH]
    out[n, C_RHO] = aux[A_RHO]
    out[n, C_QDYN] = aux[A_QDYN]
    out[n, C_ACC] = aux[A_ACC]
    out[n, C_HEAT] = aux[A_HEAT]
    out[n, C_THRUST] = aux[A_THRUST]
    out[n, C_BANK] = aux[A_BANK]
    out[n, C_ALT] = aux[A_ALT]
    out[n, C_CD] = aux[A_CD]


@njit(cache=True, fastmath=_FM)
def _track(w, k, t, v):
    """Running maximum of one quantity: row ``w[k]`` holds the previous sample, the best
    sample and its two neighbours: prev_t, prev_v, bm_t, bm_v, b_t, b_v, bp_t, bp_v, pending."""
    if v > w[k, 5]:
        w[k, 2] = w[k, 0]
        w[k, 3] = w[k, 1]
        w[k, 4] = t
        w[k, 5] = v
        w[k, 8] = 1.0
    elif w[k, 8] > 0.0:
        w[k, 6] = t
        w[k, 7] = v
        w[k, 8] = 0.0
    w[k, 0] = t
    w[k, 1] = v


@njit(cache=True, fastmath=_FM)
def _refine(w, k, stats, iv, it):
    """Peak value and time: the vertex of the parabola through the best sample and its
    neighbours (the best sample itself at an end of the run)."""
    t1 = w[k, 4]
    v1 = w[k, 5]
    stats[iv] = v1
    stats[it] = t1
    t0 = w[k, 2]
    v0 = w[k, 3]
    t2 = w[k, 6]
    v2 = w[k, 7]
    if not (t0 < t1 and t1 < t2 and v0 > -1e300 and v2 > -1e300):
        return
    d0 = (v1 - v0) / (t1 - t0)
    d1 = (v2 - v1) / (t2 - t1)
    a2 = (d1 - d0) / (t2 - t0)
    if a2 >= 0.0:
        return
    tpk = 0.5 * (t0 + t1) - d0 / (2.0 * a2)
    if tpk <= t0 or tpk >= t2:
        return
    stats[iv] = v0 + (tpk - t0) * (d0 + a2 * (tpk - t1))
    stats[it] = tpk


# what integrate's one evaluation site computes next (see integrate)
M_RHS, M_STEP, M_LOCATE, M_LAST = 0, 1, 2, 3


@njit(cache=True, fastmath=_FM)
def integrate(y0, t0, t_end, dt, p, atm, atmp, am, cd, lnkn, cl, d2m, d2cd, srp_ct, srp_frac,
              thr_v, thr_val, bank_m, bank_val, hr, hv, hq, ev_kind, ev_val, ev_dir, ev_term,
              ev_y, out, stride, stats, yend):
    """Integrate from (t0, y0) until t_end or the first terminal event.

    Fills ``out`` (history rows every ``stride`` steps, plus the last), ``ev_y`` (per event:
    the NY state then the time of its first crossing; rows whose time is NaN did not
    fire; set them to NaN before the call), ``stats`` (peak acceleration, heat rate and
    dynamic pressure with their times, :data:`S_ACC` ...), ``yend`` (final state). Returns
    ``(n_rows, status, event_index, t_final)``; status :data:`ST_TEND`, :data:`ST_EVENT`
    (``event_index`` the terminal event) or :data:`ST_FAIL` (a non-finite state, or the
    altitude below ``p[P_ALT_FLOOR]``).

    The loop has one evaluation site, an RK4 stage loop with :func:`_rhs` inlined into it,
    and each pass through the loop evaluates one thing, the ``mode``: the right-hand side at
    (t, y) (:data:`M_RHS`: the start, and after an event), a step (:data:`M_STEP`), a trial
    substep of the event search (:data:`M_LOCATE`: the Illinois method on the substep
    length, to :data:`EVENT_TOL`) or the substep to the event found (:data:`M_LAST`). One
    copy of the right-hand side keeps the compile short; inlined, it keeps the ~30 arrays
    out of a call per step.
    """
    # borrowed views of the caller's tables (see _borrowed)
    p = _borrowed(p)
    atm = _borrowed(atm)
    atmp = _borrowed(atmp)
    am = _borrowed(am)
    cd = _borrowed(cd)
    lnkn = _borrowed(lnkn)
    cl = _borrowed(cl)
    d2m = _borrowed(d2m)
    d2cd = _borrowed(d2cd)
    srp_ct = _borrowed(srp_ct)
    srp_frac = _borrowed(srp_frac)
    thr_v = _borrowed(thr_v)
    thr_val = _borrowed(thr_val)
    bank_m = _borrowed(bank_m)
    bank_val = _borrowed(bank_val)
    hr = _borrowed(hr)
    hv = _borrowed(hv)
    hq = _borrowed(hq)
    ev_kind = _borrowed(ev_kind)
    ev_val = _borrowed(ev_val)
    ev_dir = _borrowed(ev_dir)
    out = _borrowed(out)
    # the scratch vectors: borrowed rows of one block, ``work``, kept alive to the end
    work = np.empty((15, NAUX))
    y = _borrowed(work[0])
    for i in range(NY):
        y[i] = y0[i]
    k1 = _borrowed(work[1])
    k2 = _borrowed(work[2])
    k3 = _borrowed(work[3])
    k4 = _borrowed(work[4])
    kend = _borrowed(work[5])
    yt = _borrowed(work[6])
    ynew = _borrowed(work[7])
    aux = _borrowed(work[8])
    aux_end = _borrowed(work[9])
    ysv = _borrowed(work[10])  # the step's result, kept while its events are searched
    ksv = _borrowed(work[11])
    asv = _borrowed(work[12])
    tmp = _borrowed(work[13])
    ix_own = np.zeros(NIX, np.int64)
    ix = _borrowed(ix_own)
    ne = ev_kind.size
    g_old = np.empty(ne)
    g_new = np.empty(ne)
    roots = np.empty(ne)
    ysave = np.empty((ne, NY))
    w_own = np.full((3, 9), -1e300)
    w = _borrowed(w_own)
    for k in range(3):
        w[k, 8] = 0.0
    nmax = out.shape[0]
    t = t0
    n = 0
    step = 0
    status = ST_TEND
    which = -1
    h = dt
    hh = 0.0  # the length of the step or substep evaluated
    h_term = 0.0
    # the event search's state: event e_loc, bracket (a_h, b_h) with values (ga, gb)
    e_loc = -1
    a_h = 0.0
    b_h = 0.0
    ga = 0.0
    gb = 0.0
    side = 0
    it = 0
    mode = M_RHS
    while True:
        # the one evaluation: stage 4 is the right-hand side at (t, y) alone; stages 0-3 a
        # step of hh from (t, y) with k1 = rhs(t, y): ynew, and its derivative and aux
        # values (the next step's k1) in kend and aux_end
        s_lo = 4 if mode == M_RHS else 0
        s_hi = 5 if mode == M_RHS else 4
        for s in range(s_lo, s_hi):
            if s == 0:
                for i in range(NY):
                    yt[i] = y[i] + 0.5 * hh * k1[i]
                ts = t + 0.5 * hh
                dy = k2
            elif s == 1:
                for i in range(NY):
                    yt[i] = y[i] + 0.5 * hh * k2[i]
                ts = t + 0.5 * hh
                dy = k3
            elif s == 2:
                for i in range(NY):
                    yt[i] = y[i] + hh * k3[i]
                ts = t + hh
                dy = k4
            elif s == 3:
                for i in range(NY):
                    ynew[i] = y[i] + hh / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                    yt[i] = ynew[i]
                ts = t + hh
                dy = kend
            else:
                for i in range(NY):
                    yt[i] = y[i]
                ts = t
                dy = kend
            _rhs(ts, yt, p, atm, atmp, am, cd, lnkn, cl, d2m, d2cd, srp_ct, srp_frac, thr_v,
                 thr_val, bank_m, bank_val, hr, hv, hq, dy, aux_end, tmp, ix)

        step_done = False  # the step (and its events) complete: commit it
        if mode == M_RHS:
            for i in range(NY):
                k1[i] = kend[i]
            for i in range(NAUX):
                aux[i] = aux_end[i]
            for e in range(ne):
                g_old[e] = _event_value(ev_kind[e], ev_val[e], t, y, aux, p)
        elif mode == M_STEP:
            ok = True
            for i in range(NY):
                if not math.isfinite(ynew[i]):
                    ok = False
            if not ok:
                status = ST_FAIL
                break
            h_term = 2.0 * h
            for e in range(ne):
                g_new[e] = _event_value(ev_kind[e], ev_val[e], t + h, ynew, aux_end, p)
                roots[e] = -1.0
            e_loc = -1
            step_done = True
        elif mode == M_LOCATE:
            gc = _event_value(ev_kind[e_loc], ev_val[e_loc], t + hh, ynew, aux_end, p)
            if not math.isfinite(gc) or _crossed(ga, gc, ev_dir[e_loc]) or gc == 0.0:
                b_h = hh
                gb = gc if math.isfinite(gc) else -ga
                if side == -1:
                    ga *= 0.5
                side = -1
            else:
                a_h = hh
                ga = gc
                if side == 1:
                    gb *= 0.5
                side = 1
            it += 1
        else:  # M_LAST: the substep to event e_loc
            roots[e_loc] = b_h
            for i in range(NY):
                ysave[e_loc, i] = ynew[i]
            if ev_term[e_loc] != 0 and roots[e_loc] < h_term:
                h_term = roots[e_loc]
                which = e_loc
            step_done = True

        if mode == M_LOCATE:
            # the next trial substep of the search, or the substep to the event found
            if it < 100 and b_h - a_h > EVENT_TOL:
                c_h = b_h - gb * (b_h - a_h) / (gb - ga) if gb != ga else 0.5 * (a_h + b_h)
                if not (c_h > a_h and c_h < b_h):
                    c_h = 0.5 * (a_h + b_h)
                hh = c_h
            else:
                hh = b_h
                mode = M_LAST
            continue

        if step_done:
            # the next event this step crossed (in event order), if any, is searched for
            e_next = -1
            for e in range(e_loc + 1, ne):
                if _crossed(g_old[e], g_new[e], ev_dir[e]) and (ev_term[e] != 0
                                                                or math.isnan(ev_y[e, NY])):
                    e_next = e
                    break
            if e_next >= 0:
                if e_loc < 0:  # keep the step's own result while the search overwrites it
                    for i in range(NY):
                        ysv[i] = ynew[i]
                        ksv[i] = kend[i]
                    for i in range(NAUX):
                        asv[i] = aux_end[i]
                e_loc = e_next
                # the bracket: the whole step, whose end value is the step's own
                a_h = 0.0
                b_h = h
                ga = g_old[e_loc]
                gb = g_new[e_loc]
                side = 0
                it = 0
                if b_h - a_h > EVENT_TOL:
                    c_h = b_h - gb * (b_h - a_h) / (gb - ga) if gb != ga else 0.5 * (a_h + b_h)
                    if not (c_h > a_h and c_h < b_h):
                        c_h = 0.5 * (a_h + b_h)
                    hh = c_h
                    mode = M_LOCATE
                else:
                    hh = b_h
                    mode = M_LAST
                continue
            if e_loc >= 0:  # searched: the step's own result back
                for i in range(NY):
                    ynew[i] = ysv[i]
                    kend[i] = ksv[i]
                for i in range(NAUX):
                    aux_end[i] = asv[i]
            for e in range(ne):
                if roots[e] >= 0.0 and roots[e] <= h_term and math.isnan(ev_y[e, NY]):
                    for i in range(NY):
                        ev_y[e, i] = ysave[e, i]
                    ev_y[e, NY] = t + roots[e]
            if which >= 0:
                h = h_term
                for i in range(NY):
                    ynew[i] = ysave[which, i]
                status = ST_EVENT
            t = t + h
            for i in range(NY):
                y[i] = ynew[i]
            step += 1
            if status == ST_EVENT:
                step = 0  # force the final row
                n = n if n < nmax else nmax - 1
            if which >= 0:
                mode = M_RHS  # the derivative at the event's state
                continue
            # the derivative at the new point is the one the events were evaluated with
            for i in range(NY):
                k1[i] = kend[i]
            for i in range(NAUX):
                aux[i] = aux_end[i]
            for e in range(ne):
                g_old[e] = g_new[e]

        # at (t, y) with k1, aux: record, stop, or take the next step
        if step % stride == 0 and n < nmax:
            _write_row(out, n, t, y, aux)
            n += 1
        _track(w, runtime_int(0), t, aux[A_ACC])
        _track(w, runtime_int(1), t, aux[A_HEAT])
        _track(w, runtime_int(2), t, aux[A_QDYN])
        if status != ST_TEND or t >= t_end - 1e-12:
            break
        if aux[A_ALT] < p[P_ALT_FLOOR]:
            status = ST_FAIL
            break
        h = dt if t + dt <= t_end else t_end - t
        hh = h
        mode = M_STEP
    for i in range(NY):
        yend[i] = y[i]
    if n > 0 and out[n - 1, C_T] != t and n < nmax:
        _write_row(out, n, t, y, aux)
        n += 1
    _refine(w, runtime_int(0), stats, runtime_int(S_ACC), runtime_int(S_ACC_T))
    _refine(w, runtime_int(1), stats, runtime_int(S_HEAT), runtime_int(S_HEAT_T))
    _refine(w, runtime_int(2), stats, runtime_int(S_QDYN), runtime_int(S_QDYN_T))
    if work.shape[0] == 0 or w_own.shape[0] == 0 or ix_own.shape[0] == 0:
        status = ST_FAIL  # a use: the borrowed views live to here
    return n, status, which, t
