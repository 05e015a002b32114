"""One small executor interface: ``map(function, items)`` yields results as they finish.

Every executor has ``map(fn, items) -> iterator of (index, result)``, in the order the items
*finish* (``index`` is the item's position, so a caller can put them back in order), and a
``workers`` count. With ``catch=True`` an item whose call raises yields a :class:`Failed`
holding the error instead of stopping the others (a failed case in a sweep is recorded, not
fatal).

- :class:`SerialExecutor`: in this process, in order.
- :class:`JoblibExecutor`: joblib's loky local processes; numba is held to one thread in each
  worker (the workers are the parallelism). Each worker ignores Ctrl-C (the parent stops the
  pool) and ends itself within :data:`PARENT_WATCH_PERIOD` of its parent's death (a SIGKILL
  of the parent leaves no worker computing cases nobody will store); :func:`shutdown` stops
  the pool (``aeroshell``'s console calls it before it exits).
- :class:`FuturesExecutor`: any :class:`concurrent.futures.Executor` the caller owns
  (``ProcessPoolExecutor``, loky's reusable executor, ``distributed.Client.get_executor()``);
  :func:`get` and :func:`adapt` take one wherever a name is taken.
- Dask: the studies layer registers a ``dask.distributed`` executor under the name ``"dask"``
  with :func:`register` (a factory ``(workers, **options) -> executor`` with the same
  ``map``); nothing here imports dask or starts a cluster.

Why here and not in ``studies/executors.py`` (ARCHITECTURE.md): the payload optimiser on
floor 4 (sizing) evaluates its population through this interface, and floor 4 may not import
floor 5. The studies layer imports it from here and adds Dask.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

from aeroshell.checks import validate


@dataclass(frozen=True)
class Failed:
    """The result of an item whose call raised: the exception's type and message."""

    error: str

    def __bool__(self) -> bool:
        return False


def _call(fn: Callable, item: Any, catch: bool):
    if not catch:
        return fn(item)
    try:
        return fn(item)
    except Exception as exc:  # noqa: BLE001 - recorded, not swallowed silently
        return Failed(f"{type(exc).__name__}: {exc}")


class SerialExecutor:
    """Runs each item in this process, in order."""

    workers = 1
    name = "serial"

    def map(self, fn: Callable, items: Iterable, catch: bool = False) -> Iterator[tuple[int, Any]]:
        for i, item in enumerate(items):
            yield i, _call(fn, item, catch)

    def close(self) -> None:
        pass


_NUMBA_PINNED = False


def _single_threaded(payload):
    """Worker-side wrapper: numba held to one thread, then the call.

    Only in a worker process: when joblib runs the call in the calling process (one job), the
    caller's numba threads and environment are left alone (changing ``NUMBA_NUM_THREADS`` there
    after numba's pool has started makes numba refuse every later compilation).
    """
    global _NUMBA_PINNED
    fn, item, catch, parent = payload
    if not _NUMBA_PINNED and os.getpid() != parent:
        try:
            import numba

            numba.set_num_threads(1)
        except Exception:  # noqa: BLE001 - numba absent or its pool not started: nothing to pin
            pass
        _NUMBA_PINNED = True
    return _call(fn, item, catch)


#: Seconds between two looks of a worker at its parent (one ``getppid`` call: nothing per task).
PARENT_WATCH_PERIOD = 0.2


def _worker_start(parent: int) -> None:
    """loky worker initialiser: ignore Ctrl-C, and end with the parent process.

    The parent alone decides what a Ctrl-C does (it stops the pool,
    :mod:`aeroshell.commands._interrupt`); a worker that gets one anyway (where it is not in a
    process group of its own, :func:`own_group_spawns`, or from ``kill -INT``) never prints its
    own ``KeyboardInterrupt``. A daemon thread compares ``os.getppid()`` with ``parent`` every
    :data:`PARENT_WATCH_PERIOD` s: once the parent is gone (SIGKILL, a crash) the worker is
    re-parented and ends at once, whatever it was computing (what it computed would be lost:
    nobody is left to store it). A worker whose parent died while it was starting ends here.
    Its end closes its copy of loky's resource-tracker pipe: the tracker, once the parent and
    every worker are gone, cleans up what they registered and ends too.
    """
    import signal
    import threading

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if os.getppid() != parent:
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), name="aeroshell-parent-watch",
                     daemon=True).start()


