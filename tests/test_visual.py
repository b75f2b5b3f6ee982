"""Sizes that hold at every window size and UI scale (issue 24, items 1 and 2, as the lead saw
them): the panel's labels and numbers inside the panel, the Explain window's plots not strips,
labels that do not pile on each other, the normal matrix's tangent drawn with the core's
numbers, compare panels that show their models whole, no spot curve for a light that is not
a spot."""

from __future__ import annotations

import numpy as np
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


# --- the Explain window's plots ---------------------------------------------------------------


def explain_app(app_factory, size, scale, lang="en"):
    from pv112demo.lessons import load_lesson

    steps = {s.name: str(k + 1) for k, s in enumerate(load_lesson("pv112-05").steps)}
    return app_factory("--lesson", "pv112-05", "--step", steps["12-vektor-odrazu"],
                       "--ui-scale", scale, "--lang", lang, size=size)


def scrolled_plots(app) -> dict:
    """Each plot as it is when the Explain window, scrolled down by the mouse wheel a step at
    a time, first shows it whole below its title bar (the plots that never do are missing)."""
    from pv112demo.ui.layout import Rect

    text = app.state.frame.rects["explain.rows"]
    app.on_mouse_position_event(text.x + 10, text.y - 5, 0, 0)  # over the term switches
    render(app)
    seen = {}
    for _ in range(40):
        rects = app.state.frame.rects
        w = rects["window.explain"]
        title = app.state.frame.sizes.panel * 1.2
        body = Rect(w.x, w.y + title, w.w, w.h - title)
        for key, r in plots(rects).items():
            if key not in seen and r.inside(body):
                seen[key] = r
        app.on_mouse_scroll_event(0, -0.5)
        render(app, 2)
    return seen


def plots(rects) -> dict:
    return {k.removeprefix("explain.plot."): r for k, r in rects.items()
            if k.startswith("explain.plot.") and not k.endswith(".note")}


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("scale", SCALES)
def test_the_falloff_plots_keep_their_least_size(app_factory, size, scale):
    # At 1280x720, UI scale 2 they were strips 145 x 110 px beside the text, their ticks on
    # each other: now each keeps CURVE_LINES x CURVE_EMS of its text, the window scrolls.
    from pv112demo.ui.explain_panel import CURVE_EMS, CURVE_LINES, PLOT_TEXT

    app = explain_app(app_factory, size, scale)
    render(app)
    text = app.state.frame.rects["explain.rows"]
    assert text.h >= 4 * app.state.frame.sizes.panel, text  # the explanation keeps lines too
    font = PLOT_TEXT * app.state.frame.sizes.panel
    drawn = scrolled_plots(app)
    assert set(drawn) == {"attenuation", "specular", "lambert"}, drawn  # a point light
    for key, r in drawn.items():
        assert r.h >= CURVE_LINES * font - 1 and r.h >= 90, (key, r, font)
        assert r.w >= CURVE_EMS * font - 1 and r.w >= 150, (key, r, font)
    boxes = list(plots(app.state.frame.rects).values())
    for k, a in enumerate(boxes):  # side by side or one below the other, never on each other
        for b in boxes[k + 1:]:
            assert (a.x + a.w <= b.x + 0.5 or b.x + b.w <= a.x + 0.5
                    or a.y + a.h <= b.y + 0.5 or b.y + b.h <= a.y + 0.5), (a, b)


def test_a_spot_curve_only_for_a_spot(app_factory):
    # The step's light is a point light: its spot factor is 1 everywhere, said in a line, not
    # drawn as a flat curve; made a spot, the curve is drawn.
    from pv112demo.ui.plots import curves

    app = explain_app(app_factory, (1920, 1080), "1")
    render(app)
    rects = app.state.frame.rects
    assert "spot" not in plots(rects) and "explain.plot.spot.note" in rects
    st = app.state
    assert not st.scene.lights[st.current_light()].is_spot
    assert not {c.key: c for c in curves(st.scene, st.current_light())}["spot"].applies
    st.scene.lights[st.current_light()].spot_cutoff = 30.0
    st.changed()
    render(app)
    assert "spot" in plots(app.state.frame.rects)
    assert "explain.plot.spot.note" not in app.state.frame.rects


# --- step 05: the tangent argument -------------------------------------------------------------


def overlapping(boxes: dict) -> list:
    names = list(boxes)
    return [(a, b) for k, a in enumerate(names) for b in names[k + 1:]
            if boxes[a].x < boxes[b].x + boxes[b].w and boxes[b].x < boxes[a].x + boxes[a].w
            and boxes[a].y < boxes[b].y + boxes[b].h and boxes[b].y < boxes[a].y + boxes[a].h]


