"""aeroshell's tangent-wedge model against PySAGAS's oblique-shock / Prandtl-Meyer solver.

PySAGAS (PyPI ``hypysagas``) pins versions that clash with this project's, so it lives in its
own virtual environment and runs here as a subprocess::

    python3 -m venv /tmp/pysagas-venv && /tmp/pysagas-venv/bin/pip install hypysagas
    python benchmarks/bench_pysagas.py --pysagas-python /tmp/pysagas-venv/bin/python

Both solvers read the same binary STL (a 20 deg sharp cone, float32 vertices) at the same
conditions (Mach x alpha, gamma). PySAGAS's flow "direction" ``(1, tan aoa, 0)`` points to
where the flow comes from and its force is ``sum p n A`` with outward cell normals (the
negative of the pressure force), with ``y`` the normal axis; its cell normals come out opposite
to the facet winding trimesh writes, so the winding is flipped in the file. The STL is
written rotated by ``T`` below (nose towards ``+x``, our ``z`` -> its ``-y``, so that its
aoa is our alpha) and loaded back rotated by ``T^T``: face ``i`` is cell ``i``, and our force
is ``-T^T F_pysagas``.

PySAGAS notes found on the way: its inverse Prandtl-Meyer function always uses gamma = 1.4 and
brackets M in [1, 42] (an expansion beyond nu(42) raises), and leeward cells turned more than
20 deg get p = 0 (vacuum); its detached-shock cells get the normal-shock static pressure.

Compared: per-cell Cp (cells that both treat by oblique-shock theory, and all cells), net
force per dynamic pressure, and time per cell-condition of the solve (PySAGAS: its
``OPM.solve``; aeroshell: ``aeroshell.aero.panel.sweep`` including its Cp(n.v) table set-up, and the
kernel alone).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)
import numpy as np

#: Our body axes -> PySAGAS axes: (x, y, z) -> (-x, -z, -y) (a proper rotation).
R = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]])

CHILD = r"""
import json, sys, time
import numpy as np
from pysagas.flow import FlowState
from pysagas.geometry.parsers import STL
from pysagas.cfd import OPM

