"""The app's real window against the 1997 tutors: drag frames side by side, and the start.

Part of ``python -m pv112demo.bench`` (its part ``tutors``; the tutors' sources with
``--tutors DIR``). Everything runs in an X server of its own (``Xvfb``, started here, so that
its CPU time can be read too), on Mesa's llvmpipe:

* *the app*: a real glfw window per demo and size (:func:`worker_main`, a process of its own
  that stays open for the whole run, as a student's window does), driven by the window's own
  event handlers as glfw calls them: a mouse button pressed on a target and held while the
  mouse moves, each frame ``wnd.render`` + ``app.swap()`` as ``run_loop`` draws it. A
  :class:`Case` names the layout (any key of ``ui.windows.LAYOUTS``), the shading mode, and
  the gesture with its target: a rectangle the window records in ``state.frame.rects`` (a
  view's picture, a command-window number, a panel slider), or a key pressed every frame.
* *the tutors*: Nate Robins' Light & Material and Light Positioning, compiled from the
  sources the user gives (``--tutors DIR``; never part of the project) around our harness
  (``pv112demo/data/tutor_harness.c``), which redraws every sub-window every frame as the
  tutor's own drag does (``redisplay_all()``), at the same window size.

Rounds are interleaved: in each round every tutor and every case of its demo and size run
once, the order reversed every other round, and a case's ratio is the median over rounds of
its time over the tutor's of the same round (CPU time: the process's, every thread; and wall
time). The spread is half the interquartile range of those per-round ratios over their median
(half the range with fewer than four rounds).

The start: process start to the first frame swapped to the window (the app: ``python app.py``
with ``PV112DEMO_FIRST_FRAME``, written by ``run_loop`` after the first swap; the tutor: the
harness's ``BENCH_FIRST``), in pairs, the order alternating, medians.
"""

from __future__ import annotations

import argparse
import json
import os
import select
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from pv112demo.ui.layout import Rect

ROOT = Path(__file__).resolve().parents[1]
HARNESS = Path(__file__).resolve().parent / "data" / "tutor_harness.c"
#: The tutors' files the build needs (in the folder given with --tutors).
TUTOR_FILES = ("lightmaterial.c", "lightposition.c", "glm.c", "glm.h")
#: Each demo's tutor source, and whether the harness spins its model as a drag would.
TUTORS = {"material": ("lightmaterial.c", True), "position": ("lightposition.c", False)}
#: The window sizes and UI scales: the laptop's, and the projector's.
SIZES = (((1280, 720), 1.0), ((1920, 1080), 2.0))
#: The X server's screen: room for the largest window.
SCREEN = (2048, 1200)
#: The command-window number the number drag holds (both demos show it).
DRAG_CELL = "lights[0].position[0]"
#: Frames timed per case and round, after the warm-up ones.
FRAMES, WARM = 60, 8
#: Frames of each case drawn after the timed ones with the GPU finished after each phase (the
#: synchronized breakdown; not timed).
SYNC_FRAMES = 20
#: Frames the tutor's harness draws before it starts timing (its program, its caches).
TUTOR_WARM = 30
#: A worker that says nothing for this long is stuck.
WORKER_TIMEOUT = 180.0


@dataclass(frozen=True)
class Case:
    """One way of using the window, timed frame by frame.

    Attributes:
        demo: "material" or "position".
        size: The window's size.
        ui_scale: The UI scale.
        mode: The shading mode ("gouraud"; "phong": per fragment, the exact torus where the
            scene leaves its surface out).
        gesture: "drag": the left button pressed on ``target`` and held while the mouse
            moves (a view rotates or orbits, a number or a slider changes); "key": the keys
            of ``target`` (moderngl-window's names, e.g. "NUMBER_5 NUMBER_4") pressed in
            turn, one a frame, the one before released in the same frame (ImGui takes a key's
            press and release in one frame over two frames: the same key every frame would
            pile its events up).
        target: What the gesture acts on: a key of ``state.frame.rects`` for a drag.
        motion: (dx, dy) pixels a frame, the sign alternating (the value goes back and forth).
        layout: The window's layout, a key of ``pv112demo.ui.windows.LAYOUTS``.
        page: The panel's page to show first ("" leaves it).
        label: The row's name.
    """

    demo: str
    size: tuple[int, int]
    ui_scale: float
    mode: str
    gesture: str
    target: str
    motion: tuple[int, int] = (0, 0)
    layout: str = "tutor"
    page: str = ""
    label: str = ""

    @property
    def group(self) -> tuple[str, tuple[int, int], float]:
        """The window it runs in (one worker each) and the tutor it is compared with."""
        return self.demo, tuple(self.size), self.ui_scale

    @property
    def name(self) -> str:
        """A unique name."""
        w, h = self.size
        return f"{self.demo} {w}x{h}@{self.ui_scale:g} {self.layout} {self.mode} {self.label}"


