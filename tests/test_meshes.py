"""Built-in shapes (exact geometry and normals) and mesh files (loading, normals, errors)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
import trimesh
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from pv112demo import meshes as mh
from pv112demo.normals import face_normals
from pv112demo.scene import SHAPES, Model


@pytest.fixture(autouse=True)
def _raise_on_float_errors():
    old = np.seterr(all="raise")
    yield
    np.seterr(**old)


@pytest.fixture(autouse=True)
def _fresh_cache():
    mh.clear_cache()
    yield
    mh.clear_cache()


# --------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------


def check_mesh(m: mh.Mesh, winding_fraction: float = 1.0, unit: float = 1e-12) -> None:
    """The invariants every mesh keeps (a file's own normals are unit to ``unit``)."""
    assert m.vertices.dtype == np.float64 and m.vertices.shape[1] == 3
    assert m.faces.dtype in (np.int32, np.int64) and m.faces.shape[1] == 3
    assert m.normals.shape == m.vertices.shape
    assert np.isfinite(m.vertices).all() and np.isfinite(m.normals).all()
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=unit)
    assert m.faces.min() >= 0 and m.faces.max() < len(m.vertices)
    assert len(np.unique(m.faces)) == len(m.vertices), "unused vertices"
    if m.colors is not None:
        assert m.colors.shape == (len(m.vertices), 4)
        assert (m.colors >= 0).all() and (m.colors <= 1).all()
    # Counter-clockwise from outside: the winding's normal agrees with the vertex normals.
    fn, valid = face_normals(m.vertices, m.faces)
    assert valid.all(), f"{(~valid).sum()} degenerate triangles"
    agree = np.einsum("ij,ij->i", fn, m.normals[m.faces].mean(axis=1)) > 0
    assert agree.mean() >= winding_fraction, f"{(~agree).sum()} faces wound against normals"
    assert not m.vertices.flags.writeable and not m.normals.flags.writeable


def welded_faces(m: mh.Mesh) -> tuple[np.ndarray, np.ndarray]:
    u, inv = mh.weld(m.vertices)
    return u, inv[m.faces.astype(np.int64)]


def check_consistent_orientation(m: mh.Mesh) -> None:
    """Welded, no edge is used twice in the same direction (neighbours wind alike)."""
    _, f = welded_faces(m)
    directed = f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    _, count = np.unique(directed, axis=0, return_counts=True)
    assert (count == 1).all()


def signed_volume(m: mh.Mesh) -> float:
    u, f = welded_faces(m)
    t = u[f]
    return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6)


def angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)))


def tessellations(shape: str) -> list[tuple[int, ...]]:
    info = SHAPES[shape]
    # Maximum-ish: up to the real maximum where that is cheap.
    big = {"torus": (64, 96), "sphere": (96, 48), "icosphere": (5,), "cube": (24,),
           "plane": (64, 48), "cylinder": (96, 12), "cone": (96, 12), "teapot": (24,),
           "soccer": (4,), "prism": (64,)}[shape]
    return [info.default, info.low, big]


ALL = [(s, t) for s in SHAPES for t in tessellations(s)]


# --------------------------------------------------------------------------------------------
# Every shape
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("shape", "tess"), ALL)
def test_shape_invariants(shape, tess):
    m = mh.build_shape(shape, tess)
    # A teapot patch as a single quad is too coarse for its corner normals: the rim's lip and
    # the handle's bends turn further than the chords. From 3 divisions on, all agree.
    # At 1 division the handle's patches are flat quads in one plane, folded onto each other.
    coarse_teapot = (shape, tess) == ("teapot", (1,))
    check_mesh(m, 0.65 if coarse_teapot else 1.0)
    if not coarse_teapot:
        check_consistent_orientation(m)
    assert m.name == shape
    # The exact surfaces fit in [-1, 1]^3; vertices lie on them.
    assert np.abs(m.vertices).max() <= 1.0 + 1e-12


@pytest.mark.parametrize("shape", list(SHAPES))
def test_default_extent_and_centre(shape):
    m = mh.build_shape(shape)
    lo, hi = m.bounds
    assert (hi - lo).max() == pytest.approx(2.0, abs=1e-12)
    np.testing.assert_allclose((lo + hi) / 2, 0.0, atol=1e-12)


@pytest.mark.parametrize(("shape", "extent"), [
    ("torus", (2, 2, 0.5)), ("sphere", (2, 2, 2)), ("cube", (2, 2, 2)), ("plane", (2, 2, 0)),
    ("cylinder", (2, 2, 2)), ("cone", (2, 2, 2)), ("soccer", (2, 2, 2)), ("prism", (2, 0.5, 2)),
])
def test_default_extents(shape, extent):
    lo, hi = mh.build_shape(shape).bounds
    np.testing.assert_allclose(hi - lo, extent, atol=1e-3)


@pytest.mark.parametrize("shape", ["torus", "sphere", "icosphere", "cube", "cylinder", "cone",
                                   "teapot", "soccer", "prism"])
def test_closed_shapes_enclose_positive_volume(shape):
    assert signed_volume(mh.build_shape(shape)) > 0


def test_bad_shape_arguments():
    with pytest.raises(mh.MeshError, match="unknown shape 'donut'"):
        mh.build_shape("donut")
    with pytest.raises(mh.MeshError, match=r"torus: tessellation \[2, 28\] does not fit "
                                          r"\(sides 3..1024, rings 3..1024\)"):
        mh.build_shape("torus", (2, 28))
    with pytest.raises(mh.MeshError, match="does not fit"):
        mh.build_shape("icosphere", (8,))
    with pytest.raises(mh.MeshError, match="does not fit"):
        mh.build_shape("sphere", (32,))


