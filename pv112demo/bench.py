"""Benchmark: run time against error, what specialization saves, the whole window's frames.

    python -m pv112demo.bench --tutors DIR   # the full run: rewrites BENCHMARKS.md,
                                             # bench_front.png and bench_results.json
    python -m pv112demo.bench --quick    # fewer configurations; writes to bench-quick/
                                         # (git-ignored), never the committed results
    python -m pv112demo.bench --quick --only window   # the window's frame breakdown alone
    python -m pv112demo.bench --quick --only tutors --tutors DIR   # the real window, the tutors

DIR: the 1997 tutors' sources (lightmaterial.c, lightposition.c, glm.c, glm.h, ...: the GitHub
repository cook/nate_robins_opengl_examples, extracted somewhere outside the project); without
it the real window is still timed and the report says the tutors' ratio was not measured.

Every configuration is drawn offscreen and timed with the GPU finished each frame; each is
measured in the same interleaved rounds as what it is compared with (its floor: the same
geometry in one constant colour; the other configurations of its table), so that a load spike
from another process hits all of them (:mod:`pv112demo.timing`). Times are medians; a ratio is
the median of the per-round ratios. Errors are against the ground truth: the exact sphere or
torus ray-cast per pixel in float64 and lit by the core (:mod:`pv112demo.groundtruth`), in
1/255 over the pixels both cover; the silhouette mismatch (pixels only one covers) apart.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import functools
import json
import platform
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pv112demo.gpu.headless import HeadlessRenderer
from pv112demo.gpu.renderer import Renderer
from pv112demo.gpu.views import RenderTarget, render_screen_view
from pv112demo.groundtruth import GroundTruth, ground_truth
from pv112demo.resources import SCENES_DIR
from pv112demo.scene import SHAPES, Light, Material, Model, Scene, load_scene
from pv112demo.shading import shade
from pv112demo.timing import Timing, interleaved, paired_ratio

ROOT = Path(__file__).resolve().parents[1]
BASE_SCENE = SCENES_DIR / "light_material.toml"
#: Where ``--quick`` writes (git-ignored): a quick run never replaces the committed results.
QUICK_OUTPUT = ROOT / "bench-quick"
#: What a full run writes into the repository.
RESULT_FILES = ("BENCHMARKS.md", "bench_front.png", "bench_results.json")
PARTS = ("front", "exact", "features", "lights", "core", "window", "lab", "tutors")
#: The real window against the tutors: rounds, frames a case and round, start-up pairs.
TUTOR_ROUNDS, TUTOR_FRAMES, TUTOR_STARTS = 5, 60, 7
QUICK_TUTOR_ROUNDS, QUICK_TUTOR_FRAMES, QUICK_TUTOR_STARTS = 2, 30, 3
FRONT_MODES = ("gouraud", "phong", "flat")
FULL_TESSELLATION = (8, 16, 28, 48, 64, 96, 128, 192, 256, 384, 512)
QUICK_TESSELLATION = (8, 28, 64, 256)
#: The tutors' tessellation, and the view sizes the exact surface is measured at.
TUTOR_SEGMENTS = 28
EXACT_SIZES = ((640, 480), (1280, 720))
ONE_LIGHT_SIZE = (1280, 720)


@dataclass
class Measurement:
    """One measured configuration."""

    shape: str
    mode: str
    surface: str             # "mesh" or "exact"
    tessellation: tuple[int, ...]
    lights: int
    specular: str
    program: str             # "specialized" or "general"
    triangles: int
    ms: float                # median frame time
    floor_ms: float          # the same geometry, constant colour, same rounds
    ratio: float             # median per-round ratio to the floor
    mean: float | None       # error, 1/255 units, over pixels both cover
    p99: float | None
    max: float | None
    silhouette: int | None   # pixels covered by only one of the picture and the exact surface
    covered: int | None

    @property
    def label(self) -> str:
        """The tessellation, or "exact"."""
        return "exact" if self.surface == "exact" else "x".join(map(str, self.tessellation))


def tessellation_for(shape: str, n: int) -> tuple[int, int]:
    """The tessellation of n segments around (the sphere: n / 2 stacks, square quads)."""
    return (n, n) if shape == "torus" else (n, max(2, n // 2))


def lights_for(count: int) -> list[Light]:
    """1: the tutor's light; 3: plus a directional and a spot; 8: a mix of everything."""
    base = [Light(position=(-2.0, 2.0, 2.0, 1.0), spot_direction=(1.0, -1.0, -1.0))]
    extra = [
        Light(position=(1.0, 0.5, 1.0, 0.0), diffuse=(0.4, 0.3, 0.2, 1.0),
              specular=(0.5, 0.5, 0.5, 1.0)),
        Light(position=(0.0, 2.5, 1.0, 1.0), spot_direction=(0.0, -1.0, -0.3),
              spot_cutoff=30.0, spot_exponent=8.0, diffuse=(0.2, 0.3, 0.5, 1.0),
              specular=(0.3, 0.3, 0.3, 1.0), attenuation=(1.0, 0.1, 0.05)),
    ]
    for k in range(5):
        a = 2 * np.pi * k / 5
        extra.append(Light(position=(2 * np.cos(a), 2 * np.sin(a), 1.5, 1.0 if k % 2 else 0.0),
                           diffuse=(0.15, 0.15, 0.15, 1.0), specular=(0.2, 0.2, 0.2, 1.0),
                           attenuation=(1.0, 0.05 * k, 0.0),
                           spot_cutoff=180.0 if k % 3 else 45.0,
                           spot_direction=(-np.cos(a), -np.sin(a), -0.5)))
    return (base + extra)[:count]


def bench_scene(shape: str, n: int, mode: str, lights: int = 1, specular: str = "blinn",
                surface: str = "mesh") -> Scene:
    """The Light & Material scene with the given model and settings."""
    scene = load_scene(BASE_SCENE)
    # A slight tilt, so the torus shows its inside and the sphere its rim, not edge-on poses.
    scene.model = Model(shape=shape, tessellation=tessellation_for(shape, n),
                        orientation=(0.9659258, 0.2588190, 0.0, 0.0), surface=surface)
    scene.shading = dataclasses.replace(scene.shading, mode=mode, specular=specular)
    scene.lights = lights_for(lights)
    return scene


