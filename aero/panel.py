"""Panel aerodynamics of a triangle mesh: per-face Cp, forces and moments, sweeps.

The friendly layer around :mod:`aeroshell.aero.kernels`: it takes a :class:`trimesh.Trimesh` (body
axes of the README: nose at the origin, ``x`` aft, ``z`` up), flow conditions in radians and a
:class:`aeroshell.aero.flow.Gas`, and returns coefficients with the README signs.

Pressure models (``model=``)
----------------------------
``"newtonian"``
    ``Cp = 2 sin^2 d`` on windward faces, ``d`` the inclination of the face to the freestream
    (``sin d = -n.v``).
``"modified-newtonian"`` (default)
    ``Cp = Cp_max sin^2 d``, ``Cp_max`` from the Rayleigh pitot relation
    (:func:`aeroshell.aero.flow.cp_max`).
``"tangent-wedge"``
    HABP-style: tangent wedge (weak oblique shock, blended to ``Cp_max`` beyond detachment) on
    windward faces, Prandtl-Meyer expansion from the freestream on leeward faces (0 at M = inf).
``"tangent-cone"``
    The surface pressure of the exact (Taylor-Maccoll) cone of the face's inclination on
    windward faces, blended to ``Cp_max`` beyond cone detachment; Prandtl-Meyer leeward.
``"newtonian-pm"``
    Modified Newtonian on windward faces, Prandtl-Meyer expansion on leeward faces.

Shadow (``shadow=``) and shadowed pressure (``base=``)
------------------------------------------------------
``"backface"``
    A face is shadowed when it faces away from the flow (``n.v >= 0``).
``"occlusion"`` (default)
    Also hides windward faces that another part of the body screens from the freestream,
    by trimesh ray casting (embree when installed) from ``samples`` points per face towards
    ``-v``: the hidden fraction of a face is the fraction of its sample rays that hit the body.
    Results are cached on the mesh per flow direction. A mesh that trimesh finds convex
    cannot occlude itself, so no rays are cast for it (``occlusion == backface`` exactly).
    The rays and their cache are :mod:`aeroshell.aero.occlusion`.
Shadowed area carries ``Cp = 0`` by default (``base="zero"``: freestream pressure, the
Newtonian convention); ``"vacuum"`` (``-2/(gamma M^2)``) and ``"one-over-m2"`` (``-1/M^2``)
are base-pressure options. In the Prandtl-Meyer models (tangent-wedge, tangent-cone,
newtonian-pm) back faces get the expansion and only the occluded part of windward faces takes
``base``.

Coefficients
------------
``CA, CY, CN`` body axes (``+x, +y, +z``); ``CD`` along ``v``, ``CL`` along
``l = (-sin a, 0, cos a)``, ``CS`` along ``s = l x v`` (right); ``Cl = -M_x``, ``Cm = +M_y``,
``Cn = -M_z`` about the reference moment point, divided by ``q S L``; ``LD = CL/CD``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from aeroshell.aero import flow, kernels
from aeroshell.aero.flow import Gas
from aeroshell.aero.occlusion import _check_mesh, _occlusion_rows, _prepared, occluded_faces
from aeroshell.checks import validate

#: Keys of :func:`coefficients` (and columns of an :class:`aeroshell.aero.table.AeroTable` after the
#: condition columns).
COEFFICIENTS = ("CA", "CY", "CN", "CD", "CS", "CL", "Cl", "Cm", "Cn", "LD")

SHADOWS = ("occlusion", "backface")


@dataclass(frozen=True)
class Reference:
    """Reference values of the coefficients.

    Parameters
    ----------
    area
        Reference area S (m^2), > 0.
    length
        Reference length L (m), > 0.
    moment_point
        Moment reference point in body axes (m); default the nose (origin).
    """

    area: float
    length: float
    moment_point: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "area", validate.positive("reference area", self.area, "m^2"))
        object.__setattr__(self, "length", validate.positive("reference length", self.length, "m"))
        p = validate.finite_array("moment point", self.moment_point, "m")
        if p.size != 3:
            raise ValueError(f"moment point must be three numbers x,y,z (m), got {p.size}")
        object.__setattr__(self, "moment_point", tuple(float(x) for x in p))

    def with_moment_point(self, point) -> Reference:
        """The same reference about another moment point (m)."""
        return Reference(self.area, self.length, tuple(point))

    def as_dict(self) -> dict:
        return {"area": self.area, "length": self.length, "moment_point": list(self.moment_point)}


def reference_of(mesh) -> Reference:
    """Reference values of a mesh.

    ``mesh.metadata["reference"]`` (``{"area", "length", "moment_point"}``) when present.
    Otherwise the README convention computed from the bounds: with ``w`` and ``h`` the extents
    in ``y`` and ``z``, ``S = pi w h / 4`` and ``L = sqrt(w h)`` (base diameter of a round
    body, equivalent diameter of an elliptic one), moment point the origin.
    """
    _check_mesh(mesh)
    ref = getattr(mesh, "metadata", {}).get("reference")
    if ref:
        return Reference(
            area=ref["area"], length=ref["length"],
            moment_point=tuple(ref.get("moment_point", (0.0, 0.0, 0.0))),
        )
    ext = np.ptp(np.asarray(mesh.vertices), axis=0)
    w, h = float(ext[1]), float(ext[2])
    if w <= 0.0 or h <= 0.0:
        raise ValueError(
            "mesh has no metadata['reference'] and zero extent in y or z: pass a Reference "
            "(reference area > 0 m^2, reference length > 0 m)"
        )
    return Reference(area=math.pi * w * h / 4.0, length=math.sqrt(w * h))


# --------------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------------


def _check_flow(alpha, beta, model, gas, shadow, base):
    validate.in_range("alpha", alpha, -math.pi, math.pi, "rad")
    validate.in_range("beta", beta, -0.5 * math.pi, 0.5 * math.pi, "rad")
    flow.model_code(model)
    if not isinstance(gas, Gas):
        raise ValueError(f"gas must be an aeroshell.aero.flow.Gas, got {type(gas).__name__}")
    validate.choice("shadow", shadow, SHADOWS)
    validate.choice("base", base, flow.BASES)


def surface_cp(
    mesh,
    alpha: float,
    beta: float = 0.0,
    mach: float = np.inf,
    model: str = "modified-newtonian",
    gas: Gas = Gas(),  # noqa: B008 - frozen, immutable default
    shadow: str = "occlusion",
    base: str = "zero",
    samples: int = 4,
) -> np.ndarray:
    """Pressure coefficient of every face (-), shape ``(n_faces,)``.

    Parameters
    ----------
    mesh
        Triangle mesh in body axes (m).
    alpha, beta
        Angle of attack and sideslip (rad).
    mach
        Freestream Mach number (-), >= 1 (warns below 5); ``np.inf`` is the hypersonic limit.
    model, gas, shadow, base, samples
        See the module notes. A partly hidden face gets the area-weighted mean of its lit and
        hidden parts.
    """
    _check_flow(alpha, beta, model, gas, shadow, base)
    m = flow.check_mach(mach)
    prep = _prepared(mesh)
    v = flow.freestream_direction(alpha, beta)
    c = prep.normals @ v
    cpb = flow.base_cp(m, gas.gamma, base)
    if model in flow.TABLE_MODELS:
        tab = np.array(flow.model_table(model, m, gas.gamma))[None, :]
        cp = kernels.face_cp_table(prep.nt, v, tab, 0)
    else:
        k = 2.0 if model == "newtonian" else flow.cp_max(m, gas.gamma)
        cp = np.where(c < 0.0, k * c * c, cpb)
    if shadow == "occlusion":
        idx, frac = occluded_faces(mesh, v, samples=samples)
        cp[idx] = (1.0 - frac) * cp[idx] + frac * cpb
    return cp


def coefficients(
    mesh,
    alpha: float,
    beta: float = 0.0,
    mach: float = np.inf,
    model: str = "modified-newtonian",
    gas: Gas = Gas(),  # noqa: B008
    reference: Reference | None = None,
    shadow: str = "occlusion",
    base: str = "zero",
    samples: int = 4,
) -> dict:
    """Force and moment coefficients at one flow condition.

    Parameters are those of :func:`surface_cp`; ``reference`` defaults to
    :func:`reference_of` ``(mesh)``.

    Returns
    -------
    dict
        ``CA CY CN CD CS CL Cl Cm Cn LD`` as floats (README signs).
    """
    out = sweep(mesh, [alpha], [beta], [mach], model=model, gas=gas, reference=reference,
                shadow=shadow, base=base, samples=samples)
    return {k: float(out[k][0]) for k in COEFFICIENTS}


def sweep(
    mesh,
    alpha,
    beta=(0.0,),
    mach=(np.inf,),
    model: str = "modified-newtonian",
    gas: Gas = Gas(),  # noqa: B008
    reference: Reference | None = None,
    shadow: str = "occlusion",
    base: str = "zero",
    samples: int = 4,
    progress: bool = False,
) -> dict:
    """Coefficients over the grid ``mach x beta x alpha`` (alpha varying fastest).

    Parameters
    ----------
    alpha, beta
        Angles (rad), 1-D.
    mach
        Mach numbers (-), 1-D.

    Returns
    -------
    dict
        ``alpha``, ``beta`` (rad), ``mach`` and the :data:`COEFFICIENTS`, each an array of
        ``len(mach) * len(beta) * len(alpha)`` values.
    """
    a = validate.finite_array("alpha", alpha, "rad")
    b = validate.finite_array("beta", beta, "rad")
    try:
        mv = np.atleast_1d(np.asarray(mach, dtype=float)).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"mach must be numbers >= 1 (or inf), got {mach!r}") from None
    if mv.size == 0:
        raise ValueError("mach must contain at least one value, got an empty range")
    for x in a:
        validate.in_range("alpha", x, -math.pi, math.pi, "rad")
    for x in b:
        validate.in_range("beta", x, -0.5 * math.pi, 0.5 * math.pi, "rad")
    _check_flow(0.0, 0.0, model, gas, shadow, base)
    mv = np.array([flow.check_mach(x) for x in mv])
    ref = reference_of(mesh) if reference is None else reference
    if not isinstance(ref, Reference):
        raise ValueError("reference must be an aeroshell.aero.panel.Reference, "
                         f"got {type(ref).__name__}")
    prep = _prepared(mesh)

    bb, aa = np.meshgrid(b, a, indexing="ij")  # direction d = ib * na + ia
    aa, bb = aa.ravel(), bb.ravel()
    dirs = np.ascontiguousarray(flow.freestream_directions(aa, bb))
    nd, nm = dirs.shape[0], mv.size

    bar = None
    if progress:
        from tqdm import tqdm

        # one step per direction of the occlusion rows (any mesh, shadow "occlusion") and
        # one per direction of the kernel batches: the bar ends exactly at its total
        bar = tqdm(total=nd * (2 if shadow == "occlusion" else 1),
                   desc="aero", unit="dir", file=__import__("sys").stderr, leave=False)
    ptr, idx, frac = _occlusion_rows(mesh, dirs, shadow, samples, bar)
    cpb = np.array([flow.base_cp(m, gas.gamma, base) for m in mv])

    sums = np.empty((nm, nd, 6))
    if model in flow.TABLE_MODELS:
        tables = np.stack([flow.model_table(model, m, gas.gamma) for m in mv])
        for d0, d1 in _batches(nd, bar is not None):
            cd = np.repeat(np.arange(d0, d1, dtype=np.int64), nm)
            cr = np.tile(np.arange(nm, dtype=np.int64), d1 - d0)
            out = kernels.table_sums(prep.nt, prep.g, dirs, cd, cr, tables,
                                     cpb[cr], ptr, idx, frac)
            sums[:, d0:d1, :] = out.reshape(d1 - d0, nm, 6).transpose(1, 0, 2)
            if bar is not None:
                bar.update(d1 - d0)
    else:
        k = np.array([2.0 if model == "newtonian" else flow.cp_max(m, gas.gamma) for m in mv])
        for d0, d1 in _batches(nd, bar is not None):
            sub_ptr = ptr[d0:d1 + 1] - ptr[d0]
            sl = slice(ptr[d0], ptr[d1])
            imp, sh = kernels.newtonian_sums(prep.nt, prep.g, dirs[d0:d1],
                                             sub_ptr, idx[sl], frac[sl])
            sums[:, d0:d1, :] = k[:, None, None] * imp[None] + cpb[:, None, None] * sh[None]
            if bar is not None:
                bar.update(d1 - d0)
    if bar is not None:
        bar.close()

    res = _coefficients_from_sums(sums.reshape(-1, 6), np.tile(aa, nm), np.tile(bb, nm), ref)
    res["alpha"] = np.tile(aa, nm)
    res["beta"] = np.tile(bb, nm)
    res["mach"] = np.repeat(mv, nd)
    return res


def loads(
    mesh,
    direction,
    mach: float = np.inf,
    model: str = "modified-newtonian",
    gas: Gas = Gas(),  # noqa: B008
    shadow: str = "occlusion",
    base: str = "zero",
    samples: int = 4,
) -> tuple[np.ndarray, np.ndarray]:
    """Pressure force and moment per unit dynamic pressure for a freestream direction.

    Parameters
    ----------
    direction
        Freestream direction in body axes (3,), any length > 0 (normalised here).
    Others as in :func:`surface_cp`.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``F/q`` (m^2) and its moment about the body origin ``M/q`` (m^3), body axes (the
        force vector to draw; divide by ``S`` for ``(CA, CY, CN)``).
    """
    v = validate.finite_array("direction", direction)
    if v.size != 3 or not np.linalg.norm(v) > 0.0:
        raise ValueError("direction must be a non-zero 3-vector")
    v = np.ascontiguousarray(v / np.linalg.norm(v))
    validate.choice("shadow", shadow, SHADOWS)
    validate.choice("base", base, flow.BASES)
    flow.model_code(model)
    m = flow.check_mach(mach)
    prep = _prepared(mesh)
    ptr, idx, frac = _occlusion_rows(mesh, v[None, :], shadow, samples)
    cpb = flow.base_cp(m, gas.gamma, base)
    if model in flow.TABLE_MODELS:
        tab = np.array(flow.model_table(model, m, gas.gamma))[None, :]
        s = kernels.table_sums(prep.nt, prep.g, v[None, :],
                               np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64), tab,
                               np.array([cpb]), ptr, idx, frac)[0]
    else:
        k = 2.0 if model == "newtonian" else flow.cp_max(m, gas.gamma)
        imp, sh = kernels.newtonian_sums(prep.nt, prep.g, v[None, :],
                                         ptr, idx, frac)
        s = k * imp[0] + cpb * sh[0]
    return -s[:3], -s[3:]


def _batches(n: int, progress: bool = False, size: int = 64):
    """Direction batches: one batch (one kernel call, all conditions on each cache chunk)
    unless a progress bar is shown, which then moves every ``size`` directions."""
    if not progress:
        size = max(n, 1)
    for s in range(0, n, size):
        yield s, min(s + size, n)


def _coefficients_from_sums(sums: np.ndarray, alpha: np.ndarray, beta: np.ndarray,
                            ref: Reference) -> dict:
    force = -sums[:, :3]  # / q, N/Pa = m^2
    mom0 = -sums[:, 3:]  # about the origin, m^3
    p = np.asarray(ref.moment_point, dtype=float)
    mom = mom0 - np.cross(p, force)
    cf = force / ref.area
    cm = mom / (ref.area * ref.length)
    ca, cb = np.cos(alpha), np.cos(beta)
    sa, sb = np.sin(alpha), np.sin(beta)
    v = np.column_stack([ca * cb, -sb, sa * cb])
    l = np.column_stack([-sa, np.zeros_like(sa), ca])
    s = np.cross(l, v)
    cd = np.einsum("ij,ij->i", cf, v)
    cl = np.einsum("ij,ij->i", cf, l)
    with np.errstate(divide="ignore", invalid="ignore"):
        ld = np.where(cd != 0.0, cl / cd, np.nan)
    return {
        "CA": cf[:, 0], "CY": cf[:, 1], "CN": cf[:, 2],
        "CD": cd, "CS": np.einsum("ij,ij->i", cf, s), "CL": cl,
        "Cl": -cm[:, 0], "Cm": cm[:, 1], "Cn": -cm[:, 2], "LD": ld,
    }


def transfer_moments(coeffs, from_point, to_point, length: float):
    """Moment coefficients about another moment point.

    ``M' = M + (P - P') x F``; with the README signs this changes ``Cl``, ``Cm``, ``Cn``.

    Parameters
    ----------
    coeffs
        A dict or DataFrame with ``CA CY CN Cl Cm Cn`` (scalars or arrays).
    from_point, to_point
        Old and new moment points, body axes (m).
    length
        Reference length (m) of the coefficients.

    Returns
    -------
    Same type as ``coeffs`` (a copy) with ``Cl``, ``Cm``, ``Cn`` about ``to_point``.
    """
    length = validate.positive("reference length", length, "m")
    p0 = validate.finite_array("from_point", from_point, "m")
    p1 = validate.finite_array("to_point", to_point, "m")
    if p0.size != 3 or p1.size != 3:
        raise ValueError("moment points must be three numbers x,y,z (m)")
    d = (p0 - p1) / length
    fx, fy, fz = (np.asarray(coeffs[k], dtype=float) for k in ("CA", "CY", "CN"))
    mx = -np.asarray(coeffs["Cl"], dtype=float) + (d[1] * fz - d[2] * fy)
    my = np.asarray(coeffs["Cm"], dtype=float) + (d[2] * fx - d[0] * fz)
    mz = -np.asarray(coeffs["Cn"], dtype=float) + (d[0] * fy - d[1] * fx)
    out = coeffs.copy()
    if isinstance(out, dict):
        out["Cl"], out["Cm"], out["Cn"] = (_scalar(-mx), _scalar(my), _scalar(-mz))
    else:
        out["Cl"], out["Cm"], out["Cn"] = -mx, my, -mz
    return out


def _scalar(x: np.ndarray):
    return float(x) if np.ndim(x) == 0 else x
