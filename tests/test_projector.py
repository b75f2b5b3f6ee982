"""The window in a lecture hall (issue 12, item 3, and every defect of its first paragraph):
the layout at projector sizes and scales, the keys, undo, drags past the screen's edge,
tooltips, the number format, the world view's framing and labels, the Gouraud hint."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st_
from PIL import Image, ImageDraw, ImageFont
from test_app import center, click, drag, press, settle

from pv112demo.commands import NUMBER_WIDTH, cells, command_text, exact_value, format_value
from pv112demo.gpu.gizmos import (
    FRUSTUM_COLORS,
    Label,
    build_gizmos,
    frustum_color,
    place_labels,
)
from pv112demo.gpu.labels import font_path, label_pixels, measure, rasterize
from pv112demo.gpu.views import framed_points, world_camera
from pv112demo.materials import presets
from pv112demo.scene import Light, Material, Scene, load_scene
from pv112demo.ui.actions import code_text, view_aspects
from pv112demo.ui.layout import VIEW_SHARE, layout
from pv112demo.ui.panels import PANEL_PAGES

pytestmark = pytest.mark.gl
ROOT = Path(__file__).resolve().parents[1]
FAILURES = ROOT / "tests" / "failures"


def key(app, name: str, ctrl: bool = False, shift: bool = False) -> None:
    """Press and release a key with modifiers, then draw a frame."""
    mods = app.wnd.modifiers
    mods.ctrl, mods.shift = ctrl, shift
    try:
        press(app, getattr(app.keys, name))
    finally:
        mods.ctrl = mods.shift = False


# --- the layout --------------------------------------------------------------------------------


@pytest.mark.parametrize("size", [(1280, 720), (1600, 900), (1920, 1080)])
@pytest.mark.parametrize("scale", [1.0, 1.5, 2.0])
@pytest.mark.parametrize("demo", ["material", "position"])
def test_full_page_names_and_views_take_half_the_window(app_factory, size, scale,  # noqa: F811
                                                        demo):
    app = app_factory("--demo", demo, "--ui-scale", str(scale), "--lang", "cs", size=size)
    image = app.read_window()
    try:
        check_layout(app, size)
    except AssertionError:  # the screenshot, to look at (tests/failures is git-ignored)
        FAILURES.mkdir(exist_ok=True)
        w, h = size
        Image.fromarray(image[..., :3]).save(FAILURES / f"layout_{demo}_{w}x{h}_{scale}.png")
        raise


def check_layout(app, size: tuple[int, int]) -> None:
    """The views take half the window; every page button is whole, its text drawn."""
    from imgui_bundle import imgui

    from pv112demo import i18n
    from pv112demo.ui.presenter import push_size

    st = app.state
    image = app.read_window()
    w, h = size
    views = st.frame.rects["view.screen"].area + st.frame.rects["view.world"].area
    # At a larger UI scale the views give the code the room of its size at UI scale 1 (a
    # larger UI never makes it smaller: test_presentation), even below half the window: at
    # 1280x720, UI scale 2, 48%.
    share = 0.5 if st.ui_scale <= 1.0 else 0.45
    assert views >= share * w * h, f"views take {views / (w * h):.1%} of the window"
    panel = st.frame.rects["window.panel"]
    widths: dict[str, float] = {}
    real = app.draw_ui

    def draw_ui():
        real()
        push_size(st.frame.sizes.controls)  # at the panel's text size, as its buttons
        widths.update({k: imgui.calc_text_size(i18n._(t)).x for k, t, _w in PANEL_PAGES})
        imgui.pop_font()

    app.draw_ui = draw_ui
    app.render_frame()
    for page, title, _what in PANEL_PAGES:
        r = st.frame.rects[f"tab.{page}"]
        label = i18n._(title)
        # the button is whole inside the panel and as wide as its label: nothing is cut
        assert r.inside(panel), (page, r, panel)
        assert r.w >= widths[page], (page, label, r.w, widths[page])
        button = image[int(r.y):int(r.y + r.h), int(r.x):int(r.x + r.w), :3].astype(int)
        assert (button.max(axis=2) > 200).sum() > 20, f"{label}: no text drawn"


def test_the_layout_keeps_the_views_share_at_every_size():
    for demo in ("material", "position"):
        for w, h in ((800, 600), (1280, 720), (1280, 800), (2560, 1440), (1024, 1024)):
            for scale in (0.75, 1.0, 2.0, 3.0):
                r = layout(demo, w, h, scale)
                assert r["screen"].area + r["world"].area >= VIEW_SHARE * w * h * 0.999
                assert r["commands"].h > 0 and r["panel"].w <= 0.3 * w + 1e-9


def test_the_command_window_text_grows_with_the_window(app_factory):  # noqa: F811
    """Its text fills the window (the issue: small text, most of the area empty)."""
    fits = []
    for size in ((1280, 720), (1920, 1080)):
        app = app_factory("--demo", "material", size=size)
        box, win = app.state.frame.rects["commands.text"], app.state.frame.rects["window.commands"]
        assert box.h >= 0.6 * win.h or box.w >= 0.85 * win.w, (box, win)
        fits.append(app.command_fit.large)
    assert fits[1] > 1.3 * fits[0]


# --- keys ----------------------------------------------------------------------------------------


def test_f11_ctrl_plus_minus_zero_and_the_key_help(app_factory):  # noqa: F811
    app = app_factory("--demo", "material")
    st = app.state
    key(app, "F11")
    assert app.fullscreen
    key(app, "F11")
    assert not app.fullscreen
    key(app, "EQUAL", ctrl=True)
    assert st.ui_scale == 1.1
    key(app, "NUMBER_1", ctrl=True)  # "+" on a Czech keyboard
    assert st.ui_scale == 1.25
    key(app, "MINUS", ctrl=True)
    assert st.ui_scale == 1.1
    key(app, "NUMBER_0", ctrl=True)
    assert st.ui_scale == 1.0
    key(app, "S", ctrl=True)  # Ctrl S is not s: no page change
    assert st.page == "material"
    before = app.read_window().astype(int)
    key(app, "F1")
    assert st.show_key_help and "key_help" in st.frame.rects
    r = st.frame.rects["key_help"]
    assert r.inside(st.frame.rects["window.panel"]) is False  # over the window's middle
    assert np.abs(app.read_window().astype(int) - before).max() > 100
    key(app, "ESCAPE")  # closes the help, does not quit
    assert not st.show_key_help and not app.wnd.is_closing
    app.on_unicode_char_entered("?")
    app.render_frame()
    assert st.show_key_help
    app.on_unicode_char_entered("?")
    assert not st.show_key_help
    assert not app.wnd.exit_key and not app.wnd.fullscreen_key  # the key table decides


# --- undo ----------------------------------------------------------------------------------------


def test_undo_and_redo_every_change_one_drag_one_step(app_factory):  # noqa: F811
    app = app_factory("--demo", "material")
    st = app.state
    start = st.scene.copy()
    x, y = center(st.frame.rects["material.diffuse[0]"])
    drag(app, x, y, x, y - 25, steps=12)  # twelve changes, one drag
    dragged = st.scene.copy()
    assert dragged.material.diffuse[0] == pytest.approx(0.68) and len(st.history.undo_stack) == 1
    key(app, "F")  # a key: one step
    assert st.scene.shading.mode == "flat"
    key(app, "Z", ctrl=True)
    assert st.scene == dragged
    key(app, "Z", ctrl=True)
    assert st.scene == start
    key(app, "Z", ctrl=True)
    assert st.scene == start and "undo" in st.message
    key(app, "Z", ctrl=True, shift=True)
    assert st.scene == dragged
    key(app, "Y", ctrl=True)
    assert st.scene.shading.mode == "flat"
    # a panel slider dragged across: one step too
    st.panel_page = "material"
    settle(app)
    app.render_frame()
    r = st.frame.rects["panel.shininess"]
    drag(app, r.x + 2, r.y + r.h / 2, r.x + r.w - 1, r.y + r.h / 2)
    assert st.scene.material.shininess == pytest.approx(128.0)
    key(app, "Z", ctrl=True)
    assert st.scene.material.shininess == start.material.shininess
    assert code_text(app.state) == command_text(st.scene, "material")  # the text follows


# --- drags past the screen's edge -------------------------------------------------------------


def test_a_number_drag_goes_on_past_the_edge(app_factory):  # noqa: F811
    """While a number is held the window takes relative motion (glfw's disabled cursor gives
    unlimited positions): far above the window the value still grows, to its range's end."""
    app = app_factory("--demo", "material")
    st = app.state
    x, y = center(st.frame.rects["lights[0].position[1]"])
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()
    app.on_mouse_press_event(x, y, 1)
    app.render_frame()
    assert app.relative_mouse
    values = []
    for k in range(1, 9):  # to 4000 pixels above the window's top
        app.on_mouse_position_event(x, -500.0 * k, 0, 0)
        app.render_frame()
        values.append(st.scene.lights[0].position[1])
    assert values[0] > 2.0 and values == sorted(values) and values[-1] == 5.0
    app.on_mouse_release_event(x, -4000.0, 1)
    app.render_frame()
    assert not app.relative_mouse and st.held is None
    # a view's drag (orbit) takes it too
    x, y = center(st.frame.rects["view.world"])
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()
    app.on_mouse_press_event(x, y, 1)
    app.render_frame()
    app.on_mouse_position_event(x + 30, y, 0, 0)
    app.render_frame()
    assert app.relative_mouse
    app.on_mouse_release_event(x + 30, y, 1)
    app.render_frame()
    assert not app.relative_mouse


