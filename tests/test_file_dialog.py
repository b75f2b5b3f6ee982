"""The in-app file dialog (issue 24, item 4): it fits the window, Enter confirms, it goes into
folders and back, and it offers only files the scene loader reads."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from test_app import press, settle

from pv112demo.ui.dialog import FileDialog, go_to, subfolders
from pv112demo.ui.files import is_scene_file

ROOT = Path(__file__).resolve().parents[1]


def test_a_scene_dialog_offers_scenes_only():
    offered = [p.name for p in FileDialog.candidates(str(ROOT) + os.sep, (".toml",),
                                                     is_scene_file)]
    assert "pyproject.toml" not in offered
    assert [p.name for p in FileDialog.candidates(str(ROOT / "assets" / "scenes") + os.sep,
                                                  (".toml",), is_scene_file)] \
        == sorted(p.name for p in (ROOT / "assets" / "scenes").glob("*.toml"))
    # a lesson's step (a scene with a [step] table) is not one the scene loader reads
    steps = ROOT / "assets" / "lessons" / "pv112-05"
    assert FileDialog.candidates(str(steps) + os.sep, (".toml",), is_scene_file) == []


def test_folders_are_listed_and_a_save_keeps_its_name(tmp_path):
    (tmp_path / "b").mkdir()
    (tmp_path / "a").mkdir()
    (tmp_path / ".hidden").mkdir()
    (tmp_path / "x.toml").write_text("")
    assert subfolders(tmp_path) == [tmp_path / "a", tmp_path / "b"]
    d = FileDialog()
    assert d.files(str(tmp_path / "new.toml"), (".toml",)) == [tmp_path / "x.toml"]
    assert d.folders == [tmp_path / "a", tmp_path / "b"]
    assert go_to(tmp_path / "a", str(tmp_path / "mine.toml"), saving=True) \
        == str(tmp_path / "a" / "mine.toml")
    assert go_to(tmp_path, str(tmp_path / "a" / "mine.toml"), saving=True) \
        == str(tmp_path / "mine.toml")
    assert go_to(tmp_path / "a", str(tmp_path) + os.sep, saving=False) \
        == str(tmp_path / "a") + os.sep




@pytest.mark.parametrize("lang", ["en", "cs"])
def test_the_lists_label_says_what_it_lists(app_factory, tmp_path, monkeypatch, lang):
    """Folders and files, files, folders or nothing: the line above the list says which, in
    both languages (it said "files here (.toml)" over a list of folders)."""
    from test_i18n import Capture

    from pv112demo import i18n

    (tmp_path / "both" / "sub").mkdir(parents=True)
    (tmp_path / "both" / "a.toml").write_text("")
    (tmp_path / "files" ).mkdir()
    (tmp_path / "files" / "a.toml").write_text("")
    (tmp_path / "folders" / "sub").mkdir(parents=True)
    (tmp_path / "folders" / "not-a-scene.txt").write_text("")
    (tmp_path / "none").mkdir()
    app = app_factory("--demo", "material", "--lang", lang)
    capture = Capture(monkeypatch)
    said = {}
    for folder in ("both", "files", "folders", "none"):
        app.files.ask_save()
        app.render_frame()
        app.files.dialog.request.path = str(tmp_path / folder / "new.toml")
        capture.texts.clear()
        for _ in range(2):
            app.render_frame()
        said[folder] = [t for fn, t in capture.texts if fn == "text_disabled"][-1]
        app.files.dialog.request = None
        app.render_frame()
    want = {"en": {"both": "folders and files here (.toml):", "files": "files here (.toml):",
                   "folders": "folders here (no .toml files):",
                   "none": "nothing here: no folders, no .toml files"},
            "cs": {"both": "složky a soubory zde (.toml):", "files": "soubory zde (.toml):",
                   "folders": "složky zde (žádné soubory .toml):",
                   "none": "nic zde: žádné složky ani soubory .toml"}}[lang]
    assert said == want
    assert i18n.language() == lang


@pytest.mark.gl
def test_enter_saves_and_a_long_error_wraps_inside_the_window(app_factory, tmp_path,
                                                              monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = app_factory("--demo", "material", size=(640, 480))
    app.files.ask_save()
    app.render_frame()
    settle(app)
    req = app.files.dialog.request
    target = tmp_path / "by-enter.toml"
    req.path = str(target)
    press(app, app.keys.ENTER)
    assert target.is_file() and app.files.dialog.request is None
    assert "by-enter.toml" in app.state.message
    # an error longer than the window: the dialog stays inside it
    app.files.ask_save()
    app.render_frame()
    req = app.files.dialog.request
    req.path = str(tmp_path / "no-such-folder" / "x.toml")
    req.error = "a very long message " * 40
    for _ in range(3):
        app.render_frame()
    x, _y, w, h = app.files.dialog.shown
    assert 0 <= x and x + w <= 640, (x, w)
    assert h > 200  # the message took lines, not width


@pytest.mark.gl
def test_a_language_switch_clears_the_status_line(app_factory, tmp_path, monkeypatch):
    """Issue 24, item 4: a status line in the language before does not stay after a switch."""
    monkeypatch.chdir(tmp_path)
    app = app_factory("--demo", "material", "--lang", "en", size=(640, 480))
    app.files.ask_save()
    app.render_frame()
    app.files.dialog.request.path = str(tmp_path / "s.toml")
    press(app, app.keys.ENTER)
    assert app.state.message.startswith("saved ")
    app.state.set_lang("cs")  # what the panel's language combo calls
    app.render_frame()
    settle(app)
    assert app.state.message == ""
    app.files.ask_save()
    app.render_frame()
    app.files.dialog.request.path = str(tmp_path / "t.toml")
    press(app, app.keys.ENTER)
    assert app.state.message.startswith("uloženo ")


@pytest.mark.xvfb
def test_typing_into_the_real_windows_dialog_needs_no_mouse_move(tmp_path):
    """Issue 24, item 4: ``xdotool type --delay 20`` into the save dialog, then a click on OK
    with the mouse still: the file is saved without waiting for the mouse to move."""
    if shutil.which("xvfb-run") is None or shutil.which("xdotool") is None:
        pytest.skip("xvfb-run or xdotool not installed (apt-get install xvfb xdotool)")
    p = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1400x900x24", sys.executable,
                        str(ROOT / "tests" / "xvfb_typing.py"), str(tmp_path)],
                       capture_output=True, text=True, timeout=240)
    assert p.returncode == 0, p.stderr
    result = json.loads(p.stdout.strip().splitlines()[-1])
    assert result["window"], result
    assert result["written"], result
    assert result["text"].startswith("# pv112demo scene"), result
    assert result["returncode"] == 0, result["stderr"]


class FakeNative:
    """A desktop dialog that answers after a few polls (what portable_file_dialogs gives)."""

    def __init__(self, answer):
        self.answer, self.polls = answer, 0

    def ready(self, timeout=20):
        self.polls += 1
        return self.polls > 2

    def result(self):
        return self.answer


def test_the_desktops_dialog_where_there_is_one_the_apps_otherwise(tmp_path, monkeypatch):
    from pv112demo.ui import dialog as dialog_module

    monkeypatch.setenv("PV112DEMO_DIALOGS", "app")
    assert not dialog_module.native_available()
    monkeypatch.setenv("PV112DEMO_DIALOGS", "")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(dialog_module.sys, "platform", "linux")
    assert not dialog_module.native_available()  # no desktop at all
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setattr(dialog_module.shutil, "which", lambda name: None)
    assert not dialog_module.native_available()  # Xvfb without zenity / kdialog
    monkeypatch.setattr(dialog_module.shutil, "which",
                        lambda name: "/usr/bin/zenity" if name == "zenity" else None)
    assert dialog_module.native_available()
    # The desktop's answer goes to on_ok; a refusal opens the app's dialog saying why.
    chosen = []
    native = FakeNative(str(tmp_path / "picked.toml"))
    monkeypatch.setattr(dialog_module, "_native", lambda *a: native)
    d = FileDialog()
    d.ask("Save", tmp_path / "scene.toml", (".toml",),
          lambda p, replace: chosen.append((p, replace)) or None, saving=True)
    assert d.native is native and d.is_open
    d.poll()
    assert chosen == [] and d.is_open  # not ready yet
    d.poll()
    d.poll()
    assert chosen == [(tmp_path / "picked.toml", False)] and not d.is_open
    d.ask("Save", tmp_path / "scene.toml", (".toml",), lambda p, replace: "refused: why",
          saving=True)
    native.polls = 0
    for _ in range(3):
        d.poll()
    assert d.native is None and d.request.error == "refused: why"
    assert d.request.path == str(tmp_path / "picked.toml")  # the app's dialog, on that path
    native.answer, native.polls = "", 0
    d.ask("Open", tmp_path, (".toml",), lambda p: None)
    for _ in range(3):
        d.poll()
    assert not d.is_open  # cancelled
    d.allow_native = False  # a headless window: always the app's
    d.ask("Open", tmp_path, (".toml",), lambda p: None)
    assert d.native is None and d.is_open


@pytest.mark.gl
def test_a_path_set_while_the_field_has_the_keyboard_stays(app_factory, tmp_path, monkeypatch):
    """A folder or file clicked, or a refusal, sets the path while the text field has the
    keyboard (it takes it when the dialog opens): the field must not put the old text back."""
    monkeypatch.chdir(tmp_path)
    app = app_factory("--demo", "material", size=(640, 480))
    app.files.ask_save()
    for _ in range(3):
        app.render_frame()
    req = app.files.dialog.request
    req.path, req.confirm, req.error = str(tmp_path / "there.toml"), True, "why"
    for _ in range(3):
        app.render_frame()
    assert (req.path, req.confirm, req.error) == (str(tmp_path / "there.toml"), True, "why")
