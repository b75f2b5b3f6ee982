"""Hypothesis strategies for valid scenes: the whole parameter space and its corners."""

from __future__ import annotations

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from pv112demo.materials import presets
from pv112demo.scene import (
    COORD_LIMIT,
    LIGHT_SPACES,
    MAX_LIGHTS,
    MAX_VERTEX_INDEX,
    NORMAL_MATRICES,
    SCALE_FACTOR,
    SHADING_MODES,
    SHAPE_NORMAL_MODES,
    SHAPES,
    SHOW_NORMALS,
    SPECULAR_MODELS,
    Camera,
    Light,
    LightModel,
    Material,
    Model,
    Scene,
    SceneError,
    Shading,
    validate_scene,
)

unit = st.floats(0.0, 1.0)
color4 = st.tuples(unit, unit, unit, unit)
color3 = st.tuples(unit, unit, unit)


def coords(limit: float = COORD_LIMIT) -> st.SearchStrategy[float]:
    """Coordinates: mostly scene-sized, sometimes anywhere up to the limit, with corners."""
    return st.one_of(
        st.floats(-5.0, 5.0),
        st.floats(-limit, limit),
        st.sampled_from([0.0, -limit, limit, 1e-30, -1e-30]),
    )


def vec3(limit: float = COORD_LIMIT) -> st.SearchStrategy[tuple[float, float, float]]:
    return st.tuples(coords(limit), coords(limit), coords(limit))


w_values = st.one_of(st.sampled_from([0.0, 1.0, 1e-30, 1e-300, 0.5]), unit)
attenuation_coefficient = st.one_of(
    st.just(0.0), st.floats(0.0, 5.0), st.floats(1e-30, 1e6), st.sampled_from([1e-30, 1e6]),
).map(lambda k: k if k == 0.0 or k >= 1e-30 else 0.0)  # (0, 1e-30) is not a valid value


@st.composite
def lights(draw, limit: float = COORD_LIMIT) -> Light:
    return Light(
        position=(*draw(vec3(limit)), draw(w_values)),
        space=draw(st.sampled_from(LIGHT_SPACES)),
        ambient=draw(color4),
        diffuse=draw(color4),
        specular=draw(color4),
        spot_direction=draw(vec3(limit)),
        spot_exponent=draw(st.one_of(st.floats(0.0, 128.0), st.sampled_from([0.0, 128.0]))),
        spot_cutoff=draw(st.one_of(st.floats(0.0, 90.0), st.sampled_from([0.0, 90.0, 180.0]))),
        attenuation=draw(st.tuples(*[attenuation_coefficient] * 3)),
        enabled=draw(st.booleans()),
    )


@st.composite
def materials(draw) -> Material:
    if draw(st.booleans()):
        m = Material.from_preset(draw(st.sampled_from(sorted(presets()))))
        return m
    return Material(draw(color4), draw(color4), draw(color4), draw(color4),
                    draw(st.one_of(st.floats(0.0, 128.0), st.sampled_from([0.0, 128.0]))))


@st.composite
def cameras(draw, limit: float = 50.0) -> Camera:
    eye = draw(vec3(limit))
    center = draw(vec3(limit))
    up = draw(st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)))
    near = draw(st.floats(1e-3, 10.0))
    far = near + draw(st.floats(1e-3, 100.0))
    return Camera(eye, center, up, draw(st.floats(1.0, 179.0)), near, far)


#: Scale factors: either sign, the smallest and largest magnitudes allowed, and ordinary ones.
scale_factors = st.one_of(
    st.sampled_from([1.0, -1.0, 2.0, 0.5, SCALE_FACTOR.least, -SCALE_FACTOR.least,
                     SCALE_FACTOR.high, SCALE_FACTOR.low]),
    st.floats(SCALE_FACTOR.least, SCALE_FACTOR.high).flatmap(
        lambda x: st.sampled_from([x, -x])),
)


@st.composite
def models(draw, limit: float = COORD_LIMIT) -> Model:
    """A built-in shape with any transform, normal matrix and drawn normals."""
    q = draw(st.tuples(*[st.floats(-1.0, 1.0)] * 4))
    assume(sum(c * c for c in q) > 1e-6)
    return Model(
        shape=draw(st.sampled_from(sorted(SHAPES))),
        normals=draw(st.sampled_from(SHAPE_NORMAL_MODES)),
        orientation=q,
        vertex_colors=draw(st.booleans()),
        scale=draw(st.tuples(scale_factors, scale_factors, scale_factors)),
        translation=draw(vec3(limit)),
        normal_matrix=draw(st.sampled_from(NORMAL_MATRICES)),
        show_normals=draw(st.sampled_from(SHOW_NORMALS)),
        normal_length=draw(st.one_of(st.floats(1e-3, 10.0), st.sampled_from([10.0, 1e-300]))),
        picked_vertex=draw(st.one_of(st.just(-1), st.integers(0, 100),
                                     st.just(MAX_VERTEX_INDEX))),
    )


@st.composite
def scenes(draw, limit: float = COORD_LIMIT, max_lights: int = MAX_LIGHTS,
           modes: tuple[str, ...] = SHADING_MODES) -> Scene:
    scene = Scene(
        camera=draw(cameras()),
        light_model=LightModel(draw(color4), draw(st.booleans()), draw(st.booleans())),
        lights=draw(st.lists(lights(limit), min_size=0, max_size=max_lights)),
        material=draw(materials()),
        back_material=draw(materials()),
        shading=Shading(mode=draw(st.sampled_from(modes)),
                        specular=draw(st.sampled_from(SPECULAR_MODELS)),
                        background=draw(color3)),
        model=draw(models(limit)),
    )
    try:
        validate_scene(scene)
    except SceneError:
        assume(False)  # a degenerate camera (eye == center, up parallel): not a valid scene
    return scene


@st.composite
def surface_points(draw, count: int = 16, limit: float = COORD_LIMIT):
    """(positions, normals, front_facing) with corner cases mixed in."""
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    scale = draw(st.sampled_from([1.0, 3.0, 1e3, limit]))
    positions = rng.uniform(-scale, scale, (count, 3))
    normals = rng.normal(size=(count, 3))
    lengths = draw(st.sampled_from([1.0, 1e-30, 1e30, 0.0, "mixed"]))
    if lengths == "mixed":
        normals *= rng.choice([1.0, 1e-30, 1e30, 0.0], size=(count, 1))
    else:
        normals *= lengths
    front = rng.random(count) < 0.5
    return positions, normals, front
