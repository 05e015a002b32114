"""The paper's subsystem mass models (Steinfeldt et al. 2009, section III.C), one function each.

Every function is named after the paper's equation and returns kilograms. SI inside, except
where the paper's regression is written in other units (Eq. 1 takes the heat load in J/cm²;
the argument name says so). Where the paper is silent (the tension-cone IAD's four elements,
the parachute), the constants are aeroshell's choices, each stated beside its value with the
reason; change them by passing the keyword arguments.

Equations
---------
Eq. 1   ``m_TPS = 0.00091 Q^0.51575 m0``           Q in J/cm² (Laub & Venkatapathy)
Eq. 2   ``m_structure = 0.0232 q_max^0.1708 m0``   q_max in Pa (blunt bodies)
Eq. 3   Eq. 2 times ``k_structure``                (slender bodies)
Eq. 4   ``m_backshell = 0.14 m0``                  (Pathfinder and MER average)
Eq. 5   Eq. 4 times ``k_backshell``                (slender bodies)
Eq. 6   ``m_IAD = m_ts + m_cr + m_gas + m_inflation``  (elements: aeroshell's element models)
        or ``m_IAD = f m0`` (paper-implied: ``f = penalty / (ratio - 1)``, IV.B's own numbers)
Eq. 8   ``m_engine = 0.00144 T + 49.6``            T in N (per engine)
Eq. 9   ``m_tank = p V / (g0 phi)``                 +50 % margin (paper)
Eq. 10  ``m_RCS = 0.005 m0``                       engines and tanks
Eq. 11  ``m_prop,RCS = (1 - exp(-dV/(g0 Isp))) m0``  published as 0.0101 m0
"""

from __future__ import annotations

import math

from aeroshell.checks import validate

#: Earth's standard gravity used by the paper (its nomenclature: 9.806 m/s²).
G0 = 9.806
#: Paper III.C.4: LOx and CH4 densities (kg/m³), mixture ratio (O/F by mass), Isp (s).
LOX_DENSITY = 1142.0
CH4_DENSITY = 422.6
MIXTURE_RATIO = 3.5
ISP_DESCENT = 350.0
#: Paper III.C.4: tank operating pressure (Pa), tank-mass factor for titanium (m), margin.
TANK_PRESSURE = 1.4e6
TANK_PHI = 5000.0
TANK_MARGIN = 0.5
#: Paper III.C.6: dry-mass margin and propellant margin.
DRY_MARGIN = 0.15
PROPELLANT_MARGIN = 0.10
#: Paper III.C.5: RCS delta-V (m/s) and specific impulse (s).
RCS_DELTA_V = 30.0
RCS_ISP = 200.0
#: Paper Eq. 11's published fraction (see :func:`rcs_propellant_eq11` for the discrepancy).
RCS_PROPELLANT_FRACTION = 0.0101

# --- tension-cone IAD (the paper names the four elements but gives no constants) -------------
#: Vectran HT fibre: tensile strength 3.2 GPa, density 1410 kg/m³ (Kuraray, Vectran technical
#: data). Specific strength sigma/rho in N·m/kg.
VECTRAN_STRENGTH = 3.2e9
VECTRAN_DENSITY = 1410.0
#: Fraction of the fibre's strength a woven, coated, seamed fabric keeps (aeroshell's choice:
#: weave crimp, coating mass and seams roughly halve the fibre's specific strength).
FABRIC_EFFICIENCY = 0.5
#: Ultimate factor of safety on softgoods (aeroshell's choice: 3, between the 2 of the
#: IRVE-class flight tests and the 4 of crewed parachute practice).
SOFTGOODS_SAFETY_FACTOR = 3.0
#: Minimum gauge of a coated Vectran fabric, kg/m² (aeroshell's choice, ~ a light coated
#: broadcloth: the shell cannot be thinner however small the load).
FABRIC_MIN_AREAL_DENSITY = 0.10
#: Factor on the compression-ring inflation pressure above the wrinkling pressure.
RING_PRESSURE_FACTOR = 1.5
#: Nitrogen molar mass (kg/mol; 2 x 14.0067 g/mol, IUPAC standard atomic weight), the molar
#: gas constant (J/mol/K; CODATA 2018, exact) and the fill-gas temperature (K, a gas
#: generator's output cooled to about room temperature: aeroshell's choice). The paper says
#: only that the ring is "inflated with nitrogen" (III.C.3).
N2_MOLAR_MASS = 0.0280134
GAS_CONSTANT = 8.314462618
FILL_GAS_TEMPERATURE = 300.0
#: Inflation system (tanks, valves, plumbing) per kg of gas. aeroshell's choice: 1.5, the
#: order of a composite-overwrapped N2 bottle at ~30 MPa (tank mass about equal to the gas
#: mass) plus 50 % for valves, regulators and lines.
INFLATION_SYSTEM_FRACTION = 1.5
#: Newtonian stagnation pressure coefficient used for the IAD's reference pressure
#: p_ref = q Cp_max (plain Newtonian, the shape's own law; conservative against the 1.84 of
#: modified Newtonian at Mach 5: aeroshell's choice). The paper: the tension shell's shape
#: comes "from a prescribed pressure distribution" (III.C.3), whose level it does not give.
IAD_CP_MAX = 2.0

