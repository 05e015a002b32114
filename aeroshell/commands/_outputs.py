"""One output discipline for every command: plan, check, write to temporary files, commit.

A command that writes files does it in two calls::

    from aeroshell.commands._outputs import plan_outputs

    def run(args):
        outputs = plan_outputs(args, inputs=[args.mesh, args.table])  # before any work
        ...                                   # validate the other options, estimate the work
        with outputs.commit():                # all outputs, or none
            mesh = build(...)                 # the work
            export(mesh, outputs["--output"]) # write to the temporary path of an option
            table.write(outputs.get("--csv")) # None when the option was not given

The promise, for every option that names an output:

1. **Checked before the work starts** (:func:`plan_outputs`): not empty; its folder exists and
   is a folder, or can be created in an existing folder; the output is not a folder (a file
   output) or not a file (a folder output); it is not also an input of the command, nor given
   twice; the folder is writable and its file system has space left. A failed check is a
   one-line :class:`OutputError` (a ``ValueError``: exit status 2) naming the option and path.
2. **Written to temporary files** next to their targets (hidden names ending in the target's
   suffix, so libraries that choose a format from the name still work). A folder output
   (``demo -o DIR``, ``mesh case --out-dir``) is a temporary staging folder
   (``outputs.folder("--output")``).
3. **Renamed together** at the end of the ``with`` block: every target is replaced, or — if a
   rename fails — the targets already replaced are restored. An exception or Ctrl-C inside the
   block removes every temporary file: no partial output, no lost file.
   A ``.csv`` output travels with its metadata sidecar (``pf.csv`` -> ``pf.csv.json``,
   :func:`aeroshell.geometry.files.sidecar_of`): a sidecar written beside the temporary CSV is
   renamed with it (both committed or neither), and a CSV written without one removes the target's
   old sidecar, which described another file. The sidecar counts as an output in step 1 (it
   must not be an input, nor a folder).
4. **Every OSError** inside the block (a full disk, a permission) becomes one line naming the
   path (the target's name, never the temporary one).

Which arguments are outputs: :data:`FILE_OUTPUTS` and :data:`FOLDER_OUTPUTS` list the
``argparse`` destinations the project uses (``output``, ``csv``, ``plot``, ``html``; ``out``,
``out_dir``, ``plot_dir``, ``output_dir``); a new command with another name passes
``files={"--my-option": args.x}`` or ``folders=...`` explicitly.
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
import shutil
import signal
import threading
from collections.abc import Iterable, Iterator
from pathlib import Path

from aeroshell.commands import _interrupt
from aeroshell.geometry.files import has_sidecar, sidecar_of

#: argparse destinations that name an output file, and the option the user typed.
FILE_OUTPUTS = {"output": "--output", "csv": "--csv", "plot": "--plot", "html": "--html"}
#: argparse destinations that name an output folder (``fly --plot DIR`` and ``size -o DIR``
#: use ``dest="plot_dir"`` and ``dest="output_dir"``: their option names are files elsewhere).
FOLDER_OUTPUTS = {"out": "--out", "out_dir": "--out-dir", "plot_dir": "--plot",
                  "output_dir": "--output"}

_TAG = ".aeroshell-"


class OutputError(ValueError):
    """An output that cannot be written (exit status 2, one line)."""


def _same(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return os.path.abspath(a) == os.path.abspath(b)


def _exists(p: Path) -> bool:
    try:
        return p.exists()
    except (OSError, ValueError):
        return False


def _existing_ancestor(p: Path) -> Path:
    q = p
    while not q.exists():
        if q.parent == q:
            break
        q = q.parent
    return q


def _check_folder_writable(option: str, path: Path, folder: Path) -> None:
    anc = _existing_ancestor(folder)
    if not anc.is_dir():
        raise OutputError(f"{option} {str(path)!r}: {str(anc)!r} is a file, not a folder")
    if not os.access(anc, os.W_OK | os.X_OK):
        raise OutputError(f"{option} {str(path)!r}: folder {str(anc)!r} is not writable")
    with contextlib.suppress(OSError):
        st = os.statvfs(anc)
        if st.f_bfree == 0 or (st.f_bavail == 0 and os.geteuid() != 0):
            raise OutputError(f"{option} {str(path)!r}: no space left on the file system of "
                              f"{str(anc)!r}")


class Outputs:
    """The planned outputs of one command (see the module notes). Create with
    :func:`plan_outputs`."""

    def __init__(self, files: dict[str, Path], folders: dict[str, Path]):
        self.files = files
        self.folders = folders
        self._tmp: dict[str, Path] = {}
        self._created: list[Path] = []
        self._open = False

    # ------------------------------------------------------------------ access
    def __bool__(self) -> bool:
        return bool(self.files or self.folders)

    def target(self, option: str) -> Path | None:
        """The final path of ``option`` (``None`` when it was not given)."""
        return self.files.get(option, self.folders.get(option))

    def __getitem__(self, option: str) -> Path:
        if option not in self.files and option not in self.folders:
            raise KeyError(option)
        if not self._open:
            raise RuntimeError("outputs are written inside `with outputs.commit():`")
        return self._tmp[option]

    def get(self, option: str) -> Path | None:
        """The temporary path to write for ``option``, or ``None`` when it was not given."""
        if option not in self.files and option not in self.folders:
            return None
        return self[option]

    def write_bytes(self, option: str, data: bytes) -> None:
        """Write ``data`` to the temporary file of ``option``. An OSError that names no file
        (a full disk met by ``write`` or by the flush at close) is given the temporary's
        name, so that the one-line message names the target."""
        tmp = self[option]
        try:
            tmp.write_bytes(data)
        except OSError as exc:
            if exc.filename is None:
                raise OSError(exc.errno, exc.strerror or str(exc), str(tmp)) from None
            raise

    def folder(self, option: str) -> Path:
        """The temporary staging folder of a folder output."""
        if option not in self.folders:
            raise KeyError(option)
        return self[option]

    # ------------------------------------------------------------------ commit
    @contextlib.contextmanager
    def commit(self) -> Iterator[Outputs]:
        """Temporary files for the block; rename them all onto their targets at its end."""
        try:
            self._make_temporaries()
            self._open = True
            yield self
            self._open = False
            with _signals_held():
                self._rename_all()
        except OSError as exc:
            with _signals_held():
                self._cleanup()
            raise OutputError(self._describe(exc)) from None
        except BaseException:
            with _signals_held():
                self._cleanup()
            raise
        finally:
            self._open = False
            _interrupt.forget([*self._tmp.values(),
                               *(sidecar_of(self._tmp[o]) for o, p in self.files.items()
                                 if o in self._tmp and has_sidecar(p))])

    def _mkdirs(self, folder: Path) -> None:
        missing = []
        q = folder
        while not q.exists():
            missing.append(q)
            q = q.parent
        for d in reversed(missing):
            d.mkdir()
            self._created.append(d)

    def _make_temporaries(self) -> None:
        token = secrets.token_hex(4)
        for opt, p in self.files.items():
            self._mkdirs(p.parent)
            tmp = p.parent / f".{p.name}{_TAG}{token}{p.suffix}"
            _interrupt.remember([tmp, sidecar_of(tmp)] if has_sidecar(p) else [tmp])
            tmp.touch(exist_ok=False)
            self._tmp[opt] = tmp
        for opt, p in self.folders.items():
            self._mkdirs(p.parent)
            tmp = p.parent / f".{p.name}{_TAG}{token}"
            _interrupt.remember([tmp])
            tmp.mkdir()
            self._tmp[opt] = tmp

    def _pairs(self) -> list[tuple[Path | None, Path]]:
        """(temporary, final) file pairs to rename, folders' contents included; a temporary
        ``None`` removes the final file (the old sidecar of a CSV written without one)."""
        pairs: list[tuple[Path | None, Path]] = []
        for o, p in self.files.items():
            if has_sidecar(p):
                side = sidecar_of(self._tmp[o])
                if side.exists():
                    pairs.append((side, sidecar_of(p)))
                elif sidecar_of(p).is_file():
                    pairs.append((None, sidecar_of(p)))
            pairs.append((self._tmp[o], p))
        for opt, final in self.folders.items():
            stage = self._tmp[opt]
            if not final.exists():
                pairs.append((stage, final))  # the whole folder, one rename
                continue
            for f in sorted(stage.rglob("*")):
                if f.is_file():
                    pairs.append((f, final / f.relative_to(stage)))
        return pairs

    def _rename_all(self) -> None:
        token = secrets.token_hex(4)
        done: list[tuple[Path, Path | None]] = []
        try:
            for tmp, final in self._pairs():
                if final.is_dir() and (tmp is None or not tmp.is_dir()):
                    raise OutputError(f"cannot write {final}: it is a folder")
                self._mkdirs(final.parent)
                backup = None
                if final.exists() and (tmp is None or not tmp.is_dir()):
                    backup = final.parent / f".{final.name}{_TAG}backup-{token}"
                    try:
                        os.link(final, backup)
                    except OSError:
                        shutil.copy2(final, backup)
                if tmp is None:
                    final.unlink()
                else:
                    os.replace(tmp, final)
                done.append((final, backup))
        except BaseException:
            for final, backup in reversed(done):
                with contextlib.suppress(OSError):
                    if backup is not None:
                        os.replace(backup, final)
                    elif not final.exists():
                        pass
                    elif final.is_dir():
                        shutil.rmtree(final)
                    else:
                        final.unlink()
            raise
        for _, backup in done:
            if backup is not None:
                with contextlib.suppress(OSError):
                    backup.unlink()
        for stage in (self._tmp[o] for o in self.folders):
            if stage.exists():
                shutil.rmtree(stage, ignore_errors=True)
        self._created.clear()

    def _cleanup(self) -> None:
        for tmp in self._tmp.values():
            with contextlib.suppress(OSError):
                if tmp.is_dir():
                    shutil.rmtree(tmp)
                elif tmp.exists():
                    tmp.unlink()
        # sibling temporaries of libraries that write through aeroshell.geometry.files.atomic_path
        for p in self.files.values():
            with contextlib.suppress(OSError):
                for pattern in (f".{p.name}{_TAG}*", f"..{p.name}{_TAG}*"):
                    for stray in p.parent.glob(pattern):
                        stray.unlink()
        for d in reversed(self._created):
            with contextlib.suppress(OSError):
                d.rmdir()
        self._created.clear()

    def _describe(self, exc: OSError) -> str:
        reason = exc.strerror or errno.errorcode.get(exc.errno or 0, "") or str(exc)
        names = {str(t): str(self.target(o)) for o, t in self._tmp.items()}
        filename = str(exc.filename) if exc.filename else None
        if filename is not None:
            base = os.path.basename(filename)
            for tmp, final in names.items():
                if filename.startswith(tmp + os.sep):  # inside a staging folder
                    rel = os.path.relpath(filename, tmp)
                    parts = [x for x in Path(rel).parts if not x.startswith(".")]
                    where = os.path.join(final, *parts) if parts else final
                    return f"cannot write {where}: {reason}"
                if (filename == tmp
                        or os.path.basename(tmp) in base  # a library's temporary of ours
                        or base.startswith("." + os.path.basename(final) + _TAG)):
                    return f"cannot write {final}: {reason}"
            return f"{filename}: {reason}"
        targets = ", ".join(str(p) for p in [*self.files.values(), *self.folders.values()])
        if targets:
            return f"cannot write {targets}: {reason}"
        return reason


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT while the outputs are renamed (a rename phase is never cut in half)."""
    main = threading.current_thread() is threading.main_thread()
    if main and hasattr(signal, "pthread_sigmask"):
        old = signal.pthread_sigmask(signal.SIG_BLOCK,
                                     {signal.SIGINT, signal.SIGTERM, signal.SIGALRM})
        try:
            yield
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
    else:  # pragma: no cover
        yield


