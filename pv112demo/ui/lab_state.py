"""The shader lab's part of the state: one field, :attr:`AppState.lab` (pure, no GL).

It holds what the lab layout shows (the exercise, the battery's scene, the student's
document, the probed pixel) and the command window's form (the 1997 calls or the same scene as
modern OpenGL). The lab's GL side, the student's program, its pictures and the editor, is
:class:`pv112demo.ui.lab_panel.LabSession`, which reads and updates this.

The exercises' modules load only when the lab opens (:meth:`LabState.open`): the window starts
without them.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from pv112demo.commands import CODE_FORMS
from pv112demo.i18n import N_, _

if TYPE_CHECKING:
    from pv112demo.lab.document import LabDocument
    from pv112demo.lab.exercises import Exercise
    from pv112demo.scene import Scene
    from pv112demo.ui.state import AppState

__all__ = ["CODE_FORMS", "LAB_VIEWS", "LabState", "lab_scene"]

CODE_FORM_NAMES = {"1997": N_("1997: fixed-function GL"), "modern": N_("modern OpenGL")}
#: The lab's three views, in order.
LAB_VIEWS = ("yours", "reference", "difference")


@dataclass
class LabState:
    """The shader lab and the command window's form.

    Attributes:
        code: The command window's form: "1997" (the tutors' fixed-function calls) or
            "modern" (buffers, attributes, uniforms and the shader the app compiled).
        exercise: The exercise open in the lab layout, or None (the lab is closed).
        scene_index: The battery's scene shown (its scene is ``state.scene``, which the
            sliders change).
        document: The student's shader as the editor holds it.
        documents: Each exercise's document while the lab shows another (coming back keeps
            the edits of a file-less template).
        probe: The probed pixel of the lab's views (column, row from the top, in the views'
            pixels), or None.
        layout_before: The layout the lab was opened from (closing goes back to it).
        scene_before: The scene it was opened on (closing brings it back).
        panel_before: Whether the panel was shown (the lab hides it; closing shows it again).
    """

    code: str = "1997"
    exercise: Exercise | None = None
    scene_index: int = 0
    document: LabDocument | None = None
    documents: dict[str, LabDocument] = field(default_factory=dict, repr=False)
    probe: tuple[int, int] | None = None
    layout_before: str = "tutor"
    scene_before: Scene | None = field(default=None, repr=False)
    panel_before: bool = True

    @property
    def is_open(self) -> bool:
        """Whether the lab layout shows an exercise."""
        return self.exercise is not None

    def toggle_code(self, state: AppState) -> None:
        """The command window's other form (1997 <-> modern)."""
        self.code = "modern" if self.code == "1997" else "1997"
        state.message = _("the command window: {form}").format(
            form=_(CODE_FORM_NAMES[self.code]))

    def open(self, state: AppState, exercise: Exercise, document: LabDocument | None = None,
             scene_index: int = 0) -> None:
        """Show ``exercise`` in the lab layout, its battery's scene ``scene_index``.

        ``document``: the student's file; None: the document the lab had for this exercise,
        else its template.
        """
        from pv112demo.lab.document import LabDocument

        if self.exercise is not None and self.document is not None:
            self.documents[self.exercise.name] = self.document
        if not self.is_open:
            self.layout_before = state.layout if state.layout != "lab" else "tutor"
            self.scene_before = state.scene.copy()
            # the editor wants the width: the sliders are a key away (p), the exercise's
            # numbers are in the lab's own window
            self.panel_before, state.show_panel = state.show_panel, False
        if document is None:
            document = self.documents.get(exercise.name)
        if document is None:
            _name, text = exercise.templates[exercise.writes[0]]
            document = LabDocument.of_text(text)
        self.exercise = exercise
        self.document = document
        self.probe = None
        state.layout = "lab"
        state.leave_probe_mode()
        self.show_scene(state, scene_index)

    def open_named(self, state: AppState, name: str, document: LabDocument | None = None) -> bool:
        """:meth:`open` the exercise called ``name`` (one of the app's, or a folder).

        Returns:
            Whether it opened (else the status line says why, in one line).
        """
        from pv112demo.lab.exercises import ExerciseError, load_exercise

        try:
            exercise = load_exercise(name)
        except ExerciseError as e:
            state.message = str(e)
            return False
        self.open(state, exercise, document)
        return True

    def close(self, state: AppState) -> None:
        """Back to the layout the lab was opened from (the edits are kept for next time)."""
        if self.exercise is None:
            return
        if self.document is not None:
            self.documents[self.exercise.name] = self.document
        self.exercise = None
        self.probe = None
        state.layout = self.layout_before
        state.show_panel = self.panel_before
        state.leave_probe_mode()
        state.scene = (self.scene_before or state.initial).copy()
        state.history.restart(None)
        state.changed()
        state.history.restart(state.scene)

    def drop(self) -> None:
        """Close the lab for a lesson's next step (which sets the layout and scene itself)."""
        if self.exercise is not None and self.document is not None:
            self.documents[self.exercise.name] = self.document
        self.exercise = None
        self.probe = None

    def battery_scene(self, k: int) -> Scene:
        """The battery's scene ``k`` (clamped), a copy."""
        scenes = self.exercise.scenes
        return scenes[min(max(k, 0), len(scenes) - 1)].scene.copy()

    def show_scene(self, state: AppState, k: int) -> None:
        """The battery's scene ``k`` in the lab's views (and what ``r`` restores there)."""
        count = len(self.exercise.scenes)
        self.scene_index = min(max(k, 0), count - 1)
        scene = self.battery_scene(self.scene_index)
        state.scene = scene.copy()
        state.light_index = 0
        state.held = state.editing = state.edit_text = None
        state.history.restart(None)
        state.changed()
        state.history.restart(state.scene)

    def reset(self, state: AppState) -> None:
        """``r`` in the lab: the battery's scene as it was (the text is the student's)."""
        self.show_scene(state, self.scene_index)
        state.message = _("the scene restored (the shader is yours: the editor's undo)")

    def stage(self) -> str:
        """The stage the editor's text is (the exercise's first the student writes)."""
        from pv112demo.lab.document import stage_of

        doc = self.document
        return stage_of(doc.path if doc is not None else None, self.exercise.writes[0])


