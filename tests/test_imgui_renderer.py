"""ImguiRenderer (ImGui 1.92 texture protocol on moderngl) and ImguiInput, headless on EGL."""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

import moderngl
import numpy as np
import pytest
from imgui_bundle import imgui

from pv112demo.ui.backend.imgui_input import ImguiInput, build_key_map
from pv112demo.ui.backend.imgui_renderer import ImguiRenderer, image

pytestmark = pytest.mark.gl

W, H = 480, 320
BG = (25, 51, 76)  # clear colour, 8-bit
PNG_PATH = Path(tempfile.gettempdir()) / "pv112demo_imgui_renderer.png"
RED, GREEN = (255, 0, 0), (0, 255, 0)


def _egl_context() -> moderngl.Context:
    from pv112demo.gpu.headless import HeadlessError, create_context

    try:  # EGL on Linux, WGL / CGL elsewhere
        return create_context()
    except HeadlessError as exc:  # pragma: no cover - machines without OpenGL 3.3
        pytest.skip(f"no headless OpenGL context: {exc}")


@pytest.fixture
def ctx() -> Iterator[moderngl.Context]:
    context = _egl_context()
    yield context
    context.release()


@pytest.fixture
def imgui_ctx() -> Iterator[imgui.ImGuiContext]:
    context = imgui.create_context()
    io = imgui.get_io()
    io.set_ini_filename(None)  # never write imgui.ini into the working directory
    io.display_size = imgui.ImVec2(W, H)
    io.delta_time = 1.0 / 60.0
    yield context
    if imgui.get_current_context() is not None:
        imgui.destroy_context(context)


@pytest.fixture
def renderer(ctx: moderngl.Context, imgui_ctx: imgui.ImGuiContext) -> Iterator[ImguiRenderer]:
    r = ImguiRenderer(ctx)
    yield r
    r.release()


def _target(ctx: moderngl.Context, size: tuple[int, int] = (W, H)) -> moderngl.Framebuffer:
    fbo = ctx.framebuffer(
        color_attachments=[ctx.texture(size, 4)], depth_attachment=ctx.depth_renderbuffer(size)
    )
    fbo.use()
    return fbo


def _gl_view(ctx: moderngl.Context, size: int = 64, band: int = 16) -> moderngl.Texture:
    """A texture *rendered by GL*: green, with a red band in its top ``band`` rows (high y)."""
    tex = ctx.texture((size, size), 4)
    fbo = ctx.framebuffer([tex])
    previous = ctx.fbo
    fbo.use()
    ctx.clear(0.0, 1.0, 0.0, 1.0)
    ctx.clear(1.0, 0.0, 0.0, 1.0, viewport=(0, size - band, size, band))
    fbo.release()
    previous.use()
    return tex


def _read(fbo: moderngl.Framebuffer) -> np.ndarray:
    w, h = fbo.size
    data = np.frombuffer(fbo.read(components=3), dtype=np.uint8).reshape(h, w, 3)
    return data[::-1]  # top row first, like the screen


def _frame(
    ctx: moderngl.Context,
    renderer: ImguiRenderer,
    fbo: moderngl.Framebuffer,
    build: Callable[[], None],
) -> None:
    imgui.new_frame()
    build()
    imgui.render()
    fbo.use()
    ctx.clear(BG[0] / 255, BG[1] / 255, BG[2] / 255, 1.0)
    renderer.render(imgui.get_draw_data())


def _item_rect(scale: float = 1.0) -> tuple[int, int, int, int]:
    lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    return (int(lo.x * scale), int(lo.y * scale), int(hi.x * scale), int(hi.y * scale))


