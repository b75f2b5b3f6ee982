"""Windows and macOS, emulated here (issue 19): files, paths, TOML, the system's language.

Windows' ``os`` is the real one with what Windows lacks removed and Windows' answers where they
differ (``tests/winos.py``); macOS's no-replace rename and FAT's missing hard links are the
answers those systems give, put in place of the calls. Each test fails on the code before the
fix (``O_NONBLOCK`` crashed every command, ``fchmod`` / ``getuid`` every save).
"""

from __future__ import annotations

import errno
import ntpath
import os
import struct
import sys
import types
from pathlib import Path

import pytest
import winos
from test_hostile import cli_error, one_line

from pv112demo import cli, i18n, scene, userfiles
from pv112demo.meshes import MeshError, mesh_for_model
from pv112demo.scene import Model, Scene, SceneError, dumps_scene, load_scene, save_scene
from pv112demo.userfiles import UserFileError, write_user_file, write_user_files

ROOT = Path(__file__).resolve().parents[1]


def listing(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


@pytest.fixture(params=["3.12", "3.13"])
def windows(request, monkeypatch):
    """Windows' os in the file layer: before Python 3.13 (no fchmod) and from 3.13 (fchmod)."""
    return winos.emulate(monkeypatch, userfiles, keep_fchmod=request.param == "3.13")


# --- loading ------------------------------------------------------------------------------------


def test_windows_os_really_lacks_what_the_old_code_used(windows):
    for name in ("O_NONBLOCK", "O_NOCTTY", "O_CLOEXEC", "getuid", "getgid", "fchown"):
        assert not hasattr(userfiles.os, name), name
    assert userfiles.os.name == "nt" and userfiles.os.O_BINARY


def test_print_shader_runs_under_windows_os(capsys, windows):
    # Before: AttributeError: module 'os' has no attribute 'O_NONBLOCK' (every command).
    assert cli.main(["--demo", "position", "--print-shader"]) == 0
    assert "#version" in capsys.readouterr().out
    assert not windows.text_mode_reads


def test_a_scene_with_crlf_loads_under_windows_os(tmp_path, windows):
    text = dumps_scene(Scene()).replace("\n", "\r\n")
    (tmp_path / "win.toml").write_bytes(text.encode())
    assert load_scene(tmp_path / "win.toml") == Scene()


def _binary_stl(header: bytes) -> bytes:
    """One triangle as a binary STL whose 80-byte header says ``header``."""
    tri = struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0)
    return header.ljust(80, b" ") + struct.pack("<I", 1) + tri


def test_a_binary_mesh_is_read_in_binary_mode(tmp_path, windows):
    # A header with CRLF and a Ctrl Z: read in text mode the file would end at the Ctrl Z
    # (and lose a byte per CRLF), and trimesh would refuse it.
    path = tmp_path / "tri.stl"
    path.write_bytes(_binary_stl(b"exported on Windows\r\n\x1a"))
    mesh = mesh_for_model(Model(path=str(path), normals="auto"))
    assert len(mesh.faces) == 1
    assert not windows.text_mode_reads


def test_the_emulation_would_catch_a_text_mode_read(tmp_path, windows):
    # The check above can fail: without O_BINARY the emulated read is Windows' text mode.
    path = tmp_path / "tri.stl"
    path.write_bytes(_binary_stl(b"exported on Windows\r\n\x1a"))
    fd = windows.open(path, os.O_RDONLY)
    try:
        assert len(windows.read(fd, 1000)) == len("exported on Windows\n")
    finally:
        windows.close(fd)
    assert windows.text_mode_reads == [str(path)]
    with pytest.MonkeyPatch.context() as m:
        m.setattr(userfiles, "read_flags", lambda: 0)
        with pytest.raises(MeshError):
            mesh_for_model(Model(path=str(path), normals="auto"))


# --- saving -------------------------------------------------------------------------------------


def test_saving_new_and_over_under_windows_os(tmp_path, windows):
    # Before: AttributeError on os.fchmod (Python < 3.13) and os.getuid (every save).
    out = save_scene(Scene(), tmp_path / "s.toml")
    assert load_scene(out) == Scene()
    save_scene(Scene(), out, overwrite=True)
    write_user_file(tmp_path / "x.png", b"png", "screenshot")
    assert sorted(listing(tmp_path)) == ["s.toml", "x.png"]


