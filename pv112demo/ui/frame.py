"""What the window's frames find out while they draw: where things are, what the mouse is on.

One field of the state (:attr:`AppState.frame`), written while a frame is built and read by
the window after it (the cursor), by the next frame (the description line, the views' shapes)
and by tests (where to click). Pure, no ImGui.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pv112demo.commands import DEFAULT_DESCRIPTION
from pv112demo.i18n import _
from pv112demo.ui.layout import Rect
from pv112demo.ui.presentation import Presentation, Sizes


@dataclass
class Frame:
    """The drawn window's facts.

    Attributes:
        rects: Where each cell, view and named widget was drawn (window coordinates), as of
            the last frame that drew it: what a mouse must hit, for tests and for the
            world-view overlay.
        hint: What the view or bar under the mouse does, this frame (the description line).
        relative_drag: Whether a drag that needs unlimited mouse motion is going on this
            frame (a command-window number, a panel drag, a view): the window hides the
            cursor and reports relative motion while it is.
        sizes: The text's sizes this frame (:meth:`Presentation.sizes`: the caption's, the
            code's, the panels'), set before anything is drawn.
        texts: What a named overlay said, as of the last frame that drew it (tests read the
            numbers drawn: the normal matrix's tangent argument, "tangent.view0").
    """

    rects: dict[str, Rect] = field(default_factory=dict)
    hint: str = ""
    relative_drag: bool = False
    sizes: Sizes = field(default_factory=lambda: Presentation().sizes(1.0, 720.0))
    texts: dict[str, list[str]] = field(default_factory=dict)

    def start(self) -> None:
        """A new frame: no hint, no relative drag yet (the rects stay until redrawn)."""
        self.relative_drag, self.hint = False, ""

    def describe(self, text: str | None) -> str:
        """The description line: the held cell's meaning, the hovered view's, or the hint."""
        return text or self.hint or _(DEFAULT_DESCRIPTION)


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
