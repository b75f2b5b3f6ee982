"""Explain a pixel: a probed surface point and the lighting equation there, term by term.

The lecture's equation (slides 9-15), evaluated by the core (:func:`pv112demo.shading.shade`)
at the point the screen view shows at one pixel:

    color = emission + global_ambient * Ka
          + sum over lights of attenuation * spot * (ambient + diffuse + specular)

:class:`Explanation` holds every factor with its value (n.L, n.H or R.E, the power, d,
1 / (Kc + Kl d + Kq d^2), the spot cosine against cos(cutoff)), the vectors L, E, H, R, the
unclamped sum, the clamp and the 8-bit result, beside the colour the GPU drew. In Gouraud mode
also the triangle's three corners with the colour the core gives each, the barycentric weights
at the pixel and their mix (what GL draws), so a student sees why Gouraud misses a highlight.

With ``equation=`` (a variant of :data:`pv112demo.shading.CORE`, a mistake of
:mod:`pv112demo.lab.mistakes`) every number is the variant's: the explanation of a wrong picture.

Pure and headless: the point comes from the G-buffer of the draw (:mod:`pv112demo.gpu.probe`)
as a :class:`SurfacePoint`; :func:`rows` writes the explanation as the Explain panel and the
command line (``--probe X,Y``) show it, :func:`to_json` as ``--probe X,Y --json`` prints it.

A probed point is kept as an :class:`Anchor` (a triangle of the mesh and barycentric weights):
it stays on the model while sliders move, and :func:`anchored_point` follows it through the
current model transform.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pv112demo.exact import exact_normal
from pv112demo.i18n import N_, _
from pv112demo.meshes import Mesh, mesh_key
from pv112demo.normals import model_transform
from pv112demo.scene import LIGHT_KIND_NAMES, SHADING_MODE_LABELS, TERMS, Scene
from pv112demo.shading import CORE, Equation, attenuation_factor, pow_gl, shade
from pv112demo.transforms import is_mirror

#: How each term is called in the explanation (and by the keys 1..5 in the window).
TERM_LABELS = {"emission": N_("emission"), "global_ambient": N_("global ambient"),
               "ambient": N_("ambient"), "diffuse": N_("diffuse"), "specular": N_("specular")}
EQUATION = N_("color = emission + global_ambient * Ka + sum over lights of "
              "attenuation * spot * (ambient + diffuse + specular)")
#: The lines' names that are words (``Row.label``; shown translated, tests read them as is).
ROW_LABELS = (N_("probe"), N_("drawn"), N_("equation"), N_("attenuation"), N_("spot"),
              N_("sum"), N_("sum (unclamped)"), N_("clamped"), N_("lights"), N_("toon"),
              N_("mix"), N_("Gouraud"))


# ============================================================================================
# Where the point is
# ============================================================================================


@dataclass(frozen=True)
class Anchor:
    """A point fixed on the model: a triangle of its mesh and the barycentric weights there.

    Attributes:
        triangle: The triangle's index in the mesh (``gl_PrimitiveID`` of the draw).
        weights: Barycentric weights of its three corners (sum 1).
        object_position: The point in object coordinates (for finding it again on another
            tessellation of the same model).
        mesh: :func:`pv112demo.meshes.mesh_key` of the mesh the triangle belongs to.
    """

    triangle: int
    weights: tuple[float, float, float]
    object_position: tuple[float, float, float]
    mesh: tuple


@dataclass
class SurfacePoint:
    """A point of the drawn surface and what the equation needs there (world space).

    Attributes:
        position: The point V.
        normal: The normal as drawn (interpolated, any length; flat mode: the face normal).
        front: Whether the rasterizer saw its front face.
        color: The interpolated vertex colour (4,), used where the mesh's colours replace Ka
            and Kd; None otherwise.
        anchor: The point on the model.
        corners: (3, 3) the triangle's corners.
        corner_normals: (3, 3) their normals (as the vertex shader gets them).
        corner_colors: (3, 4) their colours, or None.
        from_draw: True when position, normal and facing were read from the G-buffer at the
            pixel; False when followed through the model transform (the point is hidden or
            off the screen view after a rotation).
    """

    position: np.ndarray
    normal: np.ndarray
    front: bool
    color: np.ndarray | None
    anchor: Anchor
    corners: np.ndarray
    corner_normals: np.ndarray
    corner_colors: np.ndarray | None
    from_draw: bool = True


def barycentric(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Weights (wa, wb, wc) of p in triangle abc, from the signed areas of the sub-triangles.

    For p off the triangle's plane this is the weights of p's projection onto it.
    """
    n = np.cross(b - a, c - a)
    nn = float(n @ n)
    if nn == 0.0:  # a degenerate triangle is never rasterized; say its first corner
        return np.array([1.0, 0.0, 0.0])
    return np.array([np.cross(c - b, p - b) @ n, np.cross(a - c, p - c) @ n,
                     np.cross(b - a, p - a) @ n]) / nn


