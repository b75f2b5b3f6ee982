"""The shader lab in the window: the student's editor, three live views, the task, the probe.

:class:`LabSession` is the lab's GL side, as :class:`~pv112demo.ui.explain_panel.ProbeSession`
is the probe's: it keeps the editor showing the state's document (``state.lab.document``),
compiles the text whenever it changed (:class:`pv112demo.lab.render.ProgramSlot`: the last
shader that compiled stays on screen while the text has errors, which the editor marks; an
unbounded loop is refused by the grader's check before anything is compiled, so a frame
never hangs), draws the battery's scene as the sliders left it with the student's program
and the core's reference (:func:`pv112demo.lab.grade.grade_scene`, at the views' size, every
time the scene, the program or the size changes: during a drag too), and grades the whole
battery (with the diagnosis) once the text has rested for :data:`BATTERY_DELAY`. The
student's file is watched (:class:`pv112demo.lab.document.LabDocument`): between frames
:meth:`LabSession.idle` looks at it when it is time and redraws only if it changed.

The plain panel functions draw the lab layout's windows (:mod:`pv112demo.ui.windows`):
:func:`editor_window`, :func:`lab_view_window` (yours, the reference, the difference with
its legend), :func:`exercise_window` (the task, the scene's numbers as the command window's
cells, the battery with pass or fail per scene, the diagnosis) and :func:`lab_explain_window`
(the probed pixel: the reference's terms beside yours).

``PV112DEMO_LAB_LOG`` (the real-window tests): a file the session rewrites, as one JSON object,
whenever what it shows changed (the views' numbers, the battery, a reload).
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import moderngl
import numpy as np
from imgui_bundle import imgui

from pv112demo.commands import XYZW, CommandText, Line, cell
from pv112demo.gpu.compile_log import Diagnostic
from pv112demo.gpu.programs import FeatureKey, ProgramCache, assemble_source, defines
from pv112demo.i18n import N_, _
from pv112demo.lab.document import LabDocument
from pv112demo.lab.exercises import BatteryScene, Exercise, packaged_exercises
from pv112demo.lab.grade import Grade, Pixel, SceneGrade, explain_pixel, grade, grade_scene
from pv112demo.lab.grade import term_label as grade_term_label
from pv112demo.lab.output import diagnosis_lines
from pv112demo.lab.render import LabRenderer, ProgramSlot
from pv112demo.lab.report import RAMP_TOP, difference_image, ramp_color
from pv112demo.lab.uniforms import spellings
from pv112demo.meshes import MeshError
from pv112demo.ui import keys
from pv112demo.ui.backend.imgui_renderer import ImguiRenderer, image
from pv112demo.ui.code_editor import CodeEditor
from pv112demo.ui.command_window import LARGE, _line
from pv112demo.ui.explain_panel import CLICK_SLOP
from pv112demo.ui.files import next_free
from pv112demo.ui.flow import next_on_line
from pv112demo.ui.host import Host
from pv112demo.ui.lab_state import LAB_VIEWS, lab_scene
from pv112demo.ui.layout import LAB_CAPTION_LINES, Rect
from pv112demo.ui.state import AppState
from pv112demo.ui.tooltips import tip

#: Seconds the text must rest before the whole battery is graded (a keystroke recompiles and
#: redraws the views at once; the battery and the diagnosis take a few hundred ms).
BATTERY_DELAY = 0.3
#: The views' names in their corners.
VIEW_TITLES = {"yours": N_("yours"), "reference": N_("the reference (the core)"),
               "difference": N_("difference")}
GREEN = imgui.ImVec4(0.35, 0.9, 0.45, 1.0)
RED = imgui.ImVec4(1.0, 0.4, 0.35, 1.0)
GREY = imgui.ImVec4(0.6, 0.6, 0.6, 1.0)
YELLOW = imgui.ImVec4(1.0, 0.85, 0.35, 1.0)
#: Scene fields behind the uniforms an exercise gives, by canonical name: (path, count).
UNIFORM_FIELDS = {
    "light.position": ("lights[{i}].position", 4),
    "light.position_world": ("lights[{i}].position", 4),
    "light.ambient_color": ("lights[{i}].ambient", 3),
    "light.diffuse_color": ("lights[{i}].diffuse", 3),
    "light.specular_color": ("lights[{i}].specular", 3),
    "light.attenuation": ("lights[{i}].attenuation", 3),
    "light.spot_direction": ("lights[{i}].spot_direction", 3),
    "light.spot_cutoff": ("lights[{i}].spot_cutoff", 1),
    "light.spot_exponent": ("lights[{i}].spot_exponent", 1),
    "material.ambient_color": ("material.ambient", 3),
    "material.diffuse_color": ("material.diffuse", 3),
    "material.specular_color": ("material.specular", 3),
    "material.emission_color": ("material.emission", 3),
    "material.shininess": ("material.shininess", 1),
    "back_material.ambient_color": ("back_material.ambient", 3),
    "back_material.diffuse_color": ("back_material.diffuse", 3),
    "back_material.specular_color": ("back_material.specular", 3),
    "back_material.emission_color": ("back_material.emission", 3),
    "back_material.shininess": ("back_material.shininess", 1),
    "global_ambient_color": ("light_model.ambient", 3),
}


@dataclass(frozen=True)
class SceneResult:
    """One scene of the battery as last graded."""

    name: str
    passed: bool
    max_error: float
    over: int


class _Picture:
    """A view's picture on the GPU: a colour texture (what ImGui shows), a depth texture.

    Duck-typed as :class:`pv112demo.gpu.views.RenderTarget` (``ctx``, ``fbo``, ``size``): the
    app's renderer draws the reference into it while a slider is dragged.
    """

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], dtype: str,
                 depth: bool) -> None:
        self.ctx = ctx
        self.size = size
        self.color = ctx.texture(size, 4, dtype=dtype)
        self.color.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.depth = ctx.depth_texture(size) if depth else None
        self.fbo = ctx.framebuffer([self.color], self.depth)
        self.texture_id = 0
        self.drawn = False

    def release(self) -> None:
        """Free the textures."""
        self.fbo.release()
        self.color.release()
        if self.depth is not None:
            self.depth.release()


#: The difference view drawn on the GPU as :func:`pv112demo.lab.report.difference_image`
#: draws it (the same ramp and colours, given as uniforms): the largest channel's difference
#: in 1/255 between the student's picture (8 bits) and the reference (unrounded).
_DIFFERENCE_VS = """#version 330
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
    gl_Position = vec4(p, 0.0, 1.0);
}
"""
_DIFFERENCE_FS = """#version 330
uniform sampler2D yours;
uniform sampler2D reference;
uniform sampler2D yours_depth;
uniform sampler2D reference_depth;
uniform float tolerance;
uniform float top;
uniform vec3 stops[5];
uniform vec3 not_drawn;
uniform vec3 stray;
out vec4 color;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    bool a = texelFetch(yours_depth, p, 0).r < 1.0;
    bool b = texelFetch(reference_depth, p, 0).r < 1.0;
    vec3 rgb;
    if (!a && !b) {
        rgb = not_drawn;
    } else if (a != b) {
        rgb = stray;
    } else {
        vec3 d = abs(texelFetch(yours, p, 0).rgb
                     - clamp(texelFetch(reference, p, 0).rgb, 0.0, 1.0)) * 255.0;
        float e = max(d.r, max(d.g, d.b));
        if (e <= tolerance) {
            rgb = vec3(0.0);
        } else if (e >= 255.0) {
            rgb = stray;
        } else {
            float t = clamp((log(e) - log(tolerance)) / (log(top) - log(tolerance)), 0.0, 1.0);
            float x = t * 4.0;
            int i = min(int(x), 3);
            rgb = mix(stops[i], stops[i + 1], x - float(i)) / 255.0;
        }
    }
    color = vec4(rgb, 1.0);
}
"""


class _LabPrograms(ProgramCache):
    """The app's programs as the lab's reference while a slider is dragged (``LAB_PREVIEW``).

    The normal is normalized per vertex as slide 23's vertex shader does (the app's shader sees
    the N a student's fragment shader sees), and pow(0, 0) is the driver's (the grader allows
    it either way).
    """

    def get(self, key: FeatureKey) -> moderngl.Program:
        """The program for ``key``, compiled on first use."""
        prog = self.programs.get(key)
        if prog is None:
            header = defines(key) + "#define LAB_PREVIEW\n"
            prog = self.ctx.program(vertex_shader=assemble_source("surface.vert", header).text,
                                    fragment_shader=assemble_source("surface.frag", header).text)
            self.programs[key] = prog
            self.compiles += 1
        return prog


class _DifferenceProgram:
    """Draws the difference view from the two pictures on the GPU."""

    def __init__(self, ctx: moderngl.Context) -> None:
        from pv112demo.lab.report import NOT_DRAWN, RAMP_COLORS, STRAY

        self.ctx = ctx
        self.program = ctx.program(vertex_shader=_DIFFERENCE_VS, fragment_shader=_DIFFERENCE_FS)
        self.vao = ctx.vertex_array(self.program, [])
        p = self.program
        p["stops"].write(np.asarray(RAMP_COLORS, dtype="f4").tobytes())
        p["not_drawn"].value = tuple(c / 255 for c in NOT_DRAWN)
        p["stray"].value = tuple(c / 255 for c in STRAY)
        p["top"].value = RAMP_TOP
        for unit, name in enumerate(("yours", "reference", "yours_depth", "reference_depth")):
            p[name].value = unit

    def draw(self, out: _Picture, yours: _Picture, ref: _Picture, tolerance: float) -> None:
        """``out`` = the difference of ``yours`` and ``ref``."""
        ctx = self.ctx
        self.program["tolerance"].value = tolerance
        for unit, texture in enumerate((yours.color, ref.color, yours.depth, ref.depth)):
            texture.use(unit)
        out.fbo.use()
        ctx.viewport = (0, 0, *out.size)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        self.vao.render(moderngl.TRIANGLES, vertices=3)

    def release(self) -> None:
        """Free the program."""
        self.vao.release()
        self.program.release()


class LabSession:
    """The lab's program, pictures and grades on the window's GL context.

    Attributes:
        lab: The lab's renderer (the grader's, on this context).
        slot: The student's program (the last that compiled) and the latest attempt.
        editor: The editor of the student's shader.
        graded: The scene shown, graded at the views' size (None before the first program).
        battery: The battery as last graded: its results, the grade (for the diagnosis).
        pixel: The probed pixel explained, or None.
        compiles: Programs compiled so far; renders: times the views were drawn; gradings:
            times the battery was graded (tests: nothing is redone idly).
        battery_delay: :data:`BATTERY_DELAY` (tests set 0).
    """

    def __init__(self, ctx: moderngl.Context, gui: ImguiRenderer,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.ctx = ctx
        self.gui = gui
        self.clock = clock
        self.lab = LabRenderer(ctx)
        self.slot = ProgramSlot()
        self.editor = CodeEditor()
        self.graded: SceneGrade | None = None
        self.battery: list[SceneResult] | None = None
        self.battery_grade: Grade | None = None
        self.pixel: Pixel | None = None
        self.notes = ""
        self.compiles = self.renders = self.gradings = 0
        self.battery_delay = BATTERY_DELAY
        self.size = (128, 128)
        self._document: LabDocument | None = None
        self._compiled: tuple | None = None
        self._compiled_exercise: str | None = None
        self._program = 0
        self._drawn: tuple | None = None
        self._battery_for: tuple | None = None
        self._battery_due: float | None = None
        self._pictures: dict[str, _Picture] = {}
        self._previewed: tuple | None = None
        self._renderer = None
        self._difference: _DifferenceProgram | None = None
        self.previewing = False
        self._changed: set[int] = set()
        self._pixel_for: tuple | None = None
        self._numbers: tuple[int, CommandText] | None = None
        self._log = os.environ.get("PV112DEMO_LAB_LOG")
        self._logged: str | None = None
        self.rects: dict[str, Rect] = {}
        self.exercise_names: list[str] | None = None

    # ---- the document and the program -------------------------------------------------------

    @property
    def document(self) -> LabDocument | None:
        """The document the editor shows."""
        return self._document

    def sync(self, state: AppState) -> None:
        """The editor shows the state's document; its text compiled if it changed."""
        doc = state.lab.document
        if doc is not self._document:
            self._document = doc
            clean = not doc.dirty
            self.editor.set_text(doc.text)
            doc.text = self.editor.text  # as the editor holds it (a last newline)
            if clean:  # a file without its last newline is not an edit
                doc.saved = doc.text
        self.compile(state)

    def edited(self, state: AppState) -> None:
        """After the editor drew: take what was typed, compile it."""
        doc = self._document
        if doc is not None and self.editor.text != doc.text:
            doc.text = self.editor.text
            self.compile(state, typed=True)

    def _file_name(self, state: AppState) -> str:
        doc = state.lab.document
        ex = state.lab.exercise
        stage = state.lab.stage()
        if doc is not None and doc.path is not None:
            return doc.name
        return ex.templates[stage][0] if stage in ex.templates else f"student.{stage[:4]}"

    def compile(self, state: AppState, typed: bool = False) -> None:
        """Compile the document's text if it (or the exercise) changed since the last time.

        ``typed``: the change was typed; the battery waits until the text rests (else, a new
        document or a reload, it is graded with the next views).
        """
        ex, doc = state.lab.exercise, state.lab.document
        if ex is None or doc is None:
            return
        stage = state.lab.stage()
        name = self._file_name(state)
        key = (ex.name, stage, name, doc.text)
        if key == self._compiled:
            return
        self._compiled = key
        if self._compiled_exercise != ex.name:  # another exercise's uniforms: not drawn here
            self.slot.release()
            self.graded, self.battery, self.battery_grade = None, None, None
        self._compiled_exercise = ex.name
        attempt = self.slot.update(self.lab, ex, {stage: (doc.text, name)})
        self.compiles += 1
        if attempt.ok:
            self._program += 1
        self.editor.mark(attempt.diagnostics, name)
        self._battery_due = self.clock() + (self.battery_delay if typed else 0.0)
        state.message = "" if attempt.ok else _(
            "{n} problem(s) in {name}: the views show the last shader that compiled").format(
            n=sum(d.severity == "error" for d in attempt.diagnostics) or
            len(attempt.diagnostics), name=name)

    @property
    def diagnostics(self) -> list[Diagnostic]:
        """The latest attempt's messages (what the editor marks)."""
        return [] if self.slot.latest is None else list(self.slot.latest.diagnostics)

    @property
    def compiled_ok(self) -> bool:
        """Whether the editor's text as it is now compiled."""
        return self.slot.latest is not None and self.slot.latest.ok

    # ---- between frames: the file, the battery -------------------------------------------------

    def due_in(self, state: AppState, now: float) -> float | None:
        """Seconds until :meth:`idle` has something to do (None: nothing is waiting)."""
        waits = []
        doc = state.lab.document if state.lab.is_open else None
        if doc is not None and doc.due_in(now) is not None:
            waits.append(doc.due_in(now))
        if self._battery_due is not None:
            waits.append(max(0.0, self._battery_due - now))
        return min(waits) if waits else None

    def idle(self, state: AppState, now: float) -> bool:
        """Look at the file when it is time, grade the battery when due; whether to redraw."""
        if not state.lab.is_open:
            return False
        changed = False
        doc = state.lab.document
        if doc is not None:
            what = doc.poll(now)
            if what == "reloaded":
                self.editor.set_text(doc.text)
                doc.text = doc.saved = self.editor.text
                self.compile(state)
                changed = True
            if what is not None:
                state.message = doc.message
                changed = True
        # the battery after the views are on screen (a reload's frame first: it is what the
        # student waits for), in a later pause of the window
        if not changed and self._battery_due is not None and now >= self._battery_due:
            self.grade_battery(state)
            changed = True
        if changed:
            self.write_log(state)
        return changed

    def grade_battery(self, state: AppState) -> None:
        """Grade every scene of the battery with the current program (and the diagnosis)."""
        self._battery_due = None
        ex, doc = state.lab.exercise, state.lab.document
        if ex is None or doc is None or self.slot.current is None:
            return
        key = (ex.name, self._program)
        if key == self._battery_for:
            return
        self._battery_for = key
        compiled = self.slot.current
        stage = state.lab.stage()
        texts = compiled.texts
        name, text = next(iter(texts.items())) if texts else (self._file_name(state), doc.text)
        result = grade(self.lab, ex, {stage: (text, name)})
        self.gradings += 1
        self.battery_grade = result
        self.battery = [SceneResult(s.scene.name, s.passed, s.comparison.max_error,
                                    s.comparison.over + s.coverage) for s in result.scenes]

    # ---- the views -------------------------------------------------------------------------

    def request(self, pixels: tuple[int, int]) -> None:
        """The views' size in pixels this frame (drawn at the end of the frame)."""
        self.size = (max(8, int(pixels[0])), max(8, int(pixels[1])))

    def texture_id(self, kind: str) -> int | None:
        """The ImGui id of a view's picture (None before it was first drawn)."""
        found = self._pictures.get(kind)
        return None if found is None or not found.drawn else found.texture_id

    def _picture(self, kind: str) -> _Picture:
        """A view's picture at the views' size (remade, and registered again, when it moves)."""
        found = self._pictures.get(kind)
        if found is None or found.size != self.size:
            if found is not None:
                self.gui.remove_texture(found.texture_id)
                found.release()
            fmt = "f4" if kind == "reference" else "f1"  # the reference unrounded (see preview)
            found = self._pictures[kind] = _Picture(self.ctx, self.size, fmt,
                                                    depth=kind != "difference")
            found.texture_id = self.gui.register_texture(found.color, opaque=True)
        return found

    def _show(self, kind: str, picture: np.ndarray) -> None:
        """A view's picture computed on the CPU (top row first), into its texture."""
        target = self._picture(kind)
        rows = np.ascontiguousarray(picture[::-1, :, :4])
        if target.color.dtype == "f4":
            rows = rows.astype(np.float32) / 255.0
        target.color.write(rows.tobytes())
        target.drawn = True
        self._changed.add(target.texture_id)

    def render_requested(self, state: AppState) -> None:
        """Draw the three views if the scene, the program or their size changed.

        While a mouse button is held (a slider or a number dragged) the views are the GPU's
        alone (:meth:`_preview`): the student's program, the app's own shader (held to the
        core by the tests) and their difference, no read-back; once it is let go, the core's
        exact reference and the comparison with its numbers (:meth:`_grade`).
        """
        ex = state.lab.exercise
        if ex is None or self.slot.current is None:
            return
        key = (state.version, self._program, ex.name, self.size)
        if state.history.gesture:
            if key not in (self._drawn, self._previewed):
                self._previewed = key
                self._preview(state, ex)
            return
        if key == self._drawn:
            self._explain(state)
            return
        self._drawn = key
        self._grade(state, ex)

    def _grade(self, state: AppState, ex: Exercise) -> None:
        """The scene graded at the views' size: the student's picture, the core's, the errors."""
        scene, self.notes = lab_scene(ex, state.scene)
        battery = BatteryScene(ex.scenes[state.lab.scene_index].name,
                               ex.scenes[state.lab.scene_index].title, scene)
        try:
            graded = grade_scene(self.lab, ex, self.slot.current, battery, self.size,
                                 explain=False)
        except MeshError as e:
            state.message = str(e)
            return
        self.graded = graded
        self.previewing = False
        self.renders += 1
        self._show("yours", graded.picture.image)
        self._show("reference", graded.reference.image())
        self._show("difference", difference_image(graded.errors, ex.tolerance))
        self._explain(state)
        self.write_log(state)

    def _preview(self, state: AppState, ex: Exercise) -> None:
        """The three views drawn by the GPU alone (a drag: every frame of it)."""
        from pv112demo.gpu.renderer import Renderer
        from pv112demo.gpu.views import render_screen_view

        scene, self.notes = lab_scene(ex, state.scene)
        if self._renderer is None:
            self._renderer = Renderer(self.ctx)
            self._renderer.programs = _LabPrograms(self.ctx)
            self._difference = _DifferenceProgram(self.ctx)
        yours, ref, diff = (self._picture(k) for k in LAB_VIEWS)
        try:
            self.lab.draw_to(self.slot.current, scene, yours.fbo, self.size)
            render_screen_view(self._renderer, scene, ref)
        except MeshError as e:
            state.message = str(e)
            return
        self._difference.draw(diff, yours, ref, ex.tolerance)
        for target in (yours, ref, diff):
            target.drawn = True
            self._changed.add(target.texture_id)
        self.previewing = True
        self.renders += 1

    def _explain(self, state: AppState) -> None:
        probe = state.lab.probe
        key = (self._drawn, probe)
        if key == self._pixel_for:
            return
        self._pixel_for = key
        self.pixel = None
        if probe is None or self.graded is None:
            return
        w, h = self.graded.reference.size
        x, y = min(max(probe[0], 0), w - 1), min(max(probe[1], 0), h - 1)
        self.pixel = explain_pixel(self.lab, self.graded, (x, y))

    def take_changed(self) -> frozenset[int]:
        """The views' texture ids redrawn since the last call (the canvas repaints them)."""
        changed, self._changed = frozenset(self._changed), set()
        return changed

    # ---- saving ---------------------------------------------------------------------------

    def save(self, host: Host) -> None:
        """Ctrl S: the editor's text to the student's file (a new one: the dialog asks)."""
        st = host.state
        doc = st.lab.document
        if doc is None:
            return
        if doc.path is None:
            ex = st.lab.exercise
            ext = ".vert" if st.lab.stage() == "vertex" else ".frag"
            host.files.dialog.ask(_("Save your shader"), next_free(Path.cwd(), ex.name, ext),
                                  (".frag", ".vert"),
                                  lambda p, replace: self._saved(st, doc.save(self.clock(), p,
                                                                              replace)),
                                  saving=True)
            return
        self._saved(st, doc.save(self.clock()))

    def _saved(self, state: AppState, error: str | None) -> str | None:
        doc = state.lab.document
        state.message = error or doc.message
        if doc.text != self.editor.text:  # the save found the file's new text first
            self.editor.set_text(doc.text)
        self.write_log(state)
        return error

    def unsaved_copy(self) -> Path | None:
        """At the window's close: edits not saved go to a new file beside theirs (or here).

        Nothing the student typed is lost silently: the path is printed. None: nothing to
        keep.
        """
        from pv112demo.userfiles import UserFileError, write_user_file

        doc = self._document
        if doc is None or not doc.dirty:
            return None
        stem = (doc.path.name if doc.path is not None else "shader") + ".unsaved"
        suffix = doc.path.suffix if doc.path is not None else ".frag"
        # beside the file; where it cannot go (a read-only folder, a full disk), the next
        folders = [doc.path.parent] if doc.path is not None else []
        folders += [Path.cwd(), Path.home(), Path(tempfile.gettempdir())]
        error = ""
        for folder in dict.fromkeys(folders):
            try:  # never over a file: a name not taken, and write_user_file refuses to replace
                return write_user_file(next_free(folder, stem, suffix),
                                       doc.text.encode("utf-8"), N_("shader file"))
            except (UserFileError, OSError) as e:
                error = str(e)
        # nowhere to write: the text itself, so that it can still be copied from the terminal
        print(_("your unsaved shader could not be kept ({error}); its text:").format(
            error=error), file=sys.stderr)
        print(doc.text, file=sys.stderr)
        return None

    # ---- the log (real-window tests) ------------------------------------------------------------

    def write_log(self, state: AppState) -> None:
        """Rewrite ``PV112DEMO_LAB_LOG`` if what the lab shows changed."""
        if not self._log:
            return
        g = self.graded
        doc = state.lab.document
        data = {
            "exercise": state.lab.exercise.name if state.lab.exercise else None,
            "scene": state.lab.scene_index, "program": self._program,
            "compiled": self.compiled_ok, "diagnostics": [str(d) for d in self.diagnostics],
            "max": None if g is None else g.comparison.max_error,
            "over": None if g is None else g.comparison.over + g.coverage,
            "passed": None if g is None else g.passed,
            "battery": None if self.battery is None else [b.passed for b in self.battery],
            "reloads": 0 if doc is None else doc.reloads,
            "dirty": bool(doc is not None and doc.dirty),
            "conflict": bool(doc is not None and doc.conflict is not None),
            "renders": self.renders,
            "rects": {k: [r.x, r.y, r.w, r.h] for k, r in self.rects.items()},
            "line_height": self.editor.editor.get_line_height(),
            "first_row": self.editor.editor.get_first_visible_row(),
            "text": self.editor.text,
        }
        text = json.dumps(data)
        if text != self._logged:
            self._logged = text
            tmp = self._log + ".tmp"
            Path(tmp).write_text(text + "\n")
            os.replace(tmp, self._log)

    def release(self) -> None:
        """Free the programs, targets and pictures."""
        for picture in self._pictures.values():
            self.gui.remove_texture(picture.texture_id)
            picture.release()
        self._pictures.clear()
        if self._renderer is not None:
            self._renderer.release()
            self._difference.release()
        self.slot.release()
        self.lab.release()


