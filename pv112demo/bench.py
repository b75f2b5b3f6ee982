"""Benchmark: run time against error, and what specialization saves.

    python -m pv112demo.bench            # the full run: table, BENCHMARKS.md, bench_front.png
    python -m pv112demo.bench --quick    # under a minute

Every configuration is drawn offscreen at one size and timed (median over many frames, the
GPU finished each time) and compared with the ground truth: the exact sphere or torus ray-cast
per pixel in float64 and lit by the core (:mod:`pv112demo.groundtruth`). Errors are in 1/255
over the pixels both cover; the silhouette mismatch (pixels only one covers) is counted apart.
Every time is also given as a ratio to the floor: the same geometry in one constant colour.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import json
import platform
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pv112demo.gpu.headless import HeadlessRenderer
from pv112demo.gpu.views import RenderTarget, render_screen_view
from pv112demo.groundtruth import GroundTruth, ground_truth
from pv112demo.resources import SCENES_DIR
from pv112demo.scene import SHAPES, Light, Model, Scene, load_scene
from pv112demo.shading import shade

ROOT = Path(__file__).resolve().parents[1]
BASE_SCENE = SCENES_DIR / "light_material.toml"
MODES = ("gouraud", "phong", "flat")
FULL_TESSELLATION = (8, 16, 28, 48, 64, 96, 128, 192, 256, 384, 512)
QUICK_TESSELLATION = (8, 28, 64, 128, 256)


@dataclass
class Row:
    """One measured configuration."""

    shape: str
    mode: str
    tessellation: tuple[int, ...]
    lights: int
    specular: str
    program: str             # "specialized" or "general"
    triangles: int
    ms: float                # median frame time
    floor_ms: float          # the same geometry, constant colour
    mean: float | None       # error, 1/255 units, over pixels both cover
    p99: float | None
    max: float | None
    silhouette: int | None   # pixels covered by only one of mesh and exact surface
    covered: int | None

    @property
    def ratio(self) -> float:
        """Frame time over the floor's."""
        return self.ms / self.floor_ms if self.floor_ms > 0 else float("nan")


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


def bench_scene(shape: str, n: int, mode: str, lights: int = 1,
                specular: str = "blinn") -> Scene:
    """The Light & Material scene with the given model and settings."""
    scene = load_scene(BASE_SCENE)
    # A slight tilt, so the torus shows its inside and the sphere its rim, not edge-on poses.
    scene.model = Model(shape=shape, tessellation=tessellation_for(shape, n),
                        orientation=(0.9659258, 0.2588190, 0.0, 0.0))
    scene.shading = dataclasses.replace(scene.shading, mode=mode, specular=specular)
    scene.lights = lights_for(lights)
    return scene


class Bench:
    """Measures configurations on one headless context."""

    def __init__(self, size: tuple[int, int], frames: int) -> None:
        self.size = size
        self.frames = frames
        self.h = HeadlessRenderer()
        self.ctx = self.h.ctx
        self.target = RenderTarget(self.ctx, size)
        self.gbuffer = RenderTarget(self.ctx, size, color_format="f4", attachments=3)
        self._truth: dict[tuple, GroundTruth] = {}

    @property
    def renderer_name(self) -> str:
        """The GL renderer's name."""
        return self.ctx.info["GL_RENDERER"]

    def time_ms(self, scene: Scene, mode: str | None = None, general: bool = False,
                target: RenderTarget | None = None) -> float:
        """Median frame time of drawing the screen view (clear + model), GPU finished."""
        r = self.h.renderer
        target = target or self.target
        self.ctx.__enter__()  # other contexts (the app's) may have been made current since
        for _ in range(3):  # compile, upload, warm caches
            render_screen_view(r, scene, target, mode=mode, general=general)
        self.ctx.finish()
        times = []
        for _ in range(self.frames):
            t0 = time.perf_counter()
            render_screen_view(r, scene, target, mode=mode, general=general)
            self.ctx.finish()
            times.append(time.perf_counter() - t0)
        return statistics.median(times) * 1000.0

    def truth(self, scene: Scene) -> GroundTruth:
        """The exact image (cached per model pose, lights and shading)."""
        key = (scene.model.shape, scene.model.orientation, repr(scene.lights),
               scene.shading.specular)
        if key not in self._truth:
            self._truth[key] = ground_truth(scene, self.size)
        return self._truth[key]

    def error(self, scene: Scene) -> tuple[float, float, float, int, int]:
        """(mean, p99, max) in 1/255 over pixels both cover, silhouette mismatch, covered."""
        gt = self.truth(scene)
        self.ctx.__enter__()
        render_screen_view(self.h.renderer, scene, self.target)
        image = self.target.read().astype(np.float64) / 255.0
        render_screen_view(self.h.renderer, scene, self.gbuffer, mode="gbuffer")
        mesh = self.gbuffer.read(0)[..., 3] != 0.0
        both = mesh & gt.covered
        err = np.abs(image - gt.color).max(axis=2)[both] * 255.0
        mismatch = int((mesh ^ gt.covered).sum())
        if not err.size:
            return float("nan"), float("nan"), float("nan"), mismatch, 0
        return (float(err.mean()), float(np.percentile(err, 99)), float(err.max()), mismatch,
                int(both.sum()))

    def row(self, shape: str, n: int, mode: str, lights: int = 1, specular: str = "blinn",
            general: bool = False, with_error: bool = True) -> Row:
        """Measure one configuration."""
        scene = bench_scene(shape, n, mode, lights, specular)
        ms = self.time_ms(scene, general=general)
        floor = self.time_ms(scene, mode="constant")
        err = self.error(scene) if with_error else (None,) * 5
        tri = self.h.renderer.gpu_mesh(scene, flat=(mode == "flat")).mesh.triangle_count
        return Row(shape, mode, tessellation_for(shape, n), lights, specular,
                   "general" if general else "specialized", tri, ms, floor, *err)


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


