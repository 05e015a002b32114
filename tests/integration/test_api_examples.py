"""docs/api.md's examples run and print what the page shows: every ```pycon block, in order, in
one session (doctest's rules: the lines after ``>>>`` are the expected output, ``...`` matches
anything, runs of whitespace compare equal). The numbers the page publishes are these."""

from __future__ import annotations

import doctest
import re
import tempfile
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "api.md"
_BLOCK = re.compile(r"^```pycon\n(.*?)^```", re.S | re.M)


def _blocks() -> list[str]:
    return _BLOCK.findall(PAGE.read_text(encoding="utf-8"))


def test_page_has_examples_for_every_floor():
    text = PAGE.read_text(encoding="utf-8")
    blocks = _blocks()
    assert len(blocks) >= 15
    for floor in ("geometry", "aero", "trajectory", "sizing", "studies"):
        assert f"(`{floor}`)" in text and any(f"from aeroshell.{floor}" in b for b in blocks), floor


def test_examples_print_what_the_page_shows(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # the page's mkdtemp folders
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    globs: dict = {"__name__": "api_examples"}
    report: list[str] = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the examples' own warnings are not their output
        for i, block in enumerate(_blocks()):
            test = parser.get_doctest(block, globs, f"docs/api.md block {i + 1}", str(PAGE), 0)
            runner.run(test, out=report.append, clear_globs=False)
            globs = test.globs  # a DocTest runs in a copy: the next block continues it
    results = runner.summarize(verbose=False)
    assert results.attempted > 60
    assert results.failed == 0, "\n".join(report)
