"""Lessons (issue 12, item 1): the packaged lesson pv112-05, its steps in the window, the
command line (start at a step, a headless screenshot, the export), and broken step files."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pv112demo.cli import DEMOS
from pv112demo.compare import COMPONENTS
from pv112demo.lessons import LANGUAGES, LessonError, load_lesson, packaged_lessons
from pv112demo.resources import LESSONS_DIR
from pv112demo.scene import load_scene
from pv112demo.ui import lecture
from pv112demo.ui.layout import grid_layout

ROOT = Path(__file__).resolve().parents[1]
LESSON = LESSONS_DIR / "pv112-05"
CZECH = set("áčďéěíňóřšťúůýžÁČĎÉĚÍŇÓŘŠŤÚŮÝŽ")


def run(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "app.py"), *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)


def assert_one_line_error(p: subprocess.CompletedProcess, *fragments: str) -> str:
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert "Traceback" not in p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    return lines[0]


@pytest.fixture(scope="module")
def lesson():
    return load_lesson("pv112-05")


# --- the lesson's content ------------------------------------------------------------------------


def test_the_lesson_is_packaged_and_every_step_loads(lesson):
    assert "pv112-05" in packaged_lessons()
    assert lesson.name == "pv112-05"
    assert len(lesson.steps) >= 20
    names = [s.name for s in lesson.steps]
    assert names == sorted(names) and len(set(names)) == len(names)
    for step in lesson.steps:
        for lang in LANGUAGES:
            assert step.title(lang).strip() and step.caption(lang).strip(), step.name
        # Czech with its diacritics (the slides' extracted text had lost them)
        assert CZECH & set(step.title("cs") + step.caption("cs")), step.name
        assert step.caption("cs") != step.caption("en"), step.name
        assert step.table.slide is not None, step.name


def _has(lesson, test) -> list[str]:
    return [s.name for s in lesson.steps if test(s)]


def _compares(step, path: str, values=None) -> bool:
    c = step.compare
    return c is not None and c.path == path and (values is None or c.values == values)


@pytest.mark.parametrize("what,test", [
    ("directional light", lambda s: s.table.layout == "compare"
     and _compares(s, "lights[0].position[3]", (0.0, 1.0))),
    ("point light", lambda s: s.scene.lights[0].position[3] == 1.0 and s.demo == "position"),
    ("spot light with a probe", lambda s: s.scene.lights[0].is_spot and s.table.probe),
    ("ambient alone", lambda s: s.scene.shading.terms == ("global_ambient", "ambient")),
    ("diffuse alone, directional", lambda s: s.scene.shading.terms == ("diffuse",)
     and s.scene.lights[0].is_directional),
    ("specular alone", lambda s: s.scene.shading.terms == ("specular",)),
    ("components and their sum", lambda s: s.table.layout == "components"
     and s.compare.values == COMPONENTS.values),
    ("shininess 8, 64, 128", lambda s: _compares(s, "material.shininess", (8.0, 64.0, 128.0))
     and s.scene.shading.specular == "phong"),
    ("Phong against Blinn", lambda s: _compares(s, "shading.specular")),
    ("attenuation", lambda s: _compares(s, "lights[0].attenuation")),
    ("the attenuation curve", lambda s: s.table.probe and any(s.scene.lights[0].attenuation[1:])),
    ("the spot exponent", lambda s: _compares(s, "lights[0].spot_exponent")),
    ("the colour sum, clamped", lambda s: s.table.probe and len(s.scene.lights) == 2),
    ("the material table", lambda s: _compares(s, "material.preset")
     and len(s.compare.values) >= 19),
    ("toon shading", lambda s: s.scene.shading.mode == "toon"),
    ("face normals", lambda s: s.scene.shading.mode == "flat"
     and s.scene.model.show_normals == "face"),
    ("vertex normals", lambda s: s.scene.shading.mode == "gouraud"
     and s.scene.model.show_normals == "vertex" and s.scene.model.normals == "average"),
    ("the normal matrix, wrong and right", lambda s: _compares(
        s, "model.normal_matrix", ("inverse_transpose", "model"))
     and len(set(s.scene.model.scale)) > 1),
    ("Light Positioning as it starts", lambda s: s.demo == "position"
     and s.table.layout == "tutor" and s.scene == load_scene(DEMOS["position"])),
    ("Light & Material as it starts", lambda s: s.demo == "material"
     and s.table.layout == "tutor" and s.scene == load_scene(DEMOS["material"])),
    ("front and back materials", lambda s: s.scene.light_model.two_side),
    ("Gouraud missing a spot", lambda s: _compares(s, "shading.mode", ("gouraud", "phong"))
     and s.scene.lights[0].is_spot),
])
def test_the_lesson_shows_each_live_slide(lesson, what, test):
    assert _has(lesson, test), f"no step shows {what}"


def test_labels_follow_the_language(lesson):
    (table,) = [s for s in lesson.steps if _compares(s, "material.preset")]
    assert table.compare_in("cs").label(0) == "mosaz"
    assert table.compare_in("en").label(0) == "brass"
    assert table.compare_in("de").label(0) == "brass"  # a language the lesson lacks: English


def test_the_material_grid_fits_its_area():
    rects = grid_layout(19, 1280, 620, panel=False)
    cells = [rects[f"view{k}"] for k in range(19)]
    assert "panel" not in rects and "commands" not in rects
    for a in cells:
        assert a.x >= 0 and a.y >= 0 and a.x + a.w <= 1280 and a.y + a.h <= 620
        assert min(a.w, a.h) > 120  # each sphere big enough to see across a lecture hall
    for i, a in enumerate(cells):
        for b in cells[i + 1:]:
            assert a.x + a.w <= b.x or b.x + b.w <= a.x or a.y + a.h <= b.y or b.y + b.h <= a.y


# --- broken steps --------------------------------------------------------------------------------


@pytest.fixture
def copy_of(tmp_path):
    """A lecturer's copy of the lesson with only the first steps (``copy_of(2)``)."""

    def make(count: int = 2) -> Path:
        folder = tmp_path / "my-lesson"
        folder.mkdir()
        for step in sorted(LESSON.glob("*.toml"))[:count]:
            shutil.copy(step, folder / step.name)
        (folder / "notes.md").write_text("not a step: ignored\n")
        return folder

    return make