# Analytic normals against the lecture's average on a fine tessellation, away from creases.
def _creases(shape: str, m: mh.Mesh) -> np.ndarray:
    v = m.vertices
    if shape == "cube":
        return (np.abs(v) > 1 - 1e-12).sum(axis=1) >= 2
    if shape == "cylinder":
        return np.abs(np.abs(v[:, 1]) - 1) < 1e-12
    if shape == "cone":
        return (v[:, 1] > 1 - 1e-12) | (v[:, 1] < -1 + 1e-12)
    return np.zeros(len(v), dtype=bool)


@pytest.mark.parametrize(("shape", "tess", "limit", "fraction"), [
    ("torus", (64, 64), 1.0, 1.0), ("sphere", (64, 32), 1.0, 1.0), ("icosphere", (4,), 1.0, 1.0),
    ("cube", (8,), 1e-9, 1.0), ("plane", (8, 8), 1e-9, 1.0), ("cylinder", (64, 4), 1e-6, 1.0),
    ("cone", (64, 4), 1.0, 1.0), ("soccer", (3,), 2.0, 1.0), ("teapot", (16,), 5.0, 0.97),
])
def test_analytic_normals_agree_with_average(shape, tess, limit, fraction):
    m = mh.build_shape(shape, tess)
    avg = mh.welded_vertex_normals(m.vertices, m.faces, "average")
    keep = ~_creases(shape, m)
    angles = angle_deg(m.normals[keep], avg[keep])
    assert (angles < limit).mean() >= fraction, np.sort(angles)[-5:]


# --------------------------------------------------------------------------------------------
# Shape by shape
# --------------------------------------------------------------------------------------------


def test_torus_is_gluts():
    m = mh.build_shape("torus")
    assert m.triangle_count == 28 * 28 * 2 == 1568
    assert len(m.vertices) == 29 * 29  # a UV grid: the seams duplicated
    v = m.vertices
    rho = np.hypot(v[:, 0], v[:, 1])
    np.testing.assert_allclose(np.hypot(rho - 0.75, v[:, 2]), 0.25, atol=1e-15)
    # The normal points from the ring circle to the vertex.
    ring = np.stack([v[:, 0] / rho * 0.75, v[:, 1] / rho * 0.75, np.zeros(len(v))], -1)
    np.testing.assert_allclose(m.normals, (v - ring) / 0.25, atol=1e-14)
    # glutSolidTorus's vertex set: ring angle 2 pi j / rings, side angle 2 pi i / sides.
    psi, phi = np.meshgrid(2 * np.pi * np.arange(28) / 28, 2 * np.pi * np.arange(28) / 28)
    glut = np.stack([np.cos(psi) * (0.75 + 0.25 * np.cos(phi)),
                     np.sin(psi) * (0.75 + 0.25 * np.cos(phi)), 0.25 * np.sin(phi)], -1)
    ours = {tuple(np.round(p, 12)) for p in v}
    assert {tuple(np.round(p, 12)) for p in glut.reshape(-1, 3)} == ours


def test_a_fine_torus_builds():
    # How fast is the benchmark's to say (a timed assertion flakes on a loaded machine).
    m = mh.build_shape("torus", (512, 512))
    assert m.triangle_count == 512 * 512 * 2


def test_torus_average_normals_have_no_seam():
    m = mesh_for("torus", normals="average")
    u, inv = mh.weld(m.vertices)
    assert len(u) == 28 * 28
    # Every copy of a position (the seams) has exactly the same normal.
    first = np.zeros(len(u), dtype=np.int64)
    first[inv[::-1]] = np.arange(len(inv))[::-1]
    np.testing.assert_array_equal(m.normals, m.normals[first[inv]])


