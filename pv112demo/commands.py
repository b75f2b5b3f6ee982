"""The command manipulation window: the GL calls as text, every number a cell you drag.

The lines are those of the original tutors (Nate Robins, 1997): for Light Positioning the light
position and ``gluLookAt``, in the order that decides the light's space; for Light & Material
the light block and one page (material, spotlight & attenuation, light model). A cell reads
and writes the scene directly, so the text always equals the state: it is the code that would
draw the picture. Every number is shown in one format, the tutors' two decimals (GLint values
as integers), right-aligned so that the columns line up; a value with more digits (a preset's
0.105882) shows all of them when the mouse rests on it, and "copy the code" writes every digit.

Comment lines say what plain GL code could not (more lights, per-fragment shading, Phong's
R.Eye specular), so that the text never claims more than it is.

Dragging (as the tutors): press on a number and move the mouse vertically; each pixel adds
``step`` (up is larger), clamped to the cell's range. Double-click a number to type it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

from pv112demo import fields
from pv112demo.i18n import N_, _, language
from pv112demo.scene import Scene
from pv112demo.transforms import rotation_angle_axis

COMMAND_PAGES = ("material", "spot", "lmodel")
#: The command window's two forms of the same scene: the tutors' 1997 calls, or what a modern
#: OpenGL program sets (:mod:`pv112demo.modern`).
CODE_FORMS = ("1997", "modern")
PAGE_TITLES = {"material": N_("Material"), "spot": N_("Spotlight & attenuation"),
               "lmodel": N_("Light model")}
DEFAULT_DESCRIPTION = N_("Click on the arguments and move the mouse to modify values.")
#: The width every number is padded to (right-aligned): "-2.00", " 0.51", "10.00".
NUMBER_WIDTH = 5
#: Light Positioning's numbers move ten times faster per pixel than Light & Material's (the
#: tutors' feel: a light or the eye crosses the scene in a short drag).
POSITION_DEMO_COARSE = 10.0


@dataclass(frozen=True)
class Cell:
    """A number in the text, bound to one scalar of the scene by its field path.

    Attributes:
        key: The field path it reads and writes, e.g. "lights[0].position[3]" (tests and the
            UI find a cell by it).
        low: Smallest value a drag reaches.
        high: Largest value a drag reaches.
        step: Change per pixel of vertical drag.
        doc: What the value means (the description line while it is held), translated.
        special: Extra value beyond ``high`` a drag snaps to (spot cutoff 180), or None.
        kind: "float", "int" (GLint: shown as an integer), "whole" (a float that a drag moves
            in whole steps, as the tutor's shininess) or "flag" (0.0 / 1.0).
    """

    key: str
    low: float
    high: float
    step: float
    doc: str
    special: float | None = None
    kind: str = "float"

    def get(self, scene: Scene) -> float:
        """The value in the scene, as a number (a flag is 0.0 or 1.0)."""
        return float(fields.get(scene, self.key))

    def set(self, scene: Scene, value: float) -> None:
        """Write a value (already clamped and snapped) into the scene."""
        fields.assign(scene, self.key, value >= 0.5 if self.kind == "flag" else value)

    def clamp(self, value: float) -> float:
        """The value a drag or a typed number becomes: in range, snapped to the step."""
        if self.special is not None and value > self.high:
            return self.special
        value = min(max(value, self.low), self.high)
        if self.kind in ("int", "whole", "flag") or self.step >= 1.0:
            return float(round(value / self.step) * self.step)
        # snap to the step's decimals so the text stays short and exact
        decimals = max(0, len(f"{self.step:.10f}".rstrip("0").split(".")[1]))
        return round(value, decimals)

    def drag_value(self, start: float, pixels_up: float) -> float:
        """The value after dragging ``pixels_up`` pixels from a press at value ``start``."""
        if self.special is not None and start == self.special:
            start = self.high + self.step  # one pixel down from "off" gives the top of range
        return self.clamp(start + pixels_up * self.step)

    def text(self, scene: Scene) -> str:
        """The value as the text shows it."""
        return format_value(self.get(scene), self.kind)

    def exact(self, scene: Scene) -> str:
        """The value with every digit it has (hover, copy)."""
        return exact_value(self.get(scene), self.kind)


def cell(path: str, label: str = "", kind: str = "float", coarse: float = 1.0,
         doc: str | None = None) -> Cell:
    """The cell of a field path, its range and step read from the scene field's slider.

    Args:
        path: The field path.
        label: The name the text gives the value ("light_Kd r"), in front of the field's doc.
        kind: How the number is shown (see :class:`Cell`).
        coarse: Multiplies the step (Light Positioning's faster drags).
        doc: The description instead of the field's own.
    """
    # Made once per language: the text is rebuilt every frame a drag changes the scene.
    return _cell(path, label, kind, coarse, doc, language())


@lru_cache(maxsize=2048)
def _cell(path: str, label: str, kind: str, coarse: float, doc: str | None,
          lang: str) -> Cell:
    fi = fields.info(path)
    s = fi.slider
    text = doc if doc is not None else _(fi.doc)
    return Cell(path, s.low, s.high, s.step * coarse, f"{label}: {text}" if label else text,
                fi.special, kind)


def format_value(value: float, kind: str = "float") -> str:
    """A number as the command window shows it: two decimals (the tutors' look).

    A GLint value (kind "int") shows as an integer. Negative zero shows as "0.00", and a value
    that rounds to zero keeps no minus sign, so columns never jump by a character.
    """
    if kind == "int" and value == int(value):
        return str(int(value))
    text = f"{value:.2f}"
    return "0.00" if text == "-0.00" else text


def exact_value(value: float, kind: str = "float") -> str:
    """A number with every digit it has: the shortest text that reads back to the same float."""
    if kind == "int" and value == int(value):
        return str(int(value))
    return repr(float(value))


# --- lines ----------------------------------------------------------------------------------

Token = str | Cell
XYZW = "xyzw"
RGBA = "rgba"


@dataclass
class Line:
    """One line of the command window: text and cells, and how big it is drawn."""

    tokens: list[Token]
    size: str = "large"  # "large" (declarations) or "small" (the calls), as the tutors
    comment: bool = False
    block: bool = False  # the first line of a group (the window may start a column there)


def _blocks(*groups: list[Line]) -> list[Line]:
    """Groups of lines one after the other, each group's first line marked as a block."""
    out: list[Line] = []
    for group in groups:
        if group:
            group[0].block = bool(out)
            out += group
    return out


def _pad(cell: Cell, scene: Scene) -> list[Token]:
    """A number right-aligned in NUMBER_WIDTH characters ("-2.00" and " 0.00" line up)."""
    return [" " * max(0, NUMBER_WIDTH - len(cell.text(scene))), cell]


def _numbers(scene: Scene, *parts: str | Cell) -> list[Token]:
    """Text and cells, each cell right-aligned (see :func:`_pad`)."""
    out: list[Token] = []
    for part in parts:
        out += _pad(part, scene) if isinstance(part, Cell) else [part]
    return out


def _vector(prefix: str, cells: list[Cell], scene: Scene) -> list[Token]:
    tokens: list[Token] = [prefix + " { "]
    for k, cell in enumerate(cells):
        tokens += _pad(cell, scene)
        tokens.append(" , " if k < len(cells) - 1 else " };")
    return tokens


def _cells(path: str, label: str, count: int, coarse: float = 1.0) -> list[Cell]:
    """One cell per component of a vector field ("lights[0].diffuse" -> r, g, b, a)."""
    names = XYZW if count == 3 or "position" in path or "direction" in path else RGBA
    return [cell(f"{path}[{k}]", f"{label} {names[k]}", coarse=coarse) for k in range(count)]


def _position_cells(i: int, label: str, coarse: float = 1.0) -> list[Cell]:
    """x, y, z and w of GL_LIGHTi's position; a dragged w flips between 0 and 1."""
    out = _cells(f"lights[{i}].position", label, 3, coarse)
    out.append(cell(f"lights[{i}].position[3]", doc=_(
        "w: 0 = directional (a direction, at infinity), 1 = positional (a point); the panel "
        "has a continuous slider")))
    return out


def light_block(scene: Scene, i: int) -> list[Line]:
    """Light & Material's top block for GL_LIGHTi."""
    lights = f"GL_LIGHT{i}"
    pos = _position_cells(i, "light_pos")
    lines = [Line(_vector("GLfloat light_pos[] =", pos, scene))]
    for name, label in (("ambient", "light_Ka"), ("diffuse", "light_Kd"),
                        ("specular", "light_Ks")):
        cells = _cells(f"lights[{i}].{name}", label, 4)
        lines.append(Line(_vector(f"GLfloat {label}[]  =", cells, scene)))
    lines += [Line([f"glLightfv({lights}, GL_POSITION, light_pos);"], "small"),
              Line([f"glLightfv({lights}, GL_AMBIENT, light_Ka);"], "small"),
              Line([f"glLightfv({lights}, GL_DIFFUSE, light_Kd);"], "small"),
              Line([f"glLightfv({lights}, GL_SPECULAR, light_Ks);"], "small")]
    return lines


def model_lines(scene: Scene) -> list[Line]:
    """The model transform after the lights (which it must not move): T, R, S as GL composes.

    Translation and scale are cells; the rotation is the screen view's drag (a quaternion),
    shown as ``glRotatef``'s angle and axis. ``GL_NORMALIZE`` is the code's part of a scale:
    fixed-function GL maps normals by the inverse transpose, which changes their length.
    """
    t = [cell(f"model.translation[{k}]", f"glTranslatef {XYZW[k]}") for k in range(3)]
    s = [cell(f"model.scale[{k}]", f"glScalef {XYZW[k]}") for k in range(3)]
    angle, axis = rotation_angle_axis(scene.model.orientation)
    rotate = " , ".join(format_value(x) for x in (angle, *axis))
    lines = [
        Line(_numbers(scene, "glTranslatef( ", t[0], " , ", t[1], " , ", t[2], " );")),
        Line([f"glRotatef( {rotate} );"]),  # not cells: the screen view's drag rotates
        Line(_numbers(scene, "glScalef( ", s[0], " , ", s[1], " , ", s[2], " );")),
    ]
    if scene.model.scale != (1.0, 1.0, 1.0):
        lines.append(Line(["glEnable(GL_NORMALIZE);  /* " + _("a scale changes the normals' "
                                                              "length") + " */"], "small"))
    return lines


def material_page(scene: Scene) -> list[Line]:
    """The ``m`` page: the front material (and the back one with two-sided lighting)."""
    sides = [("material", "GL_FRONT", "material")]
    if scene.light_model.two_side:
        sides.append(("back_material", "GL_BACK", "back"))
    lines: list[Line] = []
    for side, face, prefix in sides:
        for name, label in (("ambient", "Ka"), ("diffuse", "Kd"), ("specular", "Ks"),
                            ("emission", "Ke")):
            cells = _cells(f"{side}.{name}", f"{prefix}_{label}", 4)
            lines.append(Line(_vector(f"GLfloat {prefix}_{label}[] =", cells, scene)))
        se = cell(f"{side}.shininess", f"{prefix}_Se", kind="whole")
        lines.append(Line([f"GLfloat {prefix}_Se = ", se, " ;"]))
        for gl_name, label in (("GL_AMBIENT", "Ka"), ("GL_DIFFUSE", "Kd"),
                               ("GL_SPECULAR", "Ks"), ("GL_EMISSION", "Ke"),
                               ("GL_SHININESS", "Se")):
            call = "glMaterialf" if label == "Se" else "glMaterialfv"
            lines.append(Line([f"{call}({face}, {gl_name}, {prefix}_{label});"], "small"))
    return lines


def spot_page(scene: Scene, i: int) -> list[Line]:
    """The ``s`` page: spot direction, exponent, cutoff and the attenuation coefficients."""
    lights = f"GL_LIGHT{i}"
    light = scene.lights[i]
    direction = _cells(f"lights[{i}].spot_direction", "spot_direction", 3)
    integral = light.spot_exponent == int(light.spot_exponent) and \
        light.spot_cutoff == int(light.spot_cutoff)
    kind, gl_type, call = ("int", "GLint", "glLighti") if integral else \
        ("float", "GLfloat", "glLightf")
    exponent = cell(f"lights[{i}].spot_exponent", "spot_exponent", kind=kind)
    cutoff = cell(f"lights[{i}].spot_cutoff", kind=kind, doc="spot_cutoff: " + _(
        "half-angle of the cone in degrees, 0..90; drag past 90 for 180 = not a spot"))
    k_cells = [cell(f"lights[{i}].attenuation[{k}]", kind="float", doc=f"{label}: " + _(
        "attenuation = 1 / (Kc + Kl d + Kq d^2), d the distance to the light (positional "
        "lights only)")) for k, label in enumerate(("Kc", "Kl", "Kq"))]
    return [
        Line(_vector("GLfloat spot_direction[] =", direction, scene)),
        Line([f"{gl_type} spot_exponent = ", exponent, " ,    spot_cutoff = ", cutoff, " ;"]),
        Line([f"glLightfv({lights}, GL_SPOT_DIRECTION, spot_direction);"], "small"),
        Line([f"{call}({lights}, GL_SPOT_EXPONENT, spot_exponent);"], "small"),
        Line([f"{call}({lights}, GL_SPOT_CUTOFF, spot_cutoff);"], "small"),
        Line(_numbers(scene, "GLfloat Kc = ", k_cells[0], " , Kl = ", k_cells[1], " , Kq = ",
                      k_cells[2], " ;")),
        Line([f"glLightf({lights}, GL_CONSTANT_ATTENUATION, Kc);"], "small"),
        Line([f"glLightf({lights}, GL_LINEAR_ATTENUATION, Kl);"], "small"),
        Line([f"glLightf({lights}, GL_QUADRATIC_ATTENUATION, Kq);"], "small"),
    ]


def lmodel_page(scene: Scene) -> list[Line]:
    """The ``l`` page: global ambient, local viewer, two-sided lighting."""
    ka = _cells("light_model.ambient", "lmodel_Ka", 4)
    local = cell("light_model.local_viewer", kind="flag")
    two = cell("light_model.two_side", kind="flag")
    return [
        Line(_vector("GLfloat lmodel_Ka[] =", ka, scene)),
        Line(["glLightModelfv(GL_LIGHT_MODEL_AMBIENT, lmodel_Ka);"], "small"),
        Line(["glLightModelf(GL_LIGHT_MODEL_LOCAL_VIEWER, ", local, " );"]),
        Line(["glLightModelf(GL_LIGHT_MODEL_TWO_SIDE,     ", two, " );"]),
    ]


def position_lines(scene: Scene, i: int) -> list[Line]:
    """Light Positioning: the light position and gluLookAt, in the order that sets its space."""
    coarse = POSITION_DEMO_COARSE
    pos = _position_cells(i, "pos", coarse)
    eye, center, up = (_cells(f"camera.{name}", name, 3, coarse)
                       for name in ("eye", "center", "up"))
    declare = Line(_vector("GLfloat pos[4] =", pos, scene))
    look = [
        Line(_numbers(scene, "        gluLookAt( ", eye[0], " , ", eye[1], " , ", eye[2],
                      " ,   <- eye")),
        Line(_numbers(scene, "                   ", center[0], " , ", center[1], " , ",
                      center[2], " ,   <- center")),
        Line(_numbers(scene, "                   ", up[0], " , ", up[1], " , ", up[2],
                      " );  <- up")),
    ]
    light = Line([f"glLightfv(GL_LIGHT{i}, GL_POSITION, pos);"])
    if scene.lights[i].space == "eye":  # before gluLookAt: eye space
        return _blocks([declare, light, *look], model_lines(scene))
    return _blocks([declare, *look, light], model_lines(scene))


#: How each mode other than Gouraud lights the model, for the comment that says so.
MODE_COMMENTS = {"phong": N_("lit per fragment (Phong shading): shaders/lighting.glsl, not "
                             "fixed-function GL"),
                 "flat": N_("lit per fragment with face normals: shaders/lighting.glsl, not "
                            "fixed-function GL"),
                 "toon": N_("lit as toon bands of n.L: shaders/lighting.glsl, not "
                            "fixed-function GL")}
NORMAL_MATRIX_COMMENTS = {
    "model": N_("normals by M's own 3x3, not (M^-1)^T: wrong for a non-uniform scale (not GL)"),
    "none": N_("normals not transformed at all: left in model space (not GL)")}


def comments(scene: Scene, i: int) -> list[Line]:
    """What the text above does not say by itself."""
    out = []
    light = scene.lights[i]
    if not light.enabled:
        out.append(_("GL_LIGHT{i} is disabled (glDisable)").format(i=i))
    others = [f"GL_LIGHT{j}" for j, _light in scene.enabled_lights() if j != i]
    if others:
        out.append(_("also enabled: {lights} (set in the panel)").format(
            lights=", ".join(others)))
    mode = scene.shading.mode
    if mode in MODE_COMMENTS:
        out.append(_(MODE_COMMENTS[mode]))
    if scene.shading.specular == "phong":
        out.append(_("specular (R.Eye)^Se as the lecture's slide, not GL's (N.H)^Se"))
    if scene.model.normal_matrix in NORMAL_MATRIX_COMMENTS:
        out.append(_(NORMAL_MATRIX_COMMENTS[scene.model.normal_matrix]))
    alpha = [a for a in (scene.material.diffuse[3], scene.back_material.diffuse[3]) if a < 1.0]
    if alpha:
        out.append(_("alpha {alpha} has no effect: GL_BLEND is not enabled").format(
            alpha=format_value(alpha[0])))
    return [Line([f"/* {c} */"], "small", comment=True) for c in out]


def command_lines(scene: Scene, demo: str, page: str = "material",
                  light_index: int = 0) -> list[Line]:
    """Every line of the command window for a demo ("material" or "position") and page."""
    if not scene.lights:
        return [Line(["/* " + _("no lights: add one in the panel") + " */"], "small",
                     comment=True)]
    i = min(max(light_index, 0), len(scene.lights) - 1)
    if demo == "position":
        return _blocks(position_lines(scene, i), comments(scene, i))
    if page == "material":
        lines = material_page(scene)
    elif page == "spot":
        lines = spot_page(scene, i)
    elif page == "lmodel":
        lines = lmodel_page(scene)
    else:
        raise ValueError(f"page must be one of {COMMAND_PAGES}, not {page!r}")
    return _blocks(light_block(scene, i), model_lines(scene), lines, comments(scene, i))


def line_text(line: Line, scene: Scene, exact: bool = False) -> str:
    """A line as plain text (``exact``: every number with all its digits)."""
    return "".join(t if isinstance(t, str) else (t.exact(scene) if exact else t.text(scene))
                   for t in line.tokens)


@dataclass
class CommandText:
    """The command window's lines for one state of the scene, every cell's text made once.

    The window draws every frame a mouse moves; the text changes only with the scene, so it
    is made once per change (:meth:`pv112demo.ui.state.AppState.command_window_text`).

    Attributes:
        lines: The lines (:func:`command_lines`).
        texts: Each cell's text by its key.
        line_texts: Each line as plain text.
        memo: What the window derives from the text (font sizes per width), kept with it.
    """

    lines: list[Line]
    texts: dict[str, str]
    line_texts: list[str]
    memo: dict = field(default_factory=dict)

    @classmethod
    def of(cls, scene: Scene, demo: str, page: str = "material",
           light_index: int = 0) -> CommandText:
        """The text of a scene."""
        return cls.of_lines(command_lines(scene, demo, page, light_index), scene)

    @classmethod
    def of_lines(cls, lines: list[Line], scene: Scene) -> CommandText:
        """The text of any lines of the scene (the modern form's: :mod:`pv112demo.modern`)."""
        texts = {t.key: t.text(scene) for line in lines for t in line.tokens
                 if isinstance(t, Cell)}
        return cls(lines, texts, ["".join(t if isinstance(t, str) else texts[t.key]
                                          for t in line.tokens) for line in lines])


def command_text(scene: Scene, demo: str, page: str = "material", light_index: int = 0,
                 exact: bool = False) -> str:
    """The whole command window as text (``exact``: what "Copy" puts on the clipboard)."""
    return "\n".join(line_text(line, scene, exact)
                     for line in command_lines(scene, demo, page, light_index))


def cells(scene: Scene, demo: str, page: str = "material",
          light_index: int = 0) -> dict[str, Cell]:
    """Every cell of the current text by key."""
    return {t.key: t for line in command_lines(scene, demo, page, light_index)
            for t in line.tokens if isinstance(t, Cell)}