def _path(option: str, value, kind: str = "file") -> Path:
    text = str(value)
    if text.strip() == "":
        raise OutputError(f"{option} must name a {kind}, got an empty string")
    if "\x00" in text:
        raise OutputError(f"{option} must be a path without NUL characters, got {text!r}")
    if len(os.fsencode(text)) > 4000 or any(len(os.fsencode(c)) > 255 for c in Path(text).parts):
        raise OutputError(f"{option} path is too long: {text[:40]!r}...")
    return Path(text)


def _with_sidecar(p: Path) -> list[Path]:
    """The files an output ``p`` writes: itself and, for a CSV, its metadata sidecar."""
    return [p, sidecar_of(p)] if has_sidecar(p) else [p]


def plan_outputs(
    args=None,
    inputs: Iterable = (),
    *,
    files: dict[str, object] | None = None,
    folders: dict[str, object] | None = None,
    suffixes: dict[str, tuple[str, ...]] | None = None,
) -> Outputs:
    """Check every output path of a command before its work starts (see the module notes).

    Parameters
    ----------
    args
        The parsed arguments; the outputs are read from :data:`FILE_OUTPUTS` and
        :data:`FOLDER_OUTPUTS` destinations present in it (``None`` values are skipped).
    inputs
        Paths (or names) the command reads; an output that is one of them is refused. An
        input with a ``why`` attribute (:class:`aeroshell.case_schema.NamedInput`: a file a
        case names) says it in the message.
    files, folders
        ``{option: path}`` outputs given explicitly (added to those found in ``args``).
    suffixes
        ``{option: (".csv", ...)}``: the file suffixes an option accepts.

    Raises
    ------
    OutputError
        One line naming the option and the path.
    """
    fs: dict[str, object] = {}
    ds: dict[str, object] = {}
    if args is not None:
        for dest, opt in FILE_OUTPUTS.items():
            if getattr(args, dest, None) is not None:
                fs[opt] = getattr(args, dest)
        for dest, opt in FOLDER_OUTPUTS.items():
            if getattr(args, dest, None) is not None:
                ds[opt] = getattr(args, dest)
    fs.update({k: v for k, v in (files or {}).items() if v is not None})
    ds.update({k: v for k, v in (folders or {}).items() if v is not None})
    # an input may say why it is one (``why``: a file a case names, and the key)
    whys = {str(i): getattr(i, "why", "") for i in inputs if i is not None}
    in_paths = [Path(str(i)) for i in inputs
                if i is not None and str(i).strip() and "\x00" not in str(i)]
    in_paths = [p for p in in_paths if _exists(p)]

    def _because(i: Path) -> str:
        why = whys.get(str(i), "")
        return f" ({why})" if why else ""

    out_files = {opt: _path(opt, v) for opt, v in fs.items()}
    out_folders = {opt: _path(opt, v, "folder") for opt, v in ds.items()}
    for opt, p in out_files.items():
        allowed = (suffixes or {}).get(opt)
        if allowed and not p.name.lower().endswith(tuple(s.lower() for s in allowed)):
            names = list(allowed)
            listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]
            raise OutputError(f"{opt} must end in {listed}, got {str(p)!r}")
        if p.name in ("", ".", ".."):
            raise OutputError(f"{opt} must name a file, got {str(p)!r}")
        if p.is_dir():
            raise OutputError(f"{opt} {str(p)!r} is a folder; give a file name")
        if p.exists() and not p.is_file():
            raise OutputError(f"{opt} {str(p)!r} exists and is not a regular file")
        side = sidecar_of(p)
        if has_sidecar(p) and side.exists() and not side.is_file():
            raise OutputError(f"{opt} {str(p)!r}: its metadata sidecar {str(side)!r} exists "
                              "and is not a regular file")
        _check_folder_writable(opt, p, p.parent)
    for opt, p in out_folders.items():
        if p.exists() and not p.is_dir():
            raise OutputError(f"{opt} {str(p)!r} is a file, not a folder")
        if p.exists() and not os.access(p, os.W_OK | os.X_OK):
            raise OutputError(f"{opt} {str(p)!r}: folder is not writable")
        _check_folder_writable(opt, p, p.parent)
    # an input CSV is read with its sidecar, an output CSV written with its own: all count
    in_sides = [sidecar_of(i) for i in in_paths if has_sidecar(i)]
    in_paths += [s for s in in_sides if _exists(s)]
    for opt, p in out_files.items():
        for q in _with_sidecar(p):
            for i in in_paths:
                if _same(q, i):
                    what = "" if q == p else f" (its metadata sidecar {str(q)!r})"
                    raise OutputError(f"{opt} {str(p)!r}{what} is also an input of this "
                                      f"command{_because(i)}; write to another file")
    seen: dict[str, str] = {}
    for opt, p in out_files.items():
        for q in _with_sidecar(p):
            key = os.path.abspath(q)
            if key in seen:
                raise OutputError(f"{opt} and {seen[key]} name the same file {str(q)!r}")
            seen[key] = opt
    for opt, p in out_folders.items():
        for i in in_paths:
            if _same(p, i):
                raise OutputError(f"{opt} {str(p)!r} is also an input of this command"
                                  f"{_because(i)}")
    return Outputs(out_files, out_folders)
