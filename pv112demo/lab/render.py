"""The shader lab's GL side: a student's program compiled and bound, drawn, and the reference.

One :class:`LabRenderer` per GL context (the grader's workers, the window's lab) does what
needs GL, and nothing else:

- :meth:`LabRenderer.compile`: a student's shaders checked (:mod:`pv112demo.lab.glsl_check`:
  size, text, ``main``, loops with constant bounds), compiled with the exercise's given stage
  (:mod:`pv112demo.gpu.compiler`, messages as ``student.frag:LINE:COL: error: ...``) and
  bound to the lab's uniforms (:mod:`pv112demo.lab.uniforms`: an unknown one is an error,
  never a silent 0). It returns a :class:`Compiled`, with a program only when all of that
  passed, so a caller keeps its last good one while the text has errors.
- :meth:`LabRenderer.draw`: the student's picture of a scene, and which pixels it covered.
- :meth:`LabRenderer.reference`: what the **core** (:func:`pv112demo.shading.shade`, float64)
  allows at each pixel of the same draw, for GL's equation or a catalogued mistake's:

  * per fragment, at the points of a G-buffer drawn by the lab's vertex shader (slide 23:
    eye space, ``N`` normalized per vertex, then interpolated), so the core sees exactly the
    ``N`` and ``v`` the student's fragment shader received; a mistake in those inputs (the
    normal matrix) gets the G-buffer of its own varied scene;
  * per vertex (a Gouraud exercise), the core at the mesh's vertices, its colours (and the
    interval it allows) interpolated by the rasterizer with the same positions and matrix,
    unclamped, clamped after the interpolation as the framebuffer clamps.

Pictures are numpy arrays, top row first; the caller (the grader, the window) shows or
compares them (:mod:`pv112demo.lab.grade`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import moderngl
import numpy as np

from pv112demo.gpu.check import Allowed, allowed_colours
from pv112demo.gpu.compile_log import Diagnostic
from pv112demo.gpu.compiler import compile_program
from pv112demo.gpu.renderer import GpuMesh
from pv112demo.gpu.shader_source import ShaderSource, student_source
from pv112demo.lab.exercises import Exercise
from pv112demo.lab.glsl_check import ShaderRefusedError, check_shader
from pv112demo.lab.uniforms import Binding, bind, fill, lab_values
from pv112demo.meshes import mesh_for_model, mesh_key
from pv112demo.normals import model_normal_matrix
from pv112demo.resources import SHADER_DIR
from pv112demo.scene import Scene
from pv112demo.shading import CORE, Equation, Lighting, shade
from pv112demo.transforms import eye_to_world, gl_bytes, model_matrix

LAB_SHADERS = SHADER_DIR / "lab"
#: The lab's vertex shader (slide 23): fragment-shader exercises draw with it.
LAB_VERTEX = "slide23.vert"
STAGES = ("vertex", "fragment")


def lab_shader(name: str) -> str:
    """The text of one of the lab's own shaders (``shaders/lab/``)."""
    return (LAB_SHADERS / name).read_text("utf-8")


@dataclass
class Compiled:
    """A student's program, compiled and bound, or why not.

    Attributes:
        program: The program, None where something failed.
        diagnostics: Every problem, one line each (GCC style).
        bindings: The program's uniforms and the lab's values that fill them.
        sources: Stage -> the source as compiled (the files its lines came from).
        texts: The student's files: name -> text.
        written: The stages the student wrote (the others are the exercise's).
    """

    program: moderngl.Program | None
    diagnostics: list[Diagnostic]
    bindings: list[Binding] = field(default_factory=list)
    sources: dict[str, ShaderSource] = field(default_factory=dict)
    texts: dict[str, str] = field(default_factory=dict)
    written: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """Whether there is a program to draw with."""
        return self.program is not None

    def release(self) -> None:
        """Free the program."""
        if self.program is not None:
            self.program.release()
            self.program = None


@dataclass
class Picture:
    """A student's picture of a scene.

    Attributes:
        image: (H, W, 4) uint8, top row first.
        covered: (H, W) bool: the draw wrote the pixel (its depth is in front of the clear).
    """

    image: np.ndarray
    covered: np.ndarray


