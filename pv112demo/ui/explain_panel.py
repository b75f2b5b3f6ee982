"""The Explain window: the equation at a probed pixel, its vectors over the views, the curves.

:class:`ProbeSession` keeps the probe's explanation up to date: a click (``state.probe.click``)
is probed in the G-buffer of the screen view just drawn; afterwards the anchored point is
followed every time the scene changes (sliders, keys, a rotation), so its numbers stay live.
The plain panel functions draw the explanation (:func:`pv112demo.explain.rows`, the same lines
``--probe`` prints), the term switches (keys 1..5), the arrows over a view
(:mod:`pv112demo.gpu.overlays`) and the falloff curves (:mod:`pv112demo.ui.plots`).
"""

from __future__ import annotations

import math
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
from pv112demo.ui.presenter import push_size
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
        #: How far below the explanation's top its first colour's numbers end (pixels, as
        #: last drawn): its text keeps that height, the plots go below (at 1920x1080, UI
        #: scale 2, the point's and the normal's wrapped rows had left them out of sight).
        self.numbers_at = 0.0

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
                 pixels: tuple[int, int], rects: dict[str, Rect] | None = None,
                 keep_off: list[Rect] = ()) -> overlays.Overlay | None:
    """The probed point's arrows, arcs and labels over a view's image.

    Args:
        explanation: The probe's explanation (nothing is drawn without a hit).
        scene: The scene the view shows.
        kind: "screen" or "world": which camera the view has.
        rect: Where the view's image is in the window.
        pixels: The view's size in pixels (its render target).
        rects: Where each label was put is written here ("probe.<kind>.label.<text>"), and
            each line of the arrows and arcs ("probe.<kind>.line.<n>": its start, and its end
            minus its start as a signed width and height).
        keep_off: More that the labels keep off (the world view's own labels, in the view's
            pixels).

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
    lines = []
    for a, b, color in overlay.segments:
        pa, pb = at(a), at(b)
        dl.add_line(pa, pb, _u32(color), 2.0)
        lines.append((np.array([pa.x, pa.y]), np.array([pb.x, pb.y])))
    shadow = _u32((0.0, 0.0, 0.0, 0.85))
    # the view's title strip and its probe button, as last drawn
    avoid = [r for k, r in (rects or {}).items()
             if k.startswith("overlay.") and k.endswith(".title") and overlaps(r, rect)
             or k == "button.probe" and kind == "screen"]
    avoid += [Rect(rect.x + r.x * sx, rect.y + r.y * sy, r.w * sx, r.h * sy) for r in keep_off]
    centre = at(overlay.point) if overlay.point is not None else None
    anchors = [(np.array([at(p).x, at(p).y]), label) for p, label, _c in overlay.labels]
    placed = place_labels(anchors,
                          None if centre is None else np.array([centre.x, centre.y]), lines,
                          imgui.calc_text_size, rect, avoid)
    for (_p, label, color), r in zip(overlay.labels, placed):
        dl.add_text(imgui.ImVec2(r.x + 1, r.y + 1), shadow, label)
        dl.add_text(imgui.ImVec2(r.x, r.y), _u32(color), label)
        if rects is not None:
            rects[f"probe.{kind}.label.{label}"] = r
    if rects is not None:
        for key in [k for k in rects if k.startswith(f"probe.{kind}.line.")]:
            del rects[key]
        for n, (a, b) in enumerate(lines):  # (start, end - start): signed, not a box
            rects[f"probe.{kind}.line.{n}"] = Rect(float(a[0]), float(a[1]),
                                                    float(b[0] - a[0]), float(b[1] - a[1]))
    if overlay.point is not None:
        dl.add_circle(at(overlay.point), 4.0, _u32((1.0, 1.0, 1.0, 1.0)), 12, 2.0)
    dl.pop_clip_rect()
    return overlay


def crosses(r: Rect, a: np.ndarray, b: np.ndarray, samples: int = 24) -> bool:
    """Whether the segment a-b passes through the rectangle (sampled along its length)."""
    for t in np.linspace(0.0, 1.0, samples):
        p = a + t * (b - a)
        if r.x < p[0] < r.x + r.w and r.y < p[1] < r.y + r.h:
            return True
    return False


def overlaps(a: Rect, b: Rect) -> bool:
    """Whether two rectangles share any area."""
    return a.x < b.x + b.w and b.x < a.x + a.w and a.y < b.y + b.h and b.y < a.y + a.h


#: Where a label tries to go: lines further out along its direction, and lines aside.
LABEL_STEPS = (0.0, 0.6, 1.2, 2.0, 3.0, -1.0, -2.0)
LABEL_ASIDE = (0.0, 1.1, -1.1, 2.2, -2.2)


def _label_box(anchor: np.ndarray, u: np.ndarray, w: float, h: float, step: float,
               aside: float) -> Rect:
    """A w x h label beyond ``anchor`` along ``u``.

    Its near edge a quarter line away, then ``step`` lines further out and ``aside`` lines
    to the side.
    """
    reach = abs(u[0]) * w / 2 + abs(u[1]) * h / 2 + 0.25 * h + step * h
    c = anchor + reach * u + aside * h * np.array([-u[1], u[0]])
    return Rect(float(c[0] - w / 2), float(c[1] - h / 2), w, h)


def place_labels(labels: list[tuple[np.ndarray, str]], centre: np.ndarray | None,
                 lines: list[tuple[np.ndarray, np.ndarray]], measure, bounds: Rect,
                 avoid: list[Rect] = ()) -> list[Rect]:
    """Where each label goes, beyond its anchor (an arrow's tip, an arc's middle).

    At a large UI scale the labels' text is larger than the overlay's spacing assumed: "L0"
    was drawn on "N", "40.4°" on "7.3°" and on their arcs. Each label tries places further
    out along its direction (away from the probed point) and to either side, and keeps the
    best: off the labels before it, inside the view and off its title, over the fewest
    lines, nearest its anchor.

    Args:
        labels: (anchor in window pixels, text).
        centre: The probed point (labels point away from it), or None.
        lines: The drawn lines (start, end) in window pixels.
        measure: The text's size (``imgui.calc_text_size``).
        bounds: The view: labels stay inside it.
        avoid: What labels keep off (the view's title, its probe button).
    """
    placed: list[Rect] = []
    # the lines sampled once (numpy: a label's options are checked against all at once)
    t = np.linspace(0.0, 1.0, 24)[None, :, None]
    if lines:
        starts = np.array([a for a, _b in lines], float)[:, None, :]
        ends = np.array([b for _a, b in lines], float)[:, None, :]
        points = (starts + t * (ends - starts)).reshape(-1, 2)
        owner = np.repeat(np.arange(len(lines)), t.shape[1])
    else:
        points, owner = np.zeros((0, 2)), np.zeros(0, int)

    def crossed(r: Rect) -> int:
        inside = ((points[:, 0] > r.x) & (points[:, 0] < r.x + r.w)
                  & (points[:, 1] > r.y) & (points[:, 1] < r.y + r.h))
        return int(np.unique(owner[inside]).size)

    for anchor, text in labels:
        size = measure(text)
        d = anchor - centre if centre is not None else np.array([1.0, 0.0])
        n = float(np.linalg.norm(d))
        u = d / n if n > 1e-6 else np.array([1.0, 0.0])
        options = [_label_box(anchor, u, float(size.x), float(size.y), step, aside)
                   for step in LABEL_STEPS for aside in LABEL_ASIDE]
        costs = [1000.0 * sum(overlaps(r, q) for q in placed)
                 + 300.0 * (not r.inside(bounds) or any(overlaps(r, q) for q in avoid))
                 + 10.0 * crossed(r) + k
                 for k, r in enumerate(options)]
        placed.append(options[int(np.argmin(costs))])
    return placed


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
        if k:  # wrap rather than run out of the window (the box, its gap, the label)
            next_on_line(imgui.calc_text_size(label).x + imgui.get_frame_height()
                         + imgui.get_style().item_inner_spacing.x)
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
#: a curve between them), and its least width (its x ticks "0 40 80 120 160" apart).
CURVE_LINES = 6.5
CURVE_EMS = 8.0
#: The plots' text (title, ticks) against the explanation's: a plot's least size follows it
#: (at the explanation's 32 px, at 1920x1080 UI scale 2, the least plot was 208 px tall).
PLOT_TEXT = 0.75
#: The least height of the explanation's text above the plots, in lines; and at least down to
#: its first colour's numbers (:attr:`ProbeSession.numbers_at`).
TEXT_LINES = 5.0


def explain_sizes(avail: tuple[float, float], font: float, spacing: tuple[float, float],
                  count: int, text_least: float = 0.0
                  ) -> tuple[bool, int, tuple[float, float], tuple[float, float]]:
    """Where the explanation's text and the ``count`` plots go in ``avail`` (w, h) pixels.

    Side by side where the window is wide and the plots' column holds them at their least
    size (CURVE_EMS x CURVE_LINES of their text, PLOT_TEXT of ``font``); else the text
    above, the plots below in two columns (one where two would be narrower than their
    least), each at least its least height. Where the text's least (TEXT_LINES) and the
    plots' do not fit, the two are taller than ``avail`` together and the Explain window
    scrolls: at 1280x720, UI scale 2 the plots had been strips 110 px tall, their ticks on
    each other.

    Returns:
        (side by side, columns, the text's (w, h), the plots' (w, h)).
    """
    w, h = avail
    sx, sy = spacing
    small = PLOT_TEXT * font
    least_w, least_h = CURVE_EMS * small, CURVE_LINES * small
    notes = (4 - count) * 2 * (small + sy)  # two lines for each factor that does not apply
    line = font + sy

    def need(columns: int) -> float:
        rows = math.ceil(count / columns)
        return rows * least_h + (rows - 1) * sy + notes + 2 * sy

    side = w * 0.44 - sx
    if w > 1.6 * h and side >= 2 * least_w + sx and need(2) <= h:
        return True, 2, (w * 0.56, h), (side, h)
    columns = 2 if w >= 2 * least_w + sx else 1
    plots = max(need(columns), h * 0.48)
    least = max(TEXT_LINES * line, text_least)
    plots = max(need(columns), min(plots, h - least - sy))
    text = max(least, h - plots - sy)
    return False, columns, (w, text), (w, plots)


def draw_explain(state: AppState, session: ProbeSession, run: Callable[[str], None]) -> None:
    """The Explain window's body: the term switches, the explanation, the curves."""
    from pv112demo.ui.plots import draw_curves, drawn_count

    term_switches(state, run)
    avail = imgui.get_content_region_avail()
    style = imgui.get_style()
    font = imgui.get_font_size()
    wide, columns, (tw, th), curves_size = explain_sizes(
        (avail.x, avail.y), font, (style.item_spacing.x, style.item_spacing.y),
        drawn_count(state.scene, state.current_light()), session.numbers_at)
    text_size = imgui.ImVec2(tw, th)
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
            number = state.frame.rects.get("explain.number")
            if number is not None:
                top = state.frame.rects["explain.rows"].y
                session.numbers_at = number.y + number.h - top + imgui.get_scroll_y() \
                    + 2 * style.window_padding.y
    imgui.end_child()
    if wide:
        imgui.same_line()
    pos = imgui.get_cursor_screen_pos()
    state.frame.rects["explain.curves"] = Rect(pos.x, pos.y, *curves_size)
    push_size(PLOT_TEXT * font)
    small = imgui.get_font_size()
    for key in [k for k in state.frame.rects if k.startswith("explain.plot.")]:
        del state.frame.rects[key]  # as drawn this frame: none scrolled out of sight
    if imgui.begin_child("explain_curves", imgui.ImVec2(*curves_size)):
        inner = imgui.get_content_region_avail()
        where = draw_curves(state.scene, state.current_light(), ex, inner.x, inner.y, columns,
                            (CURVE_EMS * small, CURVE_LINES * small))
        for key, rect in where.items():
            state.frame.rects[f"explain.plot.{key}"] = Rect(*rect)
    imgui.end_child()
    imgui.pop_font()
