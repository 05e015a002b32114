"""The rows of the robustness review, each re-run: outputs planned before the work and written
all or nothing, hostile mesh and table files, work limits, strict numbers (docs/robustness.md)."""

from __future__ import annotations

import errno
import json
import math
import os
from pathlib import Path

import pytest
from cli_helpers import one_line_error, run

from aeroshell.commands import _outputs

SC = ["sphere_cone_10m", "--max-edge", "1.5"]




def files(d: Path) -> list[str]:
    return sorted(str(p.relative_to(d)) for p in d.rglob("*"))


@pytest.fixture(scope="module")
def stl(tmp_path_factory):
    from aeroshell.geometry import shapes

    p = tmp_path_factory.mktemp("m") / "sc.stl"
    shapes.pathfinder_like(10.0).build(max_edge=1.0).export(p)
    return p


# ----------------------------------------------------------------------------- output paths
@pytest.mark.parametrize("argv, option", [
    (["aero", *SC, "--alpha", "0", "-o", "{f}/x.csv"], "--output"),
    (["mesh", "sphere-cone", "-o", "{f}/x.stl"], "--output"),
    (["view", *SC, "--alpha=-19.3", "--html", "{f}/x.html"], "--html"),
    (["trim", *SC, "--alpha=-19.3", "--csv", "{f}/x.csv"], "--csv"),
    (["trim", *SC, "--alpha=-19.3", "--plot", "{f}/x.png"], "--plot"),
    (["demo", "--out", "{f}/q"], "--out"),
    (["mesh", "case", "baseline", "--out-dir", "{f}/d"], "--out-dir"),
    (["calibrate", "ellipsled", "--parameter", "nose_fineness", "--target-ld", "0.68",
      "--alpha", "35", "-o", "{f}/x.stl"], "--output"),
])
def test_an_output_under_a_file_is_refused_before_the_work(tmp_path, capsys, argv, option):
    f = tmp_path / "file.stl"
    f.write_text("x")
    rc, _, err = run(capsys, *[a.replace("{f}", str(f)) for a in argv])
    one_line_error(rc, err, option, "is a file, not a folder")
    assert files(tmp_path) == ["file.stl"]


def test_a_full_file_system_is_one_line_naming_the_file(tmp_path, capsys, monkeypatch):
    """Space left is checked before the work; a disk that fills during the write is one line
    naming the target (never the temporary file), and nothing is left."""
    real = os.statvfs

    class Full:
        def __init__(self, st):
            self.f_bavail = self.f_bfree = 0
            self.f_frsize = st.f_frsize

    monkeypatch.setattr(os, "statvfs", lambda p: Full(real(p)))
    rc, _, err = run(capsys, "mesh", "sphere-cone", "-o", tmp_path / "a.stl")
    one_line_error(rc, err, "--output", "no space left")
    monkeypatch.setattr(os, "statvfs", real)

    from aeroshell.aero import table

    def full(self, path):
        Path(path).write_bytes(b"partial")
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(table.AeroTable, "write", full)
    rc, _, err = run(capsys, "aero", *SC, "--alpha", "0", "-o", tmp_path / "db.csv")
    line = one_line_error(rc, err, f"cannot write {tmp_path / 'db.csv'}: No space left")
    assert ".aeroshell-" not in line
    assert files(tmp_path) == []


def test_an_input_table_is_never_overwritten(tmp_path, capsys):
    db = tmp_path / "db.csv"
    assert run(capsys, "aero", *SC, "--alpha=-30:0:2", "-o", db)[0] == 0
    before = db.read_bytes()
    rc, _, err = run(capsys, "trim", *SC, "--alpha=-19.3", "--table", db, "--csv", db)
    one_line_error(rc, err, "--csv", "also an input")
    assert db.read_bytes() == before


def test_outputs_are_all_or_nothing(tmp_path, capsys, monkeypatch):
    """A plot that fails after the trim-line CSV was written leaves the old CSV in place."""
    line = tmp_path / "line.csv"
    line.write_text("old\n")
    import aeroshell.aero.trim_plot  # noqa: F401  (loads the submodule)

    from aeroshell import aero

    def broken(*a, **k):
        raise OSError(errno.EACCES, "Permission denied", str(a[2]))

    monkeypatch.setattr(aero.trim_plot, "plot_trim_line", broken)
    rc, _, err = run(capsys, "trim", *SC, "--alpha=-19.3", "--csv", line, "--plot",
                     tmp_path / "p.png")
    one_line_error(rc, err, f"cannot write {tmp_path / 'p.png'}")
    assert line.read_text() == "old\n" and files(tmp_path) == ["line.csv"]


def test_a_failed_rename_restores_the_targets_already_replaced(tmp_path, monkeypatch):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    a.write_text("old a")
    plan = _outputs.plan_outputs(files={"--a": a, "--b": b})
    real = os.replace

    def flaky(src, dst):
        if Path(dst) == b:
            raise OSError(errno.EIO, "Input/output error", str(dst))
        return real(src, dst)

    monkeypatch.setattr(os, "replace", flaky)
    with pytest.raises(_outputs.OutputError, match="b.csv"):
        with plan.commit():
            plan["--a"].write_text("new a")
            plan["--b"].write_text("new b")
    assert a.read_text() == "old a" and files(tmp_path) == ["a.csv"]