# --- the windows -------------------------------------------------------------------------------


def editor_title(state: AppState) -> str:
    """The editor's title: the file (or the template), unsaved edits marked."""
    doc, ex = state.lab.document, state.lab.exercise
    if ex is None or doc is None:
        return _("Shader")
    name = doc.name if doc.path is not None else _("{template} (not saved yet)").format(
        template=ex.templates[ex.writes[0]][0])
    return f"{name}{' *' if doc.dirty else ''} - {_('exercise')} {ex.name}"


def editor_window(host: Host, name: str, title: str) -> None:
    """The editor: the toolbar, the conflict's question, the text, the compiler's messages."""
    st = host.state
    session = host.rooms.lab
    session.sync(st)
    doc = st.lab.document
    save = _("Save ({key})").format(key=keys.label("save", st.demo))
    if imgui.button(save):
        host.run("save")
    tip(_("Write the text to your file (atomically: a temporary file, then moved into place); "
          "a file that changed meanwhile is not overwritten"))
    imgui.same_line()
    if session.compiled_ok:
        imgui.text_colored(GREEN, _("compiled"))
    elif session.slot.current is not None:
        imgui.text_colored(RED, _("errors: the views show the last shader that compiled"))
    else:
        imgui.text_colored(RED, _("errors: nothing compiled yet"))
    if doc.conflict is not None:
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(YELLOW, doc.message)
        imgui.pop_text_wrap_pos()
        if imgui.button(_("keep mine")):
            doc.keep_mine()
            st.message = doc.message
        imgui.same_line()
        if imgui.button(_("take the file's")):
            doc.take_theirs()
            session.editor.set_text(doc.text)
            doc.text = doc.saved = session.editor.text
            st.message = doc.message
    problems = session.diagnostics
    line_h = imgui.get_text_line_height_with_spacing()
    shown = min(len(problems), 4)
    avail = imgui.get_content_region_avail()
    size = imgui.ImVec2(avail.x, max(line_h * 3, avail.y - shown * line_h
                                     - (imgui.get_style().item_spacing.y if shown else 0)))
    pos = imgui.get_cursor_screen_pos()
    session.rects["editor"] = st.frame.rects["lab.editor"] = Rect(pos.x, pos.y, size.x, size.y)
    session.editor.draw("##lab_editor", size, host.code_font)
    session.edited(st)
    for k, d in enumerate(problems[:shown]):
        if imgui.selectable(f"{d}##problem{k}", False)[0] and d.line is not None:
            session.editor.go_to(d.line)
    if len(problems) > shown:
        imgui.text_colored(GREY, _("... and {n} more (the marks in the editor)").format(
            n=len(problems) - shown))