def test_windows_rename_keeps_a_file_that_appeared(tmp_path, windows, monkeypatch):
    real_rename = windows.rename

    def rename_after_someone_else(src, dst, **kwargs):
        Path(dst).write_text("# theirs\n")
        return real_rename(src, dst, **kwargs)

    monkeypatch.setattr(windows, "rename", rename_after_someone_else)
    with pytest.raises(SceneError) as info:
        save_scene(Scene(), tmp_path / "race.toml")
    assert "appeared while saving; kept it" in one_line(str(info.value))
    assert listing(tmp_path) == {"race.toml": b"# theirs\n"}


def test_a_replace_waits_for_a_program_that_lets_go(tmp_path, windows):
    target = tmp_path / "shot.png"
    target.write_bytes(b"old")
    timer = windows.let_go_after(target, 0.3)  # an antivirus scanner reading it
    try:
        write_user_file(target, b"new", "screenshot", overwrite=True)
    finally:
        timer.cancel()
    assert listing(tmp_path) == {"shot.png": b"new"}


def test_a_file_held_open_is_one_line_and_kept(tmp_path, windows, monkeypatch):
    monkeypatch.setattr(userfiles, "REPLACE_PATIENCE", 0.2)
    target = tmp_path / "shot.png"
    target.write_bytes(b"old")
    with windows.hold(target), pytest.raises(UserFileError) as info:
        write_user_file(target, b"new", "screenshot", overwrite=True)
    assert "another program holds it open" in one_line(str(info.value))
    assert listing(tmp_path) == {"shot.png": b"old"}


def test_an_export_under_windows_os(tmp_path, windows):
    written = write_user_files([(tmp_path / f"{k}.png", b"%d" % k) for k in range(3)],
                               "screenshot")
    assert [p.name for p in written] == ["0.png", "1.png", "2.png"]
    assert listing(tmp_path) == {"0.png": b"0", "1.png": b"1", "2.png": b"2"}


# --- a no-replace move on macOS and on FAT ------------------------------------------------------


def _no_links(monkeypatch):
    def no_links(src, dst, *args, **kwargs):
        raise OSError(errno.EPERM, "Operation not permitted")  # FAT, exFAT

    monkeypatch.setattr(userfiles.os, "link", no_links)


def _libc_like(monkeypatch, **functions):
    """A C library that has only ``functions`` (macOS's has renamex_np, not renameat2)."""
    monkeypatch.setattr(userfiles, "_libc", lambda: types.SimpleNamespace(**functions))


def test_fat_on_macos_publishes_without_links_or_renameat2(tmp_path, monkeypatch):
    # macOS has no renameat2; its renamex_np answers ENOTSUP on FAT (a USB stick).
    _no_links(monkeypatch)
    calls = []

    def renamex_np(src, dst, flags):
        calls.append(flags)
        import ctypes

        ctypes.set_errno(errno.ENOTSUP)
        return -1

    _libc_like(monkeypatch, renamex_np=renamex_np)
    out = save_scene(Scene(), tmp_path / "usb.toml")
    assert calls == [userfiles._RENAME_EXCL]
    assert load_scene(out) == Scene() and list(listing(tmp_path)) == ["usb.toml"]


def test_no_renameat2_and_no_links_still_keeps_a_file_that_appeared(tmp_path, monkeypatch):
    _no_links(monkeypatch)
    _libc_like(monkeypatch)  # neither renameat2 nor renamex_np
    real_open = os.open

    def open_after_someone_else(path, flags, *args, **kwargs):
        if flags & os.O_EXCL and Path(path).name == "usb.png":
            Path(path).write_bytes(b"theirs")
        return real_open(path, flags, *args, **kwargs)

    monkeypatch.setattr(userfiles.os, "open", open_after_someone_else)
    with pytest.raises(UserFileError, match="appeared while saving; kept it"):
        write_user_file(tmp_path / "usb.png", b"mine", "screenshot")
    assert listing(tmp_path) == {"usb.png": b"theirs"}


def test_the_claimed_name_is_given_back_when_the_replace_fails(tmp_path, monkeypatch):
    _no_links(monkeypatch)
    _libc_like(monkeypatch)

    def broken_replace(src, dst):
        raise OSError(errno.EIO, "Input/output error")

    monkeypatch.setattr(userfiles.os, "replace", broken_replace)
    with pytest.raises(UserFileError, match="cannot write: Input/output error"):
        write_user_file(tmp_path / "usb.png", b"mine", "screenshot")
    assert listing(tmp_path) == {}


