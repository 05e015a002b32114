"""``aeroshell report`` writes all its files or none: results.csv, every PNG and report.html
are rendered first, written to temporaries and renamed together (aeroshell/commands/_outputs).
A full disk at any file, a failed rename or a damaged store leaves every file of the earlier
report as it was, with one line naming the file.

Before: on a nearly full disk results.csv was replaced and report.html was not, the message
named no file, and with less space a ``sqlite3.OperationalError`` traceback."""

from __future__ import annotations

import errno
import os
import re
import sqlite3
import textwrap
from pathlib import Path

import pytest
from cli_helpers import one_line_error, run

ROOT = Path(__file__).resolve().parents[2]

_MODULE = textwrap.dedent('''
    def two(case):
        k = float(case.settings["k"])
        return {"area": k * k, "volume": k ** 3}
''')
STUDY = ["--executor", "serial", "--allow-custom-evaluator", "--json"]
#: The report of the two-result study: its table, one plot per result, the page.
TARGETS = ("results.csv", "area.png", "volume.png", "report.html")


@pytest.fixture
def folder(tmp_path, monkeypatch, capsys):
    """A study folder with a report of 2 cases, then a third case recorded: a new report
    would differ from the one on disk in every file."""
    (tmp_path / "report_eval.py").write_text(_MODULE)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(tmp_path), str(ROOT)]))
    f = tmp_path / "s.toml"
    body = 'name = "two"\nevaluate = "report_eval:two"\n[fixed]\n[factors]\nk = {}\n'
    f.write_text(body.format("[1, 2]"))
    assert run(capsys, "study", f, "-o", "run", *STUDY)[0] == 0
    rc, _, err = run(capsys, "report", "run")
    assert rc == 0, err
    f.write_text(body.format("[1, 2, 3]"))
    assert run(capsys, "study", f, "-o", "run", *STUDY)[0] == 0
    return tmp_path / "run"


def _snapshot(folder: Path) -> dict:
    return {p.name: (p.read_bytes(), p.stat().st_mtime_ns, p.stat().st_ino)
            for p in sorted(folder.iterdir())}


def _failing(real, n: int, exc: OSError):
    calls = {"n": 0}

    def wrapper(*a, **k):
        calls["n"] += 1
        if calls["n"] == n:
            raise exc
        return real(*a, **k)

    return wrapper


def test_the_study_has_the_files_the_test_assumes(folder):
    assert set(TARGETS) <= {p.name for p in folder.iterdir()}


@pytest.mark.parametrize("nth", range(1, len(TARGETS) + 1))
def test_a_full_disk_at_any_file_changes_no_file(folder, capsys, monkeypatch, nth):
    before = _snapshot(folder)
    real = Path.write_bytes
    calls = {"n": 0, "path": None}

    def write_bytes(self, data):
        calls["n"] += 1
        if calls["n"] == nth:
            calls["path"] = self
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self))
        return real(self, data)

    monkeypatch.setattr(Path, "write_bytes", write_bytes)
    rc, out, err = run(capsys, "report", "run")
    line = one_line_error(rc, err, "No space left on device")
    # the line names the target file (never the temporary's hidden name)
    target = calls["path"].name.split(".aeroshell-")[0].lstrip(".")
    assert target in TARGETS and f"cannot write {folder.name}/{target}:" in line, line
    assert out == ""
    assert _snapshot(folder) == before  # every file as it was, no temporary left behind


def test_a_failed_rename_restores_the_files_already_replaced(folder, capsys, monkeypatch):
    before = _snapshot(folder)
    monkeypatch.setattr(os, "replace", _failing(
        os.replace, 3, OSError(errno.EIO, os.strerror(errno.EIO), str(folder / "volume.png"))))
    rc, _, err = run(capsys, "report", "run")
    one_line_error(rc, err, "Input/output error")
    after = _snapshot(folder)
    assert {k: v[0] for k, v in after.items()} == {k: v[0] for k, v in before.items()}
    assert not [n for n in after if n.startswith(".")]


