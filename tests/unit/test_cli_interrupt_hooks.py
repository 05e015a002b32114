"""A Ctrl-C raised where Python cannot pass it on (a C callback: llvmlite's object-cache hook
while numba writes its cache) is not printed as an "Exception ignored" traceback; any other
unraisable exception still is."""

from __future__ import annotations

import signal
import subprocess
import sys
from types import SimpleNamespace

from aeroshell.commands import _interrupt


def test_a_ctrl_c_in_a_callback_is_quiet_and_other_errors_are_not(capsys):
    original = sys.unraisablehook
    token = _interrupt.install()
    seen = []
    hook = seen.append
    try:
        assert sys.unraisablehook is _interrupt._quiet_unraisable
        _interrupt._state["unraisable"] = hook
        _interrupt._state["hits"] = 1
        ctrl_c = SimpleNamespace(exc_value=KeyboardInterrupt(), exc_type=KeyboardInterrupt)
        _interrupt._quiet_unraisable(ctrl_c)
        assert seen == []
        other = SimpleNamespace(exc_value=ValueError("x"), exc_type=ValueError)
        _interrupt._quiet_unraisable(other)
        assert seen == [other]
        _interrupt._state["hits"] = 0  # before any Ctrl-C a KeyboardInterrupt is not ours
        _interrupt._quiet_unraisable(ctrl_c)
        assert seen == [other, ctrl_c]
    finally:
        _interrupt._state["hits"] = 0
        _interrupt.uninstall(token)
    assert sys.unraisablehook is hook  # the hook it replaced is back
    sys.unraisablehook = original


def test_a_process_started_with_ctrl_c_ignored_keeps_ignoring_it():
    """``nohup`` or ``cmd &`` in a script start a command with SIGINT ignored: install()
    leaves it so (as the interpreter does), and the workers inherit it."""
    code = ("import signal; from aeroshell.commands import _interrupt; "
            "token = _interrupt.install(hard_exit=True); "
            "print(signal.getsignal(signal.SIGINT) is signal.SIG_IGN, token is signal.SIG_IGN)")
    ignored = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    assert ignored.stdout.split() == ["True", "True"], ignored.stderr
    default = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert default.stdout.split() == ["False", "False"], default.stderr