def test_sphere_poles_and_normals():
    m = mh.build_shape("sphere", (32, 16))
    np.testing.assert_allclose(np.linalg.norm(m.vertices, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(m.normals, m.vertices, atol=1e-15)
    assert m.triangle_count == 32 * 16 * 2 - 2 * 32  # the pole rows are triangles, not quads
    assert m.vertices[:, 1].max() == 1.0 and m.vertices[:, 1].min() == -1.0


def test_icosphere_levels():
    base = mh.build_shape("icosphere", (0,))
    assert (len(base.vertices), base.triangle_count) == (12, 20)
    f = base.faces
    e = np.unique(np.sort(f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)
    assert len(e) == 30
    lengths = np.linalg.norm(base.vertices[e[:, 0]] - base.vertices[e[:, 1]], axis=1)
    np.testing.assert_allclose(lengths, lengths[0], rtol=1e-12)  # regular
    m = mh.build_shape("icosphere", (3,))
    assert (len(m.vertices), m.triangle_count) == (642, 1280)
    np.testing.assert_allclose(np.linalg.norm(m.vertices, axis=1), 1.0, atol=1e-15)
    assert m.vertices[:, 1].max() == 1.0 and m.vertices[:, 1].min() == -1.0


def test_icosphere_maximum():
    m = mh.build_shape("icosphere", (7,))
    assert m.triangle_count == 20 * 4**7
    assert len(m.vertices) == 10 * 4**7 + 2


def test_cube_faces_are_flat_and_separate():
    m = mh.build_shape("cube", (3,))
    assert len(m.vertices) == 6 * 16 and m.triangle_count == 6 * 9 * 2
    # Each vertex lies on the face its normal names.
    np.testing.assert_array_equal(np.einsum("ij,ij->i", m.vertices, m.normals), 1.0)
    assert {tuple(n) for n in m.normals} == {
        (1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0),
        (0.0, 0.0, 1.0), (0.0, 0.0, -1.0)}


def test_cube_average_rounds_the_corners():
    m = mesh_for("cube", normals="average")
    corner = np.all(m.vertices == 1.0, axis=1)
    assert corner.sum() == 3
    np.testing.assert_allclose(m.normals[corner], np.full((3, 3), 1 / np.sqrt(3)), atol=1e-15)


def test_plane_faces_the_camera():
    m = mh.build_shape("plane", (4, 2))
    assert len(m.vertices) == 15 and m.triangle_count == 16
    assert (m.vertices[:, 2] == 0).all()
    np.testing.assert_array_equal(m.normals, np.tile([0.0, 0.0, 1.0], (15, 1)))
    fn, _ = face_normals(m.vertices, m.faces)
    np.testing.assert_allclose(fn, np.tile([0.0, 0.0, 1.0], (16, 1)))


def test_cylinder_side_and_caps():
    m = mh.build_shape("cylinder", (32, 3))
    v, n = m.vertices, m.normals
    side = np.abs(n[:, 1]) < 0.5
    np.testing.assert_allclose(np.hypot(v[side, 0], v[side, 2]), 1.0, atol=1e-15)
    np.testing.assert_allclose(n[side], v[side] * [1, 0, 1], atol=1e-15)
    cap = ~side
    np.testing.assert_array_equal(np.abs(v[cap, 1]), 1.0)
    np.testing.assert_array_equal(n[cap, 1], v[cap, 1])
    assert m.triangle_count == 32 * 3 * 2 + 2 * 32


def test_cone_normals_and_apex():
    m = mh.build_shape("cone", (16, 2))
    v, n = m.vertices, m.normals
    side = n[:, 1] > 0
    # Side normal: radial * 2/sqrt5 + y * 1/sqrt5, the same at every height.
    np.testing.assert_allclose(n[side, 1], 1 / np.sqrt(5), atol=1e-15)
    apex = v[:, 1] == 1.0
    assert apex.sum() == 16  # one apex vertex per slice
    radial = v[side & ~apex] * [1, 0, 1]
    radial /= np.linalg.norm(radial, axis=1, keepdims=True)
    np.testing.assert_allclose(n[side & ~apex] * [1, 0, 1], radial * 2 / np.sqrt(5), atol=1e-15)
    # Each apex normal is its slice's middle direction: angles differ by 360/16 degrees.
    a = np.sort(np.degrees(np.arctan2(n[apex, 0], n[apex, 2])) % 360)
    np.testing.assert_allclose(np.diff(a), 22.5, atol=1e-9)
    base = n[:, 1] == -1.0
    np.testing.assert_array_equal(v[base, 1], -1.0)
    # Vertices on the side lie on the cone r = (1 - y) / 2.
    r = np.hypot(v[side, 0], v[side, 2])
    np.testing.assert_allclose(r, (1 - v[side, 1]) / 2, atol=1e-15)


def test_teapot_data():
    points, patches = mh.teapot_data()
    assert points.shape == (306, 3) and patches.shape == (32, 16)
    assert patches.min() == 0 and patches.max() == 305
    # The classic data leaves four lid points unused.
    assert sorted(set(range(306)) - set(patches.ravel().tolist())) == [204, 205, 215, 222]
    # A typo would break the symmetry: mirrored in y everywhere, in x for body, lid, bottom.
    key = {tuple(p) for p in points}
    assert all((x, -y, z) in key for x, y, z in points)
    round_parts = np.unique(patches[list(range(12)) + list(range(20, 32))])
    assert all((-points[i, 0], points[i, 1], points[i, 2]) in key for i in round_parts)
    # Bottom included: four patches with a collapsed row at the origin.
    assert (patches[28:, :4] == 269).all() and (points[269] == 0).all()


@pytest.mark.parametrize("divisions", [2, 8, 64])
def test_teapot_geometry(divisions):
    m = mh.build_shape("teapot", (divisions,))
    check_mesh(m, 0.99 if divisions == 2 else 1.0)  # 2: the spout's tip is still coarse
    g = divisions + 1
    # 32 patches; the 8 patches with a collapsed edge lose one triangle per quad along it.
    assert m.triangle_count == 32 * divisions**2 * 2 - 8 * divisions
    # Each collapsed edge keeps one vertex copy per quad along it (one copy unused).
    assert len(m.vertices) == 32 * g * g - 8
    lo, hi = m.bounds
    # The surface spans x -3..3.434 (handle to spout tip), y -2..2, z 0..3.15 (z up): scaled
    # by 2 / 6.434 and turned y up.
    assert hi[0] - lo[0] == pytest.approx(2.0)
    assert hi[1] - lo[1] == pytest.approx(2 * 3.15 / 6.43407511, abs=0.005)
    assert hi[2] - lo[2] == pytest.approx(2 * 4.0 / 6.43407511, abs=0.005)
    # Outwards: positive volume. The knob's top and the bottom's centre (collapsed patch
    # edges, the only points that high and that low) have the pot's axis as normal.
    assert signed_volume(m) > 0
    top = m.vertices[:, 1] == hi[1]
    bottom = m.vertices[:, 1] == lo[1]
    assert top.sum() == 4 * divisions and bottom.sum() == 4 * divisions
    assert np.ptp(m.vertices[top | bottom][:, [0, 2]], axis=0).max() < 1e-12  # one axis
    np.testing.assert_array_equal(m.normals[top], np.tile([0.0, 1.0, 0.0], (top.sum(), 1)))
    np.testing.assert_array_equal(m.normals[bottom], np.tile([0.0, -1.0, 0.0], (bottom.sum(), 1)))
    # Spout towards +x: the tip is at the largest x and above the body.
    assert m.vertices[np.argmax(m.vertices[:, 0]), 1] > 0


def test_teapot_is_closed_but_for_its_openings():
    m = mh.build_shape("teapot", (8,))
    _, f = welded_faces(m)
    e = np.sort(f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, count = np.unique(e, axis=0, return_counts=True)
    assert count.max() == 2  # manifold
    # Open only where Newell left it open: the spout's two ends, the handle's two ends and the
    # gap between lid and rim; a wrong index in the patch table would open a seam.
    assert (count == 1).sum() == 8 * 16
    c = m.vertices.mean(axis=0)
    outward = np.einsum("ij,ij->i", m.normals, m.vertices - c) > 0
    assert outward.mean() > 0.75  # the handle's inside faces the body


def test_soccer_ball():
    m = mh.build_shape("soccer")
    np.testing.assert_allclose(np.linalg.norm(m.vertices, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(m.normals, m.vertices, atol=1e-15)
    black = np.all(m.colors == mh.SOCCER_BLACK, axis=1)
    white = np.all(m.colors == mh.SOCCER_WHITE, axis=1)
    assert (black | white).all()
    # Regions: faces sharing vertex indices. Borders are duplicated, so each of the 32 faces
    # of the truncated icosahedron is its own component.
    f = m.faces.astype(np.int64)
    rows = np.repeat(f[:, 0], 2)
    cols = f[:, 1:].ravel()
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(m.vertices),) * 2)
    count, label = connected_components(graph, directed=False)
    assert count == 32
    region_black = np.array([black[label == k].all() for k in range(count)])
    assert all(black[label == k].all() or white[label == k].all() for k in range(count))
    assert region_black.sum() == 12 and (~region_black).sum() == 20
    # Area: spherical pentagons cover about 28% of the ball (flat polyhedron: 28.4%).
    tri = m.vertices[f]
    area = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    black_faces = black[f[:, 0]]
    assert 0.26 < area[black_faces].sum() / area.sum() < 0.31
    # Every border point exists in both colours: crisp, and no cracks.
    u, inv = mh.weld(m.vertices)
    both = np.zeros((len(u), 2), dtype=bool)
    both[inv[black], 0] = True
    both[inv[white], 1] = True
    assert both.all(axis=1).sum() > 0
    # ... at bit-equal positions: no cracks, however small.
    assert len(np.unique(m.vertices, axis=0)) == len(u)


def test_soccer_levels():
    assert mh.build_shape("soccer", (0,)).triangle_count == 12 * 5 + 20 * 6
    assert mh.build_shape("soccer", (2,)).triangle_count == 180 * 16


# --------------------------------------------------------------------------------------------
# Mesh
# --------------------------------------------------------------------------------------------


def test_unindexed_is_flat():
    m = mh.build_shape("icosphere", (1,))
    flat = m.unindexed()
    assert len(flat.vertices) == 3 * m.triangle_count
    np.testing.assert_array_equal(flat.faces.ravel(), np.arange(3 * m.triangle_count))
    fn, _ = face_normals(m.vertices, m.faces)
    np.testing.assert_array_equal(flat.normals[0::3], fn)
    np.testing.assert_array_equal(flat.normals[1::3], fn)
    check_mesh(flat)


def test_unindexed_keeps_colors_and_degenerate_normals():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0.0]])
    n = np.tile([0.0, 0.0, 1.0], (4, 1))
    c = np.tile([0.5, 0.5, 0.5, 1.0], (4, 1))
    m = mh.Mesh(v, [[0, 1, 2], [0, 1, 3]], n, c, "x")  # the second is degenerate
    flat = m.unindexed()
    np.testing.assert_array_equal(flat.normals, np.tile([0.0, 0.0, 1.0], (6, 1)))
    assert flat.colors.shape == (6, 4)


def test_mesh_is_immutable():
    m = mh.build_shape("cube")
    with pytest.raises(ValueError):
        m.vertices[0, 0] = 5.0
    with pytest.raises(AttributeError):
        m.name = "x"  # type: ignore[misc]
    mine = np.zeros((3, 3))
    mh.Mesh(mine, [[0, 1, 2]], np.tile([0.0, 0.0, 1.0], (3, 1)))
    mine[0, 0] = 1.0  # the caller's own array stays writable


def test_mesh_rejects_bad_indices():
    with pytest.raises(mh.MeshError, match="face index out of range"):
        mh.Mesh(np.zeros((3, 3)), [[0, 1, 3]], np.zeros((3, 3)), name="m")


# --------------------------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------------------------

TETRA_V = np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0], [0.0, 0.0, 4.0]])
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
# Unit to the last bit or two: kept bit-equal, not renormalized.
#: Smooth normals on a tetrahedron are too coarse for its slanted face: one face of four
#: is wound against the mean of its corners' averaged normals.
TETRA_SMOOTH = 0.75
TETRA_N = np.array([[-0.48, -0.6, -0.64], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


def write_obj(path: Path, normals: bool = True, order: list[int] | None = None) -> Path:
    lines = [f"v {x} {y} {z}" for x, y, z in TETRA_V]
    if normals:
        lines += [f"vn {x} {y} {z}" for x, y, z in TETRA_N]
    for a, b, c in TETRA_F[order] if order is not None else TETRA_F:
        if normals:
            lines.append(f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}")
        else:
            lines.append(f"f {a + 1} {b + 1} {c + 1}")
    path.write_text("\n".join(lines) + "\n")
    return path


def unitized(v: np.ndarray) -> np.ndarray:
    lo, hi = v.min(axis=0), v.max(axis=0)
    return (v - (lo + hi) / 2) * (2 / (hi - lo).max())


def test_obj_with_normals_keeps_them_exactly(tmp_path):
    path = write_obj(tmp_path / "tetra.obj", order=[3, 1, 0, 2])
    for mode in ("file", "auto"):
        m = mh.load_mesh_file(path, mode)
        np.testing.assert_array_equal(m.normals, TETRA_N)
        np.testing.assert_allclose(m.vertices, unitized(TETRA_V), atol=1e-15)
        np.testing.assert_array_equal(m.faces, TETRA_F[[3, 1, 0, 2]])
        assert m.name == "tetra.obj" and m.colors is None
        check_mesh(m)
    avg = mh.load_mesh_file(path, "average")
    assert not np.allclose(avg.normals, TETRA_N)


def test_obj_without_normals(tmp_path):
    path = write_obj(tmp_path / "plain.obj", normals=False)
    with pytest.raises(mh.MeshError, match=r"plain\.obj: has no vertex normals"):
        mh.load_mesh_file(path, "file")
    m = mh.load_mesh_file(path, "auto")
    check_mesh(m, TETRA_SMOOTH)
    np.testing.assert_allclose(
        m.normals, mh.welded_vertex_normals(m.vertices, m.faces, "average"), atol=0)
    # The corner at the origin: the average of the three axis-aligned faces' normals.
    np.testing.assert_allclose(m.normals[0], -np.ones(3) / np.sqrt(3), atol=1e-15)
    for mode in ("area", "angle"):
        check_mesh(mh.load_mesh_file(path, mode), TETRA_SMOOTH)


def test_obj_quads_are_triangulated(tmp_path):
    path = tmp_path / "quad.obj"
    path.write_text("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n")
    m = mh.load_mesh_file(path)
    assert m.triangle_count == 2
    np.testing.assert_allclose(m.bounds, [[-1, -0.5, 0], [1, 0.5, 0]])
    np.testing.assert_allclose(m.normals, np.tile([0.0, 0.0, 1.0], (4, 1)))


def test_obj_split_normals_weld_for_average(tmp_path):
    # A cube with one normal per face (24 vertices): "file" is flat, "average" rounds it.
    box = trimesh.creation.box(extents=(2, 2, 2))
    flat = trimesh.Trimesh(box.vertices[box.faces].reshape(-1, 3),
                           np.arange(36).reshape(-1, 3), process=False,
                           vertex_normals=np.repeat(box.face_normals, 3, axis=0))
    path = tmp_path / "flat_cube.obj"
    flat.export(path)
    f = mh.load_mesh_file(path, "file")
    check_mesh(f, unit=mh.FILE_UNIT_TOLERANCE)
    fn, _ = face_normals(f.vertices, f.faces)
    np.testing.assert_allclose(f.normals[f.faces[:, 0]], fn, atol=1e-7)
    # Welded, the corners are shared: "angle" gives each face's 90 degrees the same weight.
    a = mh.load_mesh_file(path, "angle")
    corner = np.all(np.abs(a.vertices) > 1 - 1e-9, axis=1)
    assert corner.all()
    np.testing.assert_allclose(np.abs(a.normals), 1 / np.sqrt(3), atol=1e-7)
    np.testing.assert_allclose(a.normals, a.vertices / np.sqrt(3), atol=1e-7)


def test_obj_material_color(tmp_path):
    (tmp_path / "red.mtl").write_text("newmtl red\nKd 1.0 0.0 0.0\n")
    path = tmp_path / "red.obj"
    path.write_text("mtllib red.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n")
    m = mh.load_mesh_file(path)
    np.testing.assert_array_equal(m.colors, np.tile([1.0, 0.0, 0.0, 1.0], (3, 1)))
    # UVs but no material: trimesh's stand-in material is not a colour from the file.
    path = tmp_path / "uv.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    assert mh.load_mesh_file(path).colors is None


def test_ply_vertex_colors_and_normals(tmp_path):
    ico = trimesh.creation.icosphere(1)
    colors = np.random.default_rng(1).integers(0, 256, (len(ico.vertices), 4), dtype=np.uint8)
    colors[:, 3] = 255
    mesh = trimesh.Trimesh(ico.vertices, ico.faces, process=False, vertex_colors=colors,
                           vertex_normals=ico.vertex_normals)
    path = tmp_path / "ball.ply"
    mesh.export(path)
    m = mh.load_mesh_file(path, "file")
    np.testing.assert_allclose(m.colors, colors / 255.0)
    # Stored as float32: kept exactly, not renormalized in float64.
    np.testing.assert_array_equal(m.normals, ico.vertex_normals.astype(np.float32))
    np.testing.assert_array_equal(m.faces, ico.faces)
    check_mesh(m, unit=mh.FILE_UNIT_TOLERANCE)
    plain = tmp_path / "plain.ply"
    trimesh.Trimesh(ico.vertices, ico.faces, process=False).export(plain)
    with pytest.raises(mh.MeshError, match="has no vertex normals"):
        mh.load_mesh_file(plain, "file")
    assert mh.load_mesh_file(plain).colors is None


def test_ply_face_colors_stay_crisp(tmp_path):
    ico = trimesh.creation.icosphere(0)
    mesh = trimesh.Trimesh(ico.vertices, ico.faces, process=False)
    fc = np.tile([0, 0, 255, 255], (len(ico.faces), 1)).astype(np.uint8)
    fc[::2] = [255, 0, 0, 255]
    mesh.visual.face_colors = fc
    path = tmp_path / "faces.ply"
    mesh.export(path)
    m = mh.load_mesh_file(path)
    assert len(m.vertices) == 3 * len(ico.faces)
    np.testing.assert_array_equal(m.colors[m.faces[:, 0]], fc / 255.0)
    check_mesh(m)  # smooth normals across the split vertices (welded)


def test_stl_and_off(tmp_path):
    ico = trimesh.creation.icosphere(2)
    ico.vertices *= 10.0
    ico.vertices += [5.0, -3.0, 100.0]
    for suffix in (".stl", ".off"):
        path = tmp_path / f"ball{suffix}"
        ico.export(path)
        m = mh.load_mesh_file(path)
        check_mesh(m)
        np.testing.assert_allclose((m.bounds[0] + m.bounds[1]) / 2, 0, atol=1e-6)
        assert (m.bounds[1] - m.bounds[0]).max() == pytest.approx(2.0)
        # Smooth: the STL's per-triangle copies are welded, so normals are ~ the sphere's.
        assert angle_deg(m.normals, m.vertices / np.linalg.norm(m.vertices, axis=1,
                                                                keepdims=True)).max() < 5
        with pytest.raises(mh.MeshError, match=f"ball\\{suffix}: has no vertex normals"):
            mh.load_mesh_file(path, "file")


def test_glb_scene_with_transforms(tmp_path):
    scene = trimesh.Scene()
    box = trimesh.creation.box(extents=(1, 1, 1))
    ball = trimesh.creation.icosphere(1, radius=0.5)
    ball = trimesh.Trimesh(ball.vertices, ball.faces, process=False,
                           vertex_normals=ball.vertex_normals, vertex_colors=[0, 255, 0, 255])
    scene.add_geometry(box, transform=trimesh.transformations.translation_matrix([-2, 0, 0]))
    mirror = np.diag([-1.0, 1.0, 1.0, 1.0])
    mirror[:3, 3] = [2.0, 0.0, 0.0]
    scene.add_geometry(ball, transform=mirror)
    path = tmp_path / "two.glb"
    scene.export(path)
    m = mh.load_mesh_file(path)
    check_mesh(m)
    np.testing.assert_allclose(m.bounds, [[-1, -0.2, -0.2], [1, 0.2, 0.2]], atol=1e-6)
    # The box had no colours: GL's default diffuse; the ball its own green.
    assert m.colors is not None
    left = m.vertices[:, 0] < 0
    np.testing.assert_allclose(m.colors[left], np.tile(mh.DEFAULT_COLOR, (left.sum(), 1)))
    np.testing.assert_allclose(m.colors[~left], np.tile([0, 1, 0, 1.0], ((~left).sum(), 1)))
    # Mirrored, the winding was turned round with it: volumes stay positive.
    assert signed_volume(m) > 0
    # Only the ball has normals: "file" refuses, naming the part count.
    with pytest.raises(mh.MeshError, match=r"two\.glb: has no vertex normals \(in 1 of 2"):
        mh.load_mesh_file(path, "file")


def test_glb_normals_kept(tmp_path):
    ico = trimesh.creation.icosphere(2)
    mesh = trimesh.Trimesh(ico.vertices, ico.faces, process=False,
                           vertex_normals=ico.vertex_normals)
    path = tmp_path / "ball.glb"
    mesh.export(path)
    m = mh.load_mesh_file(path, "file")
    np.testing.assert_array_equal(m.normals, ico.vertex_normals.astype(np.float32))
    np.testing.assert_array_equal(m.faces, ico.faces)
    check_mesh(m, unit=mh.FILE_UNIT_TOLERANCE)


def test_gltf_with_separate_buffer(tmp_path):
    ico = trimesh.creation.icosphere(1)
    files = trimesh.Trimesh(ico.vertices, ico.faces, process=False).export(file_type="gltf")
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    m = mh.load_mesh_file(tmp_path / "model.gltf")
    assert m.triangle_count == 80
    check_mesh(m)


def test_obj_with_two_materials_is_one_mesh(tmp_path):
    (tmp_path / "two.mtl").write_text("newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n")
    path = tmp_path / "two.obj"
    path.write_text("mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 3 0 0\nv 4 0 0\nv 3 1 0\n"
                    "usemtl red\nf 1 2 3\nusemtl blue\nf 4 5 6\n")
    m = mh.load_mesh_file(path)
    assert m.triangle_count == 2
    np.testing.assert_allclose(m.bounds, [[-1, -0.25, 0], [1, 0.25, 0]])
    red = m.vertices[:, 0] < 0
    np.testing.assert_array_equal(m.colors[red], np.tile([1.0, 0, 0, 1], (3, 1)))
    np.testing.assert_array_equal(m.colors[~red], np.tile([0, 0, 1.0, 1], (3, 1)))


def test_zero_normals_in_a_file_are_replaced(tmp_path):
    path = tmp_path / "zero.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 0\nvn 0 0 2\n"
                    "f 1//1 2//2 3//3\n")
    m = mh.load_mesh_file(path, "file")
    np.testing.assert_array_equal(m.normals, np.tile([0.0, 0.0, 1.0], (3, 1)))


def test_huge_and_tiny_coordinates(tmp_path):
    for scale in (1e300, 1e-300):
        path = tmp_path / f"s{scale:g}.obj"
        v = TETRA_V * scale
        path.write_text("".join(f"v {float(x)!r} {float(y)!r} {float(z)!r}\n" for x, y, z in v)
                        + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in TETRA_F))
        m = mh.load_mesh_file(path)
        np.testing.assert_allclose(m.vertices, unitized(TETRA_V), atol=1e-12)
        check_mesh(m, TETRA_SMOOTH)


