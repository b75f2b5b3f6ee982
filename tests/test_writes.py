"""Nothing a user made is lost (issue 9, item 4): scene files and screenshots are written to a
temporary in the same folder, fsynced and moved into place; a full disk, a read-only file
system, a file that appears meanwhile, a symlink or a folder at the target leave every
existing file as it was and no temporary behind.

The full-disk and read-only cases mount a small tmpfs, which needs root: they skip, saying so,
elsewhere (CI runs as root, so there they run).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import stat
import subprocess
import time
import uuid
from pathlib import Path

import pytest
from conftest import platform_skip
from test_hostile import POSIX, cli_error, one_line

from pv112demo import userfiles
from pv112demo.scene import MAX_LIGHTS, Light, Scene, SceneError, load_scene, save_scene
from pv112demo.userfiles import UserFileError, write_user_file


def listing(folder: Path) -> dict[str, bytes]:
    """Every file in a folder with its bytes (temporaries would show up here)."""
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def test_a_new_scene_file(tmp_path):
    out = save_scene(Scene(), tmp_path / "new.toml")
    assert load_scene(out) == Scene()
    assert list(listing(tmp_path)) == ["new.toml"]


def test_new_files_get_the_umask_permissions(tmp_path):
    old = os.umask(0o027)
    try:
        save_scene(Scene(), tmp_path / "s.toml")
        write_user_file(tmp_path / "x.png", b"png", "screenshot")
    finally:
        os.umask(old)
    for name in ("s.toml", "x.png"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == 0o640, name


def test_a_replaced_file_keeps_its_permissions(tmp_path):
    target = tmp_path / "mine.toml"
    target.write_text("# mine\n")
    target.chmod(0o604)
    save_scene(Scene(), target, overwrite=True)
    assert stat.S_IMODE(target.stat().st_mode) == 0o604
    assert load_scene(target) == Scene()


def test_an_existing_file_is_kept_without_overwrite(tmp_path):
    target = tmp_path / "mine.toml"
    target.write_text("# my work\n")
    with pytest.raises(SceneError) as info:
        save_scene(Scene(), target)
    assert "exists; not overwritten" in one_line(str(info.value))
    assert listing(tmp_path) == {"mine.toml": b"# my work\n"}


def test_a_file_that_appears_while_saving_is_kept(tmp_path, monkeypatch):
    # The race: the target does not exist when checked, and someone writes it before the move.
    target = tmp_path / "race.toml"
    real_link = os.link

    def link_after_someone_else(src, dst, *args, **kwargs):
        Path(dst).write_text("# theirs\n")
        return real_link(src, dst, *args, **kwargs)

    monkeypatch.setattr(userfiles.os, "link", link_after_someone_else)
    with pytest.raises(SceneError) as info:
        save_scene(Scene(), target)
    assert "appeared while saving; kept it" in one_line(str(info.value))
    assert listing(tmp_path) == {"race.toml": b"# theirs\n"}


def test_the_race_without_hard_links_uses_a_no_replace_rename(tmp_path, monkeypatch):
    # A file system without hard links (FAT): renameat2(RENAME_NOREPLACE) keeps the guarantee.
    def no_links(src, dst, *args, **kwargs):
        raise OSError(1, "Operation not permitted")

    monkeypatch.setattr(userfiles.os, "link", no_links)
    save_scene(Scene(), tmp_path / "a.toml")
    assert load_scene(tmp_path / "a.toml") == Scene()
    real_rename = userfiles._rename_noreplace

    def rename_after_someone_else(src, dst):
        Path(dst).write_text("# theirs\n")
        real_rename(src, dst)

    monkeypatch.setattr(userfiles, "_rename_noreplace", rename_after_someone_else)
    with pytest.raises(SceneError, match="appeared while saving"):
        save_scene(Scene(), tmp_path / "b.toml")
    assert listing(tmp_path)["b.toml"] == b"# theirs\n" and len(listing(tmp_path)) == 2


def test_a_symlink_at_the_target_is_followed(tmp_path):
    real = tmp_path / "real.toml"
    real.write_text("# old\n")
    link = tmp_path / "link.toml"
    link.symlink_to(real.name)
    assert save_scene(Scene(), link, overwrite=True) == real
    assert link.is_symlink() and load_scene(real) == Scene()
    with pytest.raises(SceneError, match="exists"):
        save_scene(Scene(), link)  # the file it points to exists: not overwritten


def test_a_dangling_symlink_is_refused(tmp_path):
    link = tmp_path / "dangling.toml"
    link.symlink_to("nowhere.toml")
    with pytest.raises(SceneError) as info:
        save_scene(Scene(), link, overwrite=True)
    assert "a symbolic link to a missing file" in one_line(str(info.value))
    assert link.is_symlink() and not (tmp_path / "nowhere.toml").exists()


@pytest.mark.parametrize("make", ["folder", pytest.param("fifo", marks=pytest.mark.needs(
    "posix", "FIFOs"))])
def test_something_not_a_file_at_the_target_is_refused(tmp_path, make):
    target = tmp_path / "t.toml"
    target.mkdir() if make == "folder" else os.mkfifo(target)
    with pytest.raises(SceneError) as info:
        save_scene(Scene(), target, overwrite=True)
    assert "not replaced by a scene file" in one_line(str(info.value))
    assert [p.name for p in tmp_path.iterdir()] == ["t.toml"]


def test_a_missing_folder(tmp_path):
    with pytest.raises(SceneError, match="no such folder"):
        save_scene(Scene(), tmp_path / "no" / "s.toml")


@pytest.mark.parametrize(("change", "part"), [
    (lambda s: dataclasses.replace(s, camera=dataclasses.replace(s.camera, fovy=math.nan)),
     "camera.fovy = nan: NaN is not a value"),
    (lambda s: dataclasses.replace(s, lights=[Light()] * (MAX_LIGHTS + 1)),
     "too many lights"),
    (lambda s: dataclasses.replace(s, material=dataclasses.replace(
        s.material, shininess=math.inf)), "material.shininess = inf: infinity is not a value"),
    pytest.param(lambda s: dataclasses.replace(s, model=dataclasses.replace(
        s.model, path=os.fsdecode(b"/tmp/caf\xe9.obj"))), "is not UTF-8 text", marks=POSIX),
])
def test_a_scene_that_would_not_load_back_is_not_written(tmp_path, change, part):
    target = tmp_path / "s.toml"
    target.write_text("# kept\n")
    with pytest.raises(SceneError) as info:
        save_scene(change(Scene()), target, overwrite=True)
    assert part in one_line(str(info.value)) and "not saved" in str(info.value)
    assert listing(tmp_path) == {"s.toml": b"# kept\n"}


def test_control_characters_in_a_path_round_trip(tmp_path):
    scene = Scene()
    scene.model = dataclasses.replace(scene.model, path=str(tmp_path / 'we"ird\n\x07\\.obj'))
    save_scene(scene, tmp_path / "s.toml")
    assert load_scene(tmp_path / "s.toml").model.path == scene.model.path


@pytest.mark.gl
def test_screenshot_race_keeps_the_other_file(capsys, tmp_path, monkeypatch):
    out = tmp_path / "shot.png"
    real_link = os.link

    def link_after_someone_else(src, dst, *args, **kwargs):
        Path(dst).write_bytes(b"theirs")
        return real_link(src, dst, *args, **kwargs)

    monkeypatch.setattr(userfiles.os, "link", link_after_someone_else)
    line = cli_error(capsys, "--screenshot", str(out), "--size", "16x16")
    assert "shot.png: appeared while saving; kept it" in line
    assert listing(tmp_path) == {"shot.png": b"theirs"}


# --- a full disk, a read-only file system (a small tmpfs; needs root) -----------------------


@pytest.fixture
def small_disk(tmp_path):
    """A 64 KiB tmpfs, mounted for the test (root only; skips elsewhere, saying so)."""
    platform_skip("linux", "a tmpfs mounted for a full disk")
    folder = tmp_path / f"disk-{uuid.uuid4().hex[:8]}"
    folder.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs for the full-disk case needs root (CI runs as root)")
    p = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(folder)],
                       capture_output=True, text=True)
    if p.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here (a container without the right?): "
                    f"{p.stderr.strip()}")
    try:
        yield folder
    finally:
        with contextlib.suppress(OSError):
            subprocess.run(["umount", "-l", str(folder)], check=False)


def _fill(folder: Path) -> None:
    """Fill the disk but for one block (a scene file needs about 2 KiB)."""
    fd = os.open(folder / "filler", os.O_WRONLY | os.O_CREAT)
    try:
        with contextlib.suppress(OSError):
            while True:
                os.write(fd, b"\0" * 1024)
        os.ftruncate(fd, max(0, os.fstat(fd).st_size - 1024))
    finally:
        os.close(fd)


def test_a_full_disk_loses_nothing(small_disk):
    mine = small_disk / "mine.toml"
    mine.write_text("# my work\n")
    _fill(small_disk)
    before = listing(small_disk)
    for target, overwrite in ((small_disk / "new.toml", False), (mine, True)):
        with pytest.raises(SceneError) as info:
            save_scene(Scene(), target, overwrite=overwrite)
        assert "cannot write: no space left on the device" in one_line(str(info.value))
        assert listing(small_disk) == before  # no temporary, no partial file, mine as it was


def test_a_full_disk_screenshot_is_one_line(capsys, small_disk):
    _fill(small_disk)
    before = listing(small_disk)
    line = cli_error(capsys, "--screenshot", str(small_disk / "big.png"), "--size", "512x512")
    assert "big.png: cannot write: no space left on the device" in line
    assert listing(small_disk) == before


def test_a_read_only_file_system(small_disk):
    mine = small_disk / "mine.toml"
    mine.write_text("# my work\n")
    subprocess.run(["mount", "-o", "remount,ro", str(small_disk)], check=True)
    for target, overwrite in ((small_disk / "new.toml", False), (mine, True)):
        with pytest.raises(SceneError) as info:
            save_scene(Scene(), target, overwrite=overwrite)
        assert "read-only file system" in one_line(str(info.value))
    assert listing(small_disk) == {"mine.toml": b"# my work\n"}


def test_write_user_file_cleans_up_on_any_failure(tmp_path, monkeypatch):
    def broken_fsync(fd):
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(userfiles.os, "fsync", broken_fsync)
    with pytest.raises(UserFileError) as info:
        write_user_file(tmp_path / "x.png", b"data", "screenshot")
    assert "cannot write: Input/output error" in one_line(str(info.value))
    assert not list(tmp_path.iterdir())


# --- issue 18, item 4: exports all or none, interrupted saves, stale temporaries --------------


LESSON = Path(__file__).resolve().parents[1] / "assets" / "lessons" / "pv112-05"


def _lesson_copy(folder: Path, count: int) -> Path:
    folder.mkdir()
    for step in sorted(LESSON.glob("*.toml"))[:count]:
        (folder / step.name).write_bytes(step.read_bytes())
    return folder


@pytest.mark.parametrize(("make", "part"), [
    (lambda tmp: "", "an empty folder name"),
    (lambda tmp: ".", "an empty folder name"),
    (lambda tmp: _symlink(tmp / "dangling", tmp / "gone"), "a symbolic link to a missing folder"),
    (lambda tmp: _loop_of_links(tmp), "a loop of symbolic links"),
])
def test_an_export_folder_that_cannot_be(capsys, tmp_path, make, part):
    # Before: --export "" wrote into the current folder and exited 0; a dangling link or a
    # loop said "File exists".
    folder = _lesson_copy(tmp_path / "lesson", 2)
    where = str(make(tmp_path))
    before = sorted(p.name for p in tmp_path.iterdir())
    line = cli_error(capsys, "--lesson", str(folder), "--export", where)
    assert part in line and "File exists" not in line
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def _symlink(link: Path, target: Path) -> str:
    link.symlink_to(target)
    return str(link)


def _loop_of_links(tmp: Path) -> str:
    (tmp / "a").symlink_to(tmp / "b")
    (tmp / "b").symlink_to(tmp / "a")
    return str(tmp / "a")


def test_a_set_of_files_is_all_or_none_on_a_full_disk(small_disk):
    _fill(small_disk)
    before = listing(small_disk)
    items = [(small_disk / f"{k}.png", bytes(400) * (k + 1)) for k in range(8)]
    with pytest.raises(UserFileError) as info:
        userfiles.write_user_files(items, "screenshot")
    assert "no space left on the device" in one_line(str(info.value))
    assert listing(small_disk) == before  # none of the set, no temporary


def test_a_set_whose_file_appears_meanwhile_is_rolled_back(tmp_path, monkeypatch):
    real_link = os.link

    def link(src, dst, *args, **kwargs):
        if Path(dst).name == "2.png":
            Path(dst).write_bytes(b"theirs")
        return real_link(src, dst, *args, **kwargs)

    monkeypatch.setattr(userfiles.os, "link", link)
    with pytest.raises(UserFileError, match="2.png: appeared while saving; kept it"):
        userfiles.write_user_files([(tmp_path / f"{k}.png", b"mine") for k in range(4)],
                                   "screenshot")
    assert listing(tmp_path) == {"2.png": b"theirs"}  # 0 and 1 were published and removed


@pytest.mark.gl
def test_an_export_on_a_full_disk_leaves_no_partial_set(small_disk, tmp_path):
    # Before: 2 of 3 images stayed, and a rerun was refused because they existed.
    folder = _lesson_copy(tmp_path / "lesson", 3)
    sizes = [len(p.read_bytes()) for p in _export_here(folder, tmp_path / "probe")]
    _fill(small_disk)
    free = os.statvfs(small_disk).f_bavail * os.statvfs(small_disk).f_frsize
    assert free < sum(sizes), (free, sizes)  # the disk takes some of the set, not all
    out = small_disk / "handout"
    p = _run_app("--lesson", str(folder), "--export", str(out), "--size", "320x200")
    assert p.returncode == 2 and "no space left on the device" in one_line(p.stderr)
    assert not out.exists()  # made for the export, removed with it
    assert sorted(listing(small_disk)) == ["filler"]


def _run_app(*args: str) -> subprocess.CompletedProcess:
    import sys

    root = Path(__file__).resolve().parents[1]
    return subprocess.run([sys.executable, str(root / "app.py"), *args], capture_output=True,
                          text=True, cwd=root, timeout=300)


def _export_here(folder: Path, out: Path) -> list[Path]:
    p = _run_app("--lesson", str(folder), "--export", str(out), "--size", "320x200")
    assert p.returncode == 0, p.stderr
    return sorted(out.iterdir())


def test_stale_temporaries_of_the_file_are_removed_by_its_next_save(tmp_path):
    old, young = tmp_path / ".x.png.abcd1234.tmp", tmp_path / ".x.png.zzzz9999.tmp"
    other, theirs = tmp_path / ".y.png.abcd1234.tmp", tmp_path / ".x.png.notours.tmp"
    for p in (old, young, other, theirs):
        p.write_bytes(b"left over")
    an_hour_ago = time.time() - 3600
    for p in (old, other, theirs):
        os.utime(p, (an_hour_ago, an_hour_ago))
    write_user_file(tmp_path / "x.png", b"png", "screenshot")
    # the old one of x.png goes; a young one (a save in progress?), another file's and a
    # name not of our making stay
    assert sorted(listing(tmp_path)) == sorted(p.name for p in (young, other, theirs)) + [
        "x.png"]


_SLOW_SAVE = """
import os, signal, sys, time
from pathlib import Path
from pv112demo import userfiles
# SIGINT's disposition is inherited: a test run started where SIGINT is ignored (a
# background job of a shell without job control, nohup-like runners) gives this child
# SIG_IGN, and Python then installs no KeyboardInterrupt handler. Say which one is meant.
if sys.argv[2] == "ignored":
    signal.signal(signal.SIGINT, signal.SIG_IGN)
