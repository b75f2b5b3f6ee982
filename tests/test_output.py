"""Output and messages keep the promise (issue 18, item 3): a full disk, a closed pipe and an
encoding that cannot hold the text end in one line and exit 2 (a closed pipe: silence, as Unix
tools); control characters are escaped in every message and refused in a lesson's texts; a
step or scene file with a UTF-8 byte order mark is read.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pv112demo.cli import EXIT_PIPE, main
from pv112demo.lessons import LessonError, load_lesson
from pv112demo.resources import LESSONS_DIR
from pv112demo.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
LESSON = LESSONS_DIR / "pv112-05"
#: Commands that write to stdout (a small view for --probe).
PRINTING = {
    "print_shader": ["--print-shader"],
    "probe": ["--probe", "100,80", "--size", "200x160"],
    "probe_json": ["--probe", "100,80", "--size", "200x160", "--json"],
    "help": ["--help"],
}


def app(*argv: str, stdout=subprocess.PIPE, env: dict | None = None,
        cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "app.py"), *argv], stdout=stdout,
                          stderr=subprocess.PIPE, env={**os.environ, **(env or {})}, cwd=cwd,
                          timeout=120)


def one_line(data: bytes | str) -> str:
    text = data.decode("utf-8") if isinstance(data, bytes) else data
    lines = text.strip().splitlines()
    assert len(lines) == 1, text
    assert "Traceback" not in text
    assert all(ch.isprintable() for ch in lines[0]), repr(lines[0])
    return lines[0]


@pytest.mark.parametrize("what", list(PRINTING))
def test_a_full_disk_is_one_line_and_exit_2(what):
    with open("/dev/full", "w") as full:
        p = app(*PRINTING[what], stdout=full)
    assert p.returncode == 2, p.stderr
    assert one_line(p.stderr) == "app.py: cannot write the output: no space left on the device"


@pytest.mark.parametrize("what", list(PRINTING))
def test_a_reader_that_went_away_is_silence(what):
    # `... | head -c 10`, made certain: the pipe's reading end is closed before a byte is
    # written (a real head may leave before or after the output fits into the pipe).
    read, write = os.pipe()
    os.close(read)
    try:
        p = app(*PRINTING[what], stdout=write)
    finally:
        os.close(write)
    assert p.stderr == b""
    assert p.returncode == EXIT_PIPE


def test_head_on_a_real_pipe_is_silent():
    p = subprocess.run(f"'{sys.executable}' app.py --print-shader | head -c 10; "
                       "exit ${PIPESTATUS[0]}", shell=True, executable="/bin/bash", cwd=ROOT,
                       capture_output=True, timeout=120)
    assert p.stdout == b"// feature" and p.stderr == b""
    assert p.returncode in (0, EXIT_PIPE)  # 0 where it all fitted into the pipe first


def test_an_encoding_that_cannot_hold_the_output_is_one_line_and_nothing_half_written():
    p = app("--lang", "cs", *PRINTING["probe"], env={"PYTHONIOENCODING": "ascii"})
    assert p.returncode == 2
    assert p.stdout == b""  # not the first lines and then a traceback
    line = one_line(p.stderr.decode("ascii"))
    assert line.startswith("app.py: the output holds characters that this output's encoding "
                           "(ascii) cannot write") and "PYTHONIOENCODING=utf-8" in line


@pytest.mark.parametrize("encoding", ["ascii", "ascii:strict", "latin-1"])
def test_a_czech_message_on_an_ascii_stderr_is_one_line(tmp_path, encoding):
    p = app("--lang", "cs", "--scene", str(tmp_path / "žádná.toml"),
            env={"PYTHONIOENCODING": encoding})
    assert p.returncode == 2
    line = one_line(p.stderr.decode(encoding.partition(":")[0]))
    assert "neexistuje" in line


#: argv -> what goes in raw and must come out escaped.
CONTROLS = {
    "compare_text": ["--compare", "\x1b[2J\x1b[H=1", "--print-shader"],
    "compare_value": ["--compare", "material.shininess=8,\x1b]0;pwned\x07", "--print-shader"],
    "field_path": ["--compare", "lights[0].\x1b[31mx=1", "--print-shader"],
    "size": ["--size", "\x1b[1m640x480"],
    "pixel": ["--probe", "1\n2,3"],
    "terms": ["--terms", "diffuse,\x1bspec"],
    "lesson": ["--lesson", "no\x1b[2Jsuch\nlesson"],
    "scene_name": ["--scene", "a\x1b[2J\rb.toml"],
    "demo": ["--demo", "\x1b"],
}


@pytest.mark.parametrize("case", list(CONTROLS))
def test_control_characters_are_escaped_in_every_message(capsys, case):
    assert main(CONTROLS[case]) == 2
    captured = capsys.readouterr()
    line = one_line(captured.err)
    assert "\x1b" not in captured.err and "\x07" not in captured.err and "\r" not in line
    assert "\\x1b" in line or "\\x0a" in line or "\\x0d" in line, line


# --- a lesson's titles, captions and labels --------------------------------------------------


def _lesson_with(tmp_path: Path, old: str, new: str) -> Path:
    folder = tmp_path / "lesson"
    folder.mkdir()
    for step in sorted(LESSON.glob("*.toml"))[:2]:
        shutil.copy(step, folder / step.name)
    step = sorted(folder.glob("*.toml"))[1]
    text = step.read_text("utf-8")
    assert old in text
    step.write_text(text.replace(old, new, 1), "utf-8")
    return folder


@pytest.mark.parametrize(("key", "old", "new"), [
    ("step.title", 'en = "Face normals"', 'en = "Face\\u001b[31m normals"'),
    ("step.title", 'en = "Face normals"', 'en = "Face\\nnormals"'),
    ("step.caption", 'caption = { cs = "', 'caption = { cs = "\\t'),
    ("step.caption", 'caption = { cs = "', 'caption = { cs = "a\\u2028b '),
])
def test_control_characters_are_refused_in_a_lessons_texts(tmp_path, key, old, new):
    folder = _lesson_with(tmp_path, old, new)
    with pytest.raises(LessonError) as e:
        load_lesson(folder)
    line = one_line(str(e.value))
    assert "02-normala-trojuhelniku.toml" in line and key in line, line
    assert "holds a control character or a line break" in line


def test_control_characters_are_refused_in_a_comparisons_labels(tmp_path):
    folder = _lesson_with(tmp_path, "slide = 3", 'layout = "compare"\n'
                          'compare = "material.shininess=8,64"\n'
                          'labels = { cs = ["a", "b"], en = ["a\\r", "b"] }\nslide = 3')
    with pytest.raises(LessonError) as e:
        load_lesson(folder)
    line = one_line(str(e.value))
    assert "step.labels" in line and 'en: "a\\x0d" holds a control character' in line


def test_a_caption_may_keep_its_non_breaking_spaces(tmp_path):
    # Czech typography binds one-letter prepositions with U+00A0: not a control character.
    folder = _lesson_with(tmp_path, 'en = "Face normals"', 'en = "Face\u00a0normals"')
    assert load_lesson(folder).steps[1].title("en") == "Face\u00a0normals"


# --- a byte order mark -----------------------------------------------------------------------


def test_a_step_file_with_a_byte_order_mark_is_read(tmp_path):
    folder = _lesson_with(tmp_path, "[step]", "[step]")
    step = sorted(folder.glob("*.toml"))[0]
    plain = load_lesson(folder).steps[0]
    step.write_bytes(b"\xef\xbb\xbf" + step.read_bytes())
    with_bom = load_lesson(folder).steps[0]
    assert with_bom.scene == plain.scene and with_bom.table == plain.table


def test_a_scene_file_with_a_byte_order_mark_is_read(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf[material]\npreset = \"brass\"\n")
    assert load_scene(path).material == load_scene(ROOT / "assets/scenes/light_material.toml"
                                                   ).material.from_preset("brass")
