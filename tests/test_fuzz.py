"""Fuzzing (issue 18, item 6): generated scene files, lesson folders, field paths, compare
texts, glTF files and command lines hold the contract.

The contract: exit status 0, or one printable line on stderr and exit status 2; no traceback
(any exception fails the example), no hang (faulthandler, a generous bound), no warning shown
(what Python would print), nothing on stderr on success, and no file changed that was not asked
for (a refusal changes nothing; a success writes only the screenshot or export named).

Budget: each test's ``max_examples`` times FUZZ_SCALE (environment; 1 in the suite, about a
minute on the 2-core machine). ``python tests/fuzz.py --scale 20`` runs the longer campaign with
a random seed. The cases generated are counted (:data:`CASES`, printed at the end of the run).
"""

from __future__ import annotations

import contextlib
import faulthandler
import io
import json
import os
import stat
import warnings
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from fuzzgen import (
    command_lines,
    compare_texts,
    field_paths,
    gltf_docs,
    lesson_folders,
    nasty_text,
    scene_files,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pv112demo import fields, meshes
from pv112demo.cli import main
from pv112demo.compare import parse_compare
from pv112demo.scene import Scene, SceneError, load_scene
from pv112demo.ui.state import AppState

ROOT = Path(__file__).resolve().parents[1]
SCALE = max(1, int(os.environ.get("FUZZ_SCALE", "1")))
#: Cases generated, by fuzzer (the run's summary prints them).
CASES: Counter = Counter()
#: How they ended: "scene files: refused" / "scene files: accepted"...
OUTCOMES: Counter = Counter()
#: Warnings Python does not show by default (so a user never sees them).
HIDDEN = (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning)


def budget(examples: int):
    return settings(max_examples=examples * SCALE, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.function_scoped_fixture,
                                           HealthCheck.filter_too_much])


@pytest.fixture(autouse=True)
def _no_hang():
    faulthandler.dump_traceback_later(600, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


@pytest.fixture(autouse=True)
def _as_numpy_is_for_a_user():
    """numpy's floating-point checks as a user's numpy has them, but raising: an overflow, a
    division by zero or an invalid operation would be a warning on their stderr (an underflow
    is silent there, and a denormal up vector is a valid scene)."""
    with np.errstate(divide="raise", over="raise", invalid="raise", under="ignore"):
        yield


@pytest.fixture(autouse=True)
def _no_display(monkeypatch):
    # A command line that would open a window ends in "no display" (exit 2), never a window
    # the fuzzer would wait on.
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)


def one_line(text: str) -> str:
    lines = text.strip().splitlines()
    assert len(lines) == 1, text
    assert "Traceback" not in text
    assert all(ch.isprintable() for ch in lines[0]), repr(lines[0])
    return lines[0]


def snapshot(folder: Path) -> dict[str, tuple]:
    """Every entry below ``folder``: its type, size and contents (regular files; none opened
    that could block)."""
    out = {}
    for p in sorted(folder.rglob("*")):
        st_ = p.lstat()
        key = str(p.relative_to(folder))
        if stat.S_ISREG(st_.st_mode):
            out[key] = ("file", p.read_bytes())
        else:
            out[key] = (stat.S_IFMT(st_.st_mode), st_.st_size if not p.is_dir() else 0)
    return out


def asked_for(argv: list[str]) -> set[str]:
    """The paths a command line asks to write (screenshot, export folder)."""
    out = set()
    for flag in ("--screenshot", "--export"):
        if flag in argv and argv.index(flag) + 1 < len(argv):
            out.add(str(Path(argv[argv.index(flag) + 1]).resolve()))
    return out


