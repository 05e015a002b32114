"""Regenerate the MSL landing-accuracy numbers of docs/studies.md ("Landing accuracy", the
block between the BEGIN and END markers named after this script), ``docs/landing_msl.json``
and the landing maps ``docs/landing_msl_none.png`` and ``docs/landing_msl_apollo.png``.

``python docs/regenerate_landing.py [--samples 1000] [--seed 1] [--workers 1]``: the MSL case
flown as ``aeroshell fly msl --monte-carlo N --seed S --guidance none|apollo`` flies it (the
dispersions of :class:`aeroshell.trajectory.dispersions.Dispersions`, the table above the
block), then the same seeds with one group of inputs at a time (the others zero), then the
unguided flights with the paper's +-0.14 deg FPA (MER's) instead of MSL's +-0.20 deg.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "docs"))

from _blocks import cpu, write_block  # noqa: E402  (docs/_blocks.py)
from aeroshell.sizing import flight_sizing  # noqa: E402
from aeroshell.studies import landing  # noqa: E402
from aeroshell.trajectory import dispersions as td  # noqa: E402
from aeroshell.trajectory import flight_case  # noqa: E402

DOC = ROOT / "docs" / "studies.md"
OUT = ROOT / "docs" / "landing_msl.json"
BEGIN = "<!-- BEGIN regenerate_landing.py -->"
END = "<!-- END regenerate_landing.py -->"

#: The groups of inputs flown one at a time (fields of ``Dispersions`` kept; the rest zero).
GROUPS = {
    "delivery": ("fpa_sigma_deg", "speed_sigma", "heading_sigma_deg", "position_sigma_m"),
    "atmosphere": ("atmosphere_sigma", "density_perturbation_sigma"),
    "aerodynamics and CG": ("ca_sigma", "ld_sigma", "trim_alpha_sigma_deg"),
    "mass": ("mass_sigma",),
}
#: Published MSL numbers the block sets beside aeroshell's (docs/trajectory.md,
#: "Published MSL guidance performance", has their sources).
PUBLISHED = ("MSL's 99 % touchdown ellipse: 25 km x 20 km at design (Mendeck and Craig, AIAA "
             "2011-6192, abstract), 20 km x 7 km from June 2012, \"a 99 % conservative "
             "estimate\" (Martin-Mur et al. 2012, abstract; NASA/JPL release PIA15293); "
             "Curiosity landed 2.385 km from its target (Way, Davis and Shidner, AAS 13-420)")


def _only(group: tuple) -> td.Dispersions:
    base = td.Dispersions()
    return dataclasses.replace(td.NONE, **{k: getattr(base, k) for k in group})


def _summary(r) -> dict:
    s = r.stats
    return {k: s.get(k) for k in ("n", "n_landed", "ellipse_99_major_m", "ellipse_99_minor_m",
                                  "ellipse_99_azimuth_deg", "ellipse_99_coverage",
                                  "miss_median_m")} | {
        "miss_p99_m": s.get("miss", {}).get("p99"),
        "downrange_std_m": s.get("downrange", {}).get("std"),
        "crossrange_std_m": s.get("crossrange", {}).get("std"),
        "per_flight_s": r.meta["per_flight_s"], "target_from": r.meta["target_from"]}


def compute(samples: int, seed: int, workers: int) -> dict:
    cfg = flight_sizing.sized_flight("msl") or flight_case.load("msl")
    out = {"samples": samples, "seed": seed, "workers": workers, "cpu": cpu(), "runs": {},
           "groups": {}}
    t0 = time.perf_counter()
    for g in landing.GUIDANCE:
        r = landing.monte_carlo(cfg, samples, seed, workers=workers, guidance=g)
        out["runs"][g] = _summary(r)
        landing.figure(r).savefig(ROOT / "docs" / f"landing_msl_{g}.png", dpi=110)
        out["groups"][g] = {name: _summary(landing.monte_carlo(
            cfg, samples, seed, dispersions=_only(group), workers=workers, guidance=g))
            for name, group in GROUPS.items()}
    mer = dataclasses.replace(td.Dispersions(), fpa_sigma_deg=0.14 / 3.0)
    out["runs"]["none, FPA +-0.14 deg"] = _summary(
        landing.monte_carlo(cfg, samples, seed, dispersions=mer, workers=workers))
    out["seconds"] = time.perf_counter() - t0
    return out


def _km(v) -> str:
    return "—" if v is None else f"{v / 1e3:.1f}"


def block(d: dict) -> str:
    n = d["samples"]
    lines = [BEGIN, "",
             f"| MSL, {n} flights | 99 % ellipse, full axes (km) | inside it | median miss "
             "(km) | p99 miss (km) | downrange / crossrange sigma (km) |",
             "|---|---|---:|---:|---:|---|"]
    label = {"none": "unguided (the case's bank profile)",
             "apollo": "Apollo-guided", "none, FPA +-0.14 deg": "unguided, FPA ±0.14° (MER's)"}
    for k, r in d["runs"].items():
        lines.append(f"| {label[k]} | {_km(r['ellipse_99_major_m'])} x "
                     f"{_km(r['ellipse_99_minor_m'])} | {r['ellipse_99_coverage']:.1%} | "
                     f"{_km(r['miss_median_m'])} | {_km(r['miss_p99_m'])} | "
                     f"{_km(r['downrange_std_m'])} / {_km(r['crossrange_std_m'])} |")
    lines.append("| published (MSL, guided) | 20 x 7 (25 x 20 at design) | 99 % | — | — | — |")
    free, gd = d["runs"]["none"], d["runs"]["apollo"]
    lines += ["", "One group of inputs at a time (the others zero, the same seeds), 99 % "
              "ellipse, km, unguided / guided: " + "; ".join(
                  f"{name} {_km(d['groups']['none'][name]['ellipse_99_major_m'])} x "
                  f"{_km(d['groups']['none'][name]['ellipse_99_minor_m'])} / "
                  f"{_km(d['groups']['apollo'][name]['ellipse_99_major_m'])} x "
                  f"{_km(d['groups']['apollo'][name]['ellipse_99_minor_m'])}"
                  for name in GROUPS) + ".", "",
              "Guided against unguided: the ellipse "
              f"{free['ellipse_99_major_m'] / gd['ellipse_99_major_m']:.1f} x shorter and "
              f"{free['ellipse_99_minor_m'] / gd['ellipse_99_minor_m']:.1f} x narrower, the "
              "median miss "
              f"{free['miss_median_m'] / gd['miss_median_m']:.1f} x smaller (misses from each "
              f"run's {free['target_from']}: the guided nominal's for the guided flights). "
              f"{PUBLISHED}.", "",
              f"Generated by `python docs/regenerate_landing.py --samples {n} --seed "
              f"{d['seed']} --workers {d['workers']}` ({d['cpu']}) in {d['seconds']:.0f} s; "
              "one flight "
              f"{1e3 * free['per_flight_s']:.1f} ms unguided, "
              f"{1e3 * gd['per_flight_s']:.1f} ms guided (wall clock over the samples). "
              "Maps: `docs/landing_msl_none.png`, `docs/landing_msl_apollo.png`.", "", END]
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--samples", type=int, default=1000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--workers", type=int, default=1)
    a = p.parse_args(argv)
    d = compute(a.samples, a.seed, a.workers)
    OUT.write_text(json.dumps(d, indent=1, default=float) + "\n")
    write_block(DOC, BEGIN, END, block(d))
    print(block(d))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
