"""aeroshell: conceptual design of Mars entry vehicles.

One import root: the floors live in the repository's top-level folders (``checks/``,
``geometry/``, ``aero/``, ``trajectory/``, ``sizing/``, ``studies/``, ``viewer/``) and are
imported as ``aeroshell.checks``, ``aeroshell.geometry``, ... A wheel installs them inside
this package (pyproject's ``package-dir`` mapping); an editable install maps them with
setuptools' finder. In a plain source checkout (the repository root on ``sys.path``) the
floors sit beside this folder, not in it; :class:`_SourceFloors` then maps exactly the names
``aeroshell.<floor>`` onto ``<root>/<floor>`` (nothing else of the root, so no folder is
importable under two names), and each floor's ``__init__`` refuses to be imported under its
bare top-level name.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

#: The floors, bottom up (imports flow one way: tests/unit/test_import_rules.py).
FLOORS = ("checks", "geometry", "aero", "trajectory", "sizing", "studies", "viewer")

_HERE = Path(__file__).resolve().parent


class _SourceFloors:
    """Meta-path finder for a source checkout: ``aeroshell.<floor>`` -> ``<root>/<floor>``.

    Only the floor names are claimed; their submodules are then found by the ordinary
    path finder through the floor's ``__path__``.
    """

    def __init__(self, root: Path):
        self.root = root

    def find_spec(self, fullname, path=None, target=None):
        prefix, _, floor = fullname.partition(".")
        if prefix != __name__ or floor not in FLOORS:
            return None
        init = self.root / floor / "__init__.py"
        if not init.is_file():
            return None
        return importlib.util.spec_from_file_location(
            fullname, init, submodule_search_locations=[str(self.root / floor)])


def _map_source_floors() -> None:
    if (_HERE / FLOORS[0] / "__init__.py").is_file():
        return  # an installed wheel: the floors are inside this package
    root = _HERE.parent
    if not (root / FLOORS[0] / "__init__.py").is_file():
        return  # neither layout: leave the import system alone
    if not any(type(f).__name__ == "_SourceFloors" and getattr(f, "root", None) == root
               for f in sys.meta_path):
        sys.meta_path.insert(0, _SourceFloors(root))


_map_source_floors()


def _setting_error(step) -> str | None:
    """Run one start-up step; the message of its ValueError (a bad switch), else None."""
    try:
        step()
    except ValueError as exc:
        return str(exc)
    return None


def _start() -> tuple[str | None, str | None]:
    """The two start-up steps, before anything of the project imports numpy or numba:

    - numba's target and numpy's loops pinned to x86-64-v3 (:mod:`aeroshell.checks.arithmetic`:
      the same optima on every x86-64 machine);
    - numba's start without importing ``scipy.linalg`` (:mod:`aeroshell.checks.numba_blas`:
      0.05-0.18 s of a command that runs a kernel, here).
    """
    from aeroshell.checks import arithmetic, numba_blas

    return _setting_error(arithmetic.pin), _setting_error(numba_blas.install)


#: Why the portable arithmetic could not be set (a bad ``AEROSHELL_ARITHMETIC``), and why
#: numba's BLAS check could not be served (a bad ``AEROSHELL_NUMBA_BLAS``), or None each; the
#: command line reports them as its one-line error.
ARITHMETIC_ERROR, NUMBA_BLAS_ERROR = _start()
