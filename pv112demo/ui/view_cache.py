"""The two 3D views as textures, re-rendered only when what they show has changed.

A view is drawn offscreen at its on-screen size into a :class:`RenderTarget` whose texture
ImGui shows. It is re-rendered when the scene's version, its size or (world view) the
screen view's shape changes; every other frame (a hovered button, a tooltip) reuses it.
"""

from __future__ import annotations

import moderngl

from pv112demo.gpu.renderer import Renderer
from pv112demo.gpu.views import RenderTarget, WorldViewRenderer, render_screen_view
from pv112demo.i18n import _
from pv112demo.meshes import MeshError
from pv112demo.scene import Scene
from pv112demo.ui.imgui_renderer import ImguiRenderer
from pv112demo.ui.state import AppState

VIEWS = ("screen", "world")


class ViewCache:
    """Owns the renderers and the two views' targets; renders a view only when needed.

    Attributes:
        renderer: The model renderer (programs and meshes), shared by both views.
        targets: The render target of each view.
        texture_ids: Each target's texture as ImGui knows it.
        renders: How many times each view was rendered (tests: nothing re-renders idly).
    """

    def __init__(self, ctx: moderngl.Context, gui: ImguiRenderer) -> None:
        self.ctx = ctx
        self.gui = gui
        self.renderer = Renderer(ctx)
        self.world_renderer = WorldViewRenderer(ctx)
        self.targets = {name: RenderTarget(ctx, (64, 64)) for name in VIEWS}
        self.texture_ids: dict[str, int] = {}
        self.renders = dict.fromkeys(VIEWS, 0)
        self._drawn: dict[str, tuple] = {}

    def texture(self, name: str, state: AppState, pixels: tuple[int, int],
                screen_aspect: float, scene: Scene | None = None,
                kind: str | None = None) -> int:
        """A view's texture id for ImGui, rendered first if the scene, size or shape moved.

        Args:
            name: The view's name ("screen", "world", or any other: one target each).
            state: The app state (its version says whether the scene changed).
            pixels: The view's size in pixels.
            screen_aspect: The screen view's width / height (the world view's frustum).
            scene: The scene to draw, if not ``state.scene`` (a compare panel's variant,
                which is derived from it, so ``state.version`` still tells its changes).
            kind: "screen" or "world"; by default the name's.

        A model that cannot be built (an edited mesh file gone bad) is not drawn: the view
        shows its background, the reason goes to the status line, and the scene keeps the
        model (nothing the user chose is replaced behind their back; choosing another
        model, or fixing the file, draws again).
        """
        kind = kind or name
        target = self.targets.get(name)
        if target is None:
            target = self.targets[name] = RenderTarget(self.ctx, pixels)
            self.renders[name] = 0
        key = (state.version, pixels, round(screen_aspect, 4))
        if target.resize(pixels) or name not in self.texture_ids:
            if name in self.texture_ids:
                self.gui.remove_texture(self.texture_ids[name])
            self.texture_ids[name] = self.gui.register_texture(target.texture)
        elif self._drawn.get(name) == key:
            return self.texture_ids[name]
        scene = scene if scene is not None else state.scene
        try:
            if kind == "screen":
                render_screen_view(self.renderer, scene, target)
            else:
                self.world_renderer.render(self.renderer, scene, target, screen_aspect)
        except MeshError as e:
            state.message = _("{error} (the model is not drawn; choose another on the panel's "
                              "Model & normals page)").format(error=e)
            background = state.scene.shading.background if name == "screen" else (0, 0, 0)
            target.fbo.clear(*background[:3], 1.0, depth=1.0)
        self.renders[name] += 1
        self._drawn[name] = key
        return self.texture_ids[name]

    def forget(self, keep: tuple[str, ...] = VIEWS) -> None:
        """Free the targets of views no longer shown (a layout with fewer panels)."""
        for name in [n for n in self.targets if n not in keep]:
            if name in self.texture_ids:
                self.gui.remove_texture(self.texture_ids.pop(name))
            self.targets.pop(name).release()
            self._drawn.pop(name, None)
            self.renders.pop(name, None)

    def screen_aspect(self) -> float:
        """The screen view's width / height as last rendered (the world view's frustum)."""
        w, h = self.targets["screen"].size
        return w / h

    def release(self) -> None:
        """Free the targets and renderers."""
        for t in self.targets.values():
            t.release()
        self.world_renderer.release()
        self.renderer.release()
