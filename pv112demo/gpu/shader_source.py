"""Shader sources as compiled, and where each of their lines came from (pure, no GL).

A source the GPU compiles is assembled from several texts: our shaders expand ``#include
"file"`` (``gpu/programs.py``), and the shader lab puts a few lines of its own after a
student's ``#version``. :class:`ShaderSource` is that text together with its table of source
strings (number -> file name, the one home of that table) and the ``#line`` markers that make
a driver's message name the file and line the user wrote.

The markers. GLSL's ``#line line source-string-number`` takes integers only (no file names:
Mesa refuses a string). After it, the *next* line is number ``line`` from GLSL 3.30 (and ES
1.00) on, and ``line + 1`` before (the specification changed; Mesa follows both, by version:
mesa-dev, "glsl: fix #line ... GLSL 3.30", March 2015). Source string 0 is the main file,
numbered as it is. Every other file S (an included file, the lab's lines) has its own
number S, **and** its line n is numbered ``S * LINE_BASE + n``: Mesa (22.3, measured here)
reports the source string of preprocessor and syntax errors but writes 0 for every other
error (`0:11(15)` for a type error after ``#line 10 3``), so only the line number reliably
says which file an error is in. :meth:`ShaderSource.locate` reads both back.

A ``#line`` inside a group that ``#if`` leaves out is skipped by the preprocessor, while the
lines of the group are still counted: an include inside ``#ifdef X`` would shift every later
line when X is undefined. So each conditional directive (``#if``, ``#else``, ``#endif`` ...)
that follows an include gets a marker of its own after it, which the preprocessor sees once
the group is closed.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field

#: The version our shaders are written for, and the lab's students write.
GLSL_VERSION = "#version 330 core"
#: File S's line n is numbered S * LINE_BASE + n (S >= 1); a file has fewer lines than this.
LINE_BASE = 100_000

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*$')
_CONDITIONAL = re.compile(r"^\s*#\s*(if|ifdef|ifndef|elif|else|endif)\b")
_VERSION = re.compile(r"^\s*#\s*version\s+(\d+)")
_MARKER = re.compile(r"^#line (\d+) (\d+)$")


@dataclass(frozen=True)
class ShaderSource:
    """A shader's text as compiled, and the files its lines came from.

    Attributes:
        text: The source given to the compiler.
        files: Source-string number -> the file's name as messages show it (0: the main file).
        version: The ``#version`` number (the meaning of ``#line`` changed at 330).
    """

    text: str
    files: tuple[str, ...]
    version: int = 330
    _lines: dict[tuple[str, int], str] | None = field(default=None, repr=False, compare=False)

    @property
    def main(self) -> str:
        """The main file's name (source string 0)."""
        return self.files[0]

    def locate(self, string: int | None, line: int | None) -> tuple[str, int | None]:
        """(file name, line in that file) of a driver's source string and line number.

        Args:
            string: The source-string number the driver wrote (None where it wrote none).
            line: The line number it wrote (None, or 0, where it wrote none).
        """
        if line is not None and line >= LINE_BASE:
            s, n = divmod(line, LINE_BASE)
            if s < len(self.files) and n > 0:
                return self.files[s], n
        name = self.files[string] if string is not None and 0 <= string < len(self.files) \
            else self.main
        return name, line if line else None

    def line_text(self, file: str, line: int) -> str | None:
        """The text of line ``line`` of ``file`` as it was given (None if it has none)."""
        if self._lines is None:
            lines: dict[tuple[str, int], str] = {}
            string, n = 0, 1
            for text in self.text.split("\n"):
                m = _MARKER.match(text)
                if m is not None and int(m.group(2)) < len(self.files):
                    string = int(m.group(2))
                    n = int(m.group(1)) - (string * LINE_BASE if string else 0) \
                        + (1 if self.version < 330 else 0)
                    continue
                lines[(self.files[string], n)] = text
                n += 1
            object.__setattr__(self, "_lines", lines)
        return self._lines.get((file, line))


def line_marker(string: int, line: int, version: int = 330) -> str:
    """The ``#line`` directive after which the next line is ``line`` of source ``string``."""
    number = line if string == 0 else string * LINE_BASE + line
    if version < 330:  # before GLSL 3.30 the next line is the directive's number + 1
        number -= 1
    return f"#line {number} {string}"