def _uses_colors(scene: Scene, mesh: Mesh) -> bool:
    return mesh.colors is not None and scene.model.vertex_colors


def _corners(scene: Scene, mesh: Mesh, triangle: int) -> tuple[np.ndarray, ...]:
    """Object corners, world corners, world corner normals, corner colours of a triangle."""
    face = mesh.faces[triangle].astype(np.int64)
    m, nm = model_transform(scene.model)
    obj = mesh.vertices[face]
    colors = mesh.colors[face] if _uses_colors(scene, mesh) else None
    return obj, obj @ m[:3, :3].T + m[:3, 3], mesh.normals[face] @ nm.T, colors


#: The triangle index the G-buffer gives a point of an exact surface (it has no triangles).
EXACT_TRIANGLE = -1


def exact_key(scene: Scene) -> tuple:
    """What an anchor on the scene's exact surface is on (in place of a mesh's key)."""
    return ("exact", scene.model.shape)


def _exact_point(scene: Scene, position: np.ndarray, normal: np.ndarray, front: bool,
                 anchor: Anchor, from_draw: bool) -> SurfacePoint:
    # No triangle, no corners: only Gouraud (always the mesh) explains corners; the point
    # stands for them.
    p, n = np.asarray(position, float), np.asarray(normal, float)
    return SurfacePoint(p, n, bool(front), None, anchor, np.repeat(p[None], 3, axis=0),
                        np.repeat(n[None], 3, axis=0), None, from_draw=from_draw)


def surface_point(scene: Scene, mesh: Mesh, position: np.ndarray, normal: np.ndarray,
                  front: bool, color: np.ndarray, object_position: np.ndarray,
                  triangle: int) -> SurfacePoint:
    """The point a G-buffer pixel shows (``mesh``: the mesh drawn, unindexed in flat mode).

    The weights are solved from the interpolated object position: the rasterizer interpolates
    it with the same (perspective-correct) weights as every other varying. A point of an
    exact surface (``triangle`` :data:`EXACT_TRIANGLE`) is anchored by its object position.
    """
    if triangle == EXACT_TRIANGLE:
        anchor = Anchor(EXACT_TRIANGLE, (1.0, 0.0, 0.0),
                        tuple(float(c) for c in object_position), exact_key(scene))
        return _exact_point(scene, position, normal, front, anchor, from_draw=True)
    obj, corners, corner_normals, corner_colors = _corners(scene, mesh, triangle)
    weights = barycentric(np.asarray(object_position, float), *obj)
    anchor = Anchor(int(triangle), tuple(float(w) for w in weights),
                    tuple(float(c) for c in object_position), mesh_key(scene.model,
                                                                       scene.shading.mode))
    return SurfacePoint(np.asarray(position, float), np.asarray(normal, float), bool(front),
                        np.asarray(color, float) if _uses_colors(scene, mesh) else None,
                        anchor, corners, corner_normals, corner_colors, from_draw=True)