# ----------------------------------------------------------------------------- mesh files
def test_an_aeroshell_stl_imports_without_repair_and_keeps_its_reference(tmp_path, capsys):
    f = tmp_path / "sc.stl"
    assert run(capsys, "mesh", "ellipsled", "--max-edge", "1", "-o", f)[0] == 0
    rc, out, _ = run(capsys, "mesh", "import", f, "--no-repair", "--json")
    info = json.loads(out)
    assert rc == 0 and info["watertight"] and info["repairs"] == []
    assert info["reference"]["area"] == pytest.approx(math.pi * 25, rel=1e-9)
    assert info["reference"]["length"] == pytest.approx(10.0, rel=1e-9)


@pytest.mark.parametrize("suffix", [".ply", ".glb"])
def test_reference_values_survive_export_and_import(tmp_path, capsys, suffix):
    f = tmp_path / f"el{suffix}"
    assert run(capsys, "mesh", "ellipsled", "--max-edge", "1", "-o", f)[0] == 0
    rc, out, _ = run(capsys, "mesh", "import", f, "--scale", "2", "--json")
    ref = json.loads(out)["reference"]
    assert ref["area"] == pytest.approx(4 * math.pi * 25, rel=1e-9)
    assert ref["length"] == pytest.approx(20.0, rel=1e-9)


def test_the_committed_glb_keeps_the_vehicle_reference_values(capsys):
    glb = Path(__file__).resolve().parents[2] / "meshes" / "ellipsled_10x30.glb"
    rc, out, _ = run(capsys, "mesh", "import", glb, "--json")
    info = json.loads(out)
    assert info["reference"]["area"] == pytest.approx(78.54, abs=0.005)
    assert info["reference"]["length"] == pytest.approx(10.0, abs=1e-9)
    assert {"nose", "body", "base"} <= set(info["areas"])  # the region tags too


@pytest.mark.parametrize("name, content, word", [
    ("junk.stl", os.urandom(300), "junk.stl"),
    ("fake.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
     b"end_header\n1\n2\n3\n", "fake.ply"),
    ("empty.obj", b"", "empty.obj"),
])
def test_hostile_mesh_files_are_one_line_naming_the_file(tmp_path, capsys, name, content, word):
    f = tmp_path / name
    f.write_bytes(content)
    rc, _, err = run(capsys, "mesh", "import", f)
    one_line_error(rc, err, word)


def test_a_mesh_far_outside_the_physical_sizes_is_refused(tmp_path, capsys, stl):
    from aeroshell.geometry import exchange

    m = exchange.load(stl)
    m.apply_scale(1e20)
    huge = tmp_path / "huge.stl"
    m.export(huge)
    rc, _, err = run(capsys, "mesh", "import", huge)
    one_line_error(rc, err, "spans", "--scale")
    rc, _, err = run(capsys, "mesh", "import", stl, "--scale", "1e-300")
    one_line_error(rc, err, "--scale")


# ----------------------------------------------------------------------------- tables
@pytest.mark.parametrize("blob, frame_edit, word", [
    ({}, None, "no 'reference'"),
    ([], None, "not an object"),
    ({"reference": {"area": 78.5, "length": 10}}, None, "lacks moment_point"),
    (None, "drop-Cm", "lacks the column(s) Cm"),
    (None, "nan-Cm", "column Cm has"),
    ({}, "old-header", "no 'reference'"),  # the format before the sidecar is still read
    (None, "no-sidecar", "sidecar 'db.csv.json' is missing"),
])
def test_hostile_tables_are_one_line(tmp_path, capsys, blob, frame_edit, word):
    import io

    import pandas as pd

    db = tmp_path / "db.csv"
    side = tmp_path / "db.csv.json"
    assert run(capsys, "aero", *SC, "--alpha=-30:30:5", "-o", db)[0] == 0
    meta = json.loads(side.read_text())
    if frame_edit == "old-header":
        side.unlink()
        db.write_text("# aeroshell-table " + json.dumps(blob) + "\n" + db.read_text())
    elif frame_edit == "no-sidecar":
        side.unlink()
    elif blob is not None:
        side.write_text(json.dumps({**meta, "metadata": blob}))
    if frame_edit in ("drop-Cm", "nan-Cm"):
        f = pd.read_csv(io.StringIO(db.read_text()))
        if frame_edit == "drop-Cm":
            f = f.drop(columns="Cm")
        else:
            f.loc[3, "Cm"] = float("nan")
        db.write_text(f.to_csv(index=False))
    rc, _, err = run(capsys, "trim", *SC, "--cg", "2,0,0.3", "--table", db)
    one_line_error(rc, err, "db.csv", word)


