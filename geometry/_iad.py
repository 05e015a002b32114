"""Inflatable aerodynamic decelerators: the tension-cone shell with its inflated torus
(:class:`TensionCone`, meridian from :mod:`aeroshell.geometry.tension_cone`) and a rigid body with a
tension cone attached (:class:`IADVehicle`, the paper's Figure 5).

Lengths in metres; angles in degrees, in the fields whose names end in ``_deg``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from aeroshell.checks import validate
from aeroshell.geometry import profiles
from aeroshell.geometry import tension_cone as tc
from aeroshell.geometry._ellipsled import Ellipsled
from aeroshell.geometry._lazy import trimesh
from aeroshell.geometry._shape_base import (
    SIZE_RANGE,
    _dimension,
    _edge,
    _fields,
    _RoundReference,
    _secondary,
)
from aeroshell.geometry._sphere_cone import SphereCone, pathfinder_like
from aeroshell.geometry.mesh import from_profile, sections_for
from aeroshell.geometry.profiles import Segment

#: Tension-cone defaults (aeroshell's; the paper does not tabulate its shells): shell
#: half-angles at the attachment and the rim (deg), torus minor radius over the deployed
#: diameter, and the thickness given to the membrane (m).
IAD_ATTACH_ANGLE_DEG = 60.0
IAD_RIM_ANGLE_DEG = 75.0
IAD_TORUS_MINOR_RATIO = 0.04
IAD_SHELL_THICKNESS = 0.02
#: Longest tension-cone shell accepted, axial length over the deployed diameter (aeroshell's
#: bound). The shell's length grows without bound as the attachment half-angle goes to zero
#: (x = integral of cot(psi) dr): at 60/75 deg the 30 m IAD's shell is 0.13 diameters long,
#: at 1 deg 5.1, at 1e-300 deg 5e298 (an overflow). A "decelerator" longer than it is wide is
#: a tube trailing the body, not a tension cone; the bound refuses it with its valid range.
IAD_SHELL_LENGTH_MAX_RATIO = 1.0

__all__ = [
    "IAD_ATTACH_ANGLE_DEG",
    "IAD_RIM_ANGLE_DEG",
    "IAD_SHELL_LENGTH_MAX_RATIO",
    "IAD_SHELL_THICKNESS",
    "IAD_TORUS_MINOR_RATIO",
    "IADVehicle",
    "TensionCone",
]


@dataclass(frozen=True)
class TensionCone(_RoundReference):
    """A tension-cone inflatable aerodynamic decelerator (IAD).

    The shell leaves the rigid body at ``attach_radius`` with half-angle
    ``attach_angle_deg`` and reaches the compression-ring torus with half-angle
    ``rim_angle_deg``; in between its meridian has zero hoop stress under the Newtonian
    pressure distribution (see :mod:`aeroshell.geometry.tension_cone`). The torus is tangent to the
    shell at the rim; ``diameter`` is the deployed (largest) diameter over the torus.

    Parameters
    ----------
    diameter
        Deployed diameter, m (> 2 attach_radius).
    attach_radius
        Radius at which the shell is attached to the rigid body, m (> 0).
    attach_x
        Axial station of the attachment, m (set by :class:`IADVehicle`).
    attach_angle_deg, rim_angle_deg
        Shell half-angles at the attachment and the rim, degrees,
        ``0 < attach < rim < 90``.
    torus_minor_ratio
        Torus minor radius over the deployed diameter, in (0, 0.2).
    shell_thickness
        Thickness given to the membrane so that the mesh encloses a volume, m.
    """

    diameter: float = 30.0
    attach_radius: float = 5.0
    attach_x: float = 0.0
    attach_angle_deg: float = IAD_ATTACH_ANGLE_DEG
    rim_angle_deg: float = IAD_RIM_ANGLE_DEG
    torus_minor_ratio: float = IAD_TORUS_MINOR_RATIO
    shell_thickness: float = IAD_SHELL_THICKNESS

    def __post_init__(self) -> None:
        d = _dimension("diameter", self.diameter)
        ra = _secondary("attach_radius", self.attach_radius, d, "diameter")
        validate.in_range("attach_x", self.attach_x, -SIZE_RANGE[1], SIZE_RANGE[1], "m")
        validate.in_range(
            "attach_angle_deg", self.attach_angle_deg, 0, 90, "deg", low_open=True, high_open=True
        )
        validate.in_range(
            "rim_angle_deg", self.rim_angle_deg, self.attach_angle_deg, 90, "deg",
            low_open=True, high_open=True,
        )
        validate.in_range(
            "torus_minor_ratio", self.torus_minor_ratio, 0, 0.2, low_open=True, high_open=True
        )
        _secondary("shell_thickness", self.shell_thickness, d, "diameter")
        if self.rim_radius <= ra * 1.05:
            raise ValueError(
                f"diameter must be larger than its rigid body: the IAD's shell rim radius "
                f"{self.rim_radius:.4g} m must exceed attach_radius {ra:g} m by 5 % "
                f"(diameter > {self._min_diameter():.4g} m), "
                f"got diameter {d:g} m"
            )
        if self.shell_thickness >= 0.5 * self.torus_minor:
            low = 2.0 * self.shell_thickness / d
            raise ValueError(
                f"torus_minor_ratio must be in ({low:.4g}, 0.2) for diameter {d:g} m (the torus "
                f"minor radius more than twice the shell thickness {self.shell_thickness:g} m), "
                f"got {self.torus_minor_ratio:g}"
            )
        self._check_shell_length()

    def _shell_length(self, attach_angle_deg: float) -> float:
        """Axial length of the shell (m) at an attachment half-angle (deg); inf when the
        meridian overflows."""
        with np.errstate(all="ignore"):
            m = tc.solve_meridian(self.attach_radius, 0.0, math.radians(attach_angle_deg),
                                  self.rim_radius, math.radians(self.rim_angle_deg), n=40)
            length = float(m.x[-1] - m.x[0])
        return length if math.isfinite(length) else math.inf

    def _check_shell_length(self) -> None:
        """Refuse a shell longer than ``IAD_SHELL_LENGTH_MAX_RATIO`` deployed diameters,
        naming the smallest attachment half-angle that keeps it within."""
        limit = IAD_SHELL_LENGTH_MAX_RATIO * self.diameter
        length = self._shell_length(self.attach_angle_deg)
        if length <= limit:
            return
        rim = self.rim_angle_deg
        hi = rim - 1e-6 * rim
        if self._shell_length(hi) > limit:
            raise ValueError(
                f"rim_angle_deg {rim:g} deg is too small for these radii: even a conical shell "
                f"is longer than {IAD_SHELL_LENGTH_MAX_RATIO:g} deployed diameter "
                f"({limit:.4g} m); give a larger rim_angle_deg")
        lo = self.attach_angle_deg
        for _ in range(60):  # bisection: the length falls as the attachment angle grows
            mid = 0.5 * (lo + hi)
            if self._shell_length(mid) > limit:
                lo = mid
            else:
                hi = mid
        shown = "a length beyond any float" if math.isinf(length) else (
            f"{length / self.diameter:.3g} deployed diameters")
        raise ValueError(
            f"attach_angle_deg must be in [{math.ceil(hi * 100) / 100:g}, {rim:g}) deg for "
            f"rim_angle_deg {rim:g} and these radii, got {self.attach_angle_deg:g}: the shell "
            f"would be {shown} long (at most {IAD_SHELL_LENGTH_MAX_RATIO:g})")

    def _min_diameter(self) -> float:
        cos_rim = math.cos(math.radians(self.rim_angle_deg))
        return 2 * 1.05 * self.attach_radius / (1 - 2 * self.torus_minor_ratio * (1 - cos_rim))

    @property
    def torus_minor(self) -> float:
        """Torus minor radius a, m."""
        return self.torus_minor_ratio * self.diameter

    @property
    def rim_radius(self) -> float:
        """Radius where the shell meets the torus, m."""
        a = self.torus_minor_ratio * self.diameter
        return self.diameter / 2 - a * (1 - math.cos(math.radians(self.rim_angle_deg)))

    def meridian(self, n: int = 200) -> tc.Meridian:
        return tc.solve_meridian(
            self.attach_radius, self.attach_x, math.radians(self.attach_angle_deg),
            self.rim_radius, math.radians(self.rim_angle_deg), n=n,
        )

    def torus_center(self) -> tuple[float, float]:
        """(r, x) of the torus centre: behind the shell rim along its inward normal."""
        m = self.meridian()
        psi = m.psi[-1]
        a = self.torus_minor
        # front (upstream) normal of the shell: (cos ψ, -sin ψ) in (r, x)
        return (m.r[-1] - a * math.cos(psi), m.x[-1] + a * math.sin(psi))

    def properties(self) -> dict[str, float]:
        """What the sizing needs: shell area (m²), torus radii (m) and volume (m³),
        load parameter K (1/m²), meridional stress resultant per unit reference pressure
        N_s/p_ref at the attachment and the rim (m), and the compression-ring force per
        unit reference pressure (m², the shell's radial pull on the ring at the rim radius;
        :func:`aeroshell.geometry.tension_cone.ring_compression_per_pressure`)."""
        m = self.meridian(400)
        ns = m.stress_per_pressure()
        rc, _ = self.torus_center()
        a = self.torus_minor
        ring = tc.ring_compression_per_pressure(m)
        return {
            "shell_area": m.area,
            "torus_major_radius": rc,
            "torus_minor_radius": a,
            "torus_volume": 2 * math.pi**2 * rc * a**2,
            "load_parameter_K": m.K,
            "stress_per_pressure_attach": float(ns[0]),
            "stress_per_pressure_rim": float(ns[-1]),
            "r_times_stress_per_pressure": float(1.0 / m.K),
            "ring_compression_per_pressure": float(ring),
        }

    def _segments(self, max_edge: float) -> tuple[list[Segment], np.ndarray, np.ndarray]:
        """Front shell, torus and back face (the shell offset aft by its thickness).

        Returns the segments (attachment -> rim -> torus -> back face -> back attachment),
        the attachment point and the back attachment point.
        """
        n = max(40, int(math.ceil((self.rim_radius - self.attach_radius) / max_edge * 1.5)))
        m = self.meridian(n)
        front = np.column_stack([m.r, m.x])
        nf = np.column_stack([np.cos(m.psi), -np.sin(m.psi)])
        back = front - self.shell_thickness * nf
        rc, xc = self.torus_center()
        a = self.torus_minor
        inside = np.hypot(back[:, 0] - rc, back[:, 1] - xc) < a
        k = int(np.argmax(inside))  # first back-face station inside the torus
        p0, p1 = back[k - 1], back[k]
        # intersection of segment p0-p1 with the circle
        d = p1 - p0
        f = p0 - np.array([rc, xc])
        qa, qb, qc = d @ d, 2 * f @ d, f @ f - a * a
        t = (-qb - math.sqrt(max(qb * qb - 4 * qa * qc, 0.0))) / (2 * qa)
        q = p0 + t * d
        # torus arc from the rim point, continuing the shell direction, to q
        ang0 = math.atan2(front[-1, 0] - rc, -(front[-1, 1] - xc))
        ang1 = math.atan2(q[0] - rc, -(q[1] - xc))
        while ang1 <= ang0:
            ang1 += 2 * math.pi
        arc = profiles._arc((rc, xc), a, ang0, ang1, max(24, int(a * (ang1 - ang0) / max_edge) + 1))
        arc[0], arc[-1] = front[-1], q
        back_part = np.vstack([q, back[:k][::-1]])
        segs = [
            Segment("iad_shell", front),
            Segment("torus", arc),
            Segment("iad_back", back_part),
        ]
        return segs, front[0], back[0]

    def build(self, max_edge: float | None = None) -> trimesh.Trimesh:
        """The IAD alone (shell, torus, back face and attachment band): a closed ring."""
        h = _edge(max_edge, self.diameter)
        segs, a_front, a_back = self._segments(h)
        segs.append(Segment("attachment", np.vstack([a_back, a_front])))
        return from_profile(
            segs, sections_for(self.diameter / 2, h, minimum=96), closed_loop=True,
            reference={"area": self.reference_area, "length": self.reference_length},
            shape=_fields(self),
        )

    def scaled(self, factor: float) -> TensionCone:
        s = validate.positive("scale factor", factor)
        return dataclasses.replace(
            self, diameter=self.diameter * s, attach_radius=self.attach_radius * s,
            attach_x=self.attach_x * s, shell_thickness=self.shell_thickness * s,
        )


@dataclass(frozen=True)
class IADVehicle:
    """A rigid body with a tension-cone IAD attached (the paper's Figure 5).

    On a sphere-cone the shell leaves where the forebody cone meets the shoulder and the
    rigid backshell follows behind it (Fig. 5a); on an ellipsled it leaves where the nose
    meets the body and the body continues behind it (Fig. 5b, flown at small α while the
    IAD is out).

    Parameters
    ----------
    body
        The rigid body: a :class:`SphereCone` or a round-section :class:`Ellipsled`.
    iad_diameter
        Deployed IAD diameter, m (the paper: 20, 30 and 50 m), larger than the body's.
    attach_angle_deg, rim_angle_deg, torus_minor_ratio, shell_thickness
        As in :class:`TensionCone`.
    """

    body: SphereCone | Ellipsled = field(default_factory=lambda: pathfinder_like(10.0))
    iad_diameter: float = 30.0
    attach_angle_deg: float = IAD_ATTACH_ANGLE_DEG
    rim_angle_deg: float = IAD_RIM_ANGLE_DEG
    torus_minor_ratio: float = IAD_TORUS_MINOR_RATIO
    shell_thickness: float = IAD_SHELL_THICKNESS

    def __post_init__(self) -> None:
        if not isinstance(self.body, SphereCone | Ellipsled):
            raise ValueError(
                f"body must be a SphereCone or an Ellipsled, got {type(self.body).__name__}"
            )
        if isinstance(self.body, Ellipsled) and self.body.h != self.body.width:
            raise ValueError(
                "an IAD needs a round ellipsled section: height must equal width "
                f"({self.body.width:g} m), got {self.body.h:g}"
            )
        d = _dimension("iad_diameter", self.iad_diameter)
        if d <= self.body_diameter:
            raise ValueError(
                f"iad_diameter must be larger than the rigid body's diameter "
                f"{self.body_diameter:g} m, got {d:g}"
            )
        _ = self.iad  # validates the IAD parameters

    @property
    def body_diameter(self) -> float:
        """Largest diameter of the rigid body, m."""
        return float(self.body.diameter if isinstance(self.body, SphereCone) else self.body.width)

    def attachment(self) -> tuple[float, float]:
        """(r, x) of the shell's attachment on the rigid body, m."""
        if isinstance(self.body, SphereCone):
            st = self.body.stations()
            return st.r_c, st.x_c
        return self.body.width / 2, self.body.nose_length

    @property
    def iad(self) -> TensionCone:
        r_a, x_a = self.attachment()
        return TensionCone(
            diameter=self.iad_diameter, attach_radius=r_a, attach_x=x_a,
            attach_angle_deg=self.attach_angle_deg, rim_angle_deg=self.rim_angle_deg,
            torus_minor_ratio=self.torus_minor_ratio, shell_thickness=self.shell_thickness,
        )

    @property
    def reference_area(self) -> float:
        """Deployed area π D_IAD²/4, m² (the IAD's)."""
        return self.iad.reference_area

    @property
    def reference_length(self) -> float:
        """Deployed diameter D_IAD, m."""
        return self.iad.reference_length

    def properties(self) -> dict[str, float]:
        return self.iad.properties()

    def _rigid_parts(self, h: float, a_back: np.ndarray) -> tuple[list[Segment], list[Segment]]:
        """The rigid body ahead of the shell and behind its back attachment ``a_back``."""
        if isinstance(self.body, Ellipsled):
            e = self.body
            R = e.width / 2
            nose, *_ = profiles.ellipsled_profile(e.length, R, e.nose_length, h)
            # a short step out from the back attachment to the body, then the body and base
            x_b = a_back[1] + 2.0 * self.shell_thickness
            body = np.vstack([a_back, profiles._line(
                (R, x_b), (R, e.length), profiles._count(e.length - x_b, h))])
            base = profiles._line((R, e.length), (0.0, e.length), profiles._count(R, h))
            return [nose], [Segment("body", body), Segment("base", base)]
        fore = [s for s in self.body.profile(h) if s.region in ("nose", "forebody")]
        rb, _, _, rs, tb, top = self.body._radians()
        st = self.body.stations()
        x_bmax = st.x_s if rs > 0 else st.x_c
        r0 = a_back[0]
        # axial from the back attachment to the backshell cone (through (rb, x_bmax)), then it
        x0 = x_bmax + (rb - r0) / math.tan(tb)
        x_top = x_bmax + (rb - top) / math.tan(tb)
        cone = profiles._line((r0, x0), (top, x_top), profiles._count((r0 - top) / math.sin(tb), h))
        cap = profiles._line((top, x_top), (0.0, x_top), profiles._count(top, h))
        return fore, [Segment("backshell", np.vstack([a_back, cone])),
                      Segment("backshell_cap", cap)]

    def build(self, max_edge: float | None = None) -> trimesh.Trimesh:
        """Rigid forebody + IAD + rigid afterbody, one closed tagged mesh."""
        h = _edge(max_edge, self.iad_diameter)
        iad_segs, _, a_back = self.iad._segments(h)
        fore, back = self._rigid_parts(min(h, self.body_diameter / 20.0), a_back)
        return from_profile(
            fore + iad_segs + back, sections_for(self.iad_diameter / 2, h, minimum=128),
            reference={"area": self.reference_area, "length": self.reference_length},
            shape={"type": "IADVehicle", "body": _fields(self.body),
                   **{k: v for k, v in dataclasses.asdict(self).items() if k != "body"}},
        )

    def scaled(self, factor: float) -> IADVehicle:
        s = validate.positive("scale factor", factor)
        return dataclasses.replace(
            self, body=self.body.scaled(s), iad_diameter=self.iad_diameter * s,
            shell_thickness=self.shell_thickness * s,
        )