def run_cli(argv: list[str], folder: Path, what: str) -> int:
    """cli.main in-process under the contract; the exit status."""
    before = snapshot(folder)
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
    shown = [w for w in said if not issubclass(w.category, HIDDEN)]
    assert not shown, [f"{w.category.__name__}: {w.message}" for w in shown]
    after = snapshot(folder)
    CASES[what] += 1
    assert code in (0, 2), (code, argv)
    if code == 2:
        one_line(err.getvalue())
        assert after == before, (argv, set(after) ^ set(before))
        OUTCOMES[f"{what}: refused (one line, exit 2)"] += 1
    else:
        assert err.getvalue() == "", err.getvalue()
        asked = asked_for(argv)
        changed = {k for k in set(before) | set(after) if before.get(k) != after.get(k)}
        for k in changed:
            path = str((folder / k).resolve())
            assert any(path == a or path.startswith(a + os.sep) for a in asked), (k, argv)
        OUTCOMES[f"{what}: accepted (exit 0)"] += 1
    return code


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    """Files the fuzzed command lines name: scenes, meshes, a lesson, a FIFO, a kept image."""
    f = tmp_path_factory.mktemp("fuzz")
    (f / "t.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (f / "bad.obj").write_text("v 0 0 0\nf 1 2 9\n")
    (f / "loop.gltf").write_text(json.dumps({"nodes": [{"children": [1]}, {"children": [0]}],
                                             "scenes": [{"nodes": [0]}]}))
    os.mkfifo(f / "fifo.toml")
    os.mkfifo(f / "fifo.obj")
    (f / "dir.toml").mkdir()
    (f / "kept.png").write_bytes(b"a user's picture")
    (f / "s0.toml").write_text((ROOT / "tests/data/spot_plane.toml").read_text())
    (f / "s1.toml").write_text('[model]\npath = "t.obj"\n')
    (f / "s2.toml").write_text("[model]\npicked_vertex = 999999\n")
    (f / "s3.toml").write_text('[model]\nshape = "prism"\nnormals = "angle"\npicked_vertex = 0\n'
                               'show_normals = "both"\n[shading]\nmode = "toon"\n')
    lesson = f / "lesson"
    lesson.mkdir()
    for step in sorted((ROOT / "assets/lessons/pv112-05").glob("*.toml"))[:2]:
        (lesson / step.name).write_bytes(step.read_bytes())
    return f


MESH_NAMES = ("t.obj", "bad.obj", "loop.gltf", "fifo.obj", "none.obj", "t.xyz")


def _fresh(folder: Path, name: str) -> Path:
    path = folder / name
    if path.is_dir():
        for p in sorted(path.rglob("*"), reverse=True):
            p.unlink() if not p.is_dir() else p.rmdir()
    else:
        path.mkdir()
    return path


# --- scene files -------------------------------------------------------------------------------


@budget(300)
@given(data=scene_files(MESH_NAMES), render=st.sampled_from(["shader"] * 7 + ["screen"]))
def test_scene_files_hold_the_contract(folder, data, render):
    scene = folder / "fuzzed.toml"
    scene.write_bytes(data)
    argv = ["--scene", str(scene), "--print-shader"]
    if render == "screen":  # now and then drawn too, small
        argv = ["--scene", str(scene), "--screenshot", str(folder / "fuzz-out.png"),
                "--size", "48x32", "--overwrite"]
    run_cli(argv, folder, "scene files")
    scene.unlink()
    (folder / "fuzz-out.png").unlink(missing_ok=True)


# --- lesson folders ----------------------------------------------------------------------------


@budget(100)
@given(files=lesson_folders(("../t.obj", "t.obj", "../loop.gltf")))
def test_lesson_folders_hold_the_contract(folder, files):
    lesson = _fresh(folder, "fuzzed-lesson")
    for name, data in files.items():
        (lesson / name).write_bytes(data)
    run_cli(["--lesson", str(lesson), "--print-shader"], folder, "lesson folders")


# --- field paths and comparisons -----------------------------------------------------------


@budget(300)
@given(path=field_paths(), text=st.sampled_from(["1", "0.5", "[1, 0, 0]", "true", "x"]))
def test_field_paths_name_a_value_or_say_why(path, text):
    CASES["field paths"] += 1
    scene = Scene()
    for call in (lambda: fields.parse(path), lambda: fields.info(path),
                 lambda: fields.get(scene, path), lambda: fields.parse_value(path, text),
                 lambda: fields.assign(scene.copy(), path, 1.0)):
        try:
            call()
        except (fields.FieldPathError, SceneError) as e:
            one_line(str(e))


@budget(250)
@given(text=compare_texts(), demo=st.sampled_from(["material", "position"]))
def test_compare_texts_in_the_window_are_a_message(text, demo):
    # The window's typed comparison and its menus: shown, or a message; never an exception.
    CASES["compare texts (window)"] += 1
    scene = load_scene(ROOT / f"assets/scenes/light_{demo}.toml")
    state = AppState.create(scene, demo)
    shown = state.comparison.start(state, text)
    if shown:
        assert state.layout == "compare" and state.comparison.variants(state)
        OUTCOMES["compare texts (window): shown"] += 1
    else:
        assert state.layout == "tutor"
        one_line(state.message)
        OUTCOMES["compare texts (window): refused (a message)"] += 1


@budget(60)
@given(text=compare_texts())
def test_compare_texts_on_the_command_line_hold_the_contract(folder, text):
    run_cli(["--compare", text, "--print-shader"], folder, "compare texts (command line)")
    try:
        compare = parse_compare(text)
    except SceneError as e:
        one_line(str(e))
        return
    # a value the scene cannot take is refused before anything is drawn, as in a scene file
    try:
        compare.variants(Scene())
    except SceneError as e:
        one_line(str(e))


# --- glTF files --------------------------------------------------------------------------------


@budget(300)
@given(doc=gltf_docs(), binary=st.booleans())
def test_gltf_files_load_or_are_refused_in_one_line(folder, doc, binary):
    CASES["glTF files"] += 1
    (folder / "tri.bin").write_bytes(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                                              np.float32).tobytes())
    text = json.dumps(doc).encode()
    if binary:
        import struct

        text += b" " * (-len(text) % 4)
        data = (b"glTF" + struct.pack("<II", 2, 20 + len(text))
                + struct.pack("<II", len(text), 0x4E4F534A) + text)
        path = folder / "fuzzed.glb"
    else:
        data, path = text, folder / "fuzzed.gltf"
    path.write_bytes(data)
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        try:
            mesh = meshes.load_mesh_file(path)
            assert mesh.triangle_count > 0
            OUTCOMES["glTF files: loaded"] += 1
        except meshes.MeshError as e:
            one_line(str(e))
            OUTCOMES["glTF files: refused (one line)"] += 1
    assert not [w for w in said if not issubclass(w.category, HIDDEN)]
    path.unlink()


