"""Tooltips that wait and stay out of the way: after a delay, inside the window they explain.

ImGui's own tooltips follow the mouse and flip to whichever side has room, which on a
projector puts them over the 3D views the room is looking at. These are placed by hand in
the window that holds the item (the panel, the command window, the Explain window): below the
item if it fits there, else above it, as wide as that window, never outside it. The 3D views
show no tooltips at all; what a view does goes to the command window's description line.

The delay is ImGui's (``style.hover_delay_normal`` with the mouse at rest, set by
:func:`configure`).
"""

from __future__ import annotations

from collections.abc import Callable

from imgui_bundle import imgui

#: Seconds the mouse must rest on an item before its tooltip shows.
DELAY = 0.6
GAP = 4.0


def configure(style: imgui.Style) -> None:
    """Tooltips for the mouse only after it rests DELAY seconds on an item."""
    style.hover_delay_normal = DELAY
    style.hover_stationary_delay = 0.25
    style.hover_flags_for_tooltip_mouse = (imgui.HoveredFlags_.stationary
                                           | imgui.HoveredFlags_.delay_normal
                                           | imgui.HoveredFlags_.allow_when_disabled)


def tip(text: str | Callable[[], str]) -> None:
    """The last item's tooltip, once the mouse has rested on it (see the module's text).

    ``text`` may be a function that makes it: called only when the tooltip shows (a panel
    asks for dozens of tooltips a frame and shows at most one; formatting every exact value
    each frame was a visible share of a frame's time).
    """
    if text and imgui.is_item_hovered(imgui.HoveredFlags_.for_tooltip):
        text = text() if callable(text) else text
        if text:
            show(text)


def show(text: str) -> None:
    """A tooltip for the last item now, inside the current window (below or above it)."""
    pos, size = imgui.get_window_pos(), imgui.get_window_size()
    lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    style = imgui.get_style()
    pad = style.window_padding
    width = max(40.0, size.x - 2 * GAP)
    wrap = width - 2 * pad.x
    height = imgui.calc_text_size(text, False, wrap).y + 2 * pad.y
    below, above = pos.y + size.y - hi.y, lo.y - pos.y
    if height + GAP <= below or below >= above:
        at, pivot = imgui.ImVec2(pos.x + GAP, hi.y + GAP), imgui.ImVec2(0.0, 0.0)
    else:
        at, pivot = imgui.ImVec2(pos.x + GAP, lo.y - GAP), imgui.ImVec2(0.0, 1.0)
    imgui.set_next_window_pos(at, imgui.Cond_.always, pivot)
    imgui.set_next_window_size_constraints(imgui.ImVec2(0.0, 0.0), imgui.ImVec2(width, 1e6))
    if imgui.begin_tooltip():
        imgui.push_text_wrap_pos(wrap)
        imgui.text_unformatted(text)
        imgui.pop_text_wrap_pos()
        imgui.end_tooltip()
