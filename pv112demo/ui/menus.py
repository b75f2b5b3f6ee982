"""Menus shared by several places of the window: models and compare (views' and panel's)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from imgui_bundle import imgui

from pv112demo.compare import PRESETS, parse_compare
from pv112demo.i18n import N_, _
from pv112demo.meshes import WEIGHTING_VERTEX
from pv112demo.scene import SHAPES, Model
from pv112demo.ui.state import AppState

#: The built-in shapes as the menus call them (the files' words are the keys).
SHAPE_LABELS = {"torus": N_("torus"), "sphere": N_("sphere"), "icosphere": N_("icosphere"),
                "cube": N_("cube"), "plane": N_("plane"), "cylinder": N_("cylinder"),
                "cone": N_("cone"), "teapot": N_("teapot"), "soccer": N_("soccer ball"),
                "prism": N_("prism")}


def shape_label(shape: str) -> str:
    """A built-in shape's name, translated."""
    return _(SHAPE_LABELS.get(shape, shape))


def _menu_item(label: str, selected: bool) -> bool:
    return imgui.menu_item(label, "", selected)[0]


def _selectable(label: str, selected: bool) -> bool:
    return imgui.selectable(label, selected)[0]


def models_menu_items(state: AppState, open_mesh: Callable[[], None],
                      widget: Callable = imgui.menu_item) -> None:
    """The built-in shapes and "open file...", as menu items or (``imgui.selectable``) in a combo.

    Choosing a shape keeps the model's transform and drawn normals (:func:`shape_model`).
    """
    item = _selectable if widget is imgui.selectable else _menu_item
    model = state.scene.model
    for shape in SHAPES:
        if item(f"{shape_label(shape)}##{shape}", model.path is None and model.shape == shape):
            state.scene.model = shape_model(model, shape)
            state.changed()
    if item(_("open file..."), False):
        open_mesh()


def shape_model(model: Model, shape: str) -> Model:
    """``model`` with another built-in shape: its transform and drawn normals kept.

    Its exact surface too, where the new shape has one. The tessellation and normals start
    at the shape's defaults; the prism starts with the lecture's averaged normals and its fan
    corner picked, as it is there to show weighting.
    """
    new = dataclasses.replace(model, shape=shape, path=None, normals="auto", tessellation=None,
                              picked_vertex=-1,
                              surface=model.surface if SHAPES[shape].exact else None)
    if shape == "prism":
        new = dataclasses.replace(new, normals="average", picked_vertex=WEIGHTING_VERTEX)
    return new


def compare_menu_items(state: AppState) -> None:
    """The lecture's comparisons (compare.PRESETS), and stopping the one shown."""
    for label, text in PRESETS.items():
        compare = state.comparison.compare
        current = compare is not None and compare == parse_compare(text)
        if imgui.menu_item(_(label), "", current)[0]:
            state.comparison.start(state, text)
    if state.comparison.compare is not None and imgui.menu_item(_("stop comparing"), "",
                                                                False)[0]:
        state.comparison.set(state, None)
