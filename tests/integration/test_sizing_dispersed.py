"""Sizing to percentiles of dispersed flights (the MSL case): the zero-dispersion invariant,
monotone in the percentile, the dispersed atmosphere on the case's altitude scale, and
``aeroshell size --dispersed`` end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest
from aeroshell.sizing import flight_sizing as fs
from aeroshell.sizing import percentile_sizing as ps
from aeroshell.studies import dispersed_sizing as ds
from aeroshell.studies import dispersions as dp

from aeroshell import cli


@pytest.fixture(scope="module")
def msl():
    problem = fs.load("msl")
    x = np.array([fs._get(problem.flight, v.path)[v.index] for v in problem.variables])
    return problem, x


def test_median_of_undispersed_samples_is_the_nominal_sizing_exactly(msl):
    problem, x = msl
    r, _ = ds.size_dispersed(problem, x, 5, 50.0, seed=3, sigmas=ds.zero_sigmas())
    assert r.n == 5 and r.n_failed == 0
    assert r.loads_percentile == r.loads_nominal  # the samples are the nominal flight
    assert r.loads_design == r.loads_nominal
    assert r.ledger.masses() == r.nominal_ledger.masses()  # bit for bit, every entry
    assert r.payload == r.payload_nominal
    nominal = ps.fly(problem, x)[0]
    for c in r.constraints:
        if c.name in nominal.constraints:
            assert c.value == nominal.constraints[c.name][0]


def test_guided_undispersed_samples_are_the_guided_nominal_exactly(msl):
    """With guidance, the reference is built once on the design's nominal: undispersed
    samples fly that guided nominal bit for bit, and the guided nominal reaches the end of
    guidance at the reference's end (its target) to within the guidance's nominal miss."""
    problem, x = msl
    r, _ = ds.size_dispersed(problem, x, 4, 50.0, seed=3, sigmas=ds.zero_sigmas(),
                             guidance="apollo")
    assert r.n == 4 and r.n_failed == 0
    assert r.loads_percentile == r.loads_nominal and r.payload == r.payload_nominal
    gp, gx = ds.guided_problem(problem, x, "apollo")
    assert gp.flight.guidance is not None and gx.size == 0
    assert ds.guided_problem(problem, x, "apollo")[0] is gp  # built once per design
    summ = ps.fly(gp, gx)[1].summary["guidance"]
    assert summ["miss_m"] < 2000.0  # the case's own bank profile as reference


def test_guided_dispersed_samples_miss_the_target_less(msl):
    """The same 12 dispersed draws, unguided and guided: the guided flights end their
    guidance far closer to the nominal's end of guidance."""
    import math

    from aeroshell.trajectory import fly as tf
    from aeroshell.trajectory import guidance as g

    problem, x = msl
    gp, _ = ds.guided_problem(problem, x, "apollo")
    nom = tf.fly(gp.flight, history=False).summary["guidance"]
    tgt = (nom["target_lat_deg"], nom["target_lon_deg"])
    free, guided = [], []
    for seed in ds.sample_seeds(12, 7):
        pf = ds.dispersed(problem, x, seed)
        pg = ds.dispersed(problem, x, seed, guidance="apollo")
        guided.append(tf.fly(pg.flight, history=False).summary["guidance"]["miss_m"])
        end = tf.fly(pf.flight, history=False).summary["deploy"]
        free.append(g.distance(pf.flight.planet, end["lat_deg"], end["lon_deg"], *tgt))
    assert all(math.isfinite(v) for v in free + guided)
    assert np.median(guided) < 0.3 * np.median(free), (free, guided)


def test_payload_falls_with_the_percentile_and_never_exceeds_nominal(msl):
    problem, x = msl
    nominal, res, _, _ = ps.fly(problem, x)
    samples = ds.fly_samples(problem, x, 24, seed=5)
    assert len({s.loads["heat_load_J_per_cm2"] for s in samples}) == 24  # truly dispersed
    for method in ps.METHODS:
        top = 100.0 if method == "empirical" else 99.99  # the normal tail is infinite at 100
        pay = [ps.size_to_percentile(res, problem.sizing, nominal, samples, p, method).payload
               for p in (50.0, 84.13, 97.72, ps.THREE_SIGMA, top)]
        assert all(b <= a for a, b in zip(pay, pay[1:], strict=False)), pay
        assert pay[-2] <= nominal.payload
    # the 3 sigma TPS is Eq. 1 at the 3 sigma heat load (the ledger sized on it)
    r = ps.size_to_percentile(res, problem.sizing, nominal, samples)
    from aeroshell.sizing import mass_models as mm

    q = r.loads_design["heat_load_J_per_cm2"]
    assert r.ledger.masses()["heatshield_tps"] == pytest.approx(
        mm.heatshield_tps_eq1(q, problem.sizing.entry_mass), rel=1e-12)


