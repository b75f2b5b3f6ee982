"""GPU against the float64 core, per fragment, through a G-buffer.

The G-buffer pass rasterizes exactly what the lit pass does (the same vertex shader) and
writes, per pixel, the world position, the interpolated normal, the facing and the
interpolated vertex colour in float32. The core, evaluated on those inputs, predicts every
covered pixel of the lit image: they may differ by float32 arithmetic and the 8-bit rounding
of the framebuffer, and, at points lying on a discontinuity of the equation (the n.L = 0
switch of the specular term, a spot cone's edge, a toon threshold), by which side float32
and float64 land on. A pixel that disagrees there is excused and counted; every other pixel
must be within 1/255.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pv112demo.gpu.views import RenderTarget, render_screen_view
from pv112demo.scene import Scene
from pv112demo.shading import Lighting, shade, spot_cos_cutoff

#: How close (in cosine) to a discontinuity a point must be to be excluded.
DISCONTINUITY_MARGIN = 1e-4


@dataclass
class GBuffer:
    position: np.ndarray   # (H, W, 3) world
    normal: np.ndarray     # (H, W, 3) interpolated, not normalized
    front: np.ndarray      # (H, W) bool
    color: np.ndarray      # (H, W, 4) interpolated vertex colour
    covered: np.ndarray    # (H, W) bool


@dataclass
class Comparison:
    covered: int
    compared: int
    excluded: int
    max_error: float       # in 1/255 units
    worst_pixel: tuple[int, int] | None
    finite: bool

    def __str__(self) -> str:
        return (f"{self.compared} px compared, {self.excluded} differing on a discontinuity "
                f"(of {self.covered} covered), max error {self.max_error:.3f}/255")


def gbuffer(headless, scene: Scene, size: tuple[int, int]) -> GBuffer:
    target = RenderTarget(headless.ctx, size, color_format="f4", attachments=3)
    try:
        render_screen_view(headless.renderer, scene, target, mode="gbuffer")
        pos, nrm, col = (target.read(i) for i in range(3))
    finally:
        target.release()
    covered = pos[..., 3] != 0.0
    return GBuffer(pos[..., :3].astype(np.float64), nrm[..., :3].astype(np.float64),
                   pos[..., 3] > 0.0, col.astype(np.float64), covered)


def near_discontinuity(scene: Scene, lit: Lighting, margin: float = DISCONTINUITY_MARGIN):
    """Points where float32 and float64 may land on different sides of a step."""
    bad = np.zeros(lit.color.shape[0], dtype=bool)
    for i, light in scene.enabled_lights():
        bad |= np.abs(lit.n_dot_l[i]) < margin
        if light.is_spot:
            bad |= np.abs(lit.spot_cos[i] - spot_cos_cutoff(light.spot_cutoff)) < margin
    if lit.toon_intensity is not None:
        for t in scene.shading.toon_thresholds:
            bad |= np.abs(lit.toon_intensity - t) < margin
    return bad


def compare_with_core(headless, scene: Scene, size: tuple[int, int] = (160, 120),
                      general: bool = False) -> Comparison:
    """Render the scene lit and as a G-buffer; compare every covered pixel with the core."""
    image = headless.render(scene, "screen", size, general=general)
    gb = gbuffer(headless, scene, size)
    mask = gb.covered
    mesh_colors = headless.renderer.gpu_mesh(scene).has_colors and scene.model.vertex_colors
    with np.errstate(under="ignore"):
        lit = shade(scene, gb.position[mask], gb.normal[mask], gb.front[mask],
                    colors=gb.color[mask] if mesh_colors else None)
    got = image[mask].astype(np.float64) / 255.0
    err = np.abs(got - lit.color).max(axis=1) * 255.0
    # Only a pixel that disagrees *and* lies on a discontinuity is excused; one that agrees
    # counts as compared wherever it is.
    skip = near_discontinuity(scene, lit) & (err > 1.0)
    ok = ~skip
    worst = None
    if ok.any():
        idx = np.flatnonzero(mask)[np.flatnonzero(ok)[np.argmax(err[ok])]]
        worst = divmod(int(idx), size[0])
    return Comparison(int(mask.sum()), int(ok.sum()), int(skip.sum()),
                      float(err[ok].max(initial=0.0)), worst,
                      bool(np.isfinite(lit.color).all() and np.isfinite(gb.position).all()))


def gouraud_vertex_colors(headless, scene: Scene, general: bool = False):
    """Per-vertex (front, back) colours of the Gouraud vertex shader, by transform feedback.

    Returns:
        (front (V, 4), back (V, 4), world positions (V, 3), world normals (V, 3) as the
        scene's normal matrix makes them, colors).
    """
    import moderngl

    from pv112demo.gpu.programs import program_sources, set_lighting_uniforms
    from pv112demo.normals import model_normal_matrix
    from pv112demo.transforms import gl_bytes, model_matrix

    ctx = headless.ctx
    r = headless.renderer
    key = r.key_for(scene, "gouraud", general)
    vs, _ = program_sources(key)
    prog = ctx.program(vertex_shader=vs, varyings=["v_front_color", "v_back_color"])
    gm = r.gpu_mesh(scene)
    mesh = gm.mesh
    m = model_matrix(scene.model)
    nm = model_normal_matrix(scene.model, m)  # the one the scene asks for, right or wrong
    prog["model"].write(gl_bytes(m))
    prog["normal_matrix"].write(gl_bytes(nm))
    if "view_projection" in prog:
        prog["view_projection"].write(gl_bytes(np.eye(4)))
    set_lighting_uniforms(prog, scene, key)
    count = len(mesh.vertices)
    out = ctx.buffer(reserve=count * 32)
    vao = ctx.vertex_array(prog, [gm.content(prog)])  # one output per vertex: no indices
    headless.target.fbo.use()  # a surfaceless context has no default framebuffer to draw in
    vao.transform(out, mode=moderngl.POINTS, vertices=count)
    data = np.frombuffer(out.read(), dtype="f4").reshape(count, 8).astype(np.float64)
    vao.release()
    out.release()
    prog.release()
    positions = mesh.vertices @ m[:3, :3].T + m[:3, 3]
    normals = mesh.normals @ nm.T
    return data[:, :4], data[:, 4:], positions, normals, mesh.colors
