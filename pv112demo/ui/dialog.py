"""The file dialog: the desktop's own where it has one, else a small ImGui one.

The desktop's (imgui-bundle's ``portable_file_dialogs``: Windows' and macOS's own, zenity or
kdialog on Linux) is used where :func:`native_available` says so; the ImGui one, a path to
type and the matching files beside it, needs nothing and is the fallback: a headless window,
Xvfb without those helpers, ``PV112DEMO_DIALOGS=app`` (the tests set it, so that they meet
the same dialog everywhere), and after the native one's choice was refused (it then shows
the refusal with the chosen path). Saving over an existing file asks first,
and only the user's "Replace" lets the save replace a file: one that appears after OK is kept
(the save says so, and the dialog then asks). The folder is listed when it changes (another
folder typed, its modification time) or every :data:`LISTING_SECONDS`, not every frame.

It navigates: ``..`` and the folder's subfolders are listed above its files; a click on one
goes there (a save keeps the typed file name). Enter is OK. Only files the caller's
``accept`` takes are offered (a scene dialog does not offer ``pyproject.toml``). Its text
wraps at the dialog's width, which never exceeds the window's.
"""

from __future__ import annotations

import os
import shutil
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from imgui_bundle import imgui

from pv112demo.i18n import N_, _

#: The environment variable that picks the dialog: "app" (the ImGui one), or "native".
DIALOGS_ENV = "PV112DEMO_DIALOGS"
#: The helper programs portable_file_dialogs runs on Linux, one of which must be there.
LINUX_HELPERS = ("zenity", "kdialog", "matedialog", "qarma")


def native_available() -> bool:
    """Whether the desktop's own file dialog can be shown (see the module's description)."""
    choice = os.environ.get(DIALOGS_ENV, "").strip().lower()
    if choice == "app":
        return False
    if sys.platform in ("win32", "darwin"):
        return True
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return False
    return any(shutil.which(h) for h in LINUX_HELPERS)


def _native(title: str, path: str, suffixes: tuple[str, ...], saving: bool) -> Any:
    from imgui_bundle import portable_file_dialogs as pfd

    filters = [" ".join(suffixes), " ".join(f"*{s}" for s in suffixes), _("All files"), "*"]
    if saving:
        return pfd.save_file(title, path, filters)
    return pfd.open_file(title, path, filters)


#: How old a folder's listing may get before it is read again (files another program adds
#: show up within this time even where the folder's modification time does not change).
LISTING_SECONDS = 2.0


@dataclass
class _Request:
    title: str
    path: str
    suffixes: tuple[str, ...]
    on_ok: Callable[..., str | None]
    saving: bool
    accept: Callable[[Path], bool] | None = None
    typed: str | None = None  # the path as the text field last had it
    opened: bool = False
    confirm: bool = False
    error: str = ""