def _demo_window(view_id: int, rects: dict[str, tuple[int, int, int, int]], scale=1.0) -> None:
    imgui.set_next_window_pos(imgui.ImVec2(10, 10))
    imgui.set_next_window_size(imgui.ImVec2(300, 260))
    imgui.begin("PV112 renderer test")
    rects["window"] = (
        int(imgui.get_window_pos().x * scale),
        int(imgui.get_window_pos().y * scale),
        int((imgui.get_window_pos().x + imgui.get_window_size().x) * scale),
        int((imgui.get_window_pos().y + imgui.get_window_size().y) * scale),
    )
    imgui.text("Hello, light and material!")
    rects["text"] = _item_rect(scale)
    imgui.button("A button")
    rects["button"] = _item_rect(scale)
    imgui.slider_float("shininess", 0.25, 0.0, 1.0)
    rects["slider"] = _item_rect(scale)
    image(view_id, (64, 64))
    rects["image"] = _item_rect(scale)
    imgui.end()


def _check_image(pixels: np.ndarray, rect: tuple[int, int, int, int], band_frac: float) -> None:
    x0, y0, x1, y1 = rect
    h = y1 - y0
    top = pixels[y0 + 1 : y0 + int(h * band_frac) - 1, x0 + 1 : x1 - 1].reshape(-1, 3)
    rest = pixels[y0 + int(h * band_frac) + 1 : y1 - 1, x0 + 1 : x1 - 1].reshape(-1, 3)
    assert (np.abs(top.astype(int) - RED) <= 2).all(), "top of the view must be red (not flipped)"
    assert (np.abs(rest.astype(int) - GREEN) <= 2).all(), "rest of the view must be green"


def test_first_frame_draws_text_widgets_and_user_texture(ctx, renderer) -> None:
    fbo = _target(ctx)
    view_id = renderer.register_texture(_gl_view(ctx))
    rects: dict[str, tuple[int, int, int, int]] = {}

    _frame(ctx, renderer, fbo, lambda: _demo_window(view_id, rects))  # the very first frame
    assert ctx.error == "GL_NO_ERROR"
    pixels = _read(fbo)

    from PIL import Image

    Image.fromarray(pixels).save(PNG_PATH)

    # The font atlas was requested through the texture protocol and created in this frame.
    assert renderer.texture_events["create"] >= 1
    atlas = list(imgui.get_platform_io().textures)
    assert atlas and all(t.status == imgui.ImTextureStatus.ok for t in atlas)
    assert all(t.tex_id != view_id for t in atlas), "ImGui and user texture ids must differ"

    x0, y0, x1, y1 = rects["text"]
    text = pixels[y0:y1, x0:x1].reshape(-1, 3).astype(int)
    bright = (text > 200).all(axis=1).sum()
    full = (text >= 250).all(axis=1).sum()
    assert bright > 60, "text pixels must be drawn"
    assert full > 40, "crisp text has fully covered (white) pixels"
    assert bright < 0.6 * len(text), "text is glyphs, not a filled box"

    x0, y0, x1, y1 = rects["button"]
    button = np.median(pixels[y0:y1, x0:x1].reshape(-1, 3), axis=0)
    assert button[2] > button[0] + 30, f"button should be blue-ish, got {button}"

    x0, y0, x1, y1 = rects["slider"]
    slider = pixels[y0:y1, x0:x1].reshape(-1, 3).astype(int)
    grab = ((slider[:, 2] > 180) & (slider[:, 0] < 110)).sum()
    assert grab > 20, "slider grab must be visible"

    _check_image(pixels, rects["image"], 16 / 64)

    # Outside the ImGui window nothing was drawn.
    wx0, wy0, wx1, wy1 = rects["window"]
    outside = np.ones(pixels.shape[:2], bool)
    outside[wy0:wy1, wx0:wx1] = False
    assert (pixels[outside] == BG).all()


