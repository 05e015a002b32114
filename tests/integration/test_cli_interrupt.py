"""Ctrl-C: any command stops within about a second, exit status 130, no traceback and no
partial file; the live viewer stops under load; the live server answers only its own Host."""

from __future__ import annotations

import http.client
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.request

import pytest
from aeroshell.viewer.server import LiveServer

#: Seconds allowed between SIGINT and exit. The design figure is 0.8 s (the watchdog's
#: deadline, measured 0.03-1.0 s under load); the margin is for a loaded CI machine.
STOP_WITHIN = 3.0

# 8 s on an idle 2-core AMD EPYC (Zen 4) with the numba cache warm (297 040 faces x 90 001
# conditions; the coarser 0.1 m / 0.005 deg sweep took 11 s on the Skylake kind and 3.2 s
# here), so that an interrupt 3.5 s in lands inside the sweep on either kind; over the
# default work limit, raised for it through AEROSHELL_MAX_WORK
LONG_SWEEP = ["aero", "sphere_cone_10m", "--max-edge", "0.05", "--alpha=-180:180:0.004",
              "--no-progress", "-o", "big.parquet"]
LONG_ENV = {**os.environ, "AEROSHELL_MAX_WORK": "100000000000"}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _files(d) -> list[str]:
    return sorted(str(p.relative_to(d)) for p in d.rglob("*"))


@pytest.mark.parametrize("delay", [0.4, 3.5], ids=["during-imports", "during-the-sweep"])
def test_ctrl_c_stops_a_long_run_at_once_with_no_file(tmp_path, delay):
    proc = subprocess.Popen([sys.executable, "-m", "aeroshell.cli", *LONG_SWEEP], cwd=tmp_path,
                            env=LONG_ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(delay)
        assert proc.poll() is None, "the sweep ended before the test could interrupt it"
        proc.send_signal(signal.SIGINT)
        t0 = time.monotonic()
        rc = proc.wait(timeout=30)
        elapsed = time.monotonic() - t0
        err = proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stdout.close()
        proc.stderr.close()
    assert rc == 130, err[-800:]
    assert "Traceback" not in err and err.strip().splitlines()[-1] == "aeroshell: interrupted"
    assert elapsed < STOP_WITHIN, f"stopped {elapsed:.2f} s after Ctrl-C"
    assert _files(tmp_path) == [], "a partial or temporary file was left"


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="checks processes with Linux /proc")
def test_live_viewer_stops_on_ctrl_c_under_load():
    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "aeroshell.cli", "view", "sphere_cone_10m", "--max-edge", "0.6",
         "--port", str(port), "--strict-port"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    stop = threading.Event()
    hits = [0]

    def hammer():
        while not stop.is_set():
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/static/main.min.js",
                                       timeout=2).read()
                hits[0] += 1
            except OSError:
                time.sleep(0.01)

    workers = [threading.Thread(target=hammer, daemon=True) for _ in range(4)]
    try:
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line or "serving http://" in line:
                break
        assert proc.poll() is None, proc.stderr.read()[-800:]
        for w in workers:
            w.start()
        while hits[0] < 8 and time.monotonic() < deadline:
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        t0 = time.monotonic()
        rc = proc.wait(timeout=20)
        elapsed = time.monotonic() - t0
    finally:
        stop.set()
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        err = proc.stderr.read()
        proc.stdout.close()
        proc.stderr.close()
    assert rc == 0 and "stopped the viewer server" in err and "Traceback" not in err
    assert elapsed < 2 * STOP_WITHIN, f"stopped {elapsed:.2f} s after Ctrl-C under load"
    with pytest.raises(OSError):  # nothing listens any more
        socket.create_connection(("127.0.0.1", port), timeout=1).close()


def _get(port: int, host: str, path: str = "/static/") -> int:
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    try:
        c.putrequest("GET", path, skip_host=True)
        c.putheader("Host", host)
        c.endheaders()
        r = c.getresponse()
        r.read()
        return r.status
    finally:
        c.close()


def test_live_server_answers_only_its_own_host_header():
    """DNS rebinding: a page at evil.example whose name resolves to 127.0.0.1 sends
    ``Host: evil.example``; the server refuses it (421) and every path with it."""
    with LiveServer(_free_port()) as live:
        port = live.port
        assert _get(port, f"127.0.0.1:{port}") == 200
        assert _get(port, f"localhost:{port}") == 200
        for forged in ("evil.example", f"evil.example:{port}", "127.0.0.1", f"127.0.0.1:{port+1}",
                       f"127.0.0.1.evil.example:{port}", ""):
            for path in ("/static/", "/static/main.min.js", "/"):
                assert _get(port, forged, path) == 421, (forged, path)
        # the scene websocket refuses a page of another origin
        from tornado.httpclient import HTTPClientError, HTTPRequest
        from tornado.ioloop import IOLoop
        from tornado.websocket import websocket_connect

        async def connect(origin):
            req = HTTPRequest(f"ws://127.0.0.1:{port}/", headers={"Origin": origin})
            ws = await websocket_connect(req)
            ws.close()

        IOLoop.current().run_sync(lambda: connect(f"http://127.0.0.1:{port}"))
        with pytest.raises(HTTPClientError, match="403"):
            IOLoop.current().run_sync(lambda: connect("http://evil.example"))
