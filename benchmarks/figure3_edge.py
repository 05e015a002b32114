"""The paper's Figure 3 under both edge models. Run: ``python benchmarks/figure3_edge.py``.

For the 10 m 70 deg sphere-cone at -19.3 deg and the 10 x 30 m ellipsled at 35 deg (the built-in
meshes of ``aeroshell heat``), at the paper-like condition of ``docs/heating.md`` (1.17e-3
kg/m^3, 5642 m/s) and at 3e-3 kg/m^3, 5000 m/s (transition onset in ``auto``), prints for the
``newtonian`` and ``sonic-corner`` edge states and the ``turbulent`` and ``auto`` regimes: each
peak (W/cm^2), where it is (radius from the axis r, z in body axes: +z windward for the
sphere-cone at -19.3 deg; running length), the largest heat flux on the sphere-cone's leeward
and windward shoulder (faces with r > 4.7 m), and the ellipsled/sphere-cone ratio (the paper:
120.93/129.05 = 0.937).
"""

from __future__ import annotations

import math
import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

CONDITIONS = ((1.17e-3, 5642.0), (3e-3, 5000.0))
PAPER_RATIO = 120.93 / 129.05


def main() -> int:
    from aeroshell.aero import heating as ah

    from aeroshell.commands import _args

    cone = _args.resolve_mesh("sphere_cone_10m")[0]
    sled = _args.resolve_mesh("ellipsled_10x30")[0]
    c = np.asarray(cone.triangles_center)
    rad = np.hypot(c[:, 1], c[:, 2])
    shoulder = rad > 4.7
    cs = np.asarray(sled.triangles_center)
    print(f"paper: 129.05 / 120.93 W/cm^2, ratio {PAPER_RATIO:.3f}")
    for edge in ah.EDGE_MODELS:
        for regime in ("turbulent", "auto"):
            opt = ah.HeatingOptions(edge=edge, regime=regime)
            for rho, v in CONDITIONS:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", ah.HeatingWarning)
                    rc = ah.surface_heating(cone, rho, v, math.radians(-19.3), options=opt)
                    rs = ah.surface_heating(sled, rho, v, math.radians(35.0), options=opt)
                k, ks = rc.peak_face, rs.peak_face
                wet = rc.q > 0
                kind = "turbulent" if rc.turbulent[k] else "laminar"
                lee = rc.q[wet & shoulder & (c[:, 2] < 0)].max() / 1e4
                wind = rc.q[wet & shoulder & (c[:, 2] > 0)].max() / 1e4
                print(f"{edge:12s} {regime:9s} {rho:8.2e} kg/m^3 {v:5.0f} m/s | cone "
                      f"{rc.peak_heat_flux / 1e4:6.1f} at r {rad[k]:4.2f} z {c[k, 2]:+5.2f} "
                      f"x {rc.running_length[k]:4.2f} m ({kind})"
                      f"; shoulder lee {lee:6.1f} wind {wind:6.1f} | sled "
                      f"{rs.peak_heat_flux / 1e4:6.1f} at ({cs[ks, 0]:.2f}, {cs[ks, 1]:.2f}, "
                      f"{cs[ks, 2]:.2f}) m | ratio {rs.peak_heat_flux / rc.peak_heat_flux:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
