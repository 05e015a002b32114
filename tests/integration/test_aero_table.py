"""AeroTable: sweeps, files, moment transfer, stability derivatives, input validation."""

import math

import numpy as np
import pandas as pd
import pytest
from aeroshell.aero import flow, panel, table
from aeroshell.aero import testing as vb


@pytest.fixture(scope="module")
def sphere_cone():
    from aeroshell.geometry import shapes

    return shapes.pathfinder_like(10.0).build(max_edge=0.4)


@pytest.fixture(scope="module")
def tab(sphere_cone):
    return table.build_table(sphere_cone, np.arange(-30, 31, 5.0), [-4.0, 0.0, 4.0],
                             [6.0, 20.0, np.inf])


def test_table_columns_order_and_values_match_single_calls(tab, sphere_cone):
    assert list(tab.frame.columns) == list(table.COLUMNS)
    assert len(tab) == 13 * 3 * 3
    assert tab.meta["model"] == "modified-newtonian" and tab.meta["n_faces"] == len(
        sphere_cone.faces)
    rng = np.random.default_rng(0)
    for i in rng.choice(len(tab), 6, replace=False):
        r = tab.frame.iloc[i]
        c = panel.coefficients(sphere_cone, math.radians(r.alpha_deg), math.radians(r.beta_deg),
                               r.mach)
        for k in panel.COEFFICIENTS:
            assert r[k] == pytest.approx(c[k], rel=1e-10, abs=1e-13)


def test_modified_newtonian_table_scales_with_cp_max(tab):
    a = tab.select(beta_deg=0.0, mach=6.0)
    b = tab.select(beta_deg=0.0, mach=np.inf)
    ratio = flow.cp_max(6.0, 1.29) / flow.cp_max(np.inf, 1.29)
    np.testing.assert_allclose(a["CA"], ratio * b["CA"], rtol=1e-12)
    np.testing.assert_allclose(a["LD"], b["LD"], rtol=1e-10)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_write_read_round_trip(tab, tmp_path, suffix):
    p = tab.write(tmp_path / f"db{suffix}")
    back = table.read_table(p)
    pd.testing.assert_frame_equal(back.frame, tab.frame, check_exact=True)
    assert back.reference == tab.reference
    assert back.meta == tab.meta
    assert not [f for f in tmp_path.iterdir() if f.name.startswith(".")]  # no temp left


def test_read_rejects_foreign_files(tmp_path):
    (tmp_path / "x.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not an aeroshell table"):
        table.read_table(tmp_path / "x.csv")
    with pytest.raises(ValueError, match="does not exist"):
        table.read_table(tmp_path / "missing.parquet")
    (tmp_path / "x.txt").write_text("")
    with pytest.raises(ValueError, match=r"\.csv or \.parquet"):
        table.read_table(tmp_path / "x.txt")


def test_transfer_moments_equals_direct_computation(sphere_cone, tab):
    p = (3.0, 0.0, -0.4)
    moved = tab.with_moment_point(p)
    ref = panel.Reference(tab.reference.area, tab.reference.length, p)
    direct = table.build_table(sphere_cone, np.arange(-30, 31, 5.0), [-4.0, 0.0, 4.0],
                               [6.0, 20.0, np.inf], reference=ref)
    for k in panel.COEFFICIENTS:
        np.testing.assert_allclose(moved.frame[k], direct.frame[k], rtol=1e-9, atol=1e-12)
    assert moved.reference.moment_point == p
    c = panel.coefficients(sphere_cone, 0.2, 0.05)
    c2 = panel.transfer_moments(c, (0, 0, 0), p, tab.reference.length)
    d = panel.coefficients(sphere_cone, 0.2, 0.05, reference=ref)
    assert c2["Cm"] == pytest.approx(d["Cm"]) and c2["Cn"] == pytest.approx(d["Cn"])
    assert c2["Cl"] == pytest.approx(d["Cl"], abs=1e-12)


def test_stability_derivatives_signs_and_consistency(sphere_cone, tab):
    # moment point 1 m behind the nose, on the axis: a stable blunt body
    moved = tab.with_moment_point((1.0, 0.0, 0.0))
    sd = table.stability_derivatives(moved)
    row = sd[(sd.alpha_deg == 0) & (sd.beta_deg == 0) & (sd.mach == np.inf)].iloc[0]
    assert row.Cm_alpha < 0 and row.Cn_beta > 0
    assert row.Cn_beta == pytest.approx(-row.Cm_alpha, rel=2e-2)  # axisymmetric body
    ref = panel.Reference(78.53981633974483, 10.0, (1.0, 0.0, 0.0))
    exact = table.derivatives_at(sphere_cone, 0.0, 0.0, np.inf, reference=ref)
    assert row.Cm_alpha == pytest.approx(exact["Cm_alpha"], rel=2e-2)
    assert exact["Cn_beta"] == pytest.approx(-exact["Cm_alpha"], rel=1e-6)
    assert abs(exact["Cl_beta"]) < 1e-9
    # a moment point far behind the centre of pressure is unstable
    aft = table.derivatives_at(sphere_cone, 0.0, 0.0, np.inf,
                               reference=panel.Reference(78.54, 10.0, (40.0, 0.0, 0.0)))
    assert aft["Cm_alpha"] > 0


