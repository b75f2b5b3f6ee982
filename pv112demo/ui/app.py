"""The window: Light & Material and Light Positioning in one moderngl-window ``WindowConfig``.

Per frame: ImGui lays the window out (:mod:`pv112demo.ui.layout`); each view comes from the
:class:`~pv112demo.ui.view_cache.ViewCache` (re-rendered only when the scene or its size
changed) and is shown with ``imgui.image``; the command window and the panel edit
``state.scene``. Frames are drawn on demand: after input, or while a value is held; an idle
window draws nothing (a lecturer's laptop on battery). Keys: :mod:`pv112demo.ui.keys`.

The command line (:mod:`pv112demo.cli`) parses the flags and loads the scene; it hands the
window an :class:`~pv112demo.ui.state.AppState` through :func:`create_app`.
"""

from __future__ import annotations

import logging
import os
import time
import warnings
import weakref
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import moderngl_window as mglw
import numpy as np
from imgui_bundle import imgui, implot

from pv112demo.gpu.headless import MESA_HINT, ContextError
from pv112demo.meshes import MeshError
from pv112demo.scene import TERMS, Scene
from pv112demo.ui import keys
from pv112demo.ui.canvas import Canvas, Fill, window_fill
from pv112demo.ui.command_window import command_window_menu, draw_command_window
from pv112demo.ui.commands import PAGE_TITLES, command_text
from pv112demo.ui.explain_panel import (
    CLICK_SLOP,
    ProbeSession,
    draw_explain,
    draw_vectors,
    probe_button,
)
from pv112demo.ui.files import FileActions
from pv112demo.ui.imgui_input import ImguiInput
from pv112demo.ui.imgui_renderer import ImguiRenderer, image
from pv112demo.ui.layout import ROW_MAX, Rect, compare_layout, grid_layout, layout
from pv112demo.ui.lesson_bar import TEXT as LESSON_TEXT
from pv112demo.ui.lesson_bar import bar_height, draw_bar
from pv112demo.ui.menus import compare_menu_items, models_menu_items
from pv112demo.ui.panels import draw_panel
from pv112demo.ui.state import AppState
from pv112demo.ui.view_cache import ViewCache

TITLES = {"material": "Light & Material", "position": "Light Positioning"}
LABELS = {"screen": "Screen-space view", "world": "World-space view",
          "commands": "Command manipulation window", "panel": "Controls",
          "explain": "Explain: the lighting equation at the probed pixel"}
SCREEN_VIEW_TIP = ("drag: rotate the model; shift+drag: move it; ctrl+drag: scale x and y "
                   "(ctrl+shift: z)\ndouble-click: pick a vertex (its three weighted normals); "
                   "right-click: models, compare")
#: Frames drawn after an event, so ImGui's hover and active states settle before idling.
SETTLE_FRAMES = 3
FONT_SIZE = 16.0
WINDOW_SIZE = (1280, 720)


def _font_path(name: str) -> str | None:
    import imgui_bundle

    p = Path(imgui_bundle.__file__).parent / "assets" / "fonts" / name
    return str(p) if p.exists() else None


def _glfw_keys():
    from moderngl_window.context.glfw.keys import Keys

    return Keys