@dataclass
class Reference:
    """What the core allows at each pixel of a scene's draw.

    Attributes:
        scene: The scene the points were lit in (a mistake's varied scene for one of them).
        equation: The equation.
        covered: (H, W) bool: the pixels the reference draw covers.
        allowed: Per covered pixel (in ``covered``'s row-major order), the colours allowed.
        lit: The core's result: per covered pixel (per fragment), or per vertex (Gouraud).
        per_vertex: Whether ``lit`` is per vertex (Gouraud) rather than per pixel.
        background: The scene's background colour (uncovered pixels).
        terms: For Gouraud only: the per-light terms interpolated, name -> (covered, 3),
            filled on demand by :meth:`LabRenderer.interpolated_terms`.
    """

    scene: Scene
    equation: Equation
    covered: np.ndarray
    allowed: Allowed
    lit: Lighting
    per_vertex: bool
    background: tuple[float, float, float]
    terms: dict[str, np.ndarray] | None = None

    @property
    def size(self) -> tuple[int, int]:
        """(width, height)."""
        return self.covered.shape[1], self.covered.shape[0]

    def image(self) -> np.ndarray:
        """The reference picture: (H, W, 4) uint8, the core's colour rounded as GL rounds."""
        h, w = self.covered.shape
        out = np.empty((h, w, 4), dtype=np.uint8)
        out[...] = np.round(np.asarray((*self.background, 1.0)) * 255).astype(np.uint8)
        rgb = np.clip(self.allowed.exact[:, :3], 0, 1)
        out[self.covered, :3] = np.round(rgb * 255).astype(np.uint8)
        return out


class ProgramSlot:
    """A student's program as an editor keeps it: the last one that compiled stays.

    :meth:`update` compiles the text as it is now; when that works the new program replaces
    (and frees) the one held, else the one held stays, so the views go on drawing the last
    good shader while the text has errors (the window's lab, issue 23).

    Attributes:
        current: The program drawn (the last that compiled), None before the first.
        latest: The latest attempt: its diagnostics are what the editor marks.
    """

    def __init__(self) -> None:
        self.current: Compiled | None = None
        self.latest: Compiled | None = None

    def update(self, lab: LabRenderer, exercise: Exercise,
               student: dict[str, tuple[str | bytes, str]]) -> Compiled:
        """Compile ``student`` (as :meth:`LabRenderer.compile`); returns the attempt."""
        attempt = lab.compile(exercise, student)
        self.latest = attempt
        if attempt.ok:
            if self.current is not None:
                self.current.release()
            self.current = attempt
        return attempt

    def release(self) -> None:
        """Free the program held."""
        if self.current is not None:
            self.current.release()
        self.current = self.latest = None


