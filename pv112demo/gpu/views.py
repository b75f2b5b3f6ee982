"""The two 3D views, each rendered offscreen at its on-screen size.

* :func:`render_screen_view`: what the eye sees (``gluLookAt`` + ``gluPerspective`` of the
  scene's camera, the scene's background);
* :class:`WorldViewRenderer`: the scene from outside (the world view's orbit camera, black
  background): the model lit exactly as the eye sees it, plus the gizmos of
  :mod:`pv112demo.gpu.gizmos` and their labels (:mod:`pv112demo.gpu.labels`);
  :func:`frame_distance` is how far out that camera must be to show the eye, the model and
  every light.

Both draw the normals the scene asks to see (:mod:`pv112demo.gpu.normal_overlay`) over the
model.

Both draw into a :class:`RenderTarget` (an RGBA8 texture and a depth buffer) that screenshots
read back, or into a :class:`Region` of another framebuffer: the window's own picture, where
the window draws its views straight in (no texture, no copy).
"""

from __future__ import annotations

import dataclasses
import math

import moderngl
import numpy as np

from pv112demo import i18n
from pv112demo.gpu.gizmos import (
    EYE_AXIS,
    build_gizmos,
    directional_distance,
    frustum_corners,
    light_anchor,
    place_labels,
)
from pv112demo.gpu.labels import LabelPainter, label_pixels, measure
from pv112demo.gpu.programs import UNLIT_MODES, load_source
from pv112demo.gpu.renderer import Renderer
from pv112demo.scene import Scene
from pv112demo.shading import light_in_world
from pv112demo.transforms import (
    eye_frame,
    gl_bytes,
    model_matrix,
    perspective,
    vector_norm,
    view_matrix,
    world_view_matrix,
)

WORLD_BACKGROUND = (0.0, 0.0, 0.0)
#: The world view's near plane, unless its far plane must be so far that depth precision
#: needs a farther one (far / near is at most WORLD_DEPTH_RATIO).
WORLD_NEAR = 0.05
#: far / near of the world view: a 24-bit depth buffer still separates the gizmos cleanly.
WORLD_DEPTH_RATIO = 1.0e4
#: Every model lies within this distance of the origin (the cube [-1, 1]^3: files are
#: unitized to extent 2, and so are the built-in shapes).
MODEL_RADIUS = math.sqrt(3.0)