# --- tooltips --------------------------------------------------------------------------------


def hover(app, x: float, y: float, seconds: float) -> np.ndarray:
    app.on_mouse_position_event(x, y, 0, 0)
    for _k in range(int(seconds / 0.05)):
        app.render_frame(0.05)
    return app.read_window().astype(int)


def test_tooltips_wait_and_never_cover_a_view(app_factory):  # noqa: F811
    app = app_factory("--demo", "material")
    st = app.state
    screen = st.frame.rects["view.screen"]
    rest = app.read_window().astype(int)

    def inside(img, r):
        return img[int(r.y):int(r.y + r.h), int(r.x):int(r.x + r.w)]

    # the mouse rests on the screen view: no tooltip there, the description line says it
    img = hover(app, *center(screen), 2.0)
    assert np.abs(inside(img, screen) - inside(rest, screen)).max() <= 1
    assert "Screen view" in st.frame.describe(None)
    # a panel button: nothing at once, a tooltip after the delay, inside the panel
    r = st.frame.rects["tab.material"]
    first = hover(app, *center(r), 0.05)
    later = hover(app, *center(r), 1.2)
    panel = st.frame.rects["window.panel"]
    assert np.abs(later - first).max() > 100
    changed = np.argwhere(np.abs(later - first).max(axis=2) > 30)
    assert changed[:, 1].min() >= panel.x - 1  # not over the world view beside the panel
    for name in ("view.screen", "view.world"):
        rect = st.frame.rects[name]
        assert np.abs(inside(later, rect) - inside(rest, rect)).max() <= 1


