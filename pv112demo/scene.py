"""The lit scene: dataclasses named as the GL calls name them, TOML load/save and validation.

A scene holds exactly what the two tutors can set (``gluLookAt``/``gluPerspective``,
``glLightModel``, ``glLight``, ``glMaterial``) plus what the lecture adds (several lights,
shading and specular models, toon shading, front/back materials). Anything a file leaves out
takes OpenGL's default (spec 2.14, Mesa's ``light.c``), except the camera, which defaults to
the Light & Material tutor's (GL's identity modelview would put the eye inside the model).

Every problem in a file is refused with a one-line :class:`SceneError` naming the file, the
key, the value and what is allowed. Nothing is silently ignored: an unknown key is an error.
"""

from __future__ import annotations

import contextlib
import dataclasses
import difflib
import math
import os
import re
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised only on Python 3.10
    import tomli as tomllib

from pv112demo.i18n import N_, _, n_
from pv112demo.kinds import (
    ATTENUATION_COEFFICIENT,
    COLOR3,
    COLOR4,
    COORD_LIMIT,
    POSITION,
    UNIT,
    VEC3,
    Choice,
    Flag,
    Integers,
    KindError,
    NonZero,
    NumberLists,
    Numbers,
    OptionalText,
    Real,
    Slider,
    Subset,
    Whole,
    fmt,
    printable,
    show,
)
from pv112demo.materials import presets
from pv112demo.userfiles import (
    UserFileError,
    display_path,
    read_user_file,
    size_text,
    user_path,
    write_user_file,
)

Vec3 = tuple[float, float, float]
Vec4 = tuple[float, float, float, float]

MAX_LIGHTS = 8
#: The largest vertex index a scene may name (GL's 32-bit signed index range).
MAX_VERTEX_INDEX = 2**31 - 1
#: The largest scene file read (or TOML text parsed): a full scene with eight lights is about
#: 4 KiB; the limit keeps a 50 MB string or a million-element array from being parsed at all.
SCENE_FILE_LIMIT = 1 << 20
#: The most digits a run of digits in a scene may have: no value needs more than 17, and
#: Python's ``int()`` of a very long one takes seconds (tomllib calls it on every integer).
SCENE_DIGITS_LIMIT = 1000
#: The largest far / near ratio of the camera: beyond it a 24-bit depth buffer (and float32
#: vertex arithmetic) cannot tell the model from the far plane, and the view would be blank.
DEPTH_RATIO_LIMIT = 2.0e5

SHADING_MODES = ("gouraud", "phong", "flat", "toon")
#: What each shading mode is called where it is shown (translated there): its name alone (a
#: program's description), and with how it lights (the shading combo, the explanation).
SHADING_MODE_NAMES = {"gouraud": N_("Gouraud"), "phong": N_("Phong"), "flat": N_("flat"),
                      "toon": N_("toon")}
SHADING_MODE_LABELS = {"gouraud": N_("Gouraud: per vertex (as fixed-function GL)"),
                       "phong": N_("Phong: per fragment"), "flat": N_("flat: face normals"),
                       "toon": N_("toon: four bands")}
#: The kinds of light (:attr:`Light.kind`, :func:`light_kind`), as they are called.
LIGHT_KIND_NAMES = {"directional": N_("directional light"), "point": N_("point light"),
                    "spot": N_("spot light"), "directional spot": N_("directional spot light")}
#: The terms of the lighting equation (slide 6 and 14), in the equation's order:
#: emission + global_ambient * Ka + sum of attenuation * spot * (ambient + diffuse + specular).
#: ``[shading] terms`` keeps any subset (keys 1..5 toggle them in the window).
TERMS = ("emission", "global_ambient", "ambient", "diffuse", "specular")
SPECULAR_MODELS = ("blinn", "phong")
LIGHT_SPACES = ("world", "eye")
#: How vertex normals are computed from the faces (:func:`pv112demo.normals.vertex_normals`).
VERTEX_WEIGHTS = ("average", "area", "angle")
#: ``model.normals`` of a built-in shape ("analytic": its exact normals) and of a mesh file
#: ("file": the file's own); "auto" picks analytic, else the file's, else average.
SHAPE_NORMAL_MODES = ("auto", "analytic", *VERTEX_WEIGHTS)
FILE_NORMAL_MODES = ("auto", *VERTEX_WEIGHTS, "file")
NORMAL_MODES = ("auto", "analytic", *VERTEX_WEIGHTS, "file")
#: What normals are transformed with (slide 5): the inverse transpose of the model matrix's
#: 3x3 (right), that 3x3 itself (the classic mistake), or nothing (left in model space).
NORMAL_MATRICES = ("inverse_transpose", "model", "none")
#: Which normals are drawn as line segments: face normals from each triangle's centroid,
#: vertex normals from each vertex.
SHOW_NORMALS = ("none", "face", "vertex", "both")
#: A scale factor: non-zero (a mirror is a negative factor), at most 1000 either way; the
#: smallest magnitude keeps the model matrix far from singular (a ratio of at most 1e6).
SCALE_FACTOR = NonZero(-1.0e3, 1.0e3, least=1.0e-3)
#: ``model.surface``: the triangle mesh, or the exact surface intersected per fragment.
SURFACES = ("mesh", "exact")
#: The shading modes an exact surface is drawn in (per fragment); the others are about the
#: mesh (Gouraud interpolates its vertices' colours, flat shows its faces).
EXACT_MODES = ("phong", "toon")


