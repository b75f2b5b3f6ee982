"""Hostile input (issue 9): files that never end or never open, absurd TOML, undrawable values,
damaged meshes, wrong shade() arguments, a machine without EGL.

Each case ends in one printable line naming the file or key (exit status 2 on the command line),
with no traceback; a hang fails the whole run (faulthandler, a generous bound) and says where it
hung. No test here times anything: how fast a refusal is belongs to the benchmark (a wall-clock
bound failed this suite on a loaded machine: 4.4 s against 2.0 s).
"""

from __future__ import annotations

import dataclasses
import faulthandler
import os
import struct
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from pv112demo import meshes as mh
from pv112demo.cli import main
from pv112demo.scene import (
    DEPTH_RATIO_LIMIT,
    SCENE_FILE_LIMIT,
    Scene,
    SceneError,
    load_scene,
    loads_scene,
)
from pv112demo.shading import shade

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _no_hang():
    """A case that hangs (a FIFO opened for reading blocks forever) kills the run, loudly."""
    faulthandler.dump_traceback_later(120, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


def one_line(text: str) -> str:
    lines = text.strip().splitlines()  # splits on every Unicode line boundary, \x0b, \x1c...
    assert len(lines) == 1, text
    assert "Traceback" not in text
    assert all(ch.isprintable() for ch in lines[0]), repr(lines[0])
    return lines[0]


def cli_error(capsys, *argv: str) -> str:
    """The command line's one-line error (exit status 2)."""
    code = main(list(argv))
    err = capsys.readouterr().err
    assert code == 2, err
    return one_line(err)


def scene_error(capsys, path: str | os.PathLike) -> str:
    return cli_error(capsys, "--scene", os.fspath(path), "--print-shader")


def mesh_error(path: str | os.PathLike, normals: str = "auto") -> str:
    with pytest.raises(mh.MeshError) as info:
        mh.load_mesh_file(path, normals)
    return one_line(str(info.value))


# --- 1. files that never end or never open -------------------------------------------------


def _fifo(tmp: Path, name: str) -> Path:
    p = tmp / name
    os.mkfifo(p)
    return p


def _link(tmp: Path, name: str, target: str) -> Path:
    p = tmp / name
    p.symlink_to(target)
    return p


def _loop(tmp: Path, name: str) -> Path:
    a, b = tmp / name, tmp / ("other" + Path(name).suffix)
    a.symlink_to(b)
    b.symlink_to(a)
    return a


def _sparse(tmp: Path, name: str) -> Path:
    p = tmp / name
    with open(p, "wb") as fh:
        fh.truncate(16 << 30)  # 16 GiB of nothing
    return p


def _folder(tmp: Path, name: str) -> Path:
    p = tmp / name
    p.mkdir()
    return p


#: name -> (make the path in a folder with a file name ending in the suffix, message part).
NEVER_OPEN = {
    "fifo": (lambda t, s: _fifo(t, "pipe" + s), "is a FIFO (named pipe), not a"),
    "dev_zero": (lambda t, s: _link(t, "zero" + s, "/dev/zero"), "is a character device"),
    "dev_urandom": (lambda t, s: _link(t, "random" + s, "/dev/urandom"),
                    "is a character device"),
    "directory": (lambda t, s: _folder(t, "folder" + s), "is a directory, not a"),
    "symlink_loop": (lambda t, s: _loop(t, "loop" + s), "a loop of symbolic links"),
    "sparse_16_GiB": (lambda t, s: _sparse(t, "huge" + s), "is 16 GiB; a"),
    "nul_byte": (lambda t, s: t / ("a\0b" + s), "the file name holds a NUL byte"),
    "unknown_user": (lambda t, s: Path("~no_such_user_pv112/x" + s),
                     "no user 'no_such_user_pv112' on this machine"),
    "not_utf8_missing": (lambda t, s: Path(os.fsdecode(os.fsencode(t) + b"/\xff\xfe" +
                                                       s.encode())), r"\xff\xfe"),
    "name_too_long": (lambda t, s: t / ("x" * 5000 + s), "the name is too long"),
}


#: Cases only a POSIX system can make (FIFOs, devices, links, bytes for names, ~user).
POSIX_CASES = {"fifo", "dev_zero", "dev_urandom", "symlink_loop", "sparse_16_GiB",
               "unknown_user", "not_utf8_missing"}
POSIX = pytest.mark.needs("posix", "FIFOs, /dev/zero, symbolic links, names that are bytes")
CASES = [pytest.param(c, marks=POSIX) if c in POSIX_CASES else c for c in NEVER_OPEN]


@pytest.mark.parametrize("case", CASES)
def test_scene_file_that_never_opens(capsys, tmp_path, case):
    make, part = NEVER_OPEN[case]
    line = scene_error(capsys, make(tmp_path, ".toml"))
    assert part in line and len(line) < 400


@pytest.mark.parametrize("case", CASES)
def test_mesh_file_that_never_opens(tmp_path, case):
    make, part = NEVER_OPEN[case]
    path = make(tmp_path, ".obj")
    line = mesh_error(path)
    assert part in line and len(line) < 400
    with pytest.raises(mh.MeshError) as info:  # the cached path checks the same
        mh.mesh_for_model(dataclasses.replace(Scene().model, path=os.fspath(path)))
    one_line(str(info.value))


@pytest.mark.parametrize(("name", "part"), [
    ("x" * 5000 + ".png", "the name is too long for the file system"),
    ("~no_such_user_pv112/x.png", "no user 'no_such_user_pv112'"),
    ("a\0b.png", "the file name holds a NUL byte"),
])
def test_a_screenshot_name_that_cannot_be(capsys, tmp_path, name, part):
    line = cli_error(capsys, "--screenshot", str(tmp_path / name) if "~" not in name else name)
    assert line.startswith("app.py: --screenshot ") and part in line
    assert not list(tmp_path.iterdir())


@POSIX
def test_a_fifo_scene_on_the_real_command_line(tmp_path):
    # The whole program, not just main(): nothing blocks, nothing else is printed.
    fifo = _fifo(tmp_path, "s.toml")
    p = subprocess.run([sys.executable, str(ROOT / "app.py"), "--scene", str(fifo),
                        "--screenshot", str(tmp_path / "o.png")], capture_output=True, text=True,
                       cwd=ROOT, timeout=120)  # the hang guard: a FIFO opened would block
    assert p.returncode == 2
    assert "is a FIFO" in one_line(p.stderr)
    assert sorted(q.name for q in tmp_path.iterdir()) == ["s.toml"]


@POSIX
def test_a_mesh_file_a_scene_refers_to_that_never_opens(capsys, tmp_path):
    _fifo(tmp_path, "pipe.obj")
    scene = tmp_path / "s.toml"
    scene.write_text('[model]\npath = "pipe.obj"\n')
    line = scene_error(capsys, scene)
    assert "pipe.obj: is a FIFO" in line
    scene.write_text('[model]\npath = "nul\\u0000.obj"\n')
    line = scene_error(capsys, scene)
    assert 'model.path = "nul\\x00.obj": the file name holds a NUL byte' in line


@POSIX
def test_an_mtl_that_never_opens_is_not_read(tmp_path):
    # A mesh's material file is read as carefully as the mesh: a FIFO is skipped, not waited on.
    _fifo(tmp_path, "m.mtl")
    obj = tmp_path / "t.obj"
    obj.write_text("mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert mh.load_mesh_file(obj).triangle_count == 1  # a FIFO opened would block: _no_hang


@POSIX
def test_files_with_names_that_are_not_utf8_still_load(capsys, tmp_path):
    folder = Path(os.fsdecode(os.fsencode(tmp_path) + b"/caf\xe9"))
    folder.mkdir()
    (folder / "s.toml").write_text('[model]\npath = "t.obj"\n')
    (folder / "t.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert main(["--scene", str(folder / "s.toml"), "--print-shader"]) == 0
    assert "feature key" in capsys.readouterr().out
    scene = load_scene(folder / "s.toml")
    assert mh.mesh_for_model(scene.model).triangle_count == 1


def test_size_limit_is_what_readme_says():
    readme = (ROOT / "README.md").read_text()
    assert f"{SCENE_FILE_LIMIT >> 20} MiB" in readme
    assert f"{mh.MESH_FILE_LIMIT >> 20} MiB" in readme
    assert f"{mh.MESH_TRIANGLE_LIMIT:,}" in readme


# --- 2. TOML that is legal but absurd ------------------------------------------------------


def _toml(tmp: Path, text: str) -> Path:
    p = tmp / "absurd.toml"
    p.write_text(text)
    return p


def _repeat(head: str, unit: str, count: int, tail: str) -> Callable[[], str]:
    # Built when the test runs: the 50 MB string is not held for the whole session.
    return lambda: head + unit * count + tail


#: name -> (the TOML text, made on demand; what the message says).
ABSURD_TOML = {
    "nested_100000_deep": (lambda: "a = " + "[" * 100_000 + "]" * 100_000, "nested too deeply"),
    "integer_5000_digits": (_repeat("[camera]\nfovy = ", "9", 5000, "\n"),
                            "line 2: a number of more than 1000 digits"),
    "integer_400_digits": (_repeat("[camera]\nfovy = ", "9", 400, "\n"),
                           "camera.fovy = <an integer of about 400 digits>: too large"),
    "integer_300_digits_in_a_list": (_repeat("[model]\ntessellation = [", "7", 300, ", 3]"),
                                     "model.tessellation = [<an integer of about 300 digits>"),
    "array_of_a_million": (_repeat("[camera]\neye = [", "0,", 1_000_000, "]"),
                           "is 1.91 MiB; a scene file may be at most 1 MiB"),
    "array_of_300000": (_repeat("[camera]\neye = [", "0,", 300_000, "]"), "has 300000 elements"),
    "string_of_50_MB": (_repeat('[model]\npath = "', "x", 50_000_000, '"'),
                        "; a scene file may be at most 1 MiB"),
    "string_of_500_kB": (_repeat('[model]\nshape = "', "x", 500_000, '"'),
                         'model.shape = "xxxxxxxx'),
    "control_characters": (lambda: '[model]\nshape = "tor\\u0007us\\nx\\u2028"',
                           'model.shape = "tor\\x07us\\x0ax\\u2028": unknown'),
    "control_characters_in_a_key": (lambda: '"a\\rb\\u0085" = 1', "unknown key 'a\\x0db\\x85'"),
}


@pytest.mark.parametrize("case", list(ABSURD_TOML))
def test_absurd_toml(capsys, tmp_path, case):
    make, part = ABSURD_TOML[case]
    line = scene_error(capsys, _toml(tmp_path, make() + "\n"))
    assert part in line
    assert len(line) < 600, line  # a short prefix of a long value, never all of it


def test_absurd_toml_text_in_memory():
    with pytest.raises(SceneError, match="a scene is at most 1 MiB"):
        loads_scene('path = "' + "x" * 50_000_000 + '"')
    with pytest.raises(SceneError, match="nested too deeply"):
        loads_scene("a = " + "{b = " * 50_000 + "1" + "}" * 50_000)


# --- 3. values that load but cannot be drawn -----------------------------------------------


@pytest.mark.parametrize(("camera", "part"), [
    ("fovy = 5e-324", "camera.fovy = 5e-324: out of range (allowed: at least 0.001 and less "
                      "than 180)"),
    ("near = 1e-9\nfar = 8", "camera.near = 1e-09: out of range (allowed: 1e-06..1e+06)"),
    ("near = 1e-5\nfar = 8", "camera.far = 8.0: is 800000 times near (1e-05): the depth "
                             "buffer cannot resolve that (allowed: far at most 200000 x near)"),
    ("near = 0.001\nfar = 1e6", "times near"),
])
def test_undrawable_projection_is_refused_at_load(capsys, tmp_path, camera, part):
    line = scene_error(capsys, _toml(tmp_path, f"[camera]\n{camera}\n"))
    assert part in line


def _covered(image: np.ndarray, background) -> int:
    bg = np.round(np.asarray(background[:3]) * 255)
    return int((np.abs(image[..., :3].astype(float) - bg).sum(axis=-1) > 0).sum())


@pytest.mark.gl
def test_the_deepest_allowed_depth_range_still_draws_the_model(headless):
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    base = headless.render(scene, "screen", (320, 240)).astype(int)
    deep = scene.copy()
    deep.camera = dataclasses.replace(deep.camera, near=deep.camera.far / DEPTH_RATIO_LIMIT)
    img = headless.render(deep, "screen", (320, 240)).astype(int)
    assert _covered(base, scene.shading.background) > 5000
    assert _covered(img, scene.shading.background) == _covered(base, scene.shading.background)
    diff = np.abs(img - base)[..., :3].max(axis=-1)
    assert (diff > 2).sum() <= 0.002 * diff.size  # a few pixels where depth fights


@pytest.mark.gl
@pytest.mark.parametrize("distance", [600.0, 2000.0, 1.0e4])
def test_the_world_view_far_out_still_shows_the_model(headless, distance):
    # The old fixed far plane (500) left these views black, and the screenshot exited 0.
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    scene.world_view = dataclasses.replace(scene.world_view, distance=distance, fovy=1.0)
    img = headless.render(scene, "world", (320, 240))
    assert _covered(img, (0, 0, 0)) > 50


@pytest.mark.gl
def test_the_world_view_near_by_keeps_its_near_plane(headless):
    from pv112demo.gpu.views import WORLD_NEAR, world_clip

    scene = load_scene(ROOT / "assets/scenes/light_position.toml")
    near, far = world_clip(scene)
    assert near == WORLD_NEAR and far > scene.world_view.distance + 3
    assert _covered(headless.render(scene, "world", (200, 200)), (0, 0, 0)) > 2000


# --- 5. one error path ---------------------------------------------------------------------


@pytest.mark.needs("linux", "libglvnd's EGL vendor files")
def test_no_egl_is_one_line(tmp_path):
    # libglvnd with no EGL vendor is what a machine without Mesa's EGL looks like; without a
    # display the system's own standalone context (GLX) cannot be made either.
    # glcontext's GLX tries display :0 when DISPLAY does not answer, and another program's
    # Xvfb may be serving :0 on this machine: its libX11 is made unloadable instead.
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["GLCONTEXT_LINUX_LIBX11"] = str(tmp_path / "no-libX11.so")
    env["__EGL_VENDOR_LIBRARY_FILENAMES"] = str(tmp_path / "none.json")
    for view in ("screen", "window"):
        out = tmp_path / f"{view}.png"
        p = subprocess.run([sys.executable, str(ROOT / "app.py"), "--screenshot", str(out),
                            "--view", view], capture_output=True, text=True, cwd=ROOT, env=env,
                           timeout=120)
        assert p.returncode == 2, p.stderr
        assert "OpenGL 3.3" in one_line(p.stderr)
        assert not out.exists()


@pytest.mark.needs("linux", "an X display named by DISPLAY")
def test_a_display_that_is_not_there_is_one_line():
    # DISPLAY set, but no X server behind it (a stale ssh -X, a closed Xvfb): glfw's warnings
    # and its failure become one line.
    free = next(n for n in range(4000, 5000) if not Path(f"/tmp/.X11-unix/X{n}").exists())
    p = subprocess.run([sys.executable, str(ROOT / "app.py")], capture_output=True, text=True,
                       cwd=ROOT, env={**os.environ, "DISPLAY": f":{free}"}, timeout=120)
    assert p.returncode == 2, p.stderr
    assert "cannot open a glfw window" in one_line(p.stderr)


def test_no_egl_in_process(capsys, monkeypatch, tmp_path):
    from pv112demo.gpu import headless

    def no_context():
        raise headless.HeadlessError("cannot create a headless OpenGL 3.3 context via EGL: "
                                     "simulated")

    monkeypatch.setattr(headless, "create_context", no_context)
    line = cli_error(capsys, "--screenshot", str(tmp_path / "o.png"))
    assert line == "app.py: cannot create a headless OpenGL 3.3 context via EGL: simulated"
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("view", ["screen", "world", "window"])
def test_a_mesh_error_stops_every_view_before_any_context(capsys, tmp_path, view):
    (tmp_path / "bad.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
    scene = tmp_path / "s.toml"
    scene.write_text('[model]\npath = "bad.obj"\n')
    line = cli_error(capsys, "--scene", str(scene), "--screenshot", str(tmp_path / "o.png"),
                     "--view", view)
    assert "bad.obj: line 4: face index 0 (OBJ counts vertices from 1)" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.obj", "s.toml"]


@POSIX
def test_file_dialog_callbacks_answer_with_messages(tmp_path):
    from pv112demo.ui.files import FileActions
    from pv112demo.ui.state import AppState

    state = AppState.create(Scene(), "material")
    files = FileActions(state, lambda what: np.zeros((4, 4, 4), np.uint8), lambda p: None)
    _fifo(tmp_path, "pipe.toml")
    _fifo(tmp_path, "pipe.obj")
    (tmp_path / "mine.png").write_bytes(b"precious")
    answers = {
        "load a FIFO": files.load(tmp_path / "pipe.toml"),
        "open a FIFO mesh": files.open_mesh(tmp_path / "pipe.obj"),
        "open a loop": files.open_mesh(_loop(tmp_path, "loop.obj")),
        "open a long name": files.open_mesh(tmp_path / ("x" * 5000 + ".obj")),
        "save into a FIFO": files.save(tmp_path / "pipe.toml"),
        "save a long name": files.save(tmp_path / ("x" * 5000 + ".toml")),
        "screenshot into a folder": files.screenshot("screen", _folder(tmp_path, "d.png")),
    }
    for what, message in answers.items():
        assert message, what
        one_line(message)
    assert state.scene == Scene()
    assert (tmp_path / "mine.png").read_bytes() == b"precious"
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


@pytest.mark.gl
def test_a_mesh_gone_bad_in_the_window_is_said_and_not_replaced(tmp_path):
    from pv112demo.cli import headless_app

    # A model the window is handed without the file dialog's check (a command, a panel).
    mesh = tmp_path / "m.obj"
    mesh.write_text("v 0 0 0\nf 1 2 9\n")
    app = headless_app(["--demo", "material"], (640, 400))
    try:
        app.render_frame()
        app.state.scene.model = dataclasses.replace(app.state.scene.model, path=str(mesh),
                                                    normals="auto", tessellation=None)
        app.state.changed()
        app.render_frame()
        assert "m.obj" in app.state.message and "not drawn" in app.state.message
        one_line(app.state.message)
        assert app.state.scene.model.path == str(mesh)  # the torus did not sneak in
        screen = app.views.targets["screen"].read()
        assert _covered(screen, app.state.scene.shading.background) == 0
    finally:
        app.close()
        app.wnd.destroy()


# --- 6. mesh files -------------------------------------------------------------------------


def _stl(count: int, triangles: int) -> bytes:
    tri = struct.pack("<12fH", *([0.0] * 3 + [0, 0, 0, 1, 0, 0, 0, 1, 0]), 0)
    return b"\0" * 80 + struct.pack("<I", count) + tri * triangles


BAD_MESHES = {
    "zero_index.obj": (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
                       "line 4: face index 0 (OBJ counts vertices from 1)"),
    "zero_index_slashes.obj": (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 0/1\n",
                               "line 5: face index 0"),
    "index_past_the_end.obj": (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
                               "not a valid OBJ file (truncated or damaged?)"),
    "nan.obj": (b"v 0 0 0\nv nan 1 0\nv 0 1 0\nf 1 2 3\n", "non-finite vertex coordinates"),
    "infinite.ply": (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
                     b"float y\nproperty float z\nelement face 1\nproperty list uchar int "
                     b"vertex_indices\nend_header\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n",
                     "non-finite vertex coordinates"),
    "truncated.stl": (_stl(1000, 3), "truncated binary STL: its header says 1000 triangles"),
    "too_many.stl": (_stl(mh.MESH_TRIANGLE_LIMIT + 1, 1), "4000001 triangles; at most 4000000"),
    "empty.glb": (b"", "empty mesh"),
    "header_only.glb": (b"glTF" + struct.pack("<II", 2, 12), "not a valid GLB file"),
    "truncated.glb": (b"glTF" + struct.pack("<II", 2, 200) + struct.pack("<II", 100, 0x4E4F534A)
                      + b'{"asset"', "not a valid GLB file (damaged JSON"),
    "truncated.ply": (b"ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float "
                      b"x\nproperty float y\nproperty float z\nend_header\n" + b"\0" * 20,
                      "cannot read"),
}


@pytest.mark.parametrize("name", list(BAD_MESHES))
def test_damaged_mesh_files(tmp_path, name):
    data, part = BAD_MESHES[name]
    path = tmp_path / name
    path.write_bytes(data)
    line = mesh_error(path)
    assert line.startswith(str(path) + ": ") and part in line, line
    assert "No module named" not in line and "unpack" not in line and "index " not in line[
        len(str(path)):].replace("face index", "")


def test_a_module_trimesh_wants_is_not_passed_on_as_the_reason():
    reason = mh._reason(ModuleNotFoundError("No module named 'lxml'"), "GLB")
    assert reason.startswith("not a GLB file it can read")


def test_two_million_triangles_load(tmp_path):
    # A binary PLY of the 1000 x 1000 torus (2,000,000 triangles, 1,000,000 vertices); the
    # time it takes is for the benchmark to tell (a hang is _no_hang's).
    torus = mh.build_shape("torus", (1000, 1000))
    path = tmp_path / "torus.ply"
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(torus.vertices)}\nproperty float x\nproperty float y\n"
              f"property float z\nelement face {torus.triangle_count}\n"
              "property list uchar int vertex_indices\nend_header\n").encode()
    faces = np.zeros(torus.triangle_count, dtype=[("n", "u1"), ("i", "<i4", 3)])
    faces["n"], faces["i"] = 3, torus.faces
    path.write_bytes(header + torus.vertices.astype("<f4").tobytes() + faces.tobytes())
    mesh = mh.load_mesh_file(path)
    assert mesh.triangle_count == 2_000_000
    assert np.isfinite(mesh.normals).all()


def test_weld_by_hash_agrees_with_sorting_rows():
    rng = np.random.default_rng(9)
    rows = rng.integers(-(2**30), 2**30, size=(5000, 3))
    key = rows[rng.integers(0, len(rows), 40_000)]
    first, inverse = mh._unique_rows(key)
    _, want_first, want_inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    assert np.array_equal(np.sort(first), np.sort(want_first))
    assert np.array_equal(key[first][inverse], key)
    assert len(first) == len(want_first)
    # Same grouping as np.unique: two rows share a group exactly when np.unique says so.
    assert np.array_equal(want_inverse.reshape(-1)[first][inverse], want_inverse.reshape(-1))


# --- 7. shade() input checks ---------------------------------------------------------------


P1, N1 = np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]])


