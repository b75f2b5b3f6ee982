"""Compare: the same scene once per value of one field, side by side (``--compare``, layouts).

``material.shininess=8,64,128`` is slide 11's strip; ``model.normal_matrix=inverse_transpose,
model`` the normal matrix right against wrong; :data:`COMPONENTS` is slide 6 (ambient, diffuse,
specular and their sum, each a ``shading.terms`` subset); ``material.preset=brass,bronze,...``
is slide 18's table (a grid, one preset each: ``preset`` names a row of the material table, as
a scene file's ``[material] preset`` does, rather than a field). A :class:`Compare` names a
field path and its values (each parsed and checked as a scene file would, by
:func:`pv112demo.fields.parse_value`) and makes one validated copy of the scene per value.
The copies are derived from the current scene every time it changes, so every panel stays
live while the sliders move.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from pv112demo import field_words, fields
from pv112demo.i18n import N_, _
from pv112demo.kinds import Choice, KindError, printable, show
from pv112demo.materials import presets
from pv112demo.meshes import MeshError, check_picked_vertex, mesh_for_model
from pv112demo.scene import Material, Scene, SceneError, validate_scene

#: More panels than this would each be too small to read (a row of them).
MAX_VALUES = 8
#: The paths that name a material preset (a row of the table) instead of a field: the whole
#: material is set from it, as the tutor's materials menu does. A grid shows them all.
PRESET_PATHS = ("material.preset", "back_material.preset")

#: One-click comparisons of the lecture (the window's panel and view menu offer them):
#: what a student should see side by side, as ``PATH=V1,V2,...``. A label names its slides
#: by placeholder (:func:`pv112demo.slides.with_slides` fills them where it is shown).
PRESETS: dict[str, str] = {
    N_("normal matrix: right vs wrong (slide {normal_matrix})"):
        "model.normal_matrix=inverse_transpose,model",
    N_("normal matrix: right, wrong, none"): "model.normal_matrix=inverse_transpose,model,none",
    N_("vertex normals: average, area, angle (slide {vertex_normal})"):
        "model.normals=average,area,angle",
    N_("flat vs smooth (slides {face_normal}, {vertex_normal})"): "shading.mode=flat,phong",
    N_("shininess 8, 64, 128 (slide {shininess})"): "material.shininess=8,64,128",
    N_("specular: Blinn-Phong vs Phong (slides {phong_specular}, {blinn_phong})"):
        "shading.specular=blinn,phong",
}


@dataclass(frozen=True)
class Variant:
    """One panel of a comparison: its scene, and its label in the language in use."""

    compare: Compare
    index: int
    scene: Scene

    @property
    def label(self) -> str:
        """What the panel is called (made when read: a language switch renames it)."""
        return self.compare.label(self.index)


@dataclass(frozen=True)
class Compare:
    """One field path and the values it takes, one panel each.

    Attributes:
        path: The field path (``"material.shininess"``).
        values: The values, already checked against the field's kind.
        labels: What each panel is called; by default ``"shininess = 8"``.
    """

    path: str
    values: tuple[Any, ...]
    labels: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        most = len(presets()) if self.is_preset else MAX_VALUES
        if not 1 <= len(self.values) <= most:
            raise SceneError(_("compare {path}: {values} values (allowed: 1 to "
                               "{limit})").format(
                path=self.path, values=len(self.values), limit=most))
        if self.labels is not None and len(self.labels) != len(self.values):
            raise SceneError(_("compare {path}: {labels} labels for {values} "
                               "values").format(
                path=self.path, labels=len(self.labels),
                values=len(self.values)))

    @property
    def is_preset(self) -> bool:
        """Whether the values are material presets (a table of materials: click one to take it)."""
        return self.path in PRESET_PATHS

    def label(self, k: int) -> str:
        """The label of panel k: the given one (translated where shown), or in words.

        In words in the language in use ("shininess = 8", :func:`pv112demo.field_words.label`):
        a :class:`Variant` asks for it each time it is shown.
        """
        if self.labels is not None:
            return self.labels[k]
        if self.is_preset:
            return presets()[self.values[k]].label
        return field_words.label(self.path, self.values[k])

    def variants(self, scene: Scene) -> list[Variant]:
        """The scene once per value (copies; ``scene`` is not changed).

        Each copy is checked as a scene file with that value would be: its ranges, its mesh
        (built: cached, so the window's panels reuse it) and its picked vertex.

        Raises:
            SceneError: a value that makes this scene invalid (e.g. a tessellation that does
                not fit its shape, ``lights[3]`` of a scene with one light, a picked vertex the
                mesh lacks), naming the path and the value.
        """
        out = []
        for k, value in enumerate(self.values):
            name = f"compare {self.path} = {field_words.plain(value)}"
            copy = scene.copy()
            try:
                if self.is_preset:
                    setattr(copy, self.path.split(".")[0], Material.from_preset(value))
                else:
                    fields.assign(copy, self.path, value)
                copy = validate_scene(copy, name)
                mesh = mesh_for_model(copy.model, copy.shading.mode)
                check_picked_vertex(copy.model, mesh,
                                    "compare" if self.path == "model.picked_vertex" else name)
            except fields.FieldPathError as e:
                raise SceneError(_("compare: {e}").format(e=e)) from None
            except (SceneError, MeshError) as e:
                raise SceneError(str(e)) from None
            out.append(Variant(self, k, copy))
        return out


#: Slide 6: the Phong model's components alone and their sum (``--view components``, the
#: window's components layout). Ambient is the global one and every light's; emission, a
#: property of the material rather than of the lighting, is in none of them (``--terms
#: emission`` shows it alone).
COMPONENTS = Compare("shading.terms", (("global_ambient", "ambient"), ("diffuse",),
                                       ("specular",),
                                       ("global_ambient", "ambient", "diffuse", "specular")),
                     (N_("ambient (global + lights)"), N_("diffuse"), N_("specular"),
                      N_("sum")))


def split_values(text: str) -> list[str]:
    """``8,64,128`` -> ["8", "64", "128"]; commas inside [...] or quotes do not split."""
    parts, depth, quote, start = [], 0, "", 0
    for i, c in enumerate(text):
        if quote:
            quote = "" if c == quote else quote
        elif c in "\"'":
            quote = c
        elif c == "[":
            depth += 1
        elif c == "]":
            depth -= 1
        elif c == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return [p.strip() for p in parts]


def parse_compare(text: str, labels: Sequence[str] | None = None) -> Compare:
    """A comparison from ``PATH=V1,V2,...`` (values written as in a scene file).

    Raises:
        SceneError: not ``PATH=VALUES``, an unknown path or a value the field does not allow;
            one line naming the path and the value.
    """
    path, sep, values = text.partition("=")
    path = path.strip()
    if not sep or not path or not values.strip():
        raise SceneError(_("compare '{text}': expected PATH=V1,V2,... (e.g. "
                           "material.shininess=8,64,128)").format(
            text=printable(text)))
    if path in PRESET_PATHS:
        parsed = tuple(_preset(path, v) for v in split_values(values))
        return Compare(path, parsed, tuple(labels) if labels is not None else None)
    try:
        fields.info(path)
    except fields.FieldPathError as e:
        raise SceneError(_('compare: {e}').format(e=e)) from None
    parsed = tuple(fields.parse_value(path, v) for v in split_values(values))
    return Compare(path, parsed, tuple(labels) if labels is not None else None)


def _preset(path: str, text: str) -> str:
    """A preset's name (bare or quoted), checked against the material table."""
    name = text.strip().strip("\"'")
    try:
        return Choice(tuple(presets())).parse(name)
    except KindError as p:
        raise SceneError(f"{path} = {show(name)}: {p.problem} (allowed: {p.allowed})") from None
