"""Every quantitative statement of the paper's section IV and every conclusion of section V,
measured on aeroshell's study results: the paper's value beside aeroshell's under each reading.

A statement is the paper's claim (its section, its words shortened, its value), the study whose
results hold the cases it needs, a measure (a function of that study's results frame returning
``(value, detail)`` or ``None`` when the frame does not hold the cases) and an agreement test
on the value (the tolerance is part of the statement and printed beside it). The frames are
those of the ``size`` evaluator (``aeroshell.studies.evaluators.summarise``: ``payload_t``,
``payload_fraction``, ``feasible``, ``heat_load`` J/cm², ``peak_dynamic_pressure`` Pa,
``q_deploy`` Pa, the ledger's ``component_*`` kg ...) and of the ``packaging`` evaluator.

A case counts as a solution only when it is feasible and lands a positive payload (as the
paper's figures, which plot only cases that deliver payload). :func:`side_by_side` evaluates
every statement on the results of each reading (aeroshell's own choices; the paper-implied
readings) and :func:`markdown` renders the table docs/studies.md carries.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from aeroshell.studies import headlines as hl
from aeroshell.studies import statement_measures as sm
from aeroshell.studies.statement_measures import BLUNT, DIRECT, MASSES, ORBIT, SLENDER

__all__ = ["BLUNT", "DIRECT", "MASSES", "ORBIT", "SLENDER", "STATEMENTS", "Statement",
           "evaluate", "markdown", "side_by_side", "tally"]


@dataclasses.dataclass(frozen=True)
class Statement:
    """One claim of the paper and how aeroshell's results are held against it.

    Attributes
    ----------
    key, section
        A stable id and the paper's section (``"IV.B"``).
    text
        The claim, in the paper's words where short.
    paper
        The paper's value as it states it.
    study
        The built-in study whose results the measure reads.
    measure
        ``frame -> (value, detail) | None``.
    agrees
        ``value -> bool``; ``tolerance`` says in words what it accepts.
    """

    key: str
    section: str
    text: str
    paper: str
    study: str
    measure: Callable
    agrees: Callable
    tolerance: str


S = Statement
#: Every quantitative statement of section IV and every conclusion of section V (and the
#: abstract's that are not already here), in the paper's order.
STATEMENTS = [
    S("max_payload", "IV.A, V", "maximum payload demonstrated: a 100 t blunt body from orbit",
      "37.3 t (at 100 t)", "paper-trades", sm.max_payload, sm.within(37.3, 0.10), "within 10 %"),
    S("blunt_100t", "IV.A-B", "100 t blunt body from orbit: payload (50 m IAD, the only one "
      "feasible)", "37.3 t", "paper-trades", sm.blunt_100, sm.within(37.3, 0.10), "within 10 %"),
    S("blunt_monotonic", "IV.A", "blunt body: payload fraction falls and payload mass rises "
      "monotonically with entry mass", "yes (orbit and direct)", "paper-trades", sm.monotonic,
      sm.true, "both hold at both speeds"),
    S("diminishing", "IV.A", "the incremental payload gain diminishes as entry mass increases",
      "yes", "paper-trades", sm.diminishing, sm.true, "increments non-increasing (0.5 t slack)"),
    S("blunt_extrapolated", "IV.A, V", "extrapolated maximum payload of the 10 m blunt body",
      "~41 t at ~141 t", "paper-trades", sm.extrapolated(BLUNT), sm.within(41.0, 0.15),
      "within 15 %"),
    S("slender_best", "IV.A", "ellipsled: best payload observed", "10.8 t at 80 t",
      "paper-trades", sm.slender_best, sm.within(10.8, 0.15), "within 15 %"),
    S("slender_extrapolated", "IV.A", "ellipsled: extrapolated maximum payload",
      "~11 t at ~94 t", "paper-trades", sm.extrapolated(SLENDER), sm.within(11.0, 0.15),
      "within 15 %"),
    S("slender_heat_load", "IV.A", "ellipsled heat load against the blunt body's (best cases, "
      "on average)", "~ -7 %", "paper-trades", sm.shape_ratio("heat_load"), sm.near(-0.07, 0.07),
      "within 7 points"),
    S("slender_peak_q", "IV.A", "ellipsled peak dynamic pressure against the blunt body's",
      "~ -5 %", "paper-trades", sm.shape_ratio("peak_dynamic_pressure"), sm.near(-0.05, 0.10),
      "within 10 points"),
    S("shape_penalty", "IV.A, V", "payload-fraction penalty of the slender body "
      "(\"consistently\")", "~0.3", "paper-trades", sm.shape_penalty, sm.near(0.3, 0.05),
      "within 0.05"),
    S("packaging_100t", "IV.A", "packaging density of the 100 t blunt body", "404.5 kg/m³, "
      "~16 % above Apollo", "table2-packaging", sm.density_37t, sm.within(404.5, 0.02),
      "within 2 %"),
    S("direct_blunt", "IV.A, V", "direct-entry payload-fraction penalty, blunt", "~0.05",
      "paper-trades", sm.direct_penalty(BLUNT), sm.near(0.05, 0.03), "within 0.03"),
    S("direct_slender", "IV.A, V", "direct-entry payload-fraction penalty, slender", "~0.10",
      "paper-trades", sm.direct_penalty(SLENDER), sm.near(0.10, 0.03), "within 0.03"),
    S("direct_relative", "abstract", "direct entry reduces the payload mass fraction by about "
      "15 % (relative)", "~15 %", "paper-trades", sm.direct_relative, sm.near(0.15, 0.05),
      "within 5 points"),
    S("direct_heat_load", "IV.A", "direct entry raises the heat load", "~ +35 %",
      "paper-trades", sm.direct_ratio("heat_load"), sm.near(0.35, 0.15), "within 15 points"),
    S("direct_loads", "IV.A", "direct entry's forebody loads (peak q) against orbit's",
      "2-5 x", "paper-trades", sm.direct_q_range, sm.range_overlaps(2.0, 5.0),
      "the range overlaps 2-5 x"),
    S("slender_direct_limit", "IV.A", "the slender body cannot decelerate more than 60 t from "
      "direct entry", "60 t", "paper-trades", sm.slender_direct_limit, sm.near(60.0, 0.0),
      "the same mass"),
    S("iad20_equals_iad30", "IV.B", "blunt from orbit below 60 t: 20 m and 30 m IADs perform "
      "about equally (20 m suffices)", "~equal", "paper-trades", sm.iad20_vs_30,
      sm.near(0.0, 0.03), "payload fractions within 0.03"),
    S("iad20_limit", "IV.B", "blunt from orbit: the 20 m IAD no longer suffices above 60 t",
      "60 t", "paper-trades", sm.largest(BLUNT, ORBIT, "iad20"), sm.near(60.0, 0.0),
      "the same mass"),
    S("iad50_only_above_80", "IV.B", "blunt from orbit above 80 t: only the 50 m IAD delivers "
      "payload", "only iad50 at 100 t", "paper-trades", sm.iads_at(BLUNT, ORBIT, (100.0,)),
      sm.true, "only iad50 among the IADs"),
    S("iad20_direct", "IV.B", "direct entry: the 20 m IAD suffices only at the lowest mass",
      "20 t only", "paper-trades", sm.iad20_direct, sm.true, "solutions at 20 t only"),
    S("iad50_direct", "IV.B", "direct entry above 40 t: a 50 m IAD is required",
      "only iad50 at 60-100 t", "paper-trades", sm.iads_at(BLUNT, DIRECT, (60.0, 80.0, 100.0)),
      sm.true, "only iad50 among the IADs"),
    S("srp_penalty", "IV.B", "retropropulsion's payload-fraction penalty against the IAD, "
      "blunt, all conditions", "~0.25", "paper-trades", sm.srp_penalty, sm.near(0.25, 0.07),
      "within 0.07"),
    S("srp_propellant", "IV.B", "retropropulsion propellant against the corresponding IAD's "
      "mass", "~8 x", "paper-trades", sm.srp_propellant_ratio, sm.within(8.0, 0.35),
      "within 35 %"),
    S("srp_slender", "IV.B", "slender body: retropropulsion's propellant precludes any payload",
      "0 cases", "paper-trades", sm.slender_srp, sm.near(0, 0), "no slender SRP solution"),
    S("srp_tw3_limit", "IV.B", "blunt from orbit: at T/W 3 retropropulsion lands nothing above "
      "80 t", "80 t", "paper-trades", sm.largest(BLUNT, ORBIT, "srp"), sm.near(80.0, 0.0),
      "the same mass"),
    S("srp_tw6", "IV.B", "with T/W 6, retropropulsion lands payload from 100 t (blunt, orbit)",
      "19 t", "paper-trades", sm.srp_tw6, sm.within(19.0, 0.15), "within 15 %"),
    S("srp_direct_all", "IV.B", "direct entry: retropropulsion delivers payload at every entry "
      "mass (blunt)", "all of 20-100 t", "paper-trades", sm.srp_direct_all, sm.true,
      "solutions at every mass"),
    S("iad_beats_srp", "V, abstract", "retropropulsion delivered less payload than the IAD in "
      "all cases", "all cases", "paper-trades", sm.iad_beats_srp, sm.true, "in every solved case"),
    S("fig14_deploy", "IV.B", "20 t blunt from orbit: the 30 and 50 m IADs deploy at about the "
      "same condition, the 20 m lower (higher q)", "q20 > q30 ~ q50", "paper-trades", sm.fig14,
      sm.true, "q20 highest; q30, q50 within 30 %"),
    S("scaling_gain", "IV.C", "ellipsled 10 x 30 -> 8 x 24 m (20 t, 20 m IAD, orbit): payload",
      "4.2 -> 8.4 t (x2.0)", "ellipsled-scaling", hl._h_scaling_gain, sm.within(2.0, 0.2),
      "ratio within 20 %"),
    S("scaling_fraction", "IV.C", "... as payload fractions", "0.21 -> 0.42",
      "ellipsled-scaling", sm.scaling_fractions, sm.pair_near(0.21, 0.42, 0.05),
      "each within 0.05"),
    S("best_size", "IV.C, V", "an optimal ellipsled size exists: 8 x 24 m", "scale 0.8",
      "ellipsled-scaling", sm.best_size, sm.near(0.8, 0.0), "the same size"),
    S("structure_constant", "IV.C", "structure fraction about constant from 8 x 24 to 6 x 18 m",
      "~0 %", "ellipsled-scaling", sm.structure_constant, sm.near(0.0, 0.05), "within 5 %"),
    S("k_structure", "IV.C", "k_structure from 8 x 24 to 6 x 18 m", "1.63 -> 1.23",
      "ellipsled-scaling", hl._h_k, sm.near(1.23, 0.02), "within 0.02"),
    S("beta_scaled", "IV.C", "ballistic coefficient from 10 to 6 m diameter (20 t)",
      "149 -> 413 kg/m²", "ellipsled-scaling-packaging", sm.beta_scaled, sm.within(413.0, 0.03),
      "within 3 %"),
    S("density_scaled", "IV.C", "packaging density of the 6 x 18 m ellipsled (20 t)",
      "41.6 kg/m³ (8 x 24: 17.6)", "ellipsled-scaling-packaging", sm.density_scaled,
      sm.within(41.6, 0.03), "within 3 %"),
    S("table7_20t", "IV.D", "a ~20 t payload needs an entry mass of at least 40 t", ">= 40 t",
      "paper-trades", sm.table7_20t, sm.near(40.0, 0.0), "the same mass"),
    S("table7_40t", "IV.D", "a ~40 t payload needs more than 100 t entry mass", "> 100 t",
      "paper-trades", sm.table7_40t, sm.true, "no case at <= 100 t lands 40 t"),
    S("blunt_all_masses", "abstract", "the blunt body decelerates every entry mass considered "
      "with adequate staging conditions", "20-100 t", "paper-trades", sm.blunt_all_masses,
      sm.true, "a solution at every mass and speed"),
    S("slender_payload_share", "IV.E", "40 t, 30 m IAD, orbit: the slender body carries less "
      "payload", "54 % less", "sensitivity", sm.slender_payload_share, sm.near(0.54, 0.1),
      "within 10 points"),
    S("sensitivity_ratio", "IV.E, abstract", "the slender body is more sensitive to the models",
      "~4 x", "sensitivity", sm.sens_ratio, sm.within(4.0, 0.35), "within 35 %"),
    S("sensitive_models", "IV.E", "slender: backshell, structure and propulsion matter most",
      "backshell, structure, propulsion", "sensitivity", sm.sens_top, sm.true,
      "the same three first"),
    S("iad_tps_minor", "IV.E", "IAD and TPS models are of less significance", "yes",
      "sensitivity", sm.sens_iad_tps, sm.true, "neither among the first three"),
    S("k_unity", "IV.E", "100 t slender, 30 m IAD, orbit: k factors = 1", "10.7 -> 40.4 t",
      "sensitivity", sm.k_unity, sm.within(40.4, 0.15), "within 15 %"),
    S("fpa", "IV.E", "entry FPA +-0.14 deg (20 t direct, 20 m IAD), bank re-optimised: payload "
      "variation", "18 kg (0.2 %)", "fpa-dispersion", hl._h_fpa, sm.within(18.0, 1.0),
      "within a factor 2"),
]


#: Why aeroshell's value differs where it does (statement key -> cause; the numbers behind
#: each are in the documents named, regenerated by the scripts they name).
CAUSES: dict[str, str] = {
    "max_payload": "cause 1: under the element model the heavy blunt cases' IADs weigh more "
                   "than retropropulsion's propellant; under the paper-implied IAD the 50 m IAD "
                   "lands more than the paper, largely from the lighter TPS of cause 3",
    "blunt_100t": "cause 1; and cause 2: the 20 and 30 m IADs cannot stage a 100 t vehicle",
    "blunt_monotonic": "causes 1 and 2: the IADs that stage the heavy cases are the heaviest",
    "diminishing": "causes 1 and 2",
    "blunt_extrapolated": "follows the best payloads (causes 1 and 2)",
    "slender_best": "cause 1 (the slender body carries the same IAD); cause 3 at 10 x 30 m",
    "slender_extrapolated": "follows the best payloads",
    "slender_heat_load": "which cases are averaged (the paper does not say); cause 4",
    "slender_peak_q": "cause 4: lift and the optimiser's choice; the average depends on the "
                      "cases",
    "shape_penalty": "follows the best payloads of both shapes",
    "packaging_100t": "the blunt body's volume: the paper's Table 2 implies 247 m³, aeroshell's "
                      "Pathfinder-like body with the paper's backshell area holds 168 m³ "
                      "(meshes/README.md)",
    "direct_blunt": "cause 1 and the heat loads (cause 3)",
    "direct_slender": "cause 1 and the heat loads (cause 3)",
    "direct_relative": "cause 3: direct entry triples the heat load (+35 % in the paper)",
    "direct_heat_load": "cause 3: no convective law gives +35 %; (6.75/4)^(a-1) ~ 2.8",
    "direct_loads": "agrees in range; lift-down orbital optima make some ratios small",
    "slender_direct_limit": "cause 1 (IAD mass) and cause 2 (staging)",
    "iad20_equals_iad30": "cause 2: the 20 m IAD cannot stage 40 t (terminal speed above "
                          "Mach 0.8 at the ground)",
    "iad20_limit": "cause 2: the staging limit of the 20 m IAD is 39.7 t at the Pathfinder "
                   "site, 26.2 t at 0 km MOLA",
    "iad50_only_above_80": "cause 1: under the element model the 50 m IAD outweighs the payload",
    "iad20_direct": "",
    "iad50_direct": "causes 1 and 2",
    "srp_penalty": "cause 1 (the element model's IAD is 3-7 times the paper-implied one); "
                   "under the paper-implied IAD, cause 5 (unbounded drag preservation)",
    "srp_propellant": "cause 1 (the ratio is to the IAD's mass)",
    "srp_slender": "cause 5: drag preservation without bounds",
    "srp_tw3_limit": "cause 5: drag preservation without the paper's altitude-Mach-q bounds",
    "srp_tw6": "",
    "srp_direct_all": "",
    "iad_beats_srp": "cause 1: under the element model the heavy blunt IADs outweigh "
                     "retropropulsion's propellant; under the paper-implied IAD it holds",
    "fig14_deploy": "the optimiser's deployment choices (q at Mach 5 follows the trajectory)",
    "scaling_gain": "cause 3 (the 10 x 30 m payload) and cause 4",
    "scaling_fraction": "causes 3 and 4",
    "best_size": "cause 4: no interior optimum under Eqs. 1, 3 and 5 as published",
    "structure_constant": "cause 4: Eq. 3 takes q to the power 0.1708; constant would need "
                          "q x 5.2",
    "k_structure": "",
    "beta_scaled": "",
    "density_scaled": "",
    "table7_20t": "follows the best payloads (causes 1 and 2)",
    "table7_40t": "follows the best payloads",
    "blunt_all_masses": "",
    "slender_payload_share": "follows the 40 t optima of both shapes (cause 1)",
    "sensitivity_ratio": "the slender body's smaller nominal payload magnifies its relative "
                         "changes (cause 1 sets it)",
    "sensitive_models": "propulsion is small here (one engine, cause 6); under the element "
                        "model the IAD is a large item",
    "iad_tps_minor": "under the element model the IAD is a large item (cause 1)",
    "k_unity": "cause 2: the 30 m IAD cannot stage a 100 t ellipsled: both designs are "
               "infeasible",
    "fpa": "the nominal optimum's GA noise (cause 7) under the element model",
}


def evaluate(statement: Statement, frames: dict):
    """``(value, detail, agrees)`` of one statement on ``frames`` (study name -> results
    frame); ``(None, why, None)`` when the study is missing or holds too few cases."""
    frame = frames.get(statement.study)
    if frame is None:
        return None, f"run `{statement.study}`", None
    try:
        got = statement.measure(frame)
    except (KeyError, ValueError, TypeError, IndexError) as exc:
        return None, f"cannot be measured: {type(exc).__name__}: {exc}", None
    if got is None:
        return None, "the study holds too few solved cases", None
    value, detail = got
    return value, detail, (bool(statement.agrees(value)) if value is not None else False)


def side_by_side(readings: dict) -> list[dict]:
    """Every statement under every reading: ``readings`` maps a reading's name to its frames
    (study name -> results frame). One dict per statement: key, section, text, paper,
    tolerance, and per reading ``{name: (value, detail, agrees)}`` under ``"readings"``."""
    rows = []
    for st in STATEMENTS:
        rows.append({"key": st.key, "section": st.section, "text": st.text,
                     "paper": st.paper, "tolerance": st.tolerance,
                     "readings": {name: evaluate(st, frames)
                                  for name, frames in readings.items()}})
    return rows


def _fmt(value) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, tuple):
        return " / ".join(_fmt(v) for v in value)
    if isinstance(value, int):
        return str(value)
    a = abs(value)
    if a == 0:
        return "0"
    return f"{value:.3g}" if a < 100 else f"{value:.0f}"


def markdown(rows: list[dict], causes: dict | None = None) -> str:
    """The side-by-side table: statement, paper, each reading's value and detail and whether
    it agrees, and the cause of a disagreement (``causes``: key -> text)."""
    causes = causes or {}
    names = list(rows[0]["readings"]) if rows else []
    head = ["#", "section", "the paper says", "paper"]
    for n in names:
        head += [f"aeroshell ({n})", "agrees"]
    head += ["tolerance", "cause of a difference"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for i, r in enumerate(rows, 1):
        cells = [str(i), r["section"], r["text"], r["paper"]]
        for n in names:
            value, detail, ok = r["readings"][n]
            cells += [f"{_fmt(value)} ({detail})" if value is not None else detail,
                      "—" if ok is None else ("**yes**" if ok else "no")]
        cells += [r["tolerance"], causes.get(r["key"], "")]
        out.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    return "\n".join(out)


def tally(rows: list[dict]) -> dict:
    """Per reading: how many statements agree, disagree and cannot be measured."""
    out = {}
    for r in rows:
        for n, (_, _, ok) in r["readings"].items():
            t = out.setdefault(n, {"agree": 0, "differ": 0, "unmeasured": 0})
            t["agree" if ok else ("unmeasured" if ok is None else "differ")] += 1
    return out
