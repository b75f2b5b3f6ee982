"""Shader programs specialized to a scene: feature keys, #defines, a compile cache, uniforms.

A scene is reduced to a small :class:`FeatureKey` (shading mode, and per enabled light its
kind, whether it attenuates with distance and whether it has a specular term; two-sided,
local viewer, emission, specular model, colour material; which terms of the equation
``[shading] terms`` draws). The key becomes a few ``#define``
lines in front of ``shaders/surface.vert`` and ``shaders/surface.frag``; everything else (the
numbers a slider moves) is a uniform. Each key compiles once: dragging a slider that keeps the
key compiles nothing. The *general* program has every feature compiled in and decided by
uniforms at run time; it draws the same picture and exists to measure what specialization
saves.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import moderngl
import numpy as np

from pv112demo import i18n, resources
from pv112demo.scene import TERMS, Material, Scene
from pv112demo.shading import light_in_world, viewer_direction

# The source tree's shaders/ in a checkout, the package's copy when installed.
SHADER_DIR = resources.SHADER_DIR
GLSL_VERSION = "#version 330 core"

#: Programs that are not lit: their key ignores lights and materials.
UNLIT_MODES = ("gbuffer", "constant")


@dataclass(frozen=True)
class LightFeatures:
    """What one enabled light needs compiled in."""

    positional: bool   # w != 0
    spot: bool         # cutoff != 180 (a directional light can have a cone too)
    attenuated: bool   # Kl or Kq > 0 (positional lights only)
    specular: bool     # light and material specular not both black

    @property
    def kind(self) -> str:
        """"directional", "point" or "spot" (+ "directional spot")."""
        base = "point" if self.positional else "directional"
        if self.spot:
            return "spot" if self.positional else "directional spot"
        return base


@dataclass(frozen=True)
class FeatureKey:
    """Everything that changes the shader's code, and nothing that changes only numbers."""

    mode: str                                   # gouraud, phong, flat, toon, gbuffer, constant
    lights: tuple[LightFeatures, ...] = ()
    two_side: bool = False
    local_viewer: bool = False
    emission: bool = False
    specular_phong: bool = False
    color_material: bool = False
    global_ambient: bool = True                 # the terms drawn ([shading] terms); emission
    ambient: bool = True                        # and specular are in `emission` and in each
    diffuse: bool = True                        # light's `specular`
    general: bool = False

    def describe(self) -> str:
        """One line for the UI: what this program computes (in the language in use).

        (``i18n._`` spelled out: this module's loops use ``_`` as a throwaway name.)
        """
        mode = i18n._(MODES.get(self.mode, self.mode))
        if self.general:
            return i18n._("{mode}, general (all features, decided by uniforms)").format(
                mode=mode)
        kinds = ", ".join(
            i18n._(LIGHT_KINDS[light.kind])
            + (" " + i18n._("+ attenuation") if light.attenuated else "")
            + ("" if light.specular else " " + i18n._("(no specular)"))
            for light in self.lights)
        n = len(self.lights)
        parts = [mode, i18n.n_("{n} light: {kinds}", "{n} lights: {kinds}", n).format(
            n=n, kinds=kinds) if self.lights else i18n._("no lights")]
        flags = [i18n._(name) for name, on in (
            (i18n.N_("two-sided"), self.two_side), (i18n.N_("local viewer"), self.local_viewer),
            (i18n.N_("emission"), self.emission), (i18n.N_("Phong specular"), self.specular_phong),
            (i18n.N_("colour material"), self.color_material)) if on]
        off = [i18n._(name) for name, on in (
            (i18n.N_("global ambient"), self.global_ambient), (i18n.N_("ambient"), self.ambient),
            (i18n.N_("diffuse"), self.diffuse)) if not on]
        if off:
            flags.append(i18n._("without {terms}").format(terms=", ".join(off)))
        return "; ".join(parts + flags)


#: The shading modes and light kinds of a feature key, as the UI calls them.
MODES = {"gouraud": i18n.N_("Gouraud"), "phong": i18n.N_("Phong"), "flat": i18n.N_("flat"),
         "toon": i18n.N_("toon")}
LIGHT_KINDS = {"directional": i18n.N_("directional"), "point": i18n.N_("point"),
               "spot": i18n.N_("spot"), "directional spot": i18n.N_("directional spot")}


def _black(rgb: tuple[float, ...]) -> bool:
    return all(c == 0.0 for c in rgb[:3])