def rounding_floor(truth: GroundTruth) -> tuple[float, float]:
    """(mean, max) error, 1/255, of the exact image itself rounded to 8 bits.

    No renderer writing an 8-bit framebuffer can do better.
    """
    c = truth.color[truth.covered][:, :3]
    err = np.abs(np.round(c * 255.0) - c * 255.0).max(axis=1)
    return float(err.mean()), float(err.max())


class Bench:
    """Measures configurations on one headless context."""

    def __init__(self, size: tuple[int, int], rounds: int) -> None:
        self.size = size
        self.rounds = rounds
        self.h = HeadlessRenderer()
        self.ctx = self.h.ctx
        self._targets: dict[tuple, RenderTarget] = {}
        self._renderers: dict[tuple, Renderer] = {}
        self._truth: dict[tuple, GroundTruth] = {}

    @property
    def renderer_name(self) -> str:
        """The GL renderer's name."""
        return self.ctx.info["GL_RENDERER"]

    def target(self, size: tuple[int, int], gbuffer: bool = False) -> RenderTarget:
        """A render target of this size (one per size and kind, kept)."""
        key = (size, gbuffer)
        if key not in self._targets:
            self._targets[key] = (RenderTarget(self.ctx, size, color_format="f4", attachments=3)
                                  if gbuffer else RenderTarget(self.ctx, size))
        return self._targets[key]

    def renderer(self, scene: Scene) -> Renderer:
        """The renderer of a scene's model (one per model).

        A renderer keeps only its current model's mesh on the GPU: frames of different models
        in one round would otherwise upload a mesh every frame.
        """
        m = scene.model
        key = (m.shape, m.path, m.normals, m.tessellation, m.surface)
        if key not in self._renderers:
            self._renderers[key] = Renderer(self.ctx)
        return self._renderers[key]

    def frame(self, scene: Scene, mode: str | None = None, general: bool = False,
              size: tuple[int, int] | None = None) -> Callable[[], None]:
        """One frame of the screen view (clear + model), the GPU finished."""
        target = self.target(size or self.size)
        renderer = self.renderer(scene)

        def draw() -> None:
            self.ctx.__enter__()  # other contexts (the app's) may have been made current since
            render_screen_view(renderer, scene, target, mode=mode, general=general)
            self.ctx.finish()
        return draw

    def measure(self, frames: dict[str, Callable[[], None]]) -> dict[str, Timing]:
        """The frames timed in the same interleaved rounds (three untimed: compile, upload)."""
        return interleaved(frames, self.rounds, warmup=3)

    def truth(self, scene: Scene, size: tuple[int, int] | None = None) -> GroundTruth:
        """The exact image (cached per model pose, lights, shading and size)."""
        size = size or self.size
        key = (scene.model.shape, scene.model.orientation, repr(scene.lights),
               scene.shading.specular, size)
        if key not in self._truth:
            self._truth[key] = ground_truth(scene, size)
        return self._truth[key]

    def error(self, scene: Scene, size: tuple[int, int] | None = None) -> tuple:
        """(mean, p99, max) in 1/255 over pixels both cover, silhouette mismatch, covered."""
        size = size or self.size
        gt = self.truth(scene, size)
        self.ctx.__enter__()
        target, gbuffer = self.target(size), self.target(size, gbuffer=True)
        render_screen_view(self.renderer(scene), scene, target)
        image = target.read().astype(np.float64) / 255.0
        render_screen_view(self.renderer(scene), scene, gbuffer, mode="gbuffer")
        covered = gbuffer.read(0)[..., 3] != 0.0
        both = covered & gt.covered
        err = np.abs(image - gt.color).max(axis=2)[both] * 255.0
        mismatch = int((covered ^ gt.covered).sum())
        if not err.size:
            return float("nan"), float("nan"), float("nan"), mismatch, 0
        return (float(err.mean()), float(np.percentile(err, 99)), float(err.max()), mismatch,
                int(both.sum()))

    def triangles(self, scene: Scene, mode: str) -> int:
        """Triangles drawn (an exact surface: its proxy's)."""
        r = self.renderer(scene)
        return r.mesh_for(scene, r.key_for(scene, mode)).mesh.triangle_count

    def row(self, scene: Scene, times: dict[str, Timing], name: str, general: bool = False,
            with_error: bool = True, size: tuple[int, int] | None = None) -> Measurement:
        """A row from timings measured together (``name`` and ``name + ' floor'``)."""
        t, floor = times[name], times[f"{name} floor"]
        mode = scene.shading.mode
        err = self.error(scene, size) if with_error else (None,) * 5
        return Measurement(scene.model.shape, mode, scene.model.surface_in(mode),
                   tuple(scene.model.tessellation or ()), len(scene.enabled_lights()),
                   scene.shading.specular, "general" if general else "specialized",
                   self.triangles(scene, mode), t.ms, floor.ms, paired_ratio(t, floor), *err)

    def with_floor(self, name: str, scene: Scene, general: bool = False,
                   size: tuple[int, int] | None = None) -> dict[str, Callable[[], None]]:
        """A configuration's frame and its floor's, to be timed together."""
        return {name: self.frame(scene, general=general, size=size),
                f"{name} floor": self.frame(scene, mode="constant", size=size)}


# --- the parts ----------------------------------------------------------------------------------


def front_rows(b: Bench, tess: tuple[int, ...]) -> list[Measurement]:
    """Error against frame time: every mode and tessellation, and the exact surfaces."""
    rows = []
    for shape in ("torus", "sphere"):
        for mode in FRONT_MODES:
            for n in tess:
                scene = bench_scene(shape, n, mode)
                rows.append(b.row(scene, b.measure(b.with_floor("x", scene)), "x"))
        exact = bench_scene(shape, TUTOR_SEGMENTS, "phong", surface="exact")
        rows.append(b.row(exact, b.measure(b.with_floor("x", exact)), "x"))
    return rows


