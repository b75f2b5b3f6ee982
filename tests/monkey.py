"""The window monkey: seeded random input to the real window (glfw under Xvfb), for a while.

    python tests/monkey.py --seconds 600 --seed 7      # in an Xvfb of its own without a display

Clicks, double clicks, right clicks (the menus), drags with Shift and Ctrl, the wheel, keys
(letters, digits, F1-F12, Page Up / Down, Home / End, arrows, Ctrl and Shift combinations),
typed characters (into whatever field a click focused), undo / redo storms, Ctrl + / Ctrl -
storms, resizes from 50 x 50 to 4000 x 4000, fullscreen, language switches, typed comparisons,
in sessions of the two tutors, a lesson and a comparison, each kind in turn, 20 s each (a
session the monkey ended itself, the command window's menu has "quit", is followed by the
next).

The events reach the app as glfw's do: the window's own glfw callbacks (moderngl-window's, then
the app's handlers), the cursor moved with glfw (so a button press reads it back), the window
resized with glfw (its resize events come through glfw's event queue). Frames are drawn as
``ui.launch.run_loop`` draws them.

It fails (exit status 1) on any exception (a traceback on stderr) and on a frame that does not
come within FRAME_GUARD seconds of the event before it (faulthandler prints every thread's stack
and ends the process: a hang guard, generous; not a speed assertion). It runs in a temporary
folder, so that whatever the dialogs save lands there, and checks that no file of the
project changed. Prints one JSON line: the seed, the time, the sessions, the frames, the
events by kind and the slowest frame.
"""

from __future__ import annotations

import argparse
import faulthandler
import hashlib
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: A frame must come within this many seconds of the event before it (else: a hang).
FRAME_GUARD = 5.0
#: Starting a session (a window, its first programs compiled) may take longer.
START_GUARD = 120.0
#: How long one session lasts before the next kind starts.
SESSION_SECONDS = 20.0
#: The Xvfb screen: a projector's (fullscreen is this; X lets a window be larger, 4000 x 4000).
SCREEN = "1920x1080x24"
EXTREME_SIZES = ((50, 50), (4000, 4000), (4000, 50), (50, 4000))
SIZES = ((1280, 720), (320, 200), (1920, 1080), (800, 600), (1024, 768), (640, 480))
SESSIONS = (["--demo", "material"], ["--demo", "position"], ["--lesson", "pv112-05"],
            ["--lesson", "pv112-05", "--step", "26"],
            ["--demo", "material", "--compare", "material.shininess=8,64,128"],
            ["--demo", "position", "--ui-scale", "2"])
#: Typed comparisons: the lecture's, and ones the scene cannot take.
COMPARISONS = ("material.shininess=8,64,128", "lights[3].enabled=true,false",
               "model.picked_vertex=999999,1", "material.preset=" + ",".join(
                   ["brass", "bronze", "chrome", "copper", "gold", "pewter", "silver"]),
               "model.normal_matrix=inverse_transpose,model", "shading.mode=flat,phong,toon",
               "model.shape=teapot,soccer,prism", "lights[0].position[3]=0,0.5,1",
               "\x1b[2J=1", "x", "=", "shading.terms=[],[\"specular\"]")
LETTERS = [chr(c) for c in range(ord("A"), ord("Z") + 1)]
KEYS = (LETTERS + [f"NUMBER_{d}" for d in range(10)] + [f"F{n}" for n in range(1, 13)]
        + ["PAGE_UP", "PAGE_DOWN", "HOME", "END", "SPACE", "BACKSPACE", "TAB", "ENTER",
           "LEFT", "RIGHT", "UP", "DOWN", "DELETE", "INSERT", "MINUS", "EQUAL", "SLASH",
           "COMMA", "PERIOD", "NUMPAD_0", "NUMPAD_5"])
#: Weights of the kinds of event.
KINDS = {"move": 20, "click": 14, "double_click": 3, "right_click": 5, "drag": 10, "wheel": 7,
         "key": 18, "type": 5, "escape": 2, "undo_storm": 2, "zoom_storm": 2, "resize": 4,
         "language": 2, "compare": 2, "fullscreen": 1}


