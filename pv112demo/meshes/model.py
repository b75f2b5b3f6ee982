"""The scene's model: the mesh it draws (a built-in shape or a file), cached."""

from __future__ import annotations

import functools

from pv112demo.i18n import N_, _
from pv112demo.meshes.files import load_mesh_file
from pv112demo.meshes.mesh import SHAPE_NORMALS, Mesh, MeshError, welded_vertex_normals
from pv112demo.meshes.shapes import build_shape
from pv112demo.scene import Model
from pv112demo.userfiles import UserFileError, stat_user_file

#: How many meshes :func:`mesh_for_model` keeps (a 512-division cube is ~200 MB).
CACHE_SIZE = 8


@functools.lru_cache(maxsize=CACHE_SIZE)
def _shape_cached(shape: str, tessellation: tuple[int, ...], normals: str) -> Mesh:
    mesh = build_shape(shape, tessellation)
    if normals in ("auto", "analytic"):
        return mesh
    n = welded_vertex_normals(mesh.vertices, mesh.faces, normals)
    return Mesh(mesh.vertices, mesh.faces, n, mesh.colors, mesh.name)


@functools.lru_cache(maxsize=CACHE_SIZE)
def _file_cached(path: str, mtime_ns: int, size: int, normals: str) -> Mesh:
    # mtime and size are part of the key only so that an edited file is read again.
    return load_mesh_file(path, normals)


def mesh_key(model: Model, mode: str = "gouraud") -> tuple:
    """What decides which mesh :func:`mesh_for_model` gives: shape or file, normals, tessellation.

    Equal keys mean the same vertices and triangles: the renderer's buffers and a probed
    triangle's index follow it.
    """
    tess = model.tessellation_or_default(mode) if model.path is None else None
    return (model.shape, model.path, model.normals, tess)


def mesh_for_model(model: Model, mode: str = "gouraud") -> Mesh:
    """The mesh a scene's model draws, with its normals mode applied; cached.

    Shapes: "auto" and "analytic" give the exact normals; "average" / "area" / "angle" are
    computed on the welded mesh. Files: see :func:`load_mesh_file`. The result is shared with
    every other caller asking for the same model (arrays read-only): never mutate it.
    ``model.vertex_colors`` is the renderer's switch; the mesh keeps its colours either way.
    ``mode`` (the shading mode) picks the default tessellation when the model has none.

    Raises:
        MeshError: as :func:`build_shape` and :func:`load_mesh_file`; also "file" normals
            for a built-in shape.
    """
    if model.path is None:
        if model.normals not in SHAPE_NORMALS:
            raise MeshError(_("{shape}: normals = '{normals}' is not allowed for a built-in "
                              "shape (allowed: {allowed})").format(
                shape=model.shape, normals=model.normals, allowed=', '.join(SHAPE_NORMALS)))
        tess = tuple(int(t) for t in model.tessellation_or_default(mode))
        return _shape_cached(model.shape, tess, model.normals)
    try:
        path, st = stat_user_file(model.path, N_("mesh file"))
    except UserFileError as e:
        raise MeshError(str(e)) from None
    return _file_cached(str(path), st.st_mtime_ns, st.st_size, model.normals)


def check_picked_vertex(model: Model, mesh: Mesh, name: str = "scene") -> None:
    """A scene's ``model.picked_vertex`` must name a vertex of its mesh (or be -1).

    Raises:
        MeshError: one line naming the scene, the key, the value and the allowed range.
    """
    k, count = model.picked_vertex, len(mesh.vertices)
    if not -1 <= k < count:
        raise MeshError(_("{name}: model.picked_vertex = {k}: out of range (allowed: -1..{last}: "
                          "this model has {count} vertices; -1: none)").format(
            name=name, k=k, last=count - 1, count=count))


def clear_cache() -> None:
    """Forget every cached mesh (tests; freeing memory)."""
    _shape_cached.cache_clear()
    _file_cached.cache_clear()
