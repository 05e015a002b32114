"""A study's workers build the vehicles its cases share while they start, not in their first
case: the study runner's warm-up (``aeroshell.studies.run.warm_worker``) and the joblib pool's
warm-up keys."""

from __future__ import annotations

import os
import time

from aeroshell.sizing import executors as ex
from aeroshell.studies import run, sizing_cases
from aeroshell.studies.study import expand, load


def _caches(_=None):
    """In a worker: its pid and what its vehicle caches hold and have been asked (after
    0.1 s: eight of these reach both workers)."""
    time.sleep(0.1)
    return (os.getpid(), sizing_cases._base.cache_info(),
            sizing_cases._iad_table.cache_info(), sizing_cases._iad_properties.cache_info())


def test_paper_trades_share_eight_vehicles_and_scaled_cases_none():
    """The paper's 81 trade cases fly two shapes with four decelerators each, ten cases a
    vehicle (and the one T/W 6 case): eight shared vehicles. The ellipsled-scaling study's
    three scales are each one case's vehicle: nothing to build in every worker."""
    trades = [c.settings for c in expand(load("paper-trades"))]
    shared = sizing_cases.shared_vehicles(trades)
    assert len(trades) == 81
    assert {(v["vehicle"], v["decelerator"]) for v in shared} == {
        (s, d) for s in sizing_cases.VEHICLES for d in ("iad20", "iad30", "iad50", "srp")}
    assert len(shared) == 8 and all(set(v) == {"vehicle", "decelerator"} for v in shared)
    scaling = [c.settings for c in expand(load("ellipsled-scaling"))]
    assert len(scaling) == 3 and sizing_cases.shared_vehicles(scaling) == []
    # a vehicle that does not build is skipped (its cases record the error themselves)
    assert len(sizing_cases.prepare([{"vehicle": "no_such_body"}, *shared[:1]])) == 1


def test_workers_hold_the_study_vehicles_before_the_first_case(tmp_path):
    """After the runner's warm-up every worker has read the shared vehicle's case and solved
    its IAD's table once (one miss each: built by the warm-up, no case run yet; a worker that
    took two of the warm-up's tasks found them built for the second); a second warm-up with
    the same key runs nothing; the cases then find them (hits) and give
    the serial run's payloads."""
    ex.shutdown()  # a pool of its own: workers warmed by an earlier test would hold caches
    study = load("paper-trades", quick=True)
    cases = expand(study)
    shared = run.shared_work(study.evaluate, [c.settings for c in cases])
    assert shared == [{"vehicle": "sphere_cone_10m", "decelerator": "iad30"}]
    pool = ex.JoblibExecutor(2)
    key = (study.evaluate, repr(shared))
    pool.warm(run.warm_worker, (study.evaluate, shared), key=key)
    before = {r[0]: r[1:] for r in ex.ordered(pool, _caches, range(8))}
    assert len(before) == 2  # both workers answered
    for base, table, props in before.values():
        assert base.misses == table.misses == props.misses == 1
    pool.warm(run.warm_worker, (study.evaluate, shared), key=key)
    again = {r[0]: r[1:] for r in ex.ordered(pool, _caches, range(8))}
    assert again == before  # the same key: not run again
    summary = run.run(study, tmp_path / "w", pool, progress=False)
    assert summary.computed == len(cases) and summary.failed == 0
    after = {r[0]: r[1:] for r in ex.ordered(pool, _caches, range(8))}
    for pid, (base, table, _) in after.items():
        if pid in before:  # a worker the runner's own warm-up (another key) left as it was
            assert base.misses == 1 and table.misses == 1
    assert sum(b.hits for b, _, _ in after.values()) >= len(cases)
    serial = run.run(study, tmp_path / "s", ex.SerialExecutor(), progress=False)
    assert serial.computed == len(cases)
    from aeroshell.studies.store import Store

    def payloads(folder):
        with Store(folder, study.as_dict()) as store:
            return sorted((r["case_id"], r["result"]["payload"]) for r in store.rows())

    assert payloads(tmp_path / "w") == payloads(tmp_path / "s")
    ex.shutdown()
