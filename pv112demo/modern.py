"""The command window's second form: the same scene as a modern OpenGL program sets it (pure).

Slide 2: modern OpenGL has no built-in lighting; a program gives its shader buffers,
attributes and uniforms. :func:`modern_lines` writes what this app's program for the scene
needs, in the lecture's names where the lecture has them: the normal buffer and its attribute
(slides 5-6: ``glGenBuffers``, ``glBufferData``, ``glVertexAttribPointer(2, 3, GL_FLOAT,
...)``: ``in_normal`` is at location 2 in ``shaders/surface.vert``), the matrices (glm, as
the course's code), then one ``glUniform*`` call per uniform the specialized shader reads
(:func:`pv112demo.gpu.programs.required_uniforms`), with the values it is given
(:func:`pv112demo.gpu.programs.lighting_uniforms`, the one home of those values). A value that
is a scene's number is a :class:`~pv112demo.commands.Cell` (dragged as the tutors' numbers);
one the app computes (a light's position in world space, cos of the cutoff) is shown as it
is given, its scene numbers as cells beside it.

:func:`shader_lines` is the specialized shader itself, readable (no ``#line`` markers:
:func:`pv112demo.gpu.shader_source.readable`), and :func:`term_lines` the lines of each term
of the equation in it (what the window highlights when the Explain window selects a term).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from pv112demo.commands import POSITION_DEMO_COARSE, XYZW, Cell, Line, _blocks, _numbers, cell
from pv112demo.gpu.programs import (
    FeatureKey,
    feature_key,
    lighting_uniforms,
    program_shader_sources,
    required_uniforms,
)
from pv112demo.gpu.shader_source import readable
from pv112demo.i18n import _
from pv112demo.meshes import mesh_for_model
from pv112demo.scene import Scene

#: ``in_normal``'s attribute location (``layout(location = 2)`` in shaders/surface.vert), as
#: on the lecture's slide 6.
NORMAL_LOCATION = 2
#: The bytes of one vertex of the app's interleaved buffer (position, normal, colour) and
#: where its normal starts.
VERTEX_STRIDE, NORMAL_OFFSET = 40, 12


def key_of(scene: Scene) -> FeatureKey:
    """The feature key of the program the screen view draws the scene with."""
    mesh = mesh_for_model(scene.model, scene.shading.mode)
    return feature_key(scene, color_material=mesh.colors is not None
                       and scene.model.vertex_colors)


def _num(x: float) -> str:
    text = f"{float(x):.2f}"
    return " " * max(0, 5 - len(text)) + ("0.00" if text == "-0.00" else text)


def _cells(scene: Scene, path: str, count: int, label: str, coarse: float = 1.0) -> list[Cell]:
    names = XYZW if count == 3 and ("position" in path or "direction" in path
                                    or "eye" in path) else "rgba"
    return [cell(f"{path}[{k}]", f"{label} {names[k]}", coarse=coarse) for k in range(count)]


def _args(scene: Scene, cells: list[Cell]) -> list[str | Cell]:
    """Cells as arguments: each right-aligned (the columns line up), a comma between."""
    out: list[str | Cell] = []
    for k, c in enumerate(cells):
        if k:
            out.append(",")
        out += _numbers(scene, " ", c)
    return out


def _uniform(scene: Scene, uniform: str, cells: list[Cell]) -> Line:
    """``glUniform{n}f(loc(uniform), cells...)``."""
    return Line([f'glUniform{len(cells)}f(loc("{uniform}"),', *_args(scene, cells), ");"],
                "small")


def _computed(uniform: str, values: tuple[float, ...], note: list[str | Cell]) -> list[Line]:
    """A uniform the app computes from the scene, and (a comment line) from what."""
    args = ", ".join(_num(v) for v in values)
    lines = [Line([f'glUniform{len(values)}f(loc("{uniform}"), {args});'], "small")]
    if note:
        lines.append(Line(["    /* ", *note, " */"], "small", comment=True))
    return lines


def buffer_lines(scene: Scene) -> list[Line]:
    """The normals as a vertex attribute (slides 5-6), for this scene's mesh."""
    mesh = mesh_for_model(scene.model, scene.shading.mode)
    n = len(mesh.vertices)
    return [
        Line(["GLuint normalbuffer;"]),
        Line(["glGenBuffers(1, &normalbuffer);"], "small"),
        Line(["glBindBuffer(GL_ARRAY_BUFFER, normalbuffer);"], "small"),
        Line([f"glBufferData(GL_ARRAY_BUFFER, {n} * sizeof(glm::vec3), &normals[0], "
              "GL_STATIC_DRAW);"], "small"),
        Line([f"glEnableVertexAttribArray({NORMAL_LOCATION});"], "small"),
        Line(["glBindBuffer(GL_ARRAY_BUFFER, normalbuffer);"], "small"),
        Line([f"glVertexAttribPointer({NORMAL_LOCATION}, 3, GL_FLOAT, GL_FALSE, 0, (void*)0);"],
             "small"),
        Line(["/* " + _("this app keeps position, normal and colour in one buffer: stride "
                        "{stride}, the normal at offset {offset}").format(
            stride=VERTEX_STRIDE, offset=NORMAL_OFFSET) + " */"], "small", comment=True),
    ]