def _break(folder: Path, old: str, new: str) -> Path:
    step = sorted(folder.glob("*.toml"))[1]
    text = step.read_text("utf-8")
    assert old in text
    step.write_text(text.replace(old, new, 1), "utf-8")
    return step


@pytest.mark.parametrize("old,new,fragments", [
    ("slide = ", "slyde = ", ["unknown key 'slyde' in [step]", "did you mean 'slide'"]),
    ("slide = 3", 'layout = "grid"\nslide = 3', ["step.layout = \"grid\"", "\"compare\""]),
    ("slide = 3", 'layout = "compare"\nslide = 3', ["step.compare", "PATH=V1,V2"]),
    ("slide = 3", 'compare = "material.shininess=8"\nslide = 3',
     ["step.compare", "only with layout = \"compare\""]),
    ("slide = 3", 'layout = "compare"\ncompare = "material.shininess=8,900"\nslide = 3',
     ["step.compare: material.shininess = 900: out of range (allowed: 0..128)"]),
    ("slide = 3", 'layout = "compare"\ncompare = "material.shininess=8,9"\n'
     'labels = { cs = ["a"], en = ["a", "b"] }\nslide = 3',
     ["step.labels.cs", "1 label (allowed: one per panel: 2)"]),
    ("slide = 3", "probe = [0.5, 1.5]\nslide = 3", ["step.probe", "out of range"]),
    ('title = { cs = "Normála trojúhelníku", ', 'title = { ', ["step.title", "has no cs text"]),
    ('shape = "icosphere"', 'shape = "icosahedron"', ["model.shape", "icosphere"]),
    ("[model]", "[modle]", ["unknown key 'modle'", "did you mean 'model'", "world_view, step"]),
    ("tessellation = [1]", "tessellation = [1, 2]", ["model.tessellation", "subdivisions"]),
])
def test_a_broken_step_is_refused_naming_file_and_key(copy_of, old, new, fragments):
    step = _break(copy_of(), old, new)
    with pytest.raises(LessonError) as e:
        load_lesson(step.parent)
    message = str(e.value)
    assert "\n" not in message and step.name in message, message
    for fragment in fragments:
        assert fragment in message, message


