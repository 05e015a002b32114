"""Panel solver against closed-form Newtonian results, symmetries and invariances."""

import math

import numpy as np
import pytest
from aeroshell.aero import flow, occlusion, panel
from aeroshell.aero import testing as vb
from aeroshell.aero.flow import Gas
from hypothesis import given, settings
from hypothesis import strategies as st

GAS = Gas()
KINF = flow.cp_max(np.inf, GAS.gamma)


@pytest.fixture(scope="module")
def sphere():
    return vb.sphere(1.0, subdivisions=5)


@pytest.fixture(scope="module")
def cone():
    return vb.sharp_cone(20.0, 1.0, sections=720)


@pytest.fixture(scope="module")
def sphere_cone():
    from aeroshell.geometry import shapes

    return shapes.pathfinder_like(10.0).build(max_edge=0.2)


SPHERE_REF = panel.Reference(math.pi, 2.0, (1.0, 0.0, 0.0))  # moments about the centre


@given(a=st.floats(-180, 180), b=st.floats(-89, 89),
       mach=st.sampled_from([5.0, 8.0, 25.0, np.inf]),
       model=st.sampled_from(["newtonian", "modified-newtonian"]))
@settings(max_examples=30, deadline=None)
def test_sphere_drag_is_half_cp_max_and_no_moment(sphere, a, b, mach, model):
    c = panel.coefficients(sphere, math.radians(a), math.radians(b), mach=mach, model=model,
                           reference=SPHERE_REF)
    k = 2.0 if model == "newtonian" else flow.cp_max(mach, GAS.gamma)
    assert c["CD"] == pytest.approx(k / 2, rel=2e-3)
    for key in ("CL", "CS", "Cl", "Cm", "Cn"):
        assert abs(c[key]) < 2e-4 * k, key


