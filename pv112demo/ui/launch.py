"""Opening the window and running it: the real glfw window, the offscreen one, the main loop.

:func:`create_app` is moderngl-window's ``create_window_config_instance`` without its command
line (our flags are parsed once, by :mod:`pv112demo.cli`); :func:`run_loop` draws only when
something changed; :func:`window_shots` renders the whole window offscreen (screenshots, a
lesson's export). The window class itself is :class:`pv112demo.ui.app.TutorApp`.
"""

from __future__ import annotations

import os
import time
import warnings
import weakref
from collections.abc import Iterator, Sequence
from pathlib import Path

import moderngl_window as mglw
import numpy as np

from pv112demo.gpu.headless import ContextError, create_context, remedy
from pv112demo.ui import lecture
from pv112demo.ui.app import SETTLE_FRAMES, WINDOW_SIZE, TutorApp
from pv112demo.ui.state import AppState


def _headless_window_cls() -> type:
    from moderngl_window.context.headless import Window

    class HeadlessWindow(Window):
        """moderngl-window's offscreen window on :func:`create_context`'s context.

        Its own would ask glcontext for a named backend ("egl" exists only in glcontext's
        Linux wheels); ours is EGL, forward-compatible, on Linux and WGL / CGL elsewhere.
        """

        def init_mgl_context(self) -> None:
            self._ctx = create_context(self.gl_version_code)
            self._create_fbo()
            self.use()

    return HeadlessWindow


def create_app(state: AppState, window: str = "glfw", size: tuple[int, int] = WINDOW_SIZE,
               fullscreen: bool = False, system_scale: bool = False) -> TutorApp:
    """Open a window ("glfw", or "headless": offscreen) showing ``state``.

    This is moderngl-window's ``create_window_config_instance`` without its command line:
    our own flags are parsed once, by :mod:`pv112demo.cli`.

    Raises:
        ContextError: the window or its OpenGL context cannot be made, in one line.
    """
    mglw.setup_basic_logging(TutorApp.log_level)
    window_cls = (_headless_window_cls() if window == "headless"
                  else mglw.get_local_window_cls(window))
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
                context_creation_func=TutorApp.init_mgl_context,
            )
        except ContextError:  # the headless context's own line, with the remedy
            raise
        except Exception as e:  # glfw, EGL and glcontext raise whatever they raise
            reasons = [str(w.message) for w in said] + [str(e) or type(e).__name__]
            reason = " ".join(" ".join(reasons).split())
            hint = f" {remedy()}" if window == "headless" else ""
            raise ContextError(f"cannot open a {window} window with OpenGL "
                               f"{'.'.join(map(str, TutorApp.gl_version))}: {reason}{hint}"
                               ) from None
    for w in said:  # the window opened: its warnings are not ours to swallow
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    monitor = None
    if window == "glfw":
        from pv112demo.ui import hidpi

        hidpi.sync_sizes(wnd)
        monitor = hidpi.primary_monitor()
        if monitor is not None and not fullscreen:
            hidpi.fit_window(wnd, monitor)  # 1280x720 at 150 % is taller than a 1080p screen
    mglw.activate_context(window=wnd)
    app = TutorApp(state, ctx=wnd.ctx, wnd=wnd, timer=mglw.timers.clock.Timer())
    wnd._config = weakref.ref(app)  # noqa: SLF001 - as moderngl-window does
    if window == "glfw":
        hidpi.install(wnd, app.on_framebuffer_size, app.on_content_scale)
        app.system_scale = system_scale
        if system_scale and monitor is not None:
            scale = hidpi.system_ui_scale(monitor.content_scale, wnd.size, wnd.buffer_size)
            if scale != state.ui_scale:
                state.set_ui_scale(scale)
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
                lecture.show_step(app.state, k)
            for _frame in range(SETTLE_FRAMES):
                app.idle()  # what waits between frames (the lab's battery) is in the picture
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
        glfw.set_window_refresh_callback(wnd._window, lambda _w: app.on_refresh())  # noqa: SLF001
    timer = mglw.timers.clock.Timer()
    timer.start()
    # For the real-window test: how many frames have been drawn so far, rewritten after each
    # one, so that it can tell that an idle window draws none.
    log = os.environ.get("PV112DEMO_FRAME_LOG")
    # For the benchmark's start-up time: when the first frame was on screen, then quit.
    first = os.environ.get("PV112DEMO_FIRST_FRAME")
    while not wnd.is_closing:
        if not app.wants_frame():
            app.idle()
        if app.wants_frame() or wait is None:
            t, dt = timer.next_frame()
            wnd.use()
            wnd.render(t, dt)
            if not wnd.is_closing:
                app.swap()  # also polls events
            if log:
                Path(log).write_text(f"{app.frames}\n")
            if first:
                Path(first).write_text(f"{time.time():.6f} {time.process_time():.6f}\n")
                wnd.close()
        else:
            wait(app.wait_seconds())
    if log:
        Path(log).write_text(f"{app.frames}\n")
    scene_log = os.environ.get("PV112DEMO_SCENE_LOG")
    if scene_log:  # for the real-window tests: the scene as the session left it
        from pv112demo.scene import save_scene

        save_scene(app.state.scene, scene_log, overwrite=True)
    app.close()
    wnd.destroy()




__all__ = ["create_app", "run_loop", "screenshot_window", "window_shots"]
