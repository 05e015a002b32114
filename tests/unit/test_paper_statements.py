"""The paper's statements measured on a study frame whose answers are known by construction,
and the study readings that produce the frames of the paper-implied column."""

from __future__ import annotations

import pandas as pd
import pytest
from aeroshell.studies import paper_statements as ps
from aeroshell.studies import study

B, S = ps.BLUNT, ps.SLENDER


def _row(veh, v, dec, m, payload_t, feasible=True, **extra):
    row = {"status": "ok", "vehicle": veh, "entry_velocity_kms": v, "decelerator": dec,
           "entry_mass_t": m, "payload_t": payload_t, "payload": 1e3 * payload_t,
           "payload_fraction": payload_t / m, "feasible": feasible, "binding": "none",
           "heat_load": 5000.0, "peak_dynamic_pressure": 10e3, "q_deploy": 1e3,
           "mass_descent_propellant": 0.0}
    row.update(extra)
    return row


def _frame():
    """Blunt orbit: payload 0.6 m - 0.002 m² (a parabola with its top at 150 t, 45 t);
    the 20 m IAD solves up to 60 t; retropropulsion 0.25 below the IAD with eight IADs of
    propellant; direct entry 0.05 lower with 1.35 x the heat load and 3 x the peak q;
    the slender body 0.3 below the blunt one with 0.93 x its heat load."""
    rows = []
    for m in ps.MASSES:
        pay = 0.6 * m - 0.002 * m * m
        f = pay / m
        iad = {"component_iad_tension_shell": 0.01 * m * 1e3,
               "component_iad_compression_ring": 0.02 * m * 1e3}
        rows += [
            _row(B, 4.0, "iad50", m, pay, **iad),
            _row(B, 4.0, "iad30", m, pay - 0.01 * m, feasible=m <= 80, **iad),
            _row(B, 4.0, "iad20", m, pay - 0.02 * m, feasible=m <= 60, **iad),
            _row(B, 4.0, "srp", m, (f - 0.25) * m, mass_descent_propellant=8 * 0.03 * m * 1e3),
            _row(B, 6.75, "iad50", m, (f - 0.05) * m, heat_load=1.35 * 5000.0,
                 peak_dynamic_pressure=30e3),
            _row(S, 4.0, "iad30", m, (f - 0.3) * m, heat_load=0.93 * 5000.0),
            _row(S, 6.75, "iad30", m, (f - 0.35) * m, feasible=m <= 60,
                 heat_load=1.35 * 0.93 * 5000.0),
        ]
    return pd.DataFrame(rows)


def _eval(key, frame):
    st = next(s for s in ps.STATEMENTS if s.key == key)
    return ps.evaluate(st, {st.study: frame})


def test_statements_measure_what_the_frame_was_built_to_say():
    f = _frame()
    value, _, ok = _eval("blunt_extrapolated", f)
    assert value == pytest.approx(45.0) and ok  # the parabola's top, within 15 % of 41 t
    assert _eval("direct_blunt", f)[0] == pytest.approx(0.05) and _eval("direct_blunt", f)[2]
    assert _eval("direct_heat_load", f)[0] == pytest.approx(0.35)
    assert _eval("slender_heat_load", f)[0] == pytest.approx(-0.07)
    assert _eval("shape_penalty", f)[0] == pytest.approx(0.3, abs=1e-12)
    assert _eval("srp_penalty", f)[0] == pytest.approx(0.25)
    assert _eval("srp_propellant", f)[0] == pytest.approx(8.0)
    assert _eval("iad20_limit", f)[0] == 60.0 and _eval("iad20_limit", f)[2]
    assert _eval("iad50_only_above_80", f)[2]          # only the 50 m IAD at 100 t
    assert _eval("slender_direct_limit", f)[0] == 60.0
    assert _eval("iad_beats_srp", f)[2]
    # below the parabola's top the payload rises and its fraction falls at both speeds
    assert _eval("blunt_monotonic", f)[2] is True
    assert _eval("diminishing", f)[2] is True


def test_a_statement_fails_when_the_frame_contradicts_it():
    f = _frame()
    f.loc[(f["decelerator"] == "srp") & (f["entry_mass_t"] == 100), "payload_t"] = 99.0
    value, detail, ok = _eval("iad_beats_srp", f)
    assert ok is False and "blunt orbit 100 t" in detail
    assert _eval("srp_tw6", f)[0] is None              # the study did not run that case
    f.loc[(f["decelerator"] == "iad50") & (f["entry_mass_t"] == 60), "payload_t"] = 1.0
    assert _eval("blunt_monotonic", f)[2] is False


def test_a_missing_study_is_said_not_guessed():
    value, detail, ok = ps.evaluate(ps.STATEMENTS[0], {})
    assert value is None and ok is None and "paper-trades" in detail


def test_side_by_side_and_its_table():
    rows = ps.side_by_side({"own": {"paper-trades": _frame()}, "other": {}})
    assert len(rows) == len(ps.STATEMENTS)
    md = ps.markdown(rows, {"iad20_limit": "the terminal speed"})
    assert md.count("\n") == len(ps.STATEMENTS) + 1 and "the terminal speed" in md
    t = ps.tally(rows)
    assert t["other"]["unmeasured"] == len(ps.STATEMENTS)
    assert t["own"]["agree"] >= 10


def test_a_reading_replaces_fixed_settings_and_names_its_own_store():
    base = study.load("paper-trades")
    implied = study.load("paper-trades", reading="paper-implied")
    assert implied.name == "paper-trades-paper-implied"
    assert implied.fixed["iad_mass_model"] == "paper-implied"
    assert "iad_mass_model" not in base.fixed
    assert set(implied.factors) == set(base.factors)
    with pytest.raises(ValueError, match="no reading 'nope'"):
        study.load("paper-trades", reading="nope")


def test_every_statement_has_one_cause_entry_and_unique_keys():
    keys = [s.key for s in ps.STATEMENTS]
    assert len(keys) == len(set(keys))
    assert set(ps.CAUSES) == set(keys)
