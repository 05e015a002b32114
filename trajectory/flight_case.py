"""Flight cases from TOML: the ``[flight]`` table of a case file -> :class:`FlightConfig`.

The format is documented in docs/trajectory.md. Built-in cases are the TOML files shipped in
``aeroshell/cases/`` (``pathfinder``, ``msl``, ``human``); they are package data of the
``aeroshell`` root package, found with :mod:`importlib.resources` (the same in a wheel, an
editable install and a source checkout); no module of the floor above is imported.
"""

from __future__ import annotations

import functools
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
from aeroshell.checks import schema, validate
from aeroshell.geometry import shapes
from aeroshell.trajectory import (
    aerodynamics,
    atmosphere,
    datum,
    decelerators,
    descent,
    flight_schema,
    heating,
    planet,
)
from aeroshell.trajectory.fly import BankProfile, EntryState, FlightConfig

#: The built-in case files: package data of the root package (``aeroshell/cases``).
CASES_DIR = Path(str(resources.files("aeroshell").joinpath("cases")))
PLANETS = {"mars": planet.MARS, "mars-pathfinder-frame": planet.MARS_PATHFINDER_FRAME,
           "mars-spherical": planet.MARS.spherical()}
SHAPES = {"SphereCone": shapes.SphereCone, "pathfinder_like": shapes.pathfinder_like,
          "Ellipsled": shapes.Ellipsled}


def names() -> list[str]:
    """Built-in cases that have a ``[flight]`` table."""
    return list(_names())


@functools.lru_cache(maxsize=1)
def _names() -> tuple[str, ...]:
    """:func:`names`, read once per process: the built-in cases are package data, and a case
    loaded by name looked them all up (every file parsed, twice for ``aeroshell size``)."""
    out = []
    for p in sorted(CASES_DIR.glob("*.toml")):
        try:
            if "flight" in tomllib.loads(p.read_text()):
                out.append(p.stem)
        except (tomllib.TOMLDecodeError, RecursionError):
            continue
    return tuple(out)


def load(name_or_path) -> FlightConfig:
    """Read a case by built-in name or path (``ValueError`` naming the valid cases)."""
    p = Path(str(name_or_path))
    if p.suffix == ".toml":
        if not p.is_file():
            raise ValueError(f"case file {str(p)!r} does not exist or is not a file")
        name, base = p.stem, p.parent
        text = p.read_text()
    else:
        valid = names()
        if str(name_or_path) not in valid:
            raise ValueError(f"unknown flight case {str(name_or_path)!r}; valid cases: "
                             f"{', '.join(valid)} (or a .toml file)")
        name, base = str(name_or_path), CASES_DIR
        text = (CASES_DIR / f"{name}.toml").read_text()
    where = f"case {str(name_or_path)!r}:"
    data = schema.read_toml(text, where[:-1])
    if "flight" not in data:
        raise ValueError(f"case {name!r} has no [flight] table")
    flight_schema.check(where, data["flight"])  # every key, type and range, before any work
    try:
        return from_dict(data["flight"], name, base)
    except ValueError as exc:  # what only the flight knows (the ground under the entry, ...)
        raise schema.prefixed(where, exc) from None


def _check_keys(where: str, d: dict, allowed: set[str]) -> None:
    bad = sorted(set(d) - allowed)
    if bad:
        raise ValueError(f"[{where}]: unknown key(s) {', '.join(bad)}; valid: "
                         f"{', '.join(sorted(allowed))}")


def _shape(spec: dict):
    spec = dict(spec)
    kind = spec.pop("type", None)
    if kind not in SHAPES:
        raise ValueError(f"[flight.aero] shape type must be one of {', '.join(SHAPES)}, "
                         f"got {kind!r}")
    try:
        return SHAPES[kind](**spec)
    except TypeError as exc:
        raise ValueError(f"[flight.aero] shape: {exc}") from None


RAREFIED_KEYS = {"wall_temperature", "freestream_temperature", "accommodation",
                 "freestream_gamma", "kn_length", "kn_continuum", "kn_free_molecular",
                 "kn_per_decade", "kn_min"}


def _rarefied(d: dict):
    """``[flight.aero.rarefied]`` -> (:class:`aeroshell.aero.database.RarefiedOptions`, the
    Knudsen grid): the panel model's database over Kn (continuum to free-molecular)."""
    from aeroshell.aero import database

    _check_keys("flight.aero.rarefied", d, RAREFIED_KEYS)
    d = dict(d)
    per = d.pop("kn_per_decade", database.KN_PER_DECADE)
    kn_min = d.pop("kn_min", None)
    try:
        opt = database.RarefiedOptions(**d)
        return opt, database.knudsen_grid(opt.kn_continuum, opt.kn_free_molecular, per,
                                          kn_min)
    except ValueError as exc:
        raise ValueError(f"[flight.aero.rarefied] {exc}") from None


