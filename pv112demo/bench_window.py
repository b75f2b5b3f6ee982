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
