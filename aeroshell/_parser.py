"""The command line's ``argparse`` parts (imported when the parser is built, not when
:mod:`aeroshell.cli` starts, so that its Ctrl-C handler is installed first): help text without
Sphinx markup, every default shown in ``--help``, one-line usage errors, ``--version``."""

from __future__ import annotations

import argparse
import re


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
