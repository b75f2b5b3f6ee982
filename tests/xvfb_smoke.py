"""Run inside ``xvfb-run``: start the app in a real window, let it draw, screenshot, press Esc.

Prints one JSON line: the app's exit code, whether the window appeared, the screenshot's
path and statistics, how many frames the app drew (PV112DEMO_FRAME_LOG), and how much the
screen view changed on the screen after a key (the diffuse term off).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from PIL import ImageGrab

ROOT = Path(__file__).resolve().parents[1]


def xdotool(*args: str) -> str:
    return subprocess.run(["xdotool", *args], capture_output=True, text=True,
                          timeout=20).stdout.strip()


def open_window(argv: list[str], env: dict[str, str]) -> tuple[subprocess.Popen, str]:
    """Start app.py with ``argv``; (the process, its window's id, "" if none appeared)."""
    proc = subprocess.Popen([sys.executable, str(ROOT / "app.py"), *argv], cwd=ROOT, env=env,
                            stderr=subprocess.PIPE, text=True)
    window = ""
    deadline = time.time() + 60
    while time.time() < deadline and not window and proc.poll() is None:
        window = xdotool("search", "--name", "PV112 lighting tutor").split("\n")[0]
        time.sleep(0.5)
    return proc, window


def finish(proc: subprocess.Popen, result: dict) -> None:
    """Wait for the app to end (kill it after 30 s); its exit code and stderr go in result."""
    try:
        _, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        result["killed"] = True
    result["returncode"] = proc.returncode
    result["stderr"] = err[-2000:]


def frames_drawn(frame_log: Path) -> int | None:
    """How many frames the app says it has drawn (it rewrites the log after each)."""
    text = frame_log.read_text() if frame_log.exists() else ""
    return int(text) if text.strip() else None


def main(out_dir: str, demo: str) -> None:
    out = Path(out_dir)
    frame_log = out / f"frames-{demo}.txt"
    env = {**os.environ, "PV112DEMO_FRAME_LOG": str(frame_log)}
    proc, window = open_window(["--demo", demo, "--size", "1280x720"], env)
    result = {"window": bool(window)}
    if window:
        time.sleep(3.0)  # let it draw, then stay idle
        shot = out / f"xvfb-{demo}.png"
        img = ImageGrab.grab(xdisplay=os.environ["DISPLAY"])
        img.save(shot)
        px = np.asarray(img.convert("RGB")).astype(float)
        result.update(screenshot=str(shot), std=float(px.std()), size=list(img.size))
        result["frames_at_idle_start"] = frames_drawn(frame_log)
        time.sleep(2.0)  # idle: nothing should be drawn now
        result["frames_at_idle_end"] = frames_drawn(frame_log)
        xdotool("mousemove", "400", "300")
        xdotool("windowactivate", "--sync", window)
        # What the window draws reaches the screen (it shows only what changed): the key 4
        # turns the diffuse term off, the screen view's model darkens.
        xdotool("key", "--window", window, "4")
        time.sleep(1.5)
        after = np.asarray(ImageGrab.grab(xdisplay=os.environ["DISPLAY"]).convert("RGB"))
        view = (slice(20, 500), slice(20, 500))  # inside the screen view at 1280x720
        result["view_change"] = float(np.abs(after[view].astype(float) - px[view]).mean())
        xdotool("key", "--window", window, "Escape")
    finish(proc, result)
    result["frames"] = frames_drawn(frame_log)
    print(json.dumps(result))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