def _tree_digest(root: Path) -> str:
    """A digest of the project's files (names, sizes and contents), to see that none changed."""
    h = hashlib.sha256()
    for folder in ("assets", "pv112demo", "shaders", "tests/data", "tests/reference"):
        for p in sorted((root / folder).rglob("*")):
            if p.is_file() and "__pycache__" not in p.parts:
                h.update(str(p.relative_to(root)).encode())
                h.update(p.read_bytes())
    return h.hexdigest()


class Monkey:
    """One seeded run: sessions of the window until the time is up."""

    def __init__(self, seed: int, seconds: float, session_seconds: float = SESSION_SECONDS
                 ) -> None:
        self.session_seconds = session_seconds
        self.rng = random.Random(seed)
        self.seed = seed
        self.seconds = seconds
        self.events: Counter = Counter()
        self.frames = 0
        self.sessions = 0
        self.slowest = 0.0
        self.app = None

    # -- the window ------------------------------------------------------------------------

    def start(self) -> None:
        from pv112demo.cli import lesson_from_args, parse, scene_from_args, state_from_args
        from pv112demo.ui.launch import create_app

        argv = SESSIONS[(self.seed + self.sessions) % len(SESSIONS)]  # each kind in turn
        faulthandler.dump_traceback_later(START_GUARD, exit=True)
        args = parse(argv)
        lesson = lesson_from_args(args)
        state = state_from_args(args, scene_from_args(args, lesson), lesson)
        self.app = create_app(state, "glfw", self.rng.choice(SIZES))
        self.sessions += 1
        self.events[f"session {' '.join(argv)}"] += 1
        self.settle()

    def end(self) -> None:
        app, self.app = self.app, None
        app.close()
        app.wnd.destroy()

    @property
    def glfw_window(self):
        return self.app.wnd._window  # noqa: SLF001 - the glfw handle, to drive it as glfw would

    def frame(self, guard: float = FRAME_GUARD) -> None:
        """One iteration of ``run_loop``: draw if a frame is wanted, else wait for events."""
        import glfw

        wnd = self.app.wnd
        faulthandler.dump_traceback_later(guard, exit=True)
        if self.app.wants_frame():
            start = time.perf_counter()
            wnd.use()
            wnd.render(0.0, 1 / 60)
            if not wnd.is_closing:
                wnd.swap_buffers()  # also polls events
            self.slowest = max(self.slowest, time.perf_counter() - start)
            self.frames += 1
        else:
            glfw.wait_events_timeout(0.01)
        faulthandler.cancel_dump_traceback_later()

    def settle(self, most: int = 12) -> None:
        """Draw until the window is idle (at most ``most`` frames: a held drag keeps drawing)."""
        for _ in range(most):
            if self.app is None or self.app.wnd.is_closing:
                return
            self.frame()
            if not self.app.wants_frame():
                return

    # -- input, as glfw delivers it --------------------------------------------------------

    def mods(self) -> int:
        import glfw

        return self.rng.choice([0, 0, 0, glfw.MOD_SHIFT, glfw.MOD_CONTROL,
                                glfw.MOD_CONTROL | glfw.MOD_SHIFT, glfw.MOD_ALT])

    def move(self, x: float, y: float) -> None:
        import glfw

        glfw.set_cursor_pos(self.glfw_window, x, y)
        self.app.wnd.glfw_mouse_event_callback(self.glfw_window, x, y)

    def somewhere(self) -> tuple[float, float]:
        w, h = self.app.wnd.size
        return self.rng.uniform(-5, w + 5), self.rng.uniform(-5, h + 5)

    def button(self, button: int, press: bool, mods: int = 0) -> None:
        import glfw

        self.app.wnd.glfw_mouse_button_callback(
            self.glfw_window, button, glfw.PRESS if press else glfw.RELEASE, mods)

    def key(self, name: str, mods: int = 0, release: bool = True) -> None:
        import glfw

        code = getattr(self.app.keys, name)
        cb = self.app.wnd.glfw_key_event_callback
        cb(self.glfw_window, code, 0, glfw.PRESS, mods)
        if release:
            cb(self.glfw_window, code, 0, glfw.RELEASE, mods)

    def escape_is_safe(self) -> bool:
        """Esc quits the app unless it closes the key help, probe mode or a dialog first
        (outside a lesson it asks first; the question's Esc would quit)."""
        st = self.app.state
        if st.presentation.confirm_quit:
            return False
        return (st.show_key_help or st.probe.on or self.app.files.dialog.is_open
                or st.lesson is not None)

    # -- one event -------------------------------------------------------------------------

    def event(self) -> None:
        import glfw

        rng, app = self.rng, self.app
        kind = rng.choices(list(KINDS), weights=list(KINDS.values()))[0]
        self.events[kind] += 1
        if kind == "move":
            self.move(*self.somewhere())
        elif kind in ("click", "double_click", "right_click"):
            self.move(*self.somewhere())
            button = glfw.MOUSE_BUTTON_RIGHT if kind == "right_click" else glfw.MOUSE_BUTTON_LEFT
            for _ in range(2 if kind == "double_click" else 1):
                self.button(button, True)
                self.frame()
                self.button(button, False)
                self.frame()
        elif kind == "drag":
            mods = rng.choice([0, 0, glfw.MOD_SHIFT, glfw.MOD_CONTROL,
                               glfw.MOD_CONTROL | glfw.MOD_SHIFT])
            held = {glfw.MOD_SHIFT: "LEFT_SHIFT", glfw.MOD_CONTROL: "LEFT_CTRL"}
            for bit, name in held.items():
                if mods & bit:
                    self.key(name, mods, release=False)
            x, y = self.somewhere()
            self.move(x, y)
            self.button(glfw.MOUSE_BUTTON_LEFT, True, mods)
            for _ in range(rng.randint(2, 25)):
                x += rng.uniform(-80, 80)
                y += rng.uniform(-80, 80)
                self.move(x, y)
                self.frame()
            self.button(glfw.MOUSE_BUTTON_LEFT, False, mods)
            for bit, name in held.items():
                if mods & bit:
                    self.app.wnd.glfw_key_event_callback(self.glfw_window,
                                                         getattr(app.keys, name), 0,
                                                         glfw.RELEASE, 0)
        elif kind == "wheel":
            self.move(*self.somewhere())
            app.wnd.glfw_mouse_scroll_callback(self.glfw_window, 0.0,
                                               rng.choice([-3, -1, -0.5, 0.5, 1, 3]))
        elif kind == "key":
            name, mods = rng.choice(KEYS), self.mods()
            if name == "Q" and mods & glfw.MOD_CONTROL:
                mods &= ~glfw.MOD_CONTROL  # Ctrl Q quits at once (the key table's): not a crash
            self.key(name, mods)
        elif kind == "type":
            for ch in rng.choice(["8,64,128", "0.5", "-1e30", "abc", "ž", "\u2028", "999999",
                                  "[1, 0, 0]", "lights[3].enabled=true", "nan", "inf",
                                  "-1e999", "0x10"]):
                app.wnd.glfw_char_callback(self.glfw_window, ord(ch))
            if rng.random() < 0.5:
                self.key("ENTER")
        elif kind == "escape":
            if self.escape_is_safe():
                self.key("ESCAPE")
        elif kind == "undo_storm":
            for _ in range(rng.randint(10, 80)):
                name, mods = rng.choice([("Z", glfw.MOD_CONTROL), ("Y", glfw.MOD_CONTROL),
                                         ("Z", glfw.MOD_CONTROL | glfw.MOD_SHIFT)])
                self.key(name, mods)
        elif kind == "zoom_storm":
            for _ in range(rng.randint(4, 20)):
                self.key(rng.choice(["MINUS", "EQUAL", "NUMBER_0", "SLASH", "NUMBER_1"]),
                         glfw.MOD_CONTROL | rng.choice([0, glfw.MOD_SHIFT]))
                if rng.random() < 0.5:
                    self.frame()
        elif kind == "resize":
            # the extremes now and then; mostly a laptop's or a projector's window
            w, h = (rng.choice(EXTREME_SIZES) if rng.random() < 0.3 else rng.choice(SIZES)
                    if rng.random() < 0.7 else (rng.randint(50, 2000), rng.randint(50, 1200)))
            glfw.set_window_size(self.glfw_window, w, h)
            app.wake()
        elif kind == "language":
            app.state.set_lang(rng.choice(["cs", "en"]))
            app.wake()
        elif kind == "compare":
            # the panel's typed comparison
            app.state.comparison.start(app.state, rng.choice(COMPARISONS))
            app.wake()
        elif kind == "fullscreen":
            self.key("F11")

    def step(self) -> None:
        """A few events, as glfw delivers them between two frames, then a frame."""
        for _ in range(self.rng.randint(1, 4)):
            if self.app.wnd.is_closing:
                return
            self.event()
        self.frame()
        if self.rng.random() < 0.15:
            self.settle()  # and sometimes until the window idles

    def run(self) -> dict:
        end = time.monotonic() + self.seconds
        while time.monotonic() < end:
            self.start()
            # a new session every SESSION_SECONDS: the tutors, a lesson, a comparison in turn
            stop = min(end, time.monotonic() + self.session_seconds)
            while time.monotonic() < stop and not self.app.wnd.is_closing:
                self.step()
            if self.app.wnd.is_closing:
                self.events["closed by the monkey (a quit item)"] += 1
            else:  # the session's end: leave as a user does, with Esc (after what Esc closes)
                for _ in range(4):
                    self.key("ESCAPE")
                    self.settle()
                    if self.app.wnd.is_closing:
                        break
            self.end()
        return {"seed": self.seed, "seconds": self.seconds, "sessions": self.sessions,
                "frames": self.frames, "events": sum(v for k, v in self.events.items()
                                                     if not k.startswith(("session", "closed"))),
                "by_kind": dict(sorted(self.events.items())),
                "slowest_frame_s": round(self.slowest, 3)}


