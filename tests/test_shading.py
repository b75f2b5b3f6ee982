"""The float64 core: hand-worked values from the lecture's formulas, edge cases, properties."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import scenes, surface_points

from pv112demo.scene import Camera, Light, LightModel, Material, Scene, Shading
from pv112demo.shading import (
    ATTENUATION_MAX,
    light_in_world,
    safe_normalize,
    shade,
    spot_cos_cutoff,
)

BLACK = (0.0, 0.0, 0.0, 1.0)
WHITE = (1.0, 1.0, 1.0, 1.0)
ORIGIN = np.zeros((1, 3))
UP_Z = np.array([[0.0, 0.0, 1.0]])


def matte(kd: float = 1.0, ks: float = 0.0, shininess: float = 0.0) -> Material:
    return Material(ambient=BLACK, diffuse=(kd, kd, kd, 1.0), specular=(ks, ks, ks, 1.0),
                    emission=BLACK, shininess=shininess)


def lit(lights: list[Light], material: Material | None = None, **shading) -> Scene:
    """A scene with no global ambient, so only the lights contribute."""
    return Scene(light_model=LightModel(ambient=BLACK), lights=lights,
                 material=material or matte(), shading=Shading(**shading))


# --- hand-worked values ---------------------------------------------------------------------


def test_gl_defaults():
    # Default light: white, directional from +z; default material Ka 0.2, Kd 0.8; global 0.2.
    r = shade(Scene(), ORIGIN, UP_Z)
    assert r.color[0] == pytest.approx([0.2 * 0.2 + 0.8, 0.84, 0.84, 1.0])
    side = shade(Scene(), ORIGIN, np.array([[1.0, 0.0, 0.0]]))
    assert side.color[0, :3] == pytest.approx([0.04] * 3)  # ambient only: n.L = 0


def test_directional_diffuse_is_lambert():
    # diffuse = max(L.n, 0) * Id * Kd (slide 9); n at 60 degrees from L gives cos = 1/2.
    scene = lit([Light(position=(0.0, 0.0, 1.0, 0.0))], matte(kd=0.5))
    n = np.array([[math.sin(math.pi / 3), 0.0, math.cos(math.pi / 3)]])
    r = shade(scene, ORIGIN, n)
    assert r.n_dot_l[0, 0] == pytest.approx(0.5)
    assert r.diffuse[0, 0] == pytest.approx([0.25] * 3)
    assert r.color[0, :3] == pytest.approx([0.25] * 3)
    behind = shade(scene, ORIGIN, -n)
    assert behind.color[0, :3] == pytest.approx([0.0] * 3)  # max(., 0): no negative light


def test_diffuse_term_is_zero_behind_the_light():
    # With ambient light in the scene a negative diffuse term would darken the point below
    # its ambient colour: the clamp to [0, 1] cannot hide it here.
    light = Light(position=(0.0, 0.0, 1.0, 0.0), ambient=(0.2, 0.2, 0.2, 1.0))
    mat = dataclasses.replace(matte(kd=0.8, ks=1.0, shininess=5.0), ambient=(0.5, 0.5, 0.5, 1.0))
    scene = Scene(light_model=LightModel(ambient=(0.3, 0.3, 0.3, 1.0)), lights=[light],
                  material=mat)
    angles = np.radians([100.0, 120.0, 150.0, 180.0])  # from the light: n.L < 0
    n = np.stack([np.sin(angles), np.zeros(4), np.cos(angles)], axis=1)
    r = shade(scene, np.zeros((4, 3)), n)
    assert (r.n_dot_l[0] < 0).all()
    assert (r.diffuse[0] == 0.0).all() and (r.specular[0] == 0.0).all()
    # global ambient 0.3 * 0.5 + the light's ambient 0.2 * 0.5, and nothing taken away
    assert r.color[:, :3] == pytest.approx(np.full((4, 3), 0.25))


def test_phong_specular_at_many_points_follows_the_angles():
    """(R.E)^s against spherical trigonometry, not the vectors the core computes.

    On a plane, a light at polar angle tL and azimuth pL from the normal reflects to polar tL
    and azimuth pL + 180; the cosine between R and the direction to the eye (tE, pE) is
    cos tL cos tE - sin tL sin tE cos(pL - pE). A local viewer makes tE, pE differ at every
    point; lights below the horizon (tL > 90) give no specular however R.E comes out.
    """
    rng = np.random.default_rng(12)
    polar = np.radians([10.0, 25.0, 40.0, 55.0, 70.0, 85.0, 100.0, 130.0])
    azimuth = rng.uniform(0, 2 * np.pi, len(polar))
    # A random frame: the plane's normal, and two axes in it.
    frame = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    tangent, bitangent, normal = frame.T
    to_world = np.stack([tangent, bitangent, normal], axis=1)

    def direction(t, p):
        return to_world @ np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])

    lights = [Light(position=(*direction(t, p), 0.0), diffuse=BLACK)
              for t, p in zip(polar, azimuth)]
    eye_local = np.array([0.4, -0.3, 2.5])
    camera = Camera(eye=tuple(to_world @ eye_local), center=(0.0, 0.0, 0.0),
                    up=tuple(tangent))
    shininess = 7.0
    scene = dataclasses.replace(lit(lights, matte(kd=0.0, ks=1.0, shininess=shininess),
                                    specular="phong"), camera=camera)
    scene.light_model.local_viewer = True
    u, v = np.meshgrid(np.linspace(-2, 2, 25), np.linspace(-2, 2, 25))
    local = np.stack([u.ravel(), v.ravel(), np.zeros(u.size)], axis=1)
    r = shade(scene, local @ to_world.T, np.tile(normal, (len(local), 1)))

    to_eye = eye_local - local
    t_eye = np.arccos(to_eye[:, 2] / np.linalg.norm(to_eye, axis=1))
    p_eye = np.arctan2(to_eye[:, 1], to_eye[:, 0])
    checked = 0
    for i, (t, p) in enumerate(zip(polar, azimuth)):
        r_dot_e = np.cos(t) * np.cos(t_eye) - np.sin(t) * np.sin(t_eye) * np.cos(p - p_eye)
        assert r.spec_dot[i] == pytest.approx(r_dot_e, abs=1e-12)
        want = np.maximum(r_dot_e, 0) ** shininess if t < np.pi / 2 else np.zeros(len(local))
        assert r.specular[i][:, 0] == pytest.approx(want, abs=1e-12)
        checked += int(np.sum(want > 1e-3))
    assert checked > 1000  # most of the 625 x 6 lit points carry a visible highlight
    assert r.color[:, :3] == pytest.approx(np.clip(r.specular.sum(axis=0), 0, 1), abs=1e-12)


def test_directional_light_ignores_distance_and_the_w_scale():
    scene = lit([Light(position=(0.0, 0.0, 5.0, 0.0))])
    far = shade(scene, np.array([[0.0, 0.0, -1000.0]]), UP_Z)
    assert far.color[0, :3] == pytest.approx([1.0] * 3)


def test_phong_and_blinn_specular():
    # L at 30 degrees from N in the xz plane, infinite viewer along +z (E = N).
    theta = math.radians(30)
    light = Light(position=(math.sin(theta), 0.0, math.cos(theta), 0.0), diffuse=BLACK)
    mat = matte(kd=0.0, ks=1.0, shininess=10.0)
    blinn = shade(lit([light], mat, specular="blinn"), ORIGIN, UP_Z)
    phong = shade(lit([light], mat, specular="phong"), ORIGIN, UP_Z)
    # Blinn: H = normalize(L + E) is 15 degrees from N; spec = (N.H)^s (slide 12).
    assert blinn.spec_dot[0, 0] == pytest.approx(math.cos(math.radians(15)))
    assert blinn.color[0, 0] == pytest.approx(math.cos(math.radians(15)) ** 10)
    # Phong: R = 2 N (N.L) - L is 30 degrees on the other side; spec = (R.E)^s (slide 11).
    assert phong.spec_dot[0, 0] == pytest.approx(math.cos(math.radians(30)))
    assert phong.color[0, 0] == pytest.approx(math.cos(math.radians(30)) ** 10)
    assert blinn.color[0, 0] > phong.color[0, 0]  # Blinn's highlight is wider at the same s


def test_local_viewer_uses_the_true_direction_to_the_eye():
    light = Light(position=(0.0, 0.0, 1.0, 0.0), diffuse=BLACK)
    mat = matte(kd=0.0, ks=1.0, shininess=1.0)
    point = np.array([[3.0, 0.0, 0.0]])
    scene = lit([light], mat)  # eye at (0, 0, 3) looking at the origin
    infinite = shade(scene, point, UP_Z)
    assert infinite.color[0, 0] == pytest.approx(1.0)  # E = +z everywhere: H = N
    scene.light_model.local_viewer = True
    local = shade(scene, point, UP_Z)
    e = np.array([-3.0, 0.0, 3.0]) / math.sqrt(18)
    h = (np.array([0.0, 0.0, 1.0]) + e) / np.linalg.norm(np.array([0.0, 0.0, 1.0]) + e)
    assert local.color[0, 0] == pytest.approx(h[2])


def test_point_light_attenuation():
    # 1 / (c1 + c2 d + c3 d^2) with d = 2 (slide 13): 1 / (1 + 0.5 * 2 + 0.25 * 4) = 1/3.
    light = Light(position=(0.0, 0.0, 2.0, 1.0), attenuation=(1.0, 0.5, 0.25))
    r = shade(lit([light]), ORIGIN, UP_Z)
    assert r.attenuation[0, 0] == pytest.approx(1 / 3)
    assert r.color[0, :3] == pytest.approx([1 / 3] * 3)
    # The same light written with w = 0.5: (0, 0, 1, 0.5) is the point (0, 0, 2).
    half = dataclasses.replace(light, position=(0.0, 0.0, 1.0, 0.5))
    assert shade(lit([half]), ORIGIN, UP_Z).color == pytest.approx(r.color)


def test_attenuation_scales_ambient_too():
    light = Light(position=(0.0, 0.0, 2.0, 1.0), ambient=WHITE, diffuse=BLACK,
                  attenuation=(0.0, 0.0, 1.0))
    mat = dataclasses.replace(matte(), ambient=(0.4, 0.4, 0.4, 1.0))
    r = shade(lit([light], mat), ORIGIN, -UP_Z)  # facing away: only the light's ambient
    assert r.color[0, :3] == pytest.approx([0.4 / 4] * 3)


def spot_scene(cutoff: float, exponent: float) -> Scene:
    return lit([Light(position=(0.0, 0.0, 1.0, 1.0), spot_direction=(0.0, 0.0, -1.0),
                      spot_cutoff=cutoff, spot_exponent=exponent)])


def at_angle(degrees: float) -> np.ndarray:
    """A point on z = 0 seen from the light at (0, 0, 1) at this angle from the spot axis."""
    return np.array([[math.tan(math.radians(degrees)), 0.0, 0.0]])


def test_spot_inside_outside_and_on_the_edge():
    scene = spot_scene(cutoff=60.0, exponent=2.0)
    # spotEffect = max(spotDirection . lightDir, 0)^exponent inside (slide 15)
    axis = shade(scene, ORIGIN, UP_Z)
    assert axis.spot[0, 0] == pytest.approx(1.0)
    inside = shade(scene, at_angle(30.0), UP_Z)
    assert inside.spot[0, 0] == pytest.approx(math.cos(math.radians(30)) ** 2)
    just_in = shade(scene, at_angle(60.0 - 1e-6), UP_Z)
    assert just_in.spot[0, 0] == pytest.approx(0.25, abs=1e-6)  # cos(60)^2 at the edge
    just_out = shade(scene, at_angle(60.0 + 1e-6), UP_Z)
    assert just_out.spot[0, 0] == 0.0
    assert just_out.color[0, :3] == pytest.approx([0.0] * 3)


def test_spot_cutoff_180_is_no_spot_and_cutoff_90_is_a_half_space():
    no_spot = shade(spot_scene(180.0, 128.0), at_angle(80.0), UP_Z)
    assert no_spot.spot[0, 0] == 1.0
    assert spot_cos_cutoff(90.0) == 0.0 and spot_cos_cutoff(0.0) == 1.0
    # A point level with the light (90 degrees from the axis) is exactly on the edge: inside.
    level = np.array([[1.0, 0.0, 1.0]])
    r90 = shade(spot_scene(90.0, 0.0), level, UP_Z)
    assert r90.spot_cos[0, 0] == 0.0 and r90.spot[0, 0] == 1.0  # 0^0 = 1
    assert shade(spot_scene(90.0, 1.0), level, UP_Z).spot[0, 0] == 0.0
    behind = shade(spot_scene(90.0, 0.0), np.array([[0.0, 0.0, 2.0]]), UP_Z)
    assert behind.spot[0, 0] == 0.0


def test_spot_cutoff_0_lights_only_the_axis():
    scene = spot_scene(0.0, 5.0)
    assert shade(scene, ORIGIN, UP_Z).spot[0, 0] == 1.0
    assert shade(scene, at_angle(1e-3), UP_Z).spot[0, 0] == 0.0


def test_attenuation_does_not_apply_to_directional_lights_but_the_spot_does():
    light = Light(position=(0.0, 0.0, 1.0, 0.0), attenuation=(4.0, 1.0, 1.0))
    r = shade(lit([light]), ORIGIN, UP_Z)
    assert r.attenuation[0, 0] == 1.0 and r.spot[0, 0] == 1.0
    assert r.color[0, :3] == pytest.approx([1.0] * 3)
    # Spec 2.14.1 puts no w condition on the spot (and Mesa agrees): the light comes from +z,
    # so the direction from the light is -z, 45 degrees from this spot axis.
    spot = dataclasses.replace(light, spot_cutoff=60.0, spot_exponent=2.0,
                               spot_direction=(1.0, 0.0, -1.0))
    r = shade(lit([spot]), np.array([[0.0, 0.0, 0.0], [5.0, 5.0, -9.0]]), np.tile(UP_Z, (2, 1)))
    assert r.spot[0] == pytest.approx([0.5, 0.5])  # cos(45)^2, the same everywhere
    outside = dataclasses.replace(spot, spot_direction=(1.0, 0.0, 0.0))
    assert shade(lit([outside]), ORIGIN, UP_Z).spot[0, 0] == 0.0


def test_emission_and_global_ambient_and_sum_clamped():
    mat = Material(ambient=(0.5, 0.5, 0.5, 1.0), diffuse=WHITE, specular=BLACK,
                   emission=(0.3, 0.0, 0.0, 1.0), shininess=0.0)
    scene = Scene(light_model=LightModel(ambient=(0.2, 0.2, 0.2, 1.0)),
                  lights=[Light(position=(0.0, 0.0, 1.0, 0.0))], material=mat)
    r = shade(scene, ORIGIN, UP_Z)
    assert r.emission[0] == pytest.approx([0.3, 0.0, 0.0])
    assert r.global_ambient[0] == pytest.approx([0.1] * 3)
    assert r.unclamped[0] == pytest.approx([1.4, 1.1, 1.1])  # emission + 0.1 + diffuse 1
    assert r.color[0] == pytest.approx([1.0, 1.0, 1.0, 1.0])  # clamped to [0, 1]


def test_alpha_is_the_diffuse_alpha():
    mat = dataclasses.replace(matte(), diffuse=(1.0, 1.0, 1.0, 0.55))
    assert shade(lit([Light()], mat), ORIGIN, UP_Z).color[0, 3] == pytest.approx(0.55)


def test_several_lights_sum():
    red = Light(position=(0.0, 0.0, 1.0, 0.0), diffuse=(1.0, 0.0, 0.0, 1.0))
    green = Light(position=(0.0, 0.0, 1.0, 0.0), diffuse=(0.0, 0.5, 0.0, 1.0))
    off = Light(position=(0.0, 0.0, 1.0, 0.0), enabled=False)
    r = shade(lit([red, off, green]), ORIGIN, UP_Z)
    assert r.color[0, :3] == pytest.approx([1.0, 0.5, 0.0])
    assert not r.diffuse[1].any()  # the disabled light is not computed


def test_two_sided_lighting_uses_back_material_and_flipped_normal():
    light = Light(position=(0.0, 0.0, 1.0, 0.0))
    scene = lit([light], matte(kd=1.0))
    scene.back_material = dataclasses.replace(matte(), diffuse=(0.0, 0.0, 1.0, 1.0))
    # A back face whose normal points away from the light: seen from behind it faces it.
    n = np.array([[0.0, 0.0, -1.0]])
    one_sided = shade(scene, ORIGIN, n, front_facing=np.array([False]))
    assert one_sided.color[0, :3] == pytest.approx([0.0] * 3)
    scene.light_model.two_side = True
    two_sided = shade(scene, ORIGIN, n, front_facing=np.array([False]))
    assert two_sided.color[0, :3] == pytest.approx([0.0, 0.0, 1.0])
    assert two_sided.normal[0] == pytest.approx([0.0, 0.0, 1.0])
    front = shade(scene, ORIGIN, -n, front_facing=np.array([True]))
    assert front.color[0, :3] == pytest.approx([1.0] * 3)


def test_eye_space_light_moves_with_the_viewer():
    camera = Camera(eye=(2.0, 1.0, 3.0), center=(0.0, 0.0, 0.0), up=(0.0, 1.0, 0.0))
    headlight = Light(position=(0.0, 0.0, 0.0, 1.0), space="eye", spot_direction=(0, 0, -1),
                      spot_cutoff=5.0)
    world = Light(position=(2.0, 1.0, 3.0, 1.0), spot_direction=(-2.0, -1.0, -3.0),
                  spot_cutoff=5.0)
    pts = np.random.default_rng(1).uniform(-1, 1, (50, 3))
    nrm = np.random.default_rng(2).normal(size=(50, 3))
    a = shade(dataclasses.replace(lit([headlight]), camera=camera), pts, nrm)
    b = shade(dataclasses.replace(lit([world]), camera=camera), pts, nrm)
    assert np.allclose(a.color, b.color, atol=1e-12)
    assert a.spot.max() > 0  # the spot axis follows the view direction


def test_toon_bands_from_the_lecture():
    scene = lit([Light(position=(0.0, 0.0, 1.0, 0.0))], mode="toon")
    cosines = [0.99, 0.7, 0.3, 0.1, -0.5]
    normals = np.array([[math.sqrt(1 - c * c), 0.0, c] for c in cosines])
    r = shade(scene, np.zeros((5, 3)), normals)
    assert list(r.toon_band) == [0, 1, 2, 3, 3]
    expected = [(1.0, 0.5, 0.5), (0.6, 0.3, 0.3), (0.4, 0.2, 0.2), (0.2, 0.1, 0.1),
                (0.2, 0.1, 0.1)]
    assert r.color[:, :3] == pytest.approx(np.array(expected))


def test_color_material_replaces_ambient_and_diffuse():
    scene = Scene(lights=[Light(position=(0.0, 0.0, 1.0, 0.0))])
    colors = np.array([[0.5, 0.25, 0.0, 0.5]])
    r = shade(scene, ORIGIN, UP_Z, colors=colors)
    # global ambient 0.2 * colour + diffuse 1 * colour; alpha from the colour
    assert r.color[0] == pytest.approx([0.6, 0.3, 0.0, 0.5])


# --- numerical edge cases -------------------------------------------------------------------


def test_shininess_zero_is_pow_0_0_equals_1():
    # Spec 2.1.1: 0^0 = 1. With s = 0 the specular term is Ks * Is wherever n.L > 0,
    # even where n.H <= 0.
    light = Light(position=(1.0, 0.0, 0.01, 0.0), diffuse=BLACK)
    scene = lit([light], matte(kd=0.0, ks=0.5, shininess=0.0), specular="phong")
    scene.light_model.local_viewer = True
    scene.camera = Camera(eye=(5.0, 0.0, 0.1), center=(0.0, 0.0, 0.0))
    r = shade(scene, ORIGIN, UP_Z)
    assert r.n_dot_l[0, 0] > 0 and r.spec_dot[0, 0] < 0
    assert r.color[0, :3] == pytest.approx([0.5] * 3)
    facing_away = shade(scene, ORIGIN, -UP_Z)
    assert facing_away.color[0, :3] == pytest.approx([0.0] * 3)  # f = 0


@pytest.mark.parametrize("direction", [(1.0, 2.0, 3.0), (0.0, 0.0, 1.0), (-3.0, 0.5, 0.1)])
def test_w_to_zero_converges_to_the_directional_light(direction):
    rng = np.random.default_rng(7)
    pts = rng.uniform(-3, 3, (200, 3))
    nrm = rng.normal(size=(200, 3))
    base = Light(position=(*direction, 0.0), spot_exponent=50.0, spot_cutoff=80.0,
                 spot_direction=(-1.0, -1.0, -2.0))
    mat = matte(kd=0.7, ks=0.9, shininess=20.0)
    directional = shade(lit([base], mat), pts, nrm)
    for w in (1e-30, 1e-300, 5e-324):
        tiny = dataclasses.replace(base, position=(*direction, w))
        r = shade(lit([tiny], mat), pts, nrm)
        assert np.max(np.abs(r.color - directional.color)) <= 1e-9


def test_w_to_zero_with_distance_attenuation_tends_to_zero_without_overflow():
    # GL's definition is discontinuous at w = 0 when Kl or Kq > 0: the limit is 0, w = 0 is 1.
    light = Light(position=(1.0, 1.0, 1.0, 1e-300), attenuation=(1.0, 1.0, 1.0))
    r = shade(lit([light]), ORIGIN, UP_Z)
    assert r.attenuation[0, 0] == 0.0 and np.isfinite(r.color).all()


def test_light_exactly_at_the_point():
    light = Light(position=(0.0, 0.0, 0.0, 1.0), ambient=(0.5, 0.5, 0.5, 1.0),
                  attenuation=(2.0, 1.0, 1.0))
    mat = dataclasses.replace(matte(ks=1.0, shininess=0.0), ambient=WHITE)
    r = shade(lit([light], mat), ORIGIN, UP_Z)
    assert np.isfinite(r.color).all()
    assert r.n_dot_l[0, 0] == 0.0 and not r.diffuse.any() and not r.specular.any()
    assert r.attenuation[0, 0] == 0.5  # d = 0: 1 / Kc
    assert r.color[0, :3] == pytest.approx([0.25] * 3)  # the attenuated light ambient
    spot90 = dataclasses.replace(light, spot_cutoff=90.0, spot_exponent=0.0)
    assert shade(lit([spot90], mat), ORIGIN, UP_Z).spot[0, 0] == 1.0
    spot45 = dataclasses.replace(light, spot_cutoff=45.0)
    assert shade(lit([spot45], mat), ORIGIN, UP_Z).spot[0, 0] == 0.0


def test_attenuation_coefficients_summing_to_zero():
    light = Light(position=(0.0, 0.0, 1.0, 1.0), attenuation=(0.0, 0.0, 0.0))
    r = shade(lit([light]), ORIGIN, UP_Z)
    assert r.attenuation[0, 0] == ATTENUATION_MAX
    assert r.color[0, :3] == pytest.approx([1.0] * 3)
    # ... and Kc = 0 with the light on the point
    on = dataclasses.replace(light, position=(0.0, 0.0, 0.0, 1.0), attenuation=(0.0, 1.0, 0.0))
    r = shade(lit([on]), ORIGIN, UP_Z)
    assert r.attenuation[0, 0] == ATTENUATION_MAX and np.isfinite(r.color).all()


def test_spot_exponent_128_and_zero_spot_direction():
    steep = spot_scene(90.0, 128.0)
    r = shade(steep, at_angle(45.0), UP_Z)
    assert r.spot[0, 0] == pytest.approx(math.cos(math.radians(45)) ** 128)
    zero = lit([Light(position=(0.0, 0.0, 1.0, 1.0), spot_direction=(0.0, 0.0, 0.0),
                      spot_cutoff=30.0)])
    r = shade(zero, ORIGIN, UP_Z)
    assert r.spot_cos[0, 0] == 0.0 and r.spot[0, 0] == 0.0


@pytest.mark.parametrize("length", [1.0, 1e-30, 1e30, 1e-300, 1e300])
def test_normal_length_does_not_matter(length):
    scene = lit([Light(position=(1.0, 2.0, 3.0, 1.0))], matte(kd=0.8, ks=0.5, shininess=30))
    n = np.array([[0.3, -0.2, 0.9]])
    ref = shade(scene, ORIGIN + 0.1, n)
    assert np.allclose(shade(scene, ORIGIN + 0.1, n * length).color, ref.color, atol=1e-15)


def test_zero_normal_gets_ambient_and_emission_only():
    scene = Scene(lights=[Light(position=(0.0, 0.0, 1.0, 0.0))])
    r = shade(scene, ORIGIN, np.zeros((1, 3)))
    assert r.color[0, :3] == pytest.approx([0.04] * 3)
    assert (r.normal == 0).all()


def test_far_from_the_origin():
    scene = lit([Light(position=(1e6, 1e6, 1e6, 1.0), attenuation=(1.0, 1e-3, 1e-6))],
                matte(kd=1.0, ks=1.0, shininess=128.0))
    scene.light_model.local_viewer = True
    pts = np.array([[1e6, 1e6, 1e6 - 1.0], [-1e6, -1e6, -1e6], [1e6, -1e6, 0.0]])
    r = shade(scene, pts, np.ones((3, 3)))
    assert np.isfinite(r.color).all()
    assert r.color[0, 0] > 0.5  # a point 1 unit below the light, facing it


def test_normalize_keeps_zero_and_handles_extremes():
    v = np.array([[0.0, 0.0, 0.0], [1e-320, 0.0, 0.0], [1e308, 1e308, 0.0], [3.0, 4.0, 0.0]])
    u = safe_normalize(v)
    assert (u[0] == 0).all()
    assert u[1] == pytest.approx([1.0, 0.0, 0.0])
    assert u[2] == pytest.approx([math.sqrt(0.5)] * 2 + [0.0])
    assert u[3] == pytest.approx([0.6, 0.8, 0.0])


def test_float32_agrees_with_float64():
    scene = Scene(lights=[Light(position=(-2.0, 2.0, 2.0, 1.0))],
                  material=Material.from_preset("pewter"))
    rng = np.random.default_rng(3)
    pts, nrm = rng.uniform(-1, 1, (1000, 3)), rng.normal(size=(1000, 3))
    a = shade(scene, pts, nrm).color
    b = shade(scene, pts, nrm, dtype=np.float32).color
    assert b.dtype == np.float32
    assert np.max(np.abs(a - b)) < 1e-5


# --- properties over the whole valid parameter space ---------------------------------------


def assert_lighting_is_sane(scene: Scene, r) -> None:
    """What holds for every valid scene, beyond what the final clamp guarantees anyway.

    Every term is finite and none is negative (light never takes light away), the factors are
    in range, a light behind the surface adds no diffuse and no specular, the sum before the
    clamp is at least the emission and global ambient, and the alpha is Kd's of the side.
    """
    for term in (r.ambient, r.diffuse, r.specular, r.attenuation, r.spot, r.unclamped,
                 r.color):
        assert np.isfinite(term).all()
    for name in ("ambient", "diffuse", "specular"):
        assert (getattr(r, name) >= 0).all(), f"a negative {name} term"
    # GL's max(-L.S, 0)^exponent, no clamp at 1: a cosine of two unit vectors may round to
    # 1 + 2^-52 on the axis, as in GL (the grader's mistakes depend on the formula as written)
    assert ((r.spot >= 0) & (r.spot <= 1 + 4 * np.finfo(r.spot.dtype).eps)).all()
    assert ((r.attenuation >= 0) & (r.attenuation <= ATTENUATION_MAX)).all()
    behind = r.n_dot_l <= 0
    assert (r.diffuse[behind] == 0).all() and (r.specular[behind] == 0).all()
    assert (r.unclamped >= r.emission + r.global_ambient).all()
    if scene.shading.mode != "toon":
        assert (r.color[:, :3] == np.clip(r.unclamped, 0, 1)).all()
    kd_alpha = np.where(r.front, scene.material.diffuse[3], scene.back_material.diffuse[3])
    assert (r.color[:, 3] == kd_alpha).all()


@given(scenes(), surface_points())
def test_any_valid_scene_lights_sanely(scene, points):
    positions, normals, front = points
    assert_lighting_is_sane(scene, shade(scene, positions, normals, front))


def test_a_cutoff_0_spot_on_its_axis_is_lit_and_at_most_a_rounding_above_1():
    # Found by the property above: an eye-space directional spot along -z seen from a camera
    # looking up +y; the light's direction and its axis, both mapped to the world, gave a spot
    # cosine of 1 + 2^-52 (so the factor is that too, as GL's formula gives it).
    camera = Camera(eye=(0.0, 0.0, 0.0), center=(0.0, 2.0, 0.25), up=(0.0, 0.0, 1.0),
                    fovy=1.0, near=1.0, far=2.0)
    light = Light(position=(0.0, 0.0, 1.0, 0.0), space="eye", spot_direction=(0.0, 0.0, -1.0),
                  spot_exponent=1.0, spot_cutoff=0.0)
    scene = dataclasses.replace(Scene(), camera=camera, lights=[light])
    rng = np.random.default_rng(0)
    pts, nrm = rng.uniform(-1, 1, (64, 3)), rng.normal(size=(64, 3))
    r = shade(scene, pts, nrm)
    assert (r.spot_cos >= 1).any()  # the axis: the cone's only direction, lit
    on_axis = r.spot_cos >= 1
    assert ((r.spot >= 0) & (r.spot <= 1 + 4 * np.finfo(float).eps)).all()
    assert np.allclose(r.spot[on_axis], 1, rtol=0, atol=4 * np.finfo(float).eps)
    assert (r.spot[~on_axis] == 0).all()  # a cutoff of 0: nothing off the axis


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def moved(scene: Scene, rot: np.ndarray, t: np.ndarray) -> Scene:
    """The whole scene moved rigidly (eye-space lights ride along with the camera)."""
    out = scene.copy()
    cam = out.camera
    out.camera = dataclasses.replace(
        cam, eye=tuple(rot @ cam.eye + t), center=tuple(rot @ cam.center + t),
        up=tuple(rot @ cam.up))
    lights = []
    for light in out.lights:
        if light.space == "world":
            p = np.asarray(light.position)
            light = dataclasses.replace(
                light, position=(*(rot @ p[:3] + p[3] * t), p[3]),
                spot_direction=tuple(rot @ light.spot_direction))
        lights.append(light)
    out.lights = lights
    return out


def near_a_discontinuity(scene: Scene, r, margin: float) -> np.ndarray:
    """Points where a tiny perturbation may legitimately flip the result.

    The equation has steps (f switches at n.L = 0, the spot cone edge, toon thresholds) and
    infinite slopes (x^s near x = 0 for s < 1): rounding of the moved coordinates may land on
    either side. These points are excluded from exact comparisons.
    """
    bad = np.zeros(r.color.shape[0], dtype=bool)
    for i, light in scene.enabled_lights():
        bad |= np.abs(r.n_dot_l[i]) < margin
        bad |= np.abs(r.spec_dot[i]) < margin
        if light.is_spot:
            bad |= np.abs(r.spot_cos[i] - spot_cos_cutoff(light.spot_cutoff)) < margin
            bad |= np.abs(r.spot_cos[i]) < margin
    if r.toon_intensity is not None:
        for t in scene.shading.toon_thresholds:
            bad |= np.abs(r.toon_intensity - t) < margin
    return bad


@given(scenes(limit=100.0), surface_points(limit=10.0), st.integers(0, 2**32 - 1))
@settings(max_examples=150)
def test_unchanged_when_everything_moves_rigidly(scene, points, seed):
    positions, normals, front = points
    rng = np.random.default_rng(seed)
    rot, t = random_rotation(rng), rng.uniform(-20, 20, 3)
    with np.errstate(under="ignore"):  # moving 1e-300 coordinates underflows, harmlessly
        a = shade(scene, positions, normals, front)
        b = shade(moved(scene, rot, t), positions @ rot.T + t, normals @ rot.T, front)
        ok = ~(near_a_discontinuity(scene, a, 1e-6) | near_a_discontinuity(scene, b, 1e-6))
        # Points almost on a positional light: their direction is lost in rounding.
        for _, light in scene.enabled_lights():
            if not light.is_directional:
                p = light_in_world(light, scene).position
                dist = np.linalg.norm(p[:3] - p[3] * positions, axis=1)
                ok &= dist > 1e-6 * max(1.0, np.abs(p[:3]).max(), np.abs(positions).max())
    assert np.abs(a.color - b.color)[ok].max(initial=0.0) <= 1e-6


def brighter(value: tuple[float, ...], amount: tuple[float, ...]) -> tuple[float, ...]:
    return tuple(min(1.0, v + a) for v, a in zip(value, amount))


@given(scenes(), surface_points(), st.tuples(*[st.floats(0.0, 1.0)] * 3))
def test_more_diffuse_reflectance_never_darkens(scene, points, extra):
    positions, normals, front = points
    before = shade(scene, positions, normals, front)
    more = scene.copy()
    for side in ("material", "back_material"):
        m = getattr(more, side)
        setattr(more, side, dataclasses.replace(
            m, diffuse=(*brighter(m.diffuse[:3], extra), m.diffuse[3])))
    after = shade(more, positions, normals, front)
    assert (after.color[:, :3] >= before.color[:, :3] - 1e-12).all()


@given(scenes(), surface_points(), st.floats(0.0, 1.0))
def test_brighter_lights_and_ambient_never_darken(scene, points, extra):
    positions, normals, front = points
    before = shade(scene, positions, normals, front)
    more = scene.copy()
    more.light_model = dataclasses.replace(
        more.light_model, ambient=(*brighter(more.light_model.ambient[:3], (extra,) * 3), 1.0))
    more.lights = [dataclasses.replace(
        light, diffuse=(*brighter(light.diffuse[:3], (extra,) * 3), 1.0),
        specular=(*brighter(light.specular[:3], (extra,) * 3), 1.0)) for light in more.lights]
    after = shade(more, positions, normals, front)
    assert (after.color[:, :3] >= before.color[:, :3] - 1e-12).all()


@given(scenes(), surface_points(), st.floats(0.0, 10.0))
def test_more_attenuation_never_brightens(scene, points, extra):
    positions, normals, front = points
    before = shade(scene, positions, normals, front)
    more = scene.copy()
    more.lights = [dataclasses.replace(light, attenuation=tuple(
        k + extra for k in light.attenuation)) for light in more.lights]
    after = shade(more, positions, normals, front)
    assert (after.color[:, :3] <= before.color[:, :3] + 1e-12).all()