def test_a_store_error_is_one_line_naming_the_store(folder, capsys, monkeypatch):
    before = _snapshot(folder)
    monkeypatch.setattr(sqlite3, "connect", _failing(
        sqlite3.connect, 1, sqlite3.OperationalError("database or disk is full")))
    rc, _, err = run(capsys, "report", "run")
    one_line_error(rc, err, "run/results.sqlite", "database or disk is full")
    assert _snapshot(folder) == before


def test_after_the_failures_a_report_replaces_every_file(folder, capsys):
    before = _snapshot(folder)
    rc, out, err = run(capsys, "report", "run")
    assert rc == 0, err
    after = _snapshot(folder)
    for name in TARGETS:
        assert after[name][0] != before[name][0], name  # the third case is in every file
    csv = (folder / "results.csv").read_text().splitlines()
    assert len(csv) == 4 and csv[0].split(",")[:3] == ["case_id", "index", "status"]


def test_a_nearly_full_file_system_changes_no_file(tmp_path, capsys, monkeypatch):
    """The same on a real full disk: a small tmpfs filled to within a few pages."""
    import shutil
    import subprocess

    mnt = tmp_path / "small"
    mnt.mkdir()
    if os.geteuid() != 0 or shutil.which("mount") is None or subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(mnt)],
            capture_output=True).returncode != 0:
        pytest.skip("needs root to mount a tmpfs")
    try:
        (tmp_path / "report_eval.py").write_text(_MODULE)
        monkeypatch.syspath_prepend(str(tmp_path))
        monkeypatch.chdir(tmp_path)
        f = tmp_path / "s.toml"
        body = 'name = "two"\nevaluate = "report_eval:two"\n[fixed]\n[factors]\nk = {}\n'
        f.write_text(body.format("[1, 2]"))
        assert run(capsys, "study", f, "-o", mnt / "run", *STUDY)[0] == 0
        assert run(capsys, "report", mnt / "run")[0] == 0
        f.write_text(body.format("[1, 2, 3]"))
        assert run(capsys, "study", f, "-o", mnt / "run", *STUDY)[0] == 0
        page = (mnt / "run" / "report.html").stat().st_size
        fd = os.open(mnt / "filler", os.O_WRONLY | os.O_CREAT)  # fill the disk ...
        try:
            while os.write(fd, b"\0" * 4096) > 0:
                pass
        except OSError:
            pass
        finally:
            os.close(fd)
        size = (mnt / "filler").stat().st_size
        os.truncate(mnt / "filler", size - page // 2)  # ... then free less than the page
        before = _snapshot(mnt / "run")
        rc, _, err = run(capsys, "report", mnt / "run")
        line = one_line_error(rc, err, "No space left on device")
        # one file named: the one the disk filled at
        assert re.search(rf"cannot write {re.escape(str(mnt / 'run'))}/"
                         r"(results\.csv|area\.png|volume\.png|report\.html): No space", line), line
        assert _snapshot(mnt / "run") == before
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


def test_a_write_error_without_a_file_name_names_the_target(tmp_path, monkeypatch):
    """A full disk met by write() or by the flush at close raises an OSError without a file
    name; Outputs.write_bytes gives it the temporary's, and the line names the target."""
    from aeroshell.commands._outputs import OutputError, plan_outputs

    target = tmp_path / "a.csv"
    target.write_bytes(b"old")
    outputs = plan_outputs(None, files={"a.csv": target, "b.csv": tmp_path / "b.csv"})

    def full(self, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    with pytest.raises(OutputError) as info:
        with outputs.commit():
            outputs.write_bytes("b.csv", b"new b")  # written
            monkeypatch.setattr(Path, "write_bytes", full)
            outputs.write_bytes("a.csv", b"new a")
    assert str(info.value) == f"cannot write {target}: No space left on device"
    monkeypatch.undo()
    assert target.read_bytes() == b"old" and not (tmp_path / "b.csv").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"]
