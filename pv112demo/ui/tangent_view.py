"""The normal matrix's tangent argument drawn over a compare panel (lesson step 05, slide 7).

Two small diagrams at the bottom of each panel of a ``model.normal_matrix`` comparison:
before M, the tangent t and the normal n at right angles (t . n = 0); after M, the tangent
moved with the surface, M t, with M n (the mistake) and (M^-1)^T n (the normal matrix), and
their dot products. The panel's own normal is drawn strong, the other faint. The numbers are
:mod:`pv112demo.tangent_proof`'s, from the core's matrices; the text is at the panel's size
(``state.frame.sizes.panel``, the per-element "panel" scale), shrunk only to fit the view.
"""

from __future__ import annotations

import numpy as np
from imgui_bundle import imgui

from pv112demo.i18n import _
from pv112demo.normals import SingularMatrixError
from pv112demo.scene import Scene
from pv112demo.tangent_proof import TangentProof, angle_deg, number, tangent_proof
from pv112demo.ui.layout import Rect
from pv112demo.ui.presenter import push_size
from pv112demo.ui.state import AppState

TANGENT = (1.0, 0.85, 0.3, 1.0)
NORMAL = (0.95, 0.95, 0.95, 1.0)
WRONG = (1.0, 0.4, 0.35, 1.0)
RIGHT = (0.35, 1.0, 0.55, 1.0)
FAINT = 0.35
#: The diagrams' least text size against the panel's, to fit a small view.
LEAST = 0.6
#: The diagrams' box: at most this share of the view's height; each diagram's side this
#: share of it.
BOX_SHARE = 0.55
SIDE_SHARE = 0.34


def _box(rect: Rect, widest: float, line: float, pad: float, count: int
         ) -> tuple[float, bool, float, float]:
    """The diagrams' side, whether the numbers go beside them, the box's width and height."""
    side = max(1.0, min((rect.w - 3 * pad) / 2.0, SIDE_SHARE * rect.h))
    beside = 2 * side + 4 * pad + widest <= rect.w
    box_w = 2 * side + 4 * pad + widest if beside else rect.w
    box_h = line + 2 * pad + (max(side, count * line) if beside else side + count * line)
    return side, beside, box_w, box_h


def lines(proof: TangentProof) -> list[str]:
    """The dot products as drawn, one a line (the tests read them back)."""
    return [
        "t · n = " + number(proof.t_dot_n),
        "M t · M n = {v}  ({a}°)".format(v=number(proof.mt_dot_mn),
                                          a=f"{angle_deg(proof.mt, proof.mn):.1f}"),
        "M t · (M^-1)^T n = {v}  ({a}°)".format(v=number(proof.mt_dot_nn),
                                                 a=f"{angle_deg(proof.mt, proof.nn):.1f}"),
    ]


def _u32(rgba, alpha: float = 1.0) -> int:
    r, g, b, a = rgba
    return imgui.get_color_u32(imgui.ImVec4(r, g, b, a * alpha))


def _arrow(dl, o: imgui.ImVec2, v: np.ndarray, color: int, width: float) -> imgui.ImVec2:
    tip = imgui.ImVec2(o.x + float(v[0]), o.y - float(v[1]))
    dl.add_line(o, tip, color, width)
    d = np.array([float(v[0]), -float(v[1])])
    length = float(np.linalg.norm(d))
    if length > 1e-6:
        d /= length
        side = np.array([-d[1], d[0]])
        head = min(10.0, 0.3 * length) * width / 2.0
        a = np.array([tip.x, tip.y]) - head * d
        dl.add_triangle_filled(tip, imgui.ImVec2(*(a + 0.5 * head * side)),
                               imgui.ImVec2(*(a - 0.5 * head * side)), color)
    return tip


