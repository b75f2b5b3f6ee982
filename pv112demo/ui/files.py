"""What the window does with files: open a mesh, save and load scenes, save screenshots.

Every action goes through the one :class:`~pv112demo.ui.dialog.FileDialog` and reports in
the status line; a callback returns an error message (shown in the dialog) or None.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from pathlib import Path

import numpy as np
from imgui_bundle import imgui

from pv112demo.gpu.headless import save_png
from pv112demo.i18n import N_, _
from pv112demo.kinds import printable
from pv112demo.meshes import SUPPORTED_SUFFIXES, MeshError, check_picked_vertex, mesh_for_model
from pv112demo.resources import MODELS_DIR
from pv112demo.scene import Model, SceneError, load_scene, save_scene
from pv112demo.ui.dialog import FileDialog
from pv112demo.ui.flow import next_on_line
from pv112demo.ui.layout import Rect
from pv112demo.ui.state import AppState
from pv112demo.userfiles import UserFileError, display_path, stat_user_file

SCREENSHOTS = ((N_("screen view"), "screen"), (N_("world view"), "world"),
               (N_("whole window"), "window"))
#: The dialogs' titles for a screenshot of each.
SCREENSHOT_TITLES = {"screen": N_("Save a screenshot of the screen view"),
                     "world": N_("Save a screenshot of the world view"),
                     "window": N_("Save a screenshot of the whole window")}


def is_scene_file(path: Path) -> bool:
    """Whether the scene loader reads ``path`` (the dialogs offer no ``pyproject.toml``)."""
    try:
        st = path.stat()
    except OSError:
        return False
    return _reads_as_scene(str(path), st.st_mtime_ns, st.st_size)


@functools.lru_cache(maxsize=512)
def _reads_as_scene(path: str, _mtime_ns: int, _size: int) -> bool:
    # Keyed by the file's time and size: a listing every few seconds parses each file once.
    try:
        load_scene(path)
    except SceneError:
        return False
    except Exception:  # a file the loader words badly is still just not offered
        return False
    return True


def next_free(folder: Path, stem: str, suffix: str) -> Path:
    """``stem-001.suffix``, ``stem-002.suffix``, ...: the first name not taken in ``folder``."""
    for n in range(1, 10000):
        p = folder / f"{stem}-{n:03d}{suffix}"
        if not p.exists():
            return p
    return folder / f"{stem}{suffix}"


class FileActions:
    """The file actions of the window, asked for through one dialog.

    Args:
        state: The app state (its scene is saved, replaced by a loaded one, given a mesh).
        read_view: The pixels of a view as last rendered ("screen" or "world").
        shoot_window: Asks for the whole window to be saved after the next frame (the path,
            whether the user said "Replace").
    """

    def __init__(self, state: AppState, read_view: Callable[[str], np.ndarray],
                 shoot_window: Callable[[Path, bool], None]) -> None:
        self.state = state
        self.dialog = FileDialog()
        self.read_view = read_view
        self.shoot_window = shoot_window

    def ask_mesh(self) -> None:
        """The "open file..." dialog for a mesh."""
        self.dialog.ask(_("Open a mesh file"), MODELS_DIR if MODELS_DIR.is_dir() else Path.cwd(),
                        SUPPORTED_SUFFIXES, self.open_mesh)

    def open_mesh(self, path: Path) -> str | None:
        """Use a mesh file as the model; returns an error message or None."""
        try:
            resolved, _size = stat_user_file(path, N_("mesh file"))
            model = Model(path=str(resolved), normals="auto")
            mesh_for_model(model)
        except (MeshError, UserFileError) as e:
            return str(e)
        except Exception as e:  # a file must never end the window
            # The loader words every failure it knows; anything else is still a message here
            # (and a bug of the loader's, which the fuzzers look for).
            return _("{name}: cannot read: {reason}").format(
                name=display_path(path), reason=printable(str(e) or type(e).__name__, 120))
        self.state.scene.model = model
        self.state.changed()
        self.state.message = _("model: {path}").format(path=display_path(path))
        return None

    def ask_save(self) -> None:
        """The "Save scene..." dialog."""
        st = self.state
        default = st.scene_path or next_free(Path.cwd(), "scene", ".toml")
        self.dialog.ask(_("Save the scene"), default, (".toml",), self.save, saving=True,
                        accept=is_scene_file)

    def ask_load(self) -> None:
        """The "Load scene..." dialog."""
        st = self.state
        folder = st.scene_path.parent if st.scene_path else Path.cwd()
        self.dialog.ask(_("Load a scene"), folder, (".toml",), self.load, accept=is_scene_file)

    def ask_screenshot(self, what: str) -> None:
        """The dialog for a screenshot of a view or of the whole window."""
        self.dialog.ask(_(SCREENSHOT_TITLES[what]),
                        next_free(Path.cwd(), f"pv112demo-{what}", ".png"), (".png",),
                        lambda p, replace: self.screenshot(what, p, replace), saving=True)

    def save(self, path: Path, replace: bool = False) -> str | None:
        """Save the scene; an existing file only when the user said "Replace" (``replace``).

        A file that appeared after the dialog's OK is kept (the message says so).
        """
        if path.suffix.lower() != ".toml":
            return _("the file name must end in .toml")
        try:
            save_scene(self.state.scene, path, overwrite=replace)
        except SceneError as e:
            return str(e)
        self.state.scene_path = path
        self.state.message = _("saved {path}").format(path=display_path(path))
        return None

    def load(self, path: Path) -> str | None:
        """Load a scene file (its errors are shown, nothing changes)."""
        try:
            scene = load_scene(path)
            check_picked_vertex(scene.model, mesh_for_model(scene.model, scene.shading.mode),
                                str(path))
        except (SceneError, MeshError) as e:
            return str(e)
        st = self.state
        st.scene, st.initial, st.scene_path = scene.copy(), scene.copy(), path
        st.light_index = 0
        st.message = _("loaded {path}").format(path=display_path(path))
        st.changed()
        return None

    def screenshot(self, what: str, path: Path, replace: bool = False) -> str | None:
        """Save a view (as rendered) or the whole window (after the next frame) as PNG.

        An existing file is replaced only when the user said "Replace" (``replace``).
        """
        if path.suffix.lower() != ".png":
            return _("the file name must end in .png")
        if not path.parent.is_dir():
            return _("no such folder: {path}").format(path=display_path(path.parent))
        if what == "window":
            self.shoot_window(path, replace)
            return None
        return self.save_png(self.read_view(what), path, replace)

    def save_png(self, image: np.ndarray, path: Path, replace: bool = False) -> str | None:
        """Write a screenshot; an existing file only with the user's "Replace"."""
        try:
            written = save_png(image, path, overwrite=replace)
        except UserFileError as e:
            self.state.message = str(e)
            return str(e)
        self.state.message = _("saved {path}").format(path=display_path(written))
        return None

    def buttons(self) -> None:
        """The File tab's buttons: save / load a scene, screenshots."""
        if imgui.button(_("Save scene...")):
            self.ask_save()
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.state.frame.rects["button.save"] = Rect(lo.x, lo.y, hi.x - lo.x, hi.y - lo.y)
        imgui.same_line()
        if imgui.button(_("Load scene...")):
            self.ask_load()
        imgui.separator_text(_("screenshot (PNG)"))  # short in both languages
        for n, (label, what) in enumerate(SCREENSHOTS):
            text = _(label)
            if n:
                next_on_line(imgui.calc_text_size(text).x + 2 * imgui.get_style().frame_padding.x)
            if imgui.button(text):
                self.ask_screenshot(what)