def _watch_parent(parent: int) -> None:
    import time

    while os.getppid() == parent:
        time.sleep(PARENT_WATCH_PERIOD)
    os._exit(1)


def _fork_exec_in_own_group(args: list, executable: bytes, keep_fds, env) -> int:
    """``_posixsubprocess.fork_exec`` as loky's ``fork_exec`` and multiprocessing's
    ``spawnv_passfds`` call it, with one change: the child starts in a process group of its
    own (``setpgid(0, 0)`` between fork and exec; they pass -1, the parent's group).

    A terminal's Ctrl-C goes to its foreground process group. A worker still importing numpy,
    before :func:`_worker_start` (or Dask's worker) can ignore SIGINT, would otherwise die of
    it with a ``KeyboardInterrupt`` traceback on the caller's terminal. In its own group the
    worker never gets that Ctrl-C: the parent alone does, and stops its workers.
    """
    import _posixsubprocess
    import subprocess

    errpipe_read, errpipe_write = os.pipe()
    try:
        return _posixsubprocess.fork_exec(
            args, [executable], True, tuple(sorted(map(int, keep_fds))), None, env,
            -1, -1, -1, -1, -1, -1, errpipe_read, errpipe_write, False, False,
            0,  # pgid_to_set: a process group of its own
            None, None, None, -1, None, subprocess._USE_VFORK)
    finally:
        os.close(errpipe_read)
        os.close(errpipe_write)


def _loky_fork_exec(cmd, keep_fds, env=None):
    """loky's ``fork_exec`` (joblib/externals/loky/backend/fork_exec.py), own group."""
    cmd = [os.fsencode(arg) for arg in cmd]
    env = [os.fsencode(f"{k}={v}") for k, v in {**os.environ, **(env or {})}.items()]
    return _fork_exec_in_own_group(cmd, cmd[0], keep_fds, env)


def _mp_spawnv_passfds(path, args, passfds):
    """multiprocessing's ``util.spawnv_passfds`` (Dask's worker processes), own group."""
    return _fork_exec_in_own_group(args, path, passfds, None)


def own_group_spawns() -> None:
    """Start loky's and multiprocessing's worker processes in process groups of their own
    (:func:`_fork_exec_in_own_group`), for this process from now on.

    Only where the replaced calls are known: CPython 3.11 to 3.13 on POSIX (3.14 changed
    ``_posixsubprocess.fork_exec``). Elsewhere nothing changes, and a Ctrl-C during a worker's
    start-up may print that worker's traceback.
    """
    if os.name != "posix" or not (3, 11) <= sys.version_info[:2] <= (3, 13):
        return
    import multiprocessing.util as mp_util

    from joblib.externals.loky.backend import fork_exec as loky_fork_exec

    if loky_fork_exec.fork_exec is not _loky_fork_exec:
        loky_fork_exec.fork_exec = _loky_fork_exec
    if mp_util.spawnv_passfds is not _mp_spawnv_passfds:
        mp_util.spawnv_passfds = _mp_spawnv_passfds


def shutdown(wait: bool = True) -> None:
    """Stop the loky worker pool this process started, if any (imports nothing new).

    Its workers are killed (between two ``map`` calls they are idle, so nothing is lost: a
    graceful stop takes loky ~1 s, this ~0.1 s) and, with ``wait``, the pool's threads are
    joined and its queues closed.
    """
    module = sys.modules.get("joblib.externals.loky.reusable_executor")
    pool = getattr(module, "_executor", None)
    if pool is not None and _POOL_OWNER.get("pid") == os.getpid():
        pool.shutdown(wait=wait, kill_workers=True)
        module._executor = None
        _POOL_OWNER.clear()