class FileDialog:
    """One modal dialog at a time; ``on_ok`` returns an error message or None.

    Attributes:
        listings: How many times a folder was listed (tests: not once a frame).
        shown: The dialog's window as last drawn, (x, y, width, height) in pixels, or None.
        ok_button: Its OK (or Replace) button as last drawn, the same way (tests click it).
    """

    def __init__(self) -> None:
        self.request: _Request | None = None
        self.listings = 0
        self.shown: tuple[float, float, float, float] | None = None
        self.ok_button: tuple[float, float, float, float] | None = None
        #: The desktop's dialog while it is showing (polled each frame), else None.
        self.native: Any = None
        #: Whether :meth:`ask` may use the desktop's dialog (False: a headless window).
        self.allow_native = True
        self._listing: tuple[tuple[str, tuple[str, ...], int], float, list[Path]] | None = None
        #: The subfolders of the folder last listed by :meth:`files` (navigation).
        self.folders: list[Path] = []

    def ask(self, title: str, path: Path | str, suffixes: tuple[str, ...],
            on_ok: Callable[..., str | None], saving: bool = False,
            accept: Callable[[Path], bool] | None = None) -> None:
        """Open the dialog (it shows on the next frame).

        Args:
            title: The dialog's title.
            path: The path it starts with (a folder, or a file's suggested name).
            suffixes: The file types listed.
            on_ok: Called with the chosen path; when ``saving``, also with whether the user
                said "Replace" (without it the save must not replace a file).
            saving: Whether the dialog saves (it asks before naming an existing file).
            accept: Which of the files with a right suffix are offered (e.g. only those a
                scene loader reads); all of them when None.
        """
        self.request = _Request(title, str(path), suffixes, on_ok, saving, accept)
        self._listing = None
        self.native = None
        if self.allow_native and native_available():
            try:
                self.native = _native(title, str(path), suffixes, saving)
            except Exception:  # no desktop dialog after all: the ImGui one
                self.native = None

    def poll(self) -> None:
        """Take the desktop's dialog's answer, once it has one.

        Cancelled closes the request; a chosen file goes to ``on_ok``, and a refusal opens the
        ImGui dialog on that path, saying why.
        """
        r, native = self.request, self.native
        if r is None or native is None or not native.ready(0):
            return
        self.native = None
        chosen = native.result()
        if isinstance(chosen, list):
            chosen = chosen[0] if chosen else ""
        if not chosen:
            self.request = None  # cancelled
            return
        r.path = chosen
        # The desktop's save dialog asked before naming an existing file itself.
        r.confirm = r.saving and _exists(Path(chosen))
        self.ok()

    def files(self, path_text: str, suffixes: tuple[str, ...],
              now: float | None = None,
              accept: Callable[[Path], bool] | None = None) -> list[Path]:
        """:meth:`candidates`, listed again only when the folder or its contents changed.

        The folder's modification time is checked every frame (one stat); the listing is
        read again when it or the folder differs, or after :data:`LISTING_SECONDS`.
        """
        now = time.monotonic() if now is None else now
        try:
            p = Path(path_text).expanduser()
            folder = p if p.is_dir() else p.parent
            key = (str(folder), suffixes, folder.stat().st_mtime_ns)
        except (OSError, ValueError, RuntimeError):
            return []
        if self._listing is not None:
            old_key, when, entries = self._listing
            if old_key == key and now - when < LISTING_SECONDS:
                return entries
        entries = self.candidates(str(folder), suffixes, accept)
        self.folders = subfolders(folder)
        self.listings += 1
        self._listing = (key, now, entries)
        return entries

    @property
    def is_open(self) -> bool:
        """Whether a dialog is showing."""
        return self.request is not None

    @staticmethod
    def candidates(path_text: str, suffixes: tuple[str, ...],
                   accept: Callable[[Path], bool] | None = None) -> list[Path]:
        """Files with the right suffix (and ``accept``'s yes) in the typed path's folder."""
        try:  # whatever is typed (a name too long, a NUL, a loop of links) lists nothing
            p = Path(path_text).expanduser()
            folder = p if p.is_dir() else p.parent
            entries = sorted(folder.iterdir())
            # A name that is not UTF-8 cannot be shown or typed in ImGui: it is not offered.
            return [e for e in entries if e.is_file() and e.suffix.lower() in suffixes
                    and _utf8(e.name) and (accept is None or accept(e))][:200]
        except (OSError, ValueError, RuntimeError):
            return []

    def ok(self) -> bool:
        """The OK (or Replace) button: ask before naming an existing file, else call on_ok.

        Returns:
            Whether the dialog is done (else it shows the error, or asks to replace).
        """
        r = self.request
        if r is None:
            return True
        target = Path(r.path).expanduser()
        if r.saving and _exists(target) and not r.confirm:
            r.confirm = True
            return False
        error = r.on_ok(target, r.confirm) if r.saving else r.on_ok(target)
        if error:
            r.error = error
            # A file that appeared after OK was kept: now the user may replace it.
            r.confirm = r.saving and not r.confirm and _exists(target)
            return False
        self.request = None
        return True

    def draw(self) -> None:
        """Draw the dialog if one is asked for."""
        self.poll()
        r = self.request
        if r is None or self.native is not None:
            return
        if not r.opened:
            imgui.open_popup("###dialog")
            r.opened = True
        scale = imgui.get_style().font_scale_main
        pad = imgui.get_style().window_padding.x
        # Never wider than the window: its contents (and a long error) fit inside.
        width = max(120 * scale, min(520 * scale, imgui.get_io().display_size.x - 4 * pad))
        imgui.set_next_window_size(imgui.ImVec2(width + 2 * pad, 0), imgui.Cond_.appearing)
        visible, _open = imgui.begin_popup_modal(f"{r.title}###dialog", None,
                                                 imgui.WindowFlags_.always_auto_resize)
        if not visible:
            return
        imgui.push_text_wrap_pos(imgui.get_cursor_pos_x() + width)
        imgui.set_next_item_width(width)
        if r.typed is not None and r.path != r.typed:
            # The path changed outside the field (a folder or file clicked, a refusal): the
            # field, while it has the keyboard, keeps its own copy of the text and would put
            # the old one back; it takes the new text and keeps the keyboard.
            imgui.internal.clear_active_id()
            imgui.set_keyboard_focus_here()
        elif imgui.is_window_appearing():
            imgui.set_keyboard_focus_here()
        changed, r.path = imgui.input_text("##path", r.path)
        r.typed = r.path
        if changed:
            r.confirm = False
            r.error = ""
        files = self.files(r.path, r.suffixes, accept=r.accept)
        here = _folder(r.path)
        places = ([here.parent] if here is not None and here.parent != here else []) \
            + self.folders
        # what the folder holds ("../", the way up, is no folder of it)
        imgui.text_disabled(listing_label(bool(self.folders), bool(files), r.suffixes))
        if imgui.begin_child("files", imgui.ImVec2(width, 160 * scale),
                             imgui.ChildFlags_.borders):
            for k, place in enumerate(places):
                name = ".." if k == 0 and here is not None and place == here.parent \
                    else place.name
                if imgui.selectable(f"{name}{os.sep}##folder{k}", False)[0]:
                    r.path = go_to(place, r.path, r.saving)
                    r.confirm, r.error = False, ""
            for f in files:
                if imgui.selectable(f.name, str(f) == r.path)[0]:
                    r.path = str(f)
                    r.confirm = False
        imgui.end_child()
        if r.error:
            imgui.text_colored(imgui.ImVec4(1, 0.4, 0.4, 1), r.error)
        target = Path(r.path).expanduser()
        if r.confirm:
            imgui.text_colored(imgui.ImVec4(1, 0.8, 0.3, 1),
                               _("{name} exists. Replace it?").format(name=target.name))
        imgui.pop_text_wrap_pos()
        label = _("Replace") if r.confirm else _("OK")
        enter = imgui.is_key_pressed(imgui.Key.enter) \
            or imgui.is_key_pressed(imgui.Key.keypad_enter)
        pos, size = imgui.get_window_pos(), imgui.get_window_size()
        self.shown = (pos.x, pos.y, size.x, size.y)
        clicked = imgui.button(label, imgui.ImVec2(120 * scale, 0))
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.ok_button = (lo.x, lo.y, hi.x - lo.x, hi.y - lo.y)
        if (clicked or enter) and self.ok():
            imgui.close_current_popup()
            imgui.end_popup()
            return
        imgui.same_line()
        if imgui.button(_("Cancel"), imgui.ImVec2(120 * scale, 0)) \
                or imgui.is_key_pressed(imgui.Key.escape):
            self.request = None
            imgui.close_current_popup()
        imgui.end_popup()


