"""What the window's keys, menus and buttons do: its action table, by name.

:data:`pv112demo.ui.keys.SHORTCUTS` names an action for each key; the menus and buttons run
the same names (``host.run``). Most edit the state; the few that need the window itself (Esc,
presentation mode's fullscreen, the shader lab's rooms) are the functions below, on the
window (:class:`pv112demo.ui.app.TutorApp`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from imgui_bundle import imgui

from pv112demo.commands import command_text, line_text
from pv112demo.i18n import _
from pv112demo.scene import TERMS
from pv112demo.ui import gestures, keys, lecture
from pv112demo.ui.layout import layout
from pv112demo.ui.views import per_fragment

if TYPE_CHECKING:
    from pv112demo.ui.app import TutorApp
    from pv112demo.ui.state import AppState

#: What a key does in a text being typed, not in the window (the lab's editor: its own undo).
TEXT_KEYS = ("undo", "redo", "escape")
#: glfw's codes of the keys only held with another (Shift, Ctrl, Alt, Super: left and right):
#: they do not answer the quit question. And the keypad's Enter (moderngl-window names none).
_MODIFIER_KEYS = range(340, 348)
KEYPAD_ENTER = 335


def window_actions(app: TutorApp) -> dict[str, Callable[..., None]]:
    """The window's actions by name (every key of the table has one: a test holds it)."""
    state = app.state
    return {
        "reset": state.reset,
        "swap": state.swap,
        "page_material": lambda: state.set_page("material"),
        "page_spot": lambda: state.set_page("spot"),
        "page_lmodel": lambda: state.set_page("lmodel"),
        "toggle_panel": state.toggle_panel,
        "flat_smooth": state.toggle_flat_smooth,
        "cycle_normals": state.cycle_show_normals,
        "cycle_weighting": state.cycle_weighting,
        "copy_code": lambda: copy_code(app),
        "quit": app.wnd.close,
        "probe": state.toggle_probe_mode,
        "escape": lambda: escape(app),
        "present_start": lambda: present(app, True),
        "present_here": lambda: present(app, False),
        "blackout": lambda: lecture.blackout(state),
        "jump_digit": lambda digit: lecture.jump_digit(state, digit),
        "jump_go": lambda: lecture.jump(state),
        "notes": lambda: lecture.toggle_notes(state),
        "step_next": lambda: lecture.step_by(state, 1),
        "step_previous": lambda: lecture.step_by(state, -1),
        "step_first": lambda: lecture.show_step(state, 0),
        "step_last": lambda: lecture.show_step(state, -1),
        "undo": state.undo,
        "redo": state.redo,
        "zoom_in": lambda: state.zoom_ui(1),
        "zoom_out": lambda: state.zoom_ui(-1),
        "zoom_reset": lambda: state.set_ui_scale(1.0),
        "fullscreen": app.toggle_fullscreen,
        "key_help": state.toggle_key_help,
        "frame_world": lambda: frame_world(app),
        "per_fragment": lambda: per_fragment(state),
        "code_form": lambda: state.lab.toggle_code(state),
        "lab": lambda: app.rooms.toggle_lab(state),
        "save": lambda: app.rooms.save(app),
        **{f"term_{t}": (lambda t=t: state.toggle_term(t)) for t in TERMS},
    }


def escape(app: TutorApp) -> None:
    """Esc: close what is open; never quit in a lesson; else ask once, then quit.

    In order: the quit question (a second Esc quits), the key help, the notes, a typed
    step number, the black screen, probe mode, the shader lab (outside a lesson); then,
    without a lesson, presentation mode; then, without a lesson, the question. A clicker's
    start/stop button sends Esc: in a lesson it never ends the window (Ctrl Q does).
    """
    st, p = app.state, app.state.presentation
    if p.confirm_quit:
        app.wnd.close()
    elif st.show_key_help:
        st.show_key_help = False
    elif p.notes:
        p.notes = False
    elif p.jump:
        p.jump = ""
    elif p.black:
        p.black = False
    elif st.probe.on:
        st.leave_probe_mode()
    elif st.lab.is_open and st.lesson is None:
        app.rooms.toggle_lab(st)
    elif st.lesson is not None:
        st.message = _("{esc} does not end a lesson: {quit} quits").format(
            esc=keys.label("escape", st.demo), quit=keys.label("quit", st.demo))
    elif p.on:
        stop_presenting(app)
    else:
        p.confirm_quit = True


