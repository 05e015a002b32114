"""One small executor interface: ``map(function, items)`` yields results as they finish.

Every executor has ``map(fn, items) -> iterator of (index, result)``, in the order the items
*finish* (``index`` is the item's position, so a caller can put them back in order), and a
``workers`` count. With ``catch=True`` an item whose call raises yields a :class:`Failed`
holding the error instead of stopping the others (a failed case in a sweep is recorded, not
fatal).

- :class:`SerialExecutor`: in this process, in order.
- :class:`JoblibExecutor`: joblib's loky local processes; numba is held to one thread in each
  worker (the workers are the parallelism).
- Dask: the studies layer registers a ``dask.distributed`` executor under the name ``"dask"``
  with :func:`register` (a factory ``(workers, **options) -> executor`` with the same
  ``map``); nothing here imports dask or starts a cluster.

Why here and not in ``studies/executors.py`` (ARCHITECTURE.md): the payload optimiser on
floor 4 (sizing) evaluates its population through this interface, and floor 4 may not import
floor 5. The studies layer imports it from here and adds Dask.
"""

from __future__ import annotations

import os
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


class JoblibExecutor:
    """joblib (loky) local worker processes; results as they finish.

    The worker pool is loky's reusable executor, so successive ``map`` calls (a GA's
    generations) reuse warm workers (their numba caches and imports).
    """

    name = "joblib"

    def __init__(self, workers: int = 2, batch_size: int | str = "auto") -> None:
        self.workers = validate.integer("workers", workers, 1, 1024)
        self.batch_size = batch_size

    def map(self, fn: Callable, items: Iterable, catch: bool = False) -> Iterator[tuple[int, Any]]:
        from joblib import Parallel, delayed

        items = list(items)
        par = Parallel(n_jobs=self.workers, backend="loky", return_as="generator_unordered",
                       batch_size=self.batch_size, inner_max_num_threads=1)
        parent = os.getpid()
        tagged = par(delayed(_tag)(i, (fn, item, catch, parent)) for i, item in enumerate(items))
        yield from tagged

    def close(self) -> None:
        pass


def _tag(i: int, payload) -> tuple[int, Any]:
    return i, _single_threaded(payload)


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


def get(kind: str | None = None, workers: int = 1, **options):
    """An executor: ``kind`` None means serial for one worker and joblib for more."""
    n = validate.integer("workers", workers, 1, 1024)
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