def _in_xvfb() -> int:
    """Run this script again in an X server of its own (Xvfb), ended afterwards.

    The server claims its display number itself (a number taken makes it exit, and the next
    is tried; ``-displayfd`` says when it takes connections): ``xvfb-run -a`` looks for a free
    number first and starts the server after, and two runs at once on a shared machine took
    the same one ("Failed to open display"). Numbers from 100 up: a program without DISPLAY
    may open ":0" (glcontext's GLX does), and the monkey's window must not be that.
    """
    if shutil.which("Xvfb") is None:
        print("monkey.py: no display and no Xvfb (apt-get install xvfb)", file=sys.stderr)
        return 2
    first = 100 + os.getpid() % 400
    for number in range(first, first + 50):
        read, write = os.pipe()
        # -noreset: the X server resets when its last client leaves (a session's end), and the
        # next session's window found no display while it did
        server = subprocess.Popen(["Xvfb", f":{number}", "-displayfd", str(write), "-screen",
                                   "0", SCREEN, "-nolisten", "tcp", "-noreset"],
                                  pass_fds=(write,), stderr=subprocess.DEVNULL)
        os.close(write)
        with os.fdopen(read) as fh:
            ready = fh.readline().strip()  # written once the server takes connections
        if not ready:  # the number was taken: the server has exited
            server.wait(timeout=30)
            continue
        try:
            argv = [a for a in sys.argv[1:] if a != "--xvfb"]
            return subprocess.call([sys.executable, __file__, *argv],
                                   env={**os.environ, "DISPLAY": f":{ready}"})
        finally:
            server.terminate()
            server.wait(timeout=30)
    print(f"monkey.py: Xvfb did not start (displays :{first}..:{first + 49} taken)",
          file=sys.stderr)
    return 2


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--session-seconds", type=float, default=SESSION_SECONDS,
                        help="how long each session lasts (default: %(default)s)")
    parser.add_argument("--xvfb", action="store_true",
                        help="in an X server of its own even where there is a display")
    args = parser.parse_args()
    if not os.environ.get("DISPLAY") or args.xvfb:
        return _in_xvfb()
    sys.path.insert(0, str(ROOT))
    before = _tree_digest(ROOT)
    with tempfile.TemporaryDirectory(prefix="pv112-monkey-") as folder:
        os.chdir(folder)  # the dialogs' saves land here
        result = Monkey(args.seed, args.seconds, args.session_seconds).run()
        result["files_saved_in_its_folder"] = sorted(os.listdir(folder))
        os.chdir(ROOT)
    if _tree_digest(ROOT) != before:
        print("monkey.py: a file of the project changed", file=sys.stderr)
        return 1
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
