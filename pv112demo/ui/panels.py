"""The panel of sliders and colour editors, grouped as the tutor's pages, plus what we add.

Plain functions that take the state. Each widget names its value by field path
(:mod:`pv112demo.fields`): its range, step and tooltip come from the scene field, and a change
is written back by path (the imgui_bundle idiom ``changed, v = imgui.slider_float(...)``). A
change that would make the scene invalid (say, the eye moved onto the center) is refused and
said in the status line; nothing else here checks ranges, the widgets' ranges do.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from imgui_bundle import imgui

from pv112demo import fields
from pv112demo.compare import COMPONENTS, PRESETS, parse_compare
from pv112demo.gpu.normal_overlay import FACE_COLOR, RIGHT_FAINT, VERTEX_COLOR, WEIGHTING_COLORS
from pv112demo.materials import presets
from pv112demo.meshes import MeshError, mesh_for_model
from pv112demo.scene import (
    FILE_NORMAL_MODES,
    NORMAL_MATRICES,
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
from pv112demo.ui import keys
from pv112demo.ui.commands import PAGE_TITLES
from pv112demo.ui.explain_panel import term_switches
from pv112demo.ui.files import FileActions
from pv112demo.ui.layout import Rect
from pv112demo.ui.menus import models_menu_items, shape_model
from pv112demo.ui.state import UI_SCALE_RANGE, AppState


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


# --- widgets bound to a field path ------------------------------------------------------------
# Each reads the value, its range and its tooltip from the scene field (pv112demo.fields) and
# writes a change straight back by path; draw_panel validates the whole scene afterwards.


def _floats(value: Sequence[Any]) -> list[float]:
    return [float(x) for x in value]


def slider(state: AppState, path: str, label: str, note: str = "",
           value: float | None = None) -> bool:
    """A slider over the field's slider range; ``value`` shown instead of the field's own."""
    fi = fields.info(path)
    s = fi.slider
    shown = float(fields.get(state.scene, path)) if value is None else value
    changed, v = imgui.slider_float(label, shown, s.low, s.high, s.format)
    tip(fi.doc + note)
    if changed:
        fields.assign(state.scene, path, float(v))
    return changed


def drag3(state: AppState, path: str, label: str, note: str = "") -> bool:
    """Three numbers dragged together (the first three of a longer vector keep the rest)."""
    fi = fields.info(f"{path}[0]")
    s = fi.slider
    value = fields.get(state.scene, path)
    changed, v = imgui.drag_float3(label, _floats(value[:3]), s.step, s.low, s.high, s.format)
    tip(fi.doc + note)
    if changed:
        fields.assign(state.scene, path, (*_floats(v), *value[3:]))
    return changed


def color(state: AppState, path: str, label: str) -> bool:
    """An RGB or RGBA editor."""
    value = fields.get(state.scene, path)
    edit = imgui.color_edit4 if len(value) == 4 else imgui.color_edit3
    changed, v = edit(label, _floats(value), imgui.ColorEditFlags_.float)
    tip(fields.info(path).doc)
    if changed:
        fields.assign(state.scene, path, tuple(_floats(v)))
    return changed


def checkbox(state: AppState, path: str, label: str) -> bool:
    """A flag."""
    changed, on = imgui.checkbox(label, bool(fields.get(state.scene, path)))
    tip(fields.info(path).doc)
    if changed:
        fields.assign(state.scene, path, on)
    return changed


def combo(state: AppState, path: str, label: str, options: Sequence[str]) -> bool:
    """One of a few strings."""
    current = fields.get(state.scene, path)
    changed, k = imgui.combo(label, options.index(current) if current in options else 0,
                             list(options))
    tip(fields.info(path).doc)
    if changed:
        fields.assign(state.scene, path, options[k])
    return changed


def surface_combo(state: AppState) -> bool:
    """The model's surface: left to the default (which it names), the mesh, or exact."""
    model = state.scene.model
    values: list[str | None] = [None, *SURFACES]
    labels = [f"default ({model.surface_in(state.scene.shading.mode)})", *SURFACES]
    changed, k = imgui.combo("surface", values.index(model.surface), labels)
    tip(fields.info("model.surface").doc)
    if changed:
        fields.assign(state.scene, "model.surface", values[k])
    return changed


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
    light = f"lights[{i}]"
    checkbox(state, f"{light}.enabled", "enabled")
    imgui.same_line()
    eye = state.scene.lights[i].space == "eye"
    changed, eye = imgui.checkbox("eye space (before gluLookAt)", eye)
    tip(fields.info(f"{light}.space").doc)
    if changed:
        fields.assign(state.scene, f"{light}.space", "eye" if eye else "world")
    drag3(state, f"{light}.position", "position xyz",
          " (drag; ctrl+click to type). With w = 0, x y z are a direction")
    w = state.scene.lights[i].position[3]
    changed, positional = imgui.checkbox("positional (w = 1)", w != 0.0)
    tip("The tutors' 0/1 toggle: w = 0 a directional light (the sun), w = 1 a point light")
    if changed:
        fields.assign(state.scene, f"{light}.position[3]", 1.0 if positional else 0.0)
    imgui.same_line()
    imgui.set_next_item_width(-1)
    slider(state, f"{light}.position[3]", "##w",
           "\nw as a continuous value: the light moves out along its ray as w -> 0 (P.xyz / w)."
           "\nAt w = 0 exactly it is directional: distance attenuation stops, so with Kl or "
           "Kq > 0\nthe picture jumps (GL's definition is discontinuous there)")
    for name, label in (("ambient", "light Ka"), ("diffuse", "light Kd"),
                        ("specular", "light Ks")):
        color(state, f"{light}.{name}", label)