def _legend(ex: Exercise, graded: SceneGrade | None, width: float) -> None:
    """The difference's legend: the ramp in 1/255 and the scene's numbers."""
    dl = imgui.get_window_draw_list()
    pos = imgui.get_cursor_screen_pos()
    bar = imgui.get_text_line_height() * 0.6
    steps = 24
    low, high = np.log(ex.tolerance), np.log(RAMP_TOP)
    for k in range(steps):
        x0 = pos.x + width * k / steps
        c = ramp_color((k + 0.5) / steps)
        dl.add_rect_filled(imgui.ImVec2(x0, pos.y), imgui.ImVec2(pos.x + width * (k + 1) / steps,
                                                                pos.y + bar),
                           imgui.get_color_u32(imgui.ImVec4(*(v / 255 for v in c), 1.0)))
    text_y = pos.y + bar + 1
    end = -1e9
    for value in (ex.tolerance, 2.0, 8.0, 32.0, RAMP_TOP):
        x = pos.x + (np.log(value) - low) / (high - low) * width
        label = f"{value:g}" + ("+" if value == RAMP_TOP else "")
        w = imgui.calc_text_size(label).x
        at = min(max(x - w / 2, pos.x), pos.x + width - w)
        if at < end + imgui.calc_text_size(" ").x:
            continue  # no room beside the last one (a narrow view)
        dl.add_text(imgui.ImVec2(at, text_y),
                    imgui.get_color_u32(imgui.ImVec4(0.9, 0.9, 0.9, 1.0)), label)
        end = at + w
    imgui.dummy(imgui.ImVec2(width, bar + imgui.get_text_line_height() + 2))
    if graded is None:
        return
    c = graded.comparison
    words = _("max {max:.2f}/255, mean {mean:.2f}, {over} px over {tol}").format(
        max=c.max_error, mean=c.mean_error, over=c.over + graded.coverage, tol=f"{ex.tolerance:g}")
    _wrapped(GREEN if graded.passed else RED,
             f"{words}: {_('pass') if graded.passed else _('FAIL')}", pos.x + width)
    tip(_("error in 1/255; black: within {tol}; magenta: drawn by only one; blue-grey: not "
          "drawn").format(tol=f"{ex.tolerance:g}"))