LOW_MACH_KEYS = {"source", "mach_lo", "mach_hi"}


def _low_mach(d: dict):
    """``[flight.aero.low_mach]`` -> :class:`aeroshell.aero.low_mach.LowMachOptions`: the
    published 70 deg sphere-cone drag below ``mach_hi`` (aero/low_mach.py)."""
    from aeroshell.aero import low_mach

    _check_keys("flight.aero.low_mach", d, LOW_MACH_KEYS)
    try:
        return low_mach.LowMachOptions(**d)
    except ValueError as exc:
        raise ValueError(f"[flight.aero.low_mach] {exc}") from None


def _aero(d: dict, atm=None, base: Path = Path(".")):
    _check_keys("flight.aero", d, {"model", "cd", "ld", "cl", "area", "ref_length", "shape",
                                   "alpha_deg", "mach", "gamma", "max_edge", "nose_radius",
                                   "rarefied", "cp_max", "database", "low_mach"})
    model = validate.choice("[flight.aero] model", d.get("model", "constant"),
                            ("constant", "pathfinder-flight", "panel", "database"))
    if model == "database":
        return _aero_database(d, base)
    shape = _shape(d["shape"]) if "shape" in d else None
    if model == "pathfinder-flight":
        return aerodynamics.pathfinder_flight(), shape, 0.0
    area = d.get("area", shape.reference_area if shape is not None else None)
    ref_length = d.get("ref_length", shape.reference_length if shape is not None else 1.0)
    if model == "constant":
        if area is None:
            raise ValueError("[flight.aero] constant model needs area (m^2) or a shape")
        cd = validate.positive("[flight.aero] cd", d.get("cd", 1.6))
        cl = d.get("cl", cd * float(d.get("ld", 0.0)))
        return aerodynamics.constant(cd, cl, area, ref_length), shape, d.get("alpha_deg", 0.0)
    if shape is None:
        raise ValueError("[flight.aero] panel model needs a shape")
    alpha = validate.in_range("[flight.aero] alpha_deg", d.get("alpha_deg", 0.0), -90, 90)
    rarefied, kn = (_rarefied(d["rarefied"]) if "rarefied" in d else (None, None))
    cp_max = d.get("cp_max", "pitot")
    if cp_max == "real-gas" and rarefied is None:
        raise ValueError("[flight.aero] cp_max = 'real-gas' needs [flight.aero.rarefied] (the "
                         "database over Mach x Kn, whose density the real gas needs)")
    low_mach = _low_mach(d["low_mach"]) if "low_mach" in d else None
    if low_mach is not None and rarefied is None:
        raise ValueError("[flight.aero.low_mach] needs [flight.aero.rarefied] (the layer is "
                         "part of the database over Mach x Kn)")
    # the real-gas nodes' T(rho): the flight's own atmosphere
    fs = None if atm is None else (atm.density, atm.temperature)
    table = aerodynamics.panel_table(shape, mach=[float(m) for m in d.get(
        "mach", [2.0, 5.0, 10.0, 20.0, float("inf")])], alpha_deg=alpha,
        gamma=d.get("gamma", 1.29), area=area, max_edge=d.get("max_edge"),
        rarefied=rarefied, kn=kn, cp_max=cp_max, freestream=fs, low_mach=low_mach)
    return aerodynamics.from_aero_table(table, alpha), shape, alpha


def _aero_database(d: dict, base: Path):
    """``model = "database"``: an aerodynamic database file (``aeroshell aero ... -o``; with
    ``--kn`` its CD over Mach x ln Kn) read at ``alpha_deg`` (deg, default 0)."""
    allowed = {"model", "database", "alpha_deg", "shape", "nose_radius"}
    bad = sorted(set(d) - allowed)
    if bad:
        raise ValueError(f"[flight.aero] model = 'database' does not take {', '.join(bad)}; "
                         f"it takes {', '.join(sorted(allowed - {'model'}))}")
    if "database" not in d:
        raise ValueError("[flight.aero] model = 'database' needs database = FILE (written by "
                         "aeroshell aero ... -o, .csv or .parquet)")
    from aeroshell.aero.table import read_table

    p = Path(str(d["database"]))
    table = read_table(p if p.is_absolute() else base / p)
    alpha = validate.in_range("[flight.aero] alpha_deg", d.get("alpha_deg", 0.0), -90, 90)
    shape = _shape(d["shape"]) if "shape" in d else None
    try:
        return aerodynamics.from_aero_table(table, alpha), shape, alpha
    except ValueError as exc:
        raise ValueError(f"[flight.aero] database {p.name}: {exc}") from None


