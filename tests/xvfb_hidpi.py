"""Run inside ``xvfb-run -s "-screen 0 WxHx24 -dpi 144 -noreset"``: the window at a HiDPI setting.

``python tests/xvfb_hidpi.py XFT_DPI``: sets ``Xft.dpi`` on the root window (what GNOME and
KDE set for their scaling: glfw's X11 content scale comes from it, not from the server's
``-dpi``; "" leaves it unset), opens the app's window as ``app.py`` does (no ``--ui-scale``),
draws, then resizes it to half its framebuffer through glfw and lets the framebuffer-size
callback run. Prints one JSON line of what glfw and the app report.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import json
import sys


def set_xft_dpi(dpi: str) -> None:
    """RESOURCE_MANAGER = "Xft.dpi: DPI" on the root window (xrdb -merge, without xrdb)."""
    x = ctypes.CDLL(ctypes.util.find_library("X11"))
    x.XOpenDisplay.restype = ctypes.c_void_p
    x.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x.XDefaultRootWindow.restype = ctypes.c_ulong
    x.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
    x.XInternAtom.restype = ctypes.c_ulong
    x.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
    x.XChangeProperty.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_ulong,
                                  ctypes.c_ulong, ctypes.c_int, ctypes.c_int, ctypes.c_char_p,
                                  ctypes.c_int]
    x.XCloseDisplay.argtypes = [ctypes.c_void_p]
    display = x.XOpenDisplay(None)
    data = f"Xft.dpi:\t{dpi}\n".encode()
    x.XChangeProperty(display, x.XDefaultRootWindow(display),
                      x.XInternAtom(display, b"RESOURCE_MANAGER", 0), 31, 8, 0, data,
                      len(data))
    x.XCloseDisplay(display)


def main(dpi: str) -> None:
    if dpi:
        set_xft_dpi(dpi)
    import glfw

    from pv112demo.cli import parse, scene_from_args, state_from_args
    from pv112demo.ui.launch import create_app

    args = parse([])
    app = create_app(state_from_args(args, scene_from_args(args)), "glfw", (1280, 720),
                     system_scale=args.ui_scale is None)
    for _ in range(3):
        app.render_frame()
        app.wnd.swap_buffers()
    monitor = glfw.get_primary_monitor()
    result = {
        "content_scale": glfw.get_monitor_content_scale(monitor)[0],
        "work_area": list(glfw.get_monitor_workarea(monitor)),
        "window": list(app.wnd.size), "framebuffer": list(app.wnd.buffer_size),
        "glfw_window": list(glfw.get_window_size(app.wnd._window)),  # noqa: SLF001
        "ui_scale": app.state.ui_scale,
        "imgui_display": [app.imgui_display()[0], app.imgui_display()[1]],
    }
    # The framebuffer alone changes (as between a Retina and a 1x display): glfw's callback.
    app.wnd._pv112_callbacks[0](app.wnd._window, 640, 360)  # noqa: SLF001
    app.render_frame()
    result["after_framebuffer_callback"] = {
        "framebuffer": list(app.wnd.buffer_size), "viewport": list(app.ctx.viewport),
        "imgui_framebuffer_scale": app.imgui_display()[2]}
    # A real resize through glfw: its callbacks (size and framebuffer) run in poll_events.
    glfw.set_window_size(app.wnd._window, 800, 500)  # noqa: SLF001
    for _ in range(20):
        glfw.poll_events()
        if tuple(app.wnd.buffer_size) == tuple(glfw.get_framebuffer_size(app.wnd._window)):
            break
    result["after_resize"] = {"framebuffer": list(app.wnd.buffer_size),
                              "glfw_framebuffer": list(glfw.get_framebuffer_size(
                                  app.wnd._window))}  # noqa: SLF001
    app.close()
    app.wnd.destroy()
    print(json.dumps(result))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "")