def test_single_beta_gives_nan_lateral_derivatives(sphere_cone):
    t = table.build_table(sphere_cone, [-5, 0, 5], [0.0], [np.inf])
    sd = table.stability_derivatives(t)
    assert sd["Cn_beta"].isna().all() and sd["Cm_alpha"].notna().all()


def test_select_errors_list_available(tab):
    with pytest.raises(ValueError, match="available: 6, 20, inf"):
        tab.select(mach=7.0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(alpha_deg=[]), "alpha_deg must contain at least one value"),
        (dict(alpha_deg=[float("nan")]), "alpha_deg must be finite"),
        (dict(alpha_deg=[200.0]), r"alpha_deg must be in \[-180, 180\]"),
        (dict(alpha_deg=[0.0], beta_deg=[95.0]), r"beta_deg must be in \[-90, 90\]"),
        (dict(alpha_deg=[0.0], mach=[float("nan")]), "mach must be >= 1"),
        (dict(alpha_deg=[0.0], mach=[0.8]), "mach must be >= 1"),
        (dict(alpha_deg=[0.0], mach=[]), "mach must contain at least one value"),
        (dict(alpha_deg=[0.0], model="panel-method"), "model must be one of"),
        (dict(alpha_deg=[0.0], shadow="none"), "shadow must be one of"),
    ],
)
def test_bad_input_raises_value_error_naming_parameter(sphere_cone, kwargs, match):
    with pytest.raises(ValueError, match=match):
        table.build_table(sphere_cone, **kwargs)


@pytest.mark.parametrize("area, length", [(0.0, 1.0), (-1.0, 1.0), (1.0, 0.0),
                                          (float("nan"), 1.0)])
def test_bad_reference(area, length):
    with pytest.raises(ValueError, match="reference (area|length) must be"):
        panel.Reference(area, length)


def test_bad_mesh_and_gas():
    with pytest.raises(ValueError, match="trimesh"):
        panel.coefficients("not a mesh", 0.0)
    with pytest.raises(ValueError, match="gas must be"):
        panel.coefficients(vb.sphere(subdivisions=1), 0.0, gas=1.3)
    with pytest.raises(ValueError, match="alpha must be in"):
        panel.coefficients(vb.sphere(subdivisions=1), 4.0)


def test_low_mach_warns(sphere_cone):
    with pytest.warns(flow.HypersonicWarning):
        table.build_table(sphere_cone, [0.0], mach=[3.0])


def test_reference_fallback_from_bounds():
    import trimesh

    m = trimesh.creation.box(extents=[30.0, 10.0, 6.0])
    ref = panel.reference_of(m)
    assert ref.area == pytest.approx(math.pi * 10 * 6 / 4)
    assert ref.length == pytest.approx(math.sqrt(60.0))
    with pytest.raises(ValueError, match="pass a Reference"):
        panel.reference_of(trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 1, 2]]))


def test_tangent_wedge_table_has_expansion_lift_loss_at_finite_mach(sphere_cone):
    t = table.build_table(sphere_cone, [-19.3], [0.0], [6.0, 30.0, np.inf], model="tangent-wedge")
    f = t.frame.set_index("mach")
    assert np.all(np.isfinite(f["CD"])) and np.all(f["CD"] > 0)
    assert f.loc[np.inf, "CL"] > 0


def test_inward_normals_are_refused():
    m = vb.sphere(subdivisions=2)
    m.invert()
    with pytest.raises(ValueError, match="normals point inward"):
        panel.coefficients(m, 0.0)


@pytest.mark.parametrize("b_deg", [5.0, 10.0, 25.0])
def test_lateral_signs_with_a_vertical_fin(b_deg):
    """A thin vertical fin aft of and above the moment point: weathercock stable (Cn_beta > 0)
    and rolling away from the sideslip (Cl_beta < 0), with the Newtonian magnitudes."""
    import trimesh

    lf, hf, xf, zf = 2.0, 1.0, 5.0, 1.5
    fin = trimesh.creation.box(extents=[lf, 1e-4, hf])
    fin.apply_translation([xf, 0.0, zf])
    ref = panel.Reference(1.0, 1.0)
    b = math.radians(b_deg)
    d = table.derivatives_at(fin, 0.0, b, np.inf, reference=ref, step=math.radians(0.05))
    k = flow.cp_max(np.inf, 1.29) * lf * hf * math.sin(2 * b)
    assert d["Cn_beta"] == pytest.approx(xf * k, rel=1e-5)
    assert d["Cl_beta"] == pytest.approx(-zf * k, rel=1e-5)
    c = panel.coefficients(fin, 0.0, b, reference=ref)
    assert c["CY"] == pytest.approx(-flow.cp_max(np.inf, 1.29) * lf * hf * math.sin(b) ** 2)
    assert c["CS"] < 0  # pushed to the left by a wind from the right
