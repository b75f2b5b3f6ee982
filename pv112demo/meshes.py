"""Triangle meshes: the built-in shapes with exact normals, and mesh files read through trimesh.

Every mesh is indexed triangles, counter-clockwise seen from outside, with one unit normal and
(optionally) one RGBA colour per vertex. The built-ins are centred at the origin with largest
extent 2, as the tutors' unitized models are:

========== ============================================================= ================
shape      geometry                                                      extent x, y, z
========== ============================================================= ================
torus      ``glutSolidTorus(0.25, 0.75, sides, rings)``: ring about z    2, 2, 0.5
sphere     radius 1, poles on the y axis, seam at the back (-z)          2, 2, 2
icosphere  radius 1, a vertex at each pole (+-y)                         <= 2, 2, <= 2
cube       side 2, flat faces, no vertex shared between faces            2, 2, 2
plane      2 x 2 in the xy plane (z = 0), normal +z: faces the camera    2, 2, 0
cylinder   radius 1, y in [-1, 1], smooth side, two flat caps            2, 2, 2
cone       base radius 1 at y = -1, apex at y = +1, flat base            2, 2, 2
teapot     Newell's 32 Bezier patches, y up, spout towards +x            2, 0.98, 1.24
soccer     truncated icosahedron on the unit sphere, per-vertex colours  2, 2, ~2
prism      low regular prism, y in [-0.25, 0.25], a corner at +x; caps are  2, 0.5, <= 2
           fans from that corner (average / area / angle differ there)
========== ============================================================= ================

The extents are those of the exact surfaces; a coarse tessellation's vertices lie on the
surface, so e.g. a torus with an odd number of rings does not reach x = -1 (3 rings: -0.5).
The teapot alone is unitized like a file, on its vertices: x spans exactly -1..1 at every
tessellation, and its axis is at x = -0.067 (the spout reaches further than the handle).

Normals: a shape's own are exact (``"analytic"``); ``"average"`` / ``"area"`` / ``"angle"``
are computed with :mod:`pv112demo.normals` on the mesh welded by position, so seams and
split vertices never show (a cube with "average" gets the lecture's rounded corners). A file
keeps its own normals (``"file"``; ``"auto"`` falls back to ``"average"`` when it has none).

Meshes are immutable: the dataclass is frozen and every array is read-only, because
:func:`mesh_for_model` hands the same cached object to every caller. Copy an array to change it.
"""

from __future__ import annotations

import functools
import io
import json
import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pv112demo import normals as nrm
from pv112demo.i18n import N_, _
from pv112demo.kinds import printable
from pv112demo.scene import FILE_NORMAL_MODES, SHAPE_NORMAL_MODES, SHAPES, Model
from pv112demo.userfiles import (
    UserFileError,
    display_path,
    read_user_file,
    size_text,
    stat_user_file,
    user_path,
)

#: File types :func:`load_mesh_file` reads (through trimesh).
SUPPORTED_SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf")
#: The most triangles a mesh file may have: a 2-million-triangle file loads in seconds and
#: draws interactively on llvmpipe only with per-vertex lighting; far beyond that a file is
#: refused (simplify it first) rather than exhausting memory.
MESH_TRIANGLE_LIMIT = 4_000_000
#: The largest mesh file (or file it refers to, an MTL or a glTF buffer) read: an OBJ of
#: MESH_TRIANGLE_LIMIT triangles is about 250 MB.
MESH_FILE_LIMIT = 512 << 20
#: Normal modes for each kind of model: the scene's (their one home).
SHAPE_NORMALS = SHAPE_NORMAL_MODES
FILE_NORMALS = FILE_NORMAL_MODES

#: The soccer ball's patches (its Ka and Kd through GL_COLOR_MATERIAL). White is GL's default
#: diffuse 0.8, not 1: with the tutor's light the ball's lit side then reads as the tutor's
#: screenshot does (grey-white with a highlight, not a saturated white disc).
SOCCER_WHITE = (0.8, 0.8, 0.8, 1.0)
SOCCER_BLACK = (0.1, 0.1, 0.1, 1.0)
#: Colour of the uncoloured parts of a file whose other parts have colours: GL's default
#: diffuse material, so those parts look as they would without GL_COLOR_MATERIAL.
DEFAULT_COLOR = (0.8, 0.8, 0.8, 1.0)

TORUS_TUBE_RADIUS = 0.25
TORUS_RING_RADIUS = 0.75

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


