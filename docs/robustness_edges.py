"""Ctrl-C and SIGKILL with workers: the sweep behind docs/robustness.md, "Ctrl-C and SIGKILL
with workers" (issue 18, rows 10 and 11).

``python docs/robustness_edges.py [--points 30] [--kills 5] [--dask-points 0]
[--startup-points 12] [--only PART] > sweep.md``

For each command (``aeroshell size msl --workers 2 -o DIR`` and ``aeroshell study FILE
--workers 2 -o DIR`` on a small GA study, :data:`SMALL_STUDY`) a first run warms the caches
and three normal runs are timed; then ``--points`` runs each get SIGINT at a time spread from
0 s to 15 % past the shortest of those (evenly, plus a fifth of them aimed at the teardown:
0 s to 0.08 s after the result is printed, while the pools are closed). ``--startup-points``
runs of ``size`` get it in their first moments (every 20 ms). The SIGINT goes to the
command's whole process group, as a terminal's Ctrl-C does (the workers, in process groups
of their own, do not get it). ``--kills`` runs of the study get SIGKILL (the parent only)
while cases run, then the study is run again on the same folder. ``--dask-points`` adds a
sweep of ``study FILE --executor dask``. The last part compares the pool's speed with
joblib's plain loky backend.

Each command runs in its own session (``start_new_session``) with its own empty folder and
``TMPDIR``; after it exits, the processes still in its session are counted (the workers and
resource trackers it started keep the session id when orphaned) 2 s and 10 s later, then
killed so that one trial cannot disturb the next. Leftover files: anything in the folder or
in ``TMPDIR`` besides the complete output (``size``: the five files of ``-o DIR``, or no
``DIR``; ``study``: ``DIR/results.sqlite``, which is appended case by case by design and must
pass SQLite's integrity check, with no ``-wal``/``-shm``/``-journal`` beside it) and new
``loky``/``joblib`` entries in ``/dev/shm``.

Prints Markdown tables (one row per trial: signal time, exit code, last stderr line,
traceback yes/no, processes left after 2 s and 10 s, leftover files) and a summary line per
table. Linux only (``/proc``).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "docs"))

from _blocks import cpu  # noqa: E402  (docs/_blocks.py)

#: A GA study small enough that one run takes a few seconds on two workers (four cases, a
#: 6 x 3 GA each); the settings are those of studies/builtin/paper-trades.toml's [quick].
SMALL_STUDY = """\
name = "edges-small"
description = "a small GA study for the Ctrl-C and SIGKILL sweep (docs/robustness_edges.py)"
evaluate = "size"
seed = 18

[fixed]
vehicle = "sphere_cone_10m"
entry_velocity_kms = 4.0
decelerator = "iad30"
restarts = 1
population = 6
generations = 3

