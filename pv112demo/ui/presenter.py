"""What presentation mode draws over the window: the notes, the quit question, the black screen.

The state is :class:`pv112demo.ui.presentation.Presentation` (``state.presentation``); the
keys are the key table's (:mod:`pv112demo.ui.keys`). Drawn after every other window, so the
black screen covers them all (only the quit question stays above it).
"""

from __future__ import annotations

from collections.abc import Callable

from imgui_bundle import imgui

from pv112demo.i18n import N_, _
from pv112demo.ui import keys
from pv112demo.ui.layout import Rect
from pv112demo.ui.state import AppState

NOTES_TITLE = N_("Presenter notes")
QUIT_TITLE = N_("Quit?")
_FLAGS = (imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_saved_settings
          | imgui.WindowFlags_.no_move)


def push_size(pixels: float) -> None:
    """Push the interface's font at a size in pixels (ImGui scales a pushed size itself)."""
    imgui.push_font(None, pixels / max(imgui.get_style().font_scale_main, 1e-6))


def step_notes(state: AppState) -> str:
    """The shown step's presenter notes in the interface's language ("" without any)."""
    if state.lesson is None:
        return ""
    return state.lesson.steps[state.step].notes(state.lang)


def draw_notes(state: AppState, width: float, height: float, size: float) -> None:
    """The notes over the top of the window (Ctrl N), at the panel's text size."""
    text = step_notes(state) or _("This step has no presenter notes: a step file gives them "
                                  "as [step] notes = { cs = \"...\", en = \"...\" }.")
    imgui.set_next_window_pos(imgui.ImVec2(width * 0.2, 8.0), imgui.Cond_.always)
    imgui.set_next_window_size_constraints(imgui.ImVec2(width * 0.6, 0),
                                           imgui.ImVec2(width * 0.6, height * 0.6))
    push_size(size)
    title = _(NOTES_TITLE) + f" ({keys.label('notes', state.demo)})###notes"
    opened, keep = imgui.begin(title, True, _FLAGS | imgui.WindowFlags_.always_auto_resize)
    if opened:
        imgui.text_wrapped(text)
        lo, hi = imgui.get_window_pos(), imgui.get_window_size()
        state.frame.rects["notes"] = Rect(lo.x, lo.y, hi.x, hi.y)
    imgui.end()
    imgui.pop_font()
    if not keep:
        state.presentation.notes = False


def draw_quit(state: AppState, width: float, height: float,
              answer: Callable[[bool], None]) -> None:
    """The quit question in the middle of the window: Esc or Enter quits, anything else stays."""
    imgui.set_next_window_pos(imgui.ImVec2(width / 2, height / 2), imgui.Cond_.always,
                              imgui.ImVec2(0.5, 0.5))
    flags = _FLAGS | imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_title_bar
    imgui.set_next_window_focus()
    if imgui.begin("###quit", None, flags)[0]:
        imgui.text(_("Quit the tutor?"))
        if imgui.button(_("Quit (Esc, Enter)")):
            answer(True)
        imgui.same_line()
        if imgui.button(_("Stay (any other key)")):
            answer(False)
        lo, hi = imgui.get_window_pos(), imgui.get_window_size()
        state.frame.rects["quit"] = Rect(lo.x, lo.y, hi.x, hi.y)
    imgui.end()


def draw_black(width: float, height: float) -> None:
    """The black screen (B or "."), over every window."""
    imgui.get_foreground_draw_list().add_rect_filled(
        imgui.ImVec2(0.0, 0.0), imgui.ImVec2(width, height),
        imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 1.0)))


def draw_presentation(state: AppState, width: float, height: float, panel_size: float,
                      answer: Callable[[bool], None]) -> None:
    """Whatever presentation mode shows over the window this frame."""
    p = state.presentation
    if p.notes:
        draw_notes(state, width, height, panel_size)
    if p.black:
        draw_black(width, height)
    if p.confirm_quit:
        draw_quit(state, width, height, answer)
