"""The panel of sliders and colour editors, in pages: the tutor's (light, spot, material), ours.

Plain functions that take the state. Each widget names its value by field path
(:mod:`pv112demo.fields`): its range, step and tooltip come from the scene field, and a change
is written back by path (the imgui_bundle idiom ``changed, v = imgui.slider_float(...)``). A
change that would make the scene invalid (say, the eye moved onto the center) is refused and
said in the status line; nothing else here checks ranges, the widgets' ranges do.

The pages are chosen with a row of buttons that wraps onto as many lines as it needs, so every
page's full name shows at every UI scale and window size (ImGui's tab bar shortens them).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from imgui_bundle import imgui

from pv112demo import fields, i18n
from pv112demo.commands import exact_value
from pv112demo.compare import COMPONENTS, PRESETS, parse_compare
from pv112demo.gpu.normal_overlay import FACE_COLOR, RIGHT_FAINT, VERTEX_COLOR, WEIGHTING_COLORS
from pv112demo.i18n import N_, _
from pv112demo.materials import presets
from pv112demo.meshes import MeshError, mesh_for_model
from pv112demo.scene import (
    FILE_NORMAL_MODES,
    NORMAL_MATRICES,
    SHADING_MODE_LABELS,
    SHADING_MODES,
    SHAPE_NORMAL_MODES,
    SHAPES,
    SHOW_NORMALS,
    SPECULAR_MODELS,
    SURFACES,
    VERTEX_WEIGHTS,
    Material,
    SceneError,
    validate_scene,
)
from pv112demo.slides import with_slides
from pv112demo.ui import keys
from pv112demo.ui.explain_panel import term_switches
from pv112demo.ui.files import FileActions
from pv112demo.ui.flow import next_on_line, wrapped
from pv112demo.ui.layout import Rect
from pv112demo.ui.menus import models_menu_items, shape_label, shape_model
from pv112demo.ui.presentation import SCALE_RANGE
from pv112demo.ui.state import UI_SCALE_RANGE, WEIGHTING_NAMES, AppState
from pv112demo.ui.tooltips import tip

#: What the combos show for each scene value (the files keep the values themselves).
OPTION_LABELS: dict[str, dict[str, str]] = {
    "shading.mode": SHADING_MODE_LABELS,
    "shading.specular": {"blinn": N_("Blinn-Phong: (N.H)^Se, as GL"),
                         "phong": N_("Phong: (R.Eye)^Se, as the slide")},
    "model.normals": {"auto": N_("automatic"), "analytic": N_("analytic (exact)"),
                      "average": N_("average (the lecture)"), "area": N_("area-weighted"),
                      "angle": N_("angle-weighted"), "file": N_("the file's own")},
    "model.normal_matrix": {"inverse_transpose": N_("(M^-1)^T: right"),
                            "model": N_("M itself: wrong"), "none": N_("none: model space")},
    "model.show_normals": {"none": N_("none"), "face": N_("face normals"),
                           "vertex": N_("vertex normals"), "both": N_("both")},
    "model.surface": {"mesh": N_("mesh: the triangles"),
                      "exact": N_("exact: the true sphere or torus")},
}


def remember(state: AppState, key: str, label: str | None = None) -> None:
    """Note where the last item was drawn (``state.frame.rects``).

    Args:
        state: The state to write to.
        key: The name the rectangle is kept under.
        label: The item's label, if only its frame (a slider's track) is wanted.
    """
    lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    width = hi.x - lo.x
    shown = (label or "").split("##")[0]
    if shown:
        width -= imgui.calc_text_size(shown).x + imgui.get_style().item_inner_spacing.x
    state.frame.rects[key] = Rect(lo.x, lo.y, width, hi.y - lo.y)


# --- widgets bound to a field path ------------------------------------------------------------
# Each reads the value, its range and its tooltip from the scene field (pv112demo.fields) and
# writes a change straight back by path; draw_panel validates the whole scene afterwards.


def _floats(value: Sequence[Any]) -> list[float]:
    return [float(x) for x in value]


def _exact(values: Sequence[float]) -> str:
    return "(" + ", ".join(exact_value(float(v)) for v in values) + ")"


#: A widget takes this share of the panel's width; its label the rest.
WIDGET_SHARE = 0.6


def numbers(count: int) -> float:
    """The width ``count`` number fields need to be read ("-0.000" in each)."""
    return count * 3.2 * imgui.get_font_size()


def choices(options: Sequence[str]) -> float:
    """The width a combo needs to show the longest of its options whole."""
    longest = max((imgui.calc_text_size(o).x for o in options), default=0.0)
    return 1.1 * longest + imgui.get_frame_height() + 2 * imgui.get_style().frame_padding.x


def fit(label: str, least: float = 0.0) -> str:
    """Size the next widget so that its label shows in full (returns the label to use).

    A label too long for the line goes above the widget instead, and so does one that would
    leave the widget less than ``least`` pixels (see :func:`numbers`, :func:`choices`).
    """
    shown = label.split("##")[0]
    avail = imgui.get_content_region_avail().x
    if not shown:
        imgui.set_next_item_width(avail)
        return label
    room = avail - imgui.calc_text_size(shown).x - imgui.get_style().item_inner_spacing.x
    if room >= max(WIDGET_SHARE * avail, least):
        imgui.set_next_item_width(max(WIDGET_SHARE * avail, least))
        return label
    if room >= max(0.45 * avail, least):
        imgui.set_next_item_width(room)
        return label
    imgui.text_unformatted(wrapped(shown, avail))
    # Never narrower than its numbers need: a field cut at the panel's edge shows whole
    # digits up to it, and the panel's extent (draw_panel: "panel.content") says so; squeezed
    # into the width it showed "0.11(" (1920x1080, UI scale 2, a lesson).
    imgui.set_next_item_width(max(avail, least))
    return f"##{label}"


def doc(path: str) -> str:
    """A field's description, translated (the tooltips)."""
    return _(fields.info(path).doc)


