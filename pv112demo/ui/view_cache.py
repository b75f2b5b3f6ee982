"""The 3D views of the window, re-rendered only when what they show has changed.

Two ways, one interface (the window picks by its canvas, :mod:`pv112demo.ui.backend.canvas`):

* *textures*: a view is drawn offscreen at its on-screen size into a :class:`RenderTarget`
  whose texture ImGui shows (copied 1:1 into the canvas's own texture);
* *direct*: the window's framebuffer keeps its picture (the canvas is the window: a software
  rasterizer's real window), so a view is an image that ImGui shows and
  :meth:`ViewCache.paint` renders straight into its rectangle of the window when the canvas
  repaints it, no texture between, nothing copied. The same picture, but where the
  rasterizer's rounding differs with the view's place in the window: an edge pixel by 1/255,
  a label's glyph falling exactly between two texels by one texel (the offscreen window, whose
  pictures are the reference screenshots, keeps the textures). A view whose pixels are wanted
  (the probe reads the screen view's, a view's screenshot, tests) is drawn into its offscreen
  target on demand (:meth:`ViewCache.picture`).

Either way a view is re-rendered when the scene's version, its size or (world view) the
screen view's shape changes; every other frame (a hovered button, a tooltip) reuses it (a
direct view is drawn again only where something over it changed, counted in ``repairs``).
The re-rendering waits until the frame's UI is built (:meth:`ViewCache.render_requested`), so
the picture shows what every widget of that frame changed.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Mapping

import moderngl

from pv112demo.gpu.renderer import Renderer
from pv112demo.gpu.views import Region, RenderTarget, WorldViewRenderer, render_screen_view
from pv112demo.i18n import _
from pv112demo.meshes import MeshError
from pv112demo.scene import Scene
from pv112demo.ui.backend.imgui_renderer import ImguiRenderer
from pv112demo.ui.state import AppState

VIEWS = ("screen", "world")


class ViewCache:
    """Owns the renderers and the views' pictures; renders a view only when needed.

    Attributes:
        renderer: The model renderer (programs and meshes), shared by every view.
        direct: Whether views are drawn straight into the window's own picture (see the
            module).
        targets: Each view's picture as a :class:`RenderTarget` (direct: drawn offscreen on
            demand, when read): ``targets[name].read()``, ``.size``.
        texture_ids: Each view's image as ImGui knows it.
        renders: How many times each view was rendered for a new picture (tests: nothing
            re-renders idly).
        repairs: How many times a direct view was drawn again, unchanged, where something
            over it changed.
        render_seconds: Time spent rendering views (the window zeroes it every frame: the
            frame breakdown's "views"; with ``sync`` the GPU's share included).
        sync: Finish the GPU after each render, so ``render_seconds`` includes the GPU's
            work (the benchmark's breakdown; off in the window, where it would only wait).
    """

    def __init__(self, ctx: moderngl.Context, gui: ImguiRenderer, direct: bool = False) -> None:
        self.ctx = ctx
        self.gui = gui
        self.direct = direct
        self.renderer = Renderer(ctx)
        self.world_renderer = WorldViewRenderer(ctx)
        self._targets: dict[str, RenderTarget] = {} if direct else {
            name: RenderTarget(ctx, (64, 64)) for name in VIEWS}
        self.targets: Mapping[str, RenderTarget] = _Pictures(self)
        self.texture_ids: dict[str, int] = {}
        self.renders = dict.fromkeys(VIEWS, 0)
        self.repairs = dict.fromkeys(VIEWS, 0)
        self.render_seconds = 0.0
        self.sync = False
        self._sizes: dict[str, tuple[int, int]] = {}
        self._drawn: dict[str, tuple] = {}
        self._changed: set[int] = set()
        self._requested: dict[str, tuple] = {}
        # direct: what each view shows now (kind, scene, screen aspect, key), and the key of
        # its offscreen picture
        self._want: dict[str, tuple] = {}
        self._pictured: dict[str, tuple] = {}
        self._state: AppState | None = None

    def texture(self, name: str, state: AppState, pixels: tuple[int, int],
                screen_aspect: float, scene: Scene | None = None,
                kind: str | None = None) -> int:
        """A view's image id for ImGui; the view is rendered by :meth:`render_requested`.

        The image is sized now (ImGui needs its id), its pixels are drawn after the whole
        frame's UI is built: a value the command window or a drag in a view changes later in
        the same frame is in the picture of that frame, not the next one.

        Args:
            name: The view's name ("screen", "world", or any other: one picture each).
            state: The app state (its version says whether the scene changed).
            pixels: The view's size in pixels.
            screen_aspect: The screen view's width / height (the world view's frustum).
            scene: The scene to draw, if not ``state.scene`` (a compare panel's variant,
                which is derived from it, so ``state.version`` still tells its changes).
            kind: "screen" or "world"; by default the name's.
        """
        pixels = (max(1, int(pixels[0])), max(1, int(pixels[1])))
        self.renders.setdefault(name, 0)
        self.repairs.setdefault(name, 0)
        if self.direct:
            if name not in self.texture_ids:
                self.texture_ids[name] = self.gui.register_painter(
                    lambda fbo, quad, part, height, name=name: self.paint(name, fbo, quad, part,
                                                                          height))
        else:
            target = self._targets.get(name)
            if target is None:
                target = self._targets[name] = RenderTarget(self.ctx, pixels)
            if target.resize(pixels) or name not in self.texture_ids:
                if name in self.texture_ids:
                    self.gui.remove_texture(self.texture_ids[name])
                # A view covers its image: drawn without blending, nothing below shows through.
                self.texture_ids[name] = self.gui.register_texture(target.texture, opaque=True,
                                                                   source=target.fbo)
                self._drawn.pop(name, None)
        self._sizes[name] = pixels
        self._requested[name] = (kind or name, scene, screen_aspect,
                                 None if scene is None else state.version)
        return self.texture_ids[name]

    def render_requested(self, state: AppState, names: tuple[str, ...] | None = None) -> None:
        """Render the views asked for this frame whose scene, size or shape moved.

        ``names``: only these now (the probe reads the screen view while the frame is built;
        a later change in the frame renders it again at the end). A direct view is only
        marked changed here (the canvas paints it); with ``names`` its offscreen picture is
        rendered now, for whoever reads it.

        A model that cannot be built (an edited mesh file gone bad) is not drawn: the view
        shows its background, the reason goes to the status line, and the scene keeps the
        model (nothing the user chose is replaced behind their back; choosing another
        model, or fixing the file, draws again).
        """
        self._state = state
        if names is None:
            requested, self._requested = self._requested, {}
        else:
            requested = {n: self._requested[n] for n in names if n in self._requested}
        for name, (kind, scene, screen_aspect, version) in requested.items():
            size = self._sizes[name]
            key = (state.version if version is None else version, size, round(screen_aspect, 4),
                   world_label_pixels(state))
            if self.direct:
                self._want[name] = (kind, scene or state.scene, screen_aspect, key)
                if self._drawn.get(name) != key:
                    self._changed.add(self.texture_ids[name])
                if names is not None:
                    self.picture(name)
                continue
            target = self._targets.get(name)
            if target is None or self._drawn.get(name) == key:
                continue
            self._render(state, kind, scene or state.scene, target, screen_aspect)
            self.renders[name] += 1
            self._drawn[name] = key
            self._changed.add(self.texture_ids[name])

    def _render(self, state: AppState | None, kind: str, scene: Scene,
                target: RenderTarget | Region, screen_aspect: float) -> None:
        """Draw one view into ``target`` (timed; a model that cannot be built: its background)."""
        start = time.perf_counter()
        try:
            if kind == "screen":
                render_screen_view(self.renderer, scene, target)
            else:
                self.world_renderer.render(self.renderer, scene, target, screen_aspect,
                                           label_least=world_label_pixels(state))
        except MeshError as e:
            if state is not None:
                state.message = _("{error} (the model is not drawn; choose another on the "
                                  "panel's Model & normals page)").format(error=e)
            background = scene.shading.background if kind == "screen" else (0, 0, 0)
            if isinstance(target, Region):
                ox, oy = target.origin
                box = target.clip or (ox, oy, *target.size)
                target.fbo.clear(*background[:3], 1.0, depth=1.0, viewport=box)
            else:
                target.fbo.clear(*background[:3], 1.0, depth=1.0)
            self.ctx.scissor = None
        if self.sync:
            self.ctx.finish()
        self.render_seconds += time.perf_counter() - start

    def paint(self, name: str, fbo: moderngl.Framebuffer, quad: tuple[int, int, int, int],
              part: tuple[int, int, int, int], height: int) -> None:
        """Draw a direct view into ``part`` of its rectangle ``quad`` of ``fbo`` (the canvas).

        Both rectangles are x0, y0, x1, y1 in pixels from the top left; ``height`` is the
        framebuffer's.
        """
        want = self._want.get(name)
        if want is None:  # shown before it was ever requested: nothing to draw yet
            fbo.clear(0.0, 0.0, 0.0, 1.0, viewport=(part[0], height - part[3],
                                                    part[2] - part[0], part[3] - part[1]))
            return
        kind, scene, screen_aspect, key = want
        fresh = self._drawn.get(name) != key
        region = Region(self.ctx, fbo, (quad[2] - quad[0], quad[3] - quad[1]),
                        (quad[0], height - quad[3]),
                        (part[0], height - part[3], part[2] - part[0], part[3] - part[1]))
        self._render(self._state, kind, scene, region, screen_aspect)
        if fresh:
            self.renders[name] += 1
            self._drawn[name] = key
        else:
            self.repairs[name] += 1

    def offscreen(self, name: str) -> RenderTarget:
        """The view's own target at its size, as it is (not rendered here; the benchmark)."""
        if not self.direct:
            return self._targets[name]
        target = self._targets.get(name)
        if target is None:
            target = self._targets[name] = RenderTarget(self.ctx, self._sizes[name])
        target.resize(self._sizes[name])
        return target

    def picture(self, name: str) -> RenderTarget:
        """The view's picture as a target of its own (direct: rendered now if out of date).

        Raises:
            KeyError: no view of that name was shown.
        """
        if not self.direct:
            return self._targets[name]
        if name not in self._sizes:
            raise KeyError(name)
        fresh = name not in self._targets or self._targets[name].size != self._sizes[name]
        target = self.offscreen(name)
        want = self._want.get(name)
        if want is not None and (fresh or self._pictured.get(name) != want[3]):
            kind, scene, screen_aspect, key = want
            previous = self.ctx.fbo
            self._render(self._state, kind, scene, target, screen_aspect)
            previous.use()
            self._pictured[name] = key
        return target

    def take_changed(self) -> frozenset[int]:
        """The image ids to repaint since the last call (views re-rendered or to re-render)."""
        changed, self._changed = frozenset(self._changed), set()
        return changed

    def forget(self, keep: tuple[str, ...] = VIEWS) -> None:
        """Free the pictures of views no longer shown (a layout with fewer panels)."""
        for name in [n for n in self._sizes if n not in keep]:
            if name in self.texture_ids:
                self.gui.remove_texture(self.texture_ids.pop(name))
            if name in self._targets:
                self._targets.pop(name).release()
            for table in (self._sizes, self._drawn, self._requested, self._want,
                          self._pictured, self.renders, self.repairs):
                table.pop(name, None)

    def screen_aspect(self) -> float:
        """The screen view's width / height as last laid out (the world view's frustum)."""
        w, h = self._sizes.get("screen") or self._targets["screen"].size
        return w / h

    def release(self) -> None:
        """Free the targets and renderers."""
        for t in self._targets.values():
            t.release()
        self._targets.clear()
        self.world_renderer.release()
        self.renderer.release()


class _Pictures(Mapping):
    """``ViewCache.targets``: each view shown, its picture read through :meth:`picture`."""

    def __init__(self, cache: ViewCache) -> None:
        self._cache = cache

    def __getitem__(self, name: str) -> RenderTarget:
        return self._cache.picture(name)

    def __iter__(self) -> Iterator[str]:
        c = self._cache
        return iter(list(c._sizes) if c.direct else list(c._targets))  # noqa: SLF001

    def __len__(self) -> int:
        return len(list(iter(self)))


def world_label_pixels(state: AppState | None) -> int:
    """The world view's labels' least font size: the panel's text's.

    The per-element "panel" scale, as the Explain window's numbers: "L0", "eye" and
    "center" read as the panel does (13 px by the view's height alone: 8 px capitals at
    1280x720).
    """
    return 0 if state is None else int(round(state.frame.sizes.panel))
