"""Trajectory playback in the viewer: reading and checking a history, choosing keyframes, the
attitude each keyframe carries (alpha as pitch, bank about the velocity) and its state text."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from aeroshell.viewer import flight, frames
from scipy.spatial.transform import Rotation
from synthetic_flight import synthetic_history
from test_viewer_scene import _fake_view


@pytest.fixture(scope="module")
def history():
    return synthetic_history()


def _reversal(t):
    """Bank +60 deg, reversed to -60 deg between 100 and 104 s."""
    return 60.0 - 120.0 * float(np.clip((t - 100.0) / 4.0, 0.0, 1.0))


def test_a_missing_column_is_named(history):
    for name in ("t", "alpha_deg", "deceleration_g", "phase"):
        with pytest.raises(ValueError, match=f"missing column '{name}'"):
            flight.check_history(history.drop(columns=[name]))


def test_empty_or_bad_histories_are_refused(history):
    with pytest.raises(ValueError, match="at least 2 rows"):
        flight.check_history(history.iloc[:0])
    bad = history.copy()
    bad.loc[7, "alpha_deg"] = np.nan
    with pytest.raises(ValueError, match=r"'alpha_deg' must be finite, got nan at row 7"):
        flight.check_history(bad)
    bad = history.copy()
    bad.loc[3, "t"] = bad.loc[2, "t"] - 0.1
    with pytest.raises(ValueError, match="must not decrease"):
        flight.check_history(bad)
    bad = history.copy()
    bad["alpha_deg"] = 200.0
    with pytest.raises(ValueError, match=r"alpha_deg must be in \[-180, 180\]"):
        flight.check_history(bad)
    with pytest.raises(ValueError, match="DataFrame"):
        flight.check_history({"t": [0, 1]})


def test_an_event_written_twice_plays_the_state_after_it(history):
    twice = pd.concat([history.iloc[:4], history.iloc[3:4].assign(alpha_deg=-5.0),
                       history.iloc[4:]], ignore_index=True)
    out = flight.check_history(twice)
    assert len(out) == len(history)
    assert out.loc[3, "alpha_deg"] == -5.0 and np.all(np.diff(out["t"]) > 0)


def test_keyframes_keep_the_ends_the_peak_and_every_phase_change(history):
    n = len(history)
    assert n > 3000  # the synthetic flight is long enough to need downsampling
    rows = flight.keyframe_indices(history, 300)
    assert len(rows) == 300 and np.all(np.diff(rows) > 0)
    peak = int(np.argmax(history["deceleration_g"]))
    change = int(np.flatnonzero(history["phase"].to_numpy()[1:]
                                != history["phase"].to_numpy()[:-1])[0])
    assert {0, n - 1, peak, change, change + 1} <= set(rows.tolist())
    # evenly spread in time otherwise (no bank motion here): no gap much above T / 300
    gaps = np.diff(history["t"].to_numpy()[rows])
    assert gaps.max() < 2.5 * history["t"].iloc[-1] / 300
    # a short history is kept whole
    assert np.array_equal(flight.keyframe_indices(history.iloc[:50]), np.arange(50))


def test_a_bank_reversal_gets_keyframes_of_its_own():
    h = synthetic_history(bank=_reversal)
    rows = flight.keyframe_indices(h, 300)
    t = h["t"].to_numpy()[rows]
    inside = np.count_nonzero((t > 100.0) & (t < 104.0))
    # time alone would give 300 * 4 / 242 = 5 frames; half the budget follows the motion
    assert inside >= 60
    # a sudden step in bank (all the attitude picks on one row): still 300 frames, and the
    # rest of the flight is not starved
    h = synthetic_history(bank=lambda t: 0.0 if t < 100.0 else 60.0)
    rows = flight.keyframe_indices(h, 300)
    assert len(rows) == 300
    assert np.diff(h["t"].to_numpy()[rows]).max() < 2.5 * h["t"].iloc[-1] / 300


def _quaternions(summary, suffix="/body"):
    anim = next(c for c in summary.commands if c["type"] == "set_animation")
    body = next(a for a in anim["animations"] if a["path"].endswith(suffix))
    track = next(t for t in body["clip"]["tracks"] if t["name"] == ".quaternion")
    return body["clip"]["fps"], track["keys"]


def test_keyframes_carry_alpha_as_pitch_and_bank_about_the_velocity(history):
    view = _fake_view()
    h = history.copy()
    h["alpha_deg"] = np.where(h["t"] < 50.0, 10.0, 0.0)
    h["bank_deg"] = np.where(h["t"] < 50.0, 0.0, 90.0)
    pb = flight.flight_playback(h, duration=12.0)
    fps, keys = _quaternions(flight.flight_scene([view], pb))
    assert len(keys) == len(pb.time)
    assert np.allclose([k["time"] for k in keys], pb.clock() * fps)
    assert keys[-1]["time"] == pytest.approx(12.0 * fps)
    a = math.radians(10.0)
    # alpha +10 deg, no bank: display = wind frame; the body's aft axis x points down-stream
    # and down (nose up), the lift direction (-sin a, 0, cos a) straight up
    nose_up = np.array([[math.cos(a), 0.0, math.sin(a)],
                        [0.0, 1.0, 0.0],
                        [-math.sin(a), 0.0, math.cos(a)]])
    # alpha 0, bank +90 deg: lift (body z) to the vehicle's right (+y), body y downwards
    banked = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    for k, key in enumerate(keys):
        R = Rotation.from_quat(key["value"]).as_matrix()
        expected = nose_up if pb.time[k] < 50.0 else banked
        assert np.allclose(R, expected, atol=1e-9), (k, pb.time[k])
    # the force vectors turn with the bank only
    _, force_keys = _quaternions(flight.flight_scene([view], pb), "/forces")
    R = Rotation.from_quat(force_keys[-1]["value"]).as_matrix()
    assert np.allclose(R @ [0, 0, 1], [0, 1, 0], atol=1e-9)


def test_each_keyframe_carries_its_state_text(history):
    pb = flight.flight_playback(history)
    assert len(pb.text) == len(pb.time) == len(pb.rows)
    for k in (0, pb.peak, len(pb.time) - 1):
        row = history.iloc[pb.rows[k]]
        text = pb.text[k]
        assert text.startswith(f"t {row['t']:.1f} s | h {row['altitude'] / 1e3:.2f} km")
        assert f"V {row['speed']:.0f} m/s" in text and f"M {row['mach']:.2f}" in text
        assert f"q {row['dynamic_pressure'] / 1e3:.2f} kPa" in text
        assert f"{row['deceleration_g']:.2f} g" in text and text.endswith(row["phase"])
    assert pb.peak_g == pytest.approx(history["deceleration_g"].max())
    assert pb.text[-1].endswith("parachute") and pb.text[0].endswith("entry")
    hud = flight.hud_html(pb)
    data = json.loads(hud.split("var aeroshell_flight = ", 1)[1].split(";\n", 1)[0])
    assert data["text"] == list(pb.text)
    assert np.allclose(data["clock"], pb.clock(), atol=1e-6)
    assert "animator.time" in hud and 'id="aeroshell-flight"' in hud
    summary = flight.flight_scene([_fake_view()], pb)
    assert hud in summary.overlay_html and summary.messages[-1].startswith("trajectory playback")


def test_read_history_parquet_csv_and_bad_files(history, tmp_path):
    for name in ("run.parquet", "run.csv"):
        path = tmp_path / name
        (history.to_parquet if name.endswith("parquet") else history.to_csv)(path, index=False)
        back = flight.read_history(path)
        assert list(back.columns) == list(flight.COLUMNS)
        assert np.allclose(back["deceleration_g"], history["deceleration_g"])
        assert back["phase"].tolist() == history["phase"].tolist()
    with pytest.raises(FileNotFoundError, match="no such file"):
        flight.read_history(tmp_path / "missing.parquet")
    (tmp_path / "run.txt").write_text("t\n1\n")
    with pytest.raises(ValueError, match=r"\.parquet or \.csv"):
        flight.read_history(tmp_path / "run.txt")
    (tmp_path / "junk.parquet").write_text("not parquet")
    with pytest.raises(ValueError, match="cannot read junk.parquet"):
        flight.read_history(tmp_path / "junk.parquet")


def test_bank_rotation_turns_lift_to_the_right():
    assert np.allclose(frames.bank_rotation(90.0) @ [0, 0, 1], [0, 1, 0])
    assert np.allclose(frames.bank_rotation(-90.0) @ [0, 0, 1], [0, -1, 0])
    assert np.allclose(frames.bank_rotation(37.0) @ [1, 0, 0], [1, 0, 0])  # about the flow
