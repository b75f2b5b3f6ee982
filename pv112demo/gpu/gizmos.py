"""World-view gizmos as plain geometry: the eye, its frustum, the lights, and labels.

Everything is computed in world space from the scene (so it is tested without a GL context);
:class:`pv112demo.gpu.views.WorldViewRenderer` draws it. What the tutors draw, with their
defect fixed: a light given in eye space is drawn where it really is (mapped through the
inverse view matrix, as the lighting does), not where its numbers would be in world space.

* the eye: red axes (its x, y, z) with yellow labels, a blue arrow to the center with an "e";
* the frustum: translucent blue-grey near plane, solid grey far plane, four green edges;
* each enabled light in its diffuse colour: a point light as a marker and a line from the
  origin; a directional light as a long arrow coming from far away; a spot light as its cone
  at the cutoff angle, with the short axis line from ``pos + spot_direction`` to ``pos``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pv112demo.scene import Camera, Scene
from pv112demo.shading import light_in_world

RED = (1.0, 0.0, 0.0, 1.0)
GREEN = (0.0, 1.0, 0.0, 1.0)
BLUE = (0.0, 0.0, 1.0, 1.0)
YELLOW = (1.0, 1.0, 0.0, 1.0)
NEAR_PLANE = (0.35, 0.4, 0.6, 0.5)
FAR_PLANE = (0.3, 0.3, 0.3, 1.0)

#: Directional lights are drawn from this far away (the tutors: 10x the position).
DIRECTIONAL_DISTANCE = 10.0
#: Positional lights farther than this (w tiny) are drawn at this distance, on their ray.
MAX_DRAW_DISTANCE = 50.0

# A tiny stroke font: each glyph is a list of polylines in a unit box (x right, y up).
_GLYPHS: dict[str, list[list[tuple[float, float]]]] = {
    "x": [[(0, 0), (1, 1)], [(0, 1), (1, 0)]],
    "y": [[(0, 1), (0.5, 0.5)], [(1, 1), (0.5, 0.5), (0.5, 0)]],
    "z": [[(0, 1), (1, 1), (0, 0), (1, 0)]],
    "e": [[(0, 0.5), (1, 0.5), (1, 0.8), (0.75, 1), (0.25, 1), (0, 0.75), (0, 0.25),
           (0.25, 0), (1, 0)]],
    "L": [[(0, 1), (0, 0), (0.8, 0)]],
    "0": [[(0, 0), (1, 0), (1, 1), (0, 1), (0, 0)]],
    "1": [[(0.5, 0), (0.5, 1), (0.25, 0.8)]],
    "2": [[(0, 1), (1, 1), (1, 0.5), (0, 0.5), (0, 0), (1, 0)]],
    "3": [[(0, 1), (1, 1), (1, 0), (0, 0)], [(0.2, 0.5), (1, 0.5)]],
    "4": [[(0, 1), (0, 0.5), (1, 0.5)], [(0.75, 1), (0.75, 0)]],
    "5": [[(1, 1), (0, 1), (0, 0.5), (1, 0.5), (1, 0), (0, 0)]],
    "6": [[(1, 1), (0, 1), (0, 0), (1, 0), (1, 0.5), (0, 0.5)]],
    "7": [[(0, 1), (1, 1), (0.4, 0)]],
}


@dataclass
class Gizmos:
    """Geometry to draw: rows of (x, y, z, r, g, b, a) in world space.

    Attributes:
        lines: Line-segment endpoints (pairs).
        triangles: Opaque triangles.
        translucent: Alpha-blended triangles, drawn last without depth writes.
        markers: World-space anchor of each light (index -> position), for tests and labels.
    """

    lines: list[tuple[float, ...]] = field(default_factory=list)
    triangles: list[tuple[float, ...]] = field(default_factory=list)
    translucent: list[tuple[float, ...]] = field(default_factory=list)
    markers: dict[int, np.ndarray] = field(default_factory=dict)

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


def eye_frame(camera: Camera) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(eye, right s, up u, forward f) of gluLookAt, in world space."""
    eye = np.asarray(camera.eye, dtype=np.float64)
    f = np.asarray(camera.center, dtype=np.float64) - eye
    f /= np.linalg.norm(f)
    s = np.cross(f, np.asarray(camera.up, dtype=np.float64))
    s /= np.linalg.norm(s)
    return eye, s, np.cross(s, f), f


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


def text(g: Gizmos, label: str, anchor: np.ndarray, right: np.ndarray, up: np.ndarray,
         size: float, color) -> None:
    """A label of stroke glyphs facing the viewer (right/up: the viewer's axes)."""
    for k, ch in enumerate(label):
        origin = anchor + right * (k * 1.3 * size)
        for stroke in _GLYPHS.get(ch, []):
            pts = [origin + right * (x * size) + up * (y * size) for x, y in stroke]
            g.polyline(pts, color)