class LabRenderer:
    """The lab's programs, meshes and targets on one GL context."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._meshes: dict[tuple, GpuMesh] = {}
        self._vaos: dict[tuple[int, int], moderngl.VertexArray] = {}
        self.gbuffer_program = ctx.program(vertex_shader=lab_shader(LAB_VERTEX),
                                           fragment_shader=lab_shader("gbuffer.frag"))
        self.gouraud_program = ctx.program(
            vertex_shader=lab_shader("gouraud_reference.vert"),
            fragment_shader=lab_shader("gouraud_reference.frag"))
        self._targets: dict[tuple[str, tuple[int, int]], tuple] = {}

    # ---- compiling ------------------------------------------------------------------------

    def compile(self, exercise: Exercise, student: dict[str, tuple[str | bytes, str]]
                ) -> Compiled:
        """A student's shaders checked, compiled with the exercise's given ones, and bound.

        Args:
            exercise: The exercise (its given stages, uniforms and lights).
            student: Stage ("vertex", "fragment") -> (text or bytes, file name) for each
                file the student wrote; a stage left out is the exercise's given one.

        Returns:
            A :class:`Compiled` (its ``program`` None where a check, the compiler or the
            binding refused it; ``diagnostics`` says why, one line each).
        """
        sources: dict[str, ShaderSource] = {}
        texts: dict[str, str] = {}
        problems: list[Diagnostic] = []
        for stage in STAGES:
            if stage in student:
                data, name = student[stage]
                try:
                    text = check_shader(data, name)
                except ShaderRefusedError as e:
                    problems.extend(e.diagnostics)
                    continue
                texts[name] = text
                sources[stage] = student_source(text, name)
            else:
                name, text = exercise.given_shader(stage)
                sources[stage] = ShaderSource(text, (name,))
        written = tuple(stage for stage in STAGES if stage in student)
        if problems:
            return Compiled(None, problems, texts=texts, written=written)
        prog, messages = compile_program(self.ctx, sources["vertex"], sources["fragment"])
        if prog is None:
            return Compiled(None, messages, sources=sources, texts=texts, written=written)
        bindings, unbound = bind(prog, exercise.uniforms, exercise.lights,
                                 texts or {exercise.given_shader("fragment")[0]: ""})
        if unbound:
            prog.release()
            return Compiled(None, messages + unbound, sources=sources, texts=texts,
                            written=written)
        return Compiled(prog, messages, bindings, sources, texts, written)

    # ---- meshes and targets ----------------------------------------------------------------

    def mesh(self, scene: Scene) -> GpuMesh:
        """The scene model's mesh on the GPU (cached: a battery shares a few)."""
        key = mesh_key(scene.model, scene.shading.mode)
        gm = self._meshes.get(key)
        if gm is None:
            if len(self._meshes) > 16:
                self._release_meshes()
            gm = self._meshes[key] = GpuMesh(self.ctx, mesh_for_model(scene.model,
                                                                      scene.shading.mode))
        return gm

    def _vao(self, prog: moderngl.Program, gm: GpuMesh,
             extra: tuple | None = None) -> moderngl.VertexArray:
        """``prog`` reading the mesh as ``position`` and ``normal``, and ``extra``.

        What the program does not read is skipped; ``extra`` is (a buffer, its format, the
        names) if given.
        """
        parts = [f if name in prog else f"{4 * int(f[0])}x"
                 for f, name in (("3f", "position"), ("3f", "normal"))]
        names = [name for name in ("position", "normal") if name in prog]
        content = [(gm.vbo, " ".join(parts) + " 16x", *names)] if names else []
        if extra is not None:
            content.append(extra)
        return self.ctx.vertex_array(prog, content, gm.ibo, index_element_size=4)

    def _target(self, kind: str, size: tuple[int, int]):
        """(framebuffer, colour textures, depth texture) of a kind, made once per size."""
        key = (kind, size)
        found = self._targets.get(key)
        if found is None:
            if len(self._targets) > 12:
                self._release_targets()
            count, dtype = {"picture": (1, "f1"), "unrounded": (1, "f4"),
                            "gbuffer": (2, "f4"), "gouraud": (3, "f4")}[kind]
            textures = [self.ctx.texture(size, 4, dtype=dtype) for _ in range(count)]
            depth = self.ctx.depth_texture(size)
            found = self._targets[key] = (self.ctx.framebuffer(textures, depth), textures, depth)
        return found

    def _begin(self, kind: str, size: tuple[int, int], clear: tuple[float, ...]):
        fbo, textures, depth = self._target(kind, size)
        self._use(fbo, size, clear)
        return fbo, textures, depth

    def _use(self, fbo: moderngl.Framebuffer, size: tuple[int, int],
             clear: tuple[float, ...]) -> None:
        ctx = self.ctx
        fbo.use()
        ctx.viewport = (0, 0, *size)
        ctx.scissor = None
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        ctx.front_face = "ccw"
        fbo.clear(*clear, depth=1.0)

    @staticmethod
    def _read(texture: moderngl.Texture, dtype: str) -> np.ndarray:
        w, h = texture.size
        data = np.frombuffer(texture.read(), dtype=np.uint8 if dtype == "f1" else np.float32)
        return data.reshape(h, w, -1)[::-1].copy()

    @staticmethod
    def _covered(depth: moderngl.Texture) -> np.ndarray:
        w, h = depth.size
        d = np.frombuffer(depth.read(), dtype=np.float32).reshape(h, w)[::-1]
        return d < 1.0

    # ---- drawing ----------------------------------------------------------------------------

    def draw(self, compiled: Compiled, scene: Scene, size: tuple[int, int],
             unrounded: bool = False) -> Picture:
        """The student's picture of the scene (``compiled.program`` must be there).

        ``unrounded``: into a float32 target instead of the framebuffer's 8 bits (the
        measurement of what float32 arithmetic costs, before the rounding); the image is then
        (H, W, 4) float32, unclamped.
        """
        prog = compiled.program
        values = lab_values(scene, size[0] / size[1])
        fill(prog, compiled.bindings, values)
        gm = self.mesh(scene)
        kind = "unrounded" if unrounded else "picture"
        _fbo, textures, depth = self._begin(kind, size, (*scene.shading.background, 1.0))
        self._draw_mesh(prog, gm)
        return Picture(self._read(textures[0], "f4" if unrounded else "f1"),
                       self._covered(depth))

    def draw_to(self, compiled: Compiled, scene: Scene, fbo: moderngl.Framebuffer,
                size: tuple[int, int]) -> None:
        """The student's picture of the scene drawn into ``fbo``, left on the GPU.

        The window's lab shows it as it is while a slider is dragged (no read-back); the
        grading draws with :meth:`draw`.
        """
        prog = compiled.program
        fill(prog, compiled.bindings, lab_values(scene, size[0] / size[1]))
        gm = self.mesh(scene)
        self._use(fbo, size, (*scene.shading.background, 1.0))
        self._draw_mesh(prog, gm)

    def _draw_mesh(self, prog: moderngl.Program, gm: GpuMesh, extra: tuple | None = None,
                   cache: bool = False) -> None:
        """Draw the mesh with ``prog``.

        The lab's own programs keep their vertex arrays (``cache``); a student's program gets
        a new one each draw (a program compiled later may reuse a freed one's GL name).
        """
        # A mirror turns the outside's counter-clockwise triangles clockwise on screen
        # (renderer.draw_model): the exercises' scales are positive, so front is ccw.
        key = (prog.glo, gm.vbo.glo)
        vao = self._vaos.get(key) if cache and extra is None else None
        if vao is None:
            vao = self._vao(prog, gm, extra)
            if cache and extra is None:
                self._vaos[key] = vao
        try:
            vao.render(moderngl.TRIANGLES)
        finally:
            if not (cache and extra is None):
                vao.release()

    def gbuffer(self, scene: Scene, size: tuple[int, int]) -> tuple[np.ndarray, ...]:
        """(covered, world positions, world normals as interpolated, front) at covered pixels.

        Drawn by the lab's vertex shader, so the normal is what a student's fragment shader
        receives (normalized per vertex, interpolated); eye space is mapped back to the
        world, where the core lights (the view is rigid: lengths and angles are kept).
        """
        values = lab_values(scene, size[0] / size[1])
        prog = self.gbuffer_program
        for name in ("myModelViewMatrix", "myModelViewProjectionMatrix", "myNormalMatrix"):
            prog[name].write(gl_bytes(values.value(name)))
        _fbo, textures, _depth = self._begin("gbuffer", size, (0.0, 0.0, 0.0, 0.0))
        self._draw_mesh(prog, self.mesh(scene), cache=True)
        pos = self._read(textures[0], "f4")
        nrm = self._read(textures[1], "f4")
        covered = nrm[..., 3] != 0.0
        to_world = eye_to_world(scene.camera)
        v = pos[covered][:, :3].astype(np.float64)
        n = nrm[covered][:, :3].astype(np.float64)
        world = v @ to_world[:3, :3].T + to_world[:3, 3]
        normals = n @ to_world[:3, :3].T
        return covered, world, normals, pos[covered][:, 3] > 0.0

    # ---- the reference -----------------------------------------------------------------------

    def reference(self, exercise: Exercise, scene: Scene, size: tuple[int, int],
                  equation: Equation = CORE, only: np.ndarray | None = None,
                  gbuffer: tuple[np.ndarray, ...] | None = None) -> Reference:
        """What the core (``equation``) allows at each pixel of the scene's draw.

        Args:
            exercise: The exercise (per vertex for Gouraud, else per fragment).
            scene: The scene as drawn (a mistake's varied scene for a mistake in the inputs).
            size: (width, height).
            equation: GL's equation or a variant.
            only: (H, W) bool: light only these pixels (a quick look at a few; per fragment).
            gbuffer: The scene's G-buffer if already drawn (:meth:`gbuffer`).
        """
        if exercise.per_vertex:
            return self._gouraud_reference(scene, size, equation)
        covered, world, normals, front = gbuffer if gbuffer is not None else \
            self.gbuffer(scene, size)
        if only is not None:
            keep = only[covered]
            covered = covered & only
            world, normals, front = world[keep], normals[keep], front[keep]
        with np.errstate(under="ignore"):
            lit = shade(scene, world, normals, front, equation=equation)
            allowed = _allowed(scene, lit, equation)
        return Reference(scene, equation, covered, allowed, lit, False,
                         tuple(scene.shading.background))

    def _vertices(self, scene: Scene) -> tuple[np.ndarray, np.ndarray]:
        mesh = self.mesh(scene).mesh
        m = model_matrix(scene.model)
        nm = model_normal_matrix(scene.model, m)
        return mesh.vertices @ m[:3, :3].T + m[:3, 3], mesh.normals @ nm.T

    def _interpolate(self, scene: Scene, size: tuple[int, int], columns: np.ndarray,
                     kind: str) -> tuple[np.ndarray, list[np.ndarray]]:
        """Per-vertex values (V, 4 k) interpolated over the scene's draw.

        Returns:
            (covered, k arrays of (covered pixels, 4)).
        """
        values = lab_values(scene, size[0] / size[1])
        prog = self.gouraud_program
        prog["myModelViewProjectionMatrix"].write(gl_bytes(values.matrices.mvp))
        gm = self.mesh(scene)
        data = np.zeros((len(gm.mesh.vertices), 12), dtype="f4")
        with np.errstate(under="ignore"):  # tiny terms (x^s of small x) become 0 in float32
            data[:, :columns.shape[1]] = columns
        buffer = self.ctx.buffer(data.tobytes())
        try:
            _fbo, textures, depth = self._begin(kind, size, (0.0, 0.0, 0.0, 0.0))
            names = [n for n in ("exact", "low", "high") if n in prog]
            fmt = " ".join("4f" if n in names else "16x" for n in ("exact", "low", "high"))
            self._draw_mesh(prog, gm, (buffer, fmt, *names))
            covered = self._covered(depth)
            return covered, [self._read(t, "f4")[covered].astype(np.float64) for t in textures]
        finally:
            buffer.release()

    def _gouraud_reference(self, scene: Scene, size: tuple[int, int],
                           equation: Equation) -> Reference:
        positions, normals = self._vertices(scene)
        with np.errstate(under="ignore"):
            lit = shade(scene, positions, normals, equation=equation)
            per_vertex = _allowed(scene, lit, equation, framebuffer=False)
        columns = np.hstack([per_vertex.exact, per_vertex.low, per_vertex.high])
        covered, (exact, low, high) = self._interpolate(scene, size, columns, "gouraud")
        # the framebuffer clamps after the interpolation
        exact, low, high = (np.clip(a, 0, 1) for a in (exact, low, high))
        loosened = np.any(low[:, :3] != high[:, :3], axis=1)
        allowed = Allowed(exact, low, high, loosened)
        return Reference(scene, equation, covered, allowed, lit, True,
                         tuple(scene.shading.background))

    def interpolated_terms(self, ref: Reference, size: tuple[int, int]) -> dict[str, np.ndarray]:
        """A Gouraud reference's terms at its covered pixels: name -> (covered, 3).

        The names are :func:`term_arrays`'; each is the vertices' term interpolated as the
        colour is.
        """
        if ref.terms is None:
            per_vertex = term_arrays(ref.lit)
            names = list(per_vertex)
            out: dict[str, np.ndarray] = {}
            for k in range(0, len(names), 3):
                chunk = names[k:k + 3]
                columns = np.hstack([np.hstack([per_vertex[n], np.ones((len(per_vertex[n]), 1))])
                                     for n in chunk])
                _covered, arrays = self._interpolate(ref.scene, size, columns, "gouraud")
                out.update({n: a[:, :3] for n, a in zip(chunk, arrays)})
            ref.terms = out
        return ref.terms

    # ---- freeing ------------------------------------------------------------------------------

    def _release_meshes(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        for gm in self._meshes.values():
            gm.release()
        self._meshes.clear()

    def _release_targets(self) -> None:
        if self.ctx.fbo in [t[0] for t in self._targets.values()]:
            (self.ctx.screen or self.ctx.detect_framebuffer(0)).use()
        for fbo, textures, depth in self._targets.values():
            fbo.release()
            for t in textures:
                t.release()
            depth.release()
        self._targets.clear()

    def release(self) -> None:
        """Free everything (not the context)."""
        self._release_meshes()
        self._release_targets()
        self.gbuffer_program.release()
        self.gouraud_program.release()


def _allowed(scene: Scene, lit: Lighting, equation: Equation,
             framebuffer: bool = True) -> Allowed:
    """What the core allows, with the specular factor free where it is pow(0, 0).

    GLSL leaves pow(0, 0) undefined (llvmpipe gives 0, GL's fixed function 1), so a student's
    shader is right either way there. Those points are not counted as loosened.
    """
    undefined = {i: (lit.Se == 0) & (lit.spec_dot[i] <= 0)
                 for i, world in enumerate(lit.in_world) if world is not None}
    allowed = allowed_colours(scene, lit, equation=equation, framebuffer=framebuffer,
                              free_specular=undefined)
    for mask in undefined.values():
        allowed.loosened &= ~mask
    return allowed


def term_arrays(lit: Lighting) -> dict[str, np.ndarray]:
    """The colour's terms at each point, each as it adds into the sum: name -> (N, 3).

    ``emission``, ``global_ambient``, then per light i ``ambient i``, ``diffuse i`` and
    ``specular i``, each times that light's attenuation and spot.
    """
    out = {"emission": lit.emission, "global_ambient": lit.global_ambient}
    for i, world in enumerate(lit.in_world):
        if world is None:
            continue
        weight = (lit.attenuation[i] * lit.spot[i])[:, None]
        for name in ("ambient", "diffuse", "specular"):
            out[f"{name} {i}"] = weight * getattr(lit, name)[i]
    return out