def material_page(state: AppState) -> None:
    """glMaterial, front and back edited separately; the presets."""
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
    m: Material = getattr(state.scene, side)
    current = m.matching_preset()
    preview = current.replace("_", " ") if current else "(custom)"
    if imgui.begin_combo("preset", preview, imgui.ComboFlags_.height_large):
        for name, p in presets().items():
            selected, _ = imgui.selectable(f"{p.label}##{name}", name == current)
            if selected:
                setattr(state.scene, side, Material.from_preset(name))
            if imgui.is_item_hovered():
                imgui.set_tooltip(f"{p.label}: Ka {p.ambient[:3]}, Kd {p.diffuse[:3]}, "
                                  f"Ks {p.specular[:3]}, Se {p.shininess:g} ({p.source})")
        imgui.end_combo()
    tip("The lecture's material table: sets Ka, Kd, Ks, Se and zeroes Ke, as the tutor")
    for name, label in (("ambient", "Ka"), ("diffuse", "Kd"), ("specular", "Ks"),
                        ("emission", "Ke")):
        color(state, f"{side}.{name}", label)
    slider(state, f"{side}.shininess", "Se (shininess)",
           "; 0 gives pow(0, 0) = 1: specular everywhere lit")
    remember(state, "panel.shininess", frame_only=True)


def spot_page(state: AppState) -> None:
    """Spot direction, exponent and cutoff; attenuation."""
    i = light_selector(state)
    if i is None:
        return
    light = f"lights[{i}]"
    drag3(state, f"{light}.spot_direction", "spot direction",
          " (transforms with the light's space)")
    slider(state, f"{light}.spot_exponent", "spot exponent")
    is_spot = state.scene.lights[i].is_spot
    changed, is_spot = imgui.checkbox("spot", is_spot)
    tip("A cone (cutoff 0..90) or not a spot (cutoff 180)")
    if changed:
        fields.assign(state.scene, f"{light}.spot_cutoff", 45.0 if is_spot else 180.0)
    imgui.same_line()
    imgui.begin_disabled(not is_spot)
    imgui.set_next_item_width(-1)
    cutoff = fields.info(f"{light}.spot_cutoff").slider
    if is_spot:
        slider(state, f"{light}.spot_cutoff", "##cutoff")
    else:  # 180, shown at the top of the slider, not editable
        slider(state, f"{light}.spot_cutoff", "##cutoff", value=cutoff.high)
    imgui.end_disabled()
    imgui.separator_text("attenuation 1 / (Kc + Kl d + Kq d^2)")
    for n, label in enumerate(("Kc constant", "Kl linear", "Kq quadratic")):
        slider(state, f"{light}.attenuation[{n}]", label,
               " (positional lights only; ctrl+click to type a value)")
    if state.scene.lights[i].is_directional:
        imgui.text_colored(imgui.ImVec4(0.8, 0.8, 0.5, 1), "w = 0: attenuation does not apply")


def lmodel_page(state: AppState) -> None:
    """The light model page: glLightModel."""
    color(state, "light_model.ambient", "global ambient")
    checkbox(state, "light_model.local_viewer", "GL_LIGHT_MODEL_LOCAL_VIEWER")
    checkbox(state, "light_model.two_side", "GL_LIGHT_MODEL_TWO_SIDE")


