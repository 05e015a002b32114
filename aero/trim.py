"""Trim and static stability: trim angles for a CG, CG trim lines for a trim angle.

Conventions (README, binding): radians inside, body axes with the origin at the nose, ``x``
aft, ``z`` up; ``Cm`` positive nose-up, static stability ``Cm_alpha < 0`` (per radian).

Trim angle for a CG
    :func:`trim_points` finds every angle of attack in a range where ``Cm`` about the CG
    vanishes (a sign change on a 1-degree grid, refined by Brent's method on the panel solver,
    or by linear interpolation of an :class:`aero.table.AeroTable`), with ``Cm_alpha`` at trim
    and the stability flag. A CG off the symmetry plane (``y != 0``) also needs a sideslip:
    each trim is then refined to ``Cm = Cn = 0`` in ``(alpha, beta)``. :func:`trim_angle`
    picks the statically stable trim nearest to zero angle of attack.

CG trim line for a trim angle
    At a given ``alpha_T`` the moment about a CG ``p = (x, 0, z)`` is (README signs)
    ``Cm(p) = Cm_0 + (x CN - z CA) / L`` with ``Cm_0`` about the nose. ``Cm(p) = 0`` is the
    line of action of the aerodynamic resultant: every CG on it trims at ``alpha_T``.
    Along it ``Cm_alpha(p) = Cm_0,alpha + (x CN_alpha - z CA_alpha) / L`` varies linearly
    (derivatives by central differences of the solver, step :data:`STEP`), so the line has
    at most one neutral point, which splits it into a stable and an unstable part.
    :func:`trim_line` clips the line to the interior of the vehicle (the CGs one can build).

The line of action crosses the body axis at the axial centre of pressure
``x_cp = -Cm_0 L / CN``. For a body of revolution in Newtonian flow whose windward faces stay
windward (no face changes side), the force and the moment are quadratic forms of the
freestream direction, ``F = sum A (n.v)^2 n``: by axial symmetry ``CN`` and ``Cm_0`` are both
proportional to ``sin(alpha) cos(alpha)``, so ``x_cp`` does not depend on ``alpha``. For a
sphere-cone that holds while the forebody is wholly windward (``|alpha|`` below the cone
half-angle, 70 deg) and the backshell wholly leeward (``|alpha|`` below the backshell
half-angle, 46.63 deg for the Pathfinder-like body): ``x_cp`` = 10.352 m = 1.035 D for the
paper's 10 m body at every ``|alpha| < 46.6 deg`` (``TrimLine.axis_crossing``; 10.351 m on
the 0.2 m mesh), where ``Cm_alpha`` also vanishes (the neutral point).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from aero import panel
from aero.panel import Reference
from geometry import validate

#: Central-difference step for Cm_alpha (rad).
STEP = math.radians(0.25)
#: Grid step used to bracket the trim angles (rad).
GRID_STEP = math.radians(1.0)
#: Default angle-of-attack range searched for trim with a mesh (rad).
DEFAULT_RANGE = (-math.radians(90.0), math.radians(90.0))
#: Number of probe points used to find where a line enters and leaves the body.
_PROBES = 4001


def moments_about(coeffs, reference: Reference, point):
    """Moment coefficients about ``point`` (m, body axes) instead of the reference's point.

    ``coeffs`` is a dict or DataFrame with ``CA CY CN Cl Cm Cn`` made with ``reference``;
    the result is a copy with ``Cl Cm Cn`` about ``point`` (``M' = M + (P - P') x F``).
    """
    return panel.transfer_moments(coeffs, reference.moment_point, point, reference.length)


def _is_table(source) -> bool:
    return hasattr(source, "frame") and hasattr(source, "reference") and hasattr(source, "select")


def _cg(cg) -> np.ndarray:
    p = validate.finite_array("cg", cg, "m")
    if p.size != 3:
        raise ValueError(f"cg must be three numbers x,y,z (m), got {p.size}")
    return p


def check_inside(mesh, point, name: str = "cg") -> None:
    """Raise ``ValueError`` if ``point`` (m) is not inside the closed ``mesh``."""
    p = np.asarray(point, dtype=float).reshape(1, 3)
    if not bool(mesh.contains(p)[0]):
        lo, hi = np.asarray(mesh.bounds)
        raise ValueError(
            f"{name} ({p[0, 0]:g}, {p[0, 1]:g}, {p[0, 2]:g}) m is outside the vehicle "
            f"(bounds x [{lo[0]:.4g}, {hi[0]:.4g}], y [{lo[1]:.4g}, {hi[1]:.4g}], "
            f"z [{lo[2]:.4g}, {hi[2]:.4g}] m)"
        )


# --------------------------------------------------------------------------------------------
# trim angle for a CG
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TrimPoint:
    """One trim condition.

    Attributes
    ----------
    alpha, beta
        Trim angle of attack and sideslip (rad).
    cm_alpha
        ``dCm/dalpha`` about the CG at trim (per rad).
    stable
        ``cm_alpha < 0`` (and ``cn_beta > 0`` when the sideslip was solved for).
    cg
        The CG (m, body axes).
    coefficients
        ``CA CY CN CD CS CL Cl Cm Cn LD`` at trim, moments about the CG.
    cn_beta
        ``dCn/dbeta`` at trim (per rad); NaN when not computed.
    """

    alpha: float
    beta: float
    cm_alpha: float
    stable: bool
    cg: tuple[float, float, float]
    coefficients: dict = field(default_factory=dict)
    cn_beta: float = math.nan

    def __post_init__(self) -> None:
        validate.in_range("alpha", self.alpha, -math.pi, math.pi, "rad")
        validate.in_range("beta", self.beta, -0.5 * math.pi, 0.5 * math.pi, "rad")
        validate.number("cm_alpha", self.cm_alpha, "1/rad")

    @property
    def alpha_deg(self) -> float:
        """Trim angle of attack (deg)."""
        return math.degrees(self.alpha)

    @property
    def beta_deg(self) -> float:
        """Trim sideslip (deg)."""
        return math.degrees(self.beta)

    def as_dict(self) -> dict:
        """JSON-ready: angles in degrees (``alpha_deg``), derivatives per radian."""
        return {
            "alpha_deg": self.alpha_deg, "beta_deg": self.beta_deg,
            "cm_alpha": self.cm_alpha, "cn_beta": None if math.isnan(self.cn_beta)
            else self.cn_beta, "stable": bool(self.stable), "cg": list(self.cg),
            "coefficients": {k: float(v) for k, v in self.coefficients.items()},
        }


def _aero_kw(kw: dict) -> dict:
    allowed = {"model", "gas", "shadow", "base", "samples"}
    bad = sorted(set(kw) - allowed)
    if bad:
        raise ValueError(f"unknown aerodynamic option(s) {', '.join(bad)}; "
                         f"valid: {', '.join(sorted(allowed))}")
    return kw


def _table_curve(table, beta: float, mach: float):
    """Rows of ``table`` at one beta and Mach, as radians and arrays (sorted by alpha)."""
    rows = table.select(beta_deg=math.degrees(beta), mach=mach)
    a = np.radians(rows["alpha_deg"].to_numpy())
    if a.size < 2:
        raise ValueError("the table needs at least two angles of attack at this beta and Mach")
    return a, rows


def _check_table_alpha(a: np.ndarray, lo: float, hi: float) -> None:
    eps = 1e-9
    if lo < a[0] - eps or hi > a[-1] + eps:
        raise ValueError(
            f"alpha {math.degrees(lo):g}..{math.degrees(hi):g} deg is outside the table "
            f"(alpha_deg {math.degrees(a[0]):g}..{math.degrees(a[-1]):g})"
        )


def _table_at(table, alpha: float, beta: float, mach: float) -> dict:
    """Coefficients interpolated linearly in alpha (moments about the table's point)."""
    a, rows = _table_curve(table, beta, mach)
    _check_table_alpha(a, alpha, alpha)
    return {k: float(np.interp(alpha, a, rows[k].to_numpy())) for k in panel.COEFFICIENTS}


def _table_slope(table, alpha: float, beta: float, mach: float) -> dict:
    """d(coefficient)/d(alpha) (per rad) of the linear interpolant at ``alpha`` (the slope of
    the segment containing it; the mean of both at a node)."""
    a, rows = _table_curve(table, beta, mach)
    _check_table_alpha(a, alpha, alpha)
    out = {}
    for k in panel.COEFFICIENTS:
        y = rows[k].to_numpy()
        s = np.diff(y) / np.diff(a)
        j = int(np.clip(np.searchsorted(a, alpha, side="right") - 1, 0, a.size - 2))
        if j > 0 and abs(alpha - a[j]) < 1e-12:
            out[k] = float(0.5 * (s[j - 1] + s[j]))
        else:
            out[k] = float(s[j])
    return out


def trim_points(
    source,
    cg,
    alpha_range: tuple[float, float] | None = None,
    beta: float = 0.0,
    mach: float = np.inf,
    *,
    mesh=None,
    reference: Reference | None = None,
    solve_beta: bool | None = None,
    **aero,
) -> list[TrimPoint]:
    """Every trim angle of attack of a CG in a range.

    Parameters
    ----------
    source
        A mesh (the panel solver is run) or an :class:`aero.table.AeroTable`.
    cg
        Centre of gravity (m, body axes), three numbers. With a mesh source (or ``mesh``
        given) it must lie inside the body.
    alpha_range
        ``(low, high)`` angles of attack searched (rad). Default: :data:`DEFAULT_RANGE`
        for a mesh, the whole table for a table; a range outside the table is refused.
    beta, mach
        Sideslip (rad) and Mach number (-) of the search (must be in the table).
    mesh
        The body, for the inside check when ``source`` is a table.
    reference
        Reference values for a mesh source (default :func:`aero.panel.reference_of`).
    solve_beta
        Also solve for the sideslip that zeroes ``Cn`` (mesh source only). Default: when
        the CG is off the symmetry plane (``|y| > 1e-9 L``).
    **aero
        ``model``, ``gas``, ``shadow``, ``base``, ``samples`` for the panel solver.

    Returns
    -------
    list of TrimPoint
        Sorted by angle of attack; empty when nothing trims in the range.
    """
    p = _cg(cg)
    aero = _aero_kw(aero)
    validate.in_range("beta", beta, -0.5 * math.pi, 0.5 * math.pi, "rad")
    if _is_table(source):
        if mesh is not None:
            check_inside(mesh, p)
        if abs(p[1]) > 1e-9 * source.reference.length:
            raise ValueError(
                f"cg y = {p[1]:g} m is off the symmetry plane: trimming it needs a sideslip "
                "solve, which needs a mesh source (pass the mesh instead of the table)"
            )
        return _table_trims(source, p, alpha_range, beta, mach)
    body = source
    if mesh is not None and mesh is not body:
        raise ValueError("mesh= is only for a table source; pass the mesh as the source")
    check_inside(body, p)
    ref = panel.reference_of(body) if reference is None else reference
    ref_cg = ref.with_moment_point(tuple(p))
    lo, hi = DEFAULT_RANGE if alpha_range is None else alpha_range
    lo = validate.in_range("alpha_range low", lo, -math.pi, math.pi, "rad")
    hi = validate.in_range("alpha_range high", hi, -math.pi, math.pi, "rad")
    if hi <= lo:
        raise ValueError(f"alpha_range must have low < high, got {lo:g}..{hi:g} rad")
    n = max(3, int(math.ceil((hi - lo) / GRID_STEP)) + 1)
    grid = np.linspace(lo, hi, n)
    res = panel.sweep(body, grid, [beta], [mach], reference=ref_cg, **aero)
    cm = res["Cm"]

    def f(a: float) -> float:
        return panel.coefficients(body, a, beta, mach, reference=ref_cg, **aero)["Cm"]

    roots = _roots(grid, cm, f)
    if solve_beta is None:
        solve_beta = abs(p[1]) > 1e-9 * ref.length
    out = []
    for a in roots:
        if solve_beta:
            tp = _trim_2d(body, a, beta, mach, ref_cg, p, aero)
            if tp is not None:
                out.append(tp)
            continue
        out.append(_trim_point(body, a, beta, mach, ref_cg, p, aero))
    return out


def _roots(grid: np.ndarray, y: np.ndarray, f) -> list[float]:
    from scipy.optimize import brentq

    roots = []
    for i in range(grid.size - 1):
        y0, y1 = y[i], y[i + 1]
        if y0 == 0.0:
            roots.append(float(grid[i]))
        elif y0 * y1 < 0.0:
            roots.append(float(brentq(f, grid[i], grid[i + 1], xtol=1e-12, rtol=1e-12)))
    if y[-1] == 0.0:
        roots.append(float(grid[-1]))
    return roots


def _trim_point(body, a, beta, mach, ref_cg, p, aero) -> TrimPoint:
    h = STEP
    r = panel.sweep(body, [a - h, a, a + h], [beta], [mach], reference=ref_cg, **aero)
    cma = float((r["Cm"][2] - r["Cm"][0]) / (2 * h))
    coeffs = {k: float(r[k][1]) for k in panel.COEFFICIENTS}
    return TrimPoint(alpha=a, beta=beta, cm_alpha=cma, stable=cma < 0.0,
                     cg=tuple(float(c) for c in p), coefficients=coeffs)


def _trim_2d(body, a0, b0, mach, ref_cg, p, aero) -> TrimPoint | None:
    from scipy.optimize import root

    def g(x):
        c = panel.coefficients(body, x[0], x[1], mach, reference=ref_cg, **aero)
        return [c["Cm"], c["Cn"]]

    sol = root(g, [a0, b0], method="hybr", options={"xtol": 1e-12})
    if not sol.success or abs(sol.x[1]) >= 0.5 * math.pi or abs(sol.x[0]) > math.pi:
        return None
    a, b = float(sol.x[0]), float(sol.x[1])
    h = STEP
    am = panel.coefficients(body, a - h, b, mach, reference=ref_cg, **aero)
    ap = panel.coefficients(body, a + h, b, mach, reference=ref_cg, **aero)
    bm = panel.coefficients(body, a, b - h, mach, reference=ref_cg, **aero)
    bp = panel.coefficients(body, a, b + h, mach, reference=ref_cg, **aero)
    c = panel.coefficients(body, a, b, mach, reference=ref_cg, **aero)
    cma = (ap["Cm"] - am["Cm"]) / (2 * h)
    cnb = (bp["Cn"] - bm["Cn"]) / (2 * h)
    return TrimPoint(alpha=a, beta=b, cm_alpha=float(cma), stable=bool(cma < 0 and cnb > 0),
                     cg=tuple(float(x) for x in p), coefficients=c, cn_beta=float(cnb))


def _table_trims(table, p, alpha_range, beta, mach) -> list[TrimPoint]:
    a, rows = _table_curve(table, beta, mach)
    if alpha_range is not None:
        lo, hi = (float(x) for x in alpha_range)
        if hi <= lo:
            raise ValueError(f"alpha_range must have low < high, got {lo:g}..{hi:g} rad")
        _check_table_alpha(a, lo, hi)
    else:
        lo, hi = float(a[0]), float(a[-1])
    moved = moments_about(rows, table.reference, tuple(p))
    cm = moved["Cm"].to_numpy()
    out = []
    for i in range(a.size):
        y0 = cm[i]
        y1 = cm[i + 1] if i + 1 < a.size else np.nan
        if y0 == 0.0:
            j, t = min(i, a.size - 2), (0.0 if i + 1 < a.size else 1.0)
        elif y0 * y1 < 0.0:
            j, t = i, y0 / (y0 - y1)
        else:
            continue
        at = float(a[j] + t * (a[j + 1] - a[j]))
        if at < lo - 1e-12 or at > hi + 1e-12:
            continue
        cma = float((cm[j + 1] - cm[j]) / (a[j + 1] - a[j]))
        coeffs = {k: float(moved[k].iloc[j] + t * (moved[k].iloc[j + 1] - moved[k].iloc[j]))
                  for k in panel.COEFFICIENTS}
        out.append(TrimPoint(alpha=at, beta=beta, cm_alpha=cma, stable=cma < 0.0,
                             cg=tuple(float(c) for c in p), coefficients=coeffs))
    return out


def trim_angle(source, cg, alpha_range=None, beta: float = 0.0, mach: float = np.inf,
               **kwargs) -> TrimPoint:
    """The statically stable trim nearest to zero angle of attack (see :func:`trim_points`).

    Raises ``ValueError`` when nothing trims in the range, or only unstable trims exist
    (their angles are listed).
    """
    pts = trim_points(source, cg, alpha_range, beta, mach, **kwargs)
    if not pts:
        raise ValueError("no trim angle in the range: Cm about the CG does not change sign")
    stable = [t for t in pts if t.stable]
    if not stable:
        raise ValueError(
            "no statically stable trim in the range; unstable trims at alpha_deg "
            + ", ".join(f"{t.alpha_deg:.4g}" for t in pts)
        )
    return min(stable, key=lambda t: abs(t.alpha))


# --------------------------------------------------------------------------------------------
# CG trim line
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class TrimLine:
    """The CGs in the symmetry plane that trim at one angle of attack, inside the body.

    Attributes
    ----------
    alpha, beta
        Trim angle of attack and sideslip (rad).
    points
        ``(N, 2)`` CG positions ``(x, z)`` (m) along the line, inside the body.
    cm_alpha
        ``(N,)`` ``dCm/dalpha`` about each point (per rad).
    stable
        ``(N,)`` bool, ``cm_alpha < 0``.
    chords
        ``((x0, z0), (x1, z1))`` where the line enters and leaves the body (m), one per
        piece of the line inside it.
    origin, direction
        A point of the (infinite) line nearest the nose and its unit direction (the
        direction of the aerodynamic force) in ``(x, z)``.
    axis_crossing
        ``x`` (m) where the line crosses the body axis (``z = 0``): the axial centre of
        pressure ``-Cm_0 L / CN``; ``None`` when ``CN = 0``.
    neutral_point
        ``(x, z)`` (m) on the line where ``Cm_alpha = 0`` (``None`` if it is constant);
        it need not lie inside the body.
    coefficients, derivatives
        Coefficients at trim with moments about the nose, and their derivatives in alpha
        (per rad).
    reference
        Reference values (the moment point of ``reference`` is not used).
    """

    alpha: float
    beta: float
    points: np.ndarray
    cm_alpha: np.ndarray
    stable: np.ndarray
    chords: tuple
    origin: tuple[float, float]
    direction: tuple[float, float]
    axis_crossing: float | None
    neutral_point: tuple[float, float] | None
    coefficients: dict
    derivatives: dict
    reference: Reference

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ValueError(f"points must be an (N, 2) array of (x, z) in m, got {pts.shape}")
        if len(self.cm_alpha) != len(pts) or len(self.stable) != len(pts):
            raise ValueError("cm_alpha and stable must have one value per point")

    @property
    def alpha_deg(self) -> float:
        """Trim angle of attack (deg)."""
        return math.degrees(self.alpha)

    def cm_alpha_at(self, x, z):
        """``Cm_alpha`` (per rad) about CG(s) ``(x, 0, z)`` (m)."""
        d = self.derivatives
        L = self.reference.length
        return d["Cm"] + (np.asarray(x) * d["CN"] - np.asarray(z) * d["CA"]) / L

    def cm_at(self, x, z):
        """``Cm`` at trim about CG(s) ``(x, 0, z)`` (m): zero on the line."""
        c = self.coefficients
        L = self.reference.length
        return c["Cm"] + (np.asarray(x) * c["CN"] - np.asarray(z) * c["CA"]) / L

    def stable_segments(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """Pieces of the line inside the body where ``Cm_alpha < 0``: ``((x0, z0), (x1, z1))``."""
        return self._pieces(True)

    def unstable_segments(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """Pieces inside the body where ``Cm_alpha >= 0``."""
        return self._pieces(False)

    def _pieces(self, want_stable: bool):
        out = []
        o = np.asarray(self.origin)
        u = np.asarray(self.direction)
        for c0, c1 in self.chords:
            t0 = float((np.asarray(c0) - o) @ u)
            t1 = float((np.asarray(c1) - o) @ u)
            ts = [t0, t1]
            if self.neutral_point is not None:
                tn = float((np.asarray(self.neutral_point) - o) @ u)
                if t0 < tn < t1:
                    ts = [t0, tn, t1]
            for a, b in zip(ts[:-1], ts[1:], strict=True):
                mid = o + 0.5 * (a + b) * u
                if bool(self.cm_alpha_at(mid[0], mid[1]) < 0.0) == want_stable:
                    out.append((tuple(map(float, o + a * u)), tuple(map(float, o + b * u))))
        return out

    def as_frame(self):
        """``pandas.DataFrame`` with ``x, z`` (m), ``cm_alpha`` (per rad), ``stable``."""
        import pandas as pd

        return pd.DataFrame({"x": self.points[:, 0], "z": self.points[:, 1],
                             "cm_alpha": self.cm_alpha, "stable": self.stable})

    def as_dict(self) -> dict:
        """JSON-ready summary and points (angles in degrees)."""
        return {
            "alpha_deg": self.alpha_deg, "beta_deg": math.degrees(self.beta),
            "reference": self.reference.as_dict(),
            "origin": list(self.origin), "direction": list(self.direction),
            "axis_crossing": self.axis_crossing,
            "neutral_point": None if self.neutral_point is None else list(self.neutral_point),
            "chords": [[list(a), list(b)] for a, b in self.chords],
            "stable_segments": [[list(a), list(b)] for a, b in self.stable_segments()],
            "unstable_segments": [[list(a), list(b)] for a, b in self.unstable_segments()],
            "all_stable": bool(np.all(self.stable)),
            "any_unstable": bool(np.any(~self.stable)),
            "coefficients": {k: float(v) for k, v in self.coefficients.items()},
            "derivatives": {k: float(v) for k, v in self.derivatives.items()},
            "points": [
                {"x": float(x), "z": float(z), "cm_alpha": float(c), "stable": bool(s)}
                for (x, z), c, s in zip(self.points, self.cm_alpha, self.stable, strict=True)
            ],
        }


def trim_line(
    mesh,
    alpha: float,
    beta: float = 0.0,
    mach: float = np.inf,
    *,
    n: int = 101,
    table=None,
    reference: Reference | None = None,
    **aero,
) -> TrimLine:
    """The CG trim line of a vehicle at angle of attack ``alpha`` (rad).

    Parameters
    ----------
    mesh
        The closed body (m); the line is clipped to its interior.
    alpha, beta
        Trim angle of attack and sideslip (rad).
    mach
        Mach number (-).
    n
        Number of points along the inside of the line (>= 2).
    table
        Take the coefficients (and their alpha slopes) from this
        :class:`aero.table.AeroTable` instead of running the solver; an ``alpha`` outside
        the table is refused.
    reference
        Reference values for the solver (default :func:`aero.panel.reference_of`).
    **aero
        ``model``, ``gas``, ``shadow``, ``base``, ``samples`` for the panel solver.

    Returns
    -------
    TrimLine
    """
    aero = _aero_kw(aero)
    validate.in_range("alpha", alpha, -math.pi, math.pi, "rad")
    validate.in_range("beta", beta, -0.5 * math.pi, 0.5 * math.pi, "rad")
    n = validate.integer("n", n, 2, 100_000)
    if table is not None:
        ref0 = table.reference
        c = moments_about(_table_at(table, alpha, beta, mach), ref0, (0.0, 0.0, 0.0))
        d = moments_about(_table_slope(table, alpha, beta, mach), ref0, (0.0, 0.0, 0.0))
        ref = ref0.with_moment_point((0.0, 0.0, 0.0))
    else:
        ref = (panel.reference_of(mesh) if reference is None else reference)
        ref = ref.with_moment_point((0.0, 0.0, 0.0))
        h = STEP
        r = panel.sweep(mesh, [alpha - h, alpha, alpha + h], [beta], [mach], reference=ref,
                        **aero)
        c = {k: float(r[k][1]) for k in panel.COEFFICIENTS}
        d = {k: float((r[k][2] - r[k][0]) / (2 * h)) for k in panel.COEFFICIENTS}
    L = ref.length
    ca, cn, cm0 = c["CA"], c["CN"], c["Cm"]
    norm = math.hypot(ca, cn)
    if norm < 1e-12:
        raise ValueError("the aerodynamic force vanishes at this attitude: no trim line")
    u = np.array([ca, cn]) / norm
    # line: x CN - z CA = -Cm0 L; its point nearest the nose
    o = (-cm0 * L / norm) * np.array([cn, -ca]) / norm
    x_axis = None if abs(cn) < 1e-12 * norm else float(-cm0 * L / cn)
    # Cm_alpha along the line: g(t) = g0 + t g1
    g0 = d["Cm"] + (o[0] * d["CN"] - o[1] * d["CA"]) / L
    g1 = (u[0] * d["CN"] - u[1] * d["CA"]) / L
    neutral = None
    if abs(g1) > 1e-14:
        tn = -g0 / g1
        neutral = (float(o[0] + tn * u[0]), float(o[1] + tn * u[1]))
    chords_t = _inside_intervals(mesh, o, u)
    if not chords_t:
        raise ValueError(
            f"the trim line at alpha = {math.degrees(alpha):g} deg does not pass through the "
            f"vehicle: no CG inside the body trims there (the line crosses the axis at "
            f"x = {x_axis if x_axis is None else round(x_axis, 4)} m)"
        )
    total = sum(t1 - t0 for t0, t1 in chords_t)
    ts = []
    for t0, t1 in chords_t:
        k = max(2, int(round(n * (t1 - t0) / total)))
        ts.append(np.linspace(t0, t1, k))
    t = np.concatenate(ts)
    pts = o[None, :] + t[:, None] * u[None, :]
    cma = g0 + g1 * t
    chords = tuple(
        (tuple(map(float, o + t0 * u)), tuple(map(float, o + t1 * u))) for t0, t1 in chords_t
    )
    return TrimLine(
        alpha=float(alpha), beta=float(beta), points=pts, cm_alpha=cma, stable=cma < 0.0,
        chords=chords, origin=(float(o[0]), float(o[1])), direction=(float(u[0]), float(u[1])),
        axis_crossing=x_axis, neutral_point=neutral, coefficients=c, derivatives=d,
        reference=ref,
    )


def _inside_intervals(mesh, o: np.ndarray, u: np.ndarray) -> list[tuple[float, float]]:
    """Parameter intervals ``[t0, t1]`` of the line ``o + t u`` (in the y = 0 plane) that lie
    inside the closed mesh (probe points, then bisection of each boundary)."""
    lo, hi = np.asarray(mesh.bounds, dtype=float)
    centre = 0.5 * (lo + hi)
    span = float(np.linalg.norm(hi - lo))
    tc = float((np.array([centre[0], centre[2]]) - o) @ u)
    t = np.linspace(tc - span, tc + span, _PROBES)

    def inside(tt):
        tt = np.atleast_1d(tt)
        p = np.column_stack([o[0] + tt * u[0], np.zeros_like(tt), o[1] + tt * u[1]])
        return np.asarray(mesh.contains(p), dtype=bool)

    ins = inside(t)
    out = []
    i = 0
    while i < t.size:
        if not ins[i]:
            i += 1
            continue
        j = i
        while j + 1 < t.size and ins[j + 1]:
            j += 1
        a = _bisect(inside, t[i - 1], t[i]) if i > 0 else t[i]
        b = _bisect(inside, t[j + 1], t[j]) if j + 1 < t.size else t[j]
        if b > a:
            out.append((float(a), float(b)))
        i = j + 1
    return out


def _bisect(inside, t_out: float, t_in: float, iterations: int = 40) -> float:
    """Boundary between an outside and an inside parameter (returns the inside side)."""
    for _ in range(iterations):
        m = 0.5 * (t_out + t_in)
        if bool(inside(m)[0]):
            t_in = m
        else:
            t_out = m
    return t_in
