"""The live viewer's command channel: only the process that started the server can change the
scene or the page overlay (a Unix socket in a 0700 folder, a per-session secret on every
request), and the text aeroshell puts in the page is escaped.

Before: the command socket was a loopback TCP port with no authentication, so any local process
could replace the overlay with raw HTML that the page then served (stored XSS on a shared host).
"""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
import urllib.request
from pathlib import Path

import pytest
from aeroshell.viewer import _meshcat as mc
from aeroshell.viewer import scene, views
from aeroshell.viewer.drawing import scene_commands
from aeroshell.viewer.server import NOT_AUTHORISED, LiveServer

zmq = pytest.importorskip("zmq")

pytestmark = pytest.mark.skipif(not os.path.isdir("/proc/self"),
                                reason="reads sockets and processes from Linux /proc")

INJECTED = "<script>window.pwned = 1</script><img src=x onerror=alert(1)>"


def _page(live: LiveServer) -> str:
    return urllib.request.urlopen(live.web_url, timeout=10).read().decode("utf-8")


def _foreign_request(url: str, frames: list[bytes]) -> bytes:
    """What any other local process could send: a fresh REQ socket, no secret."""
    ctx = zmq.Context()
    sock = ctx.socket(zmq.REQ)
    sock.setsockopt(zmq.LINGER, 0)
    sock.setsockopt(zmq.RCVTIMEO, 10_000)
    sock.setsockopt(zmq.SNDTIMEO, 10_000)
    try:
        sock.connect(url)
        sock.send_multipart(frames)
        return sock.recv()
    finally:
        sock.close(linger=0)
        ctx.term()


def _scene_messages(port: int) -> list[bytes]:
    """The scene a connecting browser receives (websocket messages)."""
    import asyncio

    from tornado.websocket import websocket_connect

    async def read() -> list[bytes]:
        ws = await websocket_connect(f"ws://127.0.0.1:{port}/")
        out = []
        try:
            while True:
                msg = await asyncio.wait_for(ws.read_message(), timeout=1.5)
                if msg is None:
                    break
                out.append(msg)
        except TimeoutError:
            pass
        finally:
            ws.close()
        return out

    return asyncio.run(read())


