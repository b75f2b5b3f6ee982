"""Draws the scene's model with the program its feature key picks.

Data flows one way: the scene picks the mesh (cached GPU buffers) and the program (cached per
feature key), fills the uniforms, and the model is drawn with the view and projection the
caller gives (the screen view's camera or the world view's outside camera). The lighting is
always the scene's: in the world view the model shows the colours the scene's eye sees.

GL draws with culling off (its default, and the tutors'), so every back face is rasterized
and, per fragment, lit before the depth test hides it behind the front one. Where that can
change no pixel the back faces are culled: a closed mesh, its faces wound outwards
(:func:`closed_outwards`), wholly in front of the camera's near plane (the camera outside it,
nothing of it clipped away). Every ray from the eye then meets a front face before any back
face: the picture is the same, bit for bit, at half the fragment work.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import moderngl
import numpy as np

from pv112demo.exact import proxy_mesh
from pv112demo.gpu.normal_overlay import NormalOverlay
from pv112demo.gpu.programs import (
    UNLIT_MODES,
    FeatureKey,
    ProgramCache,
    feature_key,
    set_exact_uniforms,
    set_lighting_uniforms,
)
from pv112demo.meshes import Mesh, mesh_for_model, mesh_key
from pv112demo.normals import model_normal_matrix
from pv112demo.scene import Scene
from pv112demo.transforms import gl_bytes, is_mirror
from pv112demo.transforms import model_matrix as scene_model_matrix

#: Interleaved vertex layout: position, normal, colour (white where the mesh has none).
VERTEX_FORMAT = "3f 3f 4f"
VERTEX_ATTRIBUTES = ("in_position", "in_normal", "in_color")


class GpuMesh:
    """A mesh in GPU buffers (float32), with one vertex array per program.

    Attributes:
        mesh: The CPU mesh it came from.
        has_colors: Whether the mesh brought colours of its own.
    """

    def __init__(self, ctx: moderngl.Context, mesh: Mesh) -> None:
        self.ctx = ctx
        self.mesh = mesh
        self.has_colors = mesh.colors is not None
        colors = mesh.colors if mesh.colors is not None else np.ones((len(mesh.vertices), 4))
        data = np.hstack([mesh.vertices, mesh.normals, colors]).astype("f4")
        self.vbo = ctx.buffer(data.tobytes())
        self.ibo = ctx.buffer(np.ascontiguousarray(mesh.faces, dtype="u4").tobytes())
        self.vertex_count = 3 * len(mesh.faces)
        self._vaos: dict[int, moderngl.VertexArray] = {}

    @cached_property
    def closed(self) -> bool:
        """Whether the mesh is closed with its faces wound outwards (see the module)."""
        return closed_outwards(self.mesh.vertices, self.mesh.faces)

    @cached_property
    def corners(self) -> np.ndarray:
        """(8, 4) the corners of the mesh's bounding box, homogeneous (object space)."""
        v = np.asarray(self.mesh.vertices, dtype=np.float64)
        lo, hi = v.min(axis=0), v.max(axis=0)
        return np.array([[x, y, z, 1.0] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                         for z in (lo[2], hi[2])])

    def hides_back_faces(self, clip_matrix: np.ndarray) -> bool:
        """Whether culling back faces changes no pixel drawn with ``clip_matrix`` (P V M).

        The mesh is closed and outward, and its bounding box lies wholly beyond the near
        plane (clip z > -w at every corner): the camera is outside, nothing is clipped.
        """
        if not self.closed:
            return False
        clip = self.corners @ np.asarray(clip_matrix, dtype=np.float64).T
        w = clip[:, 3]
        return bool(np.all(w > 0.0) and np.all(clip[:, 2] + w > 1e-9 * w))

    def content(self, prog: moderngl.Program) -> tuple:
        """The vertex buffer as ``prog`` reads it (attributes it lacks skipped as padding)."""
        fmt = " ".join(f if name in prog else f"{4 * int(f[0])}x"
                       for f, name in zip(VERTEX_FORMAT.split(), VERTEX_ATTRIBUTES))
        return (self.vbo, fmt, *[name for name in VERTEX_ATTRIBUTES if name in prog])

    def vao(self, prog: moderngl.Program) -> moderngl.VertexArray:
        """The indexed vertex array binding this mesh to ``prog`` (cached per program)."""
        vao = self._vaos.get(prog.glo)
        if vao is None:
            vao = self.ctx.vertex_array(prog, [self.content(prog)], self.ibo,
                                        index_element_size=4)
            self._vaos[prog.glo] = vao
        return vao

    def release(self) -> None:
        """Free the GPU buffers."""
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        self.vbo.release()
        self.ibo.release()


