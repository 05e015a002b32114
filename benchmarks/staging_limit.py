"""The largest entry mass a tension-cone IAD can bring to the terminal descent's Mach 0.8
(paper III.B: the descent starts at Mach 0.8, or at 5 km AGL if Mach 0.8 comes higher): a
vehicle whose terminal speed at the ground is above Mach 0.8 never stages. docs/studies.md,
"Why aeroshell differs".

    python benchmarks/staging_limit.py

At the ground, terminal speed = Mach 0.8 when ``m g = ½ ρ (0.8 a)² C_D A``, so
``m_max = C_D A ρ (0.8 a)² / (2 g)`` with the IAD's CD at its lowest tabulated Mach (aeroshell's
modified-Newtonian panel solution of the sphere-cone with the tension cone, on π D²/4; the
flight holds it below), the ground's density and speed of sound from the Pathfinder
reconstruction read by height above the areoid, and the planet's gravity at the surface. Lift
does not raise it: at the terminal speed the flight path is vertical.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

#: The sites the trades are flown at (m above the MOLA areoid): the Pathfinder site of the
#: paper's atmosphere (the cases' default) and 0 km MOLA (the reading site-0km-mola).
SITES = {"Pathfinder site, -3682 m MOLA": -3682.0, "0 km MOLA": 0.0}
DIAMETERS = (20.0, 30.0, 50.0)


def limits():
    """Rows: site, diameter (m), CD, ground density (kg/m³), speed of sound (m/s), m_max (t)."""
    from aeroshell.geometry import shapes
    from aeroshell.studies import sizing_cases
    from aeroshell.trajectory import atmosphere, planet

    g = planet.MARS.mu / planet.MARS.radius**2
    atm = atmosphere.pathfinder("areoid")
    body = shapes.pathfinder_like(10.0)
    rows = []
    for site, h in SITES.items():
        at = atm.at(h)
        rho, a = float(at["density"][0]), float(at["speed_of_sound"][0])
        for d in DIAMETERS:
            mach, cd = sizing_cases._iad_table(body, d)
            area = math.pi * d * d / 4.0
            m = cd[0] * area * rho * (0.8 * a) ** 2 / (2.0 * g)
            rows.append((site, d, cd[0], rho, a, m / 1e3))
    return rows


def main() -> int:
    print("| site | IAD diameter | CD (Mach 2) | ground density | speed of sound | largest "
          "entry mass that reaches Mach 0.8 |")
    print("|---|---|---|---|---|---|")
    for site, d, cd, rho, a, m in limits():
        print(f"| {site} | {d:g} m | {cd:.3f} | {rho:.4f} kg/m³ | {a:.1f} m/s | {m:.1f} t |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
