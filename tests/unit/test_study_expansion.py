"""Study files: full-factorial expansion, stable case ids, spawned seeds, validation."""

from __future__ import annotations

import numpy as np
import pytest
from aeroshell.studies import study as st


def _study(**kw):
    base = dict(name="s", evaluate="packaging", seed=7,
                fixed={"model": "newtonian"},
                factors={"m": [20, 40, 60], "v": [{"label": "a", "x": 1}, {"label": "b"}]})
    base.update(kw)
    return st.Study(**base)


def test_full_factorial_first_factor_slowest():
    cases = st.expand(_study())
    assert len(cases) == _study().n_cases == 6
    assert [c.case_id for c in cases[:3]] == ["m=20,v=a", "m=20,v=b", "m=40,v=a"]
    assert cases[0].settings == {"model": "newtonian", "m": 20, "v": {"label": "a", "x": 1}}
    assert [c.index for c in cases] == list(range(6))
    assert len({c.case_id for c in cases}) == 6


def test_seeds_are_spawned_per_case_and_do_not_depend_on_level_order():
    a = {c.case_id: c.seed for c in st.expand(_study())}
    b = {c.case_id: c.seed for c in st.expand(_study(factors={"m": [60, 40, 20],
                                                             "v": [{"label": "b"},
                                                                   {"label": "a", "x": 1}]}))}
    assert a == b
    assert len(set(a.values())) == len(a)  # every case its own stream
    # the seed is SeedSequence(study seed, spawn_key=(hash of case id,)): a new study seed
    # changes every case's stream
    c = {x.case_id: x.seed for x in st.expand(_study(seed=8))}
    assert all(c[k] != a[k] for k in a)
    # streams drawn from neighbouring cases are uncorrelated
    x = np.random.default_rng(a["m=20,v=a"]).standard_normal(20000)
    y = np.random.default_rng(a["m=20,v=b"]).standard_normal(20000)
    assert abs(np.corrcoef(x, y)[0, 1]) < 0.03


def test_extending_a_factor_keeps_the_existing_cases():
    old = {c.case_id: c.seed for c in st.expand(_study())}
    new = {c.case_id: c.seed for c in st.expand(_study(factors={"m": [20, 40, 60, 80],
                                                               "v": [{"label": "a", "x": 1},
                                                                     {"label": "b"}]}))}
    assert all(new[k] == v for k, v in old.items()) and len(new) == 8


@pytest.mark.parametrize("kw, match", [
    ({"factors": {"m": []}}, "factor 'm' must be a non-empty list"),
    ({"factors": {"m": 20}}, "factor 'm' must be a non-empty list"),
    ({"factors": {"m": [1, 1]}}, "repeats a level"),
    ({"factors": {"m": [float("nan")]}}, "non-finite level"),
    ({"factors": {"v": [{"x": 1}]}}, "needs a string 'label'"),
    ({"factors": {"model": ["a"]}}, "model both fixed and a factor"),
    ({"seed": -1}, "seed must be an integer >= 0"),
    ({"evaluate": ""}, "evaluate must name an evaluator"),
    ({"name": " "}, "study name must be a non-empty string"),
])
def test_bad_studies_are_refused_naming_the_field(kw, match):
    with pytest.raises(ValueError, match=match):
        _study(**kw)


def test_builtin_studies_load_and_unknown_names_list_them(tmp_path):
    assert {"table2-packaging", "ellipsled-scaling-packaging"} <= set(st.names())
    assert st.load("table2-packaging").n_cases == 10
    with pytest.raises(ValueError, match="built-in studies: .*table2-packaging"):
        st.load("no-such-study")
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\nevaluate = "packaging"\nfactorz = {}\n')
    with pytest.raises(ValueError, match="unknown keys factorz"):
        st.load(str(bad))
    bad.write_text("name = \n")
    with pytest.raises(ValueError, match="not valid TOML"):
        st.load(str(bad))


