"""The 3D views in the window: the picture, its title, the mouse on it, its menu, its bar.

Each view is a window of the layout (:mod:`pv112demo.ui.windows`) whose body is
:func:`tutor_view` (the screen and world views) or :func:`compare_view` (a panel of the
compare layout). The picture comes from the view cache at the view's size; the mouse on it
rotates, moves or scales the model, orbits or zooms the world view (:mod:`pv112demo.ui.gestures`),
picks a vertex or probes a pixel; a right click opens the tutors' menus. Over the screen view
sit the probe's button and, when Gouraud misses a spot or a highlight, the bar that says so.
No tooltips over a view (the room looks at it): what the mouse does is said in the command
window's description line (``state.frame.hint``).
"""

from __future__ import annotations

import dataclasses

from imgui_bundle import imgui

from pv112demo.gpu.views import LABEL_MOST
from pv112demo.i18n import N_, _
from pv112demo.materials import table_numbers
from pv112demo.scene import Scene
from pv112demo.ui import gestures, keys
from pv112demo.ui.backend.imgui_renderer import image
from pv112demo.ui.explain_panel import CLICK_SLOP, draw_vectors, probe_button
from pv112demo.ui.flow import wrapped
from pv112demo.ui.host import Host
from pv112demo.ui.layout import Rect
from pv112demo.ui.lesson_bar import TEXT as LESSON_TEXT
from pv112demo.ui.menus import compare_menu_items, models_menu_items
from pv112demo.ui.presentation import UI_SIZE
from pv112demo.ui.presenter import push_size
from pv112demo.ui.state import AppState

#: The tutor views' names, in their top-left corners.
VIEW_TITLES = {"screen": N_("Screen-space view"), "world": N_("World-space view")}
SCREEN_VIEW_HINT = N_("Screen view: drag rotates the model; shift+drag moves it; ctrl+drag "
                      "scales x and y (ctrl+shift: z); double-click picks a vertex; "
                      "right-click: models, compare")
WORLD_VIEW_HINT = N_("World view: drag orbits, the wheel zooms, v frames everything; "
                     "right-click: materials, the model on or off")
PROBE_HINT = N_("click: explain this pixel; ")


def tutor_view(host: Host, name: str, title: str) -> None:
    """The screen or the world view (``name``), called ``title``."""
    draw_view(host, name, title=title)


def compare_view(host: Host, name: str, title: str) -> None:
    """A panel of the compare layout ("view0", "view1", ...): its variant of the scene."""
    k = int(name.removeprefix("view"))
    variants = host.state.comparison.variants(host.state)
    if k < len(variants):
        variant = variants[k]
        compare = host.state.comparison.compare
        if compare is not None and compare.path == "material.preset":  # the slides' table
            titles = [_(v.label) + "\n" + table_numbers(v.scene.material.ambient,
                                                        v.scene.material.diffuse,
                                                        v.scene.material.specular,
                                                        v.scene.material.shininess)
                      for v in variants]
            # every cell's numbers at one size: that of the widest; where a line would need
            # the text below TABLE_LEAST of its size, it wraps between its numbers instead
            # (at 1280x720 the 19 cells' digits were 9 px: the font at TITLE_LEAST)
            # (and not where the wrapped lines would cover more than TABLE_COVER of the cell)
            avail = imgui.get_content_region_avail()
            room = avail.x - 8.0 * host.state.ui_scale
            wrapped_titles = [wrap_lines(t, room / TABLE_LEAST) for t in titles]
            tallest = max(imgui.calc_text_size(t).y for t in wrapped_titles) * TABLE_LEAST
            if tallest <= TABLE_COVER * avail.y:
                titles = wrapped_titles
            widest = max(imgui.calc_text_size(t).x for t in titles)
            draw_view(host, name, variant.scene, "screen", titles[k], widest)
        else:
            draw_view(host, name, variant.scene, "screen", _(variant.label))
        if compare is not None and compare.path == "model.normal_matrix":  # slide 7's proof
            from pv112demo.ui.tangent_view import draw_tangent_proof

            draw_tangent_proof(host.state, name, variant.scene,
                               host.state.frame.rects[f"view.{name}"])


#: The least a view's title is shrunk to fit its view (its font's share).
TITLE_LEAST = 0.6
#: ... and the material table's numbers (wrapped rather than smaller, while the wrapped
#: lines cover at most TABLE_COVER of the cell's height).
TABLE_LEAST = 0.85
TABLE_COVER = 0.7


def wrap_lines(text: str, width: float) -> str:
    """Each line of ``text`` wrapped between its words to ``width`` pixels (the font now)."""
    out = []
    for line in text.split("\n"):
        if imgui.calc_text_size(line).x <= width:
            out.append(line)
        else:  # the continuation indented under the first number
            first, *rest = wrapped(line, width).split("\n")
            out += [first, *("   " + r for r in rest)]
    return "\n".join(out)