HEATING_MODELS = ("sutton-graves", "mesh", "database")


def heating_from_table(d: dict, shape, alpha_deg: float = 0.0,
                       base: Path = Path(".")) -> heating.HeatingGrid:
    """The ``[flight.heating]`` table -> a :class:`aeroshell.trajectory.heating.HeatingGrid`.

    ``model``:

    - ``"sutton-graves"`` (default): laminar stagnation point, ``nose_radius`` (m; default the
      shape's, else 1 m);
    - ``"mesh"``: the peak heat flux over the vehicle's surface from the aerothermal solution
      (``aeroshell.aero.heating``) on a mesh of ``shape`` (default the ``[flight.aero]`` shape) at
      ``alpha_deg`` (default the aero angle), in the ``regime`` ``laminar``, ``turbulent``
      (default) or ``auto``, with the ``edge`` state ``newtonian`` (default) or
      ``sonic-corner`` (``docs/heating.md``), meshed with ``max_edge`` (m; default D/40);
    - ``"database"``: a heating database file written by ``aeroshell heat --database``
      (``database``, relative to the case file), at ``alpha_deg``.
    """
    _check_keys("flight.heating", d, {"model", "nose_radius", "regime", "shape", "alpha_deg",
                                      "max_edge", "database", "quantity", "edge"})
    model = validate.choice("[flight.heating] model", d.get("model", "sutton-graves"),
                            HEATING_MODELS)
    allowed = {"sutton-graves": {"model", "nose_radius"},
               "mesh": {"model", "regime", "shape", "alpha_deg", "max_edge", "nose_radius",
                        "quantity", "edge"},
               "database": {"model", "database", "alpha_deg", "quantity"}}[model]
    bad = sorted(set(d) - allowed)
    if bad:
        raise ValueError(f"[flight.heating] model = {model!r} does not take "
                         f"{', '.join(bad)}; it takes {', '.join(sorted(allowed - {'model'}))}")
    if "shape" in d:
        shape = _shape(d["shape"])
    if model == "sutton-graves":
        rn = d.get("nose_radius",
                   aerodynamics.nose_radius_of(shape) if shape is not None else 1.0)
        return heating.sutton_graves(validate.positive("[flight.heating] nose_radius", rn, "m"))
    alpha = validate.in_range("[flight.heating] alpha_deg", d.get("alpha_deg", alpha_deg),
                              -90.0, 90.0, "deg")
    quantity = validate.choice("[flight.heating] quantity", d.get("quantity", "peak"),
                               ("peak", "stagnation"))
    from aeroshell.aero import heating_table

    if model == "database":
        if "database" not in d:
            raise ValueError("[flight.heating] model = 'database' needs database = FILE "
                             "(written by aeroshell heat --database)")
        p = Path(str(d["database"]))
        db = heating_table.read_database(p if p.is_absolute() else base / p)
        return heating.from_database(db, alpha, quantity)
    if shape is None:
        raise ValueError("[flight.heating] model = 'mesh' needs a shape (here or in "
                         "[flight.aero])")
    from aeroshell.aero import heating as aero_heating

    rn = d.get("nose_radius")
    opt = aero_heating.HeatingOptions(
        regime=validate.choice("[flight.heating] regime", d.get("regime", "turbulent"),
                               aero_heating.REGIMES),
        nose_radius=None if rn is None else validate.positive("[flight.heating] nose_radius",
                                                              rn, "m"),
        edge=validate.choice("[flight.heating] edge", d.get("edge", "newtonian"),
                             aero_heating.EDGE_MODELS))
    edge = validate.positive("[flight.heating] max_edge",
                             d.get("max_edge", shape.reference_length / 40.0), "m")
    try:
        hash((shape, opt))
    except TypeError:  # a shape with an unhashable field: built, not remembered
        return _mesh_heating.__wrapped__(shape, edge, alpha, opt, quantity)
    return _mesh_heating(shape, edge, alpha, opt, quantity)


