"""The append-only, resumable result store of a study: one SQLite file per study folder.

Each finished case is one row, committed as soon as the case finishes (an interrupted or killed
study loses at most the cases still running). A row holds the case id, index, settings and seed,
``status`` (``ok`` or ``failed``), the result (JSON) or the error (type and message), and the
seconds the case took. Rows are never updated or duplicated: the case id is the primary key.
A rerun on the same folder skips every recorded case (``retry_failed`` re-runs the failed ones,
replacing their rows).

**A store that knows its study.** When created, the store records the study's definition and
a digest (SHA-256) of what decides its cases' results: name, evaluator, seed, fixed settings,
factor names, single cases and the aeroshell version (:func:`definition_digest`). A rerun
whose digest differs is refused with one line naming the folder and what changed (``[fixed]
diameter 4.5 -> 9``); ``restart=True`` (``aeroshell study --restart``) discards the folder's
results and starts again. Factor *levels* are not in the digest: adding levels extends a
study (only the new cases run); a recorded case whose settings differ from the new
definition's (a table level changed under the same label) is refused by :meth:`Store.check_cases`.
A store written before digests (no ``digest`` key) is accepted when its stored definition
matches, with a warning, and adopts the digest; otherwise refused like any other change.

**One writer.** A study holds an exclusive ``flock`` on ``results.sqlite.lock`` in the folder
for as long as the store is open (released by the kernel when the process ends, even on
SIGKILL; the file holds the holder's pid); a second study on the folder is refused with one
line naming the folder and that pid. The lock file is removed at close.

**Errors.** Every ``sqlite3`` error (a corrupt, truncated, zeroed, read-only or full store) is
a :class:`StoreError` (a ``ValueError``: one line, exit 2) naming the file. At close the
write-ahead log is checkpointed and the journal switched back to ``DELETE``, so no
``-wal``/``-shm`` files stay beside a finished study (they stay after a kill, and SQLite
replays them on the next open).

SQLite is in the standard library, keeps each append atomic (write-ahead log) and needs no
server; :meth:`Store.frame` gives the results as a pandas frame for reports.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import sqlite3
import time
import warnings
from pathlib import Path

_SCHEMA = """
CREATE TABLE IF NOT EXISTS study (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS results (
    case_id TEXT PRIMARY KEY, idx INTEGER NOT NULL, settings TEXT NOT NULL,
    seed TEXT NOT NULL, status TEXT NOT NULL CHECK (status IN ('ok', 'failed')),
    result TEXT, error TEXT, seconds REAL NOT NULL, finished REAL NOT NULL
);
"""

#: File name of the store inside a study folder.
FILENAME = "results.sqlite"
#: The lock file a running study holds (``flock``) beside the store.
LOCKNAME = FILENAME + ".lock"


class StoreError(ValueError):
    """A store that cannot be read or written, or that holds another study (one line)."""


def aeroshell_version() -> str:
    """The version of the aeroshell being run.

    The installed distribution's metadata (:mod:`importlib.metadata`), except in a source
    checkout (the ``aeroshell`` package folder has the repository's ``pyproject.toml`` beside
    it), where that file's version is the one of the code imported, even if another aeroshell
    is installed in the environment; ``"unknown"`` if neither is there.
    """
    from importlib import metadata, resources

    pyproject = Path(str(resources.files("aeroshell"))).parent / "pyproject.toml"
    if pyproject.is_file():
        import tomllib

        try:
            project = tomllib.loads(pyproject.read_text())["project"]
            if project.get("name") == "aeroshell":
                return str(project["version"])
        except (OSError, KeyError, TypeError, tomllib.TOMLDecodeError):
            pass
    try:
        return metadata.version("aeroshell")
    except metadata.PackageNotFoundError:
        return "unknown"


def _digest_fields(study: dict, version: str) -> dict:
    return {"name": study.get("name"), "evaluate": study.get("evaluate"),
            "seed": study.get("seed"), "fixed": _clean(study.get("fixed", {})),
            "factors": sorted(study.get("factors", {})), "cases": _clean(study.get("cases", [])),
            "version": version}


def definition_digest(study: dict, version: str | None = None) -> str:
    """SHA-256 of the study's name, evaluator, seed, fixed settings, factor names, single
    cases and the aeroshell version (canonical JSON)."""
    fields = _digest_fields(study, aeroshell_version() if version is None else version)
    text = json.dumps(fields, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _show(v) -> str:
    if v is _MISSING:
        return "(none)"
    return v if isinstance(v, str) else json.dumps(v, separators=(",", ":"))


_MISSING = object()


def changes(old: dict, new: dict) -> list[str]:
    """What differs between two study definitions, as short phrases
    (``"[fixed] diameter 4.5 -> 9"``)."""
    out = []
    for key in ("evaluate", "seed", "version"):
        a, b = old.get(key, _MISSING), new.get(key, _MISSING)
        if a != b and not (key == "version" and a is _MISSING):
            out.append(f"{'aeroshell version' if key == 'version' else key} "
                       f"{_show(a)} -> {_show(b)}")
    out += [f"[fixed] {d}" for d in _diffs("", _clean(old.get("fixed", {})),
                                           _clean(new.get("fixed", {})))]
    na, nb = sorted(old.get("factors", {})), sorted(new.get("factors", {}))
    if na != nb:
        out.append(f"[factors] {', '.join(na) or '(none)'} -> {', '.join(nb) or '(none)'}")
    ca = {c.get("label"): c for c in _clean(old.get("cases", []))}
    cb = {c.get("label"): c for c in _clean(new.get("cases", []))}
    for label in sorted(set(ca) | set(cb), key=str):
        a, b = ca.get(label), cb.get(label)
        if a != b:
            out.append(f"[[cases]] {label}: " + ("added" if a is None else "removed"
                                                  if b is None else _diff_table(a, b)))
    return out


def _diffs(prefix: str, a: dict, b: dict) -> list[str]:
    """``key a -> b`` for each key that differs (nested tables as ``key.sub``)."""
    out = []
    for k in sorted(set(a) | set(b), key=str):
        x, y = a.get(k, _MISSING), b.get(k, _MISSING)
        if x == y:
            continue
        if isinstance(x, dict) and isinstance(y, dict):
            out += _diffs(f"{prefix}{k}.", x, y)
        else:
            out.append(f"{prefix}{k} {_show(x)} -> {_show(y)}")
    return out


def _diff_table(a: dict, b: dict) -> str:
    return ", ".join(_diffs("", a, b))


def _reason(exc: sqlite3.Error) -> str:
    text = str(exc) or type(exc).__name__
    if isinstance(exc, sqlite3.DatabaseError) and "not a database" in text:
        return "file is not a database (corrupt, truncated or zeroed; not a study store)"
    if "malformed" in text:
        return "the database is corrupt (malformed); move it away or give another folder"
    return text


@contextlib.contextmanager
def _errors(path: Path):
    """``sqlite3`` errors (and a store of the wrong shape) as one :class:`StoreError` line
    naming the file."""
    try:
        yield
    except StoreError:
        raise
    except sqlite3.Error as exc:
        raise StoreError(f"study store {str(path)!r}: {_reason(exc)}") from None
    except (KeyError, TypeError, ValueError) as exc:
        raise StoreError(f"study store {str(path)!r}: not a study store of this aeroshell "
                         f"({type(exc).__name__}: {exc})") from None


def _lock(folder: Path) -> int:
    """An exclusive ``flock`` on the folder's lock file (the file it still names: a lock
    taken on a file another process has just removed is retried)."""
    import fcntl

    path = folder / LOCKNAME
    while True:
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise StoreError(f"study folder {str(folder)!r}: cannot create its lock file "
                             f"({exc.strerror})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = 0
            with contextlib.suppress(OSError, ValueError):
                holder = int(os.read(fd, 32).decode().strip() or 0)
            os.close(fd)
            who = f"process {holder}" if holder else "another process"
            raise StoreError(f"study folder {str(folder)!r} is in use by another aeroshell "
                             f"study ({who} holds its lock {LOCKNAME}); wait for it to end or "
                             f"give another folder") from None
        try:
            same = os.path.samestat(os.fstat(fd), os.stat(path))
        except OSError:
            same = False
        if same:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, 0)
                os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
            return fd
        os.close(fd)  # removed by the previous holder while we waited: take the new file


def _clean(obj):
    """JSON-safe copy: non-finite floats become ``None`` (the store keeps valid JSON)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalar
        return _clean(obj.item())
    return obj