def exact_table(b: Bench, sizes: tuple[tuple[int, int], ...]) -> list[dict]:
    """The exact surface against the tutors' mesh and the finest mesh needed, per size.

    The three (and their floors) in the same rounds: the ratios are the targets' terms.
    """
    out = []
    for size in sizes:
        for shape in ("torus", "sphere"):
            fine = SHAPES[shape].fragment_default[0]
            scenes = {"exact": bench_scene(shape, TUTOR_SEGMENTS, "phong", surface="exact"),
                      "tutor mesh": bench_scene(shape, TUTOR_SEGMENTS, "phong"),
                      "fine mesh": bench_scene(shape, fine, "phong")}
            frames: dict[str, Callable[[], None]] = {}
            for name, scene in scenes.items():
                frames |= b.with_floor(name, scene, size=size)
            times = b.measure(frames)
            rows = {name: b.row(scene, times, name, size=size) for name, scene in scenes.items()}
            out.append({
                "size": size, "shape": shape, "rows": rows,
                "rounding": rounding_floor(b.truth(scenes["exact"], size)),
                "exact_over_tutor": paired_ratio(times["exact"], times["tutor mesh"]),
                "fine_over_exact": paired_ratio(times["fine mesh"], times["exact"]),
            })
    return out


@dataclass
class Chain:
    """Scenes that each draw one feature more than the one before (the benchmark's chains).

    Attributes:
        name: What the chain shows.
        steps: What each step adds.
        scenes: One scene per step.
        general_last: The last step is the general program (every feature, uniforms decide)
            drawing the scene of the step before it.
    """

    name: str
    steps: list[str]
    scenes: list[Scene]
    general_last: bool = False


def _chain(name: str, base: Scene, edits: list[tuple[str, Callable[[Scene], None]]],
           general_last: bool = False) -> Chain:
    scenes, steps = [base.copy()], [edits[0][0]]
    for step, edit in edits[1:]:
        edit(base)
        scenes.append(base.copy())
        steps.append(step)
    if general_last:
        scenes.append(base.copy())
        steps.append("general (every feature, uniforms decide)")
    return Chain(name, steps, scenes, general_last)


def _set_light(**changes) -> Callable[[Scene], None]:
    return lambda s: s.lights.__setitem__(0, dataclasses.replace(s.lights[0], **changes))


def _set(table: str, **changes) -> Callable[[Scene], None]:
    return lambda s: setattr(s, table, dataclasses.replace(getattr(s, table), **changes))


def feature_chains() -> list[Chain]:
    """The chains: lights and flags (mesh and exact), the equation's terms, drawn normals."""
    chains = []
    for shape, surface, mode in (("torus", "mesh", "phong"), ("torus", "mesh", "gouraud"),
                                 ("sphere", "exact", "phong")):
        scene = bench_scene(shape, 64, mode, surface=surface)
        scene.material = dataclasses.replace(Material.from_preset("pewter"),
                                             specular=(0.0, 0.0, 0.0, 1.0))
        scene.lights = [Light(position=(-2.0, 2.0, 2.0, 0.0), specular=(1.0, 1.0, 1.0, 1.0))]
        chains.append(_chain(f"{shape} {surface}, {mode}: lights and flags", scene, [
            ("1 directional light, no specular", lambda s: None),
            ("+ specular", _set("material", specular=Material.from_preset("pewter").specular)),
            ("+ positional (w = 1)", _set_light(position=(-2.0, 2.0, 2.0, 1.0))),
            ("+ attenuation", _set_light(attenuation=(1.0, 0.05, 0.01))),
            ("+ spot", _set_light(spot_cutoff=60.0, spot_exponent=4.0,
                                  spot_direction=(1.0, -1.0, -1.0))),
            ("+ a second light", lambda s: s.lights.append(
                Light(position=(1.0, 0.5, 1.0, 0.0), diffuse=(0.3, 0.3, 0.3, 1.0)))),
            ("+ two-sided", _set("light_model", two_side=True)),
            ("+ local viewer", _set("light_model", local_viewer=True)),
            ("+ emission", _set("material", emission=(0.05, 0.02, 0.0, 1.0))),
        ], general_last=True))
    scene = bench_scene("torus", 64, "phong")
    scene.material = dataclasses.replace(Material.from_preset("pewter"),
                                         emission=(0.05, 0.02, 0.0, 1.0))
    scene.shading = dataclasses.replace(scene.shading, terms=())
    chains.append(_chain("torus mesh, phong: the equation's terms ([shading] terms)", scene, [
        ("no term (black)", lambda s: None),
        ("+ ambient", _set("shading", terms=("ambient",))),
        ("+ diffuse", _set("shading", terms=("ambient", "diffuse"))),
        ("+ specular", _set("shading", terms=("ambient", "diffuse", "specular"))),
        ("+ global ambient", _set("shading", terms=("global_ambient", "ambient", "diffuse",
                                                    "specular"))),
        ("+ emission", _set("shading", terms=("emission", "global_ambient", "ambient",
                                              "diffuse", "specular"))),
    ]))
    chains.append(_chain("torus mesh 64x64, gouraud: drawn normals", bench_scene(
        "torus", 64, "gouraud"), [
        ("no normals drawn", lambda s: None),
        ("+ face normals", _set("model", show_normals="face")),
        ("+ vertex normals (both)", _set("model", show_normals="both")),
    ]))
    return chains


def feature_table(b: Bench) -> list[dict]:
    """Skipping what a scene does not need: each step of a chain against the step before.

    The chain's steps and a second copy of its first (the same key twice: how far this run's
    noise moves a ratio that is 1) in one set of interleaved rounds.
    """
    out = []
    for chain in feature_chains():
        frames = {}
        for k, (step, scene) in enumerate(zip(chain.steps, chain.scenes)):
            general = chain.general_last and k == len(chain.steps) - 1
            frames[step] = b.frame(scene, general=general)
        frames["same key again"] = b.frame(chain.scenes[0])
        times = b.measure(frames)
        noise = abs(paired_ratio(times["same key again"], times[chain.steps[0]]) - 1.0)
        steps = []
        for k, (step, scene) in enumerate(zip(chain.steps, chain.scenes)):
            general = chain.general_last and k == len(chain.steps) - 1
            key = b.renderer(scene).key_for(scene, general=general).describe()
            if scene.model.show_normals != "none":
                key += f"; normals drawn: {scene.model.show_normals}"
            ratio = paired_ratio(times[step], times[chain.steps[k - 1]]) if k else None
            steps.append({"step": step, "key": key, "ms": times[step].ms,
                          "over_previous": ratio})
        out.append({"name": chain.name, "steps": steps, "noise": noise})
    return out


