"""Mesh files: import a user mesh as a closed body (:func:`load`) and export one
(:func:`export`), with the reference values carried in the file (GLB metadata, a PLY comment,
a binary STL header).

Files are written without partial files (:func:`aeroshell.geometry.files.atomic_path`).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
from aeroshell.checks import validate
from aeroshell.geometry._lazy import trimesh
from aeroshell.geometry.files import atomic_path
from aeroshell.geometry.properties import default_reference, problems

__all__ = ["EXPORT_FORMATS", "IMPORT_SIZE_RANGE", "REFERENCE_TAG", "export", "load"]

#: Export formats by file suffix.
EXPORT_FORMATS = {".stl": "stl", ".obj": "obj", ".glb": "glb", ".ply": "ply"}

#: Physical range of an imported body's largest extent, m (as
#: aeroshell.geometry._shape_base.SIZE_RANGE).
IMPORT_SIZE_RANGE = (1e-3, 1e4)
#: Key of the reference values written into STL headers and PLY comments by :func:`export`.
REFERENCE_TAG = "aeroshell-reference"


def load(path: str | os.PathLike, *, repair: bool = True, scale: float = 1.0) -> trimesh.Trimesh:
    """Import a user mesh (STL, OBJ, PLY, GLB, OFF) as a closed body in the body frame.

    Parameters
    ----------
    path
        The mesh file. It must already be in the body frame (nose at the origin, x aft).
    repair
        Repair what trimesh can (drop degenerate faces, fix inconsistent or inverted winding,
        fill small holes). With ``repair=False`` any of these problems is refused. Duplicate
        vertices are merged in both cases: an STL file stores no shared vertices, so merging
        them is reading the file, not repairing it.
    scale
        Factor applied to the coordinates (e.g. 0.001 for a file in millimetres), in
        [1e-6, 1e6]. The scaled body must span [1e-3, 1e4] m.

    Returns
    -------
    The mesh, with ``metadata["repairs"]`` listing what was repaired and its reference
    values: those the file carries (a GLB written by aeroshell keeps them in its metadata, a
    PLY in a ``comment aeroshell-reference {...}`` line, a binary STL in its 80-byte header;
    see :func:`export`), else the frontal projection (override them where the vehicle has its
    own). Region tags are kept from a GLB that carries them and needed no repair; otherwise
    every face is ``"imported"``.

    Raises
    ------
    FileNotFoundError, ValueError
        With a message that says what is wrong.
    """
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"mesh file not found: {p}")
    if p.is_dir():
        raise ValueError(f"mesh file {p} is a folder, not a mesh file")
    scale = validate.in_range("scale", scale, 1e-6, 1e6)
    carried = _carried_reference(p)
    try:
        loaded = trimesh.load(p, force="mesh", process=False)
    except BaseException as exc:  # trimesh raises many kinds (KeyError, ImportError, ...)
        if isinstance(exc, KeyboardInterrupt | SystemExit):
            raise
        if isinstance(exc, ImportError):  # a reader's optional helper: the file is not one
            reason = "unreadable"
        else:
            reason = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
        raise ValueError(f"cannot read mesh file {p}: not a valid "
                         f"{p.suffix.lstrip('.').upper() or 'mesh'} file ({reason})") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ValueError(f"cannot read mesh file {p}: no triangles found")
    mesh = loaded
    meta_in = dict(mesh.metadata or {})
    if not np.all(np.isfinite(mesh.vertices)):
        raise ValueError(f"mesh file {p} has non-finite vertex coordinates")
    extent = float(np.ptp(mesh.vertices, axis=0).max()) * scale
    lo, hi = IMPORT_SIZE_RANGE
    if not lo <= extent <= hi:
        raise ValueError(
            f"mesh file {p} spans {extent:.3g} m (after scale {scale:g}); a body must span "
            f"[{lo:g}, {hi:g}] m: give --scale (e.g. 0.001 for millimetres)")
    repairs: list[str] = []
    if scale != 1.0:
        mesh.apply_scale(scale)
    n_faces = len(mesh.faces)
    mesh.merge_vertices()  # STL stores no shared vertices: merging is not a repair
    if repair:
        keep = mesh.nondegenerate_faces()
        if not keep.all():
            mesh.update_faces(keep)
            mesh.remove_unreferenced_vertices()
            repairs.append(f"removed {int((~keep).sum())} degenerate faces")
        if not mesh.is_watertight:
            trimesh.repair.fill_holes(mesh)
            if mesh.is_watertight:
                repairs.append("filled holes")
        if mesh.is_watertight and not mesh.is_winding_consistent:
            trimesh.repair.fix_winding(mesh)
            repairs.append("made face winding consistent")
        if mesh.is_watertight and mesh.is_winding_consistent and mesh.volume < 0:
            mesh.invert()
            repairs.append("inverted the faces (normals pointed inward)")
    issues = problems(mesh)
    if issues:
        hint = "" if repair else " (repair was off)"
        raise ValueError(f"mesh file {p} is not a valid closed body{hint}: " + "; ".join(issues))
    reference = _reference_from(meta_in.get("reference")) or carried
    if reference is not None:
        reference = {"area": reference["area"] * scale * scale,
                     "length": reference["length"] * scale,
                     "moment_point": [c * scale for c in reference["moment_point"]]}
    else:
        reference = default_reference(mesh)
    names = meta_in.get("region_names")
    codes = meta_in.get("face_region")
    if (isinstance(names, list) and codes is not None and len(codes) == n_faces
            and len(mesh.faces) == n_faces and not repairs
            and all(isinstance(x, str) for x in names)):
        codes = np.asarray(codes, dtype=np.int32)
        if codes.min() < 0 or codes.max() >= len(names):
            names, codes = ["imported"], np.zeros(len(mesh.faces), dtype=np.int32)
    else:
        names, codes = ["imported"], np.zeros(len(mesh.faces), dtype=np.int32)
    mesh.metadata = {
        "face_region": codes,
        "region_names": list(names),
        "reference": reference,
        "repairs": repairs,
        "source": str(p),
    }
    return mesh


def _reference_from(ref) -> dict | None:
    """Reference values from file metadata, or ``None`` when absent or not valid."""
    if not isinstance(ref, dict):
        return None
    try:
        area = float(ref["area"])
        length = float(ref["length"])
        point = [float(c) for c in ref.get("moment_point", (0.0, 0.0, 0.0))]
    except (KeyError, TypeError, ValueError):
        return None
    if not (math.isfinite(area) and area > 0 and math.isfinite(length) and length > 0
            and len(point) == 3 and all(math.isfinite(c) for c in point)):
        return None
    return {"area": area, "length": length, "moment_point": point}


def _carried_reference(p: Path) -> dict | None:
    """Reference values an aeroshell STL header or PLY comment carries (see :func:`export`)."""
    import json

    suffix = p.suffix.lower()
    try:
        with open(p, "rb") as fh:
            head = fh.read(80 if suffix == ".stl" else 4096)
    except OSError:
        return None
    text = head.decode("latin-1")
    if suffix == ".ply":
        for line in text.split("end_header", 1)[0].splitlines():
            if line.startswith(f"comment {REFERENCE_TAG} "):
                try:
                    return _reference_from(json.loads(line.split(" ", 2)[2]))
                except ValueError:
                    return None
    if suffix == ".stl" and text.startswith(REFERENCE_TAG + " "):
        try:
            vals = dict(kv.split("=", 1) for kv in text[len(REFERENCE_TAG) + 1:].split())
            return _reference_from({"area": vals["S"], "length": vals["L"],
                                    "moment_point": vals["P"].split(",")})
        except (KeyError, ValueError):
            return None
    return None


def export(mesh: trimesh.Trimesh, path: str | os.PathLike) -> Path:
    """Write ``mesh`` to STL, OBJ, PLY or GLB (chosen by suffix) without partial files.

    The reference values (``metadata["reference"]``) travel with the file so that
    :func:`load` gives them back: in a GLB's metadata (with the region tags), in a PLY
    ``comment aeroshell-reference {"area": ..., "length": ..., "moment_point": [...]}`` header
    line, in a binary STL's 80-byte header as ``aeroshell-reference S=... L=... P=x,y,z``
    (10 significant digits). OBJ carries none.
    """
    p = Path(path)
    fmt = EXPORT_FORMATS.get(p.suffix.lower())
    if fmt is None:
        raise ValueError(
            f"output file {p.name!r} must end in one of {', '.join(EXPORT_FORMATS)}"
        )
    ref = _reference_from((mesh.metadata or {}).get("reference"))
    with atomic_path(p) as tmp:
        if fmt == "stl":
            data = bytearray(trimesh.exchange.stl.export_stl(mesh))
            if ref is not None:
                head = (f"{REFERENCE_TAG} S={ref['area']:.10g} L={ref['length']:.10g} P="
                        + ",".join(f"{c:.10g}" for c in ref["moment_point"])).encode()
                if len(head) <= 80:
                    data[:80] = head.ljust(80, b" ")
            tmp.write_bytes(bytes(data))
        elif fmt == "ply":
            import json

            data = trimesh.exchange.ply.export_ply(mesh)
            if ref is not None:
                line = f"comment {REFERENCE_TAG} {json.dumps(ref)}\n".encode()
                first = data.index(b"\n") + 1  # after "ply", before the format line
                second = data.index(b"\n", first) + 1
                data = data[:second] + line + data[second:]
            tmp.write_bytes(data)
        else:
            mesh.export(tmp, file_type=fmt)
    return p
