"""Re-run rows 4, 8, 18 and 19 of the second robustness review (issue 18) and print them as a
Markdown table: the report written all or none, the viewer's command channel, absurd results
of ``heat`` and ``fly``, and the tension-cone attachment angle.

Run from the checkout: ``python docs/robustness_viewer_rows.py [FULL_FS]``. ``FULL_FS`` is an
optional empty folder the script mounts as a 2 MB tmpfs (root only) for a report on a really
full disk; without it the full disk is simulated (``OSError(ENOSPC)`` at the Nth file the
report writes, in the command's own process). The viewer rows start ``aeroshell view`` live
and attack its server as another local process would: a ZMQ client without the session
secret, and (root only) a process of the user ``nobody``. Each row runs in a fresh temporary
folder; the table shows the exit status and the last line on stderr (or stdout), and whether
a traceback was printed.
"""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import textwrap
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
A = f"{sys.executable} -m aeroshell.cli"

EVAL = '''
def two(case):
    k = float(case.settings["k"])
    return {"area": k * k, "volume": k ** 3}
'''

#: ``aeroshell report`` with the Nth ``Path.write_bytes`` failing as a full disk would.
ENOSPC_AT = textwrap.dedent('''
    import errno, os, sys
    from pathlib import Path
    n, real, calls = int(sys.argv[1]), Path.write_bytes, [0]
    def write_bytes(self, data):
        calls[0] += 1
        if calls[0] == n:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self))
        return real(self, data)
    Path.write_bytes = write_bytes
    from aeroshell.cli import main
    sys.exit(main(["report", "run"]))
''')


def sh(cmd: str, cwd: Path) -> tuple[int, str]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(cwd), str(ROOT)]))
    p = subprocess.run(cmd, shell=True, cwd=cwd, capture_output=True, text=True, env=env,
                       timeout=600)
    lines = [x for x in p.stderr.strip().splitlines() if x.startswith("aeroshell:")]
    lines = lines or p.stdout.strip().splitlines() or [""]
    tb = " (TRACEBACK)" if "Traceback" in p.stderr else ""
    return p.returncode, lines[-1].strip() + tb


