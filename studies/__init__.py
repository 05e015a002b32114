"""Design-space studies: TOML factors and levels expanded into cases, evaluated through one
executor interface (serial, joblib, dask.distributed), with results appended case by case to a
resumable store.

Floor 5 of the house (``ARCHITECTURE.md``): it may import geometry, aero, trajectory and sizing;
only the viewer and the ``aeroshell`` command sit above it.

Modules
-------
study
    The study file format, built-in studies, expansion into cases with spawned seeds.
store
    The append-only SQLite result store (resume, failed cases kept with their error).
executors
    The dask.distributed executor, registered into :mod:`aeroshell.sizing.executors` (the one
    executor interface: serial, joblib, dask; ``map(fn, items, catch) -> (index, result)``).
run
    Runs the pending cases of a study into its store, with a progress bar.
evaluators
    What a case computes, by name (``packaging``, ``size``, ``dispersion``) or
    ``"module:function"``.
sizing_cases
    Study settings -> a sizing problem (a case file with overrides; ``studies/cases``).
dispersions
    Monte Carlo dispersions of an optimised design.
report, figures, headlines
    CSV, paper-style PNG figures and the HTML page with the paper's headline numbers.
"""

# one import root (issue 19): refuse the bare top-level name
if not __name__.startswith("aeroshell."):
    raise ImportError(f"{__name__!r} is part of aeroshell: import aeroshell.{__name__}")
