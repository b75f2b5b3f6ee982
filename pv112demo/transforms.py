"""Camera and model matrices in float64 (numpy), as gluLookAt / gluPerspective build them.

Matrices are row-major numpy arrays acting on column vectors (``M @ v``); upload them to GL
transposed (``M.T``, column-major) or via ``.T.astype("f4").tobytes()``.

``gluLookAt`` and ``gluPerspective`` are written out as GLU's manual gives them (they teach);
quaternions and the orbit camera use pyglm (GLM's double-precision quaternion and matrix
types), the same library a C++ OpenGL course uses. The tests check the GLU formulas against
GLM's ``lookAt`` and ``perspective``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from pyglm import glm

from pv112demo.scene import Camera, Model, WorldView


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    if n == 0.0:
        raise ValueError("cannot normalize the zero vector")
    return v / n


def cross3(a: Sequence[float], b: Sequence[float]) -> np.ndarray:
    """The cross product of two 3-vectors: np.cross's arithmetic, bit for bit.

    Without np.cross's general-axis machinery (ten times its cost for one pair; the views
    ask for this basis every frame).
    """
    a0, a1, a2 = (float(c) for c in a)
    b0, b1, b2 = (float(c) for c in b)
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def vector_norm(v: Sequence[float]) -> float:
    """The length of a vector: np.linalg.norm's arithmetic (sqrt of v . v), bit for bit.

    Without np.linalg.norm's general machinery (the world view measures dozens a frame).
    """
    a = np.asarray(v, dtype=np.float64)
    return math.sqrt(float(a.dot(a)))


def _basis(eye: np.ndarray, center: Sequence[float],
           up: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """GluLookAt's right s, up u and forward f (unit vectors, world space)."""
    f = _unit(np.asarray(center, dtype=np.float64) - eye)
    s = _unit(cross3(f, up))
    return s, cross3(s, f), f


def look_at(eye: Sequence[float], center: Sequence[float], up: Sequence[float]) -> np.ndarray:
    """The view matrix of ``gluLookAt``.

    Args:
        eye: Where the viewer stands.
        center: The point looked at.
        up: Up direction (not parallel to center - eye).

    Returns:
        4x4 float64 world-to-eye matrix.
    """
    eye_v = np.asarray(eye, dtype=np.float64)
    s, u, f = _basis(eye_v, center, up)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye_v
    return m


