"""Text sizes measured in a screenshot's pixels: how tall the ink of the letters is.

The window's text is found where the frame says it drew it (``state.frame.rects``), and its
ink told from the background by colour; a line is a run of rows with ink; a glyph a run of
columns with ink in that line. What is measured:

- :func:`cap_height`: the first glyph of the first line (a caption starts with a capital):
  its ink's height, the capital's cap height.
- :func:`digit_height`: the most common glyph height of a line of numbers (digits share one
  height; points, commas and minus signs are lower, parentheses taller and fewer).

A font's size follows from a measured height by the font's own ratios
(:mod:`pv112demo.ui.presentation`), read from its files' metrics.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from pv112demo.ui.layout import Rect


def crop(image: np.ndarray, rect: Rect) -> np.ndarray:
    """The pixels of ``rect`` (window coordinates), RGB as int."""
    x0, y0 = max(0, int(round(rect.x))), max(0, int(round(rect.y)))
    x1, y1 = int(round(rect.x + rect.w)), int(round(rect.y + rect.h))
    return image[y0:y1, x0:x1, :3].astype(int)


def light(rgb: np.ndarray, threshold: int = 150) -> np.ndarray:
    """Ink that is light on a dark background (white, yellow or grey text)."""
    return rgb.max(axis=2) >= threshold


def green(rgb: np.ndarray) -> np.ndarray:
    """The command window's numbers: green (0.25, 1.0, 0.55), also when hovered."""
    return (rgb[..., 1] >= 150) & (rgb[..., 0] < rgb[..., 1] - 60)


def runs(flags: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) of each run of True."""
    out, start = [], None
    for i, f in enumerate(list(flags) + [False]):
        if f and start is None:
            start = i
        elif not f and start is not None:
            out.append((start, i - 1))
            start = None
    return out


def lines(mask: np.ndarray) -> list[tuple[int, int]]:
    """The text lines of an ink mask: runs of rows with ink."""
    return runs(mask.any(axis=1))


def glyphs(mask: np.ndarray) -> list[int]:
    """The ink height of each glyph (a run of columns with ink) of a one-line mask."""
    heights = []
    for a, b in runs(mask.any(axis=0)):
        rows = np.nonzero(mask[:, a:b + 1].any(axis=1))[0]
        heights.append(int(rows[-1] - rows[0] + 1))
    return heights


def first_line(mask: np.ndarray) -> np.ndarray:
    """The first text line of a mask (empty if there is no ink)."""
    found = lines(mask)
    if not found:
        return mask[:0]
    a, b = found[0]
    return mask[a:b + 1]


def cap_height(image: np.ndarray, rect: Rect, ink=light) -> int:
    """The height of the first glyph of the first line in ``rect`` (0: no ink)."""
    heights = glyphs(first_line(ink(crop(image, rect))))
    return heights[0] if heights else 0


def digit_height(image: np.ndarray, rect: Rect, ink=light) -> int:
    """The most common glyph height of the first line in ``rect`` (0: no ink).

    Among glyphs at least half as tall as the tallest: digits, not points and commas.
    """
    heights = glyphs(first_line(ink(crop(image, rect))))
    if not heights:
        return 0
    tall = [h for h in heights if h >= 0.5 * max(heights)]
    return Counter(tall).most_common(1)[0][0]
