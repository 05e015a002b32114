"""Plots of a flight (matplotlib, imported here only): altitude-velocity, deceleration, heat
rate and dynamic pressure against time.

The altitude-velocity plot gives the height above the ground (AGL, the history's
``altitude_agl``) with the ground as a line at 0 and a second axis for the height above the
MOLA areoid (``altitude_areoid``; docs/trajectory.md, "Where the ground is")."""

from __future__ import annotations

from pathlib import Path

PLOTS = (
    ("altitude_velocity", "speed", "altitude_agl", "speed (m/s)",
     "altitude above ground, AGL (km)", 1e-3),
    ("deceleration", "t", "deceleration_g", "time after entry (s)", "deceleration (Earth g)", 1.0),
    ("heat_rate", "t", "heat_rate", "time after entry (s)", "heat rate (W/cm²)", 1e-4),
    ("dynamic_pressure", "t", "dynamic_pressure", "time after entry (s)",
     "dynamic pressure (kPa)", 1e-3),
)


def _ground(ax, h) -> None:
    """The ground line and the areoid axis of an AGL plot (km)."""
    off = float((h["altitude_areoid"] - h["altitude_agl"]).median()) * 1e-3  # the elevation
    ax.axhline(0.0, color="saddlebrown", lw=1.2, label=f"ground ({off:+.3f} km MOLA)")
    sec = ax.secondary_yaxis("right", functions=(lambda y: y + off, lambda y: y - off))
    sec.set_ylabel("above the MOLA areoid (km)")


def figures(result) -> dict:
    """The four plots of ``result`` as matplotlib Figures (made without pyplot: nothing of a
    notebook's backend changes), each coloured by flight phase: ``{name: Figure}`` with the
    names of :data:`PLOTS` (``altitude_velocity``, ``deceleration``, ``heat_rate``,
    ``dynamic_pressure``)."""
    from aeroshell.geometry.plotting import subplots

    h = result.history
    if h is None:
        raise ValueError("the flight was run without a history (history=False): nothing to plot")
    name = result.summary.get("name", "flight")
    out = {}
    for fname, x, y, xl, yl, scale in PLOTS:
        fig, ax = subplots(figsize=(6.4, 4.4))
        for phase, g in h.groupby("phase", sort=False):
            ax.plot(g[x], g[y] * (scale if y != "deceleration_g" else 1.0), ".", ms=2,
                    label=phase)
        if y == "altitude_agl":
            _ground(ax, h)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(f"{name}: {fname.replace('_', ' ')}")
        ax.grid(alpha=0.3)
        ax.legend(markerscale=4)
        fig.tight_layout()
        out[fname] = fig
    return out


def write(result, folder) -> list[Path]:
    """Write the four PNG plots of :func:`figures` into ``folder`` (created if missing);
    returns their paths (written atomically)."""
    from aeroshell.geometry.plotting import save

    out = Path(folder)
    if out.exists() and not out.is_dir():
        raise ValueError(f"plot folder {str(out)!r} exists and is not a folder")
    return [save(fig, out / f"{fname}.png", dpi=110) for fname, fig in figures(result).items()]
