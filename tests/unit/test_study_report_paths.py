"""``aeroshell report`` writes only inside the study folder, whatever its result keys (a
crafted store, a custom evaluator): absolute paths, ``..``, NUL and odd Unicode included."""

from __future__ import annotations

from pathlib import Path

from aeroshell.studies import report
from aeroshell.studies import study as st
from aeroshell.studies.store import Store

HOSTILE = ["../../escaped", "/tmp/aeroshell_abs_escape", "a\x00b", "\u00fc/..", "..", ".",
           "", "results", "report", "x" * 300, "\u202egnp.exe", "C:\\win", "sub/dir/y"]


def test_plot_file_names_are_one_safe_component():
    taken: set[str] = set()
    names = [report.plot_filename(k, taken) for k in HOSTILE]
    assert len(set(names)) == len(names)  # never two plots on one file
    for n in names:
        assert n.endswith(".png") and "/" not in n and "\\" not in n and "\x00" not in n
        assert not n.startswith(".") and n.isascii() and len(n) <= 84
        assert n not in ("results.png", "report.png")
    assert report.plot_filename("packaging_density", set()) == "packaging_density.png"


def test_a_crafted_store_never_writes_outside_its_folder(tmp_path, monkeypatch):
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    folder = work / "study"
    s = st.Study(name="crafted", evaluate="mod:fn", factors={"k": [1.0, 2.0, 3.0]})
    with Store(folder, s.as_dict()) as store:
        for i, case in enumerate(st.expand(s)):
            store.add(case, "ok", {key: float(i + j) for j, key in enumerate(HOSTILE)})
    before = {p for p in tmp_path.rglob("*") if not p.is_relative_to(folder)}
    out = report.write_report(folder)
    after = {p for p in tmp_path.rglob("*") if not p.is_relative_to(folder)}
    assert after == before  # nothing outside the folder
    assert not Path("/tmp/aeroshell_abs_escape.png").exists()
    assert len(out["plots"]) == len(HOSTILE)
    for p in out["plots"]:
        assert p.parent == folder and p.is_file()
    assert (folder / "results.csv").is_file() and (folder / "report.html").is_file()