@dataclass(frozen=True)
class ShapeInfo:
    """A built-in shape's tessellation parameters.

    Attributes:
        params: What each tessellation number means, for messages and the UI.
        default: The default tessellation (the tutors' look, per-vertex lighting).
        low: Smallest allowed value of each number.
        high: Largest allowed value of each number.
        fragment_default: The default for per-fragment (phong) shading: the coarsest
            tessellation whose picture is within 1/255 of the exact surface (BENCHMARKS.md);
            measured for the torus and the sphere, the other shapes keep ``default``.
        exact: Whether the shape has an exact form the shaders intersect per fragment
            (``model.surface = "exact"``: :mod:`pv112demo.exact`, ``shaders/exact.glsl``).
        fragment_surface: What per-fragment (phong) shading draws when the scene leaves
            ``model.surface`` out: "exact" where the benchmark found the exact surface both
            within 1/255 and faster than the finest mesh that is (BENCHMARKS.md), else "mesh".
    """

    params: tuple[str, ...]
    default: tuple[int, ...]
    low: tuple[int, ...]
    high: tuple[int, ...]
    fragment_default: tuple[int, ...] | None = None
    exact: bool = False
    fragment_surface: str = "mesh"

    def allowed(self, shape: str) -> str:
        """What a tessellation of this shape may be, for messages."""
        ranges = ", ".join(f"{p} {lo}..{hi}" for p, lo, hi in
                           zip(self.params, self.low, self.high, strict=True))
        return n_("{n} integer for {shape}: {ranges}", "{n} integers for {shape}: {ranges}",
                  len(self.params)).format(n=len(self.params), shape=shape, ranges=ranges)

    def fits(self, tessellation: Sequence[Any]) -> bool:
        """Whether ``tessellation`` has one integer per parameter, each in its range."""
        return len(tessellation) == len(self.params) and all(
            isinstance(t, int) and not isinstance(t, bool) and lo <= t <= hi
            for t, lo, hi in zip(tessellation, self.low, self.high))


#: The built-in shapes, with their tessellation (see :mod:`pv112demo.meshes`).
SHAPES: dict[str, ShapeInfo] = {
    "torus": ShapeInfo(("sides", "rings"), (28, 28), (3, 3), (1024, 1024), (256, 256),
                       exact=True, fragment_surface="exact"),
    "sphere": ShapeInfo(("slices", "stacks"), (32, 16), (3, 2), (2048, 1024), (384, 192),
                        exact=True, fragment_surface="exact"),
    "icosphere": ShapeInfo(("subdivisions",), (3,), (0,), (7,)),
    "cube": ShapeInfo(("divisions",), (1,), (1,), (512,)),
    "plane": ShapeInfo(("x_divisions", "y_divisions"), (32, 32), (1, 1), (1024, 1024)),
    "cylinder": ShapeInfo(("slices", "stacks"), (32, 1), (3, 1), (2048, 1024)),
    "cone": ShapeInfo(("slices", "stacks"), (32, 1), (3, 1), (2048, 1024)),
    "teapot": ShapeInfo(("patch_divisions",), (8,), (1,), (64,)),
    "soccer": ShapeInfo(("subdivisions",), (2,), (0,), (6,)),
    "prism": ShapeInfo(("sides",), (8,), (3,), (64,)),
}


class SceneError(ValueError):
    """A scene (file or in-memory) that cannot be used; the message is one line."""


def _f(default: Any, kind: Any, doc: str = "",
       slider: Slider | tuple[Slider, ...] | None = None) -> Any:
    """A scene field with its metadata: the kind (what a file may say), doc and slider.

    ``slider`` is one :class:`Slider` for a number or for every component of a list, or one
    per component.
    """
    # Defaults are tuples (immutable), so sharing them between instances is safe.
    return field(default=default, metadata={"kind": kind, "doc": doc, "slider": slider})


#: Sliders shared by many fields.
COLOR_SLIDER = Slider(0.0, 1.0, 0.01)
SHININESS = Real(0.0, 128.0)
SPOT_CUTOFF = Real(0.0, 90.0, extra=(180.0,), note=N_("180 = not a spot"))
FLAG_SLIDER = Slider(0.0, 1.0, 1.0)


# --------------------------------------------------------------------------------------------
# The scene
# --------------------------------------------------------------------------------------------


@dataclass
class Camera:
    """``gluLookAt(eye, center, up)`` and ``gluPerspective(fovy, aspect, near, far)``."""

    eye: Vec3 = _f((0.0, 0.0, 3.0), VEC3, N_("gluLookAt eye: where the viewer stands"),
                   Slider(-10.0, 10.0, 0.01))
    center: Vec3 = _f((0.0, 0.0, 0.0), VEC3, N_("gluLookAt center: the point looked at"),
                      Slider(-10.0, 10.0, 0.01))
    up: Vec3 = _f((0.0, 1.0, 0.0), VEC3, N_("gluLookAt up: which way is up on screen"),
                  Slider(-2.0, 2.0, 0.01))
    # Below 0.001 degrees the projection's scale (1 / tan(fovy / 2)) heads for float32's
    # overflow (at 5e-324 it is infinite): a blank view, not a narrower lens.
    fovy: float = _f(60.0, Real(1.0e-3, 180.0, high_open=True),
                     N_("gluPerspective fovy: vertical field of view, degrees"),
                     Slider(5.0, 170.0, 1.0, N_("%.1f deg")))
    # far / near is limited too (DEPTH_RATIO_LIMIT, see camera_problem).
    near: float = _f(0.5, Real(1.0e-6, COORD_LIMIT), N_("near clipping plane distance"),
                     Slider(0.01, 100.0, 0.01))
    far: float = _f(8.0, Real(1.0e-6, COORD_LIMIT), N_("far clipping plane distance"),
                    Slider(0.01, 100.0, 0.01))


