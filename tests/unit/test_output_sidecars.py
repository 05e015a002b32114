"""A CSV output and its metadata sidecar (``NAME.csv.json``) are one output of the planner
(``aeroshell.commands._outputs``): committed together or not at all, both checked against the
command's inputs, and an old sidecar never left describing a new plain CSV."""

from __future__ import annotations

import json

import pandas as pd
import pytest
from aeroshell.geometry.files import read_frame, sidecar_of, write_frame

from aeroshell.commands._outputs import OutputError, plan_outputs

TAG = "# aeroshell-table "


def _frame(k: float) -> pd.DataFrame:
    return pd.DataFrame({"a": [0.0, 1.0, k], "b": [1, 2, 3], "c": ["x", "y", "z"]})


def _write(path, k):
    write_frame(path, _frame(k), json.dumps({"k": k}), TAG)


def test_sidecar_is_named_by_adding_json():
    assert sidecar_of("run/pf.csv").as_posix() == "run/pf.csv.json"


def test_write_and_read_a_plain_csv_with_its_sidecar(tmp_path):
    p = tmp_path / "t.csv"
    _write(p, 2.5)
    assert p.read_text().splitlines()[0] == "a,b,c"
    plain = pd.read_csv(p)
    assert plain["a"].dtype == float and plain["b"].dtype == "int64"  # 0.0 written as "0.0"
    frame, meta = read_frame(p, TAG)
    assert meta == {"k": 2.5} and frame["a"].tolist() == [0.0, 1.0, 2.5]
    side = json.loads(sidecar_of(p).read_text())
    assert side["kind"] == "aeroshell-table" and side["rows"] == 3
    with pytest.raises(ValueError, match="not 'aeroshell-flight' metadata"):
        read_frame(p, "# aeroshell-flight ")


def test_a_csv_written_before_the_sidecar_still_reads(tmp_path):
    p = tmp_path / "old.csv"
    p.write_text(TAG + json.dumps({"k": 1}) + "\na,b\n1.0,2\n")
    frame, meta = read_frame(p, TAG)
    assert meta == {"k": 1} and frame.shape == (1, 2)


def test_commit_renames_the_csv_and_its_sidecar_together(tmp_path):
    target = tmp_path / "out.csv"
    outputs = plan_outputs(files={"--output": target})
    with outputs.commit():
        _write(outputs["--output"], 1.0)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv", "out.csv.json"]
    assert read_frame(target, TAG)[1] == {"k": 1.0}


def test_a_failure_in_the_block_keeps_the_old_pair(tmp_path):
    target = tmp_path / "out.csv"
    _write(target, 1.0)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    outputs = plan_outputs(files={"--output": target})
    with pytest.raises(RuntimeError), outputs.commit():
        _write(outputs["--output"], 2.0)  # both temporaries written, then the command fails
        raise RuntimeError("late failure")
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_a_failed_rename_of_the_csv_restores_the_old_sidecar(tmp_path, monkeypatch):
    import os

    target = tmp_path / "out.csv"
    _write(target, 1.0)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    outputs = plan_outputs(files={"--output": target})
    real = os.replace

    def replace(src, dst):
        if str(dst) == str(target):  # the sidecar has been renamed already
            raise OSError(28, "No space left on device", str(src))
        return real(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OutputError, match="No space left"), outputs.commit():
        _write(outputs["--output"], 2.0)
    monkeypatch.setattr(os, "replace", real)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_a_plain_csv_over_an_aeroshell_csv_removes_the_old_sidecar(tmp_path):
    target = tmp_path / "out.csv"
    _write(target, 1.0)
    outputs = plan_outputs(files={"--csv": target})
    with outputs.commit():
        _frame(3.0).to_csv(outputs["--csv"], index=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]


def test_the_sidecar_counts_in_the_output_is_an_input_check(tmp_path):
    table = tmp_path / "t.csv"
    _write(table, 1.0)
    with pytest.raises(OutputError, match="sidecar .* is also an input"):
        plan_outputs(files={"--output": table}, inputs=[sidecar_of(table)])
    with pytest.raises(OutputError, match="is also an input"):  # the input's own sidecar
        plan_outputs(files={"--html": sidecar_of(table)}, inputs=[table])
    sidecar_of(tmp_path / "x.csv").mkdir()
    with pytest.raises(OutputError, match="sidecar .* is not a regular file"):
        plan_outputs(files={"--output": tmp_path / "x.csv"})
