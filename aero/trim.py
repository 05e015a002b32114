"""Trim and static stability: trim angles for a CG, CG trim lines for a trim angle.

Conventions (README, binding): radians inside, body axes with the origin at the nose, ``x``
aft, ``z`` up; ``Cm`` positive nose-up, static stability ``Cm_alpha < 0`` (per radian).

Trim angle for a CG
    :func:`trim_points` finds every angle of attack in a range where ``Cm`` about the CG
    vanishes (a sign change on a 1-degree grid, refined by Brent's method on the panel solver,
    or by linear interpolation of an :class:`aeroshell.aero.table.AeroTable`), with ``Cm_alpha`` at
    trim and the stability flag. A CG off the symmetry plane (``y != 0``) also needs a sideslip:
    each trim is then refined to ``Cm = Cn = 0`` in ``(alpha, beta)``. :func:`trim_angle`
    picks the statically stable trim nearest to zero angle of attack.

CG trim line for a trim angle
    :func:`trim_line` gives the CGs that trim at one angle of attack (its code and the
    coefficients both work from live in the private ``_trim_line`` and
    ``_trim_coefficients``: this module is their one public path).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from aeroshell.aero import panel

# From the private modules: this module is their public path.
from aeroshell.aero._trim_coefficients import (
    STEP,
    _aero_kw,
    _check_table_alpha,
    _table_curve,
    moments_about,
)
from aeroshell.aero._trim_line import TrimLine, _inside_intervals, trim_line  # noqa: F401 - tests check it
from aeroshell.aero.panel import Reference
from aeroshell.checks import validate

__all__ = [
    "DEFAULT_RANGE",
    "GRID_STEP",
    "STEP",
    "TrimLine",
    "TrimPoint",
    "check_inside",
    "moments_about",
    "trim_angle",
    "trim_line",
    "trim_points",
]

#: Grid step used to bracket the trim angles (rad).
GRID_STEP = math.radians(1.0)
#: Default angle-of-attack range searched for trim with a mesh (rad).
DEFAULT_RANGE = (-math.radians(90.0), math.radians(90.0))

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
        A mesh (the panel solver is run) or an :class:`aeroshell.aero.table.AeroTable`.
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
        Reference values for a mesh source (default :func:`aeroshell.aero.panel.reference_of`).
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