def shading_page(state: AppState, open_mesh: Callable[[], None], info: str,
                 run: Callable[[str], None]) -> None:
    """Shading and specular model, the terms drawn, the model and its normals, the world view."""
    scene = state.scene
    combo(state, "shading.mode", "shading", SHADING_MODES)
    combo(state, "shading.specular", "specular", SPECULAR_MODELS)
    imgui.separator_text("terms of the equation (keys 1..5)")
    term_switches(state, run)
    if state.layout == "compare" and state.compare is COMPONENTS:
        if imgui.button("back to the tutor's views"):
            state.set_compare(None)
    elif imgui.button("components: ambient, diffuse, specular, sum"):
        state.set_compare(COMPONENTS)
    tip("Slide 6: four live screen views, each term alone and their sum")
    imgui.separator()
    color(state, "shading.background", "background")
    if scene.shading.mode == "toon":
        th = fields.info("shading.toon_thresholds")
        s = th.slider
        changed, v = imgui.slider_float3("toon thresholds", _floats(scene.shading.toon_thresholds),
                                         s.low, s.high, s.format)
        tip(th.doc)
        if changed:
            fields.assign(scene, "shading.toon_thresholds",
                          tuple(sorted(_floats(v), reverse=True)))
        for n in range(4):
            color(state, f"shading.toon_colors[{n}]", f"band {n}")

    imgui.separator_text("model")
    model = scene.model
    label = Path(model.path).name if model.path else model.shape
    if imgui.begin_combo("model", label):
        models_menu_items(state, open_mesh, imgui.selectable)
        imgui.end_combo()
    tip("A built-in shape, or a mesh file (OBJ, STL, PLY, OFF, GLB)")
    model = scene.model
    if model.path is None and SHAPES[model.shape].exact:
        surface_combo(state)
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
            fields.assign(scene, "model.tessellation", tuple(tess))
    combo(state, "model.normals", "normals",
          SHAPE_NORMAL_MODES if model.path is None else FILE_NORMAL_MODES)
    checkbox(state, "model.vertex_colors", "mesh colours (GL_COLOR_MATERIAL)")
    if imgui.button("reset rotation"):
        fields.assign(scene, "model.orientation", (1.0, 0.0, 0.0, 0.0))
    tip("Drag in the screen view to rotate the model; this undoes it")
    checkbox(state, "world_view.show_model", "show the model in the world view")
    imgui.text_wrapped(info)


def scale_drag(state: AppState) -> bool:
    """The three factors of glScalef; a drag through 0 skips it (0 flattens the model)."""
    fi = fields.info("model.scale[0]")
    s, least = fi.slider, fi.real.least
    old = state.scene.model.scale
    changed, v = imgui.drag_float3("scale", _floats(old), s.step, s.low, s.high, s.format)
    tip(fi.doc + " (ctrl+drag in the screen view; negative: a mirror)")
    if changed:
        # ImGui may land on 0 or near it: keep the old sign at the smallest allowed magnitude
        fields.assign(state.scene, "model.scale", tuple(
            float(x) if abs(x) >= least else math.copysign(least, o) for x, o in zip(v, old)))
    return changed


def normals_page(state: AppState, run: Callable[[str], None]) -> None:
    """The normals lab (slides 2-5), and any comparison side by side.

    The model transform, the normal matrix right or wrong, the normals drawn, weighting,
    flat or smooth.
    """
    scene = state.scene
    imgui.separator_text("model transform M = T R S")
    drag3(state, "model.translation", "translate", " (shift+drag in the screen view)")
    scale_drag(state)
    if imgui.button("reset transform"):
        for path, value in (("model.translation", (0.0, 0.0, 0.0)),
                            ("model.scale", (1.0, 1.0, 1.0)),
                            ("model.orientation", (1.0, 0.0, 0.0, 0.0))):
            fields.assign(scene, path, value)
    tip("No translation, rotation or scale: M = I")
    imgui.separator_text("normals (slides 2-5)")
    combo(state, "model.normal_matrix", "normal matrix", NORMAL_MATRICES)
    combo(state, "model.show_normals", f"draw ({keys.label('cycle_normals', state.demo)})",
          SHOW_NORMALS)
    slider(state, "model.normal_length", "length")
    flat = scene.shading.mode == "flat"
    if imgui.button(("smooth" if flat else "flat")
                    + f" ({keys.label('flat_smooth', state.demo)})"):
        run("flat_smooth")
    tip("One click between face normals (flat, slide 2) and vertex normals (smooth, slide 3)")
    imgui.same_line()
    if imgui.button(f"weighting: {scene.model.normals} "
                    f"({keys.label('cycle_weighting', state.demo)})"):
        run("cycle_weighting")
    tip("Vertex normals averaged (the lecture), area- or angle-weighted; see them differ on "
        "the prism")
    mesh_vertices = _vertex_count(state)
    changed, k = imgui.input_int("picked vertex", scene.model.picked_vertex)
    tip(fields.info("model.picked_vertex").doc + "; double-click a vertex in the screen view")
    if changed and mesh_vertices is not None:
        fields.assign(scene, "model.picked_vertex", min(max(k, -1), mesh_vertices - 1))
    if imgui.button("the prism's fan corner"):
        scene.model = shape_model(scene.model, "prism")
    tip("A low prism whose caps are fans from one corner: there the three weightings differ "
        "by 17 to 37 degrees")
    _legend()
    imgui.separator_text("compare side by side")
    compare_page(state)


