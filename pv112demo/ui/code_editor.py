"""A GLSL code editor for the window (imgui-bundle's ``imgui_color_text_edit``).

:class:`CodeEditor` wraps a ``TextEditor``: GLSL highlighting, line numbers, the compiler's
messages marked at their lines (the line number red, the line's background tinted, the
message as the tooltip of both, a wavy line under the column the driver named), and lines
highlighted for another reason (the modern command window: a term of the equation selected in
the Explain window). Read-only for code that is shown, not edited.

Typing is the editor's own (ImGui's keyboard focus); paired brackets are not completed, so
what is typed is what the file gets. The text as the editor holds it (a last newline is
always there) is compared with the text it was given to know whether there are edits.
"""

from __future__ import annotations

from collections.abc import Iterable

from imgui_bundle import imgui
from imgui_bundle import imgui_color_text_edit as ed

from pv112demo.gpu.compile_log import Diagnostic

TextEditor = ed.TextEditor

#: The marks' colours (RGBA): an error's line number and line, a warning's, a highlight's.
ERROR_NUMBER = (1.0, 0.3, 0.3, 1.0)
ERROR_LINE = (0.55, 0.08, 0.08, 0.55)
WARNING_NUMBER = (1.0, 0.8, 0.3, 1.0)
WARNING_LINE = (0.45, 0.35, 0.05, 0.45)
HIGHLIGHT_NUMBER = (1.0, 0.95, 0.5, 1.0)
HIGHLIGHT_LINE = (0.45, 0.42, 0.1, 0.6)
SQUIGGLE = (1.0, 0.35, 0.35, 1.0)
_SQUIGGLE_TYPE = 1


def _u32(rgba: tuple[float, ...]) -> int:
    return imgui.color_convert_float4_to_u32(imgui.ImVec4(*rgba))


class CodeEditor:
    """One editor of GLSL (a student's shader, or the shader the app compiled, read-only).

    Attributes:
        editor: The ``TextEditor``.
        marked: The lines (1-based) marked now, line -> the messages there.
    """

    def __init__(self, read_only: bool = False) -> None:
        self.editor = TextEditor()
        e = self.editor
        e.set_language(TextEditor.Language.glsl())
        e.set_palette(TextEditor.get_dark_palette())
        e.set_show_line_numbers_enabled(True)
        e.set_complete_paired_glyphs(False)
        e.set_insert_spaces_on_tabs(True)
        e.set_tab_size(4)
        e.set_read_only_enabled(read_only)
        e.set_show_whitespaces_enabled(False)
        self.read_only = read_only
        self.marked: dict[int, list[str]] = {}
        self._highlighted: tuple[int, ...] = ()
        self._text = ""
        self._undo = e.get_undo_index()

    # ---- the text -------------------------------------------------------------------------

    @staticmethod
    def normalized(text: str) -> str:
        """``text`` as the editor holds it (line ends as newlines, a last newline)."""
        text = text.replace("\r\n", "\n").replace("\r", "\n")
        return text if text.endswith("\n") or not text else text + "\n"

    def set_text(self, text: str) -> None:
        """Show ``text`` (the editor's undo starts anew); the marks go."""
        self.editor.set_text(text)
        self._text = self.editor.get_text()
        self._undo = self.editor.get_undo_index()
        self.clear_marks()

    @property
    def text(self) -> str:
        """The text now (read from the editor only after an edit)."""
        undo = self.editor.get_undo_index()
        if undo != self._undo:
            self._undo = undo
            self._text = self.editor.get_text()
        return self._text

    @property
    def line_count(self) -> int:
        """Lines in the editor."""
        return self.editor.get_line_count()

    # ---- marks ----------------------------------------------------------------------------

    def clear_marks(self) -> None:
        """No marks, no highlights."""
        self.editor.clear_markers()
        self.editor.clear_squiggles()
        self.marked = {}
        self._highlighted = ()

    def mark(self, diagnostics: Iterable[Diagnostic], file: str) -> dict[int, list[str]]:
        """Mark each message about ``file`` at its line (one without a line: line 1).

        Returns:
            line -> the messages marked there.
        """
        self.clear_marks()
        last = max(1, self.line_count)
        marked: dict[int, list[str]] = {}
        severity: dict[int, str] = {}
        columns: dict[int, int] = {}
        for d in diagnostics:
            if d.file != file:
                continue
            line = min(max(d.line or 1, 1), last)
            marked.setdefault(line, []).append(f"{d.severity}: {d.message}")
            if d.severity == "error" or line not in severity:
                severity[line] = d.severity
            if d.column is not None and line not in columns:
                columns[line] = d.column
        for line, messages in marked.items():
            error = severity[line] == "error"
            tip = "\n".join(messages)
            self.editor.add_marker(line - 1, _u32(ERROR_NUMBER if error else WARNING_NUMBER),
                                   _u32(ERROR_LINE if error else WARNING_LINE), tip, tip)
            if line in columns:
                text = self.editor.get_line_text(line - 1)
                start = min(max(columns[line] - 1, 0), max(len(text) - 1, 0))
                end = start + 1
                while end < len(text) and (text[end].isalnum() or text[end] == "_"):
                    end += 1
                self.editor.add_squiggle(TextEditor.DocPos(line - 1, start),
                                         TextEditor.DocPos(line - 1, max(end, start + 1)),
                                         _SQUIGGLE_TYPE, _u32(SQUIGGLE), tip)
        self.marked = marked
        return marked

    def highlight(self, lines: Iterable[int], tip: str = "") -> None:
        """Highlight these lines (1-based) and scroll the first into view; () for none."""
        lines = tuple(sorted(set(lines)))
        if lines == self._highlighted:
            return
        self.editor.clear_markers()
        for line in lines:
            self.editor.add_marker(line - 1, _u32(HIGHLIGHT_NUMBER), _u32(HIGHLIGHT_LINE),
                                   tip, tip)
        if lines:
            self.editor.scroll_to_line(lines[0] - 1, TextEditor.Scroll.align_top)
        self._highlighted = lines

    def go_to(self, line: int) -> None:
        """Put the cursor at the start of ``line`` (1-based), scrolled into view, focused."""
        self.editor.set_cursor(TextEditor.DocPos(max(line - 1, 0), 0))
        self.editor.set_focus()

    # ---- drawing ----------------------------------------------------------------------------

    def draw(self, label: str, size: imgui.ImVec2, font: imgui.ImFont | None = None) -> bool:
        """Draw the editor filling ``size``; whether it has the keyboard's focus."""
        if font is not None:
            imgui.push_font(font, imgui.get_style().font_size_base)
        focused = bool(self.editor.render(label, size))
        if font is not None:
            imgui.pop_font()
        return focused