def anchored_point(scene: Scene, mesh: Mesh, anchor: Anchor) -> SurfacePoint:
    """An anchored point through the scene's current model transform (as the vertex shader).

    Facing: the triangle's winding as the eye sees it now (counter-clockwise is front; a
    mirroring model matrix turns that around, as the renderer's front face does). On an
    exact surface: its exact normal through the normal matrix, the outside facing the eye.
    """
    if anchor.triangle == EXACT_TRIANGLE:
        m, nm = model_transform(scene.model)
        obj = np.asarray(anchor.object_position, float)
        n_obj = exact_normal(scene.model.shape, obj)[0]
        position = m[:3, :3] @ obj + m[:3, 3]
        to_eye = np.linalg.solve(m[:3, :3], np.asarray(scene.camera.eye, float) - m[:3, 3])
        return _exact_point(scene, position, nm @ n_obj, bool(n_obj @ (to_eye - obj) > 0.0),
                            anchor, from_draw=False)
    _obj, corners, corner_normals, corner_colors = _corners(scene, mesh, anchor.triangle)
    w = np.asarray(anchor.weights)
    position = w @ corners
    normal = w @ corner_normals
    to_eye = np.asarray(scene.camera.eye, float) - position
    ccw = bool(np.cross(corners[1] - corners[0], corners[2] - corners[0]) @ to_eye >= 0.0)
    front = ccw != is_mirror(model_transform(scene.model)[0])
    color = w @ corner_colors if corner_colors is not None else None
    return SurfacePoint(position, normal, front, color, anchor, corners, corner_normals,
                        corner_colors, from_draw=False)


def anchor_fits(scene: Scene, anchor: Anchor) -> bool:
    """Whether the anchor still means the same point of what the scene draws.

    A triangle index means the same triangle on the same mesh; an exact surface's point is
    the same while the scene draws that exact surface.
    """
    if anchor.triangle == EXACT_TRIANGLE:
        return anchor.mesh == exact_key(scene) and scene.model.exact_in(scene.shading.mode)
    return anchor.mesh == mesh_key(scene.model, scene.shading.mode)


# ============================================================================================
# The equation there
# ============================================================================================


@dataclass
class LightExplanation:
    """One light at the probed point: its vectors, factors and terms.

    RGB terms are before attenuation and spot (as ``shade`` returns them); ``contribution``
    is ``attenuation * spot * (ambient + diffuse + specular)``.
    """

    index: int
    kind: str
    where: np.ndarray          # world position (xyz / w), or the direction towards it (w = 0)
    L: np.ndarray
    E: np.ndarray
    H: np.ndarray
    R: np.ndarray
    n_dot_l: float
    spec_dot: float
    spec_power: float          # f * max(spec_dot, 0)^Se
    distance: float | None     # None for a directional light
    k: tuple[float, float, float]
    attenuation: float
    is_spot: bool
    spot_axis: np.ndarray      # unit world-space spot direction S
    spot_cos: float
    cos_cutoff: float
    cutoff: float
    spot_exponent: float
    spot: float
    Ia: np.ndarray
    Id: np.ndarray
    Is: np.ndarray
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    contribution: np.ndarray


