"""The Explain window: the equation at a probed pixel, its vectors over the views, the curves.

:class:`ProbeSession` keeps the probe's explanation up to date: a click (``state.probe.click``)
is probed in the G-buffer of the screen view just drawn; afterwards the anchored point is
followed every time the scene changes (sliders, keys, a rotation), so its numbers stay live.
The plain panel functions draw the explanation (:func:`pv112demo.explain.rows`, the same lines
``--probe`` prints), the term switches (keys 1..5), the arrows over a view
(:mod:`pv112demo.gpu.overlays`) and the falloff curves (:mod:`pv112demo.ui.plots`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import moderngl
import numpy as np
from imgui_bundle import imgui

from pv112demo.gpu.renderer import Renderer
from pv112demo.gpu.views import RenderTarget, screen_camera, world_camera
from pv112demo.i18n import _
from pv112demo.meshes import MeshError
from pv112demo.modern import TERM_COMMENTS, TERM_STATEMENTS
from pv112demo.scene import TERMS, Scene
from pv112demo.transforms import units_per_pixel
from pv112demo.ui import keys
from pv112demo.ui.flow import next_on_line, wrapped
from pv112demo.ui.layout import Rect
from pv112demo.ui.state import AppState
from pv112demo.ui.tooltips import tip

# The explanation, the probe and the curves are loaded when first wanted (probe mode, the
# shading page), not before the window's first frame.
if TYPE_CHECKING:
    from pv112demo.explain import Explanation
    from pv112demo.gpu import overlays
    from pv112demo.gpu.probe import Prober

#: A press and release closer than this (pixels) is a click (a probe), not a drag.
CLICK_SLOP = 3.0
#: Length of the arrows and radius of the arcs over a view, in its pixels.
ARROW_PIXELS = 70.0
ARC_PIXELS = 24.0
GREY = imgui.ImVec4(0.55, 0.55, 0.55, 1.0)
#: The colour of the row whose lines the modern command window's shader highlights.
CHOSEN = imgui.ImVec4(1.0, 0.95, 0.5, 1.0)
#: The rows whose lines the modern command window's shader can highlight (their labels).
SELECTABLE = (*TERM_COMMENTS, *TERM_STATEMENTS)
HEADING = imgui.ImVec4(0.95, 0.85, 0.45, 1.0)


class ProbeSession:
    """The window's probe: a G-buffer reader and the current explanation.

    Attributes:
        explanation: The explanation of the probe (or of the background clicked), or None.
        updates: How many times it was computed (tests: nothing is recomputed idly).
    """

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._prober: Prober | None = None
        self.explanation: Explanation | None = None
        self.updates = 0
        self._key: tuple | None = None

    @property
    def prober(self) -> Prober:
        """The G-buffer reader (made when the probe is first used)."""
        if self._prober is None:
            from pv112demo.gpu.probe import Prober

            self._prober = Prober(self.ctx)
        return self._prober

    def update(self, state: AppState, renderer: Renderer, lit: RenderTarget | None) -> None:
        """Probe a click, or follow the probe into the scene as it is now (if it changed).

        ``lit`` is the screen view just drawn for ``state.version`` (None with the probe off:
        nothing is read).
        """
        probe = state.probe
        if not probe.on:
            self.explanation, self._key = None, None
            return
        if probe.fraction is not None and probe.click is None:
            # a lesson's point: where it is in the view as drawn now, at any window size
            (fx, fy), (w, h) = probe.fraction, lit.size
            probe.click, probe.fraction = (int(fx * (w - 1)), int(fy * (h - 1))), None
        key = (state.version, lit.size, probe.anchor)
        from pv112demo.gpu.probe import explain_pixels, follow

        try:
            if probe.click is not None:
                w, h = lit.size
                x, y = probe.click
                probe.click = None
                pixel = (min(max(x, 0), w - 1), min(max(y, 0), h - 1))
                (self.explanation,) = explain_pixels(renderer, self.prober, state.scene, lit,
                                                     [pixel])
                probe.anchor = self.explanation.anchor if self.explanation.hit else None
                state.message = "" if self.explanation.hit else \
                    _("the background: no surface there")
            elif key != self._key and probe.anchor is not None:
                self.explanation = follow(renderer, self.prober, state.scene, lit, probe.anchor)
                if self.explanation is None:
                    probe.anchor = None
                    state.message = _("the probed point is not on this model any more: click "
                                      "again")
                else:
                    probe.anchor = self.explanation.anchor
            else:
                return
        except (MeshError, ValueError) as e:
            self.explanation, probe.anchor = None, None
            state.message = str(e)
        self.updates += 1
        self._key = (state.version, lit.size, probe.anchor)

    def release(self) -> None:
        """Free the G-buffer."""
        if self._prober is not None:
            self._prober.release()


# --- over a view ------------------------------------------------------------------------------


def _u32(rgba) -> int:
    return imgui.get_color_u32(imgui.ImVec4(*rgba))


def view_overlay(explanation: Explanation, scene: Scene, kind: str,
                 pixels: tuple[int, int]) -> overlays.Overlay:
    """The probe's arrows and arcs in a view's pixels, ``ARROW_PIXELS`` long in either view."""
    from pv112demo.gpu import overlays

    camera = screen_camera if kind == "screen" else world_camera
    view, projection = camera(scene, pixels[0] / pixels[1])
    depth = max(-(view @ np.append(explanation.position, 1.0))[2], 1e-6)
    fovy = scene.camera.fovy if kind == "screen" else scene.world_view.fovy
    per_pixel = units_per_pixel(fovy, depth, pixels[1])
    arrows, angles = overlays.probe_vectors(explanation, ARROW_PIXELS * per_pixel,
                                            ARC_PIXELS * per_pixel)
    return overlays.project(arrows, angles, view, projection, pixels)


def draw_vectors(explanation: Explanation | None, scene: Scene, kind: str, rect: Rect,
                 pixels: tuple[int, int]) -> overlays.Overlay | None:
    """The probed point's arrows, arcs and labels over a view's image.

    Args:
        explanation: The probe's explanation (nothing is drawn without a hit).
        scene: The scene the view shows.
        kind: "screen" or "world": which camera the view has.
        rect: Where the view's image is in the window.
        pixels: The view's size in pixels (its render target).

    Returns:
        What was drawn, in the view's pixels (tests), or None.
    """
    if explanation is None or not explanation.hit:
        return None
    overlay = view_overlay(explanation, scene, kind, pixels)
    sx, sy = rect.w / pixels[0], rect.h / pixels[1]

    def at(p: np.ndarray) -> imgui.ImVec2:
        return imgui.ImVec2(rect.x + float(p[0]) * sx, rect.y + float(p[1]) * sy)

    dl = imgui.get_window_draw_list()
    dl.push_clip_rect(imgui.ImVec2(rect.x, rect.y), imgui.ImVec2(rect.x + rect.w, rect.y + rect.h),
                      True)
    for a, b, color in overlay.segments:
        dl.add_line(at(a), at(b), _u32(color), 2.0)
    shadow = _u32((0.0, 0.0, 0.0, 0.85))
    for p, label, color in overlay.labels:
        q = at(p)
        dl.add_text(imgui.ImVec2(q.x + 1, q.y + 1), shadow, label)
        dl.add_text(q, _u32(color), label)
    if overlay.point is not None:
        dl.add_circle(at(overlay.point), 4.0, _u32((1.0, 1.0, 1.0, 1.0)), 12, 2.0)
    dl.pop_clip_rect()
    return overlay


def probe_button(state: AppState, run: Callable[[str], None], view: Rect) -> None:
    """The screen view's toolbar: the probe mode's button, over the view's top-right corner."""
    on = state.probe.on
    label = _("probe ({key})").format(key=keys.label("probe", state.demo))
    width = imgui.calc_text_size(label).x + 2 * imgui.get_style().frame_padding.x
    imgui.set_cursor_screen_pos(imgui.ImVec2(view.x + view.w - width - 4, view.y + 4))
    if on:
        imgui.push_style_color(imgui.Col_.button, imgui.ImVec4(0.75, 0.3, 0.2, 1.0))
    if imgui.small_button(label):
        run("probe")
    if on:
        imgui.pop_style_color()
    lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    state.frame.rects["button.probe"] = Rect(lo.x, lo.y, hi.x - lo.x, hi.y - lo.y)
    if imgui.is_item_hovered():  # over a 3D view: said in the description line, no tooltip
        state.frame.hint = _("Probe mode: click a point of the screen view to see its lighting "
                       "equation, term by term (drag still rotates)")