def lab_scene(exercise: Exercise, scene: Scene) -> tuple[Scene, str]:
    """The scene as the lab draws it for ``exercise``, and what had to change ("" if nothing).

    The lab lights the mesh (no exact surface), the eye at the origin of eye space, with as
    many lights as the exercise's uniforms have (the first ones enabled; a missing one is a
    black light), and the exercise's shading mode (a Gouraud exercise per vertex).
    """
    from pv112demo.lab.exercises import lab_view
    from pv112demo.scene import Light

    out = lab_view(scene)
    notes = []
    lights = [light for light in out.lights if light.enabled]
    if len(lights) > exercise.lights:
        notes.append(_("the exercise has {n} light(s): the first are drawn").format(
            n=exercise.lights))
    lights = lights[:exercise.lights]
    while len(lights) < exercise.lights:
        lights.append(Light(diffuse=(0.0, 0.0, 0.0, 1.0), specular=(0.0, 0.0, 0.0, 1.0)))
    out.lights = lights
    mode = exercise.scenes[0].scene.shading.mode
    if out.shading.mode != mode:
        notes.append(_("the exercise lights {mode}").format(mode=mode))
        out.shading = dataclasses.replace(out.shading, mode=mode)
    model = out.model
    if model.path is not None or model.normal_matrix != "inverse_transpose" \
            or any(s < 0 for s in model.scale):
        base = exercise.scenes[0].scene.model
        notes.append(_("the lab draws its own shapes, normal matrix and positive scales"))
        out.model = dataclasses.replace(model, path=None, shape=model.shape if model.path is None
                                        else base.shape, normal_matrix="inverse_transpose",
                                        scale=tuple(abs(s) for s in model.scale))
    return out, "; ".join(notes)
