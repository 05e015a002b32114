"""trimesh imported on first use, not when the geometry modules are imported.

The shape classes (parameters, validation, areas and volumes in closed form) are what the
trajectory, sizing and study floors read; only building, loading or exporting a mesh needs
trimesh, whose import (with scipy.spatial, networkx, shapely, rtree) is about 0.6 s: a
``fly`` or ``size`` command and a fresh study worker need not pay it. ``from
aeroshell.geometry._lazy import trimesh`` gives a stand-in whose first attribute access imports the
real module (the type annotations of the geometry modules are strings, never evaluated at import).
"""

from __future__ import annotations

import importlib


class _LazyModule:
    __slots__ = ("_name",)

    def __init__(self, name: str):
        self._name = name

    def __getattr__(self, attr: str):
        return getattr(importlib.import_module(self._name), attr)

    def __repr__(self) -> str:
        return f"<lazy module {self._name!r}>"


trimesh = _LazyModule("trimesh")