def lab_view_window(host: Host, name: str, title: str) -> None:
    """One of the lab's three views ("labview0": yours, 1: the reference, 2: the difference)."""
    from pv112demo.ui.views import view_title

    st = host.state
    session = host.rooms.lab
    ex = st.lab.exercise
    kind = LAB_VIEWS[int(name.removeprefix("labview"))]
    avail = imgui.get_content_region_avail()
    caption = imgui.get_text_line_height_with_spacing() * (LAB_CAPTION_LINES - 0.2)
    side = max(8.0, min(avail.x, avail.y - caption))
    fb = imgui.get_io().display_framebuffer_scale
    session.request((int(side * fb.x), int(side * fb.y)))
    pos = imgui.get_cursor_screen_pos()
    rect = Rect(pos.x, pos.y, side, side)
    session.rects[kind] = st.frame.rects[f"view.{name}"] = rect
    tex = session.texture_id(kind)
    if tex is not None:
        image(tex, imgui.ImVec2(side, side))
    else:
        imgui.dummy(imgui.ImVec2(side, side))
    view_title(rect, _(VIEW_TITLES[kind]), st.ui_scale)
    _probe_mark(st, session, rect)
    imgui.set_cursor_screen_pos(pos)
    imgui.set_next_item_allow_overlap()
    imgui.invisible_button(f"##mouse_{name}", imgui.ImVec2(side, side))
    io = imgui.get_io()
    if imgui.is_item_hovered():
        st.frame.hint = _("click (probe mode, i): the reference's terms beside yours at this "
                          "pixel")
    clicked = imgui.is_item_deactivated() and \
        io.mouse_drag_max_distance_sqr[0] <= CLICK_SLOP ** 2
    if clicked:
        w, h = session.size
        x = int((io.mouse_pos.x - pos.x) / side * w)
        y = int((io.mouse_pos.y - pos.y) / side * h)
        if not st.probe.on:
            st.probe.on = True
        st.lab.probe = (min(max(x, 0), w - 1), min(max(y, 0), h - 1))
        host.wake()
    imgui.set_cursor_screen_pos(imgui.ImVec2(pos.x, pos.y + side + 2))
    if kind == "yours":
        doc = st.lab.document
        what = doc.name if doc is not None and doc.path is not None else _("the editor's text")
        imgui.text_colored(GREEN if session.compiled_ok else RED,
                           what if session.compiled_ok else _("the last that compiled"))
    elif kind == "reference":
        scene = ex.scenes[st.lab.scene_index]
        _wrapped(GREY, scene.heading(st.lang), pos.x + side)
    else:
        _legend(ex, None if session.previewing else session.graded, side)
        if session.previewing:
            _wrapped(GREY, _("dragging: the core's numbers when you let go"), pos.x + side)