def slider(state: AppState, path: str, label: str, note: str = "",
           value: float | None = None, format: str | None = None) -> bool:
    """A slider over the field's slider range; ``value`` shown instead of the field's own."""
    fi = fields.info(path)
    s = fi.slider
    shown = float(fields.get(state.scene, path)) if value is None else value
    changed, v = imgui.slider_float(fit(label), shown, s.low, s.high, format or _(s.format))
    tip(lambda: _(fi.doc) + note + "\n"
        + _("exact value: {exact}").format(exact=exact_value(shown)))
    if changed:
        fields.assign(state.scene, path, float(v))
    return changed


def drag3(state: AppState, path: str, label: str, note: str = "") -> bool:
    """Three numbers dragged together (the first three of a longer vector keep the rest)."""
    fi = fields.info(f"{path}[0]")
    s = fi.slider
    value = fields.get(state.scene, path)
    changed, v = imgui.drag_float3(fit(label, numbers(3)), _floats(value[:3]), s.step, s.low,
                                   s.high, s.format)
    relative(state)
    tip(lambda: _(fi.doc) + note + "\n"
        + _("exact values: {exact}").format(exact=_exact(value[:3])))
    if changed:
        fields.assign(state.scene, path, (*_floats(v), *value[3:]))
    return changed


def relative(state: AppState) -> None:
    """The last item is a drag: while it is held, mouse motion is relative (no screen edge)."""
    if imgui.is_item_active():
        state.frame.relative_drag = True


#: The colour editors count 0..1 as every other number does, and open a picker that does too
#: (ImGui's own counts 0..255 in its tooltip and its hex field).
COLOR_FLAGS = (imgui.ColorEditFlags_.float | imgui.ColorEditFlags_.display_rgb
               | imgui.ColorEditFlags_.input_rgb | imgui.ColorEditFlags_.no_options)


def color(state: AppState, path: str, label: str) -> bool:
    """An RGB or RGBA editor in 0..1: a swatch that opens a picker, and the numbers."""
    value = _floats(fields.get(state.scene, path))
    rgba = imgui.ImVec4(*value[:3], value[3] if len(value) == 4 else 1.0)
    picker = f"picker##{path}"
    if imgui.color_button(f"##swatch{path}", rgba, COLOR_FLAGS | imgui.ColorEditFlags_.no_tooltip):
        imgui.open_popup(picker)
    tip(_("click: a colour picker (0..1)"))
    imgui.same_line(0, imgui.get_style().item_inner_spacing.x)
    edit = imgui.color_edit4 if len(value) == 4 else imgui.color_edit3
    changed, v = edit(fit(label, numbers(len(value))), value,
                      COLOR_FLAGS | imgui.ColorEditFlags_.no_small_preview
                      | imgui.ColorEditFlags_.no_picker)
    relative(state)
    tip(lambda: doc(path) + "\n" + _("exact values: {exact}").format(exact=_exact(value)))
    if imgui.begin_popup(picker):
        pick = imgui.color_picker4 if len(value) == 4 else imgui.color_picker3
        flags = COLOR_FLAGS | imgui.ColorEditFlags_.alpha_bar if len(value) == 4 else COLOR_FLAGS
        picked, p = pick(label, value, flags)
        if picked:
            changed, v = True, p
        imgui.end_popup()
    if changed:
        fields.assign(state.scene, path, tuple(_floats(v)))
    return changed


def toggle(label: str, on: bool) -> tuple[bool, bool]:
    """A checkbox whose label wraps onto more lines when the panel is narrow (a big UI scale)."""
    style = imgui.get_style()
    width = imgui.get_frame_height() + style.item_inner_spacing.x + imgui.calc_text_size(label).x
    if width <= imgui.get_content_region_avail().x:
        return imgui.checkbox(label, on)
    changed, on = imgui.checkbox(f"##{label}", on)
    imgui.same_line(0, style.item_inner_spacing.x)
    imgui.text_unformatted(wrapped(label, imgui.get_content_region_avail().x))
    return changed, on