def lights_table(b: Bench,
                 quick: bool) -> tuple[list[Measurement], list[tuple[Measurement, float]]]:
    """Lights, specular model, specialized against general (torus 64x64)."""
    rows, speedups = [], []
    for lights in (1, 3, 8):
        for specular in ("blinn", "phong"):
            if quick and (specular == "phong" or lights == 3):
                continue
            for mode in ("gouraud", "phong"):
                scene = bench_scene("torus", 64, mode, lights, specular)
                frames = b.with_floor("s", scene) | {"g": b.frame(scene, general=True)}
                times = b.measure(frames)
                times["g floor"] = times["s floor"]
                spec = b.row(scene, times, "s", with_error=lights == 1)
                gen = b.row(scene, times, "g", general=True, with_error=False)
                rows += [spec, gen]
                speedups.append((spec, paired_ratio(times["g"], times["s"])))
    return rows, speedups


def one_directional_speedup(b: Bench, n: int = 64) -> dict:
    """Specialized against general on a one-directional-light scene, at 1280x720.

    Specialization removes per-fragment work, so it is measured where fragments dominate: a
    full-size view of the tutor's torus (64x64) lit by one directional light.
    """
    out = {}
    for mode in ("phong", "gouraud"):
        scene = bench_scene("torus", n, mode)
        scene.lights = [Light(position=(-2.0, 2.0, 2.0, 0.0))]
        times = b.measure({"s": b.frame(scene, size=ONE_LIGHT_SIZE),
                           "g": b.frame(scene, general=True, size=ONE_LIGHT_SIZE),
                           "f": b.frame(scene, mode="constant", size=ONE_LIGHT_SIZE)})
        out[mode] = {"specialized_ms": times["s"].ms, "general_ms": times["g"].ms,
                     "floor_ms": times["f"].ms, "speedup": paired_ratio(times["g"], times["s"])}
    return out


def core_cost(points: int = 200_000) -> list[dict]:
    """The CPU core per million points, float64 and float32, and their difference."""
    rng = np.random.default_rng(0)
    pos = rng.uniform(-1, 1, (points, 3))
    nrm = rng.normal(size=(points, 3))
    out = []
    for count in (1, 8):
        scene = bench_scene("sphere", 32, "phong", lights=count)
        scene.material = dataclasses.replace(scene.material, shininess=30.0)
        result = {}
        for dtype in (np.float64, np.float32):
            times = []
            for _ in range(3):
                t0 = time.perf_counter()
                lit = shade(scene, pos, nrm, dtype=dtype)
                times.append(time.perf_counter() - t0)
            result[np.dtype(dtype).name] = (statistics.median(times) * 1e6 / points * 1000.0,
                                            lit.color)
        diff = np.abs(result["float64"][1] - result["float32"][1].astype(np.float64)) * 255
        out.append({"lights": count, "float64_ms_per_million": result["float64"][0],
                    "float32_ms_per_million": result["float32"][0],
                    "max_diff_255": float(diff.max()), "mean_diff_255": float(diff.mean())})
    return out


def choose(rows: list[Measurement], shape: str,
           limit: float = 1.0) -> tuple[Measurement | None, Measurement | None]:
    """The cheapest mesh (phong) within ``limit`` (1/255) max error, and the exact row."""
    ok = [r for r in rows if r.shape == shape and r.mode == "phong" and r.surface == "mesh"
          and r.max is not None and r.max <= limit]
    exact = next((r for r in rows if r.shape == shape and r.surface == "exact"), None)
    return (min(ok, key=lambda r: r.tessellation[0]) if ok else None), exact


def exact_wins(mesh: Measurement | None, exact: Measurement | None, limit: float = 1.0) -> bool:
    """Whether the exact surface is within ``limit`` and faster than the mesh that is."""
    return (exact is not None and exact.max is not None and exact.max <= limit
            and (mesh is None or exact.ms < mesh.ms))


# --- the report ---------------------------------------------------------------------------------

NOTES = Path(__file__).resolve().parent / "data" / "bench_notes.md"


@functools.cache
def _notes() -> dict[str, str]:
    sections: dict[str, list[str]] = {}
    name = None
    for line in NOTES.read_text("utf-8").splitlines():
        if line.startswith("## "):
            name = line[3:].strip()
            sections[name] = []
        elif name is not None and line.strip():
            sections[name].append(line.strip())
    return {k: " ".join(v) for k, v in sections.items()}


def note(name: str, **values: object) -> str:
    """The paragraph of ``data/bench_notes.md`` under ``## name``, placeholders filled."""
    return _notes()[name].format(**values)


def _fmt(v: float | None, digits: int = 2) -> str:
    return "-" if v is None or v != v else f"{v:.{digits}f}"


def table(rows: list[Measurement]) -> str:
    """The rows as a Markdown table."""
    head = ("| shape | mode | tessellation | triangles | lights | specular | program | ms | "
            "x floor | mean | p99 | max | silhouette px |")
    lines = [head, "|" + "---|" * 13]
    for r in rows:
        lines.append(f"| {r.shape} | {r.mode} | {r.label} | {r.triangles} | {r.lights} | "
                     f"{r.specular} | {r.program} | {r.ms:.2f} | {r.ratio:.2f} | "
                     f"{_fmt(r.mean)} | {_fmt(r.p99)} | {_fmt(r.max)} | "
                     f"{'-' if r.silhouette is None else r.silhouette} |")
    return "\n".join(lines)