class Store:
    """The results of one study in ``folder/results.sqlite``.

    Parameters
    ----------
    folder
        The study folder; created if missing (its parent must exist).
    study
        ``Study.as_dict()`` of the study run into it. A store holding another study (another
        name or a changed definition) raises :class:`StoreError`.
    restart
        Discard the folder's results and definition and start again with ``study``.
    read_only
        Open for reading only (``aeroshell report``): no lock, nothing written, ``study``
        ignored (``None`` allowed); :attr:`definition` is the stored one.
    """

    def __init__(self, folder, study: dict | None, restart: bool = False,
                 read_only: bool = False) -> None:
        folder = Path(folder)
        self.path = folder / FILENAME
        self._db = None
        self._lock_fd = None
        if read_only:
            self._open_read_only()
            return
        if folder.exists() and not folder.is_dir():
            raise ValueError(f"study folder {str(folder)!r} exists and is not a folder")
        if not folder.parent.is_dir():
            raise ValueError(f"study folder {str(folder)!r}: its parent does not exist")
        folder.mkdir(exist_ok=True)
        self._lock_fd = _lock(folder)
        try:
            with _errors(self.path):
                self._db = sqlite3.connect(self.path, timeout=30.0)
                tables = {r[0] for r in self._db.execute(
                    "SELECT name FROM sqlite_master WHERE type='table'")}
                if tables and not {"study", "results"} <= tables:
                    raise KeyError(f"its tables are {', '.join(sorted(tables))}")
                self._db.execute("PRAGMA journal_mode=WAL")
                self._db.executescript(_SCHEMA)
                self._adopt(folder, study, restart)
        except BaseException:
            self.close()
            raise

    def _open_read_only(self) -> None:
        if not self.path.is_file():
            raise StoreError(f"{str(self.path.parent)!r} is not a study folder (no {FILENAME})")
        with _errors(self.path):
            uri = "file:" + self.path.resolve().as_posix().replace("?", "%3f").replace(
                "#", "%23") + "?mode=ro"
            self._db = sqlite3.connect(uri, uri=True, timeout=30.0)
            row = self._db.execute("SELECT value FROM study WHERE key='definition'").fetchone()
            if row is None:
                raise KeyError("no study definition")
            self.definition = json.loads(row[0])
            d = self.definition
            if (not isinstance(d, dict) or "name" not in d
                    or not all(isinstance(d.get(k, {}), dict) for k in ("fixed", "factors"))):
                raise TypeError("its definition is not a study")

    def _adopt(self, folder: Path, study: dict, restart: bool) -> None:
        version = aeroshell_version()
        new = {**_clean(study), "version": version}
        digest = definition_digest(study, version)
        stored = dict(self._db.execute("SELECT key, value FROM study").fetchall())
        if restart and stored:
            with self._db:
                self._db.execute("DELETE FROM results")
                self._db.execute("DELETE FROM study")
            stored = {}
        if not stored:
            with self._db:
                self._db.execute("INSERT INTO study VALUES ('name', ?)", (study["name"],))
                self._db.execute("INSERT INTO study VALUES ('definition', ?)", (json.dumps(new),))
                self._db.execute("INSERT INTO study VALUES ('digest', ?)", (digest,))
            self.definition = new
            return
        name = stored.get("name")
        if name != study["name"]:
            raise StoreError(f"study folder {str(folder)!r} holds study {name!r}, not "
                             f"{study['name']!r}: give another folder (or --restart to discard "
                             f"its results)")
        old = json.loads(stored["definition"])
        if stored.get("digest") == digest:
            self.definition = old
            return
        what = changes(old, new)
        if "digest" not in stored and not what:  # a store from before digests
            warnings.warn(f"study store {str(self.path)!r} predates definition digests; its "
                          f"stored definition matches, so it is resumed (aeroshell version "
                          f"{version} recorded)", stacklevel=2)
            with self._db:
                self._db.execute("INSERT OR REPLACE INTO study VALUES ('definition', ?)",
                                 (json.dumps(new),))
                self._db.execute("INSERT INTO study VALUES ('digest', ?)", (digest,))
            self.definition = new
            return
        raise StoreError(f"study folder {str(folder)!r} holds study {name!r} run with another "
                         f"definition ({'; '.join(what) or 'digest differs'}): give --restart "
                         f"to discard its results and start again, or another folder")

    def close(self) -> None:
        """Close the database (checkpointed, journal back to DELETE: no -wal/-shm left) and
        release the lock; the store is unusable afterwards."""
        db, self._db = self._db, None
        try:
            if db is not None:
                try:
                    if self._lock_fd is not None:  # the writer: fold the log into the file
                        db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
                        db.execute("PRAGMA journal_mode=DELETE")
                except sqlite3.Error:
                    pass  # another reader still has it open (it removes the log), or full
                finally:
                    db.close()
        finally:  # also when a Ctrl-C lands in the checkpoint: no lock file left behind
            fd, self._lock_fd = self._lock_fd, None
            if fd is not None:
                with contextlib.suppress(OSError):
                    os.unlink(self.path.parent / LOCKNAME)  # still held: nobody else has it
                os.close(fd)

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def recorded(self, status: str | None = None) -> set[str]:
        """Case ids with a row (of ``status`` if given)."""
        with _errors(self.path):
            if status is None:
                rows = self._db.execute("SELECT case_id FROM results").fetchall()
            else:
                rows = self._db.execute("SELECT case_id FROM results WHERE status=?",
                                        (status,)).fetchall()
        return {r[0] for r in rows}

    def check_cases(self, cases) -> None:
        """Refuse when a recorded case has other settings than the same case of ``cases``
        (a table level or a ``[[cases]]`` table changed under the same label)."""
        by_id = {c.case_id: c for c in cases}
        with _errors(self.path):
            rows = self._db.execute("SELECT case_id, settings FROM results").fetchall()
        for cid, settings in rows:
            c = by_id.get(cid)
            if c is None:
                continue
            old, new = json.loads(settings), _clean(c.settings)
            if old != new:
                raise StoreError(f"study folder {str(self.path.parent)!r}: the recorded case "
                                 f"{cid!r} was run with other settings ({_diff_table(old, new)}):"
                                 f" give --restart to discard its results and start again, or "
                                 f"another folder")

    def add(self, case, status: str, result: dict | None = None, error: str | None = None,
            seconds: float = 0.0, replace: bool = False) -> None:
        """Append the row of one finished case and commit it.

        Raises ``sqlite3.IntegrityError`` if the case is already recorded (unless
        ``replace``, used to retry a failed case); any other database error is a
        :class:`StoreError` naming the file.
        """
        if status not in ("ok", "failed"):
            raise ValueError(f"status must be 'ok' or 'failed', got {status!r}")
        verb = "INSERT OR REPLACE" if replace else "INSERT"
        row = (case.case_id, case.index, json.dumps(_clean(case.settings)), str(case.seed),
               status, None if result is None else json.dumps(_clean(result)), error,
               float(seconds), time.time())
        try:
            with self._db:
                self._db.execute(f"{verb} INTO results VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)", row)
        except sqlite3.IntegrityError:
            raise
        except sqlite3.Error as exc:
            raise StoreError(f"study store {str(self.path)!r}: {_reason(exc)}") from None

    def rows(self) -> list[dict]:
        """Every row, in case-index order, as dicts (``settings`` and ``result`` decoded)."""
        out = []
        with _errors(self.path):
            cur = self._db.execute("SELECT case_id, idx, settings, seed, status, result, "
                                   "error, seconds FROM results ORDER BY idx").fetchall()
            for cid, idx, settings, seed, status, result, error, seconds in cur:
                out.append({"case_id": cid, "index": idx, "settings": json.loads(settings),
                            "seed": int(seed), "status": status,
                            "result": None if result is None else json.loads(result),
                            "error": error, "seconds": seconds})
        return out

    def frame(self):
        """The rows as a pandas frame: one column per setting and per result key."""
        import pandas as pd

        flat = []
        for r in self.rows():
            row = {"case_id": r["case_id"], "index": r["index"], "status": r["status"],
                   "error": r["error"], "seconds": r["seconds"], "seed": r["seed"]}
            row.update(r["settings"] if isinstance(r["settings"], dict) else {})
            row.update(r["result"] if isinstance(r["result"], dict) else {})
            flat.append(row)
        return pd.DataFrame(flat)