BAD_FILES = {
    "empty.obj": ("", "empty mesh"),
    "empty.stl": ("", "empty mesh"),
    "empty.ply": ("", "cannot read"),
    "empty.off": ("", "cannot read"),
    "empty.glb": ("", "cannot read"),
    "garbage.glb": (b"\x00\xffnot a glb at all" * 20, "cannot read"),
    "garbage.ply": (b"ply\n\xff\xfe\x00junk", "cannot read"),
    "points.ply": ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
                   r"no triangles \(a point cloud\?\)"),
    "points.obj": ("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no triangles"),
    "lines.obj": ("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n", "no triangles"),
    "nan.obj": ("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", "non-finite vertex coordinates"),
    "inf.obj": ("v 0 0 0\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite vertex coordinates"),
    "point.obj": ("v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n", "all vertices at one point"),
    "origin.obj": ("v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n", "all vertices at one point"),
    "index.obj": ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "cannot read|out of range"),
    "model.fbx": ("whatever", r"unsupported file type '\.fbx' \(supported: \.obj, \.stl, "
                              r"\.ply, \.off, \.glb, \.gltf\)"),
    "noext": ("v 0 0 0\n", "unsupported file type"),
}


@pytest.mark.parametrize("filename", list(BAD_FILES))
def test_bad_files(tmp_path, filename):
    content, message = BAD_FILES[filename]
    path = tmp_path / filename
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    with pytest.raises(mh.MeshError, match=message) as info:
        mh.load_mesh_file(path)
    text = str(info.value)
    assert text.startswith(str(path) + ": ") and "\n" not in text


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(mh.MeshError, match=r"nope\.obj: no such (mesh )?file"):
        mh.load_mesh_file(tmp_path / "nope.obj")
    d = tmp_path / "dir.obj"
    d.mkdir()
    with pytest.raises(mh.MeshError, match=r"dir\.obj: is a directory"):
        mh.load_mesh_file(d)