def checkbox(state: AppState, path: str, label: str) -> bool:
    """A flag."""
    changed, on = toggle(label, bool(fields.get(state.scene, path)))
    tip(doc(path))
    if changed:
        fields.assign(state.scene, path, on)
    return changed


def combo(state: AppState, path: str, label: str, options: Sequence[str]) -> bool:
    """One of a few strings, shown by their labels (OPTION_LABELS)."""
    current = fields.get(state.scene, path)
    names = OPTION_LABELS.get(path, {})
    shown = [_(names[o]) if o in names else o for o in options]
    k = options.index(current) if current in options else 0
    # the chosen option whole (the list opened shows every option whole, as wide as they
    # need); one wider than the whole panel: the options as radio buttons, wrapped
    if choices(shown[k:k + 1]) > imgui.get_content_region_avail().x:
        changed, k = radio_list(label, shown, k)
    else:
        changed, k = imgui.combo(fit(label, choices(shown[k:k + 1])), k, shown)
    tip(doc(path))
    if changed:
        fields.assign(state.scene, path, options[k])
    return changed


def radio_list(label: str, shown: Sequence[str], chosen: int) -> tuple[bool, int]:
    """A combo's options as radio buttons under its label, each wrapped to the panel."""
    imgui.text_unformatted(wrapped(label, imgui.get_content_region_avail().x))
    changed = False
    for n, option in enumerate(shown):
        if toggle_radio(f"{option}##{label}.{n}", n == chosen):
            chosen, changed = n, True
    return changed, chosen


def toggle_radio(label: str, on: bool) -> bool:
    """A radio button whose label wraps onto more lines where the panel is narrow."""
    shown, _sep, ident = label.partition("##")
    style = imgui.get_style()
    room = imgui.get_content_region_avail().x - imgui.get_frame_height() \
        - style.item_inner_spacing.x
    if imgui.calc_text_size(shown).x <= room:
        return imgui.radio_button(label, on)
    return imgui.radio_button(f"{wrapped(shown, room)}##{ident}", on)


def surface_combo(state: AppState) -> bool:
    """The model's surface: left to the default (which it names), the mesh, or exact."""
    model = state.scene.model
    names = OPTION_LABELS["model.surface"]
    values: list[str | None] = [None, *SURFACES]
    shown = [_("default ({surface})").format(
        surface=_(names[model.surface_in(state.scene.shading.mode)])),
        *(_(names[s]) for s in SURFACES)]
    k = values.index(model.surface)
    if choices(shown[k:k + 1]) > imgui.get_content_region_avail().x:
        changed, k = radio_list(_("surface"), shown, k)
    else:
        changed, k = imgui.combo(fit(_("surface"), choices(shown[k:k + 1])), k, shown)
    tip(doc("model.surface"))
    if changed:
        fields.assign(state.scene, "model.surface", values[k])
    return changed


def same_line_if_fits(label: str, extra: float = 0.0) -> None:
    """Put the next button on this line if it fits, else on the next one.

    ``extra``: what the item has beside its label (a checkbox's box).
    """
    style = imgui.get_style()
    next_on_line(imgui.calc_text_size(label.split("##")[0]).x + 2 * style.frame_padding.x
                 + extra)


def button(label: str) -> bool:
    """A button whose label wraps onto more lines where the panel is narrower than it.

    Every word shows at a large UI scale ("frame the eye, the model and every light (v)" ran
    83 pixels past the panel at 1280x720, UI scale 2).
    """
    shown, _sep, ident = label.partition("##")
    room = imgui.get_content_region_avail().x - 2 * imgui.get_style().frame_padding.x
    if imgui.calc_text_size(shown).x <= room:
        return imgui.button(label)
    return imgui.button(f"{wrapped(shown, room)}##{ident or shown}")


def section(title: str) -> None:
    """A separator with a title; a title too long for the panel is wrapped below a line."""
    if imgui.calc_text_size(title).x + 6 * imgui.get_font_size() \
            <= imgui.get_content_region_avail().x:
        imgui.separator_text(title)
    else:
        imgui.separator()
        imgui.text_wrapped(title)


def note(text: str) -> None:
    """A wrapped line in the disabled colour (what the panel says beside a value)."""
    imgui.push_style_color(imgui.Col_.text, imgui.get_style().color_(imgui.Col_.text_disabled))
    imgui.text_wrapped(text)
    imgui.pop_style_color()


def warning(text: str) -> None:
    """A line in the panel's warning colour."""
    imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(0.95, 0.8, 0.4, 1.0))
    imgui.text_wrapped(text)
    imgui.pop_style_color()


# --- pages ----------------------------------------------------------------------------------


