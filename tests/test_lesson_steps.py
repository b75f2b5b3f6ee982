"""The lesson's steps show what their captions say (issue 24, item 2), checked on the float64
shading core that the shaders mirror: one colour per face in step 02, attenuation that never
brightens in step 17, a matte floor in step 21, the local viewer where Eye points to the eye
(steps 12-15)."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from pv112demo.lessons import load_lesson
from pv112demo.shading import shade


@pytest.fixture(scope="module")
def steps():
    return {s.name[:2]: s for s in load_lesson("pv112-05").steps}


def _face_points() -> tuple[np.ndarray, np.ndarray]:
    """Points inside one face of an icosahedron (the icosphere's first level) and its normal."""
    phi = (1 + 5 ** 0.5) / 2
    a, b, c = (np.array(v) / np.linalg.norm(v) for v in ((0, 1, phi), (0, -1, phi), (phi, 0, 1)))
    n = np.cross(b - a, c - a)
    weights = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [4, 1, 1], [1, 1, 6]], float)
    weights /= weights.sum(axis=1, keepdims=True)
    points = weights @ np.stack([a, b, c])
    return points, np.tile(n / np.linalg.norm(n), (len(points), 1))


def test_step_02_one_normal_one_colour(steps):
    step = steps["02"]
    scene = step.scene
    assert scene.shading.mode == "flat" and "one colour" in step.caption("en")
    points, normals = _face_points()
    colors = shade(scene, points, normals).color
    assert np.abs(colors - colors[0]).max() <= 1e-12, colors
    # a point light (the step's old one) gives the face's points different colours
    light = dataclasses.replace(scene.lights[0], position=(-2.0, 2.0, 2.0, 1.0))
    point = shade(dataclasses.replace(scene, lights=(light,)), points, normals).color
    assert np.abs(point - point[0]).max() > 1e-3


def _floor(scene, count: int = 41) -> tuple[np.ndarray, np.ndarray]:
    """Points of the floor (the plane z = 0, -1..1) around the light, facing up."""
    x, y = np.meshgrid(np.linspace(-1, 1, count), np.linspace(-1, 1, count))
    points = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    return points, np.tile([0.0, 0.0, 1.0], (len(points), 1))


def test_step_17_attenuation_never_brighter_than_none(steps):
    step = steps["17"]
    variants = step.compare.variants(step.scene)
    assert len(variants) == 3
    points, normals = _floor(step.scene)
    lit = [shade(v.scene, points, normals) for v in variants]
    none = lit[0].color[:, :3]
    lx, ly = step.scene.lights[0].position[:2]
    under = int(np.argmin(np.hypot(points[:, 0] - lx, points[:, 1] - ly)))  # below the light
    for v, light in zip(variants[1:], lit[1:]):
        assert (light.attenuation <= 1.0 + 1e-15).all(), v.label
        assert (light.color[:, :3] <= none + 1e-15).all(), v.label
        assert light.color[under, :3].sum() <= none[under].sum(), v.label
    for lang in ("cs", "en"):  # the labels say the coefficients the panels have
        labels = step.compare_in(lang)
        for k, v in enumerate(variants):
            kc, kl, kq = v.scene.lights[0].attenuation
            assert f"{kc:g}, {kl:g}, {kq:g}" in labels.label(k), (lang, labels.label(k))


def test_step_21_a_matte_floor(steps):
    step = steps["21"]
    points, normals = _floor(step.scene)
    for v in step.compare.variants(step.scene):
        lit = shade(v.scene, points, normals)
        assert lit.specular.max() == 0.0, v.label  # no highlight: the cone's light alone
        assert lit.diffuse.max() > 0.1, v.label
    # exponent 0: inside the cone the spot factor is 1 everywhere ("lit evenly")
    lit = shade(step.compare.variants(step.scene)[0].scene, points, normals)
    inside = lit.spot[0] > 0
    assert inside.sum() > 20 and np.ptp(lit.spot[0][inside]) == 0.0


@pytest.mark.parametrize("name", ["12", "13", "14", "15"])
def test_steps_12_to_15_eye_points_to_the_eye(steps, name):
    step = steps[name]
    assert step.scene.light_model.local_viewer, step.name
    for variant in (step.compare.variants(step.scene) if step.compare else []):
        assert variant.scene.light_model.local_viewer, variant.label


def test_the_material_tables_numbers_have_every_digit_and_no_float32_leftovers():
    from pv112demo.materials import presets, table_numbers

    gold = presets()["gold"]
    assert table_numbers(gold.ambient, gold.diffuse, gold.specular, gold.shininess) == (
        "Ka 0.24725 0.1995 0.0745\nKd 0.75164 0.60648 0.22648\n"
        "Ks 0.628281 0.555802 0.366065\nSe 51.2")
    emerald = presets()["emerald"]
    assert "Ka 0.0215 0.1745 0.0215 0.55" in table_numbers(
        emerald.ambient, emerald.diffuse, emerald.specular, emerald.shininess)
    for p in presets().values():  # 76.8, not 76.800003; 89.6, not 89.599998
        text = table_numbers(p.ambient, p.diffuse, p.specular, p.shininess)
        for number in re.findall(r"\d+\.\d+", text):
            assert not re.search(r"0000\d$|9999\d$", number), (p.name, number)


@pytest.mark.gl
def test_step_26_shows_each_spheres_numbers_inside_its_cell(app_factory):
    names = [s.name for s in load_lesson("pv112-05").steps]
    app = app_factory("--lesson", "pv112-05", "--step", str(1 + names.index("26-materialy")))
    rects = app.state.frame.rects
    cells = sorted(n for n in rects if n.startswith("view.view"))
    assert len(cells) == 19
    heights = set()
    for name in cells:
        key = f"overlay.{name.removeprefix('view.')}.title"
        title, cell = rects[key], rects[name]
        assert title.inside(cell), (name, title, cell)  # never cut at the cell's edge
        lines = app.state.frame.texts[key]  # five, or more where a line wraps (ui/views.py)
        assert len(lines) >= 5
        heights.add(round((title.h - 8.0) / len(lines), 1))  # a line's height: its size
    assert len(heights) == 1 and heights.pop() >= 8  # one size for all


def test_every_comparison_of_the_lesson_is_labelled_in_words(steps):
    # "lesklost = 8", not "material.shininess = 8" (issue 24, item 3)
    for step in steps.values():
        if step.compare is None or step.compare.is_preset:
            continue
        for lang in ("cs", "en"):
            compare = step.compare_in(lang)
            for k in range(len(compare.values)):
                label = compare.label(k)
                # no field path: "material.shininess", "lights[0]"
                assert not re.search(r"[A-Za-z_]\.[A-Za-z_]|\[\d+\]", label), (step.name, label)
