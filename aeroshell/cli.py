"""The ``aeroshell`` command line.

Each sub-command lives in its own module under :mod:`aeroshell.commands` and exposes
``add_parser(subparsers)`` and ``run(args) -> int``. Errors from bad input are
``ValueError`` (or :class:`aeroshell._parser.UsageError`); they are printed as one line and
the process exits with status 2, without a traceback and without writing a partial file.

Start-up rule: **command modules import only the standard library at module top** (and
``aeroshell.commands._args`` / ``_defaults``, which do too); ``add_parser`` uses only the
standard library (defaults shown in ``--help`` come from :mod:`aeroshell.commands._defaults`),
and everything else (numpy, trimesh, numba, pandas, meshcat, the project's packages) is
imported inside ``run`` and the functions it calls. Building the parser imports every module
listed in :data:`COMMANDS`, so one heavy import at a module top slows down every
``aeroshell --help``; ``tests/unit/test_cli_startup.py`` checks it.
"""

from __future__ import annotations

import sys

# Nothing else at the top: the Ctrl-C handler (:func:`main`) is installed a millisecond after
# the interpreter starts this module, so that a Ctrl-C during the imports that follow is an
# interrupt (exit 130, one line) rather than a KeyboardInterrupt traceback.

#: Sub-command modules, in the order ``aeroshell --help`` lists them.
COMMANDS = ["demo", "mesh", "aero", "trim", "areas", "calibrate", "view", "heat", "fly", "size",
            "study", "report"]


def build_parser(command: str | None = None):
    """The ``argparse`` parser of every sub-command (:mod:`aeroshell._parser`: defaults shown,
    no Sphinx markup, one-line errors, ``--version``); of ``command`` alone when it is one of
    :data:`COMMANDS` (what ``aeroshell COMMAND ...`` parses: its help, usage and errors are the
    same, and the other eleven modules are not imported, ~40 ms of every command's start)."""
    import importlib

    from aeroshell._parser import _Parser, _Version

    parser = _Parser(
        prog="aeroshell",
        description="Conceptual design of Mars entry vehicles (Steinfeldt et al., AIAA 2009).",
    )
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in [command] if command in COMMANDS else COMMANDS:
        module = importlib.import_module(f"aeroshell.commands.{name}")
        module.add_parser(sub)
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings as one line for a CLI user: ``aeroshell: warning: ...`` (no source line)."""
    print(f"aeroshell: warning: {message}", file=sys.stderr if file is None else file)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``aeroshell`` console script.

    Exit status 0 on success, 2 with one line ``aeroshell: error: ...`` for bad input or an
    output that cannot be written (any ``OSError``, naming the path), 130 on Ctrl-C (no
    traceback, no partial file; see :mod:`aeroshell.commands._interrupt`).
    """
    token = None
    try:  # a Ctrl-C from here on is an interrupt (the import below takes a few ms)
        from aeroshell.commands import _interrupt

        token = _interrupt.install(hard_exit=argv is None)
        if argv is None:
            _interrupt.quiet_trackers()
            _collect_less()
        rc = _main(argv)
        if argv is None and _interrupt.was_handled():  # Ctrl-C ended the live viewer:
            _exit_now(rc)  # everything is written; skip the slow interpreter teardown
        if argv is None:
            _finish(rc)  # the console's teardown, still under the Ctrl-C handler
        return rc
    except KeyboardInterrupt:
        return _interrupted(argv)
    except BaseException:
        handler = sys.modules.get("aeroshell.commands._interrupt")
        if handler is not None and handler.interrupted():  # e.g. a module left half-imported
            return _interrupted(argv)
        raise
    finally:
        handler = sys.modules.get("aeroshell.commands._interrupt")
        if handler is not None:
            handler.uninstall(token)


#: The console process's first-generation collection threshold (objects allocated between
#: collections; CPython's default 700). See :func:`_collect_less`.
GC_THRESHOLD = 20_000


