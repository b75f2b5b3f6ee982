"""Drawing the command manipulation window with ImGui (the text itself is in commands.py).

Fixed text white, values green, the held value red, comments grey, the description line
yellow at the bottom, as the tutors. The font shrinks so the longest line always fits.
"""

from __future__ import annotations

from collections.abc import Callable

from imgui_bundle import imgui

from pv112demo.ui import keys
from pv112demo.ui.commands import PAGE_TITLES, PAGES, Cell, CommandText
from pv112demo.ui.layout import Rect
from pv112demo.ui.state import AppState, Held

WHITE = (1.0, 1.0, 1.0, 1.0)
GREEN = (0.25, 1.0, 0.55, 1.0)
GREEN_HOVER = (0.6, 1.0, 0.75, 1.0)
RED = (1.0, 0.25, 0.25, 1.0)
GREY = (0.6, 0.6, 0.6, 1.0)
YELLOW = (1.0, 1.0, 0.2, 1.0)

LARGE, SMALL = 20.0, 13.0


def _u32(rgba: tuple[float, ...]) -> int:
    return imgui.color_convert_float4_to_u32(imgui.ImVec4(*rgba))


def _font_sizes(state: AppState, text: CommandText, width: float,
                font: imgui.ImFont | None) -> tuple[float, float]:
    """Font sizes that make the longest line fit the window's width (kept with the text)."""
    scale = state.ui_scale
    key = ("font_sizes", width, scale, id(font))
    if key in text.memo:
        return text.memo[key]
    widest = 1.0
    for line, plain in zip(text.lines, text.line_texts):
        base = LARGE if line.size == "large" else SMALL
        imgui.push_font(font, base * scale)
        widest = max(widest, imgui.calc_text_size(plain).x / (base * scale))
        imgui.pop_font()
    fit = 0.97 * width / widest  # the largest font size at which the widest line fits
    large = min(LARGE * scale, fit)
    text.memo[key] = large, min(SMALL * scale, large * SMALL / LARGE * 1.15)
    return text.memo[key]


def _cell(state: AppState, cell: Cell, rects: dict[str, Rect], text: str) -> str | None:
    """One number (``text`` as it reads): drag it, double-click to type it.

    Returns its description while held.
    """
    io = imgui.get_io()
    scene = state.scene
    if state.editing == cell.key:
        first = state.edit_text is None
        if first:
            state.edit_text = text
        imgui.set_next_item_width(imgui.calc_text_size(text).x + 40 * state.ui_scale)
        if first:
            imgui.set_keyboard_focus_here()
        flags = imgui.InputTextFlags_.auto_select_all | imgui.InputTextFlags_.chars_scientific
        _, state.edit_text = imgui.input_text(f"##edit{cell.key}", state.edit_text, flags)
        # Enter (or a click elsewhere) takes the number, Esc leaves the value as it was.
        if imgui.is_item_deactivated():
            if not imgui.is_key_pressed(imgui.Key.escape):
                try:
                    state.apply(cell, float(state.edit_text))
                except ValueError:
                    state.message = f"not a number: {state.edit_text!r}"
            state.editing = None
            state.edit_text = None
        return cell.doc
    pos = imgui.get_cursor_screen_pos()
    size = imgui.calc_text_size(text)
    imgui.invisible_button(f"##{cell.key}", imgui.ImVec2(max(size.x, 1.0), max(size.y, 1.0)))
    rects[cell.key] = Rect(pos.x, pos.y, size.x, size.y)
    held = state.held is not None and state.held.key == cell.key
    if imgui.is_item_activated():
        state.held = Held(cell.key, cell.get(scene), io.mouse_pos.y)
        held = True
    if held and imgui.is_item_active():
        state.apply(cell, cell.drag_value(state.held.start_value,
                                          state.held.start_y - io.mouse_pos.y))
        text = cell.text(scene)
    if imgui.is_item_deactivated() and held:
        state.held = None
    if imgui.is_item_hovered() and imgui.is_mouse_double_clicked(0):
        state.held = None
        state.editing = cell.key
    color = RED if held else (GREEN_HOVER if imgui.is_item_hovered() else GREEN)
    imgui.get_window_draw_list().add_text(pos, _u32(color), text)
    if imgui.is_item_hovered() and not held:
        imgui.set_tooltip(f"{cell.doc}\n(drag up/down: {cell.step:g} per pixel, "
                          f"{cell.low:g}..{cell.high:g}; double-click to type)")
    return cell.doc if held else None


def draw_command_window(state: AppState, rects: dict[str, Rect],
                        font: imgui.ImFont | None = None) -> None:
    """The window's contents: every line, then the description line at the bottom.

    Args:
        state: The app state (the scene the cells edit).
        rects: Filled with each cell's screen rectangle (tests click them).
        font: The (monospaced) font for the code; None for ImGui's current one.
    """
    text = state.command_window_text()
    lines = text.lines
    avail = imgui.get_content_region_avail()
    large, small = _font_sizes(state, text, avail.x, font)
    description = None
    for n, line in enumerate(lines):
        size = large if line.size == "large" else small
        # A little air between a block of calls and the next declarations (the tutors' look).
        if n and line.size == "large" and lines[n - 1].size == "small":
            imgui.dummy(imgui.ImVec2(1, large * 0.6))
        imgui.push_font(font, size)
        for k, token in enumerate(line.tokens):
            if k:
                imgui.same_line(0, 0)
            if isinstance(token, str):
                imgui.text_colored(imgui.ImVec4(*(GREY if line.comment else WHITE)), token)
            else:
                description = _cell(state, token, rects, text.texts[token.key]) or description
        imgui.pop_font()
    # The description line sits at the bottom of the window.
    imgui.push_font(None, small * 1.3)
    bottom = imgui.get_window_pos().y + imgui.get_window_size().y - \
        imgui.get_text_line_height_with_spacing() - imgui.get_style().window_padding.y
    if imgui.get_cursor_screen_pos().y < bottom:
        imgui.set_cursor_screen_pos(imgui.ImVec2(imgui.get_cursor_screen_pos().x, bottom))
    imgui.text_colored(imgui.ImVec4(*YELLOW), state.describe(description))
    imgui.pop_font()


def command_window_menu(state: AppState, run: Callable[[str], None]) -> None:
    """The command window's right-click menu: pages or swap, copy the code, reset, quit."""
    if not imgui.begin_popup_context_window("menu_commands"):
        return
    if state.demo == "material":
        for page in PAGES:
            action = f"page_{page}"
            if imgui.menu_item(PAGE_TITLES[page], keys.label(action, state.demo),
                               state.page == page)[0]:
                run(action)
    elif imgui.menu_item("swap gluLookAt / glLightfv", keys.label("swap", state.demo),
                         False)[0]:
        run("swap")
    for action, title in (("copy_code", "copy the code"), ("reset", "reset"), ("quit", "quit")):
        if imgui.menu_item(title, keys.label(action, state.demo), False)[0]:
            run(action)
    imgui.end_popup()
