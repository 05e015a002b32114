"""Propulsive terminal descent: a constant-thrust gravity turn (the paper, section III.B).

The thrust opposes the velocity relative to the atmosphere; its magnitude is constant and
found so that the speed reaches zero at the target altitude (0 m, or 50 m before the human
case's 265 m/s divert). The miss ``h(V = 0) - h_target`` increases with the thrust; it is
zeroed by the secant (Newton with a finite-difference slope) iteration, kept inside a
bracket (regula falsi, Illinois variant, whenever a secant step would leave it). The search
flies RK4 at :data:`SEARCH_DT` (4 s: it moves the miss by centimetres to decimetres) to
``SEARCH_TOL_FACTOR * tol``; one flight at :data:`COARSE_DT` (1 s) corrects the thrust by
a secant step, and the answer is polished at the descent's own step to ``tol`` (1 cm
default). Before iterating, the miss at the largest thrust the vehicle may
have (T/W = ``tw_max`` on the Mars weight of the entry mass) is computed: if it is negative
the vehicle cannot stop above the target and the result says so (``feasible=False`` and a
reason), nothing is raised.

"V = 0" is the event ``speed`` falling through :data:`V_STOP` (1 mm/s); the remaining
stopping distance there is below a micrometre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from aeroshell.checks import validate
from aeroshell.trajectory import reuse, segment
from aeroshell.trajectory.planet import G0
from aeroshell.trajectory.segment import Event, Thrust

V_STOP = 1e-3
#: Time step (s) of the thrust search (bracket and secant iteration).
SEARCH_DT = 4.0
#: The search stops at this many times ``tol``; the corrections below finish it.
SEARCH_TOL_FACTOR = 100.0
#: Time step (s) of the one correction flight between the search and the polish at the
#: descent's own step (RK4 at 1 s is within 1e-4 m of 0.2 s on the built-in cases).
COARSE_DT = 1.0


def _slope(iters) -> float:
    """d miss / d thrust from the two iterates closest to the root."""
    pts = sorted(iters, key=lambda p: abs(p[1]))[:2]
    (t1, f1), (t2, f2) = pts
    return (f2 - f1) / (t2 - t1) if t2 != t1 else 1e-3


@dataclass(frozen=True)
class GravityTurn:
    """A constant-thrust gravity turn.

    Parameters
    ----------
    start_mach
        Start when the Mach number falls through this (the human case: 2.3); ``None``: the
        paper's rule, Mach 0.8 or ``start_altitude`` whichever is lower.
    start_altitude
        Staging altitude of that rule (m above the ground), default 5000.
    target_altitude
        Altitude above the ground (m) where the speed must be zero, >= 0.
    divert_dv
        A divert burn after the gravity turn (m/s), >= 0, its propellant from the rocket
        equation (the human case: 265).
    isp
        Specific impulse (s), default 350.
    tw_max
        Largest thrust-to-weight on the Mars weight of the entry mass, default 3.
    dt
        Time step (s) of the descent.
    tol
        Tolerance on the altitude miss (m).
    """

    start_mach: float | None = None
    start_altitude: float = 5000.0
    target_altitude: float = 0.0
    divert_dv: float = 0.0
    isp: float = 350.0
    tw_max: float = 3.0
    dt: float = 0.2
    tol: float = 0.01

    def __post_init__(self) -> None:
        if self.start_mach is not None:
            validate.in_range("descent start_mach", self.start_mach, 0.05, 10.0)
        validate.non_negative("descent start_altitude", self.start_altitude, "m")
        validate.non_negative("descent target_altitude", self.target_altitude, "m")
        validate.non_negative("descent divert_dv", self.divert_dv, "m/s")
        validate.positive("descent isp", self.isp, "s")
        validate.in_range("descent tw_max", self.tw_max, 0.0, 10.0, low_open=True)
        validate.in_range("descent dt", self.dt, 1e-4, 1.0, "s")
        validate.positive("descent tol", self.tol, "m")


@dataclass
class DescentResult:
    """Outcome of :func:`solve`: ``thrust`` (N), ``feasible`` and ``reason``, the final
    ``segment``, ``iterations`` [(thrust N, miss m)], ``propellant`` (kg, the gravity turn)
    and ``divert_propellant`` (kg)."""

    feasible: bool
    reason: str
    thrust: float
    segment: segment.Segment | None
    iterations: list = field(default_factory=list)
    propellant: float = 0.0
    divert_propellant: float = 0.0


def _prepare(ctx, gt, dt, h_target, history=False):
    """The prepared segment, made once per case's objects and settings
    (:func:`aeroshell.trajectory.reuse.derived`): it depends on the case, not on the design, and
    a GA flies each ~10 times per design (3 preparations a descent, ~6 % of an evaluation)."""
    kind = ("descent", gt, float(dt), float(h_target), ctx.stride, bool(history))
    return reuse.derived(kind, (ctx.planet, ctx.atmosphere, ctx.aero, ctx.heating),
                         lambda: _prepare_new(ctx, gt, dt, h_target, history))


def _prepare_new(ctx, gt, dt, h_target, history):
    th = Thrust(mode=1, thrust=0.0, isp=gt.isp)
    ev = [Event("speed_zero", "speed", V_STOP, -1, True)]
    return segment.prepare(ctx.planet, ctx.atmosphere, ctx.aero, th, ctx.bank_mach,
                           ctx.bank_rad, ctx.heating, dt, ev, stride=ctx.stride,
                           alt_floor=h_target - 20e3, history=history)


def _miss(event, y_end, radius, h_target):
    """How far above the target altitude (m) a burn stopped the vehicle; one that never
    stopped it (too little thrust) gives the altitude it reached, at least 20 km below."""
    miss = y_end[0] - radius - h_target
    return miss if event == "speed_zero" else min(miss, -20e3)


def _fly(prep, y0, t0, thrust, h_target, t_max, radius):
    seg = segment.run_prepared(prep, y0, t0, t0 + t_max, thrust)
    return seg, _miss(seg.event, seg.y, radius, h_target)


@dataclass(frozen=True)
class _Ctx:
    planet: object
    atmosphere: object
    aero: object
    heating: object
    bank_mach: np.ndarray
    bank_rad: np.ndarray
    stride: int = 1
    history: bool = True


def solve(planet, atmosphere, aero, heating, y0, t0: float, entry_mass: float,
          gt: GravityTurn, ground_altitude: float = 0.0, t_max: float = 600.0,
          history: bool = True, stride: int = 1, max_iter: int = 40) -> DescentResult:
    """Find the constant thrust that brings the speed to zero at the target altitude.

    Parameters
    ----------
    planet, atmosphere, aero, heating
        As for the rest of the flight (``aero`` the vehicle in its descent configuration).
    y0, t0
        State (:mod:`aeroshell.trajectory.eom` layout) and time (s) at the start of the burn.
    entry_mass
        Entry mass (kg), for the thrust-to-weight limit.
    gt
        The :class:`GravityTurn`.
    ground_altitude
        Altitude of the ground (m) on the planet's datum; the target is above it.
    """
    h_target = ground_altitude + gt.target_altitude
    ctx = _Ctx(planet, atmosphere, aero, heating, np.ones(1), np.zeros(1), stride, False)
    R = planet.radius
    search = _prepare(ctx, gt, max(gt.dt, SEARCH_DT), h_target)
    stol = gt.tol * SEARCH_TOL_FACTOR

    fly_search = segment.end_state(search)

    def fly_s(thrust):  # the miss (m) of _fly, without a Segment per flight
        return _miss(*fly_search(y0, t0, t0 + t_max, thrust), R, h_target)

    m0 = float(y0[6])
    g = planet.surface_gravity
    t_cap = gt.tw_max * entry_mass * g
    v0 = float(y0[3])
    h0 = float(y0[0] - planet.radius - h_target)
    iters = []
    if h0 <= 0.0:
        return DescentResult(False, f"the descent starts {-h0:.1f} m below the target "
                             "altitude", 0.0, None)
    # first guess: constant deceleration over the available height, along the vertical
    t_a = min(max(m0 * (v0 * v0 / (2.0 * h0) + g), 0.3 * m0 * g), t_cap)
    f_a = fly_s(t_a)
    iters.append((t_a, f_a))
    if f_a < 0.0:
        # too little: the largest thrust allowed is the upper bracket, or nothing will do
        f_hi = fly_s(t_cap) if t_a < t_cap else f_a
        if f_hi < stol and gt.dt < COARSE_DT:  # decided (and reported) at COARSE_DT
            f_hi = _fly(_prepare(ctx, gt, COARSE_DT, h_target), y0, t0, t_cap, h_target,
                        t_max, R)[1]
        iters.append((t_cap, f_hi))
        if f_hi < 0.0:
            return DescentResult(False, f"cannot stop above the target altitude within T/W "
                                 f"{gt.tw_max:g} (Mars weight, {t_cap:.4g} N): at that thrust "
                                 f"the speed reaches zero {-f_hi:.1f} m below it", t_cap, None,
                                 iters)
        t_lo, f_lo, t_hi_b, f_hi_b = t_a, f_a, t_cap, f_hi
    else:
        # enough: step down (secant extrapolation after the first step) to a lower bracket
        t_hi_b, f_hi_b = t_a, f_a
        tt, ff = 0.9 * t_a, None
        t_lo = f_lo = None
        for _ in range(20):
            ff = fly_s(tt)
            iters.append((tt, ff))
            if ff < 0.0:
                t_lo, f_lo = tt, ff
                break
            prev_t, prev_f = t_hi_b, f_hi_b
            t_hi_b, f_hi_b = tt, ff
            step = ff * (tt - prev_t) / (ff - prev_f) if ff != prev_f else 0.2 * tt
            tt = max(tt - 1.1 * step, 0.5 * tt) if step > 0 else 0.8 * tt
        if f_lo is None:
            return DescentResult(False, "no thrust stops the vehicle at the target altitude "
                                 "(it stops above it even with little thrust)", tt, None, iters)
    # secant iteration from the two latest points, kept inside [t_lo, t_hi_b]
    x0, f0 = t_lo, f_lo
    x1, f1 = t_hi_b, f_hi_b
    side = 0
    for _ in range(max_iter):
        x = x1 - f1 * (x1 - x0) / (f1 - f0) if f1 != f0 else 0.5 * (t_lo + t_hi_b)
        if not (t_lo < x < t_hi_b):
            x = 0.5 * (t_lo + t_hi_b)
        fx = fly_s(x)
        iters.append((x, fx))
        if abs(fx) <= stol:
            break
        if fx < 0.0:
            t_lo, f_lo = x, fx
            if side == -1:
                f_hi_b *= 0.5
            side = -1
        else:
            t_hi_b, f_hi_b = x, fx
            if side == 1:
                f_lo *= 0.5
            side = 1
        x0, f0, x1, f1 = x1, f1, x, fx
    thrust = iters[-1][0]
    if abs(iters[-1][1]) > stol:
        return DescentResult(False, f"the thrust iteration did not converge (miss "
                             f"{iters[-1][1]:.3g} m)", thrust, None, iters)
    # the search's residual and its step's error: one secant step with the search's slope
    # after a flight at COARSE_DT (when finer than the search), then the polish at gt.dt
    slope = _slope(iters)
    if COARSE_DT < search.dt and gt.dt < COARSE_DT:
        _, miss = _fly(_prepare(ctx, gt, COARSE_DT, h_target), y0, t0, thrust, h_target,
                       t_max, R)
        iters.append((thrust, miss))
        thrust = min(thrust - miss / slope, t_cap)
    final = _prepare(ctx, gt, gt.dt, h_target, history=history)
    for _ in range(6):
        seg, miss = _fly(final, y0, t0, thrust, h_target, t_max, R)
        iters.append((thrust, miss))
        if abs(miss) <= gt.tol:
            break
        thrust = min(thrust - miss / slope, t_cap)
    else:
        return DescentResult(False, f"the thrust iteration did not converge at the fine "
                             f"step (miss {miss:.3g} m)", thrust, None, iters)
    prop = m0 - float(seg.y[6])
    m_end = float(seg.y[6])
    divert = m_end * (1.0 - math.exp(-gt.divert_dv / (gt.isp * G0))) if gt.divert_dv else 0.0
    return DescentResult(True, "", thrust, seg, iters, prop, divert)
