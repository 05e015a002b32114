"""Parametric aeroshell shapes: frozen, validated parameter dataclasses that build meshes.

All lengths in metres, angles in degrees at this edge (field names end in ``_deg``).
Every shape has ``reference_area`` (m²), ``reference_length`` (m), ``build(max_edge=None)``
returning a tagged watertight ``trimesh.Trimesh`` in the body frame, ``scaled(factor)``
(photographic scaling) and ``analytic()`` (closed-form areas and volume where they exist).

The shapes live in private modules, one each (``_sphere_cone``: :class:`SphereCone`,
:func:`pathfinder_like`; ``_ellipsled``: :class:`Ellipsled`; ``_iad``: :class:`TensionCone`,
:class:`IADVehicle`; what they share in ``_shape_base``: size ranges, edge length); this module
is their one public import path, and holds what works on any of them: the registry by name
(:data:`SHAPES`, :data:`SPEC_TYPES`, :func:`from_spec`), :func:`build` at a target face count
and :func:`estimate_faces`.
"""

from __future__ import annotations

import math

import numpy as np
from aeroshell.checks import validate
from aeroshell.geometry import profiles

# The shapes and their constants, from their private modules: this is their public path.
from aeroshell.geometry._ellipsled import Ellipsled
from aeroshell.geometry._iad import (
    IAD_ATTACH_ANGLE_DEG,
    IAD_RIM_ANGLE_DEG,
    IAD_SHELL_THICKNESS,
    IAD_TORUS_MINOR_RATIO,
    IADVehicle,
    TensionCone,
)
from aeroshell.geometry._lazy import trimesh
from aeroshell.geometry._shape_base import MIN_RELATIVE_LENGTH, SIZE_RANGE, _edge
from aeroshell.geometry._sphere_cone import (
    PATHFINDER_BACKSHELL_HALF_ANGLE_DEG,
    PATHFINDER_BACKSHELL_TOP_RATIO,
    PATHFINDER_RN_OVER_D,
    PATHFINDER_RS_OVER_D,
    SphereCone,
    pathfinder_like,
)
from aeroshell.geometry.mesh import sections_for
from aeroshell.geometry.profiles import Segment

__all__ = [
    "IAD_ATTACH_ANGLE_DEG",
    "IAD_RIM_ANGLE_DEG",
    "IAD_SHELL_THICKNESS",
    "IAD_TORUS_MINOR_RATIO",
    "MIN_RELATIVE_LENGTH",
    "PATHFINDER_BACKSHELL_HALF_ANGLE_DEG",
    "PATHFINDER_BACKSHELL_TOP_RATIO",
    "PATHFINDER_RN_OVER_D",
    "PATHFINDER_RS_OVER_D",
    "SHAPES",
    "SIZE_RANGE",
    "SPEC_TYPES",
    "Ellipsled",
    "IADVehicle",
    "SphereCone",
    "TensionCone",
    "build",
    "estimate_faces",
    "from_spec",
    "pathfinder_like",
]


def _meridian(shape, h: float) -> tuple[list[tuple[Segment, float]], float, int]:
    """The profile of ``shape`` at edge ``h`` with each segment's edge length, the largest
    radius and the fewest sections its ``build`` uses (for :func:`estimate_faces`)."""
    if isinstance(shape, SphereCone):
        return [(g, h) for g in shape.profile(h)], shape.diameter / 2, 64
    if isinstance(shape, Ellipsled):
        segs = profiles.ellipsled_profile(shape.length, shape.width / 2, shape.nose_length, h)
        return [(g, h) for g in segs], max(shape.width, shape.h) / 2, 64
    if isinstance(shape, TensionCone):
        segs, a_front, a_back = shape._segments(h)
        segs.append(Segment("attachment", np.vstack([a_back, a_front])))
        return [(g, h) for g in segs], shape.diameter / 2, 96
    if isinstance(shape, IADVehicle):
        segs, _, a_back = shape.iad._segments(h)
        hr = min(h, shape.body_diameter / 20.0)
        fore, back = shape._rigid_parts(hr, a_back)
        return ([(g, hr) for g in fore] + [(g, h) for g in segs] + [(g, hr) for g in back],
                shape.iad_diameter / 2, 128)
    raise ValueError(f"shape must be one of {', '.join(SHAPES)}, got {type(shape).__name__}")


