"""The window: Light & Material and Light Positioning in one moderngl-window ``WindowConfig``.

Per frame: ImGui lays the window out (:mod:`pv112demo.ui.layout`); each view is re-rendered
into its texture only when the scene or its size changed (at its on-screen size), then shown
with ``imgui.image``; the command window and the panel edit ``state.scene``. Frames are drawn
on demand: after input, or while a value is held; an idle window draws nothing (a lecturer's
laptop on battery). Keys (when no text field has the keyboard): ``r`` reset, ``s`` swap
(Light Positioning) or the spotlight page (Light & Material), ``m`` / ``l`` pages, ``p`` the
panel, Esc quit.
"""

from __future__ import annotations

import argparse
import dataclasses
import logging
import os
import time
from pathlib import Path

import moderngl_window as mglw
import numpy as np
from imgui_bundle import imgui

from pv112demo.cli import add_arguments, scene_from_args
from pv112demo.gpu.headless import save_png
from pv112demo.gpu.renderer import Renderer
from pv112demo.gpu.views import RenderTarget, WorldViewRenderer, render_screen_view
from pv112demo.materials import presets
from pv112demo.meshes import SUPPORTED_SUFFIXES, MeshError, mesh_for_model
from pv112demo.scene import SHAPES, Material, Model, SceneError, load_scene, save_scene
from pv112demo.ui.command_window import draw_command_window
from pv112demo.ui.commands import PAGE_TITLES, command_text
from pv112demo.ui.files import FileDialog
from pv112demo.ui.imgui_input import ImguiInput
from pv112demo.ui.imgui_renderer import ImguiRenderer, image
from pv112demo.ui.layout import Rect, layout
from pv112demo.ui.panels import draw_panel
from pv112demo.ui.state import AppState

TITLES = {"material": "Light & Material", "position": "Light Positioning"}
LABELS = {"screen": "Screen-space view", "world": "World-space view",
          "commands": "Command manipulation window", "panel": "Controls"}
#: Frames drawn after an event, so ImGui's hover and active states settle before idling.
SETTLE_FRAMES = 3
FONT_SIZE = 16.0


def _font_path(name: str) -> str | None:
    import imgui_bundle

    p = Path(imgui_bundle.__file__).parent / "assets" / "fonts" / name
    return str(p) if p.exists() else None


def _glfw_keys():
    from moderngl_window.context.glfw.keys import Keys

    return Keys


def _next_free(folder: Path, stem: str, suffix: str) -> Path:
    for n in range(1, 10000):
        p = folder / f"{stem}-{n:03d}{suffix}"
        if not p.exists():
            return p
    return folder / f"{stem}{suffix}"


