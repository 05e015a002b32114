"""The end-to-end pipeline behind ``aeroshell demo``: shapes → aerodynamics → trim → areas and
scale factors → packaging → heating → flights → sizing → browser page, each step a function
that returns plain results.

Every step writes its files through :func:`aeroshell.geometry.files.atomic_path` (directly or via
the libraries below it), so an interrupted run leaves no partial file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from aeroshell import cases
from aeroshell.geometry import exchange, shapes

#: The paper's numbers the demo reports beside its own (Steinfeldt et al. 2009).
PAPER = {
    "ld_blunt": 0.30, "alpha_blunt_deg": -19.3,
    "ld_slender": 0.68, "alpha_slender_deg": 35.0,
    "s_wet_blunt": 83.5, "s_backshell_blunt": 105.8,
    "s_wet_slender": 349.1, "s_nonwet_slender": 593.4,
    "k_structure": 2.04, "k_backshell": 2.37,
    "volume_blunt": 247.2, "volume_slender": 2222.0,
    "beta_slender_20t": 149.0,
    "q_peak_blunt_W_cm2": 129.05,
}

#: Mars Pathfinder's measured peak deceleration (m/s^2) and its time after entry (s)
#: (trajectory/data/README.md), and the MSL-class payload of Table 4 (kg).
PATHFINDER_PEAK = (155.38, 77.52)
MSL_PAYLOAD = 860.0
#: A flow condition of a paper-like trajectory at which the 10 m sphere-cone's turbulent peak is
#: Figure 3's 129.05 W/cm^2 (docs/heating.md): speed m/s, density kg/m^3.
FIGURE3_CONDITION = (5642.0, 1.17e-3)
#: The demo's short optimisation of the MSL case (population, generations, seed).
DEMO_GA = (8, 4, 1)

#: Mach numbers of the demo databases (the hypersonic limit and two flight values).
DEMO_MACH = (10.0, 20.0, math.inf)


@dataclass
class Built:
    """A case vehicle with its analysis mesh."""

    name: str
    shape: object
    mesh: object
    alpha_trim_deg: float | None


@dataclass
class DemoResult:
    meshes: dict = field(default_factory=dict)
    calibration: object = None
    tables: dict = field(default_factory=dict)
    trim: dict = field(default_factory=dict)
    areas: dict = field(default_factory=dict)
    scale_factors: object = None
    packaging: dict = field(default_factory=dict)
    page: object = None
    comparison: list = field(default_factory=list)
    heating: dict = field(default_factory=dict)
    flights: dict = field(default_factory=dict)
    sizing: dict = field(default_factory=dict)


def build_case(case_name: str, out: Path) -> dict[str, Built]:
    """Build every vehicle of a case and write it as STL under ``out/meshes``."""
    case = cases.load(case_name)
    built = {}
    for name, v in case.vehicles.items():
        mesh = shapes.build(v.shape, max_edge=v.max_edge)
        exchange.export(mesh, out / "meshes" / f"{name}.stl")
        built[name] = Built(name, v.shape, mesh, v.alpha_trim_deg)
    return built


def calibrate_ellipsled(base: shapes.Ellipsled, target_ld: float = 0.68, alpha_deg: float = 35.0,
                        max_edge: float = 0.5):
    """The ellipsled's nose fineness for ``target_ld`` at ``alpha_deg`` (Newtonian limit)."""
    from aeroshell.aero.calibrate import calibrate

    return calibrate(base, "nose_fineness", target_ld, math.radians(alpha_deg),
                     bracket=(0.5, 3.0), max_edge=max_edge)


#: Angles of attack of the demo databases (deg).
DEMO_ALPHA_DEG = tuple(np.arange(-30.0, 61.0, 1.0))