class RenderTarget:
    """An offscreen colour texture with a depth buffer, resized on demand."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int],
                 color_format: str = "f1", attachments: int = 1) -> None:
        self.ctx = ctx
        self.color_format = color_format
        self.attachments = attachments
        self.size = (0, 0)
        self.textures: list[moderngl.Texture] = []
        self.depth: moderngl.Renderbuffer | None = None
        self.fbo: moderngl.Framebuffer | None = None
        self.resize(size)

    @property
    def texture(self) -> moderngl.Texture:
        """The (first) colour texture."""
        return self.textures[0]

    def resize(self, size: tuple[int, int]) -> bool:
        """Make the target ``size`` (width, height) pixels; returns whether it changed."""
        size = (max(1, int(size[0])), max(1, int(size[1])))
        if size == self.size:
            return False
        self._free()
        self.size = size
        self.textures = [self.ctx.texture(size, 4, dtype=self.color_format)
                         for _ in range(self.attachments)]
        for t in self.textures:
            t.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.depth = self.ctx.depth_renderbuffer(size)
        self.fbo = self.ctx.framebuffer(self.textures, self.depth)
        return True

    def read(self, attachment: int = 0) -> np.ndarray:
        """The pixels, top row first: (H, W, 4) uint8 or float32."""
        dtype = np.uint8 if self.color_format == "f1" else np.float32
        data = self.fbo.read(components=4, attachment=attachment, dtype=self.color_format)
        img = np.frombuffer(data, dtype=dtype).reshape(self.size[1], self.size[0], 4)
        return img[::-1].copy()

    def _free(self) -> None:
        if self.fbo is not None and self.ctx.fbo is self.fbo:
            # moderngl rebinds ctx.fbo after creating a framebuffer: it must not be a deleted
            # one (GL_INVALID_OPERATION). Park on the default framebuffer (0) instead.
            (self.ctx.screen or self.ctx.detect_framebuffer(0)).use()
        for obj in [self.fbo, self.depth, *self.textures]:
            if obj is not None:
                obj.release()
        self.textures, self.depth, self.fbo = [], None, None

    def release(self) -> None:
        """Free the GL objects."""
        self._free()


class Region:
    """A rectangle of another framebuffer that a view draws into, as into a target of its own.

    Attributes:
        ctx: The context.
        fbo: The framebuffer (with a depth buffer): the window's.
        size: The view's size in pixels.
        origin: Its lower-left corner in the framebuffer (GL's origin, bottom-left).
        clip: The part to draw (x, y from the bottom, width, height), absolute; None: all.
    """

    def __init__(self, ctx: moderngl.Context, fbo: moderngl.Framebuffer, size: tuple[int, int],
                 origin: tuple[int, int],
                 clip: tuple[int, int, int, int] | None = None) -> None:
        self.ctx, self.fbo, self.size, self.origin, self.clip = ctx, fbo, size, origin, clip


def _box(target: RenderTarget | Region,
         scissor: tuple[int, int, int, int] | None) -> tuple[int, int, int, int] | None:
    """The scissor box in the framebuffer: ``scissor`` (view pixels) within the region's clip.

    None for a target of its own drawn whole (no scissor, as always).
    """
    if not isinstance(target, Region):
        return scissor
    ox, oy = target.origin
    x, y, w, h = (0, 0, *target.size) if scissor is None else scissor
    x0, y0, x1, y1 = ox + x, oy + y, ox + x + w, oy + y + h
    if target.clip is not None:
        cx, cy, cw, ch = target.clip
        x0, y0, x1, y1 = max(x0, cx), max(y0, cy), min(x1, cx + cw), min(y1, cy + ch)
    return (x0, y0, max(0, x1 - x0), max(0, y1 - y0))


def screen_camera(scene: Scene, aspect: float) -> tuple[np.ndarray, np.ndarray]:
    """(view, projection) of the scene's camera for a view of this aspect."""
    cam = scene.camera
    return view_matrix(cam), perspective(cam.fovy, aspect, cam.near, cam.far)


def to_pixels(view: np.ndarray, projection: np.ndarray, size: tuple[int, int],
              points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where world points appear in a view of ``size`` drawn with these matrices.

    Returns:
        (N, 2) pixel coordinates (column, row from the top; pixel centres at .5) and (N,)
        whether each point is in front of the camera (the others' coordinates mean nothing).
    """
    p = np.asarray(points, float).reshape(-1, 3)
    clip = np.hstack([p, np.ones((len(p), 1))]) @ (projection @ view).T
    in_front = clip[:, 3] > 1e-12
    w = np.where(in_front, clip[:, 3], 1.0)
    x = (clip[:, 0] / w + 1.0) / 2.0 * size[0]
    y = (1.0 - clip[:, 1] / w) / 2.0 * size[1]
    return np.stack([x, y], axis=1), in_front


def world_clip(scene: Scene) -> tuple[float, float]:
    """(near, far) of the outside camera, derived from what the scene draws.

    The camera orbits the origin at ``world_view.distance``, so a point r from the origin is
    at most distance + r away. The far plane is beyond the model always, and beyond the eye,
    the centre, the eye's far plane and every light as drawn while far / near stays within
    WORLD_DEPTH_RATIO of WORLD_NEAR; when the model alone needs more, the near plane moves
    out (nothing is that close to a camera so far away).
    """
    d = scene.world_view.distance
    cam = scene.camera
    reach = [MODEL_RADIUS, float(vector_norm(cam.center)),
             float(vector_norm(cam.eye)) + cam.far]
    directional = directional_distance(scene)
    reach += [float(vector_norm(light_anchor(light_in_world(light, scene).position,
                                                directional)[0]))
              for _, light in scene.enabled_lights()]
    must = 1.01 * (d + MODEL_RADIUS)
    far = min(1.01 * (d + max(reach)), WORLD_NEAR * WORLD_DEPTH_RATIO)
    far = max(far, must)
    return max(WORLD_NEAR, far / WORLD_DEPTH_RATIO), far


def world_camera(scene: Scene, aspect: float) -> tuple[np.ndarray, np.ndarray]:
    """(view, projection) of the outside camera (clip planes: :func:`world_clip`)."""
    wv = scene.world_view
    return world_view_matrix(wv), perspective(wv.fovy, aspect, *world_clip(scene))


#: The labels' largest share of the view's height when the window asks for a larger size.
LABEL_MOST = 1.0 / 12.0
#: Share of the view's half-width and half-height that framing fills (room for the labels).
FRAME_FILL = 0.82


def framed_points(scene: Scene, screen_aspect: float, mesh_bounds: np.ndarray) -> np.ndarray:
    """What the world view must show: the eye, the model, every light (and a little more).

    The eye and its axes, the near plane, the center, the model (its bounding box through the
    model matrix) and every enabled light as drawn.

    Args:
        scene: The scene.
        screen_aspect: The screen view's width / height (the near plane's shape).
        mesh_bounds: (2, 3) the mesh's lowest and highest corner in object space.
    """
    eye, s, u, f = eye_frame(scene.camera)
    near, _far = frustum_corners(scene.camera, screen_aspect)
    lo, hi = np.asarray(mesh_bounds, float)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])])
    m = model_matrix(scene.model)
    model = corners @ m[:3, :3].T + m[:3, 3]
    directional = directional_distance(scene)
    lights = [light_anchor(light_in_world(light, scene).position, directional)[0]
              for _, light in scene.enabled_lights()]
    axes = [eye + EYE_AXIS * v for v in (s, u, -f)]
    return np.vstack([eye, *axes, near, np.asarray(scene.camera.center, float), model,
                      *lights])


def frame_distance(scene: Scene, world_aspect: float, screen_aspect: float,
                   mesh_bounds: np.ndarray) -> float:
    """The world view's distance at which all of :func:`framed_points` is in the view.

    The orbit camera keeps its yaw and pitch and looks at the origin; a point at camera-frame
    (x, y, z) is inside when |x| <= (d - z) tan(fovx / 2) and |y| <= (d - z) tan(fovy / 2),
    both times FRAME_FILL, so d is the largest of z + |x| / tx and z + |y| / ty.
    """
    wv = scene.world_view
    rotation = world_view_matrix(dataclasses.replace(wv, distance=0.0))[:3, :3]
    p = framed_points(scene, screen_aspect, mesh_bounds) @ rotation.T
    ty = math.tan(math.radians(wv.fovy) / 2.0) * FRAME_FILL
    tx = ty * world_aspect
    d = np.maximum(p[:, 2] + np.abs(p[:, 0]) / tx, p[:, 2] + np.abs(p[:, 1]) / ty)
    return float(np.max(d))


def _begin(target: RenderTarget | Region, background: tuple[float, ...], alpha: float = 1.0,
           scissor: tuple[int, int, int, int] | None = None) -> None:
    ctx = target.ctx
    target.fbo.use()
    ctx.viewport = (*getattr(target, "origin", (0, 0)), *target.size)
    ctx.scissor = None
    ctx.enable_only(moderngl.DEPTH_TEST)
    ctx.depth_func = "<"
    box = _box(target, scissor)
    target.fbo.clear(*background[:3], alpha, depth=1.0, viewport=box)
    ctx.scissor = box


def render_screen_view(renderer: Renderer, scene: Scene, target: RenderTarget | Region,
                       mode: str | None = None, general: bool = False,
                       scissor: tuple[int, int, int, int] | None = None,
                       model_matrix: np.ndarray | None = None) -> None:
    """Draw what the scene's eye sees into ``target``.

    ``scissor`` (x, y from the bottom, width, height) limits clearing and drawing to a box:
    the probe rasterizes only the pixels it reads. ``model_matrix``: see ``draw_model``.
    """
    if mode == "gbuffer":
        _begin(target, (0.0, 0.0, 0.0), alpha=0.0, scissor=scissor)  # alpha 0: not covered
    else:
        _begin(target, scene.shading.background, scissor=scissor)
    w, h = target.size
    view, proj = screen_camera(scene, w / h)
    try:
        renderer.draw_model(scene, view, proj, mode=mode, general=general,
                            model_matrix=model_matrix)
        if mode not in UNLIT_MODES:  # the G-buffer and the benchmark's floor are the model alone
            renderer.draw_normals(scene, view, proj)
    finally:
        target.ctx.scissor = None


class WorldViewRenderer:
    """Draws the world-space view: the model (if shown) and the gizmos."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.labels = LabelPainter(ctx)
        self.program = ctx.program(vertex_shader=load_source("gizmo.vert"),
                                   fragment_shader=load_source("gizmo.frag"))
        self.vbo = ctx.buffer(reserve=4096)
        # Orphaning keeps the buffer object, so one vertex array serves every draw.
        self.vao = ctx.vertex_array(self.program,
                                    [(self.vbo, "3f 4f", "in_position", "in_color")])
        self._memo: tuple | None = None

    def _draw(self, rows: np.ndarray, primitive: int) -> None:
        if not len(rows):
            return
        data = rows.tobytes()
        if len(data) > self.vbo.size:
            self.vbo.orphan(max(len(data), 2 * self.vbo.size))
        self.vbo.write(data)
        self.vao.render(primitive, vertices=len(rows))

    def render(self, renderer: Renderer, scene: Scene, target: RenderTarget | Region,
               screen_aspect: float, labels: bool = True, label_least: int = 0) -> None:
        """Draw the world view into ``target``; the frustum has the screen view's aspect.

        ``labels`` False leaves the text labels out (tests: what the labels cover);
        ``label_least``: their least font size in pixels (the window's panel text size).
        """
        _begin(target, WORLD_BACKGROUND)
        w, h = target.size
        view, proj, triangles, lines, translucent, placed, pixels = self._gizmos(
            scene, screen_aspect, (w, h), labels, label_least)
        if scene.world_view.show_model:
            renderer.draw_model(scene, view, proj)
            renderer.draw_normals(scene, view, proj)
        self.program["view_projection"].write(gl_bytes(proj @ view))
        ctx = self.ctx
        self._draw(triangles, moderngl.TRIANGLES)
        self._draw(lines, moderngl.LINES)
        ctx.enable(moderngl.BLEND)
        # The view stays opaque (alpha 1): the window draws it blended over its background,
        # so a translucent gizmo must blend its colour, not lower the target's alpha.
        ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA, moderngl.ZERO,
                          moderngl.ONE)
        target.fbo.depth_mask = False
        self._draw(translucent, moderngl.TRIANGLES)
        target.fbo.depth_mask = True
        ctx.disable(moderngl.BLEND)
        ctx.blend_func = moderngl.DEFAULT_BLENDING
        if labels:
            self.labels.draw(placed, (w, h), pixels)
        ctx.scissor = None

    def _gizmos(self, scene: Scene, screen_aspect: float, size: tuple[int, int],
                labels: bool, label_least: int = 0) -> tuple:
        """The camera, the gizmos' vertices and the placed labels (kept while they hold).

        They depend on the camera, the lights, the model's extent (a directional light's
        distance), the outside camera, the screen view's shape and the view's size, not on
        the model's pose or material: a drag that turns the model, or a slider that changes
        its material, reuses them.
        """
        m = scene.model
        # (and the functions that make them: what they made is what is kept)
        key = (repr((scene.camera, scene.lights, m.scale, m.translation, scene.world_view,
                     screen_aspect, size, labels, label_least)), i18n.language(),
               build_gizmos, world_camera, place_labels, label_pixels, measure)
        if self._memo is not None and self._memo[0] == key:
            return self._memo[1]
        w, h = size
        view, proj = world_camera(scene, w / h)
        g = build_gizmos(scene, screen_aspect)
        # the window's panel size, but not over LABEL_MOST of a low view (crowded)
        pixels = max(label_pixels(h), min(label_least, round(h * LABEL_MOST)))
        placed = place_labels(g.labels, proj @ view, (w, h),
                              lambda t: measure(t, pixels)) if labels else []
        parts = (view, proj, g.array("triangles"), g.array("lines"),
                 _far_to_near(g.array("translucent"), view), placed, pixels)
        self._memo = (key, parts)
        return parts

    def placed_labels(self) -> list:
        """The labels of the world view drawn last (:class:`PlacedLabel`, the view's pixels).

        What the probe's labels over it keep off.
        """
        return [] if self._memo is None else list(self._memo[1][5])

    def release(self) -> None:
        """Free the GL objects."""
        self.labels.release()
        self.vao.release()
        self.vbo.release()
        self.program.release()


def _far_to_near(rows: np.ndarray, view: np.ndarray) -> np.ndarray:
    """Translucent quads (6 rows each), farthest first: each blends over those behind it."""
    if not len(rows):
        return rows
    quads = rows.reshape(-1, 6, 7)
    centers = quads[:, :, :3].astype(np.float64).mean(axis=1)
    depth = (np.c_[centers, np.ones(len(centers))] @ view.T)[:, 2]  # eye z: more negative
    return quads[np.argsort(depth)].reshape(-1, 7)
