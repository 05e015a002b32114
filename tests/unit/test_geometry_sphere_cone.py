"""Sphere-cone geometry against closed-form areas and the paper's numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.geometry import properties, shapes


def forebody_area(m) -> float:
    a = properties.region_areas(m)
    return a["nose"] + a["forebody"] + a.get("shoulder", 0.0)


def test_forebody_area_matches_paper_and_closed_form():
    """10 m, 70°, Rn = 2.5 m: forebody 83.50 m² (the paper's s_wet of the blunt body)."""
    body = shapes.SphereCone(diameter=10.0, half_angle_deg=70.0, nose_radius=2.5)
    exact = body.analytic()["forebody_area"]
    assert exact == pytest.approx(83.50, abs=0.006)
    meshed = forebody_area(body.build())
    assert abs(meshed / 83.50 - 1) < 0.002
    assert abs(meshed / exact - 1) < 0.002


def test_forebody_area_converges_at_second_order():
    body = shapes.pathfinder_like(10.0)
    exact = body.analytic()["forebody_area"]
    hs = [0.4, 0.2, 0.1]
    errs = [abs(forebody_area(body.build(max_edge=h)) - exact) for h in hs]
    orders = [math.log2(errs[i] / errs[i + 1]) for i in range(len(errs) - 1)]
    assert all(e2 < e1 for e1, e2 in zip(errs, errs[1:], strict=False))
    assert np.mean(orders) == pytest.approx(2.0, abs=0.3)


@pytest.mark.parametrize("shoulder", [False, True])
def test_region_areas_match_closed_form(shoulder):
    body = shapes.pathfinder_like(10.0, shoulder=shoulder)
    exact = body.analytic()["areas"]
    meshed = properties.region_areas(body.build(max_edge=0.05))
    for region, value in exact.items():
        if value == 0.0:
            assert region not in meshed
            continue
        assert meshed[region] == pytest.approx(value, rel=2e-3), region


def test_backshell_area_and_volume_beside_paper():
    """Backshell area equals the paper's 105.8 m² (the closeout radius is chosen for it);
    the enclosed volume then cannot reach the 247.2 m³ implied by Table 2."""
    body = shapes.pathfinder_like(10.0)
    assert body.analytic()["backshell_area"] == pytest.approx(105.8, rel=1e-3)
    m = body.build(max_edge=0.05)
    a = properties.region_areas(m)
    assert a["backshell"] + a["backshell_cap"] == pytest.approx(105.8, rel=2e-3)
    # Volume by the divergence theorem vs. closed form of the solid of revolution.
    st = body.stations()
    rb = 5.0
    x_top = body.analytic()["length"]
    r_top = body.backshell_top_ratio * rb
    cap_h = st.x_t
    v_cap = math.pi * cap_h**2 * (3 * 2.5 - cap_h) / 3
    v_cone = math.pi * (st.x_c - st.x_t) / 3 * (st.r_t**2 + st.r_t * rb + rb**2)
    v_back = math.pi * (x_top - st.x_c) / 3 * (rb**2 + rb * r_top + r_top**2)
    assert m.volume == pytest.approx(v_cap + v_cone + v_back, rel=2e-3)
    # Isoperimetric bound: of all surfaces of area 105.8 m² closing the 5 m base circle, the
    # spherical cap encloses most. Even that, plus the forebody, stays below 247.2 m³.
    area_cap = 105.8
    h = math.sqrt(area_cap / math.pi - rb**2)
    v_max_back = math.pi * h * (3 * rb**2 + h**2) / 6
    assert v_cap + v_cone + v_max_back < 247.2 * 0.75


def test_body_frame_nose_at_origin_axis_along_x():
    m = shapes.pathfinder_like(10.0).build()
    lo, hi = m.bounds
    assert lo[0] == pytest.approx(0.0, abs=1e-12)  # nose at the origin, x aft
    assert hi[0] > 1.0
    assert -lo[1] == pytest.approx(hi[1], rel=1e-9)  # symmetric about the axis
    assert -lo[2] == pytest.approx(hi[2], rel=1e-9)
    assert hi[1] == pytest.approx(5.0, rel=1e-9)
    c = m.center_mass
    assert abs(c[1]) < 1e-9 and abs(c[2]) < 1e-9


def test_reference_values_are_base_area_and_diameter():
    body = shapes.pathfinder_like(4.5)
    m = body.build()
    assert m.metadata["reference"]["area"] == pytest.approx(math.pi * 4.5**2 / 4)
    assert m.metadata["reference"]["length"] == pytest.approx(4.5)
    assert properties.projected_area(m) == pytest.approx(math.pi * 4.5**2 / 4, rel=2e-3)


def test_every_face_is_tagged_and_regions_sum_to_total():
    m = shapes.pathfinder_like(10.0, shoulder=True).build()
    regions = properties.face_regions(m)
    assert set(regions) == {"nose", "forebody", "shoulder", "backshell", "backshell_cap"}
    assert sum(properties.region_areas(m).values()) == pytest.approx(m.area, rel=1e-12)


def test_pathfinder_like_parameters():
    b = shapes.pathfinder_like(2.65)
    assert b.half_angle_deg == 70.0
    assert b.nose_radius == pytest.approx(2.65 / 4)
    assert b.nose_radius / (b.diameter / 2) == pytest.approx(0.5)


@pytest.mark.parametrize(
    "kwargs, word",
    [
        ({"diameter": 0.0}, "diameter"),
        ({"diameter": -1.0}, "diameter"),
        ({"diameter": float("nan")}, "diameter"),
        ({"half_angle_deg": 0.0}, "half_angle_deg"),
        ({"half_angle_deg": 90.0}, "half_angle_deg"),
        ({"half_angle_deg": 120.0}, "half_angle_deg"),
        ({"nose_radius": 20.0}, "nose_radius"),
        ({"nose_radius": -2.0}, "nose_radius"),
        ({"shoulder_radius": -0.1}, "shoulder_radius"),
        ({"shoulder_radius": 6.0}, "shoulder_radius"),
        ({"backshell_top_ratio": 1.5}, "backshell_top_ratio"),
        ({"diameter": "ten"}, "diameter"),
    ],
)
def test_bad_parameters_name_the_parameter_and_range(kwargs, word):
    with pytest.raises(ValueError) as e:
        shapes.SphereCone(**kwargs)
    msg = str(e.value)
    assert word in msg
    assert any(s in msg for s in ("must be", "must"))


def test_nose_radius_message_states_the_limit():
    with pytest.raises(ValueError, match=r"nose_radius must be < 14\.6"):
        shapes.SphereCone(diameter=10.0, half_angle_deg=70.0, nose_radius=20.0)
