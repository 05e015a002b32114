"""Speed of the front half: panel kernels, sweeps, mesh preparation, start-up.

Run: ``python benchmarks/bench_panel.py`` (``--quick`` for a smoke run, ``--json PATH`` for the
figures, ``--demo`` to time ``aeroshell demo`` too).

Every figure is printed with what makes it mean something on a shared or unknown machine:

* a **baseline run in the same process** (plain numpy for the kernels and the sweep, the gather
  form of the same loop, ``python -c pass`` for start-up), as a ratio;
* **cycles per face-condition**, from the clock measured in this process
  (:mod:`benchmarks.roof`: a dependent add chain);
* the **fraction of the measured single-core roof**: a face-condition of the Newtonian kernel
  costs :data:`OPS_NEWTONIAN` vector floating-point operations per lane (3 for ``n.v``, min,
  square, the shadow mask, 12 accumulating FMAs ... counted as 17 on the FMA ports), so its
  roof is the measured FMA rate / 17 face-conditions per second (the read roof is far above
  it: the face chunk is re-read from L1/L2, 72 bytes per face-condition). Single-core figures
  use the thread's CPU time, two-core figures wall-clock time.

Compile and cache-load times, peak memory and full databases (``build_table``) are kept from
the first version of this script.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np
from numba import njit

#: The gather baseline is compiled like the kernels were (fast-math, not cached).
njit_gather_baseline = njit(fastmath=True)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

import roof  # noqa: E402  (benchmarks/roof.py)

#: Vector FP operations per face-condition of the Newtonian kernel (see the module notes).
OPS_NEWTONIAN = 17


def _best(fn, repeat=3):
    best = float("inf")
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def _vehicle(target_faces: int):
    from aeroshell.geometry import shapes

    # faces scale like 1/max_edge^2 on the 10 m sphere-cone (18 880 faces at 0.2 m)
    me = 0.2 * (18880.0 / target_faces) ** 0.5
    return shapes.pathfinder_like(10.0).build(max_edge=me)


def _arrays(mesh):
    from aeroshell.aero import occlusion

    p = occlusion._prepared(mesh)
    return p.nt, p.g


def _dirs(n=91):
    from aeroshell.aero import flow

    a = np.radians(np.linspace(-30.0, 60.0, n))
    return np.ascontiguousarray(flow.freestream_directions(a, np.zeros_like(a)))


# ----------------------------------------------------------------------------- subprocesses
_COMPILE_SNIPPET = r"""
import time, numpy as np
t0 = time.perf_counter()
from aeroshell.aero import kernels
t1 = time.perf_counter()
n = np.ones((3, 10)) / 3 ** 0.5
g = np.ones((6, 10))
d = np.array([[1.0, 0, 0]])
i1 = np.zeros(1, dtype=np.int64)
tab = np.zeros((1, 5))
kernels.newtonian_sums_serial(n, g, d)
t2 = time.perf_counter()
kernels.table_sums_serial(n, g, d, i1, i1, tab)
t3 = time.perf_counter()
kernels.newtonian_sums_parallel(n, g, d)
kernels.table_sums_parallel(n, g, d, i1, i1, tab)
t4 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2, t4 - t3)
"""

_MEMORY_SNIPPET = r"""
import numpy as np
from aeroshell.aero import kernels, numpy_ref


def status(key):  # kB -> MiB, from /proc/self/status (VmRSS now, VmHWM peak)
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith(key + ":"):
                return int(line.split()[1]) / 1024.0


nt = np.load({nt!r}); g = np.load({g!r}); dirs = np.load({dirs!r})
occ = (np.zeros(dirs.shape[0] + 1, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0))
kernels.newtonian_sums(nt[:, :10].copy(), g[:, :10].copy(), dirs[:1], occ[0][:2], occ[1], occ[2])
numpy_ref.newtonian_sums(nt[:, :10].copy(), g[:, :10].copy(), dirs[:1], occ[0][:2], occ[1],
                         occ[2])
with open("/proc/self/clear_refs", "w") as fh:  # reset the peak (VmHWM) to the current RSS
    fh.write("5")
