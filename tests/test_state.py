"""The app's actions on its one state object (no window needed)."""

from __future__ import annotations

import numpy as np
import pytest

from pv112demo.commands import cells, command_text
from pv112demo.scene import MAX_LIGHTS, load_scene
from pv112demo.transforms import quaternion_matrix
from pv112demo.ui import gestures
from pv112demo.ui.state import AppState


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
    gestures.rotate_model(material, 40, 10)
    assert material.scene != start
    material.reset()
    assert material.scene == start and material.page == "material"


def test_the_callers_scene_is_never_modified():
    scene = load_scene("assets/scenes/light_material.toml")
    state = AppState.create(scene, "material")
    gestures.rotate_model(state, 10, 0)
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
    gestures.rotate_model(material, 90 / gestures.ROTATE_DEGREES_PER_PIXEL, 0)
    gestures.rotate_model(material, 90 / gestures.ROTATE_DEGREES_PER_PIXEL, 0)
    # two quarter turns about the eye's up axis (y here) make a half turn
    m = quaternion_matrix(material.scene.model.orientation)
    assert m == pytest.approx(np.diag([-1.0, 1.0, -1.0]), abs=1e-9)


def test_orbit_and_zoom(material):
    wv = material.scene.world_view
    gestures.orbit(material, 10, 1000)
    assert material.scene.world_view.pitch == 89.0
    assert material.scene.world_view.yaw == pytest.approx(wv.yaw + 4.0)
    gestures.zoom(material, 1)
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
    gestures.orbit(material, 1, 0)
    gestures.zoom(material, -1)
    gestures.rotate_model(material, 1, 1)
    assert material.version == v + 3
    material.set_page("lmodel")  # the page is not the scene: no redraw of the views
    assert material.version == v + 3


# --- the normals lab ------------------------------------------------------------------------


def test_weighting_key_cycles_average_area_angle(material):
    assert material.scene.model.normals == "auto"
    seen = []
    for _ in range(4):
        material.cycle_weighting()
        seen.append(material.scene.model.normals)
    assert seen == ["average", "area", "angle", "average"]
    assert "plain average" in material.message


def test_normals_key_cycles_what_is_drawn(material):
    seen = []
    for _ in range(4):
        material.cycle_show_normals()
        seen.append(material.scene.model.show_normals)
    assert seen == ["face", "vertex", "both", "none"]


def test_flat_and_smooth_in_one_click_the_drawn_normals_following(material):
    material.scene.shading.mode = "phong"
    material.toggle_flat_smooth()
    assert (material.scene.shading.mode, material.scene.model.show_normals) == ("flat", "face")
    material.toggle_flat_smooth()
    assert (material.scene.shading.mode, material.scene.model.show_normals) == ("phong",
                                                                                "vertex")
    material.cycle_show_normals()  # vertex -> both: both stay
    material.toggle_flat_smooth()
    assert material.scene.model.show_normals == "both"


def test_screen_view_drags_rotate_move_and_scale(material):
    st = material
    gestures.drag_screen_view(st, 0, 0, 300)
    v = st.version
    gestures.drag_screen_view(st, 30, 0, 300, shift=True)  # move right in the eye's plane (x here)
    t = st.scene.model.translation
    assert t[0] > 0 and t[1] == pytest.approx(0.0) and st.scene.model.orientation[0] == 1.0
    # 300 pixels span the view's height at the centre's distance: 2 * 3 * tan(30 deg)
    assert t[0] == pytest.approx(30 * 2 * 3 * np.tan(np.radians(30)) / 300)
    gestures.drag_screen_view(st, 100, -50, 300, ctrl=True)  # wider and taller
    sx, sy, sz = st.scene.model.scale
    assert sx == pytest.approx(np.e) and sy == pytest.approx(np.exp(0.5)) and sz == 1.0
    gestures.drag_screen_view(st, 0, 10000, 300, ctrl=True, shift=True)  # z, far down: the smallest
    assert st.scene.model.scale[2] == 1e-3
    gestures.drag_screen_view(st, 10, 0, 300)
    assert st.scene.model.orientation != (1.0, 0.0, 0.0, 0.0)
    assert st.version == v + 4


def test_picking_draws_a_vertex_and_a_bad_compare_is_one_line(material):
    material.pick_vertex(5)
    assert material.scene.model.picked_vertex == 5 and "average red" in material.message
    material.pick_vertex(None)
    assert material.scene.model.picked_vertex == -1
    assert material.comparison.start(material, "model.normal_matrix=inverse_transpose,model")
    assert material.layout == "compare" and len(material.comparison.variants(material)) == 2
    assert not material.comparison.start(material, "model.normal_matrix=inverse,model")
    assert "\n" not in material.message and "allowed" in material.message
    # does not fit the torus
    assert not material.comparison.start(material, "model.tessellation=[3]")
    assert "does not fit" in material.message
    assert material.layout == "compare"  # a refused comparison leaves the shown one
