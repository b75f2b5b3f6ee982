"""The vectors of a probed point as labelled arrows (slide 11's picture, live).

At the probed point V: N (the normal used), E (towards the eye), and per light L (towards it)
with H (Blinn's half vector) or R (Phong's reflection), and for a spot -S (back along its
axis); arcs between N and L, and between N and H (or R and E), and L and -S, with the angle in
degrees. Everything is plain world-space geometry made from an
:class:`~pv112demo.explain.Explanation` (so the tests check it without a context);
:func:`project` maps it into a view (screen or world camera), where the window draws it over
the view's image (ImGui lines and text), leaving the image itself as the GPU drew it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pv112demo.explain import Explanation
from pv112demo.gpu.views import to_pixels

#: Colours (RGBA) of the vectors: each its own, the same in every view and in the panel.
COLORS = {"N": (1.0, 1.0, 0.2, 1.0), "E": (0.3, 0.9, 1.0, 1.0), "L": (1.0, 0.6, 0.2, 1.0),
          "H": (1.0, 0.4, 1.0, 1.0), "R": (1.0, 0.4, 1.0, 1.0), "S": (0.6, 1.0, 0.6, 1.0)}
#: World-space length of every arrow and radius of every arc.
ARROW_LENGTH = 0.6
ARC_RADIUS = 0.2
ARC_POINTS = 17


@dataclass(frozen=True)
class Arrow:
    """A unit vector drawn from a point.

    Attributes:
        name: "N", "E", "L0", "H0", "R0", "-S0", ...
        start: World-space foot (the probed point).
        vector: The unit vector (as the explanation holds it).
        color: RGBA.
        length: World-space length drawn.
    """

    name: str
    start: np.ndarray
    vector: np.ndarray
    color: tuple[float, float, float, float]
    length: float = ARROW_LENGTH

    @property
    def end(self) -> np.ndarray:
        """The tip."""
        return self.start + self.length * self.vector


@dataclass(frozen=True)
class Angle:
    """The angle between two unit vectors at a point, as an arc and a number of degrees."""

    name: str
    center: np.ndarray
    a: np.ndarray
    b: np.ndarray
    color: tuple[float, float, float, float]
    radius: float = ARC_RADIUS

    @property
    def degrees(self) -> float:
        """acos(a . b) in degrees."""
        return math.degrees(math.acos(max(-1.0, min(1.0, float(self.a @ self.b)))))

    @property
    def label(self) -> str:
        """What is written beside the arc."""
        return f"{self.degrees:.1f}\u00b0"

    def points(self, count: int = ARC_POINTS) -> np.ndarray:
        """(count, 3) the arc from a to b (slerp), at ``radius`` from the centre."""
        omega = math.radians(self.degrees)
        t = np.linspace(0.0, 1.0, count)[:, None]
        if omega < 1e-6:
            dirs = np.repeat(self.a[None], count, axis=0)
        elif math.pi - omega < 1e-6:  # opposite: any half circle; pick one perpendicular
            perp = np.cross(self.a, [1.0, 0.0, 0.0])
            if np.linalg.norm(perp) < 1e-6:
                perp = np.cross(self.a, [0.0, 1.0, 0.0])
            perp /= np.linalg.norm(perp)
            th = t * math.pi
            dirs = np.cos(th) * self.a + np.sin(th) * perp
        else:
            dirs = (np.sin((1 - t) * omega) * self.a + np.sin(t * omega) * self.b) \
                / math.sin(omega)
        return self.center + self.radius * dirs


def _unit(v: np.ndarray) -> np.ndarray | None:
    n = float(np.linalg.norm(v))
    return None if n == 0.0 else np.asarray(v, float) / n


def probe_vectors(ex: Explanation, length: float = ARROW_LENGTH,
                  radius: float = ARC_RADIUS) -> tuple[list[Arrow], list[Angle]]:
    """The arrows and angles of a probed point (none for the background).

    The vectors are the explanation's own (the core's): the arrows' directions are exactly
    N, E, L, H or R and -S, and the angles acos of their dot products. ``length`` and
    ``radius`` (world units) size the arrows and arcs, e.g. to a number of pixels in a view.
    """
    if not ex.hit:
        return [], []
    V = np.asarray(ex.position, float)
    N = np.asarray(ex.normal, float)
    arrows = [Arrow("N", V, N, COLORS["N"], length)]
    angles = []
    E = _unit(ex.E)
    if E is not None:
        arrows.append(Arrow("E", V, E, COLORS["E"], length))
    phong = ex.specular_model == "phong"
    for lx in ex.lights:
        i = lx.index
        L = _unit(lx.L)
        if L is None:  # the light is on the point: no direction
            continue
        arrows.append(Arrow(f"L{i}", V, L, COLORS["L"], length))
        angles.append(Angle(f"N-L{i}", V, N, L, COLORS["L"], radius))
        if phong:
            R = _unit(lx.R)
            if R is not None:
                arrows.append(Arrow(f"R{i}", V, R, COLORS["R"], length))
                if E is not None:
                    angles.append(Angle(f"R{i}-E", V, R, E, COLORS["R"], radius))
        else:
            H = _unit(lx.H)
            if H is not None:
                arrows.append(Arrow(f"H{i}", V, H, COLORS["H"], length))
                angles.append(Angle(f"N-H{i}", V, N, H, COLORS["H"], radius * 0.7))
        if lx.is_spot:
            S = _unit(-np.asarray(lx.spot_axis, float))
            if S is not None:
                arrows.append(Arrow(f"-S{i}", V, S, COLORS["S"], length * 0.8))
                angles.append(Angle(f"L{i}-S{i}", V, L, S, COLORS["S"], radius * 1.3))
    return arrows, angles


@dataclass(frozen=True)
class Overlay:
    """Arrows and arcs in a view's pixels (column, row from the top), ready to draw.

    Attributes:
        segments: (start, end, RGBA) lines: shafts, arrowheads, arcs.
        labels: (position, text, RGBA): each arrow's name at its tip, each angle at its arc.
        point: The probed point's pixel, or None if it is behind the camera.
    """

    segments: list[tuple[np.ndarray, np.ndarray, tuple[float, ...]]]
    labels: list[tuple[np.ndarray, str, tuple[float, ...]]]
    point: np.ndarray | None


def project(arrows: list[Arrow], angles: list[Angle], view: np.ndarray,
            projection: np.ndarray, size: tuple[int, int], head: float = 9.0) -> Overlay:
    """The arrows and arcs as a view with these matrices shows them, in its pixels.

    ``head`` is the arrowheads' length in pixels. Anything behind the camera is left out.
    """
    segments, labels = [], []
    point = None
    for arrow in arrows:
        (p0, p1), front = to_pixels(view, projection, size, np.stack([arrow.start, arrow.end]))
        if not front.all():
            continue
        point = p0
        segments.append((p0, p1, arrow.color))
        d = p1 - p0
        length = float(np.linalg.norm(d))
        if length > 1e-6:
            u = d / length
            side = np.array([-u[1], u[0]])
            h = min(head, 0.4 * length)
            for s in (1.0, -1.0):
                segments.append((p1, p1 - h * u + s * 0.45 * h * side, arrow.color))
            labels.append((p1 + 6.0 * u, arrow.name, arrow.color))
    for angle in angles:
        pts, front = to_pixels(view, projection, size, angle.points())
        if not front.all():
            continue
        segments += [(a, b, angle.color) for a, b in zip(pts[:-1], pts[1:])]
        labels.append((pts[len(pts) // 2], angle.label, angle.color))
    return Overlay(segments, _apart(labels), point)


def _apart(labels: list, line: float = 14.0) -> list:
    """Labels moved down until none sits on another (short arrows end close together)."""
    placed: list = []
    for p, text, color in labels:
        p = np.array(p, float)
        while any(abs(p[1] - q[1]) < line and abs(p[0] - q[0]) < 6.0 * max(len(text), len(t))
                  for q, t, _ in placed):
            p[1] += line
        placed.append((p, text, color))
    return placed
