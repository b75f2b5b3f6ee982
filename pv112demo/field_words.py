"""What a scene field and its values are called in words: a comparison's panel labels.

``--compare material.shininess=8,64`` labels its panels "shininess = 8" ("lesklost = 8" in
Czech), not with the path as typed: a student in the last row reads words. A path with no
words here keeps the path (``model.path = a.obj``); a value of a choice is said in words
where it has them ("Phong model", not ``phong``), a number as the file has it (8, not 8.0).
Every string is English, translated where it is read (:func:`label` is called as it is
shown, so a language switch renames the panels).
"""

from __future__ import annotations

import re
from typing import Any

from pv112demo.i18n import N_, _
from pv112demo.kinds import show

#: A field's name in words; ``lights[]`` stands for any light (the light is added, after the
#: first: "shininess (GL_LIGHT1)"); a component of a vector gets its letter (``position[3]``:
#: "light position w").
FIELDS: dict[str, str] = {
    "camera.eye": N_("eye position"),
    "camera.center": N_("centre"),
    "camera.up": N_("up vector"),
    "camera.fovy": N_("field of view"),
    "camera.near": N_("near plane"),
    "camera.far": N_("far plane"),
    "light_model.ambient": N_("global ambient"),
    "light_model.local_viewer": N_("local viewer"),
    "light_model.two_side": N_("two-sided lighting"),
    "lights[].position": N_("light position"),
    "lights[].space": N_("light space"),
    "lights[].ambient": N_("light Ka"),
    "lights[].diffuse": N_("light Kd"),
    "lights[].specular": N_("light Ks"),
    "lights[].spot_direction": N_("spot direction"),
    "lights[].spot_exponent": N_("spot exponent"),
    "lights[].spot_cutoff": N_("spot cutoff angle"),
    "lights[].attenuation": N_("attenuation"),
    "lights[].enabled": N_("light on"),
    "material.ambient": "Ka",
    "material.diffuse": "Kd",
    "material.specular": "Ks",
    "material.emission": "Ke",
    "material.shininess": N_("shininess"),
    "back_material.ambient": N_("back Ka"),
    "back_material.diffuse": N_("back Kd"),
    "back_material.specular": N_("back Ks"),
    "back_material.emission": N_("back Ke"),
    "back_material.shininess": N_("back shininess"),
    "model.shape": N_("model"),
    "model.normals": N_("vertex normals"),
    "model.tessellation": N_("tessellation"),
    "model.scale": N_("scale"),
    "model.translation": N_("translation"),
    "model.orientation": N_("rotation"),
    "model.normal_matrix": N_("normal matrix"),
    "model.surface": N_("surface"),
    "model.vertex_colors": N_("mesh colours"),
    "model.show_normals": N_("drawn normals"),
    "model.normal_length": N_("normal length"),
    "shading.mode": N_("shading"),
    "shading.specular": N_("specular model"),
    "shading.background": N_("background"),
    "shading.terms": N_("terms"),
    "shading.toon_thresholds": N_("toon thresholds"),
}
#: Components with a name of their own (the attenuation's three coefficients).
COMPONENTS: dict[str, str] = {
    "lights[].attenuation[0]": "Kc",
    "lights[].attenuation[1]": "Kl",
    "lights[].attenuation[2]": "Kq",
}
#: The fields whose components are colour channels (r g b a); others' are x y z w.
COLOURS = ("ambient", "diffuse", "specular", "emission", "background")
#: A choice's value said whole, in place of "field = value" (the shading mode's "flat" is
#: "flat shading"; the specular "phong" is the Phong reflection model, the shading mode
#: "phong" is Phong shading: two things the lecture keeps apart).
VALUES: dict[str, dict[Any, str]] = {
    "shading.mode": {"gouraud": N_("Gouraud shading"), "phong": N_("Phong shading"),
                     "flat": N_("flat shading"), "toon": N_("toon shading")},
    "shading.specular": {"blinn": N_("Blinn-Phong model"), "phong": N_("Phong model")},
    "model.normal_matrix": {"inverse_transpose": N_("normal matrix (M^-1)^T: right"),
                            "model": N_("normal matrix M: wrong"),
                            "none": N_("no normal matrix")},
    "model.normals": {"auto": N_("vertex normals: automatic"),
                      "analytic": N_("vertex normals: analytic"),
                      "average": N_("vertex normals: average"),
                      "area": N_("vertex normals: area-weighted"),
                      "angle": N_("vertex normals: angle-weighted"),
                      "file": N_("vertex normals: the file's own")},
}
#: true and false, said.
TRUTH = {True: N_("on"), False: N_("off")}

_LIGHT = re.compile(r"^lights\[(\d+)\]")
_COMPONENT = re.compile(r"^(.*)\[(\d+)\]$")


def _generic(path: str) -> tuple[str, int]:
    """``lights[2].spot_cutoff`` -> (``lights[].spot_cutoff``, 2); other paths' light is 0."""
    m = _LIGHT.match(path)
    if not m:
        return path, 0
    return "lights[]" + path[m.end():], int(m.group(1))


def field(path: str) -> str:
    """The field ``path`` in words in the language in use ("shininess"); else the path."""
    generic, light = _generic(path)
    if generic in COMPONENTS:
        words = COMPONENTS[generic]
    elif generic in FIELDS:
        words = _(FIELDS[generic])
    else:
        m = _COMPONENT.match(generic)
        if not m or m.group(1) not in FIELDS:
            return path
        letters = "rgba" if m.group(1).rsplit(".", 1)[-1] in COLOURS else "xyzw"
        k = int(m.group(2))
        words = f"{_(FIELDS[m.group(1)])} {letters[k] if k < 4 else k}"
    return f"{words} (GL_LIGHT{light})" if light else words


def plain(v: Any) -> str:
    """A value as a scene file has it, the shortest way: 8 not 8.0, model not "model"."""
    if isinstance(v, float) and v == int(v) and abs(v) < 1e15:
        return str(int(v))
    if isinstance(v, str):
        return v
    return show(list(v) if isinstance(v, tuple) else v)


def value(v: Any) -> str:
    """A value as a label shows it: as the file has it (:func:`plain`), true and false said."""
    return _(TRUTH[v]) if isinstance(v, bool) else plain(v)


def label(path: str, v: Any) -> str:
    """A panel's label: "shininess = 8", or a choice's value in words ("Phong model")."""
    words = VALUES.get(_generic(path)[0], {})
    if isinstance(v, str) and v in words:
        return _(words[v])
    return f"{field(path)} = {value(v)}"