def _vertex_count(state: AppState) -> int | None:
    try:
        return len(mesh_for_model(state.scene.model, state.scene.shading.mode).vertices)
    except MeshError:
        return None


def _legend() -> None:
    """The drawn normals' colours (gpu/normal_overlay.py), in words and in colour."""
    items = [("face", FACE_COLOR), ("vertex", VERTEX_COLOR), ("right (faint)", RIGHT_FAINT),
             *((w, WEIGHTING_COLORS[w]) for w in VERTEX_WEIGHTS)]
    for n, (label, rgba) in enumerate(items):
        if n:
            imgui.same_line()
        imgui.text_colored(imgui.ImVec4(*rgba[:3], 1.0), label)


def compare_page(state: AppState) -> None:
    """Start or stop a comparison: a preset of the lecture's, or any PATH=V1,V2 typed."""
    for label, text in PRESETS.items():
        if imgui.selectable(label, state.compare == parse_compare(text))[0]:
            state.start_compare(text)
        tip(text)
        remember(state, f"compare.{text}")
    imgui.set_next_item_width(-80 * state.ui_scale)
    _, state.compare_input = imgui.input_text_with_hint("##compare", "PATH=V1,V2,...",
                                                        state.compare_input)
    tip("Any scene value and its values, as in a scene file: material.shininess=8,64,128, "
        "lights[0].position[3]=0,1, model.scale=[1,1,1],[2,0.5,1]")
    imgui.same_line()
    if imgui.button("compare") and state.compare_input.strip():
        state.start_compare(state.compare_input.strip())
    if state.compare is not None and imgui.button("stop comparing"):
        state.set_compare(None)


def camera_page(state: AppState) -> None:
    """The camera page: gluLookAt / gluPerspective, and the world view's camera."""
    for name in ("eye", "center", "up"):
        drag3(state, f"camera.{name}", name)
    slider(state, "camera.fovy", "fovy")
    cam = state.scene.camera
    near = fields.info("camera.near").slider
    changed, nf = imgui.drag_float2("near, far", [cam.near, cam.far], near.step, near.low,
                                    near.high, near.format)
    tip("gluPerspective near and far clipping planes (far > near > 0)")
    if changed:
        fields.assign(state.scene, "camera.near", float(nf[0]))
        fields.assign(state.scene, "camera.far", float(nf[1]))
    imgui.separator_text("world view (drag to orbit, wheel to zoom)")
    slider(state, "world_view.distance", "distance")
    slider(state, "world_view.yaw", "yaw")
    slider(state, "world_view.pitch", "pitch")


def interface_page(state: AppState, run: Callable[[str], None]) -> None:
    """The UI scale, copying the code, reset, and the keys."""
    imgui.separator_text("interface")
    low, high = UI_SCALE_RANGE
    changed, scale = imgui.slider_float("UI scale", state.ui_scale, low, high, "%.2f")
    tip("Make everything bigger for a projector")
    if changed:
        state.ui_scale = round(float(scale), 2)
    if imgui.button("Copy the command window's code"):
        run("copy_code")
    if imgui.button(f"Reset ({keys.label('reset', state.demo)})"):
        run("reset")
    imgui.text_wrapped(keys.help_text(state.demo) + " Drag the green numbers up and down; "
                       "double-click one to type it.")


def draw_panel(state: AppState, files: FileActions, run: Callable[[str], None],
               info: str) -> None:
    """The whole panel: tabs as the tutor's pages, then ours; refuses invalid edits.

    Args:
        state: The app state.
        files: The window's file actions (the File tab, "open file..." for meshes).
        run: Runs one of the window's actions by name (see :mod:`pv112demo.ui.keys`).
        info: What the renderer is doing, for the shading page.
    """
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
            shading_page(state, files.ask_mesh, info, run)
            imgui.end_tab_item()
        flags = imgui.TabItemFlags_.set_selected if state.select_tab == "Normals" else 0
        opened, _ = imgui.begin_tab_item("Normals", None, flags)
        remember(state, "tab.Normals")
        if opened:
            normals_page(state, run)
            imgui.end_tab_item()
        opened, _ = imgui.begin_tab_item("Camera")
        if opened:
            camera_page(state)
            imgui.end_tab_item()
        opened, _ = imgui.begin_tab_item("File")
        if opened:
            files.buttons()
            interface_page(state, run)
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