# --- numbers -------------------------------------------------------------------------------------

PRESET_VALUES = sorted({v for p in presets().values()
                        for v in (*p.ambient, *p.diffuse, *p.specular, p.shininess)})


def check_number(v: float) -> None:
    text = format_value(v)
    assert re.fullmatch(r"-?\d+\.\d\d", text), text
    assert text != "-0.00"
    assert abs(float(text) - v) <= 0.005 + 1e-9 * abs(v)
    assert float(exact_value(v)) == v  # the hover and the copy: every digit
    if -10 < v < 100:
        assert len(text) <= NUMBER_WIDTH


@pytest.mark.parametrize("v", PRESET_VALUES)
def test_every_preset_value_in_the_one_format(v):
    check_number(v)


@given(st_.floats(-1e6, 1e6, allow_nan=False))
def test_any_number_in_the_one_format(v):
    check_number(v)


@given(st_.lists(st_.lists(st_.floats(-5.0, 5.0, allow_nan=False), min_size=4, max_size=4),
                 min_size=2, max_size=4))
def test_columns_line_up_whatever_the_values(rows):
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    names = ("ambient", "diffuse", "specular")
    scene.lights[0] = dataclasses.replace(scene.lights[0], position=(*rows[0][:3], 1.0))
    for name, row in zip(names, rows[1:]):
        clamped = tuple(min(max(abs(c) / 5.0, 0.0), 1.0) for c in row)
        scene.lights[0] = dataclasses.replace(scene.lights[0], **{name: clamped})
    lines = command_text(scene, "material").splitlines()[:4]
    commas = {tuple(m.start() for m in re.finditer(",", line)) for line in lines}
    assert len(commas) == 1 and len({len(line) for line in lines}) == 1, lines


