"""The window's layout as data: which windows there are, where each goes, how each is drawn.

A frame draws the lesson's bar (if any), then every :class:`Pane` of :data:`WINDOWS`, in
order, wherever the layout of ``state.layout`` (:data:`LAYOUTS`, geometry from
:mod:`pv112demo.ui.layout`) put a rectangle of its name, then what floats over them (the key
help, the file dialog). A pane is an ImGui window fixed at its rectangle with a plain body
function ``draw(host, name, title)`` (:mod:`pv112demo.ui.host`); a view is its picture edge
to edge, the others have their background painted by the canvas (:class:`Fill`).

A new layout (the shader lab's) is one entry of :data:`LAYOUTS` that names its rectangles,
and one row of :data:`WINDOWS` per kind of window it shows.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from imgui_bundle import imgui

from pv112demo.commands import PAGE_TITLES
from pv112demo.i18n import N_, _
from pv112demo.kinds import printable
from pv112demo.meshes import MeshError
from pv112demo.ui import keys
from pv112demo.ui.backend.canvas import Fill, window_fill
from pv112demo.ui.command_window import (
    command_window_menu,
    draw_command_window,
    fitted_size,
    window_height,
    window_width,
)
from pv112demo.ui.explain_panel import draw_explain
from pv112demo.ui.host import Host
from pv112demo.ui.key_help import draw_key_help
from pv112demo.ui.layout import (
    BAR_MOST,
    BAR_SHARE,
    GAP,
    ROW_MAX,
    VIEW_SHARE,
    Rect,
    compare_layout,
    grid_layout,
    lab_layout,
    layout,
)
from pv112demo.ui.lesson_bar import bar_height, draw_bar
from pv112demo.ui.panels import PANEL_PAGES, controls_size, draw_panel
from pv112demo.ui.presentation import UI_SIZE, Sizes
from pv112demo.ui.presenter import draw_presentation, push_size
from pv112demo.ui.state import AppState
from pv112demo.ui.views import VIEW_TITLES, compare_view, tutor_view

# --- the layouts --------------------------------------------------------------------------


def _panel_text(state: AppState) -> float:
    """The panel's text against the interface's (presentation mode's panel scale)."""
    return state.frame.sizes.controls / max(UI_SIZE * state.ui_scale, 1e-6)


def tutor_rects(state: AppState, width: float, height: float, commands_min: float = 0.0,
                commands_width: float = 0.0, commands_floor: float = 0.0) -> dict[str, Rect]:
    """The tutors' layout: the two views, the command window (or Explain), the panel."""
    return layout(state.demo, width, height, state.ui_scale, state.show_panel,
                  explain=state.probe.on, commands_min=commands_min,
                  panel_text=_panel_text(state), commands_width=commands_width,
                  commands_floor=commands_floor, code_below=state.lab.code == "modern")


def compare_rects(state: AppState, width: float, height: float, commands_min: float = 0.0,
                  commands_width: float = 0.0, commands_floor: float = 0.0) -> dict[str, Rect]:
    """One screen view per variant ("view0", ...) in a row or a grid; else the tutors'."""
    count = len(state.comparison.variants(state))
    if not count:  # nothing to compare (a value the scene cannot take): the tutor's views
        return tutor_rects(state, width, height, commands_min, commands_width, commands_floor)
    arrange = grid_layout if count > ROW_MAX else compare_layout
    return arrange(count, width, height, state.ui_scale, state.show_panel,
                   commands_min=commands_min, panel_text=_panel_text(state),
                   commands_width=commands_width, commands_floor=commands_floor)


def lab_rects(state: AppState, width: float, height: float, commands_min: float = 0.0,
              commands_width: float = 0.0, commands_floor: float = 0.0) -> dict[str, Rect]:
    """The shader lab: the editor, the three views, the task (or the probe), the panel.

    The command window's room (``commands_min``, ``commands_width``, ``commands_floor``) does
    not apply: the lab's editor takes that place and scrolls.
    """
    return lab_layout(width, height, state.ui_scale, state.show_panel, explain=state.probe.on)


#: The rectangles of each ``state.layout`` (``commands_min`` and ``commands_width``: the
#: room the command window's text needs at the code's least size; ``commands_floor``: the
#: height it needs at its size at UI scale 1, given even below the views' share).
LAYOUTS: dict[str, Callable[..., dict[str, Rect]]] = {
    "tutor": tutor_rects,
    "compare": compare_rects,
    "lab": lab_rects,
}


# --- the windows ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Pane:
    """One row of the window's table: a window drawn wherever a layout puts its name.

    Attributes:
        name: The layout's rectangle it fills; ending in "*", every one that starts so and
            ends in a number ("view*": view0, view1, ...).
        title: Its title (an English message, translated when shown), or a function of the
            state that gives it translated; a view's is drawn in its corner, a window's
            in its title bar (the body gets it too).
        draw: The body: ``draw(host, name, title)``, inside the window.
        view: A 3D view: its picture edge to edge (no title bar, padding, border or
            background: pixels cost); the others' backgrounds are painted by the canvas.
        title_bar: Whether it has a title bar (the command window gives its height to the
            text and says its name on its last line).
        padding_y: Its vertical padding, in shares of the style's.
    """

    name: str
    title: str | Callable[[AppState], str]
    draw: Callable[[Host, str, str], None]
    view: bool = False
    title_bar: bool = True
    padding_y: float = 1.0

    def matches(self, rect: str) -> bool:
        """Whether this pane draws the layout's rectangle called ``rect``."""
        if self.name.endswith("*"):
            stem = self.name[:-1]
            return rect.startswith(stem) and rect[len(stem):].isdigit()
        return rect == self.name

    def title_in(self, state: AppState) -> str:
        """The title, translated, as shown now."""
        return self.title(state) if callable(self.title) else _(self.title)


def commands_title(state: AppState) -> str:
    """The command window's name; Light & Material's adds its page and the pages' keys."""
    title = _("Command manipulation window")
    if state.lab.code == "modern":
        title += " - " + _("modern OpenGL ({key}: 1997)").format(
            key=keys.label("code_form", state.demo))
    if state.demo == "material":
        pages = "/".join(keys.label(f"page_{p}", state.demo) for p in PAGE_TITLES)
        title += f" - {_(PAGE_TITLES[state.page])} ({pages})"
    return title


def commands_window(host: Host, name: str, title: str) -> None:
    """The command manipulation window (the 1997 calls or modern OpenGL) and its menu."""
    st = host.state
    if st.lab.code == "modern":
        from pv112demo.ui.modern_window import draw_modern_window

        host.command_fit = draw_modern_window(st, host.rooms.modern, host.code_font, title)
    else:
        host.command_fit = draw_command_window(st, st.frame.rects, host.code_font, title)
    lo, size = imgui.get_window_pos(), imgui.get_window_size()
    st.frame.rects["window.commands"] = Rect(lo.x, lo.y, size.x, size.y)
    command_window_menu(st, host.run)


def explain_window(host: Host, name: str, title: str) -> None:
    """The Explain window: the equation at the probed pixel (at the panels' text size)."""
    lo, size = imgui.get_window_pos(), imgui.get_window_size()
    host.state.frame.rects["window.explain"] = Rect(lo.x, lo.y, size.x, size.y)
    push_size(host.state.frame.sizes.panel)
    draw_explain(host.state, host.probe, host.run)
    imgui.pop_font()


def program_info(host: Host) -> str:
    """What the renderer is doing, for the shading page."""
    renderer = host.views.renderer
    try:
        key = renderer.key_for(host.state.scene)
    except MeshError:  # the status line says why (ViewCache); the panel still draws
        return _("program: none (the model cannot be built)")
    return _("program: {key}\n{n} programs compiled so far; last frame {ms} ms on "
             "\"{renderer}\"").format(key=key.describe(), n=renderer.programs.compiles,
                                      ms=f"{host.last_frame_ms:.1f}",
                                      renderer=host.ctx.info["GL_RENDERER"])


def panel_window(host: Host, name: str, title: str) -> None:
    """The panel and, above it, the status line."""
    st = host.state
    lo, size = imgui.get_window_pos(), imgui.get_window_size()
    st.frame.rects["window.panel"] = Rect(lo.x, lo.y, size.x, size.y)
    style = imgui.get_style()
    inner = size.x - 2 * style.window_padding.x - style.scrollbar_size - style.item_spacing.x
    # the panel's text as large as its width lets its rows be whole (one home: the sizes)
    st.frame.sizes = dataclasses.replace(st.frame.sizes, controls=controls_size(
        st.frame.sizes.controls, inner, UI_SIZE * min(st.ui_scale, 1.0)))
    push_size(st.frame.sizes.controls)
    if st.message:
        imgui.text_wrapped(printable(st.message, 2000))  # one paragraph, controls escaped
        imgui.separator()
    draw_panel(st, host.files, host.run, program_info(host))
    imgui.pop_font()


def _lab(function: str) -> Callable:
    """A body (or title) of the lab's windows, from :mod:`pv112demo.ui.lab_panel`.

    That module is loaded when the lab is first shown: the window starts without the grader's.
    """
    def call(*args):
        from pv112demo.ui import lab_panel

        return getattr(lab_panel, function)(*args)

    call.__name__ = function
    return call


#: Every window the layouts place, in drawing order (later ones are drawn over earlier ones).
WINDOWS: tuple[Pane, ...] = (
    Pane("screen", VIEW_TITLES["screen"], tutor_view, view=True),
    Pane("world", VIEW_TITLES["world"], tutor_view, view=True),
    Pane("view*", "", compare_view, view=True),
    Pane("explain", N_("Explain: the lighting equation at the probed pixel"), explain_window),
    Pane("commands", commands_title, commands_window, title_bar=False, padding_y=0.5),
    Pane("panel", N_("Controls"), panel_window),
    # the shader lab (its editor first: the views show what it compiled)
    Pane("editor", _lab("editor_title"), _lab("editor_window")),
    Pane("labview*", "", _lab("lab_view_window"), view=True),
    Pane("exercise", N_("Exercise: the task and the battery of scenes"), _lab("exercise_window")),
    Pane("lab_explain", N_("Explain: the reference's terms beside yours"),
         _lab("lab_explain_window")),
)

_FIXED = (imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize
          | imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_saved_settings)
_VIEW = (_FIXED | imgui.WindowFlags_.no_scrollbar | imgui.WindowFlags_.no_title_bar
         | imgui.WindowFlags_.no_scroll_with_mouse | imgui.WindowFlags_.no_background)


def _window(host: Host, pane: Pane, name: str, rect: Rect, fills: list[Fill]) -> None:
    """``pane``'s ImGui window fixed at ``rect``, its body inside.

    A window's background is not an ImGui quad but a rectangle added to ``fills``, which the
    canvas paints opaque; a view has none.
    """
    title = pane.title_in(host.state)
    pad = imgui.get_style().window_padding
    if pane.view:
        imgui.push_style_var(imgui.StyleVar_.window_padding, imgui.ImVec2(0, 0))
        imgui.push_style_var(imgui.StyleVar_.window_border_size, 0.0)
    elif pane.padding_y != 1.0:
        imgui.push_style_var(imgui.StyleVar_.window_padding,
                             imgui.ImVec2(pad.x, pad.y * pane.padding_y))
    imgui.set_next_window_pos(imgui.ImVec2(rect.x, rect.y))
    imgui.set_next_window_size(imgui.ImVec2(rect.w, rect.h))
    flags = _VIEW if pane.view else _FIXED
    if not pane.title_bar:
        flags |= imgui.WindowFlags_.no_title_bar
    if not pane.view:
        # A transparent background adds no quad (ImGui skips it); the border stays, which
        # the no_background flag would remove too.
        imgui.push_style_color(imgui.Col_.window_bg, imgui.ImVec4(0.0, 0.0, 0.0, 0.0))
    opened = imgui.begin(("" if pane.view else title) + f"###{name}", None, flags)[0]
    if not pane.view:
        imgui.pop_style_color()
        fills.append(window_fill(imgui.get_window_pos(), imgui.get_window_size()))
    if opened:
        pane.draw(host, name, title)
    imgui.end()
    imgui.pop_style_var(2 if pane.view else int(pane.padding_y != 1.0))


def arrange(host: Host, width: float, height: float, floor: float = 0.0) -> dict[str, Rect]:
    """The layout's rectangles, the command window given the room its code needs.

    The room for the text at the code's least size (``state.frame.sizes.code``) is taken
    from the views and the panel, down to the views' share of the area; the room for it at
    ``floor`` (its size at UI scale 1, :func:`code_floor`) even below that share.
    """
    st = host.state
    make = LAYOUTS[st.layout]
    rects = make(st, width, height)
    if "commands" not in rects:
        return rects
    size = st.frame.sizes.code
    room = window_width(st, host.code_font, size)
    if "panel" in rects:  # the panel keeps the width of its widest page name
        g = GAP * min(st.ui_scale, 2.0)
        room = min(room, width - panel_least(_panel_text(st)) - 3 * g)
    if room > rects["commands"].w + 0.5:
        rects = make(st, width, height, commands_width=room)
    # its height at the width it got (the panel keeps PANEL_FLOOR: maybe less than room)
    need = window_height(st, host.code_font, rects["commands"].w)
    if need > rects["commands"].h + 0.5:
        rects = make(st, width, height, commands_min=need, commands_width=room)
    if need > rects["commands"].h + 0.5:
        # The views keep their share of the area: a wider row of views (a narrower panel)
        # lets them be lower, and the code has its height.
        g = GAP * min(st.ui_scale, 2.0)
        low = max(1.0, height - need - 3 * g)
        row = VIEW_SHARE * width * height / low + 2 * g
        row = min(row, width - panel_least(_panel_text(st)) - 3 * g) if "panel" in rects else row
        if row > room:
            room = row
            rects = make(st, width, height, commands_min=need, commands_width=room)
    # Never smaller than at UI scale 1: the views give the height that size needs, the
    # panel's text the width.
    if floor <= 0.0 or _drawn_fit(host, rects["commands"]) >= floor - 0.01:
        return rects
    return _code_floor_room(host, width, height, floor, need, room, "panel" in rects)


def _drawn_fit(host: Host, r: Rect) -> float:
    """The code's size in the command window at ``r`` as drawn (ImGui rounds its size)."""
    return fitted_size(host.state, host.code_font, int(r.w) - 1.0, int(r.h) - 1.0)


def _code_floor_room(host: Host, width: float, height: float, floor: float, need: float,
                     room: float, panel: bool) -> dict[str, Rect]:
    """The rectangles that give the code its size at UI scale 1, ``floor``.

    The views give the height that size needs, down to VIEW_FLOOR of it, even below their
    share of the area (a few rounds: the fit's widths are whole pixels); where the width is
    short, the panel's text goes back toward its size at UI scale 1 (never below it) until
    the panel, at the width of its widest page name, leaves the code the width it needs
    (at 1280x720, UI scale 2, in a lesson: the code's digits were 4 pixels tall, 9 at UI
    scale 1). ``state.frame.sizes.controls`` is set to the panel's text size.
    """
    st = host.state
    make = LAYOUTS[st.layout]
    g = GAP * min(st.ui_scale, 2.0)
    base = text = _panel_text(st)
    lowest = st.presentation.panel_scale / max(st.ui_scale, 1e-6)  # its size at UI scale 1
    widest, pad = panel_least(1.0) - panel_least(0.0), panel_least(0.0)
    across = room
    rects: dict[str, Rect] = {}
    for _round in range(5):
        if panel:
            text = min(base, max(lowest, (width - across - 3 * g - pad) / max(widest, 1e-6)))
            room = max(room, min(across, width - panel_least(text) - 3 * g))
        rects = make(st, width, height, commands_min=need, commands_width=room)
        spare = 0.0
        for _again in range(3):
            fit = _drawn_fit(host, rects["commands"])
            if fit >= floor - 0.01:
                break
            # the least height at that size (two columns at a little less), or as much more
            # as the size is short: the text's height grows with it
            spare += 0.03
            r = rects["commands"]
            least = max(window_height(st, host.code_font, r.w, floor * (1.0 + spare)),
                        r.h * floor / max(fit, 1e-6) * (1.0 + spare))
            rects = make(st, width, height, commands_min=need, commands_width=room,
                         commands_floor=least)
        if fit >= floor - 0.01 or not panel or text <= lowest:
            break
        across = max(across, rects["commands"].w) * (1.0 + max(0.005, floor / fit - 1.0))
    if panel:
        st.frame.sizes = dataclasses.replace(st.frame.sizes,
                                             controls=text * UI_SIZE * st.ui_scale)
    return rects


def panel_least(text: float = 1.0) -> float:
    """The panel's least width: its widest page name's button, the padding, the scrollbar.

    Narrower, the code's room took it and the page names were cut at the panel's edge.
    ``text``: the panel's text against the interface's.
    """
    style = imgui.get_style()
    widest = max(imgui.calc_text_size(_(title)).x for _key, title, _what in PANEL_PAGES)
    return widest * text + 2 * (style.frame_padding.x + style.window_padding.x) \
        + style.scrollbar_size + 2.0


def code_floor(host: Host, width: float, height: float) -> float:
    """The code's size at UI scale 1 in this window: a larger UI never makes it smaller.

    The command window's text fills its room, and a larger UI gives the panel and the
    caption more of the window: without this floor Ctrl + made the code smaller. The
    caption's and the panel's own scales are left out (an enlarged caption does not shrink
    the code); the code's own scale is in.
    """
    st = host.state
    # the code's own scale counts; the caption's and the panel's do not take from it
    plain = dataclasses.replace(st.presentation, caption_scale=1.0, panel_scale=1.0)
    if st.ui_scale <= 1.0 and plain == st.presentation:
        return 0.0
    text = st.command_window_text()
    key = ("floor", width, height, st.layout, st.probe.on, st.show_panel, st.step,
           plain.sizes(1.0, height))
    if key in text.memo:
        return text.memo[key]
    scale, sizes, style = st.ui_scale, st.frame.sizes, imgui.get_style()
    # the sizes the layout reads, as at UI scale 1 (the panel's least width among them: its
    # page names at the interface's font, UI_SIZE)
    kept = {name: imgui.ImVec2(getattr(style, name).x, getattr(style, name).y)
            for name in ("window_padding", "frame_padding", "item_spacing")}
    bar = style.scrollbar_size
    push_size(UI_SIZE)
    try:
        st.ui_scale, st.frame.sizes = 1.0, plain.sizes(1.0, height)
        for name, v in kept.items():
            setattr(style, name, imgui.ImVec2(v.x / scale, v.y / scale))
        style.scrollbar_size = bar / scale
        rects = arrange(host, width, max(1.0, height - bar_height(st, width)))
        floor = 0.0
        if "commands" in rects:
            r = rects["commands"]
            floor = fitted_size(st, host.code_font, r.w, r.h)
    finally:
        st.ui_scale, st.frame.sizes = scale, sizes
        for name, v in kept.items():
            setattr(style, name, v)
        style.scrollbar_size = bar
        imgui.pop_font()
    text.memo[key] = floor
    return floor


def fit_caption(st: AppState, width: float, height: float) -> None:
    """The lesson bar's text as large as asked, while the bar leaves the window its room.

    A larger UI enlarges it only while the bar keeps BAR_SHARE of the height (past that, the
    caption and the step line go back toward their sizes at UI scale 1, never below them):
    at 1280x720, UI scale 2, the bar took 217 of the 720 rows and the code got 115. The
    caption's own scale enlarges it up to BAR_MOST of the height (at 2.5 the bar took 1006
    of 1080 rows, the views 32).
    """
    if st.lesson is None:
        return
    if st.ui_scale > 1.0:
        _shrink_bar(st, width, st.presentation.sizes(1.0, height), BAR_SHARE * height)
    plain = dataclasses.replace(st.presentation, caption_scale=1.0).sizes(1.0, height)
    _shrink_bar(st, width, plain, BAR_MOST * height)


def _shrink_bar(st: AppState, width: float, least: Sizes, limit: float) -> None:
    """The bar's text back toward ``least`` until the bar is at most ``limit`` tall."""
    sizes = st.frame.sizes
    if bar_height(st, width) <= limit:
        return
    lo, hi = 0.0, 1.0  # the share of the way from the least sizes to the asked ones

    def at(t: float) -> Sizes:
        return dataclasses.replace(
            sizes, caption=min(sizes.caption, least.caption + t * (sizes.caption - least.caption)),
            step=min(sizes.step, least.step + t * (sizes.step - least.step)))

    for _round in range(7):
        st.frame.sizes = at((lo + hi) / 2)
        if bar_height(st, width) <= limit:
            lo = (lo + hi) / 2
        else:
            hi = (lo + hi) / 2
    st.frame.sizes = at(lo)


def draw_windows(host: Host, width: float, height: float) -> list[Fill]:
    """Lay out and draw every window of the frame.

    Returns:
        The fixed windows' backgrounds, for the canvas to paint.
    """
    st = host.state
    st.frame.sizes = sizes = st.presentation.sizes(st.ui_scale, height)
    floor = code_floor(host, width, height)
    if floor > sizes.code:
        st.frame.sizes = dataclasses.replace(sizes, code=floor)
    fit_caption(st, width, height)
    bar = bar_height(st, width)
    if bar:
        draw_bar(st, Rect(0.0, height - bar, width, bar))
        height = max(1.0, height - bar)
    rects = arrange(host, width, height, floor)
    fills: list[Fill] = []
    shown: list[str] = []
    for pane in WINDOWS:
        for name in [n for n in rects if pane.matches(n)]:
            _window(host, pane, name, rects[name], fills)
            if pane.view:
                shown.append(name)
    # The tutor views' targets stay (coming back is instant); others go with their panels.
    host.views.forget(keep=("screen", "world", *shown))
    if st.show_key_help:
        draw_key_help(st, width, height)
    draw_presentation(st, width, height + bar, st.frame.sizes.panel, host.answer_quit)
    host.files.dialog.draw()
    return fills