def perspective(fovy: float, aspect: float, near: float, far: float) -> np.ndarray:
    """The projection matrix of ``gluPerspective`` (fovy in degrees)."""
    f = 1.0 / math.tan(math.radians(fovy) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def view_matrix(camera: Camera) -> np.ndarray:
    """The scene camera's view matrix."""
    return look_at(camera.eye, camera.center, camera.up)


def eye_frame(camera: Camera) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(eye, right s, up u, forward f) of gluLookAt, in world space: the eye's basis.

    The rows of the view matrix (s, u, -f); what a drag in the screen view moves or turns
    the model along, and where the world view draws the eye's axes and frustum.
    """
    eye = np.asarray(camera.eye, dtype=np.float64)
    return (eye, *_basis(eye, camera.center, camera.up))


def units_per_pixel(fovy: float, depth: float, height: float) -> float:
    """World units one pixel spans at ``depth`` in front of a camera (gluPerspective's fovy).

    Args:
        fovy: The vertical field of view, degrees.
        depth: The distance along the view direction.
        height: The view's height in pixels.
    """
    return 2.0 * depth * math.tan(math.radians(fovy) / 2.0) / height


def eye_to_world(camera: Camera) -> np.ndarray:
    """Inverse of the view matrix, exact for a rigid lookAt (R^T and the eye)."""
    v = view_matrix(camera)
    m = np.eye(4)
    m[:3, :3] = v[:3, :3].T
    m[:3, 3] = np.asarray(camera.eye, dtype=np.float64)
    return m


def to_numpy(m: glm.dmat3 | glm.dmat4) -> np.ndarray:
    """A GLM matrix as a row-major numpy array (GLM stores columns)."""
    return np.array(m.to_list(), dtype=np.float64).T


def _quat(q: Sequence[float]) -> glm.dquat:
    w, x, y, z = (float(c) for c in q)
    return glm.dquat(w, x, y, z)


def _tuple(q: glm.dquat) -> tuple[float, float, float, float]:
    return (q.w, q.x, q.y, q.z)


def quaternion_matrix(q: Sequence[float]) -> np.ndarray:
    """3x3 rotation of a (not necessarily unit) quaternion (w, x, y, z)."""
    return to_numpy(glm.mat3_cast(glm.normalize(_quat(q))))


def quaternion_multiply(a: Sequence[float], b: Sequence[float]) -> tuple[float, ...]:
    """Hamilton product a * b (apply b, then a)."""
    return _tuple(_quat(a) * _quat(b))


def axis_angle_quaternion(axis: Sequence[float], degrees: float) -> tuple[float, ...]:
    """Unit quaternion rotating by ``degrees`` about ``axis``."""
    a = _unit(np.asarray(axis, dtype=np.float64))
    return _tuple(glm.angleAxis(math.radians(degrees), glm.dvec3(*map(float, a))))


def rotation_angle_axis(q: Sequence[float]) -> tuple[float, tuple[float, float, float]]:
    """``glRotatef``'s arguments for a quaternion (w, x, y, z): (degrees, unit axis).

    The angle is in 0..180 (q and -q are the same rotation); no rotation gives axis +z.
    """
    g = glm.normalize(_quat(q))
    if g.w < 0.0:
        g = -g
    # Not glm.axis: it divides by sqrt(1 - w^2), which is 1e-8 where the normalized w rounds to
    # 1 - 2^-53, and gave a zero axis for (7.2421875, 0, 0, 0) and a short one near identity.
    s = math.sqrt(g.x * g.x + g.y * g.y + g.z * g.z)
    if s == 0.0:
        return 0.0, (0.0, 0.0, 1.0)
    axis = (g.x / s + 0.0, g.y / s + 0.0, g.z / s + 0.0)  # + 0.0: no -0.0
    return math.degrees(2.0 * math.atan2(s, g.w)), axis


def model_matrix(model: Model) -> np.ndarray:
    """4x4 model matrix T R S: scale, then the orientation, then the translation.

    The order of ``glTranslatef; glRotatef; glScalef`` in the command window: the scale acts
    along the model's own axes (meshes are unitized, so a scale of 2 doubles an extent of 2).
    """
    m = np.eye(4)
    with np.errstate(under="ignore"):  # a tiny rotation entry times a small scale: 0 is right
        m[:3, :3] = quaternion_matrix(model.orientation) * np.asarray(model.scale, np.float64)
    m[:3, 3] = model.translation
    return m


def is_mirror(m: np.ndarray) -> bool:
    """Whether the 3x3 part of ``m`` mirrors (negative determinant): it flips the winding.

    A counter-clockwise (front) triangle comes out clockwise on screen, so a mirrored model
    is drawn with the clockwise faces as its front faces.
    """
    return bool(np.linalg.det(np.asarray(m, dtype=np.float64)[:3, :3]) < 0.0)


def world_view_matrix(view: WorldView) -> np.ndarray:
    """The outside camera: translate (0, 0, -distance) * rotate pitch about x * yaw about y."""
    m = glm.translate(glm.dmat4(1.0), glm.dvec3(0.0, 0.0, -view.distance))
    m = glm.rotate(m, math.radians(view.pitch), glm.dvec3(1.0, 0.0, 0.0))
    m = glm.rotate(m, math.radians(view.yaw), glm.dvec3(0.0, 1.0, 0.0))
    return to_numpy(m)


def gl_bytes(m: np.ndarray) -> bytes:
    """A matrix as column-major float32 bytes, for a GLSL mat uniform."""
    return np.ascontiguousarray(m.T, dtype="f4").tobytes()
