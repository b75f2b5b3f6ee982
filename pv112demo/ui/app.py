"""The window: Light & Material and Light Positioning in one moderngl-window ``WindowConfig``.

Per frame: ImGui draws the layout's windows from one table (:mod:`pv112demo.ui.windows`);
each view comes from the :class:`~pv112demo.ui.view_cache.ViewCache` (re-rendered only when
the scene or its size changed) and is shown with ``imgui.image`` (:mod:`pv112demo.ui.views`);
the command window and the panel edit ``state.scene``. Frames are drawn on demand: after
input, or while a value is held; an idle window draws nothing (a lecturer's laptop on
battery). Keys: :mod:`pv112demo.ui.keys`.

Made for a projector as much as for a laptop: F11 is fullscreen, Ctrl + / Ctrl - / Ctrl 0 scale
the whole interface, F1 or ``?`` shows every key, the views carry no tooltips (what they do is
said in the command window's description line), a dragged number or view takes relative
mouse motion (it does not stop at the screen's edge), Ctrl Z / Ctrl Shift Z undo and redo,
and every word is in the language of ``AppState.lang`` (:mod:`pv112demo.i18n`).

The command line (:mod:`pv112demo.cli`) parses the flags and loads the scene; it hands the
window an :class:`~pv112demo.ui.state.AppState` through
:func:`pv112demo.ui.launch.create_app`. The window class keeps the set-up and forwards the
events: when it draws and what a frame does is :mod:`pv112demo.ui.redraw`, what its keys and
menus do :mod:`pv112demo.ui.actions`, what it draws the modules above, its GL plumbing
:mod:`pv112demo.ui.backend`.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import moderngl_window as mglw
import numpy as np
from imgui_bundle import imgui

from pv112demo import i18n
from pv112demo.gouraud import GouraudCheck
from pv112demo.i18n import _
from pv112demo.ui import gestures, keys, redraw, tooltips, window_spec
from pv112demo.ui.actions import KEYPAD_ENTER, key_pressed, view_aspects, window_actions
from pv112demo.ui.backend.canvas import Canvas, Fill
from pv112demo.ui.backend.context import ImguiContexts
from pv112demo.ui.backend.imgui_input import ImguiInput
from pv112demo.ui.backend.imgui_renderer import ImguiRenderer
from pv112demo.ui.backend.present import find_presenter
from pv112demo.ui.explain_panel import ProbeSession
from pv112demo.ui.files import FileActions
from pv112demo.ui.frame import FramePhases
from pv112demo.ui.rooms import Rooms
from pv112demo.ui.state import AppState
from pv112demo.ui.style import StyleScale
from pv112demo.ui.view_cache import ViewCache
from pv112demo.ui.windows import draw_windows

TITLES = {"material": "Light & Material", "position": "Light Positioning"}
#: Frames drawn after an event, so ImGui's hover and active states settle before idling.
SETTLE_FRAMES = 3
FONT_SIZE = 16.0
WINDOW_SIZE = window_spec.WINDOW_SIZE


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
        relative_mouse: Whether the cursor is hidden with unlimited (relative) motion, for a
            drag in progress.
        gouraud: Whether the screen view misses a spot or highlight between vertices.
        presenter: Shows only the changed rectangles of the window's back buffer (GLX with
            ``GLX_MESA_copy_sub_buffer`` on a software rasterizer), or None: the window swaps.
        exposed: Whether the window system lost the window's pixels since the last frame
            shown (the presenter then copies all of it).
        presented_size: The back buffer's size as the window system last saw it (a swap).
        draw_direct: Draw straight into the window's framebuffer, views and all, where it
            keeps its pixels (with a presenter); None: there only; True: the offscreen
            window too (tests: both ways draw the same picture); False: never (class
            attribute).
        rooms: The shader lab and the modern code's shader, made when first shown.
    """

    draw_direct: bool | None = None

    # What the window opens with (pv112demo.ui.window_spec).
    gl_version = window_spec.GL_VERSION
    title = window_spec.TITLE
    window_size = WINDOW_SIZE
    aspect_ratio = window_spec.ASPECT_RATIO
    resizable = window_spec.RESIZABLE
    vsync = window_spec.VSYNC
    samples = window_spec.SAMPLES
    log_level = window_spec.LOG_LEVEL

    def __init__(self, state: AppState, **kwargs) -> None:
        super().__init__(**kwargs)
        self.state = state
        i18n.use(state.lang)
        self.wnd.title = f"{TITLES[state.demo]} - PV112 lighting tutor"
        # The key table decides what Esc and F11 do (moderngl-window's own would close the
        # window on Esc even in probe mode or while typing).
        self.wnd.exit_key = None
        self.wnd.fullscreen_key = None
        # The command window is code: a monospaced font keeps gluLookAt's columns aligned.
        self.contexts = ImguiContexts(FONT_SIZE)
        self.code_font = self.contexts.code_font
        tooltips.configure(imgui.get_style())
        self.style_scale = StyleScale(imgui.get_style())
        self.apply_scale()
        self.gui = ImguiRenderer(self.ctx)
        # The headless window has no key codes; it borrows glfw's so tests can press keys.
        self.keys = self.wnd.keys if self.wnd.name != "headless" else _glfw_keys()
        # The character on a key, by glfw (None headless; tests put a keyboard's names here).
        self.key_name: Callable[[object], str | None] | None = None
        if self.wnd.name == "glfw":
            import glfw

            self.key_name = lambda key: glfw.get_key_name(key, 0)
        #: Whether the UI scale follows the system's (no --ui-scale given): ui/hidpi.py.
        self.system_scale = False
        self.input = ImguiInput(self.wnd, keys=self.keys)
        self.presenter = find_presenter(self.wnd, self.ctx.info["GL_RENDERER"]) \
            if self.draw_direct is not False else None
        # Offscreen the window keeps the textures: its pictures are the reference screenshots,
        # bit for bit (a view drawn elsewhere in a framebuffer rounds a few pixels otherwise).
        direct = self.presenter is not None or (self.draw_direct is True
                                                and self.wnd.name == "headless")
        self.exposed = True
        self.presented_size = tuple(self.wnd.buffer_size)
        self.views = ViewCache(self.ctx, self.gui, direct=direct)
        self.probe = ProbeSession(self.ctx)
        self.rooms = Rooms(self.ctx, self.gui)
        self.gouraud = GouraudCheck()
        self.files = FileActions(state, lambda what: self.views.targets[what].read(),
                                 self.shoot_window)
        self.files.dialog.allow_native = self.wnd.name != "headless"  # nothing to show it on
        self.actions: dict[str, Callable[..., None]] = window_actions(self)
        self.canvas = Canvas(self.ctx, self.gui, target=self.wnd.fbo if direct else None)
        self.fills: list[Fill] = []
        self.sync_phases = False
        self.last_phases = FramePhases(0.0, 0.0, 0.0, 0.0)
        self.frames = 0
        self.pending = SETTLE_FRAMES
        self.window_shot: tuple[Path, bool] | None = None
        self.last_frame_ms = 0.0
        self.closed = False
        self.relative_mouse = False
        self.command_fit = None
        self.fullscreen = bool(getattr(self.wnd, "fullscreen", False))
        #: The clock the last frame showed (the next is drawn when the minute changes).
        self.clock_shown = ""
        self._frame_at_start()

    @property
    def renderer(self):
        """The model renderer (programs, meshes) both views draw with."""
        return self.views.renderer

    def run(self, action: str, char: str | None = None) -> None:
        """Run one of the window's actions by name (keys, menus and buttons all do).

        ``char``: the character typed, for an action that takes it (a step's digit).
        """
        if char is not None:
            self.actions[action](char)
        else:
            self.actions[action]()

    def answer_quit(self, yes: bool) -> None:
        """The quit question's answer (Enter, Esc or a click: yes; any other key: no)."""
        self.state.presentation.confirm_quit = False
        if yes:
            self.wnd.close()

    def toggle_fullscreen(self) -> None:
        """F11: fullscreen on the primary monitor, or back to the window."""
        self.fullscreen = not self.fullscreen
        try:
            self.wnd.fullscreen = self.fullscreen
        except NotImplementedError:  # a backend that cannot (the headless one can: a no-op)
            self.fullscreen = not self.fullscreen
            self.state.message = _("this window cannot go fullscreen")
        self.wake()

    def _frame_at_start(self) -> None:
        """Frame a start-up world view that misses a light or the eye (``r`` keeps that)."""
        st = self.state
        if gestures.frame_world(st, *view_aspects(self), only_out=True):
            st.initial.world_view = st.scene.world_view
            st.history.restart(st.scene)

    # -- frames ---------------------------------------------------------------------------------

    def wants_frame(self) -> bool:
        """Whether the next loop iteration must draw (:func:`redraw.wants_frame`)."""
        return redraw.wants_frame(self)

    def idle(self) -> None:
        """Between frames: what is due (:func:`redraw.idle`)."""
        redraw.idle(self)

    def wait_seconds(self, longest: float = 0.5) -> float:
        """How long an idle window may wait for events (:func:`redraw.wait_seconds`)."""
        return redraw.wait_seconds(self, longest)

    def wake(self, frames: int = SETTLE_FRAMES) -> None:
        """Something happened: draw a few frames."""
        self.pending = max(self.pending, frames)

    def on_render(self, time_: float, frame_time: float) -> None:
        """moderngl-window's frame: :func:`redraw.draw_frame`."""
        redraw.draw_frame(self, frame_time)

    def swap(self) -> None:
        """Show the frame just drawn (:func:`redraw.show_frame`; it polls events too)."""
        redraw.show_frame(self)

    def on_refresh(self) -> None:
        """The window system lost the window's pixels (uncovered, restored): show them again."""
        self.exposed = True
        self.wake()

    def set_relative_mouse(self, on: bool) -> None:
        """Hide the cursor and take unlimited motion while a drag needs it.

        glfw's disabled cursor: a drag goes on past the screen's edge, as in Blender; on
        release glfw puts the cursor back where the drag began.
        """
        if on == self.relative_mouse:
            return
        self.relative_mouse = on
        if self.wnd.name == "glfw":
            self.wnd.mouse_exclusivity = on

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

    def shoot_window(self, path: Path, replace: bool = False) -> None:
        """Save the whole window to ``path`` after the next frame (``replace``: the user's)."""
        self.window_shot = (path, replace)

    # -- UI -------------------------------------------------------------------------------------

    def apply_scale(self) -> None:
        """The state's UI scale on ImGui's style (each frame: a lesson or a key may set it)."""
        self.style_scale.apply(imgui.get_style(), self.state.ui_scale)

    def draw_ui(self) -> None:
        """Lay out and draw every window of the frame (:mod:`pv112demo.ui.windows`)."""
        if self.wnd.title != (title := f"{TITLES[self.state.demo]} - PV112 lighting tutor"):
            self.wnd.title = title  # a lesson's step may show the other tutor
        self.fills = draw_windows(self, *self.wnd.size)

    # -- events ---------------------------------------------------------------------------------
    # Every event goes to ImGui and wakes the window for a few frames.

    def on_resize(self, width: int, height: int) -> None:  # noqa: D102 - moderngl-window hook
        self.input.on_resize(width, height)
        self.wake()

    def imgui_display(self) -> tuple[float, float, float]:
        """ImGui's display width and height and its framebuffer scale (x), as set last."""
        self.contexts.use()
        self.input.update_display()
        io = imgui.get_io()
        return io.display_size.x, io.display_size.y, io.display_framebuffer_scale.x

    def on_framebuffer_size(self, width: int, height: int) -> None:
        """The framebuffer-size callback: the window moved to a display of another density."""
        self.input.update_display()
        self.wake()

    def on_content_scale(self, scale: float) -> None:
        """The content-scale callback: follow the system's scale unless --ui-scale set one."""
        if self.system_scale:
            from pv112demo.ui.hidpi import system_ui_scale

            self.state.set_ui_scale(system_ui_scale(scale, self.wnd.size, self.wnd.buffer_size))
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
        wanted = self.input.on_unicode_char_entered(char)
        self.wake()
        if wanted or self.files.dialog.is_open or self.state.presentation.confirm_quit:
            return
        shortcut = keys.find_char(char, self.state.demo, self.state.lesson is not None)
        if shortcut is not None:
            self.run(shortcut.action, char if shortcut.action == "jump_digit" else None)

    def on_key_event(self, key, action, modifiers) -> None:  # noqa: D102
        # The key whose character is on it (a Czech Z is where US has Y), for ImGui too.
        key = keys.translate(key, self.keys, self.key_name)
        if key == KEYPAD_ENTER:
            key = self.keys.ENTER  # what the keypad's Enter does, its row's does
        wanted = self.input.on_key_event(key, action, modifiers)
        self.wake()
        if action != self.keys.ACTION_PRESS:
            return
        key_pressed(self, key, modifiers, wanted)

    def close(self) -> None:
        """Free GL objects and the ImGui context."""
        if self.closed:
            return
        self.closed = True
        self.ctx.__enter__()
        self.contexts.use()
        self.probe.release()
        kept = self.rooms.unsaved()
        if kept is not None:  # the lab's edits were not saved: nothing typed is lost
            print(_("your unsaved shader is in {path}").format(path=kept))
        self.rooms.release()
        self.views.release()
        self.canvas.release()
        self.gui.release()
        self.contexts.destroy()


__all__ = ["FramePhases", "TutorApp"]
