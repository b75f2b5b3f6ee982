"""Ground truth for the benchmark: the exact surface, ray-cast per pixel in float64.

For the analytic sphere (radius 1) and torus (ring 0.75, tube 0.25, about z, as the built-in
shapes), every pixel's ray through its centre (as GL samples) is intersected with the exact
surface in object space (the model matrix T R S inverted: a scaled sphere is an exact
ellipsoid), and the exact point and normal are lit by the core. A mesh render is then
compared with this image: the difference is what tessellation, interpolation and float32
cost.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pv112demo.meshes import TORUS_RING_RADIUS, TORUS_TUBE_RADIUS
from pv112demo.normals import normal_matrix
from pv112demo.scene import Scene
from pv112demo.shading import safe_normalize, shade
from pv112demo.transforms import eye_to_world, model_matrix

EXACT_SHAPES = ("sphere", "torus")


@dataclass
class GroundTruth:
    """The exact picture.

    Attributes:
        color: (H, W, 4) float64 lit colour (background where nothing is hit).
        covered: (H, W) bool, the pixels whose ray hits the surface.
        position: (H, W, 3) world-space hit points (NaN-free: zeros where not covered).
        normal: (H, W, 3) exact unit normals there.
    """

    color: np.ndarray
    covered: np.ndarray
    position: np.ndarray
    normal: np.ndarray


def pixel_rays(scene: Scene, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """World-space ray origin (the eye) and unit directions through each pixel centre.

    Rows are top first, as the images read back from GL are flipped to be.
    """
    w, h = size
    cam = scene.camera
    t = math.tan(math.radians(cam.fovy) / 2.0)
    aspect = w / h
    xs = (2.0 * (np.arange(w) + 0.5) / w - 1.0) * t * aspect
    ys = (1.0 - 2.0 * (np.arange(h) + 0.5) / h) * t
    gx, gy = np.meshgrid(xs, ys)
    d_eye = np.stack([gx, gy, -np.ones_like(gx)], axis=-1)
    to_world = eye_to_world(cam)[:3, :3]
    d = d_eye @ to_world.T
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    return np.asarray(cam.eye, dtype=np.float64), d


def _sphere_hit(o: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Nearest positive t of |o + t d| = 1, or inf."""
    b = d @ o
    c = o @ o - 1.0
    disc = b * b - c
    t = np.full(d.shape[0], np.inf)
    ok = disc >= 0
    sq = np.sqrt(np.where(ok, disc, 0.0))
    t0, t1 = -b - sq, -b + sq
    near = np.where(t0 > 1e-9, t0, t1)
    t[ok & (near > 1e-9)] = near[ok & (near > 1e-9)]
    return t


def _torus_sdf(p: np.ndarray) -> np.ndarray:
    q = np.hypot(p[:, 0], p[:, 1]) - TORUS_RING_RADIUS
    return np.hypot(q, p[:, 2]) - TORUS_TUBE_RADIUS


def _torus_hit(o: np.ndarray, d: np.ndarray, iterations: int = 300) -> np.ndarray:
    """Nearest t of the torus by sphere tracing, polished by Newton on its quartic."""
    big, small = TORUS_RING_RADIUS, TORUS_TUBE_RADIUS
    t = np.full(d.shape[0], np.inf)
    bound = _bounding_entry(o, d, big + small)
    active = np.isfinite(bound)
    tt = np.where(active, bound, 0.0)
    idx = np.flatnonzero(active)
    cur = tt[idx]
    dirs = d[idx]
    done = np.zeros(len(idx), dtype=bool)
    hit = np.zeros(len(idx), dtype=bool)
    for _ in range(iterations):
        live = ~done
        if not live.any():
            break
        p = o + cur[live, None] * dirs[live]
        dist = _torus_sdf(p)
        cur[live] += dist
        converged = dist < 1e-10
        escaped = np.linalg.norm(o + cur[live, None] * dirs[live], axis=1) > big + small + 1e-6
        li = np.flatnonzero(live)
        hit[li[converged]] = True
        done[li[converged | escaped]] = True
    # Newton on f(t) = (|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + y^2): exact to float64 rounding.
    h = np.flatnonzero(hit)
    th = cur[h]
    dh = dirs[h]
    for _ in range(4):
        p = o + th[:, None] * dh
        s = np.sum(p * p, axis=1) + big * big - small * small
        f = s * s - 4 * big * big * (p[:, 0] ** 2 + p[:, 1] ** 2)
        ds = 2 * np.sum(p * dh, axis=1)
        df = 2 * s * ds - 8 * big * big * (p[:, 0] * dh[:, 0] + p[:, 1] * dh[:, 1])
        step = np.where(np.abs(df) > 1e-30, f / np.where(np.abs(df) > 1e-30, df, 1.0), 0.0)
        th = th - np.clip(step, -1e-3, 1e-3)
    t[idx[h]] = th
    return t