def test_a_presets_exact_values_on_hover_and_in_the_panel(app_factory, monkeypatch):  # noqa: F811
    app = app_factory("--demo", "material")
    st = app.state
    st.set_material("pewter")
    st.panel_page = "material"
    from imgui_bundle import imgui

    shown: list[str] = []
    real = imgui.text_wrapped
    monkeypatch.setattr(imgui, "text_wrapped", lambda t: (shown.append(t), real(t))[1])
    app.render_frame()
    assert any("0.427451" in t and "9.84615" in t for t in shown)  # under the preset
    c = cells(st.scene, "material")["material.diffuse[0]"]
    assert c.text(st.scene) == "0.43" and c.exact(st.scene) == "0.427451"



def test_a_long_gl_name_wraps_after_an_underscore_never_inside_a_word(app_factory,  # noqa: F811
                                                                      monkeypatch):
    # 1920x1080 at UI scale 2: the panel was too narrow for "GL_LIGHT_MODEL_LOCAL_VIEWER" beside
    # its box; ImGui's own wrapping cut it as "...LOCAL_VIEWE" / "R". (Its text now fits the
    # panel's width there: a lesson at 1280x720, UI scale 2 leaves the panel narrower still.)
    app = app_factory("--lesson", "pv112-05", "--ui-scale", "2", "--lang", "cs",
                      size=(1280, 720))
    app.state.panel_page = "light"
    from imgui_bundle import imgui

    from pv112demo.ui.flow import wrapped

    shown: list[str] = []
    real = imgui.text_unformatted
    monkeypatch.setattr(imgui, "text_unformatted", lambda t, *a: (shown.append(t), real(t, *a))[1])
    app.render_frame()
    name = "GL_LIGHT_MODEL_LOCAL_VIEWER"
    drawn = [t for t in shown if t.replace("\n", "") == name]
    assert drawn and "\n" in drawn[0], shown  # it is wrapped here ...
    assert all(line.endswith("_") for line in drawn[0].split("\n")[:-1])  # ... after a "_"
    # any width: the words and the name come back whole, breaks only at spaces or after "_",
    # and a line is wider than asked only where one piece alone is
    text = "GL_LIGHT_MODEL_LOCAL_VIEWER a GL_SPOT_CUTOFF of 180"
    for width in (1.0, 40.0, 80.0, 120.0, 200.0, 400.0, 4000.0):
        lines = wrapped(text, width).split("\n")
        rebuilt = ""
        for line in lines:
            rebuilt += ("" if rebuilt.endswith("_") or not rebuilt else " ") + line
            pieces = re.findall(r"[^_ ]*_+|[^_ ]+", line)
            assert imgui.calc_text_size(line).x <= width or len(pieces) == 1, (width, line)
        assert rebuilt == text, (width, lines)

# --- the panel's pages: what the issue found ------------------------------------------------


def test_no_page_is_called_model_for_the_light_model(app_factory, monkeypatch):  # noqa: F811
    """The light model (glLightModel) is on the Light page, the model on Model & normals."""
    from imgui_bundle import imgui

    assert "Model" not in {title for _k, title, _w in PANEL_PAGES}
    app = app_factory("--demo", "material")
    st = app.state
    seen: dict[str, list[str]] = {}
    real_checkbox, real_begin_combo = imgui.checkbox, imgui.begin_combo
    monkeypatch.setattr(imgui, "checkbox", lambda label, v: (
        seen.setdefault(st.panel_page, []).append(label), real_checkbox(label, v))[1])
    monkeypatch.setattr(imgui, "begin_combo", lambda label, *a: (
        seen.setdefault(st.panel_page, []).append(label), real_begin_combo(label, *a))[1])
    for page in ("light", "model"):
        st.panel_page = page
        app.render_frame()
    assert "GL_LIGHT_MODEL_TWO_SIDE" in seen["light"]
    assert "model" in seen["model"] and "GL_LIGHT_MODEL_TWO_SIDE" not in seen["model"]
    press(app, app.keys.L)  # the tutor's l: the light model page and the Light page
    assert st.page == "lmodel" and st.panel_page == "light"