def _wrapped(color: imgui.ImVec4, text: str, right: float) -> None:
    """Coloured text wrapped at ``right`` (window coordinates)."""
    imgui.push_style_color(imgui.Col_.text, color)
    imgui.push_text_wrap_pos(right - imgui.get_window_pos().x)
    imgui.text_wrapped(text)
    imgui.pop_text_wrap_pos()
    imgui.pop_style_color()


def _probe_mark(state: AppState, session: LabSession, rect: Rect) -> None:
    """A ring at the probed pixel, on each view."""
    if state.lab.probe is None or not state.probe.on:
        return
    w, h = session.size
    x, y = state.lab.probe
    c = imgui.ImVec2(rect.x + (x + 0.5) / w * rect.w, rect.y + (y + 0.5) / h * rect.h)
    dl = imgui.get_window_draw_list()
    dl.add_circle(c, 5.0 * state.ui_scale, imgui.get_color_u32(imgui.ImVec4(0, 0, 0, 1)), 16,
                  3.0)
    dl.add_circle(c, 5.0 * state.ui_scale, imgui.get_color_u32(imgui.ImVec4(1, 1, 1, 1)), 16,
                  1.5)


def number_lines(state: AppState) -> list[Line]:
    """The scene's numbers behind the uniforms the exercise gives, as the command window's cells.

    One line per uniform (its GLSL name): drag them as the tutors' numbers.
    """
    ex = state.lab.exercise
    lines = []
    for canonical in ex.table.uniforms:
        if canonical not in UNIFORM_FIELDS:
            continue  # the matrices: the camera and the model's transform (the panel)
        path, count = UNIFORM_FIELDS[canonical]
        if canonical == "light.position_world" and "light.position" in ex.table.uniforms:
            continue
        for i in range(ex.lights if path.startswith("lights") else 1):
            field = path.format(i=i)
            glsl = spellings(canonical)[0] if ex.lights == 1 else \
                spellings(canonical)[-1].replace("[i]", f"[{i}]")
            names = XYZW if count == 4 or "direction" in field else "rgb"
            cells = [cell(field, glsl)] if count == 1 else \
                [cell(f"{field}[{k}]", f"{glsl} {names[k]}") for k in range(count)]
            tokens: list = [f"{glsl} = "]
            if count > 1:
                tokens.append("{ ")
            for k, c in enumerate(cells):
                if k:
                    tokens.append(", ")
                tokens += [" " * max(0, 5 - len(c.text(state.scene))), c]
            tokens.append(" }" if count > 1 else "")
            lines.append(Line(tokens, "small"))
    return lines


