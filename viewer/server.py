"""Live mode: a meshcat server on loopback, run as a child process we own and stop.

``python -m aeroshell.viewer.server`` is the server process (meshcat's ZMQ-to-websocket bridge,
bound to 127.0.0.1 only). :class:`LiveServer` starts it, sends it a scene and stops it:

>>> with LiveServer(port=7000) as live:                     # doctest: +SKIP
...     live.send(summary.commands)
...     print(live.web_url)
...     live.serve_forever()                                 # until Ctrl-C

Why not ``meshcat.Visualizer``: its server listens on every interface, its ``close()`` is
broken (the server process is left running) and its ``wait()`` blocks. Here the web server
binds 127.0.0.1, the process is ended by its id (terminate, then kill after a grace period),
and the server also exits by itself when its parent process goes away, so no orphan remains
even if the parent is killed.

The command channel (what changes the scene and the page overlay) is reachable by the owning
process only:

- it is a ZMQ ``ipc://`` (Unix domain) socket inside a fresh temporary folder of mode 0700
  (``tempfile.mkdtemp``), not a loopback TCP port that every local user can connect to; where
  ``ipc://`` is not available (or the path is too long for a Unix socket) it falls back to
  ``tcp://127.0.0.1:*``, said in :attr:`LiveServer.transport`;
- every request carries a per-session secret (32 random bytes, ``secrets.token_bytes``) that
  the parent hands the server on its stdin (never on the command line, which other users can
  read in ``/proc``); a request without it is answered ``error: not authorised`` and changes
  nothing (compared with ``hmac.compare_digest``);
- only the scene commands (``set_object``, ``set_transform``, ``set_property``,
  ``set_animation``, ``delete``) and the overlay are accepted; meshcat's ``get_scene``,
  ``wait``, ``url`` and ``capture_image`` are refused, and messages a websocket client sends
  are ignored (meshcat would answer them on the command socket).

The web page stays readable by any local process (it is a loopback page, read-only); the
overlay text aeroshell puts in it is escaped where it is built (:mod:`aeroshell.viewer.drawing`,
:mod:`aeroshell.viewer.flight`).
"""

from __future__ import annotations

import contextlib
import os
import secrets
import selectors
import shutil
import subprocess
import sys
import tempfile
import time

from aeroshell.checks import validate

__all__ = ["LiveServer", "PortInUseError", "DEFAULT_PORT", "LOOPBACK"]

#: First port tried by live mode (meshcat's usual web port).
DEFAULT_PORT = 7000
#: Number of consecutive ports tried when the requested one is in use.
PORT_ATTEMPTS = 20
#: The only address the live server listens on.
LOOPBACK = "127.0.0.1"
#: Longest path of a Unix domain socket (``sun_path`` is 108 bytes on Linux, 104 on macOS).
IPC_PATH_MAX = 100
#: Commands the server accepts from its owner (meshcat's scene commands and the overlay).
SCENE_COMMANDS = ("set_object", "set_transform", "set_property", "set_animation", "delete")
OVERLAY_COMMAND = "aeroshell_overlay"
#: Reply to a request without the session secret.
NOT_AUTHORISED = b"error: not authorised"


class PortInUseError(ValueError):
    """No free port in the range tried."""