@dataclass
class LightModel:
    """``glLightModel``: global ambient, local viewer, two-sided lighting."""

    ambient: Vec4 = _f((0.2, 0.2, 0.2, 1.0), COLOR4,
                       N_("GL_LIGHT_MODEL_AMBIENT: light arriving from nowhere in particular"),
                       COLOR_SLIDER)
    local_viewer: bool = _f(False, Flag(),
                            N_("GL_LIGHT_MODEL_LOCAL_VIEWER: specular uses the true direction to "
                            "the eye (else the eye is infinitely far along +z)"), FLAG_SLIDER)
    two_side: bool = _f(False, Flag(),
                        N_("GL_LIGHT_MODEL_TWO_SIDE: back faces use the back material and a "
                        "flipped normal"), FLAG_SLIDER)


@dataclass
class Light:
    """One ``GL_LIGHTi``.

    Defaults are GL_LIGHT0's; in a file, lights 1..7 default to black diffuse and specular,
    as in GL.
    """

    position: Vec4 = _f((0.0, 0.0, 1.0, 0.0), POSITION,
                        N_("GL_POSITION: homogeneous; w = 0 directional, w > 0 positional"),
                        # a dragged w flips 0 / 1 as in the tutors; the panel's w is continuous
                        (*(Slider(-5.0, 5.0, 0.01),) * 3, Slider(0.0, 1.0, 1.0, N_("w = %.3f"))))
    space: str = _f("world", Choice(LIGHT_SPACES),
                    N_("world: set after gluLookAt (fixed in the world); "
                    "eye: set before it (moves with the viewer)"))
    ambient: Vec4 = _f((0.0, 0.0, 0.0, 1.0), COLOR4, N_("GL_AMBIENT: light's ambient colour"),
                       COLOR_SLIDER)
    diffuse: Vec4 = _f((1.0, 1.0, 1.0, 1.0), COLOR4, N_("GL_DIFFUSE: light's diffuse colour"),
                       COLOR_SLIDER)
    specular: Vec4 = _f((1.0, 1.0, 1.0, 1.0), COLOR4, N_("GL_SPECULAR: light's specular colour"),
                        COLOR_SLIDER)
    spot_direction: Vec3 = _f((0.0, 0.0, -1.0), VEC3, N_("GL_SPOT_DIRECTION: axis of the cone"),
                              Slider(-1.0, 1.0, 0.01))
    spot_exponent: float = _f(0.0, Real(0.0, 128.0),
                              N_("GL_SPOT_EXPONENT: fall-off from the cone's axis"),
                              Slider(0.0, 128.0, 1.0, "%.1f"))
    spot_cutoff: float = _f(180.0, SPOT_CUTOFF,
                            N_("GL_SPOT_CUTOFF: half-angle of the cone, degrees"),
                            Slider(0.0, 90.0, 1.0, N_("cutoff %.1f deg")))
    attenuation: Vec3 = _f((1.0, 0.0, 0.0), Numbers(3, ATTENUATION_COEFFICIENT,
                                                      what="numbers (constant, linear, quadratic)"),
                           N_("1 / (Kc + Kl d + Kq d^2), positional lights only"),
                           Slider(0.0, 5.0, 0.01, "%.3f"))
    enabled: bool = _f(True, Flag(), N_("glEnable(GL_LIGHTi)"), FLAG_SLIDER)

    @property
    def is_directional(self) -> bool:
        """Whether w == 0: a direction, no position (no attenuation, no spot)."""
        return self.position[3] == 0.0

    @property
    def is_spot(self) -> bool:
        """Whether the light has a cone (cutoff other than 180); directional lights too."""
        return self.spot_cutoff != 180.0

    @property
    def kind(self) -> str:
        """"directional", "point", "spot" or "directional spot" (:func:`light_kind`)."""
        return light_kind(not self.is_directional, self.is_spot)


def light_kind(positional: bool, spot: bool) -> str:
    """The kind of a light (a key of :data:`LIGHT_KIND_NAMES`): whether w != 0, and a cone."""
    if spot:
        return "spot" if positional else "directional spot"
    return "point" if positional else "directional"


def _black_light() -> dict[str, Any]:
    # GL's defaults for GL_LIGHT1..7: only GL_LIGHT0 is white.
    return {"diffuse": (0.0, 0.0, 0.0, 1.0), "specular": (0.0, 0.0, 0.0, 1.0)}


@dataclass
class Material:
    """``glMaterial`` for one side. Defaults are GL's."""

    ambient: Vec4 = _f((0.2, 0.2, 0.2, 1.0), COLOR4, N_("GL_AMBIENT: Ka"), COLOR_SLIDER)
    diffuse: Vec4 = _f((0.8, 0.8, 0.8, 1.0), COLOR4,
                       N_("GL_DIFFUSE: Kd (its alpha is the lit colour's alpha)"), COLOR_SLIDER)
    specular: Vec4 = _f((0.0, 0.0, 0.0, 1.0), COLOR4, N_("GL_SPECULAR: Ks"), COLOR_SLIDER)
    emission: Vec4 = _f((0.0, 0.0, 0.0, 1.0), COLOR4,
                        N_("GL_EMISSION: Ke, light the surface gives off"), COLOR_SLIDER)
    shininess: float = _f(0.0, SHININESS, N_("GL_SHININESS: specular exponent Se"),
                          Slider(0.0, 128.0, 1.0, "%.2f"))

    @classmethod
    def from_preset(cls, name: str) -> Material:
        """A material set from a preset as the tutor's menu does: Ka, Kd, Ks, Se; Ke zeroed."""
        p = presets()[name]
        return cls(p.ambient, p.diffuse, p.specular, (0.0, 0.0, 0.0, 0.0), p.shininess)

    def matching_preset(self) -> str | None:
        """The name of the preset these values equal (emission black), if any."""
        for name in presets():
            m = Material.from_preset(name)
            if (m.ambient, m.diffuse, m.specular, m.shininess) == (
                self.ambient, self.diffuse, self.specular, self.shininess
            ) and self.emission[:3] == (0.0, 0.0, 0.0):
                return name
        return None


