"""The comparison helpers themselves: a step loosens one light's term, at its points only."""

from __future__ import annotations

import numpy as np
import pytest
from gpucheck import check

from pv112demo.gpu.check import GBuffer, allowed_colours, compare_image, compare_values
from pv112demo.scene import Light, LightModel, Material, Scene
from pv112demo.shading import shade

BLACK = (0.0, 0.0, 0.0, 1.0)


def two_lights() -> Scene:
    """Light 0 grazes the point (n.L = 1e-5: on its specular step), light 1 shines on it."""
    grazing = Light(position=(1.0, 0.0, 1e-5, 0.0), diffuse=BLACK)
    straight = Light(position=(0.0, 0.0, 1.0, 0.0), diffuse=(0.5, 0.5, 0.5, 1.0),
                     specular=BLACK)
    return Scene(light_model=LightModel(ambient=BLACK), lights=[grazing, straight],
                 material=Material(BLACK, (0.6, 0.6, 0.6, 1.0), (1.0, 1.0, 1.0, 1.0), BLACK,
                                   1.0))


def test_a_step_loosens_only_the_term_of_its_own_light():
    scene = two_lights()
    points, normals = np.zeros((2, 3)), np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8]])
    lit = shade(scene, points, normals)
    allowed = allowed_colours(scene, lit)
    spec0 = lit.specular[0, 0, 0]
    assert lit.n_dot_l[0, 0] == pytest.approx(1e-5) and spec0 > 0.5
    assert list(allowed.loosened) == [True, False]
    # at the grazing point light 0's specular may be anything from 0 to its "on" value ...
    assert allowed.low[0, :3] == pytest.approx(lit.unclamped[0] - spec0)
    assert allowed.high[0, :3] == pytest.approx(lit.color[0, :3])
    # ... and light 1's diffuse is still held: 0.3, less 0.01, is an error of 0.01
    got = allowed.low.copy()
    got[0, :3] -= 0.01
    assert allowed.error(got)[0] == pytest.approx(0.01)
    # the other point is on no step: exactly the core's colour, nothing else
    assert np.array_equal(allowed.low[1], lit.color[1])
    assert np.array_equal(allowed.high[1], lit.color[1])


def test_a_comparison_counts_what_it_compared_and_what_needed_loosening():
    scene = two_lights()
    points, normals = np.zeros((2, 3)), np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8]])
    lit = shade(scene, points, normals)
    off = lit.color.copy()
    # the GPU took the other side of light 0's step: its specular off
    off[0, :3] = np.clip(lit.unclamped[0] - lit.specular[0, 0], 0, 1)
    c, _ = compare_values(off, scene, lit, tolerance=1e-6)
    assert (c.compared, c.total, c.loosened) == (2, 2, 1) and c.max_error == 0.0
    check(c, min_share=1.0)
    c, _ = compare_values(off, scene, lit, tolerance=1e-6, total=100)  # 2 of 100 pixels
    with pytest.raises(AssertionError, match="compared too little"):
        check(c, min_share=0.05)
    off[1, :3] += 1e-3  # a point on no step, off by 1e-3
    c, _ = compare_values(off, scene, lit, tolerance=1e-6)
    with pytest.raises(AssertionError, match="tolerance"):
        check(c, min_share=1.0, loosened_share=0.5)


def test_a_picture_of_another_size_than_the_gbuffer_is_refused():
    covered = np.ones((4, 6), dtype=bool)
    gb = GBuffer(np.zeros((4, 6, 3)), np.ones((4, 6, 3)), covered, np.ones((4, 6, 4)),
                 covered)
    with pytest.raises(ValueError, match=r"\(4, 6, 3 or 4\)"):
        compare_image(Scene(), gb, np.zeros((6, 4, 3), np.uint8))
    # the right size: a picture of the reference passes, one off by 3/255 does not
    lit = shade(Scene(), gb.position[covered], gb.normal[covered])
    right = np.round(lit.color * 255).astype(np.uint8).reshape(4, 6, 4)
    c = compare_image(Scene(), gb, right)
    assert c.failures(min_share=1.0) == [] and c.errors.shape == (4, 6)
    off = compare_image(Scene(), gb, np.clip(right.astype(int) + 3, 0, 255))
    assert off.over == 24 and off.max_error == pytest.approx(3.0, abs=0.6)
    assert off.failures(min_share=1.0)


def _hemisphere(size: int = 16) -> GBuffer:
    """A G-buffer of a ``size`` x ``size`` patch of a sphere's front: every pixel covered."""
    u, v = np.meshgrid(np.linspace(-0.7, 0.7, size), np.linspace(-0.7, 0.7, size))
    normal = np.dstack([u, v, np.sqrt(1.0 - u**2 - v**2)])
    covered = np.ones((size, size), dtype=bool)
    return GBuffer(normal.copy(), normal, covered, np.ones((size, size, 4)), covered)


def test_a_picture_off_by_up_to_one_8_bit_step_is_refused():
    # A shader that truncates where GL rounds is off by up to one step (1/255): the tolerance
    # (0.6/255, PIXEL_TOLERANCE) refuses it; a tolerance of a whole step would let it pass.
    gb = _hemisphere()
    exact = shade(Scene(), gb.position[gb.covered], gb.normal[gb.covered]).color * 255.0
    truncated = np.floor(exact).astype(np.uint8).reshape(16, 16, 4)
    assert (exact - np.floor(exact)).max() > 0.9  # some pixel is nearly a whole step off
    c = compare_image(Scene(), gb, truncated)
    assert 0.9 < c.max_error < 1.0  # within one 8-bit step everywhere ...
    assert c.failures(min_share=1.0)  # ... and still refused
    rounded = np.round(exact).astype(np.uint8).reshape(16, 16, 4)
    assert compare_image(Scene(), gb, rounded).failures(min_share=1.0) == []


def test_a_comparison_of_no_pixel_at_all_fails_saying_so():
    # The grader asks for min_share=0 (a lab scene may cover little), so "0 of 0 pixels wrong"
    # must not pass: a model moved out of view is compared nowhere and proves nothing.
    gb = _hemisphere()
    right = np.round(shade(Scene(), gb.position[gb.covered], gb.normal[gb.covered]).color
                     * 255.0).astype(np.uint8).reshape(16, 16, 4)
    nowhere = compare_image(Scene(), gb, right, only=np.zeros((16, 16), dtype=bool))
    assert nowhere.compared == 0
    failures = nowhere.failures(min_share=0.0)
    assert len(failures) == 1 and failures[0].startswith("compared too little: 0 px compared")
    empty = GBuffer(gb.position, gb.normal, gb.front, gb.color, np.zeros((16, 16), dtype=bool))
    assert compare_image(Scene(), empty, right).failures(min_share=0.0)
    assert compare_image(Scene(), gb, right).failures(min_share=0.0) == []
