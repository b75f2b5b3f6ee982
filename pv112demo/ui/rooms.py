"""The window's rooms that are made only when first shown: the shader lab, the modern code.

The window (:class:`pv112demo.ui.app.TutorApp`) holds one :class:`Rooms`; its windows reach
them as ``host.rooms.lab`` (:class:`pv112demo.ui.lab_panel.LabSession`: the student's program,
its pictures, the battery) and ``host.rooms.modern``
(:class:`pv112demo.ui.modern_window.ModernView`: the shader beside the modern calls). Neither
module, nor the grader's, is imported before it is first needed, so the window starts as fast
without them; the window's frame asks the rooms what they need between frames (a watched
file's poll, the battery's grading) and when their pictures changed.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING

import moderngl

from pv112demo.i18n import _
from pv112demo.ui.backend.imgui_renderer import ImguiRenderer
from pv112demo.ui.state import AppState

if TYPE_CHECKING:
    from pv112demo.ui.lab_panel import LabSession
    from pv112demo.ui.modern_window import ModernView


class Rooms:
    """The lab and the modern view, each made on first use.

    Args:
        ctx: The window's GL context.
        gui: The ImGui renderer (the lab's pictures are its textures).
        clock: The clock the lab's file watcher and its battery's delay read.
    """

    def __init__(self, ctx: moderngl.Context, gui: ImguiRenderer,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.ctx = ctx
        self.gui = gui
        self.clock = clock
        self._lab: LabSession | None = None
        self._modern: ModernView | None = None

    @property
    def lab(self) -> LabSession:
        """The shader lab's session (made, and the lab's modules loaded, on first use)."""
        if self._lab is None:
            from pv112demo.ui.lab_panel import LabSession

            self._lab = LabSession(self.ctx, self.gui, self.clock)
        return self._lab

    @property
    def modern(self) -> ModernView:
        """The modern command window's shader view (made on first use)."""
        if self._modern is None:
            from pv112demo.ui.modern_window import ModernView

            self._modern = ModernView()
        return self._modern

    def toggle_lab(self, state: AppState) -> None:
        """Ctrl L: the shader lab on its last exercise (the first at first), or back."""
        if state.lab.is_open:
            state.lab.close(state)
            state.message = _("back to the tutor (Ctrl L: the shader lab again)")
        else:
            last = next(reversed(state.lab.documents), "01-difuzni")
            state.lab.open_named(state, last)

    def save(self, host) -> None:
        """Ctrl S: the lab's shader, to its file (outside the lab it says where saving is).

        Args:
            host: The window (its state, its file dialog).
        """
        if host.state.lab.is_open:
            self.lab.save(host)
        else:
            host.state.message = _("Ctrl S saves the shader lab's shader; a scene is saved on "
                                   "the File & interface page")

    def due_in(self, state: AppState) -> float | None:
        """Seconds until a room has something to do between frames (None: nothing)."""
        if self._lab is None or not state.lab.is_open:
            return None
        return self._lab.due_in(state, self.clock())

    def idle(self, state: AppState) -> bool:
        """Between frames: what is due (a watched file, the battery); whether to redraw."""
        if self._lab is None or not state.lab.is_open:
            return False
        return self._lab.idle(state, self.clock())

    def render_requested(self, state: AppState) -> None:
        """After the frame's UI is built: the lab's views, if what they show changed."""
        if self._lab is not None and state.lab.is_open:
            self._lab.render_requested(state)

    def take_changed(self) -> frozenset[int]:
        """The rooms' textures redrawn since the last call."""
        return frozenset() if self._lab is None else self._lab.take_changed()

    def release(self) -> None:
        """Free what was made (an unsaved shader is kept: see :meth:`unsaved`)."""
        if self._lab is not None:
            self._lab.release()
            self._lab = None

    def unsaved(self):
        """A copy of the lab's unsaved edits written beside the file (its path), or None."""
        return None if self._lab is None else self._lab.unsaved_copy()
