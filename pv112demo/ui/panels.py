"""The panel of sliders and colour editors, grouped as the tutor's pages, plus what we add.

Plain functions that take the state; every widget writes back with the imgui_bundle idiom
``changed, value = imgui.slider_float(...)`` and every value has a tooltip saying what it is.
A change that would make the scene invalid (say, the eye moved onto the center) is refused
and said in the status line; nothing else here checks ranges, the widgets' ranges do.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path

from imgui_bundle import imgui

from pv112demo.materials import presets
from pv112demo.scene import (
    SHADING_MODES,
    SHAPES,
    SPECULAR_MODELS,
    Camera,
    Light,
    LightModel,
    Material,
    Model,
    SceneError,
    Shading,
    WorldView,
    field_doc,
    validate_scene,
)
from pv112demo.ui.commands import PAGE_TITLES
from pv112demo.ui.layout import Rect
from pv112demo.ui.state import AppState

FILE_MESH_NORMALS = ("auto", "average", "area", "angle", "file")
SHAPE_MESH_NORMALS = ("auto", "analytic", "average", "area", "angle")


def tip(text: str) -> None:
    """A tooltip for the last item."""
    imgui.set_item_tooltip(text)


def remember(state: AppState, key: str, frame_only: bool = False) -> None:
    """Note where the last item was drawn (``state.rects``).

    Args:
        state: The state to write to.
        key: The name the rectangle is kept under.
        frame_only: The widget's frame without its label (a slider's track).
    """
    lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    width = imgui.calc_item_width() if frame_only else hi.x - lo.x
    state.rects[key] = Rect(lo.x, lo.y, width, hi.y - lo.y)


def _vec(t) -> list[float]:
    return [float(x) for x in t]


def color4(label: str, value, doc: str) -> tuple[bool, tuple[float, ...]]:
    """An RGBA editor with a tooltip."""
    changed, v = imgui.color_edit4(label, _vec(value), imgui.ColorEditFlags_.float)
    tip(doc)
    return changed, tuple(float(x) for x in v)


def _replace(obj, **kw):
    return dataclasses.replace(obj, **kw)


# --- pages ----------------------------------------------------------------------------------


def light_selector(state: AppState) -> int | None:
    """Which light is edited; add and remove lights."""
    scene = state.scene
    i = state.current_light()
    names = [f"GL_LIGHT{k}" + ("" if light.enabled else " (off)")
             for k, light in enumerate(scene.lights)]
    if names:
        imgui.set_next_item_width(150 * state.ui_scale)
        changed, new = imgui.combo("##light", i, names)
        tip("The light the panel and the command window edit")
        if changed:
            state.light_index = new
            i = new
        imgui.same_line()
    if imgui.button("Add light"):
        state.add_light()
        i = state.current_light()
    tip("Add GL_LIGHT1..7 (up to 8 lights)")
    if names:
        imgui.same_line()
        if imgui.button("Remove"):
            state.remove_light(i)
            i = state.current_light()
        tip("Remove this light (the ones after it move down)")
    return i


def light_page(state: AppState) -> None:
    """glLight: position and w, space, colours, on/off."""
    i = light_selector(state)
    if i is None:
        imgui.text_wrapped("No lights: only emission and the global ambient light the model.")
        return
    scene = state.scene
    light = scene.lights[i]
    changed, on = imgui.checkbox("enabled", light.enabled)
    tip(field_doc(Light, "enabled"))
    if changed:
        light = _replace(light, enabled=on)
    imgui.same_line()
    eye = light.space == "eye"
    changed, eye = imgui.checkbox("eye space (before gluLookAt)", eye)
    tip(field_doc(Light, "space"))
    if changed:
        light = _replace(light, space="eye" if eye else "world")
    x, y, z, w = light.position
    changed, xyz = imgui.drag_float3("position xyz", [x, y, z], 0.01, -5.0, 5.0, "%.2f")
    tip("GL_POSITION x, y, z (drag; ctrl+click to type). With w = 0 they are a direction")
    if changed:
        light = _replace(light, position=(*map(float, xyz), w))
    changed, positional = imgui.checkbox("positional (w = 1)", w != 0.0)
    tip("The tutors' 0/1 toggle: w = 0 a directional light (the sun), w = 1 a point light")
    if changed:
        light = _replace(light, position=(x, y, z, 1.0 if positional else 0.0))
    imgui.same_line()
    imgui.set_next_item_width(-1)
    changed, w_new = imgui.slider_float("##w", float(w), 0.0, 1.0, "w = %.3f")
    tip("w as a continuous value: the light moves out along its ray as w -> 0 (P.xyz / w).\n"
        "At w = 0 exactly it is directional: distance attenuation stops, so with Kl or Kq > 0\n"
        "the picture jumps (GL's definition is discontinuous there)")
    if changed:
        light = _replace(light, position=(x, y, z, float(w_new)))
    for name, label in (("ambient", "light Ka"), ("diffuse", "light Kd"),
                        ("specular", "light Ks")):
        changed, value = color4(label, getattr(light, name), field_doc(Light, name))
        if changed:
            light = _replace(light, **{name: value})
    scene.lights[i] = light


def material_page(state: AppState) -> None:
    """glMaterial, front and back edited separately; the presets."""
    scene = state.scene
    imgui.text("Edit:")
    imgui.same_line()
    side = state.material_side
    if imgui.radio_button("front (GL_FRONT)", side == "material"):
        side = "material"
    imgui.same_line()
    if imgui.radio_button("back (GL_BACK)", side == "back_material"):
        side = "back_material"
    tip("The back material shows only with two-sided lighting (light model page)")
    state.material_side = side
    m: Material = getattr(scene, side)
    current = m.matching_preset()
    preview = current.replace("_", " ") if current else "(custom)"
    if imgui.begin_combo("preset", preview, imgui.ComboFlags_.height_large):
        for name, p in presets().items():
            selected, _ = imgui.selectable(f"{p.label}##{name}", name == current)
            if selected:
                m = Material.from_preset(name)
            if imgui.is_item_hovered():
                imgui.set_tooltip(f"{p.label}: Ka {p.ambient[:3]}, Kd {p.diffuse[:3]}, "
                                  f"Ks {p.specular[:3]}, Se {p.shininess:g} ({p.source})")
        imgui.end_combo()
    tip("The lecture's material table: sets Ka, Kd, Ks, Se and zeroes Ke, as the tutor")
    for name, label in (("ambient", "Ka"), ("diffuse", "Kd"), ("specular", "Ks"),
                        ("emission", "Ke")):
        changed, value = color4(label, getattr(m, name), field_doc(Material, name))
        if changed:
            m = _replace(m, **{name: value})
    changed, se = imgui.slider_float("Se (shininess)", float(m.shininess), 0.0, 128.0, "%.2f")
    remember(state, "panel.shininess", frame_only=True)
    tip(field_doc(Material, "shininess") + "; 0 gives pow(0, 0) = 1: specular everywhere lit")
    if changed:
        m = _replace(m, shininess=float(se))
    setattr(scene, side, m)


def spot_page(state: AppState) -> None:
    """Spot direction, exponent and cutoff; attenuation."""
    i = light_selector(state)
    if i is None:
        return
    light = state.scene.lights[i]
    changed, d = imgui.drag_float3("spot direction", _vec(light.spot_direction), 0.01, -1.0,
                                   1.0, "%.2f")
    tip(field_doc(Light, "spot_direction") + " (transforms with the light's space)")
    if changed:
        light = _replace(light, spot_direction=tuple(map(float, d)))
    changed, e = imgui.slider_float("spot exponent", float(light.spot_exponent), 0.0, 128.0,
                                    "%.1f")
    tip(field_doc(Light, "spot_exponent"))
    if changed:
        light = _replace(light, spot_exponent=float(e))
    is_spot = light.spot_cutoff != 180.0
    changed, is_spot = imgui.checkbox("spot", is_spot)
    tip("A cone (cutoff 0..90) or not a spot (cutoff 180)")
    if changed:
        light = _replace(light, spot_cutoff=45.0 if is_spot else 180.0)
    imgui.same_line()
    imgui.begin_disabled(not is_spot)
    imgui.set_next_item_width(-1)
    changed, c = imgui.slider_float("##cutoff", min(float(light.spot_cutoff), 90.0), 0.0, 90.0,
                                    "cutoff %.1f deg")
    tip(field_doc(Light, "spot_cutoff"))
    if changed and is_spot:
        light = _replace(light, spot_cutoff=float(c))
    imgui.end_disabled()
    imgui.separator_text("attenuation 1 / (Kc + Kl d + Kq d^2)")
    k = list(light.attenuation)
    for n, label in enumerate(("Kc constant", "Kl linear", "Kq quadratic")):
        changed, v = imgui.slider_float(label, float(k[n]), 0.0, 5.0, "%.3f")
        tip("Attenuation coefficient (positional lights only; ctrl+click to type a value)")
        if changed:
            k[n] = max(0.0, float(v))
    if tuple(k) != light.attenuation:
        light = _replace(light, attenuation=tuple(k))
    if light.is_directional:
        imgui.text_colored(imgui.ImVec4(0.8, 0.8, 0.5, 1), "w = 0: attenuation does not apply")
    state.scene.lights[i] = light


def lmodel_page(state: AppState) -> None:
    """The light model page: glLightModel."""
    lm = state.scene.light_model
    changed, ka = color4("global ambient", lm.ambient, field_doc(LightModel, "ambient"))
    if changed:
        lm = _replace(lm, ambient=ka)
    changed, local = imgui.checkbox("GL_LIGHT_MODEL_LOCAL_VIEWER", lm.local_viewer)
    tip(field_doc(LightModel, "local_viewer"))
    if changed:
        lm = _replace(lm, local_viewer=local)
    changed, two = imgui.checkbox("GL_LIGHT_MODEL_TWO_SIDE", lm.two_side)
    tip(field_doc(LightModel, "two_side"))
    if changed:
        lm = _replace(lm, two_side=two)
    state.scene.light_model = lm


def shading_page(state: AppState, open_mesh: Callable[[], None], info: str) -> None:
    """Shading and specular model, the model and its normals, the world view."""
    scene = state.scene
    sh: Shading = scene.shading
    changed, k = imgui.combo("shading", SHADING_MODES.index(sh.mode), list(SHADING_MODES))
    tip(field_doc(Shading, "mode"))
    if changed:
        sh = _replace(sh, mode=SHADING_MODES[k])
    changed, k = imgui.combo("specular", SPECULAR_MODELS.index(sh.specular),
                             list(SPECULAR_MODELS))
    tip(field_doc(Shading, "specular"))
    if changed:
        sh = _replace(sh, specular=SPECULAR_MODELS[k])
    changed, bg = imgui.color_edit3("background", _vec(sh.background))
    tip(field_doc(Shading, "background"))
    if changed:
        sh = _replace(sh, background=tuple(map(float, bg)))
    if sh.mode == "toon":
        changed, th = imgui.slider_float3("toon thresholds", _vec(sh.toon_thresholds), 0.0, 1.0)
        tip(field_doc(Shading, "toon_thresholds"))
        if changed:
            sh = _replace(sh, toon_thresholds=tuple(sorted(map(float, th), reverse=True)))
        colors = list(sh.toon_colors)
        for n in range(4):
            changed, c = imgui.color_edit3(f"band {n}", _vec(colors[n]))
            if changed:
                colors[n] = tuple(map(float, c))
        sh = _replace(sh, toon_colors=tuple(colors))
    scene.shading = sh

    imgui.separator_text("model")
    model: Model = scene.model
    label = Path(model.path).name if model.path else model.shape
    if imgui.begin_combo("model", label):
        for shape in SHAPES:
            if imgui.selectable(shape, model.path is None and shape == model.shape)[0]:
                model = Model(shape=shape, orientation=model.orientation,
                              vertex_colors=model.vertex_colors)
        if imgui.selectable("open file...", False)[0]:
            open_mesh()
        imgui.end_combo()
    tip("A built-in shape, or a mesh file (OBJ, STL, PLY, OFF, GLB)")
    if model.path is None:
        info_shape = SHAPES[model.shape]
        tess = list(model.tessellation_or_default(scene.shading.mode))
        for n, name in enumerate(info_shape.params):
            hi = min(info_shape.high[n], 256)
            changed, v = imgui.slider_int(name, tess[n], info_shape.low[n], hi)
            tip("Tessellation: more vertices show per-vertex lighting (Gouraud) better")
            if changed:
                tess[n] = v
        if tuple(tess) != model.tessellation_or_default(scene.shading.mode):
            model = _replace(model, tessellation=tuple(tess))
    modes = SHAPE_MESH_NORMALS if model.path is None else FILE_MESH_NORMALS
    current = model.normals if model.normals in modes else "auto"
    changed, k = imgui.combo("normals", modes.index(current), list(modes))
    tip(field_doc(Model, "normals"))
    if changed:
        model = _replace(model, normals=modes[k])
    changed, vc = imgui.checkbox("mesh colours (GL_COLOR_MATERIAL)", model.vertex_colors)
    tip(field_doc(Model, "vertex_colors"))
    if changed:
        model = _replace(model, vertex_colors=vc)
    if imgui.button("reset rotation"):
        model = _replace(model, orientation=(1.0, 0.0, 0.0, 0.0))
    tip("Drag in the screen view to rotate the model; this undoes it")
    scene.model = model
    wv: WorldView = scene.world_view
    changed, show = imgui.checkbox("show the model in the world view", wv.show_model)
    tip(field_doc(WorldView, "show_model"))
    if changed:
        scene.world_view = _replace(wv, show_model=show)
    imgui.text_wrapped(info)


def camera_page(state: AppState) -> None:
    """The camera page: gluLookAt / gluPerspective, and the world view's camera."""
    scene = state.scene
    cam: Camera = scene.camera
    for name in ("eye", "center", "up"):
        changed, v = imgui.drag_float3(name, _vec(getattr(cam, name)), 0.01, -10.0, 10.0,
                                       "%.2f")
        tip(field_doc(Camera, name))
        if changed:
            cam = _replace(cam, **{name: tuple(map(float, v))})
    changed, f = imgui.slider_float("fovy", float(cam.fovy), 5.0, 170.0, "%.1f deg")
    tip(field_doc(Camera, "fovy"))
    if changed:
        cam = _replace(cam, fovy=float(f))
    changed, nf = imgui.drag_float2("near, far", [cam.near, cam.far], 0.01, 0.01, 100.0, "%.2f")
    tip("gluPerspective near and far clipping planes (far > near > 0)")
    if changed:
        cam = _replace(cam, near=float(nf[0]), far=float(nf[1]))
    scene.camera = cam
    wv = scene.world_view
    imgui.separator_text("world view (drag to orbit, wheel to zoom)")
    changed, d = imgui.slider_float("distance", float(wv.distance), 0.5, 50.0, "%.2f")
    if changed:
        wv = _replace(wv, distance=float(d))
    changed, yp = imgui.slider_float2("yaw, pitch", [wv.yaw, wv.pitch], -180.0, 180.0, "%.0f")
    if changed:
        wv = _replace(wv, yaw=float(yp[0]), pitch=max(-89.0, min(89.0, float(yp[1]))))
    scene.world_view = wv