class TutorApp(mglw.WindowConfig):
    """The tutors' window.

    Attributes:
        state: The one state object (the scene and what the UI shows of it).
        views: The two views' textures, re-rendered only on change.
        files: Open, save, load, screenshots.
        canvas: The window's picture between frames (only what changed is repainted).
        fills: The fixed windows' backgrounds of the frame being built (the canvas paints
            them as opaque rectangles instead of blended quads).
        sync_phases: Finish the GPU at the end of each phase of a frame, so
            ``last_phases`` includes the GPU's share (the benchmark's breakdown).
        last_phases: The last frame's breakdown.
        frames: Frames drawn so far (tests check that an idle window draws none).
        pending: Frames still to draw before the window goes idle.
    """

    gl_version = (3, 3)
    title = "PV112 lighting tutor"
    window_size = WINDOW_SIZE
    aspect_ratio = None  # a fixed ratio letterboxes the viewport and shifts mouse coordinates
    resizable = True
    vsync = True
    samples = 0
    log_level = logging.WARNING

    def __init__(self, state: AppState, **kwargs) -> None:
        super().__init__(**kwargs)
        self.state = state
        self.wnd.title = f"{TITLES[state.demo]} - PV112 lighting tutor"
        # ImGui's CreateContext keeps another window's context current: make ours current
        # before configuring it (a test's second window would otherwise configure the first's).
        self.imgui_context = imgui.create_context()
        imgui.set_current_context(self.imgui_context)
        self.implot_context = implot.create_context()  # the falloff curves (ui/plots.py)
        implot.set_current_context(self.implot_context)
        io = imgui.get_io()
        io.set_ini_filename("")  # no imgui.ini beside the user's files; the layout is fixed
        io.config_input_text_cursor_blink = False  # a blinking cursor would need frames
        font, mono = _font_path("DroidSans.ttf"), _font_path("Inconsolata-Medium.ttf")
        if font:
            io.fonts.add_font_from_file_ttf(font, FONT_SIZE)
        # The command window is code: a monospaced font keeps gluLookAt's columns aligned.
        self.code_font = io.fonts.add_font_from_file_ttf(mono, FONT_SIZE) if mono else None
        imgui.style_colors_dark()
        self._applied_scale = 1.0
        self._apply_scale()
        self.gui = ImguiRenderer(self.ctx)
        # The headless window has no key codes; it borrows glfw's so tests can press keys.
        self.keys = self.wnd.keys if self.wnd.name != "headless" else _glfw_keys()
        self.input = ImguiInput(self.wnd, keys=self.keys)
        self.views = ViewCache(self.ctx, self.gui)
        self.probe = ProbeSession(self.ctx)
        self.files = FileActions(state, lambda what: self.views.targets[what].read(),
                                 self.shoot_window)
        self.actions: dict[str, Callable[[], None]] = {
            "reset": state.reset,
            "swap": state.swap,
            "page_material": lambda: state.set_page("material"),
            "page_spot": lambda: state.set_page("spot"),
            "page_lmodel": lambda: state.set_page("lmodel"),
            "toggle_panel": state.toggle_panel,
            "flat_smooth": state.toggle_flat_smooth,
            "cycle_normals": state.cycle_show_normals,
            "cycle_weighting": state.cycle_weighting,
            "copy_code": self.copy_code,
            "quit": self.wnd.close,
            "probe": state.toggle_probe_mode,
            "escape": self.escape,
            "step_next": lambda: state.step_by(1),
            "step_previous": lambda: state.step_by(-1),
            "step_first": lambda: state.show_step(0),
            "step_last": lambda: state.show_step(-1),
            **{f"term_{t}": (lambda t=t: state.toggle_term(t)) for t in TERMS},
        }
        self.canvas = Canvas(self.ctx, self.gui)
        self.fills: list[Fill] = []
        self.sync_phases = False
        self.last_phases = FramePhases(0.0, 0.0, 0.0, 0.0)
        self.frames = 0
        self.pending = SETTLE_FRAMES
        self.window_shot: Path | None = None
        self.last_frame_ms = 0.0
        self.closed = False

    @property
    def renderer(self):
        """The model renderer (programs, meshes) both views draw with."""
        return self.views.renderer

    def run(self, action: str) -> None:
        """Run one of the window's actions by name (keys, menus and buttons all do)."""
        self.actions[action]()

    def escape(self) -> None:
        """Esc: leave probe mode; outside it, quit."""
        if self.state.probe_mode:
            self.state.leave_probe_mode()
        else:
            self.wnd.close()

    # -- frames ---------------------------------------------------------------------------------

    def wants_frame(self) -> bool:
        """Whether the next loop iteration must draw (else the window waits for events)."""
        return self.pending > 0 or self.state.held is not None or self.window_shot is not None

    def wake(self, frames: int = SETTLE_FRAMES) -> None:
        """Something happened: draw a few frames."""
        self.pending = max(self.pending, frames)

    def on_render(self, time_: float, frame_time: float) -> None:
        """Draw one frame of the whole window: lay it out, repaint what changed, present."""
        start = time.perf_counter()
        self.frames += 1
        self.pending = max(0, self.pending - 1)
        version = self.state.version
        # Contexts are per window: another window (a test's second app) may have made its own
        # current.
        imgui.set_current_context(self.imgui_context)
        implot.set_current_context(self.implot_context)
        self._apply_scale()
        self.views.render_seconds = 0.0
        self.views.sync = self.sync_phases
        self.fills = []
        self.input.new_frame(frame_time)
        imgui.new_frame()
        self.draw_ui()
        imgui.render()
        self.views.render_requested(self.state)
        built = time.perf_counter()
        self.wnd.use()
        self.canvas.draw(imgui.get_draw_data(), tuple(self.fills), self.views.take_changed())
        if self.sync_phases:
            self.ctx.finish()
        drawn = time.perf_counter()
        self.canvas.present(self.wnd.fbo)
        if self.sync_phases:
            self.ctx.finish()
        end = time.perf_counter()
        self.last_phases = FramePhases(self.views.render_seconds,
                                       built - start - self.views.render_seconds,
                                       drawn - built, end - drawn)
        if self.window_shot is not None:
            path, self.window_shot = self.window_shot, None
            self.files.save_png(self.read_window(), path)  # a failure goes to the status line
            self.wake()
        if self.state.version != version:
            self.wake()  # the UI changed the scene: show the result, then settle
        self.last_frame_ms = (time.perf_counter() - start) * 1000.0

    def render_frame(self, frame_time: float = 1 / 60) -> None:
        """Draw a frame now (tests, headless screenshots, the benchmark).

        Several windows may live in one process (tests, the benchmark's two): this one's GL
        context is made current first (on_render makes its ImGui and ImPlot contexts so).
        """
        self.ctx.__enter__()
        self.wnd.use()
        self.on_render(0.0, frame_time)

    def read_window(self) -> np.ndarray:
        """The window's pixels, top row first, (H, W, 4) uint8."""
        fbo = self.wnd.fbo
        w, h = fbo.size
        data = fbo.read(components=4, viewport=(0, 0, w, h))
        return np.frombuffer(data, np.uint8).reshape(h, w, 4)[::-1].copy()

    def shoot_window(self, path: Path) -> None:
        """Save the whole window to ``path`` after the next frame."""
        self.window_shot = path

    # -- UI -------------------------------------------------------------------------------------

    def _apply_scale(self) -> None:
        scale = self.state.ui_scale
        if scale != self._applied_scale:
            style = imgui.get_style()
            style.scale_all_sizes(scale / self._applied_scale)
            style.font_scale_main = scale
            self._applied_scale = scale

    def draw_ui(self) -> None:
        """Lay out and draw every window of the frame."""
        st = self.state
        w, h = self.wnd.size
        flags = (imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize
                 | imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_saved_settings)
        # The image covers the window: no background to blend under it (pixels cost).
        view_flags = (flags | imgui.WindowFlags_.no_scrollbar
                      | imgui.WindowFlags_.no_scroll_with_mouse | imgui.WindowFlags_.no_background)
        if self.wnd.title != (title := f"{TITLES[st.demo]} - PV112 lighting tutor"):
            self.wnd.title = title  # a lesson's step may show the other tutor
        bar = bar_height(st, w)
        if bar:
            draw_bar(st, Rect(0.0, h - bar, w, bar))
            h = max(1.0, h - bar)
        variants = st.variants() if st.layout == "compare" else []
        if variants:
            arrange = grid_layout if len(variants) > ROW_MAX else compare_layout
            rects = arrange(len(variants), w, h, st.ui_scale, st.show_panel)
            for k, variant in enumerate(variants):
                _window(rects[f"view{k}"], f"{variant.label}###view{k}", view_flags,
                        lambda k=k, v=variant: self.draw_view(f"view{k}", v.scene, "screen"))
        else:
            rects = layout(st.demo, w, h, st.ui_scale, st.show_panel, explain=st.probe_mode)
            for name in ("screen", "world"):
                _window(rects[name], LABELS[name], view_flags,
                        lambda name=name: self.draw_view(name))
        # The tutor views' targets stay (coming back is instant); others go with their panels.
        self.views.forget(keep=("screen", "world", *(f"view{k}" for k in range(len(variants)))))
        if "explain" in rects:
            _window(rects["explain"], LABELS["explain"] + "###explain", flags,
                    lambda: draw_explain(st, self.probe, self.run), self.fills)
        elif "commands" in rects:
            title = LABELS["commands"]
            if st.demo == "material":
                pages = "/".join(keys.label(f"page_{p}", st.demo) for p in PAGE_TITLES)
                title += f" - {PAGE_TITLES[st.page]} ({pages})"
            _window(rects["commands"], title + "###commands", flags, self.draw_commands,
                    self.fills)
        if "panel" in rects:
            _window(rects["panel"], LABELS["panel"] + "###panel", flags, self.draw_panel,
                    self.fills)
        self.files.dialog.draw()

    def draw_view(self, name: str, scene: Scene | None = None, kind: str | None = None) -> None:
        """One 3D view: render it at its on-screen size if needed, show it, take the mouse.

        ``scene`` and ``kind`` draw a compare panel (a variant of the scene, a screen view).
        """
        st = self.state
        kind = kind or name
        avail = imgui.get_content_region_avail()
        size = (max(1, int(avail.x)), max(1, int(avail.y)))
        fb = imgui.get_io().display_framebuffer_scale
        pixels = (max(1, int(size[0] * fb.x)), max(1, int(size[1] * fb.y)))
        # The frustum drawn in the world view has the screen view's shape (drawn first).
        aspect = pixels[0] / pixels[1] if kind == "screen" else self.views.screen_aspect()
        texture = self.views.texture(name, st, pixels, aspect, scene, kind)
        tutor_view = scene is None  # not a compare panel
        if tutor_view and kind == "screen":
            if st.probe_mode:  # the probe reads the picture of this scene: draw it now
                self.views.render_requested(st, (name,))
            self.probe.update(st, self.renderer, self.views.targets[name])
        self.wnd.use()
        pos = imgui.get_cursor_screen_pos()
        image(texture, imgui.ImVec2(*size))
        rect = st.rects[f"view.{name}"] = Rect(pos.x, pos.y, size[0], size[1])
        if tutor_view:
            draw_vectors(self.probe.explanation, st.scene, kind, rect, pixels)
        imgui.set_cursor_screen_pos(pos)
        imgui.set_next_item_allow_overlap()  # the probe button sits on top of the view
        imgui.invisible_button(f"##mouse_{name}", imgui.ImVec2(*size),
                               imgui.ButtonFlags_.mouse_button_left
                               | imgui.ButtonFlags_.mouse_button_right)
        io = imgui.get_io()
        clicked = (imgui.is_item_deactivated()
                   and io.mouse_drag_max_distance_sqr[0] <= CLICK_SLOP ** 2)  # not a drag
        if tutor_view and kind == "screen" and st.probe_mode and clicked:
            # probe the pixel under the cursor
            st.probe_click = (int((io.mouse_pos.x - pos.x) * fb.x),
                              int((io.mouse_pos.y - pos.y) * fb.y))
            self.wake()
        picking = not tutor_view and st.compare is not None and st.compare.is_preset
        if picking and clicked:
            st.take_variant(int(name.removeprefix("view")))
        if imgui.is_item_active() and imgui.is_mouse_dragging(0, 0.0):
            if kind == "screen":
                st.drag_screen_view(io.mouse_delta.x, io.mouse_delta.y, size[1], io.key_shift,
                                    io.key_ctrl)
            else:
                st.orbit(io.mouse_delta.x, io.mouse_delta.y)
        if kind == "screen" and imgui.is_item_hovered() and imgui.is_mouse_double_clicked(0):
            st.pick_at(io.mouse_pos.x - pos.x, io.mouse_pos.y - pos.y, size, scene)
        if kind == "world" and imgui.is_item_hovered() and io.mouse_wheel != 0.0:
            st.zoom(io.mouse_wheel)
        if imgui.is_item_hovered() and not imgui.is_item_active():
            imgui.set_tooltip((f"{LESSON_TEXT['take']}\n" if picking else "")
                              + ("click: explain this pixel; " if st.probe_mode else "")
                              + (SCREEN_VIEW_TIP if kind == "screen"
                                 else "drag: orbit, wheel: zoom; right-click: menu"))
        if imgui.begin_popup_context_item(f"menu_{name}"):
            self.view_menu(kind)
            imgui.end_popup()
        if tutor_view and kind == "screen":
            imgui.set_cursor_screen_pos(imgui.ImVec2(pos.x + 4, pos.y + 4))
            probe_button(st, self.run)

    def view_menu(self, name: str) -> None:
        """The right-click menus of the views (the tutors': models, materials, toggle)."""
        st = self.state
        if name == "screen":
            models_menu_items(st, self.files.ask_mesh)
            if imgui.begin_menu("Compare side by side"):
                compare_menu_items(st)
                imgui.end_menu()
            if st.layout == "compare" and imgui.menu_item("back to the tutor's views", "",
                                                          False)[0]:
                st.set_compare(None)
            return
        if imgui.begin_menu("Models"):
            models_menu_items(st, self.files.ask_mesh)
            imgui.end_menu()
        if imgui.begin_menu("Materials"):
            for preset_name, label in st.material_presets():
                if imgui.menu_item(label, "", False)[0]:
                    st.set_material(preset_name)
            imgui.end_menu()
        if imgui.menu_item("toggle model", "", st.scene.world_view.show_model)[0]:
            st.toggle_world_model()

    def draw_commands(self) -> None:
        """The command manipulation window and its menu."""
        st = self.state
        draw_command_window(st, st.rects, self.code_font)
        command_window_menu(st, self.run)

    def code(self) -> str:
        """The command window's text."""
        st = self.state
        return command_text(st.scene, st.demo, st.page, st.light_index)

    def copy_code(self) -> None:
        """Put the command window's text on the clipboard (the system's, with glfw)."""
        text = self.code()
        imgui.set_clipboard_text(text)
        if self.wnd.name == "glfw":
            import glfw

            glfw.set_clipboard_string(self.wnd._window, text)  # noqa: SLF001
        self.state.message = "the command window's text is on the clipboard"

    def info(self) -> str:
        """What the renderer is doing, for the shading page."""
        try:
            key = self.renderer.key_for(self.state.scene)
        except MeshError:  # the status line says why (ViewCache); the panel still draws
            return "program: none (the model cannot be built)"
        return (f"program: {key.describe()}\n{self.renderer.programs.compiles} programs compiled"
                f" so far; last frame {self.last_frame_ms:.1f} ms on "
                f"{self.ctx.info['GL_RENDERER']}")

    def draw_panel(self) -> None:
        """The panel and the status line."""
        st = self.state
        if st.message:
            imgui.text_wrapped(st.message)
            imgui.separator()
        draw_panel(st, self.files, self.run, self.info())

    # -- events ---------------------------------------------------------------------------------
    # Every event goes to ImGui and wakes the window for a few frames.

    def on_resize(self, width: int, height: int) -> None:  # noqa: D102 - moderngl-window hook
        self.input.on_resize(width, height)
        self.wake()

    def on_mouse_position_event(self, x, y, dx, dy) -> None:  # noqa: D102
        self.input.on_mouse_position_event(x, y, dx, dy)
        self.wake()

    def on_mouse_drag_event(self, x, y, dx, dy) -> None:  # noqa: D102
        self.input.on_mouse_drag_event(x, y, dx, dy)
        self.wake()

    def on_mouse_press_event(self, x, y, button) -> None:  # noqa: D102
        self.input.on_mouse_press_event(x, y, button)
        self.wake()

    def on_mouse_release_event(self, x, y, button) -> None:  # noqa: D102
        self.input.on_mouse_release_event(x, y, button)
        self.wake()

    def on_mouse_scroll_event(self, x_offset, y_offset) -> None:  # noqa: D102
        self.input.on_mouse_scroll_event(x_offset, y_offset)
        self.wake()

    def on_unicode_char_entered(self, char) -> None:  # noqa: D102
        self.input.on_unicode_char_entered(char)
        self.wake()

    def on_key_event(self, key, action, modifiers) -> None:  # noqa: D102
        wanted = self.input.on_key_event(key, action, modifiers)
        self.wake()
        if wanted or self.files.dialog.is_open or action != self.keys.ACTION_PRESS:
            return
        shortcut = keys.find(key, self.keys, self.state.demo)
        if shortcut is not None:
            self.run(shortcut.action)

    def close(self) -> None:
        """Free GL objects and the ImGui context."""
        if self.closed:
            return
        self.closed = True
        self.ctx.__enter__()
        imgui.set_current_context(self.imgui_context)
        self.probe.release()
        self.views.release()
        self.canvas.release()
        self.gui.release()
        implot.destroy_context(self.implot_context)
        imgui.destroy_context(self.imgui_context)


