"""Where each part of the window goes: the views take the space, whatever the window's size.

Both tutors put their two views side by side at the top (Light Positioning: world view left,
screen view right, as the tutor; Light & Material: screen view left, world view right) and the
command window below them, across; the panel of sliders takes a column on the right (hidden
with ``p``). The views get at least :data:`VIEW_SHARE` of the window's area at every size and UI
scale, so on a projector the pictures are what the room sees; the command window's text is
sized to fill what is left (:mod:`pv112demo.ui.command_window`). The panel grows with the UI
scale up to :data:`PANEL_SHARE` of the width and scrolls beyond that.

In probe mode the Explain window ("explain") takes the column of the view beside the screen
view, down to the bottom, and that view moves below the screen view: the screen view, where
one clicks, stays where it was. The compare layout puts ``count`` screen views ("view0",
"view1", ...) in a row, the command window below them.

``bottom`` keeps a strip of that height free at the bottom of the window (a caption bar).
``commands_min`` is the height the command window's text needs at its least size (in front of
a class it is large, :mod:`pv112demo.ui.presentation`): the views give it that much, down to
their share of the area and :data:`VIEW_FLOOR` of the height; without it the code would be
fitted into what the views leave, and shrink as the UI scale (the panel's width, the
caption's height) grows.
``panel_text`` is the panel's text size against the interface's (its width grows with it);
``commands_width`` the width the command window's text needs at its least size: the panel
gives it that, down to :data:`PANEL_FLOOR` of the window's width.
``commands_floor`` is the height the code needs at the size it has at UI scale 1 (a larger
UI never makes it smaller): the views give that even below their share of the area, down to
:data:`VIEW_FLOOR` of the height (at 1280x720, UI scale 2, in a lesson, the code's digits
were 4 pixels tall: the caption, the panel and the views' half left it 115 pixels).
"""

from __future__ import annotations

from dataclasses import dataclass

GAP = 6.0
PANEL_WIDTH = 340.0
#: The panel's largest share of the window's width (at a large UI scale).
PANEL_SHARE = 0.27
#: ... and the least share it keeps when the command window needs the width.
PANEL_FLOOR = 0.15
#: The screen view's share of the views' row (what the room looks at; wide enough that the
#: tutor's scenes are whole in it at every size).
SCREEN_SHARE = 0.55
#: ... and at least this many times as wide as it is tall (while the world view keeps 35%).
SCREEN_MIN_ASPECT = 0.96
#: The views' smallest share of the window's area.
VIEW_SHARE = 0.505
#: Square views, unless that takes more than this share of the height (the command window
#: keeps the rest) or VIEW_SHARE needs them taller.
VIEW_HEIGHT_SHARE = 0.66
#: The views' least share of the height left by a caption bar, whatever the code needs.
VIEW_FLOOR = 0.4
#: The lesson bar's largest share of the window's height when a larger UI scale enlarges
#: its text (its text shrinks back toward its size at UI scale 1 to keep it so).
BAR_SHARE = 0.2
#: ... and its largest share whatever the caption's own scale asks.
BAR_MOST = 0.4
#: In probe mode, the view below the screen view keeps at least this share of the height.
BELOW_SHARE = 0.36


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

    def inside(self, other: Rect, slack: float = 0.5) -> bool:
        """Whether this rectangle lies within ``other`` (``slack`` pixels of rounding)."""
        return (self.x >= other.x - slack and self.y >= other.y - slack
                and self.x + self.w <= other.x + other.w + slack
                and self.y + self.h <= other.y + other.h + slack)

    @property
    def area(self) -> float:
        """Width times height."""
        return self.w * self.h


def panel_width(width: float, scale: float = 1.0) -> float:
    """The panel's width for a window ``width`` wide at a UI scale."""
    return min(PANEL_WIDTH * scale, PANEL_SHARE * width)