@pytest.mark.parametrize(("args", "part"), [
    ((np.zeros((2, 2)), np.zeros((2, 3))), "positions must be shape (N, 3) or (3,)"),
    ((np.zeros(6), np.zeros(6)), "positions must be shape (N, 3) or (3,)"),
    ((np.zeros((2, 3)), np.zeros((3, 3))), "normals must be shape (2, 3) like positions"),
    ((np.zeros((2, 3)), np.zeros(6)), "normals must be shape (2, 3)"),
    ((np.zeros((1, 3)), np.zeros((1, 3)).astype(complex)), "normals must be"),
    ((np.array([["a", "b", "c"]]), N1), "positions must be"),
    ((np.zeros((1, 3), dtype=bool), N1), "positions must be"),
    ((np.zeros((2, 3)), np.zeros((2, 3)), np.ones(3, bool)), "front_facing must be shape (2,)"),
    ((P1, N1, np.ones(1)), "front_facing must be shape (1,) of booleans"),
    ((P1, N1, None, np.zeros((1, 3))), "colors must be shape (1, 4)"),
    ((np.zeros((2, 3)), np.zeros((2, 3)), None, np.zeros((1, 4))), "colors must be shape (2, 4)"),
])
def test_shade_refuses_what_it_cannot_light(args, part):
    with pytest.raises(ValueError) as info:
        shade(Scene(), *args)
    assert part in str(info.value) and "shape" in str(info.value)
    one_line(str(info.value))


def test_shade_takes_one_point_and_integers():
    one = shade(Scene(), [0, 0, 0], [0, 0, 1])
    many = shade(Scene(), np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]))
    assert one.color.shape == (1, 4) and np.array_equal(one.color, many.color)