@dataclass
class Explanation:
    """Everything the Explain panel and ``--probe`` show about one pixel.

    ``hit`` is False over the background: then only ``pixel``, ``mode`` and ``drawn`` mean
    anything.
    """

    pixel: tuple[int, int] | None
    hit: bool
    mode: str
    terms: tuple[str, ...] = TERMS
    specular_model: str = "blinn"
    drawn: np.ndarray | None = None         # RGB 0..255 the GPU drew at the pixel
    position: np.ndarray | None = None
    normal: np.ndarray | None = None        # the unit normal used (flipped on a lit back face)
    flipped: bool = False                   # two-sided lighting turned the normal around
    front: bool = True
    E: np.ndarray | None = None
    color: np.ndarray | None = None         # the core's RGBA of this pixel in this mode
    unclamped: np.ndarray | None = None     # the equation's sum at the point
    equation: np.ndarray | None = None      # its clamp (RGBA): the per-fragment value
    emission: np.ndarray | None = None
    global_ambient: np.ndarray | None = None
    light_model_ambient: np.ndarray | None = None
    Ka: np.ndarray | None = None
    Kd: np.ndarray | None = None
    Ks: np.ndarray | None = None
    Ke: np.ndarray | None = None
    shininess: float = 0.0
    lights: list[LightExplanation] = field(default_factory=list)
    corners: list[dict[str, np.ndarray]] | None = None   # Gouraud: position, normal, color
    weights: np.ndarray | None = None                    # Gouraud: barycentric weights
    mix: np.ndarray | None = None                        # Gouraud: sum of weight * colour
    toon_intensity: float | None = None
    toon_band: int | None = None
    from_draw: bool = True
    anchor: Anchor | None = None

    def color8(self) -> np.ndarray | None:
        """The core's colour as the 8-bit framebuffer stores it."""
        return None if self.color is None else to8(self.color[:3])

    def difference(self) -> np.ndarray | None:
        """The drawn colour minus the core's 8-bit one, per channel (None if either is missing)."""
        if self.drawn is None or self.color is None:
            return None
        return np.asarray(self.drawn, np.int64) - self.color8()


def to8(rgb: np.ndarray) -> np.ndarray:
    """A colour in 0..1 as an 8-bit unorm framebuffer stores it (round to nearest)."""
    return np.round(np.clip(np.asarray(rgb, float), 0.0, 1.0) * 255.0).astype(np.int64)


def _where(position: np.ndarray) -> np.ndarray:
    xyz, w = np.asarray(position[:3], float), float(position[3])
    with np.errstate(over="ignore"):
        return xyz / w if w != 0.0 else xyz / max(float(np.linalg.norm(xyz)), 1e-300)


def explain(scene: Scene, point: SurfacePoint | None, pixel: tuple[int, int] | None = None,
            drawn: np.ndarray | None = None, equation: Equation = CORE) -> Explanation:
    """The equation at a surface point (None: the background at ``pixel``).

    Args:
        scene: The scene the point was drawn with (or is followed in).
        point: The point (:func:`surface_point` or :func:`anchored_point`), or None.
        pixel: The screen-view pixel (column, row from the top), if any.
        drawn: The RGB (0..255) the GPU drew there, if known.
        equation: The equation to explain: GL's (:data:`pv112demo.shading.CORE`), or a
            variant of it (a mistake of :mod:`pv112demo.lab.mistakes`): every number is then
            the variant's.
    """
    mode = scene.shading.mode
    drawn = None if drawn is None else np.asarray(drawn, np.int64)[:3]
    if point is None:
        return Explanation(pixel, False, mode, scene.shading.terms, scene.shading.specular,
                           drawn)
    with np.errstate(under="ignore"):  # x^128 of a small x is 0: right, not an error
        lit = shade(scene, point.position[None], point.normal[None], np.array([point.front]),
                    None if point.color is None else point.color[None], equation=equation)
    front = bool(lit.front[0])
    ex = Explanation(
        pixel, True, mode, scene.shading.terms, scene.shading.specular, drawn,
        position=point.position, normal=lit.normal[0], flipped=not front, front=point.front,
        E=np.asarray(lit.E[0], float), color=lit.color[0], unclamped=lit.unclamped[0],
        equation=lit.color[0].copy(), emission=lit.emission[0],
        global_ambient=lit.global_ambient[0],
        light_model_ambient=np.asarray(scene.light_model.ambient[:3], float),
        Ka=lit.Ka[0, :3].copy(), Kd=lit.Kd[0, :3].copy(), Ks=lit.Ks[0, :3].copy(),
        Ke=lit.Ke[0, :3].copy(), shininess=float(lit.Se[0]), from_draw=point.from_draw,
        anchor=point.anchor)
    if mode == "toon":
        ex.equation[:3] = np.clip(lit.unclamped[0], 0.0, 1.0)
        ex.toon_intensity = float(lit.toon_intensity[0])
        ex.toon_band = int(lit.toon_band[0])
    for i, light in scene.enabled_lights():
        lw = lit.in_world[i]
        d = float(lit.distance[i, 0])
        ex.lights.append(LightExplanation(
            index=i, kind=light.kind, where=_where(lw.position), L=lit.L[i, 0],
            E=ex.E, H=lit.H[i, 0], R=lit.R[i, 0], n_dot_l=float(lit.n_dot_l[i, 0]),
            spec_dot=float(lit.spec_dot[i, 0]),
            spec_power=float(lit.spec_power[i, 0]),
            distance=d if not light.is_directional else None,
            k=tuple(light.attenuation), attenuation=float(lit.attenuation[i, 0]),
            is_spot=light.is_spot, spot_axis=lw.spot_direction,
            spot_cos=float(lit.spot_cos[i, 0]), cos_cutoff=lw.spot_cos_cutoff,
            cutoff=light.spot_cutoff, spot_exponent=light.spot_exponent,
            spot=float(lit.spot[i, 0]), Ia=np.asarray(light.ambient[:3], float),
            Id=np.asarray(light.diffuse[:3], float), Is=np.asarray(light.specular[:3], float),
            ambient=lit.ambient[i, 0], diffuse=lit.diffuse[i, 0], specular=lit.specular[i, 0],
            contribution=lit.contribution[i, 0]))
    if mode == "gouraud":
        _gouraud(scene, point, ex, equation)
    return ex


