"""Normals as the lecture defines them: face, vertex (plain average, area, angle) and matrix.

* Face normal of (v1, v2, v3): ``normalize(cross(v2 - v1, v3 - v1))`` (slide 2).
* Vertex normal: the normalized sum of the unit normals of the faces sharing the vertex
  (slide 3, "average"); or weighted by face area ("area") or by the face's angle at the
  vertex ("angle", what trimesh computes).
* Normal matrix: the inverse transpose of the upper-left 3x3 of the model(-view) matrix
  (slide 5); :func:`model_normal_matrix` gives the one a scene asks for (right or wrong).

Degenerate triangles (zero area, repeated vertices, slivers whose normal is numerically
meaningless) have no normal: they are left out of every vertex sum, so they never poison
their neighbours. A vertex with no usable face (or whose face normals cancel) gets the
direction from the mesh's centroid to it, or +z if it sits on the centroid: always a unit
vector, never NaN.
"""

from __future__ import annotations

import numpy as np
from pyglm import glm

from pv112demo.scene import NORMAL_MATRICES, VERTEX_WEIGHTS, Model
from pv112demo.transforms import model_matrix, to_numpy

#: A triangle whose |cross(e1, e2)| is below this fraction of |e1| * |e2| (sin of its angle)
#: is degenerate: its normal would be dominated by rounding error.
DEGENERATE_SIN = 1.0e-10


class SingularMatrixError(ValueError):
    """The model matrix cannot be inverted, so normals cannot be transformed."""


def _triangle_edges(vertices: np.ndarray, faces: np.ndarray):
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    p0, p1, p2 = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    return p0, p1, p2