def app_frame_times(frames: int) -> list[dict]:
    """The whole app window at 1280x720, per demo: dragging (views redrawn) and UI only."""
    from pv112demo.cli import headless_app
    from pv112demo.ui.app import SETTLE_FRAMES

    out = []
    for demo in ("material", "position"):
        app = headless_app(["--demo", demo], (1280, 720))
        try:
            for _ in range(SETTLE_FRAMES):
                app.render_frame()
            result = {"demo": demo}
            for what in ("drag", "ui"):
                times = []
                for k in range(frames):
                    if what == "drag":
                        app.state.rotate_model(2.0, 0.5 * (k % 3 - 1))
                    else:
                        app.on_mouse_position_event(400 + k % 7, 300, 1, 0)
                    t0 = time.perf_counter()
                    app.render_frame()
                    app.ctx.finish()
                    times.append(time.perf_counter() - t0)
                result[f"{what}_ms"] = statistics.median(times) * 1000.0
            result["renderer"] = app.ctx.info["GL_RENDERER"]
            out.append(result)
        finally:
            app.close()
            app.wnd.destroy()
    return out


def choose_tessellation(rows: list[Row], shape: str, mode: str = "phong",
                        limit: float = 1.0) -> Row | None:
    """The cheapest tessellation whose max error is within ``limit`` (1/255 units)."""
    ok = [r for r in rows if r.shape == shape and r.mode == mode and r.program == "specialized"
          and r.lights == 1 and r.specular == "blinn" and r.max is not None and r.max <= limit]
    return min(ok, key=lambda r: r.tessellation[0]) if ok else None


def _fmt(v: float | None, digits: int = 2) -> str:
    return "-" if v is None or v != v else f"{v:.{digits}f}"


def table(rows: list[Row]) -> str:
    """The rows as a Markdown table."""
    head = ("| shape | mode | tessellation | triangles | lights | specular | program | ms | "
            "x floor | mean | p99 | max | silhouette px |")
    lines = [head, "|" + "---|" * 13]
    for r in rows:
        tess = "x".join(map(str, r.tessellation))
        lines.append(f"| {r.shape} | {r.mode} | {tess} | {r.triangles} | {r.lights} | "
                     f"{r.specular} | {r.program} | {r.ms:.2f} | {r.ratio:.2f} | "
                     f"{_fmt(r.mean)} | {_fmt(r.p99)} | {_fmt(r.max)} | "
                     f"{'-' if r.silhouette is None else r.silhouette} |")
    return "\n".join(lines)


