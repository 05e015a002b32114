"""The paper's Figure 3 (section III.C.1): 129.05 W/cm^2 on the 10 m 70 deg sphere-cone and
120.93 W/cm^2 on the 10 x 30 m ellipsled, turbulent, "at the conditions seen in Figure 3" (not
stated). aeroshell's two peaks are both turbulent, scale alike (rho^0.8 at a given speed), so
their ratio does not depend on the condition: it is compared with the paper's, 0.937. A
condition giving the sphere-cone's 129.05 exists at every speed (e.g. 4 km/s, 4.4e-3 kg/m^3);
the pair as a whole cannot be matched by one condition because the ratio is fixed."""

from __future__ import annotations

import math

import pytest
from aeroshell.aero import heating as ht

from aeroshell.commands import _args

PAPER_RATIO = 120.93 / 129.05


@pytest.fixture(scope="module")
def vehicles():
    return (_args.resolve_mesh("sphere_cone_10m")[0], _args.resolve_mesh("ellipsled_10x30")[0])


@pytest.mark.parametrize("rho, v", [(4.4e-3, 4000.0), (1.9e-3, 5000.0), (6e-4, 6750.0)])
def test_figure3_peak_ratio(vehicles, rho, v):
    cone, sled = vehicles
    qc = ht.surface_heating(cone, rho, v, math.radians(-19.3)).peak_heat_flux
    qs = ht.surface_heating(sled, rho, v, math.radians(35.0)).peak_heat_flux
    assert qs / qc == pytest.approx(PAPER_RATIO, rel=0.08)  # measured 0.887 at all three


#: The sonic-corner edge state (docs/heating.md): measured 0.900 at all three conditions.
SONIC_CORNER_TOLERANCE = 0.05


@pytest.mark.parametrize("rho, v", [(1.17e-3, 5642.0), (6e-4, 6750.0)])
def test_figure3_peak_ratio_sonic_corner(vehicles, rho, v):
    """With the expansion to the sonic corner the ratio moves towards the paper's (0.887 ->
    0.900), the sphere-cone's peak stays on the leeward edge of the nose cap (the leeward
    shoulder 22 % lower), and the ellipsled's moves round the nose to its flank."""
    cone, sled = vehicles
    opt = ht.HeatingOptions(edge="sonic-corner")
    new = [ht.surface_heating(m, rho, v, math.radians(a), options=opt, warn=False)
           for m, a in zip(vehicles, (-19.3, 35.0), strict=True)]
    old = [ht.surface_heating(m, rho, v, math.radians(a), warn=False)
           for m, a in zip(vehicles, (-19.3, 35.0), strict=True)]
    ratio = new[1].peak_heat_flux / new[0].peak_heat_flux
    assert ratio == pytest.approx(PAPER_RATIO, rel=SONIC_CORNER_TOLERANCE)
    assert ratio > old[1].peak_heat_flux / old[0].peak_heat_flux  # towards the paper
    # the expansion only ever speeds the edge flow up: no peak falls
    for n, o in zip(new, old, strict=True):
        assert n.peak_heat_flux >= 0.995 * o.peak_heat_flux
    c = cone.triangles_center
    rad = (c[:, 1] ** 2 + c[:, 2] ** 2) ** 0.5
    lee_shoulder = (new[0].q > 0) & (rad > 4.7) & (c[:, 2] < 0)
    assert new[0].q[lee_shoulder].max() < new[0].peak_heat_flux


def test_figure3_conditions_are_turbulent_at_the_peak(vehicles):
    """The paper assumes turbulent flow at peak heating for both; with the Re_theta = 200
    criterion aeroshell agrees at a condition giving the sphere-cone's 129 W/cm^2."""
    auto = ht.HeatingOptions(regime="auto")
    for mesh, a in zip(vehicles, (-19.3, 35.0), strict=True):
        s = ht.surface_heating(mesh, 4.4e-3, 4000.0, math.radians(a), options=auto
                               ).summary(mesh)
        assert s["peak_turbulent"]