def light_selector(state: AppState) -> int | None:
    """Which light is edited; add and remove lights."""
    scene = state.scene
    i = state.current_light()
    names = [f"GL_LIGHT{k}" + ("" if light.enabled else " " + _("(off)"))
             for k, light in enumerate(scene.lights)]
    if names:
        imgui.set_next_item_width(imgui.calc_text_size("GL_LIGHT0 " + _("(off)")).x
                                  + imgui.get_frame_height() * 1.5)
        changed, new = imgui.combo("##light", i, names)
        tip(_("The light the panel and the command window edit"))
        if changed:
            state.light_index = new
            i = new
        same_line_if_fits(_("Add light"))
    if button(_("Add light")):
        state.add_light()
        i = state.current_light()
    tip(_("Add GL_LIGHT1..7 (up to 8 lights)"))
    if names:
        same_line_if_fits(_("Remove"))
        if button(_("Remove")):
            state.remove_light(i)
            i = state.current_light()
        tip(_("Remove this light (the ones after it move down)"))
    return i


def light_page(state: AppState) -> None:
    """glLight: position and w, space, colours, on/off; then glLightModel."""
    i = light_selector(state)
    if i is None:
        imgui.text_wrapped(_("No lights: only emission and the global ambient light the model."))
    else:
        light = f"lights[{i}]"
        checkbox(state, f"{light}.enabled", _("enabled"))
        label = _("eye space (before gluLookAt)")
        same_line_if_fits(label, imgui.get_frame_height())
        eye = state.scene.lights[i].space == "eye"
        changed, eye = toggle(label, eye)
        tip(doc(f"{light}.space"))
        if changed:
            fields.assign(state.scene, f"{light}.space", "eye" if eye else "world")
        drag3(state, f"{light}.position", _("position xyz"),
              " " + _("(drag; ctrl+click to type). With w = 0, x y z are a direction"))
        w = state.scene.lights[i].position[3]
        changed, positional = toggle(_("positional (w = 1)"), w != 0.0)
        tip(_("The tutors' 0/1 toggle: w = 0 a directional light (the sun), w = 1 a point "
              "light"))
        if changed:
            fields.assign(state.scene, f"{light}.position[3]", 1.0 if positional else 0.0)
        next_on_line(6 * imgui.get_font_size())
        slider(state, f"{light}.position[3]", "##w", "\n" + _(
            "w as a continuous value: the light moves out along its ray as w -> 0 (P.xyz / w)."
            "\nAt w = 0 exactly it is directional: distance attenuation stops, so with Kl or "
            "Kq > 0\nthe picture jumps (GL's definition is discontinuous there)"))
        for name, label in (("ambient", _("light Ka")), ("diffuse", _("light Kd")),
                            ("specular", _("light Ks"))):
            color(state, f"{light}.{name}", label)
    section(_("light model (glLightModel)"))
    lmodel_section(state)


def lmodel_section(state: AppState) -> None:
    """glLightModel: the global ambient light, local viewer, two-sided lighting."""
    color(state, "light_model.ambient", _("global ambient"))
    checkbox(state, "light_model.local_viewer", "GL_LIGHT_MODEL_LOCAL_VIEWER")
    checkbox(state, "light_model.two_side", "GL_LIGHT_MODEL_TWO_SIDE")


def material_page(state: AppState) -> None:
    """glMaterial, front and back edited separately; the presets with their exact values."""
    imgui.text(_("Edit:"))
    same_line_if_fits(_("front (GL_FRONT)"), imgui.get_frame_height())
    side = state.material_side
    if toggle_radio(_("front (GL_FRONT)"), side == "material"):
        side = "material"
    same_line_if_fits(_("back (GL_BACK)"), imgui.get_frame_height())
    if toggle_radio(_("back (GL_BACK)"), side == "back_material"):
        side = "back_material"
    tip(_("The back material shows only with two-sided lighting (Light page)"))
    state.material_side = side
    m: Material = getattr(state.scene, side)
    current = m.matching_preset()
    preview = presets()[current].label if current else _("(custom)")
    if imgui.begin_combo(fit(_("preset"), choices([p.label for p in presets().values()])),
                         preview, imgui.ComboFlags_.height_large):
        for name, p in presets().items():
            selected, _sel = imgui.selectable(f"{p.label}##{name}", name == current)
            if selected:
                setattr(state.scene, side, Material.from_preset(name))
            tip(preset_text(name))
        imgui.end_combo()
    tip(_("The lecture's material table: sets Ka, Kd, Ks, Se and zeroes Ke, as the tutor"))
    if current:
        note(preset_text(current))
    for name, label in (("ambient", "Ka"), ("diffuse", "Kd"), ("specular", "Ks"),
                        ("emission", "Ke")):
        color(state, f"{side}.{name}", label)
    label = _("Se (shininess)")
    slider(state, f"{side}.shininess", label,
           "; " + _("0 gives pow(0, 0) = 1: specular everywhere lit"))
    remember(state, "panel.shininess", label)
    alpha = m.diffuse[3]
    if alpha < 1.0:
        warning(_("Kd alpha {alpha}: no visible effect. The lit colour's alpha is Kd's, but GL "
                  "draws it without blending (glEnable(GL_BLEND) is not called), as the tutor "
                  "does.").format(alpha=exact_value(alpha)))