@functools.lru_cache(maxsize=16)
def _mesh_heating(shape, max_edge: float, alpha: float, opt, quantity: str):
    """The ``"mesh"`` heating model's grid, built once per process for one shape, mesh size,
    angle, options and quantity: its database over the default (density, speed) grid costs
    0.25 s, and a process reads one case many times (a study's worker, every case of the
    case-file fuzz test). The grid is shared, never written (the kernels only read it)."""
    from aeroshell.aero import heating_table

    mesh = shapes.build(shape, max_edge=max_edge)
    # the database's flight grid without the database (no pandas; alpha checked there): bit
    # for bit heating.from_database(build_database(mesh, [alpha], options=opt), alpha, quantity)
    ln_rho, ln_v, ln_q = heating_table.flight_grid_of_mesh(mesh, alpha, quantity, options=opt)
    return heating.HeatingGrid(ln_rho, ln_v, ln_q,
                               f"HeatingDatabase(alpha={float(alpha):g} deg, {quantity})")


def _atmosphere(spec, base: Path, site: datum.Datum | None = None):
    """The ``atmosphere`` key. Without a site the table's heights are the sphere's altitudes
    (the old convention); with a site they are heights above the MOLA areoid, moved onto the
    sphere by ``site.areoid_offset`` (the Pathfinder profile through its own site's elevation:
    :func:`aeroshell.trajectory.atmosphere.pathfinder`)."""
    if spec == "pathfinder":
        atm = atmosphere.pathfinder()
        if site is None:
            return atm
        # column 3 -> above the areoid -> this flight's sphere, as one shift (exactly 0 for
        # the Pathfinder case itself: its own site in its own frame)
        dh = (datum.PATHFINDER_ELEVATION_MOLA - atmosphere.PATHFINDER_GROUND_COLUMN3
              + site.areoid_offset)
        return atm if dh == 0.0 else atm.shifted(dh, "pathfinder (MOLA areoid)")
    if spec == "exponential":
        atm = atmosphere.exponential()
    elif isinstance(spec, dict):
        _check_keys("flight.atmosphere", spec, {"surface_density", "scale_height",
                                                "temperature"})
        atm = atmosphere.exponential(**spec)
    else:
        p = Path(str(spec))
        if p.suffix.lower() != ".csv":
            raise ValueError(f"[flight] atmosphere must be pathfinder, exponential, a table of "
                             f"exponential parameters or a .csv file, got {spec!r}")
        atm = atmosphere.read_csv(p if p.is_absolute() else base / p)
    if site is None or site.areoid_offset == 0.0:
        return atm
    return atm.shifted(site.areoid_offset)


SITE_KEYS = {"elevation_mola", "source", "lat_deg", "ground_radius"}


def site_from_table(d: dict, pl: planet.Planet, entry_lat_deg: float) -> datum.Datum:
    """The ``[flight.site]`` table -> a :class:`aeroshell.trajectory.datum.Datum`.

    ``elevation_mola`` (m above the MOLA areoid, required), ``source`` (where that number
    comes from, required), ``lat_deg`` (the site's latitude for the areoid, default the entry
    latitude), ``ground_radius`` (m: the ground's radius when the planet's frame pins it, as
    the Pathfinder reconstruction does; then the areoid radius is ``ground_radius -
    elevation_mola``)."""
    _check_keys("flight.site", d, SITE_KEYS)
    if "elevation_mola" not in d:
        raise ValueError("[flight.site] needs elevation_mola (m above the MOLA areoid, "
                         "-9000 to 22000)")
    src = d.get("source")
    if not isinstance(src, str) or not src.strip():
        raise ValueError("[flight.site] needs source: a non-empty string saying where "
                         "elevation_mola comes from")
    lat = validate.in_range("[flight.site] lat_deg", d.get("lat_deg", entry_lat_deg), -90.0,
                            90.0, "deg")
    return datum.site_datum(pl, d["elevation_mola"], src.strip(), lat, d.get("ground_radius"))


