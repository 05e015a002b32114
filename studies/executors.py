"""The dask.distributed executor, registered into :mod:`aeroshell.sizing.executors` under
``"dask"``.

:mod:`aeroshell.sizing.executors` is the one executor interface of the project (serial, joblib, and
the registry): every executor has ``map(fn, items, catch=False)`` yielding ``(index, result)`` as
the items *finish*, a ``workers`` count and ``close()``. This module adds only what the floor
below may not import: a dask.distributed cluster, either

- a running scheduler (``scheduler="tcp://HOST:8786"``, ``aeroshell study --scheduler``), or
- a :class:`distributed.LocalCluster` of ``workers`` single-threaded worker processes
  (``threads_per_worker=1, processes=True``, no dashboard) started on the first ``map`` and
  stopped by ``close()``, so that a GA's generations or a study's batches reuse warm workers.

Dask does not limit numba's threads, so a LocalCluster starts its workers with
``distributed.nanny.pre-spawn-environ.NUMBA_NUM_THREADS = 1``; on a cluster of your own set
that option (or ``NUMBA_NUM_THREADS=1``) in the workers' configuration. Two more of Dask's
defaults cost a study's cases time, and a LocalCluster turns them off (:data:`LOCAL_CONFIG`;
on a cluster of your own, the same options):

- ``MALLOC_TRIM_THRESHOLD_=65536`` in the workers' environment (memory handed back to the
  system at once) also fixes glibc's threshold for allocating by ``mmap`` at 128 kB, so every
  larger temporary array of a flight (the crew limit's levels x segments, the history columns)
  is mapped and faulted in afresh: the crew limit's kernel took 4 x as long in a Dask worker
  as in a loky one, and a size case ~40 % longer. Unset, glibc keeps its own adaptive
  thresholds, as in any other process (one set in this process's environment is kept: the
  workers inherit it).
- the workers' statistical profiler (``distributed.worker.profile``, a stack sample every
  10 ms, for a dashboard the local cluster does not start). Each item also runs
through :func:`aeroshell.sizing.executors._single_threaded`, which pins numba to one thread in the
worker. Importing this module starts nothing and does not import dask.

Use: ``aeroshell.sizing.executors.get("dask", workers=2)`` or ``get("dask", scheduler="tcp://...")``
once ``aeroshell.studies.executors`` is imported (``aeroshell.studies.run`` imports it).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from aeroshell.checks import validate
from aeroshell.sizing import executors as _sx

#: The Dask configuration every LocalCluster is started with (the module doc says why).
LOCAL_CONFIG = {"distributed.nanny.pre-spawn-environ.NUMBA_NUM_THREADS": 1,
                "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
                "distributed.worker.profile.enabled": False}


class _UnretrievedTaskAsOneLine:
    """A filter for asyncio's logger: "Task exception was never retrieved" of the local
    cluster's own tasks (a worker whose nanny could not start because the run was interrupted
    meanwhile) as one line ``aeroshell: warning: dask: ...``, not the traceback asyncio logs
    when the task is collected: a Ctrl-C during the cluster's start is "aeroshell: interrupted",
    nothing more (tests/integration/test_cli_interrupt_workers.py)."""

    def filter(self, record) -> bool:
        exc = record.exc_info[1] if record.exc_info else None
        if exc is not None and record.getMessage().startswith("Task exception was never"):
            record.msg = f"aeroshell: warning: dask: {type(exc).__name__}: {exc}"
            record.args = ()
            record.exc_info = None
            record.exc_text = None
        return True


_ONE_LINE = _UnretrievedTaskAsOneLine()


def _refused(address: str) -> str | None:
    """Why a ``tcp://host:port`` scheduler address refuses a connection now, else None.

    Nothing listening on a port refuses at once, but Dask's client retries until its connect
    timeout (10 s by default) before it says so: one plain TCP connection first tells a user
    in milliseconds. Anything else (a slow network, another scheme) is left to the client."""
    import socket
    from urllib.parse import urlsplit

    if not address.startswith("tcp://"):
        return None
    try:
        u = urlsplit(address)
        host, port = u.hostname, u.port
    except ValueError:
        return None
    if not host or port is None:
        return None
    try:
        with socket.create_connection((host, port), timeout=1.0):
            return None
    except ConnectionRefusedError as exc:
        return str(exc)
    except OSError:
        return None


def _warn_other_arithmetic(client, address: str) -> None:
    """Warn (one line) when a running cluster's workers compute with another arithmetic than
    this process (:mod:`aeroshell.checks.arithmetic`): ``dask worker`` imports numpy before
    aeroshell can pin it, so workers started without the pin's variables run numpy's host
    loops, and their results may differ in the last bits (a GA's optimum with them)."""
    import warnings

    from aeroshell.checks import arithmetic

    ours = arithmetic.describe()
    theirs = client.run(arithmetic.describe)
    other = sorted(w for w, d in theirs.items() if d != ours)
    if other:
        d = theirs[other[0]]
        warnings.warn(
            f"{len(other)} of the {len(theirs)} Dask workers at {address} compute with another "
            f"arithmetic than this process (numba {d['numba_target']}, numpy's loops above "
            f"x86-64-v3 {'off' if d['numpy_above_v3_off'] else 'on'}; here numba "
            f"{ours['numba_target']}, {'off' if ours['numpy_above_v3_off'] else 'on'}): their "
            "results may differ in the last bits, and a GA's optima with them; start the "
            "workers in a shell that ran eval \"$(python -m aeroshell.checks.exports)\" "
            "(docs/studies.md, \"One arithmetic\")", RuntimeWarning, stacklevel=2)


class DaskExecutor:
    """A dask.distributed cluster behind the :mod:`aeroshell.sizing.executors` interface.

    Parameters
    ----------
    workers
        Worker processes of the local cluster (>= 1; ignored with ``scheduler``).
    scheduler
        ``tcp://HOST:PORT`` of a running scheduler; ``None`` starts a local cluster.
    timeout
        Seconds to wait for a running scheduler.
    local_directory
        The local cluster's scratch folder (Dask's default: ``dask-scratch-space`` in the
        system's temporary folder, shared and never removed); ``aeroshell study`` gives a
        folder of its own and removes it.
    """

    name = "dask"

    def __init__(self, workers: int = 2, scheduler: str | None = None,
                 timeout: float = 10.0, local_directory: str | None = None) -> None:
        if scheduler is not None and (not isinstance(scheduler, str) or "://" not in scheduler):
            raise ValueError(f"scheduler address must look like tcp://HOST:8786, "
                             f"got {scheduler!r}")
        self.workers = validate.integer("workers", workers, 1, 1024)
        self.scheduler = scheduler
        self.timeout = validate.positive("timeout", timeout, "s")
        self.local_directory = None if local_directory is None else str(local_directory)
        self._client = None
        self._cluster = None
        self._arithmetic_checked = False

    def connect(self):
        """The client: a running scheduler reached (``ValueError`` naming it if it cannot be),
        or the local cluster started. :meth:`map` calls it; call it first to fail early."""
        return self._connect()

    def _connect(self):
        if self._client is not None:
            return self._client
        import dask
        from distributed import Client, LocalCluster

        if self.scheduler is None:
            import logging

            asyncio_log = logging.getLogger("asyncio")
            if _ONE_LINE not in asyncio_log.filters:
                asyncio_log.addFilter(_ONE_LINE)
            _sx.own_group_spawns()  # a terminal's Ctrl-C reaches this process, not workers
            # the nannies run in this process and put their pre-spawn environment into
            # os.environ for good (NUMBA_NUM_THREADS=1, OMP_NUM_THREADS=1, ...): give this
            # process its own environment back once the workers are spawned
            saved = dict(os.environ)
            config, extra = dict(LOCAL_CONFIG), {}
            if self.local_directory is not None:  # the scheduler's scratch and the workers'
                config["temporary-directory"] = self.local_directory
                extra["local_directory"] = self.local_directory
            try:
                with dask.config.set(config):
                    self._cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1,
                                                 processes=True, dashboard_address=None,
                                                 **extra)
            finally:
                for key in set(os.environ) - set(saved):
                    del os.environ[key]
                os.environ.update(saved)
            self._client = Client(self._cluster)
        else:
            why = _refused(self.scheduler)
            if why is not None:
                raise ValueError(f"cannot reach the Dask scheduler at {self.scheduler!r}: {why}")
            try:
                self._client = Client(self.scheduler, timeout=self.timeout)
            except OSError as exc:
                raise ValueError(f"cannot reach the Dask scheduler at {self.scheduler!r}: "
                                 f"{exc}") from None
            self.workers = max(1, len(self._client.scheduler_info().get("workers", {})))
        return self._client

    def map(self, fn: Callable, items: Iterable, catch: bool = False) -> Iterator[tuple[int, Any]]:
        """``(index, result)`` as each item finishes; with ``catch`` a raising item (or a
        lost worker) yields :class:`aeroshell.sizing.executors.Failed`."""
        from distributed import as_completed

        items = list(items)
        if not items:
            return
        client = self._connect()
        futures = client.map(_sx._single_threaded, [(fn, it, catch, os.getpid()) for it in items],
                             pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        try:
            for fut in as_completed(futures):
                if self.scheduler is not None and not self._arithmetic_checked:
                    # a running cluster's workers were started by the user: once one has
                    # answered (a worker may join after the connect), ask them all
                    self._arithmetic_checked = True
                    _warn_other_arithmetic(client, self.scheduler)
                try:
                    result = fut.result()
                except Exception as exc:  # noqa: BLE001 - a lost worker, a pickling error
                    if not catch:
                        raise
                    result = _sx.Failed(f"{type(exc).__name__}: {exc}")
                yield index[fut.key], result
        finally:
            client.cancel([f for f in futures if not f.done()])

    def warm(self, fn: Callable | None = None, item: Any = None, key: Any = None) -> float:
        """Connect (start the local cluster) and warm every worker before any work with
        ``fn(item)`` (the work's own first item, or
        :func:`aeroshell.sizing.flight_sizing.warm_up`; without ``fn`` the workers are only
        started). Returns the seconds it took (a run's start-up, to report apart from its
        work). ``key`` is accepted as the joblib executor's; every call runs ``fn`` on every
        worker (a worker that joined since was never warmed)."""
        import time

        t = time.perf_counter()
        client = self._connect()
        if fn is not None:
            client.run(_sx._single_threaded, (fn, item, True, os.getpid()))
        return time.perf_counter() - t

    def close(self) -> None:
        """Disconnect, and stop the local cluster if this executor started one."""
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    def __enter__(self) -> DaskExecutor:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _factory(workers: int = 2, scheduler: str | None = None, **options) -> DaskExecutor:
    return DaskExecutor(workers=workers, scheduler=scheduler, **options)


_sx.register("dask", _factory)

