"""Reference screenshots of the views (small tolerance; ``pytest --regenerate`` rewrites them).

A reference is checked against a source independent of the renderer (``refcheck``: Mesa's
fixed-function pipeline, the float64 core, the gizmos' geometry) before ``--regenerate``
writes it and each time it is compared with, so a bug in the renderer cannot be baked into a
reference. On a mismatch the rendered image and a diff image (differences x8) are written to
``tests/failures/`` (git-ignored) so a person can look at them.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from refcheck import check_screen, check_world

from pv112demo.scene import load_scene

pytestmark = pytest.mark.gl

HERE = Path(__file__).parent
REFERENCE = HERE / "reference"
FAILURES = HERE / "failures"
ROOT = HERE.parent

#: Per-pixel tolerance (8-bit units), the share of pixels allowed beyond it and the most any
#: pixel may differ: other Mesa versions may round a few edge pixels differently; a real
#: change moves many, or moves a few by much. (On this machine a render equals its
#: reference exactly.)
TOLERANCE = 3
ALLOWED_OUTLIERS = 0.002
OUTLIER_CAP = 8

CASES = {
    "light_material": ROOT / "assets/scenes/light_material.toml",
    "light_position": ROOT / "assets/scenes/light_position.toml",
    "spot_plane": HERE / "data/spot_plane.toml",
    "eye_space_light": HERE / "data/eye_space_light.toml",
    "three_lights_teapot": HERE / "data/three_lights_teapot.toml",
    "toon_torus": HERE / "data/toon_torus.toml",
}


def compare_with_reference(image: np.ndarray, name: str, regenerate: bool,
                           verify: Callable[[np.ndarray], str]) -> str:
    """Compare an RGB(A) image with tests/reference/<name>.png (or rewrite it).

    ``verify`` checks a picture against an independent source (raising AssertionError): the
    new one before it is written, the committed one before it is compared with.

    Returns:
        What ``verify`` says it checked.
    """
    rgb = np.ascontiguousarray(image[..., :3])
    ref_path = REFERENCE / f"{name}.png"
    if regenerate or not ref_path.exists():
        try:
            said = verify(rgb)
        except AssertionError as e:
            pytest.fail(f"{name}: not written, it fails its independent check: {e}")
        REFERENCE.mkdir(exist_ok=True)
        Image.fromarray(rgb).save(ref_path)
        if not regenerate:
            pytest.fail(f"no reference {ref_path.name}: written now, check it and commit it")
        return said
    ref = np.asarray(Image.open(ref_path).convert("RGB"))
    try:
        said = verify(ref)
    except AssertionError as e:
        pytest.fail(f"the reference {ref_path.name} fails its independent check: {e}")
    if ref.shape != rgb.shape:
        pytest.fail(f"{name}: size {rgb.shape[1]}x{rgb.shape[0]}, reference "
                    f"{ref.shape[1]}x{ref.shape[0]} (regenerate with --regenerate)")
    diff = np.abs(rgb.astype(int) - ref.astype(int)).max(axis=2)
    outliers = float((diff > TOLERANCE).mean())
    if outliers > ALLOWED_OUTLIERS or diff.max() > OUTLIER_CAP:
        FAILURES.mkdir(exist_ok=True)
        Image.fromarray(rgb).save(FAILURES / f"{name}.png")
        Image.fromarray(np.clip(diff * 8, 0, 255).astype(np.uint8)).save(
            FAILURES / f"{name}.diff.png")
        pytest.fail(f"{name}: {outliers:.2%} of pixels differ by more than {TOLERANCE}/255 "
                    f"(at most {ALLOWED_OUTLIERS:.1%}), max {diff.max()} (at most "
                    f"{OUTLIER_CAP}); see tests/failures/{name}.png and .diff.png")
    return said


@pytest.mark.parametrize("view", ["screen", "world"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_reference_screenshot(headless, request, name, view):
    scene = load_scene(CASES[name])
    image = headless.render(scene, view, (256, 256))
    check = check_screen if view == "screen" else check_world
    compare_with_reference(image, f"{name}_{view}", request.config.getoption("--regenerate"),
                           lambda rgb: check(headless, scene, rgb))


def test_reference_comparison_catches_a_change(headless, monkeypatch, tmp_path):
    """The comparison is not vacuous: a moved light fails it."""
    scene = load_scene(CASES["light_material"])
    scene.lights[0].position = (2.0, 2.0, 2.0, 1.0)
    image = headless.render(scene, "screen", (256, 256))
    monkeypatch.setattr(sys.modules[__name__], "FAILURES", tmp_path)
    with pytest.raises(pytest.fail.Exception, match="differ by more than"):
        compare_with_reference(image, "light_material_screen", False, lambda rgb: "")
    assert (tmp_path / "light_material_screen.diff.png").exists()


def test_a_few_pixels_changed_by_much_fail_the_comparison(headless, monkeypatch, tmp_path):
    """Outliers are capped: 10 pixels (0.02%) off by 9/255 are a change, not rounding."""
    scene = load_scene(CASES["light_material"])
    image = headless.render(scene, "screen", (256, 256)).copy()
    image[128, 100:110, 0] = np.clip(image[128, 100:110, 0].astype(int) + 9, 0, 255)
    monkeypatch.setattr(sys.modules[__name__], "FAILURES", tmp_path)
    with pytest.raises(pytest.fail.Exception, match="max 9"):
        compare_with_reference(image, "light_material_screen", False, lambda rgb: "")


@pytest.mark.parametrize("view", ["screen", "world"])
def test_regenerating_refuses_a_picture_that_fails_its_check(headless, monkeypatch, tmp_path,
                                                             view):
    """--regenerate cannot bake a bug in: a wrong picture is not written."""
    scene = load_scene(CASES["spot_plane"])
    wrong = scene.copy()
    wrong.lights[0].spot_cutoff = 40.0  # what a bug drawing the cone too wide would show
    image = headless.render(wrong, view, (256, 256))
    monkeypatch.setattr(sys.modules[__name__], "REFERENCE", tmp_path)
    check = check_screen if view == "screen" else check_world
    with pytest.raises(pytest.fail.Exception, match="fails its independent check"):
        compare_with_reference(image, f"spot_plane_{view}", True,
                               lambda rgb: check(headless, scene, rgb))
    assert not (tmp_path / f"spot_plane_{view}.png").exists()


def test_the_soccer_ball_starts_shiny_like_the_tutors(headless):
    """Light Positioning at start-up against the tutor's screenshot (its screen view, 256 x 256,
    tests/data): over the ball the grey levels differ by at most 0.06 RMS (the matte ball of
    before, white 1.0 and no specular, differed by 0.10), and the white patches have a
    highlight: the brightest of them is brighter than diffuse alone can make it."""
    from pv112demo import fields

    tutor = np.asarray(Image.open(HERE / "data/tutor_lightposition_screen.png")
                       .convert("RGB")).astype(float).mean(axis=2) / 255
    scene = load_scene(ROOT / "assets/scenes/light_position.toml")
    # The tutor's field of view: the start-up scene widens it to 64 degrees so that our finer
    # ball is not cut at the top (its coarse one is inscribed in the same sphere); the look
    # (the shading) is compared in the tutor's framing.
    fields.assign(scene, "camera.fovy", 60.0)
    ours = headless.render(scene, "screen", (256, 256))[..., :3].astype(float).mean(axis=2) / 255
    flat = scene.copy()  # Ka alone, at full ambient: which patch is which
    fields.assign(flat, "shading.terms", ("global_ambient",))
    fields.assign(flat, "light_model.ambient", (1.0, 1.0, 1.0, 1.0))
    patch = headless.render(flat, "screen", (256, 256))[..., :3].astype(float).mean(axis=2) / 255
    white, black = patch > 0.5, (patch > 0.05) & (patch < 0.5)
    ball = (white & (tutor > 0.2)) | (black & (tutor < 0.35))
    assert np.sqrt(((ours - tutor)[ball] ** 2).mean()) < 0.06
    no_specular = scene.copy()
    fields.assign(no_specular, "shading.terms", ("emission", "global_ambient", "ambient",
                                                 "diffuse"))
    matte = headless.render(no_specular, "screen", (256, 256))[..., :3].astype(float)
    lit = headless.render(scene, "screen", (256, 256))[..., :3].astype(float)
    assert (lit - matte)[black].max() > 40  # a sheen on the black patches too
    assert (lit - matte)[white].max() > 25  # the white saturates sooner
