"""Freestream and gas: the Rayleigh pitot ``Cp_max``, flow directions, pressure-model tables.

Conventions (README, binding): angles are radians here; the unit vector of the air velocity
relative to the body is ``v = (cos a cos b, -sin b, sin a cos b)``; ``alpha`` is positive nose-up
(freestream from below), ``beta`` positive with the freestream from the vehicle's right.

Gas default
-----------
:class:`Gas` defaults to ``gamma = 1.29``: the ratio of specific heats of CO2 at Mars freestream
temperatures (150-250 K, calorically perfect, frozen). It gives ``Cp_max(M=inf) = 1.877``. An
effective shock-layer value (``gamma ~ 1.1-1.2`` for the dissociating CO2 of a fast entry, giving
``Cp_max ~ 1.91-1.95``) can be chosen per run (``--gamma`` on the CLI). Modified-Newtonian force
ratios such as L/D do not depend on ``gamma`` at all.

Validity
--------
All models here are hypersonic local-inclination methods. :data:`MACH_WARN` (= 5) is the
documented threshold: a Mach number below it raises :class:`HypersonicWarning`; a Mach number
below 1 is an error (the Rayleigh pitot relation needs a normal shock).
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass

import numpy as np
from aeroshell.checks import validate

#: Below this freestream Mach number the hypersonic models warn (:class:`HypersonicWarning`).
MACH_WARN = 5.0
#: Below this Mach number the models refuse to run (``ValueError``).
MACH_MIN = 1.0

#: Pressure models understood by :func:`model_code` (names used by the CLI and the tables).
MODELS = ("newtonian", "modified-newtonian", "tangent-wedge", "tangent-cone", "newtonian-pm")

#: Models evaluated through Cp(n.v) lookup tables (:func:`model_table`).
TABLE_MODELS = ("tangent-wedge", "tangent-cone", "newtonian-pm")

#: Integer codes passed to the numba kernels.
MODEL_NEWTONIAN = 0
MODEL_MODIFIED = 1
MODEL_TANGENT_WEDGE = 2
MODEL_TANGENT_CONE = 3
MODEL_NEWTONIAN_PM = 4

#: Number of points of the Cp(n.v) lookup tables of the tangent-wedge model.
TABLE_POINTS = 4097


class HypersonicWarning(UserWarning):
    """A Newtonian-family model was asked for a Mach number below :data:`MACH_WARN`."""


@dataclass(frozen=True)
class Gas:
    """A calorically perfect gas.

    Parameters
    ----------
    name
        A label stored in the table metadata.
    gamma
        Ratio of specific heats (-), in (1, 5/3]. Default 1.29 (cold CO2, see module notes).
    """

    name: str = "mars-co2"
    gamma: float = 1.29

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ValueError(f"gas name must be a non-empty string, got {self.name!r}")
        g = validate.in_range("gamma", self.gamma, 1.0, 5.0 / 3.0, low_open=True)
        object.__setattr__(self, "gamma", g)


def check_mach(mach: float, name: str = "mach", warn: bool = True) -> float:
    """Validate a freestream Mach number (``np.inf`` allowed).

    Raises ``ValueError`` for NaN or values below :data:`MACH_MIN`; warns
    (:class:`HypersonicWarning`) below :data:`MACH_WARN`.
    """
    try:
        m = float(mach)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name} must be a number >= {MACH_MIN:g} (or inf), got {mach!r}"
        ) from None
    if math.isnan(m) or m < MACH_MIN:
        raise ValueError(
            f"{name} must be >= {MACH_MIN:g} (or inf) for these hypersonic models, got {m:g}"
        )
    if warn and m < MACH_WARN:
        warnings.warn(
            f"{name} = {m:g} is below {MACH_WARN:g}: Newtonian/local-inclination aerodynamics "
            "is hypersonic theory and loses accuracy here",
            HypersonicWarning,
            stacklevel=3,
        )
    return m


def model_code(model: str) -> int:
    """Kernel code of a pressure model name (``ValueError`` listing the valid names)."""
    validate.choice("model", model, MODELS)
    return MODELS.index(model)


def cp_max(mach: float, gamma: float) -> float:
    """Stagnation pressure coefficient behind a normal shock (Rayleigh pitot formula).

    Parameters
    ----------
    mach
        Freestream Mach number (-), >= 1; ``np.inf`` gives the hypersonic limit
        ``[(g+1)^2/(4g)]^(g/(g-1)) * 4/(g+1)``.
    gamma
        Ratio of specific heats (-).

    Returns
    -------
    float
        ``Cp_max = (p02/p_inf - 1) / (gamma M^2 / 2)`` (-); 1.839 for air at M = inf.
    """
    g = validate.in_range("gamma", gamma, 1.0, 5.0 / 3.0, low_open=True)
    m = check_mach(mach, warn=False)
    if math.isinf(m):
        return ((g + 1.0) ** 2 / (4.0 * g)) ** (g / (g - 1.0)) * 4.0 / (g + 1.0)
    m2 = m * m
    p02 = ((g + 1.0) ** 2 * m2 / (4.0 * g * m2 - 2.0 * (g - 1.0))) ** (g / (g - 1.0)) * (
        (1.0 - g + 2.0 * g * m2) / (g + 1.0)
    )
    return (p02 - 1.0) * 2.0 / (g * m2)


def freestream_direction(alpha: float, beta: float) -> np.ndarray:
    """Unit vector of the air velocity relative to the body, body axes.

    Parameters
    ----------
    alpha, beta
        Angle of attack and sideslip (rad).

    Returns
    -------
    numpy.ndarray
        ``(cos a cos b, -sin b, sin a cos b)``.
    """
    a = validate.number("alpha", alpha, "rad")
    b = validate.number("beta", beta, "rad")
    return np.array([math.cos(a) * math.cos(b), -math.sin(b), math.sin(a) * math.cos(b)])


def freestream_directions(alpha: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """Vectorised :func:`freestream_direction` for arrays of equal shape (rad) -> ``(n, 3)``."""
    a = np.asarray(alpha, dtype=float).ravel()
    b = np.asarray(beta, dtype=float).ravel()
    return np.column_stack([np.cos(a) * np.cos(b), -np.sin(b), np.sin(a) * np.cos(b)])


def wind_axes(alpha: float, beta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Drag, side-force and lift unit vectors ``(v, s, l)`` in body axes (rad in).

    ``v`` is the freestream direction, ``l = (-sin a, 0, cos a)`` (up, normal to ``v``) and
    ``s = l x v`` (to the right; ``+y`` at zero sideslip).
    """
    v = freestream_direction(alpha, beta)
    l = np.array([-math.sin(alpha), 0.0, math.cos(alpha)])
    s = np.cross(l, v)
    return v, s, l