def exercise_window(host: Host, name: str, title: str) -> None:
    """The task, the scene's numbers, the battery with pass or fail, the diagnosis."""
    st = host.state
    session = host.rooms.lab
    ex = st.lab.exercise
    lo, size = imgui.get_window_pos(), imgui.get_window_size()
    st.frame.rects["window.exercise"] = Rect(lo.x, lo.y, size.x, size.y)
    imgui.set_next_item_width(min(imgui.get_content_region_avail().x * 0.6,
                                  28 * imgui.get_font_size()))
    if session.exercise_names is None:  # listed once (not a folder listing a frame)
        session.exercise_names = packaged_exercises()
    names = session.exercise_names
    if imgui.begin_combo("##exercise", f"{ex.name}: {ex.title(st.lang)}"):
        for other in names:
            if imgui.selectable(other, other == ex.name)[0] and other != ex.name:
                st.lab.open_named(st, other)
        imgui.end_combo()
    tip(_("The lab's exercises, in the lecture's order"))
    pad = 2 * imgui.get_style().frame_padding.x
    for label, action in ((_("probe ({key})").format(key=keys.label("probe", st.demo)), "probe"),
                          (_("back to the tutor ({key})").format(key=keys.label("lab", st.demo)),
                           "lab")):
        next_on_line(imgui.calc_text_size(label).x + pad)
        if imgui.small_button(label):
            host.run(action)
    ex = st.lab.exercise
    if ex is None:
        return
    slide = f" ({_('slide')} {ex.table.slide})" if ex.table.slide else ""
    imgui.text_colored(YELLOW, ex.title(st.lang) + slide)
    imgui.push_text_wrap_pos(0.0)
    imgui.text(ex.task(st.lang))
    if session.notes:
        imgui.text_colored(GREY, session.notes)
    imgui.pop_text_wrap_pos()
    grade_ = session.battery_grade
    if grade_ is not None and not grade_.refused:
        passed = sum(s.passed for s in grade_.scenes)
        imgui.text_colored(GREEN if passed == len(grade_.scenes) else RED,
                           _("{n} of {total} scenes pass").format(n=passed,
                                                                  total=len(grade_.scenes)))
        imgui.push_text_wrap_pos(0.0)
        for line in diagnosis_lines(grade_):
            imgui.text(line)
        imgui.pop_text_wrap_pos()
    _numbers(host)
    _battery(st, session, ex)


