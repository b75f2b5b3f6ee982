"""A lesson's steps and presentation mode: what the lecturer's keys do to the state (pure).

The lesson and the step shown are the state's (:attr:`AppState.lesson`, :attr:`AppState.step`),
presentation mode's black screen, typed step number and notes are
:class:`~pv112demo.ui.presentation.Presentation` (:attr:`AppState.presentation`); these are
the actions on them, each taking the state, as :mod:`pv112demo.ui.gestures` does. A step is
shown as a whole: its scene, layout, probe, comparison and lab exercise, with a fresh undo
history. The window's side (fullscreen with F5) is :mod:`pv112demo.ui.actions`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pv112demo.i18n import _
from pv112demo.ui import keys

if TYPE_CHECKING:
    from pv112demo.ui.state import AppState


def show_step(state: AppState, k: int) -> None:
    """Show step ``k`` of the lesson (-1: the last; clamped): its scene, layout and probe.

    The scene becomes what ``r`` restores; whatever was moved in the step before is let
    go, as is a comparison, a probe or an edit in progress.
    """
    if state.lesson is None:
        state.message = _("no lesson (start one with --lesson pv112-05)")
        return
    count = len(state.lesson.steps)
    state.step = k = min(max(k + count if k < 0 else k, 0), count - 1)
    state.presentation.black = False
    state.presentation.jump = ""
    state.message = ""  # what the step before said is not about this one
    step = state.lesson.steps[k]
    table = step.table
    state.scene, state.initial = step.scene.copy(), step.scene.copy()
    state.demo, state.light_index = step.demo, 0
    state.set_page(table.page)  # the panel's tab too: an open tab would set the page back
    if state.demo == "position":
        state.select_tab = "light"  # Light Positioning has one page: the light's
    state.held = state.editing = state.edit_text = None
    state.smooth_mode = "gouraud" if state.scene.shading.mode == "flat" else \
        state.scene.shading.mode
    state.leave_probe_mode()
    state.lab.drop()
    state.lab.code = table.code
    state.probe.on = table.explain or table.probe is not None
    state.probe.fraction = table.probe
    state.show_panel = table.panel
    # A new step starts a new history: Ctrl Z undoes what was moved in this step, it does
    # not bring back the step before (Page Up does).
    state.history.restart(None)
    state.comparison.set(state, step.compare_in(state.lang))
    if step.exercise is not None:  # a live lab step: the exercise's template, its battery
        state.lab.open_named(state, step.exercise)
    state.history.restart(state.scene)


def step_by(state: AppState, delta: int) -> None:
    """Page Down / Space (+1), Page Up / Backspace (-1): the next or previous step."""
    if state.lesson is None or 0 <= state.step + delta < len(state.lesson.steps):
        show_step(state, state.step + delta)
    else:
        state.presentation.black = False
        state.message = _("the lesson's last step") if delta > 0 else \
            _("the lesson's first step")


def jump(state: AppState) -> None:
    """Enter in a lesson: the step whose number was typed (digits: :func:`jump_digit`)."""
    n = state.presentation.take_jump()
    if state.lesson is None or n is None:
        return
    count = len(state.lesson.steps)
    if 1 <= n <= count:
        show_step(state, n - 1)
    else:
        state.message = _("no step {n}: the lesson has steps 1 to {count}").format(
            n=n, count=count)


def jump_digit(state: AppState, digit: str) -> None:
    """A digit typed in a lesson: the number of the step Enter goes to."""
    state.presentation.type_digit(digit)


# -- presenting ------------------------------------------------------------------------------

def present(state: AppState, from_start: bool) -> None:
    """F5 (``from_start``: a lesson's first step) or Shift F5 (this step): present."""
    state.presentation.start()
    if state.lesson is not None and from_start:
        show_step(state, 0)
    state.message = _("presenting: {quit} quits, {help} shows the keys").format(
        quit=keys.label("quit", state.demo), help=keys.label("key_help", state.demo))


def stop_presenting(state: AppState) -> None:
    """Esc without a lesson: the interface's own sizes again."""
    state.presentation.stop()
    state.message = _("presentation mode off ({key} starts it)").format(
        key=keys.label("present_start", state.demo))


def blackout(state: AppState) -> None:
    """B or ".": a black screen, or back from it."""
    state.presentation.black = not state.presentation.black


def toggle_notes(state: AppState) -> None:
    """Ctrl N: the step's presenter notes, or not."""
    p = state.presentation
    p.notes = not p.notes
    if p.notes and (state.lesson is None or not state.lesson.steps[state.step].notes(
            state.lang)):
        state.message = _("this step has no presenter notes ([step] notes in its file)")