@dataclass
class Model:
    """What is drawn: a built-in shape or a mesh file, where (T R S), and its normals.

    How the normals are made (``normals``), transformed (``normal_matrix``: right or the
    classic mistake, slide 5) and drawn (``show_normals``, ``picked_vertex``).
    """

    shape: str = _f("torus", Choice(tuple(SHAPES)), N_("a built-in shape"))
    path: str | None = _f(None, OptionalText(N_("a path to an OBJ, STL, PLY, OFF or GLB file")),
                          N_("a mesh file (relative to the scene file); replaces shape"))
    normals: str = _f("auto", Choice(NORMAL_MODES),
                      N_("analytic (exact, built-in shapes), average (lecture), area, angle, file; "
                      "auto = analytic for shapes, the file's when it has them, else average"))
    tessellation: tuple[int, ...] | None = _f(
        None, Integers(2), N_("the shape's subdivision; its default if left out"))
    orientation: Vec4 = _f((1.0, 0.0, 0.0, 0.0), Numbers(4, Real(-1.0e3, 1.0e3)),
                           N_("model rotation as a quaternion (w, x, y, z)"))
    vertex_colors: bool = _f(True, Flag(),
                             N_("use the mesh's own colours where it has them (GL_COLOR_MATERIAL, "
                             "ambient and diffuse)"))
    scale: Vec3 = _f((1.0, 1.0, 1.0), Numbers(3, SCALE_FACTOR, what="factors (x, y, z)"),
                     N_("glScalef: the model's scale along its own axes (negative: a mirror, "
                     "which flips the triangles' winding)"), Slider(-3.0, 3.0, 0.01))
    translation: Vec3 = _f((0.0, 0.0, 0.0), VEC3, N_("glTranslatef: where the model's origin goes"),
                           Slider(-5.0, 5.0, 0.01))
    normal_matrix: str = _f("inverse_transpose", Choice(NORMAL_MATRICES),
                            N_("how normals are transformed: inverse_transpose = (M^-1)^T (right), "
                            "model = the 3x3 of M itself (wrong under a non-uniform scale), "
                            "none = not at all (left in model space)"))
    show_normals: str = _f("none", Choice(SHOW_NORMALS),
                           N_("draw normals as lines: face (from each triangle's centroid), vertex "
                           "(from each vertex), both or none"))
    normal_length: float = _f(0.15, Real(0.0, 10.0, low_open=True),
                              N_("length of the drawn normals, world units"),
                              Slider(0.01, 1.0, 0.005, "%.3f"))
    picked_vertex: int = _f(-1, Whole(-1, MAX_VERTEX_INDEX, N_("-1: none")),
                            N_("the vertex whose average, area and angle normals are drawn "
                            "together (-1: none)"))
    surface: str | None = _f(None, Choice(SURFACES),
                             N_("mesh: the triangles; exact: per fragment, the eye's ray meets "
                                "the true sphere or torus (its exact point and normal are lit; "
                                "phong and toon only: Gouraud and flat are about the mesh); "
                                "left out: exact with phong where the shape has it, else the "
                                "mesh"))

    def surface_in(self, mode: str) -> str:
        """"exact" or "mesh": what shading ``mode`` draws (the scene's, else the default).

        Left out, per-fragment (phong) shading draws the shape's ``fragment_surface``
        (chosen by the benchmark); toon keeps the mesh as it keeps the coarse tessellation
        (its bands are the point), and so do Gouraud and flat.
        """
        if self.path is not None or not SHAPES[self.shape].exact or mode not in EXACT_MODES:
            return "mesh"
        if self.surface is not None:
            return self.surface
        return SHAPES[self.shape].fragment_surface if mode == "phong" else "mesh"

    def exact_in(self, mode: str) -> bool:
        """Whether this model is drawn as its exact surface in shading ``mode``."""
        return self.surface_in(mode) == "exact"

    def tessellation_or_default(self, mode: str = "gouraud") -> tuple[int, ...]:
        """The tessellation to use: the scene's, else the shape's default for the mode.

        Per-fragment (phong) shading gets the finer ``fragment_default`` chosen from the
        benchmark's error-against-time front; the other modes keep the tutors' look.
        """
        if self.tessellation is not None:
            return self.tessellation
        info = SHAPES[self.shape]
        if mode == "phong" and info.fragment_default is not None:
            return info.fragment_default
        return info.default


TOON_THRESHOLDS = (0.95, 0.5, 0.25)
TOON_COLORS = ((1.0, 0.5, 0.5), (0.6, 0.3, 0.3), (0.4, 0.2, 0.2), (0.2, 0.1, 0.1))