def draw_tangent_proof(state: AppState, name: str, scene: Scene, rect: Rect) -> None:
    """The argument over the compare panel ``name`` at ``rect`` (its scene's model matrix).

    Records the lines drawn (``state.frame.texts["tangent.<name>"]``) and each label's
    rectangle (``state.frame.rects["tangent.<name>.<label>"]``).
    """
    try:
        proof = tangent_proof(scene.model)
    except SingularMatrixError:
        return
    uses_right = scene.model.normal_matrix == "inverse_transpose"
    text = lines(proof)
    base = state.frame.sizes.panel
    push_size(base)
    widest0 = max(imgui.calc_text_size(t).x for t in text)
    line0 = imgui.get_text_line_height_with_spacing()
    imgui.pop_font()
    # the diagrams and, right of them (below them where the view is narrow), the numbers, in
    # the view's bottom-left corner under the model (the step's camera leaves it room), at
    # most BOX_SHARE of the view's height: the panel's text size, shrunk to fit a small view
    fit = LEAST
    for k in range(11):
        f = 1.0 - k * (1.0 - LEAST) / 10
        if _box(rect, widest0 * f, line0 * f, 0.3 * base * f, len(text))[3] <= BOX_SHARE * rect.h:
            fit = f
            break
    push_size(base * fit)
    pad = 0.3 * imgui.get_font_size()
    line = imgui.get_text_line_height_with_spacing()
    widest = max(imgui.calc_text_size(t).x for t in text)
    side, beside, box_w, box_h = _box(rect, widest, line, pad, len(text))
    dl = imgui.get_window_draw_list()
    dl.push_clip_rect(imgui.ImVec2(rect.x, rect.y), imgui.ImVec2(rect.x + rect.w, rect.y + rect.h),
                      True)
    top = rect.y + rect.h - box_h
    dl.add_rect_filled(imgui.ImVec2(rect.x, top), imgui.ImVec2(rect.x + box_w, rect.y + rect.h),
                       _u32((0.0, 0.0, 0.0, 0.6)))
    taken: list[Rect] = []
    box = Rect(rect.x, top, box_w, rect.y + rect.h - top)
    # the numbers first: the arrows' labels keep off them
    x = rect.x + 3 * pad + 2 * side if beside else rect.x + pad
    y = top + pad + line + (0.0 if beside else side)
    colors = (NORMAL, WRONG, RIGHT)
    for n, t in enumerate(text):
        strong = n == 0 or (n == 2) == uses_right
        dl.add_text(imgui.ImVec2(x, y), _u32(colors[n], 1.0 if strong else 0.7), t)
        taken.append(Rect(x, y, imgui.calc_text_size(t).x, line))
        y += line
    # after M: a frame of M t and (M^-1)^T n (perpendicular), M n in it; before: t, n
    e1, e2 = proof.mt / np.linalg.norm(proof.mt), proof.nn / np.linalg.norm(proof.nn)
    after = {"M t": np.array([np.linalg.norm(proof.mt), 0.0]),
             "M n": np.array([proof.mn @ e1, proof.mn @ e2]),
             "(M^-1)^T n": np.array([0.0, np.linalg.norm(proof.nn)])}
    before = {"t": np.array([1.0, 0.0]), "n": np.array([0.0, 1.0])}
    longest = max(max(abs(v[0]) for v in after.values()) / 0.45,
                  max(v[1] for v in after.values()) / 0.8, 1.0 / 0.45)
    unit = side / longest
    width = max(2.0, 0.12 * imgui.get_font_size())
    labels: dict[str, Rect] = {}

    def label(at: imgui.ImVec2, text_: str, color: int, v: np.ndarray) -> None:
        size = imgui.calc_text_size(text_)
        # beside the tip, away from the arrow; moved down a line while it covers another
        upright = abs(v[0]) < 0.3 * abs(v[1]) + 1e-9
        x = at.x - size.x / 2 if upright else at.x + (pad if v[0] >= 0 else -size.x - pad)
        y = at.y - size.y - pad * 0.5 if upright else at.y - size.y / 2
        x = min(max(x, rect.x + pad), rect.x + rect.w - size.x - pad)
        # where it covers another label or the numbers: the nearest free place around the tip
        # inside the box (a line up or down, a label's width aside)
        tries = [(dx * size.x, dy * size.y) for dy in (0, -1, 1, -2, 2) for dx in (0, -1, 1)]
        r = Rect(x, y, size.x, size.y)
        for dx, dy in tries:
            q = Rect(x + dx, y + dy, size.x, size.y)
            if q.inside(box) and not any(_overlap(q, o) for o in taken):
                r = q
                break
        taken.append(r)
        labels[text_] = r
        dl.add_text(imgui.ImVec2(r.x, r.y), color, text_)

    headings = (_("before M"), _("after M"))
    for k, vectors in enumerate((before, after)):
        x0 = rect.x + pad + k * (side + pad)
        dl.add_text(imgui.ImVec2(x0, top + pad), _u32(NORMAL), headings[k])
        taken.append(Rect(x0, top + pad, imgui.calc_text_size(headings[k]).x, line))
        origin = imgui.ImVec2(x0 + side / 2, top + pad + line + side)
        for key, v in vectors.items():
            color = TANGENT if key in ("t", "M t") else NORMAL if key == "n" else \
                RIGHT if key == "(M^-1)^T n" else WRONG
            strong = key in ("t", "n", "M t") or (key == "(M^-1)^T n") == uses_right
            c = _u32(color, 1.0 if strong else FAINT)
            tip = _arrow(dl, origin, v * unit, c, width if strong else width * 0.6)
            label(tip, key, c, v)
    dl.pop_clip_rect()
    imgui.pop_font()
    state.frame.texts[f"tangent.{name}"] = text
    state.frame.rects[f"tangent.{name}"] = box
    for key, r in labels.items():
        state.frame.rects[f"tangent.{name}.{key}"] = r


def _overlap(a: Rect, b: Rect) -> bool:
    return a.x < b.x + b.w and b.x < a.x + a.w and a.y < b.y + b.h and b.y < a.y + a.h
