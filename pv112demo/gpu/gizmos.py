"""World-view gizmos as plain geometry: the eye, its frustum, the lights, and their labels.

Everything is computed in world space from the scene (so it is tested without a GL context);
:class:`pv112demo.gpu.views.WorldViewRenderer` draws it. What the tutors draw, with their
defects fixed: a light given in eye space is drawn where it really is (mapped through the
inverse view matrix, as the lighting does), not where its numbers would be in world space; the
far plane is translucent (it hid half the view); a directional light is drawn near the scene
(the tutors' 10x its direction left it, and its label, outside the view); labels are text in a
real font placed in the view's pixels (:func:`place_labels`), kept inside the view, and a light
outside it is labelled at the view's edge with an arrow towards it.

* the eye: red axes (its x, y, z) labelled in yellow, "eye" beside it; a blue arrow to the
  center, "center" at its tip (the tutors' "e" there read as the eye);
* the frustum: translucent near and far planes and four edges in a colour no light has;
* each enabled light in its diffuse colour: a point light as a marker and a line from the
  origin; a directional light as an arrow coming towards the origin along its direction; a
  spot light as its cone at the cutoff angle, with the short axis line from
  ``pos + spot_direction`` to ``pos``. Its label: "L0", "L1", ...
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from pv112demo.i18n import _
from pv112demo.scene import Camera, Scene
from pv112demo.shading import light_in_world
from pv112demo.transforms import cross3, eye_frame, vector_norm

RED = (1.0, 0.0, 0.0, 1.0)
BLUE = (0.0, 0.0, 1.0, 1.0)
YELLOW = (1.0, 1.0, 0.0, 1.0)
NEAR_PLANE = (0.35, 0.4, 0.6, 0.5)
FAR_PLANE = (0.3, 0.3, 0.3, 0.35)
#: The frustum's edges take the one of these farthest from every light's colour (the tutors'
#: green was a green light's colour too).
FRUSTUM_COLORS = ((0.55, 0.62, 0.9, 1.0), (0.0, 0.85, 0.35, 1.0), (0.85, 0.45, 0.85, 1.0),
                  (0.9, 0.6, 0.2, 1.0))

#: A directional light is drawn this many times the scene's extent from the origin.
DIRECTIONAL_REACH = 1.25
#: ... and at least this far.
DIRECTIONAL_MIN = 2.0
#: Positional lights farther than this (w tiny) are drawn at this distance, on their ray.
MAX_DRAW_DISTANCE = 50.0
#: Length of the eye's axes, world units.
EYE_AXIS = 0.3


@dataclass(frozen=True)
class Label:
    """A text drawn at a world point (to its right), in the view's pixels.

    Attributes:
        text: What it says ("L0", "x", "eye").
        anchor: The world point it labels.
        color: RGBA.
        keep: Whether it stays in the view when its point is outside it (lights: at the edge,
            with an arrow); otherwise it is not drawn then.
    """

    text: str
    anchor: np.ndarray
    color: tuple[float, float, float, float]
    keep: bool = False


@dataclass
class Gizmos:
    """Geometry to draw: rows of (x, y, z, r, g, b, a) in world space.

    Attributes:
        lines: Line-segment endpoints (pairs).
        triangles: Opaque triangles.
        translucent: Alpha-blended triangles, drawn last without depth writes.
        markers: World-space anchor of each light (index -> position), for tests and labels.
        labels: The texts to draw (see :func:`place_labels`).
    """

    lines: list[tuple[float, ...]] = field(default_factory=list)
    triangles: list[tuple[float, ...]] = field(default_factory=list)
    translucent: list[tuple[float, ...]] = field(default_factory=list)
    markers: dict[int, np.ndarray] = field(default_factory=dict)
    labels: list[Label] = field(default_factory=list)

    def line(self, a, b, color) -> None:
        """One segment from a to b."""
        self.lines += [(*map(float, a), *color), (*map(float, b), *color)]

    def polyline(self, points, color) -> None:
        """Connected segments through the points."""
        for a, b in zip(points[:-1], points[1:]):
            self.line(a, b, color)

    def quad(self, corners, color, translucent: bool = False) -> None:
        """A quad from four corners in order."""
        target = self.translucent if translucent else self.triangles
        a, b, c, d = corners
        for p in (a, b, c, a, c, d):
            target.append((*map(float, p), *color))

    def array(self, which: str) -> np.ndarray:
        """The rows of ``lines``, ``triangles`` or ``translucent`` as float32 (N, 7)."""
        rows = getattr(self, which)
        return np.asarray(rows, dtype="f4").reshape(-1, 7)


def frustum_corners(camera: Camera, aspect: float) -> tuple[np.ndarray, np.ndarray]:
    """World-space corners of the near and far planes (4 each, counter-clockwise)."""
    eye, s, u, f = eye_frame(camera)
    t = math.tan(math.radians(camera.fovy) / 2.0)
    out = []
    for d in (camera.near, camera.far):
        h, w = d * t, d * t * aspect
        c = eye + d * f
        out.append(np.array([c - w * s - h * u, c + w * s - h * u, c + w * s + h * u,
                             c - w * s + h * u]))
    return out[0], out[1]


def _light_color(diffuse) -> tuple[float, float, float, float]:
    rgb = tuple(float(c) for c in diffuse[:3])
    # A black light would be invisible on the black background: draw it grey.
    return (*rgb, 1.0) if max(rgb) > 0.05 else (0.5, 0.5, 0.5, 1.0)


def _arrowhead(g: Gizmos, tip: np.ndarray, direction: np.ndarray, size: float, color) -> None:
    d = direction / vector_norm(direction)
    side = cross3(d, [0.0, 1.0, 0.0])
    if vector_norm(side) < 1e-6:
        side = cross3(d, [1.0, 0.0, 0.0])
    side /= vector_norm(side)
    other = cross3(d, side)
    for v in (side, -side, other, -other):
        g.line(tip, tip - d * size + v * size * 0.5, color)


def _spot_cone(g: Gizmos, apex: np.ndarray, axis: np.ndarray, cutoff: float, length: float,
               color) -> None:
    if not np.any(axis):
        return
    a = axis / vector_norm(axis)
    radius = length * math.tan(math.radians(min(cutoff, 85.0)))
    side = cross3(a, [0.0, 1.0, 0.0])
    if vector_norm(side) < 1e-6:
        side = cross3(a, [1.0, 0.0, 0.0])
    side /= vector_norm(side)
    other = cross3(a, side)
    center = apex + a * length
    rim = [center + radius * (math.cos(t) * side + math.sin(t) * other)
           for t in np.linspace(0.0, 2.0 * math.pi, 33)]
    g.polyline(rim, color)
    for p in rim[:-1:4]:
        g.line(apex, p, color)


def directional_distance(scene: Scene) -> float:
    """How far from the origin a directional light is drawn: just beyond the scene's extent.

    The extent is what the world view must show anyway: the model (the cube [-1, 1]^3
    through its translation and scale), the eye and the center.
    """
    model = scene.model
    radius = math.sqrt(3.0) * max(abs(c) for c in model.scale) + float(
        vector_norm(model.translation))
    reach = max(radius, float(vector_norm(scene.camera.eye)),
                float(vector_norm(scene.camera.center)))
    return max(DIRECTIONAL_MIN, DIRECTIONAL_REACH * reach)


def light_anchor(light_position: np.ndarray,
                 directional: float = DIRECTIONAL_MIN) -> tuple[np.ndarray, bool]:
    """Where a world-space homogeneous light position is drawn, and whether it is positional.

    Positional lights at their point (pulled in to MAX_DRAW_DISTANCE on their ray when w is
    tiny); directional lights ``directional`` along their direction (see
    :func:`directional_distance`).
    """
    p = np.asarray(light_position, dtype=np.float64)
    xyz, w = p[:3], p[3]
    length = float(vector_norm(xyz))
    if w == 0.0:
        return (xyz / length * directional if length > 0 else np.zeros(3)), False
    if length > MAX_DRAW_DISTANCE * w:
        return xyz / length * MAX_DRAW_DISTANCE, True
    return xyz / w, True


def frustum_color(scene: Scene) -> tuple[float, float, float, float]:
    """The frustum edges' colour: of FRUSTUM_COLORS, the one least like any light's."""
    lights = [np.asarray(_light_color(light.diffuse)[:3]) for _, light in scene.enabled_lights()]
    if not lights:
        return FRUSTUM_COLORS[0]
    return max(FRUSTUM_COLORS, key=lambda c: min(float(vector_norm(np.asarray(c[:3]) - rgb))
                                                 for rgb in lights))


def build_gizmos(scene: Scene, screen_aspect: float) -> Gizmos:
    """All the world-view gizmos of a scene.

    Args:
        scene: The scene.
        screen_aspect: Width / height of the screen view (the frustum's shape).
    """
    g = Gizmos()
    cam = scene.camera
    eye, s, u, f = eye_frame(cam)
    center = np.asarray(cam.center, dtype=np.float64)
    # The eye: its own axes (x = right, y = up, z = backwards, as eye space) and labels.
    for vec, name in ((s, "x"), (u, "y"), (-f, "z")):
        g.line(eye, eye + EYE_AXIS * vec, RED)
        g.labels.append(Label(name, eye + (EYE_AXIS + 0.02) * vec, YELLOW))
    g.labels.append(Label(_("eye"), eye - 0.7 * EYE_AXIS * u, YELLOW))  # as the panel names it
    # The view direction: a blue arrow as long as eye-to-center, "center" at its tip.
    g.line(eye, center, BLUE)
    _arrowhead(g, center, center - eye, 0.1, BLUE)
    g.labels.append(Label(_("center"), center, YELLOW))
    # The frustum: both planes translucent (the far one hid the view behind it).
    near, far = frustum_corners(cam, screen_aspect)
    edge = frustum_color(scene)
    for a, b in zip(near, far):
        g.line(a, b, edge)
    g.quad(far, FAR_PLANE, translucent=True)
    g.quad(near, NEAR_PLANE, translucent=True)
    # The lights, where the lighting puts them (eye-space lights mapped to the world).
    origin = np.zeros(3)
    directional = directional_distance(scene)
    for i, light in scene.enabled_lights():
        lw = light_in_world(light, scene)
        color = _light_color(light.diffuse)
        anchor, positional = light_anchor(lw.position, directional)
        g.markers[i] = anchor
        if positional:
            g.line(origin, anchor, color)
            m = 0.06
            for d in np.eye(3):
                g.line(anchor - m * d, anchor + m * d, color)
            if light.is_spot:
                dist = float(vector_norm(anchor))
                _spot_cone(g, anchor, lw.spot_direction, light.spot_cutoff,
                           min(max(dist, 0.5), 5.0), color)
                g.line(anchor + lw.spot_direction, anchor, color)
        else:
            # a direction, not a place: an arrow towards the origin, from near the scene
            g.line(anchor, origin, color)
            if np.any(anchor):
                _arrowhead(g, anchor * 0.15, -anchor, 0.15, color)
        g.labels.append(Label(f"L{i}", anchor, color, keep=True))
    return g


@dataclass(frozen=True)
class PlacedLabel:
    """A label's place in a view: its text's top-left pixel and whether its point is outside.

    Attributes:
        text: What it says.
        x: The text's left edge, pixels from the view's left.
        y: The text's top edge, pixels from the view's top.
        w: The text's width in pixels.
        h: The text's height in pixels.
        color: RGBA.
        outside: The labelled point is outside the view (or behind its camera): the label sits
            at the edge, and ``toward`` is the unit direction (x right, y down) to the point.
        toward: See ``outside``.
    """

    text: str
    x: float
    y: float
    w: float
    h: float
    color: tuple[float, float, float, float]
    outside: bool = False
    toward: tuple[float, float] = (0.0, 0.0)


def place_labels(labels: list[Label], view_projection: np.ndarray, size: tuple[int, int],
                 measure: Callable[[str], tuple[float, float]],
                 margin: float = 3.0) -> list[PlacedLabel]:
    """Where each label goes in a view of ``size`` pixels: beside its point, inside the view.

    A label is put just right of its point and moved in so that all of it is inside the view
    (none is cut at an edge). A label whose point is outside the view (or behind the camera)
    is drawn at the edge towards it if it is ``keep`` (a light: never lost), else not at all.

    Args:
        labels: The labels (world points).
        view_projection: The view's projection @ view matrix.
        size: The view's width and height in pixels.
        measure: A text's width and height in pixels.
        margin: Pixels kept free at the view's edges.
    """
    w, h = size
    out = []
    for label in labels:
        clip = view_projection @ np.append(np.asarray(label.anchor, float), 1.0)
        in_front = clip[3] > 1e-9
        if in_front:
            px = (clip[0] / clip[3] + 1.0) / 2.0 * w
            py = (1.0 - clip[1] / clip[3]) / 2.0 * h
            inside = 0.0 <= px <= w and 0.0 <= py <= h
        else:  # behind the camera: the direction of the point on screen is mirrored
            px, py, inside = -clip[0] * 1e6, clip[1] * 1e6, False
        if not inside and not label.keep:
            continue
        text, toward = label.text, (0.0, 0.0)
        if not inside:
            d = np.array([px - w / 2.0, py - h / 2.0])
            n = float(vector_norm(d))
            toward = (float(d[0] / n), float(d[1] / n)) if n > 0 else (1.0, 0.0)
            text = f"{text} {arrow(toward)}"
        tw, th = measure(text)
        gap = max(2.0, th * 0.25)
        x = min(max(px + gap, margin), w - tw - margin)
        y = min(max(py - th / 2.0, margin), h - th - margin)
        y = _free_row(out, x, y, tw, th, h - th - margin)
        out.append(PlacedLabel(text, float(x), float(y), float(tw), float(th), label.color,
                               not inside, toward))
    return out


def _free_row(placed: list[PlacedLabel], x: float, y: float, w: float, h: float,
              lowest: float) -> float:
    """A top edge near ``y`` where a w x h label covers none of ``placed``.

    Two lights at the same edge would print over each other: this one goes below the ones in
    the way, else above them.
    """

    def hits(top: float) -> PlacedLabel | None:
        return next((p for p in placed if x < p.x + p.w and p.x < x + w
                     and top < p.y + p.h and p.y < top + h), None)

    for direction in (1.0, -1.0):
        top = y
        for _k in range(len(placed) + 1):
            other = hits(top)
            if other is None:
                return top
            top = other.y + other.h + 1.0 if direction > 0 else other.y - h - 1.0
            if not 0.0 <= top <= lowest:
                break
    return y


#: Arrows for the eight directions, counter-clockwise from the right (y points down).
ARROWS = "→↗↑↖←↙↓↘"


def arrow(toward: tuple[float, float]) -> str:
    """The arrow character nearest to a direction (x right, y down)."""
    angle = math.atan2(-toward[1], toward[0])
    return ARROWS[round(angle / (math.pi / 4)) % 8]