# --- the IAD "calibrated to the paper's text" (paper-implied) -----------------------------
#: Paper IV.B: "Using supersonic retropropulsion for the blunt body has a payload mass fraction
#: penalty of ~0.25 ... attributed to the propellant ... (~8 times the mass of the
#: corresponding IAD)". Both numbers are the paper's; the reading is aeroshell's.
PAPER_SRP_PAYLOAD_PENALTY = 0.25
PAPER_SRP_PROPELLANT_PER_IAD = 8.0
#: Names of the two IAD mass models (the ``iad_mass_model`` setting).
IAD_MASS_MODELS = ("elements", "paper-implied")


def paper_implied_iad_fraction(penalty: float = PAPER_SRP_PAYLOAD_PENALTY,
                               ratio: float = PAPER_SRP_PROPELLANT_PER_IAD) -> float:
    """The IAD's mass per entry mass implied by the paper's IV.B (calibrated to its text).

    Replacing the IAD by retropropulsion adds its propellant ``m_p = ratio m_IAD`` and removes
    the IAD, so the payload falls by ``m_p - m_IAD = (ratio - 1) m_IAD = penalty m0``:
    ``m_IAD / m0 = penalty / (ratio - 1)`` = 0.25/7 = 0.0357 with the paper's numbers. The
    second-order terms (the extra propellant's Eq. 9 tanks, 0.052 kg per kg, and the 15 %
    dry margin on the IAD and the tanks) give ``penalty / (ratio (1 + 1.15 x 0.0517) - 1.15)``
    = 0.0341 (docs/sizing.md); the first-order reading is kept (the paper's "~" numbers do not
    resolve 5 %).
    """
    p = validate.in_range("penalty", penalty, 0.0, 1.0, low_open=True)
    r = validate.positive("ratio", ratio)
    if r <= 1.0:
        raise ValueError(f"ratio must be > 1 (propellant per IAD mass), got {r:g}")
    return p / (r - 1.0)


#: The paper-implied IAD fraction of the entry mass (0.0357).
PAPER_IMPLIED_IAD_FRACTION = paper_implied_iad_fraction()


def iad_paper_implied(m0: float, fraction: float = PAPER_IMPLIED_IAD_FRACTION) -> dict:
    """Tension-cone IAD mass "calibrated to the paper's text": ``fraction x m0`` (kg).

    See :func:`paper_implied_iad_fraction` for the derivation of the default 0.0357. The
    paper's statement does not depend on the IAD's diameter or deployment q, so neither does
    this reading. Returns ``{"paper_implied", "total"}`` (kg).
    """
    m = validate.positive("m0", m0, "kg")
    f = validate.in_range("iad_mass_fraction", fraction, 0.0, 1.0)
    return {"paper_implied": f * m, "total": f * m}


