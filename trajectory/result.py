"""A flown trajectory: :class:`FlightResult` (history, summary) and its files."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Kind of a flight's CSV metadata (sidecar ``kind`` ``aeroshell-flight``; the first line of a
#: CSV written before the sidecar).
_CSV_TAG = "# aeroshell-flight "


@dataclass
class FlightResult:
    """A flown trajectory: ``history`` (pandas DataFrame, :data:`HISTORY_COLUMNS`),
    ``summary`` (dict, JSON-ready), ``config``."""

    history: object
    summary: dict
    config: object = None

    def write(self, path):
        """Write the history as ``.parquet`` or ``.csv`` (by suffix) atomically, with the
        summary in the metadata (Parquet key ``aeroshell``; a CSV is plain, its summary in the
        sidecar ``<name>.csv.json``, see :mod:`geometry.files`)."""
        import json
        from pathlib import Path

        from geometry.files import write_frame

        p = Path(path)
        suffix = p.suffix.lower()
        if suffix not in (".csv", ".parquet"):
            raise ValueError(f"flight file must end in .csv or .parquet, got {p.name!r}")
        if self.history is None:
            raise ValueError("the flight was run without a history (history=False): "
                             "nothing to write")
        blob = json.dumps({"format": 1, "summary": clean_json(self.summary)}, allow_nan=False)
        return write_frame(p, self.history, blob, _CSV_TAG, float_format="%.10g")


def read_flight(path) -> FlightResult:
    """Read a file written by :meth:`FlightResult.write` (history and summary)."""
    from pathlib import Path

    from geometry.files import read_frame

    p = Path(path)
    if not p.is_file():
        raise ValueError(f"flight file {str(p)!r} does not exist or is not a file")
    try:
        df, blob = read_frame(p, _CSV_TAG)
    except ValueError as exc:
        raise ValueError(f"{p.name}: not an aeroshell flight file ({exc})") from None
    return FlightResult(df, blob["summary"])


def clean_json(obj):
    """NaN and infinities to None, numpy scalars and arrays to Python (for JSON)."""
    if isinstance(obj, dict):
        return {str(k): clean_json(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [clean_json(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return clean_json(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
