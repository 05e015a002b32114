"""Many entry segments at once (an optimiser's population): :func:`integrate_batch`.

A numba ``prange`` over trajectories, each the :func:`aeroshell.trajectory.eom.integrate` kernel
with its own initial state, parameter vector and bank profile; the tables (atmosphere, aerodynamics,
heating) and the events are shared. No history is kept: final state, status, terminal event,
event states and peaks per trajectory. Arrays and floats only; no project imports but the
kernel module.
"""

from __future__ import annotations

import numpy as np
from aeroshell.trajectory.eom import NSTATS, NY, integrate
from aeroshell.trajectory.eom_tables import _FM
from numba import njit, prange


@njit(cache=True, fastmath=_FM, parallel=True)
def integrate_batch(y0s, t0, t_end, dt, ps, atm, atmp, am, cd, lnkn, cl, d2m, d2cd, srp_ct,
                    srp_frac, thr_v, thr_val, bank_m, bank_vals, hr, hv, hq, ev_kind, ev_val,
                    ev_dir, ev_term):
    """Integrate ``n = y0s.shape[0]`` trajectories (rows of ``y0s``, ``ps``, ``bank_vals``).

    Returns ``(yend (n, NY), status (n,), which (n,), t_final (n,), ev_y (n, ne, NY + 1),
    stats (n, NSTATS))`` with the meanings of :func:`aeroshell.trajectory.eom.integrate`."""
    n = y0s.shape[0]
    ne = ev_kind.size
    yend = np.empty((n, NY))
    status = np.empty(n, np.int64)
    which = np.empty(n, np.int64)
    tf = np.empty(n)
    ev_y = np.full((n, ne, NY + 1), np.nan)
    stats = np.empty((n, NSTATS))
    for k in prange(n):
        out = np.empty((2, 18))
        ye = np.empty(NY)
        st = np.empty(NSTATS)
        evk = np.full((ne, NY + 1), np.nan)
        nr, s, w, t = integrate(y0s[k], t0, t_end, dt, ps[k], atm, atmp, am, cd, lnkn, cl, d2m,
                                d2cd, srp_ct, srp_frac, thr_v, thr_val, bank_m, bank_vals[k],
                                hr, hv, hq, ev_kind, ev_val, ev_dir, ev_term, evk, out,
                                1 << 60, st, ye)
        for i in range(NY):
            yend[k, i] = ye[i]
        for i in range(NSTATS):
            stats[k, i] = st[i]
        for e in range(ne):
            for i in range(NY + 1):
                ev_y[k, e, i] = evk[e, i]
        status[k] = s
        which[k] = w
        tf[k] = t
    return yend, status, which, tf, ev_y, stats
