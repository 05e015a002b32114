"""The ``[flight.heating]`` table of a case: Sutton-Graves, the aerothermal solution on a mesh
(laminar / turbulent) and a heating database file, and their errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from aeroshell.trajectory import flight_case as fc
from aeroshell.trajectory import heating

D = 10.0
SHAPE = {"type": "pathfinder_like", "diameter": D}


def _case(**heat):
    return {"mass": 36600.0,
            "entry": {"altitude": 125e3, "speed": 4000.0, "fpa_deg": -14.5},
            "aero": {"model": "constant", "cd": 1.43, "ld": 0.3, "area": math.pi * D**2 / 4,
                     "alpha_deg": -19.3},
            "heating": heat}


def _mesh(regime, **kw):
    return fc.from_dict(_case(model="mesh", regime=regime, shape=SHAPE, max_edge=D / 20,
                              **kw)).heating


@pytest.fixture(scope="module")
def laminar():
    return _mesh("laminar")


@pytest.fixture(scope="module")
def turbulent():
    return _mesh("turbulent")


RHO = np.array([1e-5, 1e-4, 1e-3])
V = np.array([4000.0, 3500.0, 2500.0])


def test_default_is_sutton_graves():
    g = fc.from_dict(_case(nose_radius=2.5)).heating
    want = heating.K_MARS * np.sqrt(RHO / 2.5) * V**3
    assert np.allclose(g.rate(RHO, V), want, rtol=1e-12)


def test_mesh_laminar_peak_is_the_stagnation_point_of_sutton_graves(laminar):
    # laminar: the peak is at the stagnation region; a 70-deg sphere-cone's nose radius is D/4
    sg = heating.sutton_graves(D / 4).rate(RHO, V)
    assert np.allclose(laminar.rate(RHO, V), sg, rtol=0.10)


def test_turbulent_exceeds_laminar_and_grows_faster_with_density(laminar, turbulent):
    ratio = turbulent.rate(RHO, V) / laminar.rate(RHO, V)
    assert np.all(ratio >= 1.0)
    assert ratio[-1] > ratio[0]  # turbulent q ~ rho^0.8, laminar ~ rho^0.5


def test_database_file_gives_the_mesh_solution(tmp_path, turbulent):
    from aeroshell.aero import heating as ah
    from aeroshell.aero import heating_table as ht
    from aeroshell.geometry import shapes

    mesh = shapes.build(shapes.pathfinder_like(D), max_edge=D / 20)
    db = ht.build_database(mesh, [-19.3], options=ah.HeatingOptions(regime="turbulent"))
    db.write(tmp_path / "turb.parquet")
    g = fc.from_dict(_case(model="database", database="turb.parquet"),
                     base=tmp_path).heating
    assert np.allclose(g.rate(RHO, V), turbulent.rate(RHO, V), rtol=1e-9)


@pytest.mark.parametrize("heat, words", [
    ({"model": "cfd"}, ["model", "sutton-graves", "mesh", "database"]),
    ({"model": "mesh"}, ["needs a shape"]),
    ({"model": "database"}, ["needs database"]),
    ({"model": "sutton-graves", "regime": "turbulent"}, ["does not take", "regime"]),
    ({"model": "mesh", "shape": SHAPE, "regime": "transitional"}, ["regime"]),
    ({"model": "sutton-graves", "nose_radius": -1.0}, ["nose_radius"]),
    ({"model": "mesh", "shape": SHAPE, "max_edge": 0.0}, ["max_edge"]),
    ({"model": "mesh", "shape": SHAPE, "edge": "prandtl"}, ["edge", "sonic-corner"]),
    ({"model": "sutton-graves", "edge": "sonic-corner"}, ["does not take", "edge"]),
])
def test_bad_heating_tables_name_the_parameter(heat, words):
    with pytest.raises(ValueError) as e:
        fc.from_dict(_case(**heat))
    for w in words:
        assert w in str(e.value)