def test_framebuffer_scale_and_clipping(ctx, renderer) -> None:
    io = imgui.get_io()
    io.display_size = imgui.ImVec2(W / 2, H / 2)
    io.display_framebuffer_scale = imgui.ImVec2(2.0, 2.0)
    fbo = _target(ctx, (W, H))
    view_id = renderer.register_texture(_gl_view(ctx))
    rects: dict[str, tuple[int, int, int, int]] = {}

    def build() -> None:
        imgui.set_next_window_pos(imgui.ImVec2(10, 10))
        imgui.set_next_window_size(imgui.ImVec2(120, 100))  # too small: the image is clipped
        imgui.begin("clipped")
        rects["window"] = tuple(
            int(v * 2)
            for v in (
                imgui.get_window_pos().x,
                imgui.get_window_pos().y,
                imgui.get_window_pos().x + imgui.get_window_size().x,
                imgui.get_window_pos().y + imgui.get_window_size().y,
            )
        )
        imgui.dummy(imgui.ImVec2(10, 30))
        image(view_id, (64, 64))
        rects["image"] = _item_rect(2.0)
        imgui.end()

    for _ in range(2):
        _frame(ctx, renderer, fbo, build)
    pixels = _read(fbo)
    x0, y0, x1, y1 = rects["image"]
    wx0, wy0, wx1, wy1 = rects["window"]
    assert y1 > wy1, "the image must reach past the window bottom (clipped)"
    # Visible part of the image at 2x: red band on top, then green.
    top = pixels[y0 + 2 : y0 + 30, x0 + 2 : x1 - 2].reshape(-1, 3).astype(int)
    assert (np.abs(top - RED) <= 2).all()
    green = pixels[y0 + 36 : wy1 - 4, x0 + 2 : x1 - 2].reshape(-1, 3).astype(int)
    assert (np.abs(green - GREEN) <= 2).all()
    # Scissor (with the y flip) kept the image inside the window.
    below = pixels[wy1 + 1 : y1, x0:x1].reshape(-1, 3)
    assert (below == BG).all()


def test_texture_protocol_create_update_destroy(ctx, renderer) -> None:
    fbo = _target(ctx)
    sizes = [0, 0, 30, 60, 90, 0, 0, 0]

    def build(size: float) -> None:
        imgui.begin("fonts")
        if size:
            imgui.push_font(None, size)
        imgui.text("Lighting ABCDEFGHIJKLMNOPQRSTUVWXYZ abcdefghijklmnopqrstuvwxyz 0123456789")
        if size:
            imgui.pop_font()
        imgui.end()

    for size in sizes:
        _frame(ctx, renderer, fbo, lambda size=size: build(size))
        assert ctx.error == "GL_NO_ERROR"

    events = renderer.texture_events
    assert events["create"] >= 2, events  # the atlas grew into new pages
    assert events["update"] >= 1, events  # new glyph sizes were baked into an existing page
    assert events["destroy"] >= 1, events  # old pages were dropped

    alive = [t for t in imgui.get_platform_io().textures]
    assert alive and all(t.status == imgui.ImTextureStatus.ok for t in alive)
    owned = {i for i, e in renderer._textures.items() if e.owned}
    assert owned == {t.tex_id for t in alive}, "no leaked or missing GL textures"
    for t in alive:  # the GL copy matches ImGui's pixels (whole creates + partial updates)
        gl_tex = renderer.get_texture(t.tex_id)
        assert gl_tex.size == (t.width, t.height)
        gl_pixels = np.frombuffer(gl_tex.read(alignment=1), np.uint8)
        assert np.array_equal(gl_pixels, t.get_pixels_array())


def test_alpha8_atlas(ctx, renderer) -> None:
    imgui.get_io().fonts.tex_desired_format = imgui.ImTextureFormat.alpha8
    fbo = _target(ctx)
    rects: dict[str, tuple[int, int, int, int]] = {}

    def build() -> None:
        imgui.begin("alpha8")
        imgui.text("Alpha8 font atlas")
        rects["text"] = _item_rect()
        imgui.end()

    for _ in range(2):  # a new auto-sized window stays hidden in its first frame
        _frame(ctx, renderer, fbo, build)
    assert [t.format for t in imgui.get_platform_io().textures] == [imgui.ImTextureFormat.alpha8]
    x0, y0, x1, y1 = rects["text"]
    text = _read(fbo)[y0:y1, x0:x1].reshape(-1, 3).astype(int)
    assert (text >= 250).all(axis=1).sum() > 30, "white glyphs from the alpha8 atlas"


