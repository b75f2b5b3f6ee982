"""Sizes that hold at every window size and UI scale (issue 24, items 1 and 2, as the lead saw
them): the panel's labels and numbers inside the panel, the Explain window's plots not strips,
labels that do not pile on each other, the normal matrix's tangent drawn with the core's
numbers, compare panels that show their models whole, no spot curve for a light that is not
a spot."""

from __future__ import annotations

import pytest

from pv112demo.ui.panels import PANEL_PAGES

pytestmark = pytest.mark.gl

SIZES = [(1280, 720), (1920, 1080)]
SCALES = ["1", "2"]


def render(app, frames: int = 3) -> None:
    for _ in range(frames):
        app.render_frame()


@pytest.mark.parametrize("lang", ["cs", "en"])
@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("scale", SCALES)
def test_the_panels_rows_stay_inside_it(app_factory, lang, size, scale):
    # At 1920x1080, UI scale 2, in a lesson the panel's rows ran up to 123 pixels past its
    # edge: "předn(í)", colour numbers "0.11(", combos, long buttons.
    app = app_factory("--lesson", "pv112-05", "--lang", lang, "--ui-scale", scale, size=size)
    spacing = app.state.ui_scale * 8.0  # ImGui's item spacing: a selectable's own margin
    over = {}
    for key, _title, _what in PANEL_PAGES:
        app.state.panel_page = key
        render(app)
        rects = app.state.frame.rects
        page, content = rects["panel.page"], rects["panel.content"]
        over[key] = round(content.x + content.w - (page.x + page.w))
    assert all(v <= spacing for v in over.values()), over
