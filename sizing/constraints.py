"""Flight and sizing constraints (paper III.D.2), each with its value, limit and margin.

- ``crew_deceleration``: the crew g-against-duration limit (NASA-STD-3001 Vol. 2 +Gx, the
  deconditioned crew; the successor of the paper's HSIR), read from a CSV a
  user can replace (:data:`CREW_LIMIT_FILE`). For every g level of the history, the total
  time spent above it must be shorter than the duration the curve allows at that level; the
  value is the largest ratio time-above / allowed (limit 1).
- ``peak_heat_rate``: <= 1200 W/cm².
- ``skip_altitude``: the highest altitude after the vehicle first starts to climb, <= 150 km.
- ``thrust_to_weight``: descent thrust over the entry weight in Mars gravity, <= 3.
- ``terminal_descent``: the trajectory reached a soft touchdown (its ``feasible`` flag).
- user constraints from the case file (``[[sizing.constraints]]`` tables: ``name``,
  ``column``, ``statistic`` = max | min | final, ``limit``, ``kind`` = upper | lower).

A :class:`Constraint` is satisfied when its ``violation`` (normalised, pymoo's ``G <= 0``
convention) is <= 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from aeroshell.checks import validate

#: The built-in crew limit curve (see the file's header for its provenance).
CREW_LIMIT_FILE = "crew_gx_limit.csv"
PEAK_HEAT_RATE_LIMIT = 1200.0  # W/cm^2 (paper III.D.2)
SKIP_ALTITUDE_LIMIT = 150.0e3  # m (paper III.D.2)
THRUST_TO_WEIGHT_LIMIT = 3.0  # Mars gravity (paper III.B, III.C.4)


@dataclass(frozen=True)
class Constraint:
    """One evaluated constraint.

    ``kind`` ``"upper"``: value <= limit; ``"lower"``: value >= limit. ``margin`` is
    ``limit - value`` (upper) or ``value - limit`` (lower), in the constraint's unit; positive
    means satisfied. ``violation`` is ``-margin / scale`` (pymoo's G, <= 0 when satisfied).
    """

    name: str
    value: float
    limit: float
    kind: str = "upper"
    unit: str = ""
    scale: float = 1.0

    @property
    def margin(self) -> float:
        if not math.isfinite(self.value):
            return -math.inf
        return self.limit - self.value if self.kind == "upper" else self.value - self.limit

    @property
    def violation(self) -> float:
        m = self.margin
        return 1.0e6 if not math.isfinite(m) else -m / self.scale

    @property
    def satisfied(self) -> bool:
        return self.margin >= 0.0

    def as_dict(self) -> dict:
        return {"name": self.name, "value": self.value, "limit": self.limit, "kind": self.kind,
                "unit": self.unit, "margin": self.margin, "satisfied": self.satisfied}


#: What each built-in constraint measures and against what (the text ``aeroshell size`` prints
#: under the constraint; sources as in the module docstring).
MEANINGS = {
    "crew_deceleration": "the largest ratio, over the g levels of the flight, of the time spent "
                         "above a level to the time the crew +Gx limit allows there "
                         "(NASA-STD-3001 Vol. 2, deconditioned crew); limit 1",
    "peak_heat_rate": "the flight's peak stagnation-point heat rate against the TPS limit "
                      "(paper III.D.2)",
    "skip_altitude": "the highest altitude after the vehicle first climbs (0 if it never "
                     "climbs) against 150 km (paper III.D.2)",
    "thrust_to_weight": "the peak descent thrust, scaled to the sized vehicle's ignition "
                        "mass, over the ENTRY weight in Mars gravity (entry mass x 3.711 "
                        "m/s^2; paper III.B); `fly` prints the flown thrust on the same basis",
    "terminal_descent": "pass/fail: the flight reached a soft touchdown (1) or not (minus the "
                        "Mach number it was above the descent's start Mach at impact)",
}


def meaning(name: str) -> str:
    """What the constraint ``name`` measures (:data:`MEANINGS`; a user constraint: its
    column and statistic are in its name)."""
    return MEANINGS.get(name.split(" (", 1)[0], "a constraint of the case file "
                        "([[sizing.constraints]])")


def load_limit_curve(path: str | Path | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The crew limit curve: ``(duration_s, limit_g)``, sorted by duration.

    ``path`` None reads the built-in :data:`CREW_LIMIT_FILE`. Lines starting with ``#`` are
    comments; the header row is ``duration_s,limit_g``. Durations must increase and limits
    must not increase with duration.
    """
    if path is None:
        text = (resources.files("aeroshell.sizing") / "data" / CREW_LIMIT_FILE).read_text()
        where = CREW_LIMIT_FILE
    else:
        p = Path(path)
        if not p.is_file():
            raise ValueError(f"crew limit file {str(p)!r} does not exist")
        text, where = p.read_text(), str(p)
    rows = [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    if not rows or rows[0].replace(" ", "") != "duration_s,limit_g":
        raise ValueError(f"crew limit file {where!r} must start with the header "
                         "'duration_s,limit_g'")
    try:
        data = np.array([[float(x) for x in r.split(",")] for r in rows[1:]], dtype=float)
    except ValueError:
        raise ValueError(f"crew limit file {where!r}: every row must be two numbers") from None
    if data.ndim != 2 or data.shape[0] < 1 or data.shape[1] != 2:
        raise ValueError(f"crew limit file {where!r} needs at least one row of two numbers")
    d, g = data[:, 0], data[:, 1]
    if np.any(d <= 0) or np.any(g <= 0) or not np.all(np.isfinite(data)):
        raise ValueError(f"crew limit file {where!r}: durations and limits must be > 0")
    if np.any(np.diff(d) <= 0) or np.any(np.diff(g) > 0):
        raise ValueError(f"crew limit file {where!r}: durations must increase and limits must "
                         "not increase with duration")
    return d, g


def allowed_duration(g_level: np.ndarray, curve) -> np.ndarray:
    """Duration (s) the curve allows at each ``g_level``: log-log interpolation; 0 above the
    curve's highest g, infinite below its lowest."""
    d, g = curve
    lv = np.asarray(g_level, dtype=float)
    out = np.empty_like(lv)
    hi, lo = g[0], g[-1]
    out[lv > hi] = 0.0
    out[lv < lo] = np.inf
    mid = (lv <= hi) & (lv >= lo)
    if len(g) == 1:
        out[mid] = d[0]
    else:
        # g decreases with duration: interpolate log d against log g (increasing order)
        out[mid] = np.exp(np.interp(np.log(lv[mid]), np.log(g[::-1]), np.log(d[::-1])))
    return out


def _same_samples(t: np.ndarray, g: np.ndarray) -> None:
    """The kernels index ``g`` by ``t``'s samples: one-dimensional, of one length."""
    if t.ndim != 1 or g.shape != t.shape:
        raise ValueError(f"a history's times and values need one length, got shapes {t.shape} "
                         f"and {g.shape}")


def time_above(t: np.ndarray, g: np.ndarray, levels: np.ndarray) -> np.ndarray:
    """Total time (s) the history ``g(t)`` spends above each level (linear between samples):
    for each level, the sum of its segments' times above it in numpy's order (the array form's
    ``np.sum``, bit for bit: :mod:`aeroshell.sizing._crew_kernel`)."""
    from aeroshell.sizing._crew_kernel import time_above_sorted

    t = np.ascontiguousarray(t, dtype=float)
    g = np.ascontiguousarray(g, dtype=float)
    lv = np.ascontiguousarray(levels, dtype=float).ravel()
    _same_samples(t, g)
    if len(t) < 2:
        return np.zeros(lv.shape[0])
    if lv.size > 1 and not np.all(lv[1:] >= lv[:-1]):  # NaN among them too: sort, then put back
        order = np.argsort(lv, kind="stable")
        out = np.empty(lv.size)
        out[order] = time_above_sorted(t, g, np.ascontiguousarray(lv[order]))
        return out
    return time_above_sorted(t, g, lv)


#: The crew limit's grid: levels at ``gmax * i / (CREW_GRID_LEVELS - 1)``, i >= 1 (with the
#: curve's own levels and one just below the peak).
CREW_GRID_LEVELS = 200


def crew_deceleration(t, deceleration_g, curve=None) -> Constraint:
    """The crew limit: largest (time above g) / (allowed time at g) over the history's levels
    (1 is the limit); a peak above the curve's highest g gives ``1 + (peak - top)/top``."""
    from aeroshell.sizing._crew_kernel import crew_levels, time_above_sorted

    curve = load_limit_curve() if curve is None else curve
    g = np.ascontiguousarray(deceleration_g, dtype=float)
    gmax = float(np.nanmax(g)) if len(g) else 0.0
    if not math.isfinite(gmax):
        return Constraint("crew_deceleration", math.inf, 1.0, unit="-")
    # the curve's own levels, a grid, and just below the peak (a plateau's worst level), below
    # the peak and at most the curve's top; the time above each
    t = np.ascontiguousarray(t, dtype=float)
    _same_samples(t, g)
    levels = crew_levels(np.ascontiguousarray(curve[1], dtype=float), gmax, CREW_GRID_LEVELS)
    above = time_above_sorted(t, g, levels)
    top = float(np.max(curve[1]))
    ratio = 0.0
    if levels.size:
        allow = allowed_duration(levels, curve)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(above > 0, above / allow, 0.0)
        ratio = float(np.max(r))
    if gmax > top:
        # nothing is allowed above the curve's highest g: infeasible, graded by how far the
        # peak goes past it (a finite value the optimiser can descend, not infinity)
        ratio = max(ratio, 1.0 + (gmax - top) / top)
    return Constraint("crew_deceleration", ratio, 1.0, unit="time above g / allowed")


def peak_heat_rate(heat_rate_W_per_m2, limit_W_per_cm2: float = PEAK_HEAT_RATE_LIMIT):
    """Peak heat rate (W/cm²) against 1200 W/cm²."""
    v = float(np.nanmax(heat_rate_W_per_m2)) / 1.0e4 if len(heat_rate_W_per_m2) else 0.0
    return Constraint("peak_heat_rate", v, limit_W_per_cm2, unit="W/cm^2",
                      scale=limit_W_per_cm2)


def skip_altitude(altitude, limit: float = SKIP_ALTITUDE_LIMIT) -> Constraint:
    """The highest altitude (m) after the vehicle first climbs (0 if it never climbs)."""
    h = np.asarray(altitude, dtype=float)
    rising = np.nonzero(np.diff(h) > 0)[0]
    v = float(np.max(h[rising[0]:])) if rising.size else 0.0
    return Constraint("skip_altitude", v, limit, unit="m", scale=limit)


def thrust_to_weight(value: float, limit: float = THRUST_TO_WEIGHT_LIMIT) -> Constraint:
    """Descent thrust over the entry weight in Mars gravity, <= 3."""
    return Constraint("thrust_to_weight", float(value), limit, unit="-", scale=limit)


def terminal_descent(feasible: bool, reason: str = "", shortfall: float = 0.0) -> Constraint:
    """A soft touchdown was reached (value 1) or not (value ``-shortfall`` <= 0).

    ``shortfall`` grades a failure for the optimiser: how far the flight was from reaching
    its terminal descent (the Mach number above the descent's start Mach at impact; 0 when the
    descent started but could not stop within the T/W limit)."""
    v = 1.0 if feasible else -max(float(shortfall), 0.0)
    return Constraint("terminal_descent" + ("" if feasible or not reason else f" ({reason})"),
                      v, 1.0, kind="lower", unit="-")


def _shortfall(history, summary) -> float:
    """Mach above the descent's start Mach at the end of a flight that never got there."""
    if "mach" not in history or not len(history):
        return 0.0
    if any(e.get("name") == "descent_start" for e in summary.get("events", [])
           if isinstance(e, dict)):
        return 0.0
    m_end = float(np.asarray(history["mach"], dtype=float)[-1])
    cfg_start = 0.8
    return max(m_end - cfg_start, 0.0)


def user_constraint(history, spec: dict) -> Constraint:
    """A constraint from the case file on a history column.

    ``spec``: ``name``, ``column``, ``statistic`` (max | min | final), ``limit``, ``kind``
    (upper | lower, default upper), optional ``unit``.
    """
    name = str(spec.get("name") or spec.get("column") or "")
    col = spec.get("column")
    if col not in history:
        raise ValueError(f"constraint {name!r}: column must be one of "
                         f"{', '.join(map(str, history.columns))}, got {col!r}")
    stat = validate.choice(f"constraint {name!r} statistic", spec.get("statistic", "max"),
                           ("max", "min", "final"))
    kind = validate.choice(f"constraint {name!r} kind", spec.get("kind", "upper"),
                           ("upper", "lower"))
    limit = validate.number(f"constraint {name!r} limit", spec.get("limit"))
    v = np.asarray(history[col], dtype=float)
    value = {"max": np.nanmax, "min": np.nanmin, "final": lambda a: a[-1]}[stat](v)
    return Constraint(name, float(value), limit, kind=kind, unit=str(spec.get("unit", "")),
                      scale=abs(limit) if limit != 0 else 1.0)


def evaluate(result, ledger=None, *, crew: bool = True, curve=None,
             user: list[dict] | tuple = ()) -> list[Constraint]:
    """Every constraint of one flight (and its ledger, for the thrust-to-weight)."""
    h = result.history
    summ = result.summary if isinstance(result.summary, dict) else vars(result.summary)
    out = []
    if crew:
        out.append(crew_deceleration(np.asarray(h["t"]), np.asarray(h["deceleration_g"]), curve))
    out.append(peak_heat_rate(np.asarray(h["heat_rate"])))
    out.append(skip_altitude(np.asarray(h["altitude"])))
    if ledger is not None:  # always present (0 without a powered phase): a fixed set
        out.append(thrust_to_weight(ledger.inputs.get("thrust_to_weight_mars", 0.0),
                                    ledger.config.thrust_to_weight_limit))
    ok = bool(summ.get("feasible", True))
    out.append(terminal_descent(ok, str(summ.get("reason", "")),
                                0.0 if ok else _shortfall(h, summ)))
    out.extend(user_constraint(h, s) for s in user)
    return out


def binding(constraints: list[Constraint]) -> Constraint:
    """The most violated constraint (or the one with the least margin if all hold)."""
    return max(constraints, key=lambda c: c.violation)
