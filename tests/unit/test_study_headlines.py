"""The headline table: the paper's comparisons computed from a study's frame."""

from __future__ import annotations

import pandas as pd
import pytest
from aeroshell.studies import figures
from aeroshell.studies import headlines as hl


def _row(veh, v, dec, m, payload_t, feasible=True):
    return {"status": "ok", "vehicle": veh, "entry_velocity_kms": v, "decelerator": dec,
            "entry_mass_t": m, "payload_t": payload_t, "payload_fraction": payload_t / m,
            "feasible": feasible, "fraction_payload": payload_t / m,
            "fraction_heatshield": 0.2, "fraction_backshell": 0.14}


def _frame():
    rows = []
    for m in (20, 40, 60, 80, 100):
        rows += [_row(hl.BLUNT, 4.0, "iad30", m, 0.5 * m),
                 _row(hl.BLUNT, 4.0, "iad20", m, 0.52 * m, feasible=m <= 60),
                 _row(hl.BLUNT, 4.0, "srp", m, 0.3 * m),
                 _row(hl.BLUNT, 6.75, "iad30", m, 0.45 * m),
                 _row(hl.SLENDER, 4.0, "iad30", m, 0.2 * m),
                 _row(hl.SLENDER, 6.75, "iad30", m, 0.1 * m, feasible=m <= 60)]
    return pd.DataFrame(rows)


def test_headlines_from_a_known_frame():
    t = {r["key"]: r for r in hl.table(_frame())}
    assert t["blunt_100t"]["aeroshell"] == pytest.approx(50.0)  # 30 m: 20 m infeasible
    assert t["slender_best"]["aeroshell"] == pytest.approx(20.0)
    # best blunt fraction 0.52 (<= 60 t) or 0.5, slender 0.2
    assert t["shape_penalty"]["aeroshell"] == pytest.approx((3 * 0.32 + 2 * 0.30) / 5)
    assert t["direct_slender"]["aeroshell"] == pytest.approx(0.1)  # only where both fly
    assert t["srp_penalty"]["aeroshell"] == pytest.approx((3 * 0.22 + 2 * 0.2) / 5)
    assert t["iad20_limit"]["aeroshell"] == 60.0
    assert "80, 100" in t["iad20_limit"]["detail"]
    assert t["fpa"]["aeroshell"] is None and "fpa-dispersion" in t["fpa"]["detail"]
    assert t["blunt_100t"]["difference"] == pytest.approx(50.0 - 37.3)


def test_figures_are_pngs():
    figs = dict(figures.all_figures(_frame()))
    assert {"fig08_payload_best", "fig10_13_payload_by_decelerator",
            "fig09_mass_breakdown"} <= set(figs)
    assert all(v[:4] == b"\x89PNG" for v in figs.values())


def test_a_sensitivity_frame_draws_figure_16_and_no_fpa_figure():
    # a from_nominal sensitivity study has delta_payload but no FPA offset
    rows = [{"status": "ok", "vehicle": hl.BLUNT, "perturb": p, "payload_t": 16.0 - d,
             "feasible": True, "delta_payload": -1000.0 * d, "nominal_payload": 16000.0}
            for p, d in (("nominal", 0.0), ("tps", 0.2), ("backshell", 0.6))]
    figs = dict(figures.all_figures(pd.DataFrame(rows)))
    assert "fig16_sensitivity" in figs and "fpa_dispersion" not in figs
    # nor is it the FPA dispersion headline
    t = {r["key"]: r for r in hl.table(pd.DataFrame(rows))}
    assert t["fpa"]["aeroshell"] is None


def test_a_quick_study_says_which_panels_it_lacks():
    """A --quick study (one shape, one speed) draws Figure 10 and says, in the three other
    panels, that the study has no case of that shape and speed (no silent blank panel)."""
    f = _frame()
    quick = hl._trades(f[(f["vehicle"] == hl.BLUNT) & (f["entry_velocity_kms"] == 4.0)])
    fig = figures.fig10_13_figure(quick)
    notes = ["not in this study" in " ".join(t.get_text() for t in ax.texts) for ax in fig.axes]
    lines = [len(ax.lines) for ax in fig.axes]
    assert notes == [False, True, True, True] and lines[0] == 3 and lines[1:] == [0, 0, 0]


def test_the_breakdown_legend_covers_no_bar():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    labels = [f"case {i}" for i in range(6)]
    fr = [[0.2, 0.15, 0.1, 0.05, 0.2, 0.3]] * 6
    fig = figures.bars_figure(labels, fr, figures._ROWS, "breakdown")
    FigureCanvasAgg(fig).draw()
    ax = fig.axes[0]
    legend = ax.get_legend().get_window_extent()
    axes_box = ax.get_window_extent()
    assert legend.y0 >= axes_box.y1 - 1.0  # above the axes, where no bar is drawn


def test_the_paper_figures_come_as_matplotlib_figures_too():
    """``figures.figures`` gives the report's figures as Figures (to restyle in a notebook),
    the same names as the PNGs, and a Figure drawn to PNG gives the report's bytes."""
    from aeroshell.geometry.plotting import png_bytes
    from matplotlib.figure import Figure

    frame = _frame()
    pngs = dict(figures.all_figures(frame))
    figs = figures.figures(frame)
    assert set(figs) == set(pngs) and all(isinstance(f, Figure) for f in figs.values())
    assert png_bytes(figs["fig08_payload_best"]) == pngs["fig08_payload_best"]