def _gouraud(scene: Scene, point: SurfacePoint, ex: Explanation, equation: Equation) -> None:
    """GL lit the corners and mixed their colours: that mix is what the pixel shows."""
    with np.errstate(under="ignore"):
        corners = shade(scene, point.corners, point.corner_normals,
                        np.full(3, point.front), point.corner_colors, equation=equation)
    ex.corners = [{"position": point.corners[k], "normal": point.corner_normals[k],
                   "color": corners.color[k]} for k in range(3)]
    ex.weights = np.asarray(point.anchor.weights, float)
    ex.mix = ex.weights @ corners.color
    ex.color = ex.mix


# ============================================================================================
# How it reads
# ============================================================================================


def _v(x: Any) -> str:
    """A vector or colour as the explanation writes it: (0.123, 0.456, 0.789)."""
    return "(" + ", ".join(f"{float(c):.3f}" for c in np.asarray(x).reshape(-1)) + ")"


def _n(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}g}" if abs(x) < 1e4 else f"{x:.{digits - 1}e}"


def _operands(formula: Any, values: tuple[float, ...], result: float) -> list[str]:
    """The numbers of a formula the explanation writes out, then its result.

    Each number has 4 significant digits, or as many more (up to 12) as it takes for the
    formula evaluated on the printed numbers to give the printed result: a student redoing
    "0.9616^20 = 0.4565" gets 0.4570, so it is written 0.96163^20 = 0.4565. A result the
    formula does not give at all (an equation with a mistake in it) keeps 4 digits.
    """
    want = _n(result)
    for digits in range(4, 13):
        shown = [_n(v, digits) for v in values]
        with np.errstate(all="ignore"):
            if _n(float(formula(*(float(v) for v in shown)))) == want:
                return [*shown, want]
    return [*(_n(v) for v in values), want]


def _attenuation_text(k: tuple[float, float, float], d: float, result: float) -> list[str]:
    """Kc, Kl, Kq, d and 1 / (Kc + Kl d + Kq d^2) as printed (the core's function)."""
    return _operands(lambda k0, k1, k2, x: attenuation_factor(
        (k0, k1, k2), np.float64(x), k1 != 0.0 or k2 != 0.0), (*k, d), result)


