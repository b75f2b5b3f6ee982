"""The window's keyboard shortcuts: one table that dispatch, menus and the key help read.

A shortcut names a key (moderngl-window's ``Keys`` attribute), the modifiers held with it and an
action (a name that :class:`pv112demo.ui.app.TutorApp` provides in its action table); ``demo``
limits it to one tutor, where the tutors give the same key different meanings (``s``), and
``lesson`` to a lesson or to the window without one (in a lesson the digits type a step's
number, elsewhere they switch the terms). A few actions answer a typed character instead of a
key (``?``: its key differs between keyboard layouts, the character does not; the digits).

In front of a class (:mod:`pv112demo.ui.presentation`) the keys are those a presentation
remote sends: Page Down / Page Up and the arrows step, B and "." black the screen, F5 starts
from the first step and Shift F5 from this one, and Esc (its start/stop button sends it) never
quits during a lesson; Ctrl Q quits.

Keys are the characters on them, not their places: glfw's key tokens on Windows and macOS are
the places of a US keyboard (a Czech QWERTZ keyboard's Z is where US has Y), so a pressed key
is first translated by the character glfw names it (:func:`translate`, as Dear ImGui's own glfw
backend does with ``glfwGetKeyName``). On macOS Cmd is Ctrl (:func:`command_is_ctrl`: menus and
the help say "Cmd"), and every F-key shortcut, which macOS keeps for itself (F11 shows the
desktop, F1 dims the screen), has a second key.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from pv112demo.i18n import N_, _


@dataclass(frozen=True)
class Shortcut:
    """One key and what it does.

    Attributes:
        key: The ``Keys`` attribute name ("R", "ESCAPE", "F1"), or "" for a character.
        label: How menus and the help print the key ("r", "Esc", "Ctrl Z").
        action: The action's name in the app's action table.
        help: What it does, for the key help (English; translated where shown).
        demo: "material" or "position" when only that tutor has it, else None.
        ctrl: Whether Ctrl is held with it (a key without Ctrl does not fire with Ctrl held).
        shift: Whether Shift is held too (Ctrl Z undoes, Ctrl Shift Z redoes; Shift F5). A
            key without Ctrl and without ``shift`` ignores Shift (a shortcut with it comes
            first in the table).
        char: The typed characters that run it ("?", or every digit), for a shortcut with
            no key; the action is given the character.
        lesson: True: only in a lesson; False: only without one; None: always.
    """

    key: str
    label: str
    action: str
    help: str
    demo: str | None = None
    ctrl: bool = False
    shift: bool = False
    char: str = ""
    lesson: bool | None = None


SHORTCUTS: tuple[Shortcut, ...] = (
    Shortcut("R", "r", "reset",
             N_("reset to the start-up values (in a lesson: restore the step)")),
    Shortcut("S", "s", "swap", N_("swap gluLookAt and glLightfv (the light's space)"),
             "position"),
    Shortcut("S", "s", "page_spot", N_("spotlight & attenuation page"), "material"),
    Shortcut("M", "m", "page_material", N_("material page"), "material"),
    Shortcut("L", "l", "page_lmodel", N_("light model page"), "material"),
    Shortcut("P", "p", "toggle_panel", N_("hide or show the panel")),
    Shortcut("F", "f", "flat_smooth", N_("flat (face normals) or smooth (vertex normals)")),
    Shortcut("N", "n", "cycle_normals", N_("draw no / face / vertex / both normals")),
    Shortcut("W", "w", "cycle_weighting",
             N_("vertex normals: average, area or angle weighted")),
    Shortcut("I", "i", "probe", N_("probe mode: click the screen view to explain a pixel")),
    Shortcut("V", "v", "frame_world", N_("frame the world view: the eye, the model, every "
                                         "light")),
    Shortcut("C", "c", "code_form", N_("the command window: the 1997 calls or modern OpenGL "
                                       "(buffers, uniforms, the shader)")),
    Shortcut("L", "Ctrl L", "lab", N_("the shader lab: write the lighting in GLSL (again: "
                                      "back to the tutor)"), ctrl=True),
    Shortcut("S", "Ctrl S", "save", N_("the shader lab: save your shader"), ctrl=True),
    # Without a lesson the digits switch the terms; in one they type a step's number (the
    # Explain window's boxes switch the terms there).
    Shortcut("NUMBER_1", "1", "term_emission", N_("emission on/off"), lesson=False),
    Shortcut("NUMBER_2", "2", "term_global_ambient", N_("global ambient on/off"), lesson=False),
    Shortcut("NUMBER_3", "3", "term_ambient", N_("lights' ambient on/off"), lesson=False),
    Shortcut("NUMBER_4", "4", "term_diffuse", N_("diffuse on/off"), lesson=False),
    Shortcut("NUMBER_5", "5", "term_specular", N_("specular on/off"), lesson=False),
    Shortcut("Z", "Ctrl Z", "undo", N_("undo the last change of the scene"), ctrl=True),
    Shortcut("Z", "Ctrl Shift Z", "redo", N_("redo what was undone"), ctrl=True, shift=True),
    Shortcut("Y", "Ctrl Y", "redo", N_("redo what was undone"), ctrl=True),
    Shortcut("EQUAL", "Ctrl +", "zoom_in", N_("larger interface"), ctrl=True),
    Shortcut("EQUAL", "Ctrl +", "zoom_in", N_("larger interface"), ctrl=True, shift=True),
    # A Czech keyboard has "+" on the key of US "1" and "-" on that of US "/" (glfw names
    # keys by their US places): Ctrl and either key zooms as a Czech user expects.
    Shortcut("NUMBER_1", "Ctrl +", "zoom_in", N_("larger interface"), ctrl=True),
    Shortcut("MINUS", "Ctrl -", "zoom_out", N_("smaller interface"), ctrl=True),
    Shortcut("NUMBER_0", "Ctrl 0", "zoom_reset", N_("interface at its normal size"),
             ctrl=True),
    Shortcut("NUMPAD_0", "Ctrl 0", "zoom_reset", N_("interface at its normal size"),
             ctrl=True),
    Shortcut("F11", "F11", "fullscreen", N_("fullscreen on/off")),
    # macOS keeps F11 (show the desktop) and F1 (brightness) for itself: a second key each.
    Shortcut("F", "Ctrl F", "fullscreen", N_("fullscreen on/off"), ctrl=True),
    Shortcut("F1", "F1", "key_help", N_("show or hide this key help")),
    Shortcut("", "?", "key_help", N_("show or hide this key help"), char="?"),
    Shortcut("ESCAPE", "Esc", "escape",
             N_("close the key help, leave probe mode; without a lesson: stop presenting, "
                "else quit (asks first); in a lesson it never quits")),
    Shortcut("Q", "Ctrl Q", "quit", N_("quit at once"), ctrl=True),
    # A lesson's steps: presentation remotes send Page Down / Page Up or the arrows (some
    # Space, Backspace), B or "." for a black screen, F5 / Shift F5 for "start" (macOS keeps
    # the F-keys: Ctrl Shift Enter and Ctrl Enter, PowerPoint's there).
    Shortcut("PAGE_DOWN", "PgDn", "step_next", N_("the lesson's next step")),
    Shortcut("RIGHT", "Right", "step_next", N_("the lesson's next step"), lesson=True),
    Shortcut("DOWN", "Down", "step_next", N_("the lesson's next step"), lesson=True),
    Shortcut("SPACE", "Space", "step_next", N_("the lesson's next step")),
    Shortcut("PAGE_UP", "PgUp", "step_previous", N_("the lesson's previous step")),
    Shortcut("LEFT", "Left", "step_previous", N_("the lesson's previous step"), lesson=True),
    Shortcut("UP", "Up", "step_previous", N_("the lesson's previous step"), lesson=True),
    Shortcut("BACKSPACE", "Backspace", "step_previous", N_("the lesson's previous step")),
    Shortcut("HOME", "Home", "step_first", N_("the lesson's first step")),
    Shortcut("END", "End", "step_last", N_("the lesson's last step")),
    Shortcut("", "0..9", "jump_digit", N_("type a step's number (then Enter goes there)"),
             char="0123456789", lesson=True),
    Shortcut("ENTER", "Enter", "jump_go", N_("go to the step whose number was typed"),
             lesson=True),
    Shortcut("B", "b", "blackout", N_("black screen on/off (the room looks at you)")),
    Shortcut("PERIOD", ".", "blackout", N_("black screen on/off (the room looks at you)")),
    Shortcut("F5", "Shift F5", "present_here", N_("present from this step"), shift=True),
    Shortcut("F5", "F5", "present_start",
             N_("present: fullscreen, text for the back of the hall (a lesson: from step 1)")),
    Shortcut("ENTER", "Ctrl Enter", "present_here", N_("present from this step"), ctrl=True),
    Shortcut("ENTER", "Ctrl Shift Enter", "present_start",
             N_("present: fullscreen, text for the back of the hall (a lesson: from step 1)"),
             ctrl=True, shift=True),
    Shortcut("N", "Ctrl N", "notes", N_("the step's presenter notes on/off"), ctrl=True),
)


#: The keys whose character decides (letters, digits, punctuation; never the keypad), by the
#: character a US keyboard has on them: glfwGetKeyName's answer picks the one pressed.
CHARACTER_KEYS = {**{c: c.upper() for c in "abcdefghijklmnopqrstuvwxyz"},
                  **{str(d): f"NUMBER_{d}" for d in range(10)},
                  "'": "APOSTROPHE", ",": "COMMA", "-": "MINUS", ".": "PERIOD", "/": "SLASH",
                  ";": "SEMICOLON", "=": "EQUAL", "[": "LEFT_BRACKET", "\\": "BACKSLASH",
                  "]": "RIGHT_BRACKET", "`": "GRAVE_ACCENT"}


def translate(key: Any, keys: Any, key_name: Callable[[Any], str | None] | None) -> Any:
    """The key token of the character on the pressed key (Dear ImGui's glfw backend's rule).

    Args:
        key: The token glfw reported (a US keyboard's place).
        keys: The window's ``Keys`` namespace.
        key_name: glfw's name of a key token (``glfw.get_key_name(key, 0)``: the character
            the layout in use puts there), or None where the window has none (headless).

    Returns:
        The token of the US key with that character; ``key`` itself for keys that are not
        characters, for characters no US key has ("ě", "+") and without ``key_name``.
    """
    if key_name is None:
        return key
    printable = {getattr(keys, name, None) for name in CHARACTER_KEYS.values()}
    if key not in printable:
        return key
    name = key_name(key)
    if not name or len(name) != 1:
        return key
    target = CHARACTER_KEYS.get(name.lower())
    code = getattr(keys, target, None) if target is not None else None
    return key if code is None else code


def command_is_ctrl(platform: str | None = None) -> bool:
    """Whether Cmd (glfw's super modifier) does what Ctrl does: on macOS."""
    return (platform or sys.platform) == "darwin"


#: Keys whose labels are words of the interface's language (the arrows).
WORD_LABELS = (N_("Right"), N_("Left"), N_("Up"), N_("Down"))


def display(text: str, platform: str | None = None) -> str:
    """A key's label as this system's keyboard says it ("Ctrl Z" is "Cmd Z" on macOS).

    The arrows' are words, in the interface's language ("Right" is "šipka vpravo").
    """
    if text in WORD_LABELS:
        return _(text)
    return text.replace("Ctrl", "Cmd") if command_is_ctrl(platform) else text


def shortcuts(demo: str, lesson: bool | None = None) -> list[Shortcut]:
    """The shortcuts of one tutor, in table order.

    ``lesson``: True or False, only those of a window with or without a lesson; None: all.
    """
    return [s for s in SHORTCUTS if s.demo in (None, demo)
            and (lesson is None or s.lesson in (None, lesson))]


def find(key: Any, keys: Any, demo: str, ctrl: bool = False,
         shift: bool = False, lesson: bool = False) -> Shortcut | None:
    """The shortcut for a pressed key code (``keys`` is the window's ``Keys`` class).

    Args:
        key: The key code pressed.
        keys: The window's ``Keys`` namespace.
        demo: The tutor shown.
        ctrl: Whether Ctrl is held.
        shift: Whether Shift is held.
        lesson: Whether a lesson is shown.
    """
    for s in shortcuts(demo, lesson):
        if not s.key or getattr(keys, s.key, None) != key or s.ctrl != ctrl:
            continue
        if (s.ctrl or s.shift) and s.shift != shift:
            continue
        return s
    return None


def find_char(char: str, demo: str, lesson: bool = False) -> Shortcut | None:
    """The shortcut for a typed character ("?", a digit in a lesson), if any."""
    return next((s for s in shortcuts(demo, lesson) if s.char and char and char in s.char),
                None)


def label(action: str, demo: str, lesson: bool | None = None) -> str:
    """The key of an action, for a menu ("" when it has none)."""
    return display(next((s.label for s in shortcuts(demo, lesson) if s.action == action), ""))


def help_rows(demo: str, lesson: bool | None = None) -> list[tuple[str, str]]:
    """(keys, what they do) of every action of the tutor, translated, one row per action.

    Keys that do the same (F1 and ?, Ctrl Shift Z and Ctrl Y) share a row. ``lesson``: the
    keys of a window with (True) or without (False) a lesson; None: every key.
    """
    rows: dict[str, tuple[list[str], str]] = {}
    for s in shortcuts(demo, lesson):
        labels, what = rows.setdefault(s.action, ([], _(s.help)))
        if display(s.label) not in labels:
            labels.append(display(s.label))
    return [(", ".join(labels), what) for labels, what in rows.values()]


def help_text(demo: str, lesson: bool | None = None) -> str:
    """Every key of the tutor, one clause each: "r reset to the start-up values, ..."."""
    return _("Keys:") + " " + ", ".join(f"{k} {what}" for k, what in help_rows(demo, lesson)) \
        + "."
