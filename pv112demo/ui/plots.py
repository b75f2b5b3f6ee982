"""Falloff curves (implot), live while the sliders move; a probed point marked on each.

Attenuation against d, the spot against the angle from its axis, the specular lobe and
Lambert's cosine.
The samples come from the core's own factor functions (:mod:`pv112demo.shading`:
``attenuation_factor``, ``spot_factor``, ``specular_factor``), so a curve is the equation, not
a drawing of it; :func:`curves` is pure (the tests check it against ``shade``), and
:func:`draw_curves` draws it with implot (an implot context beside ImGui's, made by the app).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pv112demo.explain import Explanation
from pv112demo.i18n import _
from pv112demo.scene import Scene
from pv112demo.shading import attenuation_factor, specular_factor, spot_cos_cutoff, spot_factor
from pv112demo.slides import with_slides

#: Samples per curve: smooth at any panel size, nothing to measure.
SAMPLES = 361
#: Slide 11's shininess values, drawn faintly behind the current one.
REFERENCE_SHININESS = (8.0, 64.0, 128.0)


@dataclass
class Curve:
    """One plot: x samples, the curve, faint references and the probed point's mark.

    Attributes:
        key: "attenuation", "spot", "specular" or "lambert".
        title: The plot's title.
        x_label: What x is (with its unit).
        x: (SAMPLES,) the x samples.
        y: (SAMPLES,) the factor there.
        references: (label, y) faint curves behind (the specular lobe's 8, 64, 128).
        mark: (x, y) of the probed point on this curve, if there is one.
        note: One line under the title ("directional: no attenuation").
        x_max: The right end of the x axis.
        applies: Whether the factor applies to the light (a spot's to a spot, attenuation
            to a positional light): one that does not is 1 everywhere, said by its note
            instead of drawn as a flat line.
    """

    key: str
    title: str
    x_label: str
    x: np.ndarray
    y: np.ndarray
    references: list[tuple[str, np.ndarray]] = field(default_factory=list)
    mark: tuple[float, float] | None = None
    note: str = ""
    x_max: float = 1.0
    applies: bool = True


def _angles(limit: float) -> np.ndarray:
    return np.linspace(0.0, limit, SAMPLES)


def _acos_deg(c: float) -> float:
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def curves(scene: Scene, light_index: int | None, explanation: Explanation | None = None
           ) -> list[Curve]:
    """The four curves of a light (None: no light) with the explanation's point marked.

    Args:
        scene: The scene (its light, its material's shininess, the camera's far plane).
        light_index: The light whose attenuation and spot are drawn.
        explanation: A probed point: its d, spot angle, specular angle and n.L are marked.
    """
    with np.errstate(under="ignore"):  # (cos a)^128 of a large a is 0: right, not an error
        return _curves(scene, light_index, explanation)


def _curves(scene: Scene, light_index: int | None, explanation: Explanation | None
            ) -> list[Curve]:
    light = scene.lights[light_index] if light_index is not None else None
    probed = None
    if explanation is not None and explanation.hit:
        probed = next((lx for lx in explanation.lights if lx.index == light_index), None)
    out = []

    # attenuation 1 / (Kc + Kl d + Kq d^2) for d from 0 to the far plane
    far = float(scene.camera.far)
    d = np.linspace(0.0, far, SAMPLES)
    if light is None or light.is_directional:
        att = np.ones(SAMPLES)
        note = _("directional light: no distance, no attenuation") if light else _("no light")
    else:
        k = light.attenuation
        att = attenuation_factor(k, d, k[1] > 0.0 or k[2] > 0.0)
        note = f"Kc {k[0]:g}, Kl {k[1]:g}, Kq {k[2]:g}"
    c = Curve("attenuation", _("attenuation"), "d: 1 / (Kc + Kl d + Kq d^2)", d, att,
              note=note, x_max=far, applies=light is not None and not light.is_directional)
    if probed is not None and probed.distance is not None and math.isfinite(probed.distance):
        c.mark = (probed.distance, probed.attenuation)
    out.append(c)

    # spot: cos^exponent inside the cutoff, 0 outside, against the angle from the axis
    a = _angles(180.0)
    cos_a = np.cos(np.radians(a))
    if light is None or not light.is_spot:
        spot = np.ones(SAMPLES)
        note = _("not a spot (cutoff 180): 1 everywhere")
    else:
        spot = spot_factor(cos_a, spot_cos_cutoff(light.spot_cutoff), light.spot_exponent)
        note = _("cutoff {cutoff} deg, exponent {exponent}").format(
            cutoff=f"{light.spot_cutoff:g}", exponent=f"{light.spot_exponent:g}")
    c = Curve("spot", _("spot"), _("a off the axis: (cos a)^exp"), a, spot,
              note=note, x_max=180.0, applies=light is not None and light.is_spot)
    if probed is not None:
        c.mark = (_acos_deg(probed.spot_cos), probed.spot)
    out.append(c)

    # the specular lobe (cos a)^Se and slide 11's 8, 64, 128
    a = _angles(90.0)
    cos_a = np.cos(np.radians(a))
    lit = np.ones(SAMPLES)  # n.L > 0: the lobe where the light is in front
    se = float(scene.material.shininess if explanation is None or not explanation.hit
               else explanation.shininess)
    name = "R.E" if scene.shading.specular == "phong" else "n.H"
    c = Curve("specular", _("specular, Se {se}").format(se=f"{se:g}"), f"a: ({name} = cos a)^Se",
              a, specular_factor(lit, cos_a, se),
              [(f"Se {s:g}", specular_factor(lit, cos_a, s)) for s in REFERENCE_SHININESS],
              note=with_slides(_("faint: Se 8, 64, 128 (slide {shininess})")), x_max=90.0)
    if probed is not None and probed.n_dot_l > 0.0:
        c.mark = (_acos_deg(probed.spec_dot), probed.spec_power)
    out.append(c)

    # Lambert: max(cos theta, 0), theta between N and L
    a = _angles(180.0)
    c = Curve("lambert", _("Lambert"), "theta: max(cos theta, 0)", a,
              np.maximum(np.cos(np.radians(a)), 0.0), note=_("diffuse: n.L = cos theta"),
              x_max=180.0)
    if probed is not None:
        c.mark = (_acos_deg(probed.n_dot_l), max(probed.n_dot_l, 0.0))
    out.append(c)
    return out


def drawn_count(scene: Scene, light_index: int | None) -> int:
    """How many of the four curves apply to the light (:attr:`Curve.applies`)."""
    light = scene.lights[light_index] if light_index is not None else None
    if light is None:
        return 2
    return 2 + int(not light.is_directional) + int(light.is_spot)


# --- drawing (implot) -------------------------------------------------------------------------

CURVE_COLOR = (1.0, 0.8, 0.3, 1.0)
REFERENCE_COLOR = (0.6, 0.6, 0.7, 0.45)
MARK_COLOR = (1.0, 0.3, 0.3, 1.0)


def draw_curve(curve: Curve, width: float, height: float) -> None:
    """One curve as an implot plot of the given size (pixels)."""
    from imgui_bundle import imgui, implot

    flags = (implot.Flags_.no_menus | implot.Flags_.no_box_select | implot.Flags_.no_mouse_text
             | implot.Flags_.no_legend)
    if implot.begin_plot(f"{curve.title}##{curve.key}", imgui.ImVec2(width, height), flags):
        # A label wider than the plot was cut mid-formula: then it is in the tooltip only.
        # A low plot's y ticks (0, 0.4, 0.8) were drawn on each other: then none.
        font = imgui.get_font_size()
        fits = imgui.calc_text_size(curve.x_label).x <= width - 2 * font
        y_flags = implot.AxisFlags_.none if height >= 6 * font else \
            implot.AxisFlags_.no_tick_labels
        implot.setup_axes(curve.x_label if fits else "", "", implot.AxisFlags_.none, y_flags)
        top = 1.08 * max(1.0, float(np.max(curve.y)) if curve.key == "attenuation" else 1.0)
        implot.setup_axes_limits(0.0, curve.x_max, -0.02, top, imgui.Cond_.always)
        for label, y in curve.references:
            implot.plot_line(label, curve.x, y, implot.Spec(line_color=imgui.ImVec4(
                *REFERENCE_COLOR)))
        implot.plot_line(curve.key, curve.x, curve.y,
                         implot.Spec(line_color=imgui.ImVec4(*CURVE_COLOR), line_weight=2.0))
        if curve.mark is not None:
            mx, my = curve.mark
            implot.plot_scatter("probed point", np.array([mx]), np.array([my]),
                                implot.Spec(marker=implot.Marker_.circle, marker_size=5,
                                            marker_fill_color=imgui.ImVec4(*MARK_COLOR),
                                            marker_line_color=imgui.ImVec4(*MARK_COLOR)))
            implot.tag_x(mx, imgui.ImVec4(*MARK_COLOR), True)
        implot.end_plot()
        from pv112demo.ui.tooltips import tip

        # the plot is the last item: its note once the mouse rests on it
        tip(curve.note if fits else f"{curve.x_label}\n{curve.note}")


def draw_curves(scene: Scene, light_index: int | None, explanation: Explanation | None,
                width: float, height: float, columns: int = 2,
                least: tuple[float, float] = (60.0, 60.0)) -> dict[str, tuple[float, ...]]:
    """The curves that apply in a grid of ``columns`` filling width x height.

    A factor that does not apply to the light (a spot's for a light that is not a spot,
    attenuation for a directional one) is its note on a line above, not a flat curve.
    Each plot is at least ``least`` (width, height) pixels: the child scrolls beyond.

    Returns:
        Where each plot was drawn, (x, y, w, h) by its key ("spot.note": the notes' line).
    """
    from imgui_bundle import imgui

    all_curves = curves(scene, light_index, explanation)
    drawn = [c for c in all_curves if c.applies]
    where: dict[str, tuple[float, ...]] = {}
    for c in all_curves:
        if not c.applies:
            pos = imgui.get_cursor_screen_pos()
            imgui.text_wrapped(f"{c.title}: {c.note}")
            where[f"{c.key}.note"] = (pos.x, pos.y, *imgui.get_item_rect_size())
            height -= imgui.get_item_rect_size().y + imgui.get_style().item_spacing.y
    columns = max(1, min(columns, len(drawn)))
    rows = math.ceil(len(drawn) / columns)
    spacing = imgui.get_style().item_spacing
    w = max(least[0], (width - spacing.x * (columns - 1)) / columns)
    h = max(least[1], (height - spacing.y * (rows - 1)) / rows)
    for k, curve in enumerate(drawn):
        if k % columns:
            imgui.same_line()
        pos = imgui.get_cursor_screen_pos()
        draw_curve(curve, w, h)
        where[curve.key] = (pos.x, pos.y, w, h)
    return where