def databases(meshes: dict, out: Path, alpha_deg=DEMO_ALPHA_DEG, mach=DEMO_MACH):
    """Aerodynamic tables (α −30…60° × Mach) written as Parquet under ``out/aero``."""
    from aeroshell.aero.table import build_table

    tables = {}
    for name, mesh in meshes.items():
        t = build_table(mesh, alpha_deg, (0.0,), mach)
        t.write(out / "aero" / f"{name}.parquet")
        tables[name] = t
    return tables


def trim_lines(meshes: dict, alphas_deg: dict, out: Path) -> dict:
    """CG trim lines at each vehicle's trim angle: PNG (like the paper's Fig. 2) and CSV."""
    from aeroshell.aero.trim import trim_line
    from aeroshell.aero.trim_plot import plot_trim_line
    from aeroshell.geometry.files import atomic_path

    lines = {}
    for name, mesh in meshes.items():
        line = trim_line(mesh, math.radians(alphas_deg[name]))
        plot_trim_line(mesh, line, out / "trim" / f"{name}.png",
                       title=f"{name}: CG trim line at α = {alphas_deg[name]:g}°", dpi=100)
        with atomic_path(out / "trim" / f"{name}.csv") as tmp:
            line.as_frame().to_csv(tmp, index=False)
        lines[name] = line
    return lines


def areas_and_factors(blunt_mesh, alpha_blunt_deg, slender_mesh, alpha_slender_deg):
    """Wetted / backshell areas at trim and the slender-body scale factors (Eqs. 3, 5)."""
    from aeroshell.aero.areas import areas_at
    from aeroshell.sizing.scale_factors import from_areas

    blunt = areas_at(blunt_mesh, math.radians(alpha_blunt_deg))
    slender = areas_at(slender_mesh, math.radians(alpha_slender_deg))
    return {"blunt": blunt, "slender": slender}, from_areas(slender, blunt)


def packaging(blunt_mesh, slender_mesh, alpha_slender_deg: float, mass: float = 20_000.0):
    """Packaging densities (Table 2) and the slender body's ballistic coefficient at trim."""
    from aeroshell.sizing.packaging import ballistic_coefficient_at, enclosed_volume, table2

    volumes = {"sphere_cone": enclosed_volume(blunt_mesh),
               "ellipsled": enclosed_volume(slender_mesh)}
    beta = ballistic_coefficient_at(slender_mesh, mass, math.radians(alpha_slender_deg))
    return {"volumes": volumes, "table2": table2(volumes), "ballistic": beta}


def page(views: list[tuple[str, object, float, object]], out: Path):
    """The browser page of the vehicles ``(label, mesh, alpha_deg, trim_line)`` at their trims
    (one self-contained HTML file); ``trim_line`` may be ``None`` to compute it."""
    from aeroshell.viewer.scene import write_html
    from aeroshell.viewer.views import vehicle_view

    drawn = [vehicle_view(mesh, alpha, label=label, trim="auto" if line is None else line)
             for label, mesh, alpha, line in views]
    return write_html(drawn, out / "vehicles.html",
                      title="aeroshell demo: baseline vehicles at trim")


def heating(blunt_mesh, alpha_blunt_deg: float) -> dict:
    """The 10 m sphere-cone's surface heating at trim at :data:`FIGURE3_CONDITION` (turbulent,
    the paper's Figure 3 assumption): peak and stagnation heat flux (W/m^2), peak location."""
    from aeroshell.aero import heating as ht

    v, rho = FIGURE3_CONDITION
    r = ht.surface_heating(blunt_mesh, rho, v, math.radians(alpha_blunt_deg), 0.0,
                           ht.HeatingOptions(regime="turbulent"))
    return r.summary(blunt_mesh)


def flights(out: Path) -> dict:
    """Mars Pathfinder flown with its flight-traced drag through the reconstructed atmosphere
    (``flights/pathfinder.parquet``): the summary's peak deceleration and mortar-fire state."""
    from aeroshell.trajectory import flight_case, fly

    res = fly.fly(flight_case.load("pathfinder"))
    (out / "flights").mkdir(parents=True, exist_ok=True)
    res.write(out / "flights" / "pathfinder.parquet")
    keep = ("peak_deceleration", "peak_deceleration_time", "peak_heat_rate", "heat_load",
            "peak_dynamic_pressure", "mortar_fire")
    return {"pathfinder": {k: res.summary.get(k) for k in keep}}