def remove_pool_folders() -> None:
    """Remove the temporary folders joblib made for the pool's memory-mapped arguments
    (``joblib_memmapping_folder_PID_...`` in ``/dev/shm`` or the temporary folder) now: after
    a Ctrl-C killed the workers, before the process ends with ``os._exit`` (joblib would remove
    them in its exit handler, which does not run then)."""
    import shutil

    module = sys.modules.get("joblib.externals.loky.reusable_executor")
    pool = getattr(module, "_executor", None)
    manager = getattr(pool, "_temp_folder_manager", None)
    if manager is None or _POOL_OWNER.get("pid") != os.getpid():
        return
    for folder in list(getattr(manager, "_cached_temp_folders", {}).values()):
        shutil.rmtree(folder, ignore_errors=True)


#: The process whose ``map`` started loky's pool (a forked child must not stop its parent's).
_POOL_OWNER: dict[str, int] = {}


class JoblibExecutor:
    """joblib's loky local worker processes; results as they finish.

    The worker pool is loky's reusable executor (the one joblib uses), so successive ``map``
    calls (a GA's generations, a study's batches) reuse warm workers (their imports and numba
    kernels). Items go to it with ``submit`` directly, not through ``joblib.Parallel``: a
    ``Parallel`` call cost 12-23 ms of set-up, as much as a GA generation of 24 MSL designs
    computes, where four submits cost 1.7 ms (``benchmarks/bench_workers.py``). Maps of more
    than :data:`BATCH_ABOVE` items go in batches (``batch_size``: ``"auto"`` makes about 64
    batches per worker), so thousands of short items do not pay one round trip each.

    Its workers start with :func:`_worker_start` (Ctrl-C ignored, parent watched, numba and the
    BLAS held to one thread); the parent's pid is part of the pool's arguments, so a pool
    inherited by another process (a fork) is never reused there.
    """

    name = "joblib"

    def __init__(self, workers: int = 2, batch_size: int | str = "auto") -> None:
        self.workers = validate.integer("workers", workers, 1, 1024)
        if batch_size != "auto":
            batch_size = validate.integer("batch_size", batch_size, 1, 10**9)
        self.batch_size = batch_size

    def _batch(self, n: int) -> int:
        if self.batch_size != "auto":
            return int(self.batch_size)
        return 1 if n <= BATCH_ABOVE else -(-n // (64 * self.workers))

    def map(self, fn: Callable, items: Iterable, catch: bool = False) -> Iterator[tuple[int, Any]]:
        from concurrent.futures import as_completed

        items = list(items)
        parent = os.getpid()
        pool = pool_for(self.workers, parent)
        b = self._batch(len(items))
        futures = [pool.submit(_tag_batch, [(i, (fn, items[i], catch, parent))
                                            for i in range(k, min(k + b, len(items)))])
                   for k in range(0, len(items), b)]
        try:
            for f in as_completed(futures):
                yield from f.result()
        finally:  # a caller that stops early (or a Ctrl-C) cancels what has not started
            for f in futures:
                f.cancel()

    def warm(self, fn: Callable | None = None, item: Any = None, key: Any = None) -> float:
        """Start the pool and warm every worker before any work with ``fn(item)`` (the work's
        own first item, or :func:`aeroshell.sizing.flight_sizing.warm_up`: its imports and
        kernels; without ``fn`` the workers are only started). Returns the seconds it took: a
        run's start-up, to report apart from its work.

        A pool is warmed once per ``key`` (hashable): a second warm with a key the pool has
        had is free (its workers are the same processes), one with a new key (a study's own
        vehicles, :func:`aeroshell.studies.run.warm_worker`) runs ``fn`` again."""
        import time

        t = time.perf_counter()
        pool = pool_for(self.workers)
        parent = os.getpid()
        warmed = _WARMED.get(parent)
        if warmed is None or warmed[0] is not pool:
            warmed = (pool, set())
        elif key in warmed[1]:  # warmed already: its workers are the same processes
            return time.perf_counter() - t
        # two tasks a worker, each held 0.2 s: the workers start together, so each gets one
        tasks = [pool.submit(_warm_task, (fn, item, parent)) for _ in range(2 * self.workers)]
        for f in tasks:
            f.result()
        warmed[1].add(key)
        _WARMED[parent] = warmed
        return time.perf_counter() - t

    def close(self) -> None:
        pass


#: The pool each process last warmed and the keys it was warmed with (pid -> (pool, keys)): a
#: second warm of the same pool with one of its keys is free.
_WARMED: dict = {}


class Shared:
    """A callable unpickled once per worker, not once per task.

    ``Shared(fn)`` pickles ``fn`` once, in this process, and travels as a token and those
    bytes; a worker unpickles the bytes the first time it meets the token and keeps the
    result (its last :data:`SHARED_KEEP` ones), so later tasks of the same search skip the
    unpickling. The bytes still go with every task, so they are kept small: a sizing problem
    pickles to 27 kB for ``msl`` (its atmosphere as its columns, not the kernel's grid:
    :meth:`aeroshell.trajectory.atmosphere.Atmosphere.__reduce__`; 281 kB before, which cost
    a GA on two workers 1-3 ms a generation through the pipes). Calling it calls ``fn``.
    """

    def __init__(self, fn: Callable) -> None:
        import pickle
        import uuid

        try:  # loky's own pickler (cloudpickle, which loky needs): lambdas and closures too
            import cloudpickle as pickler
        except ImportError:  # plain pickle without it
            pickler = pickle
        self.fn = fn
        self.token = uuid.uuid4().hex
        self._bytes = pickler.dumps(fn, protocol=pickle.HIGHEST_PROTOCOL)

    def __call__(self, *args, **kwargs):
        return self.fn(*args, **kwargs)

    def __reduce__(self):
        return (_shared_from, (self.token, self._bytes))


#: How many shared callables a worker keeps.
SHARED_KEEP = 4
_SHARED: dict = {}


def _shared_from(token: str, data: bytes):
    obj = _SHARED.get(token)
    if obj is None:
        import pickle

        obj = object.__new__(Shared)
        obj.fn = pickle.loads(data)
        obj.token = token
        obj._bytes = data
        while len(_SHARED) >= SHARED_KEEP:
            _SHARED.pop(next(iter(_SHARED)))
        _SHARED[token] = obj
    return obj


def _warm_task(payload) -> int:
    import time

    fn, item, parent = payload
    if fn is not None:
        _single_threaded((fn, item, True, parent))
    time.sleep(0.2)
    return os.getpid()


#: Maps of at most this many items send one item per task (a GA generation's chunks, a
#: study's cases); longer ones are batched (:class:`JoblibExecutor`).
BATCH_ABOVE = 256

#: The workers' environment: one thread for every threaded library in them (the workers are
#: the parallelism), as joblib's ``inner_max_num_threads=1`` set it.
_WORKER_ENV = {k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                                "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS",
                                "NUMEXPR_NUM_THREADS", "NUMBA_NUM_THREADS")}


