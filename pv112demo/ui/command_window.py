"""Drawing the command manipulation window with ImGui (the text itself is in commands.py).

Fixed text white, values green, the held value red, comments grey, the description line
yellow at the bottom, as the tutors. The text grows with the window, as the tutor's does: the
font is the largest at which every line fits the window's width and all of them its height,
in one column or, when the window is wide and low, in two (the light block beside the page).

A number is dragged with the mouse held on it, as in the tutors; while it is held the window
asks for relative mouse motion (``state.frame.relative_drag``: the cursor hidden, its motion
unlimited, as Blender does), so a drag does not stop at the edge of the screen.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

from imgui_bundle import imgui

from pv112demo.commands import COMMAND_PAGES, PAGE_TITLES, Cell, CommandText, Line
from pv112demo.i18n import _
from pv112demo.ui import keys, tooltips
from pv112demo.ui.flow import wrapped
from pv112demo.ui.layout import Rect
from pv112demo.ui.state import AppState, Held

WHITE = (1.0, 1.0, 1.0, 1.0)
GREEN = (0.25, 1.0, 0.55, 1.0)
GREEN_HOVER = (0.6, 1.0, 0.75, 1.0)
RED = (1.0, 0.25, 0.25, 1.0)
GREY = (0.6, 0.6, 0.6, 1.0)
YELLOW = (1.0, 1.0, 0.2, 1.0)

LARGE, SMALL = 20.0, 13.0
#: A call line's font against a declaration line's (the tutors' two sizes, a little closer).
SMALL_RATIO = SMALL / LARGE * 1.15
#: The description line's font against a call line's.
DESCRIPTION_RATIO = 1.3
#: Air between two groups of lines, in declaration-line heights.
BLOCK_GAP = 0.4
#: Pixels between two lines.
LINE_SPACING = 1.0
#: The largest declaration font, in multiples of LARGE x UI scale (a huge window, few lines).
MAX_GROWTH = 3.0
#: The share of a column's width the widest line may take.
FILL = 0.985


def push_pixels(font: imgui.ImFont | None, pixels: float) -> None:
    """Push a font at a size in pixels (ImGui scales a pushed size by the UI scale itself)."""
    imgui.push_font(font, pixels / max(imgui.get_style().font_scale_main, 1e-6))


def _u32(rgba: tuple[float, ...]) -> int:
    return imgui.color_convert_float4_to_u32(imgui.ImVec4(*rgba))


@dataclass(frozen=True)
class Fit:
    """How the text is laid out: the two font sizes and where the second column starts.

    Attributes:
        large: The declarations' font size.
        small: The calls' font size.
        split: The index of the first line of the second column (len(lines): one column).
        column_width: The width of a column.
    """

    large: float
    small: float
    split: int
    column_width: float


class _Shape(NamedTuple):
    """What the fitting reads of a line: its size and whether a group of lines starts there.

    With the lines' widths it decides the layout; a drag that changes a number's digits but
    not its width (a monospaced font) changes neither, so the fitting below is kept per
    shape and widths (``lru_cache``), not made again for every scene version.
    """

    size: str
    block: bool


def _shape(lines: Sequence[Line]) -> tuple[_Shape, ...]:
    return tuple(_Shape(line.size, line.block) for line in lines)


def _block_starts(lines: Sequence[Line | _Shape]) -> list[int]:
    """Indices where a group of lines begins: where a column may start."""
    return [n for n in range(1, len(lines)) if lines[n].block]


def _air(lines: list[Line], n: int) -> bool:
    """Whether a little air goes before line n: a new group (the tutors' look)."""
    return n > 0 and lines[n].block


def _height_units(lines: list[Line], spacing: float, large: float) -> float:
    """The height of ``lines`` at a declaration font of ``large`` (ImGui's line advance)."""
    h = 0.0
    for n, line in enumerate(lines):
        size = large if line.size == "large" else large * SMALL_RATIO
        h += size + spacing
        if _air(lines, n):
            h += large * BLOCK_GAP + spacing
    return h


def _largest(lines: list[Line], widths: list[float], width: float, height: float,
             spacing: float, cap: float) -> float:
    """The largest declaration font at which ``lines`` fit ``width`` x ``height``."""
    widest = max((w * (1.0 if line.size == "large" else SMALL_RATIO)
                  for line, w in zip(lines, widths)), default=1.0)
    by_width = FILL * width / max(widest, 1e-6)
    # the height is affine in the font size, h(f) = a f + b, the description line's included
    b = _height_units(lines, spacing, 0.0) + spacing
    a = _height_units(lines, spacing, 1.0) + SMALL_RATIO * DESCRIPTION_RATIO + spacing - b
    by_height = (height - b) / max(a, 1e-6)
    return max(1.0, min(by_width, by_height, cap))


def _text_height(lines: list[Line], spacing: float, large: float) -> float:
    """The height of ``lines`` and the description line below them at a declaration font."""
    return _height_units(lines, spacing, large) + large * SMALL_RATIO * DESCRIPTION_RATIO \
        + 2 * spacing


def least_height(lines: list[Line], widths: list[float], width: float, spacing: float,
                 scale: float, size: float, give: float = 0.9) -> float:
    """The least height in which ``lines`` fit ``width`` at a declaration font of ``size``.

    In one column, or in two split at a block boundary, where both halves fit their
    column's width at ``size`` or a little less (down to ``give`` of it: two columns read
    better than one as tall again); the lowest of those.
    """
    return _least_height(_shape(lines), tuple(widths), width, spacing, scale, size, give)


@lru_cache(maxsize=256)
def _least_height(lines: tuple[_Shape, ...], widths: tuple[float, ...], width: float,
                  spacing: float, scale: float, size: float, give: float) -> float:
    def widest(part: list[Line], part_widths: list[float]) -> float:
        return max((w * (1.0 if line.size == "large" else SMALL_RATIO)
                    for line, w in zip(part, part_widths)), default=1e-6)

    best = _text_height(lines, spacing, min(size, FILL * width / widest(lines, widths)))
    gap = 2.0 * spacing + LARGE * scale * 0.5
    column = (width - gap) / 2.0
    for split in _block_starts(lines):
        fits = FILL * column / max(widest(lines[:split], widths[:split]),
                                   widest(lines[split:], widths[split:]))
        if fits >= give * size:
            at = min(size, fits)
            best = min(best, max(_text_height(lines[:split], spacing, at),
                                 _text_height(lines[split:], spacing, at)))
    return best


def least_width(lines: list[Line], widths: list[float], spacing: float, scale: float,
                size: float) -> float:
    """The narrowest room in which ``lines`` read at a declaration font of ``size``.

    Two columns split at the block boundary that balances them best, else one column.
    """
    return _least_width(_shape(lines), tuple(widths), spacing, scale, size)


@lru_cache(maxsize=256)
def _least_width(lines: tuple[_Shape, ...], widths: tuple[float, ...], spacing: float,
                 scale: float, size: float) -> float:
    def widest(part: list[Line], part_widths: list[float]) -> float:
        return max((w * (1.0 if line.size == "large" else SMALL_RATIO)
                    for line, w in zip(part, part_widths)), default=0.0) * size / FILL

    one = widest(lines, widths)
    gap = 2.0 * spacing + LARGE * scale * 0.5
    best, best_height = one, _text_height(lines, spacing, size)
    for split in _block_starts(lines):
        h = max(_text_height(lines[:split], spacing, size),
                _text_height(lines[split:], spacing, size))
        if h < best_height:
            best = 2.0 * max(widest(lines[:split], widths[:split]),
                             widest(lines[split:], widths[split:])) + gap
            best_height = h
    return best


def fit_text(lines: list[Line], widths: list[float], width: float, height: float,
             spacing: float, scale: float) -> Fit:
    """The largest text that fits, in one column or split into two at a block boundary.

    Args:
        lines: The lines.
        widths: Each line's width at a font size of 1.
        width: The room across.
        height: The room down (for the lines and the description line below them).
        spacing: ImGui's item spacing between lines (pixels).
        scale: The UI scale (the cap on the size grows with it).
    """
    return _fit_text(_shape(lines), tuple(widths), width, height, spacing, scale)


@lru_cache(maxsize=256)
def _fit_text(lines: tuple[_Shape, ...], widths: tuple[float, ...], width: float,
              height: float, spacing: float, scale: float) -> Fit:
    cap = LARGE * scale * MAX_GROWTH
    best = Fit(_largest(lines, widths, width, height, spacing, cap), 0.0, len(lines), width)
    gap = 2.0 * spacing + LARGE * scale * 0.5
    column = (width - gap) / 2.0
    best_height = _text_height(lines, spacing, best.large)
    for split in _block_starts(lines):
        size = min(_largest(lines[:split], widths[:split], column, height, spacing, cap),
                   _largest(lines[split:], widths[split:], column, height, spacing, cap))
        tall = max(_text_height(lines[:split], spacing, size),
                   _text_height(lines[split:], spacing, size))
        if best.split == len(lines):
            better = size > best.large * 1.05  # two columns only where they read larger
        else:  # of two splits as large, the one whose taller column is lower (balanced)
            better = size > best.large * 1.01 or (size > best.large * 0.99
                                                   and tall < best_height)
        if better:
            best, best_height = Fit(size, 0.0, split, column), tall
    return Fit(best.large, best.large * SMALL_RATIO, best.split, best.column_width)


def _widths(state: AppState, text: CommandText, font: imgui.ImFont | None,
            size: float | None = None) -> list[float]:
    """Each line's width at font size 1, measured at ``size``, kept with the text.

    ``size`` None: the size it is usually drawn at. Measured at the size it will be drawn
    at where that matters: the font's advances are whole pixels, rounded up at some sizes
    (Inconsolata's 12.39 is 13 at 26 px), so a line's width at one size scaled to another may
    be short by up to a pixel a character.
    """
    base = LARGE * state.ui_scale if size is None else max(1.0, round(size, 2))
    key = ("widths", base, id(font))
    if key not in text.memo:
        push_pixels(font, base)
        text.memo[key] = [imgui.calc_text_size(plain).x / base for plain in text.line_texts]
        imgui.pop_font()
    return text.memo[key]


def _fit(state: AppState, text: CommandText, font: imgui.ImFont | None, width: float,
         height: float) -> Fit:
    """:func:`fit_text` for the window's room, kept with the text (made once per change).

    Fitted with the widths measured at the usual size, then again with those measured at
    the size found, until the widths it was fitted with are the ones it is drawn with.
    """
    key = ("fit", width, height, state.ui_scale, id(font))
    if key not in text.memo:
        fit = fit_text(text.lines, _widths(state, text, font), width, height, LINE_SPACING,
                       state.ui_scale)
        for _round in range(3):
            again = fit_text(text.lines, _widths(state, text, font, fit.large), width, height,
                             LINE_SPACING, state.ui_scale)
            done = abs(again.large - fit.large) < 0.01
            fit = again if again.large < fit.large or done else fit
            if done:
                break
        text.memo[key] = fit
    return text.memo[key]


def window_width(state: AppState, font: imgui.ImFont | None, size: float) -> float:
    """The command window's least width for its text at declaration font ``size``."""
    text = state.command_window_text()
    key = ("least_width", size, state.ui_scale, id(font))
    if key not in text.memo:
        text.memo[key] = least_width(text.lines, _widths(state, text, font, size),
                                     LINE_SPACING, state.ui_scale, size)
    return text.memo[key] + 2 * imgui.get_style().window_padding.x + 2.0


def fitted_size(state: AppState, font: imgui.ImFont | None, width: float,
                height: float) -> float:
    """The declaration font the command window's text gets in a window of that size.

    Its padding and the pixels kept spare are taken off, as when it is drawn.
    """
    style = imgui.get_style()
    text = state.command_window_text()
    return _fit(state, text, font, max(1.0, width - 2 * style.window_padding.x),
                max(1.0, height - style.window_padding.y - 4.0)).large


def window_height(state: AppState, font: imgui.ImFont | None, width: float,
                  size: float | None = None) -> float:
    """The command window's least height for its text at the code's least size.

    The least size is ``size``, else ``state.frame.sizes.code``; the layout gives the window
    this height.
    """
    text = state.command_window_text()
    style = imgui.get_style()
    inner = max(1.0, width - 2 * style.window_padding.x)
    size = state.frame.sizes.code if size is None else size
    key = ("least", inner, size, state.ui_scale, id(font))
    if key not in text.memo:
        text.memo[key] = least_height(text.lines, _widths(state, text, font, size), inner,
                                      LINE_SPACING, state.ui_scale, size)
    # the window's padding (half the style's, windows.py) and the few pixels kept spare
    return text.memo[key] + style.window_padding.y + 6.0


def _cell(state: AppState, cell: Cell, rects: dict[str, Rect], text: str) -> str | None:
    """One number (``text`` as it reads): drag it, double-click to type it.

    Returns its description while held.
    """
    io = imgui.get_io()
    scene = state.scene
    if state.editing == cell.key:
        first = state.edit_text is None
        if first:
            state.edit_text = cell.exact(scene)
        imgui.set_next_item_width(imgui.calc_text_size(state.edit_text).x
                                  + 40 * state.ui_scale)
        if first:
            imgui.set_keyboard_focus_here()
        flags = imgui.InputTextFlags_.auto_select_all | imgui.InputTextFlags_.chars_scientific
        _changed, state.edit_text = imgui.input_text(f"##edit{cell.key}", state.edit_text, flags)
        # Enter (or a click elsewhere) takes the number, Esc leaves the value as it was.
        if imgui.is_item_deactivated():
            if not imgui.is_key_pressed(imgui.Key.escape):
                try:
                    state.apply(cell, float(state.edit_text))
                except ValueError:
                    state.message = _("not a number: {text}").format(text=repr(state.edit_text))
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
        state.frame.relative_drag = True  # the drag goes on past the screen's edge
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
    if not held:
        tooltips.tip(lambda: _("{doc}\nexact value: {exact}\n(drag up/down: {step} per pixel, "
                               "{low}..{high}; double-click to type)").format(
            doc=cell.doc, exact=cell.exact(scene), step=f"{cell.step:g}",
            low=f"{cell.low:g}", high=f"{cell.high:g}"))
    return cell.doc if held else None


def _line(state: AppState, line: Line, size: float, font: imgui.ImFont | None,
          rects: dict[str, Rect], texts: dict[str, str]) -> str | None:
    """One line of text and cells; the held cell's description, if it is on this line.

    ``texts``: each cell's text, made once per change of the scene.
    """
    description = None
    push_pixels(font, size)
    for k, token in enumerate(line.tokens):
        if k:
            imgui.same_line(0, 0)
        if isinstance(token, str):
            imgui.text_colored(imgui.ImVec4(*(GREY if line.comment else WHITE)), token)
        else:
            description = _cell(state, token, rects, texts[token.key]) or description
    imgui.pop_font()
    return description


def draw_command_window(state: AppState, rects: dict[str, Rect],
                        font: imgui.ImFont | None = None, title: str = "",
                        least: float = 0.0) -> Fit:
    """The window's contents: every line, then the description line at the bottom.

    Args:
        state: The app state (the scene the cells edit).
        rects: Filled with each cell's screen rectangle (tests click them).
        font: The (monospaced) font for the code; None for ImGui's current one.
        title: The window's name, at the right end of the description line (the window has
            no title bar: on a projector every line of its height is the text's).
        least: The smallest declaration font (pixels): a longer text (the modern form) is
            drawn at least this large and scrolls.

    Returns:
        How the text was laid out (tests).
    """
    text = state.command_window_text()
    lines = text.lines
    avail = imgui.get_content_region_avail()
    # Lines close together, as text (ImGui's spacing between widgets would eat the height).
    imgui.push_style_var(imgui.StyleVar_.item_spacing,
                         imgui.ImVec2(imgui.get_style().item_spacing.x, LINE_SPACING))
    # ImGui's text is a little taller than its font size: keep a few pixels spare
    fit = _fit(state, text, font, avail.x, max(1.0, avail.y - 4.0))
    if fit.large < least:
        fit = Fit(least, least * SMALL_RATIO, len(lines), avail.x)
    start = imgui.get_cursor_screen_pos()
    description = None
    right = start.x
    for n, line in enumerate(lines):
        if n == fit.split:  # the second column starts at the top, beside the first
            imgui.set_cursor_screen_pos(imgui.ImVec2(start.x + avail.x - fit.column_width,
                                                     start.y))
        elif _air(lines, n):  # a little air between groups of lines (the tutors' look)
            imgui.dummy(imgui.ImVec2(1, fit.large * BLOCK_GAP))
        if n >= fit.split:
            imgui.set_cursor_screen_pos(imgui.ImVec2(start.x + avail.x - fit.column_width,
                                                     imgui.get_cursor_screen_pos().y))
        size = fit.large if line.size == "large" else fit.small
        description = _line(state, line, size, font, rects, text.texts) or description
        right = max(right, imgui.get_item_rect_max().x)
    # Where the text went (tests: it fills the window, it is not a small corner of it).
    text_bottom = max(imgui.get_cursor_screen_pos().y, start.y)
    rects["commands.text"] = Rect(start.x, start.y, max(right - start.x, 1.0),
                                  text_bottom - start.y)
    # The description line sits at the bottom of the window.
    push_pixels(None, fit.small * DESCRIPTION_RATIO)
    # A description wider than the window wraps between words (cut by the window's edge it
    # ended mid-word); its lines rise from the bottom over a patch of the window's colour,
    # which hides any code line they reach.
    text = description_lines(state.frame.describe(description), avail.x)
    rows = text.count("\n") + 1
    line = imgui.get_text_line_height_with_spacing()
    bottom = imgui.get_window_pos().y + imgui.get_window_size().y - rows * line \
        - imgui.get_style().window_padding.y
    top = bottom if rows > 1 else max(bottom, imgui.get_cursor_screen_pos().y)
    if rows > 1:
        imgui.get_window_draw_list().add_rect_filled(
            imgui.ImVec2(start.x, top), imgui.ImVec2(start.x + avail.x, top + rows * line),
            imgui.get_color_u32(imgui.Col_.window_bg))
    imgui.set_cursor_screen_pos(imgui.ImVec2(start.x, top))
    imgui.text_colored(imgui.ImVec4(*YELLOW), text)
    rects["commands.description"] = Rect(*imgui.get_item_rect_min(), *imgui.get_item_rect_size())
    width = imgui.calc_text_size(title).x
    right = start.x + avail.x
    if title and rows == 1 and \
            imgui.get_item_rect_max().x + 2 * width / max(len(title), 1) + width < right:
        imgui.same_line(right - width - start.x + imgui.get_style().window_padding.x)
        imgui.text_colored(imgui.ImVec4(*GREY), title)
    imgui.pop_font()
    imgui.pop_style_var()
    return fit


def description_lines(text: str, width: float) -> str:
    """The description line broken between words into lines at most ``width`` wide.

    At the font in use; a word wider than a whole line stays whole (a GL name breaks after
    one of its underscores, :func:`pv112demo.ui.flow.wrapped`).
    """
    return "\n".join(wrapped(part, width) for part in text.split("\n"))


def command_window_menu(state: AppState, run: Callable[[str], None]) -> None:
    """The command window's right-click menu: pages or swap, copy the code, reset, quit."""
    if not imgui.begin_popup_context_window("menu_commands"):
        return
    if state.demo == "material":
        for page in COMMAND_PAGES:
            action = f"page_{page}"
            if imgui.menu_item(_(PAGE_TITLES[page]), keys.label(action, state.demo),
                               state.page == page)[0]:
                run(action)
    elif imgui.menu_item(_("swap gluLookAt / glLightfv"), keys.label("swap", state.demo),
                         False)[0]:
        run("swap")
    for action, title in (("copy_code", _("copy the code")), ("reset", _("reset")),
                          ("quit", _("quit"))):
        if imgui.menu_item(title, keys.label(action, state.demo), False)[0]:
            run(action)
    imgui.end_popup()
