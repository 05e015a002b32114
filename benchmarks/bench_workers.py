"""Two workers against one, with the workers' start-up reported apart from their work
(issue 20: "--workers 2 >= 1.8 x serial on size msl and on the 16-case GA study; Dask
LocalCluster efficiency >= 0.85 on 2 workers for that study").

    python benchmarks/bench_workers.py [--repeats 3] [--study-repeats 2] [--cases 16]
                                       [--population 16] [--generations 8] [--no-dask]

In one process, with the CPU named (:mod:`machine`):

* **start-up**: loky's pool of two workers started and warmed
  (:meth:`aeroshell.sizing.executors.JoblibExecutor.warm` with
  :func:`aeroshell.sizing.flight_sizing.warm_up`: imports, the flight kernels loaded from
  numba's cache), and the same for a two-worker Dask LocalCluster
  (:meth:`aeroshell.studies.executors.DaskExecutor.warm`); wall seconds;
* **size msl**: the built-in case's GA (24 x 15 designs, the generations evaluated in two
  chunks per worker) serial in this process and on the warm pool, in turn, ``--repeats``
  times; best and median wall, the speed-up and the efficiency (speed-up / 2); the optima
  must be the same; then the ceiling of any two-worker figure on this machine: the same
  serial GA in two fresh processes, ``4 x --repeats`` rounds of one alone and both at once
  in turn (on a host whose two cores slow each other, two at once each take longer:
  2 x alone / the slower of the pair is what two cores give this work at best), its median
  and range, and the pool's speed-up as a fraction of it;
* **the study**: ``--cases`` GA cases (the ``size`` evaluator, the blunt body from orbit with
  retropropulsion at entry masses 20, 30, ... t, each a GA of ``--population`` x
  ``--generations``), serial, on the warm loky pool and on the warm Dask cluster, each into a
  fresh folder; the payloads must be the same. Each run's start-up is apart: the workers'
  warm-up by the study runner (:func:`aeroshell.studies.run.warm_worker`: the study's shared
  vehicle built in each worker), and for the serial run (a fresh process of its own, as each
  worker is) the same warm-up in that process;
  ``--study-repeats`` runs of each in turn: the cases' best and median wall, speed-up and
  efficiency, then the whole first run's with all its start-up, the pool's or cluster's own
  start included (later runs find the pool warm:
  it is warmed once per study, :meth:`aeroshell.sizing.executors.JoblibExecutor.warm`);
  the host's two-core ceiling (as for ``size msl``) measured again after the study runs, and
  the study's speed-ups as fractions of it.

The two cores are the machine's only ones: anything else running on it lowers the two-worker
figures (the load average is printed).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import machine  # noqa: E402  (benchmarks/machine.py)


def _size_msl(workers: int):
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.sizing import optimise as op

    p = fs.load("msl")
    t = time.perf_counter()
    r = fs.size_case(p, op.GAOptions(progress=False, workers=workers, **p.ga))
    w = time.perf_counter() - t
    # the GA's seconds outside its evaluations (pymoo's generation step, the wrapper), which
    # two workers cannot share, and its whole wall
    outside = (r.optimum.wall_time - r.optimum.evaluation_time, r.optimum.wall_time)
    return w, float(r.ledger.payload), outside


def _chunk_bytes() -> str:
    """What each chunk of a generation carries to a worker: the objective as
    :class:`aeroshell.sizing.executors.Shared` pickles it (``msl``'s sizing problem), and the
    atmosphere's kernel grid, which it leaves out (the columns rebuild it on unpickling)."""
    import functools
    import pickle

    from aeroshell.sizing import executors as ex
    from aeroshell.sizing import flight_sizing as fs

    p = fs.load("msl")
    sent = pickle.dumps(ex.Shared(functools.partial(fs.evaluate_design, problem=p)))
    grid = sum(a.nbytes for a in p.flight.atmosphere.kernel_arrays)
    return (f"each chunk carries the objective as {len(sent) / 1e3:.0f} kB (msl's sizing "
            f"problem pickled), without its atmosphere's {grid / 1e3:.0f} kB kernel grid, "
            f"which the columns rebuild in the worker")


def _study(n: int, population: int, generations: int):
    from aeroshell.studies import study as st

    return st.Study(name="bench-workers", evaluate="size", seed=1,
                    fixed={"vehicle": "sphere_cone_10m", "decelerator": "srp",
                           "entry_velocity_kms": 4.0, "population": population,
                           "generations": generations},
                    factors={"entry_mass_t": [20 + 10 * i for i in range(n)]})


def _run_study(study, executor, folder: Path):
    """(wall s, start-up s, the cases' own seconds summed, payloads) of one run of ``study``
    into ``folder``. A serial run's start-up is the same warm-up built in this process first
    (the study's shared vehicles, :func:`aeroshell.studies.run.warm_worker`), so that serial
    and workers do the same work."""
    from aeroshell.studies import run as srun
    from aeroshell.studies.store import Store
    from aeroshell.studies.study import expand

    t = time.perf_counter()
    if executor.workers == 1:
        srun.warm_worker((study.evaluate, srun.shared_work(
            study.evaluate, [c.settings for c in expand(study)])))
        startup = time.perf_counter() - t
        srun.run(study, folder, executor, progress=False)
    else:
        startup = srun.run(study, folder, executor, progress=False).startup_seconds
    wall = time.perf_counter() - t
    with Store(folder, study.as_dict()) as store:
        rows = store.rows()
    busy = sum(float(r["seconds"]) for r in rows)  # the cases' own seconds, in the workers
    return wall, startup, busy, tuple(sorted((r["case_id"], (r["result"] or {}).get("payload"))
                                             for r in rows))


def _serial_child(a, folder: Path):
    """:func:`_run_study` serial in a fresh Python process (this file with ``--serial-study``)."""
    import json
    import subprocess

    out = subprocess.run([sys.executable, __file__, "--serial-study", str(folder),
                          "--cases", str(a.cases), "--population", str(a.population),
                          "--generations", str(a.generations)], capture_output=True,
                         text=True, check=True).stdout
    w, st, busy, payloads = json.loads(out.strip().splitlines()[-1])
    return w, st, busy, tuple(tuple(p) for p in payloads)


def _side_by_side(rounds: int) -> list[float]:
    """The machine's two-core ceiling for ``size msl``'s serial GA, per round: two fresh
    processes (this file with ``--serial-size``) warm themselves (imports, kernels, one GA),
    then each round runs one GA in the first alone and one in both at once; the round's
    ceiling is 2 x alone / the slower of the pair. Alone and pair alternate, so a change of
    the host's speed hits both alike."""
    import subprocess

    procs = [subprocess.Popen([sys.executable, __file__, "--serial-size", "1"],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
             for _ in range(2)]

    def run(ps):
        for p in ps:
            p.stdin.write("run\n")
            p.stdin.flush()
        return [float(p.stdout.readline()) for p in ps]

    try:
        for p in procs:  # every child warm
            assert p.stdout.readline().strip() == "ready", "a --serial-size child failed"
        out = []
        for _ in range(rounds):
            alone = run(procs[:1])[0]
            out.append(2 * alone / max(run(procs)))
        return out
    finally:
        for p in procs:
            p.stdin.close()
            p.wait(timeout=60)


def _ceiling(rounds: list[float]) -> str:
    """A ceiling's measure: its median and range over the rounds of :func:`_side_by_side`."""
    return (f"{len(rounds)} rounds: {statistics.median(rounds):.2f} x one core's throughput, "
            f"rounds {min(rounds):.2f}-{max(rounds):.2f}")


def _line(name, walls, base):
    b, m = min(walls), statistics.median(walls)
    return (f"{name:<24s} {b:8.2f} {m:8.2f} {base / b:9.2f} {base / b / 2:11.2f}"
            if name != "serial" else f"{name:<24s} {b:8.2f} {m:8.2f} {1:9.2f} {'-':>11s}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cases", type=int, default=16)
    ap.add_argument("--population", type=int, default=16)
    ap.add_argument("--generations", type=int, default=8)
    ap.add_argument("--study-repeats", type=int, default=2)
    ap.add_argument("--no-dask", action="store_true")
    ap.add_argument("--serial-study", metavar="FOLDER", help=argparse.SUPPRESS)
    ap.add_argument("--serial-size", type=int, metavar="REPEATS", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    import importlib.util

    if not a.no_dask and importlib.util.find_spec("distributed") is None:
        # before a minute of the other runs, not after them
        print("bench_workers: the Dask rows need dask.distributed (pip install "
              "'aeroshell[dask]', or the test extras); --no-dask leaves them out",
              file=sys.stderr)
        return 2
    from aeroshell.sizing import executors as ex

    if a.serial_size:  # a child of _side_by_side: warm, then one GA per "run" line
        _size_msl(1)
        print("ready", flush=True)
        for _line_in in sys.stdin:
            print(f"{_size_msl(1)[0]!r}", flush=True)
        return 0
    if a.serial_study:  # the child of _serial_child
        import json

        study = _study(a.cases, a.population, a.generations)
        print(json.dumps(_run_study(study, ex.SerialExecutor(), Path(a.serial_study))))
        return 0

    print(machine.describe())
    _size_msl(1)  # this process warm: imports, kernels
    pool = ex.JoblibExecutor(2)
    from aeroshell.sizing.flight_sizing import warm_up

    t_pool = pool.warm(warm_up)
    print(f"start-up, wall: loky pool of 2 started and warmed {t_pool:.2f} s")

    walls = {"serial": [], "loky pool, 2 workers": []}
    parts = []  # the serial GA's (seconds outside its evaluations, wall)
    same = True
    for _ in range(a.repeats):
        w1, p1, outside = _size_msl(1)
        w2, p2, _ = _size_msl(2)
        walls["serial"].append(w1)
        walls["loky pool, 2 workers"].append(w2)
        parts.append(outside)
        same &= p1 == p2
    print(f"\nsize msl (GA 24 x 15), {a.repeats} runs each in turn; same optimum on both: {same}")
    print(f"{'executor':<24s} {'best s':>8s} {'median':>8s} {'speed-up':>9s} {'efficiency':>11s}")
    base = min(walls["serial"])
    for name, ws in walls.items():
        print(_line(name, ws, base))
    out_s = statistics.median(o for o, _ in parts)
    frac = statistics.median(o / w for o, w in parts)
    print(f"the serial GA outside its evaluations (pymoo's generation step, the wrapper): "
          f"{out_s * 1e3:.0f} ms, {frac:.0%} of it (median of {len(parts)}): two workers with "
          f"free communication reach 1 / ({frac:.2f} + {1 - frac:.2f} / 2) = "
          f"{1 / (frac + (1 - frac) / 2):.2f} x at most")
    print(_chunk_bytes())
    # the ceiling: two serial GAs side by side in fresh processes against one alone (the same
    # work, no executor, no generation step shared): what two cores give here at best
    ceil = _side_by_side(4 * a.repeats)
    speedup = base / min(walls["loky pool, 2 workers"])
    print(f"two serial GAs side by side (fresh processes, alone and pair in turn, "
          f"{_ceiling(ceil)}): what two cores give this work, the ceiling of any two-worker "
          f"speed-up here; the pool's {speedup:.2f} x is "
          f"{speedup / statistics.median(ceil):.2f} of it")

    # the cluster started only now: its scheduler's thread in this process would otherwise
    # share the GIL with the serial GA and the loky pool's parent above
    dask = None
    if not a.no_dask:
        from aeroshell.studies.executors import DaskExecutor

        tmp_dask = tempfile.mkdtemp(prefix="bench-workers-dask-")
        dask = DaskExecutor(2, local_directory=tmp_dask)
        t_dask = dask.warm(warm_up)
        print(f"\nstart-up, wall: Dask LocalCluster of 2 started and warmed {t_dask:.2f} s")
    study = _study(a.cases, a.population, a.generations)
    # the serial runs in a fresh process of their own, as each worker is one (this process
    # holds the Dask scheduler and the results of the runs above)
    runs = {"serial": "child", "loky pool, 2 workers": pool}
    if dask is not None:
        runs["Dask LocalCluster, 2"] = dask
    res = {name: [] for name in runs}
    with tempfile.TemporaryDirectory(prefix="bench-workers-") as tmp:
        for r in range(a.study_repeats):  # the executors in turn, each into a fresh folder
            for k, (name, executor) in enumerate(runs.items()):
                folder = Path(tmp) / f"run{r}-{k}"
                res[name].append(_serial_child(a, folder) if executor == "child"
                                 else _run_study(study, executor, folder))
    payloads = {run[-1] for runs_ in res.values() for run in runs_}
    print(f"\nstudy: {a.cases} GA cases ({a.population} x {a.generations}, retropropulsion, "
          f"20-{20 + 10 * (a.cases - 1)} t), {a.study_repeats} runs each in turn, warm "
          f"workers; same payloads: {len(payloads) == 1}")
    print("the cases (start-up apart: the workers', or the serial process's, warmed with "
          "the study's shared vehicles); busy: the cases' own seconds summed, busy/wall: how "
          "full the workers were kept")
    print(f"{'executor':<24s} {'best s':>8s} {'median':>8s} {'speed-up':>9s} {'efficiency':>11s}"
          f" {'busy s':>8s} {'busy/wall':>10s}")
    base = min(w - st for w, st, _, _ in res["serial"])
    for name, runs_ in res.items():
        w, st, busy, _ = min(runs_, key=lambda x: x[0] - x[1])
        print(_line(name, [x[0] - x[1] for x in runs_], base) + f" {busy:8.2f} "
              f"{busy / (w - st) / (1 if name == 'serial' else 2):10.2f}")
    # the host's ceiling again, now: it moves with the host's state over a run of minutes
    ceil2 = _side_by_side(4 * a.repeats)
    ups = {name.split(",")[0]: base / min(x[0] - x[1] for x in runs_)
           for name, runs_ in res.items() if name != "serial"}
    print(f"the host's two-core ceiling measured again after the study ({_ceiling(ceil2)}); "
          + ", ".join(f"{n} {u:.2f} x is {u / statistics.median(ceil2):.2f} of it"
                      for n, u in ups.items()))
    print("the whole first run, start-up included (the serial process's imports and vehicle; "
          "the pool's or cluster's start above and the study's warm-up): later runs find the "
          "workers warm")
    print(f"{'executor':<24s} {'wall s':>8s} {'start-up':>8s} {'speed-up':>9s} "
          f"{'efficiency':>11s}")
    base = res["serial"][0][0]
    started = {"serial": 0.0, "loky pool, 2 workers": t_pool,
               "Dask LocalCluster, 2": t_dask if dask is not None else 0.0}
    for name, runs_ in res.items():
        w, st, _, _ = runs_[0]
        w, st = w + started[name], st + started[name]
        eff = "-" if name == "serial" else f"{base / w / 2:.2f}"
        print(f"{name:<24s} {w:8.2f} {st:8.2f} {base / w:9.2f} {eff:>11s}")
    if dask is not None:
        dask.close()
    ex.shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