def assemble(name: str, read: Callable[[str], str], header: str = "",
             shown: Callable[[str], str] = str, version_line: str = GLSL_VERSION,
             header_name: str = "<defines>") -> ShaderSource:
    """A shader file with its ``#include "file"`` lines expanded, ``#line`` markers between.

    The text is ``version_line``, then ``header`` (its own source string, named
    ``header_name``), then the file. Each file is included at most once per source (like
    ``#pragma once``); a second ``#include`` of it becomes an empty line.

    Args:
        name: The main file, as ``read`` takes it.
        read: A file's text by its name (the name in ``#include``).
        header: Lines to put in front of the file (``#define`` s), ending in a newline.
        shown: A file's name as messages show it (e.g. "shaders/lighting.glsl").
        version_line: The ``#version`` line.
        header_name: The header's name in messages.
    """
    version = int(_VERSION.match(version_line).group(1))
    files: list[str] = [shown(name)]
    seen = {name}
    out = [version_line]
    if header:
        files.append(header_name)
        out.append(line_marker(1, 1, version))
        out.extend(header.rstrip("\n").split("\n"))
    out.append(line_marker(0, 1, version))

    def expand(file: str, string: int) -> None:
        lines = read(file).split("\n")
        if lines and lines[-1] == "":
            lines.pop()  # the newline that ends the file ends its last line
        included = False
        for n, line in enumerate(lines, 1):
            m = _INCLUDE.match(line)
            if m is None:
                out.append(line)
                if included and _CONDITIONAL.match(line):
                    out.append(line_marker(string, n + 1, version))
                continue
            child = m.group(1)
            if child in seen:
                out.append("")
                continue
            seen.add(child)
            files.append(shown(child))
            out.append(line_marker(len(files) - 1, 1, version))
            expand(child, len(files) - 1)
            out.append(line_marker(string, n + 1, version))
            included = True

    expand(name, 0)
    return ShaderSource("\n".join(out) + "\n", tuple(files), version)


def _first_code_line(lines: list[str]) -> int | None:
    """The index of the first line with something other than comments and spaces."""
    in_comment = False
    for i, line in enumerate(lines):
        rest = line
        while rest:
            if in_comment:
                end = rest.find("*/")
                if end < 0:
                    rest = ""
                    break
                rest, in_comment = rest[end + 2:], False
                continue
            stripped = rest.lstrip()
            if stripped.startswith("/*"):
                rest, in_comment = stripped[2:], True
            elif stripped.startswith("//") or not stripped:
                rest = ""
            else:
                return i
    return None


def student_source(text: str, name: str, inject: str = "",
                   inject_name: str = "<lab>") -> ShaderSource:
    """A student's complete shader, as compiled, with the lab's lines put after ``#version``.

    The student's lines keep their numbers in every message: the injected lines are a source
    string of their own, and a marker after them goes back to the student's next line. A
    byte-order mark (which Windows editors write, and Mesa refuses) is dropped; line ends are
    made newlines (columns do not change). Without a ``#version`` line, :data:`GLSL_VERSION`
    is put first.

    Args:
        text: The student's shader.
        name: Its file name as messages show it.
        inject: Lines the lab adds (``#define`` s, declarations), ending in a newline; may be
            empty.
        inject_name: Those lines' name in messages.
    """
    text = text.removeprefix("\ufeff").replace("\r\n", "\n").replace("\r", "\n")
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    first = _first_code_line(lines)
    has_version = first is not None and _VERSION.match(lines[first]) is not None
    version = int(_VERSION.match(lines[first]).group(1)) if has_version else 330
    head = lines[:first + 1] if has_version else [GLSL_VERSION]
    body_start = first + 1 if has_version else 0
    files = [name]
    out = list(head)
    if inject:
        files.append(inject_name)
        out.append(line_marker(1, 1, version))
        out.extend(inject.rstrip("\n").split("\n"))
    if inject or not has_version:
        out.append(line_marker(0, body_start + 1, version))
    out.extend(lines[body_start:])
    return ShaderSource("\n".join(out) + "\n", tuple(files), version)


@dataclass(frozen=True)
class ReadableLine:
    """A line of a shader shown to a person: its text and where it came from."""

    text: str
    file: str | None  # None: a comment the readable form adds (which file follows)
    line: int