def _frame(width: float, height: float, scale: float, panel: bool,
           bottom: float, panel_text: float = 1.0,
           commands_width: float = 0.0) -> tuple[dict[str, Rect], float, float, float]:
    """The panel's rectangle (if shown), the gap, the width and height left for the rest."""
    g = GAP * min(scale, 2.0)
    pw = panel_width(width, scale * panel_text) if panel else 0.0
    if panel and commands_width > 0.0:
        pw = min(pw, max(PANEL_FLOOR * width, width - commands_width - 3 * g))
    rects: dict[str, Rect] = {}
    usable_h = max(1.0, height - bottom)
    if panel:
        rects["panel"] = Rect(width - pw, 0.0, pw, usable_h)
    left_w = max(1.0, width - pw - (g if panel else 0.0))
    return rects, g, left_w, usable_h


def _views_height(count: int, view_w: float, width: float, height: float, usable_h: float,
                  g: float, square: float, commands_min: float = 0.0,
                  commands_floor: float = 0.0) -> float:
    """Views ``view_w`` wide: ``square`` times as tall, or taller to reach VIEW_SHARE.

    Never so tall that the command window gets less than ``commands_min``, unless the views
    would lose their share of the area, nor less than ``commands_floor``, unless they would
    get less than VIEW_FLOOR of the height.
    """
    needed = VIEW_SHARE * width * height / max(count * view_w, 1.0)
    top = max(1.0, usable_h - 3 * g - 1.0)
    if commands_min > 0.0:  # the code's room, unless the views would lose their share
        top = min(top, max(needed, VIEW_FLOOR * usable_h, usable_h - 3 * g - commands_min))
    if commands_floor > 0.0:  # the code as large as at UI scale 1: the views give
        top = min(top, max(VIEW_FLOOR * usable_h, usable_h - 3 * g - commands_floor))
    ideal = min(view_w * square, usable_h * VIEW_HEIGHT_SHARE)
    return max(1.0, min(max(ideal, needed), top))


def layout(demo: str, width: float, height: float, scale: float = 1.0,
           panel: bool = True, explain: bool = False, bottom: float = 0.0,
           commands_min: float = 0.0, panel_text: float = 1.0,
           commands_width: float = 0.0, commands_floor: float = 0.0,
           code_below: bool = False) -> dict[str, Rect]:
    """The rectangles of "screen", "world", "commands" (or "explain") and (if shown) "panel".

    ``code_below`` with ``explain``: the command window (its modern form, whose shader the
    Explain window's rows highlight) goes below the screen view instead of the world view.
    """
    rects, g, left_w, usable_h = _frame(width, height, scale, panel, bottom, panel_text,
                                        0.0 if explain else commands_width)
    row = max(2.0, left_w - 3 * g)
    view_h = _views_height(2, row / 2, width, height, usable_h, g, 1.0,
                           0.0 if explain else commands_min,
                           0.0 if explain else commands_floor)
    # the screen view not much narrower than it is tall: a portrait view would cut the model
    # at its sides (gluPerspective's fovy is vertical)
    screen_w = max(row * SCREEN_SHARE, min(SCREEN_MIN_ASPECT * view_h, row * 0.65))
    widths = {"screen": screen_w, "world": row - screen_w}
    first, second = ("world", "screen") if demo == "position" else ("screen", "world")
    rects[first] = Rect(g, g, widths[first], view_h)
    rects[second] = Rect(2 * g + widths[first], g, widths[second], view_h)
    below = max(1.0, usable_h - view_h - 3 * g)
    rects["commands"] = Rect(g, 2 * g + view_h, left_w - 2 * g, below)
    if explain:
        # The screen view stays put (one clicks in it); the other view goes below it and the
        # Explain window takes that view's column, down to the bottom.
        # The view below keeps a pane of its own (BELOW_SHARE of the height), whatever the
        # UI scale and the caption take.
        screen, world = rects["screen"], rects["world"]
        del rects["commands"]
        rects["explain"] = Rect(world.x, g, world.w, usable_h - 2 * g)
        column = max(2.0, usable_h - 3 * g)
        screen_h = min(screen.h, column * (1.0 - BELOW_SHARE))
        rects["screen"] = Rect(screen.x, screen.y, screen.w, screen_h)
        if code_below:
            del rects["world"]
        rects["commands" if code_below else "world"] = Rect(
            screen.x, screen.y + screen_h + g, screen.w, max(1.0, column - screen_h))
    return rects