# --- disk-gap-band parachute (MSL case) ----------------------------------------------------
#: System areal density of a DGB parachute assembly (canopy, lines, riser, bag, mortar) per m²
#: of nominal area, kg/m². aeroshell's choice (0.20): the paper gives no model; this puts a
#: 19.7 m DGB at about 61 kg, the size of the Viking/MSL-class parachute systems.
DGB_AREAL_DENSITY = 0.20


def heatshield_tps_eq1(heat_load_J_per_cm2: float, m0: float) -> float:
    """TPS part of the forebody heatshield, Eq. 1: ``0.00091 Q^0.51575 m0`` (kg).

    Parameters
    ----------
    heat_load_J_per_cm2
        Integrated heat load Q, J/cm² (1 J/cm² = 1e4 J/m²).
    m0
        Entry mass, kg.
    """
    q = validate.non_negative("heat_load_J_per_cm2", heat_load_J_per_cm2, "J/cm^2")
    m = validate.positive("m0", m0, "kg")
    return 0.00091 * q**0.51575 * m


def forebody_structure_eq2(q_max: float, m0: float) -> float:
    """Heatshield substructure of a blunt body, Eq. 2: ``0.0232 q_max^0.1708 m0`` (kg).

    ``q_max`` is the peak dynamic pressure of the entry, Pa.
    """
    q = validate.non_negative("q_max", q_max, "Pa")
    m = validate.positive("m0", m0, "kg")
    return 0.0232 * q**0.1708 * m


def forebody_structure_eq3(q_max: float, m0: float, k_structure: float) -> float:
    """Heatshield substructure of a slender body, Eq. 3: ``k_structure`` times Eq. 2 (kg)."""
    k = validate.positive("k_structure", k_structure)
    return k * forebody_structure_eq2(q_max, m0)


def backshell_eq4(m0: float) -> float:
    """Backshell of a blunt body, Eq. 4: ``0.14 m0`` (kg; TPS and structure)."""
    return 0.14 * validate.positive("m0", m0, "kg")


def backshell_eq5(m0: float, k_backshell: float) -> float:
    """Backshell of a slender body, Eq. 5: ``k_backshell`` times Eq. 4 (kg)."""
    return validate.positive("k_backshell", k_backshell) * backshell_eq4(m0)


def _areal_density(stress_resultant: float, safety_factor: float, efficiency: float,
                   minimum: float) -> float:
    """Fabric areal density (kg/m²) carrying ``stress_resultant`` (N/m) with a safety factor."""
    specific = VECTRAN_STRENGTH / VECTRAN_DENSITY * efficiency  # N·m/kg
    return max(minimum, safety_factor * stress_resultant / specific)


