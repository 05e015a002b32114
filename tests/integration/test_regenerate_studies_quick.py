"""docs/regenerate_studies.py end to end on the quick studies: it runs (and resumes) the
studies into their stores, copies the CSVs and figures, records the manifest, and rewrites the
generated blocks of a copy of the docs from what it ran."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_quick_run_writes_results_manifest_and_docs_and_resumes(regen, tmp_path):
    import pandas as pd
    from aeroshell.studies import tables

    docs = tmp_path / "tree"
    for rel in regen.MARKDOWN:
        (docs / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(ROOT / rel, docs / rel)
    results = tmp_path / "results"
    argv = ["--quick", "--only", "paper-trades", "monte-carlo", "--workers", "1",
            "--runs", str(tmp_path / "runs"), "--results", str(results),
            "--docs-root", str(docs)]
    assert regen.main(argv) == 0

    trades = pd.read_csv(results / "paper-trades.csv")
    assert len(trades) == 2 and (trades["status"] == "ok").all()
    assert (results / "fig08_payload_best.png").stat().st_size > 1000
    assert (results / "dispersion.png").is_file()
    man = json.loads((results / "manifest.json").read_text())
    pt = man["studies"]["paper-trades"]
    assert pt["study"] == "paper-trades-quick" and pt["quick"] is True
    assert (pt["n_cases"], pt["computed"], pt["skipped"]) == (2, 2, 0)
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True,
                          text=True, check=False).stdout.strip()
    assert pt["commit"] == (head or "unknown") and pt["wall_seconds"] > 0
    assert man["machine"]["cpu"] and man["machine"]["cores"] >= 1
    assert man["studies"]["monte-carlo"]["n_cases"] == 8

    # the docs' blocks now hold the quick run's numbers, the text outside them is unchanged
    text = (docs / "docs" / "studies.md").read_text()
    want = tables.best_payload(trades)
    assert f"<!-- BEGIN generated:paper-trades-best-payload -->\n{want}\n" in text
    assert "8 samples" in text
    strip = regen._BLOCK.sub("", text)
    assert strip == regen._BLOCK.sub("", (ROOT / "docs" / "studies.md").read_text())
    assert regen.main(["--check", "--results", str(results), "--docs-root", str(docs)]) == 0

    # a rerun resumes: nothing computed again, the same CSV; --fresh computes everything
    with pytest.warns(UserWarning, match="cases resumed"):
        assert regen.main(argv) == 0
    pt = json.loads((results / "manifest.json").read_text())["studies"]["paper-trades"]
    assert (pt["computed"], pt["skipped"]) == (0, 2)
    assert pd.read_csv(results / "paper-trades.csv")["payload"].tolist() == \
        trades["payload"].tolist()
    assert regen.main([*argv, "--fresh", "--only", "monte-carlo"]) == 0
    mc = json.loads((results / "manifest.json").read_text())["studies"]["monte-carlo"]
    assert (mc["computed"], mc["skipped"]) == (8, 0)


def test_quick_refuses_to_write_the_published_results(regen):
    with pytest.raises(SystemExit) as e:
        regen.main(["--quick", "--only", "paper-trades"])
    assert e.value.code == 2


def test_case_subset_needs_one_study(regen):
    with pytest.raises(SystemExit) as e:
        regen.main(["--case", "x", "--results", "/nonexistent"])
    assert e.value.code == 2