def _window(rect: Rect, title: str, flags: int, body: Callable[[], None],
            fills: list[Fill] | None = None) -> None:
    """An ImGui window fixed at ``rect``.

    With ``fills`` its background is not an ImGui quad but a rectangle added there, which the
    canvas paints opaque (windows without a background, the views, leave it None).
    """
    imgui.set_next_window_pos(imgui.ImVec2(rect.x, rect.y))
    imgui.set_next_window_size(imgui.ImVec2(rect.w, rect.h))
    if fills is not None:
        # A transparent background adds no quad (ImGui skips it); the border stays, which
        # the no_background flag would remove too.
        imgui.push_style_color(imgui.Col_.window_bg, imgui.ImVec4(0.0, 0.0, 0.0, 0.0))
    opened = imgui.begin(title, None, flags)[0]
    if fills is not None:
        imgui.pop_style_color()
        fills.append(window_fill(imgui.get_window_pos(), imgui.get_window_size()))
    if opened:
        body()
    imgui.end()


@dataclass(frozen=True)
class FramePhases:
    """Where one frame's time went, in seconds (the benchmark's frame breakdown).

    Attributes:
        views: Re-rendering the views that changed (none in a UI-only frame).
        build: ImGui's frame on the CPU: input, the windows' widgets, the vertex build.
        draw: The canvas repainting what changed.
        present: Copying the canvas to the window (and, synchronized, the GPU finishing).
    """

    views: float
    build: float
    draw: float
    present: float

    @property
    def total(self) -> float:
        """The whole frame."""
        return self.views + self.build + self.draw + self.present