def _collect_less() -> None:
    """Collect reference cycles less often in the console process: numpy, numba, scipy and
    pymoo make some 120 000 long-lived objects while they import, and at CPython's default
    threshold a command ran ~290 collections, two of them full, 0.10-0.20 s of ``size msl``
    (measured with ``gc.callbacks``; 10 collections and 0.05-0.09 s at this threshold). Garbage
    cycles are still collected, in larger batches; only the console's own process is
    changed (``main(argv)`` called from Python leaves its caller's settings alone)."""
    import gc

    _, g1, g2 = gc.get_threshold()
    gc.set_threshold(GC_THRESHOLD, g1, g2)


def _interrupted(argv) -> int:
    from aeroshell.commands import _interrupt

    _interrupt.uninstall(None)
    if argv is None:  # the console: no worker outlives the command, nor its scratch
        _interrupt.kill_workers()
        _interrupt.remove_temporaries()
    print("aeroshell: interrupted", file=sys.stderr)
    if argv is None:  # the console: end now, without waiting for worker threads
        _exit_now(130)
    return 130


def _finish(rc: int) -> None:
    """End the console process after a command that ran to its end, with the Ctrl-C handler
    still installed: a Ctrl-C during this teardown is an interrupt like any other (exit 130,
    one line), never a ``KeyboardInterrupt`` traceback from an exit handler.

    The worker pool is stopped first (:func:`aeroshell.sizing.executors.shutdown`: its idle workers
    are killed and its threads joined, ~0.1 s), then the interpreter's exit handlers run here (a
    Ctrl-C inside one is quiet, :func:`aeroshell.commands._interrupt._quiet_unraisable`, and
    seen afterwards), then the process ends without the interpreter's own slow teardown; every
    output was committed before the command returned.
    """
    import atexit

    from aeroshell.commands import _interrupt

    executors = sys.modules.get("aeroshell.sizing.executors")
    if executors is not None:
        executors.shutdown()
    atexit._run_exitfuncs()
    if _interrupt.interrupted():
        raise KeyboardInterrupt
    _exit_now(rc)


def _exit_now(rc: int) -> None:
    """Flush and end the console process at once (Ctrl-C: within a second, whatever the
    interpreter's teardown of numba, embree or zmq would take)."""
    import os

    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:  # noqa: BLE001 - a closed pipe
            pass
    os._exit(rc)


def _main(argv: list[str] | None) -> int:
    import warnings

    warnings.filterwarnings("ignore", message=".*zmq.eventloop.*")
    try:
        import aeroshell

        for error in (aeroshell.ARITHMETIC_ERROR, aeroshell.NUMBA_BLAS_ERROR):
            if error:
                raise ValueError(error)
        words = sys.argv[1:] if argv is None else argv
        parser = build_parser(words[0] if words else None)  # the command's parser only
        args = parser.parse_args(argv)
        if not getattr(args, "command", None):
            parser.print_help()
            return 2
        return int(args.run(args) or 0)
    except BrokenPipeError:  # output piped into e.g. `head`: not an error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except (ValueError, OSError, MemoryError) as exc:
        print(f"aeroshell: error: {_one_line(exc)}", file=sys.stderr)
        return 2


def _one_line(exc: BaseException) -> str:
    """The message of ``exc`` as one line (an OSError names its path)."""
    if isinstance(exc, MemoryError):
        return ("out of memory: the work is too large for this machine (see the work limits, "
                "AEROSHELL_MAX_FACES and AEROSHELL_MAX_WORK)")
    if isinstance(exc, OSError) and not isinstance(exc, ValueError) and exc.strerror:
        where = f"{exc.filename}: " if exc.filename else ""
        return f"{where}{exc.strerror}"
    text = str(exc).strip()
    return " ".join(text.split("\n")[0].split()) if text else type(exc).__name__


def console() -> int:
    """The console script: :func:`main` with warnings shown as one line each."""
    import warnings

    warnings.showwarning = _show_warning
    return main()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(console())
