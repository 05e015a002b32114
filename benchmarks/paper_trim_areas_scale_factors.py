"""Trim, areas, scale factors and Table 2 beside the paper: prints a Markdown table (paper /
aeroshell / difference).

Run: ``python benchmarks/paper_trim_areas_scale_factors.py`` (about 10 s). Resolution: the case
meshes (0.2 m sphere-cone, 0.4 m ellipsled) and a 0.05 m sphere-cone for the converged x_cp.
"""

from __future__ import annotations

import math

from aeroshell.aero import areas, calibrate, trim
from aeroshell.geometry import shapes
from aeroshell.sizing import packaging as pk
from aeroshell.sizing import scale_factors as sf


def _fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def main() -> None:
    rows = []

    def row(what, paper, ours, note=""):
        if isinstance(paper, float) and isinstance(ours, float):
            diff = f"{ours - paper:+.4g} ({100 * (ours - paper) / paper:+.2f} %)"
        else:
            diff = ""
        rows.append(f"| {what} | {_fmt(paper)} | {_fmt(ours)} | {diff} | {note} |")

    a_sc, a_el = math.radians(-19.3), math.radians(35.0)
    sc = shapes.pathfinder_like(10.0)
    msc = sc.build(0.2)
    line = trim.trim_line(msc, a_sc)
    fine = trim.trim_line(sc.build(0.05), a_sc, n=2)
    row("sphere-cone L/D at -19.3 deg", 0.30, line.coefficients["LD"])
    row("trim line crosses axis, m (0.2 m mesh)", 10.35, line.axis_crossing)
    row("trim line crosses axis, m (0.05 m mesh)", 10.35, fine.axis_crossing)
    xs = [trim.trim_line(msc, math.radians(-a), n=2).axis_crossing for a in (1, 10, 20, 30, 45)]
    row("x_cp spread over alpha 1..45 deg, m", "same", max(xs) - min(xs))
    row("sphere-cone unstable CGs on the line", "none", int((~line.stable).sum()))
    cal = calibrate.calibrate(shapes.Ellipsled(), "nose_fineness", 0.68, a_el, (0.5, 3.0),
                              max_edge=0.25)
    row("ellipsled L/D at 35 deg (calibrated)", 0.68, cal.ld,
        f"nose_fineness = {cal.value:.4f}")
    mel = cal.shape.build(0.4)
    lel = trim.trim_line(mel, a_el, n=401)
    unst = lel.unstable_segments()
    row("ellipsled unstable CGs on the line", "some", f"{(~lel.stable).mean():.1%} of it",
        f"unstable above ({lel.neutral_point[0]:.2f}, {lel.neutral_point[1]:.2f}) m: {unst}")
    asc = areas.areas_at(msc, a_sc)
    row("s_wet blunt, m^2", 83.5, asc.wetted_area, "windward = forebody")
    row("s_backshell blunt, m^2", 105.8, asc.backshell_area)
    hemi = shapes.Ellipsled().build(0.4)
    ah = areas.areas_at(hemi, a_el)
    ac = areas.areas_at(mel, a_el)
    row("s_wet slender, m^2 (hemisphere nose)", 349.1, ah.wetted_area,
        f"body alone {ah.wetted['body']:.1f} = half the cylinder")
    row("s_wet slender, m^2 (calibrated nose)", 349.1, ac.wetted_area)
    row("(s_total - s_wet) slender, m^2 (hemisphere, base incl.)", 593.4, ah.backshell_area)
    row("(s_lateral - s_wet) slender, m^2 (hemisphere, no base)", 593.4,
        ah.areas["nose"] + ah.areas["body"] - ah.wetted_area)
    row("s_total slender (lateral, no base), m^2", 942.5,
        shapes.Ellipsled().analytic()["lateral_area"])
    p = sf.paper_scale_factors()
    ours = sf.scale_factors(mel, a_el, msc, a_sc)
    row("k_structure from the paper's areas", 2.04, p.k_structure)
    row("k_backshell from the paper's areas", 2.37, p.k_backshell)
    row("k_structure, our areas (calibrated)", 2.04, ours.k_structure)
    row("k_backshell, our areas (calibrated)", 2.37, ours.k_backshell)
    row("k_structure 8 x 24 (paper areas scaled)", 1.63, p.scaled_slender(0.8).k_structure)
    row("k_structure 6 x 18 (paper areas scaled)", 1.23, p.scaled_slender(0.6).k_structure)
    v_sc = pk.enclosed_volume(msc)
    v_h = shapes.Ellipsled().analytic()["volume"]
    v_c = cal.shape.analytic()["volume"]
    row("sphere-cone volume implied by Table 2, m^3", 247.2, v_sc,
        f"max with a 105.8 m^2 backshell "
        f"{pk.max_volume_with_backshell(msc, 105.8)['max_volume']:.1f};"
        f" 247.2 needs >= {pk.min_backshell_area(msc, 247.2):.1f} m^2")
    row("ellipsled volume implied by Table 2, m^3", 2222.0, v_h,
        f"calibrated nose: {v_c:.1f}")
    for mt, (ps, pe) in pk.PAPER_TABLE2.items():
        m = mt * 1000.0
        row(f"Table 2 sphere-cone {mt} t, kg/m^3", ps, pk.packaging_density(m, v_sc))
        row(f"Table 2 ellipsled {mt} t, kg/m^3", pe, pk.packaging_density(m, v_h),
            f"calibrated: {pk.packaging_density(m, v_c):.2f}")
    el = shapes.Ellipsled()
    for s, paper, name in ((0.8, 17.6, "8 x 24"), (0.6, 41.6, "6 x 18")):
        rho = pk.packaging_density(2e4, el.scaled(s).analytic()["volume"])
        rho_c = pk.packaging_density(2e4, cal.shape.scaled(s).analytic()["volume"])
        row(f"{name} m at 20 t, kg/m^3", paper, rho, f"calibrated: {rho_c:.2f}")
    for s, paper, name in ((1.0, 149.0, "10 x 30"), (0.6, 413.0, "6 x 18")):
        sh = cal.shape.scaled(s)
        b = pk.ballistic_coefficient_at(sh.build(0.4 * s), 2e4, a_el)
        bm = pk.ballistic_coefficient_at(sh.build(0.4 * s), 2e4, a_el, model="modified-newtonian")
        row(f"ballistic coefficient {name} m at 20 t, kg/m^2", paper, b["ballistic_coefficient"],
            f"Newtonian CD {b['CD']:.4f}; modified Newtonian {bm['ballistic_coefficient']:.1f}")
    print("| quantity | paper | aeroshell | difference | note |")
    print("|---|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