def matrix_lines(scene: Scene, key: FeatureKey, coarse: float = 1.0) -> list[Line]:
    """The program and its matrices: model (T R S), normal matrix, projection * view."""
    t = [cell(f"model.translation[{k}]", f"T {XYZW[k]}") for k in range(3)]
    s = [cell(f"model.scale[{k}]", f"S {XYZW[k]}") for k in range(3)]
    eye, center, up = (_cells(scene, f"camera.{name}", 3, name, coarse)
                       for name in ("eye", "center", "up"))
    fovy = cell("camera.fovy", "fovy")
    normal = {"inverse_transpose": "glm::inverseTranspose(glm::mat3(model))",
              "model": "glm::mat3(model)  /* " + _("the mistake: not (M^-1)^T") + " */",
              "none": "glm::mat3(1.0f)  /* " + _("not transformed") + " */"}
    lines = [
        Line(["glUseProgram(program);  /* " + _("the shader below: {what}").format(
            what=key.describe()) + " */"], "small"),
        Line(["auto loc = [&](const char* name) { return glGetUniformLocation(program, "
              "name); };"], "small"),
        Line(["glm::vec3 T(", *_args(scene, t), " ), S(", *_args(scene, s), " );"]),
        Line(["glm::mat4 model = glm::translate(T) * glm::mat4_cast(R) * glm::scale(S);"],
             "small"),
        Line(['glUniformMatrix4fv(loc("model"), 1, GL_FALSE, &model[0][0]);'], "small"),
        Line([f"glm::mat3 normal_matrix = {normal[scene.model.normal_matrix]};"], "small"),
        Line(['glUniformMatrix3fv(loc("normal_matrix"), 1, GL_FALSE, &normal_matrix[0][0]);'],
             "small"),
        Line(["glm::mat4 view = glm::lookAt(glm::vec3(", *_args(scene, eye), " ), center, up);"]),
        Line(["glm::mat4 projection = glm::perspective(glm::radians(", *_numbers(scene, fovy),
              "f), aspect, near, far);"]),
        Line(['glUniformMatrix4fv(loc("view_projection"), 1, GL_FALSE, '
              "&(projection * view)[0][0]);"], "small"),
    ]
    del center, up  # drawn with the eye's cells: the rest of gluLookAt is the 1997 form's
    return lines