@dataclass
class Shading:
    """How the equation is evaluated and drawn."""

    mode: str = _f("gouraud", Choice(SHADING_MODES),
                   N_("gouraud: per vertex (fixed-function GL); phong: per fragment; "
                   "flat: face normals; toon: the lecture's four bands"))
    specular: str = _f("blinn", Choice(SPECULAR_MODELS),
                       N_("blinn: (N.H)^s as GL; phong: (R.Eye)^s as the lecture's slide"))
    background: Vec3 = _f((0.2, 0.2, 0.2), COLOR3, N_("screen view clear colour"))
    toon_thresholds: Vec3 = _f(TOON_THRESHOLDS, Numbers(3, UNIT),
                               N_("intensity = N.L above which each band starts, descending"),
                               COLOR_SLIDER)
    toon_colors: tuple[Vec3, ...] = _f(TOON_COLORS, NumberLists(4, COLOR3),
                                       N_("the four band colours, brightest first"))
    terms: tuple[str, ...] = _f(TERMS, Subset(TERMS),
                                N_("the terms of the equation drawn (each alone or summed, as "
                                   "the lecture shows them); toon's bands replace the whole "
                                   "equation and ignore them"))


@dataclass
class WorldView:
    """The outside camera of the world-space view (orbit about the origin)."""

    distance: float = _f(6.0, Real(0.1, 1.0e4), N_("distance from the origin"),
                         Slider(0.5, 50.0, 0.01))
    yaw: float = _f(-45.0, Real(-360.0, 360.0), N_("rotation about y, degrees"),
                    Slider(-180.0, 180.0, 0.4, "%.0f"))
    pitch: float = _f(0.0, Real(-89.0, 89.0), N_("rotation about x, degrees"),
                      Slider(-89.0, 89.0, 0.4, "%.0f"))
    fovy: float = _f(60.0, Real(1.0, 179.0), N_("vertical field of view, degrees"))
    show_model: bool = _f(True, Flag(), N_("draw the model in the world view"))


@dataclass
class Scene:
    """Everything that decides the picture."""

    camera: Camera = field(default_factory=Camera)
    light_model: LightModel = field(default_factory=LightModel)
    lights: list[Light] = field(default_factory=lambda: [Light()])
    material: Material = field(default_factory=Material)
    back_material: Material = field(default_factory=Material)
    model: Model = field(default_factory=Model)
    shading: Shading = field(default_factory=Shading)
    world_view: WorldView = field(default_factory=WorldView)

    def enabled_lights(self) -> list[tuple[int, Light]]:
        """(index, light) of every enabled light, in order."""
        return [(i, light) for i, light in enumerate(self.lights) if light.enabled]

    def copy(self) -> Scene:
        """A deep copy (values are tuples, so a structural copy suffices)."""
        return dataclasses.replace(
            self,
            camera=dataclasses.replace(self.camera),
            light_model=dataclasses.replace(self.light_model),
            lights=[dataclasses.replace(light) for light in self.lights],
            material=dataclasses.replace(self.material),
            back_material=dataclasses.replace(self.back_material),
            model=dataclasses.replace(self.model),
            shading=dataclasses.replace(self.shading),
            world_view=dataclasses.replace(self.world_view),
        )


#: Top-level tables and their classes (``lights`` is an array of tables).
_TABLES: dict[str, type] = {
    "camera": Camera,
    "light_model": LightModel,
    "material": Material,
    "back_material": Material,
    "model": Model,
    "shading": Shading,
    "world_view": WorldView,
}
_TOP_KEYS = ("camera", "light_model", "lights", "material", "back_material", "model", "shading",
             "world_view")


# --------------------------------------------------------------------------------------------
# Parsing
# --------------------------------------------------------------------------------------------


