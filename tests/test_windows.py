"""The window's table of windows (ui/windows.py): every rectangle a layout makes has its window."""

from __future__ import annotations

import pytest

from pv112demo.compare import parse_compare
from pv112demo.scene import load_scene
from pv112demo.ui.state import AppState
from pv112demo.ui.windows import LAYOUTS, WINDOWS, Pane


def states():
    for demo, path in (("material", "assets/scenes/light_material.toml"),
                       ("position", "assets/scenes/light_position.toml")):
        for probe in (False, True):
            for panel in (False, True):
                st = AppState.create(load_scene(path), demo)
                st.probe.on, st.show_panel = probe, panel
                yield st
    for values in ("8,64", "1,2,4,8,16,32"):
        st = AppState.create(load_scene("assets/scenes/light_material.toml"), "material")
        st.comparison.set(st, parse_compare(f"material.shininess={values}"))
        yield st
    for probe in (False, True):  # the modern form: its code below the screen view, probing
        st = AppState.create(load_scene("assets/scenes/light_material.toml"), "material")
        st.lab.code = "modern"
        st.probe.on = probe
        yield st
    for probe in (False, True):  # the shader lab
        for panel in (False, True):
            st = AppState.create(load_scene("assets/scenes/light_material.toml"), "material")
            assert st.lab.open_named(st, "03-phong")
            st.probe.on, st.show_panel = probe, panel
            yield st


def test_every_layout_is_in_the_table():
    assert {st.layout for st in states()} <= LAYOUTS.keys()


@pytest.mark.parametrize("size", [(1280, 720), (1920, 1080), (640, 480)])
def test_every_rectangle_of_every_layout_is_drawn_by_one_window(size):
    seen = set()
    for st in states():
        rects = LAYOUTS[st.layout](st, *size)
        for name in rects:
            panes = [p.name for p in WINDOWS if p.matches(name)]
            assert len(panes) == 1, (st.layout, name, panes)
        seen |= rects.keys()
    # the table has no row that no layout uses
    assert all(any(p.matches(n) for n in seen) for p in WINDOWS), seen


def test_a_pattern_matches_numbered_names_only():
    pane = Pane("view*", "", lambda host, name, title: None, view=True)
    assert pane.matches("view0") and pane.matches("view12")
    assert not pane.matches("view") and not pane.matches("view.screen")
    assert not pane.matches("viewer") and not Pane("panel", "", pane.draw).matches("panels")


@pytest.mark.parametrize("size", [(1280, 720), (1920, 1080), (640, 480)])
def test_no_two_windows_of_a_layout_overlap(size):
    """A window under another shows through where the one above has no background (a view's
    picture under the Explain window, once)."""
    for st in states():
        rects = LAYOUTS[st.layout](st, *size)
        names = sorted(rects)
        for k, a in enumerate(names):
            for b in names[k + 1:]:
                ra, rb = rects[a], rects[b]
                overlap_w = min(ra.x + ra.w, rb.x + rb.w) - max(ra.x, rb.x)
                overlap_h = min(ra.y + ra.h, rb.y + rb.h) - max(ra.y, rb.y)
                assert overlap_w <= 0.5 or overlap_h <= 0.5, (st.layout, size, a, b)