def test_the_tangent_arguments_numbers_are_the_cores():
    # Computed here from the core's matrices directly: M's 3x3 and normals.normal_matrix.
    from pv112demo.normals import normal_matrix
    from pv112demo.scene import Model
    from pv112demo.tangent_proof import tangent_proof
    from pv112demo.transforms import model_matrix

    for scale, orientation in (((2.0, 0.5, 1.0), (1.0, 0.0, 0.0, 0.0)),
                               ((3.0, 1.0, 0.25), (0.8, 0.2, 0.5, 0.2))):
        model = Model(scale=scale, orientation=orientation, translation=(1.0, -2.0, 0.5))
        m = model_matrix(model)
        t, n = np.array([-1.0, 1.0, 0.0]) / 2 ** 0.5, np.array([1.0, 1.0, 0.0]) / 2 ** 0.5
        p = tangent_proof(model)
        assert p.t_dot_n == pytest.approx(0.0, abs=1e-15)
        assert p.mt_dot_mn == pytest.approx((m[:3, :3] @ t) @ (m[:3, :3] @ n), abs=1e-12)
        assert abs(p.mt_dot_mn) > 0.1  # a non-uniform scale: M n leaves the surface
        assert p.mt_dot_nn == pytest.approx((m[:3, :3] @ t) @ (normal_matrix(m) @ n), abs=1e-12)
        assert abs(p.mt_dot_nn) < 1e-12  # the inverse transpose keeps it perpendicular
    uniform = tangent_proof(Model(scale=(2.0, 2.0, 2.0)))
    assert abs(uniform.mt_dot_mn) < 1e-12  # a uniform scale: M itself is right too


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("scale", SCALES)
def test_step_05_draws_the_cores_dot_products(app_factory, size, scale):
    from pv112demo.lessons import load_lesson
    from pv112demo.tangent_proof import angle_deg, number, tangent_proof

    steps = {s.name: str(k + 1) for k, s in enumerate(load_lesson("pv112-05").steps)}
    app = app_factory("--lesson", "pv112-05", "--step", steps["05-normalova-matice"],
                      "--ui-scale", scale, size=size)
    render(app)
    st = app.state
    compare = st.comparison.compare
    assert compare is not None and compare.path == "model.normal_matrix"
    for k, variant in enumerate(st.comparison.variants(st)):
        drawn = st.frame.texts[f"tangent.view{k}"]
        p = tangent_proof(variant.scene.model)  # the panel's own scene's M
        assert drawn[1] == (f"M t · M n = {number(p.mt_dot_mn)}  "
                            f"({angle_deg(p.mt, p.mn):.1f}°)"), drawn
        assert drawn[2] == "M t · (M^-1)^T n = 0.000  (90.0°)", drawn
        assert number(p.mt_dot_mn) != "0.000"
        rects = st.frame.rects
        box, view = rects[f"tangent.view{k}"], rects[f"view.view{k}"]
        assert box.inside(view), (box, view)
        labels = {name: r for name, r in rects.items() if name.startswith(f"tangent.view{k}.")}
        assert len(labels) == 5, labels  # t, n, M t, M n, (M^-1)^T n
        assert all(r.inside(box) for r in labels.values()), (box, labels)
        if size == (1920, 1080):  # room enough: no label on another
            assert not overlapping(labels), overlapping(labels)
            assert min(r.h for r in labels.values()) >= 18, labels  # readable from the hall


# --- the probe's labels ------------------------------------------------------------------------


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("scale", SCALES)
def test_probe_labels_lie_apart_and_off_the_arrows(app_factory, size, scale):
    # At 1280x720, UI scale 2 "L0" was drawn on "N" and "40.4°" on "7.3°" and their arcs:
    # the overlay's spacing assumed 14 px text.
    from pv112demo.ui.explain_panel import crosses

    app = explain_app(app_factory, size, scale)
    render(app)
    rects = app.state.frame.rects
    for kind in ("screen", "world"):
        labels = {k: r for k, r in rects.items() if k.startswith(f"probe.{kind}.label.")}
        assert len(labels) >= 4, labels  # N, L0, R0 and the angles
        assert not overlapping(labels), (kind, overlapping(labels))
        view = rects[f"view.{kind}"]
        title = rects[f"overlay.{kind}.title"]
        assert all(r.inside(view) for r in labels.values()), (kind, view, labels)
        assert not overlapping({"title": title, **labels}), (kind, overlapping(labels))
        if kind == "screen":  # room enough there: no label on an arrow's shaft
            shafts = [(np.array([r.x, r.y]), np.array([r.x + r.w, r.y + r.h]))
                      for k, r in rects.items() if k.startswith("probe.screen.line.")]
            assert shafts
            assert sum(crosses(r, a, b) for r in labels.values() for a, b in shafts) <= 1


