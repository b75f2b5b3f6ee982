"""Does Gouraud shading miss something? A spot or a highlight that falls between vertices.

Per-vertex (Gouraud) lighting evaluates the equation at the corners of each triangle and mixes
the colours; a spot cone narrower than a triangle, or a highlight sharper than one, lands
between the corners and is lost or smeared into a blob (the 28 x 28 torus of the tutor, a spot
of 10 degrees). This module measures it: it lights every visible triangle's centre and edge
midpoints per fragment (the core, :func:`pv112demo.shading.shade`, with the interpolated
normal, as the Phong shader does) and compares that with Gouraud's mix of the corners there.
Where they differ by more than :data:`THRESHOLD` the window says so in one line and offers
per-fragment shading.

Pure and headless (no GL): the window asks every frame, :class:`GouraudCheck` answers from
the scene version it last checked and checks again only once a change has settled (no new
version for :attr:`GouraudCheck.settle` seconds, no drag going on): a key pressed, a value
typed or a drag costs its frame nothing here, and a burst of them one check at its end.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pv112demo.i18n import N_
from pv112demo.meshes import MeshError, mesh_for_model
from pv112demo.normals import model_transform
from pv112demo.scene import Scene
from pv112demo.shading import shade

#: The difference (0..1, in one colour channel) between per-fragment and Gouraud at a point
#: that a student sees at once: 38 of 255. The tutors' scenes stay below 0.06; the coarse
#: spot-lit sphere (assets/scenes/spot_sphere.toml), which misses its cone's edge, reaches 0.18.
THRESHOLD = 0.15
#: The most triangles sampled (a large mesh is sampled evenly): a few milliseconds.
MAX_TRIANGLES = 8000
#: Barycentric weights of the points sampled in each triangle: its centre and edge midpoints.
SAMPLES = np.array([[1 / 3, 1 / 3, 1 / 3], [0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5]])

TEXTS = {
    "spot": N_("Gouraud lights only the vertices: the spot falls between them and is lost "
               "or blurred. Per-fragment shading draws it."),
    "highlight": N_("Gouraud lights only the vertices: the highlight falls between them and "
                    "is lost or blurred. Per-fragment shading draws it."),
}


#: The same, short: the line over the screen view (the whole text when the mouse is on it).
SHORT = {"spot": N_("Gouraud: the spot falls between the vertices"),
         "highlight": N_("Gouraud: the highlight falls between the vertices")}


@dataclass(frozen=True)
class Miss:
    """What Gouraud shading misses in a scene.

    Attributes:
        kind: "spot" or "highlight".
        difference: The largest difference between per-fragment and Gouraud, 0..1.
        point: Where (world space).
    """

    kind: str
    difference: float
    point: tuple[float, float, float]

    @property
    def text(self) -> str:
        """The hint (English; translated where shown)."""
        return TEXTS[self.kind]

    @property
    def short(self) -> str:
        """The hint in a few words (English; translated where shown)."""
        return SHORT[self.kind]


def missed(scene: Scene) -> Miss | None:
    """What per-vertex lighting misses in ``scene`` (Gouraud mode only), or None.

    A model that cannot be built misses nothing here (the window says why elsewhere).
    """
    if scene.shading.mode != "gouraud" or not scene.enabled_lights():
        return None
    try:
        mesh = mesh_for_model(scene.model, "gouraud")
    except MeshError:
        return None
    faces = mesh.faces.astype(np.int64)
    if len(faces) > MAX_TRIANGLES:
        faces = faces[:: len(faces) // MAX_TRIANGLES + 1]
    # only the vertices of the triangles sampled, renumbered
    used, faces = np.unique(faces, return_inverse=True)
    faces = faces.reshape(-1, 3)
    m, nm = model_transform(scene.model)
    positions = mesh.vertices[used] @ m[:3, :3].T + m[:3, 3]
    normals = mesh.normals[used] @ nm.T
    colors = mesh.colors[used] if mesh.colors is not None and scene.model.vertex_colors \
        else None
    p = positions[faces]                                     # (F, 3, 3)
    eye = np.asarray(scene.camera.eye, float)
    facing = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    visible = np.einsum("ij,ij->i", facing, eye - p.mean(axis=1)) > 0.0
    if not (visible.any() or scene.light_model.two_side):
        return None
    if not scene.light_model.two_side:
        faces, p = faces[visible], p[visible]
    with np.errstate(under="ignore", over="ignore", invalid="ignore"):
        lit = shade(scene, positions, normals, None, colors)
        vertex_color = np.clip(lit.color[:, :3], 0.0, 1.0)
        # every sample point of every triangle: per fragment and as Gouraud mixes it
        points = np.einsum("sk,fkc->fsc", SAMPLES, p).reshape(-1, 3)
        sample_normals = np.einsum("sk,fkc->fsc", SAMPLES, normals[faces]).reshape(-1, 3)
        sample_colors = None if colors is None else \
            np.einsum("sk,fkc->fsc", SAMPLES, colors[faces]).reshape(-1, 4)
        fragment = shade(scene, points, sample_normals, None, sample_colors)
        gouraud = np.einsum("sk,fkc->fsc", SAMPLES, vertex_color[faces]).reshape(-1, 3)
    difference = np.abs(np.clip(fragment.color[:, :3], 0.0, 1.0) - gouraud).max(axis=1)
    difference = np.nan_to_num(difference, nan=0.0)
    worst = int(np.argmax(difference))
    if difference[worst] <= THRESHOLD:
        return None
    # a spot, if a spot light's factor there is what Gouraud's mix gets wrong
    spot_error = 0.0
    for i, light in scene.enabled_lights():
        if light.is_spot:
            mixed = np.einsum("sk,fk->fs", SAMPLES, lit.spot[i][faces]).reshape(-1)
            spot_error = max(spot_error, abs(float(fragment.spot[i][worst]) - float(mixed[worst])))
    kind = "spot" if spot_error > THRESHOLD else "highlight"
    return Miss(kind, float(difference[worst]), tuple(float(c) for c in points[worst]))


class GouraudCheck:
    """:func:`missed` once a change has settled (the window asks every frame).

    While the scene keeps changing (a drag, keys pressed one after another) the answer of
    before stays; :meth:`due_in` says when the window should draw a frame to check again.
    A scene that cannot miss anything (not Gouraud, no light) is answered at once.

    Attributes:
        settle: Seconds without a new version before the check runs.
        checks: How many times :func:`missed` ran (tests, the benchmark).
    """

    settle = 0.25

    def __init__(self, clock: Callable[[], float] = time.monotonic) -> None:
        self.clock = clock
        self.checks = 0
        self._version: int | None = None   # the version the answer is of
        self._miss: Miss | None = None
        self._seen: int | None = None      # the newest version asked about, since when
        self._since = 0.0
        self._asked = False

    def check(self, scene: Scene, version: int, busy: bool = False) -> Miss | None:
        """What Gouraud misses, as of the last settled version (``busy``: a drag is going on)."""
        self._asked = True
        if version == self._version:
            return self._miss
        if scene.shading.mode != "gouraud" or not scene.enabled_lights():
            self._version, self._seen, self._miss = version, version, None  # nothing to miss
            return None
        now = self.clock()
        if version != self._seen:
            self._seen, self._since = version, now
        if not busy and now - self._since >= self.settle:
            self._version, self._miss = version, missed(scene)
            self.checks += 1
        return self._miss

    @property
    def answer(self) -> Miss | None:
        """The answer as it stands (of the last version checked)."""
        return self._miss

    def begin_frame(self) -> None:
        """A frame starts: :meth:`due_in` counts only if this frame asks again."""
        self._asked = False

    def due_in(self) -> float | None:
        """Seconds until a changed scene is checked (None: nothing waits, or nobody asks)."""
        if not self._asked or self._seen is None or self._seen == self._version:
            return None
        return max(0.0, self.settle - (self.clock() - self._since))
