"""Speed of the heating model. Run: ``python benchmarks/bench_heating.py [--quick] [--json PATH]``.

Prints, for this machine (after numba compilation; baselines in the same process):

1. one surface heating solution on a ~10^5-face mesh: the per-direction geometry (face graph,
   Dijkstra, straightening, stagnation point) and the per-condition numba kernel, against a
   plain numpy vectorised implementation of the same edge state and Eckert turbulent relation
   (no Lees integral, so the baseline does less work);
2. a full heating database of a vehicle (10 m sphere-cone, the default grid 1e-7..1e-1 kg/m^3 x
   500..7500 m/s, one and five angles of attack), against calling the per-condition kernel at
   every grid point (what the density scaling of ``grid_heating`` avoids);
3. one evaluation of the database grid inside a numba loop (bilinear in ln rho, ln V: what the
   trajectory does at every step), against ``scipy.interpolate.RegularGridInterpolator`` on the
   same grid called point by point from Python.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)
import numpy as np
from roof import best_wall as _best  # noqa: E402  (benchmarks/roof.py: best wall time)


def _numpy_turbulent(geo, rho, v, opt, cpm):
    """Plain numpy + Python: the same edge state, the two path integrals (Lees and the
    turbulent analogue) walked in a Python loop, Eckert flat plate (the baseline)."""
    from aeroshell.aero import heating as ht

    g, r = opt.gamma, ht.GAS_CONSTANT
    cp = g * r / (g - 1)
    p_inf, q_inf = rho * r * opt.temperature, 0.5 * rho * v * v
    h0, hw = cp * opt.temperature + 0.5 * v * v, cp * opt.wall_temperature
    p0 = p_inf + cpm * q_inf
    pe = p_inf + cpm * geo.w * q_inf
    he = h0 * np.minimum(pe / p0, 1.0) ** ((g - 1) / g)
    u = np.sqrt(np.maximum(2 * (h0 - he), 0.0))
    haw = he + opt.prandtl ** (1 / 3) * 0.5 * u * u
    tref = (0.28 * he + 0.5 * hw + 0.22 * haw) / cp
    mu0, t0, s = ht.SUTHERLAND_CO2
    mu = mu0 * (tref / t0) ** 1.5 * (t0 + s) / (tref + s)
    rho_ref = pe / (r * tref)
    gt = np.where(geo.w > 0, rho_ref * u * mu ** 0.25 * geo.r ** 1.25, 0.0)
    gl = np.where(geo.w > 0, pe * u * geo.r ** 2, 0.0)
    it, il = np.zeros_like(gt), np.zeros_like(gl)
    x, pred = geo.x.tolist(), geo.pred.tolist()
    gtl, gll = gt.tolist(), gl.tolist()
    itl, ill = it.tolist(), il.tolist()
    for f in geo.order.tolist():
        p = pred[f]
        if p >= 0:
            dx = x[f] - x[p]
            itl[f] = itl[p] + 0.5 * (gtl[f] + gtl[p]) * dx
            ill[f] = ill[p] + 0.5 * (gll[f] + gll[p]) * dx
    it = np.asarray(itl)
    with np.errstate(divide="ignore", invalid="ignore"):
        xeq = np.where(gt > 0, it / gt, geo.x)
        re = rho_ref * u * xeq / mu
        q = 0.0296 * opt.prandtl ** (-2 / 3) * rho_ref * u * (haw - hw) * re ** -0.2
    return np.where((geo.w > 0) & (geo.x > 0), q, 0.0)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()

    from aeroshell.aero import flow
    from aeroshell.aero import heating as ht
    from aeroshell.aero import heating_kernels as hk
    from aeroshell.aero import heating_table as htab
    from aeroshell.geometry import shapes

    out = {"machine": machine.describe().removeprefix("machine: ")}
    target = 20_000 if args.quick else 100_000
    me = 0.2 * (18880.0 / target) ** 0.5
    t = time.perf_counter()
    mesh = shapes.pathfinder_like(10.0).build(max_edge=me)
    print(f"mesh: {len(mesh.faces)} faces ({time.perf_counter() - t:.1f} s to build)")
    a = math.radians(-19.3)
    opt = ht.HeatingOptions()
    ht.surface_heating(mesh.copy(), 1e-3, 5000.0, a)  # compile / load the kernels

    def geometry():
        mesh._cache.clear()
        return ht.flow_geometry(mesh, a)

    t_geo, geo = _best(geometry, repeat=2)
    t_one, res = _best(lambda: ht.surface_heating(mesh, 1e-3, 5000.0, a, options=opt), 5)
    cpm = flow.cp_max(5000.0 / math.sqrt(1.29 * ht.GAS_CONSTANT * 180.0), opt.gamma)
    t_np, qn = _best(lambda: _numpy_turbulent(geo, 1e-3, 5000.0, opt, cpm), 5)
    nf = len(mesh.faces)
    print("\n1. one surface solution (10 m sphere-cone, alpha -19.3 deg, turbulent)")
    print(f"   geometry per flow direction (graph, Dijkstra, straightening): {t_geo:.2f} s")
    print(f"   heating per condition (numba, Lees + Eckert + transition): {t_one * 1e3:.1f} ms "
          f"= {t_one / nf * 1e9:.0f} ns/face")
    print(f"   numpy + Python-loop baseline (same edge state, path integrals, Eckert): "
          f"{t_np * 1e3:.0f} ms -> numba end to end {t_np / t_one:.1f}x")
    out["surface"] = {"faces": nf, "geometry_s": t_geo, "condition_s": t_one,
                      "numpy_baseline_s": t_np}

    # 2. database
    cone = shapes.pathfinder_like(10.0).build(max_edge=0.2)
    rho, vel = htab.default_grid()
    htab.build_database(cone, [-19.3], rho[:3], vel[:3])  # compile
    t_db1, db = _best(lambda: htab.build_database(cone, [-19.3]), 2)
    t_db5, _ = _best(lambda: htab.build_database(cone, [-25.0, -22.5, -19.3, -15.0, -10.0]), 1)
    geo_c = ht.flow_geometry(cone, a)
    nf_c = len(cone.faces)
    bufs = [np.empty(nf_c) for _ in range(4)]
    mu0, t0, s = ht.SUTHERLAND_CO2
    d_newton = np.full(nf_c, -1.0)  # the Newtonian edge state

    def naive(nv=3):
        for v in vel[:nv]:
            cpm_v = flow.cp_max(v / math.sqrt(1.29 * ht.GAS_CONSTANT * 180.0), opt.gamma)
            for r_ in rho:
                hk.face_heating(geo_c.w, geo_c.x, geo_c.r, geo_c.order, geo_c.pred, r_, v,
                                180.0, ht.GAS_CONSTANT, opt.gamma, cpm_v, 300.0, opt.prandtl,
                                2.5, ht.K_SUTTON_GRAVES_MARS, mu0, t0, s, 1, 200.0, False,
                                d_newton, *bufs)

    t_naive3, _ = _best(naive, 1)
    t_naive = t_naive3 * vel.size / 3
    print(f"\n2. heating database, 10 m sphere-cone ({nf_c} faces), {rho.size} densities x "
          f"{vel.size} speeds = {rho.size * vel.size} conditions per angle")
    print(f"   one angle: {t_db1:.2f} s; five angles: {t_db5:.2f} s")
    print(f"   per-condition kernel at every point (extrapolated from 3 speeds): {t_naive:.1f} s"
          f" -> density scaling {t_naive / t_db1:.0f}x")
    out["database"] = {"faces": nf_c, "conditions": int(rho.size * vel.size),
                       "one_angle_s": t_db1, "five_angles_s": t_db5, "naive_s": t_naive}

    # 3. evaluation in the flight loop
    lr, lv, lq = db.flight_grid(-19.3)
    n = 1_000_000
    rng = np.random.default_rng(0)
    x = rng.uniform(math.log(1e-6), math.log(1e-2), n)
    y = rng.uniform(math.log(1000.0), math.log(7000.0), n)
    hk.bilinear_many(lr, lv, lq, x[:10], y[:10])
    t_nb, _ = _best(lambda: hk.bilinear_many(lr, lv, lq, x, y), 5)
    from scipy.interpolate import RegularGridInterpolator

    rgi = RegularGridInterpolator((lr, lv), lq)
    m = 2000
    t_rgi, _ = _best(lambda: [rgi((x[k], y[k])) for k in range(m)], 1)
    per_nb, per_rgi = t_nb / n * 1e9, t_rgi / m * 1e9
    print("\n3. one evaluation of ln q(ln rho, ln V) in a numba loop (10^6 random points)")
    print(f"   numba bilinear: {per_nb:.1f} ns per evaluation (goal: well under 1 us)")
    print(f"   scipy RegularGridInterpolator per point from Python: {per_rgi / 1e3:.1f} us -> "
          f"{per_rgi / per_nb:.0f}x")
    out["evaluation"] = {"numba_ns": per_nb, "scipy_point_ns": per_rgi}
    print(f"\nmachine: {out['machine']}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(out, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
