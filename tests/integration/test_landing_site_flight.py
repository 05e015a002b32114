"""A flight over a landing site: the terminal descent's 5 km staging rule and its target are
above the ground (AGL), the history and events carry the three altitudes, the files written by
``aeroshell fly`` keep them (docs/trajectory.md, "Where the ground is")."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
from aeroshell.trajectory import flight_case, fly, result

from aeroshell import cli


@pytest.fixture(scope="module")
def msl():
    return flight_case.load("msl")


def _event(res, name):
    return next(e for e in res.summary["events"] if e["name"] == name)


def test_descent_ends_at_the_target_above_the_ground(msl):
    for target in (0.0, 50.0):
        cfg = replace(msl, descent=replace(msl.descent, target_altitude=target))
        res = fly.fly(cfg)
        assert res.summary["feasible"], res.summary["reason"]
        end = _event(res, "gravity_turn_end")
        assert end["speed"] < 1e-2
        assert end["altitude_agl"] == pytest.approx(target, abs=0.05)
        assert end["altitude_areoid"] == pytest.approx(target + msl.datum.elevation_mola,
                                                       abs=0.05)
        h = res.history
        np.testing.assert_allclose(h.altitude - h.altitude_agl, msl.ground_altitude, atol=1e-6)
        np.testing.assert_allclose(h.altitude - h.altitude_areoid, msl.datum.areoid_offset,
                                   atol=1e-6)


def test_staging_at_5_km_above_the_ground_when_mach_08_comes_higher(msl):
    """At the Pathfinder site's elevation (3.68 km lower) MSL is at Mach 0.8 well above
    5 km AGL: the descent starts at 5 km AGL, whatever the sphere altitude of the ground."""
    low = replace(msl, datum=msl.datum.with_elevation(-3682.0, "test"))
    res = fly.fly(low, history=False)
    assert res.summary["feasible"], res.summary["reason"]
    assert _event(res, "mach_0.8")["altitude_agl"] > 5000.0
    start = _event(res, "descent_start")
    assert start["altitude_agl"] == pytest.approx(low.descent.start_altitude, abs=1.0)
    assert start["altitude"] == pytest.approx(low.ground_altitude + 5000.0, abs=1.0)
    # at the case's own site Mach 0.8 comes below 5 km AGL and the descent starts there
    own = fly.fly(msl, history=False)
    assert _event(own, "descent_start")["altitude_agl"] < 5000.0
    assert _event(own, "descent_start")["mach"] == pytest.approx(0.8, abs=1e-3)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_fly_writes_the_three_altitudes(tmp_path, capsys, suffix):
    out = tmp_path / f"msl{suffix}"
    assert cli.main(["fly", "msl", "--json", "-o", str(out)]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["site"]["elevation_mola"] == 1000.0 and s["site"]["source"]
    back = result.read_flight(out)
    for col in ("altitude", "altitude_areoid", "altitude_agl"):
        assert col in back.history.columns
    assert back.history.altitude_agl.iloc[-1] == pytest.approx(0.0, abs=0.05)
    assert back.history.altitude_areoid.iloc[-1] == pytest.approx(1000.0, abs=0.05)
    assert back.summary["site"] == s["site"]


def test_fly_text_summary_says_above_what(capsys):
    assert cli.main(["fly", "msl"]) == 0
    text = capsys.readouterr().out
    assert "1.000 km MOLA" in text
    line = next(ln for ln in text.splitlines() if "parachute_deploy" in ln)
    assert " AGL " in line and " MOLA " in line
