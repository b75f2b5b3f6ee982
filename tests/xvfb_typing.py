"""Run inside ``xvfb-run``: type into the real window's save dialog, the mouse never moving.

Issue 24, item 4: typed characters (``xdotool type --delay 20``) and the Enter after them
used to wait for the next mouse move. The window is driven as a user does: a click on the
"File & interface" page, one on "Save scene...", the mouse moved onto OK, Ctrl A, the file's
name typed, a click on OK (a press and a release, no motion); then the mouse stays still and
the scene file must appear (ImGui takes one press or release a frame: the release that makes
the click waited in its queue for another event). Where the buttons are is read from the
same window drawn headless at the same size and UI scale.

Prints one JSON line: whether the window appeared, the file written (or not) and the
seconds it took to appear after Enter (reported, not asserted: a hang guard waits 30 s).
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from xvfb_smoke import finish, open_window, xdotool  # noqa: E402

SIZE = (1280, 720)
FLAGS = ["--demo", "material", "--size", f"{SIZE[0]}x{SIZE[1]}", "--ui-scale", "1",
         "--lang", "en"]


def _centre(rect) -> tuple[int, int]:
    x, y, w, h = rect
    return round(x + w / 2), round(y + h / 2)


def button_centres() -> tuple[tuple[int, int], tuple[int, int], tuple[int, int]]:
    """The page button's, the save button's and the dialog's OK's centres (drawn headless)."""
    from pv112demo.cli import headless_app
    from pv112demo.ui.app import SETTLE_FRAMES

    app = headless_app(FLAGS, SIZE)
    for _ in range(SETTLE_FRAMES):
        app.render_frame()
    rects = app.state.frame.rects
    page = rects["tab.interface"]
    app.state.panel_page = "interface"
    for _ in range(3):
        app.render_frame()
    save = app.state.frame.rects["button.save"]
    app.files.ask_save()
    for _ in range(3):
        app.render_frame()
    ok = app.files.dialog.ok_button
    return (_centre((page.x, page.y, page.w, page.h)), _centre((save.x, save.y, save.w, save.h)),
            _centre(ok))


def main(out_dir: str) -> None:
    out = Path(out_dir)
    page, save, ok = button_centres()
    proc, window = open_window(FLAGS, {**os.environ})
    result: dict = {"window": bool(window)}
    target = out / "typed.toml"
    if window:
        time.sleep(3.0)  # its first frames; then idle
        xdotool("windowactivate", "--sync", window)
        # The window sits at the screen's top left under Xvfb without a window manager.
        for x, y in (page, save):
            xdotool("mousemove", "--sync", str(x), str(y))
            time.sleep(0.5)
            xdotool("click", "1")
            time.sleep(1.0)
        xdotool("mousemove", "--sync", str(ok[0]), str(ok[1]))  # onto OK, then still
        time.sleep(0.5)
        xdotool("key", "ctrl+a")
        xdotool("type", "--delay", "20", str(target))
        xdotool("click", "1")
        sent = time.monotonic()
        while time.monotonic() - sent < 30 and not target.exists():  # a hang guard
            time.sleep(0.1)
        result["written"] = target.exists()
        result["seconds"] = round(time.monotonic() - sent, 2)
        result["text"] = target.read_text()[:200] if target.exists() else ""
        xdotool("mousemove", "600", "400")  # only now does the mouse move
        time.sleep(0.5)
        result["written_after_a_move"] = target.exists()
        xdotool("key", "ctrl+q")
    finish(proc, result)
    print(json.dumps(result))


if __name__ == "__main__":
    main(sys.argv[1])