def test_analytic_is_refused_for_files(tmp_path):
    path = write_obj(tmp_path / "t.obj")
    with pytest.raises(mh.MeshError, match=r"t\.obj: normals = 'analytic' is not allowed"):
        mh.load_mesh_file(path, "analytic")


def test_sample_assets_load():
    models = Path(__file__).resolve().parent.parent / "assets" / "models"
    files = sorted(p for p in models.iterdir() if p.suffix in mh.SUPPORTED_SUFFIXES)
    assert files
    for p in files:
        assert p.stat().st_size < 1_000_000
        check_mesh(mh.load_mesh_file(p), unit=mh.FILE_UNIT_TOLERANCE)
    # The flat cube: its own normals are the 6 face directions; "average" rounds the corners.
    cube = models / "flat_cube.obj"
    assert len({tuple(n) for n in mh.load_mesh_file(cube, "file").normals}) == 6
    smooth = mh.load_mesh_file(cube, "angle")
    np.testing.assert_allclose(smooth.normals, smooth.vertices / np.sqrt(3), atol=1e-15)
    colored = mh.load_mesh_file(models / "tetra_colors.ply")
    assert colored.colors is not None and len(colored.vertices) == 4


# --------------------------------------------------------------------------------------------
# mesh_for_model and the cache
# --------------------------------------------------------------------------------------------


