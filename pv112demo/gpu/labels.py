"""The world view's labels as text in a real font: "L0", "x", "eye", drawn into the view.

Each text is rasterized once by Pillow from Inconsolata (imgui_bundle's font, which has every
digit, every Czech letter and the arrows of a label at the edge) into a one-channel texture and
drawn as a quad in the view's pixels (``shaders/label.vert``) over a dark shadow, so that it
reads on the black background and on the model. The same code draws the window's world view
and the command line's ``--view world`` image. Where the labels go is
:func:`pv112demo.gpu.gizmos.place_labels`.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import moderngl
import numpy as np
from PIL import Image, ImageDraw, ImageFont

from pv112demo.gpu.gizmos import PlacedLabel
from pv112demo.gpu.programs import load_source

#: The label font's height against the view's height, and its least size in pixels.
HEIGHT_SHARE = 1.0 / 30.0
MIN_PIXELS = 13
#: The most texts kept rasterized (a dragged light's label is one text; numbers are not).
CACHE = 64


def font_path(name: str = "Inconsolata-Medium.ttf") -> Path:
    """A font of imgui_bundle's (the window's own fonts)."""
    import imgui_bundle

    return Path(imgui_bundle.__file__).parent / "assets" / "fonts" / name


@lru_cache(maxsize=8)
def _font(pixels: int) -> ImageFont.FreeTypeFont:
    return ImageFont.truetype(str(font_path()), pixels)


def label_pixels(view_height: int) -> int:
    """The labels' font size in a view this many pixels high (grows with the view)."""
    return max(MIN_PIXELS, round(view_height * HEIGHT_SHARE))


@lru_cache(maxsize=256)
def measure(text: str, pixels: int) -> tuple[float, float]:
    """A text's width and height in pixels at a font size (kept: the same few labels)."""
    font = _font(pixels)
    ascent, descent = font.getmetrics()
    return float(np.ceil(font.getlength(text))) + 2.0, float(ascent + descent)


def rasterize(text: str, pixels: int) -> np.ndarray:
    """A text's coverage, (h, w) uint8, top row first, the size :func:`measure` says."""
    w, h = (int(v) for v in measure(text, pixels))
    image = Image.new("L", (w, h), 0)
    ImageDraw.Draw(image).text((1, 0), text, fill=255, font=_font(pixels))
    return np.asarray(image)


class LabelPainter:
    """Draws placed labels into the bound framebuffer (one texture per text, cached)."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.program = ctx.program(vertex_shader=load_source("label.vert"),
                                   fragment_shader=load_source("label.frag"))
        self.vbo = ctx.buffer(reserve=6 * 4 * 4)
        self.vao = ctx.vertex_array(self.program, [(self.vbo, "2f 2f", "in_pixel", "in_uv")])
        self._textures: dict[tuple[str, int], moderngl.Texture] = {}

    def _texture(self, text: str, pixels: int) -> moderngl.Texture:
        key = (text, pixels)
        if key not in self._textures:
            if len(self._textures) >= CACHE:
                self._textures.pop(next(iter(self._textures))).release()
            coverage = rasterize(text, pixels)
            tex = self.ctx.texture((coverage.shape[1], coverage.shape[0]), 1,
                                   np.ascontiguousarray(coverage).tobytes(), alignment=1)
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._textures[key] = tex
        return self._textures[key]

    def draw(self, labels: list[PlacedLabel], size: tuple[int, int], pixels: int) -> None:
        """Draw ``labels`` (placed in a view of ``size``) at font size ``pixels``."""
        if not labels:
            return
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND)
        # The colour blends; the view's alpha stays 1 (the window draws it blended).
        ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA, moderngl.ZERO,
                          moderngl.ONE)
        self.program["view_size"].value = (float(size[0]), float(size[1]))
        self.program["glyphs"].value = 0
        shadow = max(1.0, pixels / 13.0)
        # Every label's two quads (its shadow, then its text) in one upload; drawn one by one.
        textures = [self._texture(label.text, pixels) for label in labels]
        quads = []
        for label, tex in zip(labels, textures):
            w, h = float(tex.width), float(tex.height)
            for dx in (shadow, 0.0):
                x, y = label.x + dx, label.y + dx
                quads += [[x, y, 0, 0], [x + w, y, 1, 0], [x + w, y + h, 1, 1],
                          [x, y, 0, 0], [x + w, y + h, 1, 1], [x, y + h, 0, 1]]
        data = np.array(quads, "f4").tobytes()
        if len(data) > self.vbo.size:
            self.vbo.orphan(len(data))
        self.vbo.write(data)
        color = self.program["color"]
        for k, (label, tex) in enumerate(zip(labels, textures)):
            tex.use(0)
            for j, rgba in enumerate(((0.0, 0.0, 0.0, 0.85), label.color)):
                color.value = tuple(float(c) for c in rgba)
                self.vao.render(moderngl.TRIANGLES, vertices=6, first=12 * k + 6 * j)
        ctx.disable(moderngl.BLEND)
        ctx.blend_func = moderngl.DEFAULT_BLENDING
        ctx.enable(moderngl.DEPTH_TEST)

    def release(self) -> None:
        """Free the GL objects."""
        for tex in self._textures.values():
            tex.release()
        self._textures.clear()
        self.vao.release()
        self.vbo.release()
        self.program.release()
