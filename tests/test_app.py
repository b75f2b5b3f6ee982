"""The whole window, headless (EGL, synthetic mouse and keys) and in a real window (Xvfb)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from refcheck import check_window
from test_screenshots import compare_with_reference

from pv112demo.scene import load_scene
from pv112demo.ui import gestures
from pv112demo.ui.actions import code_text

pytestmark = pytest.mark.gl
ROOT = Path(__file__).resolve().parents[1]
SIZE = (1280, 720)


def settle(app) -> None:
    for _ in range(10):
        if not app.wants_frame():
            return
        app.render_frame()


def drag(app, x: float, y: float, x2: float, y2: float, steps: int = 10) -> None:
    """Press at (x, y), move in steps to (x2, y2), release; a frame after each event."""
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()
    app.on_mouse_press_event(x, y, 1)
    app.render_frame()
    for k in range(1, steps + 1):
        px, py = x + (x2 - x) * k / steps, y + (y2 - y) * k / steps
        app.on_mouse_position_event(px, py, 0, 0)
        app.render_frame()
    app.on_mouse_release_event(x2, y2, 1)
    app.render_frame()
    settle(app)


def press(app, key) -> None:
    app.on_key_event(key, app.keys.ACTION_PRESS, app.wnd.modifiers)
    app.on_key_event(key, app.keys.ACTION_RELEASE, app.wnd.modifiers)
    app.render_frame()
    settle(app)


def screen_pixels(app) -> np.ndarray:
    return app.views.targets["screen"].read().astype(int)


def center(rect):
    return rect.x + rect.w / 2, rect.y + rect.h / 2


def test_drag_a_command_window_number(app_factory):
    app = app_factory("--demo", "material")
    st = app.state
    before = screen_pixels(app)
    x, y = center(st.frame.rects["material.diffuse[0]"])
    drag(app, x, y, x, y - 25)  # 25 pixels up: +0.01 each
    assert st.scene.material.diffuse[0] == pytest.approx(0.43 + 0.25)
    assert st.held is None
    assert np.abs(screen_pixels(app) - before).max() > 20  # the torus got redder
    assert "{  0.68 ," in code_text(app.state)


def test_drag_a_material_slider(app_factory):
    app = app_factory("--demo", "material")
    st = app.state
    press(app, app.keys.M)  # the material page, in the command window and the panel
    before = screen_pixels(app)
    r = st.frame.rects["panel.shininess"]
    y = r.y + r.h / 2
    drag(app, r.x + 2, y, r.x + r.w - 1, y)  # the whole width of the slider: 0 .. 128
    assert st.scene.material.shininess == pytest.approx(128.0)
    drag(app, r.x + r.w - 1, y, r.x + 1, y)
    assert st.scene.material.shininess == pytest.approx(0.0)
    assert np.abs(screen_pixels(app) - before).max() > 20  # the highlight spread
    press(app, app.keys.R)
    start = load_scene(ROOT / "assets/scenes/light_material.toml")
    # the start-up scene, its world view moved out to show the eye (framed at start-up)
    assert st.scene.world_view.distance > start.world_view.distance
    start.world_view = st.scene.world_view
    assert st.scene == start
    assert np.abs(screen_pixels(app) - before).max() <= 1


def test_pages_and_swap_keys(app_factory):
    app = app_factory("--demo", "material")
    from pv112demo.ui import keys

    assert {s.action for s in keys.SHORTCUTS} <= set(app.actions)  # every key does something
    press(app, app.keys.S)
    assert app.state.page == "spot" and "lights[0].spot_cutoff" in app.state.frame.rects
    press(app, app.keys.L)
    assert app.state.page == "lmodel"
    pos = app_factory("--demo", "position")
    press(pos, pos.keys.S)
    assert pos.state.scene.lights[0].space == "eye"
    assert code_text(pos.state).splitlines()[1].startswith("glLightfv")


def test_rotate_the_model_in_the_screen_view(app_factory):
    app = app_factory("--demo", "material")
    before = screen_pixels(app)
    x, y = center(app.state.frame.rects["view.screen"])
    drag(app, x, y, x + 60, y)
    q1 = app.state.scene.model.orientation
    drag(app, x, y, x + 60, y)
    q2 = app.state.scene.model.orientation
    assert q1 != (1.0, 0.0, 0.0, 0.0) and q2 != q1  # the second drag adds to the first
    assert np.abs(screen_pixels(app) - before).max() > 20


def test_orbit_the_world_view(app_factory):
    app = app_factory("--demo", "position")
    yaw = app.state.scene.world_view.yaw
    x, y = center(app.state.frame.rects["view.world"])
    drag(app, x, y, x + 50, y)
    assert app.state.scene.world_view.yaw == pytest.approx(yaw + 20.0, abs=1.0)


def test_idle_window_draws_no_frames(app_factory):
    app = app_factory("--demo", "material")
    settle(app)
    drawn = app.frames
    for _ in range(50):  # the main loop asks this before every frame
        if app.wants_frame():
            app.render_frame()
    assert app.frames == drawn
    app.on_mouse_position_event(10, 10, 1, 1)
    assert app.wants_frame()


def test_views_are_rendered_only_when_the_scene_changes(app_factory, monkeypatch):
    app = app_factory("--demo", "material")
    calls = []
    import pv112demo.ui.view_cache as cache_module

    real = cache_module.render_screen_view
    monkeypatch.setattr(cache_module, "render_screen_view",
                        lambda *a, **k: (calls.append(1), real(*a, **k)))
    renders = dict(app.views.renders)
    app.on_mouse_position_event(300, 300, 1, 1)  # hover: ImGui redraws, the view does not
    app.render_frame()
    app.render_frame()
    assert calls == [] and app.views.renders == renders
    gestures.rotate_model(app.state, 5, 0)
    app.render_frame()
    assert calls == [1]
    assert app.views.renders == {"screen": renders["screen"] + 1, "world": renders["world"] + 1}


def test_views_render_at_their_on_screen_size(app_factory):
    app = app_factory("--demo", "material", size=(1000, 700))
    r = app.state.frame.rects["view.screen"]
    assert app.views.targets["screen"].size == (int(r.w), int(r.h))
    big = app_factory("--demo", "material", size=(1600, 1000))
    assert big.views.targets["screen"].size[0] > app.views.targets["screen"].size[0]


@pytest.mark.parametrize("demo", ["material", "position"])
def test_reference_window_screenshot(app_factory, headless, request, demo):
    app = app_factory("--demo", demo)
    scene, aspect = app.state.scene.copy(), app.views.screen_aspect()
    rects = dict(app.state.frame.rects)
    image = app.read_window()
    compare_with_reference(image, f"window_{demo}", request.config.getoption("--regenerate"),
                           lambda rgb: check_window(headless, scene, rgb, rects, aspect))


@pytest.mark.xvfb
@pytest.mark.parametrize("demo", ["material", "position"])
def test_real_window_under_xvfb(tmp_path, demo):
    if shutil.which("xvfb-run") is None or shutil.which("xdotool") is None:
        pytest.skip("xvfb-run or xdotool not installed (apt-get install xvfb xdotool)")
    p = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1400x900x24", sys.executable,
                        str(ROOT / "tests" / "xvfb_smoke.py"), str(tmp_path), demo],
                       capture_output=True, text=True, timeout=240)
    assert p.returncode == 0, p.stderr
    result = json.loads(p.stdout.strip().splitlines()[-1])
    assert result["window"], result
    assert result["returncode"] == 0, result["stderr"]
    assert result["std"] > 10  # a picture, not a blank screen
    # frames: the start-up ones and a few after the mouse and Esc; none while idle
    assert result["frames_at_idle_start"] is not None and result["frames_at_idle_start"] > 0
    assert result["frames_at_idle_end"] == result["frames_at_idle_start"], result
    assert result["frames"] is not None and result["frames"] < 40, result
    # the frame a key changed reached the screen (only the changed rectangles are shown)
    assert result["view_change"] > 1.0, result


def test_ui_scale_for_a_projector(app_factory):
    small = app_factory("--demo", "material", size=(1920, 1080))
    big = app_factory("--demo", "material", "--ui-scale", "1.5", size=(1920, 1080))
    # the panel's text and widgets grow (the command window's font fits its width instead),
    # as far as the panel's width holds its rows whole (panels.controls_size: the code's room
    # leaves it 311 px here; at 1280x720 233 px, where 24 px text cut its rows)
    assert big.state.frame.rects["tab.light"].h > 1.2 * small.state.frame.rects["tab.light"].h
    big.state.ui_scale = 2.0  # the panel's slider
    big.render_frame()
    assert imgui_font_scale() == pytest.approx(2.0)


def imgui_font_scale() -> float:
    from imgui_bundle import imgui

    return imgui.get_style().font_scale_main


def test_save_load_and_screenshots(app_factory, tmp_path):
    app = app_factory("--demo", "material")
    gestures.rotate_model(app.state, 30, 10)
    scene = app.state.scene.copy()
    assert app.files.save(tmp_path / "mine.txt") == "the file name must end in .toml"
    assert app.files.save(tmp_path / "mine.toml") is None
    assert load_scene(tmp_path / "mine.toml") == scene
    app.state.reset()
    assert app.files.load(tmp_path / "mine.toml") is None
    assert app.state.scene == scene
    bad = tmp_path / "bad.toml"
    bad.write_text("[camera]\nfovy = 500\n")
    assert "camera.fovy = 500" in app.files.load(bad)
    assert app.state.scene == scene  # a bad file changes nothing
    assert app.files.screenshot("screen", tmp_path / "s.png") is None
    assert app.files.screenshot("window", tmp_path / "w.png") is None
    app.render_frame()
    from PIL import Image

    assert Image.open(tmp_path / "s.png").size == app.views.targets["screen"].size
    assert Image.open(tmp_path / "w.png").size == SIZE


def test_open_a_mesh_file(app_factory, tmp_path):
    app = app_factory("--demo", "position")
    assert "no.obj" in app.files.open_mesh(tmp_path / "no.obj")
    assert app.files.open_mesh(ROOT / "assets/models/flat_cube.obj") is None
    app.render_frame()
    assert app.state.scene.model.path.endswith("flat_cube.obj")


def test_double_click_a_number_to_type_it(app_factory):
    app = app_factory("--demo", "material")
    st = app.state
    press(app, app.keys.S)  # the spotlight page
    x, y = center(st.frame.rects["lights[0].spot_cutoff"])
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()
    for _ in range(2):  # a double-click
        app.on_mouse_press_event(x, y, 1)
        app.render_frame()
        app.on_mouse_release_event(x, y, 1)
        app.render_frame()
    assert st.editing == "lights[0].spot_cutoff"
    app.render_frame()
    for ch in "42":
        app.on_unicode_char_entered(ch)
        app.render_frame()
    press(app, app.keys.ENTER)
    assert st.scene.lights[0].spot_cutoff == 42.0 and st.editing is None
    assert "spot_cutoff = 42 ;" in code_text(app.state)


def test_compare_layout_shows_one_live_view_per_value(app_factory):
    app = app_factory("--demo", "material", "--compare", "material.shininess=8,64,128")
    st = app.state
    assert st.layout == "compare" and [f"view{k}" in app.views.targets for k in range(3)]
    images = [app.views.targets[f"view{k}"].read().astype(int) for k in range(3)]
    assert np.abs(images[0] - images[2]).max() > 30
    gestures.rotate_model(st, 20, 0)  # one drag moves every panel: they are derived from one scene
    app.render_frame()
    after = [app.views.targets[f"view{k}"].read().astype(int) for k in range(3)]
    assert all(np.abs(a - b).max() > 20 for a, b in zip(images, after))
    st.comparison.set(st, None)
    app.render_frame()
    assert st.layout == "tutor" and set(app.views.targets) == {"screen", "world"}


# --- the normals lab in the window -----------------------------------------------------------


def click(app, x: float, y: float, times: int = 1) -> None:
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()
    for _ in range(times):
        app.on_mouse_press_event(x, y, 1)
        app.render_frame()
        app.on_mouse_release_event(x, y, 1)
        app.render_frame()
    settle(app)


def test_normals_keys_and_a_one_click_compare(app_factory):
    app = app_factory("--scene", "assets/scenes/normal_matrix.toml")
    st = app.state
    before = screen_pixels(app)
    press(app, app.keys.F)
    assert (st.scene.shading.mode, st.scene.model.show_normals) == ("flat", "face")
    assert np.abs(screen_pixels(app) - before).max() > 50  # facets and face normals
    press(app, app.keys.F)
    assert (st.scene.shading.mode, st.scene.model.show_normals) == ("phong", "vertex")
    press(app, app.keys.N)
    assert st.scene.model.show_normals == "both"
    press(app, app.keys.W)
    assert st.scene.model.normals == "average"
    # the Normals tab, and its preset: right against wrong, side by side, live
    x, y = center(st.frame.rects["tab.model"])
    click(app, x, y)
    text = "model.normal_matrix=inverse_transpose,model"
    x, y = center(st.frame.rects[f"compare.{text}"])
    click(app, x, y)
    assert st.layout == "compare"
    assert [v.scene.model.normal_matrix for v in st.comparison.variants(st)] == [
        "inverse_transpose", "model"]
    right, wrong = (app.views.targets[f"view{k}"].read().astype(int) for k in range(2))
    assert np.abs(right - wrong)[..., :3].max(axis=2).mean() > 5  # the highlight moved
    st.comparison.set(st, None)
    app.render_frame()
    assert st.layout == "tutor"


def test_ctrl_and_shift_drags_scale_and_move_the_model(app_factory):
    app = app_factory("--demo", "material")
    st = app.state
    x, y = center(st.frame.rects["view.screen"])
    app.wnd.modifiers.ctrl = True
    try:
        drag(app, x, y, x + 60, y)
    finally:
        app.wnd.modifiers.ctrl = False
    sx, sy, sz = st.scene.model.scale
    assert sx > 1.5 and sy == pytest.approx(1.0) and sz == 1.0
    assert st.scene.model.orientation == (1.0, 0.0, 0.0, 0.0)  # not rotated
    app.wnd.modifiers.shift = True
    try:
        drag(app, x, y, x, y - 40)
    finally:
        app.wnd.modifiers.shift = False
    assert st.scene.model.translation[1] > 0.1  # moved up
    assert "glScalef( " in code_text(app.state) and f"{sx:.6g}"[:4] in code_text(app.state)


def test_double_click_picks_the_vertex_under_the_mouse(app_factory, tmp_path):
    scene_file = tmp_path / "prism.toml"
    scene_file.write_text('[model]\nshape = "prism"\nnormals = "average"\n'
                          'orientation = [0.9659258, 0.258819, 0.0, 0.0]\n')
    app = app_factory("--scene", str(scene_file))
    st = app.state
    from pv112demo.gpu.views import screen_camera
    from pv112demo.meshes import WEIGHTING_VERTEX, mesh_for_model
    from pv112demo.transforms import model_matrix

    r = st.frame.rects["view.screen"]
    view, proj = screen_camera(st.scene, r.w / r.h)
    corner = mesh_for_model(st.scene.model).vertices[WEIGHTING_VERTEX]
    clip = proj @ view @ model_matrix(st.scene.model) @ np.array([*corner, 1.0])
    x = r.x + (clip[0] / clip[3] + 1) / 2 * r.w
    y = r.y + (1 - clip[1] / clip[3]) / 2 * r.h
    before = screen_pixels(app)
    click(app, x, y, times=2)
    k = st.scene.model.picked_vertex
    assert k >= 0 and np.allclose(mesh_for_model(st.scene.model).vertices[k], corner)
    assert np.abs(screen_pixels(app) - before).max() > 100  # its three normals are drawn
    assert st.scene.model.orientation == (0.9659258, 0.258819, 0.0, 0.0)  # no drag