class _Reader:
    """Turns a TOML document into a Scene, raising SceneError with file and key."""

    def __init__(self, name: str, base_dir: Path | None) -> None:
        self.name = name
        self.base_dir = base_dir

    def fail(self, key: str, value: Any, problem: str, allowed: str) -> SceneError:
        return SceneError(_("{name}: {key} = {value}: {problem} (allowed: {allowed})").format(
            name=self.name, key=key, value=show(value), problem=problem, allowed=allowed))

    def unknown(self, key: str, where: str, allowed: Sequence[str]) -> SceneError:
        close = difflib.get_close_matches(key[:100], allowed, n=1)
        hint = _("; did you mean '{key}'?").format(key=close[0]) if close else ""
        table = _(" in [{table}]").format(table=where) if where else ""
        return SceneError(_("{name}: unknown key '{key}'{table}{hint} (allowed: {allowed})")
                          .format(name=self.name, key=printable(key), table=table, hint=hint,
                                  allowed=", ".join(allowed)))

    def table(self, cls: type, data: Any, where: str, defaults: dict[str, Any] | None = None,
              extra: tuple[str, ...] = ()) -> tuple[Any, dict[str, Any]]:
        """Build ``cls`` from a TOML table; returns (object, the extra keys' raw values)."""
        if not isinstance(data, dict):
            raise self.fail(where, data, _("not a table"), _("a [{table}] table").format(
                table=where))
        fields = {f.name: f for f in dataclasses.fields(cls)}
        allowed = (*extra, *fields)
        for key in data:
            if key not in fields and key not in extra:
                raise self.unknown(key, where, allowed)
        values: dict[str, Any] = dict(defaults or {})
        for key, f in fields.items():
            if key in data:
                try:
                    values[key] = f.metadata["kind"].parse(data[key])
                except KindError as p:
                    raise self.fail(f"{where}.{key}", data[key], p.problem, p.allowed) from None
        return cls(**values), {k: data[k] for k in extra if k in data}

    def material(self, data: Any, where: str) -> Material:
        defaults: dict[str, Any] = {}
        if isinstance(data, dict) and "preset" in data:
            name = data["preset"]
            names = tuple(presets())
            try:
                Choice(names).parse(name)
            except KindError as p:
                raise self.fail(f"{where}.preset", name, p.problem, p.allowed) from None
            defaults = dataclasses.asdict(Material.from_preset(name))
        mat, _extra = self.table(Material, data, where, defaults, extra=("preset",))
        return mat

    def scene(self, doc: dict[str, Any], others: tuple[str, ...] = ()) -> Scene:
        for key in doc:
            if key not in _TOP_KEYS:
                raise self.unknown(key, "", (*_TOP_KEYS, *others))
        parts: dict[str, Any] = {}
        for key, cls in _TABLES.items():
            if key not in doc:
                continue
            if cls is Material:
                parts[key] = self.material(doc[key], key)
            else:
                parts[key], _extra = self.table(cls, doc[key], key)
        if "lights" in doc:
            raw = doc["lights"]
            if not isinstance(raw, list):
                raise self.fail("lights", raw, _("not an array of tables"),
                                _("[[lights]] tables, at most {n}").format(n=MAX_LIGHTS))
            if len(raw) > MAX_LIGHTS:
                raise self.fail("lights", _("<{n} lights>").format(n=len(raw)),
                                _("too many lights"),
                                _("at most {n} (GL_LIGHT0..GL_LIGHT7)").format(n=MAX_LIGHTS))
            parts["lights"] = [
                self.table(Light, item, f"lights[{i}]", None if i == 0 else _black_light())[0]
                for i, item in enumerate(raw)
            ]
        scene = Scene(**parts)
        if scene.model.path is not None:
            try:
                path = user_path(scene.model.path)
            except UserFileError as e:
                problem = str(e).split(": ", 1)[-1]
                raise self.fail("model.path", scene.model.path, problem,
                                _("a path to a mesh file")) from None
            if self.base_dir is not None:
                if not path.is_absolute():
                    path = _windows_separators(self.base_dir, path)
                try:
                    scene.model.path = str(path.resolve())
                except (OSError, RuntimeError):  # a link loop: reading the mesh says so
                    scene.model.path = os.path.abspath(path)
        self.check(scene, shape_given="shape" in doc.get("model", {}))
        return scene

    def check(self, scene: Scene, shape_given: bool = False) -> None:
        """Rules that tie several values together."""
        problem = camera_problem(scene.camera)
        if problem is not None:
            key, value, what, allowed = problem
            raise self.fail(key, value, what, allowed)
        model = scene.model
        if model.path is not None and shape_given:
            raise self.fail("model.path", model.path, _("given together with model.shape"),
                            _("either shape or path"))
        if model.surface == "exact" and (model.path is not None
                                         or not SHAPES[model.shape].exact):
            exact = ", ".join(name for name, info in SHAPES.items() if info.exact)
            raise self.fail("model.surface", model.surface,
                            (_("a mesh file has no exact form") if model.path else
                             _("{shape} has no exact form").format(shape=model.shape)),
                            _('"mesh"; "exact" for {shapes}').format(shapes=exact))
        if model.path is None:
            if model.normals not in SHAPE_NORMAL_MODES:
                raise self.fail("model.normals", model.normals,
                                _("a built-in shape has no file normals"),
                                Choice(SHAPE_NORMAL_MODES).allowed)
            info = SHAPES[model.shape]
            tess = model.tessellation
            if tess is not None and not info.fits(tess):
                raise self.fail("model.tessellation", list(tess), _("does not fit the shape"),
                                info.allowed(model.shape))
        else:
            if model.normals not in FILE_NORMAL_MODES:
                raise self.fail("model.normals", model.normals,
                                _("a mesh file has no analytic normals"),
                                Choice(FILE_NORMAL_MODES).allowed)
            if model.tessellation is not None:
                raise self.fail("model.tessellation", list(model.tessellation),
                                _("a mesh file has no tessellation"),
                                _("leave it out for a file"))
        q = model.orientation
        if math.sqrt(sum(c * c for c in q)) < 1e-6:
            raise self.fail("model.orientation", q, _("is (almost) zero"),
                            _("a non-zero quaternion (w, x, y, z)"))
        th = scene.shading.toon_thresholds
        if not th[0] >= th[1] >= th[2]:
            raise self.fail("shading.toon_thresholds", th, _("not descending"),
                            _("3 numbers in 0..1, first >= second >= third"))


def camera_problem(cam: Camera) -> tuple[str, Any, str, str] | None:
    """Why a camera cannot be used (key, value, problem, allowed), or None if it can.

    gluLookAt needs the eye away from the center and an up vector not along the view.
    """
    view = tuple(c - e for c, e in zip(cam.center, cam.eye))
    norm_view = math.sqrt(sum(v * v for v in view))
    if norm_view <= 1e-9 * max(1.0, *map(abs, cam.eye)):
        return ("camera.center", cam.center, _("equals camera.eye"),
                _("a point other than the eye"))
    up_len = math.sqrt(sum(u * u for u in cam.up))
    if up_len == 0.0:
        return "camera.up", cam.up, _("is the zero vector"), _("a non-zero vector")
    cross = (
        cam.up[1] * view[2] - cam.up[2] * view[1],
        cam.up[2] * view[0] - cam.up[0] * view[2],
        cam.up[0] * view[1] - cam.up[1] * view[0],
    )
    if math.sqrt(sum(c * c for c in cross)) <= 1e-6 * up_len * norm_view:
        return ("camera.up", cam.up, _("is parallel to the view direction"),
                _("a vector not parallel to center - eye"))
    if cam.far <= cam.near:
        return ("camera.far", cam.far, _("is not beyond near ({near})").format(
            near=fmt(cam.near)), "far > near")
    if cam.far > DEPTH_RATIO_LIMIT * cam.near:
        return ("camera.far", cam.far,
                _("is {ratio} times near ({near}): the depth buffer cannot resolve that").format(
                    ratio=fmt(cam.far / cam.near), near=fmt(cam.near)),
                _("far at most {limit} x near").format(limit=fmt(DEPTH_RATIO_LIMIT)))
    return None


