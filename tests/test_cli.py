"""The command line: headless screenshots, --print-shader, and one-line errors."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from refcheck import gizmo_samples, gizmo_samples_found

from pv112demo.gpu.gizmos import frustum_color
from pv112demo.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]


def run(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    full_env = {**os.environ, **(env or {})}
    return subprocess.run([sys.executable, str(ROOT / "app.py"), *args], capture_output=True,
                          text=True, cwd=ROOT, env=full_env, timeout=120)


def assert_one_line_error(p: subprocess.CompletedProcess, *fragments: str) -> None:
    assert p.returncode == 2, p.stderr
    assert "Traceback" not in p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    for fragment in fragments:
        assert fragment in lines[0]


def test_help():
    p = run("--help")
    assert p.returncode == 0
    for flag in ("--demo", "--scene", "--screenshot", "--view", "--print-shader", "--size"):
        assert flag in p.stdout


@pytest.mark.gl
def test_screenshot_is_deterministic(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    for out in (a, b):
        p = run("--scene", "tests/data/three_lights_teapot.toml", "--screenshot", str(out),
                "--size", "200x150")
        assert p.returncode == 0, p.stderr
    assert a.read_bytes() == b.read_bytes()
    img = Image.open(a)
    assert img.size == (200, 150) and img.mode == "RGB"
    assert np.asarray(img).std() > 5  # a picture, not a blank


@pytest.mark.gl
def test_world_view_screenshot_of_a_demo(tmp_path):
    out = tmp_path / "w.png"
    p = run("--demo", "position", "--screenshot", str(out), "--view", "world", "--size",
            "256x256")
    assert p.returncode == 0, p.stderr
    px = np.asarray(Image.open(out).convert("RGB"))
    # The frustum's four edges in their colour (the one no light of the scene has, exactly)
    # where their geometry projects: 3 points on each, those inside the picture.
    scene = load_scene(ROOT / "assets/scenes/light_position.toml")
    color = tuple(round(255 * c) for c in frustum_color(scene)[:3])
    edges = [(p, c) for p, c in gizmo_samples(scene, 1.0) if c == color]
    assert len(edges) == 12
    found, checked = gizmo_samples_found(scene, px, 1.0, np.zeros(px.shape[:2], bool), edges)
    assert checked >= 6 and found >= checked - 1, f"{found} of {checked} edge points {color}"


@pytest.mark.gl
def test_screenshot_never_overwrites_silently(tmp_path):
    out = tmp_path / "mine.png"
    out.write_bytes(b"precious")
    p = run("--screenshot", str(out))
    assert_one_line_error(p, "mine.png", "exists", "--overwrite")
    assert out.read_bytes() == b"precious"
    assert run("--screenshot", str(out), "--overwrite", "--size", "64x64").returncode == 0
    assert Image.open(out).size == (64, 64)


def test_unknown_flag():
    assert_one_line_error(run("--bogus"), "unrecognized arguments: --bogus")
    assert "did you mean" not in run("--bogus").stderr  # near no flag: no guess


@pytest.mark.parametrize("typed, meant", [("--compre", "--compare"), ("--lnag", "--lang"),
                                          ("--screnshot=x.png", "--screenshot")])
def test_a_misspelt_flag_gets_a_did_you_mean(typed, meant):
    p = run(typed, "cs") if "=" not in typed else run(typed)
    assert_one_line_error(p, f"unrecognized arguments: {typed}", f"did you mean {meant}?")


def test_bad_flag_values():
    assert_one_line_error(run("--view", "side"), "--view", "invalid choice")
    assert_one_line_error(run("--size", "big", "--screenshot", "x.png"), "--size")
    assert_one_line_error(run("--screenshot", "x.jpg"), "must end in .png")
    assert_one_line_error(run("--ui-scale", "9"), "--ui-scale", "0.5..4")
    assert_one_line_error(run("--screenshot", "/no/such/dir/x.png"), "no such directory")


def test_bad_scene_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[[lights]]\nspot_cutoff = 120\n")
    assert_one_line_error(run("--scene", str(bad), "--screenshot", str(tmp_path / "o.png")),
                          "bad.toml", "lights[0].spot_cutoff = 120", "0..90, or 180")
    assert_one_line_error(run("--scene", str(tmp_path / "none.toml")), "no such scene file")


def test_bad_mesh_file(tmp_path):
    (tmp_path / "broken.obj").write_text("this is not an obj file\n")
    scene = tmp_path / "s.toml"
    scene.write_text('[model]\npath = "broken.obj"\n')
    p = run("--scene", str(scene), "--screenshot", str(tmp_path / "o.png"))
    assert_one_line_error(p, "broken.obj")
    assert not (tmp_path / "o.png").exists()


def test_print_shader_shows_the_specialized_source():
    p = run("--scene", "tests/data/spot_plane.toml", "--print-shader")
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "#define SHADING_PHONG" in out and "#define LIGHT_SPOT bool[](true)" in out
    assert "#define LIGHT_ATTENUATED bool[](true)" in out
    assert "vec4 lighting(" in out and '#include' not in out


def test_no_display_says_how_to_render_headless():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    p = subprocess.run([sys.executable, str(ROOT / "app.py")], capture_output=True, text=True,
                       cwd=ROOT, env=env, timeout=120)
    assert_one_line_error(p, "no display", "--screenshot")


def test_bad_mesh_is_reported_before_a_window_opens(tmp_path):
    (tmp_path / "empty.obj").write_text("# nothing\n")
    scene = tmp_path / "s.toml"
    scene.write_text('[model]\npath = "empty.obj"\n')
    p = run("--scene", str(scene), "--window", "headless")
    assert_one_line_error(p, "empty.obj")


# Issue 24, item 4: the command says its own name, its version, its fields.

def _entry_points() -> dict[str, list[str]]:
    script = Path(sys.executable).with_name("pv112demo" + (".exe" if os.name == "nt" else ""))
    return {"app.py": [sys.executable, str(ROOT / "app.py")],
            "python -m pv112demo": [sys.executable, "-m", "pv112demo"],
            "pv112demo": [str(script)]}


@pytest.mark.parametrize("name", ["app.py", "python -m pv112demo", "pv112demo"])
def test_each_entry_point_says_its_own_name(name):
    command = _entry_points()[name]
    assert Path(command[-1]).exists() or command[1] == "-m", \
        f"{command[-1]} missing: the package is not installed (pip install -e .)"
    p = subprocess.run([*command, "--help"], capture_output=True, text=True, cwd=ROOT,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith(f"usage: {name} "), p.stdout[:80]
    suggested = "python app.py" if name == "app.py" else name
    assert f"  {suggested} --demo position" in p.stdout
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    p = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, env=env, timeout=120)
    assert_one_line_error(p, f"{name}: no display",
                          f"render headless instead: {suggested} --screenshot out.png")
    if name != "app.py":
        assert "app.py" not in p.stderr


def test_version_comes_from_the_package_metadata():
    from importlib.metadata import version

    from pv112demo import __version__
    from pv112demo.scene import tomllib

    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert __version__ == version("pv112demo") == declared
    p = run("--version")
    assert p.returncode == 0 and p.stdout.strip() == f"app.py {declared}", p.stdout


def test_list_fields_prints_every_field_path_with_its_range():
    from pv112demo import fields

    p = run("--list-fields")
    assert p.returncode == 0, p.stderr
    listed = [line.split()[0] for line in p.stdout.splitlines()[:-1]]
    assert listed == list(fields.paths())
    # Every listed path is one the field table accepts, and the table's own fields are there.
    for path in listed:
        fields.info(path)
    for path in ("material.shininess", "lights[0].spot_cutoff", "light_model.local_viewer",
                 "shading.terms", "model.normal_matrix"):
        assert path in listed
    shininess = next(line for line in p.stdout.splitlines() if line.startswith("material.shin"))
    assert fields.info("material.shininess").allowed in shininess


@pytest.mark.parametrize("typed, meant", [
    ("material.shinyness", "material.shininess"),
    ("lights[1].postion", "lights[1].position"),
    ("camra.fovy", "camera.fovy"),
])
def test_a_misspelt_field_path_gets_a_did_you_mean(typed, meant):
    p = run("--compare", f"{typed}=1,2", "--screenshot", "never.png", "--view", "compare")
    assert_one_line_error(p, typed, f"did you mean '{meant}'?")
    assert not (ROOT / "never.png").exists()


def test_a_path_near_nothing_gets_no_guess():
    p = run("--compare", "zzzz=1,2", "--screenshot", "never.png", "--view", "compare")
    assert_one_line_error(p, "zzzz")
    assert "did you mean" not in p.stderr


def test_help_names_every_windowless_flag_and_the_export_file_names():
    from pv112demo.lessons import find_lesson, packaged_lessons, step_files

    p = run("--help")
    assert p.returncode == 0, p.stderr
    tail = p.stdout.split("without a window", 1)[1]
    for flag in ("--screenshot", "--probe", "--print-shader", "--export", "--check",
                 "--list-fields", "--version", "--help"):
        assert flag in tail, flag
    lesson = packaged_lessons()[0]
    first = step_files(find_lesson(lesson))[0].stem
    assert f"DIR/{first}.png" in tail
