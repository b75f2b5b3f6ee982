"""Normals you can see (slides 2, 3, 5): face and vertex normals drawn as line segments.

``[model] show_normals`` draws face normals (from each triangle's centroid: slide 2's cross
product) and vertex normals (from each vertex: the ones the mesh is lit with, slide 3) in two
colours, in both views. A segment starts on the surface and points along the normal *in use*:
mapped by the scene's normal matrix (:func:`pv112demo.normals.model_normal_matrix`), so with
``normal_matrix = "model"`` they visibly leave the surface's perpendicular. Whenever the scene's
normal matrix is not the right one, the right ones (the inverse transpose) are drawn beside
them, faint white. ``[model] picked_vertex`` draws that vertex's average, area- and angle-weighted
normals together, longer and on top of everything (slide 3 and what it leaves out).

Each set is one instanced line draw (``shaders/normals.vert``): a per-instance buffer of
(origin, normal) in model space, uploaded once per mesh, so moving a slider uploads nothing
(100k triangles: 100k face normals, 2.4 MB, drawn as 200k line vertices; on llvmpipe such a
set costs about three times the lit model's own render, on a GPU next to nothing; the views
re-render only when the scene changes). The picked vertex's wide normals are quads, not wide
lines: a forward-compatible core context (macOS's) refuses any line width above 1.
:func:`segments` computes the same segments in float64 on the CPU; the tests hold the
shader to it.
"""

from __future__ import annotations

import moderngl
import numpy as np

from pv112demo.gpu.programs import load_source
from pv112demo.i18n import N_
from pv112demo.meshes import Mesh, mesh_for_model, welded_vertex_normal
from pv112demo.normals import face_normals, model_normal_matrix, normal_matrix
from pv112demo.scene import VERTEX_WEIGHTS, Model, Scene
from pv112demo.shading import safe_normalize
from pv112demo.transforms import gl_bytes, model_matrix

#: Colours of the drawn normals: face normals yellow, vertex normals cyan.
FACE_COLOR = (1.0, 0.8, 0.15, 1.0)
VERTEX_COLOR = (0.25, 0.85, 1.0, 1.0)
#: The picked vertex's three normals (the panel says which is which in the same colours).
WEIGHTING_COLORS = {"average": (1.0, 0.3, 0.3, 1.0), "area": (0.3, 1.0, 0.3, 1.0),
                    "angle": (0.7, 0.45, 1.0, 1.0)}
WEIGHTING_COLOR_NAMES = {"average": N_("red"), "area": N_("green"), "angle": N_("violet")}
#: The right normals drawn beside the wrong ones: white, faint.
RIGHT_FAINT = (1.0, 1.0, 1.0, 0.45)
#: The picked vertex's normals are this many times normal_length, and this wide (pixels).
PICKED_LENGTH = 3.0
PICKED_WIDTH = 3.0
#: Which sets each ``show_normals`` value draws.
SETS = {"none": (), "face": ("face",), "vertex": ("vertex",), "both": ("face", "vertex")}


def normal_sources(mesh: Mesh, which: str) -> tuple[np.ndarray, np.ndarray]:
    """Where each normal of a set starts and the normal, in model space.

    Args:
        mesh: The model's mesh.
        which: "face" (each triangle's centroid and unit face normal; degenerate triangles,
            which have none, are left out) or "vertex" (each vertex and its normal).

    Returns:
        (origins (N, 3), normals (N, 3)) float64.
    """
    if which == "face":
        fn, valid = face_normals(mesh.vertices, mesh.faces)
        centroids = mesh.vertices[mesh.faces].mean(axis=1)
        return centroids[valid], fn[valid]
    if which == "vertex":
        return np.asarray(mesh.vertices), np.asarray(mesh.normals)
    raise ValueError(f"which must be 'face' or 'vertex', not {which!r}")


def weighting_normals(mesh: Mesh, vertex: int) -> dict[str, np.ndarray]:
    """The average, area- and angle-weighted vertex normals of one vertex, model space.

    Computed on the mesh welded by position (as ``model.normals`` computes them), so every
    face touching the vertex's position counts, whichever copy of it the index names; from
    those faces alone (a whole fine mesh, three times, froze the window for a minute).
    """
    return welded_vertex_normal(mesh.vertices, mesh.faces, vertex, VERTEX_WEIGHTS)


