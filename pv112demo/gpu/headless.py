"""Rendering with no window and no display: a headless context and images of the views."""

from __future__ import annotations

import importlib.util
import io
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import moderngl
import numpy as np
from PIL import Image

from pv112demo.gpu.errors import ContextError
from pv112demo.gpu.renderer import Renderer
from pv112demo.gpu.views import RenderTarget, WorldViewRenderer, render_screen_view
from pv112demo.i18n import N_, _
from pv112demo.scene import Scene
from pv112demo.userfiles import write_user_file

if TYPE_CHECKING:  # the window imports this module before its first frame: these load later
    from PIL import ImageFont

    from pv112demo.compare import Variant
    from pv112demo.explain import Explanation

VIEWS = ("screen", "world")
#: Height of the label strip above each compare panel, as a fraction of the panel's height.
LABEL_HEIGHT = 0.08
#: What to do where no OpenGL 3.3 context can be made, per system (README's install sections).
REMEDIES = {
    "linux": "(install Mesa's EGL and software renderer: on Debian or Ubuntu apt-get install "
             "libegl1 libgl1-mesa-dri, on Fedora dnf install mesa-libEGL mesa-dri-drivers)",
    "win32": "(update the graphics driver; a virtual machine or a remote desktop without "
             "OpenGL 3.3 can use Mesa's llvmpipe opengl32.dll from mesa-dist-win, named by the "
             "environment variable GLCONTEXT_WIN_LIBGL)",
    "darwin": "(macOS 10.9 or later has OpenGL 4.1 core, also in software; reinstall moderngl "
              "and glcontext: python3 -m pip install --force-reinstall moderngl glcontext)",
}


def _system() -> str:
    return sys.platform


def remedy(platform: str | None = None) -> str:
    """What this system needs for OpenGL 3.3, in words (Linux's for any other Unix)."""
    return REMEDIES.get(platform or _system(), REMEDIES["linux"])


class HeadlessError(ContextError):
    """No OpenGL 3.3 context could be made (no EGL / Mesa on this machine)."""


def _has_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except (ImportError, ValueError):
        return False


def _forward_compatible_egl(require: int) -> moderngl.Context:
    from pv112demo.gpu.egl import ForwardCompatibleEGL

    return moderngl.create_context(standalone=True, require=require,
                                   context=ForwardCompatibleEGL(require))


def _glcontext_egl(require: int) -> moderngl.Context:
    return moderngl.create_context(standalone=True, backend="egl", require=require)


def _standalone(require: int) -> moderngl.Context:
    # glcontext's default: WGL on Windows, CGL on macOS (core, forward-compatible), GLX on
    # other systems (needs a display).
    return moderngl.create_context(standalone=True, require=require)


def context_makers() -> list[tuple[str, Callable[[int], moderngl.Context]]]:
    """The ways to a headless context this installation has, the best first.

    Probed by what is installed, never by the system's name: glcontext's Linux wheels have
    an EGL backend (``glcontext.egl``), its Windows and macOS wheels only WGL and CGL.
    """
    makers: list[tuple[str, Callable[[int], moderngl.Context]]] = []
    if _has_module("glcontext.egl"):
        makers += [("EGL, forward-compatible", _forward_compatible_egl),
                   ("EGL", _glcontext_egl)]
    makers.append(("the system's standalone context (WGL, CGL, GLX)", _standalone))
    return makers


def create_context(require: int = 330) -> moderngl.Context:
    """A standalone OpenGL 3.3+ core context: EGL where there is one, else WGL / CGL.

    On Linux the context is forward-compatible (as macOS's always is), so what macOS refuses
    fails here too; where that cannot be had, glcontext's own EGL context, then the system's.

    Raises:
        HeadlessError: in one line, with what each way answered and this system's remedy.
    """
    reasons = []
    for name, make in context_makers():
        try:
            return make(require)
        except Exception as e:  # glcontext and ctypes raise plain Exceptions with a message
            reasons.append(f"{name}: {' '.join(str(e).split()) or type(e).__name__}")
    raise HeadlessError(f"cannot create a headless OpenGL 3.3 context ({'; '.join(reasons)}) "
                        f"{remedy()}")