def _toml_error_line(err: Exception) -> str:
    lineno = _error_line_number(err)
    msg = str(err).split(" (at line ")[0]
    return _("line {n}: {message}").format(n=lineno, message=msg) if lineno is not None else msg


def _windows_separators(base_dir: Path, path: Path) -> Path:
    """``base_dir / path``, or with backslashes read as separators where only that exists.

    A scene saved on Windows before paths were written with ``/`` holds backslashes.
    """
    joined = base_dir / path
    text = str(path)
    if os.sep == "/" and "\\" in text and not joined.exists():
        other = base_dir / text.replace("\\", "/")
        if other.exists():
            return other
    return joined


def _error_line_number(err: Exception) -> int | None:
    lineno = getattr(err, "lineno", None)
    if lineno is None and "(at line " in str(err):
        with contextlib.suppress(ValueError):
            lineno = int(str(err).split("(at line ", 1)[1].split(",", 1)[0].split(")", 1)[0])
    return lineno


_BASIC_STRING_WITH_BACKSLASH = re.compile(r'"([^"\n]*\\[^"\n]*)"')


def _backslash_path_problem(text: str, err: Exception, name: str) -> str | None:
    r"""The message for a Windows path written in a "..." string, or None for another error.

    In TOML's double-quoted strings a backslash starts an escape, so ``"C:\Users\eva"`` is
    refused ("Invalid hex value": ``\U`` wants 8 hex digits) instead of read as a path.
    """
    lineno = _error_line_number(err)
    lines = text.splitlines()
    if lineno is None or not 1 <= lineno <= len(lines):
        return None
    found = _BASIC_STRING_WITH_BACKSLASH.search(lines[lineno - 1])
    if found is None:
        return None
    value = found.group(1)
    slashes, quoted = printable(value.replace("\\", "/"), 100), printable(value, 100)
    return _("{name}: line {n}: a backslash in a \"...\" string starts an escape in TOML; "
             "write the path with forward slashes, \"{slashes}\", or in single quotes, "
             "'{quoted}'").format(name=name, n=lineno, slashes=slashes, quoted=quoted)


_LONG_DIGITS = re.compile(rf"[0-9_]{{{SCENE_DIGITS_LIMIT + 1},}}")


def loads_scene(text: str, name: str = "<scene>", base_dir: str | Path | None = None) -> Scene:
    """Parse a scene from TOML text.

    Args:
        text: The TOML document.
        name: What to call it in messages (usually the file name).
        base_dir: Where a relative ``model.path`` is resolved from.

    Returns:
        The validated scene.

    Raises:
        SceneError: with a one-line message naming the key, value and what is allowed.
    """
    return scene_from_doc(parse_toml(text, name), name, base_dir)


def scene_from_doc(doc: dict[str, Any], name: str = "<scene>",
                   base_dir: str | Path | None = None, others: tuple[str, ...] = ()) -> Scene:
    """A validated scene from a parsed TOML document (a lesson's step file minus its [step]).

    Args:
        doc: The document's tables.
        name: What to call it in messages.
        base_dir: Where a relative ``model.path`` is resolved from.
        others: Tables the file may have beside the scene's (taken out of ``doc`` already),
            named with the scene's when a key is unknown.

    Raises:
        SceneError: as :func:`loads_scene`.
    """
    return _Reader(name, Path(base_dir) if base_dir is not None else None).scene(doc, others)


def table_from_doc(cls: type, data: Any, where: str, name: str) -> Any:
    """A dataclass whose fields carry kinds (``_f``) from a TOML table, checked as a scene's.

    Unknown keys are refused (with a "did you mean"); each value is parsed by its field's
    kind. A lesson's ``[step]`` table is read this way.

    Raises:
        SceneError: one line: ``name: where.key = value: problem (allowed: ...)``.
    """
    return _Reader(name, None).table(cls, data, where)[0]


def read_text_file(path: str | Path,
                   what: str = N_("scene file")) -> tuple[Path, str, str]:
    """(the path, its name for messages, its text) of a user's UTF-8 TOML file.

    Raises:
        SceneError: a missing, unreadable, too large or non-UTF-8 file, in one line.
    """
    try:
        path = user_path(path)
        raw = read_user_file(path, what, SCENE_FILE_LIMIT)
    except UserFileError as e:
        raise SceneError(str(e)) from None
    name = display_path(path)
    try:
        # A byte order mark (Windows' Notepad writes one) is not part of the TOML text.
        return path, name, raw.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as e:
        raise SceneError(_("{name}: not UTF-8 text (byte {n})").format(name=name, n=e.start)) \
            from None