def test_user_texture_ids(ctx, renderer) -> None:
    fbo = _target(ctx)
    a, b = _gl_view(ctx), _gl_view(ctx)
    id_a, id_b = renderer.register_texture(a), renderer.register_texture(b)
    _frame(ctx, renderer, fbo, lambda: imgui.text("x"))
    atlas_ids = {t.tex_id for t in imgui.get_platform_io().textures}
    assert len({id_a, id_b} | atlas_ids) == 2 + len(atlas_ids)
    assert 0 not in {id_a, id_b} | atlas_ids
    assert renderer.get_texture(id_a) is a

    renderer.remove_texture(id_a)
    with pytest.raises(KeyError):
        renderer.remove_texture(id_a)
    with pytest.raises(KeyError):
        renderer.remove_texture(next(iter(atlas_ids)))  # ImGui's own texture
    assert renderer.register_texture(a) not in (id_a, id_b), "ids are never reused"

    imgui.new_frame()
    image(id_a, (16, 16))
    imgui.render()
    with pytest.raises(KeyError, match="unknown to the renderer"):
        renderer.render(imgui.get_draw_data())

    ms = ctx.texture((8, 8), 4, samples=4) if ctx.max_samples >= 4 else None
    if ms is not None:
        with pytest.raises(ValueError):
            renderer.register_texture(ms)