def preset_text(name: str) -> str:
    """A preset's exact values (its tooltip, and the line under the chosen one)."""
    p = presets()[name]
    return _("{name}: Ka {ka}, Kd {kd}, Ks {ks}, Se {se}").format(
        name=p.label, ka=_exact(p.ambient), kd=_exact(p.diffuse), ks=_exact(p.specular),
        se=exact_value(p.shininess))


def spot_page(state: AppState) -> None:
    """Spot direction, exponent and cutoff; attenuation."""
    i = light_selector(state)
    if i is None:
        return
    light = f"lights[{i}]"
    drag3(state, f"{light}.spot_direction", _("spot direction"),
          " " + _("(transforms with the light's space)"))
    slider(state, f"{light}.spot_exponent", _("spot exponent"))
    is_spot = state.scene.lights[i].is_spot
    changed, is_spot = toggle(_("spot"), is_spot)
    tip(_("A cone (cutoff 0..90) or not a spot (cutoff 180)"))
    if changed:
        fields.assign(state.scene, f"{light}.spot_cutoff", 45.0 if is_spot else 180.0)
    imgui.same_line()
    if is_spot:
        slider(state, f"{light}.spot_cutoff", "##cutoff")
    else:  # 180, as the command window says: shown, not editable (the checkbox makes a cone)
        imgui.begin_disabled(True)
        slider(state, f"{light}.spot_cutoff", "##cutoff", value=180.0,
               format=_("cutoff 180: not a spot"))
        imgui.end_disabled()
    remember(state, "panel.cutoff")
    section(_("attenuation 1 / (Kc + Kl d + Kq d^2)"))
    for n, label in enumerate((_("Kc constant"), _("Kl linear"), _("Kq quadratic"))):
        slider(state, f"{light}.attenuation[{n}]", label,
               " " + _("(positional lights only; ctrl+click to type a value)"))
    if state.scene.lights[i].is_directional:
        warning(_("w = 0: attenuation does not apply"))


def shading_page(state: AppState, info: str, run: Callable[[str], None]) -> None:
    """Shading and specular model, the terms drawn, the background and toon bands."""
    scene = state.scene
    combo(state, "shading.mode", _("shading"), SHADING_MODES)
    combo(state, "shading.specular", _("specular"), SPECULAR_MODELS)
    section(_("terms of the equation (keys 1..5)"))
    term_switches(state, run)
    if state.layout == "compare" and state.comparison.compare is COMPONENTS:
        if button(_("back to the tutor's views")):
            state.comparison.set(state, None)
    elif button(_("components: ambient, diffuse, specular, sum")):
        state.comparison.set(state, COMPONENTS)
    tip(with_slides(_("Slide {components}: four live screen views, each term alone and their sum")))
    imgui.separator()
    color(state, "shading.background", _("background"))
    if scene.shading.mode == "toon":
        th = fields.info("shading.toon_thresholds")
        s = th.slider
        changed, v = imgui.slider_float3(fit(_("toon thresholds"), numbers(3)),
                                         _floats(scene.shading.toon_thresholds), s.low, s.high,
                                         s.format)
        tip(_(th.doc))
        if changed:
            fields.assign(scene, "shading.toon_thresholds",
                          tuple(sorted(_floats(v), reverse=True)))
        for n in range(4):
            color(state, f"shading.toon_colors[{n}]", _("band {n}").format(n=n))
    section(with_slides(_("shaders (slide {lighting}: modern OpenGL has no built-in lighting)")))
    modern = state.lab.code == "modern"
    label = (_("the 1997 calls ({key})") if modern else _("modern OpenGL ({key})")).format(
        key=keys.label("code_form", state.demo))
    if button(label):
        run("code_form")
    tip(_("The command window: the tutors' 1997 calls, or the same scene as a modern OpenGL "
          "program sets it (the normal buffer, the uniforms, the shader)"))
    label = _("the shader lab ({key})").format(key=keys.label("lab", state.demo))
    next_on_line(imgui.calc_text_size(label).x + 2 * imgui.get_style().frame_padding.x)
    if button(label):
        run("lab")
    tip(_("Write the lighting in GLSL beside the exact reference: an editor, your picture, the "
          "core's and their difference (python app.py --lab FILE watches your own file)"))
    imgui.separator()
    imgui.text_wrapped(info)


def model_page(state: AppState, open_mesh: Callable[[], None],
               run: Callable[[str], None]) -> None:
    """The model: its shape or file, tessellation, normals; its transform; the normals lab."""
    scene = state.scene
    model = scene.model
    label = Path(model.path).name if model.path else shape_label(model.shape)
    if imgui.begin_combo(fit(_("model")), label):
        models_menu_items(state, open_mesh, imgui.selectable)
        imgui.end_combo()
    tip(_("A built-in shape, or a mesh file (OBJ, STL, PLY, OFF, GLB)"))
    model = scene.model
    if model.path is None and SHAPES[model.shape].exact:
        surface_combo(state)
    if model.path is None:
        info_shape = SHAPES[model.shape]
        tess = list(model.tessellation_or_default(scene.shading.mode))
        for n, name in enumerate(info_shape.params):
            hi = min(info_shape.high[n], 256)
            changed, v = imgui.slider_int(fit(_(TESSELLATION_NAMES.get(name, name))), tess[n],
                                          info_shape.low[n], hi)
            tip(_("Tessellation: more vertices show per-vertex lighting (Gouraud) better"))
            if changed:
                tess[n] = v
        if tuple(tess) != model.tessellation_or_default(scene.shading.mode):
            fields.assign(scene, "model.tessellation", tuple(tess))
    combo(state, "model.normals", _("normals"),
          SHAPE_NORMAL_MODES if model.path is None else FILE_NORMAL_MODES)
    checkbox(state, "model.vertex_colors", _("mesh colours (GL_COLOR_MATERIAL)"))
    checkbox(state, "world_view.show_model", _("show the model in the world view"))
    normals_section(state, run)