# --- running ------------------------------------------------------------------------------------


def create_app(state: AppState, window: str = "glfw", size: tuple[int, int] = WINDOW_SIZE,
               fullscreen: bool = False) -> TutorApp:
    """Open a window ("glfw", or "headless": offscreen EGL) showing ``state``.

    This is moderngl-window's ``create_window_config_instance`` without its command line:
    our own flags are parsed once, by :mod:`pv112demo.cli`.

    Raises:
        ContextError: the window or its OpenGL context cannot be made, in one line.
    """
    mglw.setup_basic_logging(TutorApp.log_level)
    window_cls = mglw.get_local_window_cls(window)
    # glfw says why it failed in warnings (lines of their own on stderr): kept until it is
    # known whether the window opened, then put into the one line or passed on.
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        try:
            wnd = window_cls(
                title=TutorApp.title, size=size, fullscreen=fullscreen,
                resizable=TutorApp.resizable, visible=True, gl_version=TutorApp.gl_version,
                aspect_ratio=TutorApp.aspect_ratio, vsync=TutorApp.vsync,
                samples=TutorApp.samples, cursor=True,
                backend="egl" if window == "headless" else None,
                context_creation_func=TutorApp.init_mgl_context,
            )
        except Exception as e:  # glfw, EGL and glcontext raise whatever they raise
            reasons = [str(w.message) for w in said] + [str(e) or type(e).__name__]
            reason = " ".join(" ".join(reasons).split())
            hint = f" {MESA_HINT}" if window == "headless" else ""
            raise ContextError(f"cannot open a {window} window with OpenGL "
                               f"{'.'.join(map(str, TutorApp.gl_version))}: {reason}{hint}"
                               ) from None
    for w in said:  # the window opened: its warnings are not ours to swallow
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    mglw.activate_context(window=wnd)
    app = TutorApp(state, ctx=wnd.ctx, wnd=wnd, timer=mglw.timers.clock.Timer())
    wnd._config = weakref.ref(app)  # noqa: SLF001 - as moderngl-window does
    wnd.swap_buffers()
    wnd.set_default_viewport()
    return app