def test_macos_renamex_np_is_used_where_links_fail(tmp_path, monkeypatch):
    # APFS with a no-link error (an SMB share): renamex_np(RENAME_EXCL) does the move.
    _no_links(monkeypatch)

    def renamex_np(src, dst, flags):
        if os.path.exists(dst):
            import ctypes

            ctypes.set_errno(errno.EEXIST)
            return -1
        os.rename(src, dst)
        return 0

    _libc_like(monkeypatch, renamex_np=renamex_np)
    write_user_file(tmp_path / "a.png", b"mine", "screenshot")
    (tmp_path / "b.png").write_bytes(b"theirs")
    with pytest.raises(UserFileError, match="exists; not overwritten"):
        write_user_file(tmp_path / "b.png", b"mine", "screenshot")
    assert listing(tmp_path) == {"a.png": b"mine", "b.png": b"theirs"}


# --- paths in saved scenes, backslashes in TOML -------------------------------------------------


def _windows_paths(monkeypatch):
    """scene.py's os.path as Windows' (ntpath), for the strings a Windows machine gives."""
    fake = types.SimpleNamespace(**{k: getattr(os, k) for k in dir(os) if not k.startswith("__")})
    fake.path, fake.sep, fake.name = ntpath, "\\", "nt"
    monkeypatch.setattr(scene, "os", fake)


def test_a_saved_path_is_posix_on_windows(monkeypatch):
    _windows_paths(monkeypatch)
    s = Scene()
    s.model = Model(path="C:\\Users\\eva\\pv112\\models\\bunny.obj")
    text = dumps_scene(s, "C:\\Users\\eva\\pv112\\scenes")
    assert 'path = "../models/bunny.obj"' in text, text
    assert "\\" not in text


def test_a_path_on_another_drive_is_written_whole_with_slashes(monkeypatch):
    _windows_paths(monkeypatch)
    s = Scene()
    s.model = Model(path="D:\\models\\bunny.obj")
    assert 'path = "D:/models/bunny.obj"' in dumps_scene(s, "C:\\Users\\eva")


def test_a_scene_saved_on_windows_before_loads_here(tmp_path):
    # Files written before the fix hold backslashes: read as separators where no file has
    # that name.
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "tri.stl").write_bytes(_binary_stl(b"x"))
    (tmp_path / "old.toml").write_text('[model]\npath = "models\\\\tri.stl"\n')
    assert load_scene(tmp_path / "old.toml").model.path == str(tmp_path / "models" / "tri.stl")


@pytest.mark.parametrize("value", ['"C:\\Users\\eva\\bunny.obj"', '"C:\\models\\x.obj"',
                                   '"D:\\scenes\\a\\b.obj"'])
def test_a_backslash_path_in_toml_says_what_to_write(capsys, tmp_path, value):
    # Before: "Invalid hex value" or "Unescaped '\' in a string", no word of the fix.
    path = tmp_path / "s.toml"
    path.write_text(f"[model]\npath = {value}\n")
    line = cli_error(capsys, "--scene", str(path), "--print-shader")
    assert "s.toml: line 2" in line
    assert "forward slashes" in line and "single quotes" in line
    assert "C:/" in line or "D:/" in line


def test_the_single_quoted_form_the_message_offers_loads(tmp_path):
    (tmp_path / "tri.stl").write_bytes(_binary_stl(b"x"))
    win = str(tmp_path / "tri.stl")
    path = tmp_path / "s.toml"
    path.write_text(f"[model]\npath = '{win}'\n")
    assert load_scene(path).model.path == win


# --- the system's language ----------------------------------------------------------------------


def _no_env(monkeypatch):
    for var in ("LANGUAGE", "LC_ALL", "LC_MESSAGES", "LANG"):
        monkeypatch.delenv(var, raising=False)


@pytest.mark.parametrize(("answer", "lang"), [
    (("Czech_Czechia", "1250"), "cs"), (("Czech_Czech Republic", "1250"), "cs"),
    (("Slovak_Slovakia", "1250"), "cs"), (("English_United States", "1252"), "en"),
    (("German_Germany", "1252"), "en"),
])
def test_windows_locale_names(monkeypatch, answer, lang):
    _no_env(monkeypatch)
    monkeypatch.setattr(i18n, "_ui_languages", lambda: [])
    monkeypatch.setattr(i18n.locale, "getlocale", lambda *a: answer)
    assert i18n.system_language() == lang


@pytest.mark.parametrize(("langid", "lang"), [(0x0405, "cs"), (0x041B, "cs"), (0x0409, "en"),
                                              (0x0407, "en")])
