"""The window cannot be crashed (issue 18, item 1): the interface's scale, comparisons the
scene cannot take, and mesh files the loader refuses, in the window and on the command line.

The random version of these is tests/monkey.py (test_monkey.py) and the fuzzers (test_fuzz.py);
these are the defects as they were reported, one test each.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from pv112demo.cli import main
from pv112demo.compare import parse_compare
from pv112demo.lessons import LessonError, load_lesson
from pv112demo.resources import LESSONS_DIR
from pv112demo.scene import Scene, SceneError, load_scene
from pv112demo.ui.state import UI_SCALE_STEPS, AppState

ROOT = Path(__file__).resolve().parents[1]


def one_line(text: str) -> str:
    lines = text.strip().splitlines()
    assert len(lines) == 1, text
    assert "Traceback" not in text
    assert all(ch.isprintable() for ch in lines[0]), repr(lines[0])
    return lines[0]


# --- the interface's scale -----------------------------------------------------------------


def _sizes() -> dict:
    from imgui_bundle import imgui

    style = imgui.get_style()
    return {name: (v.x, v.y) if isinstance(v := getattr(style, name), imgui.ImVec2) else v
            for name in ("window_border_hover_padding", "item_spacing", "frame_padding",
                         "window_padding", "scrollbar_size", "grab_min_size", "tab_rounding",
                         "font_scale_main")}


@pytest.mark.parametrize("keys", ["-" * 8, "+0" * 6, "-" * 12 + "+" * 14 + "0-0-"])
def test_ctrl_minus_and_plus_storms_never_wear_the_style_down(app_factory, keys):
    # Ctrl - four times ended the app (IM_ASSERT WindowBorderHoverPadding > 0): each scale was
    # made from the last, and ImGui's rounding wore the sizes down to 0.
    app = app_factory("--demo", "material", size=(800, 600))
    reference = {}
    for scale in UI_SCALE_STEPS:
        app.state.set_ui_scale(scale)
        app.render_frame()
        reference[scale] = _sizes()
    app.state.set_ui_scale(1.0)
    app.render_frame()
    action = {"-": "zoom_out", "+": "zoom_in", "0": "zoom_reset"}
    for key in keys:
        app.run(action[key])
        app.render_frame()
        app.render_frame()
        # the same sizes as when that scale was reached in one step
        assert _sizes() == reference[app.state.ui_scale], (key, app.state.ui_scale)
    assert app.state.ui_scale in UI_SCALE_STEPS


# --- comparisons the scene cannot take ----------------------------------------------------


#: compare text -> what its one line says.
BAD_FOR_THIS_SCENE = {
    "lights[3].enabled=true,false":
        "compare: lights[3].enabled: no such value in the scene (lights has 1; allowed: "
        "lights[0])",
    "model.picked_vertex=999999,1":
        "compare: model.picked_vertex = 999999: out of range (allowed: -1..",
    "model.shape=cube,torus": "",  # fine with the default picked vertex (-1)
}


@pytest.mark.parametrize("text", list(BAD_FOR_THIS_SCENE))
def test_a_comparison_is_checked_as_a_scene_file_is(text):
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    compare = parse_compare(text)
    expected = BAD_FOR_THIS_SCENE[text]
    if not expected:
        assert len(compare.variants(scene)) == 2
        return
    with pytest.raises(SceneError) as e:
        compare.variants(scene)
    assert one_line(str(e.value)).startswith(expected), str(e.value)


def test_a_picked_vertex_is_refused_in_a_compare_as_in_a_scene_file(capsys, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text("[model]\npicked_vertex = 999999\n")
    assert main(["--scene", str(scene), "--screenshot", str(tmp_path / "a.png")]) == 2
    from_file = one_line(capsys.readouterr().err)
    assert main(["--compare", "model.picked_vertex=999999,1", "--view", "compare",
                 "--screenshot", str(tmp_path / "b.png")]) == 2
    from_compare = one_line(capsys.readouterr().err)
    # the same rule and range, in the same words
    assert from_file.partition("model.picked_vertex")[2] == \
        from_compare.partition("model.picked_vertex")[2]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


@pytest.mark.parametrize("view", ["compare", "window", None])
def test_a_bad_compare_on_the_command_line_is_one_line_before_any_window(capsys, tmp_path,
                                                                           view):
    argv = ["--compare", "lights[3].enabled=true,false"]
    if view is not None:
        argv += ["--view", view, "--screenshot", str(tmp_path / "o.png")]
    else:
        argv += ["--window", "headless"]  # would open a window after the check
    assert main(argv) == 2
    assert "lights has 1" in one_line(capsys.readouterr().err)
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("text", ["lights[3].enabled=true,false", "model.picked_vertex=999999,1",
                                  "lights[0].position[9]=1", "shading.terms[0]=diffuse",
                                  "\x1b[2J=1", "material.shininess=\x1b]0;x\x07,8"])
def test_the_windows_typed_comparison_says_why_and_stays(text):
    state = AppState.create(load_scene(ROOT / "assets/scenes/light_material.toml"), "material")
    assert state.comparison.start(state, text) is False
    assert state.layout == "tutor" and state.comparison.compare is None
    assert "\x1b" not in state.message and "\x07" not in state.message
    one_line(state.message)


def test_the_window_menus_comparisons_on_a_scene_that_cannot_take_them():
    # The menu's presets on a mesh file (no analytic normals) or a scene whose light is gone.
    from pv112demo.compare import PRESETS

    state = AppState.create(Scene(), "material")
    state.scene.lights = []
    for text in PRESETS.values():
        state.comparison.start(state, text)  # shown or refused in the status line, never raised
        one_line(state.message)


def test_a_lesson_step_comparing_a_light_its_scene_lacks(tmp_path):
    folder = tmp_path / "lesson"
    folder.mkdir()
    step = (LESSONS_DIR / "pv112-05" / "01-osvetleni.toml").read_text("utf-8")
    step = step.replace("[step]", '[step]\nlayout = "compare"\n'
                        'compare = "lights[3].enabled=true,false"', 1)
    (folder / "01-a.toml").write_text(step, "utf-8")
    with pytest.raises(LessonError) as e:
        load_lesson(folder)
    assert "01-a.toml: compare: lights[3].enabled: no such value" in one_line(str(e.value))
    p = subprocess.run([sys.executable, str(ROOT / "app.py"), "--lesson", str(folder),
                        "--print-shader"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "lights has 1" in one_line(p.stderr)


# --- opening a mesh in the window ---------------------------------------------------------


def test_opening_any_refused_mesh_in_the_window_is_a_message(tmp_path):
    # Every file the loader refuses (test_mesh_limits.py makes them) is a message in the
    # dialog, the scene unchanged: never an exception out of the window's callback.
    from test_mesh_limits import HOSTILE

    from pv112demo.ui.files import FileActions

    state = AppState.create(Scene(), "material")
    files = FileActions(state, lambda what: None, lambda p: None)
    for name, make in HOSTILE.items():
        folder = tmp_path / name
        folder.mkdir()
        path = make(folder)
        message = files.open_mesh(path)
        assert message, name
        one_line(message)
        assert state.scene == Scene(), name


# --- found by the monkey: a picked vertex on a fine mesh froze the window --------------------


def test_a_picked_vertexs_normals_come_from_its_faces_alone(monkeypatch):
    # The three weightings of a picked vertex were computed over the whole mesh, once per
    # weighting drawn (9 passes): on the 1024 x 1024 torus the window froze for over a minute
    # (the monkey's 5 s frame guard caught it). Now only the faces around the vertex are
    # summed; the normals are the whole mesh's (but where they cancel: a fallback, see
    # welded_vertex_normal).
    import numpy as np

    from pv112demo import meshes as mh
    from pv112demo import normals as nrm
    from pv112demo.gpu.normal_overlay import weighting_normals

    for shape, tess in (("torus", (28, 28)), ("sphere", (16, 9)), ("cube", (3,)),
                        ("prism", (8,)), ("soccer", (1,)), ("teapot", (6,))):
        mesh = mh.build_shape(shape, tess)
        full = {w: mh.welded_vertex_normals(mesh.vertices, mesh.faces, w)
                for w in ("average", "area", "angle")}
        for k in range(0, len(mesh.vertices), 7):
            for w, n in weighting_normals(mesh, k).items():
                np.testing.assert_allclose(n, full[w][k], atol=1e-12, err_msg=(shape, k, w))
    seen = []
    real = nrm.vertex_normals
    monkeypatch.setattr(nrm, "vertex_normals",
                        lambda v, f, w="average": seen.append(len(v)) or real(v, f, w))
    fine = mh.build_shape("torus", (1024, 1024))
    weighting_normals(fine, 12345)
    assert seen and max(seen) < 20, seen  # a handful of vertices, not 1,050,625


def test_a_scale_that_is_not_a_number_keeps_the_interface(app_factory):
    # A typed "nan" compares false with both ends of the range: it went through the clamp and
    # ended the app in round() (the panel's slider now sets the scale through set_ui_scale).
    app = app_factory("--demo", "material", size=(640, 400))
    app.state.set_ui_scale(float("nan"))
    assert app.state.ui_scale == 1.0
    app.render_frame()
    app.state.set_ui_scale(float("inf"))
    app.render_frame()
    assert app.state.ui_scale == 4.0


@pytest.mark.parametrize("error", [MemoryError(), RuntimeError("a bug of the loader's"),
                                   ValueError("Iteration limit exceeded!")])
def test_the_windows_open_dialog_catches_whatever_the_loader_raises(tmp_path, monkeypatch,
                                                                    error):
    # Not only the errors it knows: a mesh file never ends the window (issue 18, item 1).
    from pv112demo import meshes
    from pv112demo.meshes import files as mesh_files
    from pv112demo.ui.files import FileActions

    path = tmp_path / "t.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")

    def fail(*args, **kwargs):
        raise error

    monkeypatch.setattr(mesh_files, "_assemble", fail)
    meshes.clear_cache()
    state = AppState.create(Scene(), "material")
    message = FileActions(state, lambda what: None, lambda p: None).open_mesh(path)
    assert "t.obj" in one_line(message)
    if isinstance(error, MemoryError):
        assert "not enough memory" in message
    assert state.scene == Scene()