def mesh_for(shape: str, **kw) -> mh.Mesh:
    return mh.mesh_for_model(Model(shape=shape, **kw))


def test_mesh_for_model_shapes():
    default = mh.mesh_for_model(Model())
    assert default.name == "torus" and default.triangle_count == 1568
    assert mesh_for("torus") is default  # cached
    np.testing.assert_array_equal(mesh_for("torus", normals="analytic").normals,
                                  default.normals)
    assert mesh_for("torus", tessellation=(10, 12)).triangle_count == 240
    for mode in ("average", "area", "angle"):
        m = mesh_for("sphere", normals=mode)
        check_mesh(m)
        assert angle_deg(m.normals, m.vertices).max() < 2
    with pytest.raises(mh.MeshError, match="normals = 'file' is not allowed for a built-in"):
        mesh_for("cube", normals="file")


def test_mesh_for_model_soccer_keeps_colors():
    m = mesh_for("soccer", vertex_colors=False)
    assert m.colors is not None  # the renderer's switch, not the mesh's


def test_mesh_for_model_file_reloads_when_edited(tmp_path):
    path = write_obj(tmp_path / "t.obj")
    first = mh.mesh_for_model(Model(path=str(path)))
    assert mh.mesh_for_model(Model(path=str(path))) is first
    write_obj(path, normals=False)
    stamp = path.stat().st_mtime_ns + 10**9
    os.utime(path, ns=(stamp, stamp))
    second = mh.mesh_for_model(Model(path=str(path)))
    assert second is not first
    assert not np.array_equal(second.normals, first.normals)
    with pytest.raises(mh.MeshError, match=r"gone\.obj: no such (mesh )?file"):
        mh.mesh_for_model(Model(path=str(tmp_path / "gone.obj")))
    with pytest.raises(mh.MeshError, match="analytic"):
        mh.mesh_for_model(Model(path=str(path), normals="analytic"))


