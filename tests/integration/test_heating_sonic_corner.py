"""The sonic-corner edge state (``HeatingOptions(edge="sonic-corner")``): the subsonic forebody
expands to sonic at the corner. Invariants: sonic on the sonic line, the isentropic
pressure-velocity relation, continuity with the Newtonian state at the stagnation point,
symmetry at zero incidence, no change on a smooth body (a sphere's sonic line is Newtonian's)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from aeroshell.aero import flow
from aeroshell.aero import heating as ht
from aeroshell.aero import heating_kernels as hk

from aeroshell.commands import _args

GAMMA = 1.29
RHO, V, T_INF = 1e-3, 5000.0, 180.0


def _state(mesh, alpha_deg, edge):
    """Edge pressure and velocity of every face, and the kernel's inputs."""
    geo = ht.flow_geometry(mesh, math.radians(alpha_deg))
    opt = ht.HeatingOptions(edge=edge)
    d = ht.edge_distance(mesh, geo, opt)
    r = ht.GAS_CONSTANT
    cp = GAMMA * r / (GAMMA - 1.0)
    mach = V / math.sqrt(GAMMA * r * T_INF)
    cpm = flow.cp_max(mach, GAMMA)
    p_inf, q_inf = RHO * r * T_INF, 0.5 * RHO * V * V
    p0, h0 = p_inf + cpm * q_inf, cp * T_INF + 0.5 * V * V
    pe, ue = hk.edge_state(geo.w, geo.x, d, p_inf, q_inf, p0, h0, GAMMA, cpm)
    return geo, d, pe, ue, p0, h0


@pytest.fixture(scope="module")
def cone():
    return _args.resolve_mesh("sphere_cone_10m")[0]


def test_sonic_pressure_ratio_is_the_isentropic_value():
    assert ht.sonic_pressure_ratio(1.4) == pytest.approx(0.528282, rel=1e-5)
    g = GAMMA
    assert ht.sonic_pressure_ratio(g) == pytest.approx((1 + (g - 1) / 2) ** (-g / (g - 1)))


@pytest.mark.parametrize("alpha_deg", [0.0, -19.3])
def test_sonic_at_the_corner(cone, alpha_deg):
    geo, d, pe, ue, p0, h0 = _state(cone, alpha_deg, "sonic-corner")
    u_star = math.sqrt(2 * (GAMMA - 1) / (GAMMA + 1) * h0)
    line = np.flatnonzero((d == 0.0) & (geo.w > 0))
    assert line.size > 20
    c = np.asarray(cone.triangles_center)[line]
    rad = np.hypot(c[:, 1], c[:, 2])
    assert rad.min() > 4.8  # the sonic line is the shoulder (D/2 = 5 m), not the cap
    # sonic there, or faster where Newtonian already is
    assert np.all(ue[line] >= u_star * (1 - 1e-9))
    assert np.median(ue[line]) == pytest.approx(u_star, rel=1e-6)
    assert np.median(pe[line]) == pytest.approx(ht.sonic_pressure_ratio(GAMMA) * p0, rel=1e-6)


@pytest.mark.parametrize("edge", ["newtonian", "sonic-corner"])
def test_isentropic_pressure_velocity_relation(cone, edge):
    geo, _, pe, ue, p0, h0 = _state(cone, -19.3, edge)
    wet = geo.w > 0
    expected = p0 * (1 - ue[wet] ** 2 / (2 * h0)) ** (GAMMA / (GAMMA - 1))
    np.testing.assert_allclose(pe[wet], expected, rtol=1e-9)


def test_continuous_with_newtonian_at_the_stagnation_point(cone):
    geo, _, pe, ue, p0, h0 = _state(cone, -19.3, "sonic-corner")
    _, _, pn, un, _, _ = _state(cone, -19.3, "newtonian")
    s = geo.stagnation_face
    assert pe[s] == pytest.approx(pn[s], rel=1e-3)
    assert ue[s] < 0.02 * math.sqrt(2 * h0)
    # never slower than Newtonian, equal to it near the stagnation point
    wet = geo.w > 0
    assert np.all(ue[wet] >= un[wet] - 1e-9)
    near = wet & (geo.x < 0.3)
    assert np.max(np.abs(pe[near] - pn[near])) < 0.02 * p0


def test_symmetric_at_zero_incidence(cone):
    geo, d, pe, ue, p0, _ = _state(cone, 0.0, "sonic-corner")
    c = np.asarray(cone.triangles_center)
    rad = np.hypot(c[:, 1], c[:, 2])
    wet = geo.w > 0
    for lo in (1.5, 3.0, 4.5):  # rings on the cone: the same edge state all round
        ring = wet & (rad > lo) & (rad < lo + 0.25)
        assert ring.sum() > 30
        # about the radial trend (p_e(r) fitted in the ring), the same all round
        fit = np.polyval(np.polyfit(rad[ring], pe[ring], 1), rad[ring])
        assert np.max(np.abs(pe[ring] - fit)) < 0.01 * p0
    # the sonic pressure is reached at the shoulder only
    assert np.all(pe[wet & (rad < 4.0)] > 1.02 * ht.sonic_pressure_ratio(GAMMA) * p0)


def test_a_sphere_is_nearly_unchanged():
    """On a smooth body the sonic line is where the Newtonian pressure is sonic (42 deg from
    the stagnation point for gamma 1.29) and the Newtonian velocity is above the ramp before it
    except near the stagnation point, where the ramp's gradient u*/(R theta*) is 2.3 % above
    Newtonian's sqrt(2 (p_0 - p_inf)/rho_0)/R (measured: peak +1.8 %, faces within 10-30 deg
    up to +8 % over the graph distance's zig-zag, beyond 35 deg within 3 %)."""
    sphere = trimesh.creation.icosphere(subdivisions=4, radius=1.0)
    a = ht.surface_heating(sphere, RHO, V, 0.0, options=ht.HeatingOptions(nose_radius=1.0))
    b = ht.surface_heating(sphere, RHO, V, 0.0, options=ht.HeatingOptions(
        nose_radius=1.0, edge="sonic-corner"))
    assert b.peak_heat_flux / a.peak_heat_flux == pytest.approx(1.0, abs=0.03)
    c = np.asarray(sphere.triangles_center)
    theta = np.degrees(np.arccos(np.clip(-c[:, 0], -1.0, 1.0)))
    far = (a.q > 0) & (theta > 35.0)
    assert np.max(np.abs(b.q[far] / a.q[far] - 1)) < 0.03


def test_edge_model_is_validated():
    with pytest.raises(ValueError, match="edge"):
        ht.HeatingOptions(edge="prandtl")


def test_database_nodes_are_direct_solutions(cone):
    """The database's density scaling stays exact with the sonic-corner edge (the sonic line
    depends on the flow direction only): its nodes equal direct solutions."""
    from aeroshell.aero import heating_table

    opt = ht.HeatingOptions(edge="sonic-corner")
    rho = np.exp(np.linspace(math.log(1e-4), math.log(1e-2), 3))
    vel = np.exp(np.linspace(math.log(4000.0), math.log(6000.0), 2))
    db = heating_table.build_database(cone, [-19.3], rho, vel, options=opt)
    assert db.meta["options"]["edge"] == "sonic-corner"
    for row in db.frame.itertuples():
        direct = ht.surface_heating(cone, row.density, row.velocity, math.radians(-19.3),
                                    options=opt, warn=False)
        assert row.q_peak == pytest.approx(direct.peak_heat_flux, rel=1e-9)
