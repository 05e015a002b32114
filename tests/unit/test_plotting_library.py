"""Library plots leave a notebook's matplotlib alone: no pyplot, no backend switched, and every
plotting function gives back a Figure the user can restyle (geometry/plotting.py); a
flight's repr is one line."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = textwrap.dedent("""
    import json, math, sys, tempfile
    from pathlib import Path
    import matplotlib
    matplotlib.use("svg")               # the user's backend (a notebook's inline one, say)
    import numpy as np
    import pandas as pd
    from matplotlib.figure import Figure
    from aeroshell.aero import trim, trim_plot
    from aeroshell.geometry import shapes
    from aeroshell.sizing import optimise
    from aeroshell.studies import dispersions, figures
    from aeroshell.trajectory import plots
    from aeroshell.trajectory.fly import fly_ballistic

    out, tmp = {}, Path(tempfile.mkdtemp())
    r = fly_ballistic(585.3, 5.526, 1.6, 125e3, 7400.0, -14.0, stop_time=120.0)
    figs = plots.figures(r)
    paths = plots.write(r, tmp / "flight")
    mesh = shapes.pathfinder_like(10.0).build(1.0)
    line = trim.trim_line(mesh, math.radians(-19.3), n=5)
    tf = trim_plot.trim_figure(mesh, line)
    trim_plot.plot_trim_line(mesh, line, tmp / "trim.png")
    hist = pd.DataFrame({"generation": [0, 1, 2], "best": [1.0, 2.0, 2.5],
                         "mean_feasible": [0.5, 1.5, 2.0]})
    opt = optimise.OptimisationResult({}, 2.5, True, None, hist, 30, 1.0, 0.5)
    of = opt.plot(tmp / "conv.png", ylabel="payload (kg)")
    frame = pd.DataFrame({"status": ["ok"] * 6, "payload": np.linspace(1e3, 2e3, 6),
                          "feasible": [True] * 6, "margin_x": np.linspace(-1, 1, 6)})
    df = dispersions.figure(frame)
    out["figures"] = all(isinstance(f, Figure) for f in [*figs.values(), tf, of, df])
    out["names"] = sorted(figs)
    out["repr"] = repr(r)
    out["ylabel"] = of.axes[0].get_ylabel()
    out["pngs"] = all(Path(p).read_bytes()[:8] == b"\\x89PNG\\r\\n\\x1a\\n"
                      for p in [*paths, tmp / "trim.png", tmp / "conv.png"])
    out["dispersion_png"] = dispersions.png(frame)[:4] == b"\\x89PNG"
    out["pyplot"] = "matplotlib.pyplot" in sys.modules
    out["backend"] = matplotlib.get_backend()
    print(json.dumps(out))
""")


def test_plots_return_figures_without_pyplot_or_a_backend_switch():
    proc = subprocess.run([sys.executable, "-c", SCRIPT], cwd=ROOT, capture_output=True,
                          text=True, timeout=600,
                          env={**__import__("os").environ, "PYTHONPATH": str(ROOT),
                               "MPLBACKEND": ""})
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["figures"] and out["pngs"] and out["dispersion_png"]
    assert out["names"] == ["altitude_velocity", "deceleration", "dynamic_pressure", "heat_rate"]
    assert out["ylabel"] == "payload (kg)"
    # a result's repr is a line that says what it is, not its whole history frame
    assert out["repr"].startswith("FlightResult('ballistic', feasible=True")
    assert "\n" not in out["repr"] and len(out["repr"]) < 200
    assert out["pyplot"] is False, "a library plot imported matplotlib.pyplot"
    assert out["backend"] == "svg", "a library plot switched the user's backend"
