# one import root (issue 19): refuse the bare top-level name
if not __name__.startswith("aeroshell."):
    raise ImportError(f"{__name__!r} is part of aeroshell: import aeroshell.{__name__}")
