"""The window's canvas: what it repaints, and that repainting only that loses nothing."""

from __future__ import annotations

import numpy as np
import pytest
from imgui_bundle import imgui
from test_app import center, drag, press, settle

from pv112demo.ui import gestures
from pv112demo.ui.backend.canvas import MAX_RECTS, Canvas, merge

pytestmark = pytest.mark.gl


def full_repaint(app) -> np.ndarray:
    """The last frame's draw data painted whole on a fresh canvas."""
    fresh = Canvas(app.ctx, app.gui)
    try:
        stats = fresh.draw(imgui.get_draw_data(), tuple(app.fills))
        assert stats.full
        return fresh.read()
    finally:
        fresh.release()


def same_as_full_repaint(app) -> None:
    shown = app.read_window()
    whole = full_repaint(app)
    diff = np.abs(shown.astype(int) - whole.astype(int)).max(axis=2)
    ys, xs = np.nonzero(diff)
    assert not len(ys), (f"{len(ys)} stale pixels, e.g. at x={xs[0]}, y={ys[0]} (repainted "
                         f"{app.canvas.stats.rects})")


def hover(app, x: float, y: float) -> None:
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()


@pytest.mark.parametrize("demo", ["material", "position"])
def test_partial_repaints_equal_a_full_repaint(app_factory, demo):  # noqa: F811
    app = app_factory("--demo", demo)
    st = app.state
    cells = [k for k in st.frame.rects if "[" in k and not k.startswith("panel")]
    panel = [k for k in st.frame.rects if k.startswith(("panel.", "tab."))]
    # Hover numbers (tooltips come and go), the panel's widgets, then back and forth.
    for key in cells[::4] + panel[::2] + cells[1::5]:
        hover(app, *center(st.frame.rects[key]))
        same_as_full_repaint(app)
    # A drag: the value, the held colour, the description line and both views change.
    x, y = center(st.frame.rects["lights[0].position[0]"])
    drag(app, x, y, x, y - 7, steps=3)
    same_as_full_repaint(app)
    # A right-click menu over the views, then gone again.
    sx, sy = center(st.frame.rects["view.screen"])
    app.on_mouse_position_event(sx, sy, 0, 0)
    app.render_frame()
    app.on_mouse_press_event(sx, sy, 2)
    app.render_frame()
    app.on_mouse_release_event(sx, sy, 2)
    app.render_frame()
    same_as_full_repaint(app)
    app.on_mouse_position_event(2, 2, 0, 0)  # a click beside every window closes the menu
    app.render_frame()
    app.on_mouse_press_event(2, 2, 1)
    app.render_frame()
    app.on_mouse_release_event(2, 2, 1)
    app.render_frame()
    same_as_full_repaint(app)
    if demo == "material":
        press(app, app.keys.S)  # another page: the command window's text changes length
        same_as_full_repaint(app)
    press(app, app.keys.P)  # the panel goes: its pixels must not stay behind
    same_as_full_repaint(app)


def test_what_a_frame_repaints(app_factory):  # noqa: F811
    app = app_factory("--demo", "material")
    settle(app)
    st = app.state
    w, h = app.canvas.size
    app.render_frame()  # nothing changed: nothing repainted, the canvas is only presented
    assert app.canvas.stats.rects == [] and app.canvas.stats.draw_calls == 0
    x, y = center(st.frame.rects["material.diffuse[1]"])
    hover(app, x, y)  # a number turns light green (its tooltip waits: tooltips are delayed)
    assert 0 < app.canvas.stats.pixels < 0.1 * w * h
    screen, world = (st.frame.rects[f"view.{v}"] for v in ("screen", "world"))
    for r in app.canvas.stats.rects:  # the views were not repainted
        for v in (screen, world):
            assert r[2] <= v.x or r[0] >= v.x + v.w or r[3] <= v.y or r[1] >= v.y + v.h
    gestures.rotate_model(st, 5, 0)  # the scene changed: both views are repainted
    app.render_frame()
    covered = np.zeros((h, w), bool)
    for x0, y0, x1, y1 in app.canvas.stats.rects:
        covered[y0:y1, x0:x1] = True
    for v in (screen, world):
        assert covered[int(v.y):int(v.y + v.h), int(v.x):int(v.x + v.w)].all()
    assert len(app.canvas.stats.rects) <= MAX_RECTS


def test_merge_covers_every_rectangle_with_a_few_disjoint_ones():
    rng = np.random.default_rng(3)
    size = (640, 480)
    for _ in range(200):
        rects = []
        for _ in range(int(rng.integers(1, 12))):
            x0, y0 = int(rng.integers(0, 600)), int(rng.integers(0, 440))
            rects.append((x0, y0, x0 + int(rng.integers(1, 120)), y0 + int(rng.integers(1, 60))))
        out = merge(rects, size)
        assert 1 <= len(out) <= MAX_RECTS
        want = np.zeros(size[::-1], int)
        for x0, y0, x1, y1 in rects:
            want[y0:min(y1, 480), x0:min(x1, 640)] = 1
        got = np.zeros(size[::-1], int)
        for x0, y0, x1, y1 in out:
            got[y0:y1, x0:x1] += 1
        assert (got[want == 1] == 1).all(), "every damaged pixel exactly once"
        assert got.max() == 1, "no pixel painted twice"


