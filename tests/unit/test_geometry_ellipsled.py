"""Ellipsled geometry against closed forms and the paper's 942.5 m² and 2222 m³."""

from __future__ import annotations

import math

import pytest
from aeroshell.geometry import properties, shapes


def test_default_is_the_papers_10_by_30_m_vehicle():
    e = shapes.Ellipsled()
    assert (e.length, e.width, e.h) == (30.0, 10.0, 10.0)
    assert e.reference_area == pytest.approx(math.pi * 25.0)
    assert e.reference_length == pytest.approx(10.0)


def test_area_and_volume_beside_paper():
    """Paper: s_total = 942.5 m² (349.1 + 593.4) and 2222 m³ (20 t at 9.0 kg/m³).

    942.5 m² = π·10·30 is the lateral area of the hemisphere-cylinder (base excluded);
    its volume 2225.3 m³ gives 8.99 kg/m³ at 20 t, the paper's 9.0.
    """
    e = shapes.Ellipsled()
    an = e.analytic()
    assert an["lateral_area"] == pytest.approx(942.5, abs=0.05)
    assert 20000.0 / an["volume"] == pytest.approx(9.0, abs=0.05)
    m = e.build(max_edge=0.25)
    a = properties.region_areas(m)
    assert a["nose"] + a["body"] == pytest.approx(942.5, rel=2e-3)
    assert a["base"] == pytest.approx(math.pi * 25.0, rel=2e-3)
    assert m.volume == pytest.approx(an["volume"], rel=2e-3)


@pytest.mark.parametrize("fineness", [0.5, 1.0, 1.7, 3.0])
def test_nose_area_closed_form_for_oblate_sphere_and_prolate_noses(fineness):
    e = shapes.Ellipsled(nose_fineness=fineness)
    an = e.analytic()
    m = e.build(max_edge=0.2)
    a = properties.region_areas(m)
    assert a["nose"] == pytest.approx(an["areas"]["nose"], rel=3e-3)
    assert m.volume == pytest.approx(an["volume"], rel=3e-3)


def test_elliptical_cross_section_scales_area_and_volume():
    """Height h < width w: volume and section scale by h/w exactly (an affine stretch)."""
    round_ = shapes.Ellipsled(length=20.0, width=8.0).build(max_edge=0.2)
    flat = shapes.Ellipsled(length=20.0, width=8.0, height=6.0).build(max_edge=0.2)
    assert flat.volume == pytest.approx(round_.volume * 0.75, rel=1e-9)
    assert flat.metadata["reference"]["area"] == pytest.approx(math.pi * 4.0 * 3.0)
    assert flat.bounds[1][2] == pytest.approx(3.0, rel=1e-9)
    assert flat.is_watertight and flat.volume > 0


@pytest.mark.parametrize(
    "kwargs, word",
    [
        ({"length": 0.0}, "length"),
        ({"width": -10.0}, "width"),
        ({"height": float("nan")}, "height"),
        ({"nose_fineness": 0.0}, "nose_fineness"),
        ({"nose_fineness": 7.0}, "nose_fineness"),
    ],
)
def test_bad_parameters(kwargs, word):
    with pytest.raises(ValueError, match=word):
        shapes.Ellipsled(**kwargs)