def test_the_paper_studies_have_the_paper_cases():
    trades = st.load("paper-trades")
    # 2 x 2 x 4 x 5 (Figs. 8-13) and IV.B's retropropulsion at T/W 6
    assert trades.evaluate == "size" and trades.n_cases == 80 + 1
    ids = {c.case_id for c in st.expand(trades)}
    assert "case=srp_100t_tw6" in ids
    assert "vehicle=sphere_cone_10m,entry_velocity_kms=4.0,decelerator=iad50,entry_mass_t=100" \
        in ids
    assert st.load("ellipsled-scaling").factors == {"scale": [1.0, 0.8, 0.6]}  # Fig. 15
    sens = st.load("sensitivity")
    cases = st.expand(sens)
    assert sens.n_cases == len(cases) == 2 * 8 + 2
    k1 = next(c for c in cases if c.case_id == "case=slender_100t_k_unity")
    assert (k1.settings["k_structure"], k1.settings["entry_mass_t"]) == (1.0, 100)
    assert k1.settings["decelerator"] == "iad30" and k1.index == 17
    fpa = st.load("fpa-dispersion")
    assert fpa.factors["fpa_offset_deg"] == [-0.14, 0.0, 0.14]
    assert fpa.fixed["entry_velocity_kms"] == 6.75 and fpa.fixed["decelerator"] == "iad20"
    assert st.load("monte-carlo").n_cases == 200


def test_quick_variants_are_small_and_named_apart(tmp_path):
    for name in ("paper-trades", "ellipsled-scaling", "sensitivity", "fpa-dispersion",
                 "monte-carlo"):
        q = st.load(name, quick=True)
        assert q.name == f"{name}-quick"
        assert q.fixed["population"] * q.fixed["generations"] <= 12
        assert q.n_cases <= 8
    assert st.load("table2-packaging", quick=True).n_cases == 2  # the 100 t pair
    with pytest.raises(ValueError, match="has no \\[quick\\] table"):
        plain = tmp_path / "plain.toml"
        plain.write_text('name = "plain"\nevaluate = "packaging"\n[factors]\nscale = [1.0]\n')
        st.load(str(plain), quick=True)


def test_single_cases_after_the_factorial():
    s = _study(cases=[{"label": "extra", "m": 99}])
    cases = st.expand(s)
    assert len(cases) == s.n_cases == 7
    assert cases[-1].case_id == "case=extra" and cases[-1].settings["m"] == 99
    assert cases[-1].settings["case_label"] == "extra"
    with pytest.raises(ValueError, match="labels must be unique"):
        _study(cases=[{"label": "a"}, {"label": "a"}])
    with pytest.raises(ValueError, match="needs a string 'label'"):
        _study(cases=[{"m": 1}])


# ------------------------------------------------------------------- ids, names, work limits
@pytest.mark.parametrize("kw, first, second", [
    # a level holding the case-id syntax
    (dict(factors={"a": ["1,b=2", "1"], "b": ["2,b=2", "2"]}),
     "a = '1,b=2', b = '2'", "a = '1', b = '2,b=2'"),
    # a factor named case beside a [[cases]] label
    (dict(factors={"case": ["x", "y"]}, cases=[{"label": "x"}]),
     "case = 'x'", "[[cases]] label 'x'"),
])
def test_colliding_case_ids_are_refused_naming_both(kw, first, second):
    s = st.Study(name="s", evaluate="packaging", **kw)
    with pytest.raises(ValueError, match="both give the case id") as err:
        st.expand(s)
    assert first in str(err.value) and second in str(err.value)


def test_colliding_case_ids_are_refused_before_the_first_case(tmp_path):
    from aeroshell.studies import run as srun

    s = st.Study(name="s", evaluate="packaging", factors={"case": ["x"]},
                 cases=[{"label": "x"}])
    with pytest.raises(ValueError, match="case=x"):
        srun.run(s, tmp_path / "run", progress=False)
    assert not (tmp_path / "run").exists()  # nothing stored, not even a partial store