# --- command lines -----------------------------------------------------------------------------


@budget(250)
@given(data=st.data())
def test_command_lines_hold_the_contract(folder, data):
    argv = data.draw(command_lines(folder))
    _fresh(folder, "export").rmdir()  # an export's folder is made by the export
    for name in ("out.png", "out2.png"):
        (folder / name).unlink(missing_ok=True)
    (folder / "kept.png").write_bytes(b"a user's picture")  # --overwrite may replace it
    run_cli(argv, folder, "command lines")


@budget(40)
@given(text=nasty_text, flag=st.sampled_from(["--scene", "--lesson", "--compare", "--size",
                                              "--probe", "--terms", "--demo", "--view"]))
def test_any_text_as_a_flags_value_is_one_line(folder, text, flag):
    run_cli([flag, text, "--print-shader"], folder, "flag values")


# --- the window's actions ----------------------------------------------------------------------

#: What the window hands its actions: mouse motion per frame (a relative drag may be fast),
#: view sizes, wheel notches; numbers typed into the command window (Enter: float(), and
#: ImGui lets only digits, a sign, a point and e through: "1e999" is infinity, never NaN).
motion = st.one_of(st.floats(-50, 50), st.floats(-1e4, 1e4), st.sampled_from([0.0, -0.0, 1e-300]))
height = st.one_of(st.floats(1, 8192), st.sampled_from([1.0, 8192.0]))
typed = st.one_of(st.floats(allow_nan=False), st.sampled_from([float("inf"), float("-inf"),
                                                               0.0, -0.0, 5e-324]))