def _materials(scene: Scene) -> list[Material]:
    return [scene.material, scene.back_material] if scene.light_model.two_side else \
        [scene.material]


def feature_key(scene: Scene, mode: str | None = None, general: bool = False,
                color_material: bool = False) -> FeatureKey:
    """The feature key of a scene.

    Args:
        scene: The scene.
        mode: Override the scene's shading mode ("gbuffer" and "constant" are unlit passes).
        general: The general program (every feature, uniforms decide).
        color_material: The mesh has vertex colours and the scene uses them.
    """
    mode = mode or scene.shading.mode
    if mode in UNLIT_MODES:
        return FeatureKey(mode=mode, color_material=color_material and mode == "gbuffer")
    if general:
        return FeatureKey(mode=mode, general=True)
    mats = _materials(scene)
    terms = set(scene.shading.terms)
    material_specular = any(not _black(m.specular) for m in mats) and "specular" in terms
    lights = []
    for _, light in scene.enabled_lights():
        attenuated = (not light.is_directional) and (light.attenuation[1] > 0.0
                                                     or light.attenuation[2] > 0.0)
        specular = material_specular and not _black(light.specular)
        lights.append(LightFeatures(not light.is_directional, light.is_spot, attenuated,
                                    specular))
    if mode == "toon":
        # Toon uses only the first light's direction: the rest would be dead code. Its bands
        # replace the whole equation, so the terms do not apply.
        lights = [LightFeatures(lights[0].positional, False, False, False)] if lights else []
        terms = set(TERMS)
    elif not terms & {"ambient", "diffuse", "specular"}:
        lights = []  # no term of any light is drawn: the loop over lights is dead code
    return FeatureKey(
        mode=mode,
        lights=tuple(lights),
        two_side=scene.light_model.two_side,
        local_viewer=scene.light_model.local_viewer and mode != "toon",
        emission=(any(not _black(m.emission) for m in mats) and "emission" in terms
                  and mode != "toon"),
        specular_phong=scene.shading.specular == "phong" and mode != "toon",
        color_material=color_material,
        global_ambient="global_ambient" in terms,
        ambient="ambient" in terms,
        diffuse="diffuse" in terms,
    )


def _glsl_bool(b: bool) -> str:
    return "true" if b else "false"


def defines(key: FeatureKey) -> str:
    """The ``#define`` block for a feature key."""
    shading = {"gouraud": "SHADING_GOURAUD", "phong": "SHADING_PHONG", "flat": "SHADING_FLAT",
               "toon": "SHADING_TOON", "gbuffer": "GBUFFER", "constant": "SHADING_CONSTANT"}
    lines = [f"#define {shading[key.mode]}"]
    if key.general:
        lines += ["#define GENERAL", "#define COLOR_ATTRIBUTE 1"]
        return "\n".join(lines) + "\n"
    if key.mode in UNLIT_MODES:
        return "\n".join(lines + [f"#define COLOR_ATTRIBUTE {int(key.color_material)}"]) + "\n"
    n = len(key.lights)
    lines.append(f"#define NUM_LIGHTS {n}")
    if n:
        for name, attr in (("LIGHT_POSITIONAL", "positional"), ("LIGHT_SPOT", "spot"),
                           ("LIGHT_ATTENUATED", "attenuated"), ("LIGHT_SPECULAR", "specular")):
            flags = ", ".join(_glsl_bool(getattr(light, attr)) for light in key.lights)
            lines.append(f"#define {name} bool[]({flags})")
    lines += [
        f"#define TWO_SIDE {_glsl_bool(key.two_side)}",
        f"#define LOCAL_VIEWER {_glsl_bool(key.local_viewer)}",
        f"#define EMISSION {_glsl_bool(key.emission)}",
        f"#define SPECULAR_PHONG {_glsl_bool(key.specular_phong)}",
        f"#define COLOR_MATERIAL {_glsl_bool(key.color_material)}",
        f"#define COLOR_ATTRIBUTE {1 if key.color_material else 0}",
    ]
    # Terms are drawn unless left out (features.glsl defaults them to true): the usual key
    # stays a few lines.
    lines += [f"#define {name.upper()} false" for name in ("global_ambient", "ambient",
                                                           "diffuse") if not getattr(key, name)]
    return "\n".join(lines) + "\n"


_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.MULTILINE)