def view_title(rect: Rect, title: str, scale: float, widest: float | None = None) -> Rect:
    """A view's name in its top-left corner, on a dark strip (the tutors' labels).

    ``widest``: the width of the widest of the titles drawn at one size (a table's).

    Returns:
        Where the strip is (drawn by the window over the view's picture).
    """
    dl = imgui.get_window_draw_list()
    pad = 4.0 * scale
    size = imgui.calc_text_size(title)
    # A title wider than its view (the material table's numbers in a small cell) is drawn
    # smaller, down to TITLE_LEAST of the font, rather than cut at the view's edge.
    shrink = min(1.0, max(TITLE_LEAST, (rect.w - 2 * pad) / max(widest or size.x, 1.0)))
    pushed = shrink < 1.0
    if pushed:
        push_size(imgui.get_font_size() * shrink)
        size = imgui.calc_text_size(title)
    dl.add_rect_filled(imgui.ImVec2(rect.x, rect.y),
                       imgui.ImVec2(rect.x + size.x + 2 * pad, rect.y + size.y + 2 * pad),
                       imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 0.55)))
    dl.add_text(imgui.ImVec2(rect.x + pad, rect.y + pad),
                imgui.get_color_u32(imgui.ImVec4(0.9, 0.9, 0.9, 1.0)), title)
    if pushed:
        imgui.pop_font()
    return Rect(rect.x, rect.y, size.x + 2 * pad, size.y + 2 * pad)


def draw_view(host: Host, name: str, scene: Scene | None = None, kind: str | None = None,
              title: str | None = None, title_width: float | None = None) -> None:
    """One 3D view: render it at its on-screen size if needed, show it, take the mouse.

    ``scene`` and ``kind`` draw a compare panel (a variant of the scene, a screen view)
    called ``title`` (``title_width``: the widest of its table's titles, drawn at one size).
    """
    st = host.state
    views = host.views
    kind = kind or name
    avail = imgui.get_content_region_avail()
    size = (max(1, int(avail.x)), max(1, int(avail.y)))
    fb = imgui.get_io().display_framebuffer_scale
    pixels = (max(1, int(size[0] * fb.x)), max(1, int(size[1] * fb.y)))
    # The frustum drawn in the world view has the screen view's shape (drawn first).
    aspect = pixels[0] / pixels[1] if kind == "screen" else views.screen_aspect()
    texture = views.texture(name, st, pixels, aspect, scene, kind)
    tutor = scene is None  # not a compare panel
    if tutor and kind == "screen":
        if st.probe.on:  # the probe reads the picture of this scene: draw it now
            views.render_requested(st, (name,))
            host.probe.update(st, views.renderer, views.targets[name])
        else:
            host.probe.update(st, views.renderer, None)
    host.wnd.use()
    pos = imgui.get_cursor_screen_pos()
    image(texture, imgui.ImVec2(*size))
    rects = st.frame.rects
    rect = rects[f"view.{name}"] = Rect(pos.x, pos.y, size[0], size[1])
    if tutor:
        # the labels at the Explain window's size, not over LABEL_MOST of a low view
        push_size(min(st.frame.sizes.panel, max(UI_SIZE, LABEL_MOST * rect.h)))
        own = [Rect(p.x, p.y, p.w, p.h) for p in views.world_renderer.placed_labels()] \
            if kind == "world" else []
        draw_vectors(host.probe.explanation, st.scene, kind, rect, pixels, st.frame.rects, own)
        imgui.pop_font()
    shown = title or _(VIEW_TITLES[name])
    rects[f"overlay.{name}.title"] = view_title(rect, shown, st.ui_scale, title_width)
    st.frame.texts[f"overlay.{name}.title"] = shown.split("\n")
    imgui.set_cursor_screen_pos(pos)
    imgui.set_next_item_allow_overlap()  # the probe button sits on top of the view
    imgui.invisible_button(f"##mouse_{name}", imgui.ImVec2(*size),
                           imgui.ButtonFlags_.mouse_button_left
                           | imgui.ButtonFlags_.mouse_button_right)
    _mouse(host, name, kind, scene, pos, size)
    if imgui.begin_popup_context_item(f"menu_{name}"):
        view_menu(host, kind)
        imgui.end_popup()
    if tutor and kind == "screen":
        probe_button(st, host.run, rect)
        gouraud_bar(host, rect)