#: What the list under the path shows, said truthfully (it lists folders, files, both or
#: neither); ``{suffixes}`` the file names' endings.
LISTING = {
    (True, True): N_("folders and files here ({suffixes}):"),
    (False, True): N_("files here ({suffixes}):"),
    (True, False): N_("folders here (no {suffixes} files):"),
    (False, False): N_("nothing here: no folders, no {suffixes} files"),
}


def listing_label(folders: bool, files: bool, suffixes: Sequence[str]) -> str:
    """The line above the list: what it holds (folders, files of ``suffixes``, both, none)."""
    return _(LISTING[folders, files]).format(suffixes=" ".join(suffixes))


def _folder(path_text: str) -> Path | None:
    """The folder a typed path points into, or None (a name that cannot be a path)."""
    try:
        p = Path(path_text).expanduser()
        return p if p.is_dir() else p.parent
    except (OSError, ValueError, RuntimeError):
        return None


def subfolders(folder: Path) -> list[Path]:
    """The folder's subfolders one can go into (not hidden, names ImGui can show)."""
    try:
        return [e for e in sorted(folder.iterdir()) if not e.name.startswith(".")
                and _utf8(e.name) and e.is_dir()][:200]
    except (OSError, ValueError, RuntimeError):
        return []


def go_to(folder: Path, path_text: str, saving: bool) -> str:
    """The path after a click on ``folder``: a save keeps the typed file name."""
    typed = Path(path_text).expanduser()
    try:
        name = "" if typed.is_dir() or path_text.endswith(("/", os.sep)) else typed.name
    except (OSError, ValueError):
        name = ""
    if saving and name:
        return str(folder / name)
    return str(folder) + os.sep


def _exists(path: Path) -> bool:
    try:
        return path.exists()
    except (OSError, ValueError):  # a name too long or with a NUL: the callback says why
        return False


def _utf8(name: str) -> bool:
    try:
        name.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True
