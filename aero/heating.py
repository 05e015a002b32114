"""Aerothermal environment on a triangle mesh: stagnation and acreage convective heating.

The friendly layer around :mod:`aeroshell.aero.heating_kernels`. The method (``docs/heating.md``)
follows section III.C.1 of the paper (CBAERO-style engineering relations):

1. **Edge conditions.** Surface pressure from the modified-Newtonian ``Cp = Cp_max (n.v)^2``
   (back faces shadowed); edge state by isentropic expansion of a perfect gas from the
   post-normal-shock stagnation state. The gas constant is Mars CO2's (:data:`GAS_CONSTANT`);
   the ratio of specific heats is the vehicle's :class:`aeroshell.aero.flow.Gas` (1.29, frozen cold
   CO2) unless ``gamma_eff`` sets an effective shock-layer value (1.1-1.2 mimic the dissociating
   equilibrium CO2 of a 4-7 km/s entry: the edge temperatures then come out at 2000-4000 K
   instead of a frozen gas's 5000-14000 K).
2. **Stagnation point.** Found on the mesh (the windward face most normal to the flow).
   Laminar convective heating by Sutton & Graves (1971) with ``k`` = :data:`K_SUTTON_GRAVES_MARS`
   and the effective nose radius (:func:`effective_nose_radius`). Radiative heating by Tauber &
   Sutton (1991) (:func:`tauber_sutton_mars`).
3. **Running length.** Geodesic distance from the stagnation point over the surface
   (Dijkstra on the face graph joined through shared vertices); checked against inviscid
   surface streamlines traced on the mesh (:func:`trace_streamlines`).
4. **Acreage.** Laminar: the Lees (1956) local-similarity distribution ``q/q_0`` integrated
   along the geodesic paths, with ``r`` the distance from the stagnation streamline.
   Turbulent: Eckert's reference-enthalpy flat plate (Reynolds analogy, ``St = 0.0296
   Re*_x^-0.2 Pr^-2/3``), never below the laminar value. ``regime="auto"`` switches a face to
   turbulent where the laminar momentum-thickness Reynolds number reaches
   ``re_theta_transition`` (default 200).
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from aeroshell.aero import flow
from aeroshell.aero import heating_kernels as hk
from aeroshell.aero.flow import Gas
from aeroshell.checks import validate

#: Sutton-Graves constant for Mars (CO2) (kg^0.5/m): Sutton & Graves, NASA TR R-376 (1971).
K_SUTTON_GRAVES_MARS = 1.9027e-4
#: Specific gas constant of the Mars atmosphere (J/kg/K): 8.314462618 / 0.04349 (mean molar
#: mass 43.49 g/mol, the value of the Pathfinder reconstruction, aero/data/README.md).
GAS_CONSTANT = 8.314462618 / 0.04349
#: Sutherland's law for CO2: mu0 (Pa s) at T0 (K), S (K); White, *Viscous Fluid Flow*,
#: Table 1-2 (within 2 % over 200-1700 K; extrapolated above).
SUTHERLAND_CO2 = (1.370e-5, 273.0, 222.0)
#: Prandtl number of CO2 (0.72-0.77 over 300-1000 K).
PRANDTL_CO2 = 0.75
#: Tauber-Sutton Mars constants: q_rad [W/cm^2] = C Rn^a rho^b f(V).
TAUBER_SUTTON_MARS = (2.35e4, 0.526, 1.19)
#: Ancestors a graph path is straightened over (:func:`aeroshell.aero.heating_kernels.straighten`).
STRAIGHTEN_HOPS = 48
#: Longest shortcut of the straightening, in face sizes (sqrt of the mean face area).
STRAIGHTEN_CHORD = 64.0
#: Largest turn of the surface normal along a shortcut (deg; chord within 2 % of the arc).
#: Chosen on the unit sphere: median |error| 0.8 %, mean -0.3 % against R theta.
STRAIGHTEN_ANGLE_DEG = 40.0
#: Regimes of the acreage heating.
REGIMES = ("laminar", "turbulent", "auto")
#: Edge-state models (``docs/heating.md``): the modified-Newtonian pressure, or Newtonian with
#: the subsonic expansion to the sonic corner (the edge velocity never below a linear ramp from
#: the stagnation point to sonic at the corner / sonic point of its path).
EDGE_MODELS = ("newtonian", "sonic-corner")
#: Density below which the continuum boundary-layer relations are out of their range (kg/m^3).
RHO_CONTINUUM = 1e-6
#: Speed below which heating is negligible and the hypersonic relations are out of range (m/s).
V_MIN_VALID = 1500.0


class HeatingWarning(UserWarning):
    """A condition outside the range of validity of a heating relation."""


def sutton_graves_mars(density: float, velocity: float, nose_radius: float) -> float:
    """Stagnation-point laminar convective heat flux at Mars (W/m^2), Sutton & Graves (1971).

    ``q = k sqrt(rho / Rn) V^3``, ``k = 1.9027e-4 kg^0.5/m`` (CO2; NASA TR R-376).

    Parameters
    ----------
    density : freestream density (kg/m^3), > 0
    velocity : freestream speed (m/s), > 0
    nose_radius : effective nose radius (m), > 0
    """
    rho = validate.positive("density", density, "kg/m^3")
    v = validate.positive("velocity", velocity, "m/s")
    rn = validate.positive("nose radius", nose_radius, "m")
    return K_SUTTON_GRAVES_MARS * math.sqrt(rho / rn) * v ** 3


@functools.lru_cache(maxsize=1)
def _tauber_sutton_table() -> tuple[np.ndarray, np.ndarray]:
    from importlib import resources

    text = (resources.files("aeroshell.aero") / "data" / "tauber_sutton_mars.csv").read_text()
    rows = [ln.split(",") for ln in text.splitlines()
            if ln and not ln.startswith("#") and not ln.startswith("velocity")]
    tab = np.array(rows, dtype=float)
    return np.ascontiguousarray(tab[:, 0]), np.ascontiguousarray(tab[:, 1])


def tauber_sutton_mars(density: float, velocity: float, nose_radius: float) -> float:
    """Stagnation-point radiative heat flux at Mars (W/m^2), Tauber & Sutton (1991).

    ``q [W/cm^2] = 2.35e4 Rn^0.526 rho^1.19 f(V)``, ``f`` from ``aero/data/tauber_sutton_mars.csv``
    (linear between its points, 0 below 6 km/s, held above 9 km/s with a warning).
    """
    rho = validate.positive("density", density, "kg/m^3")
    v = validate.positive("velocity", velocity, "m/s")
    rn = validate.positive("nose radius", nose_radius, "m")
    vs, fs = _tauber_sutton_table()
    if v > vs[-1]:
        warnings.warn(f"velocity {v:g} m/s is above the Tauber-Sutton Mars table (9000 m/s)",
                      HeatingWarning, stacklevel=2)
    c, a, b = TAUBER_SUTTON_MARS
    return 1e4 * c * rn ** a * rho ** b * hk.table_interp(vs, fs, v)


@dataclass(frozen=True)
class HeatingOptions:
    """Options of the heating model (validated on construction).

    Parameters
    ----------
    regime : "laminar", "turbulent" or "auto"
    gas : the vehicle's gas (its ``gamma`` is used unless ``gamma_eff`` is given)
    gamma_eff : effective shock-layer ratio of specific heats, in (1, 5/3], or None
    temperature : freestream temperature (K) for the speed of sound and enthalpy [180]
    wall_temperature : wall temperature (K) [300, cold wall]
    hot_wall : multiply the stagnation value by ``1 - h_w/H_0`` (Tauber's form) [False]
    prandtl : Prandtl number [0.75]
    re_theta_transition : momentum-thickness Reynolds number of transition (auto) [200]
    nose_radius : effective nose radius (m); None: from the mesh (:func:`effective_nose_radius`)
    edge : edge-state model, "newtonian" or "sonic-corner" (:data:`EDGE_MODELS`)
    """

    regime: str = "turbulent"
    gas: Gas = field(default_factory=Gas)
    gamma_eff: float | None = None
    temperature: float = 180.0
    wall_temperature: float = 300.0
    hot_wall: bool = False
    prandtl: float = PRANDTL_CO2
    re_theta_transition: float = 200.0
    nose_radius: float | None = None
    edge: str = "newtonian"

    def __post_init__(self) -> None:
        validate.choice("regime", self.regime, REGIMES)
        validate.choice("edge", self.edge, EDGE_MODELS)
        if not isinstance(self.gas, Gas):
            raise ValueError("gas must be an aeroshell.aero.flow.Gas, "
                             f"got {type(self.gas).__name__}")
        if self.gamma_eff is not None:
            validate.in_range("gamma_eff", self.gamma_eff, 1.0, 5.0 / 3.0, low_open=True)
        validate.in_range("temperature", self.temperature, 50.0, 1000.0, "K")
        validate.in_range("wall_temperature", self.wall_temperature, 100.0, 4000.0, "K")
        validate.in_range("prandtl", self.prandtl, 0.3, 2.0)
        validate.positive("re_theta_transition", self.re_theta_transition)
        if self.nose_radius is not None:
            validate.positive("nose_radius", self.nose_radius, "m")

    @property
    def gamma(self) -> float:
        """Ratio of specific heats of the edge-state expansion."""
        return float(self.gas.gamma if self.gamma_eff is None else self.gamma_eff)

    def as_dict(self) -> dict:
        return {"regime": self.regime, "gas": {"name": self.gas.name, "gamma": self.gas.gamma},
                "gamma_eff": self.gamma_eff, "temperature": self.temperature,
                "wall_temperature": self.wall_temperature, "hot_wall": self.hot_wall,
                "prandtl": self.prandtl, "re_theta_transition": self.re_theta_transition,
                "nose_radius": self.nose_radius, "edge": self.edge}


# --------------------------------------------------------------------------------------------
# geometry of the flow direction: stagnation point, running length, streamlines
# --------------------------------------------------------------------------------------------


@dataclass
class FlowGeometry:
    """What depends on the mesh and the flow direction only (cached per direction).

    Attributes
    ----------
    direction : (3,) unit freestream direction (body axes)
    stagnation_face : index of the stagnation face
    stagnation_point : (3,) its centroid (m)
    w : (F,) Newtonian impact weight ``(n.v)^2`` on windward faces, 0 elsewhere
    x : (F,) geodesic running length from the stagnation point (m; inf if unreachable)
    r : (F,) distance from the stagnation streamline (m)
    order, pred : path tree (see :mod:`aeroshell.aero.heating_kernels`)
    """

    direction: np.ndarray
    stagnation_face: int
    stagnation_point: np.ndarray
    w: np.ndarray
    x: np.ndarray
    r: np.ndarray
    order: np.ndarray
    pred: np.ndarray


def _face_graph(mesh):
    """Sparse graph of faces joined through shared vertices (weights: centroid distance, m),
    cached on the mesh."""
    g = mesh._cache["aeroshell:face_graph"]
    if g is not None:
        return g
    from scipy import sparse

    faces = np.asarray(mesh.faces)
    nf, nv = len(faces), len(mesh.vertices)
    inc = sparse.csr_matrix((np.ones(faces.size), (np.repeat(np.arange(nf), 3), faces.ravel())),
                            shape=(nf, nv))
    pairs = sparse.triu(inc @ inc.T, k=1).tocoo()  # faces sharing at least one vertex
    c = np.asarray(mesh.triangles_center)
    d = np.linalg.norm(c[pairs.row] - c[pairs.col], axis=1)
    g = sparse.coo_matrix((np.concatenate([d, d]),
                           (np.concatenate([pairs.row, pairs.col]),
                            np.concatenate([pairs.col, pairs.row]))), shape=(nf, nf)).tocsr()
    g.sum_duplicates()
    mesh._cache["aeroshell:face_graph"] = g
    return g



def _mesh_cache(mesh, name: str) -> dict:
    """A dict kept in the mesh's own cache under ``name`` (cleared when the mesh changes)."""
    cache = mesh._cache[name]
    if cache is None:
        cache = {}
        mesh._cache[name] = cache
    return cache


def flow_geometry(mesh, alpha: float, beta: float = 0.0) -> FlowGeometry:
    """Stagnation point, impact weights, running lengths and the path tree at ``(alpha,
    beta)`` (rad). ``ValueError`` if no face faces the flow."""
    from aeroshell.aero import occlusion
    from scipy.sparse import csgraph

    validate.in_range("alpha", alpha, -math.pi, math.pi, "rad")
    validate.in_range("beta", beta, -0.5 * math.pi, 0.5 * math.pi, "rad")
    prep = occlusion._prepared(mesh)
    v = flow.freestream_direction(alpha, beta)
    key = ("aeroshell:flow_geometry", tuple(np.round(v, 12)))
    cache = _mesh_cache(mesh, "aeroshell:flow_geometry")
    if key in cache:
        return cache[key]
    c = prep.normals @ v
    wind = c < 0.0
    if not wind.any():
        raise ValueError("the mesh has no windward face for this flow direction (every "
                         "normal has n.v >= 0): check the normals point out of the body")
    w = np.where(wind, c * c, 0.0)
    # the face most normal to the flow; among near-ties (a 70 deg cone at 19 deg has a whole
    # generator within 1 deg of normal) the one farthest upstream
    ties = np.flatnonzero(c <= c.min() + 1e-4)
    s = int(ties[np.argmin(prep.centroids[ties] @ v)])
    ps = _stagnation_point(mesh, prep, v, s)
    graph = _face_graph(mesh)
    # multi-source Dijkstra from the stagnation point: a virtual node joined to the faces
    # around it by their distance from it
    d0 = np.linalg.norm(prep.centroids - ps, axis=1)
    h = float(np.sqrt(np.mean(prep.areas)))
    seeds = np.flatnonzero(d0 <= max(3.0 * h, float(np.partition(d0, 6)[6])))
    from scipy import sparse

    nf = len(c)
    aug = sparse.bmat([[graph, sparse.coo_matrix((d0[seeds], (seeds, np.zeros_like(seeds))),
                                                 shape=(nf, 1))],
                       [None, sparse.csr_matrix((1, 1))]], format="csr")
    dist, pred = csgraph.dijkstra(aug, directed=False, indices=nf, return_predecessors=True)
    dist, pred = dist[:nf], pred[:nf]
    pred = np.where((pred < 0) | (pred >= nf), -1, pred).astype(np.int64)
    order = np.argsort(dist, kind="stable").astype(np.int64)
    dist = np.where(np.isfinite(dist), dist, 0.0)
    hk.straighten(order, pred, prep.centroids, prep.normals, dist, STRAIGHTEN_HOPS,
                  STRAIGHTEN_CHORD * h, math.cos(math.radians(STRAIGHTEN_ANGLE_DEG)))
    d = prep.centroids - ps
    r = np.linalg.norm(d - np.outer(d @ v, v), axis=1)
    x = np.where(np.isfinite(dist), dist, 0.0)
    w = np.where(np.isfinite(dist), w, 0.0)
    geo = FlowGeometry(v, s, ps.copy(), np.ascontiguousarray(w), np.ascontiguousarray(x),
                       np.ascontiguousarray(r), order, pred)
    if len(cache) > 64:
        cache.clear()
    cache[key] = geo
    return geo


def _stagnation_point(mesh, prep, v: np.ndarray, s: int) -> np.ndarray:
    """The point where the surface normal is ``-v``: the faces within three face sizes of the
    most normal one, weighted by how nearly normal they are, averaged and put back on the
    surface (m)."""
    c = prep.normals @ v
    h = float(np.sqrt(np.mean(prep.areas)))
    close = np.linalg.norm(prep.centroids - prep.centroids[s], axis=1) <= 3.0 * h
    near = np.flatnonzero(close & (c <= c[s] + 0.5 * (1.0 - math.cos(math.radians(4.0)))))
    wgt = np.exp(-(c[near] - c[s]) / (1.0 - math.cos(math.radians(2.0))))
    p = (prep.centroids[near] * (wgt * prep.areas[near])[:, None]).sum(axis=0)
    p /= float((wgt * prep.areas[near]).sum())
    closest, _, _ = mesh.nearest.on_surface(p[None, :])
    return np.asarray(closest[0], dtype=float)


def sonic_pressure_ratio(gamma: float) -> float:
    """``p*/p_0 = (2/(gamma+1))^(gamma/(gamma-1))``: the sonic pressure of an isentropic
    expansion from stagnation (0.528 for air's 1.4, 0.548 for 1.29)."""
    return (2.0 / (gamma + 1.0)) ** (gamma / (gamma - 1.0))


def sonic_distance(mesh, geo: FlowGeometry, gamma: float) -> np.ndarray:
    """Distance (m, over the face graph) of every face from the sonic line of the subsonic
    forebody, for the sonic-corner edge model.

    The subsonic region is the windward faces whose Newtonian pressure (hypersonic limit,
    ``p/p_0 = (n.v)^2``) is above sonic, ``w >= p*/p_0`` (:func:`sonic_pressure_ratio`). Its
    boundary faces (a neighbour shadowed or Newtonian-supersonic) are the sonic line: the
    corner where the surface turns out of the flow while the Newtonian pressure is still above
    sonic (a sphere-cone's shoulder, where the real subsonic flow must reach sonic: Anderson,
    *Hypersonic and High-Temperature Gas Dynamics*, the blunt-body problem), or on a smooth
    body where the Newtonian pressure falls to sonic. Cached per flow direction and gamma.
    """
    from scipy.sparse import csgraph

    key = ("aeroshell:sonic_distance", tuple(np.round(geo.direction, 12)), round(gamma, 9))
    cache = _mesh_cache(mesh, "aeroshell:sonic_distance")
    if key in cache:
        return cache[key]
    graph = _face_graph(mesh)
    sub = geo.w >= sonic_pressure_ratio(gamma)
    # boundary: subsonic faces with a neighbour outside the subsonic region
    out_nb = (graph > 0).astype(np.int64) @ (~sub).astype(np.int64)
    boundary = np.flatnonzero(sub & (np.asarray(out_nb).ravel() > 0))
    if boundary.size == 0:
        d = np.full(len(sub), -1.0)
    else:
        d = np.asarray(csgraph.dijkstra(graph, directed=False, indices=boundary,
                                        min_only=True), dtype=float)
        d = np.where(sub & np.isfinite(d), d, -1.0)
    if len(cache) > 64:
        cache.clear()
    cache[key] = np.ascontiguousarray(d)
    return cache[key]


def edge_distance(mesh, geo: FlowGeometry, options: HeatingOptions) -> np.ndarray:
    """The kernel's ``d_sonic`` for ``options.edge``: :func:`sonic_distance` for
    "sonic-corner", -1 everywhere (the Newtonian edge state) for "newtonian"."""
    if options.edge == "sonic-corner":
        return sonic_distance(mesh, geo, options.gamma)
    return np.full(len(geo.w), -1.0)


_T_STAGNATION = math.sin(math.radians(3.0))


def trace_streamlines(mesh, alpha: float, beta: float, start_faces, step: float | None = None,
                      max_steps: int = 4000) -> np.ndarray:
    """Length (m) of the inviscid surface streamline from the stagnation point to each of
    ``start_faces``, traced upstream on the mesh.

    Newtonian surface streamlines: the surface velocity is along the tangential part of the
    freestream, ``t = v - (v.n) n`` (for modified-Newtonian pressure on a sphere this is
    ``-grad p``). From each face centroid a point steps upstream along ``-t`` by ``step``
    (default a quarter of the mean edge), re-projected onto the mesh each step, until it is
    within ``step`` of the stagnation point or reaches the stagnation region (flow within
    3 deg of normal incidence, ``|t| < sin 3 deg``), from where the chord to the stagnation
    point is added.
    """
    geo = flow_geometry(mesh, alpha, beta)
    faces = np.atleast_1d(np.asarray(start_faces, dtype=np.int64))
    h = float(step) if step is not None else 0.25 * float(mesh.edges_unique_length.mean())
    v = geo.direction
    nrm = np.asarray(mesh.face_normals)
    pts = np.asarray(mesh.triangles_center)[faces].copy()
    tri = faces.copy()
    length = np.zeros(len(faces))
    active = np.ones(len(faces), dtype=bool)
    ps = geo.stagnation_point
    for _ in range(max_steps):
        if not active.any():
            break
        idx = np.flatnonzero(active)
        n = nrm[tri[idx]]
        t = v[None, :] - (n @ v)[:, None] * n
        tn = np.linalg.norm(t, axis=1)
        near = (np.linalg.norm(pts[idx] - ps, axis=1) <= h) | (tn < _T_STAGNATION)
        length[idx[near]] += np.linalg.norm(pts[idx[near]] - ps, axis=1)
        active[idx[near]] = False
        go = idx[~near]
        if go.size == 0:
            break
        new = pts[go] - h * t[~near] / tn[~near, None]
        closest, _, tid = mesh.nearest.on_surface(new)
        length[go] += np.linalg.norm(closest - pts[go], axis=1)
        pts[go] = closest
        tri[go] = tid
    return length


# --------------------------------------------------------------------------------------------
# effective nose radius
# --------------------------------------------------------------------------------------------


def effective_nose_radius(mesh, geo: FlowGeometry | None = None) -> float:
    """Effective nose radius (m) for the stagnation-point relations.

    From the mesh's shape metadata: a sphere-cone's cap radius, an ellipsled's nose radius of
    curvature ``(width/2)^2 / nose_length`` (``width/2`` for a hemispherical nose). For other
    meshes, the radius of the sphere fitted (least squares) to the face centroids whose normals
    lie within 20 deg of the stagnation normal.

    Why the cap radius for a 70 deg sphere-cone: Zoby & Sullivan (NASA TM X-1067, 1965) and
    Ellison (NASA TN D-5121, 1969) give ``R_eff`` for spherical segments (``Rn > Rb``), not for
    sphere-cones (``Rn < Rb``); for Mars Pathfinder (Rn = Rb/2) Sutton-Graves with the cap
    radius at the peak-heating point of the flown trajectory gives 112 W/cm^2 against the
    115 W/cm^2 of Mitcheltree & Gnoffo's Navier-Stokes solution (J. Spacecraft Rockets 32(5),
    1995), i.e. ``R_eff/Rn = 0.95``: see ``tests/acceptance/test_heating_flight.py``.
    """
    shape = getattr(mesh, "metadata", {}).get("shape")
    shape = shape if isinstance(shape, dict) else {}
    kind = shape.get("type")
    if kind == "SphereCone" and shape.get("nose_radius"):
        return float(shape["nose_radius"])
    if kind == "Ellipsled" and shape.get("width"):
        b = 0.5 * float(shape["width"])
        hgt = shape.get("height")
        b = b if hgt is None else math.sqrt(b * 0.5 * float(hgt))
        ln = float(shape.get("nose_fineness") or 1.0) * b
        return b * b / ln
    if geo is None:
        raise ValueError("effective_nose_radius of a mesh without shape metadata needs geo")
    return _fitted_radius(mesh, geo)


def _fitted_radius(mesh, geo: FlowGeometry) -> float:
    n = np.asarray(mesh.face_normals)
    c = np.asarray(mesh.triangles_center)
    n0 = n[geo.stagnation_face]
    sel = n @ n0 > math.cos(math.radians(20.0))
    if sel.sum() < 6:
        raise ValueError("too few faces around the stagnation point to fit a nose radius: "
                         "pass nose_radius (m)")
    p = c[sel]
    a = np.column_stack([2 * p, np.ones(len(p))])
    sol, *_ = np.linalg.lstsq(a, (p * p).sum(axis=1), rcond=None)
    return float(math.sqrt(max(sol[3] + sol[:3] @ sol[:3], 1e-300)))


# --------------------------------------------------------------------------------------------
# one condition
# --------------------------------------------------------------------------------------------


@dataclass
class HeatingResult:
    """Heat flux on every face at one condition (W/m^2), and where it peaks."""

    q: np.ndarray
    q_laminar: np.ndarray
    q_turbulent: np.ndarray
    re_theta: np.ndarray
    turbulent: np.ndarray
    running_length: np.ndarray
    stagnation_heat_flux: float
    radiative_heat_flux: float
    peak_heat_flux: float
    peak_face: int
    peak_point: np.ndarray
    stagnation_point: np.ndarray
    nose_radius: float
    mach: float
    condition: dict
    notes: list = field(default_factory=list)

    def summary(self, mesh=None) -> dict:
        """A JSON-ready dict (W/m^2, m)."""
        out = {
            "stagnation_heat_flux": self.stagnation_heat_flux,
            "radiative_heat_flux": self.radiative_heat_flux,
            "peak_heat_flux": self.peak_heat_flux,
            "peak_point": [float(v) for v in self.peak_point],
            "peak_face": int(self.peak_face),
            "peak_running_length": float(self.running_length[self.peak_face]),
            "peak_turbulent": bool(self.turbulent[self.peak_face]),
            "stagnation_point": [float(v) for v in self.stagnation_point],
            "nose_radius": self.nose_radius, "mach": self.mach,
            "turbulent_area_fraction": None, "condition": self.condition,
            "notes": list(self.notes),
        }
        if mesh is not None:
            area = np.asarray(mesh.area_faces)
            wet = self.q > 0
            out["turbulent_area_fraction"] = float(area[self.turbulent & wet].sum()
                                                   / max(area[wet].sum(), 1e-300))
            md = getattr(mesh, "metadata", {})
            if "face_region" in md and "region_names" in md:
                out["peak_region"] = md["region_names"][int(md["face_region"][self.peak_face])]
        return out


def check_condition(density, velocity, options: HeatingOptions) -> tuple[float, float, list]:
    """Validate a flight condition; returns ``(rho, V, notes)`` with validity notes."""
    rho = validate.positive("density", density, "kg/m^3")
    v = validate.positive("velocity", velocity, "m/s")
    validate.in_range("density", rho, 0.0, 100.0, "kg/m^3", low_open=True)
    validate.in_range("velocity", v, 0.0, 20000.0, "m/s", low_open=True)
    notes = []
    mach = v / math.sqrt(options.gas.gamma * GAS_CONSTANT * options.temperature)
    if rho < RHO_CONTINUUM:
        notes.append(f"density {rho:g} kg/m^3 is below {RHO_CONTINUUM:g}: the flow is "
                     "rarefied and the continuum boundary-layer relations overpredict heating")
    if v < V_MIN_VALID or mach < flow.MACH_WARN:
        notes.append(f"velocity {v:g} m/s (Mach {mach:.2g}) is below the hypersonic range of "
                     f"the Newtonian edge state (Mach {flow.MACH_WARN:g}, {V_MIN_VALID:g} m/s)")
    return rho, v, notes


def surface_heating(mesh, density: float, velocity: float, alpha: float, beta: float = 0.0,
                    options: HeatingOptions | None = None, warn: bool = True) -> HeatingResult:
    """Heat flux on every face of ``mesh`` at one condition.

    Parameters
    ----------
    mesh : trimesh.Trimesh in body axes (m), normals outward
    density : freestream density (kg/m^3), > 0
    velocity : freestream speed (m/s), > 0
    alpha, beta : angle of attack and sideslip (rad)
    options : :class:`HeatingOptions` (default: turbulent, the paper's assumption)
    warn : emit :class:`HeatingWarning` for a condition outside the models' range

    Returns
    -------
    HeatingResult
    """
    opt = HeatingOptions() if options is None else options
    if not isinstance(opt, HeatingOptions):
        raise ValueError("options must be an aeroshell.aero.heating.HeatingOptions")
    rho, v, notes = check_condition(density, velocity, opt)
    geo = flow_geometry(mesh, alpha, beta)
    rn = opt.nose_radius if opt.nose_radius is not None else effective_nose_radius(mesh, geo)
    mach = v / math.sqrt(opt.gas.gamma * GAS_CONSTANT * opt.temperature)
    cpm = flow.cp_max(max(mach, 1.0), opt.gamma)
    nf = len(geo.w)
    q, ql, qt, rt = (np.empty(nf) for _ in range(4))
    mu0, t0, s_mu = SUTHERLAND_CO2
    q0 = hk.face_heating(geo.w, geo.x, geo.r, geo.order, geo.pred, rho, v, opt.temperature,
                         GAS_CONSTANT, opt.gamma, cpm, opt.wall_temperature, opt.prandtl, rn,
                         K_SUTTON_GRAVES_MARS, mu0, t0, s_mu, REGIMES.index(opt.regime),
                         opt.re_theta_transition, opt.hot_wall,
                         edge_distance(mesh, geo, opt), q, ql, qt, rt)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HeatingWarning)
        qrad = tauber_sutton_mars(rho, v, rn)
    if v > 9000.0:
        notes.append("velocity above the Tauber-Sutton Mars table (9 km/s): radiative value held")
    if warn:
        for n in notes:
            warnings.warn(n, HeatingWarning, stacklevel=2)
    k = int(np.argmax(q))
    turb = (qt >= ql) & (q > 0) & (opt.regime != "laminar")
    if opt.regime == "auto":
        turb &= rt >= opt.re_theta_transition
    cond = {"density": rho, "velocity": v, "alpha_deg": math.degrees(alpha),
            "beta_deg": math.degrees(beta), **opt.as_dict()}
    return HeatingResult(q, ql, qt, rt, turb, geo.x, float(q0), float(qrad), float(q[k]), k,
                         np.asarray(mesh.triangles_center)[k].copy(), geo.stagnation_point,
                         float(rn), float(mach), cond, notes)
