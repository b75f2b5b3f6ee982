"""The student's shader file as the window's lab holds it: watched, reloaded, saved (pure, no GL).

A student edits the file in the lab's editor or in their own (VS Code, vim): :class:`FileWatcher`
looks at the file once every :data:`POLL_SECONDS` (one ``stat``, nothing read while it is as it
was), and only while the lab watches a file, so an idle window still draws nothing and wakes
only that often. A change (its modification time, size or inode: an editor that saves by
renaming a new file into place gives a new inode) is seen at the first poll after it, so a file
saved elsewhere is on screen within ``POLL_SECONDS`` plus one frame: the window's wait for
events ends at the next poll (``FileWatcher.due_in``).

:class:`LabDocument` decides what a change means. The editor's text as it was last loaded or
saved is the baseline: with no edits since, the file's new text is taken (``"reloaded"``); with
unsaved edits it is never taken silently, nor are the edits lost: the document holds both and
asks (``"conflict"``: keep mine, or take theirs). Saving writes atomically through
:func:`pv112demo.userfiles.write_user_file` (a temporary, flushed, moved into place): the
document's own file is replaced (the student opened it to edit it), a new name only where
nothing is there yet; and a change on disk that the watcher has not seen yet is looked at
before the save, so it too becomes a conflict instead of being overwritten.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from pv112demo.i18n import N_, _
from pv112demo.lab.glsl_check import MAX_SOURCE_BYTES, ShaderRefusedError, decode_source
from pv112demo.userfiles import UserFileError, display_path, read_user_file, write_user_file

#: How often a watched file is looked at, in seconds (one stat each time).
POLL_SECONDS = 0.1
#: The stages a file's extension names (anything else: the fragment shader).
STAGE_OF_SUFFIX = {".vert": "vertex", ".frag": "fragment"}


@dataclass(frozen=True)
class Stamp:
    """What a stat of the file says about its content: changed content changes one of these."""

    mtime_ns: int
    size: int
    inode: int


def stamp_of(path: Path, stat: Callable[[Path], os.stat_result] = os.stat) -> Stamp | None:
    """The file's :class:`Stamp`, or None where it cannot be stat-ed (missing for a moment)."""
    try:
        st = stat(path)
    except (OSError, ValueError):
        return None
    return Stamp(st.st_mtime_ns, st.st_size, st.st_ino)


class FileWatcher:
    """A file looked at every ``interval`` seconds, by the clock the caller gives.

    Args:
        path: The file.
        now: The time now (the watcher's clock; the window's is ``time.monotonic``).
        stat: How the file is stat-ed (tests give a fake).
        interval: Seconds between two looks.

    Attributes:
        baseline: The file as last seen (None: missing).
        polls: How many times it was looked at (tests: not once a frame).
    """

    def __init__(self, path: Path, now: float,
                 stat: Callable[[Path], os.stat_result] = os.stat,
                 interval: float = POLL_SECONDS) -> None:
        self.path = path
        self.stat = stat
        self.interval = interval
        self.baseline = stamp_of(path, stat)
        self.next_poll = now + interval
        self.polls = 0

    def due_in(self, now: float) -> float:
        """Seconds until the next look (0: now)."""
        return max(0.0, self.next_poll - now)

    def poll(self, now: float, force: bool = False) -> bool:
        """Look at the file if it is time (or ``force``); whether it changed since last seen.

        A file that is missing for a moment (an editor that deletes, then writes) is not a
        change: its next version is.
        """
        if not force and now < self.next_poll:
            return False
        self.next_poll = now + self.interval
        self.polls += 1
        stamp = stamp_of(self.path, self.stat)
        if stamp is None or stamp == self.baseline:
            return False
        self.baseline = stamp
        return True

    def accept(self) -> None:
        """The file as it is now is known (the lab just wrote it): not a change."""
        self.baseline = stamp_of(self.path, self.stat)


def read_shader_text(path: Path) -> str:
    """A student's shader file as text (the grader's checks: size, NUL, UTF-8, a BOM dropped).

    Raises:
        UserFileError: one line naming the file.
    """
    try:
        data = read_user_file(path, N_("shader file"), MAX_SOURCE_BYTES)
        return decode_source(data, display_path(path))
    except ShaderRefusedError as e:
        raise UserFileError(str(e)) from None


def stage_of(path: Path | None, default: str) -> str:
    """The stage a file is for, by its extension (``.vert``, ``.frag``), else ``default``."""
    if path is None:
        return default
    return STAGE_OF_SUFFIX.get(path.suffix.lower(), default)