def tutor_cases(size: tuple[int, int] = (1280, 720), ui_scale: float = 1.0) -> list[Case]:
    """The issue's rows: both demos, both modes, a view, a number and a slider dragged."""
    out = []
    for demo in TUTORS:
        for mode in ("gouraud", "phong"):
            common = {"demo": demo, "size": size, "ui_scale": ui_scale, "mode": mode}
            out += [Case(**common, gesture="drag", target="view.screen", motion=(3, 2),
                         label="screen-view rotation"),
                    Case(**common, gesture="drag", target=DRAG_CELL, motion=(0, 1),
                         label="command-window number drag"),
                    Case(**common, gesture="drag", target="panel.shininess", motion=(2, 0),
                         page="material", label="panel slider drag")]
        out.append(Case(demo, size, ui_scale, "gouraud", "key", "NUMBER_5 NUMBER_4",
                        label="keys: specular, diffuse on/off"))
    return out


def all_cases(quick: bool = False) -> list[Case]:
    """Every row the benchmark times (quick: the laptop's size only)."""
    return [c for size, scale in SIZES[: 1 if quick else None] for c in tutor_cases(size, scale)]


# --- the X server ---------------------------------------------------------------------------


class XServer:
    """An Xvfb of our own (its pid: its CPU time is part of what a frame costs)."""

    def __init__(self, screen: tuple[int, int] = SCREEN) -> None:
        read, write = os.pipe()
        self.proc = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write), "-screen", "0", f"{screen[0]}x{screen[1]}x24",
             "-nolisten", "tcp"], pass_fds=(write,), stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        os.close(write)
        number = b""
        deadline = time.time() + 20
        while not number.endswith(b"\n") and time.time() < deadline:
            ready, _, _ = select.select([read], [], [], 0.5)
            if ready:
                chunk = os.read(read, 16)
                if not chunk:
                    break
                number += chunk
        os.close(read)
        if not number.strip().isdigit():
            self.close()
            raise RuntimeError("Xvfb did not start")
        self.display = f":{int(number)}"

    def env(self) -> dict[str, str]:
        """The environment of a client of this server (software GL, as the machine has)."""
        env = {k: v for k, v in os.environ.items() if k not in ("WAYLAND_DISPLAY",)}
        env.update(DISPLAY=self.display, XVFB_PID=str(self.proc.pid), LIBGL_ALWAYS_SOFTWARE="1")
        return env

    def cpu(self) -> float:
        """The server's CPU time so far, seconds."""
        return process_cpu(self.proc.pid)

    def close(self) -> None:
        """Stop the server."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


def process_cpu(pid: int) -> float:
    """A process's CPU time (user + system, every thread) from /proc, seconds; 0 if gone."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return 0.0
    fields_ = stat[stat.rindex(")") + 2:].split()
    return (int(fields_[11]) + int(fields_[12])) / os.sysconf("SC_CLK_TCK")


def missing_tools() -> list[str]:
    """What this part needs and the machine lacks."""
    return [t for t in ("Xvfb", "gcc") if shutil.which(t) is None]


# --- the tutors -------------------------------------------------------------------------------