# --- the Explain window -----------------------------------------------------------------------


def term_switches(state: AppState, run: Callable[[str], None]) -> None:
    """One checkbox per term of the equation (keys 1..5), on one line."""
    from pv112demo.explain import TERM_LABELS

    on = set(state.scene.shading.terms)
    for k, term in enumerate(TERMS):
        key = keys.label(f"term_{term}", state.demo)
        label = f"{key} {_(TERM_LABELS[term])}"
        if k:  # wrap rather than run out of the window
            next_on_line(imgui.calc_text_size(label).x + imgui.get_frame_height() * 1.5)
        changed, _on = imgui.checkbox(f"{label}##term_{term}", term in on)
        tip(_("Draw the {term} term or leave it out (key {key}; [shading] terms in a scene "
              "file)").format(term=_(TERM_LABELS[term]), key=key))
        if changed:
            run(f"term_{term}")


def _rgb_text(value: np.ndarray) -> str:
    return "(" + ", ".join(f"{float(c):.3f}" for c in np.asarray(value)[:3]) + ")"


def draw_rows(explanation: Explanation, state: AppState) -> int:
    """The explanation's lines as a table: the name, then the colour, value and formula.

    A left-out term is greyed. Returns how many lines it drew.
    """
    from pv112demo.explain import row_label, rows

    lines = rows(explanation)
    head, body = lines[0], lines[1:]
    # wrapped between words ("Phongovo stínování: po fragmentech" was cut mid-word by the
    # window's edge at UI scale 2)
    imgui.text_colored(HEADING, wrapped(head.text, imgui.get_content_region_avail().x))
    flags = imgui.TableFlags_.row_bg | imgui.TableFlags_.borders_inner_v
    if not imgui.begin_table("explain_rows", 2, flags):
        return 0
    names = max(imgui.calc_text_size(("  " * r.level) + row_label(r)).x for r in body) \
        if body else 0.0
    imgui.table_setup_column("term", imgui.TableColumnFlags_.width_fixed,
                             min(names + imgui.get_style().cell_padding.x * 2,
                                 imgui.get_content_region_avail().x * 0.4))
    imgui.table_setup_column("formula", imgui.TableColumnFlags_.width_stretch)
    side = imgui.get_font_size() * 0.8
    swatch = imgui.ImVec2(side, side)
    numbered: set[str] = set()
    for n, row in enumerate(body):
        imgui.table_next_row()
        imgui.table_next_column()
        grey = not row.on
        if grey:
            imgui.push_style_color(imgui.Col_.text, GREY)
        label = ("  " * row.level) + row_label(row)
        if row.label.startswith("GL_LIGHT") or row.label in ("equation", "Gouraud"):
            imgui.text_colored(GREY if grey else HEADING, label)
        elif row.label in SELECTABLE:
            # a click on a term's row highlights its lines in the modern command window's shader
            chosen = state.probe.term == row.label
            if chosen:
                imgui.text_colored(CHOSEN, label)
            else:
                imgui.text(label)
            if imgui.is_item_clicked():
                state.probe.term = None if chosen else row.label
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            state.frame.rects[f"explain.row.{row.label}"] = Rect(lo.x, lo.y, hi.x - lo.x,
                                                                  hi.y - lo.y)
            tip(_("Click: highlight the lines of the shader that compute this (the command "
                  "window's modern form, key {key})").format(
                key=keys.label("code_form", state.demo)))
        else:
            imgui.text(label)
        imgui.table_next_column()
        text = row.text
        if row.value is not None:
            rgb = np.clip(np.asarray(row.value, float)[:3], 0.0, 1.0)
            imgui.color_button(f"##swatch{n}", imgui.ImVec4(*rgb, 1.0),
                               imgui.ColorEditFlags_.no_tooltip, swatch)
            imgui.same_line()
            if row.label not in ("clamped", "drawn"):  # they say their value themselves
                text = f"{_rgb_text(row.value)}   {text}"
        if grey:
            text += "   " + _("[off: key {key}]").format(
                key=keys.label("term_" + row.term, state.demo))
        imgui.text_wrapped(text)
        if row.value is not None and "explain.number" not in numbered:
            numbered.add("explain.number")  # where the first colour's numbers are (tests)
            state.frame.rects["explain.number"] = Rect(*imgui.get_item_rect_min(),
                                                       *imgui.get_item_rect_size())
        if grey:
            imgui.pop_style_color()
    imgui.end_table()
    return len(body)