# --------------------------------------------------------------------------------------------
# Local-inclination pressure relations (numpy; tabulated for the kernels)
# --------------------------------------------------------------------------------------------


def prandtl_meyer(mach: np.ndarray, gamma: float) -> np.ndarray:
    """Prandtl-Meyer function nu(M) (rad) for M >= 1."""
    m = np.asarray(mach, dtype=float)
    k = (gamma + 1.0) / (gamma - 1.0)
    r = np.sqrt(np.maximum(m * m - 1.0, 0.0))
    return np.sqrt(k) * np.arctan(np.sqrt(1.0 / k) * r) - np.arctan(r)


def _inverse_prandtl_meyer(nu: np.ndarray, gamma: float) -> np.ndarray:
    """Mach number with nu(M) = nu (vectorised bisection in log M; nu below nu_max)."""
    nu = np.asarray(nu, dtype=float)
    lo = np.zeros_like(nu)  # log(1)
    hi = np.full_like(nu, math.log(1e8))
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        f = prandtl_meyer(np.exp(mid), gamma) - nu
        hi = np.where(f > 0.0, mid, hi)
        lo = np.where(f > 0.0, lo, mid)
    return np.exp(0.5 * (lo + hi))


def oblique_shock_cp(delta: np.ndarray, mach: float, gamma: float) -> tuple[np.ndarray, float]:
    """Tangent-wedge pressure coefficient for flow deflections ``delta`` (rad, >= 0).

    Weak attached oblique shock from the theta-beta-M relation, written in ``1/M^2`` so that
    ``mach = inf`` is the hypersonic limit. Beyond the detachment angle the coefficient is
    blended to the stagnation value: ``Cp = Cp_d + (Cp_max - Cp_d)(sin^2 d - sin^2 d_d)/(1 - sin^2
    d_d)`` (continuous, and ``Cp_max`` at normal incidence).

    Returns
    -------
    (numpy.ndarray, float)
        ``Cp(delta)`` and the detachment angle (rad).
    """
    g = gamma
    inv = 0.0 if math.isinf(mach) else 1.0 / (mach * mach)
    mu = math.asin(math.sqrt(inv)) if inv > 0.0 else 0.0
    beta = np.linspace(mu, 0.5 * math.pi, 40001)
    s2 = np.sin(beta) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        theta = np.arctan(2.0 / np.tan(beta) * (s2 - inv) / (g + np.cos(2.0 * beta) + 2.0 * inv))
    theta[0] = 0.0
    theta[-1] = 0.0
    imax = int(np.argmax(theta))
    theta_max = float(theta[imax])
    d = np.asarray(delta, dtype=float)
    b_weak = np.interp(np.minimum(d, theta_max), theta[: imax + 1], beta[: imax + 1])
    cp = 4.0 / (g + 1.0) * (np.sin(b_weak) ** 2 - inv)
    cp_d = 4.0 / (g + 1.0) * (math.sin(beta[imax]) ** 2 - inv)
    cpm = cp_max(mach, g)
    sd2 = math.sin(theta_max) ** 2
    blend = cp_d + (cpm - cp_d) * (np.sin(d) ** 2 - sd2) / (1.0 - sd2)
    return np.where(d > theta_max, blend, cp), theta_max