def _series(rows: list[Measurement], shape: str) -> list[tuple[str, list[Measurement]]]:
    series = []
    for mode in FRONT_MODES:
        pts = sorted((r for r in rows if r.shape == shape and r.mode == mode
                      and r.surface == "mesh" and r.lights == 1 and r.specular == "blinn"
                      and r.program == "specialized" and r.max is not None),
                     key=lambda r: r.tessellation[0])
        if pts:
            series.append((mode, pts))
    exact = [r for r in rows if r.shape == shape and r.surface == "exact" and r.max is not None]
    if exact:
        series.append(("exact (phong)", exact))
    return series


def plot(rows: list[Measurement], path: Path) -> bool:
    """Error against frame time, saved to ``path``; False without matplotlib."""
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig = figure(rows)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def figure(rows: list[Measurement]):
    """Error against frame time: a curve per shading mode, the exact surface apart.

    The tick labels never overlap, whatever range a run spans (:func:`label_overlaps`).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter, NullLocator

    shapes = sorted({r.shape for r in rows})
    fig, axes = plt.subplots(1, len(shapes), figsize=(6.5 * len(shapes), 5.0), squeeze=False)
    for ax, shape in zip(axes[0], shapes):
        for name, pts in _series(rows, shape):
            exact = name.startswith("exact")
            style = dict(marker="*", markersize=13, ls="none") if exact else dict(marker="o")
            line = ax.plot([r.ms for r in pts], [r.p99 for r in pts], label=f"{name} (p99)",
                           **style)[0]
            ax.plot([r.ms for r in pts], [r.max for r in pts], ls="none" if exact else ":",
                    marker="x", alpha=0.7, color=line.get_color(), label=f"{name} (max)")
            for r in pts:
                ax.annotate(r.label, (r.ms, r.p99), fontsize=7, textcoords="offset points",
                            xytext=(4, 4))
        ax.axhline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):
            # Decades and 2, 5 between: a few labels, whatever range a run spans.
            axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
            axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_minor_locator(NullLocator())
            axis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("frame time, ms (median)")
        ax.set_ylabel("error vs exact surface, 1/255")
        ax.set_title(f"{shape}: error against time (labels: segments)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    thin_overlapping_labels(fig)
    return fig


def thin_overlapping_labels(fig) -> None:
    """Hide every other tick label of an axis while any two of its labels overlap."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            step = 1
            while True:
                labels = [t for t in axis.get_ticklabels() if t.get_visible() and t.get_text()]
                boxes = [t.get_window_extent(renderer) for t in labels]
                if not any(a.overlaps(b) for a, b in zip(boxes, boxes[1:])):
                    break
                step *= 2
                for k, t in enumerate(axis.get_ticklabels()):
                    t.set_visible(k % step == 0)