def _bounding_entry(o: np.ndarray, d: np.ndarray, radius: float) -> np.ndarray:
    b = d @ o
    c = o @ o - radius * radius
    disc = b * b - c
    t = np.full(d.shape[0], np.inf)
    ok = disc >= 0
    t0 = -b - np.sqrt(np.where(ok, disc, 0.0))
    t[ok] = np.maximum(t0[ok], 0.0)
    return t


def _torus_normal(p: np.ndarray) -> np.ndarray:
    rho = np.hypot(p[:, 0], p[:, 1])
    safe = np.where(rho > 0, rho, 1.0)
    center = np.stack([p[:, 0] / safe * TORUS_RING_RADIUS, p[:, 1] / safe * TORUS_RING_RADIUS,
                       np.zeros(len(p))], axis=1)
    n = p - center
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def ground_truth(scene: Scene, size: tuple[int, int]) -> GroundTruth:
    """Ray-cast the scene's exact sphere or torus and light it with the core.

    Raises:
        ValueError: the scene's model is not one with an exact surface here.
    """
    shape = scene.model.shape
    if scene.model.path is not None or shape not in EXACT_SHAPES:
        raise ValueError(f"no exact surface for {shape!r} (only {EXACT_SHAPES})")
    w, h = size
    eye, d = pixel_rays(scene, size)
    m = model_matrix(scene.model)
    # object space: the rays mapped by M^-1 (T R S: a scaled sphere is an exact ellipsoid);
    # directions renormalized, so t counts object-space units
    inv = np.linalg.inv(m)
    o_obj = inv[:3, :3] @ eye + inv[:3, 3]
    d_obj = d.reshape(-1, 3) @ inv[:3, :3].T
    d_obj /= np.linalg.norm(d_obj, axis=1, keepdims=True)
    t = _sphere_hit(o_obj, d_obj) if shape == "sphere" else _torus_hit(o_obj, d_obj)
    covered = np.isfinite(t)
    p_obj = o_obj + np.where(covered, t, 0.0)[:, None] * d_obj
    if shape == "sphere":
        n_obj = p_obj / np.linalg.norm(np.where(covered[:, None], p_obj, 1.0), axis=1,
                                       keepdims=True)
    else:
        n_obj = np.where(covered[:, None], _torus_normal(np.where(covered[:, None], p_obj,
                                                                  1.0)), 0.0)
    p = p_obj @ m[:3, :3].T + m[:3, 3]
    # The exact surface's normal: always the inverse transpose (the truth, whatever matrix
    # the scene's renderer is told to use).
    n = safe_normalize(n_obj @ normal_matrix(m).T)
    color = np.zeros((w * h, 4))
    color[:, :3] = scene.shading.background
    color[:, 3] = 1.0
    if covered.any():
        # the ray hits the outside: front faces (as the rasterizer would see them)
        lit = shade(scene, p[covered], n[covered])
        color[covered] = lit.color
    return GroundTruth(color.reshape(h, w, 4), covered.reshape(h, w), p.reshape(h, w, 3),
                       n.reshape(h, w, 3))