def _mouse(host: Host, name: str, kind: str, scene: Scene | None, pos: imgui.ImVec2,
           size: tuple[int, int]) -> None:
    """What the mouse does on a view's picture (the invisible button just drawn over it)."""
    st = host.state
    io = imgui.get_io()
    tutor = scene is None
    clicked = (imgui.is_item_deactivated()
               and io.mouse_drag_max_distance_sqr[0] <= CLICK_SLOP ** 2)  # not a drag
    if tutor and kind == "screen" and st.probe.on and clicked:
        # probe the pixel under the cursor
        fb = io.display_framebuffer_scale
        st.probe.click = (int((io.mouse_pos.x - pos.x) * fb.x),
                          int((io.mouse_pos.y - pos.y) * fb.y))
        host.wake()
    compare = st.comparison.compare
    picking = not tutor and compare is not None and compare.is_preset
    if picking and clicked:
        st.comparison.take(st, int(name.removeprefix("view")))
    if imgui.is_item_active() and imgui.is_mouse_dragging(0, 0.0):
        st.frame.relative_drag = True  # an orbit or a rotation goes on past the screen's edge
        if kind == "screen":
            gestures.drag_screen_view(st, io.mouse_delta.x, io.mouse_delta.y, size[1],
                                      io.key_shift, io.key_ctrl)
        else:
            gestures.orbit(st, io.mouse_delta.x, io.mouse_delta.y)
    if kind == "screen" and imgui.is_item_hovered() and imgui.is_mouse_double_clicked(0):
        gestures.pick_at(st, io.mouse_pos.x - pos.x, io.mouse_pos.y - pos.y, size, scene)
    if kind == "world" and imgui.is_item_hovered() and io.mouse_wheel != 0.0:
        gestures.zoom(st, io.mouse_wheel)
    if imgui.is_item_hovered():
        # no tooltip over a view (the room looks at it): the description line says it
        st.frame.hint = (_(LESSON_TEXT["take"]) + " " if picking else "") + \
            (_(PROBE_HINT) if st.probe.on and kind == "screen" else "") + \
            _(SCREEN_VIEW_HINT if kind == "screen" else WORLD_VIEW_HINT)


def per_fragment(state: AppState) -> None:
    """The Gouraud bar's button: light per fragment (Phong shading), one click."""
    state.scene.shading = dataclasses.replace(state.scene.shading, mode="phong")
    state.message = _("per fragment: the spot and the highlight are computed at every "
                      "pixel, not only at the vertices")
    state.changed()


def gouraud_bar(host: Host, rect: Rect) -> None:
    """A line over the screen view's bottom when Gouraud misses a spot or a highlight.

    It says so and offers per-fragment shading with one click.
    """
    st = host.state
    miss = host.gouraud.check(st.scene, st.version, busy=st.history.gesture)
    if miss is None:
        return
    text, short = _(miss.text), _(miss.short)
    button = _("per fragment")
    style = imgui.get_style()
    bw = imgui.calc_text_size(button).x + 2 * style.frame_padding.x
    line_h = imgui.get_frame_height()
    y = rect.y + rect.h - line_h - 4
    dl = imgui.get_window_draw_list()
    dl.add_rect_filled(imgui.ImVec2(rect.x, y - 2),
                       imgui.ImVec2(rect.x + rect.w, y + line_h + 2),
                       imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 0.65)))
    dl.push_clip_rect(imgui.ImVec2(rect.x, y - 2),
                      imgui.ImVec2(rect.x + rect.w - bw - 8, y + line_h + 2), True)
    dl.add_text(imgui.ImVec2(rect.x + 6, y + style.frame_padding.y),
                imgui.get_color_u32(imgui.ImVec4(1.0, 0.85, 0.35, 1.0)), short)
    dl.pop_clip_rect()
    imgui.set_cursor_screen_pos(imgui.ImVec2(rect.x + rect.w - bw - 4, y))
    if imgui.button(f"{button}##gouraud"):
        host.run("per_fragment")
    lo = imgui.get_item_rect_min()
    st.frame.rects["button.per_fragment"] = Rect(lo.x, lo.y, bw, line_h)
    if imgui.is_item_hovered() or Rect(rect.x, y, rect.w, line_h).contains(
            *imgui.get_io().mouse_pos):
        st.frame.hint = text


def view_menu(host: Host, kind: str) -> None:
    """The right-click menus of the views (the tutors': models, materials, toggle)."""
    st = host.state
    ask_mesh = host.files.ask_mesh
    if kind == "screen":
        models_menu_items(st, ask_mesh)
        if imgui.begin_menu(_("Compare side by side")):
            compare_menu_items(st)
            imgui.end_menu()
        if st.layout == "compare" and imgui.menu_item(_("back to the tutor's views"), "",
                                                      False)[0]:
            st.comparison.set(st, None)
        return
    if imgui.begin_menu(_("Models")):
        models_menu_items(st, ask_mesh)
        imgui.end_menu()
    if imgui.begin_menu(_("Materials")):
        for preset_name, label in st.material_presets():
            if imgui.menu_item(f"{label}##{preset_name}", "", False)[0]:
                st.set_material(preset_name)
        imgui.end_menu()
    if imgui.menu_item(_("toggle model"), "", st.scene.world_view.show_model)[0]:
        st.toggle_world_model()
    if imgui.menu_item(_("frame everything"), keys.label("frame_world", st.demo), False)[0]:
        host.run("frame_world")