def test_a_step_without_its_step_table_or_not_toml(copy_of):
    folder = copy_of()
    step = sorted(folder.glob("*.toml"))[0]
    text = step.read_text("utf-8")
    step.write_text(text[text.index("[camera]"):], "utf-8")
    with pytest.raises(LessonError, match=r"01-osvetleni.toml: no \[step\] table"):
        load_lesson(folder)
    step.write_text("[step\n", "utf-8")
    with pytest.raises(LessonError, match="TOML syntax error"):
        load_lesson(folder)


def test_a_missing_or_empty_lesson(tmp_path):
    with pytest.raises(LessonError, match="no such folder, and not a lesson of the app's"):
        load_lesson(tmp_path / "nothing-here")
    with pytest.raises(LessonError, match="no step files"):
        load_lesson(tmp_path)


def test_the_command_line_refuses_a_broken_lesson(copy_of):
    step = _break(copy_of(), "slide = ", "slyde = ")
    assert_one_line_error(run("--lesson", str(step.parent), "--screenshot", "x.png"),
                          step.name, "slyde")
    assert_one_line_error(run("--lesson", "pv112-99"), "pv112-99", "pv112-05")
    assert_one_line_error(run("--lesson", "pv112-05", "--step", "99"), "--step 99", "1..")
    assert_one_line_error(run("--step", "2"), "--step goes with --lesson")
    assert_one_line_error(run("--lesson", "pv112-05", "--scene", "x.toml"), "--scene")


# --- in the window -------------------------------------------------------------------------------


def _views(app) -> np.ndarray:
    """The window above the lesson's bar, without the panel (what the step shows)."""
    image = app.read_window()[..., :3].astype(int)
    bar = app.state.frame.rects["lesson.bar"]
    panel = app.state.frame.rects.get("panel")
    right = int(panel.x) if panel is not None and app.state.show_panel else image.shape[1]
    return image[:int(bar.y), :right]


def _press(app, key) -> None:
    app.on_key_event(key, app.keys.ACTION_PRESS, app.wnd.modifiers)
    app.on_key_event(key, app.keys.ACTION_RELEASE, app.wnd.modifiers)
    for _ in range(4):
        app.render_frame()


@pytest.mark.gl
def test_page_down_walks_every_step_and_each_differs_from_the_last(app_factory):
    app = app_factory("--lesson", "pv112-05")
    st, count = app.state, len(app.state.lesson.steps)
    assert st.step == 0 and st.frame.rects["lesson.caption"].h > 0
    before = _views(app)
    for k in range(1, count):
        _press(app, app.keys.PAGE_DOWN if k % 2 else app.keys.SPACE)
        step = st.lesson.steps[k]
        assert st.step == k and st.demo == step.demo
        assert st.lab.code == step.table.code
        if step.exercise is not None:  # a lab step: the exercise's battery, its template
            assert st.layout == "lab" and st.lab.exercise.name == step.exercise
            assert st.scene == st.lab.exercise.scenes[0].scene
        else:
            assert st.scene == step.scene and st.layout == ("tutor" if step.compare is None
                                                            else "compare")
        if step.table.probe is not None:
            assert st.probe.anchor is not None, f"{step.name}: the probe missed the model"
        now = _views(app)
        assert now.std() > 10, f"{step.name}: a blank window"
        if now.shape == before.shape:
            changed = (np.abs(now - before).max(axis=2) > 24).mean()
        else:
            changed = 1.0  # the panel came or went: the views moved
        assert changed > 0.02, f"{step.name} looks like the step before it ({changed:.4f})"
        before = now
    _press(app, app.keys.PAGE_DOWN)
    assert st.step == count - 1 and "last step" in st.message
    _press(app, app.keys.PAGE_UP)
    _press(app, app.keys.BACKSPACE)
    assert st.step == count - 3
    _press(app, app.keys.HOME)
    assert st.step == 0
    _press(app, app.keys.END)
    assert st.step == count - 1