# --- the window's own picture: drawn straight in, or through a texture of its own -----------


def _window_in(app_factory, monkeypatch, direct: bool | None, *argv: str):
    from pv112demo.ui.app import TutorApp

    monkeypatch.setattr(TutorApp, "draw_direct", direct)
    app = app_factory(*argv)
    assert app.canvas.direct == bool(direct) and app.views.direct == bool(direct)
    return app


def _frames(app, moves: int = 3) -> list[np.ndarray]:
    """The window at start, after a rotation and a number drag, and after a hover."""
    st = app.state
    shots = [app.read_window()]
    gestures.rotate_model(st, 25, 10)
    app.render_frame()
    settle(app)
    shots.append(app.read_window())
    x, y = center(st.frame.rects["lights[0].position[0]"])
    drag(app, x, y, x, y - 9, steps=moves)
    settle(app)
    shots.append(app.read_window())
    views = sorted(k for k in st.frame.rects if k.startswith("view."))
    hover(app, *center(st.frame.rects[views[-1]]))
    settle(app)
    shots.append(app.read_window())
    return shots


@pytest.mark.parametrize("argv", [("--demo", "material"), ("--demo", "position"),
                                  ("--demo", "material", "--compare",
                                   "material.shininess=8,64,128")])
def test_views_painted_straight_into_the_window(app_factory, monkeypatch, argv):  # noqa: F811
    """A software rasterizer's real window draws into its own picture, its views rendered
    into their rectangles (the offscreen window here, made to): the picture through a texture
    but where the rasterizer rounds differently at another place in the window (an edge pixel
    by 1/255, a label's glyph falling exactly between two texels)."""
    offscreen = _window_in(app_factory, monkeypatch, None, *argv)  # the references' way
    assert not offscreen.canvas.direct and offscreen.presenter is None
    texture = _frames(offscreen)
    app = _window_in(app_factory, monkeypatch, True, *argv)
    painted = _frames(app)
    for k, (a, b) in enumerate(zip(texture, painted)):
        diff = np.abs(a.astype(int) - b.astype(int)).max(axis=2)
        assert (diff > 3).mean() < 0.002, f"frame {k}: {(diff > 3).mean():.2%} pixels differ"
        assert (diff > 0).mean() < 0.003, f"frame {k}: {(diff > 0).mean():.2%} pixels differ"
    # nothing over a view changed while hovering it: it was not drawn again
    renders, repairs = dict(app.views.renders), dict(app.views.repairs)
    views = sorted(k for k in app.state.frame.rects if k.startswith("view."))
    hover(app, *center(app.state.frame.rects[views[0]]))
    settle(app)
    assert app.views.renders == renders and app.views.repairs == repairs
    # its pixels, wanted (a screenshot, the probe), come from its own target
    name = views[0].removeprefix("view.")
    assert app.views.targets[name].size == app.views.offscreen(name).size
    shot = app.views.targets[name].read()
    r = app.state.frame.rects[views[0]]
    window = app.read_window()[int(r.y):int(r.y + r.h), int(r.x):int(r.x + r.w)]
    differ = np.abs(shot.astype(int) - window.astype(int)).max(axis=2) > 3
    assert differ.mean() < 0.05  # the view's title strip and probe button lie over it


def test_the_probe_reads_a_view_drawn_straight_into_the_window(app_factory, monkeypatch):  # noqa: F811
    app = _window_in(app_factory, monkeypatch, True, "--demo", "material")
    st = app.state
    r = st.frame.rects["view.screen"]
    x, y = r.x + r.w / 2 - 0.25 * r.h, r.y + r.h * 0.5  # on the torus' left rim
    press(app, app.keys.I)
    # the window's pixel before the click: once probed, the point's marker and vectors are
    # drawn over it
    window = app.read_window()[int(y), int(x), :3].astype(int)
    drag(app, x, y, x, y)  # a click
    ex = app.probe.explanation
    assert ex is not None and ex.hit
    assert ex.pixel == (int(x - r.x), int(y - r.y))
    # the colour the probe says was drawn is the window's own pixel there, within rounding
    assert np.abs(np.asarray(ex.drawn) - window).max() <= 1
    assert np.abs(ex.drawn - ex.color[:3] * 255).max() <= 1.0


def test_vertices_that_are_not_numbers_decide_no_damage():
    # Found by the window monkey: a widget laid out from a NaN size gave NaN vertices, and the
    # canvas's damage box raised "cannot convert float NaN to integer" out of the frame.
    from pv112demo.ui.backend.canvas import _Frame

    frame = _Frame(0.0, 0.0, 1.0, 1.0, 100, 50)
    nan = float("nan")
    assert frame.box(np.array([nan, nan]), np.array([1.0, nan])) is None
    assert frame.box(np.array([10.0, nan, 20.0]), np.array([5.0, 7.0, nan])) == (9, 4, 11, 6)
    assert frame.box(np.array([10.0, 20.0]), np.array([5.0, 6.0])) == (9, 4, 21, 7)