def _battery(st: AppState, session: LabSession, ex: Exercise) -> None:
    """The battery's scenes, pass or fail each; a click shows one."""
    imgui.separator_text(_("the battery: every scene must pass"))
    results = {r.name: r for r in session.battery or []}
    for k, scene in enumerate(ex.scenes):
        r = results.get(scene.name)
        mark = _("pass") if r is not None and r.passed else _("FAIL") if r is not None else "..."
        color = GREEN if r is not None and r.passed else RED if r is not None else GREY
        imgui.text_colored(color, f"{mark:>4}")
        imgui.same_line()
        # the heading only: the scene's name is an identifier (the grader's report files)
        if imgui.selectable(f"{scene.heading(st.lang)}##scene{k}",
                            k == st.lab.scene_index)[0]:
            st.lab.show_scene(st, k)
        if r is not None:
            tip(_("max {max:.2f}/255, {over} px over the tolerance").format(
                max=r.max_error, over=r.over))
        lo = imgui.get_item_rect_min()
        size = imgui.get_item_rect_size()
        st.frame.rects[f"lab.scene.{k}"] = Rect(lo.x, lo.y, size.x, size.y)


def _numbers(host: Host) -> None:
    """The exercise's numbers as the command window's cells (drag them as the tutors')."""
    st = host.state
    session = host.rooms.lab
    imgui.separator_text(_("the numbers the exercise gives (drag them)"))
    if session._numbers is None or session._numbers[0] != st.version:
        session._numbers = (st.version, CommandText.of_lines(number_lines(st), st.scene))
    text = session._numbers[1]
    description = None
    for line in text.lines:
        description = _line(st, line, LARGE * SMALL_FONT * st.ui_scale, host.code_font,
                            st.frame.rects, text.texts) or description
    if description:
        st.frame.hint = description