_DIRECTIVE = re.compile(r"^\s*#\s*(if|ifdef|ifndef|elif|else|endif|define)\b\s*(.*?)\s*(//.*)?$")
_DEFINED = re.compile(r"defined\s*\(\s*(\w+)\s*\)|defined\s+(\w+)")
_NAME = re.compile(r"[A-Za-z_]\w*")
_ARITHMETIC = re.compile(r"^[\d\s()<>=!+\-*/%]*(?:(?:and|or|not)[\d\s()<>=!+\-*/%]*)*$")


def _condition(expression: str, defines: dict[str, str]) -> bool | None:
    """The value of an ``#if`` expression of our shaders, or None where it is not plain."""
    text = _DEFINED.sub(lambda m: "1" if (m.group(1) or m.group(2)) in defines else "0",
                        expression)

    def value(m: re.Match) -> str:
        v = defines.get(m.group(0), "0").strip()
        v = {"true": "1", "false": "0"}.get(v, v)
        return v if re.fullmatch(r"\d+", v) else "0"

    text = _NAME.sub(value, text)
    text = text.replace("||", " or ").replace("&&", " and ")
    text = re.sub(r"!(?!=)", " not ", text)
    if not _ARITHMETIC.match(text):
        return None
    try:
        return bool(eval(text, {"__builtins__": {}}, {}))  # noqa: S307 - digits and operators
    except (SyntaxError, TypeError, ValueError, ZeroDivisionError):
        return None


def readable(source: ShaderSource, specialize: bool = True) -> list[ReadableLine]:
    """The source as a student reads it: no ``#line`` markers, each file's part announced.

    Where the text moves into another file (the ``#define`` header, an included file) or back,
    a comment names it (``// ---- shaders/lighting.glsl ----``); a marker that only keeps
    the numbering after a conditional is dropped. ``specialize``: the groups that ``#if``
    leaves out are dropped too, with their ``#if``, ``#else`` and ``#endif`` lines, so only
    what this program compiles is left (everything is kept where a condition is not plain).
    """
    out: list[ReadableLine] = []
    string, n = 0, 1
    defines: dict[str, str] = {}
    # each open group: (whether its lines are kept, whether a branch was taken, plain)
    groups: list[tuple[bool, bool, bool]] = []
    announced = 0

    def active() -> bool:
        return all(g[0] for g in groups)

    for k, text in enumerate(source.text.rstrip("\n").split("\n")):
        m = _MARKER.match(text)
        if m is not None and int(m.group(2)) < len(source.files):
            new = int(m.group(2))
            n = int(m.group(1)) - (new * LINE_BASE if new else 0) \
                + (1 if source.version < 330 else 0)
            string = new
            continue
        here = (source.files[string] if k else source.main, n if k else 0)
        if k:
            n += 1
        d = _DIRECTIVE.match(text) if specialize else None
        if d is not None:
            kind, rest = d.group(1), d.group(2)
            outer = active()
            if kind in ("if", "ifdef", "ifndef"):
                if kind == "if":
                    value = _condition(rest, defines)
                else:
                    value = (rest.split()[0] in defines) == (kind == "ifdef") if rest else None
                plain = value is not None and outer and all(g[2] for g in groups)
                groups.append((True if not plain else bool(value), bool(value), plain))
                if plain or not outer:
                    continue
            elif kind in ("elif", "else") and groups:
                kept, taken, plain = groups[-1]
                if plain:
                    value = True if kind == "else" else _condition(rest, defines)
                    if value is None:
                        groups[-1] = (True, True, False)
                    else:
                        groups[-1] = (not taken and value, taken or value, True)
                        continue
            elif kind == "endif" and groups:
                _kept, _taken, plain = groups.pop()
                if plain:
                    continue
            elif kind == "define" and outer:
                name, _sp, value = rest.partition(" ")
                defines[name.split("(")[0]] = value
        if not active():
            continue
        if string != announced:
            announced = string
            where = source.files[string] if here[1] <= 1 else \
                f"{source.files[string]}, line {here[1]}"
            out.append(ReadableLine(f"// ---- {where} ----", None, 0))
        out.append(ReadableLine(text, *here))
    return out


def readable_text(source: ShaderSource, specialize: bool = True) -> str:
    """:func:`readable` as one text (``--print-shader``, the modern command window)."""
    return "\n".join(line.text for line in readable(source, specialize)) + "\n"