else:
    signal.signal(signal.SIGINT, signal.default_int_handler)
real_fsync = os.fsync
def slow_fsync(fd):
    print("saving", flush=True)
    time.sleep(1.5)
    real_fsync(fd)
userfiles.os.fsync = slow_fsync
try:
    userfiles.write_user_file(Path(sys.argv[1]), b"x" * 100000, "screenshot", overwrite=True)
except KeyboardInterrupt:
    sys.exit(130)
print("saved", flush=True)
"""


@pytest.mark.parametrize(("sig", "status", "sigint"), [
    ("SIGTERM", -15, "default"), ("SIGINT", 130, "default"), ("SIGINT", 0, "ignored")])
@pytest.mark.needs("posix", "SIGTERM and SIGINT sent to a process")
def test_a_signal_during_a_save_leaves_no_temporary(tmp_path, sig, status, sigint):
    # Before: .out.png.*.tmp stayed in 50 of 50 SIGTERM runs. Now the signal waits until the
    # save is done (or undone), then stops the process as it asked; a SIGINT the process
    # ignores (nohup, a background job) stays ignored: the save finishes, exit 0.
    # The child's SIGINT disposition is set by the child, not inherited from whatever ran
    # pytest: under a pytest started with SIGINT ignored the SIGINT case exited 0, not 130
    # (as in the mutation run's WRITES subsets, 2026-12-21).
    import signal
    import sys

    target = tmp_path / "out.png"
    target.write_bytes(b"old")
    child = subprocess.Popen([sys.executable, "-c", _SLOW_SAVE, str(target), sigint],
                             stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline() == "saving\n"  # inside the save, temporary written
        assert any(p.name.endswith(".tmp") for p in tmp_path.iterdir())
        child.send_signal(getattr(signal, sig))
        assert child.wait(timeout=60) == status
    finally:
        child.kill()
    assert listing(tmp_path) == {"out.png": b"x" * 100000}


@pytest.mark.gl
@pytest.mark.needs("posix", "SIGTERM sent to a process")
def test_sigterm_at_random_moments_of_a_screenshot_leaves_no_temporary(tmp_path):
    import random
    import signal
    import sys

    root = Path(__file__).resolve().parents[1]
    rng = random.Random(19)
    for k in range(5):
        out = tmp_path / f"shot{k}.png"
        child = subprocess.Popen([sys.executable, str(root / "app.py"), "--screenshot",
                                  str(out), "--size", "1024x1024"], cwd=root,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.5, 3.0))
        child.send_signal(signal.SIGTERM)
        child.wait(timeout=120)
        assert not [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")], k
        if out.exists():  # finished before the signal, or during the save: whole
            from PIL import Image

            assert Image.open(out).size == (1024, 1024)


# --- the window's Save and screenshot: only the user's "Replace" replaces ---------------------


def _files(tmp_path):
    import numpy as np

    from pv112demo.ui.files import FileActions
    from pv112demo.ui.state import AppState

    shots = []
    files = FileActions(AppState.create(Scene(), "material"),
                        lambda what: np.zeros((4, 4, 4), np.uint8),
                        lambda p, replace: shots.append((p, replace)))
    return files, shots


def test_the_window_save_keeps_a_file_that_appeared_after_ok(tmp_path):
    files, _shots = _files(tmp_path)
    target = tmp_path / "scene.toml"
    target.write_text("# appeared after OK\n")  # the dialog saw no file, so asked nothing
    assert "appeared" in files.save(target) or "exists" in files.save(target)
    assert target.read_text() == "# appeared after OK\n"
    assert files.save(target, replace=True) is None  # the user's Replace
    assert load_scene(target) == Scene()


def test_the_window_screenshots_keep_a_file_that_appeared(tmp_path):
    files, shots = _files(tmp_path)
    target = tmp_path / "shot.png"
    target.write_bytes(b"theirs")
    assert "exists; not overwritten" in files.screenshot("screen", target)
    assert target.read_bytes() == b"theirs"
    files.screenshot("window", target)
    assert shots == [(target, False)]  # the whole window is saved after the next frame
    assert "exists; not overwritten" in files.save_png(__import__("numpy").zeros(
        (4, 4, 4), "uint8"), target, *shots[0][1:])
    assert target.read_bytes() == b"theirs"


def test_the_dialog_replaces_only_after_the_user_said_replace(tmp_path):
    from pv112demo.ui.dialog import FileDialog

    calls = []
    dialog = FileDialog()
    target = tmp_path / "scene.toml"

    def save(path, replace):
        calls.append(replace)
        return save_scene(Scene(), path, overwrite=replace) and None

    def on_ok(path, replace):
        try:
            return save(path, replace)
        except SceneError as e:
            return str(e)

    dialog.ask("Save", target, (".toml",), on_ok, saving=True)
    target.write_text("# appeared after the dialog opened\n")
    assert not dialog.ok()  # it exists now: the dialog asks first, nothing is called
    assert calls == [] and dialog.request.confirm
    assert dialog.ok() and calls == [True]  # the user's Replace
    # a file that appears between OK and the save is kept, and then the dialog asks
    target.unlink()
    dialog.ask("Save", target, (".toml",), lambda p, r: (target.write_text("# theirs\n"),
                                                          on_ok(p, r))[1], saving=True)
    assert not dialog.ok()
    assert "appeared" in dialog.request.error or "exists" in dialog.request.error
    assert target.read_text() == "# theirs\n" and dialog.request.confirm


def test_the_dialog_lists_the_folder_only_when_it_changes(tmp_path):
    from pv112demo.ui import dialog as dialog_module

    d = dialog_module.FileDialog()
    (tmp_path / "a.toml").write_text("")
    for frame in range(100):  # a hundred frames, one listing
        assert [p.name for p in d.files(str(tmp_path / "new.toml"), (".toml",), now=frame / 60)] \
            == ["a.toml"]
    assert d.listings == 1
    (tmp_path / "b.toml").write_text("")  # the folder's mtime changes
    names = [p.name for p in d.files(str(tmp_path / "new.toml"), (".toml",), now=2.0)]
    assert names == ["a.toml", "b.toml"] and d.listings == 2
    other = tmp_path / "other"
    other.mkdir()
    assert d.files(str(other) + "/", (".toml",), now=2.1) == [] and d.listings == 3
    assert d.files(str(other) + "/", (".toml",), now=2.2 + dialog_module.LISTING_SECONDS) == []
    assert d.listings == 4  # the timer: a change the folder's mtime did not show


@pytest.mark.parametrize("size_said", [0, 100], ids=["size-0-like-proc", "grew-after-fstat"])
def test_a_file_holding_more_than_its_size_said_is_refused_not_cut(tmp_path, monkeypatch,
                                                                    size_said):
    # A /proc-like file says 0 bytes and holds more; a file may grow between fstat and read.
    # Past the limit it is refused: never silently cut at the limit and loaded as if whole.
    path = tmp_path / "s.toml"
    path.write_bytes(b"#" * 1000)
    real_fstat = os.fstat

    def fstat_saying(fd):
        st = real_fstat(fd)
        return os.stat_result((*st[:6], size_said, *st[7:]))

    monkeypatch.setattr(userfiles.os, "fstat", fstat_saying)
    assert userfiles.read_user_file(path, "scene file", 1000) == b"#" * 1000
    with pytest.raises(UserFileError, match="s.toml: is .*; a scene file may be at most"):
        userfiles.read_user_file(path, "scene file", 999)
