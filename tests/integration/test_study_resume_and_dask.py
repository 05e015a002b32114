"""Studies: a killed study resumes without recomputing finished cases; a real
dask.distributed LocalCluster gives the serial executor's results; joblib too."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from aeroshell.sizing import executors
from aeroshell.studies import executors as dask_executor
from aeroshell.studies import run as srun
from aeroshell.studies import study as st
from aeroshell.studies.store import Store

ROOT = Path(__file__).resolve().parents[2]

#: An evaluator module for the tests: it logs every execution (to count recomputations) and
#: draws from the case's own random stream (so executors can be compared).
_MODULE = textwrap.dedent('''
    import os, time
    import numpy as np

    def slow_case(case):
        with open(os.environ["STUDY_LOG"], "a") as fh:
            fh.write(case.case_id + "\\n")
        time.sleep(float(case.settings.get("sleep", 0.0)))
        rng = np.random.default_rng(case.seed)
        x = rng.normal(case.settings["k"], 1.0, 1000)
        return {"mean": float(x.mean()), "p95": float(np.percentile(x, 95))}
''')


@pytest.fixture
def evaluator_module(tmp_path, monkeypatch):
    mod = tmp_path / "mods"
    mod.mkdir()
    (mod / "study_eval_mod.py").write_text(_MODULE)
    monkeypatch.syspath_prepend(str(mod))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(mod), str(ROOT),
                                                       os.environ.get("PYTHONPATH", "")]))
    monkeypatch.setenv("STUDY_LOG", str(tmp_path / "log.txt"))
    # joblib's loky pool outlives a test: workers started by an earlier test would not see
    # this module's folder on their path, so start the next pool afresh
    from joblib.externals.loky import get_reusable_executor

    get_reusable_executor().shutdown(wait=True)
    return tmp_path / "log.txt"


def _study_file(tmp_path, n, sleep):
    f = tmp_path / "s.toml"
    f.write_text(f'name = "resume"\nevaluate = "study_eval_mod:slow_case"\nseed = 11\n'
                 f'[fixed]\nsleep = {sleep}\n[factors]\nk = {list(range(n))}\n')
    return f


def test_a_killed_study_resumes_without_recomputing(tmp_path, evaluator_module):
    n = 12
    f = _study_file(tmp_path, n, 0.25)
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "aeroshell.cli", "study", str(f), "-o", str(out),
           "--executor", "serial", "--allow-custom-evaluator", "--json"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    store_file = out / "results.sqlite"
    deadline = time.monotonic() + 120
    done = 0
    while time.monotonic() < deadline:  # wait until a few cases are stored, then kill -9
        if store_file.exists():
            try:
                db = sqlite3.connect(store_file, timeout=5)
                done = db.execute("SELECT count(*) FROM results").fetchone()[0]
                db.close()
            except sqlite3.OperationalError:
                done = 0
        if done >= 4:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert 4 <= done < n, f"the study was not killed midway ({done} of {n} stored)"
    with Store(out, st.load(str(f)).as_dict()) as store:
        finished_first = store.recorded()
    assert len(finished_first) >= 4

    rerun = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    runs = evaluator_module.read_text().split()
    with Store(out, st.load(str(f)).as_dict()) as store:
        rows = store.rows()
    ids = [r["case_id"] for r in rows]
    assert sorted(ids) == sorted(f"k={k}" for k in range(n))  # nothing lost or duplicated
    assert all(r["status"] == "ok" for r in rows)
    for cid in finished_first:  # no finished case was recomputed
        assert runs.count(cid) == 1, cid
    # only the case that was running at the kill may have run twice
    assert len(runs) <= n + 1


def _results_by_executor(s, tmp_path, names, n_cases):
    """Run study ``s`` on each executor (2 workers) into its own folder: every case computed,
    none failed; ``{executor: {case_id: result}}``."""
    out = {}
    for name in names:
        ex = executors.get(name, 2)
        try:
            summary = srun.run(s, tmp_path / name, ex, progress=False)
        finally:
            ex.close()
        assert (summary.computed, summary.failed) == (n_cases, 0), name
        with Store(tmp_path / name, s.as_dict()) as store:
            out[name] = {r["case_id"]: r["result"] for r in store.rows()}
    return out


def test_dask_local_cluster_and_joblib_match_serial(tmp_path, evaluator_module):
    s = st.load(str(_study_file(tmp_path, 6, 0.0)))
    # (the fixture starts joblib's pool afresh: see evaluator_module)
    results = _results_by_executor(s, tmp_path, ("serial", "joblib", "dask"), 6)
    assert results["dask"] == results["serial"]
    assert results["joblib"] == results["serial"]
    # and the draws are the case's own: the mean of N(k, 1) over 1000 samples is near k
    for cid, r in results["serial"].items():
        assert abs(r["mean"] - int(cid.split("=")[1])) < 0.15


def test_a_study_runs_on_the_ecosystems_executors(tmp_path, evaluator_module, request):
    """A ProcessPoolExecutor, loky's reusable executor and a Dask client's executor
    (``distributed.Client.get_executor()``) run a study like the named executors do."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from distributed import Client, LocalCluster
    from joblib.externals.loky import get_reusable_executor

    s = st.load(str(_study_file(tmp_path, 4, 0.0)))
    want = _results_by_executor(s, tmp_path, ("serial",), 4)["serial"]
    # a plain LocalCluster's nannies write their pre-spawn environment (Dask's
    # MALLOC_TRIM_THRESHOLD_, OMP_NUM_THREADS, ...) into this process's for good: given back
    # after, as aeroshell's own executor does, so that later tests' workers do not inherit it
    saved = dict(os.environ)
    request.addfinalizer(lambda: (os.environ.clear(), os.environ.update(saved)))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        pools = {"process-pool": ProcessPoolExecutor(
                     2, mp_context=multiprocessing.get_context("spawn")),
                 "loky": get_reusable_executor(max_workers=2),
                 "dask-client": client.get_executor()}
        for name, pool in pools.items():
            summary = srun.run(s, tmp_path / name, pool, progress=False)
            assert (summary.computed, summary.failed) == (4, 0), name
            with Store(tmp_path / name, s.as_dict()) as store:
                assert {r["case_id"]: r["result"] for r in store.rows()} == want, name
        pools["process-pool"].shutdown()
        # loky's reusable executor is a process-wide singleton that joblib reuses when its
        # arguments match: left running without joblib's temporary-folder manager, it breaks
        # the next joblib pool of this process (the caller's pool, the caller shuts it down)
        pools["loky"].shutdown(wait=True)