def test_the_spot_page_says_180_as_the_command_window_does(app_factory, monkeypatch):  # noqa: F811
    from imgui_bundle import imgui

    app = app_factory("--demo", "material")
    st = app.state
    st.panel_page = "spot"
    formats: list[tuple[str, float, str]] = []
    real = imgui.slider_float
    monkeypatch.setattr(imgui, "slider_float", lambda label, v, lo, hi, fmt="%.3f", *a: (
        formats.append((label, v, fmt)), real(label, v, lo, hi, fmt, *a))[1])
    app.render_frame()
    (cutoff,) = [f for f in formats if f[0].endswith("##cutoff")]
    assert cutoff[1] == 180.0 and "180" in cutoff[2] and "90" not in cutoff[2]
    assert "spot_cutoff = 180 ;" in code_text(app.state)
    st.scene.lights[0] = dataclasses.replace(st.scene.lights[0], spot_cutoff=30.0)
    formats.clear()
    app.render_frame()
    (cutoff,) = [f for f in formats if f[0].endswith("##cutoff")]
    assert cutoff[1] == 30.0


def test_alpha_below_one_is_said_to_have_no_effect(app_factory, monkeypatch):  # noqa: F811
    from imgui_bundle import imgui

    app = app_factory("--demo", "material")
    st = app.state
    st.set_material("emerald")  # Kd alpha 0.55
    st.panel_page = "material"
    said: list[str] = []
    real = imgui.text_wrapped
    monkeypatch.setattr(imgui, "text_wrapped", lambda t: (said.append(t), real(t))[1])
    app.render_frame()
    assert any("alpha 0.55: no visible effect" in t and "GL_BLEND" in t for t in said)
    assert "/* alpha 0.55 has no effect: GL_BLEND is not enabled */" in code_text(app.state)


def test_colour_editors_count_0_to_1(app_factory, monkeypatch):  # noqa: F811
    """Every colour editor and its picker in floats, RGB, no 0..255 tooltip, no hex field."""
    from imgui_bundle import imgui

    app = app_factory("--demo", "material")
    st = app.state
    flags: list[int] = []
    for name in ("color_edit3", "color_edit4", "color_picker3", "color_picker4",
                 "color_button"):
        real = getattr(imgui, name)
        monkeypatch.setattr(imgui, name, lambda label, v, f=0, *a, real=real: (
            flags.append(int(f)), real(label, v, f, *a))[1])
    click(app, *center(st.frame.rects["tab.material"]))
    x, y = st.frame.rects["panel.shininess"].x, st.frame.rects["panel.shininess"].y
    click(app, x + 5, y - 2 * st.frame.rects["panel.shininess"].h)  # a swatch: the picker opens
    app.render_frame()
    assert len(flags) > 8
    F = imgui.ColorEditFlags_
    for f in flags:
        assert f & F.float and f & F.display_rgb and not f & F.display_hex
        assert f & F.no_options  # no switching to 0..255
    assert any(f & F.no_tooltip for f in flags)  # the swatch's tooltip would say 0..255


# --- the world view ------------------------------------------------------------------------------


def test_v_frames_the_eye_the_model_and_every_light(app_factory):  # noqa: F811
    app = app_factory("--demo", "material")
    st = app.state
    st.scene.lights.append(Light(position=(6.0, 1.0, -4.0, 1.0), diffuse=(0, 1, 0, 1)))
    st.scene.lights.append(Light(position=(0.0, -1.0, 0.0, 0.0)))
    st.changed()
    press(app, app.keys.V)
    r, s = st.frame.rects["view.world"], st.frame.rects["view.screen"]
    view, proj = world_camera(st.scene, r.w / r.h)
    bounds = np.array([[-1.0, -1.0, -0.25], [1.0, 1.0, 0.25]])
    pts = framed_points(st.scene, s.w / s.h, bounds)
    clip = np.c_[pts, np.ones(len(pts))] @ (proj @ view).T
    ndc = clip[:, :2] / clip[:, 3:]
    assert (clip[:, 3] > 0).all() and (np.abs(ndc) <= 0.83).all()
    assert np.abs(ndc).max() > 0.75  # and not lost in the middle: framed, not zoomed out


