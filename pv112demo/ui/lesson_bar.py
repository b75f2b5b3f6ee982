"""The lesson's bar along the bottom of the window: the step indicator and the caption.

The caption is the step file's own text in the state's language (``state.lang``), at the
caption's size (``state.frame.sizes``: in presentation mode large enough for the back of a
hall, :mod:`pv112demo.ui.presentation`); above it one line says which step of how many, its
title, its slide, a step number being typed, the keys that step (not "next" on the last step
nor "back" on the first) and, presenting, the time since the start.

:data:`TEXT` holds every word this bar and the lesson's grid add to the window (English, one
place, for the interface's catalogue); the captions and titles come from the lesson.
"""

from __future__ import annotations

from imgui_bundle import imgui

from pv112demo.i18n import N_, _
from pv112demo.ui import keys
from pv112demo.ui.layout import Rect
from pv112demo.ui.presenter import push_size
from pv112demo.ui.state import AppState

#: The words of the bar (and the material grid's tooltip), English, as format strings.
TEXT = {
    "step": N_("step {n} / {count}"),
    "slide": N_("slide {slide}"),
    "next": N_("{key}: next"),
    "previous": N_("{key}: back"),
    "reset": N_("{key}: restore the step"),
    "jump": N_("go to step {n}: {key}"),
    "take": N_("click: take this material (r: back to the table)"),
}
ACCENT = imgui.ImVec4(0.45, 0.75, 1.0, 1.0)
HEADING = imgui.ImVec4(0.95, 0.85, 0.45, 1.0)
GREY = imgui.ImVec4(0.6, 0.6, 0.6, 1.0)
BACKGROUND = imgui.ImVec4(0.09, 0.09, 0.11, 1.0)


def bar_height(state: AppState, width: float) -> float:
    """How tall the bar must be at ``width`` to show the whole caption (0 without a lesson)."""
    if state.lesson is None:
        return 0.0
    style = imgui.get_style()
    sizes = state.frame.sizes
    step = state.lesson.steps[state.step]
    push_size(sizes.caption)
    text = imgui.calc_text_size(step.caption(state.lang), False,
                                width - 2 * style.window_padding.x)
    imgui.pop_font()
    push_size(sizes.step)
    line = imgui.get_text_line_height()
    imgui.pop_font()
    return 2 * style.window_padding.y + line + style.item_spacing.y + text.y + 1.0


def indicator(state: AppState) -> str:
    """"step 3 / 24", the step's place in the lesson."""
    return _(TEXT["step"]).format(n=state.step + 1, count=len(state.lesson.steps))


def hint(state: AppState) -> str:
    """The keys of the step line: next (not on the last step), back (not on the first), r."""
    demo, last = state.demo, len(state.lesson.steps) - 1
    parts = []
    if state.step < last:
        parts.append(_(TEXT["next"]).format(key=keys.label("step_next", demo)))
    if state.step > 0:
        parts.append(_(TEXT["previous"]).format(key=keys.label("step_previous", demo)))
    parts.append(_(TEXT["reset"]).format(key=keys.label("reset", demo)))
    return "   ".join(parts)


def draw_bar(state: AppState, rect: Rect) -> None:
    """The bar's window at ``rect``: the indicator, title, slide and keys, then the caption."""
    step = state.lesson.steps[state.step]
    p, sizes = state.presentation, state.frame.sizes
    state.frame.rects["lesson.bar"] = rect
    imgui.set_next_window_pos(imgui.ImVec2(rect.x, rect.y))
    imgui.set_next_window_size(imgui.ImVec2(rect.w, rect.h))
    imgui.push_style_color(imgui.Col_.window_bg, BACKGROUND)
    flags = (imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.no_move
             | imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_focus_on_appearing)
    if imgui.begin("###lesson", None, flags)[0]:
        push_size(sizes.step)
        pos = imgui.get_cursor_screen_pos()
        imgui.text_colored(ACCENT, indicator(state))
        state.frame.rects["lesson.step"] = Rect(pos.x, pos.y, *imgui.get_item_rect_size())
        imgui.same_line()
        imgui.text_colored(HEADING, step.title(state.lang))
        if step.table.slide is not None:
            imgui.same_line()
            imgui.text_colored(GREY, _(TEXT["slide"]).format(slide=step.table.slide))
        if p.jump:
            imgui.same_line()
            imgui.text_colored(ACCENT, _(TEXT["jump"]).format(
                n=p.jump, key=keys.label("jump_go", state.demo, lesson=True)))
            state.frame.rects["lesson.jump"] = Rect(*imgui.get_item_rect_min(),
                                                    *imgui.get_item_rect_size())
        right_text = hint(state)
        if p.on:
            right_text += "   " + p.clock_text()
        imgui.same_line()
        x = imgui.get_cursor_pos_x()
        right = x + imgui.get_content_region_avail().x - imgui.calc_text_size(right_text).x
        if x + imgui.get_style().item_spacing.x < right:
            imgui.set_cursor_pos_x(right)  # room for the hint on the right; else left out
            imgui.text_colored(GREY, right_text)
            state.frame.rects["lesson.keys"] = Rect(*imgui.get_item_rect_min(),
                                                    *imgui.get_item_rect_size())
        else:
            imgui.new_line()
        imgui.pop_font()
        push_size(sizes.caption)
        pos = imgui.get_cursor_screen_pos()
        imgui.text_wrapped(step.caption(state.lang))
        state.frame.rects["lesson.caption"] = Rect(pos.x, pos.y, rect.w,
                                                   imgui.get_item_rect_size().y)
        imgui.pop_font()
    imgui.end()
    imgui.pop_style_color()