base = status("VmRSS")
impl = kernels if {which!r} == "numba" else numpy_ref
impl.newtonian_sums(nt, g, dirs, *occ)
print(status("VmHWM") - base, base, (nt.nbytes + g.nbytes) / 2**20)
"""


def _run(code: str, env: dict | None = None) -> str:
    e = dict(os.environ)
    e.update(env or {})
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=e,
                       check=True)
    return r.stdout.strip().splitlines()[-1]


def compile_times() -> dict:
    with tempfile.TemporaryDirectory() as cache:
        env = {"NUMBA_CACHE_DIR": cache}
        cold = [float(x) for x in _run(_COMPILE_SNIPPET, env).split()]
        warm = [float(x) for x in _run(_COMPILE_SNIPPET, env).split()]
    return {"import_s": warm[0], "compile_newtonian_s": cold[1], "compile_table_s": cold[2],
            "compile_parallel_s": cold[3], "cache_load_newtonian_s": warm[1],
            "cache_load_table_s": warm[2], "cache_load_parallel_s": warm[3]}


def memory(mesh) -> dict:
    """Peak-RSS growth while one implementation runs 91 directions, in a fresh process that
    holds only the face arrays (Linux: the peak is reset through ``/proc/self/clear_refs``)."""
    nt, g = _arrays(mesh)
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        paths = {}
        for name, arr in (("nt", nt), ("g", g), ("dirs", _dirs(91))):
            paths[name] = os.path.join(tmp, f"{name}.npy")
            np.save(paths[name], arr)
        for which in ("numba", "numpy"):
            code = _MEMORY_SNIPPET.format(which=which, **paths)
            grow, base, arrays = (float(x) for x in _run(code).split())
            out[f"{which}_peak_extra_MiB"] = grow
            out["baseline_rss_MiB"] = base
            out["face_arrays_MiB"] = arrays
    return out


# ----------------------------------------------------------------------------- in process
@njit_gather_baseline
def _gather_form(nt, g, dirs):
    """The first kernel's loop (``for i in range(f0, f1)`` over the full arrays: gathers),
    impact sums only, kept here as the in-process baseline the issue measured."""
    nf = nt.shape[1]
    nd = dirs.shape[0]
    out = np.zeros((nd, 12))
    for f0 in range(0, nf, 2048):
        f1 = min(f0 + 2048, nf)
        for d in range(nd):
            vx, vy, vz = dirs[d, 0], dirs[d, 1], dirs[d, 2]
            i0 = i1 = i2 = i3 = i4 = i5 = 0.0
            s0 = s1 = s2 = s3 = s4 = s5 = 0.0
            for i in range(f0, f1):
                c = nt[0, i] * vx + nt[1, i] * vy + nt[2, i] * vz
                cn = min(c, 0.0)
                w = cn * cn
                sh = 1.0 if c >= 0.0 else 0.0
                i0 += w * g[0, i]
                i1 += w * g[1, i]
                i2 += w * g[2, i]
                i3 += w * g[3, i]
                i4 += w * g[4, i]
                i5 += w * g[5, i]
                s0 += sh * g[0, i]
                s1 += sh * g[1, i]
                s2 += sh * g[2, i]
                s3 += sh * g[3, i]
                s4 += sh * g[4, i]
                s5 += sh * g[5, i]
            out[d, 0] += i0
            out[d, 1] += i1
            out[d, 2] += i2
            out[d, 3] += i3
            out[d, 4] += i4
            out[d, 5] += i5
            out[d, 6] += s0
            out[d, 7] += s1
            out[d, 8] += s2
            out[d, 9] += s3
            out[d, 10] += s4
            out[d, 11] += s5
    return out


def kernels_at(mesh, mach=(5.0, 10.0), n_dirs=91, quick=False) -> dict:
    """The kernels on one mesh: serial (thread CPU time), two threads (wall), the gather form
    and plain numpy (same process, same arrays), the table kernel; thread-count check."""
    import numba
    from aeroshell.aero import flow, kernels, numpy_ref

    nt, g = _arrays(mesh)
    nf = nt.shape[1]
    dirs = _dirs(n_dirs)
    occ = (np.zeros(n_dirs + 1, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0))
    small = (nt[:, :10].copy(), g[:, :10].copy(), dirs[:1])
    kernels.newtonian_sums_serial(*small)
    kernels.newtonian_sums_parallel(*small)
    _gather_form(*small)
    rep = 2 if quick else 5
    t_ser, ser = roof.best_cpu(lambda: kernels.newtonian_sums_serial(nt, g, dirs), rep)
    t_par, par = roof.best_wall(lambda: kernels.newtonian_sums_parallel(nt, g, dirs), rep)
    t_ser_wall, _ = roof.best_wall(lambda: kernels.newtonian_sums_serial(nt, g, dirs), rep)
    t_gat, gat = roof.best_cpu(lambda: _gather_form(nt, g, dirs), 1 if not quick else 1)
    # numpy's BLAS may run on several threads: its CPU time is the process's
    t_np, (imp, sh) = roof.best_process(lambda: numpy_ref.newtonian_sums(nt, g, dirs, *occ), 2)
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    one = kernels.newtonian_sums_parallel(nt, g, dirs)
    numba.set_num_threads(before)
    ref = np.hstack([imp, sh])
    fc = nf * n_dirs

    tabs = np.stack([flow.model_table("tangent-wedge", m, 1.29) for m in mach])
    cd = np.repeat(np.arange(n_dirs, dtype=np.int64), len(mach))
    cr = np.tile(np.arange(len(mach), dtype=np.int64), n_dirs)
    kernels.table_sums_serial(small[0], small[1], small[2], cd[:1] * 0, cr[:1], tabs)
    t_tab, _ = roof.best_cpu(lambda: kernels.table_sums_serial(nt, g, dirs, cd, cr, tabs),
                             max(1, rep - 2))
    return {
        "faces": int(nf), "conditions": n_dirs, "face_conditions": fc,
        "serial_cpu_s": t_ser, "serial_wall_s": t_ser_wall, "two_threads_wall_s": t_par,
        "gather_form_cpu_s": t_gat, "numpy_cpu_s": t_np, "table_serial_cpu_s": t_tab,
        "table_face_conditions": int(nf * cd.size),
        "threads_bit_identical": bool(np.array_equal(one, par)),
        "serial_equals_parallel": bool(np.array_equal(ser, par)),
        "max_rel_difference_numpy": float(np.max(np.abs(ser - ref)) / np.max(np.abs(ref))),
        "max_rel_difference_gather_form": float(np.max(np.abs(ser - gat)) / np.max(np.abs(gat))),
    }


def report_kernels(k: dict, r: dict) -> None:
    clock = r["clock_Hz"]
    roof_fc = r["fma_lane_per_s"] / OPS_NEWTONIAN
    fc = k["face_conditions"]

    def line(name, seconds, n=fc, cores=1):
        rate = n / seconds
        print(f"  {name:<34} {seconds * 1e3:9.1f} ms  {rate:9.3g} fc/s  "
              f"{clock * cores / rate:6.2f} cycles/fc  {rate / (roof_fc * cores):6.1%} of roof")

    print(f"newtonian_sums, {k['faces']} faces x {k['conditions']} directions "
          f"(roof {roof_fc:.3g} fc/s per core = FMA rate / {OPS_NEWTONIAN}):")
    line("serial (thread CPU time)", k["serial_cpu_s"])
    line("two threads (wall)", k["two_threads_wall_s"], cores=2)
    line("gather form, same loop (CPU)", k["gather_form_cpu_s"])
    line("plain numpy (process CPU)", k["numpy_cpu_s"])
    line("table kernel, serial (CPU)", k["table_serial_cpu_s"], n=k["table_face_conditions"])
    tab_ratio = (k["table_serial_cpu_s"] / k["table_face_conditions"]) / (k["serial_cpu_s"] / fc)
    print(f"  ratios: {k['gather_form_cpu_s'] / k['serial_cpu_s']:.1f}x the gather form, "
          f"{k['numpy_cpu_s'] / k['serial_cpu_s']:.1f}x numpy; two threads "
          f"{k['serial_wall_s'] / k['two_threads_wall_s']:.2f}x one (wall); table kernel "
          f"{tab_ratio:.2f}x the Newtonian cost per face-condition")
    print(f"  sums: 1 thread == 2 threads bit for bit: {k['threads_bit_identical']}; serial == "
          f"parallel: {k['serial_equals_parallel']}; vs numpy {k['max_rel_difference_numpy']:.1e}"
          f", vs gather form {k['max_rel_difference_gather_form']:.1e} (relative)")


def sweep_vs_numpy(mesh, quick=False) -> dict:
    """``aeroshell.aero.panel.sweep`` (91 alpha, Newtonian, back-face) against the plain numpy pass
    ``(min(D @ n.T, 0)**2) @ g`` on the same mesh, same process (wall-clock)."""
    from aeroshell.aero import flow, occlusion, panel

    alpha = np.radians(np.linspace(-30.0, 60.0, 91))
    panel.sweep(mesh, alpha[:2], model="newtonian", shadow="backface")
    prep = occlusion._prepared(mesh)
    D = flow.freestream_directions(alpha, np.zeros_like(alpha))
    n, g = prep.normals, np.ascontiguousarray(prep.g.T)
    rep = 3 if quick else 7
    t_sw, _ = roof.best_wall(lambda: panel.sweep(mesh, alpha, model="newtonian",
                                                 shadow="backface"), rep)
    t_np, _ = roof.best_wall(lambda: (np.minimum(D @ n.T, 0.0) ** 2) @ g, rep)
    c_sw, _ = roof.best_process(lambda: panel.sweep(mesh, alpha, model="newtonian",
                                                    shadow="backface"), rep)
    c_np, _ = roof.best_process(lambda: (np.minimum(D @ n.T, 0.0) ** 2) @ g, rep)
    return {"faces": len(mesh.faces), "sweep_s": t_sw, "numpy_pass_s": t_np,
            "ratio": t_np / t_sw, "sweep_cpu_s": c_sw, "numpy_pass_cpu_s": c_np,
            "cpu_ratio": c_np / c_sw}


def mesh_preparation(target_faces: int) -> dict:
    """Build a sphere-cone, its summary (areas, volume, projected area) and the solver's
    arrays, in a fresh process (wall-clock, imports timed apart)."""
    code = f"""
