"""Back faces culled only where no pixel can change: a closed outward mesh, wholly in view."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pv112demo.gpu import renderer as renderer_module
from pv112demo.gpu.renderer import GpuMesh, closed_outwards
from pv112demo.gpu.views import RenderTarget, render_screen_view, screen_camera
from pv112demo.meshes import mesh_for_model
from pv112demo.resources import SCENES_DIR
from pv112demo.scene import Camera, Model, load_scene
from pv112demo.transforms import model_matrix

CLOSED = ("torus", "sphere", "icosphere", "cube", "cylinder", "cone", "soccer", "prism")
OPEN = ("plane", "teapot")


@pytest.mark.parametrize("shape", CLOSED + OPEN)
def test_closed_outwards_knows_the_shapes(shape):
    mesh = mesh_for_model(Model(shape=shape), "gouraud")
    flat = mesh.unindexed()  # split at every corner (flat shading): still the same surface
    assert closed_outwards(mesh.vertices, mesh.faces) == (shape in CLOSED)
    assert closed_outwards(flat.vertices, flat.faces) == (shape in CLOSED)
    # wound the other way round the faces point in: never culled
    assert not closed_outwards(mesh.vertices, mesh.faces[:, ::-1])


def test_closed_outwards_refuses_holes_and_flipped_faces():
    mesh = mesh_for_model(Model(shape="cube"), "gouraud")
    assert closed_outwards(mesh.vertices, mesh.faces)
    assert not closed_outwards(mesh.vertices, mesh.faces[1:])  # a hole
    flipped = mesh.faces.copy()
    flipped[0] = flipped[0][::-1]
    assert not closed_outwards(mesh.vertices, flipped)
    assert not closed_outwards(mesh.vertices[:0], mesh.faces[:0])


def _draw(headless, scene, size, cull: bool, monkeypatch) -> np.ndarray:
    if not cull:
        monkeypatch.setattr(GpuMesh, "hides_back_faces", lambda self, m: False)
    target = RenderTarget(headless.ctx, size)
    try:
        render_screen_view(headless.renderer, scene, target)
        return target.read()
    finally:
        target.release()
        monkeypatch.undo()


@pytest.mark.gl
@pytest.mark.parametrize("shape", CLOSED)
@pytest.mark.parametrize("mode", ["gouraud", "phong", "flat", "gbuffer"])
def test_culling_changes_no_pixel(headless, monkeypatch, shape, mode):
    scene = load_scene(SCENES_DIR / "light_material.toml")
    scene.model = Model(shape=shape, surface="mesh",
                        orientation=(0.9659258, 0.2588190, 0.0, 0.0), scale=(1.0, -0.8, 1.2))
    scene.light_model = dataclasses.replace(scene.light_model, two_side=True)
    draw_mode = mode if mode != "gbuffer" else "gouraud"
    scene.shading = dataclasses.replace(scene.shading, mode=draw_mode)
    size = (160, 120)
    gm = headless.renderer.gpu_mesh(scene, flat=mode == "flat")
    view, proj = screen_camera(scene, size[0] / size[1])
    assert gm.hides_back_faces(proj @ view @ model_matrix(scene.model))  # it is culled
    if mode == "gbuffer":
        target = RenderTarget(headless.ctx, size, color_format="f4", attachments=3)
        render_screen_view(headless.renderer, scene, target, mode="gbuffer")
        culled = target.read(0)
        monkeypatch.setattr(GpuMesh, "hides_back_faces", lambda self, m: False)
        render_screen_view(headless.renderer, scene, target, mode="gbuffer")
        whole = target.read(0)
        target.release()
    else:
        culled = _draw(headless, scene, size, True, monkeypatch)
        whole = _draw(headless, scene, size, False, monkeypatch)
    assert np.array_equal(culled, whole)


@pytest.mark.gl
def test_no_culling_with_the_eye_inside_or_the_near_plane_cutting(headless, monkeypatch):
    scene = load_scene(SCENES_DIR / "light_material.toml")
    scene.model = Model(shape="sphere", surface="mesh")
    gm = headless.renderer.gpu_mesh(scene)
    m = model_matrix(scene.model)
    for eye, near in (((0.0, 0.0, 0.3), 0.1),     # inside the sphere
                      ((0.0, 0.0, 1.6), 0.8),     # outside, but the near plane cuts it
                      ((0.0, 0.0, 3.0), 0.5)):    # outside and whole: culled
        scene.camera = Camera(eye=eye, center=(0.0, 0.0, -5.0), near=near, far=20.0)
        view, proj = screen_camera(scene, 1.0)
        culled = gm.hides_back_faces(proj @ view @ m)
        assert culled == (eye[2] == 3.0), eye
        # and the picture is GL's: the inside seen from the inside, the cut open
        picture = _draw(headless, scene, (96, 96), True, monkeypatch)
        assert np.array_equal(picture, _draw(headless, scene, (96, 96), False, monkeypatch))
    assert renderer_module.closed_outwards is closed_outwards
