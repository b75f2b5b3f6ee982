"""Plant known one-line bugs, one at a time, in a scratch copy; report which tests catch each.

Not part of the test run (pytest collects only ``test_*.py``). From the repository root::

    python tests/mutations.py                  # every mutation, each with its test subset
    python tests/mutations.py -k glsl -k core  # only those whose name contains a word
    python tests/mutations.py --list           # the mutations and their subsets
    python tests/mutations.py --output mutations.md --jobs 2
    python tests/mutations.py -k "issue 20" --why   # and what each failing test asserted

The working tree (tracked and untracked files that git does not ignore) is copied to a
temporary directory once per job; each mutation replaces one exact line fragment there (it
must occur exactly once, so the list breaks loudly when the code moves on), runs the pytest
subset named for it with a timeout, and puts the file back. First the union of all subsets
runs unmutated: it must pass, or no result would mean anything. The report is a table:
each planted bug and the tests that failed with it; a bug no test caught is a blind spot
(exit status 1).

The core's mutations that are students' mistakes are not written here: they are the lab's
catalogue (``pv112demo/lab/mistakes.py``), each planted as the core's equation replaced by the
catalogue's variant (:func:`catalogue_mutations`); the shaders' mutations are text patches.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# --------------------------------------------------------------------------------------------
# Test subsets (pytest arguments): small and aimed, so that a mutation runs in seconds
# --------------------------------------------------------------------------------------------

#: The core's hand-worked values and invariants, and the fixed-function oracle (the slow
#: hypothesis monotonicity and rigid-motion properties are left out: minutes under shrinking).
CORE = ("tests/test_shading.py", "tests/test_oracle.py",
        "--deselect", "tests/test_shading.py::test_more_diffuse_reflectance_never_darkens",
        "--deselect", "tests/test_shading.py::test_brighter_lights_and_ambient_never_darken",
        "--deselect", "tests/test_shading.py::test_more_attenuation_never_brightens",
        "--deselect", "tests/test_shading.py::test_unchanged_when_everything_moves_rigidly")
#: The GPU against the core and Mesa, the stress corners, the reference screenshots.
GPU = ("tests/test_gpu.py", "tests/test_screenshots.py",
       "tests/test_stress.py::test_gpu_against_the_core_in_the_corners",
       "tests/test_stress.py::test_gouraud_vertices_against_the_core_in_the_corners")
#: Scene files, typed values, command-window cells.
SCENE = ("tests/test_scene.py", "tests/test_fields.py", "tests/test_commands.py")
#: Normals and model matrices.
NORMALS = ("tests/test_normals.py", "tests/test_gpu.py::"
           "test_normals_under_a_non_rigid_model_matrix_are_its_inverse_transpose",
           "tests/test_gpu.py::"
           "test_lighting_under_a_non_rigid_model_matrix_uses_inverse_transpose_normals",
           "tests/test_gpu.py::test_gouraud_under_a_non_rigid_model_matrix_equals_fixed_function_gl")
#: The world view's gizmos.
GIZMOS = ("tests/test_gizmos.py", "tests/test_screenshots.py",
          "tests/test_cli.py::test_world_view_screenshot_of_a_demo")
#: The window, headless and under Xvfb.
WINDOW = ("tests/test_app.py",)
#: The explanation's numbers against the core and the scene (rows, --probe, --json, window).
EXPLAIN = ("tests/test_explain_numbers.py",)
#: What is drawn over the model: lines and normals over the exact surface, normals' length.
OVERLAYS = ("tests/test_overlays_drawn.py",)
#: Plurals, compare labels, lesson folders, fsyncs, toon thresholds, typed values.
EDGES = ("tests/test_edges.py",)
#: A driver's compile log read back, the #line markers, and the lab's pre-compile check.
LOGS = ("tests/test_compile_log.py", "tests/test_glsl_check.py", "tests/test_lab_grader.py")
#: The lab: the grader, its exercises and mistakes, uniforms, the GPU comparison's rules.
LAB = ("tests/test_lab_grader.py", "tests/test_lab_exercises.py", "tests/test_mistakes.py",
       "tests/test_lab_cli.py", "tests/test_gpu_check.py")
#: Mesh files and their limits (glTF included), welding, hostile files.
MESHES = ("tests/test_meshes.py", "tests/test_mesh_limits.py", "tests/test_hostile.py")
#: Writing a user's files (atomic saves, temporaries, sets of files) and what is written.
WRITES = ("tests/test_writes.py", "tests/test_output.py", "tests/test_edges.py")
#: Matrices: gluLookAt, gluPerspective, quaternions, the model matrix.
TRANSFORMS = ("tests/test_transforms.py", *NORMALS)


@dataclass(frozen=True)
class Mutation:
    """One planted bug: in ``path``, the fragment ``old`` (exactly once) becomes ``new``."""

    name: str
    path: str
    old: str
    new: str
    tests: tuple[str, ...]


SHADING = "pv112demo/shading.py"
EXPLAIN_PY = "pv112demo/explain.py"
GLSL = "shaders/lighting.glsl"
PROGRAMS = "pv112demo/gpu/programs.py"

#: Where a catalogued mistake is planted: the one line through which every shade() passes.
_LIGHTING_CALL = ("        return _lighting(equation, scene, positions, normals, front_facing, "
                  "colors, dtype)")


def catalogue_mutations() -> tuple[Mutation, ...]:
    """The core's mutations that are the lab's mistakes (:mod:`pv112demo.lab.mistakes`).

    Each is one line of ``shade()`` that gives ``_lighting`` the mistake's variant in place of
    the core's equation (CORE), so ``shade()``, ``explain()`` and every caller of GL's
    equation compute the mistake. A mistake in the fragment shader's inputs (the normal
    matrix) changes no part of the equation; its mutation is the normal matrix's own
    ("renderer: M instead of ...", "normals.py: ...").
    """
    if str(ROOT) not in sys.path:  # this tree's catalogue, whatever is installed
        sys.path.insert(0, str(ROOT))
    from pv112demo.lab.mistakes import CATALOGUE

    planted = _LIGHTING_CALL.replace(
        "return _lighting(equation,",
        "from pv112demo.lab.mistakes import mistake; return _lighting(mistake({id!r}).equation "
        "if equation is CORE else equation,")
    return tuple(Mutation(f"core: {m.title} (the lab's mistake {m.id})", SHADING,
                          _LIGHTING_CALL, planted.format(id=m.id), CORE)
                 for m in CATALOGUE if m.vary_scene is None)


MUTATIONS: tuple[Mutation, ...] = (
    # --- the model matrix and the normals --------------------------------------------------
    Mutation("renderer: M instead of its inverse transpose as normal_matrix",
             "pv112demo/gpu/renderer.py", "gl_bytes(model_normal_matrix(scene.model, m))",
             "gl_bytes(m[:3, :3])",
             NORMALS + ("tests/test_screenshots.py",)),
    Mutation("surface.vert: mat3(model) instead of normal_matrix", "shaders/surface.vert",
             "vec3 N = normal_matrix * in_normal;", "vec3 N = mat3(model) * in_normal;",
             NORMALS + ("tests/test_gpu.py::test_every_program_uses_the_uniforms_its_features_need",
                        "tests/test_gpu.py::"
                        "test_gouraud_under_a_non_rigid_model_matrix_uses_inverse_transpose_normals")),
    Mutation("normals.py: normal_matrix returns M itself", "pv112demo/normals.py",
             "return to_numpy(glm.inverseTranspose(glm.dmat3(m / s))) / s", "return m",
             NORMALS),
    # --- allowed ranges ----------------------------------------------------------------------
    Mutation("scene: shininess allowed up to 200", "pv112demo/scene.py",
             "SHININESS = Real(0.0, 128.0)", "SHININESS = Real(0.0, 200.0)", SCENE),
    Mutation("scene: spot exponent allowed up to 1000", "pv112demo/scene.py",
             "spot_exponent: float = _f(0.0, Real(0.0, 128.0),",
             "spot_exponent: float = _f(0.0, Real(0.0, 1000.0),", SCENE),
    Mutation("scene: far equal to near accepted", "pv112demo/scene.py",
             "if cam.far <= cam.near:", "if cam.far < cam.near:", SCENE),
    # --- the core (shading.py) ---------------------------------------------------------------
    Mutation("core: Phong R = (n.L) N - L (factor 2 lost)", SHADING,
             "return 2 * n_dot_l[:, None] * N - L", "return n_dot_l[:, None] * N - L", CORE),
    Mutation("core: Blinn H = normalize(L - E)", SHADING,
             "return safe_normalize(L + E)", "return safe_normalize(L - E)", CORE),
    Mutation("core: attenuation without the distance (Kc + Kl + Kq d)", SHADING,
             "den = k0 + d * inner", "den = k0 + inner", CORE),
    Mutation("core: spot cone edge excluded (> instead of >=)", SHADING,
             "return np.where(spot_cos >= dtype(cos_cutoff),",
             "return np.where(spot_cos > dtype(cos_cutoff),", CORE),
    Mutation("core: spot cosine of the wrong sign", SHADING,
             "spot_cos = -dot(L, lw.spot_direction.astype(dtype))",
             "spot_cos = dot(L, lw.spot_direction.astype(dtype))", CORE),
    Mutation("core: global ambient reflected by Kd", SHADING,
             "eq.global_ambient(np.asarray(lm.ambient[:3], dtype=dtype), Ka[:, :3])",
             "eq.global_ambient(np.asarray(lm.ambient[:3], dtype=dtype), Kd[:, :3])", CORE),
    Mutation("core: light ambient reflected by Kd", SHADING,
             "eq.ambient(Ka[:, :3], np.asarray(light.ambient[:3], dtype=dtype))",
             "eq.ambient(Kd[:, :3], np.asarray(light.ambient[:3], dtype=dtype))", CORE),
    Mutation("core: local viewer looks the wrong way", SHADING,
             "E = safe_normalize(np.asarray(scene.camera.eye, dtype=dtype) - V)",
             "E = safe_normalize(V - np.asarray(scene.camera.eye, dtype=dtype))", CORE),
    Mutation("core: two-sided lighting does not flip the normal", SHADING,
             "N = np.where(front[:, None], N, -N)", "N = np.where(front[:, None], N, N)", CORE),
    Mutation("core: eye-space lights not mapped to the world", SHADING,
             "p = to_world @ p  # w is preserved", "p = p  # w is preserved", CORE),
    Mutation("core: pow(0, 0) = 0", SHADING,
             "zero_power = np.where(np.asarray(s) == 0, 1, 0)",
             "zero_power = np.where(np.asarray(s) == 0, 0, 0)", CORE),
    Mutation("core: alpha from Ka instead of Kd", SHADING,
             "color[:, 3] = np.clip(Kd[:, 3], 0, 1)", "color[:, 3] = np.clip(Ka[:, 3], 0, 1)",
             CORE),
    Mutation("core: w ignored in the light direction", SHADING,
             "L_vec = P[:3] - P[3] * V", "L_vec = P[:3] - V", CORE),
    Mutation("core: cos(90 degrees) = 6e-17, not 0", SHADING,
             "    if cutoff == 90.0:\n        return 0.0",
             "    if cutoff == 90.0:\n        return math.cos(math.radians(cutoff))", CORE),
    # The students' mistakes of the lab's catalogue, each written once (there): CORE replaced
    # by the catalogue's variant wherever the core is asked for GL's equation.
    *catalogue_mutations(),
    # --- the shaders (lighting.glsl) ---------------------------------------------------------
    Mutation("glsl: diffuse without max(n.L, 0)", GLSL,
             "DIFFUSE_ON ? max(n_dot_l, 0.0) * Kd", "DIFFUSE_ON ? n_dot_l * Kd", GPU),
    Mutation("glsl: specular also where the light is behind (f = 1)", GLSL,
             "float f = n_dot_l > 0.0 ? 1.0 : 0.0;", "float f = 1.0;", GPU),
    Mutation("glsl: attenuation distance not divided by w", GLSL,
             "? length(L_vec) / P.w : 0.0;", "? length(L_vec) : 0.0;", GPU),
    Mutation("glsl: Phong R = (n.L) N - L (factor 2 lost)", GLSL,
             "vec3 R = 2.0 * n_dot_l * N - L;", "vec3 R = n_dot_l * N - L;", GPU),
    Mutation("glsl: spot cone edge excluded (> instead of >=)", GLSL,
             "return spot_cos >= cos_cutoff ?", "return spot_cos > cos_cutoff ?", GPU),
    Mutation("glsl: two-sided lighting does not flip the normal", GLSL,
             "    N = front ? N : -N;\n    vec4 Ka", "    N = front ? N : N;\n    vec4 Ka", GPU),
    Mutation("glsl: back faces get the front diffuse", GLSL,
             "vec4 Kd = front ? front_material.diffuse : back_material.diffuse;",
             "vec4 Kd = front_material.diffuse;", GPU),
    Mutation("glsl: local viewer looks the wrong way", GLSL,
             "safe_normalize(eye_position - V)", "safe_normalize(V - eye_position)", GPU),
    Mutation("glsl: toon's first threshold is the second's", GLSL,
             "intensity > toon_thresholds.x ? toon_colors[0]",
             "intensity > toon_thresholds.y ? toon_colors[0]", GPU),
    Mutation("glsl: safe_normalize does not normalize", GLSL,
             "return u * inversesqrt(dot(u, u));", "return u;", GPU),
    Mutation("glsl: emission dropped", GLSL,
             "vec3 emission = EMISSION_ON ? Ke : vec3(0.0);", "vec3 emission = vec3(0.0);", GPU),
    Mutation("glsl: pow(0, 0) = 0", GLSL,
             "return x > 0.0 ? pow(x, s) : (s == 0.0 ? 1.0 : 0.0);",
             "return x > 0.0 ? pow(x, s) : 0.0;", GPU),
    # --- specialization and uniforms (programs.py) -------------------------------------------
    Mutation("programs: quadratic attenuation alone compiles no attenuation", PROGRAMS,
             "or light.attenuation[2] > 0.0)", "or False)", GPU),
    Mutation("programs: the back material's specular forgotten", PROGRAMS,
             "material_specular = any(not _black(m.specular) for m in mats)",
             "material_specular = not _black(scene.material.specular)", GPU),
    Mutation("programs: every light compiled positional", PROGRAMS,
             "LightFeatures(not light.is_directional, light.is_spot,",
             "LightFeatures(True, light.is_spot,", GPU),
    Mutation("programs: spot cutoff sent in degrees, not its cosine", PROGRAMS,
             'f"{base}.spot_cos_cutoff", lw.spot_cos_cutoff)',
             'f"{base}.spot_cos_cutoff", light.spot_cutoff)', GPU),
    Mutation("programs: eye_position is the camera's center", PROGRAMS,
             '"eye_position", tuple(float(c) for c in scene.camera.eye)',
             '"eye_position", tuple(float(c) for c in scene.camera.center)', GPU),
    Mutation("programs: the general program never two-sided", PROGRAMS,
             '_set(prog, "two_side", scene.light_model.two_side)',
             '_set(prog, "two_side", False)', GPU),
    Mutation("programs: toon lit by the last light, compiled for the first", PROGRAMS,
             "enabled = enabled[:1]", "enabled = enabled[-1:]", GPU),
    # --- the world view and the window -------------------------------------------------------
    Mutation("gizmos: frustum edges white, not the colour no light has", "pv112demo/gpu/gizmos.py",
             "edge = frustum_color(scene)", "edge = (1.0, 1.0, 1.0, 1.0)", GIZMOS),
    Mutation("views: the translucent near plane lowers the view's alpha", "pv112demo/gpu/views.py",
             "(moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA, moderngl.ZERO,",
             "(moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA) or (moderngl.ZERO,",
             GIZMOS + ("tests/test_app.py::test_reference_window_screenshot",)),
    Mutation("app: an idle window keeps drawing", "pv112demo/ui/app.py",
             "return (self.pending > 0 or self.state.held is not None",
             "return (True or self.state.held is not None", WINDOW),
    # --- issue 20: the survivors of the audit (the explanation, back faces, overlays, edges) --
    Mutation("explain: Kl and Kq swapped in the printed attenuation (issue 20)", EXPLAIN_PY,
             'f"{k1} * {d} + {k2} * {d}^2) = {result}"',
             'f"{k2} * {d} + {k1} * {d}^2) = {result}"', EXPLAIN),
    Mutation("explain: a light shown at its rescaled vector, not xyz / w (issue 20)", EXPLAIN_PY,
             "where=_where(lw.position)", "where=lw.position[:3]", EXPLAIN),
    Mutation("explain: H and R swapped under their JSON keys (issue 20)", EXPLAIN_PY,
             '"H": _list(lx.H),\n            "R": _list(lx.R),',
             '"H": _list(lx.R),\n            "R": _list(lx.H),', EXPLAIN),
    Mutation("explain: the front shininess on a two-sided back face (issue 20)", EXPLAIN_PY,
             "shininess=float(lit.Se[0])", "shininess=float(scene.material.shininess)",
             EXPLAIN),
    Mutation("explain: angles in radians labelled deg (issue 20)", EXPLAIN_PY,
             "math.degrees(math.acos(max(-1.0, min(1.0, cos))))",
             "math.acos(max(-1.0, min(1.0, cos)))", EXPLAIN),
    Mutation("explain: Gouraud corners lit as front faces on a back face (issue 20)", EXPLAIN_PY,
             "np.full(3, point.front), point.corner_colors, equation=equation)",
             "np.full(3, True), point.corner_colors, equation=equation)", EXPLAIN),
    Mutation("probe: a lit back face read as the background (issue 20)",
             "pv112demo/gpu/probe.py", "if position[3] == 0.0:", "if position[3] <= 0.0:",
             EXPLAIN),
    Mutation("surface.frag: the G-buffer marks a back face as nothing drawn (issue 20)",
             "shaders/surface.frag", "frag_color = vec4(P, front ? 1.0 : -1.0);",
             "frag_color = vec4(P, front ? 1.0 : 0.0);", EXPLAIN),
    Mutation("exact.glsl: the proxy's depth, not the exact surface's (issue 20)",
             "shaders/exact.glsl", "gl_FragDepth = 0.5 * depth + 0.5;",
             "gl_FragDepth = gl_FragCoord.z;",
             ("tests/test_overlays_drawn.py::"
              "test_gizmo_lines_behind_the_exact_surface_are_hidden_in_front_shown",)),
    Mutation("exact.glsl: no depth written, the proxy's stays (issue 20)",
             "shaders/exact.glsl", "        gl_FragDepth = 0.5 * depth + 0.5;\n", "",
             ("tests/test_overlays_drawn.py::"
              "test_drawn_normals_behind_the_exact_surface_are_hidden",)),
    Mutation("normal overlay: every normal 1.0 long (issue 20)",
             "pv112demo/gpu/normal_overlay.py", 'prog["normal_length"].value = float(length)',
             'prog["normal_length"].value = 1.0', OVERLAYS),
    Mutation("compare: a label truncates 0.5 to 0 (issue 20)", "pv112demo/compare.py",
             "if isinstance(value, float) and value == int(value) and abs(value) < 1e15:",
             "if isinstance(value, float) and abs(value) < 1e15:", EDGES),
    Mutation("lessons: an editor's lock file read as a step (issue 20)",
             "pv112demo/lessons.py", 'if p.name.endswith(".toml") and not p.name.startswith(".")',
             'if p.name.endswith(".toml")', EDGES),
    Mutation("catalogue: Czech plural of 4 is prvků (issue 20)",
             "pv112demo/locale/cs/LC_MESSAGES/pv112demo.po", "(n>=2 && n<=4)", "(n>=2 && n<=3)",
             EDGES),
    Mutation("i18n: English singular for 0 (issue 20)", "pv112demo/i18n.py",
             "return singular if n == 1 else plural", "return singular if n <= 1 else plural",
             EDGES),
    Mutation("userfiles: the folder not fsynced after the rename (issue 20)",
             "pv112demo/userfiles.py", "    _fsync_folder(t.path.parent)\n    return t.path",
             "    return t.path", EDGES),
    Mutation("scene: equal toon thresholds refused (issue 20)", "pv112demo/scene.py",
             "if not th[0] >= th[1] >= th[2]:", "if not th[0] > th[1] > th[2]:", EDGES),
    Mutation("commands: a typed value kept with one more decimal than shown (issue 20)",
             "pv112demo/commands.py", "return round(value, decimals)",
             "return round(value, decimals + 1)", EDGES),
    # --- the second audit (issue 20, item 6): bugs written from the code alone, before its
    # tests were read; each names the test files of its area ------------------------------
    # compile logs and #line markers
    Mutation("compile log: a Mesa column mapped 0-based (audit 2)", "pv112demo/gpu/compile_log.py",
             "        return at + 1\n    return column", "        return at\n    return column",
             LOGS),
    Mutation("compile log: AMD's closing count kept beside the real error (audit 2)",
             "pv112demo/gpu/compile_log.py",
             "(summaries if _SUMMARY.search(d.message) else out).append(d)", "out.append(d)",
             LOGS),
    Mutation("compile log: a compile log naming no stage goes to the first stage (audit 2)",
             "pv112demo/gpu/compile_log.py",
             "default = stage if stage in by_stage else list(by_stage)[-1]",
             "default = stage if stage in by_stage else list(by_stage)[0]", LOGS),
    Mutation("shader source: #line before GLSL 3.30 not one less (audit 2)",
             "pv112demo/gpu/shader_source.py",
             "        number -= 1\n    return f\"#line", "        number -= 0\n    return f\"#line",
             LOGS + ("tests/test_forward_compatible.py",)),
    Mutation("shader source: the line after an #include numbered one too low (audit 2)",
             "pv112demo/gpu/shader_source.py",
             "out.append(line_marker(string, n + 1, version))\n            included = True",
             "out.append(line_marker(string, n, version))\n            included = True",
             LOGS + ("tests/test_gpu.py",)),
    Mutation("shader source: a student's lines after the lab's shifted by one (audit 2)",
             "pv112demo/gpu/shader_source.py",
             "out.append(line_marker(0, body_start + 1, version))",
             "out.append(line_marker(0, body_start, version))", LOGS + LAB),
    # the lab's pre-compile check (loops that may hang)
    Mutation("glsl_check: a nest of loops not multiplied (audit 2)", "pv112demo/lab/glsl_check.py",
             "total = loop.count * (around[-1][1] if around else 1)", "total = loop.count",
             LOGS),
    Mutation("glsl_check: an index assigned in the body not seen (audit 2)",
             "pv112demo/lab/glsl_check.py",
             'changed = before in ("++", "--") or after in ("++", "--") or after in _ASSIGNMENTS',
             'changed = before in ("++", "--") or after in ("++", "--")', LOGS),
    Mutation("glsl_check: a loop of exactly MAX_LOOP_ITERATIONS refused (audit 2)",
             "pv112demo/lab/glsl_check.py", "for n in range(MAX_LOOP_ITERATIONS + 1):",
             "for n in range(MAX_LOOP_ITERATIONS):", LOGS),
    Mutation("glsl_check: a float index counted in float64, not float32 (audit 2)",
             "pv112demo/lab/glsl_check.py", "            return float(np.float32(value))",
             "            return float(value)", LOGS),
    # the grader
    Mutation("uniforms: lights[N] accepted with N lights (audit 2)", "pv112demo/lab/uniforms.py",
             'elif key.startswith("light.") and light >= lights:',
             'elif key.startswith("light.") and light > lights:', LAB),
    Mutation("uniforms: matrices uploaded row-major (audit 2)", "pv112demo/lab/uniforms.py",
             'np.ascontiguousarray(value.T, dtype="f4")', 'np.ascontiguousarray(value, dtype="f4")',
             LAB),
    Mutation("grade: pixels covered differently not counted (audit 2)", "pv112demo/lab/grade.py",
             "return not c.failures(min_share=0.0) and coverage <= slack",
             "return not c.failures(min_share=0.0)", LAB),
    Mutation("grade: a mistake named though it breaks the passing scenes (audit 2)",
             "pv112demo/lab/grade.py", "for s in failing + passing):", "for s in failing):",
             LAB),
    Mutation("check: a comparison of no pixel at all passes (audit 2)", "pv112demo/gpu/check.py",
             "if self.compared < min_share * self.total or self.compared == 0:",
             "if self.compared < min_share * self.total:", LAB),
    Mutation("check: the pixel tolerance loosened to 1/255 (audit 2)", "pv112demo/gpu/check.py",
             "PIXEL_TOLERANCE = 0.6", "PIXEL_TOLERANCE = 1.0", LAB),
    # mesh files
    Mutation("gltf: a hierarchy one level deeper than the limit accepted (audit 2)",
             "pv112demo/meshes/gltf.py", "if deepest > GLTF_DEPTH_LIMIT:",
             "if deepest > GLTF_DEPTH_LIMIT + 1:", MESHES),
    Mutation("gltf: a node with two parents accepted (audit 2)", "pv112demo/meshes/gltf.py",
             "if kid == k or kid in parent:", "if kid == k:", MESHES),
    Mutation("gltf: strips and fans count no triangles (audit 2)", "pv112demo/meshes/gltf.py",
             "per = count // 3 if mode == 4 else max(count - 2, 0) if mode in (5, 6) else 0",
             "per = count // 3 if mode == 4 else 0", MESHES),
    Mutation("gltf: a drive letter (C:) not seen as a scheme (audit 2)",
             "pv112demo/meshes/gltf.py", 'SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.\\-]*:")',
             'SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.\\-]+:")', MESHES),
    Mutation("mesh: the weld quantum loosened to 2^-12 (audit 2)", "pv112demo/meshes/mesh.py",
             "WELD_QUANTUM = 2.0**-30", "WELD_QUANTUM = 2.0**-12", MESHES + NORMALS),
    Mutation("mesh: a face index equal to the vertex count accepted (audit 2)",
             "pv112demo/meshes/mesh.py", "if len(f) and (f.min() < 0 or f.max() >= len(v)):",
             "if len(f) and (f.min() < 0 or f.max() > len(v)):", MESHES),
    Mutation("mesh: a degenerate triangle's flat normals zero (audit 2)",
             "pv112demo/meshes/mesh.py", "        corner_n[~valid] = self.normals[f[~valid]]\n",
             "", MESHES + NORMALS),
    # scene files
    Mutation("scene: nine lights accepted (audit 2)", "pv112demo/scene.py",
             "if len(raw) > MAX_LIGHTS:", "if len(raw) > MAX_LIGHTS + 1:", SCENE),
    Mutation("scene: a newline written unescaped in a TOML string (audit 2)",
             "pv112demo/scene.py", 'c if c >= " " else f"\\\\u{ord(c):04x}"',
             'c if c >= " " or c in "\\t\\n" else f"\\\\u{ord(c):04x}"', SCENE + WRITES),
    # writing a user's files
    Mutation("userfiles: a file growing past the limit silently cut at it (audit 2)",
             "pv112demo/userfiles.py", "chunk = os.read(fd, min(_CHUNK, limit + 1 - total))",
             "chunk = os.read(fd, min(_CHUNK, limit - total))", WRITES + MESHES),
    Mutation("userfiles: another program's .NAME.*.tmp removed as stale (audit 2)",
             "pv112demo/userfiles.py", "return len(middle) == 8 and set(middle) <= _RANDOM",
             "return set(middle) <= _RANDOM", WRITES),
    Mutation("userfiles: a save in progress's temporary removed (audit 2)",
             "pv112demo/userfiles.py",
             "if not stat.S_ISREG(st.st_mode) or now - st.st_mtime < STALE_AFTER:",
             "if not stat.S_ISREG(st.st_mode):", WRITES),
    Mutation("userfiles: a replaced file loses its mode (audit 2)", "pv112demo/userfiles.py",
             "_set_mode(fh.fileno(), tmp, stat.S_IMODE(st.st_mode))",
             "_set_mode(fh.fileno(), tmp, 0o666 & ~_umask())", WRITES),
    Mutation("userfiles: a set's published files kept when a later one fails (audit 2)",
             "pv112demo/userfiles.py", "                        os.unlink(t.path)\n",
             "                        pass\n", WRITES),
    # matrices and normals
    Mutation("transforms: the scale along the world's axes (S applied after R) (audit 2)",
             "pv112demo/transforms.py",
             "quaternion_matrix(model.orientation) * np.asarray(model.scale, np.float64)",
             "quaternion_matrix(model.orientation) * np.asarray(model.scale, np.float64)[:, None]",
             TRANSFORMS + ("tests/test_commands.py",)),
    Mutation("transforms: glRotatef's angle beyond 180 for a negative w (audit 2)",
             "pv112demo/transforms.py", "    if g.w < 0.0:\n        g = -g\n", "",
             TRANSFORMS + ("tests/test_commands.py",)),
    Mutation("normals: area weights proportional to the edge scale, not its square (audit 2)",
             "pv112demo/normals.py", "a = np.linalg.norm(c, axis=1) * (s / s.max()) ** 2",
             "a = np.linalg.norm(c, axis=1) * (s / s.max())", NORMALS + MESHES),
    Mutation("normals: a lone vertex's fallback normal points inwards (audit 2)",
             "pv112demo/normals.py", "d = v[which] - centroid", "d = centroid - v[which]",
             NORMALS + MESHES),
    # the explanation
    Mutation("explain: barycentric weights rotated a corner (audit 2)", EXPLAIN_PY,
             "return np.array([np.cross(c - b, p - b) @ n, np.cross(a - c, p - c) @ n,\n"
             "                     np.cross(b - a, p - a) @ n]) / nn",
             "return np.array([np.cross(a - c, p - c) @ n, np.cross(b - a, p - a) @ n,\n"
             "                     np.cross(c - b, p - b) @ n]) / nn",
             EXPLAIN + ("tests/test_probe.py",)),
    Mutation("explain: the core's 8-bit colour truncated, not rounded (audit 2)", EXPLAIN_PY,
             "np.round(np.clip(np.asarray(rgb, float), 0.0, 1.0) * 255.0).astype(np.int64)",
             "(np.clip(np.asarray(rgb, float), 0.0, 1.0) * 255.0).astype(np.int64)",
             EXPLAIN + ("tests/test_probe.py",)),
    Mutation("explain: printed operands never given more digits (audit 2)", EXPLAIN_PY,
             "for digits in range(4, 13):", "for digits in range(4, 5):", EXPLAIN),
    # the shaders and the core
    Mutation("glsl: a back face's specular from the front material (audit 2)", GLSL,
             "vec3 Ks = front ? front_material.specular : back_material.specular;",
             "vec3 Ks = front_material.specular;", GPU),
    Mutation("glsl: GL_COLOR_MATERIAL replaces Kd only, not Ka (audit 2)", GLSL,
             "        Ka = vertex_color;\n        Kd = vertex_color;",
             "        Kd = vertex_color;", GPU),
    Mutation("glsl: toon does not turn a two-sided back face's normal (audit 2)", GLSL,
             "    N = front ? N : -N;\n    vec4 Kd = COLOR_MATERIAL_ON",
             "    vec4 Kd = COLOR_MATERIAL_ON", GPU),
    Mutation("core: toon band boundary included (>= instead of >) (audit 2)", SHADING,
             "band = np.where(intensity > t0, 0,", "band = np.where(intensity >= t0, 0,", CORE),
    Mutation("core: quadratic attenuation alone treated as constant (audit 2)", SHADING,
             "constant_attenuation=(k1 == 0.0 and k2 == 0.0),",
             "constant_attenuation=(k1 == 0.0),", CORE),
)


# --------------------------------------------------------------------------------------------
# Running
# --------------------------------------------------------------------------------------------


@dataclass
class Result:
    """What one run of a subset gave."""

    mutation: Mutation | None
    failed: list[str]
    passed: int
    skipped: int
    seconds: float
    note: str = ""
    why: dict[str, str] = field(default_factory=dict)


def scratch_copy(into: Path) -> Path:
    """The working tree (tracked and untracked, not ignored files) copied to ``into``."""
    files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                           cwd=ROOT, capture_output=True, check=True).stdout.split(b"\0")
    for name in filter(None, files):
        rel = name.decode()
        src = ROOT / rel
        if src.is_file():
            dst = into / rel
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)
    return into


def run_tests(copy: Path, args: tuple[str, ...], timeout: float) -> Result:
    """Run pytest on ``args`` in the copy; the failing tests from its JUnit report."""
    report = copy / ".mutation-report.xml"
    report.unlink(missing_ok=True)
    # a skip is counted, not failed
    env = {k: v for k, v in os.environ.items() if k not in ("CI", "PV112DEMO_NO_SKIP")}
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    env["HYPOTHESIS_PROFILE"] = "mutations"  # the default's examples, without shrinking
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
               f"--junitxml={report}", *args]
    start = time.perf_counter()
    proc = subprocess.Popen(command, cwd=copy, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        _, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return Result(None, [], 0, 0, time.perf_counter() - start, f"timeout after {timeout}s")
    seconds = time.perf_counter() - start
    if not report.exists():
        return Result(None, [], 0, 0, seconds, "no report: " + err.decode()[-300:])
    failed, passed, skipped, why = [], 0, 0, {}
    for case in ET.parse(report).getroot().iter("testcase"):
        name = f"{case.get('classname', '').rsplit('.', 1)[-1]}::{case.get('name')}"
        problem = case.find("failure")
        problem = case.find("error") if problem is None else problem
        if problem is not None:
            failed.append(name)
            why[name] = " ".join((problem.get("message") or "").split())
        elif case.find("skipped") is not None:
            skipped += 1
        else:
            passed += 1
    return Result(None, failed, passed, skipped, seconds, why=why)


def plant(copy: Path, m: Mutation) -> str:
    """Apply ``m`` in the copy; returns the original text of the file."""
    path = copy / m.path
    text = path.read_text("utf-8")
    if text.count(m.old) != 1:
        raise ValueError(f"{m.name}: {m.path} holds {text.count(m.old)} copies of {m.old!r} "
                         "(update the mutation list)")
    path.write_text(text.replace(m.old, m.new), "utf-8")
    return text


def run_mutation(copy: Path, m: Mutation, timeout: float) -> Result:
    original = plant(copy, m)
    try:
        result = run_tests(copy, m.tests, timeout)
    finally:
        (copy / m.path).write_text(original, "utf-8")
    result.mutation = m
    return result


def summarize(names: list[str]) -> str:
    """Failing tests, parametrized cases counted: ``test_x (3)``."""
    counts = Counter(n.split("[", 1)[0] for n in names)
    return ", ".join(f"{n} ({c})" if c > 1 else n for n, c in counts.items())


def table(results: list[Result]) -> str:
    lines = ["| # | planted bug | file | caught by (failing tests) |", "|---|---|---|---|"]
    for i, r in enumerate(results, 1):
        m = r.mutation
        caught = summarize(r.failed) if r.failed else (
            f"**{r.note}**" if r.note else "**SURVIVED**")
        lines.append(f"| {i} | {m.name} | `{m.path}` | {caught} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-k", action="append", default=[], metavar="WORD",
                        help="only mutations whose name contains WORD (repeatable)")
    parser.add_argument("--list", action="store_true", help="list the mutations and exit")
    parser.add_argument("--jobs", type=int, default=1, help="mutations run at once")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds per run")
    parser.add_argument("--no-baseline", action="store_true",
                        help="skip the unmutated run of the subsets")
    parser.add_argument("--output", type=Path, help="also write the table to this file")
    parser.add_argument("--why", action="store_true",
                        help="print what each failing test asserted (its failure's first line)")
    args = parser.parse_args(argv)
    chosen = [m for m in MUTATIONS if not args.k or any(w in m.name for w in args.k)]
    if args.list:
        for i, m in enumerate(chosen, 1):
            print(f"{i:2}. {m.name}  [{m.path}]  -> {' '.join(m.tests)}")
        return 0
    with tempfile.TemporaryDirectory(prefix="pv112-mutations-") as tmp:
        copies = [scratch_copy(Path(tmp) / f"copy{j}") for j in range(max(1, args.jobs))]
        try:
            for m in chosen:  # every fragment is there before anything runs
                (copies[0] / m.path).write_text(plant(copies[0], m), "utf-8")
        except ValueError as e:
            print(e, file=sys.stderr)
            return 2
        if not args.no_baseline:
            union = tuple(dict.fromkeys(a for m in chosen for a in m.tests))
            base = run_tests(copies[0], union, args.timeout * 2)
            print(f"baseline (unmutated): {base.passed} passed, {len(base.failed)} failed, "
                  f"{base.skipped} skipped in {base.seconds:.0f}s {base.note}", flush=True)
            if base.failed or base.note:
                print("the unmutated subsets fail: " + summarize(base.failed), file=sys.stderr)
                return 2
        free = list(copies)

        def job(m: Mutation) -> Result:
            copy = free.pop()
            try:
                r = run_mutation(copy, m, args.timeout)
            finally:
                free.append(copy)
            state = f"caught by {len(r.failed)}" if r.failed else (r.note or "SURVIVED")
            print(f"{m.name}: {state} ({r.passed} passed, {r.skipped} skipped, "
                  f"{r.seconds:.0f}s)", flush=True)
            if args.why:
                for name, message in r.why.items():
                    print(f"    {name}: {message[:240]}", flush=True)
            return r

        with ThreadPoolExecutor(max_workers=len(copies)) as pool:
            results = list(pool.map(job, chosen))
    text = table(results)
    survived = [r for r in results if not r.failed]
    text += (f"\n\n{len(results) - len(survived)} of {len(results)} planted bugs caught"
             + (f"; survived: {', '.join(r.mutation.name for r in survived)}" if survived else ""))
    print("\n" + text)
    if args.output:
        args.output.write_text(text + "\n", "utf-8")
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