def test_the_start_up_world_view_shows_the_eye():
    """The tutor's view cut the eye at the left edge: at start-up it is framed in."""
    for demo in ("material", "position"):
        from pv112demo.cli import headless_app

        app = headless_app(["--demo", demo])
        try:
            st = app.state
            r, s = view_aspects(app)
            view, proj = world_camera(st.scene, r)
            eye = np.array([*st.scene.camera.eye, 1.0])
            c = proj @ view @ eye
            assert np.abs(c[:2] / c[3]).max() < 0.9, demo
        finally:
            app.close()
            app.wnd.destroy()


def test_labels_stay_whole_inside_the_view_and_lost_lights_get_an_arrow():
    size = (300, 200)
    vp = np.eye(4)  # world x, y are already the view's -1..1

    def m(text):
        return measure(text, 14)

    labels = [Label("L0", np.array([0.999, 0.999, 0.0]), (1, 1, 1, 1), keep=True),   # corner
              Label("L1", np.array([5.0, 0.0, 0.0]), (1, 1, 1, 1), keep=True),       # outside
              Label("x", np.array([-3.0, 0.0, 0.0]), (1, 1, 1, 1)),                   # dropped
              Label("L2", np.array([0.0, 0.0, 0.0]), (1, 1, 1, 1), keep=True)]
    placed = {p.text.split()[0]: p for p in place_labels(labels, vp, size, m)}
    assert set(placed) == {"L0", "L1", "L2"}
    for p in placed.values():
        assert 0 <= p.x and p.x + p.w <= size[0] and 0 <= p.y and p.y + p.h <= size[1]
    assert placed["L1"].outside and placed["L1"].text == "L1 →"
    assert not placed["L2"].outside and placed["L2"].x > size[0] / 2  # right of its point


def test_labels_have_real_digits():
    """"L0" is the font's L and 0 (Inconsolata has every digit), not a box."""
    from fontTools.ttLib import TTFont

    cmap = TTFont(str(font_path())).getBestCmap()
    assert all(ord(c) in cmap for c in "0123456789L→←↑↓↗↘↖↙")
    digits = [rasterize(str(d), 20) for d in range(10)]
    assert len({d.tobytes() for d in digits}) == 10
    box = rasterize("\ue000", 20)  # not in the font: its .notdef box
    assert all(d.shape != box.shape or np.abs(d.astype(int) - box).sum() > 255 * 5
               for d in digits)
    # the label is what Pillow draws of the font: the glyphs themselves
    font = ImageFont.truetype(str(font_path()), 20)
    ref = Image.new("L", rasterize("L0", 20).shape[::-1], 0)
    ImageDraw.Draw(ref).text((1, 0), "L0", fill=255, font=font)
    assert np.array_equal(np.asarray(ref), rasterize("L0", 20))


def test_a_directional_lights_label_appears_in_the_world_view(headless):
    scene = load_scene(ROOT / "assets/scenes/light_position.toml")
    scene.world_view.show_model = False
    scene.lights[0] = dataclasses.replace(scene.lights[0], diffuse=(1.0, 0.2, 0.2, 1.0))
    size = (256, 256)
    img = headless.render(scene, "world", size).astype(int)
    g = build_gizmos(scene, 1.0)
    view, proj = world_camera(scene, 1.0)
    px = label_pixels(size[1])
    (l0,) = [p for p in place_labels(g.labels, proj @ view, size, lambda t: measure(t, px))
             if p.text.startswith("L0")]
    assert not l0.outside
    patch = img[int(l0.y):int(l0.y + l0.h), int(l0.x):int(l0.x + l0.w)]
    reddish = (patch[..., 0] > 180) & (patch[..., 1] < 120)
    assert reddish.sum() > 10  # the label's text, in the light's colour


