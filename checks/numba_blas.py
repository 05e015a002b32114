"""numba's start without ``scipy.linalg``: its BLAS probe served by the one extension module
it looks for.

Why. When numba initialises its CPU target (the first kernel a process compiles or loads from
its cache), ``numba.np.arraymath`` checks that BLAS is there by importing
``scipy.linalg.cython_blas``. Importing that submodule imports the ``scipy.linalg`` package
first, and with it much of scipy (``scipy._lib._util``, the array-API layer, numpy's f2py, the
decompositions): 0.17-0.20 s of a cached kernel's start here, 0.05-0.18 s of a command's,
for a package that ``aeroshell aero``, ``fly`` and ``size`` never use
(``benchmarks/bench_commands.py`` times a cached kernel's start both ways).

What. :func:`install` (called by ``aeroshell/__init__``) puts a finder at the front of
``sys.meta_path``. When ``numba.np.arraymath`` is about to be imported and ``scipy.linalg`` is
not yet, the finder imports ``scipy`` (whose ``_distributor_init`` loads the BLAS library
scipy ships) and loads the extension module ``scipy/linalg/cython_blas`` itself, registered
as ``scipy.linalg.cython_blas``: numba's probe finds it, and a kernel that uses BLAS
(``np.dot``) gets its function pointers from it as before. When ``scipy.linalg`` is imported
later, the finder has its loader set the package's ``cython_blas`` attribute to that module
(what a plain import would have done), and is done.

Nothing changes where ``scipy.linalg`` is already imported, where numba has already started,
where the extension is not a file in ``scipy/linalg``, or where loading it fails (numba's own
import then runs). ``AEROSHELL_NUMBA_BLAS=scipy`` leaves numba's probe alone.

Imports only the standard library (it runs on every start, ``--help`` included).
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import os
import sys

#: The switch: ``direct`` (the default: the extension loaded alone) or ``scipy`` (numba's own
#: import of it, through the ``scipy.linalg`` package).
SWITCH = "AEROSHELL_NUMBA_BLAS"
#: The module whose import runs numba's BLAS probe.
TRIGGER = "numba.np.arraymath"
PACKAGE = "scipy.linalg"
MODULE = "scipy.linalg.cython_blas"


def extension_path() -> str | None:
    """The file of ``scipy.linalg.cython_blas`` (None: no scipy, or not a file there). Finds
    it without importing scipy."""
    spec = importlib.util.find_spec("scipy")
    for base in (spec.submodule_search_locations or []) if spec else []:
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            path = os.path.join(base, "linalg", "cython_blas" + suffix)
            if os.path.isfile(path):
                return path
    return None


def load_cython_blas() -> bool:
    """Load ``scipy.linalg.cython_blas`` without the ``scipy.linalg`` package and register it
    under its name; True when this call loaded it. False, with nothing changed, where either
    is already imported, the file is not found, or loading fails."""
    if MODULE in sys.modules or PACKAGE in sys.modules:
        return False
    path = extension_path()
    if path is None:
        return False
    try:
        import scipy  # noqa: F401  (its _distributor_init loads the BLAS library it ships)

        loader = importlib.machinery.ExtensionFileLoader(MODULE, path)
        spec = importlib.util.spec_from_file_location(MODULE, path, loader=loader)
        module = importlib.util.module_from_spec(spec)
        sys.modules[MODULE] = module
        loader.exec_module(module)
    except Exception:  # noqa: BLE001  (any failure: numba's own import runs instead)
        sys.modules.pop(MODULE, None)
        return False
    return True


class _PackageLoader:
    """``scipy.linalg``'s own loader, which then sets the package's ``cython_blas``."""

    def __init__(self, loader):
        self.loader = loader

    def create_module(self, spec):
        return self.loader.create_module(spec)

    def exec_module(self, module):
        module.__loader__ = module.__spec__.loader = self.loader
        self.loader.exec_module(module)
        blas = sys.modules.get(MODULE)
        if blas is not None and not hasattr(module, "cython_blas"):
            module.cython_blas = blas


class Finder:
    """The meta-path finder of the module docstring (it finds nothing itself). Done, it
    stays on ``sys.meta_path`` inactive: taking itself off while the import system iterates
    that list would make the iteration skip the finder after it."""

    def __init__(self):
        self.active = True

    def find_spec(self, fullname, path=None, target=None):
        if not self.active:
            return None
        if fullname == TRIGGER:
            self.active = load_cython_blas()  # else nothing to do: numba's own import runs
            return None
        if fullname == PACKAGE:
            self.active = False
            if MODULE not in sys.modules or fullname in sys.modules:  # (a reload: its own spec)
                return None
            spec = importlib.util.find_spec(fullname)
            if spec is not None and spec.loader is not None:
                spec.loader = _PackageLoader(spec.loader)
            return spec
        return None


def installed() -> bool:
    """Whether an active finder is on ``sys.meta_path``."""
    return any(isinstance(f, Finder) and f.active for f in sys.meta_path)


def install(environ=None) -> bool:
    """Put the finder first on ``sys.meta_path`` unless the switch (in ``environ``, default
    ``os.environ``) says ``scipy``, numba has started or ``scipy.linalg`` is imported
    already; True when it is installed. A switch of another value: ValueError, nothing
    installed."""
    environ = os.environ if environ is None else environ
    choice = environ.get(SWITCH, "direct").strip().lower() or "direct"
    if choice not in ("direct", "scipy"):
        raise ValueError(f"{SWITCH}={environ[SWITCH]!r}: must be 'direct' or 'scipy'")
    if choice == "scipy" or TRIGGER in sys.modules or PACKAGE in sys.modules:
        return False
    if not installed():
        sys.meta_path.insert(0, Finder())
    return True