def from_dict(f: dict, name: str = "case", base: Path = Path(".")) -> FlightConfig:
    """A :class:`FlightConfig` from the ``[flight]`` table of a case."""
    _check_keys("flight", f, {"planet", "atmosphere", "ground_altitude", "dt", "t_max", "mass",
                              "entry", "aero", "heating", "bank", "decelerator", "descent",
                              "skip_altitude", "stop_time", "description", "site",
                              "guidance"})
    pl = PLANETS.get(f.get("planet", "mars"))
    if pl is None:
        raise ValueError(f"[flight] planet must be one of {', '.join(PLANETS)}, "
                         f"got {f.get('planet')!r}")
    e = dict(f.get("entry", {}))
    _check_keys("flight.entry", e, {"altitude", "radius", "lat_deg", "lon_deg", "speed",
                                    "fpa_deg", "heading_deg", "frame"})
    if "radius" in e:
        e["altitude"] = validate.number("[flight.entry] radius", e.pop("radius"), "m") - pl.radius
    entry = EntryState(**e)
    site = None
    if "site" in f:
        if "ground_altitude" in f:
            raise ValueError("[flight] give the ground either as [flight.site] (elevation_mola, "
                             "source) or as ground_altitude (m on the sphere), not both")
        if not isinstance(f["site"], dict):
            raise ValueError("[flight] site must be a table [flight.site] with "
                             "elevation_mola (m MOLA) and source")
        site = site_from_table(dict(f["site"]), pl, entry.lat_deg)
    atm = _atmosphere(f.get("atmosphere", "pathfinder"), base, site)
    aero, shape, alpha = _aero(dict(f.get("aero", {})), atm, base)
    heat = heating_from_table(dict(f.get("heating", {})), shape, alpha, base)
    b = dict(f.get("bank", {}))
    _check_keys("flight.bank", b, {"mach", "bank_deg"})
    bank = BankProfile(**{k: tuple(v) for k, v in b.items()}) if b else BankProfile()
    dec = None
    if "decelerator" in f:
        dd = dict(f["decelerator"])
        kind = validate.choice("[flight.decelerator] type", dd.pop("type", None),
                               ("parachute", "iad", "srp"))
        cls = {"parachute": decelerators.Parachute, "iad": decelerators.IAD,
               "srp": decelerators.Retropropulsion}[kind]
        fields = set(cls.__dataclass_fields__)
        _check_keys("flight.decelerator", dd, fields)
        dec = cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in dd.items()})
    gt = None
    if "descent" in f:
        dd = dict(f["descent"])
        validate.choice("[flight.descent] type", dd.pop("type", "gravity_turn"),
                        ("gravity_turn",))
        _check_keys("flight.descent", dd, set(descent.GravityTurn.__dataclass_fields__))
        gt = descent.GravityTurn(**dd)
    mass = f.get("mass")
    if mass is None:
        raise ValueError("[flight] needs mass (kg)")
    cfg = FlightConfig(name=name, entry=entry, mass=mass, aero=aero, planet=pl,
                       atmosphere=atm, bank=bank, heating=heat,
                       decelerator=dec, descent=gt, datum=site,
                       ground_altitude=f.get("ground_altitude", 0.0), alpha_deg=alpha,
                       shape=shape, dt=f.get("dt", 0.5), t_max=f.get("t_max", 3000.0),
                       skip_altitude=f.get("skip_altitude"), stop_time=f.get("stop_time"))
    return _guided(cfg, f.get("guidance"))


#: ``[flight.guidance]`` keys of ``kind = "apollo"`` (aeroshell.trajectory.guidance.Apollo).
GUIDANCE_KEYS = {"k3", "deadband_c0_deg", "deadband_c2", "v_heading_alignment", "k_heading",
                 "bank_heading_max_deg", "drag_sensible", "period", "lift_margin_deg",
                 "target_lat_deg", "target_lon_deg"}


def _guided(cfg: FlightConfig, d: dict | None) -> FlightConfig:
    """``cfg`` with the guidance of ``[flight.guidance]``: ``kind = "none"`` (or no table)
    the open-loop bank profile; ``kind = "apollo"`` Apollo final-phase guidance whose
    reference is ``cfg``'s own nominal (:func:`aeroshell.trajectory.guidance.apollo_for`)."""
    if d is None:
        return cfg
    d = dict(d)
    kind = validate.choice("[flight.guidance] kind", d.pop("kind", "apollo"), ("apollo", "none"))
    if kind == "none":
        _check_keys("flight.guidance", d, set())
        return cfg
    _check_keys("flight.guidance", d, GUIDANCE_KEYS)
    from aeroshell.trajectory import guidance

    try:
        return guidance.apollo_for(cfg, **d)
    except ValueError as exc:
        raise ValueError(f"[flight.guidance] {exc}") from None


def pathfinder_entry_latlon() -> tuple[float, float]:
    """Latitude and longitude (deg) of the reconstruction at the entry interface (t = 38.202 s
    on the data file's time axis), by linear interpolation."""
    d = atmosphere.pathfinder_data()
    return (float(np.interp(38.202, d[:, 0], d[:, 3])),
            float(np.interp(38.202, d[:, 0], d[:, 4])))
