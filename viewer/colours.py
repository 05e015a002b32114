"""Colour maps and the small images the scenes use: text labels and colour bars.

Everything here returns plain numbers or PNG bytes; nothing depends on meshcat.
"""

from __future__ import annotations

import functools
import io
from dataclasses import dataclass

import numpy as np

#: Colour map of the surface pressure coefficient.
CP_CMAP = "turbo"
#: Colours of the stable part of a trim line, from the most stable (most negative Cm_alpha,
#: blue) to neutral (red), as in Figure 2 of the paper; all saturated, to read on white.
CM_ALPHA_STOPS = ((0.05, 0.25, 0.85), (0.45, 0.2, 0.75), (0.8, 0.2, 0.5), (0.95, 0.45, 0.1))
#: Colour of the statically unstable part of a trim line (Cm_alpha >= 0).
UNSTABLE_RGB = (0.85, 0.0, 0.0)
#: Colour of the stripes that mark the unstable part.
UNSTABLE_STRIPE_RGB = (1.0, 1.0, 1.0)


def _cmap(name: str):
    from matplotlib import colormaps

    return colormaps[name]


def cp_colours(cp: np.ndarray, cp_range: tuple[float, float]) -> np.ndarray:
    """RGB in [0, 1] for each pressure coefficient, ``(n, 3)``.

    Parameters
    ----------
    cp : (n,) array
        Pressure coefficients (dimensionless).
    cp_range : (low, high)
        The values mapped to the two ends of the colour map.
    """
    lo, hi = float(cp_range[0]), float(cp_range[1])
    u = (np.asarray(cp, dtype=float) - lo) / max(hi - lo, 1e-12)
    return np.asarray(_cmap(CP_CMAP)(np.clip(u, 0.0, 1.0)))[:, :3]


def cm_alpha_colours(cm_alpha: np.ndarray, cm_range: tuple[float, float],
                     stable: np.ndarray | None = None) -> np.ndarray:
    """RGB for trim-line points coloured by Cm_alpha, ``(n, 3)``.

    Stable points (Cm_alpha < 0, or ``stable`` True) take the blue-to-red map over
    ``[cm_range[0], 0]``; unstable points take :data:`UNSTABLE_RGB`.

    Parameters
    ----------
    cm_alpha : (n,) array
        Pitch stability derivative at each point (1/rad).
    cm_range : (low, high)
        Range of the colour bar (1/rad); only ``low`` (most stable) sets the map.
    stable : (n,) bool array, optional
        Static stability flag; defaults to ``cm_alpha < 0``.
    """
    cm = np.asarray(cm_alpha, dtype=float)
    st = cm < 0.0 if stable is None else np.asarray(stable, dtype=bool)
    lo = min(float(cm_range[0]), -1e-12)
    u = np.clip(1.0 - cm / lo, 0.0, 1.0)  # 0 at the most stable end, 1 at neutral
    stops = np.asarray(CM_ALPHA_STOPS)
    t = np.linspace(0.0, 1.0, len(stops))
    rgb = np.column_stack([np.interp(u, t, stops[:, k]) for k in range(3)])
    rgb[~st] = UNSTABLE_RGB
    return rgb


def to_hex(rgb) -> int:
    """``0xRRGGBB`` integer of an RGB triple in [0, 1]."""
    r, g, b = (int(round(255 * float(np.clip(c, 0, 1)))) for c in rgb[:3])
    return (r << 16) | (g << 8) | b


def css(rgb) -> str:
    """CSS ``#rrggbb`` of an RGB triple in [0, 1]."""
    return f"#{to_hex(rgb):06x}"


@functools.lru_cache(maxsize=8)
def _font(size: int, bold: bool = False):
    from pathlib import Path

    import matplotlib
    from PIL import ImageFont

    name = "DejaVuSans-Bold.ttf" if bold else "DejaVuSans.ttf"
    path = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / name
    try:
        return ImageFont.truetype(str(path), size)
    except OSError:  # pragma: no cover - matplotlib always ships DejaVu
        return ImageFont.load_default()


@dataclass(frozen=True)
class Picture:
    """A PNG image and its aspect ratio (width / height)."""

    png: bytes
    aspect: float


