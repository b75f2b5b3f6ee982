"""Compile errors name the file and line the user wrote: #line markers, every vendor's log.

The Mesa logs are real (tests/compile_cases.py records them, and the GL tests here compile
every case again to hold the recordings to what Mesa writes). The other vendors' logs are
written in the forms their drivers print, each line taken from a log quoted in a public issue
(cited beside each file below); ``*_student.log`` and ``*_include.log`` are our own cases of
tests/compile_cases.py in that vendor's form.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from compile_cases import CASES, INJECTED, compile_case, recorded

from pv112demo.gpu.compile_log import (
    Diagnostic,
    format_diagnostics,
    parse_log,
    parse_moderngl_error,
)
from pv112demo.gpu.shader_source import (
    LINE_BASE,
    ShaderSource,
    assemble,
    line_marker,
    student_source,
)

LOGS = Path(__file__).resolve().parent / "data" / "compile_logs"
ONE_FILE = ShaderSource("", ("shader.frag",))
STUDENT = CASES["undeclared"]["fragment"]
INCLUDE = CASES["include"]["fragment"]
PROGRAM = {"vertex": ShaderSource("", ("student.vert",)),
           "fragment": ShaderSource("", ("student.frag",))}


def places(diagnostics: list[Diagnostic]) -> list[tuple]:
    return [(d.file, d.line, d.column, d.severity) for d in diagnostics]


def log(name: str) -> str:
    return (LOGS / name).read_text("utf-8")


# --- #line markers -----------------------------------------------------------------------------


def test_a_marker_numbers_the_next_line_and_other_files_get_their_own_range():
    # GLSL 3.30 on: after "#line N S" the next line is N (before 3.30: N + 1).
    assert line_marker(0, 12) == "#line 12 0"
    assert line_marker(3, 5) == f"#line {3 * LINE_BASE + 5} 3"
    assert line_marker(0, 12, version=150) == "#line 11 0"
    src = ShaderSource("", ("main.frag", "<defines>", "light.glsl"))
    assert src.locate(0, 12) == ("main.frag", 12)
    # Mesa writes source string 0 for most errors: the line alone says which file
    assert src.locate(0, 2 * LINE_BASE + 7) == ("light.glsl", 7)
    assert src.locate(2, 2 * LINE_BASE + 7) == ("light.glsl", 7)
    assert src.locate(None, None) == ("main.frag", None)
    assert src.locate(None, 0) == ("main.frag", None)   # NVIDIA's "(0) : error ..."
    assert src.locate(9, 4) == ("main.frag", 4)         # a string it never made: the main file


def test_includes_are_expanded_once_each_between_markers():
    files = {"a.frag": '// a\n#include "b.glsl"\n#include "b.glsl"\nvoid main() {}\n',
             "b.glsl": '#include "c.glsl"\nfloat b;\n', "c.glsl": "float c;\n"}
    src = assemble("a.frag", files.__getitem__, "#define X 1\n", shown=lambda f: f"sh/{f}")
    assert src.files == ("sh/a.frag", "<defines>", "sh/b.glsl", "sh/c.glsl")
    assert src.text.splitlines() == [
        "#version 330 core",
        f"#line {LINE_BASE + 1} 1", "#define X 1",
        "#line 1 0", "// a",
        f"#line {2 * LINE_BASE + 1} 2",
        f"#line {3 * LINE_BASE + 1} 3", "float c;", f"#line {2 * LINE_BASE + 2} 2",
        "float b;",
        "#line 3 0",
        "",                       # the second include of b.glsl: an empty line, numbering kept
        "void main() {}",
    ]


def test_a_conditional_after_an_include_restores_the_numbering():
    # A #line inside a group #if leaves out is skipped, its lines still counted.
    files = {"m.frag": '#ifdef X\n#include "i.glsl"\n#endif\nvoid main() {}\n',
             "i.glsl": "float i;\n"}
    lines = assemble("m.frag", files.__getitem__).text.splitlines()
    assert lines[lines.index("#endif") + 1] == "#line 4 0"


def test_a_students_lines_keep_their_numbers_after_the_injected_ones():
    text = "// my shader\n/* with a\n   comment */\n#version 330 core\nout vec4 c;\n"
    src = student_source(text, "student.frag", "#define A 1\n#define B 2\n")
    lines = src.text.splitlines()
    assert lines[:4] == text.splitlines()[:4]
    assert lines[4:7] == [f"#line {LINE_BASE + 1} 1", "#define A 1", "#define B 2"]
    assert lines[7:] == ["#line 5 0", "out vec4 c;"]
    assert src.files == ("student.frag", "<lab>")


def test_a_bom_and_windows_line_ends_are_made_what_the_compiler_takes():
    src = student_source("\ufeff#version 330 core\r\nout vec4 c;\r\n", "s.frag")
    assert src.text == "#version 330 core\nout vec4 c;\n"


def test_a_shader_without_version_gets_330_core_and_keeps_its_numbers():
    src = student_source("out vec4 c;\nvoid main() {}\n", "s.frag")
    assert src.text.splitlines() == ["#version 330 core", "#line 1 0", "out vec4 c;",
                                     "void main() {}"]


def test_our_shaders_name_their_files():
    from pv112demo.gpu.programs import FeatureKey, LightFeatures, program_shader_sources

    key = FeatureKey(mode="phong", lights=(LightFeatures(True, True, True, True),))
    vs, fs = program_shader_sources(key)
    # every #include is expanded (exact.glsl's is under an #ifdef this key leaves out)
    assert fs.files == ("shaders/surface.frag", "<defines>", "shaders/lighting.glsl",
                        "shaders/features.glsl", "shaders/exact.glsl")
    # the defines' source string holds them; the main file starts at line 1
    assert "#define SHADING_PHONG" in fs.text and "#line 1 0" in fs.text


# --- every vendor's log ------------------------------------------------------------------------


def test_mesa_logs_recorded_here_map_to_the_students_lines():
    got = parse_moderngl_error(recorded("undeclared"), CASES["undeclared"])
    # Mesa counts columns with the indentation as one space (0:11(42)): mapped back to the
    # column an editor shows
    assert "0:11(42): error: `normalN' undeclared" in recorded("undeclared")
    assert str(got[0]) == "student.frag:11:45: error: `normalN' undeclared"
    assert places(got) == [("student.frag", 11, 45, "error"), ("student.frag", 11, 24, "error"),
                           ("student.frag", 11, 14, "error")] \
        + [("student.frag", 11, 14, "note")] * 4 \
        + [("student.frag", 13, 57, "warning"), ("student.frag", 13, 68, "warning")]
    assert got[3].message == "float normalize(float)"  # a candidate: a note, as GCC says
    assert format_diagnostics(parse_moderngl_error(recorded("syntax"), CASES["syntax"])) == \
        "student.frag:9:5: error: syntax error, unexpected IDENTIFIER, expecting ',' or ';'"
    assert format_diagnostics(parse_moderngl_error(recorded("preprocessor"),
                                                   CASES["preprocessor"])) == \
        "student.frag:3:9: error: Redefinition of macro NUM_LIGHTS"
    assert format_diagnostics(parse_moderngl_error(recorded("vertex_error"),
                                                   CASES["vertex_error"])) == \
        "student.vert:7:5: error: value of type vec3 cannot be assigned to variable of type vec4"
    assert format_diagnostics(parse_moderngl_error(recorded("link"), CASES["link"])) == \
        "student.frag: error: uniform `shininess' declared as type `float' and type `int'"


def test_mesa_errors_in_an_included_file_name_it_whatever_source_string_mesa_writes():
    text = recorded("include")
    # Mesa 22.3 wrote 0 for two of the three (it keeps the string for some errors only)
    assert "0:300005(51)" in text and "3:300005(2)" in text
    got = parse_moderngl_error(text, CASES["include"])
    assert places(got) == [("shaders/light.glsl", 5, 54, "error"),
                           ("shaders/light.glsl", 5, 12, "error"),
                           ("shaders/light.glsl", 5, 5, "error")]
    assert str(got[0]) == "shaders/light.glsl:5:54: error: `light_colour' undeclared"
    syntax = parse_moderngl_error(recorded("include_syntax"), CASES["include_syntax"])
    assert places(syntax) == [("shaders/light.glsl", 6, 5, "error")]
    after = parse_moderngl_error(recorded("include_after_skipped"),
                                 CASES["include_after_skipped"])
    assert {(d.file, d.line) for d in after} == {("shaders/main.frag", 11)}


# (file, sources, expected places). Where each line's form comes from:
# nvidia_samples.log: ebruneton/precomputed_atmospheric_scattering#12 (C0000),
#   patriciogonzalezvivo/comfyui_glslnodes#15 (C1503, through moderngl),
#   pioneerspacesim/pioneer#2693 (C6013), 3Dickulus/FragM#52 (a file name NVIDIA took from
#   a #line, C7011).
# nvidia_link.log: VictorGordan/opengl-tutorials#8 (C7548, "... or #version 410", C2003,
#   the "Vertex info" heading), Falconerd/engine-from-scratch#23 ("(0) : error C5145"),
#   jeske/SimpleScene#7 (C5025, the "Fragment info" heading).
# amd_samples.log: nci/drishti#34 and dfranx/SHADERed#91 (the heading, #132, #273),
#   yvt/openspades#144 (#143), ZeroK-RTS/Zero-K#1930 (WARNING ... warning(#64)),
#   PixarAnimationStudios/OpenSubdiv#189 (source string 2).
# amd_glslang.log: beyond-all-reason/RecoilEngine#410 (AMD 22.9 on Windows, glslang-like).
# intel_samples.log: supertuxkart/stk-code#1308, RPCS3/rpcs3#6273 (Intel on Windows);
#   intel_student.log's closing lines: stuntrally/stuntrally3#46.
# apple_samples.log: Hypersomniac/blender-shader#7 and servo/webrender#3026 (macOS),
#   moai/moai-dev#428 (Mac OS X 10.6, "Parser found no code").
# apple_include.log writes source string 0 (whether Apple's compiler keeps #line's string
#   is not known here): the line number alone names the file.
VENDOR_LOGS = [
    ("nvidia_samples.log", ONE_FILE, [
        ("shader.frag", 16, None, "error"), ("shader.frag", 11, None, "error"),
        ("shader.frag", 98, None, "error"),
        ("/home/Fragmentarium/test.frag", 130, None, "warning")]),
    ("nvidia_link.log", PROGRAM, [
        ("student.vert", 4, None, "error"), ("student.vert", 4, None, "error"),
        ("student.vert", None, None, "error"), ("student.frag", 38, None, "error"),
        ("student.frag", None, None, "error")]),
    ("nvidia_student.log", STUDENT, [("student.frag", 11, None, "error"),
                                     ("student.frag", 13, None, "warning")]),
    ("nvidia_include.log", INCLUDE, [("shaders/light.glsl", 5, None, "error")]),
    ("amd_samples.log", ONE_FILE, [
        ("shader.frag", 69, None, "error"), ("shader.frag", 89, None, "error"),
        ("shader.frag", 75, None, "warning"), ("shader.frag", 218, None, "error")]),
    ("amd_glslang.log", ONE_FILE, [
        ("shader.frag", 119, None, "warning"), ("shader.frag", 41, None, "error"),
        ("shader.frag", 41, None, "error")]),
    ("amd_student.log", STUDENT, [("student.frag", 11, None, "error")] * 2),
    ("amd_include.log", INCLUDE, [("shaders/light.glsl", 5, None, "error")]),
    ("intel_samples.log", ONE_FILE, [("shader.frag", 52, None, "error")] * 2
     + [("shader.frag", 121, None, "error")] * 2),
    ("intel_student.log", STUDENT, [("student.frag", 11, None, "error")] * 2),
    ("intel_include.log", INCLUDE, [("shaders/light.glsl", 5, None, "error")]),
    ("apple_samples.log", ONE_FILE, [
        ("shader.frag", 2592, None, "error"), ("shader.frag", 2595, None, "error"),
        ("shader.frag", 283, None, "error"), ("shader.frag", 18, None, "error"),
        ("shader.frag", None, None, "error")]),
    ("apple_student.log", STUDENT, [("student.frag", 11, None, "error"),
                                    ("student.frag", 13, None, "error")]),
    ("apple_include.log", INCLUDE, [("shaders/light.glsl", 5, None, "error")]),
]


@pytest.mark.parametrize("name, sources, expected", VENDOR_LOGS, ids=[v[0] for v in VENDOR_LOGS])
def test_every_vendors_log_is_read(name, sources, expected):
    got = parse_log(log(name), sources)
    assert places(got) == expected
    # nothing of the driver's words is lost: every message is in its line of the log
    for d in got:
        assert d.message.split(" (#")[0].split(" (C")[0] in log(name)


def test_the_vendors_own_words_are_kept_and_their_codes_moved_to_the_end():
    nvidia = parse_log(log("nvidia_student.log"), STUDENT)
    assert str(nvidia[0]) == 'student.frag:11: error: undefined variable "normalN" (C1503)'
    amd = parse_log(log("amd_samples.log"), ONE_FILE)
    assert str(amd[0]) == 'shader.frag:69: error: Syntax error: ")" parse error (#132)'
    intel = parse_log(log("intel_student.log"), STUDENT)
    assert str(intel[0]) == "student.frag:11: error: 'normalN' : undeclared identifier"
    apple = parse_log(log("apple_include.log"), INCLUDE)
    assert str(apple[0]) == \
        "shaders/light.glsl:5: error: Use of undeclared identifier 'light_colour'"


def test_a_closing_count_is_dropped_only_where_the_log_says_something_else():
    assert parse_log("ERROR: error(#273) 1 compilation errors.  No code generated\n",
                     ONE_FILE) == [Diagnostic("shader.frag", None, None, "error",
                                              "1 compilation errors.  No code generated (#273)")]


def test_a_log_in_no_known_form_is_kept_line_by_line():
    got = parse_log(log("unknown.log"), STUDENT)
    assert [str(d) for d in got] == [
        "student.frag: note: Shader compilation failed (driver 31.0.101.4502)",
        "student.frag: note: line 11 has something the driver did not like: normalN"]


def test_moderngl_wraps_nvidias_log_the_same_way():
    # patriciogonzalezvivo/comfyui_glslnodes#15: moderngl on an NVIDIA driver
    message = ('GLSL Compiler failed\n\nfragment_shader\n===============\n'
               '0(11) : error C1503: undefined variable "u_val0"\n\n')
    got = parse_moderngl_error(message, {"vertex": PROGRAM["vertex"], "fragment": STUDENT})
    assert [str(d) for d in got] == ['student.frag:11: error: undefined variable "u_val0" '
                                     '(C1503)']


def test_mesas_columns_are_mapped_back_through_its_collapsed_spaces():
    from pv112demo.gpu.compile_log import mesa_column

    # measured with Mesa 22.3: the column of `nope' in each line
    for line, mesa, real in [("c = vec4(nope);", 10, 10), ("    c = vec4(nope);", 11, 14),
                             ("\tc = vec4(nope);", 11, 11), ("c   =   vec4(nope);", 10, 14),
                             ("c = vec4( /* xx */ nope);", 11, 20)]:
        assert mesa_column(line, mesa) == real, line
    assert mesa_column("    x = 1;", 1) == 5  # Mesa's place on the indentation: the code


def test_a_gcc_style_line_leaves_out_what_it_does_not_have():
    assert str(Diagnostic("a.frag", 3, 7, "error", "x")) == "a.frag:3:7: error: x"
    assert str(Diagnostic("a.frag", 3, None, "warning", "x")) == "a.frag:3: warning: x"
    assert str(Diagnostic("a.frag", None, None, "error", "x")) == "a.frag: error: x"


# --- real compiles -----------------------------------------------------------------------------


@pytest.mark.gl
@pytest.mark.parametrize("case", list(CASES))
def test_the_recorded_mesa_logs_are_what_mesa_writes(ctx, case):
    live = parse_moderngl_error(compile_case(ctx, case), CASES[case])
    assert places(live) == places(parse_moderngl_error(recorded(case), CASES[case]))


@pytest.mark.gl
def test_after_a_line_marker_mesa_numbers_the_next_line_with_its_number(ctx):
    from pv112demo.gpu.compiler import compile_program

    fs = "#version 330 core\nout vec4 c;\n#line 50\nvoid main() { c = vec4(1.0) + nope; }\n"
    vs = "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n"
    _, got = compile_program(ctx, ShaderSource(vs, ("v",)), ShaderSource(fs, ("f",)))
    assert {d.line for d in got} == {50}


@pytest.mark.gl
def test_a_broken_student_shader_compiled_with_the_labs_lines_names_its_own_line(ctx):
    from pv112demo.gpu.compiler import compile_program

    # (Mesa counts columns in the line as its preprocessor wrote it: a macro before the
    # place shifts them, so the error is on a line without one)
    text = ("#version 330 core\nout vec4 final_color;\nuniform float k;\nvoid main()\n{\n"
            "    float n = float(NUM_LIGHTS);\n"
            "    final_color = vec4(k * n * undefined_thing);\n}\n")
    vs = student_source("#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n",
                        "lab.vert")
    prog, got = compile_program(ctx, vs, student_source(text, "student.frag", INJECTED))
    assert prog is None
    assert str(got[0]) == "student.frag:7:32: error: `undefined_thing' undeclared"
    fixed = text.replace(" * undefined_thing", "")
    prog, got = compile_program(ctx, vs, student_source(fixed, "student.frag", INJECTED))
    assert prog is not None and got == []  # NUM_LIGHTS came from the lab's lines
    prog.release()


@pytest.mark.gl
def test_a_broken_line_in_our_lighting_glsl_is_named_there(ctx, tmp_path):
    from pv112demo.gpu.compiler import compile_program
    from pv112demo.gpu.programs import SHADER_DIR, FeatureKey, LightFeatures, assemble_source

    for f in SHADER_DIR.iterdir():
        if f.is_file():  # (shaders/lab/ holds the shader lab's own: not included here)
            (tmp_path / f.name).write_text(f.read_text("utf-8"), "utf-8")
    lighting = (tmp_path / "lighting.glsl").read_text("utf-8").splitlines()
    n = next(i for i, line in enumerate(lighting) if "vec3 L = safe_normalize(L_vec);" in line)
    lighting[n] = lighting[n].replace("safe_normalize(L_vec)", "safe_normalise(L_vec)")
    (tmp_path / "lighting.glsl").write_text("\n".join(lighting) + "\n", "utf-8")
    from pv112demo.gpu.programs import defines

    key = FeatureKey(mode="phong", lights=(LightFeatures(True, False, False, True),))
    vs = assemble_source("surface.vert", defines(key), tmp_path)
    fs = assemble_source("surface.frag", defines(key), tmp_path)
    prog, got = compile_program(ctx, vs, fs)
    assert prog is None
    shown = f"{tmp_path.name}/lighting.glsl"
    assert (got[0].file, got[0].line) == (shown, n + 1), format_diagnostics(got)
    assert "safe_normalise" in got[0].message


@pytest.mark.gl
def test_our_shaders_compile_through_the_helper_with_nothing_to_say(ctx):
    from pv112demo.gpu.compiler import compile_program
    from pv112demo.gpu.programs import FeatureKey, LightFeatures, program_shader_sources

    for key in (FeatureKey(mode="phong", lights=(LightFeatures(True, True, True, True),)),
                FeatureKey(mode="gouraud", general=True), FeatureKey(mode="gbuffer")):
        prog, got = compile_program(ctx, *program_shader_sources(key))
        assert prog is not None and got == []
        prog.release()


@pytest.mark.gl
def test_an_app_program_the_driver_refuses_is_one_line_naming_our_file(ctx, tmp_path,
                                                                      monkeypatch):
    # A driver stricter than Mesa refusing one of our own shaders: the window and the command
    # line say where, in one line (a context error: exit 2), never moderngl's raw log with the
    # #line markers' numbers.
    from pv112demo.gpu import programs
    from pv112demo.gpu.compiler import ProgramBuildError
    from pv112demo.gpu.errors import ContextError

    for f in programs.SHADER_DIR.iterdir():
        if f.is_file():
            (tmp_path / f.name).write_text(f.read_text("utf-8"), "utf-8")
    lighting = (tmp_path / "lighting.glsl").read_text("utf-8").splitlines()
    n = next(i for i, line in enumerate(lighting) if "vec3 L = safe_normalize(L_vec);" in line)
    lighting[n] = lighting[n].replace("safe_normalize(L_vec)", "safe_normalise(L_vec)")
    (tmp_path / "lighting.glsl").write_text("\n".join(lighting) + "\n", "utf-8")
    monkeypatch.setattr(programs, "program_shader_sources", lambda key: (
        programs.assemble_source("surface.vert", programs.defines(key), tmp_path),
        programs.assemble_source("surface.frag", programs.defines(key), tmp_path)))
    cache = programs.ProgramCache(ctx)
    key = programs.FeatureKey(mode="phong",
                              lights=(programs.LightFeatures(True, False, False, True),))
    with pytest.raises(ProgramBuildError) as raised:
        cache.get(key)
    message = str(raised.value)
    assert isinstance(raised.value, ContextError) and "\n" not in message
    assert f"{tmp_path.name}/lighting.glsl:{n + 1}:" in message and "phong" in message
    assert "safe_normalise" in message and key not in cache.programs
