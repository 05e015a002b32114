"""The ``aeroshell mesh`` and ``demo`` commands: summaries, JSON, files and bad input."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from aeroshell.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_sphere_cone_json_and_file(tmp_path, capsys):
    out_file = tmp_path / "sc.stl"
    code, out, err = run(capsys, "mesh", "sphere-cone", "--diameter", "10", "--half-angle", "70",
                         "--nose-radius", "2.5", "-o", str(out_file), "--json")
    assert code == 0
    info = json.loads(out)
    for key in ("faces", "watertight", "total_area", "volume", "areas", "projected_area",
                "centroid"):
        assert key in info
    assert info["watertight"] is True
    fore = info["areas"]["nose"] + info["areas"]["forebody"]
    assert fore == pytest.approx(83.50, rel=2e-3)
    assert out_file.exists() and out_file.stat().st_size > 1000


def test_ellipsled_text_summary(capsys):
    code, out, _ = run(capsys, "mesh", "ellipsled", "--length", "30", "--diameter", "10")
    assert code == 0
    assert "watertight: yes" in out and "volume" in out and "nose" in out


def test_tension_cone_reports_sizing_properties(capsys):
    code, out, _ = run(capsys, "mesh", "tension-cone", "--diameter", "30", "--json")
    assert code == 0
    props = json.loads(out)["properties"]
    for key in ("shell_area", "torus_major_radius", "torus_minor_radius", "torus_volume",
                "stress_per_pressure_attach"):
        assert props[key] > 0


def test_tension_cone_on_the_ellipsled(capsys):
    code, out, _ = run(capsys, "mesh", "tension-cone", "--body", "ellipsled", "--diameter", "20",
                       "--json")
    assert code == 0
    info = json.loads(out)
    assert info["watertight"] and {"iad_shell", "body", "nose"} <= set(info["areas"])
    assert info["projected_area"] == pytest.approx(math.pi * 100.0, rel=1e-3)


def test_import_and_scale(tmp_path, capsys):
    f = tmp_path / "a.stl"
    assert run(capsys, "mesh", "sphere-cone", "-o", str(f))[0] == 0
    code, out, _ = run(capsys, "mesh", "import", str(f), "--scale", "0.8", "--json")
    assert code == 0
    info = json.loads(out)
    assert info["watertight"] and info["repairs"] == []


def test_case_writes_every_vehicle(tmp_path, capsys):
    code, out, _ = run(capsys, "mesh", "case", "baseline", "--out-dir", str(tmp_path), "--json")
    assert code == 0
    info = json.loads(out)
    assert set(info) == {"sphere_cone_10m", "ellipsled_10x30", "sphere_cone_iad20",
                         "sphere_cone_iad30", "sphere_cone_iad50"}
    assert all((tmp_path / f"{k}.stl").exists() for k in info)


@pytest.mark.parametrize(
    "argv, word",
    [
        (["mesh", "sphere-cone", "--diameter", "-1"], "diameter"),
        (["mesh", "sphere-cone", "--diameter", "0"], "diameter"),
        (["mesh", "sphere-cone", "--diameter", "nan"], "diameter"),
        (["mesh", "sphere-cone", "--diameter", "ten"], "--diameter"),
        (["mesh", "sphere-cone", "--half-angle", "95"], "half_angle_deg"),
        (["mesh", "sphere-cone", "--nose-radius", "40"], "nose_radius"),
        (["mesh", "tension-cone", "--diameter", "9"], "diameter"),
        (["mesh", "ellipsled", "--length", "-30"], "length"),
        (["mesh", "case", "nosuchcase"], "unknown case"),
        (["mesh", "import", "/nonexistent/x.stl"], "not found"),
        (["mesh", "sphere-cone", "--faces", "3"], "target_faces"),
        # a tiny attachment angle: the shell's length overflows; the option and its range named
        (["mesh", "tension-cone", "--max-edge", "3", "--attach-angle=1e-300"],
         "--attach-angle: attach_angle_deg must be in [7.48, 75) deg"),
        (["mesh", "tension-cone", "--max-edge", "3", "--torus-ratio=1e-300"],
         "--torus-ratio: torus_minor_ratio must be in (0.001333, 0.2)"),
    ],
)
def test_bad_input_one_line_exit_2_no_file(tmp_path, capsys, argv, word):
    out_file = tmp_path / "never.stl"
    code, out, err = run(capsys, *argv, "-o", str(out_file)) if argv[1] != "case" else run(
        capsys, *argv, "--out-dir", str(tmp_path / "d"))
    assert code == 2
    assert word in err
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err and "warning" not in err
    assert not out_file.exists() and not (tmp_path / "d").exists()
    assert list(tmp_path.iterdir()) == []


def test_console_script_exits_2_without_traceback(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "aeroshell.cli", "mesh", "sphere-cone", "--diameter", "-3",
         "-o", str(tmp_path / "x.stl")],
        capture_output=True, text=True, timeout=120, cwd=tmp_path,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith("aeroshell: error:")
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "x.stl").exists()


@pytest.fixture(scope="module")
def demo_outside_the_tree(tmp_path_factory):
    """One ``aeroshell demo`` run (the whole pipeline, ~10 s), from a folder outside the
    checkout, shared by the two tests below: ``(completed process, output folder)``."""
    cwd = tmp_path_factory.mktemp("demo")
    proc = subprocess.run(
        [sys.executable, "-m", "aeroshell.cli", "demo", "--out", "out"],
        capture_output=True, text=True, timeout=600, cwd=cwd,
    )
    return proc, cwd / "out"


@pytest.mark.slow
def test_installed_package_runs_the_demo_outside_the_source_tree(demo_outside_the_tree):
    """From a folder outside the checkout, Python imports the *installed* package (CI installs
    it non-editable): every sub-package and data file must have been packaged."""
    proc, out_dir = demo_outside_the_tree
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (out_dir / "vehicles.html").exists()
    assert "L/D sphere-cone" in proc.stdout


@pytest.mark.slow
def test_demo_runs_the_pipeline(demo_outside_the_tree):
    """The main job: meshes, calibration, databases, trim lines, areas, page; the paper's
    headline numbers come out of it (L/D 0.30 and 0.68, the 10.35 m axis crossing)."""
    proc, tmp_path = demo_outside_the_tree
    code, out = proc.returncode, proc.stdout
    assert code == 0, proc.stderr[-2000:]
    assert "sphere_cone_10m" in out and "ellipsled_10x30" in out
    for rel in ("meshes/sphere_cone_10m.stl", "aero/sphere_cone_10m.parquet",
                "aero/ellipsled_10x30.parquet", "trim/sphere_cone_10m.png",
                "trim/ellipsled_10x30.csv", "vehicles.html", "summary.json"):
        assert (tmp_path / rel).stat().st_size > 0, rel
    summary = json.loads((tmp_path / "summary.json").read_text())
    rows = {r["quantity"]: r for r in summary["comparison"]}
    assert rows["L/D sphere-cone at -19.3 deg"]["aeroshell"] == pytest.approx(0.300, abs=0.002)
    assert rows["L/D ellipsled at 35 deg (calibrated nose)"]["aeroshell"] == pytest.approx(
        0.68, abs=0.002)
    assert rows["trim line axis crossing sphere-cone, m"]["aeroshell"] == pytest.approx(
        10.35, abs=0.01)
    from aeroshell.aero.table import read_table

    table = read_table(tmp_path / "aero" / "sphere_cone_10m.parquet")
    assert len(table) == 91 * 3
