"""Ctrl-C for the command line: stop within a second, exit 130, no traceback, no partial file.

:func:`install` (called by :func:`aeroshell.cli.main`) replaces the SIGINT handler. The first
Ctrl-C raises ``KeyboardInterrupt`` as usual. Some libraries swallow it: trimesh wraps optional
imports in ``except BaseException``, so a Ctrl-C during such an import is lost (and can leave a
half-imported module behind). A watchdog thread therefore raises it again in the main thread
0.25 s and 0.5 s later; if the command is still running 0.8 s after the Ctrl-C, the watchdog
removes the temporary outputs the command registered (:func:`remember`) and ends the process
with status 130 (console only, never inside a test process). Python runs a signal handler only
between bytecodes, so a long C call (a shapely union, a numba kernel) would delay it: on the
console the watchdog is therefore woken by ``signal.set_wakeup_fd``, which the interpreter
writes at the moment the signal arrives, whatever the main thread is doing.

A second raise never lands in :func:`aeroshell.cli.main` itself or in this module (the handler
looks at the frame it interrupts), so the final ``aeroshell: interrupted`` line is printed once.
A Ctrl-C that lands in a callback which cannot pass it on (numba writing its cache through
llvmlite) is not printed as an "Exception ignored" traceback (:func:`_quiet_unraisable`).

Worker processes (``--workers``; loky or a Dask LocalCluster): before the console ends on a
Ctrl-C, :func:`kill_workers` kills every process this one started (and theirs) except the
resource trackers, which end by themselves once no process holds their pipe (after cleaning
up the semaphores and folders they were told about). :func:`quiet_trackers` keeps them from
printing their "leaked semaphore" warnings after ``aeroshell: interrupted``. The workers
themselves ignore Ctrl-C and watch their parent
(:func:`aeroshell.sizing.executors._worker_start`).
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time

# only the standard library's lightest modules here: the console installs the handler before
# anything else is imported

_state = {"hits": 0, "done": True, "hard_exit": False, "main": None, "watchdog": False,
          "wakeup": None}
_temporaries: set[str] = set()
#: Functions of :mod:`aeroshell.cli` in which a repeated KeyboardInterrupt must not land.
_PROTECTED = {"main", "_interrupted"}


def interrupted() -> bool:
    """True once Ctrl-C was pressed during this command."""
    return _state["hits"] > 0


def ends_process() -> bool:
    """True in the console (not in a test calling ``main(argv)``): a Ctrl-C ends the process
    at once with ``os._exit``, so a command need not tidy up what dies with it."""
    return bool(_state["hard_exit"]) and not _state["done"]


def install(hard_exit: bool = False):
    """Install the handler (main thread only); returns a token for :func:`uninstall`.

    A process started with SIGINT ignored keeps ignoring it (the Unix convention).
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    previous = signal.getsignal(signal.SIGINT)
    _state.update(hits=0, done=False, hard_exit=bool(hard_exit), watchdog=False, handled=False,
                  main=threading.main_thread().ident)
    if previous is signal.SIG_IGN:
        # started with Ctrl-C ignored (``nohup``, ``cmd &`` in a script): it stays ignored,
        # as the interpreter itself leaves it (and the workers inherit that)
        return previous
    signal.signal(signal.SIGINT, _handler)
    if sys.unraisablehook is not _quiet_unraisable:
        _state["unraisable"] = sys.unraisablehook
        sys.unraisablehook = _quiet_unraisable
    if hard_exit and _state["wakeup"] is None:
        r, w = os.pipe()
        os.set_blocking(w, False)
        try:
            signal.set_wakeup_fd(w, warn_on_full_buffer=False)
        except (ValueError, OSError):  # pragma: no cover - not the main thread
            os.close(r)
            os.close(w)
        else:
            _state["wakeup"] = (r, w)
            threading.Thread(target=_wakeup_watch, args=(r,), name="aeroshell-sigint",
                             daemon=True).start()
    return previous


def uninstall(token) -> None:
    """Mark the command finished and restore the previous handler."""
    _state["done"] = True
    if sys.unraisablehook is _quiet_unraisable:
        sys.unraisablehook = _state.get("unraisable") or sys.__unraisablehook__
    if token is not None and threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, token)


def _quiet_unraisable(args) -> None:
    """A Ctrl-C raised inside a callback that cannot pass it on (llvmlite's object-cache hook,
    while numba writes its cache) is not printed as "Exception ignored": the watchdog raises it
    again in the main thread and the command ends with its one line."""
    if isinstance(args.exc_value, KeyboardInterrupt) and _state["hits"]:
        return
    (_state.get("unraisable") or sys.__unraisablehook__)(args)


def _wakeup_watch(fd: int) -> None:
    """Console only: start the watchdog the moment SIGINT arrives (see the module notes)."""
    while True:
        try:
            data = os.read(fd, 64)
        except OSError:
            return
        if not data:
            return
        if signal.SIGINT in data and not _state["done"]:
            _start_watchdog()


