"""The compression ring of a tension cone: a free-body balance of the half ring, loaded by the
shell's radial pull at the rim radius
(aeroshell.geometry.tension_cone.ring_compression_per_pressure)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.geometry import shapes
from aeroshell.geometry import tension_cone as tc


def _half_ring_balance(m: tc.Meridian, n: int = 20_001) -> float:
    """Independent: the load on a half ring cut along y = 0, summed element by element.

    Each element at angle theta carries the shell's pull per unit length of the rim,
    N_s(r_rim) = 1/(K r_rim) per unit pressure, along the meridian tangent; its inward radial
    part loads the ring. The y-components over the half ring are balanced by 2 T."""
    r_rim, psi = float(m.r[-1]), float(m.psi[-1])
    ns = float(m.stress_per_pressure()[-1])
    theta = np.linspace(0.0, math.pi, n)
    d_theta = theta[1] - theta[0]
    pull = ns * np.stack([np.sin(psi) * np.cos(theta), np.sin(psi) * np.sin(theta),
                          np.full_like(theta, np.cos(psi))], axis=1)  # (x_r, y, axial)
    fy = pull[:, 1] * r_rim * d_theta
    fy[[0, -1]] *= 0.5  # trapezoid
    return float(fy.sum()) / 2.0


@pytest.mark.parametrize("d", [20.0, 30.0, 50.0])
def test_ring_compression_is_the_half_ring_balance_at_the_rim(d):
    iad = shapes.IADVehicle(iad_diameter=d).iad
    m = iad.meridian(400)
    ring = iad.properties()["ring_compression_per_pressure"]
    assert ring == pytest.approx(_half_ring_balance(m), rel=1e-7)
    # r N_s is constant on a tension cone: T/p = sin(psi_rim) / K
    assert ring == pytest.approx(math.sin(m.psi[-1]) / m.K, rel=1e-12)


def test_30m_iad_ring_compression_number():
    """295.60 m^2 for the paper's 30 m IAD; at the torus-centre radius it would be 289.10 m^2
    (2.2 % low): the load acts where the shell meets the torus."""
    iad = shapes.IADVehicle(iad_diameter=30.0).iad
    p = iad.properties()
    assert p["ring_compression_per_pressure"] == pytest.approx(295.60, abs=0.01)
    at_centre = p["ring_compression_per_pressure"] * p["torus_major_radius"] / iad.rim_radius
    assert at_centre == pytest.approx(289.10, abs=0.01)


def test_ring_compression_scales_with_area():
    """Photographic scaling: T/p is an area (m^2), so it scales with s^2."""
    base = shapes.IADVehicle(iad_diameter=30.0)
    t1 = base.iad.properties()["ring_compression_per_pressure"]
    t2 = base.scaled(2.0).iad.properties()["ring_compression_per_pressure"]
    assert t2 == pytest.approx(4.0 * t1, rel=1e-9)
