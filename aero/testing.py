"""Verification bodies with closed-form Newtonian answers, in body axes (nose at the origin).

Used by the test suite and the benchmarks; handy for checking a user's set-up too.
"""

from __future__ import annotations

import math

import numpy as np
import trimesh


def sphere(radius: float = 1.0, subdivisions: int = 5) -> trimesh.Trimesh:
    """Icosphere of ``radius`` (m) centred at ``(radius, 0, 0)`` (nose at the origin)."""
    m = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    m.apply_translation([radius, 0.0, 0.0])
    return m


def sharp_cone(half_angle_deg: float = 20.0, base_radius: float = 1.0,
               sections: int = 720) -> trimesh.Trimesh:
    """Sharp cone, apex at the origin, axis ``+x``, flat base (m)."""
    th = math.radians(half_angle_deg)
    length = base_radius / math.tan(th)
    m = trimesh.creation.cone(radius=base_radius, height=length, sections=sections)
    # trimesh: base at z = 0, apex at z = length. Map z -> -x then shift the apex to 0.
    rot = trimesh.transformations.rotation_matrix(-0.5 * math.pi, [0.0, 1.0, 0.0])
    m.apply_transform(rot)
    m.apply_translation([-m.bounds[0][0], 0.0, 0.0])
    return m


def flat_plate(side: float = 1.0, thickness: float = 1e-4) -> trimesh.Trimesh:
    """Square plate ``side x side`` (m) in the x-y plane, a thin box (lower face normal -z)."""
    m = trimesh.creation.box(extents=[side, side, thickness])
    m.apply_translation([0.5 * side, 0.0, 0.0])
    return m


def shielded_boxes(front_half: float = 1.0, rear_half: float = 0.5, gap: float = 2.0,
                   front_thickness: float = 0.2, rear_length: float = 1.0,
                   max_edge: float = 0.05) -> trimesh.Trimesh:
    """A concave test body: a square shield ahead of a smaller square block.

    The shield spans ``x in [0, front_thickness]``, ``|y|, |z| <= front_half``; the block
    ``x in [front_thickness + gap, ... + rear_length]``, ``|y|, |z| <= rear_half`` (m).
    At ``alpha`` the block's front face is hidden where ``|z - gap tan(alpha)| <= front_half``
    (see :func:`shielded_front_hidden_fraction`). Faces are subdivided to ``max_edge``.
    """
    a = trimesh.creation.box(extents=[front_thickness, 2 * front_half, 2 * front_half])
    a.apply_translation([0.5 * front_thickness, 0.0, 0.0])
    b = trimesh.creation.box(extents=[rear_length, 2 * rear_half, 2 * rear_half])
    b.apply_translation([front_thickness + gap + 0.5 * rear_length, 0.0, 0.0])
    m = trimesh.util.concatenate([a, b])
    v, f = trimesh.remesh.subdivide_to_size(m.vertices, m.faces, max_edge=max_edge)
    return trimesh.Trimesh(v, f, process=True)


def shielded_hidden_fractions(alpha: float, front_half: float = 1.0, rear_half: float = 0.5,
                              gap: float = 2.0, rear_length: float = 1.0) -> tuple[float, float]:
    """Hidden fractions of the block's front face and lower face in :func:`shielded_boxes`
    at ``0 <= alpha < 90 deg`` (rad), zero sideslip, ``rear_half <= front_half``.

    A point of the block is hidden when the upstream ray through it meets the shield's back
    face ``x = front_thickness``, i.e. when ``|z - s tan(alpha)| <= front_half`` with ``s`` its
    distance behind that face.
    """
    t = math.tan(alpha)
    s = gap * t
    lo, hi = max(-rear_half, s - front_half), min(rear_half, s + front_half)
    front = max(0.0, hi - lo) / (2 * rear_half)
    if t <= 0.0:
        lower = 1.0 if front_half >= rear_half else 0.0
    else:  # lower face z = -rear_half at distance s in [gap, gap + rear_length]
        s_max = (front_half - rear_half) / t
        lower = min(max(s_max - gap, 0.0), rear_length) / rear_length
    return front, lower


def sharp_cone_coefficients(half_angle_deg: float, alpha: float, cp_max: float) -> tuple:
    """Newtonian ``(CA, CN)`` of a sharp cone on its base area, ``|alpha| <= half angle``."""
    t = math.radians(half_angle_deg)
    ca = cp_max * (math.sin(t) ** 2 + 0.5 * math.sin(alpha) ** 2 * (1 - 3 * math.sin(t) ** 2))
    cn = cp_max * math.cos(t) ** 2 * math.sin(alpha) * math.cos(alpha)
    return ca, cn


def sphere_cone_ca0(half_angle_deg: float, rn_over_rb: float, cp_max: float) -> float:
    """Newtonian ``CA(alpha = 0)`` of a sharp-shouldered sphere-cone on its base area."""
    t = math.radians(half_angle_deg)
    r = rn_over_rb
    cap = 0.5 * r * r * (1.0 - math.sin(t) ** 4)
    cone = math.sin(t) ** 2 * (1.0 - (r * math.cos(t)) ** 2)
    return cp_max * (cap + cone)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A uniformly random 3x3 rotation matrix."""
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return trimesh.transformations.quaternion_matrix(q)[:3, :3]
