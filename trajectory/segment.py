"""One flight segment through the kernel: the friendly layer around :func:`eom.integrate`.

A segment is the kernel run with one set of forces (aerodynamics, a decelerator, thrust) from
a state until a time limit or a terminal event. :func:`run` turns the dataclasses of
:mod:`aeroshell.trajectory.fly` into the kernel's arrays and returns a :class:`Segment` with the raw
history array, the events that fired and the peaks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from aeroshell.trajectory import eom
from aeroshell.trajectory.planet import G0

EVENT_KINDS = {"altitude": eom.EV_ALT, "mach": eom.EV_MACH, "speed": eom.EV_SPEED,
               "time": eom.EV_TIME, "dynamic_pressure": eom.EV_QDYN}


#: The kernel's status codes by name.
_STATUS = {eom.ST_TEND: "end", eom.ST_EVENT: "event", eom.ST_FAIL: "fail"}


@dataclass(frozen=True)
class Event:
    """A crossing: ``kind`` (altitude m, mach, speed m/s, time s, dynamic_pressure Pa) of
    ``value`` in ``direction`` (-1 falling through, +1 rising, 0 either); ``terminal`` ends
    the segment."""

    name: str
    kind: str
    value: float
    direction: int = -1
    terminal: bool = True


@dataclass(frozen=True)
class AeroArrays:
    """Aerodynamics in the kernel's form: ``cd`` over ``mach`` x ``ln_kn`` (one column: no
    Knudsen dependence), ``cl`` over ``mach``; ``area`` the reference area (m^2), and an
    optional second drag element ``cd2(mach2)`` on ``area2`` (a parachute)."""

    mach: np.ndarray
    cd: np.ndarray
    cl: np.ndarray
    area: float
    ln_kn: np.ndarray = field(default_factory=lambda: np.zeros(1))
    ref_length: float = 1.0
    mach2: np.ndarray = field(default_factory=lambda: np.ones(1))
    cd2: np.ndarray = field(default_factory=lambda: np.zeros(1))
    area2: float = 0.0


@dataclass(frozen=True)
class Thrust:
    """Thrust along -V: ``mode`` 0 none, 1 constant ``thrust`` (N), 2 ``tmax`` times the
    throttle interpolated over relative speed ``throttle_v`` (m/s, ascending); ``isp`` (s);
    ``srp`` applies the retropropulsion drag fraction ``frac(C_T)``."""

    mode: int = 0
    thrust: float = 0.0
    tmax: float = 0.0
    isp: float = 350.0
    throttle_v: np.ndarray = field(default_factory=lambda: np.ones(1))
    throttle: np.ndarray = field(default_factory=lambda: np.zeros(1))
    srp: bool = False
    srp_ct: np.ndarray = field(default_factory=lambda: np.zeros(1))
    srp_frac: np.ndarray = field(default_factory=lambda: np.ones(1))


@dataclass
class Segment:
    """Raw result of one segment: ``out`` (rows x eom.NOUT), ``events`` (name -> (t, state)),
    ``status`` ('end', 'event' or 'fail'), ``event`` (terminal event name or None),
    ``stats`` (peak acceleration, heat rate, q and their times), ``y`` final state, ``t``."""

    out: np.ndarray
    events: dict
    status: str
    event: str | None
    stats: np.ndarray
    y: np.ndarray
    t: float


def params(planet, atmosphere, aero: AeroArrays, thrust: Thrust, alt_floor: float = -1e5
           ) -> np.ndarray:
    """The kernel's parameter vector."""
    p = np.zeros(eom.NP)
    p[eom.P_MU] = planet.mu
    p[eom.P_RP] = planet.radius
    p[eom.P_OM] = planet.omega
    p[eom.P_J2] = planet.j2
    p[eom.P_GAMMA] = atmosphere.gamma
    p[eom.P_RSPEC] = atmosphere.specific_gas_constant
    p[eom.P_AREA] = aero.area
    p[eom.P_AREA2] = aero.area2
    p[eom.P_KN_C] = atmosphere.knudsen_constant(aero.ref_length)
    p[eom.P_LN_KN_C] = np.log(p[eom.P_KN_C])
    p[eom.P_THRUST_MODE] = thrust.mode
    p[eom.P_THRUST] = thrust.thrust
    p[eom.P_TMAX] = thrust.tmax
    p[eom.P_MDOT_C] = 1.0 / (thrust.isp * G0)
    p[eom.P_SRP] = 1.0 if thrust.srp else 0.0
    p[eom.P_RHO_HEAT_MIN] = 1e-14
    p[eom.P_ALT_FLOOR] = alt_floor
    return p


@dataclass(frozen=True)
class Prepared:
    """A segment's kernel arguments built once (:func:`prepare`), to fly it repeatedly from
    different states or thrusts with :func:`run_prepared` (the descent's thrust iteration):
    building them costs as much as a 100-step flight."""

    events: tuple
    p: np.ndarray
    tables: tuple
    ev_arrays: tuple
    dt: float
    stride: int
    history: bool


