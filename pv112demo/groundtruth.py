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

from pv112demo.exact import EXACT_SHAPES, exact_normal
from pv112demo.meshes import TORUS_RING_RADIUS, TORUS_TUBE_RADIUS
from pv112demo.normals import normal_matrix
from pv112demo.scene import Scene
from pv112demo.shading import safe_normalize, shade
from pv112demo.transforms import eye_to_world, model_matrix


@dataclass
class GroundTruth:
    """The exact picture.

    Attributes:
        color: (H, W, 4) float64 lit colour (background where nothing is hit).
        covered: (H, W) bool, the pixels whose ray hits the surface.
        position: (H, W, 3) world-space hit points (NaN-free: zeros where not covered).
        normal: (H, W, 3) exact unit normals there (outward).
        front: (H, W) bool, where the ray meets the surface's outside (covered pixels).
    """

    color: np.ndarray
    covered: np.ndarray
    position: np.ndarray
    normal: np.ndarray
    front: np.ndarray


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


def _sphere_hit(o: np.ndarray, d: np.ndarray, t_min: np.ndarray,
                t_max: np.ndarray) -> np.ndarray:
    """The first t in (t_min, t_max) of |o + t d| = 1 (|d| = 1), or inf."""
    b = d @ o
    c = o @ o - 1.0
    disc = b * b - c
    t = np.full(d.shape[0], np.inf)
    ok = disc >= 0
    sq = np.sqrt(np.where(ok, disc, 0.0))
    t0, t1 = -b - sq, -b + sq
    first = np.where(t0 > t_min, t0, t1)
    keep = ok & (first > t_min) & (first < t_max)
    t[keep] = first[keep]
    return t


def _torus_sdf(p: np.ndarray) -> np.ndarray:
    q = np.hypot(p[..., 0], p[..., 1]) - TORUS_RING_RADIUS
    return np.hypot(q, p[..., 2]) - TORUS_TUBE_RADIUS