def load_source(name: str, header: str = "", shader_dir: Path = SHADER_DIR) -> str:
    """A shader file with its ``#include "file"`` lines replaced and ``header`` in front.

    Each file is included at most once per source (like ``#pragma once``).
    """
    seen: set[str] = set()

    def expand(file: str) -> str:
        if file in seen:
            return ""
        seen.add(file)
        text = (shader_dir / file).read_text("utf-8")
        return _INCLUDE.sub(lambda m: expand(m.group(1)), text)

    return f"{GLSL_VERSION}\n{header}{expand(name)}"


def program_sources(key: FeatureKey) -> tuple[str, str]:
    """(vertex, fragment) source of a feature key, as compiled."""
    header = defines(key)
    return load_source("surface.vert", header), load_source("surface.frag", header)


class ProgramCache:
    """Compiles each feature key once.

    Attributes:
        compiles: How many programs have been compiled (tests check sliders compile nothing).
    """

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.programs: dict[FeatureKey, moderngl.Program] = {}
        self.compiles = 0

    def get(self, key: FeatureKey) -> moderngl.Program:
        """The program for ``key``, compiled on first use."""
        prog = self.programs.get(key)
        if prog is None:
            vs, fs = program_sources(key)
            prog = self.ctx.program(vertex_shader=vs, fragment_shader=fs)
            self.programs[key] = prog
            self.compiles += 1
        return prog

    def release(self) -> None:
        """Free every program."""
        for prog in self.programs.values():
            prog.release()
        self.programs.clear()


def _set(prog: moderngl.Program, name: str, value) -> None:
    # The compiler drops uniforms a specialized program does not use; skip those.
    if name in prog:
        prog[name].value = value


def _material_uniforms(prog: moderngl.Program, prefix: str, m: Material) -> None:
    _set(prog, f"{prefix}.ambient", tuple(m.ambient))
    _set(prog, f"{prefix}.diffuse", tuple(m.diffuse))
    _set(prog, f"{prefix}.specular", tuple(m.specular[:3]))
    _set(prog, f"{prefix}.emission", tuple(m.emission[:3]))
    _set(prog, f"{prefix}.shininess", m.shininess)


def set_lighting_uniforms(prog: moderngl.Program, scene: Scene, key: FeatureKey) -> None:
    """Fill the lighting uniforms of ``prog`` (compiled for ``key``) from the scene."""
    enabled = scene.enabled_lights()
    if key.mode == "toon":
        enabled = enabled[:1]
    for slot, (_, light) in enumerate(enabled):
        lw = light_in_world(light, scene)
        base = f"lights[{slot}]"
        _set(prog, f"{base}.position", tuple(float(c) for c in lw.position))
        _set(prog, f"{base}.ambient", tuple(light.ambient[:3]))
        _set(prog, f"{base}.diffuse", tuple(light.diffuse[:3]))
        _set(prog, f"{base}.specular", tuple(light.specular[:3]))
        _set(prog, f"{base}.spot_direction", tuple(float(c) for c in lw.spot_direction))
        _set(prog, f"{base}.spot_exponent", light.spot_exponent)
        _set(prog, f"{base}.spot_cos_cutoff", lw.spot_cos_cutoff)
        _set(prog, f"{base}.attenuation", tuple(light.attenuation))
    _material_uniforms(prog, "front_material", scene.material)
    _material_uniforms(prog, "back_material", scene.back_material)
    _set(prog, "global_ambient", tuple(scene.light_model.ambient[:3]))
    _set(prog, "eye_position", tuple(float(c) for c in scene.camera.eye))
    _set(prog, "viewer_direction", tuple(float(c) for c in viewer_direction(scene)))
    _set(prog, "toon_thresholds", tuple(scene.shading.toon_thresholds))
    if "toon_colors" in prog:
        prog["toon_colors"].write(np.asarray(scene.shading.toon_colors, dtype="f4").tobytes())
    if key.general:
        # The general program decides at run time what a specialized one has compiled in.
        specific = feature_key(scene, mode=key.mode, color_material=key.color_material)
        _set(prog, "light_count", len(specific.lights))
        for attr in ("positional", "spot", "attenuated", "specular"):
            flags = [getattr(f, attr) for f in specific.lights]
            _set(prog, f"light_{attr}", tuple(flags + [False] * (8 - len(flags))))
        _set(prog, "two_side", scene.light_model.two_side)
        _set(prog, "local_viewer", specific.local_viewer)
        _set(prog, "emission_on", specific.emission)
        _set(prog, "specular_phong", specific.specular_phong)
        _set(prog, "color_material", key.color_material)
        for name in ("global_ambient", "ambient", "diffuse"):
            _set(prog, f"{name}_on", getattr(specific, name))