def build_tutors(src: Path, into: Path) -> dict[str, Path]:
    """Compile the two tutors from ``src`` around the harness, in ``into``.

    Raises:
        RuntimeError: a file is missing or the build fails, in one line.
    """
    missing = [f for f in TUTOR_FILES if not (src / f).is_file()]
    if missing:
        raise RuntimeError(f"--tutors {src}: no {', '.join(missing)} there (the tutors' "
                           "sources: lightmaterial.c, lightposition.c, glm.c, glm.h, ...)")
    shutil.copytree(src, into, dirs_exist_ok=True)
    shutil.copy(HARNESS, into / "harness.c")
    out = {}
    for demo, (source, spin) in TUTORS.items():
        exe = into / f"{demo}_bench"
        cmd = ["gcc", "-O2", f'-DTUTOR="{source}"', *(["-DSPIN"] if spin else []), "-o",
               str(exe), "harness.c", "glm.c", "-lglut", "-lGLU", "-lGL", "-lm"]
        p = subprocess.run(cmd, cwd=into, capture_output=True, text=True, timeout=300)
        if p.returncode != 0:
            last = (p.stderr.strip().splitlines() or ["?"])[-1]
            raise RuntimeError(f"--tutors {src}: building {source} failed: {last} (needs "
                               "freeglut3-dev)")
        out[demo] = exe
    return out


def _key_values(line: str) -> dict[str, str]:
    return dict(part.split("=", 1) for part in line.split()[1:] if "=" in part)


def run_tutor(exe: Path, size: tuple[int, int], env: dict[str, str], frames: int = FRAMES,
              warm: int = TUTOR_WARM) -> dict[str, float]:
    """One run of a tutor: per frame, wall ms, the process's CPU ms and the X server's."""
    p = subprocess.run([str(exe)], cwd=exe.parent, capture_output=True, text=True, timeout=300,
                       env={**env, "BENCH_W": str(size[0]), "BENCH_H": str(size[1]),
                            "BENCH_WARM": str(warm), "BENCH_FRAMES": str(frames)})
    line = next((x for x in p.stdout.splitlines() if x.startswith("RESULT")), None)
    if line is None:
        raise RuntimeError(f"{exe.name} printed no result: {p.stderr.strip()[-300:]}")
    kv = _key_values(line)
    view = kv.get("view", "")
    return {"wall_ms": float(kv["ms_per_frame"]), "cpu_ms": float(kv["cpu_ms"]),
            "x_ms": float(kv["xvfb_cpu_ms"]), "view": view}


def tutor_start(exe: Path, size: tuple[int, int], env: dict[str, str]) -> dict[str, float]:
    """The tutor's start: process start to its first full-size frame swapped (s)."""
    t0 = time.time()
    p = subprocess.run([str(exe)], cwd=exe.parent, capture_output=True, text=True, timeout=120,
                       env={**env, "BENCH_W": str(size[0]), "BENCH_H": str(size[1]),
                            "BENCH_FIRST": "1"})
    line = next((x for x in p.stdout.splitlines() if x.startswith("FIRST")), None)
    if line is None:
        raise RuntimeError(f"{exe.name} printed no first frame: {p.stderr.strip()[-300:]}")
    kv = _key_values(line)
    return {"wall": float(kv["wall"]) - t0, "cpu": float(kv["cpu"])}


def app_start(demo: str, size: tuple[int, int], env: dict[str, str]) -> dict[str, float]:
    """The app's start: ``python app.py`` to its first frame swapped to the window (s).

    Its modules byte-compiled as after a first start (``PYTHONDONTWRITEBYTECODE`` left out).
    """
    env = {k: v for k, v in env.items() if k != "PYTHONDONTWRITEBYTECODE"}
    with tempfile.TemporaryDirectory() as tmp:
        mark = Path(tmp) / "first"
        t0 = time.time()
        p = subprocess.run([sys.executable, str(ROOT / "app.py"), "--demo", demo, "--size",
                            f"{size[0]}x{size[1]}"], cwd=ROOT,
                           capture_output=True, text=True, timeout=120,
                           env={**env, "PV112DEMO_FIRST_FRAME": str(mark)})
        if p.returncode != 0 or not mark.exists():
            raise RuntimeError(f"app.py --demo {demo} did not draw a frame: "
                               f"{p.stderr.strip()[-300:]}")
        wall, cpu = (float(v) for v in mark.read_text().split())
    return {"wall": wall - t0, "cpu": cpu}