def weld(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Merge vertices at the same position (within :data:`WELD_QUANTUM`).

    Returns:
        (unique positions (U, 3), inverse (V,)): ``unique[inverse]`` is ``vertices`` (up to
        the quantum).
    """
    v = np.asarray(vertices, dtype=np.float64)
    if not len(v):
        return v.reshape(0, 3), np.zeros(0, dtype=np.int64)
    scale = max(1.0, float(np.abs(v).max()))  # unitized meshes: 1, so the quantum is absolute
    with np.errstate(under="ignore"):
        key = np.rint(v * (1.0 / (WELD_QUANTUM * scale))).astype(np.int64)
    first, inverse = _unique_rows(key)
    return v[first], inverse


def _mix(h: np.ndarray) -> np.ndarray:
    """A 64-bit finalizer (splitmix64's): scrambles every bit into every other."""
    h = h ^ (h >> np.uint64(31))
    h = h * np.uint64(0xBF58476D1CE4E5B9)
    return h ^ (h >> np.uint64(29))


def _unique_rows(key: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(index of each distinct row's first occurrence, inverse), as np.unique(axis=0).

    np.unique sorts the rows as opaque 24-byte records, which takes most of a large mesh's
    load time (6 million rows: 5 s); sorting one 64-bit hash per row is several times faster.
    The hash only groups: rows are compared afterwards, and a collision falls back to
    np.unique. (The hash mixes non-linearly: a linear one, e.g. x * A ^ y * B ^ z * C,
    collides on symmetric meshes such as the torus.) Distinct rows come in hash order.
    """
    k = np.ascontiguousarray(key, dtype=np.int64).view(np.uint64)
    a, b = np.uint64(0x9E3779B97F4A7C15), np.uint64(0xC2B2AE3D27D4EB4F)
    h = _mix((_mix(k[:, 0] * a) + k[:, 1]) * b + k[:, 2])  # uint64 arithmetic wraps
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


# --------------------------------------------------------------------------------------------
# Built-in shapes
# --------------------------------------------------------------------------------------------


def _grid_faces(nu: int, nv: int, start: int = 0) -> np.ndarray:
    """Triangles of an (nu + 1) x (nv + 1) vertex grid, index ``i * (nv + 1) + j``.

    Counter-clockwise about ``dp/du x dp/dv``: choose the parametrization so that it points
    outwards.
    """
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a = i * (nv + 1) + j
    b = a + nv + 1
    return (np.stack([a, b, b + 1, a, b + 1, a + 1], axis=-1).reshape(-1, 3) + start)


def _angles(n: int) -> np.ndarray:
    """Angles 2 pi k / n, k = 0..n; the last is exactly the first, so seam copies are bit-equal."""
    t = 2.0 * np.pi * np.arange(n + 1) / n
    t[-1] = 0.0
    return t


def _torus(sides: int, rings: int) -> tuple:
    # glutSolidTorus: x = cos(psi) (R + r cos(phi)), y = sin(psi) (R + r cos(phi)),
    # z = r sin(phi); normal (cos psi cos phi, sin psi cos phi, sin phi). Same vertices as
    # freeglut (which steps phi downwards), ordered so that dp/dpsi x dp/dphi points out.
    psi = _angles(rings)[:, None]
    phi = _angles(sides)[None, :]
    cpsi, spsi, cphi, sphi = np.cos(psi), np.sin(psi), np.cos(phi), np.sin(phi)
    ring = TORUS_RING_RADIUS + TORUS_TUBE_RADIUS * cphi
    v = np.stack(np.broadcast_arrays(cpsi * ring, spsi * ring, TORUS_TUBE_RADIUS * sphi), -1)
    n = np.stack(np.broadcast_arrays(cpsi * cphi, spsi * cphi, sphi), -1)
    return v.reshape(-1, 3), _grid_faces(rings, sides), _unit(n.reshape(-1, 3))


def _sphere(slices: int, stacks: int) -> tuple:
    # p(theta, phi) = (-sin t sin p, cos t, -sin t cos p): theta from the +y pole, phi from the
    # back (-z, the seam) towards -x; dp/dtheta x dp/dphi points out.
    # Each pole is one vertex per slice, used by that slice's single triangle: no degenerate
    # triangles at the poles.
    theta = np.pi * np.arange(1, stacks)[:, None] / stacks
    phi = _angles(slices)[None, :]
    st = np.sin(theta)
    rows = np.stack(np.broadcast_arrays(-st * np.sin(phi), np.cos(theta), -st * np.cos(phi)), -1)
    rows = rows.reshape(-1, 3)
    top = np.tile([0.0, 1.0, 0.0], (slices, 1))
    bottom = np.tile([0.0, -1.0, 0.0], (slices, 1))
    v = np.concatenate([top, rows, bottom])
    j = np.arange(slices)
    first = slices  # index of the first interior row
    last = slices + (stacks - 2) * (slices + 1)  # ... and of the last
    faces = np.concatenate([
        np.stack([j, first + j, first + j + 1], -1),
        _grid_faces(stacks - 2, slices, first),
        np.stack([last + j, last + slices + 1 + j, last + j + 1], -1),
    ])
    return v, faces, _unit(v)


def _icosahedron() -> tuple[np.ndarray, np.ndarray]:
    """The regular icosahedron on the unit sphere with vertices at the poles (0, +-1, 0)."""
    k = np.arange(5)
    y, r = 1.0 / np.sqrt(5.0), 2.0 / np.sqrt(5.0)
    up, lo = 2 * np.pi * k / 5, 2 * np.pi * (k + 0.5) / 5
    v = np.concatenate([
        [[0.0, 1.0, 0.0]],
        np.stack([r * np.sin(up), np.full(5, y), r * np.cos(up)], -1),
        np.stack([r * np.sin(lo), np.full(5, -y), r * np.cos(lo)], -1),
        [[0.0, -1.0, 0.0]],
    ])
    u0, u1, l0, l1 = 1 + k, 1 + (k + 1) % 5, 6 + k, 6 + (k + 1) % 5
    f = np.concatenate([np.stack(t, -1) for t in (
        (np.zeros(5, int), u0, u1), (u0, l0, u1), (u1, l0, l1), (np.full(5, 11), l1, l0))])
    # Convex and centred: a face is counter-clockwise from outside iff its normal points away
    # from the origin; flip any that do not (whichever way the rings were listed).
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    inward = np.einsum("ij,ij->i", fn, v[f].sum(axis=1)) < 0
    f[inward] = f[inward][:, ::-1]
    return v, f


def _subdivide_sphere(v: np.ndarray, f: np.ndarray, levels: int,
                      tags: np.ndarray | None = None) -> tuple:
    """Split every triangle in four ``levels`` times, new vertices on the unit sphere.

    Edges are shared by vertex index, so two triangles meeting at an edge with different
    vertex copies (the soccer ball's borders) stay separate. ``tags`` (one per vertex) are
    inherited by the midpoints.
    """
    for _level in range(levels):
        e = np.sort(f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
        key = e[:, 0] * len(v) + e[:, 1]
        _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
        ends = e[first]
        mid = _unit(v[ends[:, 0]] + v[ends[:, 1]])  # a + b is symmetric: bit-equal copies
        m = inverse.reshape(-1, 3) + len(v)
        a, b, c = f.T
        ab, bc, ca = m.T
        f = np.concatenate([np.stack(t, -1) for t in
                            ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
        if tags is not None:
            tags = np.concatenate([tags, tags[ends[:, 0]]])
        v = np.concatenate([v, mid])
    return v, f, tags


def _icosphere(subdivisions: int) -> tuple:
    v, f = _icosahedron()
    v, f, _ = _subdivide_sphere(v, f, subdivisions)
    return v, f, v.copy()


def _cube(divisions: int) -> tuple:
    t = np.linspace(-1.0, 1.0, divisions + 1)  # one array for all faces: shared edges agree
    s, r = np.meshgrid(t, t, indexing="ij")
    verts, faces, norms = [], [], []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.zeros(3)
            u[(axis + 1) % 3] = 1.0
            w = np.cross(n, u)  # u x (n x u) = n: the grid winds counter-clockwise about n
            p = n + s[..., None] * u + r[..., None] * w
            faces.append(_grid_faces(divisions, divisions, len(verts) * (divisions + 1) ** 2))
            verts.append(p.reshape(-1, 3))
            norms.append(np.tile(n, ((divisions + 1) ** 2, 1)))
    return np.concatenate(verts), np.concatenate(faces), np.concatenate(norms)


def _plane(x_divisions: int, y_divisions: int) -> tuple:
    x, y = np.meshgrid(np.linspace(-1.0, 1.0, x_divisions + 1),
                       np.linspace(-1.0, 1.0, y_divisions + 1), indexing="ij")
    v = np.stack([x, y, np.zeros_like(x)], -1).reshape(-1, 3)
    n = np.tile([0.0, 0.0, 1.0], (len(v), 1))
    return v, _grid_faces(x_divisions, y_divisions), n


def _cap(center: int, ring: np.ndarray, up: bool) -> np.ndarray:
    """Fan of a closed ring around a centre vertex, counter-clockwise about +y (or -y)."""
    nxt = np.roll(ring, -1)
    c = np.full(len(ring), center)
    return np.stack([c, ring, nxt] if up else [c, nxt, ring], -1)


def _side_rows(slices: int, stacks: int, radius_of: Any) -> tuple[np.ndarray, np.ndarray]:
    """Rows k = 0..stacks of p(phi, k) = (-r sin phi, y, -r cos phi), y from -1 up to +1."""
    k = np.arange(stacks + 1)[None, :]
    phi = _angles(slices)[:, None]
    r = radius_of(k / stacks)
    y = -1.0 + 2.0 * k / stacks
    v = np.stack(np.broadcast_arrays(-r * np.sin(phi), y, -r * np.cos(phi)), -1)
    return v.reshape(-1, 3), phi


def _cylinder(slices: int, stacks: int) -> tuple:
    # dp/dphi x dp/dy points out, so the side is a (phi, y) grid.
    side, phi = _side_rows(slices, stacks, lambda t: np.ones_like(t))
    side_n = np.stack(np.broadcast_arrays(-np.sin(phi), 0.0, -np.cos(phi)), -1)
    side_n = np.repeat(side_n, stacks + 1, axis=1).reshape(-1, 3)
    ring = side.reshape(slices + 1, stacks + 1, 3)[:slices, 0] * [1.0, 0.0, 1.0]
    top = np.concatenate([[[0.0, 1.0, 0.0]], ring + [0.0, 1.0, 0.0]])
    bottom = np.concatenate([[[0.0, -1.0, 0.0]], ring - [0.0, 1.0, 0.0]])
    n_side = len(side)
    ring_idx = np.arange(1, slices + 1)
    faces = np.concatenate([
        _grid_faces(slices, stacks),
        _cap(n_side, n_side + ring_idx, up=True),
        _cap(n_side + slices + 1, n_side + slices + 1 + ring_idx, up=False),
    ])
    v = np.concatenate([side, top, bottom])
    n = np.concatenate([side_n, np.tile([0.0, 1.0, 0.0], (slices + 1, 1)),
                        np.tile([0.0, -1.0, 0.0], (slices + 1, 1))])
    return v, faces, n


def _cone(slices: int, stacks: int) -> tuple:
    # Side rows k = 0..stacks - 1 (radius 1 - k / stacks) form a grid; the apex is one vertex
    # per slice, with the normal at the slice's middle angle (the classic trick: the apex has
    # no normal of its own, and the middle one shades the slice symmetrically).
    # The side line runs from (r, y) = (1, -1) to (0, 1): direction (-1, 2), normal (2, 1)/sqrt5.
    side, phi = _side_rows(slices, stacks, lambda t: 1.0 - t)
    side = side.reshape(slices + 1, stacks + 1, 3)[:, :stacks].reshape(-1, 3)

    def normal(angle: np.ndarray) -> np.ndarray:
        return np.stack(np.broadcast_arrays(-2.0 * np.sin(angle), 1.0, -2.0 * np.cos(angle)),
                        -1) / np.sqrt(5.0)

    side_n = np.repeat(normal(phi), stacks, axis=1).reshape(-1, 3)
    mid = 2.0 * np.pi * (np.arange(slices) + 0.5) / slices
    apex = np.tile([0.0, 1.0, 0.0], (slices, 1))
    apex_n = normal(mid)
    j = np.arange(slices)
    top_row = j * stacks + stacks - 1  # vertex (j, stacks - 1)
    n_side = len(side)
    ring = side.reshape(slices + 1, stacks, 3)[:slices, 0]
    base = np.concatenate([[[0.0, -1.0, 0.0]], ring])
    faces = np.concatenate([
        _grid_faces(slices, stacks - 1),
        np.stack([top_row, top_row + stacks, n_side + j], -1),
        _cap(n_side + slices, n_side + slices + 1 + j, up=False),
    ])
    v = np.concatenate([side, apex, base])
    n = np.concatenate([side_n, apex_n, np.tile([0.0, -1.0, 0.0], (slices + 1, 1))])
    return v, faces, _unit(n)


# The Utah teapot: Martin Newell's 1975 data (public domain), 306 control points and 32
# bicubic Bezier patches (16 zero-based indices each), z up: rim 0-3, body 4-11, handle
# 12-15, spout 16-19, lid 20-27, bottom 28-31 (the bottom is missing from some versions).
_TEAPOT_POINTS = """
1.4 0 2.4, 1.4 -0.784 2.4, 0.784 -1.4 2.4, 0 -1.4 2.4, 1.3375 0 2.53125,
1.3375 -0.749 2.53125, 0.749 -1.3375 2.53125, 0 -1.3375 2.53125, 1.4375 0 2.53125,
1.4375 -0.805 2.53125, 0.805 -1.4375 2.53125, 0 -1.4375 2.53125, 1.5 0 2.4, 1.5 -0.84 2.4,
0.84 -1.5 2.4, 0 -1.5 2.4, -0.784 -1.4 2.4, -1.4 -0.784 2.4, -1.4 0 2.4,
-0.749 -1.3375 2.53125, -1.3375 -0.749 2.53125, -1.3375 0 2.53125, -0.805 -1.4375 2.53125,
-1.4375 -0.805 2.53125, -1.4375 0 2.53125, -0.84 -1.5 2.4, -1.5 -0.84 2.4, -1.5 0 2.4,
-1.4 0.784 2.4, -0.784 1.4 2.4, 0 1.4 2.4, -1.3375 0.749 2.53125, -0.749 1.3375 2.53125,
0 1.3375 2.53125, -1.4375 0.805 2.53125, -0.805 1.4375 2.53125, 0 1.4375 2.53125,
-1.5 0.84 2.4, -0.84 1.5 2.4, 0 1.5 2.4, 0.784 1.4 2.4, 1.4 0.784 2.4, 0.749 1.3375 2.53125,
1.3375 0.749 2.53125, 0.805 1.4375 2.53125, 1.4375 0.805 2.53125, 0.84 1.5 2.4,
1.5 0.84 2.4, 1.75 0 1.875, 1.75 -0.98 1.875, 0.98 -1.75 1.875, 0 -1.75 1.875, 2 0 1.35,
2 -1.12 1.35, 1.12 -2 1.35, 0 -2 1.35, 2 0 0.9, 2 -1.12 0.9, 1.12 -2 0.9, 0 -2 0.9,
-0.98 -1.75 1.875, -1.75 -0.98 1.875, -1.75 0 1.875, -1.12 -2 1.35, -2 -1.12 1.35,
-2 0 1.35, -1.12 -2 0.9, -2 -1.12 0.9, -2 0 0.9, -1.75 0.98 1.875, -0.98 1.75 1.875,
0 1.75 1.875, -2 1.12 1.35, -1.12 2 1.35, 0 2 1.35, -2 1.12 0.9, -1.12 2 0.9, 0 2 0.9,
0.98 1.75 1.875, 1.75 0.98 1.875, 1.12 2 1.35, 2 1.12 1.35, 1.12 2 0.9, 2 1.12 0.9,
2 0 0.45, 2 -1.12 0.45, 1.12 -2 0.45, 0 -2 0.45, 1.5 0 0.225, 1.5 -0.84 0.225,
0.84 -1.5 0.225, 0 -1.5 0.225, 1.5 0 0.15, 1.5 -0.84 0.15, 0.84 -1.5 0.15, 0 -1.5 0.15,
-1.12 -2 0.45, -2 -1.12 0.45, -2 0 0.45, -0.84 -1.5 0.225, -1.5 -0.84 0.225, -1.5 0 0.225,
-0.84 -1.5 0.15, -1.5 -0.84 0.15, -1.5 0 0.15, -2 1.12 0.45, -1.12 2 0.45, 0 2 0.45,
-1.5 0.84 0.225, -0.84 1.5 0.225, 0 1.5 0.225, -1.5 0.84 0.15, -0.84 1.5 0.15, 0 1.5 0.15,
1.12 2 0.45, 2 1.12 0.45, 0.84 1.5 0.225, 1.5 0.84 0.225, 0.84 1.5 0.15, 1.5 0.84 0.15,
-1.6 0 2.025, -1.6 -0.3 2.025, -1.5 -0.3 2.25, -1.5 0 2.25, -2.3 0 2.025, -2.3 -0.3 2.025,
-2.5 -0.3 2.25, -2.5 0 2.25, -2.7 0 2.025, -2.7 -0.3 2.025, -3 -0.3 2.25, -3 0 2.25,
-2.7 0 1.8, -2.7 -0.3 1.8, -3 -0.3 1.8, -3 0 1.8, -1.5 0.3 2.25, -1.6 0.3 2.025,
-2.5 0.3 2.25, -2.3 0.3 2.025, -3 0.3 2.25, -2.7 0.3 2.025, -3 0.3 1.8, -2.7 0.3 1.8,
-2.7 0 1.575, -2.7 -0.3 1.575, -3 -0.3 1.35, -3 0 1.35, -2.5 0 1.125, -2.5 -0.3 1.125,
-2.65 -0.3 0.9375, -2.65 0 0.9375, -2 -0.3 0.9, -1.9 -0.3 0.6, -1.9 0 0.6, -3 0.3 1.35,
-2.7 0.3 1.575, -2.65 0.3 0.9375, -2.5 0.3 1.125, -1.9 0.3 0.6, -2 0.3 0.9, 1.7 0 1.425,
1.7 -0.66 1.425, 1.7 -0.66 0.6, 1.7 0 0.6, 2.6 0 1.425, 2.6 -0.66 1.425, 3.1 -0.66 0.825,
3.1 0 0.825, 2.3 0 2.1, 2.3 -0.25 2.1, 2.4 -0.25 2.025, 2.4 0 2.025, 2.7 0 2.4,
2.7 -0.25 2.4, 3.3 -0.25 2.4, 3.3 0 2.4, 1.7 0.66 0.6, 1.7 0.66 1.425, 3.1 0.66 0.825,
2.6 0.66 1.425, 2.4 0.25 2.025, 2.3 0.25 2.1, 3.3 0.25 2.4, 2.7 0.25 2.4, 2.8 0 2.475,
2.8 -0.25 2.475, 3.525 -0.25 2.49375, 3.525 0 2.49375, 2.9 0 2.475, 2.9 -0.15 2.475,
3.45 -0.15 2.5125, 3.45 0 2.5125, 2.8 0 2.4, 2.8 -0.15 2.4, 3.2 -0.15 2.4, 3.2 0 2.4,
3.525 0.25 2.49375, 2.8 0.25 2.475, 3.45 0.15 2.5125, 2.9 0.15 2.475, 3.2 0.15 2.4,
2.8 0.15 2.4, 0 0 3.15, 0 -0.002 3.15, 0.002 0 3.15, 0.8 0 3.15, 0.8 -0.45 3.15,
0.45 -0.8 3.15, 0 -0.8 3.15, 0 0 2.85, 0.2 0 2.7, 0.2 -0.112 2.7, 0.112 -0.2 2.7,
0 -0.2 2.7, -0.002 0 3.15, -0.45 -0.8 3.15, -0.8 -0.45 3.15, -0.8 0 3.15, -0.112 -0.2 2.7,
-0.2 -0.112 2.7, -0.2 0 2.7, 0 0.002 3.15, -0.8 0.45 3.15, -0.45 0.8 3.15, 0 0.8 3.15,
-0.2 0.112 2.7, -0.112 0.2 2.7, 0 0.2 2.7, 0.45 0.8 3.15, 0.8 0.45 3.15, 0.112 0.2 2.7,
0.2 0.112 2.7, 0.4 0 2.55, 0.4 -0.224 2.55, 0.224 -0.4 2.55, 0 -0.4 2.55, 1.3 0 2.55,
1.3 -0.728 2.55, 0.728 -1.3 2.55, 0 -1.3 2.55, 1.3 0 2.4, 1.3 -0.728 2.4, 0.728 -1.3 2.4,
0 -1.3 2.4, -0.224 -0.4 2.55, -0.4 -0.224 2.55, -0.4 0 2.55, -0.728 -1.3 2.55,
-1.3 -0.728 2.55, -1.3 0 2.55, -0.728 -1.3 2.4, -1.3 -0.728 2.4, -1.3 0 2.4,
-0.4 0.224 2.55, -0.224 0.4 2.55, 0 0.4 2.55, -1.3 0.728 2.55, -0.728 1.3 2.55,
0 1.3 2.55, -1.3 0.728 2.4, -0.728 1.3 2.4, 0 1.3 2.4, 0.224 0.4 2.55, 0.4 0.224 2.55,
0.728 1.3 2.55, 1.3 0.728 2.55, 0.728 1.3 2.4, 1.3 0.728 2.4, 0 0 0, 1.5 0 0.15,
1.5 0.84 0.15, 0.84 1.5 0.15, 0 1.5 0.15, 1.5 0 0.075, 1.5 0.84 0.075, 0.84 1.5 0.075,
0 1.5 0.075, 1.425 0 0, 1.425 0.798 0, 0.798 1.425 0, 0 1.425 0, -0.84 1.5 0.15,
-1.5 0.84 0.15, -1.5 0 0.15, -0.84 1.5 0.075, -1.5 0.84 0.075, -1.5 0 0.075,
-0.798 1.425 0, -1.425 0.798 0, -1.425 0 0, -1.5 -0.84 0.15, -0.84 -1.5 0.15, 0 -1.5 0.15,
-1.5 -0.84 0.075, -0.84 -1.5 0.075, 0 -1.5 0.075, -1.425 -0.798 0, -0.798 -1.425 0,
0 -1.425 0, 0.84 -1.5 0.15, 1.5 -0.84 0.15, 0.84 -1.5 0.075, 1.5 -0.84 0.075,
0.798 -1.425 0, 1.425 -0.798 0
"""

_TEAPOT_PATCHES = """
0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15, 3 16 17 18 7 19 20 21 11 22 23 24 15 25 26 27,
18 28 29 30 21 31 32 33 24 34 35 36 27 37 38 39, 30 40 41 0 33 42 43 4 36 44 45 8 39 46 47 12,
12 13 14 15 48 49 50 51 52 53 54 55 56 57 58 59,
15 25 26 27 51 60 61 62 55 63 64 65 59 66 67 68,
27 37 38 39 62 69 70 71 65 72 73 74 68 75 76 77,
39 46 47 12 71 78 79 48 74 80 81 52 77 82 83 56,
56 57 58 59 84 85 86 87 88 89 90 91 92 93 94 95,
59 66 67 68 87 96 97 98 91 99 100 101 95 102 103 104,
68 75 76 77 98 105 106 107 101 108 109 110 104 111 112 113,
77 82 83 56 107 114 115 84 110 116 117 88 113 118 119 92,
120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135,
123 136 137 120 127 138 139 124 131 140 141 128 135 142 143 132,
132 133 134 135 144 145 146 147 148 149 150 151 68 152 153 154,
135 142 143 132 147 155 156 144 151 157 158 148 154 159 160 68,
161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176,
164 177 178 161 168 179 180 165 172 181 182 169 176 183 184 173,
173 174 175 176 185 186 187 188 189 190 191 192 193 194 195 196,
176 183 184 173 188 197 198 185 192 199 200 189 196 201 202 193,
203 203 203 203 206 207 208 209 210 210 210 210 211 212 213 214,
203 203 203 203 209 216 217 218 210 210 210 210 214 219 220 221,
203 203 203 203 218 223 224 225 210 210 210 210 221 226 227 228,
203 203 203 203 225 229 230 206 210 210 210 210 228 231 232 211,
211 212 213 214 233 234 235 236 237 238 239 240 241 242 243 244,
214 219 220 221 236 245 246 247 240 248 249 250 244 251 252 253,
221 226 227 228 247 254 255 256 250 257 258 259 253 260 261 262,
228 231 232 211 256 263 264 233 259 265 266 237 262 267 268 241,
269 269 269 269 278 279 280 281 274 275 276 277 270 271 272 273,
269 269 269 269 281 288 289 290 277 285 286 287 273 282 283 284,
269 269 269 269 290 297 298 299 287 294 295 296 284 291 292 293,
269 269 269 269 299 304 305 278 296 302 303 274 293 300 301 270
"""


def teapot_data() -> tuple[np.ndarray, np.ndarray]:
    """Newell's teapot as published: (306, 3) control points (z up), (32, 16) patch indices."""
    points = np.array(_TEAPOT_POINTS.replace(",", " ").split(), dtype=np.float64)
    patches = np.array(_TEAPOT_PATCHES.replace(",", " ").split(), dtype=np.int64)
    return points.reshape(-1, 3), patches.reshape(-1, 16)


def _bernstein(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cubic Bernstein basis and its derivative at t: two (len(t), 4) arrays."""
    s = 1.0 - t
    b = np.stack([s**3, 3 * t * s**2, 3 * t**2 * s, t**3], -1)
    db = np.stack([-3 * s**2, 3 * s**2 - 6 * t * s, 6 * t * s - 3 * t**2, 3 * t**2], -1)
    return b, db


def _patch_eval(cp: np.ndarray, u: np.ndarray, v: np.ndarray) -> tuple:
    """Points, d/du and d/dv of patches cp (P, 4, 4, 3) on the grid u x v."""
    bu, dbu = _bernstein(u)
    bv, dbv = _bernstein(v)
    p = np.einsum("ai,bj,pijc->pabc", bu, bv, cp)
    du = np.einsum("ai,bj,pijc->pabc", dbu, bv, cp)
    dv = np.einsum("ai,bj,pijc->pabc", bu, dbv, cp)
    return p, du, dv


def _teapot(divisions: int) -> tuple:
    points, patches = teapot_data()
    cp = points[patches].reshape(-1, 4, 4, 3)
    t = np.linspace(0.0, 1.0, divisions + 1)
    p, du, dv = _patch_eval(cp, t, t)
    # Newell's patches run so that du x dv points into the pot: the outward normal is
    # dv x du, and the grid is wound the other way round (below).
    n = np.cross(dv, du)
    # A collapsed patch edge (the lid's knob top and the bottom's centre: a whole row of
    # control points is one point) has dv = 0 there (up to rounding), so no normal. Take the
    # normal a little way into the patch, and on the pot's axis the exact axis direction it
    # tends to. (Any other vanishing cross product is caught too; Newell's data has none.)
    collapsed = _collapsed_edges(patches)
    bad = np.linalg.norm(n, axis=-1) <= 1e-12 * (np.sum(du * du, -1) + np.sum(dv * dv, -1))
    for k, edge, _rest in collapsed:
        bad[k][edge] = True
    if bad.any():
        pi, ai, bi = np.nonzero(bad)
        bu, dbu = _bernstein(t[ai] + (0.5 - t[ai]) * 1e-4)
        bv, dbv = _bernstein(t[bi] + (0.5 - t[bi]) * 1e-4)
        du1 = np.einsum("ki,kj,kijc->kc", dbu, bv, cp[pi])
        dv1 = np.einsum("ki,kj,kijc->kc", bu, dbv, cp[pi])
        n[pi, ai, bi] = np.cross(dv1, du1)
        on_axis = bad & (np.abs(p[..., 0]) < 1e-12) & (np.abs(p[..., 1]) < 1e-12)
        n[on_axis] = np.outer(np.sign(n[on_axis][:, 2]), [0.0, 0.0, 1.0])
    # The collapsed edge's copies are rounding-apart; make them the one control point, so
    # the triangles with two corners there are exactly degenerate.
    for k, edge, index in collapsed:
        p[k][edge] = points[index]
    g = divisions + 1
    faces = np.concatenate([_grid_faces(divisions, divisions, k * g * g)[:, ::-1]
                            for k in range(len(cp))])
    v = p.reshape(-1, 3)
    n = _unit(n.reshape(-1, 3))
    # Drop the triangles without area: two corners on a collapsed edge, and at 1 division
    # the spout tip's patches, whose four corners are collinear.
    faces = faces[nrm.face_normals(v, faces)[1]]
    v, faces, n = _compact(v, faces, n)
    # z up -> y up (x, y, z) -> (x, z, -y): a rotation, so the winding is kept; spout to +x
    # as glutSolidTeapot draws it.
    rot = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    v, n = v @ rot.T, n @ rot.T
    return _unitize(v, "teapot"), faces, n


def _collapsed_edges(patches: np.ndarray) -> list[tuple[int, Any, int]]:
    """(patch, grid edge, control point) for each patch edge whose 4 control points are one."""
    out = []
    edges = ((0, slice(None)), (-1, slice(None)), (slice(None), 0), (slice(None), -1))
    for k, idx in enumerate(patches.reshape(-1, 4, 4)):
        for edge in edges:
            if (idx[edge] == idx[edge][0]).all():
                out.append((k, edge, int(idx[edge][0])))
    return out


def _compact(v: np.ndarray, f: np.ndarray, *per_vertex: np.ndarray) -> tuple:
    """Drop vertices no face uses."""
    used = np.zeros(len(v), dtype=bool)
    used[f] = True
    remap = np.cumsum(used) - 1
    return (v[used], remap[f], *(a[used] for a in per_vertex))


def _truncated_icosahedron() -> tuple[list[np.ndarray], np.ndarray]:
    """The 32 faces (12 pentagons, then 20 hexagons), corners on the unit sphere.

    Returns:
        (faces: each a (5 or 6, 3) array of corners counter-clockwise from outside,
        centres (32, 3) on the unit sphere).
    """
    v, f = _icosahedron()
    # Truncation: the corner on edge i -> j is one third of the way from i. Computed once per
    # directed edge, so the pentagon and the hexagon sharing it get bit-equal corners.
    corner = {}
    for a, b, c in f:
        for i, j in ((a, b), (b, c), (c, a), (b, a), (c, b), (a, c)):
            corner[i, j] = _unit(v[i] + (v[j] - v[i]) / 3.0)
    polys, centres = [], []
    for i in range(12):
        nbrs = sorted({j for (a, j) in corner if a == i})
        t1 = np.cross(v[i], [1.0, 0.0, 0.0] if abs(v[i][0]) < 0.9 else [0.0, 0.0, 1.0])
        t2 = np.cross(v[i], t1)
        # Ascending angle about v[i] (t1 -> t2 = v x t1 turns counter-clockwise about v).
        nbrs.sort(key=lambda j: np.arctan2(np.dot(v[j], t2), np.dot(v[j], t1)))
        polys.append(np.array([corner[i, j] for j in nbrs]))
        centres.append(v[i])
    for a, b, c in f:
        polys.append(np.array([corner[a, b], corner[b, a], corner[b, c], corner[c, b],
                               corner[c, a], corner[a, c]]))
        centres.append(_unit(v[a] + v[b] + v[c]))
    return polys, np.array(centres)


def _soccer(subdivisions: int) -> tuple:
    # Each of the 32 faces is a fan of triangles around its centre with vertices of its own,
    # so the subdivision never merges across a border: black and white stay crisp.
    polys, centres = _truncated_icosahedron()
    verts, faces, tags = [], [], []
    base = 0
    for k, (poly, centre) in enumerate(zip(polys, centres, strict=True)):
        m = len(poly)
        verts += [centre[None], poly]
        ring = base + 1 + np.arange(m)
        faces.append(np.stack([np.full(m, base), ring, base + 1 + (np.arange(m) + 1) % m], -1))
        tags.append(np.full(m + 1, k))
        base += m + 1
    v, f, tag = _subdivide_sphere(np.concatenate(verts), np.concatenate(faces),
                                  subdivisions, np.concatenate(tags))
    colors = np.where((tag < 12)[:, None], SOCCER_BLACK, SOCCER_WHITE)
    return v, f, v.copy(), colors


#: The prism's half height: low, so its side faces are small next to its caps.
PRISM_HALF_HEIGHT = 0.25
#: The prism's vertex (top corner at +x) where average, area and angle weighting differ most
#: clearly: the n - 2 long thin triangles of the cap's fan meet there (all the cap's area,
#: a 180 - 360 / n degree corner) next to four side triangles (little area, two right
#: angles). For 8 sides the three normals lean 31.6, 14.0 and 50.9 degrees from +y.
WEIGHTING_VERTEX = 0


def _prism(sides: int) -> tuple:
    # Corner k at angle 2 pi k / n about y from +x; every face has vertices of its own (flat,
    # exact normals, as the cube). Caps: fans from corner 0. Side quads: split by the diagonal
    # through the top corner nearer to corner 0, so the mesh is mirror-symmetric about z = 0
    # and corner 0's top copy is in both triangles of its two quads.
    k = np.arange(sides)
    angle = 2.0 * np.pi * k / sides
    ring = np.stack([np.cos(angle), np.zeros(sides), np.sin(angle)], -1)
    top, bottom = ring + [0.0, PRISM_HALF_HEIGHT, 0.0], ring - [0.0, PRISM_HALF_HEIGHT, 0.0]
    fan = np.stack([np.zeros(sides - 2, int), k[1:-1], k[2:]], -1)
    tris = [top[fan], bottom[fan]]
    for j in range(sides):
        j1 = (j + 1) % sides
        a, b, c, d = top[j], top[j1], bottom[j1], bottom[j]
        # j in the first half: the diagonal from top j; else from top j + 1 (the mirror)
        if 2 * j < sides - 1 or (2 * j == sides - 1 and sides % 2 == 0):
            tris.append(np.array([[a, d, c], [a, c, b]]))
        else:
            tris.append(np.array([[b, a, d], [b, d, c]]))
    t = np.concatenate(tris)
    # Convex and centred: a triangle faces out iff its normal points away from the centre.
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    inward = np.einsum("ij,ij->i", n, t.sum(axis=1)) < 0
    t[inward] = t[inward][:, [0, 2, 1]]  # the first corner stays first (corner 0 is vertex 0)
    n[inward] = -n[inward]
    v = t.reshape(-1, 3)
    normals = np.repeat(_unit(n), 3, axis=0)
    return v, np.arange(len(v)).reshape(-1, 3), normals


_BUILDERS = {
    "torus": _torus, "sphere": _sphere, "icosphere": _icosphere, "cube": _cube,
    "plane": _plane, "cylinder": _cylinder, "cone": _cone, "teapot": _teapot,
    "soccer": _soccer, "prism": _prism,
}


def build_shape(shape: str, tessellation: tuple[int, ...] | None = None) -> Mesh:
    """A built-in shape with its exact (analytic) normals.

    Args:
        shape: A key of :data:`pv112demo.scene.SHAPES`.
        tessellation: The shape's numbers (see ``SHAPES[shape].params``); its default if None.

    Returns:
        The mesh (centred, largest extent 2; see the module's table).

    Raises:
        MeshError: an unknown shape, or a tessellation outside the shape's ranges.
    """
    if shape not in SHAPES:
        raise MeshError(_("unknown shape '{shape}' (known: {known})").format(
            shape=shape, known=', '.join(SHAPES)))
    info = SHAPES[shape]
    tess = info.default if tessellation is None else tuple(tessellation)
    if len(tess) != len(info.params) or not all(
            isinstance(t, (int, np.integer)) and not isinstance(t, bool) and lo <= t <= hi
            for t, lo, hi in zip(tess, info.low, info.high, strict=True)):
        ranges = ", ".join(f"{p} {lo}..{hi}" for p, lo, hi in
                           zip(info.params, info.low, info.high, strict=True))
        raise MeshError(_("{shape}: tessellation {tessellation} does not fit ({ranges})").format(
            shape=shape, tessellation=list(tess), ranges=ranges))
    built = _BUILDERS[shape](*(int(t) for t in tess))
    v, f, n = built[:3]
    colors = built[3] if len(built) > 3 else None
    return Mesh(v, f, n, colors, shape)


# --------------------------------------------------------------------------------------------
# Mesh files
# --------------------------------------------------------------------------------------------


def _reason(e: BaseException, kind: str) -> str:
    """What trimesh's exception means, or its first line where that is clear enough.

    trimesh fails on a damaged file with whatever its parser hit (an IndexError, a failed
    unpack, a missing optional module it would use for some other variant of the format):
    those say nothing about the file, so the message says what they mean.
    """
    text = str(e).strip().splitlines()
    first = text[0] if text and text[0] else type(e).__name__
    if isinstance(e, ImportError) or "No module named" in first:
        return _("not a {kind} file it can read (trimesh wanted an optional module for it: "
                 "{module})").format(kind=kind, module=printable(first, 60))
    if isinstance(e, json.JSONDecodeError):
        return _("not a valid {kind} file (damaged JSON: {what})").format(
            kind=kind, what=printable(first, 80))
    if isinstance(e, (IndexError, struct.error)) or "unpack" in first:
        return _("not a valid {kind} file (truncated or damaged?)").format(kind=kind)
    if isinstance(e, (FileNotFoundError, UserFileError)):
        return _("a file it refers to cannot be read: {what}").format(what=printable(first, 100))
    return printable(first, 120)


def _obj_zero_index_line(data: bytes) -> int | None:
    """The line (1-based) of the first OBJ face using vertex index 0, or None.

    OBJ counts vertices from 1 (negative indices count back from the last): a 0 is an error
    that trimesh silently turns into another face. Vectorized, as a file can have millions
    of faces: a " 0" token followed by a separator, on a line that starts with "f ".
    """
    a = np.frombuffer(data + b"\n", dtype=np.uint8)
    blank = (a == ord(" ")) | (a == ord("\t"))
    after = blank | (a == ord("/")) | (a == ord("\n")) | (a == ord("\r"))
    zeros = np.flatnonzero(blank[:-2] & (a[1:-1] == ord("0")) & after[2:]) + 1
    if not len(zeros):
        return None
    newlines = np.flatnonzero(a == ord("\n"))
    line = np.searchsorted(newlines, zeros)  # newlines before each zero: its line - 1
    starts = np.where(line > 0, newlines[np.maximum(line - 1, 0)] + 1, 0)
    face = (a[starts] == ord("f")) & blank[np.minimum(starts + 1, len(a) - 1)]
    hits = line[face]
    return int(hits[0]) + 1 if len(hits) else None


def _precheck(data: bytes, suffix: str, name: str) -> None:
    """Problems a file's bytes show before trimesh parses them (faster, and clearer)."""
    if not data:
        raise MeshError(_("{name}: empty mesh: cannot read anything from a file of 0 bytes").format(
            name=name))
    if suffix == ".obj":
        line = _obj_zero_index_line(data)
        if line is not None:
            raise MeshError(_("{name}: line {line}: face index 0 (OBJ counts vertices from "
                              "1)").format(name=name, line=line))
    elif suffix == ".stl" and len(data) >= 84 and not (
            data[:5].lower() == b"solid" and b"facet" in data[:4096]):
        count = struct.unpack_from("<I", data, 80)[0]
        if count > MESH_TRIANGLE_LIMIT:
            raise MeshError(_("{name}: {count} triangles; at most {limit} (simplify the mesh "
                              "first)").format(
                name=name, count=count, limit=MESH_TRIANGLE_LIMIT))
        if len(data) < 84 + 50 * count:
            raise MeshError(_("{name}: truncated binary STL: its header says {count} triangles "
                              "({header_size}), the file has {file_size}").format(
                name=name, count=count, header_size=size_text(84 + 50 * count),
                file_size=size_text(len(data))))
    elif suffix == ".glb" and len(data) < 20:
        raise MeshError(_("{name}: not a valid GLB file ({size} bytes; truncated?)").format(
            name=name, size=len(data)))


def _material_color(material: Any) -> np.ndarray | None:
    """RGBA of a material's diffuse colour when the file gave one, else None."""
    from trimesh.visual.material import PBRMaterial, SimpleMaterial

    if isinstance(material, PBRMaterial):
        factor = material.baseColorFactor
        return None if factor is None else np.asarray(material.main_color) / 255.0
    if isinstance(material, SimpleMaterial):
        # trimesh gives a UV-mapped mesh without a material file an "empty" material (a grey
        # 2x2 image, default diffuse); only a Kd read from an MTL file is the file's colour.
        if any(str(key).lower() == "kd" for key in material.kwargs):
            return np.asarray(material.diffuse) / 255.0
    return None


@dataclass
class _Part:
    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray | None
    colors: np.ndarray | None


def _part(geom: Any, transform: np.ndarray | None, name: str) -> _Part:
    # The normals first, before anything can make trimesh compute them: it stores normals
    # read from the file in its cache and computes them only when asked, so a cached entry
    # right after loading means the file had them (OBJ vn, PLY nx/ny/nz, glTF NORMAL).
    file_n = geom._cache["vertex_normals"] if "vertex_normals" in geom._cache else None
    v = np.array(geom.vertices, dtype=np.float64).reshape(-1, 3)
    f = np.array(geom.faces, dtype=np.int64).reshape(-1, 3)
    n = None if file_n is None else np.array(file_n, dtype=np.float64).reshape(-1, 3)
    if n is not None and n.shape != v.shape:
        n = None
    if len(f) and (f.min() < 0 or f.max() >= len(v)):
        raise MeshError(_('{name}: face index out of range').format(name=name))
    if not np.isfinite(v).all():
        raise MeshError(_("{name}: non-finite vertex coordinates (NaN or infinity)").format(
            name=name))
    colors = None
    visual = geom.visual
    kind = getattr(visual, "kind", None)
    if kind == "vertex":
        colors = np.asarray(visual.vertex_colors, dtype=np.float64)[:, :4] / 255.0
    elif kind == "face":
        # One colour per face: give each face its own three vertices so no colour bleeds
        # (this is the one case where the file's vertex order is not kept).
        fc = np.asarray(visual.face_colors, dtype=np.float64)[:, :4] / 255.0
        v = v[f].reshape(-1, 3)
        n = None if n is None else n[f].reshape(-1, 3)
        colors = np.repeat(fc, 3, axis=0)
        f = np.arange(len(v)).reshape(-1, 3)
    elif kind == "texture":
        rgba = _material_color(visual.material)
        if rgba is not None:
            colors = np.tile(rgba, (len(v), 1))
    if transform is not None and not np.array_equal(transform, np.eye(4)):
        m = np.asarray(transform, dtype=np.float64)
        with np.errstate(all="ignore"):
            v = v @ m[:3, :3].T + m[:3, 3]
        if not np.isfinite(v).all():
            raise MeshError(_("{name}: non-finite vertex coordinates after the node "
                              "transform").format(name=name))
        if n is not None:
            try:
                n = nrm.transform_normals(m, n)
            except nrm.SingularMatrixError:
                raise MeshError(_("{name}: a node transform is singular (flattens a part)").format(
                    name=name)) \
                    from None
        if np.linalg.det(m[:3, :3]) < 0:
            f = f[:, ::-1]  # a mirroring transform turns the winding round
    return _Part(v, f, n, colors)


def _resolver(folder: Path) -> Any:
    """The resolver trimesh reads the files a mesh refers to (MTL, textures, glTF buffers).

    It reads them as the mesh itself is read (regular files only, never blocking, at most
    MESH_FILE_LIMIT), inside the mesh's folder as trimesh allows.
    """
    from trimesh.resolvers import FilePathResolver

    class SafeResolver(FilePathResolver):
        def get(self, name: str) -> bytes:
            for candidate in (name.strip(), name.strip().lstrip("/"), os.path.split(name)[-1]):
                try:
                    path = self.absolute(candidate)
                except ValueError:
                    continue
                if path.exists():
                    return read_user_file(path, "file a mesh refers to", MESH_FILE_LIMIT)
            self.absolute(name)  # raises trimesh's clear error for a name outside the folder
            raise FileNotFoundError(name)

    return SafeResolver(str(folder) + os.sep)


def _read_parts(data: bytes, path: Path, name: str) -> list[_Part]:
    import trimesh

    kind = path.suffix.lstrip(".").upper()
    _precheck(data, path.suffix.lower(), name)
    try:
        # trimesh's own arithmetic on arbitrary input is none of ours to police: its result
        # is checked below (finite, in range).
        with np.errstate(all="ignore"):
            loaded = trimesh.load(io.BytesIO(data), file_type=path.suffix.lower().lstrip("."),
                                  resolver=_resolver(path.parent), process=False)
    except Exception as e:  # trimesh raises anything (ValueError, IndexError, struct.error...)
        raise MeshError(_("{name}: cannot read: {reason}").format(
            name=name, reason=_reason(e, kind))) from None
    if isinstance(loaded, trimesh.Scene):
        items = []
        for node in loaded.graph.nodes_geometry:
            transform, geom_name = loaded.graph[node]
            items.append((loaded.geometry[geom_name], transform))
    else:
        items = [(loaded, None)]
    parts, others = [], []
    triangles = sum(len(g.faces) for g, _ in items if isinstance(g, trimesh.Trimesh))
    if triangles > MESH_TRIANGLE_LIMIT:
        raise MeshError(_("{name}: {triangles} triangles; at most {limit} (simplify the mesh "
                          "first)").format(
            name=name, triangles=triangles, limit=MESH_TRIANGLE_LIMIT))
    for geom, transform in items:
        if isinstance(geom, trimesh.Trimesh):
            if len(geom.faces):
                parts.append(_part(geom, transform, name))
            elif len(geom.vertices):
                others.append("a point cloud?")
        elif isinstance(geom, trimesh.PointCloud):
            if len(geom.vertices):
                others.append("a point cloud?")
        elif len(getattr(geom, "vertices", ())):
            others.append("lines only?")
    if not parts:
        if others:
            raise MeshError(_('{name}: no triangles ({what})').format(name=name, what=others[0]))
        raise MeshError(_("{name}: empty mesh (nothing read; not a valid {kind} file?)").format(
            name=name, kind=kind))
    return parts


def load_mesh_file(path: str | Path, normals: str = "auto") -> Mesh:
    """Read a mesh file, unitized (bounding box centred, largest extent 2).

    A scene (glTF, an OBJ with several objects) becomes one mesh, each part moved by its
    node transform. Vertex order is the file's (as trimesh reads it, ``process=False``),
    except that faces with their own colours get their own vertices.

    Args:
        path: An OBJ, STL, PLY, OFF, GLB or glTF file.
        normals: "file" (the file's vertex normals; an error if it has none), "auto" (the
            file's, else "average"), or "average" / "area" / "angle" (computed on the mesh
            welded by position). The file's normals are kept bit-exact when unit to
            :data:`FILE_UNIT_TOLERANCE`, else normalized; zero or non-finite ones are
            replaced by "average" ones. STL and OFF carry no vertex normals.

    Returns:
        The mesh; ``colors`` from vertex colours, face colours or a material's diffuse colour
        (textures are not sampled), None if the file has none.

    Raises:
        MeshError: one line naming the file: missing, unsupported type, unreadable, empty,
            no triangles, non-finite coordinates, zero extent, or no normals for "file".
    """
    try:
        path = user_path(path)
    except UserFileError as e:
        raise MeshError(str(e)) from None
    name = display_path(path)
    if normals not in FILE_NORMALS:
        hint = " " + _("(a mesh file has no analytic normals)") if normals == "analytic" else ""
        raise MeshError(_("{name}: normals = '{normals}' is not allowed for a file{hint} "
                          "(allowed: {allowed})").format(
            name=name, normals=normals, hint=hint, allowed=', '.join(FILE_NORMALS)))
    suffix = path.suffix.lower()
    if suffix not in SUPPORTED_SUFFIXES:
        raise MeshError(_("{name}: unsupported file type '{suffix}' (supported: "
                          "{supported})").format(
            name=name, suffix=printable(path.suffix, 20) or _("(none)"),
            supported=', '.join(SUPPORTED_SUFFIXES)))
    try:
        data = read_user_file(path, N_("mesh file"), MESH_FILE_LIMIT)
    except UserFileError as e:
        raise MeshError(str(e)) from None
    parts = _read_parts(data, path, name)
    del data
    offsets = np.cumsum([0] + [len(p.vertices) for p in parts])
    v = np.concatenate([p.vertices for p in parts])
    f = np.concatenate([p.faces + o for p, o in zip(parts, offsets[:-1], strict=True)])
    v = _unitize(v, name)
    have_n = [p.normals is not None for p in parts]
    if normals == "file" and not all(have_n):
        which = "" if len(parts) == 1 else " " + _("(in {n} of {m} parts)").format(
            n=have_n.count(False), m=len(parts))
        raise MeshError(_("{name}: has no vertex normals{which}; use normals = \"auto\" or "
                          "\"average\"").format(
            name=name, which=which))
    if normals in ("file", "auto") and all(have_n):
        n = np.concatenate([p.normals for p in parts])
        length = np.linalg.norm(n, axis=1)
        ok = np.isfinite(length) & (length > 0)
        # Normals the file stores as unit stay bit-exact: "file" means the file's values.
        rescale = ok & (np.abs(length - 1.0) > FILE_UNIT_TOLERANCE)
        n[rescale] /= length[rescale, None]
        if not ok.all():
            n[~ok] = welded_vertex_normals(v, f, "average")[~ok]
    else:
        n = welded_vertex_normals(v, f, "average" if normals in ("file", "auto") else normals)
    colors = None
    if any(p.colors is not None for p in parts):
        colors = np.concatenate([p.colors if p.colors is not None
                                 else np.tile(DEFAULT_COLOR, (len(p.vertices), 1))
                                 for p in parts])
        colors = np.clip(colors, 0.0, 1.0)
    return Mesh(v, f, n, colors, path.name)


# --------------------------------------------------------------------------------------------
# The scene's model
# --------------------------------------------------------------------------------------------

#: How many meshes :func:`mesh_for_model` keeps (a 512-division cube is ~200 MB).
CACHE_SIZE = 8


@functools.lru_cache(maxsize=CACHE_SIZE)
def _shape_cached(shape: str, tessellation: tuple[int, ...], normals: str) -> Mesh:
    mesh = build_shape(shape, tessellation)
    if normals in ("auto", "analytic"):
        return mesh
    n = welded_vertex_normals(mesh.vertices, mesh.faces, normals)
    return Mesh(mesh.vertices, mesh.faces, n, mesh.colors, mesh.name)


@functools.lru_cache(maxsize=CACHE_SIZE)
def _file_cached(path: str, mtime_ns: int, size: int, normals: str) -> Mesh:
    # mtime and size are part of the key only so that an edited file is read again.
    return load_mesh_file(path, normals)


def mesh_key(model: Model, mode: str = "gouraud") -> tuple:
    """What decides which mesh :func:`mesh_for_model` gives: shape or file, normals, tessellation.

    Equal keys mean the same vertices and triangles: the renderer's buffers and a probed
    triangle's index follow it.
    """
    tess = model.tessellation_or_default(mode) if model.path is None else None
    return (model.shape, model.path, model.normals, tess)


def mesh_for_model(model: Model, mode: str = "gouraud") -> Mesh:
    """The mesh a scene's model draws, with its normals mode applied; cached.

    Shapes: "auto" and "analytic" give the exact normals; "average" / "area" / "angle" are
    computed on the welded mesh. Files: see :func:`load_mesh_file`. The result is shared with
    every other caller asking for the same model (arrays read-only): never mutate it.
    ``model.vertex_colors`` is the renderer's switch; the mesh keeps its colours either way.
    ``mode`` (the shading mode) picks the default tessellation when the model has none.

    Raises:
        MeshError: as :func:`build_shape` and :func:`load_mesh_file`; also "file" normals
            for a built-in shape.
    """
    if model.path is None:
        if model.normals not in SHAPE_NORMALS:
            raise MeshError(_("{shape}: normals = '{normals}' is not allowed for a built-in "
                              "shape (allowed: {allowed})").format(
                shape=model.shape, normals=model.normals, allowed=', '.join(SHAPE_NORMALS)))
        tess = tuple(int(t) for t in model.tessellation_or_default(mode))
        return _shape_cached(model.shape, tess, model.normals)
    try:
        path, st = stat_user_file(model.path, N_("mesh file"))
    except UserFileError as e:
        raise MeshError(str(e)) from None
    return _file_cached(str(path), st.st_mtime_ns, st.st_size, model.normals)


def check_picked_vertex(model: Model, mesh: Mesh, name: str = "scene") -> None:
    """A scene's ``model.picked_vertex`` must name a vertex of its mesh (or be -1).

    Raises:
        MeshError: one line naming the scene, the key, the value and the allowed range.
    """
    k, count = model.picked_vertex, len(mesh.vertices)
    if not -1 <= k < count:
        raise MeshError(_("{name}: model.picked_vertex = {k}: out of range (allowed: -1..{last}: "
                          "this model has {count} vertices; -1: none)").format(
            name=name, k=k, last=count - 1, count=count))


def clear_cache() -> None:
    """Forget every cached mesh (tests; freeing memory)."""
    _shape_cached.cache_clear()
    _file_cached.cache_clear()
