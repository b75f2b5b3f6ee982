"""The built-in shapes with their exact (analytic) normals (the table in :mod:`pv112demo.meshes`).

The torus is glutSolidTorus's; the teapot is Newell's Bezier patches; the soccer ball a
truncated icosahedron with per-vertex colours; the prism is there for the vertex weightings.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pv112demo import normals as nrm
from pv112demo.i18n import _
from pv112demo.meshes.mesh import Mesh, MeshError, _unit, _unitize
from pv112demo.scene import SHAPES

#: The soccer ball's patches (its Ka and Kd through GL_COLOR_MATERIAL). White is GL's default
#: diffuse 0.8, not 1: with the tutor's light the ball's lit side then reads as the tutor's
#: screenshot does (grey-white with a highlight, not a saturated white disc).
SOCCER_WHITE = (0.8, 0.8, 0.8, 1.0)
SOCCER_BLACK = (0.1, 0.1, 0.1, 1.0)
TORUS_TUBE_RADIUS = 0.25
TORUS_RING_RADIUS = 0.75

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