# --- the app's window (the worker) ---------------------------------------------------------


class Worker:
    """A window of the app in a process of its own, running cases on request."""

    def __init__(self, group: tuple[str, tuple[int, int], float], env: dict[str, str]) -> None:
        demo, (w, h), scale = group
        self.log = tempfile.TemporaryFile(mode="w+")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "pv112demo.bench_real", "--worker", "--demo", demo,
             "--size", f"{w}x{h}", "--ui-scale", f"{scale:g}"], cwd=ROOT, env=env,
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log, text=True,
            bufsize=1)
        self.ready = self._answer()

    def _answer(self) -> dict:
        deadline = time.time() + WORKER_TIMEOUT
        while time.time() < deadline:
            ready, _, _ = select.select([self.proc.stdout], [], [], 1.0)
            if not ready:
                if self.proc.poll() is not None:
                    break
                continue
            line = self.proc.stdout.readline()
            if not line:
                break
            if line.startswith("BENCH "):
                answer = json.loads(line[6:])
                if "error" in answer:
                    raise RuntimeError(f"window worker: {answer['error']}")
                return answer
        self.log.seek(0)
        raise RuntimeError(f"window worker ended or hung: {self.log.read()[-600:]}")

    def run(self, case: Case, frames: int = FRAMES, warm: int = WARM) -> dict:
        """Time one case in this window."""
        self.proc.stdin.write(json.dumps({"case": asdict(case), "frames": frames,
                                          "warm": warm}) + "\n")
        self.proc.stdin.flush()
        return self._answer()

    def close(self) -> None:
        """Close the window and end the process."""
        if self.proc.poll() is None:
            try:
                self.proc.stdin.write("quit\n")
                self.proc.stdin.flush()
                self.proc.wait(timeout=30)
            except (OSError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()
        self.log.close()


class WindowDriver:
    """The app's glfw window, driven as a user drives it (in the worker's process)."""

    def __init__(self, demo: str, size: tuple[int, int], ui_scale: float) -> None:
        import moderngl_window as mglw

        from pv112demo import cli
        from pv112demo.ui.launch import create_app

        args = cli.parse(["--demo", demo, "--ui-scale", f"{ui_scale:g}", "--lang", "en"])
        state = cli.state_from_args(args, cli.scene_from_args(args))
        self.app = create_app(state, "glfw", size)
        self.wnd = self.app.wnd
        self.renderer = self.app.ctx.info["GL_RENDERER"]
        self.timer = mglw.timers.clock.Timer()
        self.timer.start()
        self.xvfb = int(os.environ.get("XVFB_PID", "0") or 0)
        self.swap_seconds = 0.0
        self.settle()

    def frame(self) -> None:
        """One iteration of ``run_loop``: render, swap (which polls events)."""
        t, dt = self.timer.next_frame()
        self.wnd.use()
        self.wnd.render(t, dt)
        start = time.perf_counter()
        self.app.swap()
        self.swap_seconds = time.perf_counter() - start

    def settle(self, most: int = 30) -> int:
        """Draw until the window would go idle (at most ``most`` frames)."""
        n = 0
        while self.app.wants_frame() and n < most:
            self.frame()
            n += 1
        return n

    def loop(self, seconds: float) -> int:
        """``run_loop`` for ``seconds`` with no input: the frames it draws."""
        import glfw

        before = self.app.frames
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            if not self.app.wants_frame():
                self.app.idle()
            if self.app.wants_frame():
                self.frame()
            else:
                glfw.wait_events_timeout(min(0.05, self.app.wait_seconds()))
        return self.app.frames - before

    def idle_frames(self, seconds: float = 0.5) -> int:
        """Frames drawn while nothing happens, once the last change has settled.

        First what a change leaves to do (the Gouraud hint's check after it settles, and the
        frames its bar takes if it comes or goes); then ``seconds`` of nothing, counted.
        """
        from pv112demo.gouraud import GouraudCheck

        self.loop(GouraudCheck.settle + 0.15)
        return self.loop(seconds)

    def prepare(self, case: Case) -> None:
        """The scene as the demo starts, in the case's layout, mode and panel page."""
        import dataclasses

        st = self.app.state
        st.reset()
        if st.scene.shading.mode != case.mode:
            st.scene.shading = dataclasses.replace(st.scene.shading, mode=case.mode)
            st.changed()
        st.layout = case.layout
        if case.page:
            st.panel_page = case.page
        self.app.wake()
        self.settle()

    def reach(self, target: str, most: int = 40) -> Rect:
        """The target's rectangle once it is in sight, the panel's page scrolled to it.

        A panel's page taller than the window (the projector's UI scale 2) holds a slider
        below its visible part: a press there lands on nothing, and the drag would time idle
        frames. As a user does, the mouse wheel over the page scrolls it until the target
        lies wholly inside :func:`visible_area`.

        Raises:
            KeyError: the layout has no such target.
            RuntimeError: it cannot be brought into sight.
        """
        rects = self.app.state.frame.rects
        for _ in range(most):
            rect = rects.get(target)
            if rect is None:
                known = ", ".join(sorted(k for k in rects if "." in k)[:40])
                raise KeyError(f"no {target!r} in this layout's rectangles ({known})")
            area = visible_area(rects, target, self.wnd.size)
            if rect.inside(area):
                return rect
            if not target.startswith("panel.") or rect.h > area.h:
                break
            # One notch of the wheel: down (negative) while the target is below the page.
            mx, my = area.x + area.w / 2, area.y + area.h / 2
            self.app.on_mouse_position_event(mx, my, 0, 0)
            self.app.on_mouse_scroll_event(0.0, -1.0 if rect.y + rect.h > area.y + area.h
                                           else 1.0)
            self.frame()
            self.settle()
        raise RuntimeError(f"{target!r} at {rect} cannot be brought inside the visible "
                           f"{area} of a {self.wnd.size[0]}x{self.wnd.size[1]} window")

    def run(self, case: Case, frames: int, warm: int) -> dict:
        """Warm up, then time ``frames`` frames of the case's gesture."""
        app, st = self.app, self.app.state
        self.prepare(case)
        x = y = 0.0
        pressed: dict = {}
        if case.gesture == "drag":
            rect = self.reach(case.target)
            pressed = {"target_rect": asdict(rect), "visible_rect": asdict(
                visible_area(st.frame.rects, case.target, self.wnd.size))}
            x, y = rect.x + rect.w / 2, rect.y + rect.h / 2
            app.on_mouse_position_event(x, y, 0, 0)
            self.frame()
            app.on_mouse_press_event(x, y, 1)
            self.frame()
        elif case.gesture == "key":
            keys = [getattr(app.keys, name) for name in case.target.split()]
        else:
            raise ValueError(f"unknown gesture {case.gesture!r}")
        names = ("views", "build", "draw", "present", "swap", "total")
        phases: dict[str, list[float]] = {k: [] for k in names}
        synced: dict[str, list[float]] = {k: [] for k in names}
        changes = renders = 0

        def step(k: int, into: dict[str, list[float]] | None) -> None:
            nonlocal x, y, held, changes
            version = st.version
            if case.gesture == "drag":
                sign = 1 if k % 2 == 0 else -1
                dx, dy = case.motion[0] * sign, case.motion[1] * sign
                x, y = x + dx, y + dy
                app.on_mouse_drag_event(x, y, dx, dy)
            else:
                if held is not None:
                    app.on_key_event(held, app.keys.ACTION_RELEASE, self.wnd.modifiers)
                held = keys[k % len(keys)]
                app.on_key_event(held, app.keys.ACTION_PRESS, self.wnd.modifiers)
            begin = time.perf_counter()
            self.frame()
            if into is phases:
                changes += st.version != version
            if into is not None:
                p = app.last_phases
                for name in ("views", "build", "draw", "present"):
                    into[name].append(getattr(p, name) * 1000.0)
                into["swap"].append(self.swap_seconds * 1000.0)
                into["total"].append((time.perf_counter() - begin) * 1000.0)

        held = None
        for k in range(warm + frames):
            if k == warm:
                start, start_cpu = time.perf_counter(), time.process_time()
                start_x = process_cpu(self.xvfb) if self.xvfb else 0.0
                renders = sum(app.views.renders.values())
            step(k, phases if k >= warm else None)
        wall = time.perf_counter() - start
        cpu = time.process_time() - start_cpu
        x_cpu = (process_cpu(self.xvfb) - start_x) if self.xvfb else 0.0
        renders = sum(app.views.renders.values()) - renders
        # Untimed: the same gesture with the GPU finished after each phase, so that the
        # breakdown says where the pixels' time goes (unsynchronized, a software rasterizer's
        # work waits in the copy to the window: *present* then holds the views' pixels too).
        app.sync_phases = True
        try:
            for k in range(warm + frames, warm + frames + SYNC_FRAMES):
                step(k, synced)
        finally:
            app.sync_phases = False
        if case.gesture == "drag":
            app.on_mouse_release_event(x, y, 1)
        else:
            app.on_key_event(held, app.keys.ACTION_RELEASE, self.wnd.modifiers)
        self.settle()
        return {"wall_ms": 1000.0 * wall / frames, "cpu_ms": 1000.0 * cpu / frames,
                "x_ms": 1000.0 * x_cpu / frames, "frames": frames, "changes": changes,
                "view_renders": renders, "idle_frames": self.idle_frames(),
                "phases_ms": {k: statistics.median(v) for k, v in phases.items()},
                "phases_sync_ms": {k: statistics.median(v) for k, v in synced.items()},
                "view_pixels": self.view_pixels(), **pressed}

    def view_pixels(self) -> int:
        """The pixels of the 3D views as laid out now (the tutor's: its report's ``view``)."""
        rects = self.app.state.frame.rects
        return sum(round(rects[k].w * rects[k].h) for k in ("view.screen", "view.world")
                   if k in rects)

    def close(self) -> None:
        """Close the window."""
        self.app.close()
        self.wnd.destroy()


def visible_area(rects: dict, target: str, size: tuple[int, int]) -> Rect:
    """Where ``target`` (a key of ``state.frame.rects``) can be seen and pressed.

    A panel widget (``panel.*``): the panel page's visible part (its scrolling child window,
    inside the window); anything else: the window of ``size``.
    """
    from pv112demo.ui.layout import Rect

    window = Rect(0.0, 0.0, float(size[0]), float(size[1]))
    page = rects.get("panel.page") if target.startswith("panel.") else None
    if page is None:
        return window
    x, y = max(page.x, 0.0), max(page.y, 0.0)
    return Rect(x, y, min(page.x + page.w, window.w) - x, min(page.y + page.h, window.h) - y)


def worker_main(demo: str, size: tuple[int, int], ui_scale: float) -> int:
    """The worker: open the app's glfw window, then time each case asked for on stdin."""
    try:
        driver = WindowDriver(demo, size, ui_scale)
    except Exception as e:  # said to the benchmark, which reports it in one line
        print("BENCH " + json.dumps({"error": f"{type(e).__name__}: {e}"}), flush=True)
        return 1
    print("BENCH " + json.dumps({"ready": True, "renderer": driver.renderer}), flush=True)
    for line in sys.stdin:
        if line.strip() == "quit":
            break
        request = json.loads(line)
        case = request["case"]
        case["size"] = tuple(case["size"])
        case["motion"] = tuple(case["motion"])
        try:
            answer = driver.run(Case(**case), request["frames"], request["warm"])
        except Exception as e:
            answer = {"error": f"{type(e).__name__}: {e}"}
        print("BENCH " + json.dumps(answer), flush=True)
    driver.close()
    return 0


# --- the measurement ---------------------------------------------------------------------


@dataclass
class CaseTimes:
    """One case against its tutor: per-round samples, ms per frame."""

    case: Case
    app: list[dict] = field(default_factory=list)      # each round's worker answer
    tutor: list[dict] = field(default_factory=list)    # each round's tutor run (or empty)

    def ratios(self, what: str) -> list[float]:
        """Per round: the app's time over the tutor's ("cpu_ms", "wall_ms")."""
        return [a[what] / t[what] for a, t in zip(self.app, self.tutor) if t[what] > 0]

    def summary(self) -> dict:
        """Medians, ratios and spreads (for the report and bench_results.json)."""
        out = {"case": asdict(self.case), "name": self.case.name}
        for who, samples in (("app", self.app), ("tutor", self.tutor)):
            for what in ("cpu_ms", "wall_ms", "x_ms"):
                values = [s[what] for s in samples]
                out[f"{who}_{what}"] = statistics.median(values) if values else None
        for what in ("cpu_ms", "wall_ms"):
            r = self.ratios(what)
            out[f"ratio_{what}"] = statistics.median(r) if r else None
            out[f"spread_{what}"] = ratio_spread(r)
        out["scene_changes"] = min((a["changes"] for a in self.app), default=None)
        out["frames"] = self.app[0]["frames"] if self.app else None
        out["idle_frames"] = max((a["idle_frames"] for a in self.app), default=None)
        out["phases_ms"] = {k: statistics.median(a["phases_ms"][k] for a in self.app)
                            for k in (self.app[0]["phases_ms"] if self.app else {})}
        synced = [a["phases_sync_ms"] for a in self.app if a.get("phases_sync_ms")]
        out["phases_sync_ms"] = {k: statistics.median(p[k] for p in synced)
                                 for k in (synced[0] if synced else {})}
        out["tutor_view"] = self.tutor[0]["view"] if self.tutor else None
        out["app_view_pixels"] = self.app[0].get("view_pixels") if self.app else None
        out["tutor_view_pixels"] = tutor_view_pixels(out["tutor_view"])
        return out


def tutor_view_pixels(view: str | None) -> int | None:
    """A tutor's 3D views' pixels: its world and screen sub-windows share one size, ``WxH``."""
    try:
        w, h = (int(v) for v in (view or "").split("x"))
    except ValueError:
        return None
    return 2 * w * h


def ratio_spread(values: list[float]) -> float | None:
    """Half the interquartile range over the median (half the range below four values)."""
    if len(values) < 2:
        return None
    med = statistics.median(values)
    if len(values) < 4:
        return (max(values) - min(values)) / 2.0 / med
    q1, _, q3 = statistics.quantiles(values, n=4)
    return (q3 - q1) / 2.0 / med


@contextmanager
def _workers(groups: list, env: dict[str, str]) -> Iterator[dict]:
    workers: dict = {}
    try:
        for g in groups:
            workers[g] = Worker(g, env)
        yield workers
    finally:
        for w in workers.values():
            w.close()


def _load() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "?"


def measure(cases: list[Case], tutors_dir: Path | None, rounds: int, starts: int,
            frames: int = FRAMES, say=print) -> dict:
    """Interleaved rounds of every case and its tutor, then the starts; everything measured.

    Without ``tutors_dir`` (or when the tutors cannot be built) the app's rows are still
    timed and the result says why no ratio was measured.
    """
    missing = missing_tools()
    if "Xvfb" in missing:
        return {"skipped": "Xvfb is not installed (apt-get install xvfb): the real window "
                           "was not measured"}
    result: dict = {"rounds": rounds, "frames": frames, "warm": WARM, "sync_frames": SYNC_FRAMES,
                    "load": [_load()]}
    server = XServer()
    tmp = tempfile.TemporaryDirectory(prefix="pv112-tutors-")
    try:
        env = server.env()
        exes: dict[str, Path] = {}
        if tutors_dir is None:
            result["tutors"] = ("not measured: no tutors' sources given (python -m "
                                "pv112demo.bench --tutors DIR)")
        elif "gcc" in missing:
            result["tutors"] = "not measured: gcc is not installed"
        else:
            try:
                exes = build_tutors(Path(tutors_dir).resolve(), Path(tmp.name))
                result["tutors"] = "measured"
            except RuntimeError as e:
                result["tutors"] = f"not measured: {e}"
        groups = list(dict.fromkeys(c.group for c in cases))
        rows = {c.name: CaseTimes(c) for c in cases}
        with _workers(groups, env) as workers:
            result["renderer"] = next(iter(workers.values())).ready.get("renderer")
            for r in range(rounds):
                say(f"  round {r + 1}/{rounds} (load {_load()})")
                order = groups if r % 2 == 0 else groups[::-1]
                for g in order:
                    demo, size, _scale = g
                    jobs = [c for c in cases if c.group == g]
                    jobs = jobs if r % 2 == 0 else jobs[::-1]
                    exe = exes.get(demo)
                    tutor = [run_tutor(exe, size, env, frames)] if exe else []
                    for c in jobs:
                        rows[c.name].app.append(workers[g].run(c, frames))
                    if exe:  # the tutor before and after its cases: their mean
                        tutor.append(run_tutor(exe, size, env, frames))
                        mean = {k: statistics.mean(t[k] for t in tutor)
                                for k in ("wall_ms", "cpu_ms", "x_ms")}
                        mean["view"] = tutor[0]["view"]
                        for c in jobs:
                            rows[c.name].tutor.append(mean)
                result["load"].append(_load())
        result["rows"] = [row.summary() for row in rows.values()]
        if starts:
            result["start"] = measure_starts(exes, env, starts, say)
    finally:
        server.close()
        tmp.cleanup()
    return result


def measure_starts(exes: dict[str, Path], env: dict[str, str], pairs: int, say=print) -> dict:
    """Each demo's start against its tutor's, in pairs, the order alternating; medians."""
    out = {}
    size = SIZES[0][0]
    for demo in TUTORS:
        app_start(demo, size, env)  # untimed: byte-compiles the modules, warms the caches
        if exes.get(demo):
            tutor_start(exes[demo], size, env)
        app_runs, tutor_runs = [], []
        exe = exes.get(demo)
        for k in range(pairs):
            runs = [("app", demo)] + ([("tutor", exe)] if exe else [])
            for who, what in (runs if k % 2 == 0 else runs[::-1]):
                if who == "app":
                    app_runs.append(app_start(what, size, env))
                else:
                    tutor_runs.append(tutor_start(what, size, env))
        entry = {f"app_{k}": statistics.median(r[k] for r in app_runs) for k in ("wall", "cpu")}
        entry["app_wall_runs"] = [r["wall"] for r in app_runs]
        entry["pairs"] = pairs
        if tutor_runs:
            entry.update({f"tutor_{k}": statistics.median(r[k] for r in tutor_runs)
                          for k in ("wall", "cpu")})
            ratios = [a["wall"] / t["wall"] for a, t in zip(app_runs, tutor_runs)]
            entry["ratio_wall"] = statistics.median(ratios)
            entry["spread_wall"] = ratio_spread(ratios)
        say(f"  start {demo}: app {entry['app_wall']:.2f} s"
            + (f", tutor {entry['tutor_wall']:.2f} s" if tutor_runs else ""))
        out[demo] = entry
    return out


def main(argv: list[str] | None = None) -> int:
    """``--worker`` (the window's process), or this part alone: prints the result as JSON."""
    p = argparse.ArgumentParser(prog="python -m pv112demo.bench_real")
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--demo", default="material")
    p.add_argument("--size", default="1280x720")
    p.add_argument("--ui-scale", type=float, default=1.0)
    p.add_argument("--tutors", type=Path, default=None)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--starts", type=int, default=3)
    p.add_argument("--frames", type=int, default=FRAMES)
    p.add_argument("--quick", action="store_true")
    args = p.parse_args(argv)
    w, h = (int(v) for v in args.size.split("x"))
    if args.worker:
        return worker_main(args.demo, (w, h), args.ui_scale)
    result = measure(all_cases(args.quick), args.tutors, args.rounds, args.starts, args.frames)
    print(json.dumps(result, indent=1, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
