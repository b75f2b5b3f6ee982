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

from dataclasses import dataclass
from pathlib import Path

import moderngl
import numpy as np

from pv112demo import i18n, resources
from pv112demo.gpu.shader_source import ShaderSource, assemble
from pv112demo.meshes import TORUS_RING_RADIUS, TORUS_TUBE_RADIUS
from pv112demo.scene import (
    LIGHT_KIND_NAMES,
    SHADING_MODE_NAMES,
    TERMS,
    Material,
    Scene,
    light_kind,
)
from pv112demo.shading import light_in_world, viewer_direction

# The source tree's shaders/ in a checkout, the package's copy when installed.
SHADER_DIR = resources.SHADER_DIR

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
        """"directional", "point", "spot" or "directional spot" (:func:`scene.light_kind`)."""
        return light_kind(self.positional, self.spot)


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
    exact: str = ""            # "sphere" or "torus": the exact surface over a proxy mesh

    def describe(self) -> str:
        """One line for the UI: what this program computes (in the language in use).

        (``i18n._`` spelled out: this module's loops use ``_`` as a throwaway name.)
        """
        mode = i18n._(SHADING_MODE_NAMES.get(self.mode, self.mode))
        surface = "; " + i18n._("exact {shape}").format(shape=i18n._(self.exact)) \
            if self.exact else ""
        if self.general:
            return i18n._("{mode}, general (all features, decided by uniforms)").format(
                mode=mode) + surface
        kinds = ", ".join(
            i18n._(LIGHT_KIND_NAMES[light.kind])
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
        return "; ".join(parts + flags) + surface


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
    # The unlit passes (G-buffer, the benchmark's floor) see the surface the scene's mode does.
    exact = scene.model.shape if scene.model.exact_in(
        scene.shading.mode if mode in UNLIT_MODES else mode) else ""
    if mode in UNLIT_MODES:
        return FeatureKey(mode=mode, color_material=color_material and mode == "gbuffer",
                          exact=exact)
    if general:
        return FeatureKey(mode=mode, general=True, exact=exact)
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
        exact=exact,
    )


def _glsl_bool(b: bool) -> str:
    return "true" if b else "false"


def _glsl_float(x: float) -> str:
    text = repr(float(x))
    return text if any(c in text for c in ".e") else text + ".0"


def defines(key: FeatureKey) -> str:
    """The ``#define`` block for a feature key."""
    shading = {"gouraud": "SHADING_GOURAUD", "phong": "SHADING_PHONG", "flat": "SHADING_FLAT",
               "toon": "SHADING_TOON", "gbuffer": "GBUFFER", "constant": "SHADING_CONSTANT"}
    lines = [f"#define {shading[key.mode]}"]
    if key.exact:
        lines += ["#define EXACT_SURFACE", f"#define EXACT_{key.exact.upper()}",
                  f"#define TORUS_RING_RADIUS {_glsl_float(TORUS_RING_RADIUS)}",
                  f"#define TORUS_TUBE_RADIUS {_glsl_float(TORUS_TUBE_RADIUS)}"]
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


def assemble_source(name: str, header: str = "", shader_dir: Path = SHADER_DIR) -> ShaderSource:
    """A shader file with its ``#include "file"`` lines expanded and ``header`` in front.

    Each file is included at most once per source (like ``#pragma once``). Each file keeps
    its own source-string number and line numbers (``#line`` markers, see
    :mod:`pv112demo.gpu.shader_source`), so a compile error names ``shaders/lighting.glsl``
    and its line.
    """
    return assemble(name, lambda file: (shader_dir / file).read_text("utf-8"), header,
                    shown=lambda file: f"{shader_dir.name}/{file}")


def load_source(name: str, header: str = "", shader_dir: Path = SHADER_DIR) -> str:
    """The text of :func:`assemble_source`: what the compiler is given."""
    return assemble_source(name, header, shader_dir).text


def program_sources(key: FeatureKey) -> tuple[str, str]:
    """(vertex, fragment) source of a feature key, as compiled."""
    vs, fs = program_shader_sources(key)
    return vs.text, fs.text


