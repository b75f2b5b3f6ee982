"""The GPU draws what the core computes: per fragment, per vertex, against fixed-function GL."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
from gpucheck import compare_with_core, gouraud_vertex_colors, near_discontinuity
from scenegen import random_scene

from pv112demo.gpu.programs import FeatureKey, LightFeatures, defines, feature_key
from pv112demo.meshes import Mesh, mesh_for_model
from pv112demo.normals import model_normal_matrix
from pv112demo.scene import SHAPES, Light, Material, Model, load_scene
from pv112demo.shading import shade
from pv112demo.transforms import model_matrix

pytestmark = pytest.mark.gl

SCENES = "assets/scenes"
PER_FRAGMENT = ("phong", "flat", "toon")


def demo(name: str):
    return load_scene(f"{SCENES}/{name}.toml")


# --- per fragment: G-buffer + core ----------------------------------------------------------


@pytest.mark.parametrize("mode", PER_FRAGMENT)
@pytest.mark.parametrize("name", ["light_material", "light_position"])
def test_default_scenes_per_fragment_match_the_core(headless, name, mode):
    scene = demo(name)
    scene.shading.mode = mode
    c = compare_with_core(headless, scene, (200, 150))
    assert c.finite and c.covered > 4000
    assert c.excluded <= 0.001 * c.covered
    assert c.max_error <= 1.0, str(c)


@pytest.mark.parametrize("seed", range(24))
def test_random_scenes_per_fragment_match_the_core(headless, seed):
    scene = random_scene(np.random.default_rng([3, seed]), modes=PER_FRAGMENT)
    c = compare_with_core(headless, scene, (128, 96))
    assert c.finite
    assert c.excluded <= 0.005 * c.covered + 2
    assert c.max_error <= 1.0, f"{str(c)}; worst pixel (row, col) {c.worst_pixel}"


def test_random_scenes_cover_every_feature():
    """The random scenes above do exercise what they claim to."""
    seen = set()
    for seed in range(24):
        s = random_scene(np.random.default_rng([3, seed]), modes=PER_FRAGMENT)
        seen.add(s.shading.specular)
        seen |= {"two_side"} if s.light_model.two_side else set()
        seen |= {"local_viewer"} if s.light_model.local_viewer else set()
        for _, light in s.enabled_lights():
            seen.add("eye" if light.space == "eye" else "world")
            seen.add("spot" if light.is_spot else ("point" if light.position[3] else "dir"))
            seen |= {"attenuated"} if any(light.attenuation[1:]) else set()
    assert {"blinn", "phong", "two_side", "local_viewer", "eye", "world", "spot", "point",
            "dir", "attenuated"} <= seen


def test_color_material_per_fragment(headless):
    scene = demo("light_position")
    scene.shading.mode = "phong"
    assert headless.renderer.key_for(scene).color_material
    c = compare_with_core(headless, scene, (160, 160))
    assert c.max_error <= 1.0, str(c)


# --- per vertex: the Gouraud vertex shader against the core ---------------------------------


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("general", [False, True])
def test_gouraud_vertex_colours_match_the_core(headless, seed, general):
    scene = random_scene(np.random.default_rng([5, seed]), modes=("gouraud",))
    front, back, positions, normals, colors = gouraud_vertex_colors(headless, scene, general)
    use_colors = colors if (colors is not None and scene.model.vertex_colors) else None
    want_front = shade(scene, positions, normals, None, use_colors)
    ok = ~near_discontinuity(scene, want_front)
    assert np.abs(front - want_front.color).max(axis=1)[ok].max() <= 2e-5
    if scene.light_model.two_side:
        want_back = shade(scene, positions, normals, np.zeros(len(positions), bool), use_colors)
        ok = ~near_discontinuity(scene, want_back)
        assert np.abs(back - want_back.color).max(axis=1)[ok].max() <= 2e-5


# --- Gouraud against fixed-function OpenGL ---------------------------------------------------


def ffgl_image(scene, size):
    ffgl = pytest.importorskip("ffgl")
    reason = ffgl.unavailable_reason()
    if reason:
        pytest.skip(reason)
    mesh = mesh_for_model(scene.model)
    m = model_matrix(scene.model)
    vertices = mesh.vertices @ m[:3, :3].T + m[:3, 3]
    normals = mesh.normals @ model_normal_matrix(scene.model, m).T
    colors = mesh.colors if scene.model.vertex_colors else None
    return ffgl.render_gouraud(scene, vertices, normals, mesh.faces, *size, colors=colors)


def gl_comparable(scene):
    """Fixed-function GL has only Blinn; Mesa deviates from the spec at shininess 0 and
    exactly on a cutoff of 0 or 90 (see test_oracle.py), so those are kept out."""
    scene = scene.copy()
    scene.shading.specular = "blinn"
    for side in ("material", "back_material"):
        m = getattr(scene, side)
        setattr(scene, side, dataclasses.replace(m, shininess=max(m.shininess, 1.0)))
    scene.lights = [dataclasses.replace(light, spot_cutoff=min(light.spot_cutoff, 89.0)
                                        if light.spot_cutoff != 180.0 else 180.0)
                    for light in scene.lights]
    return scene


@pytest.mark.parametrize("name", ["light_material", "light_position"])
def test_gouraud_default_scenes_equal_fixed_function_gl(headless, ctx, name):
    scene = demo(name)
    size = (256, 256)
    theirs = ffgl_image(scene, size).astype(int)
    ctx.__enter__()
    ours = headless.render(scene, "screen", size).astype(int)
    diff = np.abs(ours - theirs)[..., :3].max(axis=2)
    assert (diff <= 1).mean() >= 0.999, f"max {diff.max()}"


@pytest.mark.parametrize("seed", range(8))
def test_gouraud_random_scenes_equal_fixed_function_gl(headless, ctx, seed):
    scene = gl_comparable(random_scene(np.random.default_rng([7, seed]), modes=("gouraud",)))
    size = (160, 120)
    theirs = ffgl_image(scene, size).astype(int)
    ctx.__enter__()
    ours = headless.render(scene, "screen", size).astype(int)
    diff = np.abs(ours - theirs)[..., :3].max(axis=2)
    assert (diff <= 1).mean() >= 0.998, f"max {diff.max()}, {(diff > 1).sum()} px over 1/255"


# --- specialized against general ------------------------------------------------------------


@pytest.mark.parametrize("seed", range(12))
def test_specialized_and_general_programs_draw_the_same_image(headless, seed):
    scene = random_scene(np.random.default_rng([11, seed]))
    size = (128, 96)
    a = headless.render(scene, "screen", size).astype(int)
    b = headless.render(scene, "screen", size, general=True).astype(int)
    assert np.abs(a - b).max() <= 1
    assert headless.renderer.key_for(scene).general is False


def covering_keys() -> list[FeatureKey]:
    """Feature keys covering every per-light combination, every flag and 0..8 lights."""
    light_kinds = [LightFeatures(*flags) for flags in itertools.product([False, True], repeat=4)
                   if flags[0] or not flags[2]]  # directional lights never attenuate
    flags = list(itertools.product([False, True], repeat=5))
    keys = []
    for mode in ("gouraud", "phong", "flat", "toon"):
        for i, lf in enumerate(light_kinds):
            f = flags[(i * 7) % len(flags)]
            keys.append(FeatureKey(mode, (lf, light_kinds[-1 - i]), *f))
        for i, f in enumerate(flags):
            n = i % 9
            keys.append(FeatureKey(mode, tuple(light_kinds[(i + j) % len(light_kinds)]
                                               for j in range(n)), *f))
        keys.append(FeatureKey(mode, general=True))
    keys += [FeatureKey("gbuffer"), FeatureKey("gbuffer", color_material=True),
             FeatureKey("constant")]
    return list(dict.fromkeys(keys))


def test_every_feature_key_compiles_and_draws(headless, ctx):
    keys = covering_keys()
    assert len(keys) > 150
    mesh = headless.renderer.gpu_mesh(demo("light_material"))
    headless.target.resize((8, 8))
    headless.target.fbo.use()
    for key in keys:
        prog = headless.renderer.programs.get(key)
        mesh.vao(prog).render()
    assert ctx.error == "GL_NO_ERROR"
    assert headless.renderer.programs.compiles >= len(keys)


def test_defines_are_the_few_the_key_names():
    key = FeatureKey("phong", (LightFeatures(True, True, True, False),), two_side=True)
    text = defines(key)
    assert "#define SHADING_PHONG" in text and "#define NUM_LIGHTS 1" in text
    assert "#define LIGHT_SPOT bool[](true)" in text
    assert "#define LIGHT_SPECULAR bool[](false)" in text
    assert "#define TWO_SIDE true" in text and "#define LOCAL_VIEWER false" in text
    assert len(text.splitlines()) <= 14


def test_feature_key_skips_what_the_scene_does_not_need():
    scene = demo("light_material")
    key = feature_key(scene)
    assert key.lights == (LightFeatures(True, False, False, True),)  # point, no attenuation
    assert not key.emission and not key.two_side and not key.local_viewer
    scene.lights[0] = dataclasses.replace(scene.lights[0], specular=(0, 0, 0, 1))
    assert not feature_key(scene).lights[0].specular  # black light specular: no term
    scene.lights[0] = dataclasses.replace(scene.lights[0], attenuation=(2.0, 0.0, 0.0))
    assert not feature_key(scene).lights[0].attenuated  # constant: 1/Kc, no distance
    scene.lights[0] = dataclasses.replace(scene.lights[0], attenuation=(1.0, 0.1, 0.0))
    assert feature_key(scene).lights[0].attenuated
    scene.lights[0] = dataclasses.replace(scene.lights[0], position=(1, 1, 1, 0))
    assert not feature_key(scene).lights[0].attenuated  # directional: never
    scene.lights.append(Light(enabled=False))
    assert len(feature_key(scene).lights) == 1  # disabled lights cost nothing
    scene.material = dataclasses.replace(scene.material, specular=(0, 0, 0, 1))
    assert not any(lf.specular for lf in feature_key(scene).lights)
    scene.material = dataclasses.replace(scene.material, emission=(0.1, 0, 0, 1))
    assert feature_key(scene).emission


def test_moving_a_slider_compiles_nothing(headless):
    scene = demo("light_material")
    headless.render(scene, "screen", (64, 64))
    before = headless.renderer.programs.compiles
    for t in np.linspace(0, 1, 10):
        scene.lights[0] = dataclasses.replace(scene.lights[0], position=(-2 + t, 2, 2 - t, 1.0),
                                              diffuse=(t, 1, 1, 1))
        scene.material = dataclasses.replace(scene.material, shininess=1 + 100 * t)
        scene.light_model.ambient = (t, t, t, 1.0)
        headless.render(scene, "screen", (64, 64))
    assert headless.renderer.programs.compiles == before
    scene.lights[0] = dataclasses.replace(scene.lights[0], spot_cutoff=30.0)  # a new feature
    headless.render(scene, "screen", (64, 64))
    assert headless.renderer.programs.compiles == before + 1
    scene.lights[0] = dataclasses.replace(scene.lights[0], spot_cutoff=40.0)
    headless.render(scene, "screen", (64, 64))
    assert headless.renderer.programs.compiles == before + 1


# --- extreme scenes ---------------------------------------------------------------------------


def extreme_scenes():
    base = demo("light_material")
    plane = dataclasses.replace(base.model, shape="plane", tessellation=(32, 32))
    shiny = Material((0.1, 0.1, 0.1, 1), (0.6, 0.6, 0.6, 1), (1, 1, 1, 1), (0, 0, 0, 1), 128.0)
    cases = {
        "w 1e-30": [Light(position=(-2.0, 2.0, 2.0, 1e-30))],
        "w 1e-30 attenuated": [Light(position=(-2.0, 2.0, 2.0, 1e-30), attenuation=(1, 1, 1))],
        "shininess 0": [Light(position=(-2.0, 2.0, 2.0, 1.0))],
        "cutoff 0": [Light(position=(0.0, 0.0, 2.0, 1.0), spot_direction=(0, 0, -1),
                           spot_cutoff=0.0)],
        "cutoff 90 exponent 128": [Light(position=(0.0, 0.0, 0.5, 1.0),
                                         spot_direction=(0, 0, -1), spot_cutoff=90.0,
                                         spot_exponent=128.0)],
        "attenuation (0, 0, 1e3)": [Light(position=(0.0, 0.0, 0.2, 1.0),
                                          attenuation=(0.0, 0.0, 1e3))],
        "attenuation (0, 0, 0)": [Light(position=(0.3, 0.0, 0.5, 1.0), attenuation=(0, 0, 0))],
        "light on the surface": [Light(position=(0.0, 0.0, 0.0, 1.0), attenuation=(0, 1, 0))],
    }
    for name, lights in cases.items():
        s = base.copy()
        s.lights = lights
        s.model = plane
        s.material = dataclasses.replace(shiny, shininess=0.0) if name == "shininess 0" else shiny
        yield name, s


@pytest.mark.parametrize("mode", ["phong", "gouraud"])
@pytest.mark.parametrize("name,scene", list(extreme_scenes()), ids=lambda v: str(v)[:30])
def test_extreme_scenes_have_no_nan_or_garbage(headless, name, scene, mode):
    scene.shading.mode = mode
    image = headless.render(scene, "screen", (128, 128))
    assert image[..., 3].min() == 255 or mode == "gouraud"  # alpha is Kd's (1)
    if mode == "phong":
        c = compare_with_core(headless, scene, (128, 128))
        assert c.finite and c.max_error <= 1.0, f"{name}: {c}"
    else:
        front, _, positions, normals, _ = gouraud_vertex_colors(headless, scene)
        want = shade(scene, positions, normals)
        assert np.isfinite(front).all()
        ok = ~near_discontinuity(scene, want)
        assert np.abs(front - want.color).max(axis=1)[ok].max(initial=0.0) <= 2e-5


def test_zero_area_triangles_render_cleanly(headless, tmp_path):
    # A square with a zero-area triangle and a repeated-vertex triangle in the middle of it.
    obj = tmp_path / "degenerate.obj"
    obj.write_text("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv 0 0 0\nv 2 0 0\n"
                   "f 1 2 3\nf 1 3 4\nf 5 5 2\nf 1 5 3\nf 2 5 6\n")
    scene = demo("light_material")
    scene.model = Model(path=str(obj), normals="average")
    for mode in ("phong", "flat"):
        scene.shading.mode = mode
        c = compare_with_core(headless, scene, (96, 96))
        assert c.covered > 1000 and c.max_error <= 1.0, f"{mode}: {c}"
    scene.shading.mode = "gouraud"
    front, _, positions, normals, _ = gouraud_vertex_colors(headless, scene)
    assert np.isfinite(front).all()
    assert np.abs(front - shade(scene, positions, normals).color).max() <= 2e-5


@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_every_built_in_shape_draws(headless, shape):
    scene = demo("light_material")
    scene.model = Model(shape=shape)
    scene.shading.mode = "phong"
    c = compare_with_core(headless, scene, (96, 96))
    assert c.covered > 500 and c.max_error <= 1.0, f"{shape}: {c}"


def test_mesh_is_uploaded_once_per_model(headless):
    scene = demo("light_material")
    m1 = headless.renderer.gpu_mesh(scene)
    scene.lights[0] = dataclasses.replace(scene.lights[0], position=(1, 1, 1, 1))
    assert headless.renderer.gpu_mesh(scene) is m1
    scene.model = Model(shape="sphere")
    m2 = headless.renderer.gpu_mesh(scene)
    assert m2 is not m1 and isinstance(m2.mesh, Mesh)
