"""Run a study: the cases not yet in its store, through an executor, appended as each finishes.

A case that raises is recorded with its error (``status = "failed"``) and the study goes on
(OpenMDAO's rule); a killed or interrupted study loses only the cases that were running, and a
rerun on the same folder computes only what is missing.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from aeroshell.studies import evaluators
from aeroshell.studies import executors as _dask_registered  # noqa: F401 - registers "dask"
from aeroshell.studies.store import Store
from aeroshell.studies.study import Case, Study, check_limits, expand


@dataclass(frozen=True)
class RunSummary:
    """What one call of :func:`run` did: case counts and the store's path."""

    n_cases: int
    skipped: int
    computed: int
    failed: int
    store: Path
    startup_seconds: float = 0.0  # starting and warming the workers, before the first case

    def as_dict(self) -> dict:
        return {"n_cases": self.n_cases, "skipped": self.skipped, "computed": self.computed,
                "failed": self.failed, "store": str(self.store),
                "startup_seconds": self.startup_seconds}


def shared_work(name: str, settings: list[dict]) -> list:
    """What the cases of evaluator ``name`` with these ``settings`` share, for
    :func:`warm_worker` to build in each worker (:data:`aeroshell.studies.evaluators.PREPARE`;
    nothing for an evaluator of your own)."""
    prep = evaluators.PREPARE.get(name)
    return [] if prep is None else prep[0](settings)


def warm_worker(job: tuple[str, list]) -> int:
    """In a worker, before a study's first case: the flying modules imported and their kernels
    loaded (:func:`aeroshell.sizing.flight_sizing.warm_up`), then the study's shared work
    (:func:`shared_work`) built into the worker's caches, so that no case pays for it.
    Returns the worker's pid."""
    from aeroshell.sizing.flight_sizing import warm_up

    name, shared = job
    pid = warm_up()
    if shared:
        evaluators.PREPARE[name][1](shared)
    return pid


def evaluate_case(job: tuple[str, Case]) -> dict:
    """Evaluate one case in a worker; never raises (the error becomes the outcome).

    numba is held to one thread in the worker: the executor's processes are the parallelism.
    """
    name, case = job
    t0 = time.perf_counter()
    try:
        _single_threaded()
        result = evaluators.resolve(name)(case)
        if not isinstance(result, dict):
            raise TypeError(f"evaluator returned {type(result).__name__}, not a dict")
        return {"status": "ok", "result": result, "error": None,
                "seconds": time.perf_counter() - t0}
    except Exception as exc:  # recorded, never stops the study
        last = traceback.extract_tb(exc.__traceback__)[-1:] if exc.__traceback__ else []
        where = f" (at {last[0].filename.rsplit('/', 1)[-1]}:{last[0].lineno})" if last else ""
        return {"status": "failed", "result": None,
                "error": f"{type(exc).__name__}: {exc}{where}",
                "seconds": time.perf_counter() - t0}


def _single_threaded() -> None:
    import sys

    if "numba" in sys.modules:
        import numba

        numba.set_num_threads(1)


def run(study: Study, folder, executor=None, retry_failed: bool = False,
        progress: bool = True, restart: bool = False, only=None) -> RunSummary:
    """Run the missing cases of ``study`` into ``folder`` (created if needed).

    Parameters
    ----------
    study
        The study (:func:`aeroshell.studies.study.load`).
    folder
        Its folder; ``folder/results.sqlite`` is the store (resumed when present).
    executor
        A :mod:`aeroshell.sizing.executors` executor (``map(fn, items, catch) -> (index,
        result)`` as they finish: ``aeroshell.sizing.executors.get("joblib", 2)``, or
        ``"dask"`` once :mod:`aeroshell.studies.executors` is imported), or any
        :class:`concurrent.futures.Executor` (a ``ProcessPoolExecutor``, loky's reusable
        executor, ``distributed.Client.get_executor()``:
        :func:`aeroshell.sizing.executors.adapt`); default serial. Not closed here.
    retry_failed
        Re-run the cases recorded as failed.
    progress
        A tqdm bar with an ETA on stderr.
    restart
        Discard the folder's results and start again (after ``study`` validated).
    only
        Case ids to run (a subset of the study, e.g. the CI reproduction cases); default all.
        An id the study does not have raises ``ValueError``. The other cases stay missing, so
        a later full run on the same folder computes only them.

    Everything is checked before the first case runs, in this order: the work limits
    (:func:`aeroshell.studies.study.check_limits`, before the cases are expanded), colliding case
    ids (:func:`aeroshell.studies.study.expand`), the evaluator (a custom one is imported only now),
    the store (lock, definition digest, the recorded cases' settings).
    """
    from aeroshell.sizing import executors as sx

    check_limits(study)
    cases = expand(study)
    if only is not None:
        only = set(only)
        unknown = sorted(only - {c.case_id for c in cases})
        if unknown:
            raise ValueError(f"study {study.name!r} has no case {unknown[0]!r}")
        cases = [c for c in cases if c.case_id in only]
    evaluators.resolve(study.evaluate)  # an unknown evaluator fails before any file
    executor = sx.SerialExecutor() if executor is None else sx.adapt(executor)
    with Store(folder, study.as_dict(), restart=restart) as store:
        store.check_cases(cases)
        keep = store.recorded("ok") if retry_failed else store.recorded()
        failed_before = store.recorded("failed") if retry_failed else set()
        pending = [c for c in cases if c.case_id not in keep]
        bar = None
        if progress and pending:
            from tqdm import tqdm

            bar = tqdm(total=len(pending), desc=study.name, unit="case", leave=False)
        computed = failed = 0
        startup = 0.0
        try:
            if pending and executor.workers > 1 and hasattr(executor, "warm"):
                # the workers' start-up, apart from the cases: imports, kernels, and what the
                # cases share (the vehicles of a size study), built once in each worker
                shared = shared_work(study.evaluate, [c.settings for c in pending])
                startup = executor.warm(warm_worker, (study.evaluate, shared),
                                        key=(study.evaluate, repr(shared)))
            jobs = [(study.evaluate, c) for c in pending]
            for i, out in executor.map(evaluate_case, jobs, catch=True):
                case = pending[i]
                if isinstance(out, sx.Failed):  # the worker itself failed (lost, unpicklable)
                    out = {"status": "failed", "result": None, "error": out.error,
                           "seconds": 0.0}
                store.add(case, out["status"], out["result"], out["error"], out["seconds"],
                          replace=case.case_id in failed_before)
                computed += 1
                failed += out["status"] == "failed"
                if bar is not None:
                    bar.update(1)
        finally:
            if bar is not None:
                bar.close()
        return RunSummary(len(cases), len(cases) - len(pending), computed, failed, store.path,
                          startup)