#: The shapes' tessellation parameters as the sliders call them.
TESSELLATION_NAMES = {"sides": N_("sides"), "rings": N_("rings"), "slices": N_("slices"),
                      "stacks": N_("stacks"), "subdivisions": N_("subdivisions"),
                      "divisions": N_("divisions"), "x_divisions": N_("x divisions"),
                      "y_divisions": N_("y divisions"),
                      "patch_divisions": N_("patch divisions")}


def scale_drag(state: AppState) -> bool:
    """The three factors of glScalef; a drag through 0 skips it (0 flattens the model)."""
    fi = fields.info("model.scale[0]")
    s, least = fi.slider, fi.real.least
    old = state.scene.model.scale
    changed, v = imgui.drag_float3(fit(_("scale"), numbers(3)), _floats(old), s.step, s.low, s.high,
                                   s.format)
    relative(state)
    tip(_(fi.doc) + " " + _("(ctrl+drag in the screen view; negative: a mirror)"))
    if changed:
        # ImGui may land on 0 or near it: keep the old sign at the smallest allowed magnitude
        fields.assign(state.scene, "model.scale", tuple(
            float(x) if abs(x) >= least else math.copysign(least, o) for x, o in zip(v, old)))
    return changed


def normals_section(state: AppState, run: Callable[[str], None]) -> None:
    """The normals lab (slides 2-5), and any comparison side by side.

    The model transform, the normal matrix right or wrong, the normals drawn, weighting,
    flat or smooth.
    """
    scene = state.scene
    section(_("model transform M = T R S"))
    drag3(state, "model.translation", _("translate"), " " + _("(shift+drag in the screen view)"))
    scale_drag(state)
    if button(_("reset rotation")):
        fields.assign(scene, "model.orientation", (1.0, 0.0, 0.0, 0.0))
    tip(_("Drag in the screen view to rotate the model; this undoes it"))
    same_line_if_fits(_("reset transform"))
    if button(_("reset transform")):
        for path, value in (("model.translation", (0.0, 0.0, 0.0)),
                            ("model.scale", (1.0, 1.0, 1.0)),
                            ("model.orientation", (1.0, 0.0, 0.0, 0.0))):
            fields.assign(scene, path, value)
    tip(_("No translation, rotation or scale: M = I"))
    section(with_slides(_("normals (slides {face_normal}-{normal_matrix})")))
    combo(state, "model.normal_matrix", _("normal matrix"), NORMAL_MATRICES)
    combo(state, "model.show_normals",
          _("draw ({key})").format(key=keys.label("cycle_normals", state.demo)), SHOW_NORMALS)
    slider(state, "model.normal_length", _("length"))
    flat = scene.shading.mode == "flat"
    if button((_("smooth") if flat else _("flat"))
                    + f" ({keys.label('flat_smooth', state.demo)})"):
        run("flat_smooth")
    tip(with_slides(_("One click between face normals (flat, slide {face_normal}) and vertex "
                      "normals (smooth, slide {vertex_normal})")))
    weighting = WEIGHTING_NAMES.get(scene.model.normals)
    label = _("weighting: {how}").format(
        how=_(weighting) if weighting else _(OPTION_LABELS["model.normals"].get(
            scene.model.normals, scene.model.normals))) \
        + f" ({keys.label('cycle_weighting', state.demo)})"
    same_line_if_fits(label)
    if button(label):
        run("cycle_weighting")
    tip(_("Vertex normals averaged (the lecture), area- or angle-weighted; see them differ on "
          "the prism"))
    mesh_vertices = _vertex_count(state)
    changed, k = imgui.input_int(fit(_("picked vertex")), scene.model.picked_vertex)
    tip(doc("model.picked_vertex") + "; " + _("double-click a vertex in the screen view"))
    if changed and mesh_vertices is not None:
        fields.assign(scene, "model.picked_vertex", min(max(k, -1), mesh_vertices - 1))
    if button(_("the prism's fan corner")):
        scene.model = shape_model(scene.model, "prism")
    tip(_("A low prism whose caps are fans from one corner: there the three weightings differ "
          "by 17 to 37 degrees"))
    _legend()
    section(_("compare side by side"))
    compare_page(state)