def test_vtx_offset_is_honoured(ctx, renderer) -> None:
    """Fake draw data with a command whose indices are relative to a vertex offset."""
    from types import SimpleNamespace

    fbo = _target(ctx)
    white = ctx.texture((1, 1), 4, data=b"\xff" * 4)
    white_id = renderer.register_texture(white)
    vert = np.dtype([("pos", "<f4", 2), ("uv", "<f4", 2), ("col", "<u4")])
    assert vert.itemsize == imgui.VERTEX_SIZE
    red, blue = 0xFF0000FF, 0xFFFF0000  # IM_COL32: A B G R
    vtx = np.zeros(8, vert)
    vtx["pos"] = [(0, 0), (W / 2, 0), (W / 2, H), (0, H), (W / 2, 0), (W, 0), (W, H), (W / 2, H)]
    vtx["col"] = [red] * 4 + [blue] * 4
    idx_dtype = np.uint16 if imgui.INDEX_SIZE == 2 else np.uint32
    idx = np.array([0, 1, 2, 0, 2, 3] * 2, idx_dtype)

    def vector(arr: np.ndarray) -> SimpleNamespace:
        return SimpleNamespace(size=lambda: len(arr), data_address=lambda: arr.ctypes.data)

    def cmd(idx_offset: int, vtx_offset: int) -> SimpleNamespace:
        return SimpleNamespace(
            elem_count=6, idx_offset=idx_offset, vtx_offset=vtx_offset,
            clip_rect=imgui.ImVec4(0, 0, W, H),
            tex_ref=SimpleNamespace(get_tex_id=lambda: white_id),
        )  # fmt: skip

    cmd_list = SimpleNamespace(
        vtx_buffer=vector(vtx), idx_buffer=vector(idx), cmd_buffer=[cmd(0, 0), cmd(6, 4)]
    )
    draw_data = SimpleNamespace(
        textures=None, cmd_lists=[cmd_list], cmd_lists_count=1,
        display_pos=imgui.ImVec2(0, 0), display_size=imgui.ImVec2(W, H),
        framebuffer_scale=imgui.ImVec2(1, 1),
    )  # fmt: skip
    ctx.clear(0.0, 0.0, 0.0, 1.0)
    renderer.render(draw_data)
    pixels = _read(fbo)
    assert (pixels[:, : W // 2 - 1] == RED).all()
    assert (pixels[:, W // 2 + 1 :] == (0, 0, 255)).all(), "the second quad uses vtx_offset 4"
    assert ctx.error == "GL_NO_ERROR"


def test_gl_state_after_render(ctx, renderer) -> None:
    fbo = _target(ctx)
    other = _target(ctx)  # leaves `other` bound
    other.viewport = (5, 5, 100, 100)
    ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    imgui.new_frame()
    imgui.text("state")
    imgui.render()
    renderer.render(imgui.get_draw_data(), framebuffer=fbo)

    assert ctx.fbo is other, "the previously bound framebuffer is bound again"
    assert other.viewport == (5, 5, 100, 100)
    assert fbo.viewport == (0, 0, W, H)
    assert ctx.error == "GL_NO_ERROR"

    # Scissor is off: a clear covers the whole framebuffer.
    fbo.use()
    ctx.clear(1.0, 0.0, 1.0, 1.0, depth=0.0)
    assert (_read(fbo) == (255, 0, 255)).all()

    # Depth test is still enabled: a quad at z = 0.5 fails against depth 0 everywhere.
    prog = ctx.program(
        vertex_shader="#version 330\nin vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }",
        fragment_shader="#version 330\nout vec4 c; void main() { c = vec4(1.0); }",
    )
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], "f4").tobytes())
    vao = ctx.vertex_array(prog, [(quad, "2f", "p")])
    vao.render(moderngl.TRIANGLE_STRIP)
    assert (_read(fbo) == (255, 0, 255)).all(), "depth test must still be on"
    ctx.disable(moderngl.DEPTH_TEST)
    vao.render(moderngl.TRIANGLE_STRIP)  # ccw, front-facing: cull leaves it
    assert (_read(fbo) == (255, 255, 255)).all()


def test_release_then_destroy_context(ctx, imgui_ctx) -> None:
    r = ImguiRenderer(ctx)
    io = imgui.get_io()
    assert io.backend_flags & imgui.BackendFlags_.renderer_has_textures
    fbo = _target(ctx)
    for _ in range(2):
        _frame(ctx, r, fbo, lambda: imgui.text("bye"))
    textures = list(imgui.get_platform_io().textures)
    r.release()
    r.release()  # idempotent
    # ImTextureData.set_status(destroyed) turns a texture that still has pixels into
    # want_create, so a later renderer can recreate it.
    assert all(t.tex_id == 0 for t in textures)
    assert all(
        t.status in (imgui.ImTextureStatus.destroyed, imgui.ImTextureStatus.want_create)
        for t in textures
    )
    assert not io.backend_flags & imgui.BackendFlags_.renderer_has_textures

    r2 = ImguiRenderer(ctx)  # a new renderer on the same ImGui context
    _frame(ctx, r2, fbo, lambda: imgui.text("again"))
    assert r2.texture_events["create"] >= 1
    assert all(t.status == imgui.ImTextureStatus.ok for t in imgui.get_platform_io().textures)
    r2.release()
    imgui.destroy_context(imgui_ctx)
    assert ctx.error == "GL_NO_ERROR"


def test_destroy_context_then_release(ctx) -> None:
    context = imgui.create_context()
    imgui.get_io().set_ini_filename(None)
    imgui.get_io().display_size = imgui.ImVec2(64, 64)
    r = ImguiRenderer(ctx)
    fbo = _target(ctx, (64, 64))
    _frame(ctx, r, fbo, lambda: imgui.text("x"))
    gl_textures = [e.texture for e in r._textures.values()]
    imgui.destroy_context(context)
    r.release()  # must not touch the dead ImGui context
    assert all(isinstance(t.mglo, moderngl.InvalidObject) for t in gl_textures)
    assert ctx.error == "GL_NO_ERROR"


# ---------------------------------------------------------------------- input
@pytest.fixture
def headless_window():
    from pv112demo.ui.launch import _headless_window_cls

    try:
        wnd = _headless_window_cls()(size=(W, H), gl_version=(3, 3))
    except Exception as exc:  # pragma: no cover
        pytest.skip(f"no headless moderngl-window: {exc}")
    yield wnd
    wnd.destroy()
    wnd.ctx.release()


class _App:
    """A stand-in for a WindowConfig: forwards window events to ImguiInput."""

    def __init__(self, wnd, keys=None) -> None:
        self.wnd = wnd
        self.input = ImguiInput(wnd, keys=keys)
        self.renderer = ImguiRenderer(wnd.ctx)
        self.values: dict[str, object] = {"slider": 0.5, "text": ""}
        self.rects: dict[str, tuple[int, int, int, int]] = {}

    def frame(self) -> None:
        self.input.new_frame(1.0 / 60.0)
        imgui.new_frame()
        imgui.set_next_window_pos(imgui.ImVec2(20, 20))
        imgui.set_next_window_size(imgui.ImVec2(400, 200))
        imgui.begin("input")
        _, self.values["slider"] = imgui.slider_float("value", self.values["slider"], 0.0, 1.0)
        self.rects["slider"] = _item_rect()
        _, self.values["text"] = imgui.input_text("name", self.values["text"])
        self.rects["text"] = _item_rect()
        imgui.end()
        imgui.render()
        self.wnd.clear()
        self.renderer.render(imgui.get_draw_data())

    # what a backend does for a mouse button (moderngl-window glfw/pyglet window code)
    def press(self, x, y, button=1) -> None:
        self.wnd._handle_mouse_button_state_change(button, True)
        self.input.on_mouse_press_event(x, y, button)
        self.frame()

    def release(self, x, y, button=1) -> None:
        self.wnd._handle_mouse_button_state_change(button, False)
        self.input.on_mouse_release_event(x, y, button)
        self.frame()

    def move(self, x, y) -> None:
        if self.wnd.mouse_states.any:
            self.input.on_mouse_drag_event(x, y, 0, 0)
        else:
            self.input.on_mouse_position_event(x, y, 0, 0)
        self.frame()


def test_slider_drag_through_input(headless_window, imgui_ctx) -> None:
    app = _App(headless_window)
    assert imgui.get_io().display_size.x == W
    app.frame()
    x0, y0, x1, y1 = app.rects["slider"]
    start = app.values["slider"]
    gx = int(x0 + start * (x1 - x0))
    gy = (y0 + y1) // 2

    app.move(gx, gy)
    app.press(gx, gy)
    assert imgui.get_io().want_capture_mouse
    pressed = app.values["slider"]
    for step in range(1, 6):
        app.move(gx + 12 * step, gy)
    assert app.values["slider"] > pressed + 0.1, "dragging right increases the value"
    right = app.values["slider"]
    for step in range(1, 11):
        app.move(gx + 60 - 15 * step, gy)
    app.release(gx - 90, gy)
    assert app.values["slider"] < right - 0.2, "dragging left decreases the value"
    released = app.values["slider"]
    app.move(gx + 100, gy)  # no button held: nothing changes
    assert app.values["slider"] == released
    app.renderer.release()


def test_text_keys_and_wheel_through_input(headless_window, imgui_ctx) -> None:
    from moderngl_window.context.base import KeyModifiers
    from moderngl_window.context.glfw.keys import Keys as GlfwKeys

    app = _App(headless_window, keys=GlfwKeys)  # headless has no key codes
    assert build_key_map(headless_window.keys) == {}
    assert app.input.key_map[GlfwKeys.A] == imgui.Key.a
    app.frame()
    x0, y0, x1, y1 = app.rects["text"]
    app.move(x0 + 10, (y0 + y1) // 2)
    app.press(x0 + 10, (y0 + y1) // 2)
    app.release(x0 + 10, (y0 + y1) // 2)
    assert imgui.get_io().want_text_input

    for ch in "hi!":
        app.input.on_unicode_char_entered(ch)
        app.frame()
    assert app.values["text"] == "hi!"

    mods = KeyModifiers()
    app.input.on_key_event(GlfwKeys.BACKSPACE, GlfwKeys.ACTION_PRESS, mods)
    app.frame()
    assert imgui.is_key_down(imgui.Key.backspace)
    app.input.on_key_event(GlfwKeys.BACKSPACE, 2, mods)  # GLFW_REPEAT: still held
    app.frame()
    assert imgui.is_key_down(imgui.Key.backspace)
    app.input.on_key_event(GlfwKeys.BACKSPACE, GlfwKeys.ACTION_RELEASE, mods)
    app.frame()
    assert not imgui.is_key_down(imgui.Key.backspace)
    assert app.values["text"] == "hi"

    mods.ctrl = True
    app.input.on_key_event(GlfwKeys.A, GlfwKeys.ACTION_PRESS, mods)
    app.frame()
    io = imgui.get_io()
    assert io.key_ctrl and imgui.is_key_down(imgui.Key.a)
    mods.ctrl = False
    app.input.on_key_event(GlfwKeys.A, GlfwKeys.ACTION_RELEASE, mods)
    app.frame()
    assert not io.key_ctrl

    app.input.on_mouse_scroll_event(0.0, -1.0)
    app.input.new_frame(1.0 / 60.0)
    imgui.new_frame()
    assert io.mouse_wheel == -1.0
    imgui.end_frame()
    app.renderer.release()


def test_input_without_context_is_harmless(headless_window) -> None:
    inp = ImguiInput(headless_window)
    assert imgui.get_current_context() is None
    assert inp.on_mouse_press_event(1, 1, 1) is False
    assert inp.on_key_event("x", "ACTION_PRESS", None) is False
    inp.on_resize(10, 10)
    inp.new_frame(0.0)


def test_an_opaque_image_at_its_size_is_copied_as_it_would_be_drawn(ctx, renderer) -> None:
    """A view shown 1:1 is copied from its framebuffer: the same pixels as the drawn quad."""
    _target(ctx)
    tex = _gl_view(ctx)
    source = ctx.framebuffer([tex])
    copied = renderer.register_texture(tex, opaque=True, source=source)
    drawn = renderer.register_texture(tex, opaque=True)
    pictures, unders = [], []
    for tex_id in (copied, drawn):
        fbo = _target(ctx)
        rects: dict[str, tuple[int, int, int, int]] = {}
        for _ in range(2):
            _frame(ctx, renderer, fbo, lambda t=tex_id, r=rects: _demo_window(t, r))
        ctx.clear(BG[0] / 255, BG[1] / 255, BG[2] / 255, 1.0)
        calls = renderer.render(imgui.get_draw_data(), fbo, clip=[(0, 0, W, H)],
                                under=unders.append)
        assert calls > 0 and ctx.error == "GL_NO_ERROR"
        pictures.append(_read(fbo))
    assert (pictures[0] == pictures[1]).all()
    _check_image(pictures[0], rects["image"], 16 / 64)
    # What the copied image covers needs no background; the drawn one's does.
    x0, y0, x1, y1 = rects["image"]
    inside = [(r[0] < x1 and r[2] > x0 and r[1] < y1 and r[3] > y0) for r in unders[0]]
    assert not any(inside) and len(unders[0]) > 1
    assert unders[1] == [(0, 0, W, H)]
    # The floor's composite takes the same path.
    fbo = _target(ctx)
    ctx.clear(0.0, 0.0, 0.0, 1.0)
    renderer.draw_image(copied, (8, 8, 72, 72), fbo)
    renderer.draw_image(drawn, (100, 8, 164, 72), fbo)
    pixels = _read(fbo)
    assert (pixels[8:72, 8:72] == pixels[8:72, 100:164]).all()
    _check_image(pixels, (8, 8, 72, 72), 16 / 64)
