"""The pixel probe: the G-buffer point against the exact surface, the core and the drawn pixel."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pv112demo.explain import rows, text, to_json
from pv112demo.gpu.probe import drawn_mesh, follow
from pv112demo.groundtruth import ground_truth
from pv112demo.normals import model_transform
from pv112demo.scene import load_scene
from pv112demo.shading import shade
from pv112demo.transforms import axis_angle_quaternion, quaternion_multiply

pytestmark = pytest.mark.gl
ROOT = Path(__file__).resolve().parents[1]
SIZE = (200, 150)
#: What the issue's JSON has, exactly.
KEYS = {"pixel", "hit", "mode", "position", "normal", "front", "color", "drawn", "emission",
        "global_ambient", "lights"}
LIGHT_KEYS = {"index", "L", "E", "H", "R", "n_dot_l", "spec_dot", "distance", "attenuation",
              "spot", "ambient", "diffuse", "specular", "contribution"}


def demo(name: str = "light_material"):
    return load_scene(ROOT / "assets" / "scenes" / f"{name}.toml")


def interior_pixels(covered: np.ndarray, count: int, seed: int) -> list[tuple[int, int]]:
    """Covered pixels at least two pixels inside the silhouette (mesh and exact agree there)."""
    inner = covered.copy()
    for dy, dx in [(-2, 0), (2, 0), (0, -2), (0, 2)]:
        inner &= np.roll(np.roll(covered, dy, axis=0), dx, axis=1)
    rows_, cols = np.nonzero(inner)
    pick = np.random.default_rng(seed).choice(len(rows_), count, replace=False)
    return [(int(cols[k]), int(rows_[k])) for k in pick]


def spotlit(scene):
    """A spot with attenuation as well, so that every factor of the equation is exercised."""
    scene.lights[0] = dataclasses.replace(scene.lights[0], spot_cutoff=12.0, spot_exponent=8.0,
                                          spot_direction=(0.6, -0.6, -0.6),
                                          attenuation=(0.5, 0.1, 0.05))
    return scene


@pytest.mark.parametrize("shape", ["sphere", "torus"])
def test_phong_probe_is_the_exact_surface_and_the_drawn_pixel(headless, shape):
    scene = spotlit(demo())
    scene.shading.mode = "phong"
    scene.model = dataclasses.replace(scene.model, shape=shape,
                                      orientation=axis_angle_quaternion((1, 1, 0), 35.0))
    truth = ground_truth(scene, SIZE)
    pixels = interior_pixels(truth.covered, 60, seed=len(shape))
    explanations = headless.explain(scene, SIZE, pixels)
    position_error, surface_error, normal_error, color_error = [], [], [], []
    for (x, y), ex in zip(pixels, explanations):
        assert ex.hit and ex.pixel == (x, y) and ex.front
        position_error.append(np.linalg.norm(ex.position - truth.position[y, x]))
        if shape == "sphere":
            surface_error.append(abs(np.linalg.norm(ex.position) - 1.0))
        normal_error.append(math.degrees(math.acos(min(1.0, ex.normal @ truth.normal[y, x]))))
        color_error.append(np.abs(ex.drawn - ex.color[:3] * 255.0).max())
        # every term is the core's at that point (ex.normal is the unit normal used, so
        # shading it again differs by the last bit of a renormalization at most)
        lit = shade(scene, ex.position[None], ex.normal[None])
        assert np.allclose(ex.color, lit.color[0], rtol=0, atol=1e-12)
        assert np.allclose(ex.global_ambient, lit.global_ambient[0], rtol=0, atol=1e-12)
        (lx,) = ex.lights
        for name in ("ambient", "diffuse", "specular", "L", "H", "R"):
            assert np.allclose(getattr(lx, name), getattr(lit, name)[0, 0], rtol=0,
                               atol=1e-12), name
        for name in ("n_dot_l", "spec_dot", "attenuation", "spot", "distance"):
            assert getattr(lx, name) == pytest.approx(getattr(lit, name)[0, 0], abs=1e-12), name
        assert np.allclose(lx.contribution, lx.attenuation * lx.spot
                           * (lx.ambient + lx.diffuse + lx.specular), rtol=1e-15, atol=0)
    assert len(color_error) == 60
    print(f"\n{shape}: 60 probed pixels; position vs the exact hit on the same ray "
          f"max {max(position_error):.2e}, normal max {max(normal_error):.4f} deg, "
          f"colour vs drawn max {max(color_error):.3f}/255"
          + (f", distance from the exact sphere max {max(surface_error):.2e}"
             if surface_error else ""))
    assert max(color_error) <= 1.0
    assert max(normal_error) <= 0.1
    assert max(position_error) <= 2e-3  # along a grazing ray; off the surface: below
    if surface_error:
        assert max(surface_error) <= 1e-4
    # the spot and the attenuation really vary over these pixels
    spots = [ex.lights[0].spot for ex in explanations]
    assert min(spots) == 0.0 and max(spots) > 0.3
    assert len({round(ex.lights[0].attenuation, 6) for ex in explanations}) > 20


def test_the_background_is_no_hit_and_nothing_fails(headless):
    scene = demo()
    (ex,) = headless.explain(scene, SIZE, [(2, 2)])
    assert not ex.hit and ex.drawn.tolist() == [51, 51, 51]
    out = to_json(ex)
    assert set(out) == KEYS and out["hit"] is False and out["lights"] == []
    assert out["position"] is None and out["color"] is None
    assert "background" in text(ex)
    with pytest.raises(ValueError, match="outside"):
        headless.explain(scene, SIZE, [(200, 10)])


@pytest.mark.parametrize("name", ["light_material", "light_position"])
def test_gouraud_weights_and_the_mix_of_the_corners_is_the_drawn_pixel(headless, name):
    scene = demo(name)
    assert scene.shading.mode == "gouraud"
    covered = headless.render(scene, "screen", SIZE)[..., :3].astype(int)
    covered = np.any(covered != covered[0, 0], axis=2)
    pixels = interior_pixels(covered, 80, seed=3)
    explanations = headless.explain(scene, SIZE, pixels)
    mesh = drawn_mesh(headless.renderer, scene)
    compared = excused = 0
    worst = 0.0
    for ex in explanations:
        assert ex.hit
        w = ex.weights
        # A pixel centre on a triangle's edge can be just outside it in float32 (the G-buffer
        # position): measured at worst -1.25e-4 (the soccer ball at 64 degrees); allowed 2.5e-4.
        assert abs(w.sum() - 1.0) <= 1e-9 and w.min() >= -2.5e-4 and w.max() <= 1 + 2.5e-4
        face = mesh.faces[ex.anchor.triangle]
        # the weights put the point back where the G-buffer says it is (object space)
        assert np.allclose(w @ mesh.vertices[face], ex.anchor.object_position, atol=2e-6)
        assert np.allclose(ex.mix, w @ np.array([c["color"] for c in ex.corners]))
        err = np.abs(ex.drawn - ex.mix[:3] * 255.0).max()
        # a corner exactly on n.L = 0 may fall on either side of the specular switch in
        # float32: excused (and counted) only where it disagrees
        on_edge = any(abs(c["normal"] / np.linalg.norm(c["normal"]) @ ex.lights[0].L) < 1e-3
                      for c in ex.corners) if ex.lights else False
        if err > 1.0 and on_edge:
            excused += 1
            continue
        compared += 1
        worst = max(worst, err)
    print(f"\n{name}: {compared} Gouraud pixels compared, {excused} excused, worst {worst:.3f}")
    assert compared >= 78 and worst <= 1.0
    out = to_json(explanations[0])
    assert set(out) == KEYS | {"vertices", "weights"}
    assert [set(v) for v in out["vertices"]] == [{"position", "normal", "color"}] * 3


def test_gouraud_shows_what_per_fragment_shading_would_have_drawn(headless):
    """A highlight between the corners: the mix misses it, the per-fragment value has it."""
    scene = demo()
    scene.material = dataclasses.replace(scene.material, shininess=100.0)
    scene.model = dataclasses.replace(scene.model, tessellation=(8, 8))
    size = SIZE
    covered = np.any(headless.render(scene, "screen", size)[..., :3] != 51, axis=2)
    pixels = interior_pixels(covered, 150, seed=5)
    gaps = [ex.equation[:3].max() - ex.mix[:3].max() for ex in headless.explain(scene, size,
                                                                                 pixels)]
    assert max(gaps) > 0.1  # somewhere per-fragment is much brighter than Gouraud
    assert "mix" in [r.label for r in rows(headless.explain(scene, size, pixels[:1])[0])]


def test_flat_uses_the_face_normal_and_toon_its_band(headless):
    scene = demo()
    scene.shading.mode = "flat"
    covered = np.any(headless.render(scene, "screen", SIZE)[..., :3] != 51, axis=2)
    pixels = interior_pixels(covered, 20, seed=7)
    mesh = drawn_mesh(headless.renderer, scene)
    _, nm = model_transform(scene.model)
    for ex in headless.explain(scene, SIZE, pixels):
        v = mesh.vertices[mesh.faces[ex.anchor.triangle]]
        face = np.cross(v[1] - v[0], v[2] - v[0]) @ nm.T
        assert np.allclose(ex.normal, face / np.linalg.norm(face), atol=1e-5)
        assert np.abs(ex.drawn - ex.color[:3] * 255).max() <= 1.0
    scene.shading.mode = "toon"
    bands = set()
    for ex in headless.explain(scene, SIZE, interior_pixels(covered, 40, seed=8)):
        t = scene.shading.toon_thresholds
        i = ex.toon_intensity
        assert ex.toon_band == (0 if i > t[0] else 1 if i > t[1] else 2 if i > t[2] else 3)
        assert np.allclose(ex.color[:3], scene.shading.toon_colors[ex.toon_band])
        assert np.abs(ex.drawn - ex.color[:3] * 255).max() <= 1.0
        bands.add(ex.toon_band)
    assert len(bands) >= 3


def test_a_probe_stays_on_the_model_while_the_scene_changes(headless):
    scene = demo()
    scene.shading.mode = "phong"
    (ex,) = headless.explain(scene, SIZE, [(68, 70)])
    assert ex.hit
    anchor = ex.anchor
    # a light moves: same point, same pixel, new numbers
    moved = scene.copy()
    moved.lights[0] = dataclasses.replace(moved.lights[0], position=(2.0, 2.0, 2.0, 1.0))
    headless.render(moved, "screen", SIZE)
    after = follow(headless.renderer, headless.prober, moved, headless.target, anchor)
    assert after.pixel == (68, 70) and after.anchor == anchor
    assert np.allclose(after.position, ex.position)
    assert not np.allclose(after.lights[0].L, ex.lights[0].L)
    assert np.abs(after.drawn - after.color[:3] * 255).max() <= 1.0
    # the model turns a little: the point moves with it, to another pixel
    turned = scene.copy()
    q = quaternion_multiply(axis_angle_quaternion((0, 1, 0), 8.0), scene.model.orientation)
    turned.model = dataclasses.replace(turned.model, orientation=q)
    headless.render(turned, "screen", SIZE)
    after = follow(headless.renderer, headless.prober, turned, headless.target, anchor)
    m, _ = model_transform(turned.model)
    exact = m[:3, :3] @ np.asarray(anchor.object_position) + m[:3, 3]
    assert after.pixel != (68, 70) and after.anchor == anchor
    assert np.linalg.norm(after.position - exact) < 0.03  # within the followed pixel
    # turned away from the eye: followed on the model, nothing drawn to compare with
    away = scene.copy()
    q = quaternion_multiply(axis_angle_quaternion((0, 1, 0), 180.0), scene.model.orientation)
    away.model = dataclasses.replace(away.model, orientation=q)
    headless.render(away, "screen", SIZE)
    hidden = follow(headless.renderer, headless.prober, away, headless.target, anchor)
    assert hidden.hit and not hidden.from_draw and hidden.drawn is None
    assert np.allclose(hidden.position, model_transform(away.model)[0][:3, :3]
                       @ np.asarray(anchor.object_position), atol=1e-6)


# --- the command line -----------------------------------------------------------------------


def app(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "app.py"), *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)


def test_probe_json_has_the_issues_keys_and_matches_the_screenshot(tmp_path):
    shot = tmp_path / "s.png"
    p = app("--demo", "material", "--size", "200x150", "--probe", "68,70", "--json",
            "--screenshot", str(shot))
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert set(out) == KEYS | {"vertices", "weights"}
    assert out["pixel"] == [68, 70] and out["hit"] and out["mode"] == "gouraud"
    (light,) = out["lights"]
    assert set(light) == LIGHT_KEYS and light["index"] == 0
    png = np.asarray(Image.open(shot))
    assert png[70, 68].tolist() == out["drawn"]  # the same pixel as the PNG's
    assert abs(np.array(out["color"][:3]) * 255 - out["drawn"]).max() <= 1.0


def test_probe_text_reads_the_equation():
    p = app("--demo", "position", "--size", "200x150", "--probe", "100,75")
    assert p.returncode == 0, p.stderr
    for fragment in ("color = emission + global_ambient * Ka", "GL_LIGHT0", "max(n.L, 0)",
                     "attenuation", "clamped", "drawn"):
        assert fragment in p.stdout


@pytest.mark.parametrize("args,fragment", [
    (("--probe", "700,5"), "outside the 640x480 screen view"),
    (("--probe", "1;2"), "is not X,Y"),
    (("--json",), "--json goes with --probe"),
    (("--terms", "difuse", "--probe", "1,1"), 'did you mean "diffuse"'),
    (("--view", "components", "--compare", "material.shininess=1,2", "--screenshot", "x.png"),
     "--view components is a comparison of its own"),
])
def test_probe_flags_errors_are_one_line(args, fragment):
    p = app(*args)
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and fragment in p.stderr


def test_terms_flag_and_the_components_view(tmp_path):
    full, diffuse, comp = (tmp_path / n for n in ("f.png", "d.png", "c.png"))
    for out, extra in ((full, ()), (diffuse, ("--terms", "diffuse"))):
        p = app("--demo", "material", "--view", "screen", "--size", "160x120",
                "--screenshot", str(out), *extra)
        assert p.returncode == 0, p.stderr
    p = app("--demo", "material", "--view", "components", "--size", "160x120", "--screenshot",
            str(comp))
    assert p.returncode == 0, p.stderr
    f, d, c = (np.asarray(Image.open(x)).astype(int) for x in (full, diffuse, comp))
    assert c.shape[1] == 4 * 160
    label = c.shape[0] - 120
    panels = [c[label:, 160 * k:160 * (k + 1)] for k in range(4)]
    assert np.array_equal(panels[1], d)          # "diffuse" is --terms diffuse
    assert np.array_equal(panels[3], f)          # the sum: this scene has no emission
    for a, b in ((0, 1), (1, 2), (0, 2)):
        assert np.abs(panels[a] - panels[b]).max() > 30
    assert (c[:label, :, :3] > 180).any(axis=2).sum() > 80  # four labels


@pytest.mark.parametrize("normal_matrix", ["inverse_transpose", "model"])
def test_the_probe_reads_the_draws_transform_scale_mirror_and_normal_matrix(headless,
                                                                           normal_matrix):
    """A mirrored, stretched, moved sphere: the probed point is on that ellipsoid, its normal
    is what the chosen normal matrix gives, and following it keeps its facing."""
    from pv112demo.explain import anchored_point

    scene = demo()
    scene.shading.mode = "phong"
    scene.model = dataclasses.replace(scene.model, shape="sphere", scale=(-0.9, 0.6, 0.8),
                                      translation=(0.1, -0.1, 0.0),
                                      normal_matrix=normal_matrix)
    covered = np.any(headless.render(scene, "screen", SIZE)[..., :3] != 51, axis=2)
    pixels = interior_pixels(covered, 30, seed=9)
    m, nm = model_transform(scene.model)
    mesh = drawn_mesh(headless.renderer, scene)
    for ex in headless.explain(scene, SIZE, pixels):
        assert ex.hit and ex.front  # a mirror keeps its outside the front (cw declared front)
        obj = np.linalg.solve(m[:3, :3], ex.position - m[:3, 3])
        assert abs(np.linalg.norm(obj) - 1.0) < 2e-4  # on the unit sphere in object space
        want = nm @ (obj / np.linalg.norm(obj))
        assert np.allclose(ex.normal, want / np.linalg.norm(want), atol=2e-3)
        assert np.abs(ex.drawn - ex.color[:3] * 255).max() <= 1.0
        followed = anchored_point(scene, mesh, ex.anchor)
        assert followed.front and np.allclose(followed.position, ex.position, atol=1e-5)