def compare_layout(count: int, width: float, height: float, scale: float = 1.0,
                   panel: bool = True, bottom: float = 0.0, commands_min: float = 0.0,
                   panel_text: float = 1.0, commands_width: float = 0.0,
                   commands_floor: float = 0.0) -> dict[str, Rect]:
    """The rectangles of "view0".."view{count-1}", "commands" and (if shown) "panel"."""
    rects, g, left_w, usable_h = _frame(width, height, scale, panel, bottom, panel_text,
                                        commands_width)
    view_w = max(1.0, (left_w - (count + 1) * g) / count)
    view_h = _views_height(count, view_w, width, height, usable_h, g, 1.1, commands_min,
                           commands_floor)
    for k in range(count):
        rects[f"view{k}"] = Rect(g + k * (view_w + g), g, view_w, view_h)
    rects["commands"] = Rect(g, 2 * g + view_h, left_w - 2 * g,
                             max(1.0, usable_h - view_h - 3 * g))
    return rects


#: A comparison of more panels than this is laid out as a grid (slide 18's material table).
ROW_MAX = 4


def grid_layout(count: int, width: float, height: float, scale: float = 1.0,
                panel: bool = True, bottom: float = 0.0, commands_min: float = 0.0,
                panel_text: float = 1.0, commands_width: float = 0.0,
                commands_floor: float = 0.0) -> dict[str, Rect]:
    """The rectangles of "view0".."view{count-1}" in a grid and (if shown) "panel".

    The grid's columns are chosen so that the cells are as large as they can be; there is
    no command window (a cell shown alone is one click away).
    """
    rects, g, left_w, usable_h = _frame(width, height, scale, panel, bottom, panel_text)

    def cell(cols: int) -> tuple[float, float]:
        rows = -(-count // cols)
        return (max(1.0, (left_w - (cols + 1) * g) / cols),
                max(1.0, (usable_h - (rows + 1) * g) / rows))

    cols = max(range(1, count + 1), key=lambda c: min(cell(c)))
    w, h = cell(cols)
    for k in range(count):
        row, col = divmod(k, cols)
        rects[f"view{k}"] = Rect(g + col * (w + g), g + row * (h + g), w, h)
    return rects


#: The lab's editor's share of the width left of the panel (the code wants ~60 columns).
LAB_EDITOR_SHARE = 0.47
#: The lab's views' share of the height at most (the task and the battery keep the rest).
LAB_VIEWS_SHARE = 0.5
#: Lines of text under each of the lab's views (what it is, the difference's legend).
LAB_CAPTION_LINES = 4.0
#: The lab's three views, by their rectangles' names.
LAB_VIEW_NAMES = ("labview0", "labview1", "labview2")


def lab_layout(width: float, height: float, scale: float = 1.0, panel: bool = True,
               explain: bool = False, bottom: float = 0.0,
               line_height: float = 21.0) -> dict[str, Rect]:
    """The shader lab's rectangles: the editor, the three views, the task, the panel.

    "editor" on the left; "labview0..2" (yours, the reference, the difference) in a row on
    the right with a caption under each; below them "exercise" (the task, the battery, the
    diagnosis) or, probing, "lab_explain"; "panel" if shown.

    ``line_height``: a line of text with its spacing at UI scale 1 (the captions').
    """
    rects, g, left_w, usable_h = _frame(width, height, scale, panel, bottom)
    editor_w = max(1.0, LAB_EDITOR_SHARE * left_w)
    rects["editor"] = Rect(g, g, editor_w, max(1.0, usable_h - 2 * g))
    x = 2 * g + editor_w
    right_w = max(3.0, left_w - editor_w - 3 * g)
    view_w = max(1.0, (right_w - 2 * g) / 3)
    caption = LAB_CAPTION_LINES * line_height * scale
    side = max(1.0, min(view_w, usable_h * LAB_VIEWS_SHARE - caption))
    for k, name in enumerate(LAB_VIEW_NAMES):
        rects[name] = Rect(x + k * (view_w + g), g, view_w, side + caption)
    top = 2 * g + side + caption
    rects["lab_explain" if explain else "exercise"] = Rect(
        x, top, right_w, max(1.0, usable_h - top - g))
    return rects
