"""The mistakes students make when they write the lighting in a shader, each a variant of the core.

A :class:`Mistake` is GL's equation (:data:`pv112demo.shading.CORE`) with one part replaced
(``dataclasses.replace(CORE, diffuse=...)``), or, for a mistake in what reaches the fragment
shader (the normal matrix), the scene drawn with that input wrong. The core's own code then
computes what the mistaken shader draws: :func:`pv112demo.shading.shade` with
``equation=mistake.equation`` gives every term of the wrong picture,
:func:`pv112demo.explain.explain` explains it with the variant's numbers, and
:func:`pv112demo.gpu.check.compare_image` says whether a student's picture matches it. A grader
that finds a picture matching a variant (and not the reference) says :meth:`Mistake.sentence`
in the student's language, pointing at the kind of template line in :data:`LINES` where that
mistake is usually made.

The variants are written from the core's functions (``-reflected(...)``, ``attenuation_factor``
with other coefficients, ``specular_factor`` with the guard always passed), so each mistake is
written once: here. ``tests/mutations.py`` plants each as a mutation of the core.

A mistake shows only where its part matters: ``reflect_L`` with Phong's R.E, the spot
mistakes with a spot light, ``no_clamp`` where a sum exceeds 1 and colours are mixed after it
(Gouraud: the vertices' unclamped colours are interpolated; per fragment the framebuffer
clamps, so the picture is the reference's), ``normal_not_renormalized`` where the interpolated
normal is shorter than 1 (between the vertices of a coarse mesh), ``light_world_space`` where
the view is not the identity, ``one_sided`` and ``back_front_material`` where back faces are
seen with two-sided lighting. The exercises choose scenes where each one shows.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pv112demo.i18n import N_, _
from pv112demo.scene import Light, Scene
from pv112demo.shading import (
    CORE,
    Equation,
    LightInWorld,
    attenuation_factor,
    light_in_world,
    reflected,
    specular_factor,
    spot_factor,
    to_light,
)

#: The kinds of template line a mistake is usually made at (:attr:`Mistake.line`); the
#: grader maps each to a line of the exercise's template.
LINES = {
    "normal_matrix": "the vertex shader's N = myNormalMatrix * normal",
    "N": "where the fragment shader takes the interpolated normal: normalize(N)",
    "L": "the vector towards the light: L = normalize(light_position.xyz - v)",
    "R": "the reflected vector: R = reflect(-L, N)",
    "H": "the half vector: H = normalize(L + E)",
    "diffuse": "the diffuse term: max(dot(N, L), 0.0) * Kd * Id",
    "specular": "the specular term: pow(max(dot(N, H), 0.0), shininess) * Ks * Is",
    "attenuation": "the attenuation: 1.0 / (Kc + Kl * d + Kq * d * d)",
    "spot": "the spot's cone and fall-off",
    "two_sided": "where the fragment shader picks the side: gl_FrontFacing ? front : back "
                 "material, and -N on a back face",
    "sum": "where the terms are added up into the colour",
    "clamp": "final_color = clamp(color, 0.0, 1.0)",
}


@dataclass(frozen=True)
class Mistake:
    """One typical mistake: the reference with one thing done wrong.

    Attributes:
        id: A short name (``L_not_normalized``), for a grader's JSON and the tests.
        title: What is wrong, in a few words (English; translated where shown).
        explanation: One sentence, with the fix (English; :meth:`sentence` translates it).
        line: The kind of template line it is usually made at (a key of :data:`LINES`).
        equation: The core's equation with this mistake (:data:`CORE` if the mistake is in
            the inputs, ``vary_scene``).
        vary_scene: For a mistake in the fragment shader's inputs: the scene whose draw gives
            them (its G-buffer is what the mistaken shader sees), else None.
    """

    id: str
    title: str
    explanation: str
    line: str
    equation: Equation = CORE
    vary_scene: Callable[[Scene], Scene] | None = None

    def scene(self, scene: Scene) -> Scene:
        """The scene to shade (and to draw the G-buffer of) for this mistake's picture."""
        return scene if self.vary_scene is None else self.vary_scene(scene)

    def sentence(self) -> str:
        """The explanation in the language in use."""
        return _(self.explanation)