def closed_outwards(vertices: np.ndarray, faces: np.ndarray) -> bool:
    """Whether the triangles close a volume, wound counter-clockwise seen from outside.

    Vertices at the same place are one (seams split them for their normals or colours); then
    every directed edge must occur once and its reverse once (closed, consistently wound),
    and the signed volume must be positive (outwards, not inside out).
    """
    v = np.ascontiguousarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if not len(f) or not len(v):
        return False
    same = v + 0.0  # -0.0 becomes 0.0: the same place, compared as bytes
    _, ids = np.unique(same.view(np.dtype((np.void, 24))).ravel(), return_inverse=True)
    f = ids.reshape(-1)[f]
    a, b = f, np.roll(f, -1, axis=1)
    if (a == b).any():  # a degenerate triangle: no orientation to go by
        return False
    n = np.int64(ids.max() + 1)
    edges = np.sort((a * n + b).ravel())
    if (edges[1:] == edges[:-1]).any():
        return False
    reverse = (b * n + a).ravel()
    k = np.minimum(np.searchsorted(edges, reverse), len(edges) - 1)
    if not (edges[k] == reverse).all():
        return False
    p = v[np.asarray(faces, dtype=np.int64).reshape(-1, 3)]
    volume = float(np.einsum("ij,ij->", p[:, 0], np.cross(p[:, 1], p[:, 2])))
    return volume > 0.0


@dataclass(frozen=True)
class _MeshKey:
    model: tuple
    flat: bool