class LiveServer:
    """A meshcat server child process on loopback.

    Parameters
    ----------
    port : int
        First web port tried; if it is in use the next ones are tried (``PORT_ATTEMPTS``),
        and :attr:`note` says which port was taken instead.
    fallback : bool
        When False, a busy ``port`` is an error (:class:`PortInUseError`) instead.
    timeout : float
        Seconds to wait for the server to start (s).
    """

    def __init__(self, port: int = DEFAULT_PORT, *, fallback: bool = True,
                 timeout: float = 20.0):
        self.requested_port = validate.integer("port", port, 1, 65535)
        attempts = PORT_ATTEMPTS if fallback else 1
        env = dict(os.environ)
        # the folder that holds the aeroshell package (a checkout's root, or site-packages):
        # not this file's grandparent, which in a wheel is the aeroshell package itself
        top = sys.modules[__package__.partition(".")[0]]
        root = os.path.dirname(os.path.dirname(os.path.abspath(top.__file__)))
        env["PYTHONPATH"] = root + os.pathsep + env.get("PYTHONPATH", "")
        env["PYTHONWARNINGS"] = "ignore"
        self._secret = secrets.token_bytes(32)
        #: 0700 folder of the command socket (removed by :meth:`stop`).
        self.socket_dir = tempfile.mkdtemp(prefix="aeroshell-viewer-")
        self._socket = None
        self.process = subprocess.Popen(
            [sys.executable, "-u", "-m", "aeroshell.viewer.server",
             "--port", str(self.requested_port),
             "--attempts", str(attempts), "--parent", str(os.getpid()),
             "--socket-dir", self.socket_dir],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, stdin=subprocess.PIPE,
            env=env, start_new_session=True,
        )
        self.pid = self.process.pid
        try:
            with contextlib.suppress(BrokenPipeError):
                self.process.stdin.write(self._secret.hex().encode("ascii") + b"\n")
                self.process.stdin.close()
            info = self._read_startup(timeout)
            #: Address of the command channel (``ipc://...`` or, as a fallback, loopback TCP).
            self.zmq_url = info["zmq_url"]
            self.web_url = info["web_url"]
            self.port = int(info["port"])
            self._connect()
        except BaseException:
            self.stop()
            raise

    @property
    def transport(self) -> str:
        """``"ipc"`` (a Unix socket in a 0700 folder) or ``"tcp"`` (loopback fallback)."""
        return self.zmq_url.split("://", 1)[0]

    @property
    def note(self) -> str:
        """One line when the requested port was busy, else empty."""
        if self.port == self.requested_port:
            return ""
        return f"port {self.requested_port} is in use; serving on port {self.port} instead"

    def _read_startup(self, timeout: float) -> dict:
        info: dict = {}
        sel = selectors.DefaultSelector()
        sel.register(self.process.stdout, selectors.EVENT_READ)
        deadline = time.monotonic() + timeout
        buf = b""
        try:
            while "web_url" not in info:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise RuntimeError(f"the viewer server did not start within {timeout:g} s")
                if not sel.select(timeout=min(left, 0.5)):
                    if self.process.poll() is not None:
                        break
                    continue
                chunk = os.read(self.process.stdout.fileno(), 4096)
                if not chunk:
                    break
                buf += chunk
                while b"\n" in buf:
                    line, buf = buf.split(b"\n", 1)
                    key, _, value = line.decode("utf-8", "replace").strip().partition("=")
                    if key == "error":
                        raise PortInUseError(value)
                    if value:
                        info[key] = value
        finally:
            sel.close()
        if "web_url" not in info:
            code = self.process.poll()
            raise RuntimeError(f"the viewer server exited before starting (exit status {code})")
        return info

    def _connect(self) -> None:
        import zmq

        self._context = zmq.Context.instance()
        sock = self._context.socket(zmq.REQ)
        sock.setsockopt(zmq.LINGER, 0)
        sock.setsockopt(zmq.RCVTIMEO, 30_000)
        sock.setsockopt(zmq.SNDTIMEO, 30_000)
        sock.connect(self.zmq_url)
        self._socket = sock

    def send(self, commands) -> None:
        """Send lowered meshcat commands (see :mod:`aeroshell.viewer._meshcat`) to the scene."""
        from aeroshell.viewer import _meshcat as mc

        for cmd in commands:
            self._request(cmd["type"], cmd["path"], mc.pack(cmd))

    def set_overlay(self, html: str) -> None:
        """HTML shown over the live page (condition, coefficients, Cp range).

        ``html`` is put in the page as it is: any text in it must already be escaped (the
        overlays of :mod:`aeroshell.viewer.drawing` and :mod:`aeroshell.viewer.flight` are).
        """
        self._request(OVERLAY_COMMAND, "", html.encode("utf-8"))

    def _request(self, kind: str, path: str, data: bytes) -> None:
        self._socket.send_multipart(
            [self._secret, kind.encode("utf-8"), path.encode("utf-8"), data])
        reply = self._socket.recv()
        if reply != b"ok":
            raise RuntimeError(f"viewer server refused a command: {reply[:80]!r}")

    def alive(self) -> bool:
        """True while the server process runs."""
        return self.process.poll() is None

    def serve_forever(self, poll: float = 0.5) -> None:
        """Block until the server process ends or Ctrl-C (``KeyboardInterrupt`` propagates)."""
        while self.alive():
            time.sleep(poll)

    def stop(self, grace: float = 2.0) -> None:
        """Stop the server process (terminate, then kill its process group after ``grace`` s)
        and reap it. Bounded: returns within about ``2 grace`` s on a loaded machine too."""
        if self._socket is not None:
            with contextlib.suppress(Exception):
                self._socket.close(linger=0)
            self._socket = None
        proc = self.process
        if proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                proc.terminate()
            try:
                proc.wait(timeout=grace)
            except subprocess.TimeoutExpired:
                # the server leads its own session (start_new_session): its group is its pid
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    os.killpg(proc.pid, 9)
                with contextlib.suppress(ProcessLookupError):
                    proc.kill()
                with contextlib.suppress(subprocess.TimeoutExpired):
                    proc.wait(timeout=grace)
        for stream in (proc.stdout, proc.stdin):
            if stream is not None:
                with contextlib.suppress(Exception):
                    stream.close()
        shutil.rmtree(self.socket_dir, ignore_errors=True)

    def __enter__(self) -> LiveServer:
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


