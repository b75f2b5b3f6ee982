"""The whole window's frames, measured against the floor in the same interleaved rounds.

Part of ``python -m pv112demo.bench`` (:mod:`pv112demo.bench`). The window is the real app in
an offscreen (EGL) window, driven by synthetic mouse events as a user drives it:

* *floor*: what any program showing the two cached views must do: clear, composite the two
  view textures (opaque quads, as the window composites them), present;
* *views*: the two views' own render times (the screen view and the world view, re-rendered);
* *UI*: the mouse moves over the command window's numbers and the panel's widgets (hover
  colours and tooltips change; the views are cached);
* *drag*: a command-window number held and dragged one pixel: the value, the text, the panel
  and both views change.

Every frame ends with the GPU finished (``ctx.finish()``; headless, presenting is the copy to
the window's framebuffer, with no swap). The breakdown comes from the same frames drawn with
the GPU finished after each phase (views, ImGui's vertex build, the canvas's draw, present).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass
from itertools import zip_longest

from imgui_bundle import imgui

from pv112demo.gpu.views import render_screen_view
from pv112demo.timing import Timing, interleaved, paired_ratio
from pv112demo.ui.app import SETTLE_FRAMES, FramePhases, TutorApp
from pv112demo.ui.backend.canvas import CLEAR_COLOR

#: The window sizes and UI scales measured: the laptop and the projector case.
CASES = (((1280, 720), 1.0), ((1920, 1080), 2.0))
#: The number dragged in the drag frames (both demos show it).
DRAG_CELL = "lights[0].position[0]"


@dataclass
class WindowResult:
    """One demo at one size and UI scale."""

    demo: str
    size: tuple[int, int]
    ui_scale: float
    times: dict[str, Timing]
    phases: dict[str, dict[str, float]]   # "ui" / "drag" -> phase -> median ms
    damage: dict[str, float]               # "ui" / "drag" -> median repainted fraction

    def ui_over_floor(self, cpu: bool = True) -> float:
        """A UI-only frame over the floor, median per round (the target: at most 1.5)."""
        ui, floor = self.times["ui"], self.times["floor"]
        return paired_ratio(ui.cpu_timing(), floor.cpu_timing()) if cpu else \
            paired_ratio(ui, floor)

    def drag_over_budget(self, cpu: bool = True) -> float:
        """A drag frame over (a UI-only frame + the views' own render times), per round."""
        t = self.times
        pick = (lambda name: t[name].cpu) if cpu else (lambda name: t[name].samples)
        ratios = [d / (u + v) for d, u, v in zip(pick("drag"), pick("ui"), pick("views"))
                  if u + v > 0]
        return statistics.median(ratios) if ratios else float("nan")

    def as_dict(self) -> dict:
        """For bench_results.json."""
        return {"demo": self.demo, "size": list(self.size), "ui_scale": self.ui_scale,
                **{f"{k}_ms": t.ms for k, t in self.times.items()},
                **{f"{k}_cpu_ms": t.cpu_ms for k, t in self.times.items()},
                **{f"{k}_spread": t.spread for k, t in self.times.items()},
                "ui_over_floor": self.ui_over_floor(), "drag_over_budget":
                self.drag_over_budget(), "ui_over_floor_wall": self.ui_over_floor(cpu=False),
                "drag_over_budget_wall": self.drag_over_budget(cpu=False),
                "phases_ms": self.phases, "damage_fraction": self.damage}


class _Driver:
    """Drives one app: the frames the benchmark times."""

    def __init__(self, app: TutorApp) -> None:
        self.app = app
        self.ctx = app.ctx
        for _ in range(SETTLE_FRAMES):
            app.render_frame()
        rects = app.state.frame.rects
        # Hover targets, visited in turn: the command window's numbers and the panel's tabs
        # (their rectangles), and the panel's widgets, which record none: a column of points
        # down the panel, a widget's height apart, where its sliders and fields are.
        keys = [k for k in rects if not k.startswith(("view.", "window."))]
        cells = [(r.x + r.w / 2, r.y + r.h / 2) for r in (rects[k] for k in keys[::3])]
        panel = rects["window.panel"]
        step = imgui.get_frame_height_with_spacing()
        tabs_end = max((r.y + r.h for k, r in rects.items() if k.startswith("tab.")),
                       default=panel.y)
        rows = int((panel.y + panel.h - tabs_end) // step)
        column = [(panel.x + 0.7 * panel.w, tabs_end + (i + 0.5) * step) for i in range(rows)]
        self.points = [p for pair in zip_longest(cells, column) for p in pair if p is not None]
        self.k = 0
        cell = rects[DRAG_CELL]
        self.cell = (cell.x + cell.w / 2, cell.y + cell.h / 2)
        self.up = True
        self.phases: dict[str, list[FramePhases]] = {"ui": [], "drag": []}
        self.damage: dict[str, list[float]] = {"ui": [], "drag": []}

    def _current(self) -> None:
        """This app's GL and ImGui contexts current (two apps take turns)."""
        self.ctx.__enter__()
        imgui.set_current_context(self.app.contexts.imgui)

    def _record(self, what: str) -> None:
        app = self.app
        self.phases[what].append(app.last_phases)
        w, h = app.canvas.size
        self.damage[what].append(app.canvas.stats.pixels / (w * h))

    def ui(self, sync: bool = False) -> None:
        """The mouse moves to the next widget; one frame."""
        app = self.app
        self._current()
        # The timed and the synchronized frames share the tour: both see every kind of move.
        x, y = self.points[self.k % len(self.points)]
        self.k += 1
        app.sync_phases = sync
        app.on_mouse_position_event(x, y, 0, 0)
        app.render_frame()
        self.ctx.finish()
        app.sync_phases = False
        if sync:
            self._record("ui")

    def drag(self, sync: bool = False) -> tuple[float, float]:
        """Press on the number, drag it a pixel, let go; the drag frame's (wall, CPU) seconds.

        The press and the release are frames of their own, untimed. The pixel is up and down
        in turn, so the number stays where it was.
        """
        app = self.app
        self._current()
        x, y = self.cell
        app.on_mouse_position_event(x, y, 0, 0)
        app.render_frame()
        app.on_mouse_press_event(x, y, 1)
        app.render_frame()
        self.ctx.finish()
        app.sync_phases = sync
        dy = -1 if self.up else 1
        self.up = not self.up
        start, start_cpu = time.perf_counter(), time.process_time()
        app.on_mouse_position_event(x, y + dy, 0, dy)
        app.render_frame()
        self.ctx.finish()
        elapsed = (time.perf_counter() - start, time.process_time() - start_cpu)
        app.sync_phases = False
        if sync:
            self._record("drag")
        app.on_mouse_release_event(x, y + dy, 1)
        # Half a second later by ImGui's clock: the next press is a new click, not a double
        # click (which would start typing into the number).
        app.render_frame(frame_time=0.5)
        self.ctx.finish()
        return elapsed

    def floor(self) -> None:
        """Clear, composite the two cached views, present: the least a frame can be."""
        app = self.app
        self._current()
        fbo = app.wnd.fbo
        fbo.use()
        fbo.clear(*CLEAR_COLOR)
        scale = app.wnd.pixel_ratio
        for name in ("screen", "world"):
            r = app.state.frame.rects[f"view.{name}"]
            rect = tuple(int(round(v * scale)) for v in (r.x, r.y, r.x + r.w, r.y + r.h))
            app.gui.draw_image(app.views.texture_ids[name], rect, fbo)
        self.ctx.finish()

    def views(self) -> None:
        """The two views' own render time (as a drag re-renders them)."""
        app = self.app
        self._current()
        cache, scene = app.views, app.state.scene
        render_screen_view(cache.renderer, scene, cache.offscreen("screen"))
        cache.world_renderer.render(cache.renderer, scene, cache.offscreen("world"),
                                    cache.screen_aspect())
        self.ctx.finish()


def _phases_ms(phases: list[FramePhases]) -> dict[str, float]:
    out = {name: statistics.median(getattr(p, name) for p in phases) * 1000.0
           for name in ("views", "build", "draw", "present")}
    out["total"] = statistics.median(p.total for p in phases) * 1000.0
    return out


def measure_window(demo: str, size: tuple[int, int], ui_scale: float, rounds: int,
                   make_app: Callable[[list[str], tuple[int, int]], TutorApp]) -> WindowResult:
    """Time the floor, the views, UI-only and drag frames of one demo, interleaved.

    Two windows of the demo take turns: one only ever hovers (its frames follow hover frames,
    as when a user moves the mouse about), the other only drags; both in the same rounds.
    """
    argv = ["--demo", demo, "--ui-scale", f"{ui_scale:g}"]
    hover_app, drag_app = make_app(argv, size), make_app(argv, size)
    try:
        hover, dragging = _Driver(hover_app), _Driver(drag_app)
        times = interleaved({"floor": hover.floor, "ui": hover.ui,
                             "ui_sync": lambda: hover.ui(sync=True), "views": dragging.views,
                             "drag": dragging.drag,
                             "drag_sync": lambda: dragging.drag(sync=True)}, rounds)
        phases = {"ui": _phases_ms(hover.phases["ui"]),
                  "drag": _phases_ms(dragging.phases["drag"])}
        damage = {"ui": statistics.median(hover.damage["ui"]),
                  "drag": statistics.median(dragging.damage["drag"])}
        return WindowResult(demo, size, ui_scale, times, phases, damage)
    finally:
        for app in (hover_app, drag_app):
            app.close()
            app.wnd.destroy()


def window_frames(rounds: int) -> list[WindowResult]:
    """Both demos at every case of :data:`CASES`."""
    from pv112demo.cli import headless_app

    return [measure_window(demo, size, scale, rounds, headless_app)
            for size, scale in CASES for demo in ("material", "position")]


# --- the shader lab (issue 25 item 4) ------------------------------------------------------------

#: The exercise the lab's frames show (its template: the student's picture differs, every
#: view has something to draw), and the reload loop's waits.
LAB_EXERCISE = "03-phong"
RELOADS = 7


def drag_one_pixel(app: TutorApp, x: float, y: float, dy: int) -> tuple[float, float]:
    """Press at (x, y), move ``dy`` pixels (the timed frame), release; (wall, CPU) seconds."""
    ctx = app.ctx
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()
    app.on_mouse_press_event(x, y, 1)
    app.render_frame()
    ctx.finish()
    start, start_cpu = time.perf_counter(), time.process_time()
    app.on_mouse_position_event(x, y + dy, 0, dy)
    app.render_frame()
    ctx.finish()
    elapsed = (time.perf_counter() - start, time.process_time() - start_cpu)
    app.on_mouse_release_event(x, y + dy, 1)
    app.render_frame(frame_time=0.5)  # the next press is a new click, not a double click
    ctx.finish()
    return elapsed


@dataclass
class LabResult:
    """The lab's drag frame against the tutor's, at one size and UI scale (CPU and wall)."""

    size: tuple[int, int]
    ui_scale: float
    times: dict[str, Timing]
    views_px: tuple[int, int]
    reload_s: list[float]

    def lab_over_tutor(self, cpu: bool = True) -> float:
        """The lab's drag frame over the tutor's, median per round (the target: at most 1.5)."""
        lab, tutor = self.times["lab_drag"], self.times["tutor_drag"]
        return paired_ratio(lab.cpu_timing(), tutor.cpu_timing()) if cpu else \
            paired_ratio(lab, tutor)

    def as_dict(self) -> dict:
        """For bench_results.json."""
        return {"size": list(self.size), "ui_scale": self.ui_scale,
                **{f"{k}_ms": t.ms for k, t in self.times.items()},
                **{f"{k}_cpu_ms": t.cpu_ms for k, t in self.times.items()},
                **{f"{k}_spread": t.spread for k, t in self.times.items()},
                "lab_over_tutor": self.lab_over_tutor(),
                "lab_over_tutor_wall": self.lab_over_tutor(cpu=False),
                "views_px": list(self.views_px), "reload_s": self.reload_s,
                "reload_median_s": statistics.median(self.reload_s) if self.reload_s
                else float("nan")}


def reload_latency(app: TutorApp, path, count: int = RELOADS) -> list[float]:
    """Seconds from a save by another program to the lab's views showing it.

    The save is a new file renamed over the student's (VS Code, vim); the window's loop runs
    as ``run_loop`` runs it (idle, wait until the next poll, a frame when something changed).
    """
    import os

    lab = app.rooms.lab
    out = []
    for k in range(count):
        text = path.read_text()
        factor = "0.5" if k % 2 == 0 else "0.75"
        marker = "\n// saved elsewhere " + factor + "\n"
        text = text.split("\n// saved elsewhere")[0].rstrip("\n") + marker
        tmp = path.with_name(path.name + ".swp")
        tmp.write_text(text.replace("max(dot(normN, L), 0.0)",
                                    f"max(dot(normN, L), 0.0) * {factor}", 1)
                       if "* 0." not in text else text)
        renders = lab.renders
        start = time.perf_counter()
        os.replace(tmp, path)
        deadline = start + 10.0
        while lab.renders == renders and time.perf_counter() < deadline:
            if not app.wants_frame():
                app.idle()
            if app.wants_frame():
                app.render_frame()
                app.ctx.finish()
            else:
                time.sleep(app.wait_seconds())
        out.append(time.perf_counter() - start)
        settle(app)  # the battery is graded in the pause after a reload, as a student pauses
    return out


def settle(app: TutorApp, seconds: float = 5.0) -> None:
    """Run the window's loop until nothing is due but the file's next look."""
    lab = app.rooms.lab
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        if not app.wants_frame():
            app.idle()
        if app.wants_frame():
            app.render_frame()
        elif lab._battery_due is None:
            return
        else:
            time.sleep(app.wait_seconds())


def measure_lab(size: tuple[int, int], ui_scale: float, rounds: int,
                make_app: Callable[[list[str], tuple[int, int]], TutorApp],
                folder) -> LabResult:
    """The lab's drag frame against the tutor's, interleaved; and the reload latency.

    The lab's: a number of the exercise's window dragged (the three views drawn again: the
    student's program and the core's reference); the tutor's: a command-window number (both
    views).
    """
    from pathlib import Path

    from pv112demo.lab.exercises import load_exercise

    path = Path(folder) / "student.frag"
    template = load_exercise(LAB_EXERCISE).templates["fragment"][1]
    path.write_text(template)
    scale = ["--ui-scale", f"{ui_scale:g}"]
    tutor_app = make_app(["--demo", "material", *scale], size)
    lab_app = make_app(["--lab", str(path), *scale], size)
    try:
        for app in (tutor_app, lab_app):
            for _ in range(SETTLE_FRAMES):
                app.render_frame()
        lab_app.rooms.lab.battery_delay = 0.0
        # the number scrolled into the exercise's window, as a student scrolls to it
        pane = lab_app.state.frame.rects["window.exercise"]
        for _ in range(40):
            r = lab_app.state.frame.rects[DRAG_CELL]
            if r.y + r.h < pane.y + pane.h - 4:
                break
            lab_app.on_mouse_position_event(pane.x + pane.w / 2, pane.y + pane.h / 2, 0, 0)
            lab_app.on_mouse_scroll_event(0.0, -1.0)
            for _ in range(2):
                lab_app.render_frame()
        cells = {}
        for name, app in (("tutor", tutor_app), ("lab", lab_app)):
            r = app.state.frame.rects[DRAG_CELL]
            cells[name] = (r.x + r.w / 2, r.y + r.h / 2)
        up = {"tutor": True, "lab": True}

        def drag(name: str, app: TutorApp):
            def frame() -> tuple[float, float]:
                app.ctx.__enter__()
                imgui.set_current_context(app.contexts.imgui)
                dy = -1 if up[name] else 1
                up[name] = not up[name]
                return drag_one_pixel(app, *cells[name], dy)
            return frame

        lab = lab_app.rooms.lab
        renders = lab.renders
        times = interleaved({"tutor_drag": drag("tutor", tutor_app),
                             "lab_drag": drag("lab", lab_app)}, rounds)
        assert lab.renders > renders, "the lab's drag frames drew no views"
        lab_app.ctx.__enter__()
        imgui.set_current_context(lab_app.contexts.imgui)
        settle(lab_app)
        reloads = reload_latency(lab_app, path)
        return LabResult(size, ui_scale, times, lab.size, reloads)
    finally:
        for app in (tutor_app, lab_app):
            app.close()
            app.wnd.destroy()


def lab_frames(rounds: int) -> list[LabResult]:
    """The lab against the tutor at every case of :data:`CASES`."""
    import tempfile

    from pv112demo.cli import headless_app

    with tempfile.TemporaryDirectory() as folder:
        return [measure_lab(size, scale, rounds, headless_app, folder) for size, scale in CASES]