def test_dispersed_atmosphere_keeps_the_case_altitude_scale(msl):
    problem, x = msl
    d = dp.draw(np.random.default_rng(0), dict.fromkeys(dp.SIGMAS, 0.0))
    d["atmosphere_k"] = 1.0
    atm = dp.perturbed(problem, x, d).flight.atmosphere
    base = problem.flight.atmosphere
    np.testing.assert_array_equal(atm.altitude, base.altitude)  # the site's shift kept
    plus = dp.atmosphere(1.0).density - dp.atmosphere(0.0).density
    np.testing.assert_allclose(atm.density, base.density + plus, rtol=1e-12)


@pytest.mark.parametrize("argv, word", [
    (["--percentile", "101", "--dispersed", "4"], "--percentile"),
    (["--percentile", "40", "--dispersed", "4"], "--percentile"),
    (["--dispersed", "0"], "--dispersed"),
    (["--robust"], "--robust"),
    (["--percentile", "99"], "--percentile"),
    (["--robust-samples", "4", "--dispersed", "4"], "--robust-samples"),
    (["--robust", "--robust-samples", "2", "--dispersed", "4"], "--robust-samples"),
    (["--robust", "--percentile", "100", "--dispersed", "4"], "--percentile"),
    (["--guidance", "apollo"], "--guidance"),
    (["--guidance", "pid", "--dispersed", "4"], "--guidance"),
])
def test_bad_dispersed_options_are_one_line(argv, word, capsys):
    assert cli.main(["size", "msl", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert word in err and len(err.splitlines()) == 1 and "Traceback" not in err


def test_size_dispersed_json_through_the_command(capsys):
    rc = cli.main(["size", "msl", "--generations", "1", "--population", "4", "--dispersed",
                   "6", "--seed", "2", "--json"])
    doc = json.loads(capsys.readouterr().out)
    d = doc["dispersed"]
    assert rc == (0 if d["feasible"] else 1)
    assert d["n"] + d["n_failed"] == 6 and d["percentile"] == ps.THREE_SIGMA
    assert d["seed"] == 2 and d["method"] == "empirical"
    assert sum(d["rows"].values()) == pytest.approx(2616.0)
    assert d["payload"] <= d["payload_nominal"]
    assert d["payload_nominal"] == pytest.approx(doc["masses"]["payload"], rel=1e-9)
    for k in ("heat_load_J_per_cm2", "q_max"):
        assert d["loads_design"][k] >= d["loads_nominal"][k]
    names = {c["name"] for c in d["constraints"]}
    assert {"deploy_q_high", "deploy_q_low", "terminal_descent", "peak_heat_rate"} <= names
    assert 0.0 <= d["p_violation"]["any"] <= 1.0
    assert set(d["design"]) == set(doc["design"])


def test_size_robust_json_through_the_command(capsys):
    rc = cli.main(["size", "msl", "--generations", "1", "--population", "4", "--dispersed",
                   "3", "--robust", "--robust-samples", "3", "--json"])
    d = json.loads(capsys.readouterr().out)["dispersed"]
    assert rc in (0, 1)
    r = d["robust"]
    assert r["samples"] == 3 and r["flights"] == 4 * r["evaluations"]
    assert set(r["design"]) == set(d["design"])
    assert "payload" in r["nominal_design"]


def test_iad_sized_on_the_design_deployment_pressure():
    from aeroshell.sizing import ledger as lg
    from aeroshell.sizing import mass_models as mm
    from aeroshell.studies import sizing_cases as sc

    problem = sc.problem({"vehicle": "sphere_cone_10m", "entry_mass_t": 40,
                          "entry_velocity_kms": 4.0, "decelerator": "iad30"})
    x = fs.centre(problem)
    _, res, led, _ = ps.fly(problem, x)
    q0 = led.inputs["flown_q_deploy"]
    assert led.inputs["q_deploy"] == q0
    again = lg.size_flight(res, problem.sizing, loads={"q_deploy": q0})
    assert again.masses() == led.masses()  # the flown load: the flown ledger
    hi = lg.size_flight(res, problem.sizing, loads={"q_deploy": 1.5 * q0})
    want = mm.iad_eq6(problem.sizing.iad_properties, 1.5 * q0)
    for part in lg.IAD_PARTS:
        assert hi.masses()[f"iad_{part}"] == pytest.approx(want[part], rel=1e-12)
    assert hi.payload < led.payload
    with pytest.raises(ValueError, match="loads: unknown key"):
        lg.size_flight(res, problem.sizing, loads={"q_maximum": 1.0})