class HeadlessRenderer:
    """Renders the screen and world views to images, reusing programs and meshes."""

    def __init__(self, ctx: moderngl.Context | None = None) -> None:
        self.ctx = ctx or create_context()
        self.renderer = Renderer(self.ctx)
        self.world = WorldViewRenderer(self.ctx)
        self.target = RenderTarget(self.ctx, (1, 1))
        from pv112demo.gpu.probe import Prober

        self.prober = Prober(self.ctx)

    def render(self, scene: Scene, view: str = "screen", size: tuple[int, int] = (640, 480),
               screen_aspect: float | None = None, **kwargs) -> np.ndarray:
        """The view as (H, W, 4) uint8, top row first.

        Args:
            scene: The scene.
            view: "screen" or "world".
            size: (width, height) in pixels.
            screen_aspect: The screen view's aspect for the world view's frustum (default: 1,
                as the tutors' square views).
            **kwargs: ``mode`` / ``general`` / ``model_matrix`` for the screen view (tests,
                benchmarks); ``labels`` (False: no text labels) for the world view.
        """
        self.target.resize(size)
        if view == "screen":
            render_screen_view(self.renderer, scene, self.target, **kwargs)
        elif view == "world":
            self.world.render(self.renderer, scene, self.target, screen_aspect or 1.0,
                              **kwargs)
        else:
            raise ValueError(f"view must be one of {VIEWS}, not {view!r}")
        return self.target.read()

    def explain(self, scene: Scene, size: tuple[int, int],
                pixels: Sequence[tuple[int, int]]) -> list[Explanation]:
        """The explanation of pixels (column, row from the top) of the screen view of ``size``.

        Raises:
            ValueError: a pixel outside the view.
        """
        from pv112demo.gpu.probe import explain_pixels

        self.render(scene, "screen", size)
        return explain_pixels(self.renderer, self.prober, scene, self.target, pixels)

    def release(self) -> None:
        """Free everything (not the context, if it was given)."""
        self.prober.release()
        self.target.release()
        self.world.release()
        self.renderer.release()

    def render_compare(self, variants: Sequence[Variant], size: tuple[int, int] = (640, 480),
                       view: str = "screen") -> np.ndarray:
        """The variants side by side, each ``size`` pixels with its label above it.

        Returns:
            (H + label, W * len(variants), 4) uint8, top row first.
        """
        images = [label_image(self.render(v.scene, view, size), _(v.label)) for v in variants]
        return np.concatenate(images, axis=1)


def label_image(image: np.ndarray, text: str) -> np.ndarray:
    """``image`` with a dark strip on top saying ``text`` (a compare panel's label)."""
    from PIL import ImageDraw

    h, w = image.shape[:2]
    strip_h = max(22, int(round(h * LABEL_HEIGHT)))
    strip = Image.new("RGBA", (w, strip_h), (24, 24, 24, 255))
    draw = ImageDraw.Draw(strip)
    font = _label_font(int(strip_h * 0.7))
    draw.text((strip_h * 0.3, strip_h * 0.12), text, fill=(235, 235, 235, 255), font=font)
    return np.concatenate([np.asarray(strip), image], axis=0)


def _label_font(pixels: int) -> ImageFont.ImageFont:
    import imgui_bundle
    from PIL import ImageFont

    path = Path(imgui_bundle.__file__).parent / "assets" / "fonts" / "DroidSans.ttf"
    try:
        return ImageFont.truetype(str(path), pixels)
    except OSError:  # no font file: Pillow's own bitmap font still labels the panel
        return ImageFont.load_default()


def png_bytes(image: np.ndarray) -> bytes:
    """An RGBA image as the bytes of an opaque RGB PNG (deterministic)."""
    out = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image[..., :3])).save(out, format="PNG")
    return out.getvalue()


def save_png(image: np.ndarray, path: str | Path, overwrite: bool = False) -> Path:
    """Write an RGBA image as an opaque RGB PNG, atomically (a user's file: see userfiles).

    Raises:
        UserFileError: the file exists (and ``overwrite`` is false), or cannot be written.
    """
    return write_user_file(path, png_bytes(image), N_("screenshot"), overwrite=overwrite)