def draw_panel(state: AppState, open_mesh: Callable[[], None], file_buttons: Callable[[], None],
               info: str) -> None:
    """The whole panel: tabs as the tutor's pages, then ours; refuses invalid edits."""
    before = state.scene.copy()
    if imgui.begin_tab_bar("pages", imgui.TabBarFlags_.fitting_policy_shrink):
        for title, page in (("Light", light_page), (PAGE_TITLES["material"], material_page),
                            ("Spot", spot_page), ("Model", lmodel_page)):
            flags = imgui.TabItemFlags_.set_selected if state.select_tab == title else 0
            opened, _ = imgui.begin_tab_item(title, None, flags)
            remember(state, f"tab.{title}")
            if imgui.is_item_hovered():
                imgui.set_tooltip({"Light": "glLight: position, w, colours",
                                   "Material": "glMaterial: Ka, Kd, Ks, Ke, Se (m)",
                                   "Spot": "Spotlight & attenuation (s)",
                                   "Model": "glLightModel (l)"}[title])
            if opened:
                page(state)
                if state.demo == "material" and page is not light_page:
                    state.page = {material_page: "material", spot_page: "spot",
                                  lmodel_page: "lmodel"}[page]
                imgui.end_tab_item()
        opened, _ = imgui.begin_tab_item("Shading")
        remember(state, "tab.Shading")
        if opened:
            shading_page(state, open_mesh, info)
            imgui.end_tab_item()
        opened, _ = imgui.begin_tab_item("Camera")
        if opened:
            camera_page(state)
            imgui.end_tab_item()
        opened, _ = imgui.begin_tab_item("File")
        if opened:
            file_buttons()
            imgui.end_tab_item()
        imgui.end_tab_bar()
    state.select_tab = None
    if state.scene != before:
        try:
            validate_scene(state.scene)
        except SceneError as e:
            state.scene = before
            state.message = str(e).replace("scene: ", "not allowed: ", 1)
        else:
            state.changed()