def pool_for(workers: int, parent: int | None = None):
    """loky's reusable executor with ``workers`` processes started by :func:`_worker_start`
    (started, or the running one reused when its arguments match)."""
    from joblib.externals.loky import get_reusable_executor

    parent = os.getpid() if parent is None else parent
    own_group_spawns()
    pool = get_reusable_executor(max_workers=workers, timeout=300, initializer=_worker_start,
                                 initargs=(parent,), env=_WORKER_ENV)
    _POOL_OWNER["pid"] = parent
    return pool


def _tag_batch(batch) -> list[tuple[int, Any]]:
    return [(i, _single_threaded(payload)) for i, payload in batch]


class FuturesExecutor:
    """Any :class:`concurrent.futures.Executor` behind the same ``map``: a
    ``ProcessPoolExecutor``, loky's ``get_reusable_executor()``, Dask's
    ``distributed.Client.get_executor()``, a ``ThreadPoolExecutor``. Items are submitted at
    once and yielded as they finish; in a worker process numba is held to one thread (the
    workers are the parallelism). The executor is the caller's: :meth:`close` leaves it
    running, the caller shuts it down.

    ``workers`` is the executor's ``_max_workers`` where it has one (the process and thread
    pools, loky), else the Dask client's thread count, else 1; pass it to say otherwise.

    loky's ``get_reusable_executor()`` is a process-wide singleton that joblib (and so the
    ``"joblib"`` executor) reuses when its arguments match: shut it down
    (``shutdown(wait=True)``) before this process uses joblib again, or joblib finds a pool
    without its temporary-folder manager.
    """

    name = "futures"

    def __init__(self, executor, workers: int | None = None) -> None:
        self.executor = executor
        self.workers = validate.integer("workers", workers, 1, 1024) if workers is not None \
            else _workers_of(executor)

    def map(self, fn: Callable, items: Iterable, catch: bool = False) -> Iterator[tuple[int, Any]]:
        from concurrent.futures import as_completed

        parent = os.getpid()
        futures = {self.executor.submit(_single_threaded, (fn, item, catch, parent)): i
                   for i, item in enumerate(items)}
        try:
            for f in as_completed(futures):
                yield futures[f], f.result()
        finally:  # a caller that stops early (or a Ctrl-C) cancels what has not started
            for f in futures:
                f.cancel()

    def close(self) -> None:
        pass