def _vertex_count(state: AppState) -> int | None:
    try:
        return len(mesh_for_model(state.scene.model, state.scene.shading.mode).vertices)
    except MeshError:
        return None


def _legend() -> None:
    """The drawn normals' colours (gpu/normal_overlay.py), in words and in colour."""
    items = [(_("face"), FACE_COLOR), (_("vertex"), VERTEX_COLOR),
             (_("right (faint)"), RIGHT_FAINT),
             *((_(WEIGHTING_NAMES[w]), WEIGHTING_COLORS[w]) for w in VERTEX_WEIGHTS)]
    for n, (label, rgba) in enumerate(items):
        if n:
            next_on_line(imgui.calc_text_size(label).x)
        imgui.text_colored(imgui.ImVec4(*rgba[:3], 1.0),
                           wrapped(label, imgui.get_content_region_avail().x))


def compare_page(state: AppState) -> None:
    """Start or stop a comparison: a preset of the lecture's, or any PATH=V1,V2 typed."""
    width = imgui.get_content_region_avail().x - 2 * imgui.get_style().frame_padding.x
    for label, text in PRESETS.items():
        shown = wrapped(with_slides(_(label)), width)
        if imgui.selectable(f"{shown}##{text}", state.comparison.compare == parse_compare(text))[0]:
            state.comparison.start(state, text)
        tip(text)
        remember(state, f"compare.{text}")
    style = imgui.get_style()
    imgui.set_next_item_width(-imgui.calc_text_size(_("compare")).x
                              - 2 * style.frame_padding.x - style.item_spacing.x)
    _changed, state.comparison.input = imgui.input_text_with_hint(
        "##compare", _("PATH=V1,V2,..."), state.comparison.input)
    tip(_("Any scene value and its values, as in a scene file: material.shininess=8,64,128, "
          "lights[0].position[3]=0,1, model.scale=[1,1,1],[2,0.5,1]"))
    imgui.same_line()
    if button(_("compare")) and state.comparison.input.strip():
        state.comparison.start(state, state.comparison.input.strip())
    if state.comparison.compare is not None and button(_("stop comparing")):
        state.comparison.set(state, None)


def camera_page(state: AppState, run: Callable[[str], None]) -> None:
    """The camera page: gluLookAt / gluPerspective, and the world view's camera."""
    for name, label in (("eye", _("eye")), ("center", _("center")), ("up", _("up"))):
        drag3(state, f"camera.{name}", label)
    slider(state, "camera.fovy", "fovy")
    cam = state.scene.camera
    near = fields.info("camera.near").slider
    changed, nf = imgui.drag_float2(fit(_("near, far"), numbers(2)), [cam.near, cam.far], near.step,
                                    near.low, near.high, near.format)
    relative(state)
    tip(_("gluPerspective near and far clipping planes (far > near > 0)"))
    if changed:
        fields.assign(state.scene, "camera.near", float(nf[0]))
        fields.assign(state.scene, "camera.far", float(nf[1]))
    section(_("world view (drag to orbit, wheel to zoom)"))
    slider(state, "world_view.distance", _("distance"))
    slider(state, "world_view.yaw", _("yaw"))
    slider(state, "world_view.pitch", _("pitch"))
    if button(_("frame the eye, the model and every light ({key})").format(
            key=keys.label("frame_world", state.demo))):
        run("frame_world")


def interface_page(state: AppState, files: FileActions, run: Callable[[str], None]) -> None:
    """Files, the language, the UI scale, fullscreen, copying the code, reset, the keys."""
    files.buttons()
    section(_("interface"))
    names = [i18n.LANGUAGE_NAMES[lang] for lang in i18n.LANGUAGES]
    changed, k = imgui.combo(fit(_("language"), choices(names)),
                             i18n.LANGUAGES.index(state.lang), names)
    tip(_("The interface's language (--lang cs|en); the GL code stays GL"))
    if changed:
        state.set_lang(i18n.LANGUAGES[k])
    low, high = UI_SCALE_RANGE
    changed, scale = imgui.slider_float(fit(_("UI scale")), state.ui_scale, low, high, "%.2f")
    tip(_("Make everything bigger for a projector (Ctrl +, Ctrl -, Ctrl 0)"))
    if changed:
        state.set_ui_scale(scale)
    if state.presentation.on:  # each size its own scale, for the back of a hall
        low, high = SCALE_RANGE
        for which, label in (("caption", _("caption size")), ("code", _("code size")),
                             ("panel", _("panel size"))):
            value = getattr(state.presentation, f"{which}_scale")
            shown = fit(label)
            changed, value = imgui.slider_float(f"{shown}###size.{which}", value, low, high,
                                                "%.2f")
            remember(state, f"panel.size.{which}", shown)
            tip(_("Presenting: this text's own scale, the others' sizes kept"))
            if changed:
                state.presentation.set_scale(which, value)
    for action, text in (("fullscreen", _("fullscreen")), ("key_help", _("keys")),
                         ("copy_code", _("copy the command window's code")),
                         ("reset", _("reset"))):
        key = keys.label(action, state.demo)
        if button(f"{text} ({key})" if key else text):
            run(action)
        tip(_("all the keys of the window") if action == "key_help" else "")
    imgui.text_wrapped(_("Drag the green numbers up and down; double-click one to type it."))