def test_dask_workers_run_numba_single_threaded():
    """The LocalCluster's workers get NUMBA_NUM_THREADS = 1 (Dask does not set it itself)."""
    with dask_executor.DaskExecutor(workers=1) as ex:
        out = list(ex.map(_numba_threads, [0]))
    assert out == [(0, "1")]


def _numba_threads(_):
    return os.environ.get("NUMBA_NUM_THREADS")


def test_dask_workers_reuse_freed_memory_and_run_no_profiler():
    """A LocalCluster's worker keeps glibc's adaptive allocation thresholds: a freed 640 kB
    array (a crew-limit table's size) is reused, not mapped and faulted in afresh each time
    (Dask's default MALLOC_TRIM_THRESHOLD_ fixes the mmap threshold at 128 kB: ~157 page
    faults per array); and its stack profiler is off."""
    with dask_executor.DaskExecutor(workers=1) as ex:
        ((_, (faults, trim, profile)),) = list(ex.map(_faults_per_array, [0]))
    assert trim is None and profile is False
    assert faults < 20, f"{faults:.0f} page faults per 640 kB array"


def _faults_per_array(_):
    import resource

    import dask
    import numpy as np

    a = np.ones((200, 400))  # the first one freed raises glibc's mmap threshold past it
    del a
    f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(50):
        a = np.empty((200, 400))
        a.fill(1.0)
        del a
    faults = (resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0) / 50
    return (faults, os.environ.get("MALLOC_TRIM_THRESHOLD_"),
            dask.config.get("distributed.worker.profile.enabled"))


def test_bad_scheduler_address_is_one_line(tmp_path):
    with pytest.raises(ValueError, match="tcp://HOST:8786"):
        executors.get("dask", scheduler="localhost")
    with pytest.raises(ValueError, match="executor must be one of"):
        executors.get("threads")


@pytest.mark.slow
def test_the_size_evaluator_on_a_dask_cluster_matches_serial(tmp_path):
    """A tiny optimised sizing case (retropropulsion: no panel solution) gives the same
    payload, design and margins on a 2-worker LocalCluster as in this process."""
    s = st.Study(name="tiny-size", evaluate="size", seed=3,
                 fixed={"vehicle": "sphere_cone_10m", "decelerator": "srp",
                        "entry_velocity_kms": 4.0, "population": 4, "generations": 1},
                 factors={"entry_mass_t": [20, 40]})
    out = _results_by_executor(s, tmp_path, ("serial", "dask"), 2)
    for cid, r in out["serial"].items():
        d = out["dask"][cid]
        keys = [k for k in r if k not in ("ga_seconds", "seconds_per_evaluation")]
        assert {k: d[k] for k in keys} == {k: r[k] for k in keys}, cid
        # every kilogram is accounted for, whatever the executor
        rows = sum(r[f"mass_{k}"] for k in ("heatshield", "backshell", "propulsion",
                                             "descent_propellant", "payload", "other"))
        assert rows == pytest.approx(float(cid.split("=")[1]) * 1e3, rel=1e-9)


def test_a_local_cluster_leaves_this_process_environment_alone(monkeypatch):
    """The nannies run here and would leave NUMBA_NUM_THREADS=1 (and OMP_NUM_THREADS=1) in
    this process's environment: numba here would then refuse its own thread count."""
    monkeypatch.delenv("NUMBA_NUM_THREADS", raising=False)
    before = dict(os.environ)
    with dask_executor.DaskExecutor(workers=1) as ex:
        assert list(ex.map(_numba_threads, [0])) == [(0, "1")]  # the worker has it
        assert "NUMBA_NUM_THREADS" not in os.environ            # this process does not
    assert dict(os.environ) == before
