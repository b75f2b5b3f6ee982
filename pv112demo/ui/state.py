"""The app's one state object and the actions that change it.

No ImGui here, so it is tested without a window. The UI edits ``state.scene``; the views
read it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pv112demo import fields
from pv112demo.compare import Compare, Variant
from pv112demo.materials import presets
from pv112demo.scene import MAX_LIGHTS, Light, Material, Scene, SceneError, camera_problem
from pv112demo.transforms import axis_angle_quaternion, quaternion_multiply
from pv112demo.ui.commands import DEFAULT_DESCRIPTION, PAGES, Cell, CommandText

#: Degrees of model rotation per pixel dragged in the screen view.
ROTATE_DEGREES_PER_PIXEL = 0.5
#: Degrees of world-view orbit per pixel dragged.
ORBIT_DEGREES_PER_PIXEL = 0.4
#: Factor of world-view distance per wheel notch.
ZOOM_PER_NOTCH = 0.9
#: The smallest and largest scale of the whole interface (``--ui-scale``, the panel).
UI_SCALE_RANGE = (0.5, 4.0)


@dataclass
class Held:
    """The command-window cell being dragged: where the drag began."""

    key: str
    start_value: float
    start_y: float


@dataclass
class AppState:
    """Everything the window shows, in one place.

    Attributes:
        scene: The scene being edited (the only thing the views read).
        initial: What ``r`` resets to (the demo's or the file's start-up scene).
        demo: "material" (Light & Material) or "position" (Light Positioning).
        page: The Light & Material command window's page ("material", "spot", "lmodel").
        light_index: The light the command window and the light panel edit.
        ui_scale: Scale of the whole interface (projectors).
        held: The cell being dragged, if any.
        editing: The key of the cell being typed into (after a double-click), if any.
        edit_text: What has been typed into it so far.
        message: A one-line status (saved files, refused values).
        scene_path: The file the scene came from, if any (save suggests it).
        version: Bumped on every change of the scene: views re-render only when it moves.
        show_panel: Whether the panel of sliders is shown (``p``).
        material_side: Which material the panel edits ("material" or "back_material").
        select_tab: A panel tab to bring to the front on the next frame (keys m / s / l).
        rects: Where each cell, view and named widget was drawn in the last frame (window
            coordinates): what a mouse must hit, for tests and for the world-view overlay.
        layout: "tutor" (the tutors' views and command window) or "compare" (one screen
            view per value of ``compare``, side by side).
        compare: What the compare layout compares, or None.
    """

    scene: Scene
    initial: Scene
    demo: str = "material"
    page: str = "material"
    light_index: int = 0
    ui_scale: float = 1.0
    held: Held | None = None
    editing: str | None = None
    edit_text: str | None = None
    message: str = ""
    scene_path: Path | None = None
    version: int = 0
    show_panel: bool = True
    material_side: str = "material"
    select_tab: str | None = None
    rects: dict = field(default_factory=dict)
    layout: str = "tutor"
    compare: Compare | None = None
    _variants: tuple[int, list[Variant]] | None = field(default=None, repr=False, compare=False)
    _commands: tuple[tuple, CommandText] | None = field(default=None, repr=False, compare=False)

    @classmethod
    def create(cls, scene: Scene, demo: str, scene_path: Path | None = None,
               ui_scale: float = 1.0) -> AppState:
        """A fresh state for a scene (copied: the caller's scene is never modified)."""
        return cls(scene=scene.copy(), initial=scene.copy(), demo=demo, scene_path=scene_path,
                   ui_scale=ui_scale)

    # -- changes ------------------------------------------------------------------------------

    def changed(self) -> None:
        """Note that the scene changed (the views redraw)."""
        self.version += 1

    def reset(self) -> None:
        """``r``: back to the start-up scene, page and light."""
        self.scene = self.initial.copy()
        self.page = "material"
        self.light_index = 0
        self.held = None
        self.editing = None
        self.edit_text = None
        self.message = "reset to the start-up values"
        self.changed()

    def set_page(self, page: str) -> None:
        """``m`` / ``s`` / ``l``: the Light & Material command window page."""
        if page not in PAGES:
            raise ValueError(f"page must be one of {PAGES}")
        self.page = page
        self.select_tab = {"material": "Material", "spot": "Spot", "lmodel": "Model"}[page]

    def swap(self) -> None:
        """Light Positioning's ``s``: put glLightfv before or after gluLookAt.

        The numbers stay; what changes is the space they are in (eye: the light moves with
        the viewer; world: it stays put), exactly as swapping two GL calls does.
        """
        i = self.current_light()
        if i is None:
            return
        light = self.scene.lights[i]
        space = "world" if light.space == "eye" else "eye"
        self.scene.lights[i] = dataclasses.replace(light, space=space)
        self.message = ("glLightfv before gluLookAt: the light is in eye space (moves with the "
                        "viewer)" if space == "eye" else
                        "glLightfv after gluLookAt: the light is fixed in the world")
        self.changed()

    def current_light(self) -> int | None:
        """Index of the light being edited (clamped), or None without lights."""
        if not self.scene.lights:
            return None
        self.light_index = min(max(self.light_index, 0), len(self.scene.lights) - 1)
        return self.light_index

    def add_light(self) -> None:
        """Add a light (GL_LIGHT1..7): white, positional, from the upper right."""
        if len(self.scene.lights) >= MAX_LIGHTS:
            self.message = f"at most {MAX_LIGHTS} lights (GL_LIGHT0..GL_LIGHT{MAX_LIGHTS - 1})"
            return
        n = len(self.scene.lights)
        angle = math.radians(60 * n)
        self.scene.lights.append(Light(position=(2 * math.cos(angle), 2.0, 2 * math.sin(angle)
                                                 + 1.0, 1.0), diffuse=(0.6, 0.6, 0.6, 1.0),
                                       specular=(0.6, 0.6, 0.6, 1.0)))
        self.light_index = n
        self.changed()

    def remove_light(self, i: int) -> None:
        """Remove light i (the others move down: GL_LIGHTi+1 becomes GL_LIGHTi)."""
        if 0 <= i < len(self.scene.lights):
            del self.scene.lights[i]
            self.light_index = min(self.light_index, max(0, len(self.scene.lights) - 1))
            self.changed()

    def apply(self, cell: Cell, value: float) -> bool:
        """Set a cell's value (clamped) unless it would make the scene unusable.

        Returns:
            Whether the value was taken.
        """
        value = cell.clamp(value)
        old = cell.get(self.scene)
        if value == old:
            return True
        camera = self.scene.camera
        cell.set(self.scene, value)
        problem = camera_problem(self.scene.camera)
        if problem is not None:
            self.scene.camera = camera
            self.message = f"{problem[0]} {problem[2]}: not allowed ({problem[3]})"
            return False
        self.changed()
        return True

    def set_compare(self, compare: Compare | None) -> None:
        """Show one screen view per value of ``compare`` (None: back to the tutor's views)."""
        self.compare = compare
        self.layout = "tutor" if compare is None else "compare"
        self._variants = None
        self.changed()

    def variants(self) -> list[Variant]:
        """The compare layout's panels for the current scene (made once per scene version).

        A value that does not fit the scene as it is now (a slider moved it elsewhere) is
        said in the status line, and the layout goes back to the tutor's views.
        """
        if self.compare is None:
            return []
        if self._variants is None or self._variants[0] != self.version:
            try:
                self._variants = (self.version, self.compare.variants(self.scene))
            except SceneError as e:
                self.message = str(e)
                self.set_compare(None)
                return []
        return self._variants[1]

    def command_window_text(self) -> CommandText:
        """The command window's lines and texts (made once per scene version and page)."""
        key = (self.version, self.demo, self.page, self.light_index)
        if self._commands is None or self._commands[0] != key:
            self._commands = (key, CommandText.of(self.scene, self.demo, self.page,
                                                  self.light_index))
        return self._commands[1]

    def toggle_panel(self) -> None:
        """``p``: hide or show the panel."""
        self.show_panel = not self.show_panel

    def toggle_world_model(self) -> None:
        """The world view's "toggle model": draw the model there or only the gizmos."""
        wv = self.scene.world_view
        self.scene.world_view = dataclasses.replace(wv, show_model=not wv.show_model)
        self.changed()

    @staticmethod
    def material_presets() -> list[tuple[str, str]]:
        """(name, label) of every preset of the lecture's material table."""
        return [(name, p.label) for name, p in presets().items()]

    def set_material(self, preset: str) -> None:
        """The tutor's materials menu: the front material from a preset."""
        self.scene.material = Material.from_preset(preset)
        self.changed()

    def describe(self, text: str | None) -> str:
        """The description line: the held cell's meaning, else the tutor's hint."""
        return text or DEFAULT_DESCRIPTION

    # -- mouse in the views --------------------------------------------------------------------

    def rotate_model(self, dx: float, dy: float) -> None:
        """Screen-view drag: rotate the model about the eye's up (dx) and right (dy) axes.

        Rotations accumulate (the original snaps back on every new press).
        """
        if dx == 0 and dy == 0:
            return
        cam = self.scene.camera
        eye = np.asarray(cam.eye, dtype=float)
        f = np.asarray(cam.center, dtype=float) - eye
        f /= np.linalg.norm(f)
        s = np.cross(f, cam.up)
        s /= np.linalg.norm(s)
        u = np.cross(s, f)
        q = self.scene.model.orientation
        q = quaternion_multiply(axis_angle_quaternion(u, dx * ROTATE_DEGREES_PER_PIXEL), q)
        q = quaternion_multiply(axis_angle_quaternion(s, dy * ROTATE_DEGREES_PER_PIXEL), q)
        norm = math.sqrt(sum(c * c for c in q))
        self.scene.model = dataclasses.replace(self.scene.model,
                                               orientation=tuple(c / norm for c in q))
        self.changed()

    def orbit(self, dx: float, dy: float) -> None:
        """World-view drag: orbit the outside camera."""
        wv = self.scene.world_view
        yaw = (wv.yaw + dx * ORBIT_DEGREES_PER_PIXEL + 360.0) % 720.0 - 360.0
        limit = fields.info("world_view.pitch").real
        pitch = min(limit.high, max(limit.low, wv.pitch + dy * ORBIT_DEGREES_PER_PIXEL))
        self.scene.world_view = dataclasses.replace(wv, yaw=yaw, pitch=pitch)
        self.changed()

    def zoom(self, notches: float) -> None:
        """World-view wheel: move the outside camera closer (positive) or away."""
        wv = self.scene.world_view
        fi = fields.info("world_view.distance")
        distance = min(fi.real.high, max(fi.slider.low, wv.distance * ZOOM_PER_NOTCH ** notches))
        self.scene.world_view = dataclasses.replace(wv, distance=distance)
        self.changed()