def label_overlaps(fig) -> int:
    """How many neighbouring tick labels overlap in a figure (tests)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    count = 0
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            boxes = [t.get_window_extent(renderer) for t in axis.get_ticklabels()
                     if t.get_visible() and t.get_text()]
            count += sum(a.overlaps(b) for a, b in zip(boxes, boxes[1:]))
    return count


def _ratio_mark(ratio: float | None, noise: float) -> str:
    if ratio is None:
        return ""
    if ratio >= 1.0:
        return "yes"
    return "within noise" if ratio >= 1.0 - max(noise, 0.01) * 2 else "**no**"


def render_report(result: dict) -> str:
    """BENCHMARKS.md."""
    w, h = result["size"]
    rows = [Measurement(**r) for r in result.get("rows", [])]
    lines = [
        "# Benchmarks",
        "",
        f"Measured {result['date']} with `python -m pv112demo.bench"
        f"{' --quick' if result['quick'] else ''}` on **{result['renderer']}** "
        f"({result['machine']}, Python {result['python']}); views {w}x{h} unless said; "
        f"{result['seconds']:.0f} s in all. " + note("method", rounds=result["rounds"]),
    ]
    if "front" in result:
        lines += ["", "## Error against frame time (1 positional light, Blinn, specialized "
                  "programs)", "", "![error against frame time](bench_front.png)", "",
                  table(rows)]
    if "exact" in result:
        lines += exact_report(result["exact"])
    if "features" in result:
        lines += feature_report(result["features"])
    if "lights" in result:
        lines += lights_report(result)
    if "core" in result:
        lines += ["", "## The CPU core (numpy), per million points", "",
                  "| lights | float64 ms | float32 ms | max diff (1/255) | mean diff (1/255) |",
                  "|---|---|---|---|---|"]
        for c in result["core"]:
            lines.append(f"| {c['lights']} | {c['float64_ms_per_million']:.0f} | "
                         f"{c['float32_ms_per_million']:.0f} | {c['max_diff_255']:.4f} | "
                         f"{c['mean_diff_255']:.5f} |")
    if "window" in result:
        lines += window_report(result["window"])
    if "lab" in result:
        lines += lab_report(result["lab"])
    if "tutors" in result:
        lines += tutors_report(result["tutors"])
    if "front" in result:
        lines += uses_report(rows)
    return "\n".join(lines)


def exact_report(entries: list[dict]) -> list[str]:
    """The exact surface against meshes, per size, with the targets."""
    lines = ["", "## Exact surfaces against meshes (phong, 1 positional light)", "",
             note("exact"), "",
             "| size | shape | surface | triangles | ms | x floor | mean | p99 | max | "
             "silhouette px | rounding mean / max |", "|" + "---|" * 11]
    verdicts = []
    for e in entries:
        size = "x".join(map(str, e["size"]))
        rmean, rmax = e["rounding"]
        for name, r in e["rows"].items():
            surface = "exact" if name == "exact" else f"mesh {r.label}"
            lines.append(f"| {size} | {e['shape']} | {surface} | {r.triangles} | {r.ms:.2f} | "
                         f"{r.ratio:.2f} | {_fmt(r.mean)} | {_fmt(r.p99)} | {_fmt(r.max)} | "
                         f"{r.silhouette} | {rmean:.2f} / {rmax:.2f} |")
        ex = e["rows"]["exact"]
        error_ok = ex.max is not None and ex.max <= 1.0 and abs(ex.mean - rmean) <= 0.05
        over = e["exact_over_tutor"]
        time_verdict = "met" if over <= 1.5 else f"**missed** by {over - 1.5:.2f}"
        verdicts.append(
            f"- {e['shape']} {size}: exact max {ex.max:.2f}, mean {ex.mean:.3f} (rounding "
            f"{rmean:.3f}): {'met' if error_ok else '**missed**'}; time {over:.2f}x the 28x28 "
            f"mesh: {time_verdict}; the {e['rows']['fine mesh'].label} mesh takes "
            f"{e['fine_over_exact']:.2f}x the exact surface's time.")
    return lines + [""] + verdicts


def feature_report(entries: list[dict]) -> list[str]:
    """Each feature chain: a key with fewer features is not slower than one with more."""
    lines = ["", "## Skip what a scene does not need", "",
             note("features")]
    for e in entries:
        lines += ["", f"### {e['name']} (A/A noise {100 * e['noise']:.1f}%)", "",
                  "| step | key | ms | x previous | fewer <= more |", "|---|---|---|---|---|"]
        for s in e["steps"]:
            lines.append(f"| {s['step']} | {s['key']} | {s['ms']:.2f} | "
                         f"{_fmt(s['over_previous'])} | "
                         f"{_ratio_mark(s['over_previous'], e['noise'])} |")
    return lines


def lights_report(result: dict) -> list[str]:
    """Lights, specular models, general against specialized."""
    rows = [Measurement(**r) for r in result["lights"]["rows"]]
    lines = ["", "## Lights, specular model, specialized against general (torus 64x64)", "",
             table(rows), "", "| mode | lights | specular | general / specialized |",
             "|---|---|---|---|"]
    for (mode, lights, specular), s in result["lights"]["speedups"]:
        lines.append(f"| {mode} | {lights} | {specular} | {s:.2f}x |")
    one = result["one_directional_light"]
    lines += ["", "### One directional light, 1280x720 (the target: specialized at least 1.3x "
              "faster)", "", "| mode | specialized ms | general ms | floor ms | speedup |",
              "|---|---|---|---|---|"]
    for mode, v in one.items():
        lines.append(f"| {mode} | {v['specialized_ms']:.2f} | {v['general_ms']:.2f} | "
                     f"{v['floor_ms']:.2f} | {v['speedup']:.2f}x |")
    return lines


def window_report(entries: list[dict]) -> list[str]:
    """The whole window: UI-only and drag frames against the floor, with the breakdown."""
    lines = ["", "## The whole app window", "",
             note("window"), "",
             "| demo | window | UI scale | floor ms | UI ms | UI / floor | views ms | drag ms | "
             "drag / (UI + views) | UI / floor, drag / (UI + views), wall | UI repaints | "
             "drag repaints |", "|" + "---|" * 12]
    for a in entries:
        size = "x".join(map(str, a["size"]))
        lines.append(f"| {a['demo']} | {size} | {a['ui_scale']:g} | {a['floor_cpu_ms']:.2f} | "
                     f"{a['ui_cpu_ms']:.2f} | {a['ui_over_floor']:.2f}x | "
                     f"{a['views_cpu_ms']:.2f} | {a['drag_cpu_ms']:.2f} | "
                     f"{a['drag_over_budget']:.2f}x | {a['ui_over_floor_wall']:.2f}x, "
                     f"{a['drag_over_budget_wall']:.2f}x | "
                     f"{100 * a['damage_fraction']['ui']:.1f}% | "
                     f"{100 * a['damage_fraction']['drag']:.1f}% |")
    lines += ["", note("breakdown"),
              "", "| demo | window | frame | views | ImGui vertex build | ImGui draw | "
              "present | total |", "|---|---|---|---|---|---|---|---|"]
    for a in entries:
        size = "x".join(map(str, a["size"]))
        for what in ("ui", "drag"):
            p = a["phases_ms"][what]
            lines.append(f"| {a['demo']} | {size} @{a['ui_scale']:g} | {what} | "
                         f"{p['views']:.2f} | {p['build']:.2f} | {p['draw']:.2f} | "
                         f"{p['present']:.2f} | {p['total']:.2f} |")
    return lines


def lab_report(entries: list[dict]) -> list[str]:
    """The shader lab's drag frame against the tutor's, and the reload latency."""
    from pv112demo.bench_window import LAB_EXERCISE, RELOADS
    from pv112demo.lab.document import POLL_SECONDS

    lines = ["", "## The shader lab", "",
             note("lab", exercise=LAB_EXERCISE, poll=f"{POLL_SECONDS:g}", reloads=RELOADS), "",
             "| window | UI scale | lab views px | tutor drag ms | lab drag ms | lab / tutor | "
             "lab / tutor, wall | reload s (median) | reload s (max) |", "|" + "---|" * 9]
    for a in entries:
        size = "x".join(map(str, a["size"]))
        px = "x".join(map(str, a["views_px"]))
        lines.append(f"| {size} | {a['ui_scale']:g} | 3 x {px} | {a['tutor_drag_cpu_ms']:.2f} | "
                     f"{a['lab_drag_cpu_ms']:.2f} | {a['lab_over_tutor']:.2f}x | "
                     f"{a['lab_over_tutor_wall']:.2f}x | {a['reload_median_s']:.3f} | "
                     f"{max(a['reload_s']):.3f} |")
    return lines


#: The issue's targets: the app's drag frame over the tutor's CPU time, by window size.
TUTOR_TARGETS = {(1280, 720): 1.0, (1920, 1080): 1.5}


def _verdict(ratio: float | None, target: float | None) -> str:
    if ratio is None or target is None:
        return "-"
    return "met" if ratio <= target else f"**missed** ({ratio / target:.2f}x the target)"


def tutors_report(t: dict) -> list[str]:
    """The real window against the 1997 tutors, and the start to the first frame."""
    lines = ["", "## The real window against the 1997 tutors", ""]
    if "skipped" in t:
        return lines + [f"Not measured: {t['skipped']}."]
    lines += [note("tutors", frames=t["frames"], warm=t["warm"], rounds=t["rounds"]), "",
              f"Tutors: {t['tutors']}. Load averages (1, 5, 15 min) at the start and after "
              f"each round: {'; '.join(t['load'])}.", ""]
    measured = t["tutors"] == "measured"
    lines += ["| demo | window | mode | frame | tutor CPU ms | app CPU ms | CPU ratio (spread) "
              "| tutor wall ms | app wall ms | wall ratio (spread) | X ms tutor / app | "
              "changed | target | CPU verdict |", "|" + "---|" * 14]
    for r in t["rows"]:
        c = r["case"]
        size = tuple(c["size"])
        target = TUTOR_TARGETS.get(size)
        w, h = size
        cells = [c["demo"], f"{w}x{h} @{c['ui_scale']:g}", c["mode"], c["label"]]
        if measured:
            cells += [f"{r['tutor_cpu_ms']:.2f}", f"{r['app_cpu_ms']:.2f}",
                      f"{r['ratio_cpu_ms']:.2f}x ({_pct(r['spread_cpu_ms'])})",
                      f"{r['tutor_wall_ms']:.2f}", f"{r['app_wall_ms']:.2f}",
                      f"{r['ratio_wall_ms']:.2f}x ({_pct(r['spread_wall_ms'])})",
                      f"{r['tutor_x_ms']:.2f} / {r['app_x_ms']:.2f}"]
        else:
            cells += ["not measured", f"{r['app_cpu_ms']:.2f}", "not measured",
                      "not measured", f"{r['app_wall_ms']:.2f}", "not measured",
                      f"- / {r['app_x_ms']:.2f}"]
        cells += [f"{r['scene_changes']} of {r['frames']}", f"<= {target:g}x" if target else "-",
                  _verdict(r["ratio_cpu_ms"], target) if measured else "not measured"]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "Where an app frame went (medians over the timed frames, wall ms, this run; "
              "*views*: drawing the 3D views, *build*: the ImGui frame on the CPU, *draw*: the "
              "canvas repainting the rest, *present*: showing the changed rectangles (a swap "
              "where the window cannot keep its picture); idle: frames the window drew in "
              "0.5 s of no input after the change settled).", "",
              "| demo | window | mode | frame | views | build | draw | present | whole frame "
              "| idle frames |", "|" + "---|" * 10]
    for r in t["rows"]:
        c, p = r["case"], r["phases_ms"]
        w, h = c["size"]
        lines.append(f"| {c['demo']} | {w}x{h} @{c['ui_scale']:g} | {c['mode']} | "
                     f"{c['label']} | {p['views']:.2f} | {p['build']:.2f} | {p['draw']:.2f} | "
                     f"{p['swap']:.2f} | {p['total']:.2f} | {r['idle_frames']} |")
    lines += _synced_breakdown(t["rows"], t.get("sync_frames"))
    start = t.get("start")
    if start:
        pairs = next(iter(start.values()))["pairs"]
        lines += ["", "### Start to the first frame", "", note("start", pairs=pairs), "",
                  "| demo | app wall s | app CPU s | tutor wall s | tutor CPU s | app / tutor "
                  "(spread) | target | app runs, s |", "|" + "---|" * 8]
        for demo, e in start.items():
            tutor = "tutor_wall" in e
            lines.append(
                f"| {demo} | {e['app_wall']:.3f} | {e['app_cpu']:.3f} | "
                + (f"{e['tutor_wall']:.3f} | {e['tutor_cpu']:.3f} | {e['ratio_wall']:.2f}x "
                   f"({_pct(e['spread_wall'])}) | " if tutor else
                   "not measured | not measured | not measured | ")
                + ("met" if e["app_wall"] < 0.6 else "**missed**") + " (< 0.6 s) | "
                + ", ".join(f"{v:.2f}" for v in e["app_wall_runs"]) + " |")
    return lines


def _synced_breakdown(rows: list[dict], frames: int | None) -> list[str]:
    """The same frames with the GPU finished after each phase: where the pixels' time goes."""
    if not frames or not any(r.get("phases_sync_ms") for r in rows):
        return []
    lines = ["", note("synced", frames=frames), "",
             "| demo | window | mode | frame | views | build | draw | present | whole frame "
             "| 3D view px app / tutor |", "|" + "---|" * 10]
    for r in rows:
        c, p = r["case"], r.get("phases_sync_ms")
        if not p:
            continue
        w, h = c["size"]
        app_px, tutor_px = r.get("app_view_pixels"), r.get("tutor_view_pixels")
        px = (f"{app_px / 1000:.0f}k / {tutor_px / 1000:.0f}k" if app_px and tutor_px
              else f"{app_px / 1000:.0f}k / -" if app_px else "-")
        lines.append(f"| {c['demo']} | {w}x{h} @{c['ui_scale']:g} | {c['mode']} | "
                     f"{c['label']} | {p['views']:.2f} | {p['build']:.2f} | {p['draw']:.2f} | "
                     f"{p['swap']:.2f} | {p['total']:.2f} | {px} |")
    return lines