# --------------------------------------------------------------------------------------------
# The weighting shape: a low prism whose caps are fans from one corner (slide 3, and beyond)
# --------------------------------------------------------------------------------------------

#: Each pair of the three vertex normals at the prism's fan corner (8 sides) differs by more.
WEIGHTINGS_DIFFER_BY_DEG = 15.0


def prism_by_hand(sides: int) -> dict[str, np.ndarray]:
    """The three normals at the fan corner, from the geometry alone.

    The corner (1, h, 0) is in the top cap's n - 2 fan triangles (normal +y; together all of
    the cap's area (n / 2) sin(2 pi / n) and its whole corner angle pi - 2 pi / n) and in both
    triangles of each of its two side quads (normals (cos(pi / n), 0, +-sin(pi / n)); each
    quad's full area 2 sin(pi / n) * 2h and its right angle).
    """
    up = np.array([0.0, 1.0, 0.0])
    a = np.pi / sides
    s1, s2 = np.array([np.cos(a), 0.0, np.sin(a)]), np.array([np.cos(a), 0.0, -np.sin(a)])
    quad_area = 2.0 * np.sin(a) * 2.0 * mh.PRISM_HALF_HEIGHT
    sums = {
        "average": (sides - 2) * up + 2 * s1 + 2 * s2,
        "area": sides / 2 * np.sin(2 * a) * up + quad_area * (s1 + s2),
        "angle": (np.pi - 2 * a) * up + np.pi / 2 * (s1 + s2),
    }
    return {k: v / np.linalg.norm(v) for k, v in sums.items()}


