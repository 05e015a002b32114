"""CG trim lines: the CGs in the symmetry plane that trim a vehicle at one angle of attack,
clipped to the inside of the body, with their static stability (:func:`trim_line`,
:class:`TrimLine`).

Conventions (README, binding): radians inside, body axes with the origin at the nose, ``x``
aft, ``z`` up; ``Cm`` positive nose-up, static stability ``Cm_alpha < 0`` (per radian).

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
from dataclasses import dataclass

import numpy as np
from aeroshell.aero import panel
from aeroshell.aero._trim_coefficients import STEP, _aero_kw, _table_at, _table_slope, moments_about
from aeroshell.aero.panel import Reference
from aeroshell.checks import validate

__all__ = ["TrimLine", "trim_line"]

#: Number of probe points used to find where a line enters and leaves the body.
_PROBES = 4001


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
        :class:`aeroshell.aero.table.AeroTable` instead of running the solver; an ``alpha`` outside
        the table is refused.
    reference
        Reference values for the solver (default :func:`aeroshell.aero.panel.reference_of`).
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
