"""Two rules of the grader no shader of the lab's cases reached (survivors of the second
mutation audit, issue 20 item 6): a pixel only one of the student's draw and the reference
covers fails the scene even where every colour is right, and a mistake is named only when it
also explains the scenes the student passes."""

from __future__ import annotations

import pytest
from lab_cases import solution

from pv112demo.lab.exercises import load_exercise
from pv112demo.lab.grade import FAIL, grade
from pv112demo.lab.output import text
from pv112demo.lab.render import LabRenderer, Picture

pytestmark = pytest.mark.gl


@pytest.fixture(scope="module")
def lab(gl_context):
    gl_context.__enter__()
    renderer = LabRenderer(gl_context)
    yield renderer
    renderer.release()


def test_a_draw_covering_pixels_the_reference_does_not_fails(ctx, lab, monkeypatch):
    # A vertex shader that draws more than the model (stray or mis-culled geometry): the
    # student's picture is the solution's with a 20 x 20 corner drawn too, so every colour at
    # the reference's pixels is right; only the coverage tells.
    ex = load_exercise("10-normalova-matice")
    sol = solution("10-normalova-matice")
    real_draw = lab.draw

    def draw_more(compiled, scene, size, unrounded=False):
        p = real_draw(compiled, scene, size, unrounded)
        assert not p.covered[:20, :20].any()  # the model is not in the corner
        image, covered = p.image.copy(), p.covered.copy()
        image[:20, :20], covered[:20, :20] = (255, 0, 255, 255), True
        return Picture(image, covered)

    monkeypatch.setattr(lab, "draw", draw_more)
    g = grade(lab, ex, {"vertex": (sol.read_bytes(), sol.name)})
    assert all(s.comparison.max_error <= 0.5005 for s in g.scenes), text(g)  # colours right
    assert all(s.coverage == 400 and not s.passed for s in g.scenes), text(g)
    assert g.status == FAIL
    assert "pixels are drawn by only one of your shader and the reference" in text(g)


def test_a_mistake_that_breaks_the_passing_scenes_is_not_named(ctx, lab):
    # The student leaves attenuation out only where the linear coefficient is over 1 (the
    # "linear" scene): that scene fails, and no_attenuation explains it, but it would fail the
    # five scenes the student passes (each attenuates). It did not make that mistake.
    sol = solution("05-bodove-svetlo").read_text()
    line = "    vec3 color = attenuation * (Iamb + Idiff + Ispec);"
    assert sol.count(line) == 1
    src = sol.replace(line, "    if (light_attenuation.y > 1.0)\n        attenuation = 1.0;\n"
                      + line)
    g = grade(lab, load_exercise("05-bodove-svetlo"), {"fragment": (src, "student.frag")})
    assert g.status == FAIL, text(g)
    assert [s.scene.name for s in g.scenes if not s.passed] == ["linear"], text(g)
    assert g.diagnosis is not None
    assert "no_attenuation" not in [m.id for m in g.diagnosis.mistakes], text(g)