#: The least height of one falloff plot, in lines of the panel's text (title, ticks, label and
#: a curve between them).
CURVE_LINES = 6.5


def draw_explain(state: AppState, session: ProbeSession, run: Callable[[str], None]) -> None:
    """The Explain window's body: the term switches, the explanation, the curves."""
    from pv112demo.ui.plots import draw_curves

    term_switches(state, run)
    avail = imgui.get_content_region_avail()
    wide = avail.x > 1.6 * avail.y
    if wide:
        text_size = imgui.ImVec2(avail.x * 0.56, avail.y)
        curves_size = (avail.x * 0.44 - imgui.get_style().item_spacing.x, avail.y)
    else:
        # two rows of plots, each a few lines tall: at a large UI scale half the column
        # left them strips whose ticks overlapped (the text above scrolls instead)
        least = 2 * CURVE_LINES * imgui.get_font_size() + imgui.get_style().item_spacing.y
        share = min(max(avail.y * 0.48, least), avail.y * 0.7)
        text_size = imgui.ImVec2(avail.x, avail.y - share)
        curves_size = (avail.x, share - imgui.get_style().item_spacing.y)
    ex = session.explanation
    if imgui.begin_child("explain_text", text_size):
        if ex is None:
            imgui.text_wrapped(_("Click a point of the screen view: its colour is explained "
                                 "here, term by term, with the numbers of the scene as it is "
                                 "now; the vectors N, L, E, H (or R) are drawn at the point. "
                                 "The point stays on the model while you drag sliders. i or "
                                 "Esc leaves."))
        else:
            state.frame.rects["explain.rows"] = Rect(*imgui.get_cursor_screen_pos(), text_size.x,
                                               text_size.y)
            draw_rows(ex, state)
    imgui.end_child()
    if wide:
        imgui.same_line()
    pos = imgui.get_cursor_screen_pos()
    state.frame.rects["explain.curves"] = Rect(pos.x, pos.y, *curves_size)
    if imgui.begin_child("explain_curves", imgui.ImVec2(*curves_size)):
        inner = imgui.get_content_region_avail()
        draw_curves(state.scene, state.current_light(), ex, inner.x, inner.y)
    imgui.end_child()
