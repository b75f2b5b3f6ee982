"""Presentation mode: the window in front of a class (pure: no ImGui, tested without a window).

On in a lesson (``--lesson``), by F5 elsewhere. What changes:

- Text for the back of a hall. The sizes follow the window's height, not the UI scale alone:
  a projector shows 720 or 1080 rows at the same size on the wall, so a caption that is
  readable from the last row at 1080 rows is as tall a share of 720. At :data:`HALL_ROWS`
  rows the caption's capitals are :data:`CAPTION_CAP` pixels tall, the command window's text
  is :data:`CODE_HALL` pixels (its font's size: 21 px of em) and the Explain
  window's :data:`PANEL_HALL` (18 px of em and more); a larger UI scale never makes any of
  them smaller. Each has its own scale (:class:`Presentation`), so a lecturer enlarges the
  caption without taking room from the code or the views. (The code's digits 20 px tall
  would need 1976 px across for Light & Material's two columns, more than the screen.)
- The keys a clicker sends (:mod:`pv112demo.ui.keys`): arrows and Page keys step, B and "."
  black the screen, F5 and Shift F5 start, digits then Enter jump to a step; Esc never
  quits (a clicker's start/stop button sends it), Ctrl Q does.
- The step's presenter notes on a key and a small clock of the time since the start.

The ratios below are the fonts' own (DroidSans for the interface, Inconsolata for the code):
a capital's height and a digit's height against ImGui's font size, which is a line's height
(ascender to descender), read from the font files' metrics.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

#: The rows of the hall's reference screen (a 1080p projector).
HALL_ROWS = 1080.0
#: At HALL_ROWS rows: the caption's and the step line's cap height (pixels).
CAPTION_CAP = 36.0
STEP_CAP = 20.0
#: At HALL_ROWS rows: the command window's and the Explain window's font size (ImGui's, a
#: line from ascender to descender: the em is 1/1.049 of it in Inconsolata, 1/1.165 in
#: DroidSans, so 21 and 18.9 px of em).
CODE_HALL = 22.0
PANEL_HALL = 22.0
#: DroidSans: a capital's height (H) and a digit's (0) per pixel of ImGui's font size.
UI_CAP_RATIO = 714.0 / 1165.0
UI_DIGIT_RATIO = 735.0 / 1165.0
#: Inconsolata: a digit's height per pixel of ImGui's font size.
CODE_DIGIT_RATIO = 638.0 / 1049.0
#: The fonts' em per pixel of ImGui's font size.
UI_EM_RATIO = 1000.0 / 1165.0
CODE_EM_RATIO = 1000.0 / 1049.0
#: The interface's font size at UI scale 1 (the panel's, the step line's) and the caption's.
UI_SIZE = 16.0
CAPTION_SIZE = 24.0
#: The smallest the code's declaration lines are drawn at UI scale 1 (the command window's
#: text fills its room and grows with it; it never shrinks below this times the UI scale).
CODE_SIZE = 13.0
#: Each size's own scale: the most and least a lecturer may set.
SCALE_RANGE = (0.5, 2.5)
#: The digits a typed step number may have (a lesson has at most 200 steps).
JUMP_DIGITS = 3


@dataclass(frozen=True)
class Sizes:
    """The font sizes (ImGui's: pixels from ascender to descender) of the window's text.

    Attributes:
        caption: The lesson bar's caption.
        step: The lesson bar's step line.
        code: The least size of the command window's declaration lines.
        panel: The Explain window's text.
        controls: The panel of sliders' text (the lecturer's: the interface's size, times
            the panel's scale).
    """

    caption: float
    step: float
    code: float
    panel: float
    controls: float


def _hall(size: float, rows: float) -> float:
    """A font size for HALL_ROWS rows, for a window ``rows`` tall.

    In whole pixels, rounded up: the rasterizer rounds ink to whole pixels.
    """
    return float(math.ceil(size * rows / HALL_ROWS))


def caption_size(cap: float) -> float:
    """The interface font's size whose capitals are ``cap`` pixels tall (a pixel spare)."""
    return (cap + 0.5) / UI_CAP_RATIO


@dataclass
class Presentation:
    """Whether the window presents, and how.

    Attributes:
        on: Presentation mode (on in a lesson; F5 elsewhere).
        caption_scale: The caption's (and the step line's) own scale.
        code_scale: The command window's own scale (its least size).
        panel_scale: The Explain window's and the panel's own scale.
        black: Whether the screen is blacked out (B or "."; again to come back).
        jump: The digits of a step number typed so far (Enter goes there).
        notes: Whether the step's presenter notes are shown (Ctrl N).
        confirm_quit: Whether the window asks to quit (Esc outside a lesson; Esc or Enter
            again quits).
        started: When the presentation started (``clock()``'s seconds), or None.
        fullscreen_by_us: Whether F5 made the window fullscreen (leaving ends it too).
        clock: The clock the elapsed time is read from (tests give their own).
    """

    on: bool = False
    caption_scale: float = 1.0
    code_scale: float = 1.0
    panel_scale: float = 1.0
    black: bool = False
    jump: str = ""
    notes: bool = False
    confirm_quit: bool = False
    started: float | None = None
    fullscreen_by_us: bool = False
    clock: Callable[[], float] = field(default=time.monotonic, repr=False, compare=False)

    def start(self) -> None:
        """Presentation mode on, the clock from zero."""
        self.on = True
        self.black = False
        self.jump = ""
        self.started = self.clock()

    def stop(self) -> None:
        """Presentation mode off (the sizes go back to the interface's)."""
        self.on = False
        self.black = False
        self.jump = ""
        self.notes = False
        self.started = None

    def elapsed(self) -> float:
        """Seconds since the start (0 when not presenting)."""
        return 0.0 if self.started is None else max(0.0, self.clock() - self.started)

    def clock_text(self) -> str:
        """The elapsed time as hours and minutes, "0:07" (it changes once a minute)."""
        minutes = int(self.elapsed() // 60)
        return f"{minutes // 60}:{minutes % 60:02d}"

    def type_digit(self, digit: str) -> None:
        """A digit of a step number (more than JUMP_DIGITS: the oldest goes)."""
        if digit.isdigit() and len(digit) == 1:
            self.jump = (self.jump + digit)[-JUMP_DIGITS:]

    def take_jump(self) -> int | None:
        """Enter: the step number typed (1 is the first), or None; the digits are cleared."""
        text, self.jump = self.jump, ""
        return int(text) if text else None

    def set_scale(self, which: str, value: float) -> None:
        """Set ``caption_scale``, ``code_scale`` or ``panel_scale`` (clamped to SCALE_RANGE)."""
        if which not in ("caption", "code", "panel"):
            raise ValueError(f"no {which} scale")
        if not math.isfinite(value):
            return
        low, high = SCALE_RANGE
        setattr(self, f"{which}_scale", round(min(max(float(value), low), high), 2))

    def sizes(self, ui_scale: float, rows: float) -> Sizes:
        """The text's sizes in a window ``rows`` tall at ``ui_scale``.

        Not presenting: the interface's (its sizes times the UI scale). Presenting: the
        larger of those and the hall's for this window's height, each times its own scale.
        """
        s = ui_scale
        caption, step, code = CAPTION_SIZE * s, UI_SIZE * s, CODE_SIZE * s
        panel = controls = UI_SIZE * s
        if not self.on:
            return Sizes(caption, step, code, panel, controls)
        return Sizes(
            caption=max(caption, _hall(caption_size(CAPTION_CAP), rows)) * self.caption_scale,
            step=max(step, _hall(caption_size(STEP_CAP), rows)) * self.caption_scale,
            code=max(code, _hall(CODE_HALL, rows)) * self.code_scale,
            panel=max(panel, _hall(PANEL_HALL, rows)) * self.panel_scale,
            controls=controls * self.panel_scale)
