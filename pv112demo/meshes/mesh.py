"""The one mesh type (indexed triangles, read-only arrays) and what shapes and files share.

Welding by position, vertex normals on the welded mesh, unitizing (see :mod:`pv112demo.meshes`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from pv112demo import normals as nrm
from pv112demo.i18n import _
from pv112demo.scene import FILE_NORMAL_MODES, SHAPE_NORMAL_MODES

#: Normal modes for each kind of model: the scene's (their one home).
SHAPE_NORMALS = SHAPE_NORMAL_MODES
FILE_NORMALS = FILE_NORMAL_MODES

#: A file's normal this close to unit length is kept as it is (float32 and 6-digit text
#: store unit vectors only to about 1e-7); a longer or shorter one is normalized.
FILE_UNIT_TOLERANCE = 1e-6

#: Positions closer than this (after unitizing, extent 2) are one vertex when welding.
#: A power of two, so quantizing is exact; far above float noise, far below any real detail.
WELD_QUANTUM = 2.0**-30


class MeshError(ValueError):
    """A mesh that cannot be built or read; the message is one line naming the file."""


def _readonly(a: Any, dtype: Any) -> np.ndarray:
    # A view, so freezing it never freezes an array the caller still owns.
    out = np.asarray(a, dtype=dtype).view()
    out.flags.writeable = False
    return out


@dataclass(frozen=True, eq=False)
class Mesh:
    """An indexed triangle mesh (immutable; every array read-only).

    Attributes:
        vertices: (V, 3) float64 positions.
        faces: (F, 3) int32 vertex indices, counter-clockwise seen from outside.
        normals: (V, 3) float64 unit vertex normals.
        colors: (V, 4) float64 RGBA in [0, 1], or None when the mesh has no colours of its own.
        name: The shape's name or the file's name.
    """

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    colors: np.ndarray | None = None
    name: str = ""

    def __post_init__(self) -> None:
        v = _readonly(self.vertices, np.float64).reshape(-1, 3)
        f = np.asarray(self.faces).reshape(-1, 3)
        if len(f) and (f.min() < 0 or f.max() >= len(v)):
            raise MeshError(_('{name}: face index out of range').format(name=self.name))
        f = _readonly(f, np.int32 if len(v) < 2**31 else np.int64)
        n = _readonly(self.normals, np.float64).reshape(-1, 3)
        if n.shape != v.shape:
            raise MeshError(_("{name}: {normals} normals for {vertices} vertices").format(
                name=self.name, normals=len(n), vertices=len(v)))
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", f)
        object.__setattr__(self, "normals", n)
        if self.colors is not None:
            c = _readonly(self.colors, np.float64).reshape(-1, 4)
            if len(c) != len(v):
                raise MeshError(_("{name}: {colours} colours for {vertices} vertices").format(
                    name=self.name, colours=len(c), vertices=len(v)))
            object.__setattr__(self, "colors", c)

    @property
    def triangle_count(self) -> int:
        """Number of triangles."""
        return len(self.faces)

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3): the smallest and the largest coordinates (zeros for an empty mesh)."""
        if not len(self.vertices):
            return np.zeros((2, 3))
        return np.array([self.vertices.min(axis=0), self.vertices.max(axis=0)])

    def unindexed(self) -> Mesh:
        """Three vertices per triangle, each with the triangle's normal (flat shading).

        A degenerate triangle (no area, so nothing is rasterized) keeps its corners' vertex
        normals rather than a zero normal: every normal stays unit, whatever reads it.
        """
        f = self.faces.astype(np.int64)
        fn, valid = nrm.face_normals(self.vertices, f)
        corner_n = np.repeat(fn[:, None, :], 3, axis=1)
        corner_n[~valid] = self.normals[f[~valid]]
        colors = None if self.colors is None else self.colors[f].reshape(-1, 4)
        return Mesh(self.vertices[f].reshape(-1, 3), np.arange(3 * len(f)).reshape(-1, 3),
                    corner_n.reshape(-1, 3), colors, self.name)


# --------------------------------------------------------------------------------------------
# Helpers shared by shapes and files
# --------------------------------------------------------------------------------------------


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _weld_key(v: np.ndarray, scale: float | None = None) -> np.ndarray:
    """Each position quantized to :data:`WELD_QUANTUM` times the mesh's scale (a vertex each)."""
    if scale is None:
        scale = max(1.0, float(np.abs(v).max()))  # unitized meshes: 1, the quantum absolute
    with np.errstate(under="ignore"):
        return np.rint(v * (1.0 / (WELD_QUANTUM * scale))).astype(np.int64)


