"""PNG plot of a CG trim line over the vehicle outline, like the paper's Figure 2.

The outline is the section of the mesh by its symmetry plane (``y = 0``), drawn in the
body frame (``x`` aft to the right, ``z`` up). The stable part of the line (``Cm_alpha < 0``)
is coloured by ``Cm_alpha`` (per rad, colour bar); the unstable part is red.
Rendering uses matplotlib's Agg back end (no display needed); the file is written atomically.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


def outline(mesh) -> np.ndarray:
    """Segments ``(n, 2, 2)`` of the symmetry-plane section of ``mesh`` in ``(x, z)`` (m).

    The plane is offset by a negligible ``1e-9`` of the body size so that it does not run
    through the vertices of a body of revolution.
    """
    from trimesh.intersections import mesh_plane

    size = float(np.linalg.norm(np.ptp(np.asarray(mesh.vertices), axis=0)))
    seg = mesh_plane(mesh, plane_normal=[0.0, 1.0, 0.0], plane_origin=[0.0, 1e-9 * size, 0.0])
    seg = np.asarray(seg, dtype=float).reshape(-1, 2, 3)
    return seg[:, :, [0, 2]]


def trim_figure(mesh, line, *, title: str | None = None):
    """The trim-line figure of ``line`` (:class:`aeroshell.aero.trim.TrimLine`) over the
    symmetry-plane section of ``mesh`` (m, body frame), as a matplotlib Figure made without pyplot:
    the stable part of the line coloured by its C_m,alpha (1/rad), the unstable part red.
    ``title`` defaults to the trim angle."""
    from aeroshell.geometry.plotting import subplots
    from matplotlib.collections import LineCollection

    fig, ax = subplots(figsize=(8, 5))
    ax.add_collection(LineCollection(outline(mesh), colors="0.2", linewidths=1.0))
    pts = np.asarray(line.points, dtype=float)
    cma = np.asarray(line.cm_alpha, dtype=float)
    stable = np.asarray(line.stable, dtype=bool)
    segs = np.stack([pts[:-1], pts[1:]], axis=1)
    # only join consecutive points of the same chord (the point spacing jumps between)
    step = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    keep = step <= 3.0 * np.median(step) if step.size else step.astype(bool)
    mid = 0.5 * (cma[:-1] + cma[1:])
    seg_stable = stable[:-1] & stable[1:]
    s_ok = keep & seg_stable
    u_ok = keep & ~seg_stable
    if s_ok.any():
        vmin = float(mid[s_ok].min())
        vmax = min(0.0, float(mid[s_ok].max()))
        if vmax <= vmin:
            vmin, vmax = vmin - 1e-6, vmin + 1e-6
        lc = LineCollection(segs[s_ok], cmap="viridis", linewidths=3.0)
        lc.set_array(mid[s_ok])
        lc.set_clim(vmin, vmax)
        ax.add_collection(lc)
        cb = fig.colorbar(lc, ax=ax, fraction=0.046, pad=0.04)
        cb.set_label(r"$C_{m,\alpha}$ (1/rad), stable")
    if u_ok.any():
        ax.add_collection(LineCollection(segs[u_ok], colors="red", linewidths=3.0,
                                         label=r"unstable ($C_{m,\alpha} \geq 0$)"))
        ax.legend(loc="best")
    lo, hi = np.asarray(mesh.bounds, dtype=float)
    pad = 0.05 * max(hi[0] - lo[0], hi[2] - lo[2])
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[2] - pad, hi[2] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, aft from the nose)")
    ax.set_ylabel("z (m, up)")
    ax.grid(True, alpha=0.3)
    ax.set_title(title or rf"CG trim line at $\alpha_T$ = {math.degrees(line.alpha):g}°")
    return fig


def plot_trim_line(mesh, line, path, *, title: str | None = None, dpi: int = 150) -> Path:
    """Write :func:`trim_figure` of ``line`` (:class:`aeroshell.aero.trim.TrimLine`) over ``mesh``.

    Parameters
    ----------
    mesh
        The vehicle (m, body frame).
    line
        The trim line (its ``points``, ``cm_alpha``, ``stable``).
    path
        Output file; the suffix chooses the format (``.png`` recommended).
    title
        Figure title (default: the trim angle).
    dpi
        Resolution.

    Returns
    -------
    pathlib.Path
    """
    from aeroshell.geometry.plotting import save

    p = Path(path)
    if p.suffix.lower() not in (".png", ".pdf", ".svg"):
        raise ValueError(f"plot file must end in .png, .pdf or .svg, got {p.name!r}")
    return save(trim_figure(mesh, line, title=title), p, dpi=dpi, bbox_inches="tight")
