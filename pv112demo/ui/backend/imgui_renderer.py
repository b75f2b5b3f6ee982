"""A moderngl renderer for Dear ImGui 1.92+ (imgui-bundle >= 1.92) with the texture protocol.

moderngl-window 3.1's ``integrations.imgui_bundle`` renderer predates ImGui 1.92 (it calls
``io.fonts.get_tex_data_as_rgba32()``, which is gone). This module replaces it.

What it does:

* sets ``io.backend_flags |= renderer_has_textures | renderer_has_vtx_offset`` and the
  maximum texture size in ``imgui.get_platform_io()``;
* on every :meth:`ImguiRenderer.render` first walks ``draw_data.textures``
  (``imgui.ImTextureData``) and honours ``ImTextureStatus.want_create`` / ``want_updates`` /
  ``want_destroy`` (font atlas pages, RGBA32 or Alpha8), then draws every command list;
* lets the app show its own moderngl textures (e.g. 3D views rendered to a texture) through
  :meth:`ImguiRenderer.register_texture` and :func:`image`, or images that a function paints
  straight into the framebuffer where ImGui shows them (:meth:`ImguiRenderer.register_painter`:
  a 3D view drawn into the window's own picture, no texture between).

Texture ids: every texture the renderer knows (ImGui-owned atlas pages *and* user textures)
gets its id from one counter (starting at 1, never reused), so ids cannot collide and a stale
id of a removed texture is never silently given to another texture. ``0`` is
``ImTextureID_Invalid``.

Orientation: ImGui textures are uploaded top row first at GL ``y = 0`` and sampled with
``v = 0`` at the top, like the upstream OpenGL3 backend. Textures *rendered by OpenGL* are
bottom-up, so show them with ``uv0=(0, 1), uv1=(1, 0)`` -- :func:`image` does exactly that.

GL state after :meth:`ImguiRenderer.render` (documented contract):

* the enable flags (``BLEND``, ``DEPTH_TEST``, ``CULL_FACE``, ...) are restored to what
  moderngl had before the call (via ``ctx.scope``; flags changed with raw GL calls behind
  moderngl's back are not tracked);
* ``ctx.blend_func`` is reset to ``moderngl.DEFAULT_BLENDING`` (``SRC_ALPHA,
  ONE_MINUS_SRC_ALPHA``) and ``ctx.blend_equation`` to ``FUNC_ADD``;
* the framebuffer that was bound (``ctx.fbo``) is bound again, with its viewport as before
  and its scissor reset to ``None``;
* texture unit 0 holds the last texture ImGui drew with, and no sampler object is left bound
  to unit 0.
"""

from __future__ import annotations

import ctypes
import struct
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import moderngl
import numpy as np
from imgui_bundle import imgui

__all__ = ["GL_IMAGE_UV0", "GL_IMAGE_UV1", "ImguiRenderer", "image"]

#: ``uv0`` for showing a texture rendered by OpenGL (bottom-up rows) the right way up.
GL_IMAGE_UV0 = (0.0, 1.0)
#: ``uv1`` for showing a texture rendered by OpenGL (bottom-up rows) the right way up.
GL_IMAGE_UV1 = (1.0, 0.0)

_VERTEX_SHADER = """
#version 330 core
uniform mat4 ProjMtx;
in vec2 in_pos;
in vec2 in_uv;
in vec4 in_col;
out vec2 frag_uv;
out vec4 frag_col;
void main() {
    frag_uv = in_uv;
    frag_col = in_col;
    gl_Position = ProjMtx * vec4(in_pos, 0.0, 1.0);
}
"""

_FRAGMENT_SHADER = """
#version 330 core
uniform sampler2D Texture;
in vec2 frag_uv;
in vec4 frag_col;
out vec4 out_col;
void main() {
    out_col = frag_col * texture(Texture, frag_uv);
}
"""

_INITIAL_VERTICES = 1 << 14


def image(
    texture_id: int,
    size: tuple[float, float] | imgui.ImVec2,
    flip_v: bool = True,
) -> None:
    """Show a registered moderngl texture with ``imgui.image``.

    Args:
        texture_id: An id returned by :meth:`ImguiRenderer.register_texture`.
        size: The size of the image on screen, in ImGui (window) units.
        flip_v: ``True`` (default) for textures rendered by OpenGL, whose first row is the
            bottom one: passes ``uv0=(0, 1), uv1=(1, 0)``. ``False`` for textures uploaded
            top row first (e.g. an image file loaded without flipping).
    """
    ref = imgui.ImTextureRef(int(texture_id))
    if flip_v:
        imgui.image(
            ref, imgui.ImVec2(*size), imgui.ImVec2(*GL_IMAGE_UV0), imgui.ImVec2(*GL_IMAGE_UV1)
        )
    else:
        imgui.image(ref, imgui.ImVec2(*size))


