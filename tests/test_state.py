"""The app's actions on its one state object (no window needed)."""

from __future__ import annotations

import numpy as np
import pytest

from pv112demo.scene import MAX_LIGHTS, load_scene
from pv112demo.transforms import quaternion_matrix
from pv112demo.ui.commands import cells, command_text
from pv112demo.ui.state import ROTATE_DEGREES_PER_PIXEL, AppState


@pytest.fixture
def material():
    return AppState.create(load_scene("assets/scenes/light_material.toml"), "material")


@pytest.fixture
def position():
    return AppState.create(load_scene("assets/scenes/light_position.toml"), "position")


def test_reset_restores_the_start_up_scene(material):
    start = material.scene.copy()
    c = cells(material.scene, "material", "material")
    material.apply(c["material.diffuse[1]"], 0.9)
    material.set_page("spot")
    material.rotate_model(40, 10)
    assert material.scene != start
    material.reset()
    assert material.scene == start and material.page == "material"


def test_the_callers_scene_is_never_modified():
    scene = load_scene("assets/scenes/light_material.toml")
    state = AppState.create(scene, "material")
    state.rotate_model(10, 0)
    assert scene.model.orientation == (1.0, 0.0, 0.0, 0.0)


def test_swap_changes_the_space_not_the_numbers(position):
    before = position.scene.lights[0].position
    position.swap()
    assert position.scene.lights[0].space == "eye"
    assert position.scene.lights[0].position == before
    assert command_text(position.scene, "position").splitlines()[1].startswith("glLightfv")
    position.swap()
    assert position.scene.lights[0].space == "world"


def test_rotations_accumulate(material):
    material.rotate_model(90 / ROTATE_DEGREES_PER_PIXEL, 0)
    material.rotate_model(90 / ROTATE_DEGREES_PER_PIXEL, 0)
    # two quarter turns about the eye's up axis (y here) make a half turn
    m = quaternion_matrix(material.scene.model.orientation)
    assert m == pytest.approx(np.diag([-1.0, 1.0, -1.0]), abs=1e-9)


def test_orbit_and_zoom(material):
    wv = material.scene.world_view
    material.orbit(10, 1000)
    assert material.scene.world_view.pitch == 89.0
    assert material.scene.world_view.yaw == pytest.approx(wv.yaw + 4.0)
    material.zoom(1)
    assert material.scene.world_view.distance < wv.distance


def test_apply_clamps_and_refuses_a_camera_that_cannot_be(position):
    c = cells(position.scene, "position")
    assert position.apply(c["lights[0].position[0]"], 99.0)
    assert position.scene.lights[0].position[0] == 5.0  # the tutor's range
    # moving center onto the eye would make gluLookAt undefined
    assert position.apply(c["camera.center[2]"], 2.0) is False
    assert position.scene.camera.center == (0.0, 0.0, 0.0)
    assert "camera.center" in position.message


def test_lights_can_be_added_and_removed(material):
    for _ in range(MAX_LIGHTS + 2):
        material.add_light()
    assert len(material.scene.lights) == MAX_LIGHTS and "at most 8" in material.message
    material.remove_light(0)
    assert len(material.scene.lights) == MAX_LIGHTS - 1
    material.light_index = 99
    assert material.current_light() == MAX_LIGHTS - 2


def test_every_change_bumps_the_version(material):
    v = material.version
    material.orbit(1, 0)
    material.zoom(-1)
    material.rotate_model(1, 1)
    assert material.version == v + 3
    material.set_page("lmodel")  # the page is not the scene: no redraw of the views
    assert material.version == v + 3
