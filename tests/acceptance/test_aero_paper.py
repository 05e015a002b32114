"""Issue 3 acceptance: the paper's two vehicles (Steinfeldt et al. 2009, section III.A)."""

import math

import numpy as np
import pytest
from aeroshell.aero import flow, panel, table
from aeroshell.aero import testing as vb
from aeroshell.geometry import shapes

KINF = flow.cp_max(np.inf, flow.Gas().gamma)


@pytest.fixture(scope="module")
def blunt():
    # 10 m, 70 deg, Rn/Rb = 0.5, sharp shoulder (the paper's Pathfinder-like blunt body)
    sc = shapes.SphereCone(diameter=10.0, half_angle_deg=70.0, nose_radius=2.5,
                           shoulder_radius=0.0)
    return sc.build(max_edge=0.1)


def test_blunt_body_axial_force_at_zero_alpha(blunt):
    c = panel.coefficients(blunt, 0.0)
    assert c["CA"] / KINF == pytest.approx(0.8847, rel=3e-3)
    assert c["CA"] == pytest.approx(vb.sphere_cone_ca0(70.0, 0.5, KINF), rel=3e-3)


@pytest.mark.parametrize("mach", [10.0, 25.0, np.inf])
def test_blunt_body_ld_at_paper_trim_angle(blunt, mach):
    c = panel.coefficients(blunt, math.radians(-19.3), mach=mach)
    assert c["CL"] > 0
    assert c["LD"] == pytest.approx(0.300, abs=0.002)


def test_blunt_body_database_and_stability(blunt):
    t = table.build_table(blunt, np.arange(-30.0, 31.0, 1.0), [-1.0, 0.0, 1.0], [np.inf])
    f = t.select(beta_deg=0.0, mach=np.inf)
    i = f.index[f.alpha_deg == -19.0][0]
    assert 0.29 < f.LD[i] < 0.31
    # L/D is odd in alpha and vanishes at zero incidence
    np.testing.assert_allclose(f.LD.to_numpy(), -f.LD.to_numpy()[::-1], atol=1e-9)
    # statically stable about a CG on the axis, 2 m behind the nose
    sd = table.stability_derivatives(t.with_moment_point((2.0, 0.0, 0.0)))
    row = sd[(sd.alpha_deg == -19.0) & (sd.beta_deg == 0.0)].iloc[0]
    assert row.Cm_alpha < 0 and row.Cn_beta > 0


def test_ellipsled_ld_at_35_deg_reported_beside_paper():
    el = shapes.Ellipsled(length=30.0, width=10.0, height=10.0, nose_fineness=1.0)
    m = el.build()
    c = panel.coefficients(m, math.radians(35.0))
    print(f"\n10 x 30 m ellipsled (hemispherical nose), modified Newtonian, alpha 35 deg: "
          f"L/D = {c['LD']:.3f} (paper: 0.68)")
    assert c["CL"] > 0
    # Newtonian on a hemisphere-nosed 10 x 30 m cylinder gives ~0.62; the paper's 0.68 needs
    # a finer nose (calibrated in issue 4): within 15 %.
    assert c["LD"] == pytest.approx(0.68, rel=0.15)