def light_lines(scene: Scene, key: FeatureKey, index: int, coarse: float = 1.0) -> list[Line]:
    """One light's uniforms: ``lights[slot].*`` for GL_LIGHT{index} (the edited light)."""
    enabled = [i for i, _light in scene.enabled_lights()]
    if key.mode == "toon":
        enabled = enabled[:1]
    if index not in enabled:
        return [Line(["/* " + _("GL_LIGHT{i} is not drawn (disabled)").format(i=index)
                      + " */"], "small", comment=True)]
    slot = enabled.index(index)
    needed = required_uniforms(key)
    values = lighting_uniforms(scene, key)
    base, light = f"lights[{slot}]", f"lights[{index}]"
    pos = [cell(f"{light}.position[{k}]", f"light_pos {XYZW[k]}", coarse=coarse)
           for k in range(4)]
    lines: list[Line] = []
    if f"{base}.position" in needed:
        where = _("eye space, mapped to the world") if scene.lights[index].space == "eye" \
            else _("world space")
        lines += _computed(f"{base}.position", values[f"{base}.position"],
                           [f"GL_LIGHT{index} {{", *_args(scene, pos), " } ",
                            _("in {where}, its largest |c| made 1").format(where=where)])
    for name, label in (("ambient", "Ia"), ("diffuse", "Id"), ("specular", "Is")):
        if f"{base}.{name}" in needed:
            lines.append(_uniform(scene, f"{base}.{name}",
                                  _cells(scene, f"{light}.{name}", 3, label)))
    if f"{base}.spot_direction" in needed:
        lines += _computed(f"{base}.spot_direction", values[f"{base}.spot_direction"],
                           [_("spot_direction in world space, unit")])
        lines.append(_uniform(scene, f"{base}.spot_exponent",
                              [cell(f"{light}.spot_exponent", "spot_exponent")]))
        cutoff = cell(f"{light}.spot_cutoff", "spot_cutoff")
        lines += _computed(f"{base}.spot_cos_cutoff", (values[f"{base}.spot_cos_cutoff"],),
                           ["cos(", *_numbers(scene, cutoff), ")"])
    if f"{base}.attenuation" in needed:
        lines.append(_uniform(scene, f"{base}.attenuation",
                              [cell(f"{light}.attenuation[{k}]", label)
                               for k, label in enumerate(("Kc", "Kl", "Kq"))]))
    others = [f"GL_LIGHT{i}" for i in enabled if i != index]
    if others:
        lines.append(Line(["/* " + _("and the same for {lights}").format(
            lights=", ".join(others)) + " */"], "small", comment=True))
    return lines


def material_lines(scene: Scene, key: FeatureKey) -> list[Line]:
    """The materials' uniforms (the back one with two-sided lighting)."""
    needed = required_uniforms(key)
    lines: list[Line] = []
    for uniform, side in (("front_material", "material"), ("back_material", "back_material")):
        for name, label, count in (("ambient", "Ka", 4), ("diffuse", "Kd", 4),
                                   ("specular", "Ks", 3), ("emission", "Ke", 3)):
            if f"{uniform}.{name}" in needed:
                lines.append(_uniform(scene, f"{uniform}.{name}",
                                      _cells(scene, f"{side}.{name}", count, label)))
        if f"{uniform}.shininess" in needed:
            lines.append(_uniform(scene, f"{uniform}.shininess",
                                  [cell(f"{side}.shininess", "Se", kind="whole")]))
    return lines


def model_lines(scene: Scene, key: FeatureKey) -> list[Line]:
    """The light model's and the viewer's uniforms, the toon bands."""
    needed = required_uniforms(key)
    values = lighting_uniforms(scene, key)
    lines: list[Line] = []
    if "global_ambient" in needed:
        lines.append(_uniform(scene, "global_ambient",
                              _cells(scene, "light_model.ambient", 3, "lmodel_Ka")))
    if "eye_position" in needed:
        lines.append(_uniform(scene, "eye_position", _cells(scene, "camera.eye", 3, "eye")))
    if "viewer_direction" in needed:
        lines += _computed("viewer_direction", values["viewer_direction"],
                           [_("an infinite viewer: towards the eye, everywhere")])
    if "toon_thresholds" in needed:
        lines.append(_uniform(scene, "toon_thresholds",
                              [cell(f"shading.toon_thresholds[{k}]", "threshold")
                               for k in range(3)]))
        lines.append(Line(['glUniform3fv(loc("toon_colors"), 4, &toon_colors[0][0]);'],
                          "small"))
    return lines