@pytest.mark.gl
def test_r_restores_the_step_after_a_slider_and_a_click(app_factory):
    app = app_factory("--lesson", "pv112-05")
    st = app.state
    k = next(i for i, s in enumerate(st.lesson.steps) if _compares(s, "material.preset"))
    _press(app, app.keys.END)
    assert st.step == k and st.layout == "compare" and st.comparison.compare.is_preset
    # a click on the fourth sphere (chrome) takes its material, in the tutor's views
    r = st.frame.rects["view.view3"]
    x, y = r.x + r.w / 2, r.y + r.h / 2
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()
    app.on_mouse_press_event(x, y, 1)
    app.render_frame()
    app.on_mouse_release_event(x, y, 1)
    for _ in range(4):
        app.render_frame()
    assert st.layout == "tutor" and st.scene.material.matching_preset() == "chrome"
    st.scene.lights[0] = st.scene.lights[0].__class__(position=(1.0, 1.0, 1.0, 0.0))
    st.changed()
    _press(app, app.keys.R)
    assert st.step == k and st.layout == "compare" and st.scene == st.lesson.steps[k].scene


@pytest.mark.gl
def test_the_caption_follows_the_language(app_factory):
    app = app_factory("--lesson", "pv112-05", "--step", "7")
    bar = app.state.frame.rects["lesson.bar"]
    english = app.read_window()[int(bar.y):, :, :3].astype(int)
    app.state.lang = "cs"
    lecture.show_step(app.state, app.state.step)
    for _ in range(3):
        app.render_frame()
    czech = app.read_window()[int(bar.y):, :, :3].astype(int)
    assert (np.abs(czech - english).max(axis=2) > 40).mean() > 0.02


# --- the command line ----------------------------------------------------------------------------


@pytest.mark.gl
def test_a_step_as_a_headless_window_screenshot(tmp_path):
    out = tmp_path / "step.png"
    p = run("--lesson", "pv112-05", "--step", "12", "--screenshot", str(out), "--view",
            "window", "--size", "960x600")
    assert p.returncode == 0, p.stderr
    px = np.asarray(Image.open(out))
    assert px.shape == (600, 960, 3) and px.std() > 10


@pytest.mark.gl
def test_the_export_writes_every_step_and_never_overwrites(copy_of, tmp_path):
    folder = copy_of(3)
    out = tmp_path / "handout"
    p = run("--lesson", str(folder), "--export", str(out), "--size", "640x400")
    assert p.returncode == 0, p.stderr
    names = sorted(f.name for f in out.iterdir())
    assert names == [f"{s.stem}.png" for s in sorted(folder.glob("*.toml"))]
    images = {n: (out / n).read_bytes() for n in names}
    for n in names:
        assert Image.open(out / n).size == (640, 400)
    assert len(set(images.values())) == 3
    # again: every image exists, nothing is written
    assert_one_line_error(run("--lesson", str(folder), "--export", str(out)), names[0],
                          "exists (and 2 more)", "never overwrites")
    assert {n: (out / n).read_bytes() for n in names} == images
    # one image of a fresh folder exists already: refused before anything is written
    fresh = tmp_path / "fresh"
    fresh.mkdir()
    (fresh / names[1]).write_bytes(b"the lecturer's own")
    assert_one_line_error(run("--lesson", str(folder), "--export", str(fresh)), names[1])
    assert sorted(f.name for f in fresh.iterdir()) == [names[1]]
    assert (fresh / names[1]).read_bytes() == b"the lecturer's own"
    assert_one_line_error(run("--lesson", str(folder), "--export", str(tmp_path / "a" / "b")),
                          "no such folder")
