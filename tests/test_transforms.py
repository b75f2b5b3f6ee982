"""The float64 matrices: GLU's formulas against GLM, GLM's quaternions against the formulas."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from pyglm import glm

from pv112demo.scene import Model, WorldView
from pv112demo.transforms import (
    axis_angle_quaternion,
    is_mirror,
    look_at,
    model_matrix,
    perspective,
    quaternion_matrix,
    quaternion_multiply,
    rotation_angle_axis,
    to_numpy,
    world_view_matrix,
)

# Denormals would only test numpy's underflow flag (strict in these tests), not the matrices.
finite = st.floats(-10.0, 10.0, allow_nan=False).map(lambda x: 0.0 if abs(x) < 1e-3 else x)
vec3 = st.tuples(finite, finite, finite)
quat = st.tuples(finite, finite, finite, finite).filter(
    lambda q: math.sqrt(sum(c * c for c in q)) > 1e-3)


@given(vec3, vec3, vec3)
def test_look_at_equals_glm_double_look_at(eye, center, up):
    f = np.subtract(center, eye)
    if np.linalg.norm(f) < 1e-3 or np.linalg.norm(up) < 1e-3 \
            or np.linalg.norm(np.cross(f, up)) < 1e-3 * np.linalg.norm(f) * np.linalg.norm(up):
        return  # gluLookAt is undefined there (the scene refuses such cameras)
    ours = look_at(eye, center, up)
    theirs = to_numpy(glm.lookAt(glm.dvec3(*eye), glm.dvec3(*center), glm.dvec3(*up)))
    assert ours == pytest.approx(theirs, abs=1e-12 * max(1.0, *map(abs, eye)))


@pytest.mark.parametrize("fovy,aspect,near,far", [(60.0, 1.0, 0.5, 8.0), (30.0, 16 / 9, 0.1, 100.0),
                                                  (120.0, 0.5, 2.0, 3.0)])
def test_perspective_equals_glm_perspective(fovy, aspect, near, far):
    # PyGLM offers perspective() in float32 only, so the comparison is to float32 precision.
    theirs = to_numpy(glm.perspective(math.radians(fovy), aspect, near, far))
    ours = perspective(fovy, aspect, near, far)
    assert ours == pytest.approx(theirs, rel=1e-6, abs=1e-6)
    assert ours[3, 2] == -1.0 and ours[3, 3] == 0.0


def _hamilton(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def _rotation(q):
    w, x, y, z = np.asarray(q) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


@given(quat, quat)
def test_quaternions_follow_the_formulas(a, b):
    assert quaternion_multiply(a, b) == pytest.approx(_hamilton(a, b), abs=1e-12)
    assert quaternion_matrix(a) == pytest.approx(_rotation(a), abs=1e-12)


@given(vec3.filter(lambda v: np.linalg.norm(v) > 1e-3), finite.map(lambda x: 72.0 * x))
def test_axis_angle_rotates_about_the_axis(axis, degrees):
    m = quaternion_matrix(axis_angle_quaternion(axis, degrees))
    a = np.asarray(axis) / np.linalg.norm(axis)
    assert m @ a == pytest.approx(a, abs=1e-12)  # the axis stays put
    # Rodrigues' formula for the rest
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    t = math.radians(degrees)
    assert m == pytest.approx(np.eye(3) + math.sin(t) * k + (1 - math.cos(t)) * k @ k, abs=1e-12)


@pytest.mark.parametrize("distance,yaw,pitch", [(6.0, -45.0, 0.0), (3.0, 30.0, 60.0),
                                                (10.0, 200.0, -89.0)])
def test_world_view_matrix_is_translate_pitch_yaw(distance, yaw, pitch):
    p, y = math.radians(pitch), math.radians(yaw)
    t = np.eye(4)
    t[2, 3] = -distance
    rx, ry = np.eye(4), np.eye(4)
    rx[1:3, 1:3] = [[math.cos(p), -math.sin(p)], [math.sin(p), math.cos(p)]]
    ry[0, 0], ry[0, 2], ry[2, 0], ry[2, 2] = math.cos(y), math.sin(y), -math.sin(y), math.cos(y)
    m = world_view_matrix(WorldView(distance=distance, yaw=yaw, pitch=pitch))
    assert m == pytest.approx(t @ rx @ ry, abs=1e-12)


@given(quat, vec3, st.tuples(*[st.sampled_from([-2.0, -0.5, 0.25, 1.0, 3.0])] * 3))
def test_model_matrix_is_translate_rotate_scale(q, t, scale):
    """T R S as glTranslatef; glRotatef; glScalef compose it (GLM's own functions)."""
    model = Model(orientation=q, translation=t, scale=scale)
    m = glm.translate(glm.dmat4(1.0), glm.dvec3(*t))
    m = m * glm.mat4_cast(glm.normalize(glm.dquat(*q)))
    m = glm.scale(m, glm.dvec3(*scale))
    assert model_matrix(model) == pytest.approx(to_numpy(m), abs=1e-12)
    assert is_mirror(model_matrix(model)) == (scale[0] * scale[1] * scale[2] < 0)


def test_model_scale_acts_along_the_models_own_axes():
    # rotate 90 degrees about z after scaling x by 2: the model's x axis ends up along world y
    model = Model(orientation=axis_angle_quaternion((0, 0, 1), 90.0), scale=(2.0, 1.0, 1.0),
                  translation=(0.0, 0.0, 5.0))
    p = model_matrix(model) @ np.array([1.0, 0.0, 0.0, 1.0])
    assert p == pytest.approx([0.0, 2.0, 5.0, 1.0])


@given(quat)
@example((7.2421875, 0.0, 0.0, 0.0))  # glm.axis gave (0, 0, 0): w normalized to 1 - 2^-53
def test_glrotatefs_angle_is_0_to_180_and_the_same_rotation(q):
    # q and -q are one rotation; the command window prints glRotatef(a, axis) with a in
    # 0..180, never (360 - a, -axis) for a quaternion with w < 0
    for sign in (1.0, -1.0):
        angle, axis = rotation_angle_axis([sign * c for c in q])
        assert 0.0 <= angle <= 180.0 + 1e-9
        assert math.isclose(math.hypot(*axis), 1.0)
        np.testing.assert_allclose(quaternion_matrix(axis_angle_quaternion(axis, angle)),
                                   quaternion_matrix(q), atol=1e-9)
