"""Triangle meshes: the built-in shapes with exact normals, and mesh files read through trimesh.

Every mesh is indexed triangles, counter-clockwise seen from outside, with one unit normal and
(optionally) one RGBA colour per vertex. The built-ins are centred at the origin with largest
extent 2, as the tutors' unitized models are:

========== ============================================================= ================
shape      geometry                                                      extent x, y, z
========== ============================================================= ================
torus      ``glutSolidTorus(0.25, 0.75, sides, rings)``: ring about z    2, 2, 0.5
sphere     radius 1, poles on the y axis, seam at the back (-z)          2, 2, 2
icosphere  radius 1, a vertex at each pole (+-y)                         <= 2, 2, <= 2
cube       side 2, flat faces, no vertex shared between faces            2, 2, 2
plane      2 x 2 in the xy plane (z = 0), normal +z: faces the camera    2, 2, 0
cylinder   radius 1, y in [-1, 1], smooth side, two flat caps            2, 2, 2
cone       base radius 1 at y = -1, apex at y = +1, flat base            2, 2, 2
teapot     Newell's 32 Bezier patches, y up, spout towards +x            2, 0.98, 1.24
soccer     truncated icosahedron on the unit sphere, per-vertex colours  2, 2, ~2
prism      low regular prism, y in [-0.25, 0.25], a corner at +x; caps are  2, 0.5, <= 2
           fans from that corner (average / area / angle differ there)
========== ============================================================= ================

The extents are those of the exact surfaces; a coarse tessellation's vertices lie on the
surface, so e.g. a torus with an odd number of rings does not reach x = -1 (3 rings: -0.5).
The teapot alone is unitized like a file, on its vertices: x spans exactly -1..1 at every
tessellation, and its axis is at x = -0.067 (the spout reaches further than the handle).

Normals: a shape's own are exact (``"analytic"``); ``"average"`` / ``"area"`` / ``"angle"``
are computed with :mod:`pv112demo.normals` on the mesh welded by position, so seams and
split vertices never show (a cube with "average" gets the lecture's rounded corners). A file
keeps its own normals (``"file"``; ``"auto"`` falls back to ``"average"`` when it has none).

Meshes are immutable: the dataclass is frozen and every array is read-only, because
:func:`mesh_for_model` hands the same cached object to every caller. Copy an array to change it.
"""

from __future__ import annotations

from pv112demo.meshes.files import (
    DEFAULT_COLOR,
    MESH_FILE_LIMIT,
    MESH_TRIANGLE_LIMIT,
    SUPPORTED_SUFFIXES,
    load_mesh_file,
)
from pv112demo.meshes.files import _reason as _reason
from pv112demo.meshes.mesh import (
    FILE_NORMALS,
    FILE_UNIT_TOLERANCE,
    SHAPE_NORMALS,
    WELD_QUANTUM,
    Mesh,
    MeshError,
    weld,
    welded_vertex_normal,
    welded_vertex_normals,
)
from pv112demo.meshes.mesh import _unique_rows as _unique_rows
from pv112demo.meshes.model import (
    CACHE_SIZE,
    check_picked_vertex,
    clear_cache,
    mesh_for_model,
    mesh_key,
)
from pv112demo.meshes.shapes import (
    PRISM_HALF_HEIGHT,
    SOCCER_BLACK,
    SOCCER_WHITE,
    TORUS_RING_RADIUS,
    TORUS_TUBE_RADIUS,
    WEIGHTING_VERTEX,
    build_shape,
    teapot_data,
)

__all__ = [
    "CACHE_SIZE", "DEFAULT_COLOR", "FILE_NORMALS", "FILE_UNIT_TOLERANCE", "MESH_FILE_LIMIT",
    "MESH_TRIANGLE_LIMIT", "PRISM_HALF_HEIGHT", "SHAPE_NORMALS", "SOCCER_BLACK", "SOCCER_WHITE",
    "SUPPORTED_SUFFIXES", "TORUS_RING_RADIUS", "TORUS_TUBE_RADIUS", "WEIGHTING_VERTEX",
    "WELD_QUANTUM", "Mesh", "MeshError", "build_shape", "check_picked_vertex", "clear_cache",
    "load_mesh_file", "mesh_for_model", "mesh_key", "teapot_data", "weld",
    "welded_vertex_normal", "welded_vertex_normals",
]