def iad_eq6(properties: dict, q_deploy: float, *, cp_max: float = IAD_CP_MAX,
            safety_factor: float = SOFTGOODS_SAFETY_FACTOR,
            efficiency: float = FABRIC_EFFICIENCY,
            min_areal_density: float = FABRIC_MIN_AREAL_DENSITY,
            ring_pressure_factor: float = RING_PRESSURE_FACTOR,
            gas_temperature: float = FILL_GAS_TEMPERATURE,
            inflation_fraction: float = INFLATION_SYSTEM_FRACTION) -> dict:
    """Tension-cone IAD mass, Eq. 6, from the IAD's own geometry and the deployment load.

    The reference pressure is ``p_ref = q_deploy Cp_max`` (the shape was designed for it).

    1. Tension shell ``m_ts``: uniform-gauge Vectran sized by the largest meridional stress
       resultant, the attachment's ``N_s = (N_s/p)_attach p_ref``:
       ``rho_A = SF N_s / (eta sigma/rho)`` (not below the minimum gauge), times the shell area.
    2. Compression ring ``m_cr``: a pressure-stabilised torus. Its compressive force is
       ``F = (ring compression per pressure) p_ref``. An inflated tube carries axial compression
       without wrinkling while ``F < p_i pi a²`` (the pressure's axial pre-tension of the
       tube); the inflation pressure is ``p_i = f F / (pi a²)``, ``f`` the ring-pressure
       factor. Its wall carries the hoop resultant ``p_i a`` (thin torus, ``a << R``) with
       the same fabric rule, over the torus area ``4 pi² R a``.
    3. Gas ``m_gas``: ideal-gas nitrogen filling the torus at ``p_i``:
       ``m = p_i V M / (R_u T)``.
    4. Inflation system ``m_inflation``: ``inflation_fraction`` times the gas mass.

    Parameters
    ----------
    properties
        ``TensionCone.properties()`` (or ``IADVehicle.properties()``): ``shell_area`` (m²),
        ``torus_major_radius``, ``torus_minor_radius`` (m), ``torus_volume`` (m³),
        ``stress_per_pressure_attach`` (m), ``ring_compression_per_pressure`` (m²).
    q_deploy
        Dynamic pressure at deployment, Pa.

    Returns
    -------
    dict
        ``tension_shell``, ``compression_ring``, ``inflation_gas``, ``inflation_system``,
        ``total`` (kg) and ``inflation_pressure`` (Pa), ``shell_areal_density`` (kg/m²).
    """
    q = validate.non_negative("q_deploy", q_deploy, "Pa")
    need = ("shell_area", "torus_major_radius", "torus_minor_radius", "torus_volume",
            "stress_per_pressure_attach", "ring_compression_per_pressure")
    missing = [k for k in need if k not in properties]
    if missing:
        raise ValueError(f"properties is missing {', '.join(missing)} "
                         "(pass TensionCone.properties())")
    area = validate.positive("shell_area", properties["shell_area"], "m^2")
    R = validate.positive("torus_major_radius", properties["torus_major_radius"], "m")
    a = validate.positive("torus_minor_radius", properties["torus_minor_radius"], "m")
    vol = validate.positive("torus_volume", properties["torus_volume"], "m^3")
    ns_p = validate.positive("stress_per_pressure_attach",
                             properties["stress_per_pressure_attach"], "m")
    ring_p = validate.positive("ring_compression_per_pressure",
                               properties["ring_compression_per_pressure"], "m^2")
    sf = validate.positive("safety_factor", safety_factor)
    eta = validate.in_range("efficiency", efficiency, 0, 1, low_open=True)
    mina = validate.non_negative("min_areal_density", min_areal_density, "kg/m^2")
    T = validate.positive("gas_temperature", gas_temperature, "K")
    p_ref = q * validate.positive("cp_max", cp_max)

    rho_shell = _areal_density(ns_p * p_ref, sf, eta, mina)
    m_ts = rho_shell * area
    force = ring_p * p_ref
    f_ring = validate.positive("ring_pressure_factor", ring_pressure_factor)
    p_i = f_ring * force / (math.pi * a * a)
    rho_ring = _areal_density(p_i * a, sf, eta, mina)
    m_cr = rho_ring * 4.0 * math.pi**2 * R * a
    m_gas = p_i * vol * N2_MOLAR_MASS / (GAS_CONSTANT * T)
    m_inf = validate.non_negative("inflation_fraction", inflation_fraction) * m_gas
    return {"tension_shell": m_ts, "compression_ring": m_cr, "inflation_gas": m_gas,
            "inflation_system": m_inf, "total": m_ts + m_cr + m_gas + m_inf,
            "inflation_pressure": p_i, "shell_areal_density": rho_shell}


def engine_eq8(thrust: float, n_engines: int = 1) -> float:
    """LOx/CH4 engines, Eq. 8 per engine: ``0.00144 T_e + 49.6`` with ``T_e = T/n`` (kg).

    ``thrust`` is the total thrust, N; ``n_engines`` divides it equally. The paper writes Eq. 8
    for "the engine"; with ``n`` engines the fixed 49.6 kg counts ``n`` times.
    """
    t = validate.non_negative("thrust", thrust, "N")
    n = validate.integer("n_engines", n_engines, 1, 1000)
    if t == 0.0:
        return 0.0
    return n * (0.00144 * t / n + 49.6)


def tank_eq9(volume: float, pressure: float = TANK_PRESSURE, phi: float = TANK_PHI,
             margin: float = TANK_MARGIN) -> float:
    """One propellant tank, Eq. 9 with the paper's 50 % margin: ``(1+margin) p V/(g0 phi)`` (kg).

    ``volume`` m³, ``pressure`` Pa (1.4 MPa), ``phi`` tank-mass factor m (5000 m, titanium).
    """
    v = validate.non_negative("volume", volume, "m^3")
    p = validate.positive("pressure", pressure, "Pa")
    f = validate.positive("phi", phi, "m")
    return (1.0 + validate.non_negative("margin", margin)) * p * v / (G0 * f)


