"""Run inside ``xvfb-run``: a real window's projector keys and a number dragged past the edge.

Opens Light & Material at 1280x720, presses F11 (fullscreen: the window takes the screen) and
F11 again, then drags light_pos y downwards: to the bottom of the screen and on, by relative
moves the X server's pointer could not follow without glfw's disabled cursor. Prints one JSON line:
the window sizes seen, the scene the app left (PV112DEMO_SCENE_LOG), its exit code.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from xvfb_smoke import finish, open_window, xdotool  # noqa: E402


def geometry(window: str) -> list[int]:
    out = xdotool("getwindowgeometry", "--shell", window)
    values = dict(line.split("=") for line in out.splitlines() if "=" in line)
    return [int(values.get(k, -1)) for k in ("X", "Y", "WIDTH", "HEIGHT")]


def main(out_dir: str, cell_x: str, cell_y: str) -> None:
    out = Path(out_dir)
    scene_log = out / "scene.toml"
    env = {**os.environ, "PV112DEMO_SCENE_LOG": str(scene_log)}
    proc, window = open_window(["--demo", "material", "--size", "1280x720", "--lang", "cs"],
                               env)
    result: dict = {"window": bool(window)}
    if window:
        time.sleep(3.0)
        xdotool("windowactivate", "--sync", window)
        result["start"] = geometry(window)
        xdotool("key", "--window", window, "F11")
        time.sleep(2.0)
        result["fullscreen"] = geometry(window)
        xdotool("key", "--window", window, "F11")
        time.sleep(2.0)
        result["back"] = geometry(window)
        x0, y0 = result["back"][:2]
        x, y = x0 + int(float(cell_x)), y0 + int(float(cell_y))
        xdotool("mousemove", str(x), str(y))
        time.sleep(0.5)
        xdotool("mousedown", "1")
        time.sleep(0.3)
        for _k in range(40):  # 1000 pixels down: past the screen's bottom (369 below)
            xdotool("mousemove_relative", "--", "0", "25")
            time.sleep(0.05)
        time.sleep(0.5)
        xdotool("mouseup", "1")
        time.sleep(0.5)
        result["pointer_after"] = xdotool("getmouselocation")
        xdotool("key", "--window", window, "Escape")  # asks: quit?
        time.sleep(0.5)
        xdotool("key", "--window", window, "Escape")  # yes
    finish(proc, result)
    result["scene"] = str(scene_log) if scene_log.exists() else None
    print(json.dumps(result))


if __name__ == "__main__":
    main(*sys.argv[1:4])