def prepare(planet, atmosphere, aero: AeroArrays, thrust: Thrust, bank_mach, bank_rad, heating,
            dt: float, events: list[Event], stride: int = 1, alt_floor: float = -1e5,
            history: bool = True) -> Prepared:
    """The kernel arguments of :func:`run` (see there) but the start and end."""
    p = params(planet, atmosphere, aero, thrust, alt_floor)
    atm, atmp = atmosphere.kernel_arrays
    ne = len(events)
    kind = np.array([EVENT_KINDS[e.kind] for e in events], np.int64).reshape(ne)
    val = np.array([e.value for e in events], float).reshape(ne)
    dirn = np.array([e.direction for e in events], np.int64).reshape(ne)
    term = np.array([1 if e.terminal else 0 for e in events], np.int64).reshape(ne)
    tables = (atm, atmp, aero.mach, aero.cd, aero.ln_kn, aero.cl, aero.mach2, aero.cd2,
              thrust.srp_ct, thrust.srp_frac, thrust.throttle_v, thrust.throttle, bank_mach,
              bank_rad, heating.ln_rho, heating.ln_v, heating.ln_q)
    return Prepared(tuple(events), p, tables, (kind, val, dirn, term), float(dt),
                    int(stride), bool(history))


def run_prepared(prep: Prepared, y0, t0: float, t_end: float, thrust: float | None = None
                 ) -> Segment:
    """Fly a :class:`Prepared` segment from ``(t0, y0)`` until ``t_end`` (s) or a terminal
    event; ``thrust`` (N) replaces the constant thrust it was prepared with."""
    p = prep.p
    if thrust is not None:
        p = p.copy()
        p[eom.P_THRUST] = thrust
    events = prep.events
    ne = len(events)
    ev_y = np.full((ne, eom.NY + 1), np.nan)
    nrows = int(np.ceil((t_end - t0) / prep.dt / prep.stride)) + 4 if prep.history else 2
    nrows = min(nrows, 2_000_000)
    out = np.empty((max(nrows, 2), eom.NOUT))
    stats = np.empty(eom.NSTATS)
    yend = np.empty(eom.NY)
    n, status, which, t = eom.integrate(
        np.asarray(y0, float), float(t0), float(t_end), prep.dt, p, *prep.tables,
        *prep.ev_arrays, ev_y, out, prep.stride if prep.history else 1 << 60, stats, yend)
    when = ev_y[:, eom.NY].tolist()  # a fired event's time; NaN for the others
    fired = {events[e].name: (w, ev_y[e, :eom.NY].copy())
             for e, w in enumerate(when) if math.isfinite(w)}
    st = _STATUS[status]
    return Segment(out[:n], fired, st, events[which].name if which >= 0 else None, stats,
                   yend, float(t))


def end_state(prep: Prepared):
    """A function ``fly(y0, t0, t_end, thrust) -> (event, yend)`` that flies ``prep`` (made
    without history) as :func:`run_prepared` does, bit for bit, and returns only the
    terminal event's name (None when none fired) and the final state.

    For a search that flies one segment many times and reads only where it ended (the
    descent's thrust iteration: ~10 flights a design): the kernel's buffers are made once,
    not once a flight, and no :class:`Segment` is built. ``yend`` is the function's own
    buffer, overwritten by the next call: read it before flying again.
    """
    if prep.history:
        raise ValueError("end_state flies a segment prepared without history")
    p = prep.p.copy()
    names = [e.name for e in prep.events]
    ev_y = np.empty((len(names), eom.NY + 1))
    out = np.empty((2, eom.NOUT))
    stats = np.empty(eom.NSTATS)
    yend = np.empty(eom.NY)
    tables, ev_arrays, dt = prep.tables, prep.ev_arrays, prep.dt
    integrate = eom.integrate

    def fly(y0, t0: float, t_end: float, thrust: float):
        p[eom.P_THRUST] = thrust
        ev_y.fill(np.nan)  # the kernel marks a fired event by its finite time
        _, _, which, _ = integrate(np.asarray(y0, float), float(t0), float(t_end), dt, p,
                                   *tables, *ev_arrays, ev_y, out, 1 << 60, stats, yend)
        return (names[which] if which >= 0 else None), yend

    return fly


def run(planet, atmosphere, aero: AeroArrays, thrust: Thrust, bank_mach, bank_rad, heating,
        y0, t0: float, t_end: float, dt: float, events: list[Event], stride: int = 1,
        alt_floor: float = -1e5, history: bool = True) -> Segment:
    """Integrate one segment (see :func:`eom.integrate`)."""
    prep = prepare(planet, atmosphere, aero, thrust, bank_mach, bank_rad, heating, dt, events,
                   stride, alt_floor, history)
    return run_prepared(prep, y0, t0, t_end)