def propellant_tanks_eq9(propellant: float, mixture_ratio: float = MIXTURE_RATIO,
                         **kwargs) -> dict:
    """LOx and CH4 tanks for ``propellant`` kg at mixture ratio O/F (Eq. 9 each).

    Returns ``{"lox_volume", "ch4_volume" (m³), "lox_tank", "ch4_tank", "total" (kg)}``.
    """
    m = validate.non_negative("propellant", propellant, "kg")
    r = validate.positive("mixture_ratio", mixture_ratio)
    v_ox = m * r / (1.0 + r) / LOX_DENSITY
    v_f = m / (1.0 + r) / CH4_DENSITY
    t_ox, t_f = tank_eq9(v_ox, **kwargs), tank_eq9(v_f, **kwargs)
    return {"lox_volume": v_ox, "ch4_volume": v_f, "lox_tank": t_ox, "ch4_tank": t_f,
            "total": t_ox + t_f}


def rcs_eq10(m0: float) -> float:
    """RCS engines and tanks, Eq. 10: ``0.005 m0`` (kg)."""
    return 0.005 * validate.positive("m0", m0, "kg")


def rcs_propellant_eq11(m0: float, delta_v: float | None = None,
                        isp: float | None = None) -> float:
    """RCS propellant, Eq. 11 (kg).

    By default the paper's published fraction, ``0.0101 m0``. With ``delta_v`` (m/s) and
    ``isp`` (s) it evaluates ``(1 - exp(-dV/(g0 Isp))) m0`` instead. Note: the paper's own
    inputs (30 m/s, 200 s) give 0.0152, not 0.0101; 0.0101 is what 30 m/s at 300 s (or
    20 m/s at 200 s) gives. aeroshell keeps the published 0.0101, which the paper's tables
    were computed with.
    """
    m = validate.positive("m0", m0, "kg")
    if delta_v is None and isp is None:
        return RCS_PROPELLANT_FRACTION * m
    dv = validate.non_negative("delta_v", RCS_DELTA_V if delta_v is None else delta_v, "m/s")
    i = validate.positive("isp", RCS_ISP if isp is None else isp, "s")
    return (1.0 - math.exp(-dv / (G0 * i))) * m


def rocket_propellant(mass_initial: float, delta_v: float, isp: float = ISP_DESCENT) -> float:
    """Propellant (kg) for ``delta_v`` (m/s) from ``mass_initial`` (kg): the rocket equation."""
    m = validate.non_negative("mass_initial", mass_initial, "kg")
    dv = validate.non_negative("delta_v", delta_v, "m/s")
    i = validate.positive("isp", isp, "s")
    return m * (1.0 - math.exp(-dv / (G0 * i)))


def dgb_parachute(diameter: float, areal_density: float = DGB_AREAL_DENSITY) -> float:
    """Disk-gap-band parachute assembly (kg): ``areal_density x pi D0²/4``.

    The paper sizes MSL's 19.7 m DGB but gives no mass model; see
    :data:`DGB_AREAL_DENSITY` for the choice (about 61 kg at 19.7 m).
    """
    d = validate.positive("diameter", diameter, "m")
    return validate.positive("areal_density", areal_density, "kg/m^2") * math.pi * d * d / 4.0


def dry_margin(dry_mass: float, fraction: float = DRY_MARGIN) -> float:
    """Dry-mass margin (kg), paper III.C.6: 15 % of the systems' dry mass."""
    return validate.non_negative("fraction", fraction) * validate.non_negative(
        "dry_mass", dry_mass, "kg")


def propellant_margin(propellant: float, fraction: float = PROPELLANT_MARGIN) -> float:
    """Propellant margin (kg), paper III.C.6: 10 % of the SRP and terminal-descent propellant."""
    return validate.non_negative("fraction", fraction) * validate.non_negative(
        "propellant", propellant, "kg")