def _power_text(x: float, s: float, result: float) -> list[str]:
    """x, s and x^s as printed (the core's pow, pow(0, 0) = 1)."""
    return _operands(lambda b, e: pow_gl(np.float64(b), e), (x, s), result)


def _deg(cos: float) -> str:
    return f"{math.degrees(math.acos(max(-1.0, min(1.0, cos)))):.1f} deg"


@dataclass(frozen=True)
class Row:
    """One line of the explanation.

    Attributes:
        label: What it is ("diffuse", "d", "sum (unclamped)").
        text: The formula with its numbers.
        value: The RGB result, if the line has one (the panel shows a swatch).
        term: The term of ``[shading] terms`` it belongs to (keys 1..5), if any.
        on: Whether that term is drawn (a line of a left-out term is greyed).
        level: 0 for the equation, 1 for the lines of one light.
    """

    label: str
    text: str
    value: np.ndarray | None = None
    term: str | None = None
    on: bool = True
    level: int = 0


def _deg_text(cos: float) -> str:
    return _("{angle} deg").format(angle=_deg(cos).split()[0])


def rows(ex: Explanation) -> list[Row]:
    """The explanation line by line, in the equation's order (in the language in use)."""
    where = "" if ex.pixel is None else _("pixel ({x}, {y})").format(x=ex.pixel[0],
                                                                    y=ex.pixel[1])
    if not ex.hit:
        out = [Row("probe", _("{where}: the background, no surface").format(where=where))]
        if ex.drawn is not None:
            out.append(Row("drawn", f"{tuple(int(c) for c in ex.drawn)}", ex.drawn / 255.0))
        return out
    side = _("front face") if ex.front else _("back face")
    if ex.flipped:
        side += " " + _("(two-sided: the back material and the normal turned around)")
    mode = _(SHADING_MODE_LABELS[ex.mode]) if ex.mode in SHADING_MODE_LABELS else ex.mode
    out = [Row("probe", f"{where}, {mode}, {side}"
               + ("" if ex.from_draw else
                  _("; hidden from the eye now, followed on the model"))),
           Row("V", _("point {v}").format(v=_v(ex.position))),
           Row("N", _("normal {v}").format(v=_v(ex.normal)) + (
               " " + _("= the triangle's face normal") if ex.mode == "flat" else "")),
           Row("E", _("towards the eye {v}").format(v=_v(ex.E)))]
    if ex.mode == "toon":
        out += _toon_rows(ex)
    else:
        out += _equation_rows(ex)
        out.append(Row("sum (unclamped)", _v(ex.unclamped)))
        per_fragment = _("; what per-fragment shading would draw here") \
            if ex.mode == "gouraud" else ""
        out.append(Row("clamped", _("to [0, 1]: {v} -> 8-bit {rgb}").format(
            v=_v(ex.equation[:3]), rgb=tuple(int(c) for c in to8(ex.equation[:3])))
            + per_fragment, ex.equation[:3]))
    if ex.mode == "gouraud":
        out += _gouraud_rows(ex)
    out += _result_rows(ex)
    return out


