"""Issue 3 accuracy targets, measured: ``python benchmarks/aero_targets.py`` prints a markdown
table (analytic or paper value beside aeroshell's). The tests assert the same numbers."""

from __future__ import annotations

import math

import numpy as np
from aeroshell.aero import flow, panel, table
from aeroshell.aero import testing as vb
from aeroshell.geometry import shapes


def rows():
    g = flow.Gas()
    k = flow.cp_max(np.inf, g.gamma)
    out = []

    sph = vb.sphere(1.0, subdivisions=5)
    ref = panel.Reference(math.pi, 2.0, (1.0, 0.0, 0.0))
    worst, mom = 0.0, 0.0
    for a in (-150.0, -60.0, -19.3, 0.0, 35.0, 90.0):
        for b in (-45.0, 0.0, 20.0):
            for m in (6.0, 20.0, np.inf):
                c = panel.coefficients(sph, math.radians(a), math.radians(b), m, reference=ref)
                km = flow.cp_max(m, g.gamma)
                worst = max(worst, abs(c["CD"] / (km / 2) - 1))
                mom = max(mom, *(abs(c[x]) for x in ("Cl", "Cm", "Cn")))
    out.append(("sphere CD = Cp_max/2 (54 alpha, beta, Mach)", "error <= 0.2 %",
                f"max error {worst * 100:.3f} % ({len(sph.faces)} faces)"))
    out.append(("sphere moments about the centre", "0", f"max abs(Cl, Cm, Cn) {mom:.1e}"))

    plate = vb.flat_plate()
    e = max(abs(panel.coefficients(plate, math.radians(a), reference=panel.Reference(1, 1))["CN"]
                / (k * math.sin(math.radians(a)) ** 2) - 1) for a in (5.0, 20.0, 45.0, 80.0))
    out.append(("flat plate CN = Cp_max sin^2 alpha", "exact", f"max error {e:.1e}"))

    cone = vb.sharp_cone(20.0, 1.0, 720)
    eca = ecn = 0.0
    for a in (2.0, 5.0, 10.0, 15.0, 20.0):
        c = panel.coefficients(cone, math.radians(a), reference=panel.Reference(math.pi, 2.0))
        ca, cn = vb.sharp_cone_coefficients(20.0, math.radians(a), k)
        eca, ecn = max(eca, abs(c["CA"] / ca - 1)), max(ecn, abs(c["CN"] / cn - 1))
    out.append(("20 deg sharp cone CA, CN (alpha 2-20 deg)", "within 0.3 %",
                f"CA {eca * 100:.4f} %, CN {ecn * 100:.4f} %"))

    blunt = shapes.SphereCone(diameter=10.0, half_angle_deg=70.0, nose_radius=2.5,
                              shoulder_radius=0.0).build(max_edge=0.1)
    c0 = panel.coefficients(blunt, 0.0)
    out.append(("70 deg sphere-cone Rn/Rb = 0.5: CA(0)/Cp_max", "0.8847 (+-0.3 %)",
                f"{c0['CA'] / k:.5f} (exact {vb.sphere_cone_ca0(70, 0.5, 1.0):.5f}; "
                f"{len(blunt.faces)} faces)"))
    c = panel.coefficients(blunt, math.radians(-19.3))
    out.append(("70 deg sphere-cone L/D at alpha = -19.3 deg", "0.300 +- 0.002, CL > 0",
                f"{c['LD']:.4f}, CL = {c['CL']:.4f}"))
    sd = table.derivatives_at(blunt, math.radians(-19.3), 0.0, np.inf,
                              reference=panel.Reference(78.54, 10.0, (2.0, 0.0, 0.0)))
    out.append(("  stability about (2, 0, 0) m at -19.3 deg", "Cm_a < 0, Cn_b > 0",
                f"Cm_a {sd['Cm_alpha']:.4f}, Cn_b {sd['Cn_beta']:.4f}, Cl_b {sd['Cl_beta']:.1e}"
                " /rad"))
    lds = [panel.coefficients(shapes.pathfinder_like(10.0).build(max_edge=me),
                              math.radians(-19.3))["LD"] for me in (0.8, 0.4, 0.2, 0.1, 0.05)]
    out.append(("  L/D under refinement (max edge 0.8 ... 0.05 m)", "converging",
                ", ".join(f"{x:.5f}" for x in lds)))
    p = panel.coefficients(blunt, math.radians(19.3))
    out.append(("symmetry CL(-a) = -CL(a); CY = Cl = Cn = 0 at beta = 0", "exact",
                f"CL sum {c['CL'] + p['CL']:.1e}; max abs(CY, Cl, Cn) "
                f"{max(abs(c[x]) for x in ('CY', 'Cl', 'Cn')):.1e}"))

    box = vb.shielded_boxes(max_edge=0.05)
    e = 0.0
    for a in (10.0, 20.0, 30.0):
        r = math.radians(a)
        co = panel.coefficients(box, r, reference=panel.Reference(4.0, 2.0))
        cb = panel.coefficients(box, r, reference=panel.Reference(4.0, 2.0), shadow="backface")
        front, _ = vb.shielded_hidden_fractions(r)
        e = max(e, abs(co["CA"] / (cb["CA"] - k * math.cos(r) ** 2 * front / 4.0) - 1))
    out.append(("occlusion on the concave shielded-boxes body", "hidden area analytic",
                f"CA error {e * 100:.3f} % (alpha 10-30 deg)"))

    el = shapes.Ellipsled().build()
    ce = panel.coefficients(el, math.radians(35.0))
    out.append(("10 x 30 m ellipsled L/D at alpha = 35 deg (nose fineness 1)", "paper 0.68",
                f"{ce['LD']:.3f}"))
    return out


def main() -> int:
    print("| target | analytic / paper | aeroshell |")
    print("| --- | --- | --- |")
    for r in rows():
        print("| " + " | ".join(r) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