def _scaled_cross(e1: np.ndarray, e2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """cross(e1, e2) of edges pre-scaled per triangle, and the scale.

    Scaling each triangle by its largest edge component keeps the products in range for
    meshes at 1e-150 or 1e150 units; the direction is unchanged.
    """
    s = np.maximum(np.abs(e1).max(axis=1), np.abs(e2).max(axis=1))
    safe = np.where(s > 0, s, 1.0)[:, None]
    return np.cross(e1 / safe, e2 / safe), s


def face_normals(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit face normals, by the cross product of two edges.

    Args:
        vertices: (V, 3) positions.
        faces: (F, 3) vertex indices, counter-clockwise seen from the front.

    Returns:
        (normals (F, 3), valid (F,)): degenerate faces have a zero normal and valid False.
    """
    p0, p1, p2 = _triangle_edges(vertices, faces)
    e1, e2 = p1 - p0, p2 - p0
    c, s = _scaled_cross(e1, e2)
    safe = np.where(s > 0, s, 1.0)[:, None]
    len_c = np.linalg.norm(c, axis=1)
    len_e = np.linalg.norm(e1 / safe, axis=1) * np.linalg.norm(e2 / safe, axis=1)
    valid = np.isfinite(len_c) & (len_e > 0) & (len_c > DEGENERATE_SIN * len_e)
    n = np.zeros_like(c)
    n[valid] = c[valid] / len_c[valid, None]
    return n, valid


def relative_face_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Triangle areas divided by the largest one (so huge meshes do not overflow)."""
    p0, p1, p2 = _triangle_edges(vertices, faces)
    c, s = _scaled_cross(p1 - p0, p2 - p0)
    if not len(s) or s.max() == 0:
        return np.zeros(len(s))
    with np.errstate(under="ignore"):
        a = np.linalg.norm(c, axis=1) * (s / s.max()) ** 2
    return a / a.max() if a.max() > 0 else a


def corner_angles(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(F, 3) interior angle of each triangle at each of its corners, in radians."""
    p = _triangle_edges(vertices, faces)
    out = np.zeros((len(p[0]), 3))
    for k in range(3):
        a, b = p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]
        c, _ = _scaled_cross(a, b)
        s = np.maximum(np.abs(a).max(axis=1), np.abs(b).max(axis=1))
        safe = np.where(s > 0, s, 1.0)[:, None]
        dot = np.sum((a / safe) * (b / safe), axis=1)
        # atan2 of |cross| and dot is accurate at every angle, unlike acos of the dot.
        out[:, k] = np.arctan2(np.linalg.norm(c, axis=1), dot)
    return out


def vertex_normals(vertices: np.ndarray, faces: np.ndarray,
                   weighting: str = "average") -> np.ndarray:
    """Per-vertex unit normals from the faces around each vertex.

    Args:
        vertices: (V, 3) positions.
        faces: (F, 3) vertex indices.
        weighting: "average" (the lecture's: unit face normals summed), "area" (weighted by
            face area) or "angle" (weighted by the face's angle at the vertex).

    Returns:
        (V, 3) unit normals; vertices with no usable face get the centroid-to-vertex
        direction (or +z).
    """
    if weighting not in VERTEX_WEIGHTS:
        raise ValueError(f"weighting must be one of {VERTEX_WEIGHTS}, not {weighting!r}")
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    fn, valid = face_normals(v, f)
    if weighting == "average":
        w = np.ones((len(f), 3))
    elif weighting == "area":
        w = np.repeat(relative_face_areas(v, f)[:, None], 3, axis=1)
    else:
        w = corner_angles(v, f)
    w = np.where(valid[:, None], w, 0.0)
    acc = np.zeros_like(v)
    weight_sum = np.zeros(len(v))
    for k in range(3):
        np.add.at(acc, f[:, k], fn * w[:, k, None])
        np.add.at(weight_sum, f[:, k], w[:, k])
    length = np.linalg.norm(acc, axis=1)
    # Normals that (nearly) cancel, e.g. a vertex shared by two faces back to back, have no
    # meaningful direction: measured against the total weight, not against zero.
    good = (weight_sum > 0) & (length > 1e-9 * weight_sum)
    out = np.zeros_like(v)
    out[good] = acc[good] / length[good, None]
    bad = ~good
    if bad.any():
        out[bad] = fallback_normals(v, bad)
    return out


def fallback_normals(vertices: np.ndarray, which: np.ndarray) -> np.ndarray:
    """Normals for vertices with no usable face: outward from the centroid, else +z."""
    v = np.asarray(vertices, dtype=np.float64)
    centroid = v.mean(axis=0) if len(v) else np.zeros(3)
    d = v[which] - centroid
    m = np.abs(d).max(axis=1)
    safe = np.where(m > 0, m, 1.0)[:, None]
    d = d / safe
    length = np.linalg.norm(d, axis=1)
    out = np.tile([0.0, 0.0, 1.0], (len(d), 1))
    ok = length > 0
    out[ok] = d[ok] / length[ok, None]
    return out


def normal_matrix(model: np.ndarray) -> np.ndarray:
    """The inverse transpose of the upper-left 3x3 of ``model``.

    Args:
        model: 3x3 or 4x4 matrix that transforms vertices.

    Returns:
        3x3 float64 matrix that transforms normals (renormalize after applying it).

    Raises:
        SingularMatrixError: the 3x3 part is singular or numerically so (a zero scale, a
            flattening projection): normals of a flattened model have no direction.
    """
    m = np.asarray(model, dtype=np.float64)[:3, :3]
    if not np.all(np.isfinite(m)):
        raise SingularMatrixError("model matrix has non-finite entries")
    sv = np.linalg.svd(m, compute_uv=False)
    if sv[0] == 0.0 or sv[-1] <= 1e-12 * sv[0]:
        raise SingularMatrixError(
            f"model matrix is singular (singular values {sv[0]:.3g} .. {sv[-1]:.3g}): "
            "it flattens the model, so normals cannot be transformed")
    # GLM's inverseTranspose in double precision (a dmat3), as C++ OpenGL code computes it.
    # Its cofactor formula divides by the determinant, which over/underflows for a 1e150 or
    # 1e-150 scale; inverting M / s and dividing by s gives the same matrix without that.
    s = sv[0]
    with np.errstate(under="ignore"):  # a denormal entry (a 1e-311 rotation term) becomes 0
        return to_numpy(glm.inverseTranspose(glm.dmat3(m / s))) / s


def model_normal_matrix(model: Model, matrix: np.ndarray | None = None) -> np.ndarray:
    """The matrix the scene transforms normals with, as ``model.normal_matrix`` asks.

    Everything that transforms normals uses this one function: the renderer's uniform, the
    core's callers, the drawn normals, the probe.

    Args:
        model: The scene's model; its ``normal_matrix`` says which matrix:
            "inverse_transpose" (:func:`normal_matrix`, the right one), "model" (the upper
            3x3 of M itself, the classic mistake: right only for rotations and uniform
            scales), or "none" (the identity: normals stay in model space).
        matrix: The model matrix M; by default ``transforms.model_matrix(model)``.

    Returns:
        3x3 float64 matrix for normals (renormalize after applying it).

    Raises:
        SingularMatrixError: M is singular ("inverse_transpose" only).
    """
    m = model_matrix(model) if matrix is None else np.asarray(matrix, dtype=np.float64)
    choice = model.normal_matrix
    if choice == "inverse_transpose":
        return normal_matrix(m)
    if choice == "model":
        return m[:3, :3].copy()
    if choice == "none":
        return np.eye(3)
    raise ValueError(f"normal_matrix must be one of {NORMAL_MATRICES}, not {choice!r}")


def model_transform(model: Model) -> tuple[np.ndarray, np.ndarray]:
    """The model matrix (T R S) and the normal matrix (:func:`model_normal_matrix`) of a model.

    The probe follows a probed point on the model through them, as the draw transforms it.

    Returns:
        (4x4 object-to-world matrix, 3x3 matrix that maps object normals to world normals).
    """
    m = model_matrix(model)
    return m, model_normal_matrix(model, m)


def transform_normals(model: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Normals mapped by the normal matrix of ``model`` and renormalized."""
    from pv112demo.shading import safe_normalize

    return safe_normalize(np.asarray(normals, dtype=np.float64) @ normal_matrix(model).T)