class Renderer:
    """Owns the program cache and the model's GPU mesh; draws the model for a camera.

    Attributes:
        programs: The compile cache (one program per feature key).
        normal_overlay: The drawn normals (``model.show_normals``, ``model.picked_vertex``).
    """

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.programs = ProgramCache(ctx)
        self._meshes: dict[_MeshKey, GpuMesh] = {}
        self._proxies: dict[str, GpuMesh] = {}
        self.normal_overlay = NormalOverlay(ctx)

    def gpu_mesh(self, scene: Scene, flat: bool = False) -> GpuMesh:
        """The scene model's mesh on the GPU (unindexed with face normals for flat shading)."""
        key = _MeshKey(mesh_key(scene.model, scene.shading.mode), flat)
        gm = self._meshes.get(key)
        if gm is None:
            # Only the current model (smooth and flat) is kept: switching models frees the old.
            for old_key in [k for k in self._meshes if k.model != key.model]:
                self._meshes.pop(old_key).release()
            mesh = mesh_for_model(scene.model, scene.shading.mode)
            gm = GpuMesh(self.ctx, mesh.unindexed() if flat else mesh)
            self._meshes[key] = gm
        return gm

    @staticmethod
    def flat_mesh(scene: Scene, mode: str) -> bool:
        """Whether ``mode`` draws the unindexed face-normal mesh (flat, and its G-buffer)."""
        return mode == "flat" or (mode in UNLIT_MODES and scene.shading.mode == "flat")

    def key_for(self, scene: Scene, mode: str | None = None, general: bool = False) -> FeatureKey:
        """The feature key the scene draws with (mode overrides the scene's shading mode)."""
        mode = mode or scene.shading.mode
        if scene.model.exact_in(scene.shading.mode if mode in UNLIT_MODES else mode):
            colors = False  # the exact shapes have no colours of their own (nor a mesh built)
        else:
            colors = self.gpu_mesh(scene, flat=self.flat_mesh(scene, mode)).has_colors
        return feature_key(scene, mode=mode, general=general,
                           color_material=colors and scene.model.vertex_colors)

    def mesh_for(self, scene: Scene, key: FeatureKey) -> GpuMesh:
        """What ``key`` rasterizes: the exact surface's proxy, or the model's triangles."""
        if key.exact:
            gm = self._proxies.get(key.exact)
            if gm is None:
                gm = self._proxies[key.exact] = GpuMesh(self.ctx, proxy_mesh(key.exact))
            return gm
        return self.gpu_mesh(scene, flat=self.flat_mesh(scene, key.mode))

    def draw_model(self, scene: Scene, view: np.ndarray, projection: np.ndarray,
                   mode: str | None = None, general: bool = False,
                   constant_color: tuple[float, ...] = (1.0, 1.0, 1.0, 1.0),
                   model_matrix: np.ndarray | None = None) -> FeatureKey:
        """Draw the model into the bound framebuffer.

        Args:
            scene: The scene (model and its transform, lights, materials, shading mode).
            view: 4x4 world-to-eye matrix of the camera looking.
            projection: 4x4 projection of that camera.
            mode: Override the shading mode ("gbuffer", "constant" for tests and benchmarks).
            general: Use the general program instead of the specialized one.
            constant_color: The colour of the "constant" mode.
            model_matrix: A 4x4 object-to-world matrix drawn instead of the scene model's
                (tests: shear, mirror, non-uniform scale); normals get its inverse transpose.

        Returns:
            The feature key that drew it.
        """
        mode = mode or scene.shading.mode
        key = self.key_for(scene, mode, general)
        prog = self.programs.get(key)
        m = scene_model_matrix(scene.model) if model_matrix is None else np.asarray(model_matrix)
        prog["model"].write(gl_bytes(m))
        if prog.get("normal_matrix", None) is not None:
            prog["normal_matrix"].write(gl_bytes(model_normal_matrix(scene.model, m)))
        prog["view_projection"].write(gl_bytes(projection @ view))
        if prog.get("constant_color", None) is not None:
            prog["constant_color"].value = tuple(constant_color)
        set_lighting_uniforms(prog, scene, key)
        gm = self.mesh_for(scene, key)
        vao = gm.vao(prog)
        ctx = self.ctx
        # A mirror turns the outside's counter-clockwise triangles clockwise on screen: they
        # stay the front faces (front material, culling) by declaring clockwise the front.
        ctx.front_face = "cw" if is_mirror(m) else "ccw"
        cull = None
        if key.exact:
            set_exact_uniforms(prog, m, view)
            # Only the convex proxy's back faces: each pixel's ray leaves it exactly once,
            # from outside or from inside (exact.py), so each pixel is intersected once. (The
            # views draw with culling off, as GL's default; it is off again afterwards.)
            cull = "front"
        elif gm.hides_back_faces(projection @ view @ m):
            cull = "back"  # hidden anyway (see the module): not lit for nothing
        if cull is not None:
            ctx.enable(moderngl.CULL_FACE)
            ctx.cull_face = cull
        try:
            vao.render(moderngl.TRIANGLES)
        finally:
            ctx.front_face = "ccw"
            if cull is not None:
                ctx.cull_face = "back"
                ctx.disable(moderngl.CULL_FACE)
        return key

    def draw_normals(self, scene: Scene, view: np.ndarray, projection: np.ndarray) -> int:
        """Draw the normals the scene asks to see (after the model); returns how many."""
        return self.normal_overlay.draw(scene, view, projection)

    def release(self) -> None:
        """Free programs, meshes and the drawn normals."""
        for gm in [*self._meshes.values(), *self._proxies.values()]:
            gm.release()
        self._meshes.clear()
        self._proxies.clear()
        self.programs.release()
        self.normal_overlay.release()