def _light_rows(ex: Explanation, lx: LightExplanation, on: set[str]) -> list[Row]:
    """The lines of one light: where, attenuation, spot, its three terms, its sum."""
    spec_name = "R.E" if ex.specular_model == "phong" else "n.H"
    kind = _(LIGHT_KIND_NAMES.get(lx.kind, lx.kind))
    where = (_("{kind} from the direction {v}") if lx.distance is None else
             _("{kind} at {v}")).format(kind=kind, v=_v(lx.where))
    out = [Row(f"GL_LIGHT{lx.index}", where)]
    if lx.distance is None:
        out.append(Row("attenuation", _("1 (directional: no distance)"), level=1))
    else:
        k0, k1, k2, d, result = _attenuation_text(lx.k, lx.distance, lx.attenuation)
        out.append(Row("attenuation", f"d = {d}: 1 / (Kc + Kl d + Kq d^2) = 1 / ({k0} + "
                       f"{k1} * {d} + {k2} * {d}^2) = {result}", level=1))
    if not lx.is_spot:
        out.append(Row("spot", _("1 (not a spot: cutoff 180)"), level=1))
    else:
        inside = lx.spot_cos >= lx.cos_cutoff
        verdict = (_("inside: {value}").format(
            value="{}^{} = {}".format(*_power_text(max(lx.spot_cos, 0.0), lx.spot_exponent,
                                                   lx.spot)))
            if inside else _("outside the cone: 0"))
        out.append(Row("spot", _("-L.S = {cos} ({angle} off the axis) {cmp} cos({cutoff}) = "
                                 "{cos_cutoff}: {verdict}").format(
            cos=f"{lx.spot_cos:.4f}", angle=_deg_text(lx.spot_cos),
            cmp=">=" if inside else "<", cutoff=_n(lx.cutoff),
            cos_cutoff=f"{lx.cos_cutoff:.4f}", verdict=verdict), level=1))
    out.append(Row("ambient", f"Ka * Ia = {_v(ex.Ka)} * {_v(lx.Ia)}", lx.ambient,
                   "ambient", "ambient" in on, level=1))
    out.append(Row("diffuse", f"max(n.L, 0) * Kd * Id: n.L = {lx.n_dot_l:.4f} "
                   f"({_deg_text(lx.n_dot_l)}) * {_v(ex.Kd)} * {_v(lx.Id)}", lx.diffuse,
                   "diffuse", "diffuse" in on, level=1))
    if lx.n_dot_l > 0:
        base, se, power = _power_text(max(lx.spec_dot, 0.0), ex.shininess, lx.spec_power)
        lobe = (f"{spec_name} = {lx.spec_dot:.4f} ({_deg_text(lx.spec_dot)}), "
                f"max({spec_name}, 0)^Se = {base}^{se} = {power}")
    else:
        lobe = _("n.L <= 0: the light is behind, no highlight (f = 0)")
    out.append(Row("specular", f"{lobe} * Ks {_v(ex.Ks)} * Is {_v(lx.Is)}", lx.specular,
                   "specular", "specular" in on, level=1))
    out.append(Row("sum", _("attenuation * spot * (ambient + diffuse + specular)") + " = "
                   f"{_n(lx.attenuation)} * {_n(lx.spot)} * "
                   f"{_v(lx.ambient + lx.diffuse + lx.specular)}", lx.contribution,
                   level=1))
    return out


def _equation_rows(ex: Explanation) -> list[Row]:
    on = set(ex.terms)
    out = [Row("equation", _(EQUATION))]
    out.append(Row("emission", "Ke", ex.emission, "emission", "emission" in on))
    out.append(Row("global ambient", f"{_v(ex.light_model_ambient)} * Ka {_v(ex.Ka)}",
                   ex.global_ambient, "global_ambient", "global_ambient" in on))
    for lx in ex.lights:
        out += _light_rows(ex, lx, on)
    if not ex.lights:
        out.append(Row("lights", _("no light is enabled")))
    return out


def _toon_rows(ex: Explanation) -> list[Row]:
    if not ex.lights:
        return [Row("toon", _("no light: intensity 0, the darkest band"))]
    lx = ex.lights[0]
    return [Row("toon", _("intensity = n.L of GL_LIGHT{i} = {value} ({angle}): band {band} of "
                          "4 (0 brightest); the bands replace the whole equation").format(
        i=lx.index, value=f"{ex.toon_intensity:.4f}", angle=_deg_text(ex.toon_intensity),
        band=ex.toon_band), ex.color[:3])]