def _pct(v: float | None) -> str:
    return "-" if v is None or v != v else f"±{100 * v:.0f}%"


def uses_report(rows: list[Measurement]) -> list[str]:
    """What the app uses, from this run's front."""
    lines = ["", "## What the app uses", ""]
    for shape in ("torus", "sphere"):
        mesh, exact = choose(rows, shape)
        if mesh is not None:
            lines.append(f"- {shape}, per fragment (phong): the {mesh.label} mesh is the "
                         f"coarsest with max error <= 1/255 (max {mesh.max:.2f}, {mesh.ms:.2f} "
                         "ms).")
        else:
            lines.append(f"- {shape}: no mesh here reached max error <= 1/255 per fragment.")
        if exact is not None:
            verdict = "wins" if exact_wins(mesh, exact) else "does not win"
            lines.append(f"  The exact surface (max {_fmt(exact.max)}, {exact.ms:.2f} ms) "
                         f"{verdict}.")
    lines += ["", note("uses")]
    for shape in ("torus", "sphere"):
        mesh, exact = choose(rows, shape)
        want = "exact" if exact_wins(mesh, exact) else "mesh"
        if want != SHAPES[shape].fragment_surface:
            lines.append(f"\n**Note**: this run's choice for the {shape} ({want}) differs from "
                         f"`SHAPES['{shape}'].fragment_surface` "
                         f"({SHAPES[shape].fragment_surface}).")
        if mesh is not None and tuple(mesh.tessellation) != SHAPES[shape].fragment_default:
            lines.append(f"\n**Note**: this run's coarsest mesh within 1/255 for the {shape} "
                         f"({mesh.label}) differs from `SHAPES['{shape}'].fragment_default` "
                         f"({SHAPES[shape].fragment_default}).")
    return lines


