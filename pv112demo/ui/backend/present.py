"""How the window's picture reaches the screen: only the part that changed, where it can.

A swap (``glfwSwapBuffers``) shows the whole back buffer and leaves it undefined, so a window
that repaints only what changed must keep its picture elsewhere (the canvas's own texture)
and copy all of it into the back buffer every frame: on a software rasterizer that copy is a
textured draw of every pixel of the window, and the swap another copy of them.

Mesa's GLX has ``GLX_MESA_copy_sub_buffer``: it copies a rectangle of the back buffer to the
window and leaves the back buffer as it was. With it the back buffer *is* the canvas: a frame
draws what changed straight into it (the 3D views too) and shows only those rectangles; no
swap ever makes it undefined. :func:`find_presenter` returns such a presenter where the
window's context is GLX with that extension on a software rasterizer (where pixels cost; a
GPU swaps whole buffers for nothing, in step with the display), else None: the window then
keeps the canvas's texture and swaps.
"""

from __future__ import annotations

import ctypes
from collections.abc import Sequence

#: Renderers that rasterize on the CPU (``GL_RENDERER`` starts with one of them).
SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "Software Rasterizer")

PixelRect = tuple[int, int, int, int]  # x0, y0, x1, y1: pixels, top-left origin


class SubBufferPresenter:
    """Shows rectangles of the back buffer with ``glXCopySubBufferMESA``.

    Attributes:
        presented: Pixels copied to the window by the last :meth:`present` (tests).
    """

    def __init__(self, copy, display: int, drawable: int) -> None:
        self._copy = copy
        self._display = display
        self._drawable = drawable
        self.presented = 0

    def present(self, rects: Sequence[PixelRect], height: int) -> None:
        """Copy ``rects`` of the back buffer to the window (nothing else changes)."""
        self.presented = 0
        for x0, y0, x1, y1 in rects:
            if x1 > x0 and y1 > y0:
                self._copy(self._display, self._drawable, x0, height - y1, x1 - x0, y1 - y0)
                self.presented += (x1 - x0) * (y1 - y0)


def _library(soname: str, name: str):
    """A shared library by its usual soname (the window has loaded it already), else searched.

    ``ctypes.util.find_library`` runs ``ldconfig -p`` in a subprocess: some milliseconds of
    the start each time, for a library that the process holds already.
    """
    try:
        return ctypes.CDLL(soname)
    except OSError:
        pass
    from ctypes.util import find_library  # (it imports tempfile, shutil: not every start)

    found = find_library(name)
    try:
        return ctypes.CDLL(found) if found else None
    except OSError:
        return None


def _libgl():
    return _library("libGL.so.1", "GL")


def find_presenter(wnd, renderer: str) -> SubBufferPresenter | None:
    """A presenter for a glfw window whose GLX context copies sub-buffers, or None.

    Args:
        wnd: The moderngl-window window (its context current).
        renderer: ``GL_RENDERER``: only a software rasterizer gains from it.
    """
    if getattr(wnd, "name", "") != "glfw" or not renderer.startswith(SOFTWARE_RENDERERS):
        return None
    gl = _libgl()
    if gl is None or not hasattr(gl, "glXGetCurrentContext"):
        return None
    gl.glXGetCurrentContext.restype = ctypes.c_void_p
    gl.glXGetCurrentDisplay.restype = ctypes.c_void_p
    gl.glXGetCurrentDrawable.restype = ctypes.c_ulong
    if not gl.glXGetCurrentContext():  # an EGL context (Wayland, or glfw told to use EGL)
        return None
    display, drawable = gl.glXGetCurrentDisplay(), gl.glXGetCurrentDrawable()
    gl.glXQueryExtensionsString.restype = ctypes.c_char_p
    gl.glXQueryExtensionsString.argtypes = [ctypes.c_void_p, ctypes.c_int]
    screen = _default_screen(display)
    extensions = (gl.glXQueryExtensionsString(display, screen) or b"").split()
    if b"GLX_MESA_copy_sub_buffer" not in extensions:
        return None
    gl.glXGetProcAddressARB.restype = ctypes.c_void_p
    gl.glXGetProcAddressARB.argtypes = [ctypes.c_char_p]
    address = gl.glXGetProcAddressARB(b"glXCopySubBufferMESA")
    if not address or not drawable:
        return None
    prototype = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int,
                                 ctypes.c_int, ctypes.c_int, ctypes.c_int)
    return SubBufferPresenter(prototype(address), display, drawable)


def _default_screen(display: int) -> int:
    x11 = _library("libX11.so.6", "X11")
    if x11 is None:
        return 0
    x11.XDefaultScreen.argtypes = [ctypes.c_void_p]
    return int(x11.XDefaultScreen(display))
