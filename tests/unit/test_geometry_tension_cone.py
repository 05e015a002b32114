"""Tension-cone IAD: membrane equilibrium, closed form vs. integration, sizing outputs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.geometry import properties, shapes
from aeroshell.geometry import tension_cone as tc


def test_closed_form_meridian_solves_the_ode():
    """Newtonian closed form = numerical integration of dψ/dr = K r f(ψ)/sin ψ."""
    ra, rr = 4.8, 14.4
    pa, pr = math.radians(60.0), math.radians(75.0)
    exact = tc.solve_meridian(ra, 0.0, pa, rr, pr, n=300)

    def law(psi: float) -> float:  # the same law, but not recognised as the closed form
        return math.sin(psi) ** 2

    num = tc.solve_meridian(ra, 0.0, pa, rr, pr, n=300, law=law)
    assert num.K == pytest.approx(exact.K, rel=1e-8)
    assert np.max(np.abs(num.psi - exact.psi)) < 1e-8
    assert np.max(np.abs(num.x - exact.x)) < 1e-6 * rr
    assert exact.psi[0] == pytest.approx(pa) and exact.psi[-1] == pytest.approx(pr)


def test_meshed_meridian_satisfies_membrane_equilibrium():
    """Normal equilibrium κ_s = p r/(r N_s) = K r sin²ψ on the built mesh's meridian, within
    0.5 % (finite-difference curvature of the sampled profile); r N_s constant by construction."""
    iad = shapes.TensionCone(diameter=30.0, attach_radius=5.0)
    m = iad.meridian(n=400)
    assert tc.equilibrium_residual(m.r, m.x, m.K) < 5e-3
    # the same check on the vertices of the mesh (section at θ = 0: y = r, z = 0)
    mesh = iad.build(max_edge=0.2)
    shell_faces = mesh.faces[properties.face_regions(mesh) == "iad_shell"]
    v = mesh.vertices[np.unique(shell_faces)]
    v = v[(np.abs(v[:, 2]) < 1e-12) & (v[:, 1] > 0)]
    order = np.argsort(v[:, 1])
    r, x = v[order, 1], v[order, 0]
    assert len(r) > 30
    assert tc.equilibrium_residual(r, x, m.K) < 2e-2


def test_zero_hoop_stress_means_constant_r_ns_and_ring_load():
    iad = shapes.TensionCone(diameter=30.0, attach_radius=5.0)
    props = iad.properties()
    m = iad.meridian(400)
    r_ns = m.r * m.stress_per_pressure()
    assert np.ptp(r_ns) < 1e-9 * r_ns[0]
    assert props["stress_per_pressure_attach"] == pytest.approx(
        props["r_times_stress_per_pressure"] / 5.0)
    # ring compression = radial line load × the radius where it acts (the rim)
    assert props["ring_compression_per_pressure"] == pytest.approx(
        props["stress_per_pressure_rim"] * math.sin(math.radians(75.0)) * iad.rim_radius)
    a = props["torus_minor_radius"]
    assert props["torus_volume"] == pytest.approx(
        2 * math.pi**2 * props["torus_major_radius"] * a**2)


def test_deployed_diameter_and_regions():
    for d in (20.0, 30.0, 50.0):
        v = shapes.IADVehicle(iad_diameter=d)
        m = v.build()
        assert m.is_watertight and m.volume > 0
        assert 2 * m.bounds[1][1] == pytest.approx(d, rel=1e-3)
        areas = properties.region_areas(m)
        assert {"nose", "forebody", "iad_shell", "torus", "iad_back", "backshell"} <= set(areas)
        assert areas["iad_shell"] == pytest.approx(v.properties()["shell_area"], rel=5e-3)
        assert v.reference_area == pytest.approx(math.pi * d * d / 4)


def test_iad_alone_is_a_closed_ring():
    iad = shapes.IADVehicle(iad_diameter=30.0).iad
    m = iad.build()
    assert m.is_watertight and m.is_winding_consistent and m.volume > 0
    # volume ≈ torus volume + thin shell; the torus dominates
    props = iad.properties()
    shell = 2 * props["shell_area"] * iad.shell_thickness
    assert props["torus_volume"] < m.volume < props["torus_volume"] * 1.2 + shell


@pytest.mark.parametrize(
    "kwargs, word",
    [
        ({"iad_diameter": 10.0}, "iad_diameter"),
        ({"iad_diameter": 8.0}, "iad_diameter"),
        ({"iad_diameter": float("nan")}, "iad_diameter"),
        ({"attach_angle_deg": 80.0, "rim_angle_deg": 75.0}, "rim_angle_deg"),
        ({"rim_angle_deg": 95.0}, "rim_angle_deg"),
        ({"torus_minor_ratio": 0.5}, "torus_minor_ratio"),
    ],
)
def test_bad_iad_parameters(kwargs, word):
    with pytest.raises(ValueError, match=word):
        shapes.IADVehicle(**kwargs)


@pytest.mark.parametrize("attach", [1e-300, 1e-10, 1.0, 5.0])
def test_a_shell_longer_than_its_diameter_is_refused_with_the_valid_attachment_range(attach):
    """x = integral of cot(psi) dr grows without bound as the attachment angle goes to zero;
    the smallest angle the error names gives a shell exactly IAD_SHELL_LENGTH_MAX_RATIO
    deployed diameters long."""
    import re
    import warnings

    from aeroshell.geometry._iad import IAD_SHELL_LENGTH_MAX_RATIO

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow warning on the way
        with pytest.raises(ValueError, match=r"attach_angle_deg must be in \[") as info:
            shapes.IADVehicle(attach_angle_deg=attach)
    low = float(re.search(r"in \[([0-9.]+), 75\)", str(info.value)).group(1))
    ok = shapes.IADVehicle(attach_angle_deg=low).iad  # the bound itself is accepted
    m = ok.meridian(2000)
    length = (m.x[-1] - m.x[0]) / ok.diameter
    assert IAD_SHELL_LENGTH_MAX_RATIO * 0.98 < length <= IAD_SHELL_LENGTH_MAX_RATIO
    with pytest.raises(ValueError, match="attach_angle_deg"):
        shapes.IADVehicle(attach_angle_deg=low - 0.05)


def test_the_default_iads_are_well_inside_the_shell_length_bound():
    for d in (20.0, 30.0, 50.0):  # the paper's IAD diameters
        iad = shapes.IADVehicle(iad_diameter=d).iad
        m = iad.meridian(400)
        assert (m.x[-1] - m.x[0]) / d < 0.2


def test_iad_no_larger_than_its_body_is_refused():
    with pytest.raises(ValueError, match="diameter"):
        shapes.TensionCone(diameter=10.0, attach_radius=5.0)


@pytest.mark.parametrize("d", [20.0, 30.0, 50.0])
def test_iad_on_the_ellipsled(d):
    """Figure 5b: the tension cone leaves the ellipsled where its nose meets the body."""
    sled = shapes.Ellipsled()
    v = shapes.IADVehicle(body=sled, iad_diameter=d)
    assert v.attachment() == (5.0, sled.nose_length)
    m = v.build()
    assert m.is_watertight and m.is_winding_consistent and m.volume > sled.analytic()["volume"]
    areas = properties.region_areas(m)
    assert {"nose", "iad_shell", "torus", "iad_back", "body", "base"} == set(areas)
    assert areas["nose"] == pytest.approx(sled.analytic()["areas"]["nose"], rel=3e-3)
    assert areas["iad_shell"] == pytest.approx(v.properties()["shell_area"], rel=5e-3)
    assert properties.projected_area(m) == pytest.approx(v.reference_area, rel=1e-3)
    assert 2 * m.bounds[1][1] == pytest.approx(d, rel=1e-3)


def test_iad_needs_a_round_ellipsled():
    with pytest.raises(ValueError, match="height must equal width"):
        shapes.IADVehicle(body=shapes.Ellipsled(height=8.0), iad_diameter=30.0)
    with pytest.raises(ValueError, match="iad_diameter"):
        shapes.IADVehicle(body=shapes.Ellipsled(), iad_diameter=10.0)
