"""The command manipulation window: the GL calls as text, every number a cell you drag.

The lines are those of the original tutors (``TUTORS.md``): for Light Positioning the light
position and ``gluLookAt``, in the order that decides the light's space; for Light & Material
the light block and one page (material, spotlight & attenuation, light model). A cell reads
and writes the scene directly, so the text always equals the state: it is the code that would
draw the picture. A value is shown with the tutor's two decimals when that is exact, and with
all its digits when it is not (a preset's 0.105882, a continuous slider's w = 0.537).

Comment lines say what plain GL code could not (more lights, per-fragment shading, Phong's
R.Eye specular), so that the text never claims more than it is.

Dragging (as the tutors): press on a number and move the mouse vertically; each pixel adds
``step`` (up is larger), clamped to the cell's range. Double-click a number to type it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from pv112demo.scene import Camera, Light, LightModel, Material, Scene, field_doc

PAGES = ("material", "spot", "lmodel")
PAGE_KEYS = {"m": "material", "s": "spot", "l": "lmodel"}
PAGE_TITLES = {"material": "Material", "spot": "Spotlight & attenuation",
               "lmodel": "Light model"}
DEFAULT_DESCRIPTION = "Click on the arguments and move the mouse to modify values."


@dataclass(frozen=True)
class Cell:
    """A number in the text, bound to one scalar of the scene.

    Attributes:
        key: Stable id (tests and the UI find a cell by it), e.g. "light0.position.x".
        get: Reads the value from the scene.
        set: Writes a value into the scene (already clamped and snapped).
        low: Smallest value a drag reaches.
        high: Largest value a drag reaches.
        step: Change per pixel of vertical drag.
        doc: What the value means (the description line while it is held).
        special: Extra value beyond ``high`` a drag snaps to (spot cutoff 180), or None.
        kind: "float", "int" (GLint), "whole" (a float shown without decimals when it is a
            whole number, as the tutor's shininess) or "flag" (0.0 / 1.0).
    """

    key: str
    get: Callable[[Scene], float]
    set: Callable[[Scene, float], None]
    low: float
    high: float
    step: float
    doc: str
    special: float | None = None
    kind: str = "float"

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


def format_value(value: float, kind: str = "float") -> str:
    """Two decimals when exact (the tutors' look), otherwise every significant digit.

    Whole numbers of an integer-stepped value (shininess, exponent, cutoff) show as integers.
    """
    if kind == "flag":
        return f"{value:.1f}"
    if kind in ("int", "whole") and value == int(value):
        return str(int(value))
    if round(value, 2) == value:
        return f"{value:.2f}"
    return f"{value:.6g}"


# --- scene accessors --------------------------------------------------------------------------


def _light_component(i: int, name: str, k: int) -> tuple[Callable, Callable]:
    def get(scene: Scene) -> float:
        return float(getattr(scene.lights[i], name)[k])

    def set_(scene: Scene, value: float) -> None:
        light = scene.lights[i]
        v = list(getattr(light, name))
        v[k] = value
        scene.lights[i] = dataclasses.replace(light, **{name: tuple(v)})

    return get, set_


def _light_scalar(i: int, name: str) -> tuple[Callable, Callable]:
    def get(scene: Scene) -> float:
        return float(getattr(scene.lights[i], name))

    def set_(scene: Scene, value: float) -> None:
        scene.lights[i] = dataclasses.replace(scene.lights[i], **{name: value})

    return get, set_


def _material_component(side: str, name: str, k: int | None) -> tuple[Callable, Callable]:
    def get(scene: Scene) -> float:
        v = getattr(getattr(scene, side), name)
        return float(v if k is None else v[k])

    def set_(scene: Scene, value: float) -> None:
        m = getattr(scene, side)
        if k is None:
            new = value
        else:
            new = list(getattr(m, name))
            new[k] = value
            new = tuple(new)
        setattr(scene, side, dataclasses.replace(m, **{name: new}))

    return get, set_


def _camera_component(name: str, k: int) -> tuple[Callable, Callable]:
    def get(scene: Scene) -> float:
        return float(getattr(scene.camera, name)[k])

    def set_(scene: Scene, value: float) -> None:
        v = list(getattr(scene.camera, name))
        v[k] = value
        scene.camera = dataclasses.replace(scene.camera, **{name: tuple(v)})

    return get, set_


def _model_component(name: str, k: int | None) -> tuple[Callable, Callable]:
    def get(scene: Scene) -> float:
        v = getattr(scene.light_model, name)
        return float(v if k is None else v[k])

    def set_(scene: Scene, value: float) -> None:
        if k is None:
            new = bool(value >= 0.5)
        else:
            new = list(getattr(scene.light_model, name))
            new[k] = value
            new = tuple(new)
        scene.light_model = dataclasses.replace(scene.light_model, **{name: new})

    return get, set_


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


def _vector(prefix: str, cells: list[Cell], scene: Scene) -> list[Token]:
    tokens: list[Token] = [prefix + " {"]
    for k, cell in enumerate(cells):
        # Right-align two-decimal numbers ("-2.00" and " 0.00") so columns line up.
        tokens.append(" " * (1 + max(0, 5 - len(cell.text(scene)))))
        tokens.append(cell)
        tokens.append(" ," if k < len(cells) - 1 else " };")
    return tokens


def _light_vector(i: int, name: str, what: str, low: float, high: float, step: float,
                  w_flag: bool = False) -> list[Cell]:
    doc = field_doc(Light, name)
    labels = XYZW if name in ("position", "spot_direction") else RGBA
    cells = []
    count = 3 if name == "spot_direction" else 4
    for k in range(count):
        get, set_ = _light_component(i, name, k)
        if w_flag and k == 3:
            cells.append(Cell(f"light{i}.{name}.w", get, set_, 0.0, 1.0, 1.0,
                              "w: 0 = directional (a direction, at infinity), 1 = positional "
                              "(a point); the panel has a continuous slider", kind="float"))
        else:
            cells.append(Cell(f"light{i}.{name}.{labels[k]}", get, set_, low, high, step,
                              f"{what} {labels[k]}: {doc}"))
    return cells


def _material_cells(side: str, name: str, label: str) -> list[Cell]:
    doc = field_doc(Material, name)
    out = []
    for k in range(4):
        get, set_ = _material_component(side, name, k)
        out.append(Cell(f"{side}.{name}.{RGBA[k]}", get, set_, 0.0, 1.0, 0.01,
                        f"{label} {RGBA[k]}: {doc}"))
    return out


def light_block(scene: Scene, i: int) -> list[Line]:
    """Light & Material's top block for GL_LIGHTi."""
    lights = f"GL_LIGHT{i}"
    pos = _light_vector(i, "position", "light_pos", -5.0, 5.0, 0.01, w_flag=True)
    lines = [Line(_vector("GLfloat light_pos[] =", pos, scene))]
    for name, label in (("ambient", "light_Ka"), ("diffuse", "light_Kd"),
                        ("specular", "light_Ks")):
        cells = _light_vector(i, name, label, 0.0, 1.0, 0.01)
        lines.append(Line(_vector(f"GLfloat {label}[]  =", cells, scene)))
    lines += [Line([f"glLightfv({lights}, GL_POSITION, light_pos);"], "small"),
              Line([f"glLightfv({lights}, GL_AMBIENT, light_Ka);"], "small"),
              Line([f"glLightfv({lights}, GL_DIFFUSE, light_Kd);"], "small"),
              Line([f"glLightfv({lights}, GL_SPECULAR, light_Ks);"], "small")]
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
            cells = _material_cells(side, name, f"{prefix}_{label}")
            lines.append(Line(_vector(f"GLfloat {prefix}_{label}[] =", cells, scene)))
        get, set_ = _material_component(side, "shininess", None)
        se = Cell(f"{side}.shininess", get, set_, 0.0, 128.0, 1.0,
                  f"{prefix}_Se: {field_doc(Material, 'shininess')}", kind="whole")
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
    direction = _light_vector(i, "spot_direction", "spot_direction", -1.0, 1.0, 0.01)
    ge, se = _light_scalar(i, "spot_exponent")
    gc, sc = _light_scalar(i, "spot_cutoff")
    integral = light.spot_exponent == int(light.spot_exponent) and \
        light.spot_cutoff == int(light.spot_cutoff)
    kind, gl_type, call = ("int", "GLint", "glLighti") if integral else \
        ("float", "GLfloat", "glLightf")
    exponent = Cell(f"light{i}.spot_exponent", ge, se, 0.0, 128.0, 1.0,
                    f"spot_exponent: {field_doc(Light, 'spot_exponent')}", kind=kind)
    cutoff = Cell(f"light{i}.spot_cutoff", gc, sc, 0.0, 90.0, 1.0,
                  "spot_cutoff: half-angle of the cone in degrees, 0..90; drag past 90 for "
                  "180 = not a spot", special=180.0, kind=kind)
    k_cells = []
    for k, label in enumerate(("Kc", "Kl", "Kq")):
        get, set_ = _light_component(i, "attenuation", k)
        k_cells.append(Cell(f"light{i}.attenuation.{label}", get, set_, 0.0, 5.0, 0.01,
                            f"{label}: attenuation = 1 / (Kc + Kl d + Kq d^2), d the distance "
                            "to the light (positional lights only)"))
    return [
        Line(_vector("GLfloat spot_direction[] =", direction, scene)),
        Line([f"{gl_type} spot_exponent = ", exponent, " ,    spot_cutoff = ", cutoff, " ;"]),
        Line([f"glLightfv({lights}, GL_SPOT_DIRECTION, spot_direction);"], "small"),
        Line([f"{call}({lights}, GL_SPOT_EXPONENT, spot_exponent);"], "small"),
        Line([f"{call}({lights}, GL_SPOT_CUTOFF, spot_cutoff);"], "small"),
        Line(["GLfloat Kc = ", k_cells[0], " , Kl = ", k_cells[1], " , Kq = ", k_cells[2],
              " ;"]),
        Line([f"glLightf({lights}, GL_CONSTANT_ATTENUATION, Kc);"], "small"),
        Line([f"glLightf({lights}, GL_LINEAR_ATTENUATION, Kl);"], "small"),
        Line([f"glLightf({lights}, GL_QUADRATIC_ATTENUATION, Kq);"], "small"),
    ]


def lmodel_page(scene: Scene) -> list[Line]:
    """The ``l`` page: global ambient, local viewer, two-sided lighting."""
    ka = []
    for k in range(4):
        get, set_ = _model_component("ambient", k)
        ka.append(Cell(f"light_model.ambient.{RGBA[k]}", get, set_, 0.0, 1.0, 0.01,
                       f"lmodel_Ka {RGBA[k]}: {field_doc(LightModel, 'ambient')}"))
    gl, sl = _model_component("local_viewer", None)
    gt, st = _model_component("two_side", None)
    local = Cell("light_model.local_viewer", gl, sl, 0.0, 1.0, 1.0,
                 f"GL_LIGHT_MODEL_LOCAL_VIEWER: {field_doc(LightModel, 'local_viewer')}",
                 kind="flag")
    two = Cell("light_model.two_side", gt, st, 0.0, 1.0, 1.0,
               f"GL_LIGHT_MODEL_TWO_SIDE: {field_doc(LightModel, 'two_side')}", kind="flag")
    return [
        Line(_vector("GLfloat lmodel_Ka[] =", ka, scene)),
        Line(["glLightModelfv(GL_LIGHT_MODEL_AMBIENT, lmodel_Ka);"], "small"),
        Line(["glLightModelf(GL_LIGHT_MODEL_LOCAL_VIEWER, ", local, " );"]),
        Line(["glLightModelf(GL_LIGHT_MODEL_TWO_SIDE, ", two, " );"]),
    ]


def _camera_cells(name: str, low: float, high: float) -> list[Cell]:
    out = []
    for k in range(3):
        get, set_ = _camera_component(name, k)
        out.append(Cell(f"camera.{name}.{XYZW[k]}", get, set_, low, high, 0.1,
                        f"{name} {XYZW[k]}: {field_doc(Camera, name)}"))
    return out


def position_lines(scene: Scene, i: int) -> list[Line]:
    """Light Positioning: the light position and gluLookAt, in the order that sets its space."""
    pos = _light_vector(i, "position", "pos", -5.0, 5.0, 0.1, w_flag=True)
    eye, center = _camera_cells("eye", -5.0, 5.0), _camera_cells("center", -5.0, 5.0)
    up = _camera_cells("up", -2.0, 2.0)
    declare = Line(_vector("GLfloat pos[4] =", pos, scene))
    look = [
        Line(["        gluLookAt( ", eye[0], " , ", eye[1], " , ", eye[2], " ,   <- eye"]),
        Line(["                   ", center[0], " , ", center[1], " , ", center[2],
              " ,   <- center"]),
        Line(["                   ", up[0], " , ", up[1], " , ", up[2], " );  <- up"]),
    ]
    light = Line([f"glLightfv(GL_LIGHT{i}, GL_POSITION, pos);"])
    if scene.lights[i].space == "eye":
        return [declare, light, *look]  # before gluLookAt: the light lives in eye space
    return [declare, *look, light]


def comments(scene: Scene, i: int) -> list[Line]:
    """What the text above does not say by itself."""
    out = []
    light = scene.lights[i]
    if not light.enabled:
        out.append(f"/* GL_LIGHT{i} is disabled (glDisable) */")
    others = [f"GL_LIGHT{j}" for j, _ in scene.enabled_lights() if j != i]
    if others:
        out.append(f"/* also enabled: {', '.join(others)} (set in the panel) */")
    mode = scene.shading.mode
    if mode != "gouraud":
        what = {"phong": "per fragment (Phong shading)", "flat": "per fragment with face normals",
                "toon": "as toon bands of n.L"}[mode]
        out.append(f"/* lit {what}: shaders/lighting.glsl, not fixed-function GL */")
    if scene.shading.specular == "phong":
        out.append("/* specular (R.Eye)^Se as the lecture's slide, not GL's (N.H)^Se */")
    return [Line([c], "small", comment=True) for c in out]


def command_lines(scene: Scene, demo: str, page: str = "material",
                  light_index: int = 0) -> list[Line]:
    """Every line of the command window for a demo ("material" or "position") and page."""
    if not scene.lights:
        return [Line(["/* no lights: add one in the panel */"], "small", comment=True)]
    i = min(max(light_index, 0), len(scene.lights) - 1)
    if demo == "position":
        return position_lines(scene, i) + comments(scene, i)
    lines = light_block(scene, i)
    if page == "material":
        lines += material_page(scene)
    elif page == "spot":
        lines += spot_page(scene, i)
    elif page == "lmodel":
        lines += lmodel_page(scene)
    else:
        raise ValueError(f"page must be one of {PAGES}, not {page!r}")
    return lines + comments(scene, i)


def line_text(line: Line, scene: Scene) -> str:
    """A line as plain text."""
    return "".join(t if isinstance(t, str) else t.text(scene) for t in line.tokens)


def command_text(scene: Scene, demo: str, page: str = "material", light_index: int = 0) -> str:
    """The whole command window as text (what "Copy" puts on the clipboard)."""
    return "\n".join(line_text(line, scene)
                     for line in command_lines(scene, demo, page, light_index))


def cells(scene: Scene, demo: str, page: str = "material",
          light_index: int = 0) -> dict[str, Cell]:
    """Every cell of the current text by key."""
    return {t.key: t for line in command_lines(scene, demo, page, light_index)
            for t in line.tokens if isinstance(t, Cell)}