def test_windows_ui_language(monkeypatch, langid, lang):
    # GetUserDefaultUILanguage: the display language, which a Czech Windows with an English
    # region (or the other way round) sets apart from the locale.
    _no_env(monkeypatch)
    fake = types.SimpleNamespace(GetUserDefaultUILanguage=lambda: langid)
    monkeypatch.setattr(i18n, "_windll_kernel32", lambda: fake)
    monkeypatch.setattr(i18n, "_platform", lambda: "win32")
    monkeypatch.setattr(i18n.locale, "getlocale", lambda *a: ("English_United States", "1252"))
    assert i18n.system_language() == lang


def test_macos_without_lang_reads_apple_languages(monkeypatch):
    # A macOS app started from Finder or the Dock has no LANG: getlocale is (None, 'UTF-8').
    _no_env(monkeypatch)
    monkeypatch.setattr(i18n, "_platform", lambda: "darwin")
    monkeypatch.setattr(i18n.locale, "getlocale", lambda *a: (None, "UTF-8"))
    asked = []

    def defaults(argv, **kwargs):
        asked.append(argv)
        return types.SimpleNamespace(returncode=0, stdout='(\n    "cs-CZ",\n    "en-US"\n)\n')

    monkeypatch.setattr(i18n, "_core_foundation_languages", lambda: None)
    monkeypatch.setattr(i18n, "_run", defaults)
    assert i18n.system_language() == "cs"
    assert asked == [["defaults", "read", "-g", "AppleLanguages"]]


def test_macos_english_first(monkeypatch):
    _no_env(monkeypatch)
    monkeypatch.setattr(i18n, "_platform", lambda: "darwin")
    monkeypatch.setattr(i18n.locale, "getlocale", lambda *a: (None, "UTF-8"))
    monkeypatch.setattr(i18n, "_core_foundation_languages", lambda: ["en-GB", "cs-CZ"])
    assert i18n.system_language() == "en"


def test_macos_with_nothing_to_read_is_english(monkeypatch):
    _no_env(monkeypatch)
    monkeypatch.setattr(i18n, "_platform", lambda: "darwin")
    monkeypatch.setattr(i18n.locale, "getlocale", lambda *a: (None, "UTF-8"))
    monkeypatch.setattr(i18n, "_core_foundation_languages", lambda: None)

    def no_defaults(argv, **kwargs):
        raise FileNotFoundError(argv[0])

    monkeypatch.setattr(i18n, "_run", no_defaults)
    assert i18n.system_language() == "en"


def test_the_environment_still_wins(monkeypatch):
    monkeypatch.setenv("LANG", "cs_CZ.UTF-8")
    monkeypatch.delenv("LANGUAGE", raising=False)
    monkeypatch.delenv("LC_ALL", raising=False)
    monkeypatch.delenv("LC_MESSAGES", raising=False)
    monkeypatch.setattr(i18n, "_platform", lambda: "darwin")
    monkeypatch.setattr(i18n, "_core_foundation_languages", lambda: ["en-US"])
    assert i18n.system_language() == "cs"


# --- headless rendering without EGL -------------------------------------------------------------


def test_without_egl_the_systems_standalone_context_is_asked(monkeypatch):
    # glcontext's Windows and macOS wheels have no glcontext.egl: only the standalone
    # context (WGL, CGL) is tried, and its failure names Windows' remedy, not apt-get.
    from pv112demo.gpu import headless

    monkeypatch.setattr(headless, "_has_module", lambda name: name != "glcontext.egl")
    assert [name for name, _make in headless.context_makers()] == [
        "the system's standalone context (WGL, CGL, GLX)"]
    asked = []

    def no_wgl(require):
        asked.append(require)
        raise Exception("wglChoosePixelFormatARB failed")  # glcontext's own wording

    monkeypatch.setattr(headless, "_standalone", no_wgl)
    monkeypatch.setattr(headless, "_system", lambda: "win32")
    with pytest.raises(headless.HeadlessError) as info:
        headless.create_context()
    text = one_line(str(info.value))
    assert asked == [330]
    assert "wglChoosePixelFormatARB failed" in text and "mesa-dist-win" in text
    assert "apt-get" not in text and "GLCONTEXT_WIN_LIBGL" in text
    monkeypatch.setattr(headless, "_system", lambda: "darwin")
    with pytest.raises(headless.HeadlessError, match="macOS 10.9 or later"):
        headless.create_context()


def test_each_system_has_its_remedy():
    from pv112demo.gpu.headless import remedy

    assert "apt-get install libegl1" in remedy("linux")
    assert "apt-get" not in remedy("win32") and "apt-get" not in remedy("darwin")
    assert remedy("freebsd14") == remedy("linux")