def draw_line(scene: Scene) -> Line:
    """The draw call."""
    mesh = mesh_for_model(scene.model, scene.shading.mode)
    return Line([f"glDrawElements(GL_TRIANGLES, {3 * len(mesh.faces)}, GL_UNSIGNED_INT, 0);"],
                "small")


def modern_lines(scene: Scene, demo: str, page: str = "material",
                 light_index: int = 0) -> list[Line]:
    """Every line of the command window's modern form (the calls; the shader is beside).

    Light & Material's page chooses the uniforms after the light's (material, spotlight &
    attenuation: the light's own, light model); Light Positioning shows the light and the
    camera, as its 1997 form.
    """
    key = key_of(scene)
    coarse = POSITION_DEMO_COARSE if demo == "position" else 1.0
    if not scene.lights:
        return [Line(["/* " + _("no lights: add one in the panel") + " */"], "small",
                      comment=True)]
    i = min(max(light_index, 0), len(scene.lights) - 1)
    groups = [buffer_lines(scene), matrix_lines(scene, key, coarse),
              light_lines(scene, key, i, coarse)]
    if demo == "material" and page == "material":
        groups.append(material_lines(scene, key))
    elif demo == "material" and page == "lmodel":
        groups.append(model_lines(scene, key))
    else:
        groups.append(material_lines(scene, key) + model_lines(scene, key))
    groups.append([draw_line(scene)])
    return _blocks(*groups)


# --------------------------------------------------------------------------------------------
# The shader beside the calls
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ShaderText:
    """The specialized shader as shown: both stages, readable, and where each term is.

    Attributes:
        text: The vertex shader, then the fragment shader, with a heading line each.
        terms: An Explain window row's label ("diffuse", "attenuation", "sum") -> the lines
            (1-based, in ``text``) that compute it.
    """

    text: str
    terms: dict[str, tuple[int, ...]]


#: The comment that opens each term's lines in shaders/lighting.glsl, by the Explain window's
#: row label; the lines run to the next blank line or the next such comment.
TERM_COMMENTS = {"emission": "emission", "global ambient": "global ambient",
                 "ambient": "ambient", "diffuse": "diffuse", "specular": "specular",
                 "attenuation": "attenuation", "spot": "spot"}
#: Rows whose lines are one statement, found by its text.
TERM_STATEMENTS = {"sum": r"return attenuation \* spot \*", "clamped": r"clamp\(total",
                   "sum (unclamped)": r"total \+= light_term", "toon": r"intensity"}
_COMMENT = re.compile(r"^\s*//\s*([a-z ]+):")


def term_lines(lines: list[str]) -> dict[str, tuple[int, ...]]:
    """Each term's lines (1-based) in a shader's text lines (see :data:`TERM_COMMENTS`)."""
    out: dict[str, list[int]] = {}
    words = {w: label for label, w in TERM_COMMENTS.items()}
    current: str | None = None
    for n, text in enumerate(lines, 1):
        m = _COMMENT.match(text)
        if m is not None:
            current = words.get(m.group(1).strip())
        elif not text.strip():
            current = None
        if current is not None:
            out.setdefault(current, []).append(n)
        for label, pattern in TERM_STATEMENTS.items():
            if re.search(pattern, text) and not text.lstrip().startswith("//"):
                out.setdefault(label, []).append(n)
    return {label: tuple(ns) for label, ns in out.items()}


def shader_text(scene: Scene) -> ShaderText:
    """The program the screen view draws the scene with, as a student reads it."""
    vs, fs = program_shader_sources(key_of(scene))
    lines = ["// ==== " + _("vertex shader") + " ===="]
    lines += [line.text for line in readable(vs)]
    lines += ["", "// ==== " + _("fragment shader") + " ===="]
    lines += [line.text for line in readable(fs)]
    return ShaderText("\n".join(lines) + "\n", term_lines(lines))