def snapshot(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def changed(before: dict, folder: Path) -> str:
    after = snapshot(folder)
    diff = sorted(n for n in set(before) | set(after) if before.get(n) != after.get(n))
    return "files changed: " + (", ".join(diff) if diff else "none")


def report_rows(rows: list, full: Path | None) -> None:
    d = Path(tempfile.mkdtemp(prefix="aeroshell-viewer-rows-"))
    (d / "rows_eval.py").write_text(EVAL)
    body = 'name = "two"\nevaluate = "rows_eval:two"\n[fixed]\n[factors]\nk = {}\n'
    study = f"{A} study s.toml -o run --executor serial --allow-custom-evaluator"
    (d / "s.toml").write_text(body.format("[1, 2]"))
    sh(study, d)
    sh(f"{A} report run", d)
    (d / "s.toml").write_text(body.format("[1, 2, 3]"))  # a new report differs in every file
    sh(study, d)
    (d / "enospc.py").write_text(ENOSPC_AT)
    for n, name in enumerate(("results.csv", "area.png", "volume.png", "report.html"), 1):
        before = snapshot(d / "run")
        rc, text = sh(f"{sys.executable} enospc.py {n}", d)
        rows.append(("4 report", f"`A report run`, no space left at file {n} ({name}; "
                     "simulated)", rc, f"{text}; {changed(before, d / 'run')}"))
    if full is not None:
        mounted = os.geteuid() == 0 and subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(full)],
            capture_output=True).returncode == 0
        if mounted:
            try:
                shutil.copytree(d / "run", full / "run")
                page = (full / "run" / "report.html").stat().st_size
                fd = os.open(full / "filler", os.O_WRONLY | os.O_CREAT)
                try:
                    while os.write(fd, b"\0" * 4096) > 0:
                        pass
                except OSError:
                    pass
                finally:
                    os.close(fd)
                os.truncate(full / "filler", (full / "filler").stat().st_size - page // 2)
                before = snapshot(full / "run")
                rc, text = sh(f"{A} report {full}/run", d)
                rows.append(("4 report", "`A report FULL/run` on a 2 MB tmpfs with less room "
                             "than report.html needs", rc,
                             f"{text}; {changed(before, full / 'run')}"))
            finally:
                subprocess.run(["umount", "-l", str(full)], capture_output=True)
    before = snapshot(d / "run")
    rc, text = sh(f"{A} report run", d)
    rows.append(("4 report", "`A report run` with room", rc,
                 f"{text}; {changed(before, d / 'run')}"))


# ------------------------------------------------------------------------------- viewer


def _socket_inodes(pid: int) -> set[str]:
    out = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            link = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:["):
            out.add(link[8:-1])
    return out


def _listening_tcp(pid: int) -> set[int]:
    inodes, ports = _socket_inodes(pid), set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if os.path.exists(table):
            for line in Path(table).read_text().splitlines()[1:]:
                f = line.split()
                if f[3] == "0A" and f[9] in inodes:
                    ports.add(int(f[1].rsplit(":", 1)[1], 16))
    return ports


def _unix_paths(pid: int) -> list[str]:
    inodes = _socket_inodes(pid)
    return [f[7] for f in (line.split() for line in
                           Path("/proc/net/unix").read_text().splitlines()[1:])
            if len(f) >= 8 and f[6] in inodes]


def _children(pid: int) -> list[int]:
    kids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = Path(f"/proc/{entry}/stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                kids.append(int(entry))
    return kids


def _request(url: str, frames: list[bytes]) -> str:
    import zmq

    ctx = zmq.Context()
    s = ctx.socket(zmq.REQ)
    s.setsockopt(zmq.LINGER, 0)
    s.setsockopt(zmq.RCVTIMEO, 5000)
    try:
        s.connect(url)
        s.send_multipart(frames)
        return f"reply {s.recv()!r}"
    except zmq.Again:
        return "no reply within 5 s"
    finally:
        s.close(linger=0)
        ctx.term()


def viewer_rows(rows: list) -> None:
    d = Path(tempfile.mkdtemp(prefix="aeroshell-viewer-rows-"))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    owner = subprocess.Popen(f"exec {A} view sphere_cone_10m --max-edge 1.5 --port {port}",
                             shell=True, cwd=d, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, env=env, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        url = None
        while url is None and time.monotonic() < deadline:
            line = owner.stdout.readline()
            if not line:
                break
            if "serving http://" in line:
                url = line.split("serving ", 1)[1].split()[0]
        if url is None:
            rows.append(("8 viewer", "`A view sphere_cone_10m` live", owner.poll() or -1,
                         "the server did not start"))
            return
        server = _children(owner.pid)[0]
        page = urllib.request.urlopen(url, timeout=10).read().decode()
        tcp = sorted(_listening_tcp(server) - {port})
        rows.append(("8 viewer", "TCP ports the live server listens on besides its web page",
                     0, "none" if not tcp else ", ".join(map(str, tcp))))
        ipc = [p for p in _unix_paths(server) if p.endswith("/commands")]
        rows.append(("8 viewer", "its command socket (from /proc/net/unix)", 0,
                     f"{re.sub(r'aeroshell-viewer-[^/]+', 'aeroshell-viewer-XXXX', ipc[0])}, "
                     f"folder mode {oct(os.stat(os.path.dirname(ipc[0])).st_mode & 0o777)}"
                     if ipc else "none"))
        evil = b"<script>window.pwned=1</script>"
        attempts = [
            ("overlay with raw HTML, no secret (the old protocol)",
             [b"aeroshell_overlay", b"", evil]),
            ("overlay with a guessed 32-byte secret",
             [os.urandom(32), b"aeroshell_overlay", b"", evil]),
            ("`delete` of the scene, guessed secret", [os.urandom(32), b"delete", b"", b""]),
            ("meshcat's `get_scene`, no secret", [b"get_scene"]),
        ]
        for what, frames in attempts:
            rows.append(("8 viewer", f"a foreign client, same user: {what}", 0,
                         _request(f"ipc://{ipc[0]}", frames) if ipc else "no socket"))
        after = urllib.request.urlopen(url, timeout=10).read().decode()
        rows.append(("8 viewer", "the page after the attempts", 0,
                     "unchanged" if after == page else "CHANGED"
                     + ("; contains the injected script" if "pwned" in after else "")))
        if ipc and os.geteuid() == 0 and os.path.exists("/usr/bin/python3"):
            probe = ("import socket,sys\ns=socket.socket(socket.AF_UNIX)\ntry:\n"
                     " s.connect(sys.argv[1]); print('connected')\nexcept OSError as e:\n"
                     " print(type(e).__name__ + ': ' + e.strerror)\n")

            def nobody():
                os.setgid(65534)
                os.setuid(65534)

            p = subprocess.run(["/usr/bin/python3", "-c", probe, ipc[0]], capture_output=True,
                               text=True, preexec_fn=nobody, cwd="/", env={}, timeout=60)
            rows.append(("8 viewer", "another user (`nobody`) connects to the command socket",
                         p.returncode, (p.stdout or p.stderr).strip()))
    finally:
        if owner.poll() is None:
            owner.send_signal(2)
            try:
                owner.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(owner.pid, 9)
                owner.wait()
        owner.stdout.close()
        owner.stderr.close()

    # overlay text is escaped where aeroshell builds it: a mesh file named like markup
    name = "<img src=x onerror=alert(1)>.stl"
    sh(f"{A} mesh sphere-cone --max-edge 1.5 -o '{name}'", d)
    rc, text = sh(f"{A} view '{name}' --alpha=-19.3 --html p.html", d)
    html = (d / "p.html").read_text(encoding="utf-8") if (d / "p.html").exists() else ""
    escaped = "&lt;img src=x onerror=alert(1)&gt;"
    shown = (f"{text}; label in the page: "
             + (f"`{escaped}`" if escaped in html else "NOT ESCAPED")
             + "; raw tag in the page: " + ("YES" if "<img src=x" in html else "no")
             ) if html else text
    rows.append(("8 escape", f"`A view '{name}' --html p.html`", rc, shown))


def main() -> None:
    full = Path(sys.argv[1]) if len(sys.argv) > 1 else None
    rows: list[tuple[str, str, int, str]] = []
    report_rows(rows, full)
    viewer_rows(rows)
    d = Path(tempfile.mkdtemp(prefix="aeroshell-viewer-rows-"))
    heat = "heat sphere_cone_10m --max-edge 1.5 --alpha=-19.3"
    cond = "--velocity 5000 --density 3e-4"
    for what, cmd in [
        ("18 heat", f"{heat} {cond} --nose-radius=1e-300"),
        ("18 heat", f"{heat} --json --velocity 5000 --density=1e-300"),
        ("18 heat", f"{heat} --velocity=1e-300 --density 3e-4"),
        ("18 heat", f"{heat} --velocity 20000 --density 100 --nose-radius 1e-3 --json"),
        ("18 heat", f"{heat} {cond} --re-theta=1e300"),
        ("18 heat", f"{heat} --database h.parquet --density-range 1e-300:1e-2"),
        ("19 mesh", "mesh tension-cone --max-edge 3 --attach-angle=1e-300"),
        ("19 mesh", "mesh tension-cone --max-edge 3 --torus-ratio=1e-300"),
    ]:
        rc, text = sh(f"{A} {cmd}", d)
        rows.append((what, f"`A {cmd}`", rc, text))
    msl = (ROOT / "aeroshell" / "cases" / "msl.toml").read_text()
    (d / "alt.toml").write_text(re.sub(r"(?m)^altitude = .*$", "altitude = 1e300", msl))
    p = subprocess.run(f"{A} fly alt.toml", shell=True, cwd=d, capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=600)
    out = [x.strip() for x in p.stdout.splitlines()[:4]]
    err = [x for x in p.stderr.splitlines() if x.startswith("aeroshell: error")]
    rows.append(("18 fly", "`A fly alt.toml` (msl with `entry.altitude = 1e300`)", p.returncode,
                 " / ".join(err or out) + (" (TRACEBACK)" if "Traceback" in p.stderr else "")))
    print("| row | what (A = aeroshell) | exit | prints |")
    print("|---|---|---|---|")
    for label, what, rc, text in rows:
        print(f"| {label} | {what} | {rc} | {text.replace('|', '/')} |")


if __name__ == "__main__":
    main()