@pytest.mark.parametrize("sides", [3, 5, 8, 12])
def test_prism_corner_normals_agree_with_a_hand_computation(sides):
    m = mh.build_shape("prism", (sides,))
    k = mh.WEIGHTING_VERTEX
    assert m.vertices[k] == pytest.approx([1.0, mh.PRISM_HALF_HEIGHT, 0.0])
    for weighting, expected in prism_by_hand(sides).items():
        got = mh.welded_vertex_normals(m.vertices, m.faces, weighting)[k]
        assert got == pytest.approx(expected, abs=1e-12), weighting
        # every copy of the corner (it has one per face: flat, exact normals) agrees
        same = np.flatnonzero(np.all(np.abs(m.vertices - m.vertices[k]) < 1e-12, axis=1))
        assert len(same) == (sides - 2) + 4  # cap fan + both triangles of two side quads
        n = mh.welded_vertex_normals(m.vertices, m.faces, weighting)[same]
        assert n == pytest.approx(np.tile(expected, (len(same), 1)), abs=1e-12)


def test_prism_weightings_clearly_differ_at_the_fan_corner():
    m = mh.build_shape("prism")
    k = mh.WEIGHTING_VERTEX
    n = {w: mh.welded_vertex_normals(m.vertices, m.faces, w)[k]
         for w in ("average", "area", "angle")}
    pairs = [("average", "area"), ("average", "angle"), ("area", "angle")]
    for a, b in pairs:
        assert angle_deg(n[a][None], n[b][None])[0] > WEIGHTINGS_DIFFER_BY_DEG, (a, b)
    tilt = {w: float(np.degrees(np.arccos(v[1]))) for w, v in n.items()}  # from +y
    assert tilt == pytest.approx({"average": 31.63, "area": 14.04, "angle": 50.93}, abs=0.01)
    # on the built-in shapes the three look the same (why this shape exists): the sphere
    s = mh.build_shape("sphere")
    sn = [mh.welded_vertex_normals(s.vertices, s.faces, w) for w in ("average", "area", "angle")]
    assert angle_deg(sn[0], sn[1]).max() < 3.0 and angle_deg(sn[0], sn[2]).max() < 3.0


def test_prism_analytic_normals_are_its_face_normals():
    m = mh.build_shape("prism")
    fn, valid = face_normals(m.vertices, m.faces)
    assert valid.all()
    assert m.normals == pytest.approx(np.repeat(fn, 3, axis=0))


def test_weld_keeps_positions_1e_5_apart_and_merges_float_noise():
    # A fine scan or a finely tessellated shape has distinct vertices 1e-5 apart in the unit
    # extent: two vertices, their normals not averaged. A difference of 1e-12 is float noise.
    v = np.array([[0.5, 0.5, 0.5], [0.5 + 1e-5, 0.5, 0.5], [0.5, 0.5 + 1e-12, 0.5],
                  [-0.5, 0.25, 1.0]])
    u, inv = mh.weld(v)
    assert len(u) == 3
    assert inv[0] == inv[2] and inv[0] != inv[1]