def _gouraud_rows(ex: Explanation) -> list[Row]:
    out = [Row("Gouraud", _("GL lit the triangle's corners with the equation instead and "
                            "mixes their colours over the triangle"))]
    for k, corner in enumerate(ex.corners):
        out.append(Row(f"v{k}", _("at {p}, N {n}: weight {w}").format(
            p=_v(corner["position"]), n=_v(corner["normal"]), w=f"{ex.weights[k]:.4f}"),
            corner["color"][:3], level=1))
    out.append(Row("mix", _("w0 v0 + w1 v1 + w2 v2 -> 8-bit {rgb}: the colour GL draws").format(
        rgb=tuple(int(c) for c in to8(ex.mix[:3]))), ex.mix[:3], level=1))
    return out


def _result_rows(ex: Explanation) -> list[Row]:
    out = []
    if ex.drawn is not None:
        diff = ex.difference()
        out.append(Row("drawn", _("by the GPU: {drawn}; the core's {core}, difference "
                                  "{diff}").format(drawn=tuple(int(c) for c in ex.drawn),
                                                   core=tuple(int(c) for c in ex.color8()),
                                                   diff=tuple(int(c) for c in diff)),
                       ex.drawn / 255.0))
    elif not ex.from_draw:
        out.append(Row("drawn", _("not visible in the screen view now")))
    return out


def row_label(row: Row) -> str:
    """A line's name as shown: the word translated ("GL_LIGHT0", "V", "v1" stay)."""
    return _(row.label)


def text(ex: Explanation) -> str:
    """The explanation as plain text (``--probe X,Y``)."""
    lines = []
    table = rows(ex)
    # one column for every label, the longest in the language in use included (Czech's
    # "globální ambientní" ran into its numbers at a fixed 18)
    width = max([18, *(len("  " * r.level + row_label(r)) + 1 for r in table)])
    for r in table:
        label = ("  " * r.level + row_label(r)).ljust(width)
        off = "" if r.on else "   " + _("[left out by [shading] terms]")
        value = "" if r.value is None or r.label in ("clamped", "drawn") else \
            f" = {_v(r.value)}"
        lines.append(f"{label}{r.text}{value}{off}".rstrip())
    return "\n".join(lines)


# ============================================================================================
# JSON
# ============================================================================================


def _list(x: Any) -> list[float] | None:
    return None if x is None else [float(c) for c in np.asarray(x).reshape(-1)]


def _number(x: float | None) -> float | None:
    # JSON has no infinity: a distance that overflowed (w -> 0) is written as null
    return None if x is None or not math.isfinite(x) else float(x)


def to_json(ex: Explanation) -> dict[str, Any]:
    """The explanation as ``--probe X,Y --json`` prints it (the issue's keys)."""
    out: dict[str, Any] = {
        "pixel": None if ex.pixel is None else list(ex.pixel), "hit": ex.hit, "mode": ex.mode,
        "position": _list(ex.position), "normal": _list(ex.normal),
        "front": ex.front if ex.hit else None, "color": _list(ex.color),
        "drawn": None if ex.drawn is None else [int(c) for c in ex.drawn],
        "emission": _list(ex.emission), "global_ambient": _list(ex.global_ambient),
        "lights": [{
            "index": lx.index, "L": _list(lx.L), "E": _list(lx.E), "H": _list(lx.H),
            "R": _list(lx.R), "n_dot_l": lx.n_dot_l, "spec_dot": lx.spec_dot,
            "distance": _number(lx.distance), "attenuation": lx.attenuation, "spot": lx.spot,
            "ambient": _list(lx.ambient), "diffuse": _list(lx.diffuse),
            "specular": _list(lx.specular), "contribution": _list(lx.contribution),
        } for lx in ex.lights],
    }
    if ex.mode == "gouraud" and ex.hit:
        out["vertices"] = [{name: _list(v) for name, v in corner.items()}
                           for corner in ex.corners]
        out["weights"] = _list(ex.weights)
    return out
