"""Face and vertex normals, degenerate triangles, and the normal matrix (slides 2, 3, 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from strategies import models

from pv112demo.normals import (
    SingularMatrixError,
    corner_angles,
    face_normals,
    model_normal_matrix,
    normal_matrix,
    relative_face_areas,
    transform_normals,
    vertex_normals,
)
from pv112demo.scene import Model
from pv112demo.transforms import axis_angle_quaternion, model_matrix, quaternion_matrix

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


# --- the normal matrix of every kind of transform (slide 5's proof, as a property) -----------


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    return quaternion_matrix(rng.normal(size=4))


def _transform(kind: str, rng: np.random.Generator) -> np.ndarray:
    """A 3x3 of the given kind, with random parameters."""
    r = _random_rotation(rng)
    if kind == "rotation":
        return r
    if kind == "uniform":
        return r * rng.uniform(0.01, 100.0)
    if kind == "non-uniform":
        return r @ np.diag(rng.uniform(0.05, 20.0, 3))
    if kind == "shear":
        shear = np.eye(3)
        shear[0, 1], shear[1, 2], shear[0, 2] = rng.uniform(-3.0, 3.0, 3)
        return r @ shear
    if kind == "mirror":
        return r @ np.diag([-1.0, 1.0, 1.0]) @ np.diag(rng.uniform(0.2, 5.0, 3))
    # all of it at once: T R S with a shear between (translation does not touch normals)
    shear = np.eye(3)
    shear[1, 0] = rng.uniform(-2.0, 2.0)
    return r @ shear @ np.diag(rng.uniform(-4.0, 4.0, 3) + 0.5 * np.sign(rng.normal(size=3)))


KINDS = ("rotation", "uniform", "non-uniform", "shear", "mirror", "everything")


@given(st.sampled_from(KINDS), st.integers(0, 2**32 - 1))
def test_transformed_normal_stays_perpendicular_to_every_transformed_tangent(kind, seed):
    rng = np.random.default_rng(seed)
    m = _transform(kind, rng)
    # a surface element: two tangents and their normal, the outside by the right-hand rule
    t1, t2 = rng.normal(size=(2, 3))
    n = np.cross(t1, t2)
    n_new = normal_matrix(m) @ n
    tangents = np.array([t1, t2, *(rng.normal(size=(8, 2)) @ np.array([t1, t2]))])
    for t in tangents:  # every tangent of the plane, i.e. every combination of t1 and t2
        mt = m @ t
        assert abs(np.dot(mt, n_new)) <= 1e-9 * np.linalg.norm(mt) * np.linalg.norm(n_new)
    # and it points out of the same side: the transformed cross product over det(M)
    outward = np.cross(m @ t1, m @ t2) / np.linalg.det(m)
    assert np.dot(outward, n_new) > 0


@pytest.mark.parametrize("kind", ["non-uniform", "shear", "everything"])
def test_the_model_matrix_itself_is_wrong_for_non_uniform_transforms(kind):
    rng = np.random.default_rng([1, KINDS.index(kind)])
    worst = 0.0
    for _ in range(50):
        m = _transform(kind, rng)
        t1, t2 = rng.normal(size=(2, 3))
        n_wrong = m @ np.cross(t1, t2)
        mt = m @ t1
        worst = max(worst, abs(np.dot(mt, n_wrong)) / (np.linalg.norm(mt)
                                                        * np.linalg.norm(n_wrong)))
    assert worst > 0.3  # cosine with a tangent: the "normal" leaves the surface by > 17 deg


def test_model_normal_matrix_is_the_one_the_scene_asks_for():
    model = Model(scale=(2.0, 0.5, 1.0), translation=(1.0, 2.0, 3.0),
                  orientation=axis_angle_quaternion((1.0, 1.0, 0.0), 30.0))
    m = model_matrix(model)
    assert model_normal_matrix(model) == pytest.approx(np.linalg.inv(m[:3, :3]).T)
    wrong = Model(**{**model.__dict__, "normal_matrix": "model"})
    assert model_normal_matrix(wrong) == pytest.approx(m[:3, :3])
    none = Model(**{**model.__dict__, "normal_matrix": "none"})
    assert (model_normal_matrix(none) == np.eye(3)).all()
    # an explicit model matrix (a shear no scene can say) is used instead of the scene's
    shear = np.eye(4)
    shear[0, 1] = 1.5
    assert model_normal_matrix(model, shear) == pytest.approx(np.linalg.inv(shear[:3, :3]).T)
    with pytest.raises(SingularMatrixError, match="singular"):
        model_normal_matrix(model, np.diag([1.0, 0.0, 1.0, 1.0]))


@pytest.mark.parametrize("scale", [(3.0, 3.0, 3.0), (-1.0, 1.0, 1.0), (0.5, 0.5, 0.5)])
def test_model_matrix_as_normal_matrix_is_right_for_rotations_and_uniform_scales(scale):
    """The mistake hides where it does no harm: the directions agree, only lengths differ."""
    q = axis_angle_quaternion((0.3, -1.0, 0.2), 70.0)
    right = Model(scale=scale, orientation=q)
    wrong = Model(scale=scale, orientation=q, normal_matrix="model")
    n = np.random.default_rng(2).normal(size=(20, 3))
    a = transform_normals(np.eye(3), n @ model_normal_matrix(right).T)
    b = transform_normals(np.eye(3), n @ model_normal_matrix(wrong).T)
    assert a == pytest.approx(b)


@given(models())
def test_every_scale_a_scene_allows_has_a_normal_matrix(model):
    """The smallest scale factor (1e-3 against 1e3) keeps M far from singular."""
    m = model_matrix(model)
    nm = normal_matrix(m)
    assert np.isfinite(nm).all()
    e = np.eye(3)
    with np.errstate(under="ignore"):
        err = np.abs((m[:3, :3].T @ nm) - e).max()  # M^T (M^-1)^T = I
    assert err < 1e-9
