"""The lab's student file (pv112demo/lab/document.py): watched, reloaded, saved, never lost.

Pure (no GL). The clock is the tests' own: "within half a second" is held by design, the
watcher looking at the file every POLL_SECONDS and taking a change at the first look after it.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from pv112demo.lab.document import POLL_SECONDS, FileWatcher, LabDocument, stage_of

TEXT = "// exercise: 01-difuzni\n#version 330 core\nvoid main() {}\n"


def save_elsewhere(path: Path, text: str) -> None:
    """What VS Code and vim do: a new file renamed over the old one (a new inode)."""
    tmp = path.with_name(path.name + ".swp")
    tmp.write_text(text)
    os.replace(tmp, path)


class CountingStat:
    """os.stat, counted."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, path):
        self.calls += 1
        return os.stat(path)


def test_the_poll_interval_makes_a_save_show_within_half_a_second():
    # a change is seen at the first poll after it: at most POLL_SECONDS later, plus a frame
    assert POLL_SECONDS <= 0.25


def test_a_change_is_seen_at_the_first_poll_after_it_and_not_before(tmp_path):
    path = tmp_path / "s.frag"
    path.write_text(TEXT)
    stat = CountingStat()
    w = FileWatcher(path, now=100.0, stat=stat)
    made = stat.calls
    assert not w.poll(100.0 + POLL_SECONDS / 2)  # not due: not even looked at
    assert stat.calls == made and w.polls == 0
    assert not w.poll(100.0 + POLL_SECONDS)  # due, unchanged
    assert w.polls == 1
    save_elsewhere(path, TEXT + "// changed\n")
    assert w.due_in(100.0 + POLL_SECONDS) == pytest.approx(POLL_SECONDS)
    assert not w.poll(100.0 + 1.5 * POLL_SECONDS)  # the next look is not due yet
    assert w.poll(100.0 + 2 * POLL_SECONDS)  # the first look after the change sees it
    assert not w.poll(100.0 + 3 * POLL_SECONDS)  # and only once
    assert w.polls == 3 and stat.calls == made + 3  # one stat a look, nothing read


def test_a_file_missing_for_a_moment_is_no_change(tmp_path):
    path = tmp_path / "s.frag"
    path.write_text(TEXT)
    w = FileWatcher(path, now=0.0)
    path.unlink()
    assert not w.poll(1.0)
    path.write_text(TEXT + "x\n")
    assert w.poll(2.0)


def test_a_change_with_no_edits_is_reloaded(tmp_path):
    path = tmp_path / "s.frag"
    path.write_text(TEXT)
    doc = LabDocument.of_file(path, now=0.0)
    assert not doc.dirty and doc.text == TEXT
    save_elsewhere(path, TEXT + "// theirs\n")
    assert doc.poll(1.0) == "reloaded"
    assert doc.text == doc.saved == TEXT + "// theirs\n" and doc.reloads == 1


def test_a_change_with_unsaved_edits_asks_and_loses_neither(tmp_path):
    path = tmp_path / "s.frag"
    path.write_text(TEXT)
    doc = LabDocument.of_file(path, now=0.0)
    doc.text = TEXT + "// mine\n"
    save_elsewhere(path, TEXT + "// theirs\n")
    assert doc.poll(1.0) == "conflict"
    assert doc.text == TEXT + "// mine\n" and doc.conflict == TEXT + "// theirs\n"
    # a save now is refused: the student chooses first
    assert doc.save(2.0) is not None
    assert path.read_text() == TEXT + "// theirs\n"
    doc.keep_mine()
    assert doc.conflict is None and doc.dirty
    assert doc.save(3.0) is None
    assert path.read_text() == TEXT + "// mine\n" and not doc.dirty
    assert doc.poll(4.0) is None  # our own save is not a change


def test_take_theirs_drops_the_edits(tmp_path):
    path = tmp_path / "s.frag"
    path.write_text(TEXT)
    doc = LabDocument.of_file(path, now=0.0)
    doc.text = TEXT + "// mine\n"
    save_elsewhere(path, TEXT + "// theirs\n")
    assert doc.poll(1.0) == "conflict"
    doc.take_theirs()
    assert doc.text == TEXT + "// theirs\n" and not doc.dirty and doc.conflict is None


def test_a_save_finds_a_change_the_watcher_has_not_seen_yet(tmp_path):
    path = tmp_path / "s.frag"
    path.write_text(TEXT)
    doc = LabDocument.of_file(path, now=0.0)
    doc.text = TEXT + "// mine\n"
    save_elsewhere(path, TEXT + "// theirs\n")
    # before any poll is due: the save looks first, and does not overwrite
    assert doc.save(0.01) is not None
    assert doc.conflict == TEXT + "// theirs\n"
    assert path.read_text() == TEXT + "// theirs\n"


def test_saving_is_atomic_and_keeps_the_file_mode(tmp_path):
    path = tmp_path / "s.frag"
    path.write_text(TEXT)
    os.chmod(path, 0o640)
    doc = LabDocument.of_file(path, now=0.0)
    inode = path.stat().st_ino
    doc.text = TEXT + "// mine\n"
    assert doc.save(1.0) is None
    # written to a temporary and moved into place (a new inode), nothing left beside it
    assert path.stat().st_ino != inode
    assert (path.stat().st_mode & 0o777) == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.frag"]


def test_a_template_is_saved_to_a_new_name_only_without_replacing(tmp_path):
    doc = LabDocument.of_text(TEXT)
    assert doc.save(0.0) is not None  # no file yet: the window asks for a name
    taken = tmp_path / "taken.frag"
    taken.write_text("someone's\n")
    assert doc.save(0.0, taken) is not None and taken.read_text() == "someone's\n"
    assert doc.save(0.0, taken, replace=True) is None and taken.read_text() == TEXT
    assert doc.path == taken and doc.watcher is not None  # now watched


def test_a_binary_file_on_disk_leaves_the_editor_as_it_is(tmp_path):
    path = tmp_path / "s.frag"
    path.write_text(TEXT)
    doc = LabDocument.of_file(path, now=0.0)
    path.write_bytes(b"\x00\x01binary")
    assert doc.poll(1.0) is None
    assert doc.text == TEXT and "s.frag" in doc.message


def test_the_stage_is_the_extension():
    assert stage_of(Path("a.vert"), "fragment") == "vertex"
    assert stage_of(Path("a.FRAG"), "vertex") == "fragment"
    assert stage_of(Path("a.glsl"), "vertex") == "vertex"
    assert stage_of(None, "fragment") == "fragment"