def _uncovered(regions: list[tuple[int, int, int, int]],
               covers: list[tuple[int, int, int, int]]) -> list[tuple[int, int, int, int]]:
    """The parts of ``regions`` outside every rectangle of ``covers`` (as rectangles)."""
    for cx0, cy0, cx1, cy1 in covers:
        rest = []
        for x0, y0, x1, y1 in regions:
            if cx0 >= x1 or cx1 <= x0 or cy0 >= y1 or cy1 <= y0:
                rest.append((x0, y0, x1, y1))
                continue
            ix0, ix1 = max(x0, cx0), min(x1, cx1)
            for part in ((x0, y0, x1, max(y0, cy0)), (x0, min(y1, cy1), x1, y1),
                         (x0, max(y0, cy0), ix0, min(y1, cy1)),
                         (ix1, max(y0, cy0), x1, min(y1, cy1))):
                if part[2] > part[0] and part[3] > part[1]:
                    rest.append(part)
        regions = rest
    return regions


def _image_quad(vtx: bytes, idx: np.ndarray, cmd: imgui.ImDrawCmd, tex_size: tuple[int, int],
                left: float, top: float, scale_x: float, scale_y: float
                ) -> tuple[int, int, int, int] | None:
    """The pixel rectangle of a command that shows a whole GL texture at exactly its size.

    That is :func:`image`'s quad (``uv0=(0, 1), uv1=(1, 0)``) on whole pixels, untinted;
    anything else (a scaled, shifted, tinted, cropped or unflipped image) is None: it must be
    drawn. (Plain Python: four vertices cost less than numpy's calls.)
    """
    ids = {int(i) + cmd.vtx_offset for i in idx[cmd.idx_offset : cmd.idx_offset + 6]}
    if len(ids) != 4 or max(ids) >= len(vtx) // imgui.VERTEX_SIZE:
        return None
    corners = [_VERTEX.unpack_from(vtx, imgui.VERTEX_SIZE * i) for i in ids]
    if any(c[4] != 0xFFFFFFFF for c in corners):
        return None
    xs = [(c[0] - left) * scale_x for c in corners]
    ys = [(c[1] - top) * scale_y for c in corners]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    if not all(float(v).is_integer() for v in (x0, x1, y0, y1)):
        return None
    if (int(x1 - x0), int(y1 - y0)) != tuple(tex_size):
        return None
    # uv (0, 1) at the top-left corner, (1, 0) at the bottom-right: the GL image upright.
    for px, py, c in zip(xs, ys, corners):
        if (c[2], c[3]) != (float(px == x1), float(py == y0)):
            return None
    return int(x0), int(y0), int(x1), int(y1)


def _painted_quad(vtx: bytes, idx: np.ndarray, cmd: imgui.ImDrawCmd, left: float, top: float,
                  scale_x: float, scale_y: float) -> tuple[int, int, int, int]:
    """The pixel rectangle of a painted image's command: its quad's corners, rounded."""
    ids = {int(i) + cmd.vtx_offset for i in idx[cmd.idx_offset : cmd.idx_offset + cmd.elem_count]}
    corners = [_VERTEX.unpack_from(vtx, imgui.VERTEX_SIZE * i) for i in ids]
    if cmd.elem_count != 6 or len(ids) != 4:
        raise ValueError("a painted image is shown with imgui.image (one quad), not drawn")
    xs = [(c[0] - left) * scale_x for c in corners]
    ys = [(c[1] - top) * scale_y for c in corners]
    return round(min(xs)), round(min(ys)), round(max(xs)), round(max(ys))


#: One ImDrawVert: position, uv (float32) and the packed colour.
_VERTEX = struct.Struct("<4fI")


#: Paints an image into a framebuffer: ``paint(framebuffer, quad, part, height)``, the image's
#: pixel rectangle and the part of it to paint (both x0, y0, x1, y1, top-left origin), and the
#: framebuffer's height (GL's rows count from the bottom).
Painter = Callable[[moderngl.Framebuffer, tuple[int, int, int, int], tuple[int, int, int, int],
                    int], None]