# --- running ------------------------------------------------------------------------------------


def run(quick: bool, size: tuple[int, int], rounds: int, out_dir: Path,
        parts: tuple[str, ...] = PARTS, write: bool = True, tutors: Path | None = None) -> dict:
    """Run the benchmark's parts; returns everything measured (and writes the report).

    ``tutors``: the 1997 tutors' sources (the part "tutors" compares the real window with
    them; without, it times the window alone and says so).
    """
    started = time.perf_counter()
    b = Bench(size, rounds)
    result: dict = {
        "date": datetime.date.today().isoformat(), "renderer": b.renderer_name,
        "machine": f"{platform.machine()}, {platform.processor() or platform.platform()}",
        "python": platform.python_version(), "size": size, "rounds": rounds, "quick": quick,
    }
    rows: list[Measurement] = []
    if "front" in parts:
        rows = front_rows(b, QUICK_TESSELLATION if quick else FULL_TESSELLATION)
        result["front"] = True
        result["rows"] = [dataclasses.asdict(r) for r in rows]
    if "exact" in parts:
        exact = exact_table(b, EXACT_SIZES[:1] if quick else EXACT_SIZES)
        result["exact"] = exact
    if "features" in parts:
        result["features"] = feature_table(b)
    if "lights" in parts:
        lights, speedups = lights_table(b, quick)
        result["lights"] = {"rows": [dataclasses.asdict(r) for r in lights],
                            "speedups": [((r.mode, r.lights, r.specular), s)
                                         for r, s in speedups]}
        result["one_directional_light"] = one_directional_speedup(b)
    if "core" in parts:
        result["core"] = core_cost(50_000 if quick else 200_000)
    if "window" in parts:
        from pv112demo.bench_window import window_frames

        # Last: it makes its own contexts.
        result["window"] = [w.as_dict() for w in window_frames(max(3, rounds // 2))]
    if "lab" in parts:
        from pv112demo.bench_window import lab_frames

        result["lab"] = [r.as_dict() for r in lab_frames(max(3, rounds // 2))]
    if "tutors" in parts:
        from pv112demo.bench_real import all_cases, measure

        # Processes of their own (an X server, the app's windows, the tutors).
        result["tutors"] = measure(
            all_cases(quick), tutors, QUICK_TUTOR_ROUNDS if quick else TUTOR_ROUNDS,
            QUICK_TUTOR_STARTS if quick else TUTOR_STARTS,
            QUICK_TUTOR_FRAMES if quick else TUTOR_FRAMES)
    result["seconds"] = time.perf_counter() - started
    report = render_report(result)
    print(report)
    if write:
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "BENCHMARKS.md").write_text(report + "\n")
        (out_dir / "bench_results.json").write_text(
            json.dumps(result, indent=1, default=_json_default))
        if rows and plot(rows, out_dir / "bench_front.png"):
            print(f"\nwrote {out_dir / 'BENCHMARKS.md'} and {out_dir / 'bench_front.png'}")
        elif rows:
            print("\nmatplotlib is not installed: no plot (pip install -e '.[bench]')")
        else:
            print(f"\nwrote {out_dir / 'BENCHMARKS.md'}")
    return result


def _json_default(value):
    if isinstance(value, Measurement):
        return dataclasses.asdict(value)
    return str(value)


def main(argv: list[str] | None = None) -> int:
    """Command line."""
    parser = argparse.ArgumentParser(prog="python -m pv112demo.bench", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true",
                        help="fewer configurations, written to bench-quick/ (git-ignored)")
    parser.add_argument("--only", action="append", choices=PARTS, metavar="PART",
                        help=f"run only this part (repeatable): {', '.join(PARTS)}")
    parser.add_argument("--size", default=None, help="view size WxH (default 640x480; "
                        "quick 320x240)")
    parser.add_argument("--rounds", "--frames", type=int, default=None, dest="rounds",
                        help="interleaved rounds per measurement (default 40; quick 10)")
    parser.add_argument("--tutors", type=Path, default=None, metavar="DIR",
                        help="the 1997 tutors' sources (lightmaterial.c, lightposition.c, "
                        "glm.c, ...; outside the project): the real window is timed against "
                        "them (part tutors)")
    parser.add_argument("--output", type=Path, default=None,
                        help="where the report goes (default: the repository for a full run, "
                        "bench-quick/ for --quick)")
    args = parser.parse_args(argv)
    try:
        size_text = args.size or ("320x240" if args.quick else "640x480")
        w, h = (int(v) for v in size_text.split("x"))
        if not (16 <= w <= 4096 and 16 <= h <= 4096):
            raise ValueError
    except ValueError:
        print(f"bench: --size {args.size}: expected WxH, each 16..4096", file=sys.stderr)
        return 2
    rounds = args.rounds or (10 if args.quick else 40)
    if rounds < 1:
        print("bench: --rounds must be at least 1", file=sys.stderr)
        return 2
    parts = tuple(args.only) if args.only else PARTS
    partial = args.quick or args.only is not None
    out = args.output or (QUICK_OUTPUT if partial else ROOT)
    if partial and out.resolve() == ROOT.resolve():
        print(f"bench: --output {out}: a quick or partial run never rewrites the committed "
              f"{', '.join(RESULT_FILES)} (only a full run does); give another folder",
              file=sys.stderr)
        return 2
    if args.tutors is not None and not args.tutors.is_dir():
        print(f"bench: --tutors {args.tutors}: no such folder (the tutors' sources, e.g. the "
              "repository cook/nate_robins_opengl_examples extracted outside the project)",
              file=sys.stderr)
        return 2
    run(args.quick, (w, h), rounds, out, parts, tutors=args.tutors)
    return 0


if __name__ == "__main__":
    sys.exit(main())
