"""The paper's mass models (Eqs. 1-11), each against a hand calculation from its equation."""

from __future__ import annotations

import math

import pytest
from aeroshell.geometry import shapes
from aeroshell.sizing import mass_models as mm


def test_eq1_tps_hand_calculation():
    # 5000^0.51575 = exp(0.51575 ln 5000) = exp(4.39279) = 80.866; x 0.00091 x 2616
    assert mm.heatshield_tps_eq1(5000.0, 2616.0) == pytest.approx(192.51, rel=1e-3)
    # zero heat load, zero TPS; mass fraction independent of m0
    assert mm.heatshield_tps_eq1(0.0, 1000.0) == 0.0
    assert mm.heatshield_tps_eq1(1e4, 2e4) == pytest.approx(2 * mm.heatshield_tps_eq1(1e4, 1e4))


def test_eq2_structure_and_msl_heatshield():
    # 8000^0.1708 = exp(0.1708 ln 8000) = exp(1.53499) = 4.6410; x 0.0232 x 2616
    assert mm.forebody_structure_eq2(8000.0, 2616.0) == pytest.approx(281.67, rel=1e-3)
    # the brief's check: Q ~ 5 kJ/cm^2 and q ~ 8 kPa give ~474 kg for MSL (Table 4: 476)
    total = mm.heatshield_tps_eq1(5000.0, 2616.0) + mm.forebody_structure_eq2(8000.0, 2616.0)
    assert total == pytest.approx(474.2, abs=1.0)


def test_eq3_eq5_scale_factors():
    assert mm.forebody_structure_eq3(1e4, 1e4, 2.045) == pytest.approx(
        2.045 * mm.forebody_structure_eq2(1e4, 1e4))
    assert mm.backshell_eq4(2616.0) == pytest.approx(366.24)  # Table 4: 366
    assert mm.backshell_eq5(1e4, 2.368) == pytest.approx(0.14 * 2.368 * 1e4)
    with pytest.raises(ValueError, match="k_structure"):
        mm.forebody_structure_eq3(1e4, 1e4, 0.0)


def test_eq8_engine():
    assert mm.engine_eq8(1.0e5) == pytest.approx(144.0 + 49.6)
    assert mm.engine_eq8(1.0e5, n_engines=4) == pytest.approx(144.0 + 4 * 49.6)
    assert mm.engine_eq8(0.0) == 0.0


def test_eq9_tanks_hand_calculation():
    # 1000 kg at O/F 3.5: 777.78 kg LOx (0.68106 m^3), 222.22 kg CH4 (0.52585 m^3)
    t = mm.propellant_tanks_eq9(1000.0)
    assert t["lox_volume"] == pytest.approx(777.78 / 1142.0, rel=1e-4)
    assert t["ch4_volume"] == pytest.approx(222.22 / 422.6, rel=1e-4)
    # p V / (g0 phi) x 1.5 = 1.4e6 x 1.20691 / (9.806 x 5000) x 1.5 = 51.69 kg
    assert t["total"] == pytest.approx(1.4e6 * (0.681060 + 0.525841) / (9.806 * 5000) * 1.5,
                                       rel=1e-4)
    assert t["total"] == pytest.approx(51.69, abs=0.05)


def test_eq10_eq11_rcs():
    assert mm.rcs_eq10(36600.0) == pytest.approx(183.0)
    # the published fraction is the default ...
    assert mm.rcs_propellant_eq11(1000.0) == pytest.approx(10.1)
    # ... the equation with the paper's stated inputs gives 0.0152, not 0.0101
    assert mm.rcs_propellant_eq11(1.0, 30.0, 200.0) == pytest.approx(
        1 - math.exp(-30 / (9.806 * 200)))
    assert mm.rcs_propellant_eq11(1.0, 30.0, 200.0) == pytest.approx(0.01518, abs=1e-5)
    assert mm.rcs_propellant_eq11(1.0, 30.0, 300.0) == pytest.approx(0.0101, abs=1e-4)


def test_margins_and_rocket_equation():
    assert mm.dry_margin(1000.0) == pytest.approx(150.0)
    assert mm.propellant_margin(1000.0) == pytest.approx(100.0)
    assert mm.rocket_propellant(1000.0, 9.806 * 350 * math.log(2)) == pytest.approx(500.0)


def test_dgb_parachute():
    assert mm.dgb_parachute(19.7) == pytest.approx(0.2 * math.pi * 19.7**2 / 4)
    assert mm.dgb_parachute(2 * 19.7) == pytest.approx(4 * mm.dgb_parachute(19.7))


def test_eq6_iad_from_its_own_geometry():
    props = shapes.IADVehicle(body=shapes.pathfinder_like(10.0), iad_diameter=30.0).properties()
    q = 5000.0
    m = mm.iad_eq6(props, q)
    p_ref = 2.0 * q
    specific = 3.2e9 / 1410.0 * 0.5
    # shell: uniform gauge at the attachment's N_s, SF 3
    rho = 3.0 * props["stress_per_pressure_attach"] * p_ref / specific
    assert m["tension_shell"] == pytest.approx(rho * props["shell_area"], rel=1e-9)
    # ring: p_i = 1.5 F / (pi a^2); wall p_i a; torus area 4 pi^2 R a
    a, R = props["torus_minor_radius"], props["torus_major_radius"]
    p_i = 1.5 * props["ring_compression_per_pressure"] * p_ref / (math.pi * a * a)
    assert m["inflation_pressure"] == pytest.approx(p_i)
    assert m["compression_ring"] == pytest.approx(3.0 * p_i * a / specific
                                                  * 4 * math.pi**2 * R * a)
    # gas: ideal-gas N2 at 300 K; inflation system 1.5 x gas
    gas = p_i * props["torus_volume"] * 0.0280134 / (8.314462618 * 300.0)
    assert m["inflation_gas"] == pytest.approx(gas)
    assert m["inflation_system"] == pytest.approx(1.5 * gas)
    assert m["total"] == pytest.approx(m["tension_shell"] + m["compression_ring"]
                                       + m["inflation_gas"] + m["inflation_system"])
    # the gas needed is independent of the torus tube radius: 2 pi f F R M / (R_u T)
    assert gas == pytest.approx(2 * math.pi * 1.5 * props["ring_compression_per_pressure"]
                                * p_ref * R * 0.0280134 / (8.314462618 * 300.0), rel=1e-3)
    # above minimum gauge, everything but the gauge-limited parts is linear in q
    m2 = mm.iad_eq6(props, 2 * q)
    assert m2["total"] == pytest.approx(2 * m["total"], rel=1e-9)
    # at zero load only the minimum gauge remains
    m0 = mm.iad_eq6(props, 0.0)
    assert m0["tension_shell"] == pytest.approx(0.1 * props["shell_area"])
    assert m0["inflation_gas"] == 0.0


def test_eq6_bad_input():
    with pytest.raises(ValueError, match="missing"):
        mm.iad_eq6({"shell_area": 1.0}, 1000.0)
    props = shapes.TensionCone().properties()
    with pytest.raises(ValueError, match="q_deploy"):
        mm.iad_eq6(props, -1.0)
    with pytest.raises(ValueError, match="heat_load"):
        mm.heatshield_tps_eq1(float("nan"), 1.0)
