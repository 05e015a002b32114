"""The result store: append-only, resumable, failures recorded, one study per folder."""

from __future__ import annotations

import sqlite3
import warnings

import pytest
from aeroshell.studies import run as srun
from aeroshell.studies import study as st
from aeroshell.studies.store import Store


def _cases(n=3):
    s = st.Study(name="s", evaluate="packaging", factors={"k": list(range(n))})
    return s, st.expand(s)


def test_rows_round_trip_and_are_never_duplicated(tmp_path):
    s, cases = _cases()
    with Store(tmp_path / "run", s.as_dict()) as store:
        store.add(cases[0], "ok", {"payload": 1.5, "bad": float("nan")}, seconds=0.1)
        store.add(cases[2], "failed", error="ValueError: boom")
        with pytest.raises(sqlite3.IntegrityError):
            store.add(cases[0], "ok", {"payload": 2.0})
        rows = store.rows()
    assert [r["case_id"] for r in rows] == ["k=0", "k=2"]
    assert rows[0]["result"] == {"payload": 1.5, "bad": None}  # valid JSON, no bare NaN
    assert rows[0]["seed"] == cases[0].seed
    assert rows[1]["status"] == "failed" and rows[1]["error"] == "ValueError: boom"
    with Store(tmp_path / "run", s.as_dict()) as again:  # reopened: the rows are there
        assert again.recorded() == {"k=0", "k=2"} and again.recorded("failed") == {"k=2"}


def test_a_folder_holds_one_study(tmp_path):
    s, _ = _cases()
    Store(tmp_path / "run", s.as_dict()).close()
    other = st.Study(name="other", evaluate="packaging")
    with pytest.raises(ValueError, match="holds study 's', not 'other'"):
        Store(tmp_path / "run", other.as_dict())
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="is not a folder"):
        Store(tmp_path / "file", s.as_dict())


def fails_on_odd(case):
    if case.settings["k"] % 2:
        raise ValueError(f"odd k = {case.settings['k']}")
    return {"twice": 2 * case.settings["k"]}


def test_a_failing_case_is_recorded_and_the_study_goes_on(tmp_path):
    s = st.Study(name="s", evaluate=f"{__name__}:fails_on_odd", factors={"k": list(range(5))})
    summary = srun.run(s, tmp_path / "run", progress=False)
    assert (summary.computed, summary.failed, summary.skipped) == (5, 2, 0)
    with Store(tmp_path / "run", s.as_dict()) as store:
        rows = {r["case_id"]: r for r in store.rows()}
    assert rows["k=4"]["result"] == {"twice": 8}
    assert rows["k=3"]["status"] == "failed"
    assert rows["k=3"]["error"].startswith("ValueError: odd k = 3")
    # a rerun computes nothing; retry_failed re-runs exactly the failed ones
    assert srun.run(s, tmp_path / "run", progress=False).computed == 0
    again = srun.run(s, tmp_path / "run", retry_failed=True, progress=False)
    assert (again.computed, again.failed, again.skipped) == (2, 2, 3)


def test_unknown_evaluator_fails_before_any_work(tmp_path):
    s = st.Study(name="s", evaluate="nope", factors={"k": [1]})
    with pytest.raises(ValueError, match="unknown evaluator 'nope'"):
        srun.run(s, tmp_path / "run", progress=False)
    assert not (tmp_path / "run").exists()


# --------------------------------------------------------------- a store that knows its study
def echo(case):
    """A cheap evaluator: returns its settings' numbers."""
    return {"diameter": case.settings["diameter"], "k": case.settings["k"]}


def _echo_study(**fixed):
    return st.Study(name="echo", evaluate=f"{__name__}:echo",
                    fixed={"diameter": 4.5, "model": "newtonian", **fixed},
                    factors={"k": [1, 2]})