def _listening_tcp_ports(pid: int) -> set[int]:
    """TCP ports process ``pid`` listens on (its socket inodes in /proc/net/tcp{,6})."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            link = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:["):
            inodes.add(link[8:-1])
    ports = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not os.path.exists(table):
            continue
        for line in Path(table).read_text().splitlines()[1:]:
            f = line.split()
            if f[3] == "0A" and f[9] in inodes:  # state LISTEN
                ports.add(int(f[1].rsplit(":", 1)[1], 16))
    return ports


def _box_view(label: str) -> views.VehicleView:
    import numpy as np
    import trimesh

    body = trimesh.creation.box(extents=[2.0, 1.0, 1.0])
    body.apply_translation([1.0, 0.0, 0.0])
    cp = np.clip(-body.face_normals[:, 0], 0, None) * 1.8
    coeffs = {"CA": 1.4, "CY": 0.0, "CN": -0.1, "CD": 1.35, "CL": 0.4, "Cl": 0.0,
              "Cm": 0.05, "Cn": 0.0, "LD": 0.296, "CS": 0.0}
    return views.VehicleView(mesh=body, cp=cp, coefficients=coeffs, alpha_deg=-10.0,
                             reference_length=1.0, label=label, trim=None)


def test_the_command_channel_is_a_unix_socket_in_a_private_folder_and_no_tcp_port():
    with LiveServer(7400) as live:
        assert live.transport == "ipc" and live.zmq_url.startswith("ipc://")
        sock_path = live.zmq_url[len("ipc://"):]
        folder = os.path.dirname(sock_path)
        st = os.stat(folder)
        assert stat.S_IMODE(st.st_mode) == 0o700 and st.st_uid == os.getuid()
        assert stat.S_ISSOCK(os.stat(sock_path).st_mode)
        # the only TCP port the server listens on is the web page's
        assert _listening_tcp_ports(live.pid) == {live.port}
        # the secret is not on the server's command line (readable by every user in /proc)
        cmdline = Path(f"/proc/{live.pid}/cmdline").read_bytes()
        assert live._secret.hex().encode() not in cmdline
    assert not os.path.exists(folder), "the socket folder is removed when the server stops"


def test_a_foreign_local_client_cannot_change_the_overlay_or_the_scene():
    view = _box_view("owner's body")
    summary = scene_commands([view])
    with LiveServer(7420) as live:
        live.send(summary.commands)
        live.set_overlay(summary.overlay_html)
        before = _scene_messages(live.port)
        assert len(before) > 5

        forged = mc.set_object("/aeroshell/forged", mc.mesh_object(
            mc.face_coloured_geometry(view.mesh.vertices, view.mesh.faces[:1],
                                      [[1.0, 0.0, 0.0]])))
        attempts = [
            [b"aeroshell_overlay", b"", INJECTED.encode()],                   # the old protocol
            [os.urandom(32), b"aeroshell_overlay", b"", INJECTED.encode()],   # a guessed secret
            [b"set_object", b"/aeroshell/forged", mc.pack(forged)],
            [os.urandom(32), b"set_object", b"/aeroshell/forged", mc.pack(forged)],
            [os.urandom(32), b"delete", b"", b""],
            [b"get_scene"],
            [os.urandom(32)],
        ]
        for frames in attempts:
            assert _foreign_request(live.zmq_url, frames) == NOT_AUTHORISED, frames[:2]

        page = _page(live)
        assert "owner&#x27;s body" in page or "owner's body" in page
        assert "pwned" not in page and "onerror" not in page
        after = _scene_messages(live.port)
        assert after == before, "the scene a browser receives is unchanged"
        # the owner still drives the server
        live.set_overlay("<div id='aeroshell-info'>second</div>")
        assert "second" in _page(live)


def test_messages_from_a_websocket_client_never_reach_the_command_socket():
    # meshcat forwards a browser's message (a captured image) onto the command socket as a
    # reply; a local websocket client could then answer the owner's next request
    import asyncio

    from tornado.websocket import websocket_connect

    with LiveServer(7440) as live:
        async def send_garbage():
            ws = await websocket_connect(f"ws://127.0.0.1:{live.port}/")
            for _ in range(3):
                await ws.write_message(json.dumps({"data": "data:image/png;base64,bm90IG9r"}))
            await asyncio.sleep(0.5)
            ws.close()

        asyncio.run(send_garbage())
        live.set_overlay("<div>after the websocket client</div>")  # raises unless "ok"
        assert "after the websocket client" in _page(live)
        assert live.alive()


def test_a_server_started_without_the_secret_refuses_to_serve():
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    out = subprocess.run([sys.executable, "-m", "aeroshell.viewer.server", "--port", "7460"],
                         input=b"", capture_output=True, timeout=60, env=env)
    assert out.returncode == 3
    assert out.stdout.decode().strip() == ("error=the viewer server needs its session secret "
                                           "on stdin")


def test_overlay_text_is_escaped_in_the_live_and_the_static_page(tmp_path):
    view = _box_view(INJECTED)
    summary = scene_commands([view])
    assert "&lt;script&gt;" in summary.overlay_html and "<script" not in summary.overlay_html
    with LiveServer(7480) as live:
        live.send(summary.commands)
        live.set_overlay(summary.overlay_html)
        page = _page(live)
    assert "&lt;script&gt;window.pwned = 1&lt;/script&gt;" in page
    assert "<script>window.pwned" not in page and "<img src=x" not in page

    out = tmp_path / "page.html"
    scene.write_html([view], out, title=INJECTED)
    html = out.read_text(encoding="utf-8")
    assert "<script>window.pwned" not in html and "<img src=x" not in html
    assert "<title>&lt;script&gt;" in html


def test_flight_state_text_is_escaped_in_the_heads_up_display():
    import numpy as np
    from aeroshell.viewer.flight import FlightPlayback, hud_html

    text = ("t 0.0 s | entry", f"t 1.0 s | </script>{INJECTED}<!--")
    pb = FlightPlayback(time=np.array([0.0, 1.0]), alpha_deg=np.zeros(2), bank_deg=np.zeros(2),
                        text=text, rows=np.array([0, 1]), peak=1, peak_g=1.0, duration=10.0)
    hud = hud_html(pb)
    # the only script tags are the HUD's own, and no comment opens inside it
    assert hud.count("<script>") == 1 and hud.count("</script>") == 1
    assert "<!--" not in hud and "<img" not in hud
    data = hud.split("var aeroshell_flight = ", 1)[1].split(";\n", 1)[0]
    assert json.loads(data)["text"][1] == text[1]  # the state text itself is intact
