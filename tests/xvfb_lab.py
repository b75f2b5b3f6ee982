"""Run inside ``xvfb-run``: the shader lab in a real window, driven with xdotool.

A student's file with a wrong line is opened with ``--lab``; the script clicks into the
editor's line, selects it and types the right one; saves with Ctrl S; then saves the file
from outside (as VS Code and vim do: a new file renamed over it) several times, each time
waiting for the window to show it. Prints one JSON line: what the lab reported
(PV112DEMO_LAB_LOG) at each stage, the reload latencies measured (seconds from the rename to
the lab's log saying it drew the new program: this is a tool, not a test, and may read a
clock), the frames drawn while idle, the app's exit code.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import time
from pathlib import Path

from xvfb_smoke import finish, frames_drawn, open_window, xdotool

RIGHT = "vec3 normN = normalize(N);"
WRONG = "vec3 normN = -normalize(N);"


def read_log(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return {}


def wait_for(path: Path, ok, seconds: float = 30.0) -> dict:
    """The lab's log once ``ok(log)`` holds (or the last one after ``seconds``)."""
    deadline = time.time() + seconds
    log = read_log(path)
    while time.time() < deadline and not ok(log):
        time.sleep(0.01)
        log = read_log(path)
    return log


def difference_view(window: str, log: dict, shot: Path) -> dict:
    """The difference view as the screen shows it: its pixels that are neither black (within
    the tolerance) nor the not-drawn blue-grey (below its title strip)."""
    import numpy as np
    from PIL import ImageGrab

    from pv112demo.lab.report import NOT_DRAWN

    time.sleep(0.5)  # the frame after the log's
    geometry = xdotool("getwindowgeometry", "--shell", window)
    pos = dict(line.split("=") for line in geometry.split("\n") if "=" in line)
    img = ImageGrab.grab(xdisplay=os.environ["DISPLAY"])
    img.save(shot)
    x, y, w, h = (int(round(v)) for v in log["rects"]["difference"])
    x, y = x + int(pos["X"]), y + int(pos["Y"])
    px = np.asarray(img.convert("RGB"))[y + 30:y + h, x:x + w].reshape(-1, 3).astype(int)
    black = (px <= 2).all(axis=1)
    grey = (np.abs(px - NOT_DRAWN) <= 2).all(axis=1)
    return {"pixels": int(len(px)), "black": int(black.sum()),
            "other": int((~black & ~grey).sum()), "screenshot": str(shot)}


def settled(frame_log: Path, quiet: float = 1.0, seconds: float = 30.0) -> int:
    """The frames drawn once the window has drawn none for ``quiet`` seconds."""
    deadline = time.time() + seconds
    drawn, since = frames_drawn(frame_log) or 0, time.time()
    while time.time() < deadline and time.time() - since < quiet:
        time.sleep(0.05)
        now = frames_drawn(frame_log) or 0
        if now != drawn:
            drawn, since = now, time.time()
    return drawn


def save_elsewhere(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".swp")
    tmp.write_text(text)
    os.replace(tmp, path)


def main(out_dir: str) -> None:
    out = Path(out_dir)
    from pv112demo.lab.exercises import load_exercise

    template = load_exercise("01").templates["fragment"][1]
    student = out / "student.frag"
    student.write_text(template.replace(RIGHT, WRONG))
    lab_log, frame_log = out / "lab.json", out / "frames.txt"
    env = {**os.environ, "PV112DEMO_LAB_LOG": str(lab_log),
           "PV112DEMO_FRAME_LOG": str(frame_log)}
    proc, window = open_window(["--lab", str(student), "--size", "1280x720"], env)
    result: dict = {"window": bool(window)}
    if window:
        start = wait_for(lab_log, lambda g: g.get("program", 0) >= 1 and g.get("max") is not None
                         and g.get("battery") is not None and "editor" in g.get("rects", {}))
        result["start"] = {k: start.get(k) for k in ("passed", "max", "battery", "compiled")}
        xdotool("windowactivate", "--sync", window)
        # click on the wrong line, select it, type the right one
        x, y, w, h = start["rects"]["editor"]
        line = start["text"].split("\n").index("    " + WRONG) + 1
        lh, first = start["line_height"], start["first_row"]
        xdotool("mousemove", "--window", window, str(int(x + w / 2)),
                str(int(y + (line - 1 - first) * lh + lh / 2)))
        xdotool("click", "1")
        time.sleep(0.3)
        # the line's end, then Backspace over all of it (a selection by shift+Home depends on
        # the modifier's event arriving in the same frame), then the right line
        xdotool("key", "--window", window, "--delay", "50", "End")
        xdotool("key", "--window", window, "--delay", "20", "--repeat",
                str(len("    " + WRONG)), "BackSpace")
        xdotool("type", "--window", window, "--delay", "30", RIGHT)
        typed = wait_for(lab_log, lambda g: g.get("passed") is True and g.get("battery")
                         and all(g["battery"]))
        result["typed"] = {k: typed.get(k) for k in ("passed", "max", "battery", "dirty")}
        result["typed_line"] = typed.get("text", "").split("\n")[line - 1]
        result["difference_view"] = difference_view(window, typed, out / "typed.png")
        xdotool("key", "--window", window, "ctrl+s")
        saved = wait_for(lab_log, lambda g: g.get("dirty") is False)
        result["saved"] = {"dirty": saved.get("dirty"),
                           "file_has_right_line": RIGHT in student.read_text()}
        # idle: nothing drawn while the file is only watched
        time.sleep(1.0)
        idle_start = frames_drawn(frame_log)
        time.sleep(2.0)
        result["idle_frames"] = (frames_drawn(frame_log) or 0) - (idle_start or 0)
        # saved from another editor: shown, and how soon
        latencies = []
        for k in range(6):
            before = read_log(lab_log)
            factor = "0.5" if k % 2 == 0 else "0.75"
            text = student.read_text().split("\n")
            body = "\n".join(text).replace("max(dot(normN, L), 0.0)",
                                           f"max(dot(normN, L), 0.0) * {factor}", 1) \
                if "* 0." not in "\n".join(text) else \
                "\n".join(text).replace("* 0.5", "* 0.75").replace("* 0.75", f"* {factor}")
            t0 = time.time()
            save_elsewhere(student, body)
            shown = wait_for(lab_log, lambda g, b=before: g.get("reloads", 0) > b.get("reloads", 0)
                             and g.get("renders", 0) > b.get("renders", 0), seconds=30)
            latencies.append(time.time() - t0)
            result.setdefault("reloaded", []).append(
                {k: shown.get(k) for k in ("reloads", "passed", "max")})
            time.sleep(0.3)
        result["latency_s"] = latencies
        result["latency_median_s"] = statistics.median(latencies)
        # back to the tutor (in the lab the editor has Esc); Esc only once the window drew the
        # tutor: on a loaded machine an Esc sent sooner reaches the editor, and nothing quits
        drawn = settled(frame_log)  # the last reload's battery drawn too
        xdotool("key", "--window", window, "ctrl+l")
        deadline = time.time() + 30
        while time.time() < deadline and (frames_drawn(frame_log) or 0) <= drawn:
            time.sleep(0.05)
        time.sleep(0.5)
        xdotool("key", "--window", window, "Escape")  # asks: quit? (outside a lesson)
        time.sleep(0.5)
        xdotool("key", "--window", window, "Escape")  # yes
    finish(proc, result)
    print(json.dumps(result))


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    main(sys.argv[1])