def test_the_far_plane_is_translucent(headless):
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    scene.world_view.show_model = False
    img = headless.render(scene, "world", (256, 256)).astype(int)
    g = build_gizmos(scene, 1.0)
    far = np.asarray(g.translucent, float).reshape(-1, 7)
    alphas = sorted(set(far[:, 6]))
    assert max(alphas) < 1.0 and len(g.triangles) == 0  # no opaque plane any more
    # where only the far plane covers the black background: its grey times its alpha
    view, proj = world_camera(scene, 1.0)
    corners = far[:6, :3] if far[0, 6] < 0.4 else far[6:12, :3]
    c = (np.c_[corners, np.ones(6)] @ (proj @ view).T)
    ndc = c[:, :2] / c[:, 3:]
    x, y = ndc.mean(axis=0)
    col, row = int((x + 1) / 2 * 256), int((1 - y) / 2 * 256)
    value = img[row, col, 0]
    assert 10 <= value <= 40, value  # 0.3 x 0.35 x 255 = 27; the opaque plane was 77


def test_the_frustum_is_never_a_lights_colour():
    for diffuse in ((0, 1, 0, 1), (0.55, 0.62, 0.9, 1), (1, 1, 1, 1), (0.9, 0.6, 0.2, 1)):
        scene = Scene(lights=[Light(diffuse=diffuse)])
        edge = np.asarray(frustum_color(scene)[:3])
        assert np.linalg.norm(edge - np.asarray(diffuse[:3])) > 0.5, diffuse
    three = load_scene(ROOT / "tests/data/three_lights_teapot.toml")
    edge = np.asarray(frustum_color(three)[:3])
    for _i, light in three.enabled_lights():
        assert np.linalg.norm(edge - np.asarray(light.diffuse[:3])) > 0.4
    assert frustum_color(three) in FRUSTUM_COLORS


def test_the_look_at_center_is_labelled_center():
    scene = load_scene(ROOT / "assets/scenes/light_position.toml")
    g = build_gizmos(scene, 1.0)
    texts = {label.text: label for label in g.labels}
    assert "e" not in texts and np.allclose(texts["center"].anchor, scene.camera.center)
    assert np.linalg.norm(texts["eye"].anchor - scene.camera.eye) < 0.25  # just below the eye


def test_the_soccer_ball_is_whole_in_its_view(headless):
    """At every size the window gives the screen view (and the tutor's square), none of the
    ball touches an edge (it was cut at the top)."""
    scene = load_scene(ROOT / "assets/scenes/light_position.toml")
    sizes = {(256, 256), (640, 480)}
    for w, h in ((1280, 720), (1280, 800), (1600, 900), (1920, 1080)):
        for scale in (1.0, 1.5, 2.0):
            r = layout("position", w, h, scale)["screen"]
            sizes.add((int(r.w), int(r.h)))
    for size in sorted(sizes):
        img = headless.render(scene, "screen", size).astype(int)
        background = np.array([51, 51, 51])
        for edge in (img[:2], img[-2:], img[:, :2], img[:, -2:]):
            assert (np.abs(edge[..., :3] - background).max(axis=-1) <= 2).all(), size


# --- the Gouraud hint ---------------------------------------------------------------------------


def test_the_gouraud_hint_and_its_one_click_switch(app_factory):  # noqa: F811
    app = app_factory("--demo", "material")
    st = app.state
    now = [0.0]
    app.gouraud.clock = lambda: now[0]  # the hint waits for the change to settle: our clock
    assert "button.per_fragment" not in st.frame.rects  # the tutor's torus: nothing missed
    st.scene.lights[0] = dataclasses.replace(st.scene.lights[0], spot_cutoff=10.0,
                                             spot_direction=(2.0, -2.0, -2.0))
    st.changed()
    app.render_frame()
    settle(app)
    checks = app.gouraud.checks
    assert not app.wants_frame() and "button.per_fragment" not in st.frame.rects  # not yet
    assert 0.0 < app.wait_seconds() <= app.gouraud.settle  # the idle window wakes for it
    now[0] += app.gouraud.settle
    app.idle()  # the change has settled: checked between frames, and the bar wants a frame
    assert app.gouraud.checks == checks + 1 and app.wants_frame()
    settle(app)
    miss = app.gouraud.check(st.scene, st.version)
    assert miss is not None and miss.kind == "spot"
    assert "button.per_fragment" in st.frame.rects
    assert st.frame.rects["button.per_fragment"].inside(st.frame.rects["view.screen"])
    st.frame.rects.pop("button.per_fragment")
    click(app, *center(app.state.frame.rects.get("button.per_fragment")
                       or _hint_button(app)))
    assert st.scene.shading.mode == "phong"
    app.render_frame()
    assert app.gouraud.check(st.scene, st.version) is None
    key(app, "Z", ctrl=True)  # undone like any change
    assert st.scene.shading.mode == "gouraud"


