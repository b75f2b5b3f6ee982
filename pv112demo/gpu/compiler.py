"""Compile a program with moderngl and get the driver's messages as diagnostics, not a raise.

moderngl raises ``moderngl.Error`` with the driver's log in its message when a stage does not
compile or the program does not link; :func:`compile_program` catches it and reads the log
(:mod:`pv112demo.gpu.compile_log`), so the grader and the lab get ``student.frag:12:5:
error: ...`` lines mapped to the files the user wrote.
"""

from __future__ import annotations

import moderngl

from pv112demo.gpu.compile_log import Diagnostic, parse_moderngl_error
from pv112demo.gpu.errors import ContextError
from pv112demo.gpu.shader_source import ShaderSource


class ProgramBuildError(ContextError):
    """This machine's OpenGL did not build one of the app's own programs.

    A context error, so the command line says it in one line (the first diagnostic, with the
    app's file and line as the user's copy of ``shaders/`` has them) and exits 2: a driver
    stricter than Mesa (an old macOS, a vendor's GLSL) is the likely cause, not the user's input.
    """


def compile_program(ctx: moderngl.Context, vertex: ShaderSource,
                    fragment: ShaderSource | None = None, geometry: ShaderSource | None = None,
                    **kwargs) -> tuple[moderngl.Program | None, list[Diagnostic]]:
    """(the program, or None where it failed; the driver's messages about it).

    Args:
        ctx: The context to compile in.
        vertex: The vertex shader's source.
        fragment: The fragment shader's (None for transform feedback only).
        geometry: The geometry shader's, if any.
        **kwargs: Passed to ``ctx.program`` (``varyings``, ``fragment_outputs`` ...).
    """
    sources = {stage: s for stage, s in (("vertex", vertex), ("fragment", fragment),
                                         ("geometry", geometry)) if s is not None}
    try:
        prog = ctx.program(vertex_shader=vertex.text,
                           fragment_shader=fragment.text if fragment else None,
                           geometry_shader=geometry.text if geometry else None, **kwargs)
    except moderngl.Error as e:
        return None, parse_moderngl_error(str(e), sources)
    return prog, []


def build_program(ctx: moderngl.Context, vertex: ShaderSource, fragment: ShaderSource,
                  what: str) -> moderngl.Program:
    """The app's own program, or :class:`ProgramBuildError` naming the file and line.

    Args:
        ctx: The context to compile in.
        vertex: The vertex shader's source.
        fragment: The fragment shader's.
        what: The program's name in the message (its feature key, in words).
    """
    prog, diagnostics = compile_program(ctx, vertex, fragment)
    if prog is not None:
        return prog
    errors = [d for d in diagnostics if d.severity == "error"] or diagnostics
    first = str(errors[0]) if errors else "the driver gave no message"
    more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
    raise ProgramBuildError(f"this OpenGL driver did not build the app's shader program for "
                            f"{what}: {first}{more}")
