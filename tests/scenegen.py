"""Random valid scenes that put a model in view, for rendering tests (numpy RNG, seeded)."""

from __future__ import annotations

import numpy as np

from pv112demo.materials import presets
from pv112demo.scene import (
    SHADING_MODES,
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
from pv112demo.transforms import axis_angle_quaternion

SHAPES_FOR_RENDER = ("torus", "sphere", "icosphere", "teapot", "cube", "plane", "cylinder",
                     "cone")


def rgba(rng: np.random.Generator, alpha: bool = False) -> tuple[float, ...]:
    c = rng.random(4)
    c[rng.random(4) < 0.1] = 0.0
    if not alpha:
        c[3] = 1.0
    return tuple(float(x) for x in c)


def unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def random_light(rng: np.random.Generator, index: int) -> Light:
    kind = rng.choice(["directional", "point", "spot", "directional_spot"], p=[.3, .3, .3, .1])
    direction = unit(rng)
    if kind.startswith("directional"):
        position = (*direction * rng.uniform(0.1, 5), 0.0)
    else:
        w = float(rng.choice([1.0, rng.uniform(0.2, 1.0)]))
        p = direction * rng.uniform(1.5, 5.0)
        position = (*(p * w), w)
    spot = kind in ("spot", "directional_spot")
    cutoff = float(rng.choice([rng.uniform(5, 90), 90.0, 45.0])) if spot else 180.0
    # A spot aimed roughly at the model, so its cone shows.
    aim = -np.asarray(position[:3]) + rng.normal(scale=0.4, size=3)
    k = [float(rng.choice([0.0, rng.uniform(0, 2)])) for _ in range(3)]
    k[0] = max(k[0], 0.2)
    return Light(
        position=tuple(float(x) for x in position),
        space=str(rng.choice(["world", "eye"])),
        ambient=rgba(rng) if rng.random() < 0.5 else (0.0, 0.0, 0.0, 1.0),
        diffuse=rgba(rng),
        specular=rgba(rng),
        spot_direction=tuple(float(x) for x in aim),
        spot_exponent=float(rng.choice([0.0, rng.uniform(0, 128), 128.0])),
        spot_cutoff=cutoff,
        attenuation=tuple(k),
        enabled=bool(rng.random() < 0.9) or index == 0,
    )


def random_material(rng: np.random.Generator) -> Material:
    if rng.random() < 0.3:
        return Material.from_preset(str(rng.choice(sorted(presets()))))
    shininess = float(rng.choice([rng.uniform(1, 128), 128.0, rng.uniform(0, 1)]))
    return Material(rgba(rng), rgba(rng, alpha=True), rgba(rng),
                    rgba(rng) if rng.random() < 0.3 else (0, 0, 0, 1), shininess)


def random_camera(rng: np.random.Generator) -> Camera:
    eye = unit(rng) * rng.uniform(2.6, 4.5)
    center = rng.normal(scale=0.2, size=3)
    up = unit(rng)
    return Camera(tuple(map(float, eye)), tuple(map(float, center)), tuple(map(float, up)),
                  float(rng.uniform(40, 70)), 0.5, 10.0)


def random_scene(rng: np.random.Generator, modes: tuple[str, ...] = SHADING_MODES,
                 shapes: tuple[str, ...] = SHAPES_FOR_RENDER, max_lights: int = 8) -> Scene:
    """A random valid scene with a model in front of the camera."""
    while True:
        lights = [random_light(rng, i) for i in range(int(rng.integers(1, max_lights + 1)))]
        q = axis_angle_quaternion(unit(rng), float(rng.uniform(0, 360)))
        scene = Scene(
            camera=random_camera(rng),
            light_model=LightModel(rgba(rng), bool(rng.random() < 0.5),
                                   bool(rng.random() < 0.5)),
            lights=lights,
            material=random_material(rng),
            back_material=random_material(rng),
            model=Model(shape=str(rng.choice(shapes)), orientation=tuple(q)),
            shading=Shading(mode=str(rng.choice(modes)),
                            specular=str(rng.choice(["blinn", "phong"])),
                            background=(0.2, 0.2, 0.2)),
        )
        try:
            return validate_scene(scene)
        except SceneError as e:
            # A degenerate random camera (up along the view): draw again. Anything else is a
            # value this generator should never make.
            if not str(e).startswith("scene: camera."):
                raise
