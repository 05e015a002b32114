"""The generated blocks of the docs scripts: the text between a BEGIN and an END marker of a
Markdown file replaced by a script's output (the markers kept)."""

from __future__ import annotations

import sys
from pathlib import Path


def cpu() -> str:
    """The CPU's model name with its family and model (benchmarks/machine.py's), for the
    line of a generated block that states its run times."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    import machine

    return machine.cpu_model()


def write_block(path: Path, begin: str, end: str, block: str) -> None:
    """Replace ``begin ... end`` in ``path`` by ``block`` (which starts with ``begin`` and
    ends with ``end``); a file without the block is an error (nothing written)."""
    text = path.read_text(encoding="utf-8")
    if begin not in text:
        raise SystemExit(f"{path} has no {begin} block")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    path.write_text(head + block + tail, encoding="utf-8")
