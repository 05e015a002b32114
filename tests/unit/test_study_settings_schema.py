"""The settings of the built-in evaluators, in one schema: unknown keys refused with a
suggestion, wrong types and ranges with the valid range, before any case runs."""

from __future__ import annotations

import re

import pytest
from aeroshell.studies import settings_schema as sch
from aeroshell.studies import study as st


def _file(tmp_path, text):
    f = tmp_path / "s.toml"
    f.write_text(text)
    return str(f)


@pytest.mark.parametrize("evaluate, body, words", [
    ("size", "[fixed]\npopulaton = 6\n", ["[fixed] populaton", "did you mean population?"]),
    ("packaging", "[fixed]\nmodle = 'newtonian'\n", ["[fixed] modle", "did you mean model?"]),
    ("size", "[factors]\nentry_mass = [20, 40]\n",
     ["[factors] entry_mass", "did you mean entry_mass_t?"]),
    ("size", "[[cases]]\nlabel = 'x'\ndecelerater = 'srp'\n",
     ["[[cases]] 'x' decelerater", "did you mean decelerator?"]),
    ("dispersion", "[fixed]\nfpa_sigma = 0.1\n", ["did you mean fpa_sigma_deg?"]),
    ("size", "[quick.fixed]\ngenerationz = 2\n", ["[quick.fixed] generationz"]),
    ("packaging", "[fixed]\nzzz = 1\n", ["[fixed] zzz", "valid: case_label, entry_mass_t"]),
])
def test_unknown_settings_are_refused_with_a_suggestion(tmp_path, evaluate, body, words):
    path = _file(tmp_path, f'name = "s"\nevaluate = "{evaluate}"\n{body}')
    with pytest.raises(ValueError) as err:
        st.load(path, quick="[quick" in body)
    msg = str(err.value)
    assert msg.startswith(f"study {path!r}:") and "\n" not in msg
    for w in words:
        assert w in msg, (w, msg)


@pytest.mark.parametrize("body, words", [
    ("[fixed]\npopulation = 2.5\n", ["population must be an integer in [4, 100000]"]),
    ("[fixed]\nentry_mass_t = -1\n", ["entry_mass_t must be a number in (0, 10000] t"]),
    ("[fixed]\nentry_mass_t = nan\n", ["entry_mass_t must be a number"]),
    ("[fixed]\nentry_mass_t = true\n", ["entry_mass_t must be a number"]),
    ("[fixed]\nfpa_deg = 0\n", ["fpa_deg must be a number in (-90, 0) deg"]),
    ("[fixed]\nfrom_nominal = 'yes'\n", ["from_nominal must be true or false"]),
    ("[fixed]\ndecelerator = 'iad40'\n", ["decelerator must be one of 'iad20'"]),
    ("[fixed]\niad_mass_model = 'other'\n", ["one of 'elements', 'paper-implied'"]),
    ("[fixed]\nlanding_elevation_m = 1e300\n", ["landing_elevation_m must be a number"]),
    ("[factors]\nentry_mass_t = [20, 1e300]\n", ["[factors] entry_mass_t must be"]),
    ("[factors]\nentry_mass_t = []\n", ["[factors] entry_mass_t must be a non-empty list"]),
    ("factors = [1, 2]\n", ["[factors] must be a table"]),
    ("fixed = 5\n", ["[fixed] must be a table"]),
    ("cases = [1]\n", ["[[cases]] must be an array of tables"]),
])
def test_wrong_types_and_ranges_are_one_line_with_the_valid_range(tmp_path, body, words):
    path = _file(tmp_path, f'name = "s"\nevaluate = "size"\n{body}')
    with pytest.raises(ValueError) as err:
        st.load(path)
    for w in words:
        assert w in str(err.value), (w, str(err.value))


def test_every_builtin_study_validates():
    for name in st.names():
        data = st._data(name)
        st.load(name)
        if "quick" in data:
            st.load(name, quick=True)
        for reading in data.get("readings", {}):
            st.load(name, reading=reading)


def test_a_custom_evaluator_keeps_its_own_settings(tmp_path):
    path = _file(tmp_path, 'name = "s"\nevaluate = "my.mod:fn"\n[fixed]\nanything = 1\n')
    assert st.load(path).fixed == {"anything": 1}


def test_the_schema_covers_what_the_evaluators_read():
    """The schema's lists are those of the modules it describes (copied to stay free of
    numpy), and every setting studies/sizing_cases.py documents is in it."""
    from aeroshell.sizing import ledger
    from aeroshell.studies import dispersions, sizing_cases

    assert set(sch.DECELERATORS) == set(sizing_cases.DECELERATORS)
    assert set(sch.VEHICLES) == set(sizing_cases.VEHICLES)
    assert set(sch.PERTURB) == {"nominal", *ledger.MULTIPLIER_GROUPS}
    assert set(dispersions.SIGMAS) <= set(sch.DISPERSION)
    assert (dispersions._OWN - {"sample"}) <= set(sch.DISPERSION)
    doc = sizing_cases.__doc__.split("Settings", 1)[1]
    documented = {n.strip() for line in doc.splitlines()
                  if re.match(r"^[a-z_]+(, [a-z_]+)*$", line) for n in line.split(",")}
    assert documented and documented <= set(sch.SIZE), documented - set(sch.SIZE)
    code = open(sizing_cases.__file__).read()
    read = set(re.findall(r"""s(?:\.get\(|\[)["']([a-z_]+)["']""", code))
    assert read <= set(sch.SIZE), read - set(sch.SIZE)


def test_suggestions_come_from_difflib():
    assert sch.suggestion("modle", sch.PACKAGING) == "; did you mean model?"
    assert sch.suggestion("qqqq", {"a": 1, "b": 2}) == "; valid: a, b"