def prandtl_meyer_cp(delta: np.ndarray, mach: float, gamma: float) -> np.ndarray:
    """Expansion pressure coefficient for turning ``delta`` (rad, >= 0) away from the freestream.

    Prandtl-Meyer from freestream: ``nu(M2) = nu(M) + delta``; isentropic ``p2/p``; vacuum
    ``Cp = -2/(gamma M^2)`` once ``nu`` exceeds ``nu_max``. Zero at ``mach = inf``.
    """
    d = np.asarray(delta, dtype=float)
    if math.isinf(mach):
        return np.zeros_like(d)
    g = gamma
    nu_max = 0.5 * math.pi * (math.sqrt((g + 1.0) / (g - 1.0)) - 1.0)
    nu = float(prandtl_meyer(np.array(mach), g)) + d
    vac = nu >= nu_max
    m2 = _inverse_prandtl_meyer(np.minimum(nu, nu_max * (1.0 - 1e-12)), g)
    t1 = 1.0 + 0.5 * (g - 1.0) * mach * mach
    t2 = 1.0 + 0.5 * (g - 1.0) * m2 * m2
    p_ratio = (t1 / t2) ** (g / (g - 1.0))
    cp = (p_ratio - 1.0) * 2.0 / (g * mach * mach)
    return np.where(vac, -2.0 / (g * mach * mach), cp)


def _windward_leeward_table(windward, mach: float, gamma: float, points: int) -> np.ndarray:
    """Cp on a uniform grid ``c = n.v = -1 ... 1``: ``windward(deflection)`` where ``c < 0``
    (deflection ``asin(-c)``), Prandtl-Meyer expansion through ``asin(c)`` where ``c >= 0``."""
    c = np.linspace(-1.0, 1.0, points)
    wind = c < 0.0
    cp = np.empty(points)
    cp[wind] = windward(np.arcsin(-c[wind]))
    cp[~wind] = prandtl_meyer_cp(np.arcsin(c[~wind]), mach, gamma)
    return cp


