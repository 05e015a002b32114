"""``aeroshell view MESH --trajectory run.parquet``: the flight played back in a static page with
its state on screen; bad trajectory files are one line, exit status 2 and no page."""

from __future__ import annotations

import json

import numpy as np
import pytest
from synthetic_flight import synthetic_history

from aeroshell.cli import main

#: Coarse built-in meshes keep these tests fast.
COARSE = ["--max-edge", "0.6", "--max-faces", "1500"]


@pytest.fixture(scope="module")
def history():
    return synthetic_history(bank=lambda t: 0.0 if t < 120.0 else 45.0)


def test_static_page_plays_the_flight_with_its_state(history, tmp_path, capsys):
    run = tmp_path / "x.parquet"
    history.to_parquet(run, index=False)
    out = tmp_path / "out.html"
    rc = main(["view", "sphere_cone_10m", "--trajectory", str(run), "--html", str(out),
               "--playback", "12", *COARSE])
    text = capsys.readouterr().out
    assert rc == 0 and out.exists()
    # the Cp colours are drawn at the flight's alpha at peak deceleration (0: ballistic)
    assert "alpha=0 deg" in text and "attitude playback for 1 vehicle(s)" in text
    peak = history["deceleration_g"].max()
    assert "trajectory playback:" in text and f"({peak:.2f} g)" in text
    page = out.read_text()
    data = json.loads(page.split("var aeroshell_flight = ", 1)[1].split(";\n", 1)[0])
    assert len(data["text"]) <= 300 and data["clock"][-1] == pytest.approx(12.0)
    first = data["text"][0]
    assert first.startswith("t 0.0 s | h 125.00 km | V 7480 m/s") and first.endswith("entry")
    assert any(f"{peak:.2f} g" in s for s in data["text"])
    assert data["text"][-1].endswith("parachute") and "\u03c3 45.0\u00b0" in data["text"][-1]
    assert 'id="aeroshell-flight"' in page and "MeshCat.Viewer" in page


def test_csv_history_and_explicit_alpha(history, tmp_path, capsys):
    run = tmp_path / "x.csv"
    history.to_csv(run, index=False)
    out = tmp_path / "out.html"
    rc = main(["view", "sphere_cone_10m", "--trajectory", str(run), "--alpha=-19.3",
               "--html", str(out), *COARSE])
    assert rc == 0 and out.exists()
    assert "alpha=-19.3 deg" in capsys.readouterr().out


def _bad(tmp_path, capsys, frame_or_none, name="x.parquet"):
    run = tmp_path / name
    if frame_or_none is not None:
        frame_or_none.to_parquet(run, index=False)
    out = tmp_path / "out.html"
    rc = main(["view", "sphere_cone_10m", "--trajectory", str(run), "--html", str(out),
               *COARSE])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and not out.exists(), err
    assert len(err.splitlines()) == 1 and err.startswith("aeroshell: error: ")
    assert not list(tmp_path.glob(".out.html*"))  # no temporary file left behind
    return err


def test_bad_trajectories_are_one_line_errors(history, tmp_path, capsys):
    err = _bad(tmp_path, capsys, None, "missing.parquet")
    assert "no such file" in err and "missing.parquet" in err
    err = _bad(tmp_path, capsys, history.drop(columns=["mach"]))
    assert "missing column 'mach'" in err
    err = _bad(tmp_path, capsys, history.iloc[:0])
    assert "at least 2 rows, got 0" in err
    nan = history.copy()
    nan.loc[10, "alpha_deg"] = np.nan
    err = _bad(tmp_path, capsys, nan)
    assert "'alpha_deg' must be finite" in err and "row 10" in err


def test_the_page_shows_the_state_of_the_animation_clock(history, tmp_path):
    """In a real browser, the state display follows meshcat's animation clock."""
    from aeroshell.viewer import browser
    from test_viewer_browser import _need_chromium

    _need_chromium()
    run = tmp_path / "x.parquet"
    history.to_parquet(run, index=False)
    out = tmp_path / "out.html"
    assert main(["view", "sphere_cone_10m", "--trajectory", str(run), "--html", str(out),
                 "--playback", "12", *COARSE]) == 0
    page = out.read_text()
    data = json.loads(page.split("var aeroshell_flight = ", 1)[1].split(";\n", 1)[0])
    dom = browser.dump_dom(out, budget_ms=3000)
    div = dom.split('id="aeroshell-flight"', 1)[1]
    clock = float(div.split('data-clock="', 1)[1].split('"', 1)[0])
    shown = div.split(">", 1)[1].split("</div>", 1)[0]
    import html

    k = int(np.searchsorted(data["clock"], clock + 1e-9, side="right")) - 1
    assert 0.0 < clock <= 12.0  # the animation played
    assert html.unescape(shown) == data["text"][k]


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_a_flight_written_by_fly_plays_back(tmp_path, capsys, suffix):
    """What ``aeroshell fly`` writes (each event's time twice: before and after) plays back."""
    run = tmp_path / f"pf{suffix}"
    assert main(["fly", "pathfinder", "-o", str(run)]) == 0
    capsys.readouterr()
    out = tmp_path / "pf.html"
    rc = main(["view", "sphere_cone_10m", "--trajectory", str(run), "--html", str(out),
               "--playback", "10", *COARSE])
    text = capsys.readouterr().out
    assert rc == 0 and out.exists()
    page = out.read_text()
    data = json.loads(page.split("var aeroshell_flight = ", 1)[1].split(";\n", 1)[0])
    assert np.all(np.diff(data["clock"]) > 0) and "trajectory playback:" in text
