"""Scale factors (Eqs. 3, 5) and packaging density / ballistic coefficient."""

from __future__ import annotations

import math

import pytest
from aeroshell.geometry import shapes
from aeroshell.sizing import packaging as pk
from aeroshell.sizing import scale_factors as sf


def test_paper_factors():
    f = sf.paper_scale_factors()
    assert f.k_structure == pytest.approx(2.04, abs=0.01)
    assert f.k_backshell == pytest.approx(2.37, abs=0.01)
    # Figure 15: photographic scaling of the ellipsled, blunt body kept
    assert f.scaled_slender(0.8).k_structure == pytest.approx(1.63, abs=0.01)
    assert f.scaled_slender(0.6).k_structure == pytest.approx(1.23, abs=0.01)


def test_factor_formulas_and_validation():
    assert sf.k_structure(4.0, 1.0) == 2.0
    assert sf.k_backshell(9.0, 1.0) == 3.0
    with pytest.raises(ValueError, match="s_wet_blunt"):
        sf.k_structure(1.0, 0.0)
    with pytest.raises(ValueError, match="s_backshell_blunt"):
        sf.ScaleFactors(1.0, 1.0, 1.0, -1.0)


def test_scale_factors_from_meshes():
    blunt = shapes.pathfinder_like(10.0).build(0.5)
    slender = shapes.Ellipsled().build(1.0)
    f = sf.scale_factors(slender, math.radians(35.0), blunt, math.radians(-19.3))
    assert f.s_wet_blunt == pytest.approx(83.5, rel=5e-3)
    assert f.s_backshell_blunt == pytest.approx(105.8, rel=5e-3)
    assert f.k_structure == pytest.approx(math.sqrt(f.s_wet_slender / f.s_wet_blunt))


def test_packaging_and_ballistic_formulas():
    assert pk.packaging_density(20000.0, 2000.0) == 10.0
    assert pk.implied_volume(20000.0, 80.9) == pytest.approx(247.2, abs=0.05)
    assert pk.ballistic_coefficient(1000.0, 2.0, 10.0) == 50.0
    with pytest.raises(ValueError, match="volume"):
        pk.packaging_density(1.0, 0.0)
    with pytest.raises(ValueError, match="CD"):
        pk.ballistic_coefficient(1.0, -1.0, 1.0)


def test_spherical_cap_bound():
    a = 2.0
    assert pk.spherical_cap_volume(2 * math.pi * a * a, a) == pytest.approx(2 / 3 * math.pi * a**3)
    assert pk.spherical_cap_volume(math.pi * a * a, a) == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="cannot span"):
        pk.spherical_cap_volume(1.0, a)


def test_forebody_volume_of_a_sphere_cone():
    m = shapes.pathfinder_like(10.0).build(0.25)
    vf, x_base, rb = pk.forebody_volume(m)
    assert rb == pytest.approx(5.0)
    # nose cap + cone frustum up to the base plane, less than the enclosing cylinder
    assert 0 < vf < math.pi * rb**2 * x_base
    bound = pk.max_volume_with_backshell(m, 105.8)
    assert pk.enclosed_volume(m) <= bound["max_volume"]


def test_table2_frame():
    t = pk.table2({"sphere_cone": 247.2, "ellipsled": 2222.2})
    assert list(t["mass_t"]) == [20, 40, 60, 80, 100]
    assert t["sphere_cone"][0] == pytest.approx(80.9, abs=0.05)
    assert t["paper_volume_ellipsled"][0] == pytest.approx(2222.2, abs=0.1)
    with pytest.raises(ValueError, match="volumes keys"):
        pk.table2({"capsule": 1.0})


def test_k_factor_sources():
    assert sf.k_factors("paper")["k_structure"] == pytest.approx(2.045, abs=1e-3)
    assert sf.k_factors("paper")["source"].startswith("paper")
    assert sf.k_factors("blunt")["k_backshell"] == 1.0
    own = sf.ScaleFactors(4 * 83.5, 83.5, 9 * 105.8, 105.8)
    k = sf.k_factors("vehicle", own)
    assert (k["k_structure"], k["k_backshell"]) == pytest.approx((2.0, 3.0))
    assert k["source"] == "vehicle areas"
    with pytest.raises(ValueError, match="areas"):
        sf.k_factors("vehicle")
    with pytest.raises(ValueError, match="k source"):
        sf.k_factors("mine")
