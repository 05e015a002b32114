"""The checks every floor uses, at the bottom of the import graph (it imports nothing of the
project): :mod:`aeroshell.checks.validate`, one user-facing value against its type and
range, one line naming the parameter; :mod:`aeroshell.checks.schema`, a whole input file
(case or study TOML) against its declared tables, keys, types and ranges."""

# one import root (issue 19): refuse the bare top-level name
if not __name__.startswith("aeroshell."):
    raise ImportError(f"{__name__!r} is part of aeroshell: import aeroshell.{__name__}")
