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
import uuid
from pathlib import Path

import pytest
from test_hostile import cli_error, one_line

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


@pytest.mark.parametrize("make", ["folder", "fifo"])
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
    (lambda s: dataclasses.replace(s, model=dataclasses.replace(
        s.model, path=os.fsdecode(b"/tmp/caf\xe9.obj"))), "is not UTF-8 text"),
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
    line, _ = cli_error(capsys, "--screenshot", str(out), "--size", "16x16")
    assert "shot.png: appeared while saving; kept it" in line
    assert listing(tmp_path) == {"shot.png": b"theirs"}


# --- a full disk, a read-only file system (a small tmpfs; needs root) -----------------------


@pytest.fixture
def small_disk(tmp_path):
    """A 64 KiB tmpfs, mounted for the test (root only; skips elsewhere, saying so)."""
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
    line, _ = cli_error(capsys, "--screenshot", str(small_disk / "big.png"), "--size", "512x512")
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