#: The scene's numbers in the exercise window, against the command window's declarations.
SMALL_FONT = 0.8


def lab_explain_window(host: Host, name: str, title: str) -> None:
    """The probed pixel: the reference's terms there beside yours."""
    st = host.state
    session = host.rooms.lab
    if imgui.small_button(_("back to the task ({key})").format(key=keys.label("probe",
                                                                               st.demo))):
        host.run("probe")
    p = session.pixel
    if p is None:
        imgui.push_text_wrap_pos(0.0)
        imgui.text(_("Click a pixel of any of the three views: the reference's terms there, "
                     "computed by the core, beside the colour your shader drew."))
        imgui.pop_text_wrap_pos()
        return
    heading = st.lab.exercise.scenes[st.lab.scene_index].heading(st.lang)
    imgui.text_colored(YELLOW, _("{scene}: pixel (column {x}, row {y})").format(
        scene=heading, x=p.column, y=p.row))
    flags = imgui.TableFlags_.row_bg | imgui.TableFlags_.borders_inner_v
    if not imgui.begin_table("lab_explain", 3, flags):
        return
    imgui.table_setup_column(_("term"))
    imgui.table_setup_column(_("the reference (the core)"))
    imgui.table_setup_column(_("yours"))
    imgui.table_headers_row()
    swatch = imgui.ImVec2(13 * st.ui_scale, 13 * st.ui_scale)

    def rgb_cell(value: tuple[float, ...], n: str) -> None:
        rgb = [min(max(float(c), 0.0), 1.0) for c in value[:3]]
        imgui.color_button(f"##sw{n}", imgui.ImVec4(*rgb, 1.0),
                           imgui.ColorEditFlags_.no_tooltip, swatch)
        imgui.same_line()
        imgui.text(" ".join(f"{c:.3f}" for c in value[:3]))

    for k, (term, value) in enumerate(p.terms):
        imgui.table_next_row()
        imgui.table_next_column()
        imgui.text(grade_term_label(term))
        imgui.table_next_column()
        rgb_cell(value, f"t{k}")
    for i, factors in p.factors.items():
        imgui.table_next_row()
        imgui.table_next_column()
        imgui.text(f"GL_LIGHT{i}")
        imgui.table_next_column()
        imgui.text(", ".join(f"{name} {value:.4f}" for name, value in factors.items()))
    imgui.table_next_row()
    imgui.table_next_column()
    imgui.text_colored(YELLOW, _("the colour"))
    imgui.table_next_column()
    rgb_cell(p.reference, "ref")
    imgui.table_next_column()
    rgb_cell(p.yours, "yours")
    imgui.table_next_row()
    imgui.table_next_column()
    imgui.text(_("difference"))
    imgui.table_next_column()
    imgui.table_next_column()
    ok = p.error <= st.lab.exercise.tolerance
    imgui.text_colored(GREEN if ok else RED, f"{p.error:.2f}/255")
    imgui.end_table()
