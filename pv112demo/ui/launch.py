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
from pv112demo.ui import window_spec as spec
from pv112demo.ui.app import SETTLE_FRAMES, TutorApp
from pv112demo.ui.state import AppState
from pv112demo.ui.window_spec import WINDOW_SIZE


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
    mglw.setup_basic_logging(spec.LOG_LEVEL)
    window_cls = (_headless_window_cls() if window == "headless"
                  else mglw.get_local_window_cls(window))
    wnd = _open_window(window, window_cls, size, fullscreen)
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


def _open_window(window: str, window_cls: type, size: tuple[int, int],
                 fullscreen: bool) -> mglw.BaseWindow:
    """The window and its context (:func:`create_app`'s first half), or one line why not."""
    # glfw says why it failed in warnings (lines of their own on stderr): kept until it is
    # known whether the window opened, then put into the one line or passed on.
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        try:
            wnd = window_cls(
                title=spec.TITLE, size=size, fullscreen=fullscreen,
                resizable=spec.RESIZABLE, visible=True, gl_version=spec.GL_VERSION,
                aspect_ratio=spec.ASPECT_RATIO, vsync=spec.VSYNC, samples=spec.SAMPLES,
                cursor=True, context_creation_func=_glfw_context if window == "glfw" else None,
            )
        except ContextError:  # the headless context's own line, with the remedy
            raise
        except Exception as e:  # glfw, EGL and glcontext raise whatever they raise
            reasons = [str(w.message) for w in said] + [str(e) or type(e).__name__]
            reason = " ".join(" ".join(reasons).split())
            hint = f" {remedy()}" if window == "headless" else ""
            raise ContextError(f"cannot open a {window} window with OpenGL "
                               f"{'.'.join(map(str, spec.GL_VERSION))}: {reason}{hint}"
                               ) from None
    for w in said:  # the window opened: its warnings are not ours to swallow
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return wnd


class _GlfwLoader:
    """moderngl's GL function loader through ``glfwGetProcAddress``, for a glfw window.

    moderngl's own looks for libEGL, then libGL, with ``ctypes.util.find_library`` (two
    ``ldconfig -p`` subprocesses, and libEGL loaded, at every start); glfw knows the context
    it made and finds its functions on every platform (GLX, EGL, WGL, CGL).
    """

    def load_opengl_function(self, name: str) -> int:
        """The address of the GL function ``name`` in the current context (0: none)."""
        import glfw

        return glfw.get_proc_address(name) or 0

    # As moderngl's own loader: glfw makes the window's context current (``wnd.use()``).
    def __enter__(self) -> None:
        pass

    def __exit__(self, *args: object) -> None:
        pass

    def release(self) -> None:
        """Nothing to release: glfw owns the context."""


def _glfw_context():
    """The glfw window's moderngl context (its context current), at least :data:`GL_VERSION`."""
    import moderngl

    major, minor = spec.GL_VERSION
    if not hasattr(moderngl, "init_context"):  # an older moderngl: its own loader
        return moderngl.create_context(require=major * 100 + minor * 10)
    moderngl.init_context(_GlfwLoader())
    ctx = moderngl.get_context()
    if ctx.version_code < major * 100 + minor * 10:  # as moderngl.create_context(require=)
        raise ValueError(f"Requested OpenGL version {major * 100 + minor * 10}, got version "
                         f"{ctx.version_code}")
    return ctx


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
