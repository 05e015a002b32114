"""The ``aeroshell`` command line.

Each sub-command lives in its own module under :mod:`aeroshell.commands` and exposes
``add_parser(subparsers)`` and ``run(args) -> int``. Errors from bad input are
``ValueError`` (or :class:`UsageError`); they are printed as one line and the process
exits with status 2, without a traceback and without writing a partial file.

Start-up rule: **command modules import only the standard library at module top** (and
``aeroshell.commands._args`` / ``_defaults``, which do too); ``add_parser`` uses only the
standard library (defaults shown in ``--help`` come from :mod:`aeroshell.commands._defaults`),
and everything else (numpy, trimesh, numba, pandas, meshcat, the project's packages) is
imported inside ``run`` and the functions it calls. Building the parser imports every module
listed in :data:`COMMANDS`, so one heavy import at a module top slows down every
``aeroshell --help``; ``tests/unit/test_cli_startup.py`` checks it.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
import warnings

#: Sub-command modules, in the order ``aeroshell --help`` lists them.
COMMANDS = ["demo", "mesh", "aero", "trim", "areas", "calibrate", "view", "heat", "fly", "size",
            "study", "report"]


class UsageError(ValueError):
    """Bad command-line input (exit status 2)."""


#: Sphinx roles of the docstrings that serve as descriptions (``:mod:`aeroshell.aero.flow```...).
_ROLE = re.compile(r":(?:py:)?(?:mod|func|class|data|meth|attr|exc|obj|ref|doc|const):"
                   r"`~?([^`<]*?)(?:\s*<[^`>]*>)?`")
#: A literal ````x````; when two or more spaces follow (a column of a flag table) the four
#: backquotes go into the spaces, so that the next column stays where it was.
_LITERAL = re.compile(r"``([^`]+)``( {2,})?")


def plain_text(text: str) -> str:
    """Help text without Sphinx markup: ``:mod:`aeroshell.aero.flow``` -> ``aeroshell.aero.flow``, a
    double- backquoted literal -> its text (the docstrings of the commands are their
    descriptions)."""
    text = _ROLE.sub(lambda m: m.group(1), text)
    return _LITERAL.sub(lambda m: m.group(1) + (m.group(2) + "    " if m.group(2) else ""), text)


def default_text(value) -> str:
    """A default as ``--help`` shows it: ``1.29``, ``-30:60:1``, ``inf``, ``a,b``."""
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, list | tuple):
        return ",".join(default_text(v) for v in value)
    return str(value)


def _shown(help_text: str, value) -> bool:
    """Whether an option's help already gives its default (``[x]``, ``default x``)."""
    t = re.escape(default_text(value))
    return re.search(rf"(\[|\[default:? |default:? |default is |= ){t}(\]|\)|,|;|\s|$)",
                     help_text) is not None


class _DefaultsShown:
    """Formatter mixin: every option with a default shows it (``[x]`` added to its help when
    the help does not already say it); flags (``store_true``), empty lists and hidden options
    are left alone."""

    def _get_help_string(self, action):
        text = action.help or ""
        d = action.default
        if (text == argparse.SUPPRESS or d is None or d is argparse.SUPPRESS
                or isinstance(d, bool) or (isinstance(d, list | tuple) and not d)
                or action.nargs == 0 or _shown(text, d)):
            return text
        return f"{text} [{default_text(d).replace('%', '%%')}]"  # help is a %-template


def _formatter(base: type) -> type:
    if issubclass(base, _DefaultsShown):
        return base
    return type(f"DefaultsShown{base.__name__}", (_DefaultsShown, base), {})


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs["formatter_class"] = _formatter(kwargs.get("formatter_class",
                                                          argparse.HelpFormatter))
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # one line, exit 2
        # main prints "aeroshell: error: ": name the sub-command only ("aero: argument ...")
        where = self.prog.split(" ", 1)[1] if " " in self.prog else ""
        opt = re.match(r"argument (-[^:/ ]+)", message)
        if opt and message.endswith("expected one argument"):  # maybe a value began with "-"
            message += (f" (a value that starts with '-' and is not a plain number needs the "
                        f"= form: {opt.group(1)}=VALUE)")
        raise UsageError(f"{where}: {message}" if where else message)

    def format_help(self) -> str:
        return plain_text(super().format_help())

    def format_usage(self) -> str:
        return plain_text(super().format_usage())


def version() -> str:
    """``aeroshell X.Y.Z``: the installed distribution's version."""
    from importlib import metadata

    try:
        return f"aeroshell {metadata.version('aeroshell')}"
    except metadata.PackageNotFoundError:  # pragma: no cover - a source tree, not installed
        return "aeroshell (not installed: version unknown)"


class _Version(argparse.Action):
    """``--version``: print ``aeroshell X.Y.Z`` and exit 0 (the version read only then)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help="print the version and exit"):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(version())
        parser.exit(0)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="aeroshell",
        description="Conceptual design of Mars entry vehicles (Steinfeldt et al., AIAA 2009).",
    )
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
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
    from aeroshell.commands import _interrupt

    token = _interrupt.install(hard_exit=argv is None)
    try:
        rc = _main(argv)
        if argv is None and _interrupt.was_handled():  # Ctrl-C ended the live viewer:
            _exit_now(rc)  # everything is written; skip the slow interpreter teardown
        return rc
    except KeyboardInterrupt:
        return _interrupted(argv)
    except BaseException:
        if _interrupt.interrupted():  # e.g. a module left half-imported by the Ctrl-C
            return _interrupted(argv)
        raise
    finally:
        _interrupt.uninstall(token)


def _interrupted(argv) -> int:
    from aeroshell.commands import _interrupt

    _interrupt.uninstall(None)
    print("aeroshell: interrupted", file=sys.stderr)
    if argv is None:  # the console: end now, without waiting for worker threads
        _exit_now(130)
    return 130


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
    warnings.filterwarnings("ignore", message=".*zmq.eventloop.*")
    try:
        parser = build_parser()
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
    warnings.showwarning = _show_warning
    return main()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(console())
