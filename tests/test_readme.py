"""README's commands as a new user meets them (issue 24, item 4).

A venv step comes before any ``pip install``; the examples run in order from a fresh clone:
each file an example reads is one the repository ships or an earlier example made, and no
two examples write the same file, nor one the repository ships (an example would then fail
with "file exists"). Running them all takes minutes (a lesson's export), so this holds what
makes them runnable; they were run in order in a scratch copy when they were written.
"""

from __future__ import annotations

import shlex
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: Flags whose value is a file or folder an example writes.
WRITES = ("--screenshot", "--export", "--report")
#: Flags whose value is a file or folder an example reads.
READS = ("--scene", "--check", "--vert")


def _blocks() -> list[str]:
    text = (ROOT / "README.md").read_text("utf-8")
    return text.split("```")[1::2]


def _examples() -> list[list[str]]:
    """The Linux / macOS example lines of README's code blocks, in order, comments dropped."""
    out = []
    for block in _blocks():
        for line in block.replace("\\\n", " ").splitlines():
            line = line.removeprefix("$ ").split("  #")[0].strip()
            if line.startswith(("python app.py ", "cp ", "mkdir ")):
                for part in line.split("&&"):
                    out.append(shlex.split(part))
    return out


def _shipped() -> set[str]:
    p = subprocess.run(["git", "ls-files"], capture_output=True, text=True, cwd=ROOT)
    if p.returncode != 0:  # not a git checkout (an sdist): what is here is what ships
        return {str(f.relative_to(ROOT)) for f in ROOT.rglob("*") if f.is_file()}
    return set(p.stdout.splitlines())


def _values(words: list[str], flags: tuple[str, ...]) -> list[str]:
    found = []
    for i, word in enumerate(words[:-1]):
        if word in flags:
            found.append(words[i + 1])
            if word == "--check":  # --check takes several files, up to the next flag
                for w in words[i + 2:]:
                    if w.startswith("-"):
                        break
                    found.append(w)
    return found


def test_a_venv_comes_before_any_pip_install():
    blocks = _blocks()
    first_pip = next(i for i, b in enumerate(blocks) if "pip install" in b)
    assert any("-m venv .venv" in b and "activate" in b for b in blocks[:first_pip])


def test_every_example_reads_a_shipped_file_and_writes_a_new_one():
    shipped = _shipped()
    shipped_dirs = {str(Path(f).parent) for f in shipped} | {
        str(p) for f in shipped for p in Path(f).parents}
    made: set[str] = set()
    written: list[str] = []
    examples = _examples()
    assert len(examples) > 10, "README's examples not found"
    for words in examples:
        if words[0] == "cp":
            made.add(words[-1].rstrip("/") + ("/" + Path(words[-2]).name
                                              if words[-1].endswith("/") else ""))
            continue
        if words[0] == "mkdir":
            made.update(w.rstrip("/") for w in words[1:] if not w.startswith("-"))
            continue
        for name in _values(words, READS):
            name = name.rstrip("/")
            assert name in shipped or name in shipped_dirs or name in made or any(
                m.startswith(name + "/") for m in made), \
                f"{' '.join(words)}: reads {name}, which neither the repository ships nor an " \
                "earlier example makes"
        lesson = _values(words, ("--lesson",))
        if lesson and "/" not in lesson[0] and lesson[0] not in made:
            assert f"assets/lessons/{lesson[0]}" in shipped_dirs, lesson
        for name in _values(words, WRITES):
            name = name.rstrip("/")
            assert name not in shipped and name not in shipped_dirs, \
                f"{' '.join(words)}: writes {name}, a file the repository ships"
            written.append(name)
    assert len(written) == len(set(written)), f"two examples write the same file: {written}"


def test_handout_and_license():
    ignored = (ROOT / ".gitignore").read_text().splitlines()
    assert "/handout/" in ignored
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License") and "Copyright (c) 2026 pv112demo authors" in text