# --------------------------------------------------------------------------------------------
# The replaced parts, each from the core's own functions
# --------------------------------------------------------------------------------------------


def _L_unnormalized(L_vec: np.ndarray, lw: LightInWorld) -> np.ndarray:
    # light_position.xyz - w v as the scene gives the position (the core's is rescaled)
    return L_vec * lw.scale


def _L_from_light(L_vec: np.ndarray, lw: LightInWorld) -> np.ndarray:
    return -to_light(L_vec, lw)


def _reflect_L(N: np.ndarray, L: np.ndarray, n_dot_l: np.ndarray) -> np.ndarray:
    return -reflected(N, L, n_dot_l)  # reflect(L, N) = L - 2 (n.L) N


def _H_unnormalized(L: np.ndarray, E: np.ndarray) -> np.ndarray:
    return L + E


def _diffuse_without_max(n_dot_l: np.ndarray, Kd: np.ndarray, Id: np.ndarray) -> np.ndarray:
    return n_dot_l[:, None] * Kd * Id


def _specular_unguarded(n_dot_l: np.ndarray, spec_dot: np.ndarray, Se) -> np.ndarray:
    return specular_factor(np.ones_like(n_dot_l), spec_dot, Se)  # as if n.L > 0 everywhere


def _attenuation_linear(k: tuple[float, float, float], d: np.ndarray,
                        attenuated: bool) -> np.ndarray:
    # Kc + Kl d + Kq d = Kc + (Kl + Kq) d
    return attenuation_factor((k[0], k[1] + k[2], 0.0), d, attenuated)


def _no_attenuation(k: tuple[float, float, float], d: np.ndarray,
                    attenuated: bool) -> np.ndarray:
    return np.ones_like(d)


def _spot_without_exponent(spot_cos: np.ndarray, cos_cutoff: float,
                           exponent: float) -> np.ndarray:
    return spot_factor(spot_cos, cos_cutoff, 1.0)  # max(-L.S, 0) itself


def _no_spot(spot_cos: np.ndarray, cos_cutoff: float, exponent: float) -> np.ndarray:
    return np.ones_like(spot_cos)  # the cone left out: the light shines everywhere


def _spot_compared_with_degrees(light: Light, scene: Scene) -> LightInWorld:
    lw = light_in_world(light, scene)
    if not light.is_spot:
        return lw
    return dataclasses.replace(lw, spot_cos_cutoff=float(light.spot_cutoff))


def _spot_cos_of_degrees(light: Light, scene: Scene) -> LightInWorld:
    lw = light_in_world(light, scene)
    if not light.is_spot:
        return lw
    return dataclasses.replace(lw, spot_cos_cutoff=math.cos(light.spot_cutoff))


def _light_world_as_eye(light: Light, scene: Scene) -> LightInWorld:
    """The light's world coordinates taken for eye coordinates (N and v are in eye space)."""
    if light.space == "eye":
        lw = light_in_world(light, scene)
        light = dataclasses.replace(light, position=tuple(float(c) for c in lw.position
                                                          * lw.scale),
                                    spot_direction=tuple(float(c) for c in lw.spot_direction))
    return light_in_world(dataclasses.replace(light, space="eye"), scene)


def _no_clamp(total: np.ndarray) -> np.ndarray:
    return total


def _left_out(term: Callable[..., np.ndarray]) -> Callable[..., np.ndarray]:
    """The core's term as zeros (its shape): the student did not add it."""

    def nothing(*args: np.ndarray) -> np.ndarray:
        return np.zeros_like(term(*args))

    return nothing


