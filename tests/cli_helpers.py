"""What the command-line tests share: run ``aeroshell`` in-process and hold an error to the
README's promise (one line ``aeroshell: error: ...``, exit status 2, no traceback)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from aeroshell import cli

ROOT = Path(__file__).resolve().parents[1]


def run(capsys, *argv):
    """``(exit status, stdout, stderr)`` of ``aeroshell ARGV``."""
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def one_line_error(rc, err, *words):
    """Assert the promise and that the line names each of ``words``; return the line."""
    assert rc == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("aeroshell: error:"), err
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def switch_error(variable: str, value: str) -> str:
    """The one-line error of ``aeroshell fly --help`` in a fresh interpreter whose start-up
    switch ``variable`` (an environment variable aeroshell reads as it is imported) is
    ``value``: held to the promise (:func:`one_line_error`, naming ``variable``) with nothing
    on stdout; returns the line."""
    env = {**os.environ, variable: value, "PYTHONPATH": str(ROOT)}
    r = subprocess.run([sys.executable, "-m", "aeroshell.cli", "fly", "--help"],
                       capture_output=True, text=True, env=env, cwd=ROOT, timeout=120)
    assert r.stdout == ""
    return one_line_error(r.returncode, r.stderr, variable)


def packaging_study(name: str, scales=(1.0, 0.8), max_edge: float = 1.5) -> str:
    """A small ``packaging`` study file (the 10 x 30 m ellipsled at 20 t, Newtonian, scaled
    photographically by ``scales``): seconds to run, for the command-line tests."""
    return (f'name = "{name}"\nevaluate = "packaging"\nseed = 3\n[fixed]\n'
            'model = "newtonian"\nentry_mass_t = 20\n[fixed.vehicle]\nlabel = "ellipsled"\n'
            'type = "Ellipsled"\nlength = 30.0\nwidth = 10.0\nnose_fineness = 1.2844\n'
            f'alpha_trim_deg = 35.0\nmax_edge = {max_edge!r}\n[factors]\n'
            f'scale = {list(scales)!r}\n')


class live_view:  # noqa: N801 - used as a context manager, like open()
    """``with live_view(argv) as (proc, url, lines):`` runs ``aeroshell ARGV`` (a live
    ``view``) in its own session, waits up to ``timeout`` s for its "serving http://..." line
    (``url`` None if it never came; ``lines`` the stdout read so far) and on leaving kills the
    session if the process still runs, and closes its pipes."""

    def __init__(self, argv, timeout: float = 60.0) -> None:
        self.argv, self.timeout = [str(a) for a in argv], timeout

    def __enter__(self):
        import subprocess
        import sys
        import time

        self.proc = subprocess.Popen([sys.executable, "-m", "aeroshell.cli", *self.argv],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                     start_new_session=True)
        url, lines = None, []
        deadline = time.monotonic() + self.timeout
        while url is None and time.monotonic() < deadline:
            line = self.proc.stdout.readline()
            if not line:
                break
            lines.append(line)
            if "serving http://" in line:
                url = line.split("serving ", 1)[1].split()[0]
        return self.proc, url, lines

    def __exit__(self, *exc) -> None:
        import os
        import signal

        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
        self.proc.stdout.close()
        self.proc.stderr.close()
