"""Safe file output (a temporary file in the target folder, then a rename) and the file
format of aeroshell's tables, flights and databases.

A command that fails half-way therefore never leaves a partial file behind.

Files any tool reads: a ``.csv`` aeroshell writes is a plain CSV (``pandas.read_csv(path)``
gives its columns and dtypes) and its metadata (summary, reference, provenance) goes in a
**sidecar** named by adding ``.json`` to the CSV's whole name (``pf.csv`` -> ``pf.csv.json``,
:func:`sidecar_of`); a ``.parquet`` keeps its metadata in the schema. The two files of a CSV
are written and replaced together; move or copy them together.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; rename it onto ``path`` on success.

    Parameters
    ----------
    path
        The final file name. Its folder is created if missing.
    suffix
        Suffix of the temporary file (defaults to the suffix of ``path``, so that
        libraries which choose a format from the file name still work).

    On any exception the temporary file is removed and ``path`` is untouched.
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{final.name}.", suffix=final.suffix if suffix is None else suffix,
        dir=final.parent,
    )
    os.close(fd)
    tmp_path = Path(tmp)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp_path, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual mode
    try:
        yield tmp_path
        os.replace(tmp_path, final)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        raise


#: Suffix added to a CSV file's whole name to name its metadata sidecar: ``pf.csv`` ->
#: ``pf.csv.json``. Parquet files keep their metadata in the schema and have no sidecar.
SIDECAR_SUFFIX = ".json"
#: Format number of a sidecar (the ``sidecar_format`` key).
SIDECAR_FORMAT = 1


def sidecar_of(path: str | os.PathLike) -> Path:
    """The metadata sidecar of a CSV file: the same name with ``.json`` added (``pf.csv`` ->
    ``pf.csv.json``)."""
    p = Path(path)
    return p.with_name(p.name + SIDECAR_SUFFIX)


def has_sidecar(path: str | os.PathLike) -> bool:
    """Whether files written at ``path`` by :func:`write_frame` carry a sidecar (a ``.csv``)."""
    return Path(path).suffix.lower() == ".csv"


def _kind(csv_tag: str) -> str:
    return csv_tag.strip().lstrip("#").strip()  # "# aeroshell-table " -> "aeroshell-table"


def _float_text(fmt: str):
    """A ``to_csv`` float formatter: ``fmt % x`` with ``.0`` added to an integral text."""

    def text(x: float) -> str:
        t = fmt % x
        return t + ".0" if t.lstrip("-").isdigit() else t

    return text


def write_frame(path: str | os.PathLike, frame, blob: str, csv_tag: str,
                parquet_key: bytes = b"aeroshell", float_format: str = "%.17g") -> Path:
    """Write a pandas frame with a JSON metadata ``blob``, atomically, by the file's suffix.

    ``.csv``: a plain CSV (one header row, then the rows; ``pandas.read_csv(path)`` reads it)
    and, beside it, the sidecar :func:`sidecar_of` (``pf.csv.json``): a JSON object
    ``{"kind": "aeroshell-flight", "sidecar_format": 1, "rows": n, "dtypes": {column: dtype},
    "metadata": {...}}``, ``metadata`` being ``blob`` decoded and ``kind`` the ``csv_tag``
    without its ``#`` (``"# aeroshell-table "`` -> ``"aeroshell-table"``). A float is always
    written with a decimal point or an exponent (``0.0``, not ``0``), so that ``read_csv``
    gives a float column a float dtype. Both files are written to temporaries and renamed
    together (the sidecar first).
    ``.parquet``: the frame with ``blob`` in the schema metadata under ``parquet_key``. The
    one file format of aeroshell's tables, flights and databases.
    """
    import json

    p = Path(path)
    if has_sidecar(p):
        side = sidecar_of(p)
        doc = {"kind": _kind(csv_tag), "sidecar_format": SIDECAR_FORMAT,
               "rows": int(len(frame)),
               "dtypes": {str(c): str(t) for c, t in frame.dtypes.items()},
               "metadata": json.loads(blob)}
        with atomic_path(p) as tmp, atomic_path(side) as side_tmp:
            with open(tmp, "w", encoding="utf-8", newline="") as fh:
                frame.to_csv(fh, index=False, float_format=_float_text(float_format))
            side_tmp.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
        return p
    with atomic_path(p) as tmp:
        import pyarrow as pa
        import pyarrow.parquet as pq

        t = pa.Table.from_pandas(frame, preserve_index=False)
        md = dict(t.schema.metadata or {})
        md[parquet_key] = blob.encode()
        pq.write_table(t.replace_schema_metadata(md), tmp)
    return p


def read_frame(path: str | os.PathLike, csv_tag: str, parquet_key: bytes = b"aeroshell"):
    """Read what :func:`write_frame` wrote: ``(frame, metadata)``, the metadata JSON-decoded.

    A ``.csv`` is read with ``pandas.read_csv`` and its metadata from the sidecar
    :func:`sidecar_of`; a CSV written before the sidecar (first line ``csv_tag + json``) is
    still read. Raises ``ValueError`` (the reason, one line, without the CSV's own name) when
    the sidecar is missing, is not JSON or is of another kind (its ``rows`` and ``dtypes``
    describe the CSV for a reader; they are not checked, so a CSV edited by hand still reads);
    pyarrow and parser errors pass through to the caller.
    """
    import json

    p = Path(path)
    if has_sidecar(p):
        import pandas as pd

        with open(p, encoding="utf-8") as fh:
            first = fh.readline()
            if first.startswith(csv_tag):  # the format before the sidecar: one header line
                blob = json.loads(first[len(csv_tag):])
                return pd.read_csv(fh), blob
        side = sidecar_of(p)
        if not side.is_file():
            raise ValueError(f"its metadata sidecar {side.name!r} is missing; aeroshell "
                             "writes one beside every CSV, keep the two files together")
        try:
            doc = json.loads(side.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ValueError(f"its sidecar {side.name!r} is not JSON ({exc})") from None
        kind = _kind(csv_tag)
        if not isinstance(doc, dict) or doc.get("kind") != kind or "metadata" not in doc:
            got = doc.get("kind") if isinstance(doc, dict) else type(doc).__name__
            raise ValueError(f"its sidecar {side.name!r} is not {kind!r} metadata (kind "
                             f"{got!r})")
        frame = pd.read_csv(p)
        return frame, doc["metadata"]
    import pyarrow.parquet as pq

    t = pq.read_table(p)
    raw = (t.schema.metadata or {}).get(parquet_key)
    if raw is None:
        raise ValueError(f"no {parquet_key.decode()!r} metadata in the Parquet schema")
    return t.to_pandas(), json.loads(raw.decode())