class TutorApp(mglw.WindowConfig):
    """The tutors' window.

    Attributes:
        state: The one state object (the scene and what the UI shows of it).
        frames: Frames drawn so far (tests check that an idle window draws none).
        pending: Frames still to draw before the window goes idle.
    """

    gl_version = (3, 3)
    title = "PV112 lighting tutor"
    window_size = (1280, 720)
    aspect_ratio = None  # a fixed ratio letterboxes the viewport and shifts mouse coordinates
    resizable = True
    vsync = True
    samples = 0
    log_level = logging.WARNING

    @classmethod
    def add_arguments(cls, parser: argparse.ArgumentParser) -> None:
        """The app's flags (see :mod:`pv112demo.cli`)."""
        add_arguments(parser)

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        args = self.argv
        scene = scene_from_args(args)
        self.state = AppState.create(scene, args.demo, scene_path=args.scene,
                                     ui_scale=args.ui_scale or 1.0)
        self.wnd.title = f"{TITLES[args.demo]} - PV112 lighting tutor"
        self.imgui_context = imgui.create_context()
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
        self.renderer = Renderer(self.ctx)
        self.world_renderer = WorldViewRenderer(self.ctx)
        self.targets = {name: RenderTarget(self.ctx, (64, 64)) for name in ("screen", "world")}
        self.texture_ids: dict[str, int] = {}
        self.drawn: dict[str, tuple] = {}
        self.frames = 0
        self.pending = SETTLE_FRAMES
        self.dialog = FileDialog()
        self.window_shot: Path | None = None
        self.last_frame_ms = 0.0
        self.closed = False

    # -- frames ---------------------------------------------------------------------------------

    def wants_frame(self) -> bool:
        """Whether the next loop iteration must draw (else the window waits for events)."""
        return self.pending > 0 or self.state.held is not None or self.window_shot is not None

    def wake(self, frames: int = SETTLE_FRAMES) -> None:
        """Something happened: draw a few frames."""
        self.pending = max(self.pending, frames)

    def on_render(self, time_: float, frame_time: float) -> None:
        """Draw one frame of the whole window."""
        start = time.perf_counter()
        self.frames += 1
        self.pending = max(0, self.pending - 1)
        version = self.state.version
        self._apply_scale()
        self.input.new_frame(frame_time)
        imgui.new_frame()
        self.draw_ui()
        imgui.render()
        self.wnd.use()
        self.ctx.viewport = (0, 0, *self.wnd.buffer_size)
        self.ctx.clear(0.16, 0.16, 0.16, 1.0)
        self.gui.render(imgui.get_draw_data())
        if self.window_shot is not None:
            path, self.window_shot = self.window_shot, None
            save_png(self.read_window(), path)
            self.state.message = f"saved {path}"
            self.wake()
        if self.state.version != version:
            self.wake()  # the UI changed the scene: show the result, then settle
        self.last_frame_ms = (time.perf_counter() - start) * 1000.0

    def render_frame(self, frame_time: float = 1 / 60) -> None:
        """Draw a frame now (tests and headless screenshots)."""
        self.wnd.use()
        self.on_render(0.0, frame_time)

    def read_window(self) -> np.ndarray:
        """The window's pixels, top row first, (H, W, 4) uint8."""
        fbo = self.wnd.fbo
        w, h = fbo.size
        data = fbo.read(components=4, viewport=(0, 0, w, h))
        return np.frombuffer(data, np.uint8).reshape(h, w, 4)[::-1].copy()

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
        rects = layout(st.demo, w, h, st.ui_scale, st.show_panel)
        flags = (imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize
                 | imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_saved_settings)
        for name in ("screen", "world"):
            # The image covers the window: no background to blend under it (pixels cost).
            self._window(rects[name], LABELS[name], flags | imgui.WindowFlags_.no_scrollbar
                         | imgui.WindowFlags_.no_scroll_with_mouse
                         | imgui.WindowFlags_.no_background,
                         lambda name=name: self.draw_view(name))
        title = LABELS["commands"]
        if st.demo == "material":
            title += f" - {PAGE_TITLES[st.page]} (m / s / l)"
        self._window(rects["commands"], title + "###commands", flags, self.draw_commands)
        if "panel" in rects:
            self._window(rects["panel"], LABELS["panel"] + "###panel", flags, self.draw_panel)
        self.dialog.draw()

    @staticmethod
    def _window(rect: Rect, title: str, flags: int, body) -> None:
        imgui.set_next_window_pos(imgui.ImVec2(rect.x, rect.y))
        imgui.set_next_window_size(imgui.ImVec2(rect.w, rect.h))
        if imgui.begin(title, None, flags)[0]:
            body()
        imgui.end()

    def draw_view(self, name: str) -> None:
        """One 3D view: render it at its on-screen size if needed, show it, take the mouse."""
        st = self.state
        avail = imgui.get_content_region_avail()
        size = (max(1, int(avail.x)), max(1, int(avail.y)))
        fb = imgui.get_io().display_framebuffer_scale
        pixels = (max(1, int(size[0] * fb.x)), max(1, int(size[1] * fb.y)))
        if name == "screen":
            self.render_view(name, pixels, pixels[0] / pixels[1])
        else:
            # The frustum drawn in the world view has the screen view's shape (drawn first).
            sw, sh = self.targets["screen"].size
            self.render_view(name, pixels, sw / sh)
        pos = imgui.get_cursor_screen_pos()
        image(self.texture_ids[name], imgui.ImVec2(*size))
        self.state.rects[f"view.{name}"] = Rect(pos.x, pos.y, size[0], size[1])
        imgui.set_cursor_screen_pos(pos)
        imgui.invisible_button(f"##mouse_{name}", imgui.ImVec2(*size),
                               imgui.ButtonFlags_.mouse_button_left
                               | imgui.ButtonFlags_.mouse_button_right)
        io = imgui.get_io()
        if imgui.is_item_active() and imgui.is_mouse_dragging(0, 0.0):
            if name == "screen":
                st.rotate_model(io.mouse_delta.x, io.mouse_delta.y)
            else:
                st.orbit(io.mouse_delta.x, io.mouse_delta.y)
        if name == "world" and imgui.is_item_hovered() and io.mouse_wheel != 0.0:
            st.zoom(io.mouse_wheel)
        if imgui.is_item_hovered() and not imgui.is_item_active():
            imgui.set_tooltip("drag: rotate the model; right-click: models" if name == "screen"
                              else "drag: orbit, wheel: zoom; right-click: menu")
        if imgui.begin_popup_context_item(f"menu_{name}"):
            self.view_menu(name)
            imgui.end_popup()

    def render_view(self, name: str, pixels: tuple[int, int], screen_aspect: float) -> None:
        """Re-render a view only when the scene, its size or the frustum's shape changed."""
        target = self.targets[name]
        key = (self.state.version, pixels, round(screen_aspect, 4))
        if target.resize(pixels) or name not in self.texture_ids:
            if name in self.texture_ids:
                self.gui.remove_texture(self.texture_ids[name])
            self.texture_ids[name] = self.gui.register_texture(target.texture)
        elif self.drawn.get(name) == key:
            return
        try:
            if name == "screen":
                render_screen_view(self.renderer, self.state.scene, target)
            else:
                self.world_renderer.render(self.renderer, self.state.scene, target,
                                           screen_aspect)
        except MeshError as e:
            # A model that cannot be built (an edited file gone bad): back to the torus.
            self.state.message = str(e)
            self.state.scene.model = Model()
            self.state.changed()
        self.drawn[name] = key
        self.wnd.use()

    def view_menu(self, name: str) -> None:
        """The right-click menus of the views (the tutors': models, materials, toggle)."""
        st = self.state
        if name == "screen" or imgui.begin_menu("Models"):
            for shape in SHAPES:
                if imgui.menu_item(shape, "", st.scene.model.path is None
                                   and st.scene.model.shape == shape)[0]:
                    st.scene.model = Model(shape=shape, orientation=st.scene.model.orientation)
                    st.changed()
            if imgui.menu_item("open file...", "", False)[0]:
                self.ask_mesh()
            if name != "screen":
                imgui.end_menu()
        if name == "world":
            if imgui.begin_menu("Materials"):
                for preset_name, p in presets().items():
                    if imgui.menu_item(p.label, "", False)[0]:
                        st.scene.material = Material.from_preset(preset_name)
                        st.changed()
                imgui.end_menu()
            wv = st.scene.world_view
            if imgui.menu_item("toggle model", "", wv.show_model)[0]:
                st.scene.world_view = dataclasses.replace(wv, show_model=not wv.show_model)
                st.changed()

    def draw_commands(self) -> None:
        """The command manipulation window and its menu."""
        st = self.state
        draw_command_window(st, st.rects, self.code_font)
        if imgui.begin_popup_context_window("menu_commands"):
            if st.demo == "material":
                for page, key in (("material", "m"), ("spot", "s"), ("lmodel", "l")):
                    if imgui.menu_item(PAGE_TITLES[page], key, st.page == page)[0]:
                        st.set_page(page)
            else:
                if imgui.menu_item("swap gluLookAt / glLightfv", "s", False)[0]:
                    st.swap()
            if imgui.menu_item("copy the code", "", False)[0]:
                self.copy_code()
            if imgui.menu_item("reset", "r", False)[0]:
                st.reset()
            if imgui.menu_item("quit", "Esc", False)[0]:
                self.wnd.close()
            imgui.end_popup()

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
        key = self.renderer.key_for(self.state.scene)
        return (f"program: {key.describe()}\n{self.renderer.programs.compiles} programs compiled"
                f" so far; last frame {self.last_frame_ms:.1f} ms on "
                f"{self.ctx.info['GL_RENDERER']}")

    def draw_panel(self) -> None:
        """The panel and the status line."""
        st = self.state
        if st.message:
            imgui.text_wrapped(st.message)
            imgui.separator()
        draw_panel(st, self.ask_mesh, self.file_buttons, self.info())

    # -- files ----------------------------------------------------------------------------------

    def ask_mesh(self) -> None:
        """The "open file..." dialog for a mesh."""
        start = Path.cwd() / "assets" / "models"
        self.dialog.ask("Open a mesh file", start if start.is_dir() else Path.cwd(),
                        SUPPORTED_SUFFIXES, self.open_mesh)

    def open_mesh(self, path: Path) -> str | None:
        """Use a mesh file as the model; returns an error message or None."""
        model = Model(path=str(path.resolve()), normals="auto")
        try:
            mesh_for_model(model)
        except MeshError as e:
            return str(e)
        self.state.scene.model = model
        self.state.changed()
        self.state.message = f"model: {path}"
        return None

    def file_buttons(self) -> None:
        """Save / load a scene, screenshots, the UI scale, help."""
        st = self.state
        folder = st.scene_path.parent if st.scene_path else Path.cwd()
        if imgui.button("Save scene..."):
            default = st.scene_path or _next_free(Path.cwd(), "scene", ".toml")
            self.dialog.ask("Save the scene", default, (".toml",), self.save, saving=True)
        imgui.same_line()
        if imgui.button("Load scene..."):
            self.dialog.ask("Load a scene", folder, (".toml",), self.load)
        imgui.separator_text("screenshot (PNG)")
        for label, what in (("screen view", "screen"), ("world view", "world"),
                            ("whole window", "window")):
            if imgui.button(label):
                self.dialog.ask(f"Save a screenshot of the {label}",
                                _next_free(Path.cwd(), f"pv112demo-{what}", ".png"), (".png",),
                                lambda p, what=what: self.screenshot(what, p), saving=True)
            imgui.same_line()
        imgui.new_line()
        imgui.separator_text("interface")
        changed, scale = imgui.slider_float("UI scale", st.ui_scale, 0.5, 4.0, "%.2f")
        imgui.set_item_tooltip("Make everything bigger for a projector")
        if changed:
            st.ui_scale = round(float(scale), 2)
        if imgui.button("Copy the command window's code"):
            self.copy_code()
        if imgui.button("Reset (r)"):
            st.reset()
        imgui.text_wrapped("Keys: r reset, s swap (Light Positioning) or spotlight page, "
                           "m material page, l light model page, p hide this panel, Esc quit. "
                           "Drag the green numbers up and down; double-click one to type it.")

    def save(self, path: Path) -> str | None:
        """Save the scene (the dialog has already asked before replacing a file)."""
        if path.suffix.lower() != ".toml":
            return "the file name must end in .toml"
        try:
            save_scene(self.state.scene, path, overwrite=True)
        except SceneError as e:
            return str(e)
        self.state.scene_path = path
        self.state.message = f"saved {path}"
        return None

    def load(self, path: Path) -> str | None:
        """Load a scene file (its errors are shown, nothing changes)."""
        try:
            scene = load_scene(path)
            mesh_for_model(scene.model)
        except (SceneError, MeshError) as e:
            return str(e)
        st = self.state
        st.scene, st.initial, st.scene_path = scene.copy(), scene.copy(), path
        st.light_index = 0
        st.message = f"loaded {path}"
        st.changed()
        return None

    def screenshot(self, what: str, path: Path) -> str | None:
        """Save a view (as rendered) or the whole window (after the next frame) as PNG."""
        if path.suffix.lower() != ".png":
            return "the file name must end in .png"
        if not path.parent.is_dir():
            return f"no such folder: {path.parent}"
        if what == "window":
            self.window_shot = path
            return None
        save_png(self.targets[what].read(), path)
        self.state.message = f"saved {path}"
        return None

    # -- events ---------------------------------------------------------------------------------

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
        if wanted or self.dialog.is_open or action != self.keys.ACTION_PRESS:
            return
        self.shortcut(key)

    def shortcut(self, key) -> None:
        """The tutors' keys (and p for the panel)."""
        keys = self.keys
        st = self.state
        if key == keys.ESCAPE:
            self.wnd.close()
        elif key == keys.R:
            st.reset()
        elif key == keys.S:
            if st.demo == "position":
                st.swap()
            else:
                st.set_page("spot")
        elif key == keys.M and st.demo == "material":
            st.set_page("material")
        elif key == keys.L and st.demo == "material":
            st.set_page("lmodel")
        elif key == keys.P:
            st.show_panel = not st.show_panel

    def close(self) -> None:
        """Free GL objects and the ImGui context."""
        if self.closed:
            return
        self.closed = True
        for t in self.targets.values():
            t.release()
        self.world_renderer.release()
        self.renderer.release()
        self.gui.release()
        imgui.destroy_context(self.imgui_context)