def test_a_rerun_with_changed_fixed_settings_is_refused_naming_the_change(tmp_path):
    """Issue row: [fixed] diameter 4.5 -> 9 and model changed gave "2 skipped, 0 computed"
    and the old results."""
    assert srun.run(_echo_study(), tmp_path / "run", progress=False).computed == 2
    changed = _echo_study(diameter=9, model="modified")
    with pytest.raises(ValueError) as err:
        srun.run(changed, tmp_path / "run", progress=False)
    msg = str(err.value)
    assert "[fixed] diameter 4.5 -> 9" in msg and "[fixed] model newtonian -> modified" in msg
    assert str(tmp_path / "run") in msg and "--restart" in msg
    # --restart: the old results are discarded, every case computed with the new settings
    again = srun.run(changed, tmp_path / "run", progress=False, restart=True)
    assert (again.computed, again.skipped) == (2, 0)
    with Store(tmp_path / "run", changed.as_dict()) as store:
        assert {r["result"]["diameter"] for r in store.rows()} == {9}


@pytest.mark.parametrize("change, phrase", [
    ({"seed": 5}, "seed 0 -> 5"),
    ({"evaluate": f"{__name__}:fails_on_odd"}, f"evaluate {__name__}:echo -> "),
    ({"factors": {"k": [1, 2], "j": [0]}}, "[factors] k -> j, k"),
    ({"cases": ({"label": "x", "k": 3},)}, "[[cases]] x: added"),
])
def test_every_part_of_the_definition_is_in_the_digest(tmp_path, change, phrase):
    base = _echo_study()
    Store(tmp_path / "run", base.as_dict()).close()
    other = st.Study(**{**dict(name=base.name, evaluate=base.evaluate, seed=base.seed,
                               fixed=base.fixed, factors=base.factors), **change})
    with pytest.raises(ValueError, match="run with another definition") as err:
        Store(tmp_path / "run", other.as_dict())
    assert phrase in str(err.value)


def test_the_aeroshell_version_is_in_the_digest(tmp_path, monkeypatch):
    from aeroshell.studies import store as sm

    Store(tmp_path / "run", _echo_study().as_dict()).close()
    monkeypatch.setattr(sm, "aeroshell_version", lambda: "99.0")
    with pytest.raises(ValueError, match=r"aeroshell version \S+ -> 99.0"):
        Store(tmp_path / "run", _echo_study().as_dict())


def test_new_levels_extend_a_study_but_a_changed_table_level_is_refused(tmp_path):
    def table_study(diameter, levels=(1, 2)):
        return st.Study(name="echo", evaluate=f"{__name__}:echo",
                        fixed={"diameter": 1.0},
                        factors={"k": list(levels),
                                 "v": [{"label": "sc", "diameter": diameter}]})

    srun.run(table_study(4.5), tmp_path / "run", progress=False)
    more = srun.run(table_study(4.5, (1, 2, 3)), tmp_path / "run", progress=False)
    assert (more.skipped, more.computed) == (2, 1)  # an extended study resumes
    with pytest.raises(ValueError, match=r"'k=1,v=sc' was run with other settings "
                                         r"\(v.diameter 4.5 -> 9\)"):
        srun.run(table_study(9), tmp_path / "run", progress=False)


def test_a_store_from_before_digests_is_resumed_with_a_warning(tmp_path):
    import json

    s = _echo_study()
    folder = tmp_path / "old"
    folder.mkdir()
    db = sqlite3.connect(folder / "results.sqlite")  # the layout written before digests
    from aeroshell.studies.store import _SCHEMA

    db.executescript(_SCHEMA)
    db.execute("INSERT INTO study VALUES ('name', 'echo')")
    db.execute("INSERT INTO study VALUES ('definition', ?)", (json.dumps(s.as_dict()),))
    db.commit()
    db.close()
    with pytest.warns(UserWarning, match="predates definition digests"):
        Store(folder, s.as_dict()).close()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Store(folder, s.as_dict()).close()  # adopted: no warning the second time
    with pytest.raises(ValueError, match=r"\[fixed\] diameter 4.5 -> 9"):
        Store(folder, _echo_study(diameter=9).as_dict())


# --------------------------------------------------------------------- one writer, clean files
def test_a_second_writer_is_refused_naming_the_folder(tmp_path):
    s = _echo_study()
    with Store(tmp_path / "run", s.as_dict()):
        assert (tmp_path / "run" / "results.sqlite.lock").exists()
        with pytest.raises(ValueError, match="is in use by another aeroshell study") as err:
            Store(tmp_path / "run", s.as_dict())
        assert str(tmp_path / "run") in str(err.value)
        with Store(tmp_path / "run", None, read_only=True) as reader:  # a report may read
            assert reader.definition["name"] == "echo"
    with Store(tmp_path / "run", s.as_dict()):  # released at close
        pass


