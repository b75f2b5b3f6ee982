"""Where each part of the window goes, as the tutors arrange them, following the window size.

Light & Material: screen view top-left, world view bottom-left, command window to their right.
Light Positioning: world view top-left, screen view top-right, command window below. The
panel of sliders takes a column on the right (hidden with ``p``). The compare layout puts
``count`` screen views ("view0", "view1", ...) in a row, the command window below them. In probe
mode the Explain window ("explain") takes the command window's place.
"""

from __future__ import annotations

from dataclasses import dataclass

GAP = 6.0
PANEL_WIDTH = 360.0


@dataclass(frozen=True)
class Rect:
    """A rectangle in window coordinates (origin top-left)."""

    x: float
    y: float
    w: float
    h: float

    def contains(self, px: float, py: float) -> bool:
        """Whether the point is inside."""
        return self.x <= px < self.x + self.w and self.y <= py < self.y + self.h


def layout(demo: str, width: float, height: float, scale: float = 1.0,
           panel: bool = True, explain: bool = False) -> dict[str, Rect]:
    """The rectangles of "screen", "world", "commands" (or "explain") and (if shown) "panel"."""
    g = GAP * scale
    pw = min(PANEL_WIDTH * scale, width * 0.45) if panel else 0.0
    left_w = max(1.0, width - pw - (g if panel else 0.0))
    rects: dict[str, Rect] = {}
    if panel:
        rects["panel"] = Rect(width - pw, 0.0, pw, height)
    if demo == "position":
        view_w = (left_w - 3 * g) / 2
        view_h = min(view_w, (height - 3 * g) * 0.55)
        rects["world"] = Rect(g, g, view_w, view_h)
        rects["screen"] = Rect(2 * g + view_w, g, view_w, view_h)
        rects["commands"] = Rect(g, 2 * g + view_h, left_w - 2 * g, height - view_h - 3 * g)
    else:
        view_h = (height - 3 * g) / 2
        view_w = min(view_h * 1.05, (left_w - 3 * g) * 0.45)
        rects["screen"] = Rect(g, g, view_w, view_h)
        rects["world"] = Rect(g, 2 * g + view_h, view_w, view_h)
        rects["commands"] = Rect(2 * g + view_w, g, left_w - view_w - 3 * g, height - 2 * g)
    if explain:
        rects["explain"] = rects.pop("commands")
    return rects


def compare_layout(count: int, width: float, height: float, scale: float = 1.0,
                   panel: bool = True) -> dict[str, Rect]:
    """The rectangles of "view0".."view{count-1}", "commands" and (if shown) "panel"."""
    g = GAP * scale
    pw = min(PANEL_WIDTH * scale, width * 0.45) if panel else 0.0
    left_w = max(1.0, width - pw - (g if panel else 0.0))
    rects: dict[str, Rect] = {}
    if panel:
        rects["panel"] = Rect(width - pw, 0.0, pw, height)
    view_w = max(1.0, (left_w - (count + 1) * g) / count)
    # Square-ish panels, but the command window keeps at least a quarter of the height.
    view_h = max(1.0, min(view_w * 1.1, (height - 3 * g) * 0.75))
    for k in range(count):
        rects[f"view{k}"] = Rect(g + k * (view_w + g), g, view_w, view_h)
    rects["commands"] = Rect(g, 2 * g + view_h, left_w - 2 * g, max(1.0, height - view_h - 3 * g))
    return rects
