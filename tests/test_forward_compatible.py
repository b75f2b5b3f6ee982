"""macOS's OpenGL rules here (issue 19): the GL tests again under Mesa's version overrides.

macOS gives a forward-compatible 4.1 core context (GLSL 410) and nothing else; some Macs and
Apple's software renderer are held to 3.3's limits by older systems. Mesa emulates both:
``MESA_GL_VERSION_OVERRIDE=3.3FC`` / ``4.1FC`` with ``MESA_GLSL_VERSION_OVERRIDE=330`` /
``410``. The subset below (every shader, every draw path: the lit surfaces of every feature
key, exact surfaces, the probe's G-buffer, gizmos, labels, drawn normals and their wide
quads, the ImGui renderer and the canvas, whole headless windows, the shader lab's grader on
every correct student shader) runs in a subprocess under
each, with skips forbidden (``PV112DEMO_NO_SKIP=1``) and every draw followed by
``ctx.error`` (conftest). Left out: what needs the fixed-function oracle (a compatibility
profile, which a forward-compatible override removes), and real windows (Xvfb: glfw's own
window is forward-compatible everywhere already).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import platform_skip

ROOT = Path(__file__).resolve().parents[1]
SUBSET = ["tests/test_normal_overlay.py", "tests/test_canvas.py", "tests/test_imgui_renderer.py",
          "tests/test_exact.py", "tests/test_probe.py", "tests/test_gizmos.py",
          "tests/test_app.py", "tests/test_terms.py", "tests/test_compare.py",
          "tests/test_explain_ui.py", "tests/test_gpu.py",
          # the shader lab: the students' shaders and the grader's own under macOS's rules
          "tests/test_lab_grader.py::test_every_correct_shader_passes_every_scene",
          # the lab in the window: the editor, the views, the drag's GPU-only views
          "tests/test_lab_window.py::test_typing_the_right_line_makes_the_difference_zero",
          "tests/test_lab_window.py::test_while_dragging_the_gpus_views_agree_with_the_grader"]
#: The tests of the subset that compare with the fixed-function oracle, and real windows.
LEFT_OUT = ["-m", "not xvfb", "-k", "not fixed_function_gl and not reference_window_screenshot"]
OVERRIDES = {"3.3FC": "330", "4.1FC": "410"}

PROBE = """
import sys
from pv112demo.gpu.headless import create_context
ctx = create_context()
print(ctx.info["GL_VERSION"])
ctx.line_width = 3.0  # refused by a forward-compatible context
print(ctx.error)
for glsl in sys.argv[1:]:  # which GLSL versions compile
    try:
        body = "void main() { gl_Position = vec4(0.0); }"
        ctx.program(vertex_shader=f"#version {glsl} core\\n{body}")
        print(glsl, "compiles")
    except Exception:
        print(glsl, "refused")
"""


def _env(version: str) -> dict[str, str]:
    return {**os.environ, "MESA_GL_VERSION_OVERRIDE": version,
            "MESA_GLSL_VERSION_OVERRIDE": OVERRIDES[version], "PV112DEMO_NO_SKIP": "1"}


@pytest.mark.gl
@pytest.mark.needs("linux", "Mesa's version overrides")
@pytest.mark.parametrize("version", list(OVERRIDES))
def test_the_gl_tests_pass_under_macos_rules(version):
    glsl = OVERRIDES[version]
    above = str(int(glsl) + 10 if glsl == "410" else 400)
    probe = subprocess.run([sys.executable, "-c", PROBE, glsl, above], capture_output=True,
                           text=True, cwd=ROOT, env=_env(version), timeout=120)
    assert probe.returncode == 0, probe.stderr
    # the override took: the version macOS gives, core, wide lines refused, its GLSL and no
    # later one
    assert probe.stdout.splitlines() == [f"{version[:3]} (Core Profile) " + probe.stdout.split(
        "(Core Profile) ", 1)[1].splitlines()[0], "GL_INVALID_VALUE", f"{glsl} compiles",
        f"{above} refused"], probe.stdout
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                          *SUBSET, *LEFT_OUT], capture_output=True, text=True, cwd=ROOT,
                         env=_env(version), timeout=1200)
    tail = "\n".join(run.stdout.splitlines()[-30:])
    assert run.returncode == 0, f"under {version}:\n{tail}\n{run.stderr[-2000:]}"
    assert " passed" in tail and "skipped" not in tail, tail


@pytest.mark.gl
def test_the_headless_context_is_forward_compatible_here(ctx):
    # Without any override: Linux's own headless context already refuses what macOS refuses.
    platform_skip("linux", "the EGL context made here")
    ctx.line_width = 3.0
    assert ctx.error == "GL_INVALID_VALUE"
    ctx.line_width = 1.0