def tangent_wedge_table(mach: float, gamma: float, points: int = TABLE_POINTS) -> np.ndarray:
    """Cp as a function of ``c = n.v`` on a uniform grid ``c = -1 ... 1`` (``points`` values).

    ``c < 0``: windward, deflection ``asin(-c)``, tangent wedge (:func:`oblique_shock_cp`);
    ``c > 0``: leeward, expansion ``asin(c)`` (:func:`prandtl_meyer_cp`).
    """
    return _windward_leeward_table(
        lambda d: oblique_shock_cp(d, mach, gamma)[0], mach, gamma, points)


@functools.lru_cache(maxsize=64)
def taylor_maccoll(mach: float, gamma: float, n_beta: int = 400,
                   step_deg: float = 0.05) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact conical flow (Taylor-Maccoll) over a range of shock angles.

    For each shock angle ``beta`` (from just above the Mach angle to 89.5 deg) the flow behind
    the conical shock is integrated (RK4, ``step_deg``, all shock angles at once) inwards to
    the cone surface, where the polar velocity vanishes. ``mach = inf`` is taken as 1e6.

    Returns
    -------
    (beta, cone_angle, cp) : arrays (rad, rad, -)
        The weak branch only, with ``cone_angle`` increasing up to the detachment angle (its
        last value); ``cp`` is the cone-surface pressure coefficient.
    """
    g = float(gamma)
    m = 1e6 if math.isinf(mach) else float(mach)
    mu = math.asin(1.0 / m)
    beta = np.linspace(mu + math.radians(0.05), math.radians(89.5), n_beta)
    m1n2 = (m * np.sin(beta)) ** 2
    m2n2 = (1.0 + 0.5 * (g - 1.0) * m1n2) / (g * m1n2 - 0.5 * (g - 1.0))
    turn = np.arctan(2.0 / np.tan(beta) * (m1n2 - 1.0) / (m * m * (g + np.cos(2 * beta)) + 2.0))
    m2sq = m2n2 / np.sin(beta - turn) ** 2
    vmax = (2.0 / ((g - 1.0) * m2sq) + 1.0) ** -0.5  # V / V_max behind the shock
    vr = vmax * np.cos(beta - turn)
    vt = -vmax * np.sin(beta - turn)
    th = beta.copy()
    k = 0.5 * (g - 1.0)
    h = -math.radians(step_deg)

    def rhs(t, r, s):
        a = k * (1.0 - r * r - s * s)
        return s, (s * s * r - a * (2.0 * r + s / np.tan(t))) / (a - s * s)

    done = np.zeros(beta.size, dtype=bool)
    cone = np.full(beta.size, np.nan)
    vr_c = np.full(beta.size, np.nan)
    for _ in range(int(0.5 * math.pi / -h) + 10):
        idx = np.flatnonzero(~done)
        if idx.size == 0:
            break
        t, r, s = th[idx], vr[idx], vt[idx]
        k1r, k1s = rhs(t, r, s)
        k2r, k2s = rhs(t + 0.5 * h, r + 0.5 * h * k1r, s + 0.5 * h * k1s)
        k3r, k3s = rhs(t + 0.5 * h, r + 0.5 * h * k2r, s + 0.5 * h * k2s)
        k4r, k4s = rhs(t + h, r + h * k3r, s + h * k3s)
        r2 = r + h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r)
        s2 = s + h / 6.0 * (k1s + 2.0 * k2s + 2.0 * k3s + k4s)
        cross = (s2 >= 0.0) | (t + h <= 1e-4)
        w = np.where(cross, s / np.where(cross, s - s2, 1.0), 0.0)  # to v_theta = 0
        hit = idx[cross]
        cone[hit] = (t + w * h)[cross]
        vr_c[hit] = (r + w * (r2 - r))[cross]
        done[hit] = True
        go = idx[~cross]
        th[go], vr[go], vt[go] = (t + h)[~cross], r2[~cross], s2[~cross]
    mc2 = 2.0 / ((g - 1.0) * (1.0 / vr_c ** 2 - 1.0))
    p2 = 1.0 + 2.0 * g / (g + 1.0) * (m1n2 - 1.0)
    pc = p2 * ((1.0 + k * m2sq) / (1.0 + k * mc2)) ** (g / (g - 1.0))
    cp = (pc - 1.0) * 2.0 / (g * m * m)
    ok = np.isfinite(cone) & np.isfinite(cp)
    beta, cone, cp = beta[ok], cone[ok], cp[ok]
    imax = int(np.argmax(cone))
    out = (beta[: imax + 1], cone[: imax + 1], cp[: imax + 1])
    for a in out:
        a.setflags(write=False)
    return out


def tangent_cone_cp(delta: np.ndarray, mach: float, gamma: float) -> tuple[np.ndarray, float]:
    """Tangent-cone pressure coefficient for surface inclinations ``delta`` (rad, >= 0).

    The surface pressure of the exact circular cone of half-angle ``delta``
    (:func:`taylor_maccoll`); beyond the cone's detachment angle blended to ``Cp_max`` as in
    :func:`oblique_shock_cp`. Returns ``Cp(delta)`` and the detachment angle (rad).
    """
    _, cone, cpc = taylor_maccoll(float(mach), float(gamma))
    d = np.asarray(delta, dtype=float)
    th = np.concatenate([[0.0], cone])
    cps = np.concatenate([[0.0], cpc])
    det, cp_d = float(cone[-1]), float(cpc[-1])
    cp = np.interp(np.minimum(d, det), th, cps)
    cpm = cp_max(mach, gamma)
    sd2 = math.sin(det) ** 2
    blend = cp_d + (cpm - cp_d) * (np.sin(d) ** 2 - sd2) / (1.0 - sd2)
    return np.where(d > det, blend, cp), det


def tangent_cone_table(mach: float, gamma: float, points: int = TABLE_POINTS) -> np.ndarray:
    """Cp against ``c = n.v`` (as :func:`tangent_wedge_table`): tangent cone windward,
    Prandtl-Meyer leeward."""
    return _windward_leeward_table(
        lambda d: tangent_cone_cp(d, mach, gamma)[0], mach, gamma, points)


def newtonian_pm_table(mach: float, gamma: float, points: int = TABLE_POINTS) -> np.ndarray:
    """Cp against ``c = n.v`` (as :func:`tangent_wedge_table`): modified Newtonian
    ``Cp_max sin^2(deflection)`` on windward faces, Prandtl-Meyer expansion on leeward faces."""
    k = cp_max(mach, gamma)
    return _windward_leeward_table(lambda d: k * np.sin(d) ** 2, mach, gamma, points)


def model_table(model: str, mach: float, gamma: float) -> np.ndarray:
    """The Cp(n.v) lookup table of a table model (:data:`TABLE_MODELS`), cached per
    ``(model, mach, gamma)`` and returned read-only (copy it to modify it)."""
    validate.choice("model", model, TABLE_MODELS)
    return _model_table(model, float(mach), float(gamma))


@functools.lru_cache(maxsize=256)
def _model_table(model: str, mach: float, gamma: float) -> np.ndarray:
    if model == "tangent-wedge":
        t = tangent_wedge_table(mach, gamma)
    elif model == "tangent-cone":
        t = tangent_cone_table(mach, gamma)
    else:
        t = newtonian_pm_table(mach, gamma)
    t.setflags(write=False)
    return t


def base_cp(mach: float, gamma: float, base: str) -> float:
    """Pressure coefficient on shadowed area.

    ``"zero"`` (default: ``p = p_inf``, the Newtonian convention), ``"vacuum"``
    (``-2/(gamma M^2)``) or ``"one-over-m2"`` (the empirical base pressure ``-1/M^2``).
    All three are 0 at ``mach = inf``.
    """
    validate.choice("base", base, BASES)
    if base == "zero" or math.isinf(mach):
        return 0.0
    if base == "vacuum":
        return -2.0 / (gamma * mach * mach)
    return -1.0 / (mach * mach)


#: Shadow-pressure options of :func:`base_cp`.
BASES = ("zero", "vacuum", "one-over-m2")