def segments(model: Model, origins: np.ndarray, normals: np.ndarray, length: float,
             matrix: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The drawn segments in world space, float64: what ``normals.vert`` computes.

    Args:
        model: The scene's model (its transform and its normal matrix).
        origins: (N, 3) model-space start points.
        normals: (N, 3) model-space normals.
        length: Segment length in world units.
        matrix: The normal matrix to use instead of the scene's (the faint right ones).

    Returns:
        (starts (N, 3), ends (N, 3)).
    """
    m = model_matrix(model)
    nm = model_normal_matrix(model, m) if matrix is None else matrix
    starts = np.asarray(origins, dtype=np.float64) @ m[:3, :3].T + m[:3, 3]
    directions = safe_normalize(np.asarray(normals, dtype=np.float64) @ nm.T)
    return starts, starts + length * directions


def pick_vertex(scene: Scene, view: np.ndarray, projection: np.ndarray, x: float, y: float,
                size: tuple[int, int], radius: float = 24.0) -> int | None:
    """The vertex nearest a pixel of a view that faces the eye, within ``radius`` pixels.

    Args:
        scene: The scene (its model and transform).
        view: The view's world-to-eye matrix.
        projection: Its projection.
        x: Pixel column, from the left.
        y: Pixel row, from the top.
        size: The view's (width, height) in pixels.
        radius: How far (pixels) from the point a vertex may be.

    Returns:
        The vertex's index in the model's mesh, or None when none is near enough.
    """
    mesh = mesh_for_model(scene.model, scene.shading.mode)
    m = model_matrix(scene.model)
    world = mesh.vertices @ m[:3, :3].T + m[:3, 3]
    # Facing the eye by the true normal: which side is out is geometry, not the scene's choice.
    outward = mesh.normals @ normal_matrix(m).T
    eye = np.linalg.inv(view)[:3, 3]
    facing = np.einsum("ij,ij->i", outward, eye - world) > 0
    clip = np.hstack([world, np.ones((len(world), 1))]) @ (projection @ view).T
    w = clip[:, 3]
    ahead = w > 1e-9
    ndc = clip[:, :2] / np.where(ahead, w, 1.0)[:, None]
    px = (ndc[:, 0] + 1) / 2 * size[0]
    py = (1 - ndc[:, 1]) / 2 * size[1]
    d2 = (px - x) ** 2 + (py - y) ** 2
    d2[~(facing & ahead)] = np.inf
    if not len(d2) or not np.isfinite(d2.min()):
        return None
    k = int(np.argmin(d2))
    return k if d2[k] <= radius * radius else None


class _Instances:
    """One set's per-instance buffer (origin, normal as float32) and its vertex array."""

    def __init__(self, ctx: moderngl.Context, program: moderngl.Program,
                 origins: np.ndarray, normals: np.ndarray) -> None:
        data = np.hstack([origins, normals]).astype("f4")
        self.count = len(data)
        self.buffer = ctx.buffer(data.tobytes() if self.count else b"\0" * 24)
        self.vao = ctx.vertex_array(program, [(self.buffer, "3f 3f/i", "in_origin",
                                               "in_normal")])

    def release(self) -> None:
        self.vao.release()
        self.buffer.release()


class NormalOverlay:
    """Draws the scene's normals into the bound framebuffer (after the model, same depth).

    Attributes:
        program: ``normals.vert`` / ``normals.frag``.
        drawn: How many segments the last :meth:`draw` drew (tests, the panel).
    """

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._program: moderngl.Program | None = None
        self._wide_program: moderngl.Program | None = None
        self._mesh: Mesh | None = None
        self._sets: dict[object, _Instances] = {}
        self._picked: tuple[int, dict[str, np.ndarray]] | None = None  # of self._mesh
        self.drawn = 0

    @property
    def program(self) -> moderngl.Program:
        """The segments' program, compiled on first use (most scenes draw no normals)."""
        if self._program is None:
            self._program = self.ctx.program(vertex_shader=load_source("normals.vert"),
                                             fragment_shader=load_source("normals.frag"))
        return self._program

    @property
    def wide_program(self) -> moderngl.Program:
        """The same segments as quads ``PICKED_WIDTH`` pixels wide (``#define WIDE``)."""
        if self._wide_program is None:
            self._wide_program = self.ctx.program(
                vertex_shader=load_source("normals.vert", "#define WIDE\n"),
                fragment_shader=load_source("normals.frag"))
        return self._wide_program

    def instances(self, mesh: Mesh, key: object) -> _Instances:
        """The buffer of a set ("face", "vertex", or ("picked", vertex, weighting)) of a mesh.

        Only the current mesh's sets are kept: a new mesh frees the old one's.
        """
        if mesh is not self._mesh:
            self._free()
            self._mesh = mesh
        inst = self._sets.get(key)
        if inst is None:
            program = self.program
            if isinstance(key, tuple):
                _kind, vertex, weighting = key
                origins = mesh.vertices[vertex][None]
                if self._picked is None or self._picked[0] != vertex:  # once, not per weighting
                    self._picked = (vertex, weighting_normals(mesh, vertex))
                normals = self._picked[1][weighting][None]
                program = self.wide_program
            else:
                origins, normals = normal_sources(mesh, key)
            inst = self._sets[key] = _Instances(self.ctx, program, origins, normals)
        return inst

    def draw(self, scene: Scene, view: np.ndarray, projection: np.ndarray) -> int:
        """Draw what ``scene.model`` asks for; returns the number of segments drawn."""
        model = scene.model
        sets = SETS[model.show_normals]
        mesh = mesh_for_model(model, scene.shading.mode)
        picked = 0 <= model.picked_vertex < len(mesh.vertices)
        self.drawn = 0
        if not sets and not picked:
            return 0
        m = model_matrix(model)
        nm = model_normal_matrix(model, m)
        right = normal_matrix(m) if model.normal_matrix != "inverse_transpose" else None
        ctx = self.ctx
        programs = [self.program] + ([self.wide_program] if picked else [])
        for prog in programs:
            prog["model"].write(gl_bytes(m))
            prog["view_projection"].write(gl_bytes(projection @ view))
        if picked:
            self.wide_program["viewport"].value = tuple(float(v) for v in ctx.viewport[2:])
            self.wide_program["line_width"].value = PICKED_WIDTH
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        try:
            for which in sets:
                inst = self.instances(mesh, which)
                color = FACE_COLOR if which == "face" else VERTEX_COLOR
                if right is not None:  # the right ones, faint, beside the scene's wrong ones
                    ctx.enable(moderngl.BLEND)  # only here: blending costs llvmpipe ~10 %
                    self._lines(inst, right, model.normal_length, RIGHT_FAINT)
                    ctx.disable(moderngl.BLEND)
                self._lines(inst, nm, model.normal_length, color)
            if picked:
                # On top, wide: the one vertex the weighting is about must never hide.
                ctx.disable(moderngl.DEPTH_TEST)
                for weighting, color in WEIGHTING_COLORS.items():
                    inst = self.instances(mesh, ("picked", model.picked_vertex, weighting))
                    self._lines(inst, nm, PICKED_LENGTH * model.normal_length, color,
                                self.wide_program)
        finally:
            ctx.disable(moderngl.BLEND)
            ctx.enable(moderngl.DEPTH_TEST)
        return self.drawn

    def _lines(self, inst: _Instances, nm: np.ndarray, length: float,
               color: tuple[float, ...], prog: moderngl.Program | None = None) -> None:
        if not inst.count:
            return
        wide = prog is not None
        prog = prog or self.program
        prog["normal_matrix"].write(gl_bytes(nm))
        prog["normal_length"].value = float(length)
        prog["color"].value = tuple(color)
        if wide:
            inst.vao.render(moderngl.TRIANGLES, vertices=6, instances=inst.count)
        else:
            inst.vao.render(moderngl.LINES, vertices=2, instances=inst.count)
        self.drawn += inst.count

    def _free(self) -> None:
        for inst in self._sets.values():
            inst.release()
        self._sets.clear()
        self._mesh = None
        self._picked = None

    def release(self) -> None:
        """Free the GL objects."""
        self._free()
        for prog in (self._program, self._wide_program):
            if prog is not None:
                prog.release()
        self._program = self._wide_program = None