@dataclass
class _Entry:
    texture: moderngl.Texture | None
    owned: bool  # True: created by this renderer for ImGui (atlas page); released by it
    opaque: bool = False  # drawn without blending (a view: its pixels replace what is below)
    source: moderngl.Framebuffer | None = None  # opaque and readable: shown 1:1 by copying
    painter: Painter | None = None  # no texture: this function paints the image (opaque)


class ImguiRenderer:
    """Draws ``imgui.ImDrawData`` with moderngl and serves ImGui's texture requests.

    Create it after ``imgui.create_context()`` (it sets backend flags on the current ImGui
    context) and call :meth:`release` before ``imgui.destroy_context()`` (releasing
    afterwards is also safe: the GL textures are freed, ImGui is not touched).

    Attributes:
        ctx: The moderngl context everything is created in.
        texture_events: Counts of handled texture requests: ``"create"``, ``"update"``,
            ``"destroy"`` (for tests and debugging).
    """

    def __init__(self, ctx: moderngl.Context) -> None:
        """Create the program, buffers and sampler and register with the current ImGui context.

        Args:
            ctx: The moderngl context to render with (GL 3.3 core or newer).

        Raises:
            RuntimeError: If no ImGui context is current.
        """
        imgui_ctx = imgui.get_current_context()
        if imgui_ctx is None:
            raise RuntimeError(
                "ImguiRenderer needs a current ImGui context: imgui.create_context()"
            )
        self.ctx = ctx
        self._imgui_ctx = imgui_ctx
        self._textures: dict[int, _Entry] = {}
        self._next_id = 1
        self.texture_events: Counter[str] = Counter()
        self._released = False

        self._prog = ctx.program(vertex_shader=_VERTEX_SHADER, fragment_shader=_FRAGMENT_SHADER)
        self._prog["Texture"].value = 0
        self._staging: moderngl.Buffer | None = None  # pixels of an image being copied
        self._vbo = ctx.buffer(reserve=imgui.VERTEX_SIZE * _INITIAL_VERTICES, dynamic=True)
        self._ibo = ctx.buffer(reserve=4 * _INITIAL_VERTICES * 3, dynamic=True)
        if (
            imgui.VERTEX_BUFFER_POS_OFFSET,
            imgui.VERTEX_BUFFER_UV_OFFSET,
            imgui.VERTEX_BUFFER_COL_OFFSET,
            imgui.VERTEX_SIZE,
        ) != (0, 8, 16, 20):
            raise RuntimeError("unexpected ImDrawVert layout in this imgui-bundle build")
        self._vao = ctx.vertex_array(
            self._prog,
            [(self._vbo, "2f 2f 4f1", "in_pos", "in_uv", "in_col")],
            index_buffer=self._ibo,
            index_element_size=4,  # absolute 32-bit indices: see _gather
        )
        # Linear + clamp for everything ImGui draws: font atlas needs bilinear sampling, and
        # clamping keeps the opposite edge of a render target from bleeding into its image.
        self._sampler = ctx.sampler(
            filter=(moderngl.LINEAR, moderngl.LINEAR), repeat_x=False, repeat_y=False
        )

        io = imgui.get_io()
        io.backend_flags |= (
            imgui.BackendFlags_.renderer_has_textures | imgui.BackendFlags_.renderer_has_vtx_offset
        )
        max_size = int(ctx.info.get("GL_MAX_TEXTURE_SIZE", 4096))
        platform_io = imgui.get_platform_io()
        platform_io.renderer_texture_max_width = max_size
        platform_io.renderer_texture_max_height = max_size

    # ------------------------------------------------------------------ user textures
    def register_texture(self, texture: moderngl.Texture, opaque: bool = False,
                         source: moderngl.Framebuffer | None = None) -> int:
        """Make a moderngl texture drawable by ImGui.

        Args:
            texture: A single-sampled 2D texture of this renderer's context. The renderer
                does not own it (it is never released by the renderer). ImGui draws it
                through the renderer's sampler (linear, clamp to edge), which overrides the
                texture's own filter and repeat settings while ImGui draws.
            opaque: Draw it without blending: its pixels replace what is below (a 3D view
                shown with the default white tint). Blending an opaque image costs a read of
                every pixel under it for nothing.
            source: A framebuffer with ``texture`` as its colour attachment (an opaque
                texture's): where the image is shown at exactly its size, its pixels are
                copied from there instead of drawn (a memory copy on a software rasterizer,
                a tenth of a textured quad's cost).

        Returns:
            The id to use with :func:`image` or ``imgui.image(imgui.ImTextureRef(id), size,
            uv0, uv1)``. Registering the same texture twice gives two ids.

        Raises:
            ValueError: If the texture is multisampled (it cannot be sampled directly;
                resolve it into a plain texture with ``ctx.copy_framebuffer`` first).
        """
        if texture.samples:
            raise ValueError("multisampled textures cannot be shown; resolve them first")
        tex_id = self._add(texture, owned=False, opaque=opaque)
        self._textures[tex_id].source = source if opaque else None
        return tex_id

    def register_painter(self, paint: Painter) -> int:
        """An image that ``paint`` draws into the framebuffer where ImGui shows it.

        ``paint(framebuffer, quad, part, height)`` is called while ImGui's frame is drawn, in its
        stacking order, for each part of the image that is repainted (``quad``: where the
        whole image is, in framebuffer pixels, top-left origin; ``part``: the piece of it to
        paint, which it must cover with opaque pixels and not go outside of; ``height``: the
        framebuffer's, in pixels). It may change
        any GL state but the bound framebuffer; the renderer sets its own again afterwards.

        Returns:
            The id to use with :func:`image` (``flip_v`` as for a GL texture).
        """
        tex_id = self._add(None, owned=False, opaque=True)
        self._textures[tex_id].painter = paint
        return tex_id

    def remove_texture(self, tex_id: int) -> None:
        """Forget a texture registered with :meth:`register_texture` (does not release it).

        Args:
            tex_id: The id returned by :meth:`register_texture`.

        Raises:
            KeyError: If the id is unknown or belongs to a texture ImGui itself owns.
        """
        entry = self._textures.get(tex_id)
        if entry is None or entry.owned:
            raise KeyError(f"no user texture with id {tex_id}")
        del self._textures[tex_id]

    def get_texture(self, tex_id: int) -> moderngl.Texture:
        """Return the moderngl texture behind an id (user or ImGui-owned).

        Args:
            tex_id: A texture id known to this renderer.

        Returns:
            The texture.

        Raises:
            KeyError: the id is unknown, or a painted image's (it has no texture).
        """
        texture = self._textures[tex_id].texture
        if texture is None:
            raise KeyError(f"image {tex_id} is painted, it has no texture")
        return texture

    def _add(self, texture: moderngl.Texture | None, owned: bool, opaque: bool = False) -> int:
        tex_id = self._next_id
        self._next_id += 1
        self._textures[tex_id] = _Entry(texture, owned, opaque)
        return tex_id

    # ------------------------------------------------------------------ texture protocol
    def update_textures(self, textures: Sequence[imgui.ImTextureData] | None) -> None:
        """Serve ImGui's texture requests (called by :meth:`render`; public for tests).

        Args:
            textures: ``draw_data.textures`` (or ``imgui.get_platform_io().textures``).
        """
        if textures is None:
            return
        for tex in textures:
            if tex.status != imgui.ImTextureStatus.ok:
                self._update_texture(tex)

    def _update_texture(self, tex: imgui.ImTextureData) -> None:
        status = tex.status
        if status == imgui.ImTextureStatus.want_create:
            self._create_texture(tex)
        elif status == imgui.ImTextureStatus.want_updates:
            entry = self._textures.get(tex.tex_id)
            if entry is None:  # lost (e.g. renderer recreated): upload it whole again
                self._create_texture(tex)
                return
            pixels = self._pixels(tex)
            rects = list(tex.updates) or [tex.update_rect]
            for r in rects:
                if r.w <= 0 or r.h <= 0:
                    continue
                block = np.ascontiguousarray(pixels[r.y : r.y + r.h, r.x : r.x + r.w])
                entry.texture.write(block, viewport=(r.x, r.y, r.w, r.h), alignment=1)
            tex.set_status(imgui.ImTextureStatus.ok)
            self.texture_events["update"] += 1
        elif status == imgui.ImTextureStatus.want_destroy and tex.unused_frames > 0:
            self._destroy_texture(tex)

    def _create_texture(self, tex: imgui.ImTextureData) -> None:
        old = self._textures.get(tex.tex_id) if tex.tex_id else None
        if old is not None and old.owned:
            self._textures.pop(tex.tex_id)
            old.texture.release()
        components = tex.bytes_per_pixel  # 4 for rgba32, 1 for alpha8
        texture = self.ctx.texture(
            (tex.width, tex.height), components, data=self._pixels(tex).tobytes(), alignment=1
        )
        if tex.format == imgui.ImTextureFormat.alpha8:
            texture.swizzle = "111R"  # white glyphs, coverage in alpha
        texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        texture.repeat_x = texture.repeat_y = False
        tex.set_tex_id(self._add(texture, owned=True))
        tex.set_status(imgui.ImTextureStatus.ok)
        self.texture_events["create"] += 1

    def _destroy_texture(self, tex: imgui.ImTextureData) -> None:
        entry = self._textures.get(tex.tex_id)
        if entry is not None and entry.owned:
            del self._textures[tex.tex_id]
            entry.texture.release()
        tex.set_tex_id(0)  # ImTextureID_Invalid
        tex.set_status(imgui.ImTextureStatus.destroyed)
        self.texture_events["destroy"] += 1

    @staticmethod
    def _pixels(tex: imgui.ImTextureData) -> np.ndarray:
        bpp = tex.bytes_per_pixel
        if bpp not in (1, 4) or tex.format not in (
            imgui.ImTextureFormat.rgba32,
            imgui.ImTextureFormat.alpha8,
        ):
            raise ValueError(f"unsupported ImGui texture format {tex.format!r}")
        return tex.get_pixels_array().reshape(tex.height, tex.width, bpp)

    # ------------------------------------------------------------------ drawing
    def render(
        self,
        draw_data: imgui.ImDrawData,
        framebuffer: moderngl.Framebuffer | None = None,
        clip: Sequence[tuple[int, int, int, int]] | None = None,
        under: Callable[[list[tuple[int, int, int, int]]], None] | None = None,
    ) -> int:
        """Serve texture requests and draw ImGui's output.

        Every command list goes into one vertex and one index buffer per frame (one upload,
        no per-list orphaning); commands drawing an opaque user texture are drawn without
        blending.

        Args:
            draw_data: ``imgui.get_draw_data()`` after ``imgui.render()``.
            framebuffer: Where to draw; default: the bound one (``ctx.fbo``). Its size should be
                ``display_size * framebuffer_scale`` of the draw data.
            clip: Draw only inside these rectangles ``(x0, y0, x1, y1)`` in framebuffer pixels,
                top-left origin (what :class:`~pv112demo.ui.backend.canvas.Canvas` repaints); None:
                everywhere.
            under: Called first with the parts of the clip rectangles (the whole framebuffer
                without ``clip``) that no copied image covers: where a background must be
                painted (a copied view replaces its pixels anyway).

        Returns:
            The number of draw calls made.

        Raises:
            KeyError: If a draw command uses a texture id the renderer does not know (e.g. a
                removed user texture).
        """
        self.update_textures(draw_data.textures)

        disp_w, disp_h = draw_data.display_size.x, draw_data.display_size.y
        scale_x, scale_y = draw_data.framebuffer_scale.x, draw_data.framebuffer_scale.y
        fb_w, fb_h = int(disp_w * scale_x), int(disp_h * scale_y)
        if fb_w <= 0 or fb_h <= 0 or draw_data.cmd_lists_count == 0:
            return 0
        left, top = draw_data.display_pos.x, draw_data.display_pos.y
        draws, vertices, indices = self._gather(draw_data.cmd_lists, left, top, scale_x,
                                                scale_y, fb_w, fb_h)
        regions = [(0, 0, fb_w, fb_h)] if clip is None else list(clip)
        if not draws:
            if under is not None:
                under(regions)
            return 0
        plan, indices = self._plan(draws, vertices, indices, (left, top, scale_x, scale_y),
                                   regions)
        if under is not None:
            under(_uncovered(regions, [p[1] for p in plan if p[4] is not None]))
        self._write(self._vbo, vertices)
        self._write(self._ibo, indices.tobytes())

        right, bottom = left + disp_w, top + disp_h
        self._prog["ProjMtx"].value = (
            2.0 / (right - left), 0.0, 0.0, 0.0,
            0.0, 2.0 / (top - bottom), 0.0, 0.0,
            0.0, 0.0, -1.0, 0.0,
            (right + left) / (left - right), (top + bottom) / (bottom - top), 0.0, 1.0,
        )  # fmt: skip

        ctx = self.ctx
        previous = ctx.fbo
        target = framebuffer if framebuffer is not None else previous
        saved_viewport = target.viewport
        scope = ctx.scope(target, enable_only=moderngl.BLEND)
        try:
            with scope:
                target.use()
                ctx.viewport = (0, 0, fb_w, fb_h)
                ctx.blend_equation = moderngl.FUNC_ADD
                ctx.blend_func = (
                    moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA,
                    moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA,
                )  # fmt: skip
                self._sampler.use(0)
                bound, blending = None, True
                try:
                    for entry, (sx0, sy0, sx1, sy1), first, count, quad in plan:
                        if quad is not None and entry.painter is not None:
                            self._sampler.clear(0)  # the painter's textures, its samplers
                            ctx.scissor = None
                            entry.painter(target, quad, (sx0, sy0, sx1, sy1), fb_h)
                            # The painter may have changed anything: ImGui's state again.
                            target.use()
                            ctx.enable_only(moderngl.BLEND if blending else moderngl.NOTHING)
                            ctx.viewport = (0, 0, fb_w, fb_h)
                            ctx.blend_equation = moderngl.FUNC_ADD
                            ctx.blend_func = (
                                moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA,
                                moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA,
                            )  # fmt: skip
                            self._sampler.use(0)
                            bound = None
                            continue
                        if quad is not None:
                            self._copy(entry, quad, (sx0, sy0, sx1, sy1), target, fb_h)
                            continue
                        if entry is not bound:
                            entry.texture.use(0)
                            bound = entry
                        if entry.opaque == blending:
                            # An opaque image replaces what is below: blending it would only
                            # read the framebuffer back for nothing.
                            blending = not entry.opaque
                            (ctx.disable if entry.opaque else ctx.enable)(moderngl.BLEND)
                        # GL's scissor origin is bottom-left, ImGui's clip rects top-left.
                        ctx.scissor = (sx0, fb_h - sy1, sx1 - sx0, sy1 - sy0)
                        self._vao.render(moderngl.TRIANGLES, vertices=count, first=first)
                finally:
                    self._sampler.clear(0)
                    ctx.scissor = None
                    ctx.blend_func = moderngl.DEFAULT_BLENDING
                    ctx.blend_equation = moderngl.FUNC_ADD
                    target.viewport = saved_viewport
        finally:
            scope.release()
            previous.use()
        return len(plan)

    @staticmethod
    def _plan(draws: list[tuple], vertices: bytes, indices: np.ndarray,
              view: tuple[float, float, float, float],
              regions: list[tuple[int, int, int, int]]) -> tuple[list[tuple], np.ndarray]:
        """The draw calls (and image copies) for the commands inside the regions.

        Within a region, a command draws only its triangles that can touch it: a software
        rasterizer shades every vertex of a draw call, scissored away or not, so the few
        triangles of a hovered button are drawn, not the whole window's thousands. Those
        subsets are appended to the indices.

        Returns:
            The calls: (texture entry, scissor rectangle with top-left origin, first index,
            count, image quad or None); and the indices to upload.
        """
        left, top, sx, sy = view
        rows = np.frombuffer(vertices, dtype=np.float32).reshape(-1, 5)
        tri = indices.reshape(-1, 3)
        corners = [np.ascontiguousarray(tri[:, k]) for k in range(3)]
        # Each triangle's pixel bounds, one pixel wider (contiguous columns and explicit
        # minimum / maximum: numpy's small-axis reductions cost ten times as much).
        bounds = []
        for column, origin, scale in ((0, left, sx), (1, top, sy)):
            pixels = (rows[:, column] - origin) * scale
            a, b, c = (pixels.take(k) for k in corners)
            bounds.append((np.minimum(np.minimum(a, b), c) - 1.0,
                           np.maximum(np.maximum(a, b), c) + 1.0))
        (lox, hix), (loy, hiy) = bounds
        starts = np.array([d[0] // 3 for d in draws])
        ends = starts + np.array([d[1] // 3 for d in draws])
        plan: list[tuple] = []
        extra: list[np.ndarray] = []
        end = len(indices)
        for rx0, ry0, rx1, ry1 in regions:
            inside = (lox < rx1) & (hix > rx0) & (loy < ry1) & (hiy > ry0)
            running = np.concatenate(([0], np.cumsum(inside)))
            counts = running[ends] - running[starts]  # each draw's triangles inside
            for (first, count, entry, (x0, y0, x1, y1), quad), n in zip(draws, counts.tolist()):
                box = (max(x0, rx0), max(y0, ry0), min(x1, rx1), min(y1, ry1))
                if box[2] <= box[0] or box[3] <= box[1]:
                    continue
                if quad is not None:
                    part = (max(box[0], quad[0]), max(box[1], quad[1]),
                            min(box[2], quad[2]), min(box[3], quad[3]))
                    if part[2] > part[0] and part[3] > part[1]:
                        plan.append((entry, part, 0, 0, quad))
                    continue
                if n == count // 3:
                    plan.append((entry, box, first, count, None))
                elif n:
                    hit = inside[first // 3 : (first + count) // 3]
                    chosen = tri[first // 3 : (first + count) // 3][hit].ravel()
                    plan.append((entry, box, end, len(chosen), None))
                    extra.append(chosen)
                    end += len(chosen)
        return plan, (np.concatenate([indices, *extra]) if extra else indices)

    def _gather(
        self,
        cmd_lists: Sequence[imgui.ImDrawList],
        left: float,
        top: float,
        scale_x: float,
        scale_y: float,
        fb_w: int,
        fb_h: int,
    ) -> tuple[list[tuple], bytes, np.ndarray]:
        """Every list's vertices and indices as one array each, and the commands to draw.

        Indices become 32-bit and absolute (list base + ``vtx_offset`` baked in): moderngl has
        no base-vertex draw call, and one upload per frame replaces one per list. Returns the
        draws (first index, count, texture, clip rect in framebuffer pixels, top-left origin,
        integers; the image's pixel rectangle where it is copied rather than drawn, else
        None; commands clipped away left out), the vertices and the indices.
        """
        vertices: list[bytes] = []
        indices: list[np.ndarray] = []
        draws = []
        base = first = 0
        idx_dtype = np.uint16 if imgui.INDEX_SIZE == 2 else np.uint32
        for cmd_list in cmd_lists:
            n_vtx = cmd_list.vtx_buffer.size()
            n_idx = cmd_list.idx_buffer.size()
            if n_vtx == 0 or n_idx == 0:
                continue
            vertices.append(ctypes.string_at(cmd_list.vtx_buffer.data_address(),
                                             n_vtx * imgui.VERTEX_SIZE))
            raw = ctypes.string_at(cmd_list.idx_buffer.data_address(), n_idx * imgui.INDEX_SIZE)
            local = np.frombuffer(raw, dtype=idx_dtype)
            idx = local.astype(np.uint32)
            idx += base
            for cmd in cmd_list.cmd_buffer:
                if cmd.elem_count == 0:
                    continue
                if cmd.vtx_offset:
                    idx[cmd.idx_offset : cmd.idx_offset + cmd.elem_count] += cmd.vtx_offset
                clip = cmd.clip_rect
                cx0 = max((clip.x - left) * scale_x, 0.0)
                cy0 = max((clip.y - top) * scale_y, 0.0)
                cx1 = min((clip.z - left) * scale_x, float(fb_w))
                cy1 = min((clip.w - top) * scale_y, float(fb_h))
                if cx1 <= cx0 or cy1 <= cy0:
                    continue
                # Rounded as the upstream OpenGL3 backend rounds its scissor box.
                x0, width = int(cx0), int(cx1 - cx0)
                y1, height = fb_h - int(fb_h - cy1), int(cy1 - cy0)
                x1, y0 = x0 + width, y1 - height
                tex_id = cmd.tex_ref.get_tex_id()
                entry = self._textures.get(tex_id)
                if entry is None:
                    raise KeyError(
                        f"ImGui drew with texture id {tex_id}, unknown to the renderer "
                        f"(register it with register_texture; known: {sorted(self._textures)})"
                    )
                quad = None
                if entry.painter is not None:
                    quad = _painted_quad(vertices[-1], local, cmd, left, top, scale_x, scale_y)
                elif entry.source is not None and cmd.elem_count == 6:
                    quad = _image_quad(vertices[-1], local, cmd, entry.texture.size, left, top,
                                       scale_x, scale_y)
                draws.append((first + cmd.idx_offset, cmd.elem_count, entry, (x0, y0, x1, y1),
                              quad))
            indices.append(idx)
            base += n_vtx
            first += n_idx
        if not draws:
            return [], b"", np.zeros(0, np.uint32)
        return draws, b"".join(vertices), np.concatenate(indices)

    @staticmethod
    def _write(buffer: moderngl.Buffer, data: bytes) -> None:
        if len(data) > buffer.size:
            buffer.orphan(1 << (len(data) - 1).bit_length())  # grow to the next power of two
        buffer.write(data)

    def _copy(self, entry: _Entry, quad: tuple[int, int, int, int],
              part: tuple[int, int, int, int], target: moderngl.Framebuffer, fb_h: int) -> None:
        """Copy the ``part`` (pixels, top-left origin) of an image shown at ``quad``."""
        qx0, qy0, _, _ = quad
        px0, py0, px1, py1 = part
        w, h = px1 - px0, py1 - py0
        tex_h = entry.texture.size[1]
        if self._staging is None or self._staging.size < 4 * w * h:
            if self._staging is not None:
                self._staging.release()
            self._staging = self.ctx.buffer(reserve=1 << (4 * w * h - 1).bit_length())
        # Both are bottom-up GL images: rows go across as they are.
        entry.source.read_into(self._staging, viewport=(px0 - qx0, tex_h - (py1 - qy0), w, h),
                               components=4)
        target.color_attachments[0].write(self._staging, viewport=(px0, fb_h - py1, w, h))

    def _draw_quads(self, rows: np.ndarray, texture: moderngl.Texture,
                    framebuffer: moderngl.Framebuffer, blend: bool) -> None:
        """Draw triangles given as vertex rows in framebuffer pixels (top-left origin)."""
        w, h = framebuffer.size
        self._write(self._vbo, rows.tobytes())
        self._write(self._ibo, np.arange(len(rows), dtype=np.uint32).tobytes())
        self._prog["ProjMtx"].value = (
            2.0 / w, 0.0, 0.0, 0.0, 0.0, -2.0 / h, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0,
            -1.0, 1.0, 0.0, 1.0,
        )  # fmt: skip
        ctx = self.ctx
        previous = ctx.fbo
        with ctx.scope(framebuffer, enable_only=moderngl.BLEND if blend else moderngl.NOTHING):
            framebuffer.use()
            ctx.viewport = (0, 0, w, h)
            ctx.scissor = None
            self._sampler.use(0)
            texture.use(0)
            self._vao.render(moderngl.TRIANGLES, vertices=len(rows))
            self._sampler.clear(0)
        previous.use()

    def draw_image(
        self, tex_id: int, rect: tuple[int, int, int, int], framebuffer: moderngl.Framebuffer
    ) -> None:
        """Draw one registered texture into ``rect`` (x0, y0, x1, y1; pixels, top-left origin).

        As an ``imgui.image`` of it is drawn: copied where it has a source and ``rect`` is its
        size, else the same program, sampler and (for an opaque texture) blending. The
        benchmark's floor composites the cached views with it.
        """
        x0, y0, x1, y1 = rect
        entry = self._textures[tex_id]
        w, h = framebuffer.size
        if entry.painter is not None:
            entry.painter(framebuffer, rect, (max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)), h)
            return
        if entry.source is not None and (x1 - x0, y1 - y0) == tuple(entry.texture.size):
            self._copy(entry, rect, (max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)),
                       framebuffer, h)
            return
        rows = np.zeros(6, [("pos", "<f4", 4), ("col", "<u4")])
        rows["pos"] = [[x0, y0, 0, 1], [x1, y0, 1, 1], [x1, y1, 1, 0],
                       [x0, y0, 0, 1], [x1, y1, 1, 0], [x0, y1, 0, 0]]
        rows["col"] = 0xFFFFFFFF
        self._draw_quads(rows, entry.texture, framebuffer, blend=not entry.opaque)

    # ------------------------------------------------------------------ teardown
    def release(self) -> None:
        """Release all GL objects and tell ImGui its textures are destroyed.

        Safe to call twice, and after the ImGui context was destroyed (then only the GL
        textures are freed). User textures are forgotten, not released.
        """
        if self._released:
            return
        self._released = True
        current = imgui.get_current_context()
        if current is not None and current == self._imgui_ctx:
            for tex in imgui.get_platform_io().textures:
                if tex.ref_count == 1 and tex.status != imgui.ImTextureStatus.destroyed:
                    self._destroy_texture(tex)
            io = imgui.get_io()
            io.backend_flags &= ~(
                imgui.BackendFlags_.renderer_has_textures
                | imgui.BackendFlags_.renderer_has_vtx_offset
            )
        for entry in self._textures.values():
            if entry.owned:
                entry.texture.release()
        self._textures.clear()
        for obj in (self._vao, self._vbo, self._ibo, self._prog, self._sampler, self._staging):
            if obj is not None:
                obj.release()