def program_shader_sources(key: FeatureKey) -> tuple[ShaderSource, ShaderSource]:
    """(vertex, fragment) of a feature key with the files their lines came from."""
    header = defines(key)
    return assemble_source("surface.vert", header), assemble_source("surface.frag", header)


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
            from pv112demo.gpu.compiler import build_program

            prog = build_program(self.ctx, *program_shader_sources(key), what=f"{key.mode} shading")
            self.programs[key] = prog
            self.compiles += 1
        return prog

    def release(self) -> None:
        """Free every program."""
        for prog in self.programs.values():
            prog.release()
        self.programs.clear()


# --------------------------------------------------------------------------------------------
# Uniforms: what each key's program must read, and filling them
# --------------------------------------------------------------------------------------------

#: The general program's run-time switches (features.glsl with GENERAL defined).
_GENERAL_FLAGS = ("light_count", "light_positional", "light_spot", "light_attenuated",
                  "light_specular", "two_side", "local_viewer", "emission_on", "specular_phong",
                  "color_material")


def _material_names(key: FeatureKey, *fields: str) -> set[str]:
    sides = ("front_material", "back_material") if key.two_side or key.general else \
        ("front_material",)
    return {f"{side}.{name}" for side in sides for name in fields}


def required_uniforms(key: FeatureKey) -> frozenset[str]:
    """The uniforms a program of ``key`` must use: the code its features compile in reads them.

    The GLSL compiler drops every uniform a specialized program does not read, and
    :func:`set_lighting_uniforms` skips what is not there. That is right for a feature the key
    leaves out and a bug for one it keeps (``normal_matrix`` unused means the normals are not
    transformed by it), so the tests hold every program to this list: a uniform optimized out
    of a program that needs it fails by name instead of drawing wrong pictures quietly.
    """
    names = {"model", "view_projection"}
    if key.mode == "constant":
        return frozenset(names | {"constant_color"})
    if key.mode == "gbuffer":
        return frozenset(names | {"normal_matrix"})
    lights = range(8) if key.general else range(len(key.lights))
    if lights:
        names.add("normal_matrix")  # every lit mode reads N (n.L) once there is a light
    if key.mode == "toon":  # n.L of the first light picks a colour; Kd gives the alpha
        names |= {"toon_thresholds", "toon_colors"}
        if key.general:
            names |= {"light_count", "two_side", "color_material"}
        if lights:
            names.add("lights[0].position")
        if not key.color_material:
            names |= _material_names(key, "diffuse")
        return frozenset(names)
    names.add("global_ambient")
    if key.general:
        names |= set(_GENERAL_FLAGS)
    if not key.color_material:
        names |= _material_names(key, "ambient", "diffuse")
    if key.emission or key.general:
        names |= _material_names(key, "emission")
    if key.general or any(light.specular for light in key.lights):
        names |= _material_names(key, "specular", "shininess")
        if key.general or key.local_viewer:
            names.add("eye_position")
        if key.general or not key.local_viewer:
            names.add("viewer_direction")
    for i in lights:
        light = None if key.general else key.lights[i]  # general: every feature compiled in
        fields = ["position", "ambient", "diffuse"]
        if light is None or light.specular:
            fields.append("specular")
        if light is None or light.spot:
            fields += ["spot_direction", "spot_exponent", "spot_cos_cutoff"]
        if light is None or light.positional:
            fields.append("attenuation")
        names |= {f"lights[{i}].{name}" for name in fields}
    return frozenset(names)


def missing_uniforms(prog: moderngl.Program, key: FeatureKey) -> list[str]:
    """The uniforms ``key`` needs that ``prog`` does not use (none, unless a shader is wrong)."""
    return sorted(name for name in required_uniforms(key) if name not in prog)


def _set(prog: moderngl.Program, name: str, value) -> None:
    # The compiler drops uniforms a specialized program does not use; skip those (the tests
    # check with required_uniforms that none the key needs is among them). ``prog.get``: a
    # dict lookup (``name in prog`` walks every member: moderngl has no __contains__).
    member = prog.get(name, None)
    if member is not None:
        member.value = value