@pytest.mark.parametrize("name", ["/abs/path", "../../x", "..", ".", "a/b", "a\\b", "a\x00b",
                                  "ü", "caf\u0065\u0301", "\u202eevil", " x", "x" * 101, "-x"])
def test_a_study_name_is_one_plain_folder_name(name):
    with pytest.raises(ValueError, match="study name must be 1-100 ASCII letters"):
        st.Study(name=name, evaluate="packaging")


def test_a_hostile_name_in_a_file_never_places_its_store(tmp_path):
    for name in ("/abs/path", "../../x", "a\\u0000b", "\\u00fc"):
        f = tmp_path / "s.toml"
        f.write_text(f'name = "{name}"\nevaluate = "packaging"\n')
        with pytest.raises(ValueError, match=r"s.toml': study name must be"):
            st.load(str(f))


def test_a_million_cases_are_refused_at_once_with_the_estimate(tmp_path, monkeypatch):
    from aeroshell.studies import run as srun

    s = _study(factors={"a": list(range(1000)), "b": list(range(1000))})
    with pytest.raises(ValueError, match="1,000,000 cases, more than the limit 100,000.*"
                                         "AEROSHELL_MAX_CASES="):
        srun.run(s, tmp_path / "run", progress=False)
    assert not (tmp_path / "run").exists()
    huge = _study(factors={f"f{i}": list(range(100)) for i in range(6)})  # 1e12 cases
    with pytest.raises(ValueError, match="1,000,000,000,000 cases"):
        st.check_limits(huge)
    monkeypatch.setenv("AEROSHELL_MAX_CASES", "2e6")
    st.check_limits(s)  # raised: accepted
    monkeypatch.setenv("AEROSHELL_MAX_CASES", "lots")
    with pytest.raises(ValueError, match="AEROSHELL_MAX_CASES must be a number"):
        st.check_limits(s)


def test_the_flight_estimate_is_cases_times_the_ga(monkeypatch):
    s = st.Study(name="s", evaluate="size", fixed={"population": 24, "generations": 15},
                 factors={"entry_mass_t": [20, 40, 60]},
                 cases=[{"label": "big", "population": 100, "generations": 10}])
    assert st.estimated_flights(s) == 3 * 24 * 15 + 100 * 10
    nominal = st.Study(name="s", evaluate="size", fixed={"from_nominal": True},
                       factors={"generations": [2, 30]})
    assert st.estimated_flights(nominal) == 2 * (24 * 30 * 2)  # the worst level, nominal too
    monkeypatch.setenv("AEROSHELL_MAX_STUDY_FLIGHTS", "1000")
    with pytest.raises(ValueError, match=r"4 cases x about 520 flights each = 2.08e\+03.*"
                                         r"AEROSHELL_MAX_STUDY_FLIGHTS=2080"):
        st.check_limits(st.Study(name="s", evaluate="size", factors={"entry_mass_t": [1, 2, 3]},
                                 cases=[{"label": "x", "population": 100, "generations": 10}]))


def test_a_custom_evaluator_is_not_imported_by_loading_or_a_failed_validation(tmp_path,
                                                                            monkeypatch):
    import sys

    (tmp_path / "marker_mod.py").write_text(
        "import pathlib\npathlib.Path(__file__).with_name('imported').touch()\n"
        "def f(case):\n    return {}\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    f = tmp_path / "s.toml"
    f.write_text('name = "s"\nevaluate = "marker_mod:f"\n[factors]\nk = [1, 1]\n')
    with pytest.raises(ValueError, match="repeats a level"):
        st.load(str(f))
    f.write_text('name = "s"\nevaluate = "marker_mod:f"\n[factors]\nk = [1, 2]\n')
    s = st.load(str(f))  # loading never imports
    assert not (tmp_path / "imported").exists() and "marker_mod" not in sys.modules
    f.write_text('name = "s"\nevaluate = "this:x; import os"\n')
    with pytest.raises(ValueError, match="evaluate must be a built-in evaluator"):
        st.load(str(f))
    assert s.evaluate == "marker_mod:f"
