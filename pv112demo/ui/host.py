"""What the window's windows draw with: the services the window (:class:`TutorApp`) offers.

The windows' bodies (:mod:`pv112demo.ui.windows`, :mod:`pv112demo.ui.views`) are plain
functions of a :class:`Host`; :class:`pv112demo.ui.app.TutorApp` is one. A new kind of window
that needs a session of its own (like the probe's
:class:`~pv112demo.ui.explain_panel.ProbeSession`) adds it here and in the app's set-up, or,
made only when first shown, to :class:`~pv112demo.ui.rooms.Rooms` (the shader lab's).
"""

from __future__ import annotations

from typing import Any, Protocol

from imgui_bundle import imgui

from pv112demo.gouraud import GouraudCheck
from pv112demo.ui.command_window import Fit
from pv112demo.ui.explain_panel import ProbeSession
from pv112demo.ui.files import FileActions
from pv112demo.ui.rooms import Rooms
from pv112demo.ui.state import AppState
from pv112demo.ui.view_cache import ViewCache


class Host(Protocol):
    """The window, as its windows see it.

    Attributes:
        state: The one state object.
        views: The views' textures (rendered only on change).
        probe: The probe's G-buffer and explanation.
        gouraud: Whether Gouraud misses a spot or a highlight (the screen view's bar).
        files: Open, save, load, screenshots.
        wnd: The moderngl-window window (its framebuffer is used again after a view drew).
        ctx: The OpenGL context.
        code_font: The command window's monospaced font (None: ImGui's own).
        command_fit: How the command window's text was laid out last (set by it).
        last_frame_ms: The last frame's time (the Shading page says it).
        rooms: What is made only when first shown: the shader lab, the modern code's shader.
    """

    state: AppState
    views: ViewCache
    probe: ProbeSession
    gouraud: GouraudCheck
    files: FileActions
    wnd: Any
    ctx: Any
    code_font: imgui.ImFont | None
    command_fit: Fit | None
    last_frame_ms: float
    rooms: Rooms

    def run(self, action: str) -> None:
        """Run one of the window's actions by name (:mod:`pv112demo.ui.keys`)."""

    def wake(self) -> None:
        """Something happened: draw a few frames."""

    def answer_quit(self, yes: bool) -> None:
        """The quit question's answer (presentation mode's Esc)."""