# --------------------------------------------------------------------------- server process


def _serve(port: int, attempts: int, parent: int, socket_dir: str | None = None,
           secret: bytes = b"") -> int:  # pragma: no cover - child process
    import hmac
    import signal
    import warnings

    warnings.simplefilter("ignore")
    import tornado.ioloop
    import tornado.web
    from meshcat.servers import zmqserver

    class Misdirected(tornado.web.RequestHandler):
        """Any request whose Host header is not this server's loopback address: 421."""

        def prepare(self):
            self.set_status(421, "Misdirected Request")
            self.finish("misdirected request: this aeroshell viewer answers only "
                        f"http://{LOOPBACK}:{self.application.bound_port}/\n")

    class LoopbackApp(tornado.web.Application):
        """Listens on loopback only, and answers only requests that name it in their Host
        header (``127.0.0.1:PORT`` or ``localhost:PORT``): a web page that reaches the port
        through a DNS name rebound to 127.0.0.1 sends its own name and gets 421."""

        bound_port = None

        def listen(self, port, address=None, **kwargs):  # always loopback
            self.bound_port = int(port)
            return super().listen(port, address=LOOPBACK, **kwargs)

        def find_handler(self, request, **kwargs):
            if not _host_allowed(request.headers.get("Host"), self.bound_port):
                return self.get_handler_delegate(request, Misdirected)
            return super().find_handler(request, **kwargs)

    class LoopbackWebSocket(zmqserver.WebSocketHandler):
        def check_origin(self, origin):  # only pages served by this server
            return _origin_allowed(origin, self.application.bound_port)

        def on_message(self, message):
            # meshcat forwards a client's message (a captured image) onto the command socket,
            # as if it were the reply to a request: any websocket client could answer the
            # owner's request or break the socket's state. Nothing here asks for images.
            return

    class PageHandler(tornado.web.RequestHandler):
        """The meshcat page, with the aeroshell overlay injected."""

        def initialize(self, bridge):
            self.bridge = bridge

        def get(self):
            path = os.path.join(zmqserver.VIEWER_ROOT, zmqserver.VIEWER_HTML)
            with open(path, encoding="utf-8") as f:
                page = f.read()
            overlay = getattr(self.bridge, "aeroshell_overlay", "")
            page = page.replace("<title>MeshCat</title>", "<title>aeroshell</title>")
            page = page.replace("</body>", overlay + "\n</body>", 1)
            self.set_header("Cache-Control", "no-store")
            self.write(page)

    class Bridge(zmqserver.ZMQWebSocketBridge):
        def make_app(self):
            return LoopbackApp([
                (r"/static/?", PageHandler, {"bridge": self}),
                (r"/static/index\.html", PageHandler, {"bridge": self}),
                (r"/static/(.*)", zmqserver.StaticFileHandlerNoCache,
                 {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML}),
                (r"/", LoopbackWebSocket, {"bridge": self}),
            ])

        def handle_zmq(self, frames):
            if len(frames) != 4 or not hmac.compare_digest(frames[0], secret):
                self.zmq_socket.send(NOT_AUTHORISED)
                return
            kind = frames[1].decode("utf-8", "replace")
            if kind == OVERLAY_COMMAND:
                try:
                    self.aeroshell_overlay = frames[3].decode("utf-8")
                except UnicodeDecodeError:
                    self.zmq_socket.send(b"error: the overlay is not UTF-8")
                    return
                self.zmq_socket.send(b"ok")
            elif kind in SCENE_COMMANDS:
                super().handle_zmq(frames[1:])
            else:
                self.zmq_socket.send(b"error: unrecognised command")

        def setup_zmq(self, url):
            out = super().setup_zmq(url)
            opened.append(out[0])
            return out

    import socket

    import zmq

    if len(secret) < 16:
        print("error=the viewer server needs its session secret on stdin", flush=True)
        return 3
    ipc = _ipc_endpoint(socket_dir)
    opened: list = []
    bridge = None
    for p in range(port, min(port + attempts, 65536)):
        probe = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((LOOPBACK, p))  # fails when anyone listens on p (any address)
        except OSError:
            continue
        finally:
            probe.close()
        for url in ([ipc] if ipc else []) + [f"tcp://{LOOPBACK}:*"]:
            try:
                bridge = Bridge(zmq_url=url, host=LOOPBACK, port=p)
                break
            except zmq.ZMQError:
                # no ipc transport here: fall back to loopback TCP (the secret still guards it)
                while opened:
                    opened.pop().close(linger=0)
                continue
            except OSError:  # the web port was taken meanwhile: next port
                while opened:
                    opened.pop().close(linger=0)
                break
        if bridge is not None:
            break
    if bridge is None:
        last = min(port + attempts, 65536) - 1
        span = f"{port}" if last == port else f"{port}-{last}"
        print(f"error=port {span} in use on {LOOPBACK}; choose another with --port", flush=True)
        return 3
    zmq_url = bridge.zmq_socket.getsockopt(zmq.LAST_ENDPOINT).decode("utf-8")
    print(f"zmq_url={zmq_url}", flush=True)
    print(f"port={bridge.fileserver_port}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)

    loop = tornado.ioloop.IOLoop.current()

    def end():  # at once: no interpreter teardown (zmq/tornado can linger on exit)
        sys.stdout.flush()
        if socket_dir:
            shutil.rmtree(socket_dir, ignore_errors=True)
        os._exit(0)

    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        loop.asyncio_loop.add_signal_handler(sig, end)

    def watch_parent():
        if os.getppid() != parent:
            end()

    tornado.ioloop.PeriodicCallback(watch_parent, 500).start()
    loop.start()
    end()
    return 0


def _ipc_endpoint(socket_dir: str | None) -> str | None:
    """``ipc://`` address of the command socket in ``socket_dir`` (a folder only its owner can
    enter), or None when there is no such folder, no ipc transport or the path is too long."""
    import stat

    import zmq

    if not socket_dir or not zmq.has("ipc"):
        return None
    try:
        st = os.lstat(socket_dir)
    except OSError:
        return None
    if (not stat.S_ISDIR(st.st_mode) or stat.S_IMODE(st.st_mode) & 0o077
            or st.st_uid != os.getuid()):
        return None  # not a private folder of ours: no socket in it
    path = os.path.join(socket_dir, "commands")
    if len(path.encode("utf-8")) > IPC_PATH_MAX:
        return None
    return f"ipc://{path}"


def _host_allowed(host: str | None, port: int | None) -> bool:
    """Whether a request's Host header names this server: ``127.0.0.1:PORT`` or
    ``localhost:PORT`` (case-insensitive; port required when it is not 80)."""
    if not host or port is None:
        return False
    h = host.strip().lower()
    names = {f"{LOOPBACK}:{port}", f"localhost:{port}"}
    if port == 80:
        names |= {LOOPBACK, "localhost"}
    return h in names


def _origin_allowed(origin: str | None, port: int | None) -> bool:
    """Websocket Origin check: none (not a browser) or this server's own page."""
    if not origin:
        return True
    o = origin.strip().lower().rstrip("/")
    for prefix in ("http://", "https://"):
        if o.startswith(prefix):
            return _host_allowed(o[len(prefix):], port)
    return False


def main(argv: list[str] | None = None) -> int:  # pragma: no cover - child process
    import argparse

    ap = argparse.ArgumentParser(description="aeroshell viewer server (loopback only)")
    ap.add_argument("--port", type=int, default=DEFAULT_PORT)
    ap.add_argument("--attempts", type=int, default=PORT_ATTEMPTS)
    ap.add_argument("--parent", type=int, default=os.getppid())
    ap.add_argument("--socket-dir", default=None,
                    help="private (0700) folder of the ipc command socket")
    a = ap.parse_args(argv)
    line = sys.stdin.buffer.readline().strip()  # the session secret, hex
    try:
        secret = bytes.fromhex(line.decode("ascii"))
    except (UnicodeDecodeError, ValueError):
        secret = b""
    return _serve(a.port, max(1, a.attempts), a.parent, a.socket_dir, secret)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