def sizing(out: Path) -> dict:
    """The MSL case (Table 3) sized as it flies, with a short seeded GA over its bank profile
    (:data:`DEMO_GA`; ``aeroshell size msl`` runs the full one): payload and mass breakdown."""
    from aeroshell.sizing import flight_sizing as fs
    from aeroshell.sizing import optimise as op

    pop, gens, seed = DEMO_GA
    problem = fs.load("msl")
    result = fs.size_case(problem, op.GAOptions(population=pop, generations=gens, seed=seed,
                                                progress=False))
    (out / "sizing").mkdir(parents=True, exist_ok=True)
    result.flight.write(out / "sizing" / "msl_trajectory.parquet")
    return {"msl": {"payload": float(result.ledger.payload), "feasible": bool(result.feasible),
                    "masses": result.ledger.rows(fold_propulsion=True),
                    "ga": {"population": pop, "generations": gens, "seed": seed}}}


def comparison(res: DemoResult, blunt: str, slender: str) -> list[tuple[str, float, float]]:
    """Rows ``(quantity, paper, aeroshell)`` of the demo's headline numbers."""
    a = res.areas
    return [
        ("L/D sphere-cone at -19.3 deg", PAPER["ld_blunt"], res.trim[blunt].coefficients["LD"]),
        ("L/D ellipsled at 35 deg (calibrated nose)", PAPER["ld_slender"],
         res.trim[slender].coefficients["LD"]),
        ("trim line axis crossing sphere-cone, m", 10.35, res.trim[blunt].axis_crossing),
        ("s_wet sphere-cone at trim, m^2", PAPER["s_wet_blunt"], a["blunt"].wetted_area),
        ("backshell sphere-cone, m^2", PAPER["s_backshell_blunt"],
         a["blunt"].geometric_backshell_area),
        ("s_wet ellipsled at trim, m^2", PAPER["s_wet_slender"], a["slender"].wetted_area),
        ("s_total - s_wet ellipsled, m^2", PAPER["s_nonwet_slender"],
         a["slender"].backshell_area),
        ("k_structure", PAPER["k_structure"], res.scale_factors.k_structure),
        ("k_backshell", PAPER["k_backshell"], res.scale_factors.k_backshell),
        ("enclosed volume sphere-cone, m^3", PAPER["volume_blunt"],
         res.packaging["volumes"]["sphere_cone"]),
        ("enclosed volume ellipsled, m^3", PAPER["volume_slender"],
         res.packaging["volumes"]["ellipsled"]),
        ("ballistic coefficient ellipsled 20 t, kg/m^2", PAPER["beta_slender_20t"],
         res.packaging["ballistic"]["ballistic_coefficient"]),
    ] + _back_half_rows(res)


def _back_half_rows(res: DemoResult) -> list[tuple[str, float, float]]:
    rows = []
    if res.heating:
        rows.append(("peak heat flux sphere-cone (Fig. 3 condition), W/cm^2",
                     PAPER["q_peak_blunt_W_cm2"], res.heating["peak_heat_flux"] / 1e4))
    if res.flights:
        pf = res.flights["pathfinder"]
        rows += [("Pathfinder peak deceleration, m/s^2", PATHFINDER_PEAK[0],
                  pf["peak_deceleration"]),
                 ("Pathfinder peak deceleration time, s", PATHFINDER_PEAK[1],
                  pf["peak_deceleration_time"])]
    if res.sizing:
        rows.append(("MSL-class payload (short GA), kg", MSL_PAYLOAD,
                     res.sizing["msl"]["payload"]))
    return rows