def window_shots(state: AppState, size: tuple[int, int] = WINDOW_SIZE,
                 steps: Sequence[int] | None = None) -> Iterator[np.ndarray]:
    """The whole window rendered offscreen, (H, W, 4) uint8: once, or once per lesson step.

    Args:
        state: What the window shows.
        size: The window's size.
        steps: The lesson's steps to show one after another in the one window (None: the
            window as it is).
    """
    app = create_app(state, "headless", size)
    try:
        for k in (steps if steps is not None else [None]):
            if k is not None:
                app.state.show_step(k)
            for _ in range(SETTLE_FRAMES):
                app.render_frame()
            yield app.read_window()
    finally:
        app.close()
        app.wnd.destroy()


def screenshot_window(state: AppState, size: tuple[int, int] = WINDOW_SIZE) -> np.ndarray:
    """The whole window rendered offscreen, (H, W, 4) uint8."""
    (image,) = window_shots(state, size)
    return image


def run_loop(app: TutorApp) -> None:
    """The main loop: draw when something changed, otherwise wait for events."""
    wnd = app.wnd
    wait = None
    if wnd.name == "glfw":
        import glfw

        wait = glfw.wait_events_timeout
        glfw.set_window_refresh_callback(wnd._window, lambda _w: app.wake())  # noqa: SLF001
    timer = mglw.timers.clock.Timer()
    timer.start()
    # For the real-window test: how many frames have been drawn so far, rewritten after each
    # one, so that it can tell that an idle window draws none.
    log = os.environ.get("PV112DEMO_FRAME_LOG")
    while not wnd.is_closing:
        if app.wants_frame() or wait is None:
            t, dt = timer.next_frame()
            wnd.use()
            wnd.render(t, dt)
            if not wnd.is_closing:
                wnd.swap_buffers()  # also polls events
            if log:
                Path(log).write_text(f"{app.frames}\n")
        else:
            wait(0.5)
    if log:
        Path(log).write_text(f"{app.frames}\n")
    app.close()
    wnd.destroy()


__all__ = ["TutorApp", "create_app", "run_loop", "screenshot_window", "window_shots"]
