"""Speed of the numba panel solver (issue 3). Run: ``python benchmarks/bench_panel.py``.

Prints, for this machine:

1. compile time (empty numba cache) and cache-load time (warm cache), each in a fresh process;
2. numba kernel vs a plain numpy vectorised implementation of the same model
   (modified Newtonian with back-face shadowing), same process, same mesh, same directions;
3. face-conditions per second at ~10^6 faces x 91 angles;
4. peak memory (max RSS growth, in a fresh process per implementation);
5. a full database (``build_table``) of a ~10^5-face vehicle over alpha -30...60 deg (1 deg)
   x 8 Mach numbers, after compilation; also with the tangent-wedge model and, for the concave
   30 m IAD vehicle, with occlusion ray casting (first run, and with the directions cached).

Options: ``--quick`` (smaller meshes, for a smoke run), ``--json PATH`` (write the figures).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def _best(fn, repeat=3):
    best = float("inf")
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def _vehicle(target_faces: int):
    from geometry import shapes

    # faces scale like 1/max_edge^2 on the 10 m sphere-cone (18 880 faces at 0.2 m)
    me = 0.2 * (18880.0 / target_faces) ** 0.5
    return shapes.pathfinder_like(10.0).build(max_edge=me)


def _arrays(mesh):
    from aero import panel

    p = panel._prepared(mesh)
    return p.nt, p.g


def _dirs(n=91):
    from aero import flow

    a = np.radians(np.linspace(-30.0, 60.0, n))
    return np.ascontiguousarray(flow.freestream_directions(a, np.zeros_like(a)))


# ----------------------------------------------------------------------------- subprocesses
_COMPILE_SNIPPET = r"""
import time, numpy as np
t0 = time.perf_counter()
from aero import kernels
t1 = time.perf_counter()
n = np.ones((3, 10)) / 3 ** 0.5
g = np.ones((6, 10))
d = np.array([[1.0, 0, 0]])
p = np.zeros(2, dtype=np.int64); i = np.zeros(0, dtype=np.int64); f = np.zeros(0)
kernels.newtonian_sums(n, g, d, p, i, f)
t2 = time.perf_counter()
tab = np.zeros((1, 5))
kernels.table_sums(n, g, d, np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64), tab,
                   np.zeros(1), p, i, f)
kernels.face_cp_table(n, d[0], tab, 0)
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2)
"""

_MEMORY_SNIPPET = r"""
import numpy as np
from aero import kernels, numpy_ref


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
            "cache_load_newtonian_s": warm[1], "cache_load_table_s": warm[2]}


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
def kernel_vs_numpy(mesh, n_dirs=91) -> dict:
    from aero import kernels, numpy_ref

    nt, g = _arrays(mesh)
    dirs = _dirs(n_dirs)
    occ = (np.zeros(n_dirs + 1, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0))
    kernels.newtonian_sums(nt[:, :10].copy(), g[:, :10].copy(), dirs[:1], occ[0][:2], occ[1],
                           occ[2])
    t_nb, (imp, sh) = _best(lambda: kernels.newtonian_sums(nt, g, dirs, *occ))
    t_np, (imp2, sh2) = _best(lambda: numpy_ref.newtonian_sums(nt, g, dirs, *occ), 2)
    err = float(np.max(np.abs(imp - imp2)) / np.max(np.abs(imp2)))
    fc = nt.shape[1] * n_dirs
    return {"faces": int(nt.shape[1]), "conditions": n_dirs, "numba_s": t_nb, "numpy_s": t_np,
            "ratio": t_np / t_nb, "numba_face_conditions_per_s": fc / t_nb,
            "numpy_face_conditions_per_s": fc / t_np, "max_rel_difference": err}


def full_database(mesh, concave=None) -> dict:
    from aero import table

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


def machine() -> dict:
    import numba

    cpu = platform.processor() or ""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__, "numba": numba.__version__,
            "max_rss_MiB_now": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    big, mid = (100_000, 20_000) if args.quick else (1_000_000, 100_000)

    res = {"machine": machine()}
    print(f"machine: {res['machine']['cpu']} ({res['machine']['cores']} cores), numpy "
          f"{res['machine']['numpy']}, numba {res['machine']['numba']}")
    res["compile"] = c = compile_times()
    print(f"compile (empty cache): newtonian {c['compile_newtonian_s']:.2f} s, table "
          f"{c['compile_table_s']:.2f} s; cache load: {c['cache_load_newtonian_s']:.3f} s + "
          f"{c['cache_load_table_s']:.3f} s; import {c['import_s']:.2f} s")

    t0 = time.perf_counter()
    mesh_big = _vehicle(big)
    print(f"mesh: {len(mesh_big.faces)} faces built in {time.perf_counter() - t0:.1f} s")
    res["kernel"] = k = kernel_vs_numpy(mesh_big)
    print(f"modified Newtonian, {k['faces']} faces x {k['conditions']} angles: numba "
          f"{k['numba_s'] * 1e3:.1f} ms, numpy {k['numpy_s'] * 1e3:.1f} ms -> "
          f"{k['ratio']:.1f}x; {k['numba_face_conditions_per_s']:.3g} face-conditions/s "
          f"(numpy {k['numpy_face_conditions_per_s']:.3g}); "
          f"max rel diff {k['max_rel_difference']:.1e}")
    res["memory"] = m = memory(mesh_big)
    print(f"peak memory: face arrays {m['face_arrays_MiB']:.0f} MiB (process RSS "
          f"{m['baseline_rss_MiB']:.0f} MiB); extra while solving 91 angles: numba "
          f"{m['numba_peak_extra_MiB']:.1f} MiB, numpy {m['numpy_peak_extra_MiB']:.1f} MiB")

    from geometry import shapes

    mesh_mid = _vehicle(mid)
    res["kernel_mid"] = k = kernel_vs_numpy(mesh_mid)
    print(f"modified Newtonian, {k['faces']} faces x {k['conditions']} angles: numba "
          f"{k['numba_s'] * 1e3:.2f} ms, numpy {k['numpy_s'] * 1e3:.2f} ms -> {k['ratio']:.1f}x")
    concave = shapes.IADVehicle().build(max_edge=None if not args.quick else 2.0)
    res["database"] = d = full_database(mesh_mid, concave)
    print(f"full database, {d['faces']} faces, {d['rows']} rows (91 alpha x 8 Mach): modified "
          f"Newtonian {d['modified_newtonian_s']:.3f} s, tangent-wedge {d['tangent_wedge_s']:.3f} s"
          f" (convex body: occlusion == back-face, no rays)")
    print(f"  IAD vehicle (concave), {d['concave_faces']} faces, occlusion ray casting: first "
          f"{d['concave_occlusion_first_s']:.2f} s, cached directions "
          f"{d['concave_occlusion_cached_s']:.3f} s")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