@dataclass
class LabDocument:
    """The student's shader as the lab's editor holds it.

    Attributes:
        text: The editor's text now.
        saved: The text as last loaded or saved (no file: the template it started from).
        path: The file, or None (the template, not saved yet).
        watcher: Watches ``path`` (None without a file).
        conflict: The file's new text, which arrived while ``text`` had unsaved edits: the
            student chooses (:meth:`keep_mine`, :meth:`take_theirs`); None without one.
        reloads: How many times the file's new text was taken (tests, the lab's log).
        message: What the last poll or save did, for the status line ("" for nothing).
    """

    text: str
    saved: str
    path: Path | None = None
    watcher: FileWatcher | None = None
    conflict: str | None = None
    reloads: int = 0
    message: str = ""
    _stat: Callable[[Path], os.stat_result] = field(default=os.stat, repr=False)

    @classmethod
    def of_text(cls, text: str) -> LabDocument:
        """A document without a file (a template; saving asks for a name)."""
        return cls(text, text)

    @classmethod
    def of_file(cls, path: Path, now: float,
                stat: Callable[[Path], os.stat_result] = os.stat) -> LabDocument:
        """The document of a student's file, watched from ``now`` on.

        Raises:
            UserFileError: the file cannot be read as a shader, in one line.
        """
        text = read_shader_text(path)
        return cls(text, text, path, FileWatcher(path, now, stat), _stat=stat)

    @property
    def dirty(self) -> bool:
        """Whether the editor has edits not saved to the file."""
        return self.text != self.saved

    @property
    def name(self) -> str:
        """The file's name as shown ("" without a file)."""
        return display_path(self.path.name) if self.path is not None else ""

    def due_in(self, now: float) -> float | None:
        """Seconds until the file is looked at again (None: not watched)."""
        return None if self.watcher is None else self.watcher.due_in(now)

    def poll(self, now: float, force: bool = False) -> str | None:
        """Look at the file if it is time: "reloaded", "conflict" or None (nothing new).

        "reloaded": ``text`` is the file's new text (the editor shows it). "conflict": the
        editor's unsaved edits stay, the file's text waits in ``conflict``.
        """
        if self.watcher is None or not self.watcher.poll(now, force):
            return None
        try:
            theirs = read_shader_text(self.path)
        except UserFileError as e:  # half-written, or now binary: the editor keeps its text
            self.message = str(e)
            return None
        if theirs == self.text:  # saved elsewhere with what the editor has (or our own save)
            self.saved, self.conflict = theirs, None
            return None
        if not self.dirty:
            self.text = self.saved = theirs
            self.reloads += 1
            self.message = _("{name} changed on disk: reloaded").format(name=self.name)
            return "reloaded"
        self.conflict = theirs
        self.message = _("{name} changed on disk while you have unsaved edits: keep yours or "
                         "take the file's?").format(name=self.name)
        return "conflict"

    def keep_mine(self) -> None:
        """The conflict resolved for the editor's text: the next save replaces the file's."""
        if self.conflict is not None:
            self.saved, self.conflict = self.conflict, None  # the file has that text now
            self.message = _("kept your edits; saving replaces {name}").format(name=self.name)

    def take_theirs(self) -> None:
        """The conflict resolved for the file's text: the editor's edits are dropped."""
        if self.conflict is not None:
            self.text = self.saved = self.conflict
            self.conflict = None
            self.reloads += 1
            self.message = _("{name}: took the file's text").format(name=self.name)

    def save(self, now: float, path: Path | None = None, replace: bool = False) -> str | None:
        """Write the editor's text to its file (or to ``path``: a new name), atomically.

        The document's own file is replaced; another ``path`` only with ``replace`` (the
        user's "Replace" in the dialog). A change of the file on disk that was not seen yet
        is looked at first: it becomes a conflict, nothing is written.

        Returns:
            An error message, or None when it was saved.
        """
        target = path if path is not None else self.path
        if target is None:
            return _("no file yet: choose a name")
        own = path is None or (self.path is not None and _same_file(path, self.path))
        if self.conflict is not None:
            return _("{name} changed on disk: keep yours or take the file's first").format(
                name=self.name)
        if own and self.watcher is not None:
            text = self.text
            self.poll(now, force=True)
            if self.conflict is not None or self.text != text:
                return self.message
        data = self.text.encode("utf-8")
        try:
            written = write_user_file(target, data, N_("shader file"), overwrite=own or replace)
        except UserFileError as e:
            return str(e)
        if not own or self.path is None:
            self.path = written if path is None else path
            self.watcher = FileWatcher(self.path, now, self._stat)
        self.saved = self.text
        if self.watcher is not None:
            self.watcher.accept()
        self.message = _("saved {path}").format(path=display_path(target))
        return None


def _same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(a) == os.path.abspath(b)