aspect = st.floats(1 / 8192, 8192)
#: The window's actions (the state object's and its parts', the gestures', the lecture's) and
#: what the window hands them.
ACTIONS = {
    "undo": st.tuples(), "redo": st.tuples(), "reset": st.tuples(), "swap": st.tuples(),
    "changed": st.tuples(), "toggle_key_help": st.tuples(), "add_light": st.tuples(),
    "cycle_weighting": st.tuples(), "cycle_show_normals": st.tuples(),
    "toggle_flat_smooth": st.tuples(), "toggle_probe_mode": st.tuples(),
    "leave_probe_mode": st.tuples(), "toggle_panel": st.tuples(),
    "toggle_world_model": st.tuples(),
    "history.set_gesture": st.tuples(st.booleans()),
    "set_lang": st.tuples(st.sampled_from(["cs", "en"])),
    "set_ui_scale": st.tuples(st.floats(0.5, 4) | st.just(float("nan"))),
    "zoom_ui": st.tuples(st.integers(-3, 3)),
    "lecture.step_by": st.tuples(st.integers(-30, 30)),
    "lecture.show_step": st.tuples(st.integers(-30, 30)),
    "set_page": st.tuples(st.sampled_from(["material", "spot", "lmodel"])),
    "remove_light": st.tuples(st.integers(-2, 9)),
    "comparison.start": st.tuples(compare_texts()),
    "comparison.set": st.tuples(st.none()),
    "comparison.take": st.tuples(st.integers(-1, 30)),
    "pick_vertex": st.tuples(st.none() | st.integers(0, 20)),  # what pick_at finds
    "probe_at": st.tuples(st.tuples(st.integers(-5, 2000), st.integers(-5, 2000))),
    "toggle_term": st.tuples(st.sampled_from(["emission", "global_ambient", "ambient",
                                              "diffuse", "specular"])),
    "set_material": st.tuples(st.sampled_from(["brass", "ruby", "pewter", "gold"])),
    "gestures.pick_at": st.tuples(st.floats(-100, 9000), st.floats(-100, 9000),
                                  st.tuples(st.integers(1, 400), st.integers(1, 300))),
    "gestures.translate_model": st.tuples(motion, motion, height),
    "gestures.scale_model": st.tuples(motion, motion, st.booleans()),
    "gestures.rotate_model": st.tuples(motion, motion),
    "gestures.drag_screen_view": st.tuples(motion, motion, height, st.booleans(),
                                           st.booleans()),
    "gestures.orbit": st.tuples(motion, motion),
    "gestures.frame_world": st.tuples(aspect, aspect),
    "gestures.zoom": st.tuples(st.floats(-50, 50)),
    "apply": st.tuples(st.integers(0, 200), typed),
}


def _act(state, name: str, arguments: tuple) -> None:
    from pv112demo.commands import Cell
    from pv112demo.ui import gestures, lecture

    if name == "apply":
        cells = [t for line in state.command_window_text().lines for t in line.tokens
                 if isinstance(t, Cell)]
        k, value = arguments
        if cells:  # none when there is no light to show
            state.apply(cells[k % len(cells)], value)
    elif name.startswith(("gestures.", "lecture.")):
        module = gestures if name.startswith("gestures.") else lecture
        getattr(module, name.partition(".")[2])(state, *arguments)
    elif name.startswith("comparison."):
        getattr(state.comparison, name.partition(".")[2])(state, *arguments)
    elif name.startswith("history."):
        getattr(state.history, name.partition(".")[2])(*arguments)
    else:
        getattr(state, name)(*arguments)


@budget(150)
@given(start=st.sampled_from([["--demo", "material"], ["--demo", "position"],
                              ["--lesson", "pv112-05"]]),
       actions=st.lists(st.sampled_from(sorted(ACTIONS)).flatmap(
           lambda name: st.tuples(st.just(name), ACTIONS[name])), min_size=1, max_size=25))
def test_the_windows_actions_keep_a_valid_scene(start, actions):
    # Every key, menu, drag and panel action of the window (no GL: the state object), with
    # the arguments the window can hand them (a fast drag, a typed 1e999): none raises, and
    # the scene stays one a file could hold.
    from pv112demo.cli import lesson_from_args, parse, scene_from_args, state_from_args
    from pv112demo.scene import validate_scene

    CASES["window action sequences"] += 1
    args = parse(start)
    lesson = lesson_from_args(args)
    state = state_from_args(args, scene_from_args(args, lesson), lesson)
    for name, arguments in actions:
        _act(state, name, arguments)
        validate_scene(state.scene, f"after {name}{arguments}")
        state.comparison.variants(state)
        if state.message:
            one_line(state.message)
