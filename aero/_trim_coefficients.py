"""The coefficients trim works from: moments moved to a CG (:func:`moments_about`), an
:class:`aeroshell.aero.table.AeroTable`'s coefficients and their alpha slopes interpolated at one
angle, the aerodynamic options passed on to the panel solver, and the central-difference step of
``Cm_alpha`` (:data:`STEP`). Shared by :mod:`aeroshell.aero.trim` (trim angles) and
:mod:`aeroshell.aero._trim_line` (CG trim lines).

Radians inside; moments with the README signs, about the reference's moment point unless
moved.
"""

from __future__ import annotations

import math

import numpy as np
from aeroshell.aero import panel
from aeroshell.aero.panel import Reference

__all__ = ["STEP", "moments_about"]

#: Central-difference step for Cm_alpha (rad).
STEP = math.radians(0.25)


def moments_about(coeffs, reference: Reference, point):
    """Moment coefficients about ``point`` (m, body axes) instead of the reference's point.

    ``coeffs`` is a dict or DataFrame with ``CA CY CN Cl Cm Cn`` made with ``reference``;
    the result is a copy with ``Cl Cm Cn`` about ``point`` (``M' = M + (P - P') x F``).
    """
    return panel.transfer_moments(coeffs, reference.moment_point, point, reference.length)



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