def _start_watchdog() -> None:
    if not _state["watchdog"]:
        _state["watchdog"] = True
        threading.Thread(target=_watchdog, name="aeroshell-interrupt", daemon=True).start()


def handled() -> None:
    """The command caught the Ctrl-C and ends by itself (no repeat, no forced exit); the
    console then skips the interpreter's slow teardown (see :func:`was_handled`)."""
    _state["done"] = True
    _state["handled"] = True


def was_handled() -> bool:
    """True when the command caught a Ctrl-C itself (live viewer)."""
    return bool(_state.get("handled"))


def _handler(signum, frame) -> None:
    if _state["done"]:
        return
    if _state["hits"] and frame is not None and (
            frame.f_code.co_filename == __file__
            or (frame.f_code.co_name in _PROTECTED
                and frame.f_globals.get("__name__") in ("aeroshell.cli", "__main__"))):
        return
    _state["hits"] += 1
    _start_watchdog()
    raise KeyboardInterrupt


def _watchdog() -> None:
    for _ in range(2):
        time.sleep(0.25)
        if _state["done"]:
            return
        if _state["hits"]:  # raised, but swallowed somewhere: raise it again
            with contextlib.suppress(Exception):
                signal.pthread_kill(_state["main"], signal.SIGINT)
    time.sleep(0.3)
    if _state["done"] or not _state["hard_exit"]:
        return
    remove_temporaries()
    kill_workers()
    with contextlib.suppress(Exception):
        sys.stderr.flush()
    os.write(2, b"aeroshell: interrupted\n")
    os._exit(130)


def remember(paths) -> None:
    """Register temporary outputs (an iterable of paths) to remove if the process must be
    ended by force."""
    _temporaries.update(str(p) for p in paths)


def forget(paths) -> None:
    for p in paths:
        _temporaries.discard(str(p))


def remove_temporaries() -> None:
    import shutil
    from pathlib import Path

    for p in list(_temporaries):
        with contextlib.suppress(OSError):
            q = Path(p)
            if q.is_dir():
                shutil.rmtree(q)
            elif q.exists():
                q.unlink()
            for stray in q.parent.glob(f".{q.name}.*"):  # a library's temporary of ours
                stray.unlink()
        _temporaries.discard(p)


#: The warning filter :func:`quiet_trackers` adds to ``PYTHONWARNINGS``.
TRACKER_FILTER = "ignore:resource_tracker:UserWarning"


def quiet_trackers() -> None:
    """Console only, before any worker starts: the resource trackers of loky and of
    multiprocessing (their processes inherit this environment) do not print "resource_tracker:
    There appear to be N leaked semlock objects" after a Ctrl-C ended their parent; they clean
    up those objects all the same."""
    current = os.environ.get("PYTHONWARNINGS", "")
    if TRACKER_FILTER not in current.split(","):
        os.environ["PYTHONWARNINGS"] = ",".join(x for x in (current, TRACKER_FILTER) if x)


def _proc_stats():
    """``(pid, fields)`` of every process in ``/proc``, ``fields`` its ``stat`` after the
    command name (state, ppid, pgrp, session, ...); nothing where there is no ``/proc``."""
    with contextlib.suppress(OSError):
        for entry in os.scandir("/proc"):
            if not entry.name.isdigit():
                continue
            try:
                with open(f"/proc/{entry.name}/stat", "rb") as fh:
                    stat = fh.read()
            except OSError:
                continue
            yield int(entry.name), stat[stat.rindex(b")") + 2:].split()


def _children_by_parent() -> dict[int, list[int]]:
    tree: dict[int, list[int]] = {}
    for pid, fields in _proc_stats():
        tree.setdefault(int(fields[1]), []).append(pid)
    return tree


def session_processes(sid: int) -> list[int]:
    """The live processes (not zombies) whose session id is ``sid``: a command started in a
    session of its own, its workers and their resource trackers (they keep the session when
    orphaned)."""
    return [pid for pid, f in _proc_stats() if f[0] != b"Z" and int(f[3]) == sid]


def descendants(pid: int | None = None) -> list[int]:
    """The processes ``pid`` (default this one) started, and theirs (Linux ``/proc``; an
    empty list elsewhere)."""
    tree = _children_by_parent()
    out: list[int] = []
    todo = list(tree.get(os.getpid() if pid is None else pid, []))
    while todo:
        child = todo.pop()
        out.append(child)
        todo.extend(tree.get(child, []))
    return out


def _is_tracker(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            return b"resource_tracker" in fh.read()
    except OSError:
        return False


def kill_workers() -> int:
    """SIGKILL the worker processes this process started, now (a Ctrl-C ends the command in
    well under a second, and a worker must not outlive it); returns how many. Resource
    trackers are left to end by themselves (see the module notes)."""
    killed = 0
    for pid in descendants():
        if _is_tracker(pid):
            continue
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)
            killed += 1
    executors = sys.modules.get("aeroshell.sizing.executors")
    if executors is not None:  # joblib's folders for the pool, removed by no exit handler now
        with contextlib.suppress(Exception):
            executors.remove_pool_folders()
    return killed
