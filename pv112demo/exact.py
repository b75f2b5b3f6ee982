"""Exact surfaces: the coarse proxy meshes that the exact sphere and torus are drawn over.

With ``[model] surface = "exact"`` (per-fragment shading only) the model is not its
triangles: a few dozen triangles that enclose the true surface are rasterized, and each of
their fragments intersects the eye's ray with the sphere or torus (``shaders/exact.glsl``),
lights the exact point with its exact normal and writes its depth. What the picture costs is
then the pixels, not the tessellation: the error is the float32 arithmetic of one pixel, as a
mesh's is only at hundreds of thousands of triangles (BENCHMARKS.md).

A proxy is *convex* and encloses the surface with a small margin. Only its back faces are
drawn (front faces culled): a ray that meets a convex solid leaves it exactly once, whether
the eye is outside it or inside, so every pixel the surface covers is shaded exactly once.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from pv112demo.meshes import TORUS_RING_RADIUS, TORUS_TUBE_RADIUS, Mesh, build_shape
from pv112demo.scene import SHAPES

#: The shapes with an exact form (``ShapeInfo.exact``).
EXACT_SHAPES = tuple(name for name, info in SHAPES.items() if info.exact)
SPHERE_RADIUS = 1.0
#: How much larger than the surface a proxy is (relative): rasterization and interpolation
#: must never cut off a pixel whose ray touches the surface.
PROXY_MARGIN = 1.0e-3
#: Sides of the torus's prism.
TORUS_PROXY_SIDES = 16


def _face_normals(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _sphere_proxy() -> tuple[np.ndarray, np.ndarray]:
    """An icosphere (80 faces) scaled until every face is outside the unit sphere."""
    ico = build_shape("icosphere", (1,))
    v, f = np.array(ico.vertices), np.array(ico.faces)
    inradius = float((_face_normals(v, f) * v[f[:, 0]]).sum(axis=1).min())
    return v * (SPHERE_RADIUS * (1.0 + PROXY_MARGIN) / inradius), f


def _torus_proxy() -> tuple[np.ndarray, np.ndarray]:
    """A prism about z whose sides are outside the ring's outer circle, its caps the tube's."""
    n = TORUS_PROXY_SIDES
    outer = (TORUS_RING_RADIUS + TORUS_TUBE_RADIUS) * (1.0 + PROXY_MARGIN)
    radius = outer / math.cos(math.pi / n)  # the polygon's sides touch the circle
    half = TORUS_TUBE_RADIUS * (1.0 + PROXY_MARGIN)
    a = 2.0 * math.pi * np.arange(n) / n
    ring = np.stack([radius * np.cos(a), radius * np.sin(a)], axis=1)
    v = np.vstack([np.column_stack([ring, np.full(n, -half)]),
                   np.column_stack([ring, np.full(n, half)])])
    faces = []
    for k in range(n):
        j = (k + 1) % n
        faces += [(k, j, n + j), (k, n + j, n + k)]                # side, outward
    faces += [(0, k + 1, k) for k in range(1, n - 1)]              # bottom (-z), outward
    faces += [(n, n + k, n + k + 1) for k in range(1, n - 1)]      # top (+z), outward
    return v, np.array(faces)


def exact_normal(shape: str, p: np.ndarray) -> np.ndarray:
    """The outward unit normals of an exact shape at object-space points ``p`` (N, 3).

    As ``shaders/exact.glsl``'s ``surface_normal``: the sphere's is the point itself, the
    torus's points away from the nearest point of its ring's centre circle.

    Raises:
        ValueError: the shape has no exact form.
    """
    p = np.asarray(p, dtype=np.float64).reshape(-1, 3)
    if shape == "sphere":
        n = p.copy()
    elif shape == "torus":
        rho = np.hypot(p[:, 0], p[:, 1])
        safe = np.where(rho > 0, rho, 1.0)
        ring = np.stack([np.where(rho > 0, p[:, 0] / safe, 1.0) * TORUS_RING_RADIUS,
                         np.where(rho > 0, p[:, 1] / safe, 0.0) * TORUS_RING_RADIUS,
                         np.zeros(len(p))], axis=1)
        n = p - ring
    else:
        raise ValueError(f"no exact form for {shape!r} (only {', '.join(EXACT_SHAPES)})")
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(length > 0, length, 1.0)


@functools.cache
def proxy_mesh(shape: str) -> Mesh:
    """The convex proxy of an exact shape: counter-clockwise seen from outside.

    Its normals point outwards from the centre; the exact path computes its own.

    Raises:
        ValueError: the shape has no exact form.
    """
    if shape not in EXACT_SHAPES:
        raise ValueError(f"no exact form for {shape!r} (only {', '.join(EXACT_SHAPES)})")
    v, f = _sphere_proxy() if shape == "sphere" else _torus_proxy()
    normals = v / np.linalg.norm(v, axis=1, keepdims=True)
    return Mesh(v, f, normals, name=f"{shape} (exact, proxy)")
