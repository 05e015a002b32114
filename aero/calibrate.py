"""Shape calibration: the value of one shape parameter that gives a target L/D at a target alpha.

Works for any frozen parameter dataclass with a ``build(max_edge)`` method (every family in
:mod:`aeroshell.geometry.shapes`) and any numeric field of it: the shape is rebuilt with
``dataclasses.replace(base, **{parameter: value})``, meshed, and its L/D computed by the panel
solver. The bracket is first sampled (``samples`` values) to find the reachable L/D range; a
target outside it is refused with a message giving that range. Inside it, Brent's method runs
on the first sampled interval where ``L/D - target`` changes sign.

Because each value is re-meshed, L/D is a piecewise-smooth function of the parameter with
steps of the size of the discretisation error (about 1e-4 at the default resolutions); the
root is found to ``xtol`` and :attr:`Calibration.ld` reports the L/D actually reached.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from aeroshell.aero import panel
from aeroshell.checks import validate


@dataclass(frozen=True)
class Calibration:
    """Result of :func:`calibrate`.

    Attributes
    ----------
    shape
        The calibrated shape (same family as the base).
    parameter
        Name of the field that was varied.
    value
        Its calibrated value (units of the field).
    ld, target_ld
        L/D reached and asked for (-).
    alpha
        Angle of attack of the calibration (rad).
    bracket
        The parameter interval searched.
    reachable
        ``(min, max)`` L/D over the sampled bracket.
    evaluations
        Number of meshes built and solved.
    coefficients
        Coefficients of the calibrated shape at ``alpha`` (moments about the nose).
    """

    shape: object
    parameter: str
    value: float
    ld: float
    target_ld: float
    alpha: float
    bracket: tuple[float, float]
    reachable: tuple[float, float]
    evaluations: int
    coefficients: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        _check_parameter(self.shape, self.parameter)
        validate.number("value", self.value)
        validate.number("ld", self.ld)
        validate.number("target_ld", self.target_ld)
        validate.in_range("alpha", self.alpha, -math.pi, math.pi, "rad")
        validate.integer("evaluations", self.evaluations, 0)

    @property
    def alpha_deg(self) -> float:
        """Angle of attack of the calibration (deg)."""
        return math.degrees(self.alpha)

    def as_dict(self) -> dict:
        """JSON-ready (angles in degrees)."""
        return {
            "shape": {"type": type(self.shape).__name__, **_fields(self.shape)},
            "parameter": self.parameter, "value": self.value, "ld": self.ld,
            "target_ld": self.target_ld, "alpha_deg": self.alpha_deg,
            "bracket": list(self.bracket), "reachable_ld": list(self.reachable),
            "evaluations": self.evaluations,
            "coefficients": {k: float(v) for k, v in self.coefficients.items()},
        }


def _fields(shape) -> dict:
    out = {}
    for f in dataclasses.fields(shape):
        v = getattr(shape, f.name)
        out[f.name] = _fields(v) if dataclasses.is_dataclass(v) else v
    return out


def _check_parameter(base, parameter: str) -> None:
    if not dataclasses.is_dataclass(base) or isinstance(base, type):
        raise ValueError(f"base must be a shape dataclass instance, got {type(base).__name__}")
    names = [f.name for f in dataclasses.fields(base)]
    if parameter not in names:
        raise ValueError(f"{type(base).__name__} has no parameter {parameter!r}; "
                         f"valid: {', '.join(names)}")
    v = getattr(base, parameter)
    if v is not None and (isinstance(v, bool) or not isinstance(v, int | float)):
        raise ValueError(f"parameter {parameter!r} of {type(base).__name__} is not a number "
                         f"(it is {type(v).__name__}); only numeric fields can be calibrated")


def lift_to_drag(shape, alpha: float, beta: float = 0.0, mach: float = np.inf,
                 max_edge: float | None = None, **aero) -> dict:
    """Coefficients (including ``LD``) of ``shape`` meshed at ``max_edge`` (m) at ``alpha``,
    ``beta`` (rad) and ``mach``; ``aero`` goes to :func:`aeroshell.aero.panel.coefficients`."""
    mesh = shape.build(max_edge)
    return panel.coefficients(mesh, alpha, beta, mach, **aero)


def calibrate(
    base,
    parameter: str,
    target_ld: float,
    alpha: float,
    bracket: tuple[float, float],
    *,
    beta: float = 0.0,
    mach: float = np.inf,
    max_edge: float | None = None,
    samples: int = 9,
    xtol: float = 1e-5,
    **aero,
) -> Calibration:
    """Find the value of ``parameter`` of ``base`` that gives ``target_ld`` at ``alpha``.

    Parameters
    ----------
    base
        A shape dataclass instance (e.g. :class:`aeroshell.geometry.shapes.Ellipsled`); the other
        fields are kept.
    parameter
        Name of the numeric field to vary (e.g. ``"nose_fineness"``).
    target_ld
        Target lift-to-drag ratio (-).
    alpha
        Angle of attack (rad).
    bracket
        ``(low, high)`` values of the parameter to search; every value must be valid for
        the family (the family's own ``ValueError`` is reported otherwise).
    beta, mach
        Sideslip (rad) and Mach number (-).
    max_edge
        Mesh resolution (m); default the family's.
    samples
        Values sampled across the bracket to find the reachable range (>= 2).
    xtol
        Tolerance on the parameter (its units).
    **aero
        ``model``, ``gas``, ``shadow``, ``base`` (pressure) for the solver. (``base`` of the
        solver is the shadowed-pressure option; pass it as ``base_pressure=``.)

    Raises
    ------
    ValueError
        Unknown or non-numeric parameter, bad bracket, or a target outside the reachable
        L/D range (the message gives the range).
    """
    _check_parameter(base, parameter)
    target = validate.number("target L/D", target_ld)
    validate.in_range("alpha", alpha, -math.pi, math.pi, "rad")
    samples = validate.integer("samples", samples, 2, 1000)
    xtol = validate.positive("xtol", xtol)
    lo = validate.number(f"{parameter} bracket low", bracket[0])
    hi = validate.number(f"{parameter} bracket high", bracket[1])
    if not hi > lo:
        raise ValueError(f"bracket for {parameter} must have low < high, got {lo:g}, {hi:g}")
    if "base_pressure" in aero:
        aero["base"] = aero.pop("base_pressure")
    count = [0]
    cache: dict[float, dict] = {}

    def coeffs(value: float) -> dict:
        if value not in cache:
            shape = dataclasses.replace(base, **{parameter: float(value)})
            cache[value] = lift_to_drag(shape, alpha, beta, mach, max_edge, **aero)
            count[0] += 1
        return cache[value]

    def f(value: float) -> float:
        return coeffs(value)["LD"] - target

    xs = np.linspace(lo, hi, samples)
    ys = np.array([f(x) for x in xs])
    if not np.all(np.isfinite(ys)):
        raise ValueError(f"L/D is undefined (zero drag) for some {parameter} in the bracket")
    lds = ys + target
    reach = (float(lds.min()), float(lds.max()))
    sign = np.flatnonzero(ys[:-1] * ys[1:] <= 0.0)
    if sign.size == 0:
        raise ValueError(
            f"target L/D {target:g} at alpha {math.degrees(alpha):g} deg is not reachable with "
            f"{parameter} in [{lo:g}, {hi:g}]: reachable L/D range is "
            f"[{reach[0]:.4g}, {reach[1]:.4g}]"
        )
    i = int(sign[0])
    if ys[i] == 0.0:
        value = float(xs[i])
    elif ys[i + 1] == 0.0:
        value = float(xs[i + 1])
    else:
        from scipy.optimize import brentq

        value = float(brentq(f, xs[i], xs[i + 1], xtol=xtol))
    shape = dataclasses.replace(base, **{parameter: value})
    c = coeffs(value)
    return Calibration(
        shape=shape, parameter=parameter, value=value, ld=float(c["LD"]), target_ld=target,
        alpha=float(alpha), bracket=(lo, hi), reachable=reach, evaluations=count[0],
        coefficients=dict(c),
    )
