"""Keys on the students' keyboards (issue 19): the character on the key, Cmd on macOS.

glfw's key tokens on Windows and macOS are a US keyboard's places; glfw's key names (mocked
here as a Czech QWERTZ keyboard on Windows reports them) say the character the layout puts
there. The window translates a key by its name, as Dear ImGui's own glfw backend does, so
Ctrl on the key labelled Z undoes wherever that key is.
"""

from __future__ import annotations

import pytest
from imgui_bundle import imgui
from moderngl_window.context.glfw.keys import Keys

from pv112demo.ui import keys

pytestmark = pytest.mark.gl

#: glfwGetKeyName on Windows with the Czech (QWERTZ) layout: Y and Z swapped, the number row
#: without Shift "+ ě š č ř ž ý á í é", and the punctuation where Czech has it.
CZECH_WINDOWS = {
    **{getattr(Keys, c): c.lower() for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ"},
    Keys.Y: "z", Keys.Z: "y",
    Keys.NUMBER_1: "+", Keys.NUMBER_2: "ě", Keys.NUMBER_3: "š", Keys.NUMBER_4: "č",
    Keys.NUMBER_5: "ř", Keys.NUMBER_6: "ž", Keys.NUMBER_7: "ý", Keys.NUMBER_8: "á",
    Keys.NUMBER_9: "í", Keys.NUMBER_0: "é", Keys.MINUS: "=", Keys.EQUAL: "´",
    Keys.LEFT_BRACKET: "ú", Keys.RIGHT_BRACKET: ")", Keys.SEMICOLON: "ů",
    Keys.BACKSLASH: "¨", Keys.COMMA: ",", Keys.PERIOD: ".", Keys.SLASH: "-",
}


def czech_name(key) -> str | None:
    return CZECH_WINDOWS.get(key)  # glfw: None for keys that are not characters


def press(app, token, ctrl=False, shift=False, command=False) -> None:
    mods = app.wnd.modifiers
    mods.ctrl, mods.shift, mods.super = ctrl, shift, command
    try:
        app.on_key_event(token, app.keys.ACTION_PRESS, mods)
        app.on_key_event(token, app.keys.ACTION_RELEASE, mods)
        app.render_frame()
    finally:
        mods.ctrl = mods.shift = mods.super = False


def flat_then_smooth(app):
    """Change the scene once (f: flat), so that there is something to undo."""
    before = app.state.scene.shading.mode
    press(app, Keys.F)
    assert app.state.scene.shading.mode != before
    return before


def test_translate_follows_the_character_on_the_key():
    assert keys.translate(Keys.Y, Keys, czech_name) == Keys.Z
    assert keys.translate(Keys.Z, Keys, czech_name) == Keys.Y
    assert keys.translate(Keys.SLASH, Keys, czech_name) == Keys.MINUS
    assert keys.translate(Keys.MINUS, Keys, czech_name) == Keys.EQUAL
    # characters no US key has, keys that are no characters, the keypad: as they are
    assert keys.translate(Keys.NUMBER_1, Keys, czech_name) == Keys.NUMBER_1
    assert keys.translate(Keys.NUMBER_2, Keys, czech_name) == Keys.NUMBER_2
    assert keys.translate(Keys.F11, Keys, lambda k: "x") == Keys.F11
    assert keys.translate(Keys.NUMPAD_0, Keys, lambda k: "0") == Keys.NUMPAD_0
    assert keys.translate(Keys.Y, Keys, None) == Keys.Y  # headless: no names


def test_ctrl_on_the_czech_z_undoes(app_factory):
    app = app_factory("--demo", "material")
    app.key_name = czech_name
    before = flat_then_smooth(app)
    press(app, Keys.Y, ctrl=True)  # the key labelled Z on a Czech keyboard
    assert app.state.scene.shading.mode == before
    press(app, Keys.Z, ctrl=True)  # labelled Y: Ctrl Y redoes
    assert app.state.scene.shading.mode != before


def test_without_the_names_that_key_redoes(app_factory):
    # What the window did before: the token decided, and Ctrl on the Czech Z was Ctrl Y.
    app = app_factory("--demo", "material")
    app.key_name = None
    before = flat_then_smooth(app)
    press(app, Keys.Y, ctrl=True)
    assert app.state.scene.shading.mode != before


def test_czech_plus_and_minus_zoom(app_factory):
    app = app_factory("--demo", "material")
    app.key_name = czech_name
    press(app, Keys.NUMBER_1, ctrl=True)  # "+", no US key has it: the table's alias
    assert app.state.ui_scale == 1.1
    press(app, Keys.SLASH, ctrl=True)  # "-" is where US has "/"
    assert app.state.ui_scale == 1.0
    press(app, Keys.MINUS, ctrl=True)  # "=" on a Czech keyboard: Ctrl = zooms in
    assert app.state.ui_scale == 1.1


def test_cmd_is_ctrl_on_macos(app_factory, monkeypatch):
    app = app_factory("--demo", "material")
    monkeypatch.setattr(keys, "command_is_ctrl", lambda platform=None: True)
    before = flat_then_smooth(app)
    press(app, Keys.Z, command=True)  # Cmd Z
    assert app.state.scene.shading.mode == before
    press(app, Keys.Z, command=True, shift=True)  # Cmd Shift Z
    assert app.state.scene.shading.mode != before


def test_cmd_is_not_ctrl_elsewhere(app_factory, monkeypatch):
    app = app_factory("--demo", "material")
    monkeypatch.setattr(keys, "command_is_ctrl", lambda platform=None: False)
    before = app.state.scene.shading.mode
    press(app, Keys.F, command=True)  # the Windows key with f: still f (no Ctrl)
    assert app.state.scene.shading.mode != before


def test_imgui_is_told_of_cmd(app_factory):
    # Dear ImGui's macOS behaviours make Cmd its shortcut key (copy, paste, undo in fields).
    app = app_factory("--demo", "material")
    mods = app.wnd.modifiers
    mods.super = True
    try:
        app.on_key_event(Keys.C, app.keys.ACTION_PRESS, mods)
        app.render_frame()
        assert imgui.get_io().key_super
    finally:
        mods.super = False
        app.on_key_event(Keys.C, app.keys.ACTION_RELEASE, mods)
        app.render_frame()
    assert not imgui.get_io().key_super


def test_every_f_key_shortcut_has_a_second_key():
    # macOS keeps F11 (show the desktop), F1 (brightness) and F5 for itself.
    f_actions = {s.action for s in keys.SHORTCUTS if s.key.startswith("F") and s.key[1:].isdigit()}
    assert f_actions == {"fullscreen", "key_help", "present_start", "present_here"}
    for action in f_actions:
        others = [s for s in keys.SHORTCUTS if s.action == action
                  and not (s.key.startswith("F") and s.key[1:].isdigit())]
        assert others, action


def test_ctrl_f_is_fullscreen(app_factory):
    app = app_factory("--demo", "material")
    press(app, Keys.F, ctrl=True)
    assert app.fullscreen
    press(app, Keys.F, ctrl=True)
    assert not app.fullscreen


def test_menus_and_help_say_cmd_on_macos(monkeypatch):
    monkeypatch.setattr(keys, "command_is_ctrl", lambda platform=None: True)
    rows = dict(keys.help_rows("material"))
    assert "Cmd Z" in rows and not any("Ctrl" in k for k in rows)
    assert keys.label("undo", "material") == "Cmd Z"
    monkeypatch.setattr(keys, "command_is_ctrl", lambda platform=None: False)
    assert keys.label("undo", "material") == "Ctrl Z"


def test_the_table_is_one_per_key_and_modifiers():
    seen = {}
    for s in keys.SHORTCUTS:
        if not s.key:
            continue
        # a key without Shift in the table also answers with Shift held, unless a row with
        # Shift comes first (Shift F5 before F5)
        k = (s.key, s.ctrl, s.shift, s.demo, s.lesson)
        assert k not in seen or seen[k] == s.action, (s, seen.get(k))
        seen[k] = s.action
    for s in keys.SHORTCUTS:
        if s.key and s.shift and not s.ctrl:
            plain = [t for t in keys.SHORTCUTS if t.key == s.key and not t.shift and not t.ctrl]
            assert all(keys.SHORTCUTS.index(t) > keys.SHORTCUTS.index(s) for t in plain), s
