"""A study sent to a running dask.distributed scheduler (``aeroshell study --scheduler``) gives
the serial executor's results.

``.ci/run`` starts a scheduler and two single-threaded workers on loopback and names it in
``AEROSHELL_TEST_SCHEDULER``; without it this test starts its own (scheduler and workers as
separate processes, as a user's cluster would be), so it never skips.
"""

from __future__ import annotations

import contextlib
import json
import os
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from aeroshell.studies import run as srun
from aeroshell.studies import study as st
from aeroshell.studies.store import Store
from cli_helpers import packaging_study

STUDY = packaging_study("scheduler-check", (1.0, 0.8, 0.6), max_edge=1.0)


def _dask_cli() -> list[str]:
    exe = shutil.which("dask", path=os.path.dirname(sys.executable)) or shutil.which("dask")
    if exe is None:
        pytest.fail("the `dask` command of dask.distributed is not installed (test extra)")
    return [exe]


@contextlib.contextmanager
def _cluster(tmp: Path, env: dict, workers: int = 2):
    """A scheduler and ``workers`` single-threaded workers on loopback, separate processes
    started with ``env`` (as a user's shell would start them); yields the address."""
    file = tmp / "scheduler.json"
    env = {**env, "NUMBA_NUM_THREADS": "1"}
    procs = [subprocess.Popen([*_dask_cli(), "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--no-dashboard", "--scheduler-file", str(file)],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        while not file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert file.exists(), "the dask scheduler did not start"
        address = json.loads(file.read_text())["address"]
        for _ in range(workers):
            procs.append(subprocess.Popen(
                [*_dask_cli(), "worker", address, "--nthreads", "1", "--no-dashboard"],
                env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        yield address
    finally:
        # the workers first, while their scheduler still answers their goodbye (stopped
        # together, each worker retried the closing scheduler for ~8 s), then the scheduler
        for group in (procs[1:], procs[:1]):
            for p in group:
                p.terminate()
            for p in group:
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    address = os.environ.get("AEROSHELL_TEST_SCHEDULER")
    if address:
        yield address
        return
    with _cluster(tmp_path_factory.mktemp("dask"), dict(os.environ)) as address:
        yield address


@pytest.mark.slow
def test_a_study_on_a_running_scheduler_matches_serial(tmp_path, scheduler):
    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    out = tmp_path / "dask"
    r = subprocess.run([sys.executable, "-m", "aeroshell.cli", "study", str(f), "-o", str(out),
                        "--scheduler", scheduler, "--json"], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout.strip().splitlines()[-1])
    assert (summary["computed"], summary["failed"]) == (3, 0)
    s = st.load(str(f))
    srun.run(s, tmp_path / "serial", progress=False)
    rows = {}
    for name in ("dask", "serial"):
        with Store(tmp_path / name, s.as_dict()) as store:
            rows[name] = {x["case_id"]: x["result"] for x in store.rows()}
    assert rows["dask"] == rows["serial"]
    # photographic scaling: packaging density grows as 1/s^3 at a fixed mass
    d = {k: v["packaging_density"] for k, v in rows["serial"].items()}
    assert d["scale=0.6"] / d["scale=1.0"] == pytest.approx(1 / 0.6**3, rel=1e-6)


def test_an_unreachable_scheduler_is_one_line(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    r = subprocess.run([sys.executable, "-m", "aeroshell.cli", "study", str(f), "-o",
                        str(tmp_path / "x"), "--scheduler", "tcp://127.0.0.1:9"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "127.0.0.1:9" in r.stderr, r.stderr
    assert not Path(tmp_path / "x" / "results.sqlite").exists()


@pytest.mark.slow
@pytest.mark.parametrize("worker_env", ["host", "exports"])
def test_workers_of_another_arithmetic_are_named_in_one_warning(tmp_path, worker_env):
    """Workers started with the host's arithmetic (``AEROSHELL_ARITHMETIC=host``: the pin
    does not apply there) get one warning line naming the way out; workers started from a
    shell that ran ``eval "$(python -m aeroshell.checks.exports)"`` (the variables this
    process has) get none. The results are written either way."""
    from aeroshell.checks import arithmetic

    env = {k: v for k, v in os.environ.items() if k not in arithmetic.VARIABLES}
    if worker_env == "host":
        env["AEROSHELL_ARITHMETIC"] = "host"
    else:
        env.update(shlex.split(line)[1].split("=", 1)
                   for line in arithmetic.shell_exports().splitlines())
    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    with _cluster(tmp_path, env, workers=1) as address:
        r = subprocess.run([sys.executable, "-m", "aeroshell.cli", "study", str(f), "-o",
                            str(tmp_path / "out"), "--scheduler", address], capture_output=True,
                           text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    warned = [x for x in r.stderr.splitlines() if "another arithmetic" in x]
    if worker_env == "host" and arithmetic.describe()["portable"]:
        assert len(warned) == 1, r.stderr
        assert warned[0].startswith(f"aeroshell: warning: 1 of the 1 Dask workers at {address}")
        assert 'python -m aeroshell.checks.exports' in warned[0]
    else:
        assert warned == [], r.stderr
    assert (tmp_path / "out" / "results.sqlite").is_file()