def _torus_f(p: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """f(p) = (|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + y^2) and its derivative along d."""
    big, small = TORUS_RING_RADIUS, TORUS_TUBE_RADIUS
    k = np.sum(p * p, axis=-1) + big * big - small * small
    f = k * k - 4 * big * big * (p[..., 0] ** 2 + p[..., 1] ** 2)
    df = 4 * k * np.sum(p * d, axis=-1) - 8 * big * big * (p[..., 0] * d[..., 0]
                                                           + p[..., 1] * d[..., 1])
    return f, df


def _torus_hit(o: np.ndarray, d: np.ndarray, t_min: np.ndarray,
               t_max: np.ndarray) -> np.ndarray:
    """The first t in (t_min, t_max) on the torus: its quartic's roots, polished by Newton.

    From the bounding sphere's entry (coefficients of order 1), the quartic's four roots
    are the eigenvalues of its companion matrix; the real ones (and the real parts of the
    nearly real pairs a grazing ray gives) are polished by Newton on f and kept where the
    ray really is on the surface (or, for a pair, dips into the torus). Sphere tracing would
    need thousands of steps along a grazing ray: it missed some silhouette pixels.
    """
    big, small = TORUS_RING_RADIUS, TORUS_TUBE_RADIUS
    t = np.full(d.shape[0], np.inf)
    entry = _bounding_entry(o, d, big + small)
    idx = np.flatnonzero(np.isfinite(entry))
    if not idx.size:
        return t
    t0, dd, lo, hi = entry[idx], d[idx], t_min[idx], t_max[idx]
    oo = o + t0[:, None] * dd
    m, n = np.sum(oo * oo, axis=1), np.sum(oo * dd, axis=1)
    k = 0.5 * (m - big * big - small * small)
    r2 = big * big
    coeffs = np.stack([4 * n, 4 * (n * n + k + r2 * dd[:, 2] ** 2),
                       8 * (n * k + r2 * oo[:, 2] * dd[:, 2]),
                       4 * (k * k + r2 * oo[:, 2] ** 2 - r2 * small * small)], axis=1)
    companion = np.zeros((len(idx), 4, 4))
    companion[:, 0, :] = -coeffs
    companion[:, 1, 0] = companion[:, 2, 1] = companion[:, 3, 2] = 1.0
    roots = np.linalg.eigvals(companion)
    s = roots.real.copy()
    nearly_real = np.abs(roots.imag) <= 1e-5 * (1.0 + np.abs(s))
    dips = _torus_f(oo[:, None, :] + s[..., None] * dd[:, None, :], dd[:, None, :])[0] <= 0.0
    for _ in range(6):
        f, df = _torus_f(oo[:, None, :] + s[..., None] * dd[:, None, :], dd[:, None, :])
        safe = np.abs(df) > 1e-300
        s -= np.clip(np.where(safe, f / np.where(safe, df, 1.0), 0.0), -1e-3, 1e-3)
    on = np.abs(_torus_sdf(oo[:, None, :] + s[..., None] * dd[:, None, :])) < 1e-9
    valid = nearly_real & (on | dips) & (s > (lo - t0)[:, None]) & (s < (hi - t0)[:, None])
    first = np.where(valid, s, np.inf).min(axis=1)
    t[idx] = t0 + first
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


def ground_truth(scene: Scene, size: tuple[int, int]) -> GroundTruth:
    """Ray-cast the scene's exact sphere or torus and light it with the core.

    The rays go into object space through the inverse model matrix (any affine one), the
    first hit between the near and far planes is kept (as GL clips), its facing is the ray's
    side of the surface (inside a sphere the eye sees back faces) and the core lights it.

    Raises:
        ValueError: the scene's model is not one with an exact surface here.
    """
    shape = scene.model.shape
    if scene.model.path is not None or shape not in EXACT_SHAPES:
        raise ValueError(f"no exact surface for {shape!r} (only {EXACT_SHAPES})")
    w, h = size
    eye, d = pixel_rays(scene, size)
    d = d.reshape(-1, 3)
    model = model_matrix(scene.model)
    # object space: the rays mapped by M^-1 (T R S: a scaled sphere is an exact ellipsoid);
    # directions renormalized, so t counts object-space units
    inverse = np.linalg.inv(model)
    o_obj = inverse[:3, :3] @ eye + inverse[:3, 3]
    d_obj = d @ inverse[:3, :3].T
    stretch = np.linalg.norm(d_obj, axis=1)  # object units per world unit along each ray
    d_obj /= stretch[:, None]
    # The near and far planes, as ray parameters: eye-space depth is t (d . forward).
    cam = scene.camera
    forward = -eye_to_world(cam)[:3, 2]
    along = d @ forward
    t_min, t_max = cam.near / along * stretch, cam.far / along * stretch
    t = (_sphere_hit(o_obj, d_obj, t_min, t_max) if shape == "sphere"
         else _torus_hit(o_obj, d_obj, t_min, t_max))
    covered = np.isfinite(t)
    p_obj = o_obj + np.where(covered, t, 0.0)[:, None] * d_obj
    n_obj = np.where(covered[:, None],
                     exact_normal(shape, np.where(covered[:, None], p_obj, 1.0)), 0.0)
    front = np.sum(n_obj * d_obj, axis=1) < 0.0
    p = p_obj @ model[:3, :3].T + model[:3, 3]
    # The exact surface's normal: always the inverse transpose (the truth, whatever matrix
    # the scene's renderer is told to use).
    n = safe_normalize(n_obj @ normal_matrix(model).T)
    color = np.zeros((w * h, 4))
    color[:, :3] = scene.shading.background
    color[:, 3] = 1.0
    if covered.any():
        lit = shade(scene, p[covered], n[covered], front[covered])
        color[covered] = lit.color
    return GroundTruth(color.reshape(h, w, 4), covered.reshape(h, w), p.reshape(h, w, 3),
                       n.reshape(h, w, 3), front.reshape(h, w) & covered.reshape(h, w))