def _material_values(out: dict[str, object], prefix: str, m: Material) -> None:
    out[f"{prefix}.ambient"] = tuple(m.ambient)
    out[f"{prefix}.diffuse"] = tuple(m.diffuse)
    out[f"{prefix}.specular"] = tuple(m.specular[:3])
    out[f"{prefix}.emission"] = tuple(m.emission[:3])
    out[f"{prefix}.shininess"] = m.shininess


def lighting_uniforms(scene: Scene, key: FeatureKey) -> dict[str, object]:
    """The value of every lighting uniform a program of ``key`` may read, for the scene.

    The one home of what the shaders are given (:func:`set_lighting_uniforms` writes it; the
    command window's modern form, :mod:`pv112demo.modern`, shows it): uniform name -> a float,
    a tuple, a bool, or (``toon_colors``) a (4, 3) array. A specialized program reads only
    some of them (:func:`required_uniforms`).
    """
    out: dict[str, object] = {}
    enabled = scene.enabled_lights()
    if key.mode == "toon":
        enabled = enabled[:1]
    for slot, (_, light) in enumerate(enabled):
        lw = light_in_world(light, scene)
        base = f"lights[{slot}]"
        out[f"{base}.position"] = tuple(float(c) for c in lw.position)
        out[f"{base}.ambient"] = tuple(light.ambient[:3])
        out[f"{base}.diffuse"] = tuple(light.diffuse[:3])
        out[f"{base}.specular"] = tuple(light.specular[:3])
        out[f"{base}.spot_direction"] = tuple(float(c) for c in lw.spot_direction)
        out[f"{base}.spot_exponent"] = light.spot_exponent
        out[f"{base}.spot_cos_cutoff"] = lw.spot_cos_cutoff
        out[f"{base}.attenuation"] = tuple(light.attenuation)
    _material_values(out, "front_material", scene.material)
    _material_values(out, "back_material", scene.back_material)
    out["global_ambient"] = tuple(scene.light_model.ambient[:3])
    out["eye_position"] = tuple(float(c) for c in scene.camera.eye)
    out["viewer_direction"] = tuple(float(c) for c in viewer_direction(scene))
    out["toon_thresholds"] = tuple(scene.shading.toon_thresholds)
    out["toon_colors"] = np.asarray(scene.shading.toon_colors, dtype="f4")
    if key.general:
        # The general program decides at run time what a specialized one has compiled in.
        specific = feature_key(scene, mode=key.mode, color_material=key.color_material)
        out["light_count"] = len(specific.lights)
        for attr in ("positional", "spot", "attenuated", "specular"):
            flags = [getattr(f, attr) for f in specific.lights]
            out[f"light_{attr}"] = tuple(flags + [False] * (8 - len(flags)))
        out["two_side"] = scene.light_model.two_side
        out["local_viewer"] = specific.local_viewer
        out["emission_on"] = specific.emission
        out["specular_phong"] = specific.specular_phong
        out["color_material"] = key.color_material
        for name in ("global_ambient", "ambient", "diffuse"):
            out[f"{name}_on"] = getattr(specific, name)
    return out


def set_lighting_uniforms(prog: moderngl.Program, scene: Scene, key: FeatureKey) -> None:
    """Fill the lighting uniforms of ``prog`` (compiled for ``key``) from the scene."""
    for name, value in lighting_uniforms(scene, key).items():
        if isinstance(value, np.ndarray):
            member = prog.get(name, None)  # a dict lookup (``in`` walks every member)
            if member is not None:
                member.write(value.tobytes())
        else:
            _set(prog, name, value)


def set_exact_uniforms(prog: moderngl.Program, model: np.ndarray, view: np.ndarray) -> None:
    """The exact surface's uniforms: the drawing camera's eye, in world and object space.

    The ray is intersected in object space (the sphere and torus are fixed there), so any
    affine model matrix works, a scaled one too; its origin is the eye of the camera that
    draws (the scene's eye in the screen view, the outside camera in the world view).
    """
    eye = np.linalg.inv(view)[:, 3]
    _set(prog, "view_eye", tuple(float(c) for c in eye[:3]))
    _set(prog, "object_eye", tuple(float(c) for c in np.linalg.solve(model, eye)[:3]))
