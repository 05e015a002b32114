"""Sizing-model multipliers (the paper's IV.E sensitivity): each group is scaled where it is
sized, and what follows sees it (the propellant of a heavier vehicle at ignition)."""

from __future__ import annotations

import pytest
from aeroshell.sizing import ledger as lg
from test_sizing_ledger import flight


def _ledger(**mult):
    cfg = lg.SizingConfig(entry_mass=2616.0, parachute_diameter=19.7, n_engines=8,
                          multipliers=tuple(mult.items()))
    return lg.size_flight(flight(), cfg)


def test_a_multiplier_scales_its_group_and_only_it():
    base, tps = _ledger().masses(), _ledger(tps=1.1).masses()
    assert tps["heatshield_tps"] == pytest.approx(1.1 * base["heatshield_tps"], rel=1e-12)
    for k in ("heatshield_structure", "backshell", "parachute", "rcs_engines"):
        assert tps[k] == pytest.approx(base[k], rel=1e-12)
    # the heatshield leaves at ignition: a heavier one leaves less to decelerate
    assert tps["descent_propellant"] < base["descent_propellant"]


def test_a_heavier_backshell_kept_to_touchdown_costs_itself_and_its_dry_margin():
    # the entry mass is fixed: a heavier backshell that lands changes nothing the flight sees
    # (same mass at ignition, same propellant); the payload pays 10 % of it plus 15 % margin
    base, heavy = _ledger(), _ledger(backshell=1.1)
    mb, mh = base.masses(), heavy.masses()
    assert mh["backshell"] == pytest.approx(1.1 * mb["backshell"])
    assert mh["descent_propellant"] == pytest.approx(mb["descent_propellant"], rel=1e-12)
    assert base.payload - heavy.payload == pytest.approx(0.1 * mb["backshell"] * 1.15,
                                                         rel=1e-9)


def test_propellant_multiplier_feeds_the_margin_and_tanks():
    mb, mp = _ledger().masses(), _ledger(propellant=1.1).masses()
    assert mp["descent_propellant"] == pytest.approx(1.1 * mb["descent_propellant"])
    assert mp["propellant_margin"] == pytest.approx(1.1 * mb["propellant_margin"], rel=1e-9)
    assert mp["tanks"] > mb["tanks"]


@pytest.mark.parametrize("mult, match", [({"paint": 1.1}, "multiplier must be one of"),
                                         ({"tps": -1.0}, "multiplier tps")])
def test_bad_multipliers_are_refused(mult, match):
    with pytest.raises(ValueError, match=match):
        lg.SizingConfig(entry_mass=1000.0, multipliers=tuple(mult.items()))
