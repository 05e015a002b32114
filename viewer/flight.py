"""Flight playback: a trajectory history (``FlightResult.write``) played back in the viewer.

The history is a table (Parquet or CSV) with exactly the columns of :data:`COLUMNS`, one row
per time step (SI units, degrees where the name says so). :func:`read_history` reads and checks
it, :func:`flight_playback` picks at most :data:`MAX_FRAMES` keyframes (keeping the first and
last rows, every phase change and the peak deceleration) and writes the state text of each
keyframe, and :func:`flight_scene` / :func:`write_flight_html` drive the viewer's attitude
playback (alpha as pitch, bank as a roll about the velocity vector, see
:func:`aeroshell.viewer.frames.bank_rotation`) with a heads-up display of the state (time, altitude,
speed, Mach, dynamic pressure, deceleration, phase) that follows the animation clock.

The viewer only reads: nothing here computes a trajectory.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from aeroshell.checks import validate

__all__ = [
    "COLUMNS",
    "MAX_FRAMES",
    "FlightPlayback",
    "check_history",
    "flight_playback",
    "flight_scene",
    "hud_html",
    "keyframe_indices",
    "read_history",
    "reference_alpha",
    "state_text",
    "write_flight_html",
]

#: The columns of a trajectory history, in order (``FlightResult.history``).
COLUMNS = (
    "t", "altitude", "speed", "fpa_deg", "heading_deg", "lat_deg", "lon_deg", "mach", "density",
    "dynamic_pressure", "deceleration_g", "heat_rate", "heat_load", "mass", "thrust",
    "alpha_deg", "bank_deg", "phase",
)
#: Columns the playback shows or uses: these must be finite on every row.
SHOWN = ("t", "altitude", "speed", "mach", "dynamic_pressure", "deceleration_g", "alpha_deg",
         "bank_deg")
#: Default largest number of keyframes sent to the browser.
MAX_FRAMES = 300
#: Default length of the playback (s of wall-clock time).
DEFAULT_DURATION = 30.0


def read_history(path: str | os.PathLike):
    """Read a trajectory history written by ``FlightResult.write`` (``.parquet`` or ``.csv``).

    Returns
    -------
    pandas.DataFrame
        The checked frame (:func:`check_history`).

    Raises
    ------
    FileNotFoundError
        The file does not exist.
    ValueError
        Unknown suffix, unreadable file, or a frame :func:`check_history` refuses.
    """
    import pandas as pd

    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"--trajectory: no such file: {p}")
    suffix = p.suffix.lower()
    if suffix not in (".parquet", ".csv"):
        raise ValueError(f"--trajectory must be a .parquet or .csv file, got {p.name!r}")
    try:
        frame = pd.read_parquet(p) if suffix == ".parquet" else pd.read_csv(p, comment="#")
    except Exception as exc:  # noqa: BLE001 - pyarrow / parser errors: one line, named file
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise ValueError(f"--trajectory: cannot read {p.name}: {first}") from None
    return check_history(frame, source=p.name)


def check_history(frame, *, source: str = "trajectory"):
    """Check a history frame and return it with numeric columns as floats, ``phase`` as str.

    Every column of :data:`COLUMNS` must be present (the first missing one is named); the frame
    needs at least two rows; ``t`` must not decrease (of the rows at one time, an event's
    before and after, the last is kept); the shown columns (:data:`SHOWN`) must be finite;
    ``alpha_deg`` must lie in the viewer's range (``aeroshell.viewer.views.check_alpha``).
    """
    import pandas as pd

    if not isinstance(frame, pd.DataFrame):
        raise ValueError(f"{source}: a trajectory history must be a pandas DataFrame, got "
                         f"{type(frame).__name__}")
    for name in COLUMNS:
        if name not in frame.columns:
            raise ValueError(f"{source}: missing column {name!r} (a history has the columns "
                             f"{', '.join(COLUMNS)})")
    if len(frame) < 2:
        raise ValueError(f"{source}: the history must have at least 2 rows, got {len(frame)}")
    out = frame.loc[:, list(COLUMNS)].copy().reset_index(drop=True)
    for name in COLUMNS[:-1]:
        try:
            out[name] = pd.to_numeric(out[name]).astype(float)
        except (TypeError, ValueError):
            raise ValueError(f"{source}: column {name!r} must be numeric") from None
    for name in SHOWN:
        v = out[name].to_numpy()
        bad = ~np.isfinite(v)
        if bad.any():
            k = int(np.argmax(bad))
            raise ValueError(f"{source}: column {name!r} must be finite, got {v[k]:g} at row {k} "
                             f"(t = {out['t'].iloc[k]:g} s)")
    t = out["t"].to_numpy()
    if np.any(np.diff(t) < 0):
        raise ValueError(f"{source}: column 't' must not decrease (s after entry)")
    # an event is written twice at its time (the state before and after it, as `fly` does):
    # play the state after it
    keep = np.r_[t[1:] != t[:-1], True]
    if not keep.all():
        out = out.loc[keep].reset_index(drop=True)
        if len(out) < 2:
            raise ValueError(f"{source}: the history must span at least 2 distinct times")
    from aeroshell.viewer.views import check_alpha

    a = out["alpha_deg"].to_numpy()
    k = int(np.argmax(np.abs(a)))
    check_alpha(float(a[k]), f"{source}: alpha_deg")
    out["phase"] = out["phase"].fillna("").astype(str)
    return out


def keyframe_indices(frame, max_frames: int = MAX_FRAMES) -> np.ndarray:
    """Row indices of at most ``max_frames`` keyframes, in order.

    Always kept: the first and last rows, the peak deceleration, and both rows at every phase
    change. The rest are spread evenly along a progress measure that is half time and half
    attitude motion (|d alpha| + |d bank|), so that a bank reversal gets keyframes of its own;
    picks that land on the same row (a sudden attitude step) are replaced by rows in the
    middle of the longest remaining time gaps, so that ``max_frames`` rows are kept.
    """
    max_frames = validate.integer("max_frames", max_frames, 2)
    n = len(frame)
    if n <= max_frames:
        return np.arange(n)
    t = frame["t"].to_numpy(dtype=float)
    phase = frame["phase"].astype(str).to_numpy()
    peak = int(np.argmax(frame["deceleration_g"].to_numpy(dtype=float)))
    changes = np.flatnonzero(phase[1:] != phase[:-1])
    must = [0, n - 1, peak]
    for i in changes:
        must += [int(i), int(i) + 1]
    must = list(dict.fromkeys(must))[:max_frames]   # keep priority order, drop repeats
    budget = max_frames - len(must)
    dt = np.diff(t) / (t[-1] - t[0])
    dbank = np.abs((np.diff(frame["bank_deg"].to_numpy(dtype=float)) + 180.0) % 360.0 - 180.0)
    dang = np.abs(np.diff(frame["alpha_deg"].to_numpy(dtype=float))) + dbank
    total = float(dang.sum())
    step = 0.5 * dt + 0.5 * dang / total if total > 0 else dt
    s = np.concatenate([[0.0], np.cumsum(step)])
    chosen = set(must)
    if budget > 0:
        targets = np.linspace(0.0, s[-1], budget + 2)[1:-1]
        picks = np.clip(np.searchsorted(s, targets), 1, n - 1)
        left = s[picks - 1]
        picks = np.where(np.abs(targets - left) < np.abs(s[picks] - targets), picks - 1, picks)
        chosen.update(int(i) for i in picks)
    if len(chosen) < max_frames:  # picks that fell on the same row: split the longest gaps
        _fill_gaps(chosen, t, max_frames)
    return np.array(sorted(chosen), dtype=int)


def _fill_gaps(chosen: set, t: np.ndarray, max_frames: int) -> None:
    """Add rows to ``chosen`` (in place), each at the middle of the longest gap in time."""
    import heapq

    rows = sorted(chosen)
    heap = [(-(t[b] - t[a]), a, b) for a, b in zip(rows[:-1], rows[1:], strict=True)
            if b - a > 1]
    heapq.heapify(heap)
    while heap and len(chosen) < max_frames:
        _, a, b = heapq.heappop(heap)
        m = int(np.clip(np.searchsorted(t, 0.5 * (t[a] + t[b])), a + 1, b - 1))
        chosen.add(m)
        for lo, hi in ((a, m), (m, b)):
            if hi - lo > 1:
                heapq.heappush(heap, (-(t[hi] - t[lo]), lo, hi))


def state_text(row) -> str:
    """One line of state for a history row (a mapping with the :data:`COLUMNS`)."""
    phase = str(row["phase"]) or "-"
    return (f"t {row['t']:.1f} s | h {row['altitude'] / 1e3:.2f} km | V {row['speed']:.0f} m/s"
            f" | M {row['mach']:.2f} | q {row['dynamic_pressure'] / 1e3:.2f} kPa"
            f" | {row['deceleration_g']:.2f} g | \u03b1 {row['alpha_deg']:.1f}\u00b0"
            f" \u03c3 {row['bank_deg']:.1f}\u00b0 | {phase}")


@dataclass(frozen=True)
class FlightPlayback:
    """Keyframes of a flight for the viewer.

    Attributes
    ----------
    time : (n,) float array, s
        Flight time of each keyframe (after entry).
    alpha_deg, bank_deg : (n,) float arrays, deg
        Attitude at each keyframe.
    text : tuple of str
        The state line of each keyframe (:func:`state_text`).
    rows : (n,) int array
        Row of the history each keyframe comes from.
    peak : int
        Keyframe of the peak deceleration.
    peak_g : float
        The peak deceleration (Earth g).
    duration : float
        Length of the playback (s of wall-clock time).
    """

    time: np.ndarray
    alpha_deg: np.ndarray
    bank_deg: np.ndarray
    text: tuple
    rows: np.ndarray
    peak: int
    peak_g: float
    duration: float = DEFAULT_DURATION

    def attitude(self):
        """The :class:`aeroshell.viewer.views.Attitude` of the keyframes."""
        from aeroshell.viewer.views import Attitude

        return Attitude(time=self.time, alpha_deg=self.alpha_deg, bank_deg=self.bank_deg,
                        duration=self.duration)

    def clock(self) -> np.ndarray:
        """Playback time of each keyframe (s of wall-clock time, 0 ... ``duration``)."""
        t = self.time
        return (t - t[0]) / (t[-1] - t[0]) * self.duration

    def summary(self) -> str:
        """One line: frames, flight time, peak deceleration."""
        return (f"trajectory playback: {len(self.time)} keyframes over {self.time[0]:g} to "
                f"{self.time[-1]:g} s in {self.duration:g} s; peak deceleration at "
                f"{self.time[self.peak]:g} s ({self.peak_g:.2f} g)")


def flight_playback(frame, *, max_frames: int = MAX_FRAMES,
                    duration: float = DEFAULT_DURATION) -> FlightPlayback:
    """Keyframes of a history frame (checked with :func:`check_history` first)."""
    duration = validate.positive("duration", duration, "s")
    frame = check_history(frame)
    rows = keyframe_indices(frame, max_frames)
    sub = frame.iloc[rows]
    peak_row = int(np.argmax(frame["deceleration_g"].to_numpy()))
    text = tuple(state_text(r) for r in sub.to_dict("records"))
    return FlightPlayback(
        time=sub["t"].to_numpy(dtype=float), alpha_deg=sub["alpha_deg"].to_numpy(dtype=float),
        bank_deg=sub["bank_deg"].to_numpy(dtype=float), text=text, rows=rows,
        peak=int(np.flatnonzero(rows == peak_row)[0]),
        peak_g=float(frame["deceleration_g"].iloc[peak_row]), duration=duration)


def hud_html(playback: FlightPlayback) -> str:
    """A heads-up display of the flight state for the page, following meshcat's animation clock.

    The page's script reads ``viewer.animator.time`` (the playback clock, s; also set by the
    time scrubber) on every animation frame and shows the state line of the last keyframe at
    or before it (and the clock it read in the element's ``data-clock``).
    """
    import html

    data = json.dumps({"clock": [round(float(c), 6) for c in playback.clock()],
                       "text": list(playback.text)}, ensure_ascii=False)
    # no markup can end the script or open a comment inside it: <, > and & as JSON escapes
    data = data.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    first = html.escape(playback.text[0])
    return (
        '<div id="aeroshell-flight" style="position:absolute;left:10px;bottom:10px;'
        'background:rgba(255,255,255,0.88);padding:6px 10px;border-radius:4px;'
        'font:14px DejaVu Sans Mono,Menlo,Consolas,monospace;color:#111;z-index:10;'
        f'white-space:pre">{first}</div>\n'
        '<script>\n'
        f'var aeroshell_flight = {data};\n'
        + _HUD_JS + '</script>\n')


_HUD_JS = """(function () {
  var el = document.getElementById("aeroshell-flight"), shown = -1;
  var clock = aeroshell_flight.clock, text = aeroshell_flight.text;
  function tick() {
    var v = window.viewer, now = 0;
    if (v && v.animator && typeof v.animator.time === "number") { now = v.animator.time; }
    var lo = 0, hi = clock.length - 1;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (clock[mid] <= now + 1e-9) { lo = mid; } else { hi = mid - 1; }
    }
    if (lo !== shown) {
      el.textContent = text[lo];
      el.dataset.clock = now.toFixed(4);
      shown = lo;
    }
    window.requestAnimationFrame(tick);
  }
  window.requestAnimationFrame(tick);
})();
"""


def flight_scene(views, playback: FlightPlayback, **kwargs):
    """Scene commands of ``views`` with every vehicle flying ``playback``, and the HUD.

    Keyword arguments go to :func:`aeroshell.viewer.drawing.scene_commands`. Returns its
    :class:`~aeroshell.viewer.drawing.SceneSummary` with the HUD appended to ``overlay_html`` and
    the playback's one-line summary to ``messages``.
    """
    from aeroshell.viewer.drawing import scene_commands

    views = list(views)
    att = playback.attitude()
    summary = scene_commands(views, playback={i: att for i in range(len(views))}, **kwargs)
    return dataclasses.replace(summary, overlay_html=summary.overlay_html + hud_html(playback),
                               messages=[*summary.messages, playback.summary()])


def write_flight_html(views, path: str | os.PathLike, playback: FlightPlayback, *,
                      title: str = "aeroshell", **kwargs):
    """One self-contained page of ``views`` flying ``playback`` (written atomically)."""
    from aeroshell.viewer import scene

    summary = flight_scene(views, playback, **kwargs)
    scene.write_page(summary, path, title=title)
    return summary


def reference_alpha(playback: FlightPlayback) -> float:
    """Angle of attack at the peak deceleration (deg): the condition the Cp colours show."""
    a = float(playback.alpha_deg[playback.peak])
    return 0.0 if math.isclose(a, 0.0, abs_tol=1e-12) else a