#: The panel's pages: key, title, what it holds (the tooltip).
PANEL_PAGES: tuple[tuple[str, str, str], ...] = (
    ("light", N_("Light"), N_("glLight: position, w, colours; glLightModel (l)")),
    ("spot", N_("Spot & attenuation"), N_("Spotlight & attenuation (s)")),
    ("material", N_("Material"), N_("glMaterial: Ka, Kd, Ks, Ke, Se; presets (m)")),
    ("shading", N_("Shading"), N_("Gouraud or per fragment, Blinn or Phong, the terms")),
    ("model", N_("Model & normals"),
     N_("The model, its transform, its normals; comparisons side by side")),
    ("camera", N_("Camera"), N_("gluLookAt, gluPerspective, the world view's camera")),
    ("interface", N_("File & interface"),
     N_("Save and load, screenshots, language, UI scale, fullscreen")),
)


def page_buttons(state: AppState) -> None:
    """The pages as buttons that wrap onto new lines: every full name shows."""
    style = imgui.get_style()
    for n, (key, title, what) in enumerate(PANEL_PAGES):
        label = _(title)
        if n:
            next_on_line(imgui.calc_text_size(label).x + 2 * style.frame_padding.x,
                         style.item_spacing.x * 0.5)
        on = state.panel_page == key
        imgui.push_style_color(imgui.Col_.button,
                               style.color_(imgui.Col_.tab_selected if on else imgui.Col_.tab))
        imgui.push_style_color(imgui.Col_.button_hovered, style.color_(imgui.Col_.tab_hovered))
        if imgui.button(f"{label}##page_{key}"):
            state.panel_page = key
        imgui.pop_style_color(2)
        remember(state, f"tab.{key}")
        tip(_(what))


#: The panel's content width in its font's sizes that its rows need whole (a colour's four
#: numbers with its swatch, "Edit: front (GL_FRONT)" in Czech, the combos' longest options).
PANEL_EMS = 13.0


def controls_size(size: float, width: float, least: float) -> float:
    """The panel's font size: ``size``, less where its content's ``width`` would cut rows.

    Never below ``least`` (its size at UI scale 1).

    At 1920x1080, UI scale 2, in a lesson the code's room left the panel 290 pixels: at the
    UI's 32 px its labels were cut ("předn..."), its numbers too ("0.11(").
    """
    return max(least, min(size, width / PANEL_EMS))


def remember_extent(state: AppState) -> None:
    """Note the page's visible inner rectangle and how far its items reach.

    "panel.page": the page's inner rectangle; "panel.content": from its left edge to the
    rightmost item's right edge (and down to the lowest item).
    """
    window = imgui.internal.get_current_window()
    inner = window.inner_rect
    reach = window.dc.cursor_max_pos.x
    state.frame.rects["panel.page"] = Rect(inner.min.x, inner.min.y, inner.max.x - inner.min.x,
                                           inner.max.y - inner.min.y)
    state.frame.rects["panel.content"] = Rect(inner.min.x, inner.min.y, reach - inner.min.x,
                                              window.dc.cursor_max_pos.y - inner.min.y)


def draw_panel(state: AppState, files: FileActions, run: Callable[[str], None],
               info: str) -> None:
    """The whole panel: the page buttons, then the page (scrolling); refuses invalid edits.

    Args:
        state: The app state.
        files: The window's file actions (the File tab, "open file..." for meshes).
        run: Runs one of the window's actions by name (see :mod:`pv112demo.ui.keys`).
        info: What the renderer is doing, for the shading page.
    """
    before = state.scene.copy()
    if state.select_tab is not None:
        state.panel_page = state.select_tab
        state.select_tab = None
    page_buttons(state)
    imgui.separator()
    if imgui.begin_child("page", imgui.ImVec2(0, 0)):
        # The page's visible part: a widget outside it is scrolled away (the benchmark
        # scrolls to its slider first, as a user does).
        lo, size = imgui.get_window_pos(), imgui.get_window_size()
        state.frame.rects["panel.page"] = Rect(lo.x, lo.y, size.x, size.y)
        page = state.panel_page
        if page == "light":
            light_page(state)
        elif page == "spot":
            spot_page(state)
        elif page == "material":
            material_page(state)
        elif page == "shading":
            shading_page(state, info, run)
        elif page == "model":
            model_page(state, files.ask_mesh, run)
        elif page == "camera":
            camera_page(state, run)
        else:
            interface_page(state, files, run)
        remember_extent(state)
        if state.demo == "material" and page in ("material", "spot"):
            state.page = page  # the command window shows the tutor's page of what is edited
    imgui.end_child()
    if state.scene != before:
        try:
            validate_scene(state.scene)
        except SceneError as e:
            state.scene = before
            state.message = str(e).replace("scene: ", _("not allowed: "), 1)
        else:
            state.changed()