def parse_toml(text: str, name: str = "<scene>") -> dict[str, Any]:
    """A scene-sized TOML document parsed, refusing what a scene never needs.

    Raises:
        SceneError: too long, a number of absurdly many digits, bad TOML, nesting too deep.
    """
    if len(text) > SCENE_FILE_LIMIT:
        raise SceneError(_("{name}: {n} characters; a scene is at most {limit}").format(
            name=name, n=len(text), limit=size_text(SCENE_FILE_LIMIT)))
    digits = _LONG_DIGITS.search(text)
    if digits is not None:
        line = text.count("\n", 0, digits.start()) + 1
        raise SceneError(_("{name}: line {line}: a number of more than {n} digits (no scene "
                           "value needs more than 17)").format(name=name, line=line,
                                                                n=SCENE_DIGITS_LIMIT))
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        backslash = _backslash_path_problem(text, e, name)
        if backslash is not None:
            raise SceneError(backslash) from None
        raise SceneError(_("{name}: TOML syntax error at {where}").format(
            name=name, where=printable(_toml_error_line(e), 200))) from None
    except RecursionError:
        raise SceneError(_("{name}: arrays or tables nested too deeply for the TOML reader (a "
                           "scene nests at most 2 deep)").format(name=name)) from None
    except (ValueError, MemoryError) as e:  # tomllib passes on int() / float() errors
        raise SceneError(_("{name}: cannot read the TOML: {reason}").format(
            name=name, reason=printable(str(e)))) from None
    return doc


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene file.

    Args:
        path: The ``.toml`` file.

    Returns:
        The scene; a relative ``model.path`` is made absolute.

    Raises:
        SceneError: a missing or unreadable file, bad TOML, or any invalid value.
    """
    path, name, text = read_text_file(path)
    return loads_scene(text, name, path.parent.resolve())


def validate_scene(scene: Scene, name: str = "scene") -> Scene:
    """Check an in-memory scene by the same rules as a file.

    Returns:
        A validated copy (the round trip through TOML's data model).

    Raises:
        SceneError: if any value is out of range.
    """
    return _Reader(name, None).scene(_to_doc(scene, None))


# --------------------------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------------------------


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        # repr is the shortest string that reads back to the same float: exact round trip.
        return repr(value)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        # TOML's basic strings refuse U+0000-U+001F and U+007F (DEL) written raw
        escaped = "".join(c if " " <= c != "\x7f" else f"\\u{ord(c):04x}" for c in escaped)
        return f'"{escaped}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} to TOML")


def _plain(value: Any) -> Any:
    """Tuples as lists, as tomllib gives them."""
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _table_doc(obj: Any) -> dict[str, Any]:
    return {f.name: _plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)
            if getattr(obj, f.name) is not None}


def _portable_path(path: str, base_dir: Path) -> str:
    """``path`` relative to ``base_dir`` (else whole), written with ``/``.

    A file saved on Windows then loads on Linux and macOS; Windows reads ``/`` as its own.
    """
    try:
        rel = os.path.relpath(path, str(base_dir))
    except ValueError:  # another drive on Windows
        rel = path
    return rel.replace(os.sep, "/") if os.sep != "/" else rel


def _to_doc(scene: Scene, base_dir: Path | None) -> dict[str, Any]:
    doc: dict[str, Any] = {}
    for key in _TOP_KEYS:
        if key == "lights":
            doc["lights"] = [_table_doc(light) for light in scene.lights]
            continue
        obj = getattr(scene, key)
        table = _table_doc(obj)
        if key == "model" and scene.model.path is not None:
            table.pop("shape", None)
            if base_dir is not None:
                table["path"] = _portable_path(scene.model.path, base_dir)
        doc[key] = table
    return doc


def dumps_scene(scene: Scene, base_dir: str | Path | None = None) -> str:
    """The scene as TOML text; every value written, so nothing depends on defaults.

    Args:
        scene: The scene.
        base_dir: Where the file will live: ``model.path`` is written relative to it.
    """
    doc = _to_doc(scene, Path(base_dir) if base_dir is not None else None)
    lines = ["# pv112demo scene (see README.md for every key)"]
    if not doc["lights"]:
        lines.append("lights = []")  # a bare key must come before the first [table]
    for key in _TOP_KEYS:
        if key == "lights":
            for i, light in enumerate(doc["lights"]):
                lines += ["", f"[[lights]]  # GL_LIGHT{i}"]
                lines += [f"{k} = {_toml_value(v)}" for k, v in light.items()]
            continue
        lines += ["", f"[{key}]"]
        if key in ("material", "back_material"):
            name = getattr(scene, key).matching_preset()
            if name is not None:
                lines.append(f'preset = "{name}"')
        lines += [f"{k} = {_toml_value(v)}" for k, v in doc[key].items()]
    return "\n".join(lines) + "\n"


def save_scene(scene: Scene, path: str | Path, overwrite: bool = False) -> Path:
    """Write a scene file atomically (see :func:`pv112demo.userfiles.write_user_file`).

    What would not load back is refused before anything is written: the text is parsed by
    the same reader as a file (a NaN, a ninth light, a path with control characters all
    fail here, naming the key).

    Args:
        scene: The scene.
        path: Target ``.toml`` file.
        overwrite: Replace an existing file; without it an existing file (or one that appears
            while saving) is an error and is kept.

    Returns:
        The path written.

    Raises:
        SceneError: the scene is not valid, the file exists and ``overwrite`` is false, or it
            cannot be written (nothing is left behind).
    """
    try:
        path = user_path(path)
        folder = path.parent.resolve()
    except UserFileError as e:
        raise SceneError(str(e)) from None
    except (OSError, RuntimeError) as e:
        raise SceneError(_("{name}: cannot write: {reason}").format(name=display_path(path),
                                                                     reason=e)) from None
    name = display_path(path)
    text = dumps_scene(scene, folder)
    try:
        data = text.encode("utf-8")
    except UnicodeEncodeError as e:  # a file name that was not UTF-8 (surrogate escapes)
        raise SceneError(_("{name}: not saved: {text} is not UTF-8 text, which TOML needs")
                         .format(name=name, text=printable(text[max(0, e.start - 40):e.end]))) \
            from None
    loads_scene(text, _("{name} (not saved)").format(name=name), folder)
    try:
        return write_user_file(path, data, N_("scene file"), overwrite=overwrite)
    except UserFileError as e:
        raise SceneError(str(e)) from None