# --- compare panels show their models whole ------------------------------------------------------


def projected_bounds(scene, w: float, h: float) -> tuple[float, float, float, float]:
    """The model's vertices as the panel's camera projects them: x0, y0, x1, y1 in pixels."""
    from pv112demo.gpu.views import screen_camera
    from pv112demo.meshes import mesh_for_model
    from pv112demo.transforms import model_matrix

    mesh = mesh_for_model(scene.model, scene.shading.mode)
    view, proj = screen_camera(scene, w / h)
    v = np.c_[mesh.vertices, np.ones(len(mesh.vertices))] @ (proj @ view
                                                           @ model_matrix(scene.model)).T
    ndc = v[:, :2] / v[:, 3:4]
    x, y = (ndc[:, 0] + 1) / 2 * w, (1 - ndc[:, 1]) / 2 * h
    return float(x.min()), float(y.min()), float(x.max()), float(y.max())


@pytest.mark.parametrize("size,scale", [((1280, 720), "2"), ((1920, 1080), "1")])
def test_compare_panels_show_their_models_whole(app_factory, size, scale):
    # Step 09's teapot (four panels, each 2:3) had its spout and handle cut at every size.
    # A floor (step 17's plane) is meant to run past the panel's edges.
    from pv112demo.lessons import load_lesson

    cut = []
    for k, step in enumerate(load_lesson("pv112-05").steps):
        if step.compare is None or step.scene.model.shape == "plane":
            continue
        app = app_factory("--lesson", "pv112-05", "--step", str(k + 1), "--ui-scale", scale,
                          size=size)
        st = app.state
        assert st.layout == "compare", step.name
        for j, variant in enumerate(st.comparison.variants(st)):
            r = st.frame.rects[f"view.view{j}"]
            x0, y0, x1, y1 = projected_bounds(variant.scene, r.w, r.h)
            if x0 < 0 or y0 < 0 or x1 > r.w or y1 > r.h:
                cut.append((step.name, j, round(x0), round(y0), round(x1), round(y1), r))
    assert not cut, cut


def test_the_material_tables_numbers_wrap_rather_than_shrink(app_factory):
    # At 1280x720 the 19 cells' lines ("Ks 0.992157 0.941176 0.807843") were shrunk to an
    # 11 px font; wrapped between their numbers they keep TABLE_LEAST of the interface's 16.
    from pv112demo.materials import table_numbers
    from pv112demo.ui.views import TABLE_LEAST

    for size, least in (((1280, 720), 16 * TABLE_LEAST - 0.5), ((1920, 1080), 15.5)):
        app = app_factory("--lesson", "pv112-05", "--step", "29", "--lang", "cs", size=size)
        st = app.state
        compare = st.comparison.compare
        assert compare is not None and compare.path == "material.preset"
        for k in range(len(st.comparison.variants(st))):
            strip = st.frame.rects[f"overlay.view{k}.title"]
            lines = st.frame.texts[f"overlay.view{k}.title"]
            font = (strip.h - 8.0) / len(lines)  # the strip's padding: 4 px each side
            assert font >= least, (size, k, font, lines)
            assert strip.inside(st.frame.rects[f"view.view{k}"]), (size, k)
            m = st.comparison.variants(st)[k].scene.material  # every number whole, only wrapped
            assert " ".join(lines[1:]).split() == table_numbers(
                m.ambient, m.diffuse, m.specular, m.shininess).split(), lines


@pytest.mark.parametrize("size", SIZES)
def test_world_view_labels_at_the_panels_size(app_factory, size):
    # "L0", "eye", "center" were 13 px by the view's height alone (8 px capitals at 1280x720):
    # now at least the panel's text size (the per-element "panel" scale), at most a twelfth
    # of the view's height.
    from pv112demo.gpu.labels import measure
    from pv112demo.gpu.views import LABEL_MOST

    app = app_factory("--lesson", "pv112-05", "--step", "1", size=size)
    st = app.state
    view = st.frame.rects["view.world"]
    placed = app.views.world_renderer.placed_labels()
    assert placed, "no labels in the world view"
    want = min(round(st.frame.sizes.panel), round(view.h * LABEL_MOST))
    assert want >= 15, (want, st.frame.sizes.panel, view)
    least = measure("eye", want)[1]  # a line's height at that size
    assert min(p.h for p in placed) >= least - 0.5, ([p.h for p in placed], least)
