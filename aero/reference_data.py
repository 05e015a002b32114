"""Published and flight aerodynamic data shipped with aeroshell (see ``aero/data/README.md``)."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pandas as pd

#: Mars Pathfinder reference values (Spencer et al. 1998): base radius (m), area (m²), mass (kg).
PATHFINDER_REFERENCE_RADIUS = 1.325
PATHFINDER_REFERENCE_AREA = 5.526
PATHFINDER_MASS = 585.3


def pathfinder_cd() -> pd.DataFrame:
    """The Pathfinder drag coefficient traced back from the flight.

    Returns
    -------
    DataFrame with columns ``mach``, ``kn`` (Knudsen number) and ``cd`` (drag coefficient
    on the 5.526 m² reference area), one row per table entry.
    """
    text = (resources.files("aeroshell.aero") / "data" / "pathfinder_cd_flight.txt").read_text()
    rows = []
    mach = np.nan
    for line in text.splitlines()[1:]:
        s = line.strip()
        if not s or s.startswith("#") or s.startswith("variables"):
            continue
        if s.startswith("MACH"):
            mach = float(s.split()[1])
            continue
        parts = s.split()
        rows.append((mach, float(parts[0]), float(parts[1])))
    return pd.DataFrame(rows, columns=["mach", "kn", "cd"])


def pathfinder_cd_continuum() -> pd.DataFrame:
    """Continuum (Kn < 0.005) flight drag coefficient against Mach: columns ``mach``, ``cd``."""
    df = pathfinder_cd()
    return df[df.kn < 0.005].groupby("mach", as_index=False)["cd"].mean()
