"""Boundaries nothing guarded (issue 20, item 5): the shipped catalogue's plural forms at every
count, compare labels of fractional values, an editor's temporaries in a lesson folder, the
write path's fsyncs, equal toon thresholds, a typed number kept as the cell shows it."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from pv112demo import i18n
from pv112demo.commands import cells
from pv112demo.compare import parse_compare
from pv112demo.lessons import load_lesson, step_files
from pv112demo.resources import LESSONS_DIR
from pv112demo.scene import SceneError, load_scene, loads_scene, save_scene
from pv112demo.ui.state import AppState
from pv112demo.userfiles import write_user_file

ROOT = Path(__file__).resolve().parents[1]
#: Every count from 0 to 30 and large ones (the Czech forms do not repeat by the last digits).
COUNTS = [*range(31), 100, 101, 102, 104, 105, 111, 112, 122, 1000, 1001, 1002, 10**6, 10**9 + 3]


def czech_form(n: int) -> int:
    """Czech: 1 prvek, 2-4 prvky, 0 and 5 and more prvků (the grammar, not the file's rule)."""
    return 0 if n == 1 else 1 if 2 <= n <= 4 else 2


def test_czech_plurals_of_the_shipped_catalogue_at_every_count():
    plurals = [e for e in i18n.parse_po(i18n.po_path("cs").read_text("utf-8"))
               if e.get("msgid_plural")]
    assert len(plurals) >= 4
    i18n.use("cs")
    for e in plurals:
        forms = [str(s) for s in e["msgstr"]]
        assert len(forms) == 3, e["msgid"]
        for n in COUNTS:
            assert i18n.n_(str(e["msgid"]), str(e["msgid_plural"]), n) == forms[czech_form(n)], \
                (e["msgid"], n)
    words = {n: i18n.n_("has {n} element", "has {n} elements", n).format(n=n) for n in COUNTS}
    assert words[0] == "má 0 prvků" and words[1] == "má 1 prvek"
    assert [words[n] for n in (2, 3, 4)] == ["má 2 prvky", "má 3 prvky", "má 4 prvky"]
    assert all(words[n] == f"má {n} prvků" for n in COUNTS if n >= 5)


def test_english_plurals_at_every_count():
    i18n.use("en")
    for n in COUNTS:
        text = i18n.n_("has {n} element", "has {n} elements", n).format(n=n)
        assert text == ("has 1 element" if n == 1 else f"has {n} elements"), n


def test_compare_labels_of_fractional_values_read_as_typed():
    values = "0,0.5,1,0.25,0.125"
    c = parse_compare(f"lights[0].position[3]={values}")
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    labels = [v.label for v in c.variants(scene)]
    assert labels == [f"light position w = {v}" for v in values.split(",")]
    assert [v.scene.lights[0].position[3] for v in c.variants(scene)] == [0, 0.5, 1, 0.25, 0.125]
    c = parse_compare("material.shininess=0.5,8,12.75,128")
    assert [c.label(k) for k in range(4)] == [f"shininess = {v}"
                                             for v in ("0.5", "8", "12.75", "128")]


def test_an_editors_temporaries_in_a_lesson_folder_are_not_steps(tmp_path):
    folder = tmp_path / "lesson"
    folder.mkdir()
    steps = sorted(LESSONS_DIR.joinpath("pv112-05").glob("*.toml"))[:2]
    for step in steps:
        (folder / step.name).write_bytes(step.read_bytes())
    broken = "this is not [a step\n"
    (folder / ".02-normala-trojuhelniku.toml").write_text(broken)   # hidden (vim, macOS)
    (folder / f"{steps[1].name}~").write_text(broken)                # a backup
    (folder / f"#{steps[0].name}#").write_text(broken)               # Emacs's auto-save
    (folder / ".#01-osvetleni.toml").symlink_to("teacher@laptop.4242:1700000000")  # its lock
    (folder / f".{steps[0].name}.swp").write_bytes(b"\0vim swap")
    assert [p.name for p in step_files(folder)] == [s.name for s in steps]
    lesson = load_lesson(folder)
    assert [s.name for s in lesson.steps] == [s.stem for s in steps]


def fsync_log(monkeypatch, target: Path) -> list[dict]:
    """Every os.fsync call: what the descriptor is, and whether ``target`` exists then."""
    calls = []
    real = os.fsync

    def fsync(fd):
        st = os.fstat(fd)
        try:
            now = os.stat(target).st_ino
        except FileNotFoundError:
            now = None
        calls.append({"dir": stat.S_ISDIR(st.st_mode), "file": stat.S_ISREG(st.st_mode),
                      "id": (st.st_dev, st.st_ino), "target": now})
        return real(fd)

    monkeypatch.setattr(os, "fsync", fsync)
    return calls


@pytest.mark.parametrize("overwrite", [False, True])
def test_the_files_data_and_the_folders_entry_are_fsynced(tmp_path, monkeypatch, overwrite):
    """The data before the name points to it, the folder after (a power loss keeps one or the
    other whole, and the new name once it is said to be written)."""
    target = tmp_path / "out.toml"
    if overwrite:
        target.write_text("old\n")
    old = target.stat().st_ino if overwrite else None
    calls = fsync_log(monkeypatch, target)
    written = write_user_file(target, b"new\n", "scene file", overwrite=overwrite)
    assert written == target and target.read_bytes() == b"new\n"
    new = target.stat()
    folder = tmp_path.stat()
    data = [c for c in calls if c["file"] and c["id"] == (new.st_dev, new.st_ino)]
    assert data and all(c["target"] == old for c in data), \
        f"the new file's data is fsynced before the rename: {calls}"
    entry = [c for c in calls if c["dir"] and c["id"] == (folder.st_dev, folder.st_ino)]
    assert entry and all(c["target"] == new.st_ino for c in entry), \
        f"the folder is fsynced after the rename: {calls}"
    # and so for a scene saved from the app
    calls.clear()
    save_scene(load_scene(ROOT / "assets/scenes/light_material.toml"), tmp_path / "s.toml")
    assert [c["file"] for c in calls].count(True) >= 1 and any(c["dir"] for c in calls)


@pytest.mark.parametrize("thresholds", [(0.5, 0.5, 0.25), (0.5, 0.25, 0.25), (0.6, 0.6, 0.6),
                                        (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (1.0, 0.0, 0.0)])
def test_equal_toon_thresholds_are_allowed(thresholds):
    """The message allows "first >= second >= third": equal ones are allowed."""
    try:
        scene = loads_scene(f"[shading]\ntoon_thresholds = {list(thresholds)}\n")
    except SceneError as e:
        pytest.fail(f"{thresholds} are first >= second >= third, yet refused: {e}")
    assert scene.shading.toon_thresholds == thresholds


@pytest.mark.parametrize("thresholds", [(0.5, 0.6, 0.25), (0.5, 0.25, 0.3),
                                        (0.3, 0.5, 0.5)])
def test_rising_toon_thresholds_are_refused_saying_what_is_allowed(thresholds):
    with pytest.raises(SceneError, match="first >= second >= third"):
        loads_scene(f"[shading]\ntoon_thresholds = {list(thresholds)}\n", "t.toml")


@pytest.mark.parametrize("demo,file", [("material", "light_material"),
                                       ("position", "light_position")])
def test_a_typed_number_is_kept_as_its_cell_shows_it(demo, file):
    """Double-click, type 0.123456...: the scene gets the number the text then shows."""
    state = AppState.create(load_scene(ROOT / f"assets/scenes/{file}.toml"), demo)
    pages = ("material", "spot", "lmodel") if demo == "material" else ("material",)
    typed = 0
    for page in pages:
        for key, cell in cells(state.scene, demo, page).items():
            for share in (0.123456789, 0.7183, 0.5004999):
                value = cell.low + share * (cell.high - cell.low)
                if not state.apply(cell, value):
                    continue
                typed += 1
                shown = cell.text(state.scene)
                assert cell.get(state.scene) == float(shown), (key, value, shown,
                                                               cell.get(state.scene))
                assert cell.exact(state.scene) in (shown, shown.rstrip("0").rstrip("."),
                                                   repr(float(shown))), key
    assert typed > 30