def _hint_button(app):
    app.render_frame()
    return app.state.frame.rects["button.per_fragment"]


def test_a_sharp_highlight_between_vertices_is_hinted_too():
    from pv112demo.gouraud import missed

    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    assert missed(scene) is None
    scene.material = Material(diffuse=(0.3, 0.3, 0.4, 1), specular=(1, 1, 1, 1), shininess=128.0)
    m = missed(scene)
    assert m is not None and m.kind == "highlight" and m.difference > 0.2
    scene.shading.mode = "phong"
    assert missed(scene) is None


def test_the_hint_is_checked_once_a_change_settles(monkeypatch):
    """No check while the scene keeps changing (keys, typed values, drags), one at the end."""
    from pv112demo import gouraud

    calls = []
    monkeypatch.setattr(gouraud, "missed", lambda scene: calls.append(1) or "miss")
    now = [100.0]
    check = gouraud.GouraudCheck(clock=lambda: now[0])
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    for version in range(1, 6):  # a key a frame, 20 ms apart: nothing checked
        check.begin_frame()
        assert check.check(scene, version) is None
        assert 0.0 < check.due_in() <= check.settle
        now[0] += 0.02
    assert calls == []
    now[0] += check.settle
    check.begin_frame()
    assert check.due_in() is None  # nobody asked this frame (the hint is not on screen)
    assert check.check(scene, 5) == "miss" and calls == [1]  # settled: checked once
    assert check.check(scene, 5) == "miss" and calls == [1] and check.due_in() is None
    check.check(scene, 6)
    now[0] += 1.0
    assert check.check(scene, 6, busy=True) == "miss" and calls == [1]  # a drag goes on
    assert check.check(scene, 6) == "miss" and calls == [1, 1]
    scene.shading.mode = "phong"  # nothing to miss: answered at once, no check
    assert check.check(scene, 7) is None and calls == [1, 1] and check.due_in() is None
    assert check.checks == 2


# --- a real window ---------------------------------------------------------------------------


@pytest.mark.xvfb
def test_real_window_fullscreen_and_a_drag_past_the_screens_edge(tmp_path):
    """Under Xvfb (1400x900 screen): F11 takes the whole screen and gives it back; light_pos
    y dragged 1000 pixels down, 369 of them past the screen's bottom, reaches -5 (without the
    disabled cursor the X pointer stops at the edge: -1.68)."""
    import json
    import shutil
    import subprocess
    import sys

    if shutil.which("xvfb-run") is None or shutil.which("xdotool") is None:
        pytest.skip("xvfb-run or xdotool not installed (apt-get install xvfb xdotool)")
    from pv112demo.cli import headless_app

    probe = headless_app(["--demo", "material", "--lang", "cs"], (1280, 720))
    try:
        for _k in range(3):
            probe.render_frame()
        cell = probe.state.frame.rects["lights[0].position[1]"]
    finally:
        probe.close()
        probe.wnd.destroy()
    x, y = center(cell)
    p = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1400x900x24", sys.executable,
                        str(ROOT / "tests" / "xvfb_projector.py"), str(tmp_path), str(x),
                        str(y)], capture_output=True, text=True, timeout=240)
    assert p.returncode == 0, p.stderr
    result = json.loads(p.stdout.strip().splitlines()[-1])
    assert result["window"] and result["returncode"] == 0, result
    assert result["start"][2:] == [1280, 720] and result["back"][2:] == [1280, 720]
    assert result["fullscreen"][2:] == [1400, 900]
    scene = load_scene(result["scene"])
    assert scene.lights[0].position[1] == -5.0
    assert f"x:{int(x)} y:{int(y)}" in result["pointer_after"]  # put back where it began