stl, machs, alphas, gamma, p_inf, t_inf = sys.argv[1], json.loads(sys.argv[2]), \
    json.loads(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
t0 = time.perf_counter()
cells = STL(stl, verbosity=0).load()
t_load = time.perf_counter() - t0
solver = OPM(cells, verbosity=0)
out = {"n_cells": len(cells), "load_s": t_load, "results": []}
t_solve = 0.0
for m in machs:
    for a in alphas:
        fs = FlowState(mach=m, pressure=p_inf, temperature=t_inf, aoa=a, gamma=gamma)
        t = time.perf_counter()
        r = solver.solve(freestream=fs)
        t_solve += time.perf_counter() - t
        q = 0.5 * gamma * p_inf * m * m
        cp = [(c.attributes["pressure"] - p_inf) / q for c in cells]
        meth = [c.attributes["method"] for c in cells]
        out["results"].append({"mach": m, "alpha_deg": a, "force_over_q": list(r.net_force.vec / q),
                               "cp": cp, "method": meth})
out["solve_s"] = t_solve
print(json.dumps(out))
"""


def run(pysagas_python: str, sections: int, machs, alphas, gamma: float) -> dict:
    import trimesh
    from aeroshell.aero import flow, kernels, occlusion, panel
    from aeroshell.aero import testing as vb
    from aeroshell.aero.flow import Gas

    cone = vb.sharp_cone(20.0, 1.0, sections=sections)
    ps = cone.copy()
    h = np.eye(4)
    h[:3, :3] = R
    ps.apply_transform(h)
    ps.invert()  # PySAGAS's cell normals come out opposite to the STL winding; pre-flip
    with tempfile.TemporaryDirectory() as tmp:
        stl = os.path.join(tmp, "cone.stl")
        ps.export(stl)
        t0 = time.perf_counter()
        proc = subprocess.run(
            [pysagas_python, "-c", CHILD, stl, json.dumps(list(machs)), json.dumps(list(alphas)),
             str(gamma), "1000.0", "200.0"],
            capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            raise RuntimeError(f"PySAGAS run failed:\n{proc.stderr.strip()[-2000:]}")
        ext = json.loads(proc.stdout.strip().splitlines()[-1])
        ours = trimesh.load(stl, process=False)
    ours.invert()
    back = np.eye(4)
    back[:3, :3] = R.T
    ours.apply_transform(back)
    nf = len(ours.faces)
    if ext["n_cells"] != nf:
        raise RuntimeError(f"PySAGAS kept {ext['n_cells']} of {nf} cells; cannot compare per cell")

    gas = Gas(gamma=gamma)
    ref = panel.Reference(math.pi, 2.0)
    a_rad = np.radians(alphas)
    # warm-up (compilation) outside the timing
    panel.sweep(ours, a_rad[:1], [0.0], [machs[0]], model="tangent-wedge", gas=gas,
                reference=ref, shadow="backface")
    t0 = time.perf_counter()
    res = panel.sweep(ours, a_rad, [0.0], machs, model="tangent-wedge", gas=gas, reference=ref,
                      shadow="backface")
    t_ours = time.perf_counter() - t0
    # kernel alone
    prep = occlusion._prepared(ours)
    dirs = np.ascontiguousarray(flow.freestream_directions(a_rad, np.zeros_like(a_rad)))
    tables = np.stack([flow.tangent_wedge_table(m, gamma) for m in machs])
    cd = np.tile(np.arange(len(alphas), dtype=np.int64), len(machs))
    cr = np.repeat(np.arange(len(machs), dtype=np.int64), len(alphas))
    empty = (np.zeros(len(alphas) + 1, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0))
    kernels.table_sums(prep.nt, prep.g, dirs, cd, cr, tables, np.zeros(cd.size), *empty)
    t0 = time.perf_counter()
    kernels.table_sums(prep.nt, prep.g, dirs, cd, cr, tables, np.zeros(cd.size), *empty)
    t_kernel = time.perf_counter() - t0

    rows = []
    k = 0
    for m in machs:
        for a in alphas:
            r = ext["results"][k]
            f_ext = -R.T @ np.array(r["force_over_q"])
            f_ours = np.array([res["CA"][k], res["CY"][k], res["CN"][k]]) * ref.area
            cp_ours = panel.surface_cp(ours, math.radians(a), 0.0, m, model="tangent-wedge",
                                       gas=gas, shadow="backface")
            cp_ext = np.array(r["cp"])
            meth = np.array(r["method"])
            obl = meth == 3
            rows.append({
                "mach": m, "alpha_deg": a,
                "CA_pysagas": f_ext[0] / ref.area, "CA_aeroshell": f_ours[0] / ref.area,
                "CN_pysagas": f_ext[2] / ref.area, "CN_aeroshell": f_ours[2] / ref.area,
                "max_dcp_oblique_cells": float(np.max(np.abs(cp_ours[obl] - cp_ext[obl]))),
                "max_dcp_all_cells": float(np.max(np.abs(cp_ours - cp_ext))),
                "cells_oblique": int(obl.sum()),
            })
            k += 1
    n_cond = len(machs) * len(alphas)
    per_ext = ext["solve_s"] / (nf * n_cond)
    per_ours = t_ours / (nf * n_cond)
    per_kernel = t_kernel / (nf * n_cond)
    return {"cells": nf, "conditions": n_cond, "gamma": gamma,
            "pysagas_load_s": ext["load_s"], "pysagas_solve_s": ext["solve_s"],
            "pysagas_subprocess_wall_s": wall,
            "aeroshell_sweep_s": t_ours, "aeroshell_kernel_s": t_kernel,
            "pysagas_s_per_cell_condition": per_ext,
            "aeroshell_s_per_cell_condition": per_ours,
            "aeroshell_kernel_s_per_cell_condition": per_kernel,
            "speedup_sweep": per_ext / per_ours, "speedup_kernel": per_ext / per_kernel,
            "rows": rows}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pysagas-python", default="/tmp/pysagas-venv/bin/python")
    ap.add_argument("--sections", type=int, default=1000, help="cone facets around")
    ap.add_argument("--gamma", type=float, default=1.4)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    if not os.path.exists(args.pysagas_python):
        print(f"PySAGAS python not found at {args.pysagas_python}: create the venv first "
              "(see the module docstring)", file=sys.stderr)
        return 1
    print(machine.describe())
    machs = [6.0, 10.0, 15.0]
    alphas = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
    out = run(args.pysagas_python, args.sections, machs, alphas, args.gamma)
    print(f"{out['cells']} cells x {out['conditions']} conditions (Mach {machs}, alpha "
          f"{alphas} deg, gamma {args.gamma})")
    print(f"PySAGAS OPM.solve: {out['pysagas_solve_s']:.2f} s "
          f"({out['pysagas_s_per_cell_condition'] * 1e6:.2f} us per cell-condition; STL "
          f"to cells {out['pysagas_load_s']:.2f} s)")
    print(f"aeroshell tangent-wedge sweep: {out['aeroshell_sweep_s'] * 1e3:.2f} ms "
          f"({out['aeroshell_s_per_cell_condition'] * 1e9:.1f} ns per cell-condition) -> "
          f"{out['speedup_sweep']:.0f}x; kernel alone "
          f"{out['aeroshell_kernel_s_per_cell_condition'] * 1e9:.1f} ns -> "
          f"{out['speedup_kernel']:.0f}x")
    print(f"{'Mach':>5} {'alpha':>5} {'CA PySAGAS':>11} {'CA ours':>9} {'CN PySAGAS':>11} "
          f"{'CN ours':>9} {'max dCp obl':>11} {'max dCp all':>11}")
    for r in out["rows"]:
        print(f"{r['mach']:5g} {r['alpha_deg']:5g} {r['CA_pysagas']:11.5f} "
              f"{r['CA_aeroshell']:9.5f} {r['CN_pysagas']:11.5f} {r['CN_aeroshell']:9.5f} "
              f"{r['max_dcp_oblique_cells']:11.2e} {r['max_dcp_all_cells']:11.2e}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
