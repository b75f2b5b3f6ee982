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
  :meth:`ImguiRenderer.register_texture` and :func:`image`.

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
from collections import Counter
from collections.abc import Sequence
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


@dataclass
class _Entry:
    texture: moderngl.Texture
    owned: bool  # True: created by this renderer for ImGui (atlas page); released by it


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
        self._vbo = ctx.buffer(reserve=imgui.VERTEX_SIZE * _INITIAL_VERTICES, dynamic=True)
        self._ibo = ctx.buffer(reserve=imgui.INDEX_SIZE * _INITIAL_VERTICES * 3, dynamic=True)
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
            index_element_size=imgui.INDEX_SIZE,
        )
        self._vao32: moderngl.VertexArray | None = None  # only for baked vtx offsets, 16-bit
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
    def register_texture(self, texture: moderngl.Texture) -> int:
        """Make a moderngl texture drawable by ImGui.

        Args:
            texture: A single-sampled 2D texture of this renderer's context. The renderer
                does not own it (it is never released by the renderer). ImGui draws it
                through the renderer's sampler (linear, clamp to edge), which overrides the
                texture's own filter and repeat settings while ImGui draws.

        Returns:
            The id to use with :func:`image` or ``imgui.image(imgui.ImTextureRef(id), size,
            uv0, uv1)``. Registering the same texture twice gives two ids.

        Raises:
            ValueError: If the texture is multisampled (it cannot be sampled directly;
                resolve it into a plain texture with ``ctx.copy_framebuffer`` first).
        """
        if texture.samples:
            raise ValueError("multisampled textures cannot be shown; resolve them first")
        return self._add(texture, owned=False)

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
        """
        return self._textures[tex_id].texture

    def _add(self, texture: moderngl.Texture, owned: bool) -> int:
        tex_id = self._next_id
        self._next_id += 1
        self._textures[tex_id] = _Entry(texture, owned)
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
        self, draw_data: imgui.ImDrawData, framebuffer: moderngl.Framebuffer | None = None
    ) -> None:
        """Serve texture requests and draw ImGui's output.

        Args:
            draw_data: ``imgui.get_draw_data()`` after ``imgui.render()``.
            framebuffer: Where to draw; default: the bound one (``ctx.fbo``). Its size should be
                ``display_size * framebuffer_scale`` of the draw data.

        Raises:
            KeyError: If a draw command uses a texture id the renderer does not know (e.g. a
                removed user texture).
        """
        self.update_textures(draw_data.textures)

        disp_w, disp_h = draw_data.display_size.x, draw_data.display_size.y
        scale_x, scale_y = draw_data.framebuffer_scale.x, draw_data.framebuffer_scale.y
        fb_w, fb_h = int(disp_w * scale_x), int(disp_h * scale_y)
        if fb_w <= 0 or fb_h <= 0 or draw_data.cmd_lists_count == 0:
            return

        left, top = draw_data.display_pos.x, draw_data.display_pos.y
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
                try:
                    for cmd_list in draw_data.cmd_lists:
                        self._draw_list(cmd_list, left, top, scale_x, scale_y, fb_w, fb_h)
                finally:
                    self._sampler.clear(0)
                    ctx.scissor = None
                    ctx.blend_func = moderngl.DEFAULT_BLENDING
                    ctx.blend_equation = moderngl.FUNC_ADD
                    target.viewport = saved_viewport
        finally:
            scope.release()
            previous.use()

    def _draw_list(
        self,
        cmd_list: imgui.ImDrawList,
        left: float,
        top: float,
        scale_x: float,
        scale_y: float,
        fb_w: int,
        fb_h: int,
    ) -> None:
        n_vtx = cmd_list.vtx_buffer.size()
        n_idx = cmd_list.idx_buffer.size()
        if n_vtx == 0 or n_idx == 0:
            return
        vtx_bytes = n_vtx * imgui.VERTEX_SIZE
        idx_bytes = n_idx * imgui.INDEX_SIZE
        vtx = (ctypes.c_ubyte * vtx_bytes).from_address(cmd_list.vtx_buffer.data_address())
        idx = (ctypes.c_ubyte * idx_bytes).from_address(cmd_list.idx_buffer.data_address())
        cmds = list(cmd_list.cmd_buffer)

        vao = self._vao
        if any(cmd.vtx_offset for cmd in cmds):
            # moderngl has no base-vertex draw call: bake the offsets into a 32-bit copy of the
            # indices (ImGui only emits offsets with 16-bit indices and > 64k vertices).
            dtype = np.uint16 if imgui.INDEX_SIZE == 2 else np.uint32
            baked = np.frombuffer(idx, dtype=dtype).astype(np.uint32)
            for cmd in cmds:
                if cmd.vtx_offset:
                    baked[cmd.idx_offset : cmd.idx_offset + cmd.elem_count] += cmd.vtx_offset
            idx, idx_bytes = baked, baked.nbytes
            vao = self._vao if imgui.INDEX_SIZE == 4 else self._vao_32bit()

        self._upload(self._vbo, vtx, vtx_bytes)
        self._upload(self._ibo, idx, idx_bytes)

        for cmd in cmds:
            if cmd.elem_count == 0:
                continue
            clip = cmd.clip_rect
            x0 = max((clip.x - left) * scale_x, 0.0)
            y0 = max((clip.y - top) * scale_y, 0.0)
            x1 = min((clip.z - left) * scale_x, float(fb_w))
            y1 = min((clip.w - top) * scale_y, float(fb_h))
            if x1 <= x0 or y1 <= y0:
                continue
            tex_id = cmd.tex_ref.get_tex_id()
            entry = self._textures.get(tex_id)
            if entry is None:
                raise KeyError(
                    f"ImGui drew with texture id {tex_id}, unknown to the renderer "
                    f"(register it with register_texture; known: {sorted(self._textures)})"
                )
            entry.texture.use(0)
            # GL's scissor origin is bottom-left, ImGui's clip rects are top-left.
            self.ctx.scissor = (int(x0), int(fb_h - y1), int(x1 - x0), int(y1 - y0))
            vao.render(moderngl.TRIANGLES, vertices=cmd.elem_count, first=cmd.idx_offset)

    def _vao_32bit(self) -> moderngl.VertexArray:
        if self._vao32 is None:
            self._vao32 = self.ctx.vertex_array(
                self._prog,
                [(self._vbo, "2f 2f 4f1", "in_pos", "in_uv", "in_col")],
                index_buffer=self._ibo,
                index_element_size=4,
            )
        return self._vao32

    @staticmethod
    def _upload(buffer: moderngl.Buffer, data: object, nbytes: int) -> None:
        if nbytes > buffer.size:
            buffer.orphan(1 << (nbytes - 1).bit_length())  # grow to the next power of two
        else:
            buffer.orphan()
        buffer.write(data)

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
        for obj in (self._vao32, self._vao, self._vbo, self._ibo, self._prog, self._sampler):
            if obj is not None:
                obj.release()