def estimate_faces(shape, max_edge: float | None = None) -> int:
    """The number of faces ``shape.build(max_edge)`` makes, estimated without building it.

    From the meridian at a coarse resolution (cheap whatever ``max_edge``): each profile
    segment gets ``length / max_edge`` points (or the coarse profile's count, which holds the
    arcs' minimum), times the sections around the axis, two triangles per quad. Within 20 % of
    the built mesh, never far below it (tests/unit/test_geometry_sizes.py).
    """
    size = _size(shape)
    h = _edge(max_edge, size)
    coarse = max(h, size / 40.0)
    segs, radius, minimum = _meridian(shape, coarse)
    points = 0
    for seg, edge in segs:
        fine = edge * h / coarse  # the edge this segment gets at max_edge
        if seg.region in ("iad_shell", "iad_back"):  # stations 1.5 per max_edge in radius
            need = 1.5 * float(np.ptp(seg.points[:, 0])) / fine
        else:
            need = seg.length / fine
        points += max(len(seg.points) - 1, int(math.ceil(need)))
    return 2 * points * sections_for(radius, h, minimum)


#: The shape types, by the name the CLI and the cases use.
SHAPES = {
    "sphere-cone": SphereCone,
    "ellipsled": Ellipsled,
    "tension-cone": TensionCone,
    "iad-vehicle": IADVehicle,
}


def build(shape, max_edge: float | None = None, target_faces: int | None = None) -> trimesh.Trimesh:
    """Build ``shape`` at a resolution set by one knob.

    Parameters
    ----------
    shape
        Any shape of this module.
    max_edge
        Longest edge, m (default: a size-relative value, see each shape's ``build``).
    target_faces
        Aim for about this many faces instead (within ~20 %); overrides ``max_edge``.
    """
    if target_faces is None:
        return shape.build(max_edge)
    n = validate.integer("target_faces", target_faces, 500, 20_000_000)
    mesh = shape.build(max_edge)
    h = _edge(max_edge, _size(shape))
    for _ in range(3):  # faces ~ 1/h^2
        h *= math.sqrt(len(mesh.faces) / n)
        mesh = shape.build(h)
        if abs(len(mesh.faces) / n - 1) < 0.2:
            break
    return mesh


def _size(shape) -> float:
    if isinstance(shape, Ellipsled):
        return shape.length / 2
    if isinstance(shape, IADVehicle):
        return shape.iad_diameter
    return shape.diameter


#: Shape constructors by the ``type`` name a case or study file gives.
SPEC_TYPES = {
    "SphereCone": SphereCone,
    "pathfinder_like": pathfinder_like,
    "Ellipsled": Ellipsled,
    "TensionCone": TensionCone,
    "IADVehicle": IADVehicle,
}


def from_spec(spec: dict, ignore: tuple[str, ...] = ()):
    """A shape from a table of a case or study file: ``{"type": NAME, **parameters}``.

    ``type`` is one of :data:`SPEC_TYPES`; an ``IADVehicle`` may give its rigid ``body`` as a
    nested table. Keys in ``ignore`` (e.g. ``label``, ``alpha_trim_deg``) are not parameters.
    Raises ``ValueError`` naming a bad type or parameter.
    """
    if not isinstance(spec, dict):
        raise ValueError(f"a shape must be a table with a 'type', got {spec!r}")
    kind = spec.get("type")
    if kind not in SPEC_TYPES:
        raise ValueError(f"shape type must be one of {', '.join(SPEC_TYPES)}, got {kind!r}")
    params = {k: v for k, v in spec.items() if k != "type" and k not in ignore}
    if kind == "IADVehicle" and isinstance(params.get("body"), dict):
        params["body"] = from_spec(params["body"], ignore)
    try:
        return SPEC_TYPES[kind](**params)
    except TypeError as exc:
        raise ValueError(f"shape {kind}: {exc}") from None