def _normal_matrix_is_model(scene: Scene) -> Scene:
    # The scene's own "the classic mistake" setting: normals mapped by M (in eye space: by
    # the model-view matrix; the view is rigid, so the lighting is the same).
    varied = scene.copy()
    varied.model = dataclasses.replace(varied.model, normal_matrix="model")
    return varied


def _one_sided(scene: Scene) -> Scene:
    # gl_FrontFacing not looked at: every face lit as a front face (GL without two-sided
    # lighting: the front material, the normal as interpolated)
    varied = scene.copy()
    varied.light_model = dataclasses.replace(varied.light_model, two_side=False)
    return varied


def _back_front_material(scene: Scene) -> Scene:
    # the back faces' normal turned, but the front material kept on them
    varied = scene.copy()
    varied.back_material = dataclasses.replace(varied.material)
    return varied


def _variant(**parts: Callable) -> Equation:
    return dataclasses.replace(CORE, **parts)


# --------------------------------------------------------------------------------------------
# The catalogue
# --------------------------------------------------------------------------------------------

CATALOGUE: tuple[Mistake, ...] = (
    Mistake("normal_not_renormalized", N_("N not renormalized"), N_(
        "Your picture is the reference with N not normalized again after interpolation: "
        "normalize N in the fragment shader (vec3 normN = normalize(N))."),
        "N", _variant(normal=np.asarray)),
    Mistake("normal_matrix_model", N_("normals mapped by the model-view matrix"), N_(
        "Your picture is the reference with the normals mapped by the model-view matrix: use "
        "the normal matrix, the inverse transpose of its upper-left 3x3."),
        "normal_matrix", vary_scene=_normal_matrix_is_model),
    Mistake("L_not_normalized", N_("L not normalized"), N_(
        "Your picture is the reference with L not normalized: normalize "
        "light_position.xyz - v."),
        "L", _variant(to_light=_L_unnormalized)),
    Mistake("L_from_light", N_("L points from the light"), N_(
        "Your picture is the reference with L pointing from the light to the surface (or N "
        "pointing into it: with a directional light the two look the same): L points from the "
        "surface to the light, normalize(light_position.xyz) for a directional light, "
        "normalize(light_position.xyz - v) for a point light; N is normalize(N)."),
        "L", _variant(to_light=_L_from_light)),
    Mistake("light_world_space", N_("the light in world space"), N_(
        "Your picture is the reference with the light in world space while N and v are in eye "
        "space: transform the light's position by the view matrix before you use it."),
        "L", _variant(light=_light_world_as_eye)),
    Mistake("diffuse_no_max", N_("no max(n.L, 0)"), N_(
        "Your picture is the reference with n.L not clamped at 0, so a light behind the "
        "surface takes light away: use max(dot(N, L), 0.0)."),
        "diffuse", _variant(diffuse=_diffuse_without_max)),
    Mistake("reflect_L", N_("reflect(L, N) instead of reflect(-L, N)"), N_(
        "Your picture is the reference with reflect() given L instead of -L: reflect() takes "
        "the direction the light travels, towards the surface: R = reflect(-L, N)."),
        "R", _variant(reflected=_reflect_L)),
    Mistake("H_not_normalized", N_("H not normalized"), N_(
        "Your picture is the reference with H not normalized: H = normalize(L + E)."),
        "H", _variant(half_vector=_H_unnormalized)),
    Mistake("specular_no_guard", N_("a highlight from a light behind"), N_(
        "Your picture is the reference with a highlight where the light is behind the surface: "
        "add the specular term only where dot(N, L) > 0."),
        "specular", _variant(specular_factor=_specular_unguarded)),
    Mistake("attenuation_linear", N_("d instead of d^2"), N_(
        "Your picture is the reference with the quadratic attenuation multiplied by d instead "
        "of d^2: 1.0 / (Kc + Kl * d + Kq * d * d)."),
        "attenuation", _variant(attenuation_factor=_attenuation_linear)),
    Mistake("no_attenuation", N_("no attenuation"), N_(
        "Your picture is the reference without attenuation: multiply the light's terms by "
        "1.0 / (Kc + Kl * d + Kq * d * d)."),
        "attenuation", _variant(attenuation_factor=_no_attenuation)),
    Mistake("spot_degrees", N_("the spot compared in degrees"), N_(
        "Your picture is the reference with the spot's cosine compared with the cutoff in "
        "degrees: compare dot(-L, spot_direction) with cos(radians(cutoff))."),
        "spot", _variant(light=_spot_compared_with_degrees)),
    Mistake("spot_cos_degrees", N_("cos() of the cutoff in degrees"), N_(
        "Your picture is the reference with cos() given the cutoff in degrees: cos() takes "
        "radians, cos(radians(cutoff))."),
        "spot", _variant(light=_spot_cos_of_degrees)),
    Mistake("spot_no_exponent", N_("no spot exponent"), N_(
        "Your picture is the reference without the spot exponent: "
        "pow(max(dot(-L, spot_direction), 0.0), spot_exponent)."),
        "spot", _variant(spot_factor=_spot_without_exponent)),
    Mistake("no_spot", N_("no spot cone"), N_(
        "Your picture is the reference without the spot light's cone: multiply the light's "
        "terms by the spot factor, 0 outside the cone and max(dot(-L, spot_direction), "
        "0.0)^spot_exponent inside."),
        "spot", _variant(spot_factor=_no_spot)),
    Mistake("no_clamp", N_("no clamp"), N_(
        "Your picture is the reference without the clamp: clamp the sum to [0, 1] before it is "
        "used, clamp(color, 0.0, 1.0)."),
        "clamp", _variant(clamp=_no_clamp)),
    Mistake("one_sided", N_("back faces lit as front faces"), N_(
        "Your picture is the reference with the back faces lit as if they were front faces: "
        "where gl_FrontFacing is false, use the back material and turn the normal, -N."),
        "two_sided", vary_scene=_one_sided),
    Mistake("back_front_material", N_("the front material on back faces"), N_(
        "Your picture is the reference with the front material on the back faces too: where "
        "gl_FrontFacing is false, use back_material's colours and shininess."),
        "two_sided", vary_scene=_back_front_material),
    Mistake("no_ambient", N_("no ambient term"), N_(
        "Your picture is the reference without the ambient term: add Ka * Ia of each light."),
        "sum", _variant(ambient=_left_out(CORE.ambient))),
    Mistake("no_diffuse", N_("no diffuse term"), N_(
        "Your picture is the reference without the diffuse term: add "
        "max(dot(N, L), 0.0) * Kd * Id of each light."),
        "sum", _variant(diffuse=_left_out(CORE.diffuse))),
    Mistake("no_specular", N_("no specular term"), N_(
        "Your picture is the reference without the specular term: add "
        "pow(max(dot(N, H), 0.0), shininess) * Ks * Is of each light."),
        "sum", _variant(specular=_left_out(CORE.specular))),
    Mistake("no_emission", N_("no emission"), N_(
        "Your picture is the reference without the emission: add the material's Ke."),
        "sum", _variant(emission=_left_out(CORE.emission))),
    Mistake("no_global_ambient", N_("no global ambient"), N_(
        "Your picture is the reference without the global ambient term: add the light "
        "model's ambient * Ka."),
        "sum", _variant(global_ambient=_left_out(CORE.global_ambient))),
)

_BY_ID = {m.id: m for m in CATALOGUE}


def mistake(mistake_id: str) -> Mistake:
    """The catalogue's mistake of that id.

    Raises:
        KeyError: no such mistake (the message lists the ids).
    """
    try:
        return _BY_ID[mistake_id]
    except KeyError:
        raise KeyError(f"no mistake {mistake_id!r}; the catalogue has: "
                       + ", ".join(_BY_ID)) from None