def present(app: TutorApp, from_start: bool) -> None:
    """F5 / Shift F5: presentation mode, fullscreen (if it is not yet)."""
    p = app.state.presentation
    lecture.present(app.state, from_start)
    if not app.fullscreen:
        app.toggle_fullscreen()
        p.fullscreen_by_us = app.fullscreen
    app.wake()

def stop_presenting(app: TutorApp) -> None:
    """Esc while presenting without a lesson: the window as it was before F5."""
    p = app.state.presentation
    if p.fullscreen_by_us and app.fullscreen:
        app.toggle_fullscreen()
    p.fullscreen_by_us = False
    lecture.stop_presenting(app.state)


def code_text(state: AppState, exact: bool = False) -> str:
    """The command window's text (``exact``: every digit of every number), in its form."""
    if state.lab.code == "modern":
        return "\n".join(line_text(line, state.scene, exact)
                         for line in state.command_window_text().lines)
    return command_text(state.scene, state.demo, state.page, state.light_index, exact)


def copy_code(app: TutorApp) -> None:
    """Put the command window's text on the clipboard (the system's, with glfw).

    Every number with every digit: code that draws exactly this picture.
    """
    text = code_text(app.state, exact=True)
    imgui.set_clipboard_text(text)
    if app.wnd.name == "glfw":
        import glfw

        glfw.set_clipboard_string(app.wnd._window, text)  # noqa: SLF001
    app.state.message = _("the command window's text is on the clipboard")


def view_aspects(app: TutorApp) -> tuple[float, float]:
    """(world view, screen view) width / height, as laid out now."""
    st = app.state
    rects = st.frame.rects
    if "view.world" in rects and "view.screen" in rects:
        w, s = rects["view.world"], rects["view.screen"]
    else:
        r = layout(st.demo, *app.wnd.size, st.ui_scale, st.show_panel)
        w, s = r["world"], r["screen"]
    return w.w / max(w.h, 1.0), s.w / max(s.h, 1.0)


def frame_world(app: TutorApp) -> None:
    """``v``: the world view shows the eye, the model and every light."""
    gestures.frame_world(app.state, *view_aspects(app))
    app.state.message = _("world view: the eye, the model and every light in view")


def key_pressed(app: TutorApp, key: int, modifiers, wanted: bool) -> None:
    """A key pressed in the window (after ImGui saw it): the shortcut it is, if it is run.

    Args:
        app: The window.
        key: The key's code, translated to the character on it (:func:`keys.translate`).
        modifiers: moderngl-window's modifiers (ctrl, shift, super).
        wanted: Whether ImGui wants the keyboard (a field or the lab's editor being typed in).
    """
    if key == app.keys.ESCAPE and _menu_open(app):
        # Esc closes the menu, and only that (it used to quit the app as well). ImGui
        # closes it on Esc only with keyboard navigation, which the tutor leaves off.
        imgui.internal.close_popups_except_modals()
        return
    ctrl, shift = bool(modifiers.ctrl), bool(modifiers.shift)
    if keys.command_is_ctrl() and getattr(modifiers, "super", False):
        ctrl = True  # Cmd on macOS
    shortcut = keys.find(key, app.keys, app.state.demo, ctrl, shift,
                         app.state.lesson is not None)
    if app.state.presentation.confirm_quit:
        # The question takes the next key: Esc or Enter quits, any other stays.
        if key in (app.keys.ESCAPE, app.keys.ENTER, KEYPAD_ENTER) or (
                shortcut is not None and shortcut.action == "quit"):
            app.answer_quit(True)
        elif key not in _MODIFIER_KEYS:
            app.answer_quit(False)
        return
    if shortcut is None:
        return
    # Typing in a field keeps its keys, except Ctrl ones (undo, zoom) and Esc, F1, F11;
    # in a text editor (the lab's) also its undo and redo, and Esc.
    if (wanted or app.files.dialog.is_open) and not (
            ctrl or shortcut.action in ("fullscreen", "key_help")):
        return
    if imgui.get_io().want_text_input and shortcut.action in TEXT_KEYS:
        return
    app.run(shortcut.action)


def _menu_open(app: TutorApp) -> bool:
    """Whether a right-click menu or a picker is open (not the file dialog: a modal)."""
    app.contexts.use()
    return (imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id)
            and imgui.internal.get_top_most_popup_modal() is None)
