"""The explanation on screen: the curves against the core, the vectors, the Explain window."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from test_app import center, drag, press, settle

from pv112demo.explain import explain
from pv112demo.gpu import overlays
from pv112demo.gpu.probe import explain_pixels
from pv112demo.gpu.views import screen_camera
from pv112demo.scene import Camera, Light, LightModel, Material, Scene, Shading, load_scene
from pv112demo.shading import shade
from pv112demo.ui.explain_panel import view_overlay
from pv112demo.ui.plots import REFERENCE_SHININESS, SAMPLES, curves

ROOT = Path(__file__).resolve().parents[1]


def by_key(cs):
    return {c.key: c for c in cs}


# --- the curves are the core's factors ------------------------------------------------------


def lit_at(scene: Scene, points, normals):
    with np.errstate(under="ignore"):
        return shade(scene, np.asarray(points, float), np.asarray(normals, float))


@pytest.mark.parametrize("k", [(1.0, 0.0, 0.0), (0.5, 0.4, 0.0), (0.2, 0.3, 0.8),
                               (0.0, 0.0, 2.0)])
def test_attenuation_curve_is_the_core_at_distance_d(k):
    light = Light(position=(0.0, 0.0, 0.0, 1.0), attenuation=k)
    scene = Scene(lights=[light], camera=Camera(far=9.0))
    (c,) = [c for c in curves(scene, 0) if c.key == "attenuation"]
    assert len(c.x) == SAMPLES and c.x[0] == 0.0 and c.x[-1] == 9.0
    points = np.stack([c.x, np.zeros(SAMPLES), np.zeros(SAMPLES)], axis=1)
    lit = lit_at(scene, points, -np.eye(3)[[0] * SAMPLES])
    assert np.allclose(c.y, lit.attenuation[0], rtol=1e-12, atol=0)
    assert np.allclose(lit.distance[0], c.x, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("cutoff,exponent", [(30.0, 0.0), (45.0, 10.0), (90.0, 2.0),
                                             (12.5, 128.0)])
def test_spot_curve_is_the_core_at_each_angle(cutoff, exponent):
    light = Light(position=(0.0, 0.0, 0.0, 1.0), spot_direction=(0.0, 0.0, -1.0),
                  spot_cutoff=cutoff, spot_exponent=exponent)
    scene = Scene(lights=[light])
    (c,) = [c for c in curves(scene, 0) if c.key == "spot"]
    a = np.radians(c.x)
    points = np.stack([np.sin(a), np.zeros(SAMPLES), -np.cos(a)], axis=1)  # a off the axis
    lit = lit_at(scene, points, -points)
    assert np.allclose(c.y, lit.spot[0], rtol=1e-12, atol=1e-300)
    inside = c.x < cutoff - 1e-6
    assert (c.y[~inside & (c.x > cutoff + 1e-6)] == 0).all() and (c.y[inside] > 0).all() \
        or exponent == 128.0


@pytest.mark.parametrize("model", ["blinn", "phong"])
@pytest.mark.parametrize("shininess", [0.0, 5.0, 64.0])
def test_specular_lobe_is_the_core_at_each_angle(model, shininess):
    """N = +z, the infinite viewer E = +z; L chosen so that n.H (or R.E) is cos a."""
    scene = Scene(lights=[Light()], material=Material(specular=(1, 1, 1, 1),
                                                      shininess=shininess),
                  light_model=LightModel(ambient=(0, 0, 0, 1)),
                  shading=Shading(mode="phong", specular=model))
    c = by_key(curves(scene, 0))["specular"]
    a = np.radians(c.x)
    # Blinn: L at 2a from N puts H at a (the light stays in front below 45 deg);
    # Phong: R is L mirrored about N = E, so R.E = cos a for L at a
    keep = c.x < (44.0 if model == "blinn" else 89.0)
    lobe = []
    for angle in a[keep]:
        b = 2 * angle if model == "blinn" else angle
        L = (math.sin(b), 0.0, math.cos(b))
        s = dataclasses.replace(scene, lights=[Light(position=(*L, 0.0))])
        lit = lit_at(s, [[0, 0, 0]], [[0, 0, 1]])
        assert lit.spec_dot[0, 0] == pytest.approx(math.cos(angle), abs=1e-12)
        lobe.append(lit.specular[0, 0, 0])
    assert np.allclose(c.y[keep], lobe, rtol=1e-9, atol=1e-300)
    assert [label for label, _ in c.references] == [f"Se {s:g}" for s in REFERENCE_SHININESS]
    with np.errstate(under="ignore"):
        assert np.allclose(c.references[1][1], np.maximum(np.cos(a), 0) ** 64, rtol=1e-12,
                           atol=1e-300)


def test_lambert_curve_is_the_diffuse_factor():
    scene = Scene(lights=[Light()], material=Material(diffuse=(1, 1, 1, 1)),
                  light_model=LightModel(ambient=(0, 0, 0, 1)))
    c = by_key(curves(scene, 0))["lambert"]
    a = np.radians(c.x)
    for theta, y in zip(a[::10], c.y[::10]):
        s = dataclasses.replace(scene, lights=[Light(position=(math.sin(theta), 0.0,
                                                               math.cos(theta), 0.0))])
        assert lit_at(s, [[0, 0, 0]], [[0, 0, 1]]).diffuse[0, 0, 0] == pytest.approx(y,
                                                                                    abs=1e-12)


def test_a_probed_point_is_marked_on_every_curve():
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    scene.lights[0] = dataclasses.replace(scene.lights[0], spot_cutoff=30.0,
                                          attenuation=(1.0, 0.2, 0.0))
    from pv112demo.explain import Anchor, SurfacePoint

    point = SurfacePoint(np.array([-0.5, 0.3, 0.2]), np.array([-0.6, 0.5, 0.62]), True, None,
                         Anchor(0, (1.0, 0.0, 0.0), (0, 0, 0), ()), np.zeros((3, 3)),
                         np.zeros((3, 3)), None)
    scene.shading.mode = "phong"
    ex = explain(scene, point)
    (lx,) = ex.lights
    marks = {c.key: c.mark for c in curves(scene, 0, ex)}
    assert marks["attenuation"] == (lx.distance, lx.attenuation)
    assert marks["spot"][1] == lx.spot
    assert marks["spot"][0] == pytest.approx(math.degrees(math.acos(lx.spot_cos)))
    assert marks["lambert"] == (pytest.approx(math.degrees(math.acos(lx.n_dot_l))),
                                lx.n_dot_l)
    assert marks["specular"] == (pytest.approx(math.degrees(math.acos(lx.spec_dot))),
                                 lx.spec_power)
    for c in curves(scene, 0, ex):  # the mark lies on the curve
        assert np.interp(c.mark[0], c.x, c.y) == pytest.approx(c.mark[1], abs=0.02), c.key


# --- the vectors -----------------------------------------------------------------------------


@pytest.mark.parametrize("model", ["blinn", "phong"])
def test_arrows_are_the_probes_vectors_and_arcs_their_angles(model):
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    scene.shading.specular = model
    scene.lights.append(Light(position=(1.0, 2.0, 3.0, 1.0), spot_cutoff=40.0,
                              spot_direction=(-0.3, -0.6, -0.9)))
    from pv112demo.explain import Anchor, SurfacePoint

    point = SurfacePoint(np.array([0.4, 0.6, 0.2]), np.array([0.3, 0.9, 0.4]), True, None,
                         Anchor(0, (1.0, 0.0, 0.0), (0, 0, 0), ()), np.zeros((3, 3)),
                         np.zeros((3, 3)), None)
    ex = explain(scene, point)
    arrows, angles = overlays.probe_vectors(ex)
    a = {x.name: x for x in arrows}
    spec = "R" if model == "phong" else "H"
    assert set(a) == {"N", "E", "L0", f"{spec}0", "L1", f"{spec}1", "-S1"}
    want = {"N": ex.normal, "E": ex.E}
    for lx in ex.lights:
        want[f"L{lx.index}"] = lx.L
        want[f"{spec}{lx.index}"] = lx.R / np.linalg.norm(lx.R) if spec == "R" else lx.H
    want["-S1"] = -ex.lights[1].spot_axis
    for name, vector in want.items():
        arrow = a[name]
        assert np.array_equal(arrow.start, ex.position)
        assert np.allclose(arrow.end - arrow.start, arrow.length * vector, atol=1e-14)
    g = {x.name: x for x in angles}
    for lx in ex.lights:
        i = lx.index
        assert g[f"N-L{i}"].degrees == pytest.approx(math.degrees(math.acos(lx.n_dot_l)))
        if spec == "H":
            assert g[f"N-H{i}"].degrees == pytest.approx(math.degrees(math.acos(lx.spec_dot)))
        else:  # R is not unit where N is not; the arc is between the directions
            r = lx.R / np.linalg.norm(lx.R)
            assert g[f"R{i}-E"].degrees == pytest.approx(math.degrees(math.acos(r @ lx.E)))
    assert g["L1-S1"].degrees == pytest.approx(math.degrees(math.acos(ex.lights[1].spot_cos)))
    # the arc runs from one vector to the other at its radius
    arc = g["N-L0"].points()
    assert np.allclose(np.linalg.norm(arc - ex.position, axis=1), g["N-L0"].radius)
    assert np.allclose((arc[0] - ex.position) / g["N-L0"].radius, ex.normal)
    assert np.allclose((arc[-1] - ex.position) / g["N-L0"].radius, ex.lights[0].L)
    # projected into the screen view, the arrow starts where the point is drawn
    view, proj = screen_camera(scene, 1.0)
    ov = overlays.project(arrows, angles, view, proj, (300, 300))
    assert len(ov.labels) == len(arrows) + len(angles)
    assert ov.point is not None and 0 <= ov.point[0] < 300


# --- the window ------------------------------------------------------------------------------


@pytest.mark.gl
def test_a_click_in_probe_mode_explains_that_pixel(app_factory):  # noqa: F811
    app = app_factory("--demo", "material")
    st = app.state
    r = st.frame.rects["view.screen"]
    # near the torus' left rim (radius 1 at distance 3, fovy 60: 0.289 of the view's height
    # from its centre), where N points sideways
    x, y = r.x + r.w / 2 - 0.25 * r.h, r.y + r.h * 0.5
    drag(app, x, y, x, y)  # a click outside probe mode probes nothing
    assert app.probe.explanation is None and st.probe.anchor is None
    press(app, app.keys.I)
    assert st.probe.on and "explain" not in st.frame.rects  # nothing probed yet
    drag(app, x, y, x, y)  # press and release in place: a click
    ex = app.probe.explanation
    assert ex is not None and ex.hit and st.probe.anchor == ex.anchor
    pixel = (int(x - r.x), int(y - r.y))  # framebuffer scale 1
    assert ex.pixel == pixel
    # the numbers are those of that pixel of the screen view, probed on its own
    (alone,) = explain_pixels(app.renderer, app.probe.prober, st.scene,
                              app.views.targets["screen"], [pixel])
    assert np.array_equal(alone.position, ex.position) and np.array_equal(alone.color, ex.color)
    assert np.abs(ex.drawn - ex.color[:3] * 255).max() <= 1.0
    # the Explain window shows them, and its curves
    assert "explain.rows" in st.frame.rects and "explain.curves" in st.frame.rects
    window = app.read_window().astype(int)
    c = st.frame.rects["explain.curves"]
    curve_area = window[int(c.y):int(c.y + c.h), int(c.x):int(c.x + c.w), :3]
    yellow = ((curve_area[..., 0] > 200) & (curve_area[..., 1] > 160)
              & (curve_area[..., 2] < 120)).sum()
    assert yellow > 200  # implot drew the curves through our renderer
    # the N arrow is drawn over the screen view, in its colour
    ov = view_overlay(ex, st.scene, "screen", app.views.targets["screen"].size)
    start, end = (p + np.array([r.x, r.y]) for p in ov.segments[0][:2])  # N's shaft
    assert np.linalg.norm(end - start) > 15  # long enough to look at
    yellow_samples = 0
    for t in np.linspace(0.55, 0.95, 9):  # near the tip: the other arrows start at V too
        p = start + t * (end - start)
        patch = window[int(p[1]) - 1:int(p[1]) + 2, int(p[0]) - 1:int(p[0]) + 2, :3]
        yellow_samples += bool(((patch[..., 0] > 200) & (patch[..., 1] > 200)
                                & (patch[..., 2] < 120)).any())
    assert yellow_samples >= 6, yellow_samples
    # a slider moves: the same point, new numbers, live
    updates = app.probe.updates
    st.scene.lights[0] = dataclasses.replace(st.scene.lights[0], position=(2.0, 2.0, 2.0, 1.0))
    st.changed()
    app.render_frame()
    assert app.probe.updates > updates and st.probe.anchor == ex.anchor
    assert not np.allclose(app.probe.explanation.lights[0].L, ex.lights[0].L)
    # key 4 leaves diffuse out: the view and the explanation say so
    press(app, app.keys.NUMBER_4)
    assert st.scene.shading.terms == ("emission", "global_ambient", "ambient", "specular")
    assert not app.probe.explanation.lights[0].diffuse.any()
    press(app, app.keys.NUMBER_4)
    assert "diffuse" in st.scene.shading.terms
    # Esc leaves probe mode (and does not quit)
    press(app, app.keys.ESCAPE)
    assert not st.probe.on and st.probe.anchor is None and not app.wnd.is_closing
    assert app.probe.explanation is None


@pytest.mark.gl
def test_the_probe_button_and_the_components_layout(app_factory):  # noqa: F811
    app = app_factory("--demo", "position", "--view", "components")
    st = app.state
    assert st.layout == "compare" and [v.label for v in st.comparison.variants(st)][-1] == "sum"
    st.comparison.set(st, None)
    app.render_frame()
    settle(app)
    x, y = center(st.frame.rects["button.probe"])
    drag(app, x, y, x, y)
    assert st.probe.on
    drag(app, x, y, x, y)
    assert not st.probe.on
