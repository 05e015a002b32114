"""Figures for the library without pyplot: no backend is switched, no global figure registry
grows, so a Jupyter session's backend and its open figures are left alone.

Every plotting function of the project makes its figure with :func:`subplots` and returns the
:class:`matplotlib.figure.Figure`: a user restyles it, saves it, or shows it in a notebook with
``display(fig)`` once the kernel displays Figures as PNG (docs/api.md). The
functions that write files save it with :func:`save` (atomically, the format from the suffix)
or :func:`png_bytes`. matplotlib is imported here only when a figure is made.
"""

from __future__ import annotations

import io
from pathlib import Path


def subplots(nrows: int = 1, ncols: int = 1, *, figsize=None, dpi=None, **kwargs):
    """A new ``(Figure, axes)`` pair, as :func:`matplotlib.pyplot.subplots` gives, without
    pyplot. ``figsize`` in inches, ``dpi`` dots per inch; ``kwargs`` go to
    :meth:`matplotlib.figure.Figure.subplots` (``sharex``, ...)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    return fig, fig.subplots(nrows, ncols, **kwargs)


def save(fig, path, **kwargs) -> Path:
    """Write ``fig`` to ``path`` (atomically: a temporary file renamed; the format from the
    suffix); ``kwargs`` go to :meth:`~matplotlib.figure.Figure.savefig`. Returns the path."""
    from aeroshell.geometry.files import atomic_path

    p = Path(path)
    with atomic_path(p) as tmp:
        fig.savefig(tmp, format=p.suffix.lower().lstrip(".") or "png", **kwargs)
    return p


def png_bytes(fig, *, tight: bool = True, **kwargs) -> bytes:
    """The PNG of ``fig`` (after :meth:`~matplotlib.figure.Figure.tight_layout` unless
    ``tight`` is false)."""
    if tight:
        fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", **kwargs)
    return buf.getvalue()
