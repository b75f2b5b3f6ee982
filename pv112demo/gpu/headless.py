"""Rendering with no window and no display: an EGL context and images of the views."""

from __future__ import annotations

from pathlib import Path

import moderngl
import numpy as np
from PIL import Image

from pv112demo.gpu.renderer import Renderer
from pv112demo.gpu.views import RenderTarget, WorldViewRenderer, render_screen_view
from pv112demo.scene import Scene

VIEWS = ("screen", "world")


class HeadlessError(RuntimeError):
    """No OpenGL 3.3 context could be made (no EGL / Mesa on this machine)."""


def create_context() -> moderngl.Context:
    """A standalone OpenGL 3.3+ core context through EGL (Mesa's llvmpipe works).

    Raises:
        HeadlessError: with a one-line reason when EGL or GL 3.3 is missing.
    """
    try:
        return moderngl.create_context(standalone=True, backend="egl", require=330)
    except Exception as e:  # glcontext raises plain Exceptions with a message
        raise HeadlessError(f"cannot create a headless OpenGL 3.3 context via EGL: {e} "
                            "(install Mesa: apt-get install libegl1 libgl1-mesa-dri)") from None


class HeadlessRenderer:
    """Renders the screen and world views to images, reusing programs and meshes."""

    def __init__(self, ctx: moderngl.Context | None = None) -> None:
        self.ctx = ctx or create_context()
        self.renderer = Renderer(self.ctx)
        self.world = WorldViewRenderer(self.ctx)
        self.target = RenderTarget(self.ctx, (1, 1))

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
                benchmarks).
        """
        self.target.resize(size)
        if view == "screen":
            render_screen_view(self.renderer, scene, self.target, **kwargs)
        elif view == "world":
            self.world.render(self.renderer, scene, self.target, screen_aspect or 1.0)
        else:
            raise ValueError(f"view must be one of {VIEWS}, not {view!r}")
        return self.target.read()

    def release(self) -> None:
        """Free everything (not the context, if it was given)."""
        self.target.release()
        self.world.release()
        self.renderer.release()


def save_png(image: np.ndarray, path: str | Path) -> None:
    """Write an RGBA image as an opaque RGB PNG (deterministic bytes)."""
    Image.fromarray(np.ascontiguousarray(image[..., :3])).save(path, format="PNG")