def test_a_finished_study_leaves_only_its_store(tmp_path):
    srun.run(_echo_study(), tmp_path / "run", progress=False)
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["results.sqlite"]
    db = sqlite3.connect(tmp_path / "run" / "results.sqlite")
    assert db.execute("PRAGMA journal_mode").fetchone()[0] == "delete"
    db.close()


def _damage(path, how):
    data = path.read_bytes()
    if how == "zeroed":
        path.write_bytes(b"\0" * len(data))
    elif how == "truncated":
        path.write_bytes(data[: len(data) // 3])
    elif how == "junk":
        path.write_bytes(b"not a database " * 200)
    elif how == "no tables":
        path.unlink()
        db = sqlite3.connect(path)
        db.execute("CREATE TABLE other (x)")
        db.commit()
        db.close()
    elif how == "bad definition":
        db = sqlite3.connect(path)
        db.execute("UPDATE study SET value = '[1, 2' WHERE key = 'definition'")
        db.commit()
        db.close()


@pytest.mark.parametrize("how", ["zeroed", "truncated", "junk", "no tables", "bad definition"])
def test_a_damaged_store_is_one_line_naming_the_file(tmp_path, how):
    s = _echo_study()
    srun.run(st.Study(name="echo", evaluate=f"{__name__}:echo", fixed=s.fixed,
                      factors={"k": list(range(200))}), tmp_path / "run", progress=False)
    _damage(tmp_path / "run" / "results.sqlite", how)
    for opener in (lambda: Store(tmp_path / "run", s.as_dict()),
                   lambda: Store(tmp_path / "run", None, read_only=True)):
        with pytest.raises(ValueError) as err:
            with opener() as store:
                store.rows()
        assert str(tmp_path / "run" / "results.sqlite") in str(err.value), how
        assert "\n" not in str(err.value)


def test_a_read_only_store_is_one_line_naming_the_file(tmp_path, monkeypatch):
    """A store the process may read but not write (a read-only file as a normal user; root
    ignores file modes, so the connection itself is opened read-only here)."""
    from aeroshell.studies import store as sm

    s = _echo_study()
    srun.run(s, tmp_path / "run", progress=False)
    real = sqlite3.connect

    def read_only(path, *a, **kw):
        return real(f"file:{path}?mode=ro", *a, uri=True, **kw)

    monkeypatch.setattr(sm.sqlite3, "connect", read_only)
    more = st.Study(name=s.name, evaluate=s.evaluate, fixed=s.fixed, factors={"k": [1, 2, 3]})
    with pytest.raises(ValueError, match="readonly database") as err:
        srun.run(more, tmp_path / "run", progress=False)
    assert str(tmp_path / "run" / "results.sqlite") in str(err.value)


def test_the_lock_names_the_process_holding_it(tmp_path):
    import os

    s = _echo_study()
    with Store(tmp_path / "run", s.as_dict()):
        with pytest.raises(ValueError, match=f"process {os.getpid()} holds its lock"):
            Store(tmp_path / "run", s.as_dict())


def test_only_runs_the_named_cases_and_a_full_rerun_completes_the_rest(tmp_path):
    s = st.Study(name="s", evaluate=f"{__name__}:fails_on_odd", factors={"k": [0, 2, 4, 6]})
    part = srun.run(s, tmp_path / "run", progress=False, only={"k=2", "k=6"})
    assert (part.n_cases, part.computed, part.skipped) == (2, 2, 0)
    with Store(tmp_path / "run", s.as_dict()) as store:
        assert store.recorded() == {"k=2", "k=6"}
    full = srun.run(s, tmp_path / "run", progress=False)
    assert (full.n_cases, full.computed, full.skipped) == (4, 2, 2)
    with pytest.raises(ValueError, match="has no case 'k=3'"):
        srun.run(s, tmp_path / "run", progress=False, only={"k=3"})