def plot(rows: list[Row], path: Path) -> bool:
    """Error against frame time, a curve per shading mode (one panel per shape)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    shapes = sorted({r.shape for r in rows})
    fig, axes = plt.subplots(1, len(shapes), figsize=(6 * len(shapes), 4.5), squeeze=False)
    for ax, shape in zip(axes[0], shapes):
        for mode in MODES:
            pts = sorted((r for r in rows if r.shape == shape and r.mode == mode
                          and r.lights == 1 and r.specular == "blinn"
                          and r.program == "specialized" and r.max is not None),
                         key=lambda r: r.tessellation[0])
            if not pts:
                continue
            ax.plot([r.ms for r in pts], [r.p99 for r in pts], "o-", label=f"{mode} (p99)")
            ax.plot([r.ms for r in pts], [r.max for r in pts], "x:", alpha=0.6,
                    label=f"{mode} (max)")
            for r in pts:
                ax.annotate(str(r.tessellation[0]), (r.ms, r.p99), fontsize=7,
                            textcoords="offset points", xytext=(3, 3))
        ax.axhline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("frame time, ms (median)")
        ax.set_ylabel("error vs exact surface, 1/255")
        ax.set_title(f"{shape}: error against time (labels: segments)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def run(quick: bool, size: tuple[int, int], frames: int, out_dir: Path,
        write: bool = True) -> dict:
    """Run the benchmark; returns everything measured (and writes the report)."""
    started = time.perf_counter()
    b = Bench(size, frames)
    tess = QUICK_TESSELLATION if quick else FULL_TESSELLATION
    rows: list[Row] = []
    for shape in ("torus", "sphere"):
        for mode in MODES:
            for n in tess:
                rows.append(b.row(shape, n, mode))
    mid = 64
    extra: list[Row] = []
    for lights in (1, 3, 8):
        for specular in ("blinn", "phong"):
            for general in (False, True):
                for mode in ("gouraud", "phong"):
                    if quick and (specular == "phong" or lights == 3):
                        continue
                    extra.append(b.row("torus", mid, mode, lights, specular, general,
                                       with_error=(lights == 1 and not general)))
    result = {
        "date": datetime.date.today().isoformat(),
        "renderer": b.renderer_name,
        "machine": f"{platform.machine()}, {platform.processor() or platform.platform()}",
        "python": platform.python_version(),
        "size": size, "frames": frames, "quick": quick,
        "rows": [dataclasses.asdict(r) | {"ratio": r.ratio} for r in rows + extra],
        "core": core_cost(50_000 if quick else 200_000),
    }
    chosen = {shape: choose_tessellation(rows, shape) for shape in ("torus", "sphere")}
    result["chosen"] = {k: (None if v is None else dataclasses.asdict(v))
                        for k, v in chosen.items()}
    speedups = []
    for r in extra:
        if r.program == "specialized":
            g = next(x for x in extra if x.program == "general" and x.mode == r.mode
                     and x.lights == r.lights and x.specular == r.specular)
            speedups.append((r, g.ms / r.ms))
    result["one_directional_light"] = _one_directional_speedup(b, mid)
    result["app"] = app_frame_times(max(10, frames))  # last: it makes its own contexts
    result["seconds"] = time.perf_counter() - started
    report = render_report(result, rows, extra, speedups, chosen)
    print(report)
    if write:
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "BENCHMARKS.md").write_text(report + "\n")
        (out_dir / "bench_results.json").write_text(json.dumps(result, indent=1, default=str))
        if plot(rows, out_dir / "bench_front.png"):
            print(f"\nwrote {out_dir / 'BENCHMARKS.md'} and {out_dir / 'bench_front.png'}")
        else:
            print("\nmatplotlib is not installed: no plot (pip install -e '.[bench]')")
    return result


ONE_LIGHT_SIZE = (1280, 720)


def _one_directional_speedup(b: Bench, n: int) -> dict:
    """Specialized against general on a one-directional-light scene, at 1280x720.

    Specialization removes per-fragment work, so it is measured where fragments dominate: a
    full-size view of the tutor's torus (64x64) lit by one directional light.
    """
    out = {}
    target = RenderTarget(b.ctx, ONE_LIGHT_SIZE)
    try:
        for mode in ("phong", "gouraud"):
            scene = bench_scene("torus", n, mode)
            scene.lights = [Light(position=(-2.0, 2.0, 2.0, 0.0))]
            spec = b.time_ms(scene, target=target)
            gen = b.time_ms(scene, general=True, target=target)
            floor = b.time_ms(scene, mode="constant", target=target)
            out[mode] = {"specialized_ms": spec, "general_ms": gen, "floor_ms": floor,
                         "speedup": gen / spec}
    finally:
        target.release()
    return out


def render_report(result: dict, rows: list[Row], extra: list[Row], speedups: list,
                  chosen: dict) -> str:
    """BENCHMARKS.md."""
    w, h = result["size"]
    lines = [
        "# Benchmarks",
        "",
        f"Measured {result['date']} with `python -m pv112demo.bench"
        f"{' --quick' if result['quick'] else ''}` on **{result['renderer']}** "
        f"({result['machine']}, Python {result['python']}); views {w}x{h}, each time the "
        f"median of {result['frames']} frames with the GPU finished (`ctx.finish()`); "
        f"{result['seconds']:.0f} s in all. Errors are in 1/255 against the exact surface "
        "(ray-cast sphere or torus, float64, lit by the core) over the pixels both cover; "
        "*silhouette px* counts pixels that only one of them covers. *x floor*: the frame "
        "time over the same geometry drawn in one constant colour. The machine is shared and "
        "noisy: compare ratios within one run, not absolute times across runs.",
        "",
        "## Error against frame time (1 positional light, Blinn, specialized programs)",
        "",
        "![error against frame time](bench_front.png)",
        "",
        table(rows),
        "",
        "## Lights, specular model, specialized against general (torus 64x64)",
        "",
        table(extra),
        "",
    ]
    if speedups:
        lines += ["| mode | lights | specular | general / specialized |", "|---|---|---|---|"]
        for r, s in speedups:
            lines.append(f"| {r.mode} | {r.lights} | {r.specular} | {s:.2f}x |")
        lines.append("")
    one = result["one_directional_light"]
    lines += ["### One directional light, 1280x720 (the target: specialized at least 1.3x "
              "faster)", "",
              "| mode | specialized ms | general ms | floor ms | speedup |",
              "|---|---|---|---|---|"]
    for mode, v in one.items():
        lines.append(f"| {mode} | {v['specialized_ms']:.2f} | {v['general_ms']:.2f} | "
                     f"{v['floor_ms']:.2f} | {v['speedup']:.2f}x |")
    lines += ["", "## The CPU core (numpy), per million points", "",
              "| lights | float64 ms | float32 ms | max diff (1/255) | mean diff (1/255) |",
              "|---|---|---|---|---|"]
    for c in result["core"]:
        lines.append(f"| {c['lights']} | {c['float64_ms_per_million']:.0f} | "
                     f"{c['float32_ms_per_million']:.0f} | {c['max_diff_255']:.4f} | "
                     f"{c['mean_diff_255']:.5f} |")
    lines += ["", "## The whole app window, 1280x720", "",
              "*drag*: the scene changes every frame (a slider or a rotation: both views are "
              "re-rendered and the UI drawn); *UI*: the mouse moves over the window (ImGui "
              "only: the views are not re-rendered). An idle window draws no frames at all.",
              "", "| demo | drag ms | drag fps | UI ms | UI fps |", "|---|---|---|---|---|"]
    for a in result["app"]:
        lines.append(f"| {a['demo']} | {a['drag_ms']:.2f} | {1000 / a['drag_ms']:.0f} | "
                     f"{a['ui_ms']:.2f} | {1000 / a['ui_ms']:.0f} |")
    lines += ["", "## What the app uses", ""]
    for shape, row in chosen.items():
        if row is None:
            lines.append(f"- {shape}: no tessellation here reached max error <= 1/255 "
                         "per fragment.")
            continue
        lines.append(f"- {shape}, per fragment (phong): {'x'.join(map(str, row.tessellation))}"
                     f" is the coarsest with max error <= 1/255 (max {row.max:.2f}, p99 "
                     f"{row.p99:.2f}, {row.ms:.2f} ms, {row.ratio:.2f}x floor).")
    lines += ["",
              "The demos keep the tutors' look (Gouraud, torus 28x28). A model whose scene "
              "leaves its tessellation out gets, with per-fragment (phong) shading, the "
              "`fragment_default` of `pv112demo.scene.SHAPES`, chosen from this table "
              "(flat and toon keep the coarse default: facets and bands are their point)."]
    for shape, row in chosen.items():
        used = SHAPES[shape].fragment_default
        if row is not None and tuple(row.tessellation) != used:
            lines.append(f"\n**Note**: this run's choice for the {shape} "
                         f"({'x'.join(map(str, row.tessellation))}) differs from "
                         f"`SHAPES['{shape}'].fragment_default` ({used}).")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Command line."""
    parser = argparse.ArgumentParser(prog="python -m pv112demo.bench", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="fewer configurations (< 1 min)")
    parser.add_argument("--size", default=None, help="view size WxH (default 640x480; "
                        "quick 320x240)")
    parser.add_argument("--frames", type=int, default=None, help="frames per timing")
    parser.add_argument("--output", type=Path, default=ROOT,
                        help="where BENCHMARKS.md and bench_front.png go (default: the repo)")
    args = parser.parse_args(argv)
    try:
        size_text = args.size or ("320x240" if args.quick else "640x480")
        w, h = (int(v) for v in size_text.split("x"))
        if not (16 <= w <= 4096 and 16 <= h <= 4096):
            raise ValueError
    except ValueError:
        print(f"bench: --size {args.size}: expected WxH, each 16..4096", file=sys.stderr)
        return 2
    frames = args.frames or (10 if args.quick else 40)
    if frames < 1:
        print("bench: --frames must be at least 1", file=sys.stderr)
        return 2
    run(args.quick, (w, h), frames, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