# --- running ------------------------------------------------------------------------------------


def _argv_for(args: argparse.Namespace, extra: list[str]) -> list[str]:
    argv = ["--demo", args.demo]
    if args.scene is not None:
        argv += ["--scene", str(args.scene)]
    if args.ui_scale is not None:
        argv += ["--ui-scale", str(args.ui_scale)]
    return argv + extra


def create_headless(argv: list[str], size: tuple[int, int] = (1280, 720)) -> TutorApp:
    """The app in an offscreen (EGL) window, for tests and ``--view window`` screenshots."""
    full = [*argv, "--window", "headless", "--backend", "egl", "--size", f"{size[0]}x{size[1]}"]
    return mglw.create_window_config_instance(TutorApp, args=full)


def screenshot_window(args: argparse.Namespace,
                      size: tuple[int, int] = (1280, 720)) -> np.ndarray:
    """The whole window rendered offscreen from the same flags, (H, W, 4) uint8."""
    app = create_headless(_argv_for(args, []), size)
    try:
        for _ in range(SETTLE_FRAMES):
            app.render_frame()
        return app.read_window()
    finally:
        app.close()
        app.wnd.destroy()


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
    log = os.environ.get("PV112DEMO_FRAME_LOG")
    while not wnd.is_closing:
        if app.wants_frame() or wait is None:
            t, dt = timer.next_frame()
            wnd.use()
            wnd.render(t, dt)
            if not wnd.is_closing:
                wnd.swap_buffers()  # also polls events
        else:
            wait(0.5)
    if log:  # for the real-window test: how many frames were drawn in all
        Path(log).write_text(f"{app.frames}\n")
    app.close()
    wnd.destroy()


def run_window(args: argparse.Namespace, argv: list[str]) -> int:
    """Open the window (glfw unless --window says otherwise) and run until it closes."""
    if args.window is None:
        argv = [*argv, "--window", "glfw"]
    app = mglw.create_window_config_instance(TutorApp, args=argv)
    run_loop(app)
    return 0


__all__ = ["TutorApp", "create_headless", "run_loop", "run_window", "screenshot_window"]