def _workers_of(executor) -> int:
    n = getattr(executor, "_max_workers", None)
    if n is None and hasattr(executor, "_client"):  # distributed's ClientExecutor
        try:
            n = sum(executor._client.nthreads().values())
        except Exception:  # noqa: BLE001 - a client that cannot answer: one at a time
            n = None
    return max(1, int(n)) if n else 1


def adapt(executor, workers: int | None = None):
    """The project's executor for ``executor``: one of ours (it has ``map(fn, items, catch)``
    and ``workers``) as it is, a :class:`concurrent.futures.Executor` wrapped in a
    :class:`FuturesExecutor`."""
    from concurrent.futures import Executor

    if isinstance(executor, Executor):
        return FuturesExecutor(executor, workers)
    if callable(getattr(executor, "map", None)) and hasattr(executor, "workers"):
        return executor
    raise ValueError(f"executor must be a name ({', '.join(names())}), a "
                     f"concurrent.futures.Executor or an aeroshell executor, got "
                     f"{type(executor).__name__}")


#: Executor factories by name: ``(workers, **options) -> executor``.
_REGISTRY: dict[str, Callable[..., Any]] = {
    "serial": lambda workers=1, **kw: SerialExecutor(),
    "joblib": lambda workers=2, **kw: JoblibExecutor(workers, **kw),
}


def register(name: str, factory: Callable[..., Any]) -> None:
    """Add an executor kind (the studies layer registers ``"dask"`` here)."""
    if not name or not isinstance(name, str):
        raise ValueError(f"executor name must be a non-empty string, got {name!r}")
    _REGISTRY[name] = factory


def names() -> list[str]:
    """The registered executor kinds."""
    return sorted(_REGISTRY)


def get(kind=None, workers: int = 1, **options):
    """An executor: ``kind`` a registered name (``serial``, ``joblib``, ``dask``: shortcuts),
    None (serial for one worker, joblib for more), or any :class:`concurrent.futures.Executor`
    (:func:`adapt`; ``workers`` > 1 then overrides its own count)."""
    n = validate.integer("workers", workers, 1, 1024)
    if kind is not None and not isinstance(kind, str):
        return adapt(kind, n if n > 1 else None)
    if kind is None:
        kind = "serial" if n == 1 else "joblib"
    validate.choice("executor", kind, names())
    return _REGISTRY[kind](workers=n, **options)


def ordered(executor, fn: Callable, items: Iterable, catch: bool = False,
            progress: Callable[[int], None] | None = None) -> list:
    """All results in item order (``progress(1)`` is called as each one finishes)."""
    items = list(items)
    out: list = [None] * len(items)
    for i, r in executor.map(fn, items, catch=catch):
        out[i] = r
        if progress is not None:
            progress(1)
    return out
