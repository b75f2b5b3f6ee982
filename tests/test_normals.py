"""Face and vertex normals, degenerate triangles, and the normal matrix (slides 2, 3, 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pv112demo.normals import (
    SingularMatrixError,
    corner_angles,
    face_normals,
    normal_matrix,
    relative_face_areas,
    transform_normals,
    vertex_normals,
)

# A unit square in z = 0 split into two triangles, plus a tilted triangle at vertex 1.
SQUARE = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])


def test_face_normal_is_the_normalized_cross_product_of_two_edges():
    v = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]])
    n, valid = face_normals(v, np.array([[0, 1, 2]]))
    expected = np.cross(v[1] - v[0], v[2] - v[0])
    assert valid[0]
    assert n[0] == pytest.approx(expected / np.linalg.norm(expected))
    # Winding decides the side: counter-clockwise seen from the front.
    flipped, _ = face_normals(v, np.array([[0, 2, 1]]))
    assert flipped[0] == pytest.approx(-n[0])


def test_vertex_normal_is_the_plain_average_of_face_normals():
    # Two faces at a right angle sharing an edge: the lecture's average is the bisector,
    # regardless of how big each face is.
    v = np.array([[0.0, 0, 0], [0, 1, 0], [10, 0, 0], [0, 0, 1]])
    f = np.array([[0, 2, 1], [0, 1, 3]])  # normals +z (a big face) and +x (a small one)
    n = vertex_normals(v, f, "average")
    assert n[0] == pytest.approx([math.sqrt(0.5), 0.0, math.sqrt(0.5)])
    assert n[2] == pytest.approx([0.0, 0.0, 1.0])


def test_area_and_angle_weighting_differ_from_the_average():
    # A fan of three faces around vertex 0: one big, two small and at other angles.
    v = np.array([[0.0, 0, 0], [4, 0, 0], [1, 4, 0], [0, 1, 1], [-1, -0.5, 0.3]])
    f = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4]])
    avg = vertex_normals(v, f, "average")[0]
    area = vertex_normals(v, f, "area")[0]
    angle = vertex_normals(v, f, "angle")[0]
    fn, _ = face_normals(v, f)
    areas = relative_face_areas(v, f)
    expect_area = (fn * areas[:, None]).sum(0)
    assert area == pytest.approx(expect_area / np.linalg.norm(expect_area))
    angles = corner_angles(v, f)[:, 0]
    expect_angle = (fn * angles[:, None]).sum(0)
    assert angle == pytest.approx(expect_angle / np.linalg.norm(expect_angle))
    assert not np.allclose(avg, area) and not np.allclose(avg, angle)


def test_corner_angles_sum_to_pi():
    rng = np.random.default_rng(0)
    v = rng.normal(size=(30, 3))
    f = rng.integers(0, 30, size=(40, 3))
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    assert corner_angles(v, f).sum(axis=1) == pytest.approx(np.full(len(f), math.pi))


def test_degenerate_triangles_do_not_poison_their_neighbours():
    v = np.vstack([SQUARE, [[2.0, 0.0, 0.0]]])
    faces = np.array([
        [0, 1, 2], [0, 2, 3],  # the square, normal +z
        [1, 1, 2],             # repeated vertex
        [0, 1, 4],             # zero area: three collinear points
    ])
    fn, valid = face_normals(v, faces)
    assert list(valid) == [True, True, False, False]
    assert (fn[2:] == 0).all()
    for weighting in ("average", "area", "angle"):
        n = vertex_normals(v, faces, weighting)
        assert np.isfinite(n).all()
        assert n[:4] == pytest.approx(np.tile([0.0, 0.0, 1.0], (4, 1)))


def test_vertex_without_a_usable_face_gets_a_defined_unit_normal():
    v = np.vstack([SQUARE, [[5.0, 0.0, 0.0]], [[0.5, 0.5, 0.0]]])
    faces = np.array([[0, 1, 2], [4, 4, 4]])
    n = vertex_normals(v, faces)
    assert np.isfinite(n).all()
    assert np.linalg.norm(n, axis=1) == pytest.approx(np.ones(len(v)))
    # Vertex 4 touches only a degenerate face, vertex 5 none: outward from the centroid.
    c = v.mean(axis=0)
    assert n[4] == pytest.approx((v[4] - c) / np.linalg.norm(v[4] - c))


def test_normals_that_cancel_fall_back():
    # Two coincident faces with opposite windings (a paper-thin double-sided sheet).
    faces = np.array([[0, 1, 2], [0, 2, 1]])
    n = vertex_normals(SQUARE, faces)
    assert np.isfinite(n).all() and np.linalg.norm(n, axis=1) == pytest.approx(np.ones(4))


@pytest.mark.parametrize("scale", [1e-150, 1e-30, 1.0, 1e30, 1e150])
def test_any_scale(scale):
    v = SQUARE * scale + 1e3 * scale
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    fn, valid = face_normals(v, faces)
    assert valid.all() and fn == pytest.approx(np.tile([0.0, 0.0, 1.0], (2, 1)))
    for weighting in ("average", "area", "angle"):
        n = vertex_normals(v, faces, weighting)
        assert n == pytest.approx(np.tile([0.0, 0.0, 1.0], (4, 1)))


@given(st.integers(0, 2**32 - 1), st.sampled_from(["average", "area", "angle"]))
def test_random_soup_with_duplicates_is_always_finite_and_unit(seed, weighting):
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(12, 3)) * rng.choice([1e-100, 1.0, 1e100])
    v[rng.integers(0, 12, 4)] = v[0]  # duplicate vertices
    faces = rng.integers(0, 12, size=(20, 3))
    with np.errstate(under="ignore"):
        n = vertex_normals(v, faces, weighting)
    assert np.isfinite(n).all()
    assert np.linalg.norm(n, axis=1) == pytest.approx(np.ones(12))


def test_normal_matrix_is_the_inverse_transpose():
    m = np.array([[2.0, 0, 0, 1], [0, 1, 0, 2], [0, 0, 0.5, 3], [0, 0, 0, 1]])
    nm = normal_matrix(m)
    assert nm == pytest.approx(np.linalg.inv(m[:3, :3]).T)
    # Slide 5: a normal stays perpendicular to the surface after a non-uniform scale.
    tangent = np.array([1.0, -1.0, 0.0])
    normal = np.array([1.0, 1.0, 0.0])
    t2 = m[:3, :3] @ tangent
    n_naive = m[:3, :3] @ normal
    n_right = transform_normals(m, normal[None])[0]
    assert abs(np.dot(t2, n_right)) < 1e-12
    assert abs(np.dot(t2, n_naive)) > 0.1  # transforming by M itself is wrong
    rot = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    assert normal_matrix(rot) == pytest.approx(rot)  # a rotation is its own inverse transpose


@pytest.mark.parametrize("matrix", [
    np.diag([1.0, 0.0, 1.0]),
    np.zeros((3, 3)),
    np.array([[1.0, 2, 3], [2, 4, 6], [0, 0, 1]]),
    np.diag([1.0, 1.0, 1e-20]),
])
def test_singular_model_matrix_is_a_clear_error(matrix):
    with pytest.raises(SingularMatrixError, match="singular"):
        normal_matrix(matrix)


def test_non_finite_model_matrix_is_an_error():
    with pytest.raises(SingularMatrixError, match="non-finite"):
        normal_matrix(np.diag([1.0, np.inf, 1.0]))