[factors]
entry_mass_t = [20, 30, 40, 50]
"""

#: The files of ``size -o DIR``.
SIZE_FILES = {"trajectory.parquet", "ledger.csv", "breakdown.csv", "convergence.csv",
              "convergence.png"}


@dataclass
class Trial:
    """One run of a command with one signal."""

    when: float | None  #: seconds after the start the signal was sent (None: no signal)
    rc: int | str
    last: str
    traceback: bool
    left_2s: int
    left_10s: int
    files: str
    gone_after: float | None = None  #: seconds from SIGKILL until the session was empty
    elapsed: float = 0.0  #: seconds from the start to the exit of the command
    ended_first: bool = False  #: the command had ended before the signal was due
    after_result: float | None = None  #: the signal was sent this long after the result
    printed: float | None = None  #: seconds from the start until stdout got its first bytes
    rerun: str = ""  #: after a SIGKILL: what a rerun on the same folder did
    after_workers: float | None = None  #: the signal was sent this long after the workers
    stderr: str = ""  #: the command's whole stderr


def _env(tmpdir: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(ROOT), env.get("PYTHONPATH")) if p)
    env["TMPDIR"] = str(tmpdir)
    env["PYTHONUNBUFFERED"] = "1"  # stdout as on a terminal: the result shows when printed
    env.pop("JOBLIB_TEMP_FOLDER", None)
    return env


def session(sid: int) -> list[int]:
    """Live processes (not zombies) whose session id is ``sid``."""
    from aeroshell.commands._interrupt import session_processes

    return session_processes(sid)


def _kill_session(sid: int) -> None:
    for pid in session(sid):
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass


def _shm() -> set[str]:
    try:
        return {n for n in os.listdir("/dev/shm") if re.search(r"loky|joblib", n)}
    except OSError:
        return set()


def _ours(name: str, pid: int) -> bool:
    """A /dev/shm entry made by process ``pid`` (joblib's memmapping folder
    ``joblib_memmapping_folder_PID_...``, loky's semaphores ``sem.loky-PID-...``): other
    processes on the machine make theirs meanwhile."""
    return f"_{pid}_" in name or f"-{pid}-" in name


def _last_line(text: str) -> str:
    lines = [ln.strip() for ln in re.split(r"[\r\n]", text) if ln.strip()]
    return lines[-1] if lines else ""


def _leftovers(cwd: Path, tmpdir: Path, kind: str, shm_before: set[str], pid: int) -> str:
    bad = []
    for p in sorted(cwd.rglob("*")):
        rel = p.relative_to(cwd)
        if rel.parts[0] in ("tmp", "study.toml"):
            continue
        if kind == "size":
            if rel.parts[0] == "out" and len(rel.parts) == 2 and rel.name in SIZE_FILES:
                continue
            if rel == Path("out"):
                continue
        else:
            if rel in (Path("out"), Path("out/results.sqlite")):
                continue
        bad.append(str(rel))
    out = cwd / "out"
    if kind == "size" and out.exists():
        missing = SIZE_FILES - {p.name for p in out.iterdir()}
        if missing:
            bad.append(f"out/ lacks {', '.join(sorted(missing))}")
    if kind == "study" and (out / "results.sqlite").exists():
        try:
            db = sqlite3.connect(f"file:{out / 'results.sqlite'}?mode=ro", uri=True)
            ok = db.execute("PRAGMA integrity_check").fetchone()[0]
            db.close()
        except sqlite3.Error as exc:
            ok = f"unreadable ({exc})"
        if ok != "ok":
            bad.append(f"store {ok}")
    bad += [f"TMPDIR/{p.relative_to(tmpdir)}" for p in sorted(tmpdir.rglob("*"))]
    bad += [f"/dev/shm/{n}" for n in sorted(_shm() - shm_before) if _ours(n, pid)]
    return ", ".join(bad) if bad else "none"


def _exiting(pid: int) -> bool:
    """The process has begun to exit (PF_EXITING in /proc/PID/stat, or a zombie): a signal
    sent now finds a process that has already called exit, whose kernel teardown of a large
    address space can take some 10 ms more."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return True
    fields = stat[stat.rindex(")") + 2:].split()
    return fields[0] in ("Z", "X") or bool(int(fields[6]) & 0x4)


def _loky_workers(sid: int) -> int:
    n = 0
    for pid in session(sid):
        try:
            n += b"popen_loky" in Path(f"/proc/{pid}/cmdline").read_bytes()
        except OSError:
            pass
    return n


def trial(cmd: list[str], kind: str, when: float | None, sig: int = signal.SIGINT,
          after_result: float | None = None, rerun: bool = False,
          after_workers: float | None = None) -> Trial:
    """Run ``cmd`` in a fresh folder and session; send ``sig`` ``when`` s after the start, or
    ``after_result`` s after the command printed its result (its first bytes on stdout: the
    teardown), or ``after_workers`` s after its two loky workers are up (computing), SIGINT to
    the process group, SIGKILL to the command only. ``rerun``: after the trial, run ``cmd``
    again on the same folder (``--json``) and say what it did."""
    base = Path(tempfile.mkdtemp(prefix="robustness-edges-"))
    cwd, tmpdir, logs = base / "run", base / "run" / "tmp", base / "logs"
    for d in (cwd, tmpdir, logs):
        d.mkdir(parents=True)
    (cwd / "study.toml").write_text(SMALL_STUDY)
    shm_before = _shm()
    with open(logs / "out", "wb") as out, open(logs / "err", "wb") as err:
        t0 = time.monotonic()
        proc = subprocess.Popen(cmd, cwd=cwd, env=_env(tmpdir), stdout=out, stderr=err,
                                stdin=subprocess.DEVNULL, start_new_session=True)
        ended_first = False
        gone_after = printed = None
        if after_result is not None:
            while proc.poll() is None and not (logs / "out").stat().st_size:
                time.sleep(0.002)
            printed = time.monotonic() - t0
            when = printed + after_result
        if after_workers is not None:
            while proc.poll() is None and _loky_workers(proc.pid) < 2:
                time.sleep(0.01)
            when = time.monotonic() - t0 + after_workers
        if when is not None:
            while time.monotonic() - t0 < when and proc.poll() is None:
                time.sleep(0.002)
            if proc.poll() is not None or _exiting(proc.pid):
                ended_first = True
            elif sig == signal.SIGKILL:
                os.kill(proc.pid, sig)
                tk = time.monotonic()
                proc.wait()
                while session(proc.pid) and time.monotonic() - tk < 60:
                    time.sleep(0.05)
                gone_after = time.monotonic() - tk if not session(proc.pid) else None
            else:
                os.killpg(proc.pid, sig)
        try:
            rc: int | str = proc.wait(timeout=120)
        except subprocess.TimeoutExpired:
            _kill_session(proc.pid)
            proc.wait()
            rc = "hung"
        t_exit = time.monotonic()
    time.sleep(max(0.0, t_exit + 2.0 - time.monotonic()))
    left_2 = len(session(proc.pid))
    left_10 = 0
    if left_2:  # nothing can start in an empty session: only then wait on
        time.sleep(max(0.0, t_exit + 10.0 - time.monotonic()))
        left_10 = len(session(proc.pid))
        _kill_session(proc.pid)
        time.sleep(0.5)
    text = (logs / "err").read_bytes().decode("utf-8", "replace")
    files = _leftovers(cwd, tmpdir, kind, shm_before, proc.pid)
    again = ""
    if rerun:
        done = subprocess.run(cmd + ["--json"], cwd=cwd, env=_env(tmpdir), capture_output=True,
                              text=True, stdin=subprocess.DEVNULL)
        try:
            import json

            d = json.loads(done.stdout)
            again = (f"exit {done.returncode}: {d['skipped']} kept, {d['computed']} computed, "
                     f"{d['failed']} failed")
        except (ValueError, KeyError):
            again = f"exit {done.returncode}: {_last_line(done.stderr)}"
    shutil.rmtree(base, ignore_errors=True)
    if sig == signal.SIGKILL and isinstance(rc, int) and rc < 0:
        rc = f"killed ({signal.Signals(-rc).name})"
    return Trial(when, rc, _last_line(text), "Traceback" in text, left_2, left_10, files,
                 gone_after, t_exit - t0, ended_first, after_result, printed, rerun=again,
                 stderr=text, after_workers=after_workers)


def _times(length: float, n: int) -> list[tuple[float | None, float | None]]:
    """``n`` signals: ``(when, after_result)``. Most are spread evenly from 0 s to 15 % past
    ``length`` (the shortest of three normal runs); a fifth (at least three) are aimed at the
    teardown, 0 s to 0.08 s after the result is printed (when the pools are closed and the exit
    handlers run), which a fixed time hits only by luck."""
    k = max(3, n // 5)
    even = [(round(1.15 * length * i / (n - k - 1), 2), None) for i in range(n - k)]
    late = [0.0, 0.005, 0.01, 0.02, 0.04, 0.08, 0.15, 0.3][:k]
    late += [0.5 + 0.1 * i for i in range(k - len(late))]
    return even + [(None, d) for d in late]


def _cell(text: str, width: int = 64) -> str:
    text = text.replace("|", "\\|")
    return text if len(text) <= width else text[: width - 1] + "…"


#: Files a SIGKILL must leave (nothing can clean up after it): the store's SQLite journal and
#: its lock, both recovered by the next run on the folder (the rerun column).
_STORE_SIDECARS = re.compile(r"^out/results\.sqlite(-wal|-shm|-journal|\.lock)$")


def _bad_files(r: Trial, kill: bool) -> bool:
    if r.files == "none":
        return False
    if kill:
        return any(not _STORE_SIDECARS.match(f) for f in r.files.split(", "))
    return True


def table(title: str, rows: list[Trial], kill: bool = False) -> str:
    if kill:
        head = ["SIGKILL at (s)", "exit", "session empty after (s)", "traceback",
                "left after 2 s", "left after 10 s", "leftover files", "rerun on the folder"]
    else:
        head = ["signal at (s)", "exit", "ended after (s)", "last stderr line", "traceback",
                "left after 2 s", "left after 10 s", "leftover files"]
    lines = [f"**{title}**", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        if r.after_result is not None:
            when = (f"result + {r.after_result:.3f}"
                    + (f" ({r.printed + r.after_result:.2f})" if r.printed is not None else ""))
        else:
            when = "none" if r.when is None else f"{r.when:.2f}"
        if r.ended_first:
            when += " (after the end)"
        if r.after_workers is not None:
            when = f"workers up + {r.after_workers:.2f} ({r.when:.2f})"
        if kill:
            gone = ("-" if r.ended_first else
                    f"{r.gone_after:.2f}" if r.gone_after is not None else "> 60")
            cells = [when, str(r.rc), gone, "yes" if r.traceback else "no", str(r.left_2s),
                     str(r.left_10s), _cell(r.files, 90), r.rerun]
        else:
            stop = "-" if r.ended_first or r.when is None else f"{r.elapsed - r.when:.2f}"
            cells = [when, str(r.rc), stop, f"`{_cell(r.last)}`", "yes" if r.traceback else "no",
                     str(r.left_2s), str(r.left_10s), _cell(r.files)]
        lines.append("| " + " | ".join(cells) + " |")
    sent = [r for r in rows if not r.ended_first]
    orphans = sum(r.left_2s > 0 for r in rows)
    files = sum(_bad_files(r, kill) for r in rows)
    tb = sum(r.traceback for r in rows)
    if kill:
        gone = [r.gone_after for r in sent if r.gone_after is not None]
        worst = f"{max(gone):.2f} s" if gone else "-"
        summary = (f"{len(rows)} trials ({len(rows) - len(sent)} after the command had ended), "
                   f"{tb} tracebacks, {len(sent) - len(gone)} with a worker "
                   f"alive 60 s after the SIGKILL, {orphans} with orphans 2 s after it, session "
                   f"empty within {worst} of the SIGKILL at worst, {files} with leftover files "
                   f"besides the store's journal and lock")
    else:
        n130 = sum(r.rc == 130 for r in sent)
        line = sum(r.last == "aeroshell: interrupted" for r in sent)
        stops = [r.elapsed - r.when for r in sent if r.when is not None]
        worst = f"{max(stops):.2f} s" if stops else "-"
        summary = (f"{len(rows)} trials ({len(rows) - len(sent)} signalled after the command "
                   f"had ended, exit 0), {n130} of {len(sent)} exit 130, {line} of {len(sent)} "
                   f"ending with `aeroshell: interrupted`, {tb} tracebacks, {orphans} with "
                   f"orphans after 2 s, {files} with leftover files; ended within {worst} of "
                   f"the signal at worst")
    lines += ["", f"Summary: {summary}.", ""]
    shown = [r for r in rows if r.traceback][:3]
    for r in shown:  # what the tracebacks were: the last lines of stderr
        tail = [ln.rstrip() for ln in re.split(r"[\r\n]", r.stderr) if ln.strip()][-14:]
        lines += [f"stderr of the trial at {r.when:.2f} s (its last {len(tail)} lines):", "",
                  "```", *tail, "```", ""]
    return "\n".join(lines)


def _busy(x: int) -> float:
    s = 0.0
    for i in range(2000):
        s += i * x
    return s


def bench(n: int = 4000, reps: int = 5) -> str:
    """Per-task cost of the pool: ``n`` small tasks (~0.1 ms each) through joblib's plain loky
    backend and through :class:`aeroshell.sizing.executors.JoblibExecutor` (its initialiser:
    SIGINT ignored, parent watch; workers in their own process group), best and median of ``reps``
    warm runs each, both pools twice in turn (the machine's load drifts), in this process."""
    sys.path.insert(0, str(ROOT))
    from aeroshell.sizing import executors as ex
    from joblib import Parallel, delayed

    def plain(items):
        par = Parallel(n_jobs=2, backend="loky", return_as="generator_unordered")
        return list(par(delayed(_busy)(i) for i in items))

    def ours(items):
        return list(ex.get("joblib", 2).map(_busy, items))

    rows = []
    items = list(range(n))
    for name, run in (("joblib, plain loky backend", plain),
                      ("aeroshell.sizing.executors.JoblibExecutor", ours)) * 2:  # twice, in turn
        run(items[:100])  # start and warm the pool
        times = []
        for _ in range(reps):
            t0 = time.perf_counter()
            run(items)
            times.append(time.perf_counter() - t0)
        times.sort()
        best, median = 1e6 * times[0] / n, 1e6 * times[len(times) // 2] / n
        rows.append(f"| {name} | {best:.0f} | {median:.0f} |")
        ex.shutdown()
        from joblib.externals.loky import get_reusable_executor

        get_reusable_executor().shutdown(wait=True)
    return "\n".join([f"**Pool speed: {n} tasks of ~0.1 ms on 2 workers, {reps} warm runs, "
                      f"each pool twice in turn**", "",
                      "| pool | best (µs per task) | median (µs per task) |", "|---|---|---|",
                      *rows, ""])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=30, help="SIGINT times per command")
    ap.add_argument("--kills", type=int, default=5, help="SIGKILL trials of the study")
    ap.add_argument("--dask-points", type=int, default=0,
                    help="SIGINT times of study --executor dask (0: none)")
    ap.add_argument("--startup-points", type=int, default=12,
                    help="SIGINT times of size in its first moments, every 20 ms from 0 s")
    ap.add_argument("--only", choices=["startup", "size", "study", "kill", "dask", "bench"],
                    action="append",
                    help="run only these parts (repeatable)")
    a = ap.parse_args(argv)
    # a sweep started in the background (``cmd &``, nohup) has SIGINT ignored, and so would
    # its commands (they keep an inherited SIG_IGN): they start with the default here
    signal.signal(signal.SIGINT, signal.default_int_handler)
    py = [sys.executable, "-m", "aeroshell.cli"]
    commands = {
        "size": (py + ["size", "msl", "--workers", "2", "-o", "out", "--no-progress"], "size"),
        "study": (py + ["study", "study.toml", "--workers", "2", "-o", "out"], "study"),
        "dask": (py + ["study", "study.toml", "--workers", "2", "--executor", "dask", "-o",
                       "out"], "study"),
    }
    parts = a.only or (["startup"] if a.startup_points else []) + ["size", "study", "kill"] + (
        ["dask"] if a.dask_points else []) + ["bench"]
    load = os.getloadavg()[0]
    print(f"CPU: {cpu()} ({os.cpu_count()} logical cores), load average {load:.1f} at the "
          f"start; command `python docs/robustness_edges.py --points {a.points} --kills "
          f"{a.kills} --dask-points {a.dask_points} --startup-points {a.startup_points}`\n")
    lengths = {}
    for part in parts:
        if part == "bench":
            print(bench(), flush=True)
            continue
        if part == "startup":  # the interpreter's start and the first imports
            cmd, kind = commands["size"]
            rows = [trial(cmd, kind, round(0.02 * i, 2)) for i in range(a.startup_points)]
            print(table(f"Ctrl-C in the first {0.02 * (a.startup_points - 1):.2f} s of "
                        f"`{' '.join(['aeroshell'] + cmd[3:])}` ({a.startup_points} trials)",
                        rows), flush=True)
            continue
        name = "study" if part == "kill" else part
        cmd, kind = commands[name]
        if name not in lengths:  # a first run warms the caches; the shortest of three more
            warm = trial(cmd, kind, None)
            normal = sorted((trial(cmd, kind, None) for _ in range(3)), key=lambda r: r.elapsed)
            lengths[name] = normal[0].elapsed
            print(f"`{' '.join(['aeroshell'] + cmd[3:])}`: a first run takes {warm.elapsed:.1f} s "
                  f"(exit {warm.rc}), three more take "
                  f"{', '.join(f'{r.elapsed:.1f}' for r in normal)} s (exit "
                  f"{', '.join(str(r.rc) for r in normal)}; processes left after 2 s "
                  f"{sum(r.left_2s for r in normal)}; leftover files "
                  f"{', '.join(r.files for r in normal)})\n", flush=True)
        length = lengths[name]
        if part == "kill":
            # SIGKILL while cases run: 0 s to 2 s after the two workers are up
            offsets = [round(2.0 * i / max(1, a.kills - 1), 2) for i in range(a.kills)]
            rows = [trial(cmd, kind, None, signal.SIGKILL, rerun=True, after_workers=d)
                    for d in offsets]
            print(table(f"SIGKILL of `aeroshell study study.toml --workers 2 -o out` while "
                        f"its workers compute ({a.kills} trials)", rows, kill=True), flush=True)
            continue
        n = a.dask_points if part == "dask" else a.points
        rows = [trial(cmd, kind, t, after_result=d) for t, d in _times(length, n)]
        print(table(f"Ctrl-C (SIGINT to the process group) of "
                    f"`{' '.join(['aeroshell'] + cmd[3:])}` ({n} trials)", rows), flush=True)
    print(f"load average {os.getloadavg()[0]:.1f} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