def _png(img) -> bytes:
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def text_picture(text: str, rgb=(0.1, 0.1, 0.1), *, size: int = 48,
                 background=None, bold: bool = True) -> Picture:
    """A text label on a transparent (or ``background``) canvas."""
    from PIL import Image, ImageDraw

    font = _font(size, bold)
    lines = str(text).split("\n")
    boxes = [font.getbbox(line or " ") for line in lines]
    width = max(b[2] for b in boxes) + size // 2
    line_h = int(size * 1.25)
    height = line_h * len(lines) + size // 4
    bg = (255, 255, 255, 0) if background is None else tuple(
        int(255 * c) for c in background[:3]) + (170,)
    img = Image.new("RGBA", (width, height), bg)
    draw = ImageDraw.Draw(img)
    fill = tuple(int(255 * c) for c in rgb[:3]) + (255,)
    for i, line in enumerate(lines):
        draw.text((size // 4, size // 8 + i * line_h), line, font=font, fill=fill)
    return Picture(_png(img), width / height)


def colour_bar_picture(title: str, value_range: tuple[float, float], rgb_of, *,
                       ticks: int = 5, fmt: str = "{:.2f}",
                       extra: list[tuple[str, tuple[float, float, float]]] | None = None
                       ) -> Picture:
    """A vertical colour bar with a title, tick values and optional swatches below it.

    Parameters
    ----------
    title : str
        Title above the bar (states the quantity).
    value_range : (low, high)
        Values at the bottom and top of the bar.
    rgb_of : callable
        Maps an array of values to ``(n, 3)`` RGB.
    extra : list of (label, rgb)
        Swatches drawn under the bar (e.g. the unstable part of a trim line).
    """
    from PIL import Image, ImageDraw

    lo, hi = float(value_range[0]), float(value_range[1])
    size = 30
    font = _font(size)
    tfont = _font(int(size * 1.15))
    bar_w, bar_h = 46, 420
    pad = 18
    title_h = int(size * 1.6) * (title.count("\n") + 1)
    labels = [fmt.format(lo + (hi - lo) * k / (ticks - 1)) for k in range(ticks)]
    label_w = max(font.getbbox(s)[2] for s in labels)
    extra = extra or []
    extra_h = int(size * 1.5) * len(extra)
    width = max(pad * 2 + bar_w + 12 + label_w + 8,
                max((tfont.getbbox(t)[2] for t in title.split("\n")), default=0) + 2 * pad,
                max((font.getbbox(t)[2] + bar_w + 12 for t, _ in extra), default=0) + 2 * pad)
    height = pad + title_h + bar_h + size + extra_h + pad
    img = Image.new("RGBA", (width, height), (255, 255, 255, 230))
    draw = ImageDraw.Draw(img)
    for i, line in enumerate(title.split("\n")):
        draw.text((pad, pad + i * int(size * 1.6)), line, font=tfont, fill=(20, 20, 20, 255))
    top = pad + title_h + size // 2
    values = hi - (hi - lo) * (np.arange(bar_h) + 0.5) / bar_h
    rgb = np.asarray(rgb_of(values), dtype=float)
    column = (np.clip(rgb, 0, 1) * 255).astype(np.uint8)
    strip = np.repeat(column[:, None, :], bar_w, axis=1)
    alpha = np.full(strip.shape[:2] + (1,), 255, dtype=np.uint8)
    img.paste(Image.fromarray(np.concatenate([strip, alpha], axis=2), "RGBA"), (pad, top))
    draw.rectangle([pad, top, pad + bar_w - 1, top + bar_h - 1], outline=(40, 40, 40, 255))
    for k, s in enumerate(labels):
        y = top + bar_h - 1 - round((bar_h - 1) * k / (ticks - 1))
        draw.line([pad + bar_w, y, pad + bar_w + 8, y], fill=(40, 40, 40, 255), width=2)
        draw.text((pad + bar_w + 12, y - size // 2 - 2), s, font=font, fill=(20, 20, 20, 255))
    y = top + bar_h + size // 2 + 4
    for text, col in extra:
        c = tuple(int(255 * v) for v in col[:3]) + (255,)
        draw.rectangle([pad, y, pad + bar_w - 1, y + size - 4], fill=c, outline=(40, 40, 40, 255))
        draw.text((pad + bar_w + 12, y - 4), text, font=font, fill=(20, 20, 20, 255))
        y += int(size * 1.5)
    return Picture(_png(img), width / height)