import time
t0 = time.perf_counter()
from aeroshell.geometry import shapes, mesh as gmesh
from aeroshell.aero import occlusion, panel
t1 = time.perf_counter()
c1 = time.process_time()
me = 0.2 * (18880.0 / {target_faces}) ** 0.5
m = shapes.pathfinder_like(10.0).build(max_edge=me)
t2 = time.perf_counter()
s = properties.summary(m)
t3 = time.perf_counter()
occlusion._prepared(m); occlusion.occluded_faces(m, (1.0, 0.0, 0.0))
t4 = time.perf_counter()
c4 = time.process_time()
print(len(m.faces), t1 - t0, t2 - t1, t3 - t2, t4 - t3, c4 - c1)
"""
    nf, imp, build, summ, prep, cpu = (float(x) for x in _run(code).split())
    return {"faces": int(nf), "imports_s": imp, "build_s": build, "summary_s": summ,
            "solver_arrays_s": prep, "total_s": build + summ + prep, "cpu_s": cpu}


def _wall(cmd: list[str], repeat: int = 3, cwd: str | None = None) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True, cwd=cwd)
        best = min(best, time.perf_counter() - t)
    return best


def start_up(demo: bool = False) -> dict:
    """``aeroshell --help``, ``aeroshell aero sphere_cone_10m`` (warm cache) and, with
    ``demo``, ``aeroshell demo``, against ``python -c pass`` (all wall-clock, best of 3)."""
    exe = os.path.join(os.path.dirname(sys.executable), "aeroshell")
    base = _wall([sys.executable, "-c", "pass"])
    out = {"python_s": base, "help_s": _wall([exe, "--help"]),
           "aero_help_s": _wall([exe, "aero", "--help"])}
    _wall([exe, "aero", "sphere_cone_10m"], 1)  # warm the numba cache
    out["aero_sphere_cone_s"] = _wall([exe, "aero", "sphere_cone_10m"])
    if demo:
        with tempfile.TemporaryDirectory() as tmp:
            _wall([exe, "demo", "--out", tmp, "--quiet"], 1)
            out["demo_s"] = _wall([exe, "demo", "--out", tmp, "--quiet"], 2)
    return out


def full_database(mesh, concave=None) -> dict:
    from aeroshell.aero import table

    alpha = np.arange(-30.0, 60.0 + 0.5, 1.0)
    mach = [5.0, 6.0, 8.0, 10.0, 15.0, 20.0, 30.0, np.inf]
    table.build_table(mesh, alpha[:2], mach=mach[:2])  # compile / warm
    table.build_table(mesh, alpha[:2], mach=mach[:2], model="tangent-wedge")
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t_mn, tab = _best(lambda: table.build_table(mesh, alpha, mach=mach), 3)
        t_tw, _ = _best(lambda: table.build_table(mesh, alpha, mach=mach,
                                                  model="tangent-wedge"), 2)
    out = {"faces": len(mesh.faces), "rows": len(tab), "convex": bool(mesh.is_convex),
           "modified_newtonian_s": t_mn, "tangent_wedge_s": t_tw}
    if concave is not None:
        t0 = time.perf_counter()
        table.build_table(concave, alpha, mach=mach)
        t_cold = time.perf_counter() - t0
        t_warm, _ = _best(lambda: table.build_table(concave, alpha, mach=mach), 2)
        out.update({"concave_faces": len(concave.faces), "concave_occlusion_first_s": t_cold,
                    "concave_occlusion_cached_s": t_warm})
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--demo", action="store_true", help="time aeroshell demo too")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    big, mid = (100_000, 20_000) if args.quick else (1_000_000, 100_000)
    import numba

    res = {"versions": {"python": platform.python_version(), "numpy": np.__version__,
                        "numba": numba.__version__, "threads": numba.get_num_threads()}}
    res["roof"] = r = roof.measure(args.quick)
    print(roof.describe(r))
    print(f"python {res['versions']['python']}, numpy {np.__version__}, numba "
          f"{numba.__version__} ({numba.get_num_threads()} threads)")

    res["compile"] = c = compile_times()
    print(f"compile (empty cache): newtonian {c['compile_newtonian_s']:.2f} s, table "
          f"{c['compile_table_s']:.2f} s, both parallel builds {c['compile_parallel_s']:.2f} s;"
          f" cache load {c['cache_load_newtonian_s']:.3f} + {c['cache_load_table_s']:.3f} + "
          f"{c['cache_load_parallel_s']:.3f} s; import {c['import_s']:.2f} s")

    mesh_big = _vehicle(big)
    res["kernel"] = k = kernels_at(mesh_big, quick=args.quick)
    report_kernels(k, r)
    res["memory"] = m = memory(mesh_big)
    print(f"peak memory: face arrays {m['face_arrays_MiB']:.0f} MiB; extra while solving 91 "
          f"directions: numba {m['numba_peak_extra_MiB']:.1f} MiB, numpy "
          f"{m['numpy_peak_extra_MiB']:.1f} MiB")

    mesh_mid = _vehicle(mid)
    res["sweep"] = w = sweep_vs_numpy(mesh_mid, args.quick)
    print(f"aeroshell.aero.panel.sweep, {w['faces']} faces x 91 alpha (Newtonian, back-face): "
          f"{w['sweep_s'] * 1e3:.1f} ms vs the numpy pass {w['numpy_pass_s'] * 1e3:.1f} ms: "
          f"{w['ratio']:.1f}x wall; process CPU {w['sweep_cpu_s'] * 1e3:.1f} ms vs "
          f"{w['numpy_pass_cpu_s'] * 1e3:.1f} ms: {w['cpu_ratio']:.1f}x")

    res["mesh"] = p = mesh_preparation(big)
    print(f"mesh preparation, {p['faces']} faces (fresh process): build {p['build_s']:.2f} s, "
          f"summary {p['summary_s']:.2f} s, solver arrays + convexity {p['solver_arrays_s']:.2f}"
          f" s: {p['total_s']:.2f} s wall, {p['cpu_s']:.2f} s CPU (imports {p['imports_s']:.2f} s "
          f"apart)")

    from aeroshell.geometry import shapes

    concave = shapes.IADVehicle().build(max_edge=None if not args.quick else 2.0)
    res["database"] = d = full_database(mesh_mid, concave)
    print(f"full database, {d['faces']} faces, {d['rows']} rows (91 alpha x 8 Mach): modified "
          f"Newtonian {d['modified_newtonian_s']:.3f} s, tangent-wedge {d['tangent_wedge_s']:.3f} s"
          f"; IAD vehicle (concave), {d['concave_faces']} faces, occlusion rays: first "
          f"{d['concave_occlusion_first_s']:.2f} s, cached {d['concave_occlusion_cached_s']:.3f} s")

    res["start_up"] = u = start_up(args.demo)
    print(f"start-up (wall, best of 3): python -c pass {u['python_s']:.2f} s; aeroshell --help "
          f"{u['help_s']:.2f} s, aero --help {u['aero_help_s']:.2f} s; aeroshell aero "
          f"sphere_cone_10m {u['aero_sphere_cone_s']:.2f} s"
          + (f"; aeroshell demo {u['demo_s']:.1f} s" if "demo_s" in u else ""))
    print(f"load average at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