def _light_color(diffuse) -> tuple[float, float, float, float]:
    rgb = tuple(float(c) for c in diffuse[:3])
    # A black light would be invisible on the black background: draw it grey.
    return (*rgb, 1.0) if max(rgb) > 0.05 else (0.5, 0.5, 0.5, 1.0)


def _arrowhead(g: Gizmos, tip: np.ndarray, direction: np.ndarray, size: float, color) -> None:
    d = direction / np.linalg.norm(direction)
    side = np.cross(d, [0.0, 1.0, 0.0])
    if np.linalg.norm(side) < 1e-6:
        side = np.cross(d, [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    other = np.cross(d, side)
    for v in (side, -side, other, -other):
        g.line(tip, tip - d * size + v * size * 0.5, color)


def _spot_cone(g: Gizmos, apex: np.ndarray, axis: np.ndarray, cutoff: float, length: float,
               color) -> None:
    if not np.any(axis):
        return
    a = axis / np.linalg.norm(axis)
    radius = length * math.tan(math.radians(min(cutoff, 85.0)))
    side = np.cross(a, [0.0, 1.0, 0.0])
    if np.linalg.norm(side) < 1e-6:
        side = np.cross(a, [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    other = np.cross(a, side)
    center = apex + a * length
    rim = [center + radius * (math.cos(t) * side + math.sin(t) * other)
           for t in np.linspace(0.0, 2.0 * math.pi, 33)]
    g.polyline(rim, color)
    for p in rim[:-1:4]:
        g.line(apex, p, color)


def light_anchor(light_position: np.ndarray) -> tuple[np.ndarray, bool]:
    """Where a world-space homogeneous light position is drawn, and whether it is positional.

    Positional lights at their point (pulled in to MAX_DRAW_DISTANCE on their ray when w is
    tiny); directional lights DIRECTIONAL_DISTANCE along their direction.
    """
    p = np.asarray(light_position, dtype=np.float64)
    xyz, w = p[:3], p[3]
    length = float(np.linalg.norm(xyz))
    if w == 0.0:
        return (xyz / length * DIRECTIONAL_DISTANCE if length > 0 else np.zeros(3)), False
    if length > MAX_DRAW_DISTANCE * w:
        return xyz / length * MAX_DRAW_DISTANCE, True
    return xyz / w, True


def build_gizmos(scene: Scene, screen_aspect: float, viewer_right: np.ndarray,
                 viewer_up: np.ndarray, label_size: float = 0.12) -> Gizmos:
    """All the world-view gizmos of a scene.

    Args:
        scene: The scene.
        screen_aspect: Width / height of the screen view (the frustum's shape).
        viewer_right: The world-view camera's right axis (labels face it).
        viewer_up: The world-view camera's up axis.
        label_size: Height of a label glyph, in world units.
    """
    g = Gizmos()
    cam = scene.camera
    eye, s, u, f = eye_frame(cam)
    center = np.asarray(cam.center, dtype=np.float64)
    # The eye: its own axes (x = right, y = up, z = backwards, as eye space) and labels.
    axis = 0.3
    for vec, name in ((s, "x"), (u, "y"), (-f, "z")):
        g.line(eye, eye + axis * vec, RED)
        text(g, name, eye + (axis + 0.04) * vec, viewer_right, viewer_up, label_size * 0.6,
             YELLOW)
    # The view direction: a blue arrow as long as eye-to-center, an "e" at its tip.
    g.line(eye, center, BLUE)
    _arrowhead(g, center, center - eye, 0.1, BLUE)
    text(g, "e", center + 0.05 * viewer_right, viewer_right, viewer_up, label_size * 0.6,
         YELLOW)
    # The frustum.
    near, far = frustum_corners(cam, screen_aspect)
    for a, b in zip(near, far):
        g.line(a, b, GREEN)
    g.quad(far, FAR_PLANE)
    g.quad(near, NEAR_PLANE, translucent=True)
    # The lights, where the lighting puts them (eye-space lights mapped to the world).
    origin = np.zeros(3)
    for i, light in scene.enabled_lights():
        lw = light_in_world(light, scene)
        color = _light_color(light.diffuse)
        anchor, positional = light_anchor(lw.position)
        g.markers[i] = anchor
        if positional:
            g.line(origin, anchor, color)
            m = 0.06
            for d in np.eye(3):
                g.line(anchor - m * d, anchor + m * d, color)
            if light.is_spot:
                dist = float(np.linalg.norm(anchor))
                _spot_cone(g, anchor, lw.spot_direction, light.spot_cutoff,
                           min(max(dist, 0.5), 5.0), color)
                g.line(anchor + lw.spot_direction, anchor, color)
        else:
            g.line(anchor, origin, color)
            if np.any(anchor):
                _arrowhead(g, anchor * 0.15, -anchor, 0.15, color)
        label = f"L{i}"
        text(g, label, anchor + 0.08 * viewer_right, viewer_right, viewer_up,
             label_size * 0.6, color)
    return g
