"""The paper's bookkeeping of Tables 4 and 6 (docs/sizing.md): every number quoted there."""

from __future__ import annotations

import pytest
from aeroshell.sizing import mass_models as mm
from aeroshell.sizing import paper_tables as pt


def test_tables_add_up_to_the_entry_mass():
    # Table 4 sums to 2617 (rounding), Table 6 to 36 599: both to the ENTRY mass
    assert sum(pt.TABLE4.values()) == pytest.approx(pt.TABLE4_ENTRY_MASS, abs=2)
    assert sum(pt.TABLE6.values()) == pytest.approx(pt.TABLE6_ENTRY_MASS, abs=2)
    # Table 6's fractions are of the 40 t arrival mass
    assert pt.TABLE6["payload"] / pt.TABLE6_ARRIVAL_MASS == pytest.approx(0.254, abs=5e-4)
    assert pt.TABLE6["heatshield"] / pt.TABLE6_ARRIVAL_MASS == pytest.approx(0.159, abs=5e-4)


def test_backshells_are_eq4_of_the_entry_mass():
    assert mm.backshell_eq4(2616.0) == pytest.approx(pt.TABLE4["backshell"], abs=0.5)
    assert mm.backshell_eq4(36600.0) == pytest.approx(pt.TABLE6["backshell"], abs=0.5)


def test_msl_reading_a_reproduces_table4():
    # heatshield = Eq. 1 + Eq. 2 at Q ~ 5 kJ/cm^2, q ~ 8 kPa
    hs = mm.heatshield_tps_eq1(5000.0, 2616.0) + mm.forebody_structure_eq2(8000.0, 2616.0)
    assert hs == pytest.approx(pt.TABLE4["heatshield"], rel=0.01)
    # TPS alone would need Q ~ 29 kJ/cm^2 for a laminar MSL entry: not credible
    assert pt.implied_heat_load(476.0, 2616.0) == pytest.approx(28_900, rel=0.01)
    # other = RCS + DGB + 8 engines (T/W 3) + tanks + 15 % margin: 752 kg against 750
    o = pt.msl_other_reading_a()
    assert o["total"] == pytest.approx(pt.TABLE4["other"], rel=0.01)
    assert o["engines"] == pytest.approx(8 * 49.6 + 0.00144 * 3 * 2616 * 3.711)


def test_human_reading_a_leaves_other_short_and_reading_b_closes_it():
    a = pt.human_other_reading_a()
    assert a["total"] == pytest.approx(2462, abs=1)
    assert a["shortfall"] == pytest.approx(4699, abs=1)
    b = pt.human_structure_reading_b()
    # the shortfall is one forebody structure (Eq. 2) at q_max ~ 9.9 kPa ...
    assert b["q_max"] == pytest.approx(9890, rel=0.01)
    assert mm.forebody_structure_eq2(b["q_max"], 36600.0) == pytest.approx(b["structure"])
    # ... but the heatshield row as Eq. 1 alone then needs Q ~ 26 kJ/cm^2
    assert b["heat_load_J_per_cm2"] == pytest.approx(26_300, rel=0.01)
    # III.E.2: 5 % more dry-mass margin = 1599 kg -> a margin base of ~32 t
    assert pt.christian_margin_base() == pytest.approx(31_980)
