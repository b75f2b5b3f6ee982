"""Menus shared by several places of the window (one models menu: views' and panel's)."""

from __future__ import annotations

from collections.abc import Callable

from imgui_bundle import imgui

from pv112demo.scene import SHAPES, Model
from pv112demo.ui.state import AppState


def _menu_item(label: str, selected: bool) -> bool:
    return imgui.menu_item(label, "", selected)[0]


def _selectable(label: str, selected: bool) -> bool:
    return imgui.selectable(label, selected)[0]


def models_menu_items(state: AppState, open_mesh: Callable[[], None],
                      widget: Callable = imgui.menu_item) -> None:
    """The built-in shapes and "open file...", as menu items or (``imgui.selectable``) in a combo.

    Choosing a shape keeps the model's rotation, its mesh-colour switch and (where the new
    shape has one) its exact surface.
    """
    item = _selectable if widget is imgui.selectable else _menu_item
    model = state.scene.model
    for shape in SHAPES:
        if item(shape, model.path is None and model.shape == shape):
            state.scene.model = Model(shape=shape, orientation=model.orientation,
                                      vertex_colors=model.vertex_colors,
                                      surface=model.surface if SHAPES[shape].exact else None)
            state.changed()
    if item("open file...", False):
        open_mesh()