# ----------------------------------------------------------------------------- work limits
@pytest.mark.parametrize("argv, option", [
    (["aero", *SC, "--alpha=0:1e6:0.001"], "--alpha"),
    (["aero", *SC, "--alpha=0:1e9:1e-9"], "--alpha"),
    (["aero", "sphere_cone_10m", "--max-edge", "1e-4"], "--max-edge"),
    (["mesh", "sphere-cone", "--half-angle", "0.1"], "--max-edge"),
    (["mesh", "sphere-cone", "--max-edge", "1e-4"], "--max-edge"),
])
def test_large_work_is_estimated_and_refused_before_it_starts(capsys, argv, option):
    rc, _, err = run(capsys, *argv)
    one_line_error(rc, err, option)


def test_the_limits_can_be_raised_or_lowered(capsys, monkeypatch):
    monkeypatch.setenv("AEROSHELL_MAX_FACES", "1000")
    rc, _, err = run(capsys, "mesh", "sphere-cone")
    one_line_error(rc, err, "AEROSHELL_MAX_FACES", "--max-edge")
    monkeypatch.setenv("AEROSHELL_MAX_FACES", "100000")
    assert run(capsys, "mesh", "sphere-cone")[0] == 0
    monkeypatch.setenv("AEROSHELL_MAX_WORK", "1000")
    rc, _, err = run(capsys, "aero", *SC, "--alpha=0:10:1")
    one_line_error(rc, err, "AEROSHELL_MAX_WORK", "face-conditions")


# ----------------------------------------------------------------------------- numbers
@pytest.mark.parametrize("argv, option", [
    (["mesh", "sphere-cone", "--diameter", "1e300"], "--diameter"),
    (["mesh", "tension-cone", "--scale", "1e-300"], "--scale"),
    (["mesh", "tension-cone", "--scale", "1e-5"], "--scale"),
    (["mesh", "ellipsled", "--height", "1e-300"], "--height"),
    (["aero", *SC, "--alpha", "0", "--mach", "1e154"], "--mach"),
    (["aero", *SC, "--alpha", "0", "--mach", "1e300"], "--mach"),
    (["aero", *SC, "--alpha", "0", "--ref-area", "1e-320"], "--ref-area"),
    (["mesh", "sphere-cone", "--diameter", "1e+-300"], "--diameter"),
    (["mesh", "tension-cone", "--body-length", "nan"], "--body-length"),
    (["mesh", "tension-cone", "--body-length", "20"], "--body-length"),
    (["mesh", "import", "{stl}", "--max-edge", "nan"], "--max-edge"),
    (["mesh", "import", "{stl}", "--max-edge", "0.5"], "--max-edge"),
    (["trim", *SC, "--alpha=10,20,30"], "--alpha"),
    (["areas", *SC, "--alpha=10,20,30"], "--alpha"),
    (["view", *SC, "--alpha=10", "--beta", "1,2,3", "--html", "x.html"], "--beta"),
    (["view", *SC, "--alpha=10", "--html", ""], "--html"),
    (["demo", "--out", ""], "--out"),
])
def test_strict_numbers_and_values(tmp_path, capsys, stl, monkeypatch, argv, option):
    monkeypatch.chdir(tmp_path)
    rc, _, err = run(capsys, *[str(stl) if a == "{stl}" else a for a in argv])
    one_line_error(rc, err, option)
    assert files(tmp_path) == []


def test_json_is_always_valid_json(capsys):
    from aeroshell.commands import _args

    with pytest.raises(ValueError, match="non-finite"):
        _args.print_json({"CL": float("nan")})
    rc, out, _ = run(capsys, "aero", *SC, "--alpha", "0", "--mach", "10,inf", "--json")
    assert rc == 0 and "NaN" not in out and "Infinity" not in out
    json.loads(out, parse_constant=lambda c: pytest.fail(f"bare {c} in JSON"))


def test_newtonian_metadata_reports_the_cp_max_it_uses(capsys):
    rc, out, _ = run(capsys, "aero", *SC, "--alpha", "0", "--mach", "10,inf", "--model",
                     "newtonian", "--json")
    assert rc == 0 and json.loads(out)["meta"]["cp_max"] == {"10": 2.0, "inf": 2.0}
    rc, out, _ = run(capsys, "aero", *SC, "--alpha", "0", "--json")
    assert json.loads(out)["meta"]["cp_max"]["inf"] == pytest.approx(1.8768, abs=1e-3)


def test_a_projected_area_failure_is_one_line(capsys, monkeypatch):
    """tension-cone --alone at a fine --max-edge made shapely fail (GEOSException) in the
    summary's projected area: it is now one line (the call site catches it)."""
    import shapely
    from aeroshell.geometry import properties

    def fail(*a, **k):
        raise shapely.errors.GEOSException("TopologyException: found two shells")

    monkeypatch.setattr(properties, "projected_area", fail)
    rc, _, err = run(capsys, "mesh", "tension-cone", "--diameter", "30", "--alone",
                     "--max-edge", "2")
    one_line_error(rc, err, "projected area", "--max-edge")
