"""Command line: open the window, or render a screenshot / print a shader with no display.

Every mistake on the command line or in a file ends in one line on stderr naming what is
wrong, exit status 2, and no traceback.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

ASSETS = Path(__file__).resolve().parents[1] / "assets"
DEMOS = {"material": ASSETS / "scenes" / "light_material.toml",
         "position": ASSETS / "scenes" / "light_position.toml"}
SCREENSHOT_VIEWS = ("screen", "world", "window")
PROG = "app.py"


class UsageError(Exception):
    """A bad flag or file: reported in one line, exit status 2."""


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports errors in one line (no usage block) and exits with status 2."""

    def error(self, message: str) -> None:  # noqa: D102 - argparse's hook
        raise UsageError(f"{self.prog}: {message} (see --help)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The app's own flags (moderngl-window adds --window, --size, --fullscreen, ...)."""
    parser.description = ("PV112 lighting tutors: Light & Material and Light Positioning. "
                          "Without --screenshot or --print-shader it opens a window.")
    parser.add_argument("--demo", choices=sorted(DEMOS), default="material",
                        help="which tutor to start (default: material)")
    parser.add_argument("--scene", type=Path, metavar="S.toml",
                        help="start from a saved scene file instead of the demo's")
    parser.add_argument("--screenshot", type=Path, metavar="OUT.png",
                        help="render headless (no display needed) to a PNG and exit")
    parser.add_argument("--view", choices=SCREENSHOT_VIEWS, default="screen",
                        help="what --screenshot renders (default: screen)")
    parser.add_argument("--overwrite", action="store_true",
                        help="let --screenshot replace an existing file")
    parser.add_argument("--print-shader", action="store_true",
                        help="print the shader source specialized for the scene and exit")
    parser.add_argument("--ui-scale", type=float, default=None, metavar="F",
                        help="scale the interface (e.g. 1.5 on a projector)")


def build_parser() -> argparse.ArgumentParser:
    """The full parser: moderngl-window's window flags plus ours."""
    import moderngl_window as mglw

    parser = OneLineParser(prog=PROG, parents=[mglw.create_parser()], add_help=False)
    add_arguments(parser)
    return parser


def scene_from_args(args: argparse.Namespace):
    """The scene the flags ask for (a file, else the demo's)."""
    from pv112demo.scene import load_scene

    return load_scene(args.scene if args.scene is not None else DEMOS[args.demo])


def _screenshot(args: argparse.Namespace) -> int:
    from pv112demo.gpu.headless import HeadlessRenderer, save_png
    from pv112demo.meshes import MeshError

    out: Path = args.screenshot
    if out.suffix.lower() != ".png":
        raise UsageError(f"{PROG}: --screenshot {out}: the file name must end in .png")
    if out.exists() and not args.overwrite:
        raise UsageError(f"{PROG}: --screenshot {out}: file exists; not overwritten "
                         "(add --overwrite to replace it)")
    if not out.parent.is_dir():
        raise UsageError(f"{PROG}: --screenshot {out}: no such directory {out.parent}")
    size = args.size or (640, 480)
    if not (1 <= size[0] <= 8192 and 1 <= size[1] <= 8192):
        raise UsageError(f"{PROG}: --size {size[0]}x{size[1]}: each side must be 1..8192")
    scene = scene_from_args(args)
    if args.view == "window":
        from pv112demo.ui.app import screenshot_window

        image = screenshot_window(args, size=args.size or (1280, 720))
    else:
        renderer = HeadlessRenderer()
        try:
            image = renderer.render(scene, args.view, size)
        except MeshError as e:
            raise UsageError(str(e)) from None
    tmp = out.with_name(f".{out.name}.tmp")
    save_png(image, tmp)
    os.replace(tmp, out)
    return 0


def _print_shader(args: argparse.Namespace) -> int:
    from pv112demo.gpu.programs import feature_key, program_sources
    from pv112demo.meshes import mesh_for_model

    scene = scene_from_args(args)
    mesh = mesh_for_model(scene.model, scene.shading.mode)
    key = feature_key(scene, color_material=mesh.colors is not None and scene.model.vertex_colors)
    vs, fs = program_sources(key)
    print(f"// feature key: {key.describe()}")
    print("// ---- vertex shader (shaders/surface.vert with its #defines and includes) ----")
    print(vs)
    print("// ---- fragment shader (shaders/surface.frag) ----")
    print(fs)
    return 0


def _has_display() -> bool:
    if sys.platform != "linux":
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    from pv112demo.meshes import MeshError
    from pv112demo.scene import SceneError

    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if args.ui_scale is not None and not 0.5 <= args.ui_scale <= 4.0:
            raise UsageError(f"{PROG}: --ui-scale {args.ui_scale:g}: allowed 0.5..4")
        if args.print_shader:
            return _print_shader(args)
        if args.screenshot is not None:
            return _screenshot(args)
        from pv112demo.meshes import mesh_for_model

        # A bad scene or mesh file is reported in one line before any window opens.
        scene = scene_from_args(args)
        mesh_for_model(scene.model, scene.shading.mode)
        if args.window in (None, "glfw", "pyglet", "sdl2", "pyside2", "pyqt5", "tk") \
                and not _has_display():
            raise UsageError(f"{PROG}: no display to open a window on (DISPLAY is not set); "
                             "render headless instead: python app.py --screenshot out.png "
                             "[--view screen|world|window]")
        from pv112demo.ui.app import run_window

        return run_window(args, argv)
    except (UsageError, SceneError, MeshError) as e:
        print(str(e), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
