"""The app's one state object and the actions that change it.

No ImGui here, so it is tested without a window. The UI edits ``state.scene``; the views
read it. Every change of the scene goes through :meth:`AppState.changed`, which also keeps the
undo history (one drag, from press to release, is one step).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

from pv112demo import fields, i18n
from pv112demo.commands import COMMAND_PAGES, Cell, CommandText
from pv112demo.i18n import N_, _
from pv112demo.lessons import Lesson
from pv112demo.materials import presets
from pv112demo.scene import (
    MAX_LIGHTS,
    SHOW_NORMALS,
    TERMS,
    VERTEX_WEIGHTS,
    Light,
    Material,
    Scene,
    camera_problem,
)
from pv112demo.ui import lecture
from pv112demo.ui.compare_session import CompareSession
from pv112demo.ui.frame import Frame
from pv112demo.ui.history import History
from pv112demo.ui.lab_state import LabState
from pv112demo.ui.presentation import Presentation
from pv112demo.ui.probe_state import ProbeState

#: The smallest and largest scale of the whole interface (``--ui-scale``, the panel).
UI_SCALE_RANGE = (0.5, 4.0)
#: The scales Ctrl + and Ctrl - step through (a browser's zoom steps).
UI_SCALE_STEPS = (0.5, 0.67, 0.75, 0.8, 0.9, 1.0, 1.1, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0)
#: The vertex weightings by name (the scene's values are the file's words).
WEIGHTING_NAMES = {"average": N_("average"), "area": N_("area"), "angle": N_("angle")}
#: The panel page that the Light & Material pages (m, s, l) bring to the front.
PAGE_TABS = {"material": "material", "spot": "spot", "lmodel": "light"}
#: What each vertex weighting means, for the status line (slide 3 is "average").
WEIGHTING_WORDS = {
    "average": N_("the lecture's plain average: every face counts once"),
    "area": N_("area-weighted: each face counts by its area"),
    "angle": N_("angle-weighted: each face counts by its angle at the vertex (trimesh's)"),
}


@dataclass
class Held:
    """The command-window cell being dragged: where the drag began."""

    key: str
    start_value: float
    start_y: float


@dataclass
class AppState:
    """Everything the window shows, in one place.

    Attributes:
        scene: The scene being edited (the only thing the views read).
        initial: What ``r`` resets to (the demo's or the file's start-up scene).
        demo: "material" (Light & Material) or "position" (Light Positioning).
        page: The Light & Material command window's page ("material", "spot", "lmodel").
        light_index: The light the command window and the light panel edit.
        ui_scale: Scale of the whole interface (projectors).
        held: The cell being dragged, if any.
        editing: The key of the cell being typed into (after a double-click), if any.
        edit_text: What has been typed into it so far.
        message: A one-line status (saved files, refused values).
        scene_path: The file the scene came from, if any (save suggests it).
        version: Bumped on every change of the scene: views re-render only when it moves.
        show_panel: Whether the panel of sliders is shown (``p``).
        material_side: Which material the panel edits ("material" or "back_material").
        select_tab: A panel tab to bring to the front on the next frame (keys m / s / l).
        layout: The layout shown (a key of :data:`pv112demo.ui.windows.LAYOUTS`): "tutor"
            (the tutors' views and command window), "compare" (one screen view per value
            of ``comparison.compare``, side by side) or "lab" (the shader lab: ``lab``).
        comparison: What the compare layout compares (``comparison.compare``, or None),
            the panel's typed comparison and the layout's panels
            (:class:`~pv112demo.ui.compare_session.CompareSession`).
        smooth_mode: The shading mode flat/smooth goes back to (the last one not flat).
        probe: The probe mode and the probed point (the Explain window).
        lesson: The lesson being taught, or None (its steps: :mod:`pv112demo.ui.lecture`).
        step: The index of the lesson's step shown (0 is the first).
        lang: The language of the interface, "cs" or "en" (:mod:`pv112demo.i18n`).
        show_key_help: Whether the key help is shown over the window (F1, ``?``).
        panel_page: The panel's page shown (:data:`pv112demo.ui.panels.PANEL_PAGES`).
        frame: What the frames drew: where (``frame.rects``), the mouse's hint, whether a
            drag needs relative motion.
        history: The undo history (one drag, from press to release, is one step).
        presentation: Presentation mode (on in a lesson, F5): the hall's text sizes, the
            black screen, a typed step number, the notes, the clock.
        lab: The shader lab (its exercise, the student's shader) and the command window's
            form (1997 or modern OpenGL).
    """

    scene: Scene
    initial: Scene
    demo: str = "material"
    page: str = "material"
    light_index: int = 0
    ui_scale: float = 1.0
    held: Held | None = None
    editing: str | None = None
    edit_text: str | None = None
    message: str = ""
    scene_path: Path | None = None
    version: int = 0
    show_panel: bool = True
    material_side: str = "material"
    select_tab: str | None = None
    layout: str = "tutor"
    comparison: CompareSession = field(default_factory=CompareSession)
    smooth_mode: str = "gouraud"
    probe: ProbeState = field(default_factory=ProbeState)
    lesson: Lesson | None = None
    step: int = 0
    lang: str = i18n.SOURCE
    show_key_help: bool = False
    panel_page: str = "light"
    frame: Frame = field(default_factory=Frame, repr=False, compare=False)
    history: History = field(default_factory=History, repr=False, compare=False)
    presentation: Presentation = field(default_factory=Presentation, repr=False,
                                       compare=False)
    _fresh_gesture: bool = field(default=False, repr=False, compare=False)
    lab: LabState = field(default_factory=LabState, repr=False, compare=False)
    _commands: tuple[tuple, CommandText] | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.history.restart(self.scene)

    @classmethod
    def create(cls, scene: Scene, demo: str, scene_path: Path | None = None,
               ui_scale: float = 1.0, lang: str | None = None) -> AppState:
        """A fresh state for a scene (copied: the caller's scene is never modified).

        ``lang`` None: the language in use (:func:`pv112demo.i18n.language`).
        """
        return cls(scene=scene.copy(), initial=scene.copy(), demo=demo, scene_path=scene_path,
                   ui_scale=ui_scale, lang=lang or i18n.language())

    # -- changes ------------------------------------------------------------------------------

    def changed(self) -> None:
        """Note that the scene changed (the views redraw); a step of the undo history.

        The scene as it was before is kept, once per gesture: while a mouse button is held
        (``gesture``), every change after the first belongs to the same step.
        """
        if self._fresh_gesture:
            # A new drag: what the status line said was about the one before. (Not at the
            # press: the line's going would move the panel under the mouse.)
            self._fresh_gesture = False
            self.message = ""
        self.version += 1
        self.history.record(self.scene)

    def _restore(self, scene: Scene) -> None:
        self.scene = scene.copy()  # the comparison's panels follow: the version moves
        self.held = None
        self.editing = None
        self.edit_text = None
        self.version += 1

    def undo(self) -> None:
        """Ctrl Z: the scene as it was before the last change."""
        self._step(True, _("nothing to undo"), _("undone ({n} more can be undone)"))

    def redo(self) -> None:
        """Ctrl Shift Z (or Ctrl Y): the change undone last, again."""
        self._step(False, _("nothing to redo"), _("redone ({n} more can be redone)"))

    def _step(self, back: bool, empty: str, done: str) -> None:
        scene = self.history.step(self.scene, back)
        if scene is None:
            self.message = empty
            return
        self._restore(scene)
        self.message = done.format(n=self.history.left(back))

    def set_lang(self, lang: str) -> None:
        """The interface in another language ("cs" or "en"), from the next frame on.

        The status line goes: it was in the language before.
        """
        i18n.use(lang)
        self.lang = lang
        self.message = ""

    def set_held(self, held: bool) -> None:
        """Whether a mouse button is held this frame (the window sets it every frame).

        A press starts a new gesture (one drag, one step of the undo history); its first
        change of the scene clears the status line (:meth:`changed`).
        """
        if held != self.history.gesture:
            self._fresh_gesture = held
        self.history.set_gesture(held)

    def set_ui_scale(self, scale: float) -> None:
        """Scale the whole interface (clamped to UI_SCALE_RANGE; NaN keeps the scale)."""
        low, high = UI_SCALE_RANGE
        if math.isnan(float(scale)):  # a typed "nan" compares false with either end
            return
        self.ui_scale = round(min(max(float(scale), low), high), 2)
        self.message = _("interface at {percent} %").format(percent=round(self.ui_scale * 100))

    def zoom_ui(self, steps: int) -> None:
        """Ctrl + (1) / Ctrl - (-1): the next larger or smaller step of UI_SCALE_STEPS."""
        if steps > 0:
            scale = next((s for s in UI_SCALE_STEPS if s > self.ui_scale + 1e-6),
                         UI_SCALE_STEPS[-1])
        else:
            scale = next((s for s in reversed(UI_SCALE_STEPS) if s < self.ui_scale - 1e-6),
                         UI_SCALE_STEPS[0])
        self.set_ui_scale(scale)

    def toggle_key_help(self) -> None:
        """F1 or ``?``: show or hide the key help."""
        self.show_key_help = not self.show_key_help

    def reset(self) -> None:
        """``r``: back to the start-up scene, page and light; in a lesson, the whole step.

        In the lab: the battery's scene (the shader stays the student's).
        """
        if self.lab.is_open:
            self.lab.reset(self)
            return
        if self.lesson is not None:
            lecture.show_step(self, self.step)
            self.message = _("the step restored")
            return
        self.scene = self.initial.copy()
        self.page = "material"
        self.light_index = 0
        self.held = None
        self.editing = None
        self.edit_text = None
        self.message = _("reset to the start-up values")
        self.changed()

    def set_page(self, page: str) -> None:
        """``m`` / ``s`` / ``l``: the Light & Material command window page."""
        if page not in COMMAND_PAGES:
            raise ValueError(f"page must be one of {COMMAND_PAGES}")
        self.page = page
        self.select_tab = PAGE_TABS[page]

    def swap(self) -> None:
        """Light Positioning's ``s``: put glLightfv before or after gluLookAt.

        The numbers stay; what changes is the space they are in (eye: the light moves with
        the viewer; world: it stays put), exactly as swapping two GL calls does.
        """
        i = self.current_light()
        if i is None:
            return
        light = self.scene.lights[i]
        space = "world" if light.space == "eye" else "eye"
        self.scene.lights[i] = dataclasses.replace(light, space=space)
        self.message = (_("glLightfv before gluLookAt: the light is in eye space (moves with "
                          "the viewer)") if space == "eye" else
                        _("glLightfv after gluLookAt: the light is fixed in the world"))
        self.changed()

    def current_light(self) -> int | None:
        """Index of the light being edited (clamped), or None without lights."""
        if not self.scene.lights:
            return None
        self.light_index = min(max(self.light_index, 0), len(self.scene.lights) - 1)
        return self.light_index

    def add_light(self) -> None:
        """Add a light (GL_LIGHT1..7): white, positional, from the upper right."""
        if len(self.scene.lights) >= MAX_LIGHTS:
            self.message = _("at most {n} lights (GL_LIGHT0..GL_LIGHT{last})").format(
                n=MAX_LIGHTS, last=MAX_LIGHTS - 1)
            return
        n = len(self.scene.lights)
        angle = math.radians(60 * n)
        self.scene.lights.append(Light(position=(2 * math.cos(angle), 2.0, 2 * math.sin(angle)
                                                 + 1.0, 1.0), diffuse=(0.6, 0.6, 0.6, 1.0),
                                       specular=(0.6, 0.6, 0.6, 1.0)))
        self.light_index = n
        self.changed()

    def remove_light(self, i: int) -> None:
        """Remove light i (the others move down: GL_LIGHTi+1 becomes GL_LIGHTi)."""
        if 0 <= i < len(self.scene.lights):
            del self.scene.lights[i]
            self.light_index = min(self.light_index, max(0, len(self.scene.lights) - 1))
            self.changed()

    def apply(self, cell: Cell, value: float) -> bool:
        """Set a cell's value (clamped) unless it would make the scene unusable.

        Returns:
            Whether the value was taken.
        """
        value = cell.clamp(value)
        old = cell.get(self.scene)
        if value == old:
            return True
        real = fields.info(cell.key).real
        if real is not None and not real.check(value):
            # a hole in the range (a scale of 0): the drag jumps over it on the next pixel
            self.message = _("{key} = {value}: not allowed ({allowed})").format(
                key=cell.key, value=f"{value:g}", allowed=real.allowed)
            return False
        camera = self.scene.camera
        cell.set(self.scene, value)
        problem = camera_problem(self.scene.camera)
        if problem is not None:
            self.scene.camera = camera
            self.message = _("{key} {problem}: not allowed ({allowed})").format(
                key=problem[0], problem=problem[2], allowed=problem[3])
            return False
        self.changed()
        return True

    def command_window_text(self) -> CommandText:
        """The command window's lines and texts (made once per scene version, page and form)."""
        key = (self.version, self.demo, self.page, self.light_index, i18n.language(),
               self.lab.code)
        if self._commands is None or self._commands[0] != key:
            if self.lab.code == "modern":
                from pv112demo.modern import modern_lines

                text = CommandText.of_lines(modern_lines(self.scene, self.demo, self.page,
                                                         self.light_index), self.scene)
            else:
                text = CommandText.of(self.scene, self.demo, self.page, self.light_index)
            self._commands = (key, text)
        return self._commands[1]

    # -- the normals lab (slides 2-5) ---------------------------------------------------------

    def change_model(self, **changes) -> None:
        """Replace some of the model's fields (a note of the change included)."""
        self.scene.model = dataclasses.replace(self.scene.model, **changes)
        self.changed()

    def cycle_weighting(self) -> None:
        """``w``: the vertex normals' weighting, average -> area -> angle -> average."""
        current = self.scene.model.normals
        k = VERTEX_WEIGHTS.index(current) + 1 if current in VERTEX_WEIGHTS else 0
        weighting = VERTEX_WEIGHTS[k % len(VERTEX_WEIGHTS)]
        self.change_model(normals=weighting)
        self.message = _("vertex normals: {how}").format(how=_(WEIGHTING_WORDS[weighting]))

    def cycle_show_normals(self) -> None:
        """``n``: which normals are drawn, none -> face -> vertex -> both -> none."""
        k = SHOW_NORMALS.index(self.scene.model.show_normals)
        self.change_model(show_normals=SHOW_NORMALS[(k + 1) % len(SHOW_NORMALS)])

    def toggle_flat_smooth(self) -> None:
        """``f``: face normals (flat, slide 2) or vertex normals (smooth, slide 3), one click.

        The drawn normals follow (face normals with flat, vertex normals with smooth, unless
        both are shown); smooth goes back to the mode that was on before flat.
        """
        shading = self.scene.shading
        flat = shading.mode != "flat"
        if flat:
            self.smooth_mode = shading.mode
        self.scene.shading = dataclasses.replace(shading,
                                                 mode="flat" if flat else self.smooth_mode)
        show = self.scene.model.show_normals
        if show != "both":
            show = "face" if flat else "vertex"
        self.change_model(show_normals=show)
        self.message = (_("flat: one normal per triangle, the cross product of two edges")
                        if flat else
                        _("smooth: one normal per vertex, from the faces around it"))

    def pick_vertex(self, vertex: int | None) -> None:
        """Draw the average, area and angle normals of ``vertex`` together (None: no pick)."""
        # The GPU modules load only when needed: the command line imports this module first.
        from pv112demo.gpu.normal_overlay import WEIGHTING_COLOR_NAMES

        self.change_model(picked_vertex=-1 if vertex is None else int(vertex))
        legend = ", ".join(f"{_(WEIGHTING_NAMES[w])} {_(WEIGHTING_COLOR_NAMES[w])}"
                           for w in VERTEX_WEIGHTS)
        self.message = (_("no vertex picked") if vertex is None else
                        _("vertex {k}'s normals: {legend}").format(k=vertex, legend=legend))

    # -- the probe and the terms ------------------------------------------------------------

    def toggle_probe_mode(self) -> None:
        """``i``: enter probe mode (a click explains a pixel), or leave it (the probe goes)."""
        if self.probe.on:
            self.leave_probe_mode()
        else:
            self.probe.on = True
            self.message = _("probe mode: click a point of the screen view (i or Esc leaves)")

    def leave_probe_mode(self) -> None:
        """Esc or ``i`` in probe mode: back to the tutor's views, without a probe."""
        self.probe.leave()
        self.message = ""

    def probe_at(self, pixel: tuple[int, int]) -> None:
        """Probe a screen-view pixel (column, row from the top) on the next frame."""
        self.probe.at(pixel)

    def toggle_term(self, term: str) -> None:
        """Keys 1..5: draw a term of the equation or leave it out (``[shading] terms``)."""
        from pv112demo.explain import TERM_LABELS  # the explanation loads when first wanted

        terms = set(self.scene.shading.terms) ^ {term}
        fields.assign(self.scene, "shading.terms", tuple(t for t in TERMS if t in terms))
        drawn = " + ".join(_(TERM_LABELS[t]) for t in TERMS if t in terms)
        self.message = (_("{term} on: drawing {terms}") if term in terms else
                        _("{term} off: drawing {terms}")).format(
            term=_(TERM_LABELS[term]), terms=drawn or _("no term (black)"))
        self.changed()

    def toggle_panel(self) -> None:
        """``p``: hide or show the panel."""
        self.show_panel = not self.show_panel

    def toggle_world_model(self) -> None:
        """The world view's "toggle model": draw the model there or only the gizmos."""
        wv = self.scene.world_view
        self.scene.world_view = dataclasses.replace(wv, show_model=not wv.show_model)
        self.changed()

    @staticmethod
    def material_presets() -> list[tuple[str, str]]:
        """(name, label) of every preset of the lecture's material table."""
        return [(name, p.label) for name, p in presets().items()]

    def set_material(self, preset: str) -> None:
        """The tutor's materials menu: the front material from a preset."""
        self.scene.material = Material.from_preset(preset)
        self.changed()