@pytest.mark.gl
def test_no_egl_falls_back_to_egl_without_forward_compatibility(monkeypatch):
    # A driver without EGL_CONTEXT_OPENGL_FORWARD_COMPATIBLE: glcontext's EGL context still
    # renders (only the check against macOS's rules is lost).
    from pv112demo.gpu import egl, headless

    def refused(self, version=330):
        raise egl.EGLError("eglCreateContext (forward-compatible core 3.3) failed (0x3004)")

    monkeypatch.setattr(egl.ForwardCompatibleEGL, "__init__", refused)
    ctx = headless.create_context()
    try:
        assert ctx.version_code >= 330
    finally:
        ctx.release()


@pytest.mark.xvfb
@pytest.mark.parametrize("view", ["screen", "window"])
def test_without_egl_a_screenshot_is_made_by_the_standalone_context(tmp_path, view):
    # EGL made unavailable (libglvnd without a vendor): the standalone context of the system
    # (GLX here, as WGL on Windows and CGL on macOS) renders the same picture.
    import subprocess

    import numpy as np
    from PIL import Image

    out, ref = tmp_path / "no-egl.png", tmp_path / "egl.png"
    common = ["--scene", str(ROOT / "tests/data/spot_plane.toml"), "--view", view, "--size",
              "320x240"]
    env = {**os.environ, "__EGL_VENDOR_LIBRARY_FILENAMES": str(tmp_path / "none.json")}
    p = subprocess.run(["xvfb-run", "-a", sys.executable, str(ROOT / "app.py"),
                        "--screenshot", str(out), *common], capture_output=True, text=True,
                       cwd=ROOT, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    q = subprocess.run([sys.executable, str(ROOT / "app.py"), "--screenshot", str(ref),
                        *common], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert q.returncode == 0, q.stderr
    a, b = (np.asarray(Image.open(f), dtype=int) for f in (out, ref))
    assert a.shape == b.shape and np.abs(a - b).max() <= 2


# --- the CI matrix and line endings -------------------------------------------------------------


def test_the_workflows_linux_job_is_ci_run_and_ci_run_runs_readmes_command():
    workflow = (ROOT / ".github" / "workflows" / "ci.yml").read_text()
    linux = workflow.split("\n  linux:\n", 1)[1].split("\n  linux-forward-compatible:", 1)[0]
    assert "run: bash .ci/run" in linux
    ci_run = (ROOT / ".ci" / "run").read_text()
    readme = (ROOT / "README.md").read_text()
    command = 'python -m pip install -e ".[test]" && python -m pytest'
    assert f"```\n{command}\n```" in readme and command in ci_run
    assert "export PV112DEMO_NO_SKIP=1" in ci_run
    for job in ("windows", "macos", "linux-forward-compatible"):
        assert f"\n  {job}:\n" in workflow
    assert 'PV112DEMO_NO_SKIP: "1"' in workflow
    for version in ("3.10", "3.11", "3.12", "3.13"):
        assert f'"{version}"' in workflow


def test_ci_run_and_shaders_keep_lf_on_a_windows_checkout():
    import subprocess

    paths = [".ci/run", "shaders/lighting.glsl", "shaders/normals.vert", "shaders/surface.frag"]
    p = subprocess.run(["git", "check-attr", "eol", "--", *paths], capture_output=True,
                       text=True, cwd=ROOT)
    if p.returncode != 0:  # not a git checkout (an sdist): the file itself is what counts
        attributes = (ROOT / ".gitattributes").read_text()
        assert ".ci/run text eol=lf" in attributes and "*.glsl text eol=lf" in attributes
        return
    for line in p.stdout.strip().splitlines():
        assert line.endswith(": eol: lf"), line


def test_the_windows_context_falls_back_to_modernGLs_own_loader(monkeypatch):
    """The glfw window's context is made through glfwGetProcAddress where moderngl has
    init_context; a moderngl without it (pyproject allows any from 5.10, a student's may be
    older than this machine's 5.13) gets moderngl's own create_context with the same least
    version, not an AttributeError at every start."""
    import moderngl

    from pv112demo.ui import launch
    from pv112demo.ui.window_spec import GL_VERSION

    made = []
    monkeypatch.delattr(moderngl, "init_context", raising=False)
    monkeypatch.setattr(moderngl, "create_context", lambda require: made.append(require) or
                        "the context")
    assert launch._glfw_context() == "the context"
    assert made == [GL_VERSION[0] * 100 + GL_VERSION[1] * 10]