def weld(vertices: np.ndarray, scale: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Merge vertices at the same position (within :data:`WELD_QUANTUM`).

    Args:
        vertices: (V, 3) positions.
        scale: The mesh's scale the quantum is relative to (default: its largest coordinate,
            at least 1); a part of a mesh is welded with the whole mesh's.

    Returns:
        (unique positions (U, 3), inverse (V,)): ``unique[inverse]`` is ``vertices`` (up to
        the quantum).
    """
    v = np.asarray(vertices, dtype=np.float64)
    if not len(v):
        return v.reshape(0, 3), np.zeros(0, dtype=np.int64)
    first, inverse = _unique_rows(_weld_key(v, scale))
    return v[first], inverse


def _mix(h: np.ndarray) -> np.ndarray:
    """A 64-bit finalizer (splitmix64's): scrambles every bit into every other."""
    h = h ^ (h >> np.uint64(31))
    h = h * np.uint64(0xBF58476D1CE4E5B9)
    return h ^ (h >> np.uint64(29))


def _row_hash(key: np.ndarray) -> np.ndarray:
    """One 64-bit hash per row of an (N, 3) int64 array (equal rows, equal hashes)."""
    k = np.ascontiguousarray(key, dtype=np.int64).view(np.uint64)
    a, b = np.uint64(0x9E3779B97F4A7C15), np.uint64(0xC2B2AE3D27D4EB4F)
    return _mix((_mix(k[:, 0] * a) + k[:, 1]) * b + k[:, 2])  # uint64 arithmetic wraps


def _unique_rows(key: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(index of each distinct row's first occurrence, inverse), as np.unique(axis=0).

    np.unique sorts the rows as opaque 24-byte records, which takes most of a large mesh's
    load time (6 million rows: 5 s); sorting one 64-bit hash per row is several times faster.
    The hash only groups: rows are compared afterwards, and a collision falls back to
    np.unique. (The hash mixes non-linearly: a linear one, e.g. x * A ^ y * B ^ z * C,
    collides on symmetric meshes such as the torus.) Distinct rows come in hash order.
    """
    h = _row_hash(key)
    order = np.argsort(h, kind="stable")  # stable: each group's first index is its smallest
    hs = h[order]
    new = np.empty(len(h), dtype=bool)
    new[0] = True
    np.not_equal(hs[1:], hs[:-1], out=new[1:])
    inverse = np.empty(len(h), dtype=np.int64)
    inverse[order] = np.cumsum(new) - 1
    first = order[new]
    if not np.array_equal(key[first][inverse], key):
        _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return first, inverse.reshape(-1)


def welded_vertex_normals(vertices: np.ndarray, faces: np.ndarray,
                          weighting: str = "average") -> np.ndarray:
    """Vertex normals of the mesh welded by position, mapped back to its vertices.

    Computing on the welded mesh means a UV seam, a duplicated pole or a split (flat) normal
    does not make a crease: every copy of a position gets the same normal.

    Args:
        vertices: (V, 3) positions.
        faces: (F, 3) indices.
        weighting: "average", "area" or "angle" (see :func:`pv112demo.normals.vertex_normals`).
    """
    unique, inverse = weld(vertices)
    welded_faces = inverse[np.asarray(faces, dtype=np.int64)]
    return nrm.vertex_normals(unique, welded_faces, weighting)[inverse]


def welded_vertex_normal(vertices: np.ndarray, faces: np.ndarray, vertex: int,
                         weightings: tuple[str, ...]) -> dict[str, np.ndarray]:
    """One vertex's normals as :func:`welded_vertex_normals` gives them, from its faces alone.

    Only the faces touching the vertex's position (through any copy of it) are summed, on
    positions welded as the whole mesh's are (each the first copy of its position in the
    mesh): a picked vertex of a 2-million-vertex mesh took 25 s per weighting over the whole
    mesh, a frozen window. A vertex with no usable face falls back to the direction from its
    neighbours' centre (the whole mesh's centre, there).

    Returns:
        {weighting: (3,) unit normal}.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    scale = max(1.0, float(np.abs(v).max())) if len(v) else 1.0
    key = _weld_key(v, scale)
    around = f[np.isin(f, np.flatnonzero((key == key[vertex]).all(axis=1))).any(axis=1)]
    # Every copy of every position those faces use, so that each welded position is its
    # first copy in the mesh, as in the whole mesh's weld.
    h = _row_hash(key)
    near = np.flatnonzero(np.isin(h, h[np.concatenate([[vertex], around.reshape(-1)])]))
    unique, inverse = weld(v[near], scale)
    welded = inverse[np.searchsorted(near, around)]
    at = inverse[np.searchsorted(near, vertex)]
    return {w: nrm.vertex_normals(unique, welded, w)[at] for w in weightings}


def _unitize(v: np.ndarray, name: str) -> np.ndarray:
    """Centre the bounding box at the origin and scale the largest extent to 2."""
    with np.errstate(under="ignore"):
        # Pre-scaling by the largest coordinate keeps everything in range (1e300 included).
        m = float(np.abs(v).max())
        if m == 0.0:
            raise MeshError(_('{name}: all vertices at one point (zero extent)').format(name=name))
        w = v / m
        lo, hi = w.min(axis=0), w.max(axis=0)
        extent = float((hi - lo).max())
        if extent == 0.0:
            raise MeshError(_('{name}: all vertices at one point (zero extent)').format(name=name))
        if extent < 1e-12:
            raise MeshError(_("{name}: extent {extent} is too small against coordinates of {m}: "
                              "float64 cannot resolve the shape").format(
                name=name, extent=f"{extent * m:.3g}", m=f"{m:.3g}"))
        return (w - (lo + hi) / 2) * (2.0 / extent)


