"""Re-run the rows of the robustness review and print them as a Markdown table.

Run from the checkout: ``python docs/robustness_rows.py [FULL_FS] [READ_ONLY_FS]``; the two
optional folders are mount points of a full and of a read-only file system (root:
``mount -t tmpfs -o size=64k tmpfs FULL_FS``, ``mount -t tmpfs -o ro tmpfs READ_ONLY_FS``).
Each command runs in a fresh temporary folder; the table shows the exit status and the first
line the command printed on stderr (or the relevant stdout line).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SC = "sphere_cone_10m --max-edge 1.5 --alpha=-19.3"


def sh(cmd: str, cwd: Path, env=None) -> tuple[int, str]:
    e = dict(os.environ, PYTHONPATH=str(ROOT), **(env or {}))
    p = subprocess.run(cmd, shell=True, cwd=cwd, capture_output=True, text=True, env=e,
                       timeout=600)
    text = p.stderr.strip().splitlines()
    tb = " (TRACEBACK)" if "Traceback" in p.stderr else ""
    return p.returncode, (text[-1] if text else p.stdout.strip().splitlines()[-1]) + tb


def main() -> None:
    full = sys.argv[1] if len(sys.argv) > 1 else None
    ro = sys.argv[2] if len(sys.argv) > 2 else None
    a = f"{sys.executable} -m aeroshell.cli"
    d = Path(tempfile.mkdtemp(prefix="aeroshell-rows-"))
    sh(f"{a} mesh sphere-cone --max-edge 0.5 -o good.stl", d)
    sh(f"{a} aero {SC.replace('--alpha=-19.3', '--alpha=-30:30:5')} -o db.csv", d)
    body = (d / "db.csv").read_text()  # a plain CSV; its metadata is in db.csv.json
    side = json.loads((d / "db.csv.json").read_text())
    for name, blob in (("meta_empty", {}), ("meta_list", []),
                       ("no_point", {"reference": {"area": 78.5, "length": 10.0}})):
        (d / f"{name}.csv").write_text(body)
        (d / f"{name}.csv.json").write_text(json.dumps({**side, "metadata": blob}))
    (d / "no_side.csv").write_text(body)  # a table CSV without its sidecar
    for name in ("no_cm", "nan_cm"):
        (d / f"{name}.csv.json").write_text(json.dumps(side))
    lines = body.splitlines()
    cols = lines[0].split(",")
    k = cols.index("Cm")
    no_cm = "\n".join(",".join(v for i, v in enumerate(r.split(",")) if i != k) for r in lines)
    (d / "no_cm.csv").write_text(no_cm + "\n")
    nan = lines[:]
    row = nan[4].split(",")
    row[k] = "nan"
    nan[4] = ",".join(row)
    (d / "nan_cm.csv").write_text("\n".join(nan) + "\n")
    (d / "junk.stl").write_bytes(os.urandom(300))
    (d / "fake.ply").write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                 b"end_header\n1\n2\n3\n")
    import trimesh

    m = trimesh.load(d / "good.stl")
    m.apply_scale(1e20)
    m.export(d / "huge.stl")
    rows = [
        ("output path", f"aero {SC} -o good.stl/x.csv"),
        ("output path", "mesh sphere-cone -o good.stl/x.stl"),
        ("output path", f"view {SC} --html good.stl/x.html"),
        ("output path", f"trim {SC} --csv good.stl/x.csv"),
        ("output path", "demo --out good.stl/q"),
        ("output path", "mesh case baseline --out-dir good.stl/d"),
    ]
    if full:
        fill = Path(full) / "fill"
        with open(fill, "wb") as fh:  # leave about 8 kB
            st = os.statvfs(full)
            fh.write(b"\0" * max(0, st.f_bavail * st.f_frsize - 8192))
        rows += [("full file system", f"aero {SC.replace('--alpha=-19.3', '--alpha=-30:60:1')}"
                  f" -o {full}/db.csv"),
                 ("full file system", f"mesh sphere-cone -o {full}/m.stl"),
                 ("full file system", f"view {SC} --html {full}/v.html")]
    rows += [("data loss", f"trim {SC} --table db.csv --csv db.csv")]
    if ro:
        rows += [("data loss", f"trim {SC} --csv line.csv --plot {ro}/p.png  (line.csv "
                 "existed)")]
    rows += [
        ("import", "mesh import good.stl --no-repair"),
        ("tables", f"trim {SC.replace(' --alpha=-19.3', '')} --cg 2,0,0.3 --table meta_empty.csv"),
        ("tables", f"trim {SC.replace(' --alpha=-19.3', '')} --cg 2,0,0.3 --table meta_list.csv"),
        ("tables", f"trim {SC.replace(' --alpha=-19.3', '')} --cg 2,0,0.3 --table no_point.csv"),
        ("tables", f"trim {SC.replace(' --alpha=-19.3', '')} --cg 2,0,0.3 --table no_cm.csv"),
        ("tables", f"trim {SC.replace(' --alpha=-19.3', '')} --cg 2,0,0.3 --table no_side.csv"),
        ("size", f"aero {SC.replace('--alpha=-19.3', '--alpha=0:1e6:0.001')}"),
        ("size", f"aero {SC.replace('--alpha=-19.3', '--alpha=0:1e9:1e-9')}"),
        ("size", "aero sphere_cone_10m --max-edge 1e-4"),
        ("size", "mesh sphere-cone --half-angle 0.1"),
        ("overflow", "mesh sphere-cone --diameter 1e300"),
        ("overflow", "mesh tension-cone --scale 1e-300"),
        ("overflow", "mesh ellipsled --height 1e-300"),
        ("NaN out", f"aero {SC} --mach 1e154"),
        ("NaN out", f"aero {SC} --mach 1e300"),
        ("NaN out", "mesh import good.stl --scale 1e-300"),
        ("NaN out", f"aero {SC} --ref-area 1e-320"),
        ("messages", "mesh sphere-cone --diameter 1e+-300"),
        ("messages", "mesh import junk.stl"),
        ("messages", "mesh import fake.ply"),
        ("messages", "mesh import huge.stl"),
        ("ignored values", "mesh tension-cone --body-length nan"),
        ("ignored values", "mesh import good.stl --max-edge nan"),
        ("ignored values", f"trim {SC.replace('--alpha=-19.3', '--alpha=10,20,30')}"),
        ("ignored values", f"areas {SC.replace('--alpha=-19.3', '--alpha=10,20,30')}"),
        ("ignored values", f"view {SC} --beta 1,2,3 --html v.html"),
        ("empty values", f"view {SC} --html ''"),
        ("empty values", "demo --out ''"),
        ("table NaN", f"trim {SC.replace(' --alpha=-19.3', '')} --cg 2,0,0.3 --table nan_cm.csv"),
        ("physics", "mesh import meshes/ellipsled_10x30.glb"),
    ]
    print("| class | command (A = aeroshell) | exit | prints |")
    print("|---|---|---|---|")
    for cls, cmd in rows:
        c = cmd.replace("meshes/", f"{ROOT}/meshes/")
        if "(line.csv existed)" in c:
            (d / "line.csv").write_text("old\n")
            c = c.split("  (")[0]
        rc, text = sh(f"{a} {c}", d)
        if "(line.csv existed)" in cmd:
            text += f"; line.csv still {(d / 'line.csv').read_text().strip()!r}"
        if cls == "physics":
            out = subprocess.run(f"{a} {c}", shell=True, cwd=d, capture_output=True, text=True,
                                 env=dict(os.environ, PYTHONPATH=str(ROOT))).stdout
            text = [ln.strip() for ln in out.splitlines() if "reference" in ln][0]
        print(f"| {cls} | `A {cmd}` | {rc} | {text.replace('|', '/')} |")
    if full:
        left_full = sorted(p.name for p in Path(full).iterdir() if p.name != "fill")
        (Path(full) / "fill").unlink()
        print(f"\nFiles left on the full file system: {left_full or 'none'}")
    left = sorted(p.name for p in d.iterdir() if p.name.startswith("."))
    print(f"\nTemporary files left in the working folder: {left or 'none'}")
    shutil.rmtree(d)


if __name__ == "__main__":
    main()