@pytest.mark.parametrize("a_deg", [-90, -45, -10, 0, 3, 30, 60, 89, 90])
def test_flat_plate_normal_force(a_deg):
    plate = vb.flat_plate(1.0)
    a = math.radians(a_deg)
    for mach in (6.0, np.inf):
        c = panel.coefficients(plate, a, mach=mach, reference=panel.Reference(1.0, 1.0))
        k = flow.cp_max(mach, GAS.gamma)
        assert c["CN"] == pytest.approx(k * math.sin(a) * abs(math.sin(a)), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("a_deg", [0, 2, 5, 10, 15, 20, -12])
def test_sharp_cone_ca_cn(cone, a_deg):
    a = math.radians(a_deg)
    c = panel.coefficients(cone, a, reference=panel.Reference(math.pi, 2.0))
    ca, cn = vb.sharp_cone_coefficients(20.0, a, KINF)
    assert c["CA"] == pytest.approx(ca, rel=3e-3)
    if a_deg == 0:
        assert abs(c["CN"]) < 1e-9
    else:
        assert c["CN"] == pytest.approx(cn, rel=3e-3)
    assert abs(c["CY"]) < 1e-9 and abs(c["Cl"]) < 1e-9 and abs(c["Cn"]) < 1e-9


def test_sphere_cone_ca0_converges_to_analytic():
    from aeroshell.geometry import shapes

    exact = vb.sphere_cone_ca0(70.0, 0.5, KINF)
    assert exact / KINF == pytest.approx(0.8847, abs=5e-5)
    errs = []
    for me in (0.8, 0.4, 0.2):
        m = shapes.pathfinder_like(10.0).build(max_edge=me)
        errs.append(abs(panel.coefficients(m, 0.0)["CA"] / exact - 1.0))
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 3e-3


def test_sphere_cone_symmetries(sphere_cone):
    for a in (5.0, 12.0, 19.3, 40.0):
        p = panel.coefficients(sphere_cone, math.radians(a))
        m = panel.coefficients(sphere_cone, -math.radians(a))
        assert m["CL"] == pytest.approx(-p["CL"], rel=1e-9)
        assert m["Cm"] == pytest.approx(-p["Cm"], rel=1e-9)
        assert m["CD"] == pytest.approx(p["CD"], rel=1e-9)
        for c in (p, m):
            for key in ("CY", "CS", "Cl", "Cn"):
                assert abs(c[key]) < 1e-10, key
    # lateral: a beta sweep mirrors an alpha sweep on an axisymmetric body
    b = panel.coefficients(sphere_cone, 0.0, math.radians(10.0))
    a = panel.coefficients(sphere_cone, math.radians(10.0), 0.0)
    assert b["CD"] == pytest.approx(a["CD"], rel=1e-6)
    assert b["CY"] == pytest.approx(-a["CN"], rel=1e-4)
    assert b["Cn"] == pytest.approx(-a["Cm"], rel=1e-4)
    assert abs(b["Cl"]) < 1e-10


def test_blunt_body_lift_positive_at_negative_alpha(sphere_cone):
    c = panel.coefficients(sphere_cone, math.radians(-19.3))
    assert c["CL"] > 0 and c["CD"] > 0
    assert c["LD"] == pytest.approx(0.300, abs=0.002)
    # README relations at beta = 0
    a = math.radians(-19.3)
    assert c["CL"] == pytest.approx(c["CN"] * math.cos(a) - c["CA"] * math.sin(a))
    assert c["CD"] == pytest.approx(c["CA"] * math.cos(a) + c["CN"] * math.sin(a))


def test_convergence_under_refinement_sphere_cone_ld():
    from aeroshell.geometry import shapes

    lds = [panel.coefficients(shapes.pathfinder_like(10.0).build(max_edge=me),
                              math.radians(-19.3))["LD"] for me in (0.8, 0.4, 0.2, 0.1)]
    d = np.abs(np.diff(lds))
    assert d[-1] < d[0]
    assert d[-1] < 1e-4


@given(seed=st.integers(0, 2**31), a=st.floats(-60, 60), b=st.floats(-30, 30),
       model=st.sampled_from(flow.MODELS), shadow=st.sampled_from(panel.SHADOWS))
@settings(max_examples=12, deadline=None)
def test_rotating_mesh_and_flow_together_rotates_loads(seed, a, b, model, shadow):
    rng = np.random.default_rng(seed)
    body = vb.shielded_boxes(max_edge=0.25)
    rot = vb.random_rotation(rng)
    moved = body.copy()
    h = np.eye(4)
    h[:3, :3] = rot
    moved.apply_transform(h)
    v = flow.freestream_direction(math.radians(a), math.radians(b))
    f0, m0 = panel.loads(body, v, mach=8.0, model=model, shadow=shadow)
    f1, m1 = panel.loads(moved, rot @ v, mach=8.0, model=model, shadow=shadow)
    scale = np.linalg.norm(f0) + 1.0
    np.testing.assert_allclose(f1, rot @ f0, atol=1e-3 * scale)
    np.testing.assert_allclose(m1, rot @ m0, atol=1e-3 * scale * 4)


def test_loads_match_coefficients(sphere_cone):
    a, b = math.radians(-15.0), math.radians(4.0)
    ref = panel.reference_of(sphere_cone)
    f, m = panel.loads(sphere_cone, flow.freestream_direction(a, b), mach=12.0)
    c = panel.coefficients(sphere_cone, a, b, mach=12.0)
    np.testing.assert_allclose(f / ref.area, [c["CA"], c["CY"], c["CN"]], rtol=1e-12)
    np.testing.assert_allclose(m[1] / (ref.area * ref.length), c["Cm"], rtol=1e-12)


def test_occlusion_equals_backface_on_convex_bodies(sphere, sphere_cone):
    for body in (sphere, sphere_cone):
        assert body.is_convex
        for a, b in ((0.0, 0.0), (0.35, 0.1), (-0.6, -0.3), (1.2, 0.5)):
            v = flow.freestream_direction(a, b)
            idx, frac = occlusion.occluded_faces(body, v, use_hull=False)  # rays really cast
            assert idx.size == 0
            co = panel.coefficients(body, a, b, shadow="occlusion", reference=SPHERE_REF)
            cb = panel.coefficients(body, a, b, shadow="backface", reference=SPHERE_REF)
            for k in co:
                assert co[k] == pytest.approx(cb[k], rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("a_deg", [0.0, 10.0, 20.0, 30.0, 45.0])
def test_occlusion_on_concave_body_hides_the_right_area(a_deg):
    body = vb.shielded_boxes(max_edge=0.05)
    assert not body.is_convex
    a = math.radians(a_deg)
    ref = panel.Reference(4.0, 2.0)
    co = panel.coefficients(body, a, shadow="occlusion", reference=ref)
    cb = panel.coefficients(body, a, shadow="backface", reference=ref)
    front, lower = vb.shielded_hidden_fractions(a)  # of the block's 1 m^2 faces
    expected_ca = cb["CA"] - KINF * math.cos(a) ** 2 * front * 1.0 / ref.area
    expected_cn = cb["CN"] - KINF * math.sin(a) ** 2 * lower * 1.0 / ref.area
    assert co["CA"] == pytest.approx(expected_ca, rel=2e-3)
    assert co["CN"] == pytest.approx(expected_cn, rel=2e-3, abs=1e-12)
    if front > 0:
        assert co["CA"] < cb["CA"] - 0.01


def test_surface_cp_matches_models_and_partial_shadow():
    body = vb.shielded_boxes(max_edge=0.1)
    a = math.radians(20.0)
    v = flow.freestream_direction(a, 0.0)
    c = body.face_normals @ v
    cb = panel.surface_cp(body, a, shadow="backface")
    np.testing.assert_allclose(cb, np.where(c < 0, KINF * c * c, 0.0), atol=1e-14)
    co = panel.surface_cp(body, a, shadow="occlusion")
    idx, frac = occlusion.occluded_faces(body, v)
    np.testing.assert_allclose(co[idx], (1 - frac) * cb[idx], atol=1e-14)
    assert np.any((frac > 0) & (frac < 1))  # partial fractions exist on the shadow edge
    cn = panel.surface_cp(body, a, model="newtonian", shadow="backface")
    np.testing.assert_allclose(cn, np.where(c < 0, 2 * c * c, 0.0), atol=1e-14)
    tw = panel.surface_cp(body, a, mach=10.0, model="tangent-wedge", shadow="backface")
    assert np.all(tw[c > 0.05] < 0)  # Prandtl-Meyer expansion on leeward faces
    front = np.isclose(body.face_normals[:, 0], -1.0)  # inclined 70 deg to the flow
    expected = flow.oblique_shock_cp(np.radians([70.0]), 10.0, GAS.gamma)[0][0]
    np.testing.assert_allclose(tw[front], expected, rtol=1e-4)
    vac = panel.surface_cp(body, a, mach=10.0, shadow="backface", base="vacuum")
    assert np.all(vac[c >= 0] == pytest.approx(-2 / (GAS.gamma * 100)))


def test_base_pressure_option_adds_base_drag_on_cone(cone):
    ref = panel.Reference(math.pi, 2.0)
    z = panel.coefficients(cone, 0.0, mach=10.0, reference=ref)
    v = panel.coefficients(cone, 0.0, mach=10.0, reference=ref, base="one-over-m2")
    assert v["CA"] - z["CA"] == pytest.approx(1.0 / 100, rel=1e-3)  # -Cp_b on the base area


def test_tangent_wedge_on_slender_cone_is_between_wedge_limits(cone):
    """Tangent wedge on a 20 deg cone at M = 10: CA(0) is the 2-D wedge Cp * sin-weighted."""
    ref = panel.Reference(math.pi, 2.0)
    c = panel.coefficients(cone, 0.0, mach=10.0, model="tangent-wedge", reference=ref)
    wedge = float(flow.oblique_shock_cp(np.radians([20.0]), 10.0, GAS.gamma)[0][0])
    base_pm = float(flow.prandtl_meyer_cp(np.radians([90.0]), 10.0, GAS.gamma)[0])
    assert c["CA"] == pytest.approx(wedge - base_pm, rel=3e-3)


@pytest.mark.parametrize("a_deg", [0.0, 10.0, 20.0])
def test_occlusion_on_iad_vehicle_hides_torus_and_backshell_not_the_front(a_deg):
    from aeroshell.geometry import shapes

    m = shapes.IADVehicle().build()
    names = m.metadata["region_names"]
    reg = np.asarray(m.metadata["face_region"])
    v = flow.freestream_direction(math.radians(a_deg), 0.0)
    idx, frac = occlusion.occluded_faces(m, v)
    wind = m.face_normals @ v < 0
    hidden = {n: int((reg[idx] == i).sum()) for i, n in enumerate(names)}
    windward = {n: int((wind & (reg == i)).sum()) for i, n in enumerate(names)}
    for front in ("nose", "forebody", "iad_shell"):
        assert hidden[front] == 0 and windward[front] > 0
    # the inner half of the torus sits behind the shell; its outer half sees the flow
    assert 0.3 * windward["torus"] < hidden["torus"] < 0.8 * windward["torus"]
    # any windward backshell face is behind the 30 m IAD
    sel = reg[idx] == names.index("backshell")
    assert hidden["backshell"] == windward["backshell"] and np.all(frac[sel] == 1.0)
    co = panel.coefficients(m, math.radians(a_deg))
    cb = panel.coefficients(m, math.radians(a_deg), shadow="backface")
    assert co["CA"] < cb["CA"] - 0.05


def test_occlusion_query_agrees_with_trimesh_intersects_any():
    body = vb.shielded_boxes(max_edge=0.1)
    rng = np.random.default_rng(3)
    o = rng.uniform(-1.0, 4.0, (20000, 3))
    d = rng.normal(size=(20000, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    fast = occlusion._any_hit(body, o, d)
    ref = body.ray.intersects_any(ray_origins=o, ray_directions=d)
    assert fast.mean() > 0.05
    assert np.mean(fast == ref) > 0.9995  # float32 ties at edges only


def test_newtonian_pm_is_modified_newtonian_windward_and_expands_leeward(sphere_cone):
    a = math.radians(-19.3)
    v = flow.freestream_direction(a, 0.0)
    c = sphere_cone.face_normals @ v
    mn = panel.surface_cp(sphere_cone, a, mach=8.0, shadow="backface")
    pm = panel.surface_cp(sphere_cone, a, mach=8.0, model="newtonian-pm", shadow="backface")
    wind = c < -1e-3
    np.testing.assert_allclose(pm[wind], mn[wind], rtol=2e-3, atol=1e-6)  # table interpolation
    expected = flow.prandtl_meyer_cp(np.arcsin(np.clip(c[c > 1e-3], 0, 1)), 8.0, GAS.gamma)
    np.testing.assert_allclose(pm[c > 1e-3], expected, rtol=1e-3, atol=1e-5)
    # leeward suction adds drag on the backshell; at M = inf it is modified Newtonian again
    c8 = panel.coefficients(sphere_cone, a, mach=8.0, model="newtonian-pm")
    m8 = panel.coefficients(sphere_cone, a, mach=8.0)
    assert c8["CD"] > m8["CD"]
    ci = panel.coefficients(sphere_cone, a, mach=np.inf, model="newtonian-pm")
    mi = panel.coefficients(sphere_cone, a, mach=np.inf)
    assert ci["LD"] == pytest.approx(mi["LD"], rel=1e-4)


@pytest.mark.parametrize("mach", [6.0, 15.0])
def test_tangent_cone_on_a_sharp_cone_is_exact_conical_flow(cone, mach):
    ref = panel.Reference(math.pi, 2.0)
    c = panel.coefficients(cone, 0.0, mach=mach, model="tangent-cone", reference=ref)
    surf = float(flow.tangent_cone_cp(np.radians([20.0]), mach, GAS.gamma)[0][0])
    base = float(flow.prandtl_meyer_cp(np.radians([90.0]), mach, GAS.gamma)[0])
    assert c["CA"] == pytest.approx(surf - base, rel=3e-3)
