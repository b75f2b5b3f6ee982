"""The command window's modern form: the calls a modern OpenGL program makes, and its shader.

Left, the calls (:func:`pv112demo.modern.modern_lines`): drawn by the command window itself
(:func:`pv112demo.ui.command_window.draw_command_window`), so their numbers are its cells
(drag them, double-click to type); at least the interface's size, scrolling when longer.
Right, the specialized shader the app compiled for the scene, readable, in a read-only GLSL
editor; the lines of the term selected in the Explain window (``state.probe.term``) are
highlighted and scrolled into view.
"""

from __future__ import annotations

from imgui_bundle import imgui

from pv112demo.i18n import _
from pv112demo.meshes import MeshError
from pv112demo.modern import ShaderText, key_of, shader_text
from pv112demo.ui.code_editor import CodeEditor
from pv112demo.ui.command_window import LARGE, draw_command_window
from pv112demo.ui.layout import Rect
from pv112demo.ui.state import AppState

#: The calls' share of the window's width (the shader has the rest).
CALLS_SHARE = 0.58


class ModernView:
    """The shader shown beside the calls (remade when the scene's program changes).

    Attributes:
        editor: The read-only editor showing it.
        shader: The shader shown, with each term's lines.
        remade: How many times the text was made (tests: once per program, not per frame).
    """

    def __init__(self) -> None:
        self.editor = CodeEditor(read_only=True)
        self.shader: ShaderText | None = None
        self.remade = 0
        self._key = None

    def update(self, state: AppState) -> ShaderText | None:
        """The shader of the scene's program (made again only when its feature key moved)."""
        try:
            key = key_of(state.scene)
        except MeshError:
            return None
        if key != self._key:
            self._key = key
            self.shader = shader_text(state.scene)
            self.editor.set_text(self.shader.text)
            self.remade += 1
        term = state.probe.term
        lines = self.shader.terms.get(term, ()) if term is not None else ()
        self.editor.highlight(lines, _("computes {term}").format(term=_(term)) if term else "")
        return self.shader

    def draw(self, state: AppState, size: imgui.ImVec2, font: imgui.ImFont | None) -> None:
        """The shader, filling ``size``."""
        if self.update(state) is None:
            imgui.text_wrapped(_("no program: the model cannot be built"))
            return
        self.editor.draw("##modern_shader", size, font)


def draw_modern_window(state: AppState, view: ModernView, font: imgui.ImFont | None,
                       title: str):
    """The command window's body in its modern form; returns the calls' layout (a ``Fit``)."""
    avail = imgui.get_content_region_avail()
    spacing = imgui.get_style().item_spacing.x
    calls = imgui.ImVec2(max(1.0, avail.x * CALLS_SHARE - spacing / 2), avail.y)
    fit = None
    if imgui.begin_child("modern_calls", calls):
        fit = draw_command_window(state, state.frame.rects, font, title,
                                  least=LARGE * state.ui_scale)
    imgui.end_child()
    imgui.same_line()
    pos = imgui.get_cursor_screen_pos()
    size = imgui.ImVec2(max(1.0, avail.x - calls.x - spacing), avail.y)
    state.frame.rects["commands.shader"] = Rect(pos.x, pos.y, size.x, size.y)
    view.draw(state, size, font)
    return fit
