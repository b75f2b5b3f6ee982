"""Mesh files (OBJ, STL, PLY, OFF, GLB, glTF) read through trimesh into one unitized mesh.

Every file is read as a user's file (regular files only, never blocking, within its size
limit), and everything trimesh raises becomes one line naming the file (:class:`MeshError`).
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import os
import struct
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pv112demo import normals as nrm
from pv112demo.i18n import N_, _
from pv112demo.kinds import printable, show
from pv112demo.meshes.gltf import check_gltf, has_scheme, outside_folder
from pv112demo.meshes.mesh import (
    FILE_NORMALS,
    FILE_UNIT_TOLERANCE,
    Mesh,
    MeshError,
    _unitize,
    welded_vertex_normals,
)
from pv112demo.userfiles import (
    UserFileError,
    display_path,
    read_user_file,
    size_text,
    stat_user_file,
    user_path,
)

#: File types :func:`load_mesh_file` reads (through trimesh).
SUPPORTED_SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf")
#: The most triangles a mesh file may have: a 2-million-triangle file loads in seconds and
#: draws interactively on llvmpipe only with per-vertex lighting; far beyond that a file is
#: refused (simplify it first) rather than exhausting memory.
MESH_TRIANGLE_LIMIT = 4_000_000
#: The largest mesh file (or file it refers to, an MTL or a glTF buffer) read: an OBJ of
#: MESH_TRIANGLE_LIMIT triangles is about 250 MB.
MESH_FILE_LIMIT = 512 << 20

#: Colour of the uncoloured parts of a file whose other parts have colours: GL's default
#: diffuse material, so those parts look as they would without GL_COLOR_MATERIAL.
DEFAULT_COLOR = (0.8, 0.8, 0.8, 1.0)


def _reason(e: BaseException, kind: str) -> str:
    """What trimesh's exception means, or its first line where that is clear enough.

    trimesh fails on a damaged file with whatever its parser hit (an IndexError, a failed
    unpack, a missing optional module it would use for some other variant of the format):
    those say nothing about the file, so the message says what they mean.
    """
    text = str(e).strip().splitlines()
    first = text[0] if text and text[0] else type(e).__name__
    if isinstance(e, ImportError) or "No module named" in first:
        return _("not a {kind} file it can read (trimesh wanted an optional module for it: "
                 "{module})").format(kind=kind, module=printable(first, 60))
    if isinstance(e, json.JSONDecodeError):
        return _("not a valid {kind} file (damaged JSON: {what})").format(
            kind=kind, what=printable(first, 80))
    if isinstance(e, (IndexError, struct.error)) or "unpack" in first:
        return _("not a valid {kind} file (truncated or damaged?)").format(kind=kind)
    if isinstance(e, (FileNotFoundError, UserFileError)):
        return _("a file it refers to cannot be read: {what}").format(what=printable(first, 100))
    return printable(first, 120)


def _obj_zero_index_line(data: bytes) -> int | None:
    """The line (1-based) of the first OBJ face using vertex index 0, or None.

    OBJ counts vertices from 1 (negative indices count back from the last): a 0 is an error
    that trimesh silently turns into another face. Vectorized, as a file can have millions
    of faces: a " 0" token followed by a separator, on a line that starts with "f ".
    """
    a = np.frombuffer(data + b"\n", dtype=np.uint8)
    blank = (a == ord(" ")) | (a == ord("\t"))
    after = blank | (a == ord("/")) | (a == ord("\n")) | (a == ord("\r"))
    zeros = np.flatnonzero(blank[:-2] & (a[1:-1] == ord("0")) & after[2:]) + 1
    if not len(zeros):
        return None
    newlines = np.flatnonzero(a == ord("\n"))
    line = np.searchsorted(newlines, zeros)  # newlines before each zero: its line - 1
    starts = np.where(line > 0, newlines[np.maximum(line - 1, 0)] + 1, 0)
    face = (a[starts] == ord("f")) & blank[np.minimum(starts + 1, len(a) - 1)]
    hits = line[face]
    return int(hits[0]) + 1 if len(hits) else None


def _precheck(data: bytes, suffix: str, name: str) -> None:
    """Problems a file's bytes show before trimesh parses them (faster, and clearer)."""
    if not data:
        raise MeshError(_("{name}: empty mesh: cannot read anything from a file of 0 bytes").format(
            name=name))
    if suffix == ".obj":
        line = _obj_zero_index_line(data)
        if line is not None:
            raise MeshError(_("{name}: line {line}: face index 0 (OBJ counts vertices from "
                              "1)").format(name=name, line=line))
    elif suffix == ".stl" and len(data) >= 84 and not (
            data[:5].lower() == b"solid" and b"facet" in data[:4096]):
        count = struct.unpack_from("<I", data, 80)[0]
        if count > MESH_TRIANGLE_LIMIT:
            raise MeshError(_("{name}: {count} triangles; at most {limit} (simplify the mesh "
                              "first)").format(
                name=name, count=count, limit=MESH_TRIANGLE_LIMIT))
        if len(data) < 84 + 50 * count:
            raise MeshError(_("{name}: truncated binary STL: its header says {count} triangles "
                              "({header_size}), the file has {file_size}").format(
                name=name, count=count, header_size=size_text(84 + 50 * count),
                file_size=size_text(len(data))))
    elif suffix == ".glb" and len(data) < 20:
        raise MeshError(_("{name}: not a valid GLB file ({size} bytes; truncated?)").format(
            name=name, size=len(data)))


def _material_color(material: Any) -> np.ndarray | None:
    """RGBA of a material's diffuse colour when the file gave one, else None."""
    from trimesh.visual.material import PBRMaterial, SimpleMaterial

    if isinstance(material, PBRMaterial):
        factor = material.baseColorFactor
        return None if factor is None else np.asarray(material.main_color) / 255.0
    if isinstance(material, SimpleMaterial):
        # trimesh gives a UV-mapped mesh without a material file an "empty" material (a grey
        # 2x2 image, default diffuse); only a Kd read from an MTL file is the file's colour.
        if any(str(key).lower() == "kd" for key in material.kwargs):
            return np.asarray(material.diffuse) / 255.0
    return None


@dataclass
class _Part:
    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray | None
    colors: np.ndarray | None


def _part(geom: Any, transform: np.ndarray | None, name: str) -> _Part:
    # The normals first, before anything can make trimesh compute them: it stores normals
    # read from the file in its cache and computes them only when asked, so a cached entry
    # right after loading means the file had them (OBJ vn, PLY nx/ny/nz, glTF NORMAL).
    file_n = geom._cache["vertex_normals"] if "vertex_normals" in geom._cache else None
    v = np.array(geom.vertices, dtype=np.float64).reshape(-1, 3)
    f = np.array(geom.faces, dtype=np.int64).reshape(-1, 3)
    n = None if file_n is None else np.array(file_n, dtype=np.float64).reshape(-1, 3)
    if n is not None and n.shape != v.shape:
        n = None
    if len(f) and (f.min() < 0 or f.max() >= len(v)):
        raise MeshError(_('{name}: face index out of range').format(name=name))
    if not np.isfinite(v).all():
        raise MeshError(_("{name}: non-finite vertex coordinates (NaN or infinity)").format(
            name=name))
    colors = None
    visual = geom.visual
    kind = getattr(visual, "kind", None)
    if kind == "vertex":
        colors = np.asarray(visual.vertex_colors, dtype=np.float64)[:, :4] / 255.0
    elif kind == "face":
        # One colour per face: give each face its own three vertices so no colour bleeds
        # (this is the one case where the file's vertex order is not kept).
        fc = np.asarray(visual.face_colors, dtype=np.float64)[:, :4] / 255.0
        v = v[f].reshape(-1, 3)
        n = None if n is None else n[f].reshape(-1, 3)
        colors = np.repeat(fc, 3, axis=0)
        f = np.arange(len(v)).reshape(-1, 3)
    elif kind == "texture":
        rgba = _material_color(visual.material)
        if rgba is not None:
            colors = np.tile(rgba, (len(v), 1))
    if transform is not None and not np.array_equal(transform, np.eye(4)):
        m = np.asarray(transform, dtype=np.float64)
        with np.errstate(all="ignore"):
            v = v @ m[:3, :3].T + m[:3, 3]
        if not np.isfinite(v).all():
            raise MeshError(_("{name}: non-finite vertex coordinates after the node "
                              "transform").format(name=name))
        if n is not None:
            try:
                n = nrm.transform_normals(m, n)
            except nrm.SingularMatrixError:
                raise MeshError(_("{name}: a node transform is singular (flattens a part)").format(
                    name=name)) \
                    from None
        if np.linalg.slogdet(m[:3, :3])[0] < 0:  # the sign alone: det of 1e300 overflowed
            f = f[:, ::-1]  # a mirroring transform turns the winding round
    return _Part(v, f, n, colors)


#: Texture images: trimesh would read and decode them, but textures are not sampled (a
#: material's colour is), so they are never read.
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".gif", ".tga", ".tif", ".tiff", ".webp",
                  ".ktx", ".ktx2", ".dds", ".exr", ".hdr")


def _resolver(folder: Path, name: str, budget: int, skip: frozenset[str]) -> Any:
    """The resolver trimesh reads the files a mesh refers to through (MTL files, glTF buffers).

    It reads them as the mesh itself is read (regular files only, never blocking), only by
    the name given (a URL, or a name or symbolic link leading out of the mesh's folder, is
    refused, never taken as a local file of the same name), never a texture image (``skip``,
    :data:`IMAGE_SUFFIXES`), and at most ``budget`` bytes in all. trimesh goes on without
    some files it cannot have (an MTL file): a refusal is kept in ``refused`` and the loader
    raises it after trimesh is done.
    """
    from trimesh.resolvers import FilePathResolver

    top = folder.resolve()

    class SafeResolver(FilePathResolver):
        refused = ""
        total = 0

        def refuse(self, message: str) -> None:
            self.refused = self.refused or message
            raise FileNotFoundError(message)

        def get(self, uri: str) -> bytes:
            text = uri.strip()
            if text in skip or text.lower().endswith(IMAGE_SUFFIXES):
                raise FileNotFoundError(uri)  # trimesh goes on without the texture
            if has_scheme(text):
                self.refuse(_("{name}: refers to {uri}: a URL, not a file beside the mesh "
                              "(allowed: a file name in the mesh's folder)").format(
                    name=name, uri=show(text, 80)))
            outside = outside_folder(text, top)
            if outside:
                self.refuse(_("{name}: refers to {uri}: {how} (allowed: files in the mesh's "
                              "folder {folder})").format(name=name, uri=show(text, 80),
                                                         how=outside,
                                                         folder=printable(str(top), 100)))
            path = top / text
            if not path.exists():
                raise FileNotFoundError(uri)
            size = stat_user_file(path, N_("file a mesh refers to"))[1].st_size
            if self.total + size > budget:
                self.refuse(_("{name}: the file and the files it refers to would be {total} in "
                              "all; at most {limit} for one mesh").format(
                    name=name, total=size_text(MESH_FILE_LIMIT - budget + self.total + size),
                    limit=size_text(MESH_FILE_LIMIT)))
            data = read_user_file(path, N_("file a mesh refers to"), MESH_FILE_LIMIT)
            self.total += len(data)
            return data

    return SafeResolver(str(top) + os.sep)


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Keep trimesh's log messages, library warnings and numpy's floating-point flags in here.

    trimesh logs what it skips (an extension, a texture) and Pillow warns of large images:
    on the command line and in the window (whose logging moderngl-window sets up) those were
    lines of stderr around a mesh that loaded. The loader says in its own words what matters
    (its checks refuse the rest before trimesh starts).
    """
    log = logging.getLogger("trimesh")
    handler, propagate = logging.NullHandler(), log.propagate
    log.addHandler(handler)
    log.propagate = False
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            yield
    finally:
        log.removeHandler(handler)
        log.propagate = propagate


def _items(loaded: Any) -> list[tuple[Any, np.ndarray | None]]:
    """(geometry, transform) of every instance trimesh loaded."""
    import trimesh

    if not isinstance(loaded, trimesh.Scene):
        return [(loaded, None)]
    items = []
    for node in loaded.graph.nodes_geometry:
        transform, geom_name = loaded.graph[node]
        items.append((loaded.geometry[geom_name], transform))
    return items


def _read_parts(data: bytes, path: Path, name: str) -> list[_Part]:
    import trimesh

    suffix = path.suffix.lower()
    kind = suffix.lstrip(".").upper()
    _precheck(data, suffix, name)
    skip: frozenset[str] = frozenset()
    if suffix in (".gltf", ".glb"):
        skip = check_gltf(data, suffix, name, path.parent, len(data), MESH_FILE_LIMIT,
                          MESH_TRIANGLE_LIMIT)
    resolver = _resolver(path.parent, name, MESH_FILE_LIMIT - len(data), skip)
    try:
        # trimesh's own arithmetic on arbitrary input is none of ours to police: its result
        # is checked below (finite, in range). Its scene graph is walked inside too (a node
        # cycle raised out of it).
        with _quiet():
            items = _items(trimesh.load(io.BytesIO(data), file_type=suffix.lstrip("."),
                                        resolver=resolver, process=False))
    except MeshError:
        raise
    except Exception as e:  # trimesh raises anything (ValueError, IndexError, struct.error...)
        if resolver.refused:
            raise MeshError(resolver.refused) from None
        raise MeshError(_("{name}: cannot read: {reason}").format(
            name=name, reason=_reason(e, kind))) from None
    if resolver.refused:
        raise MeshError(resolver.refused)
    parts, others = [], []
    triangles = sum(len(g.faces) for g, _ in items if isinstance(g, trimesh.Trimesh))
    if triangles > MESH_TRIANGLE_LIMIT:
        raise MeshError(_("{name}: {triangles} triangles; at most {limit} (simplify the mesh "
                          "first)").format(
            name=name, triangles=triangles, limit=MESH_TRIANGLE_LIMIT))
    for geom, transform in items:
        if isinstance(geom, trimesh.Trimesh):
            if len(geom.faces):
                parts.append(_part(geom, transform, name))
            elif len(geom.vertices):
                others.append("a point cloud?")
        elif isinstance(geom, trimesh.PointCloud):
            if len(geom.vertices):
                others.append("a point cloud?")
        elif len(getattr(geom, "vertices", ())):
            others.append("lines only?")
    if not parts:
        if others:
            raise MeshError(_('{name}: no triangles ({what})').format(name=name, what=others[0]))
        raise MeshError(_("{name}: empty mesh (nothing read; not a valid {kind} file?)").format(
            name=name, kind=kind))
    return parts


def load_mesh_file(path: str | Path, normals: str = "auto") -> Mesh:
    """Read a mesh file, unitized (bounding box centred, largest extent 2).

    A scene (glTF, an OBJ with several objects) becomes one mesh, each part moved by its
    node transform. Vertex order is the file's (as trimesh reads it, ``process=False``),
    except that faces with their own colours get their own vertices.

    Args:
        path: An OBJ, STL, PLY, OFF, GLB or glTF file.
        normals: "file" (the file's vertex normals; an error if it has none), "auto" (the
            file's, else "average"), or "average" / "area" / "angle" (computed on the mesh
            welded by position). The file's normals are kept bit-exact when unit to
            :data:`FILE_UNIT_TOLERANCE`, else normalized; zero or non-finite ones are
            replaced by "average" ones. STL and OFF carry no vertex normals.

    Returns:
        The mesh; ``colors`` from vertex colours, face colours or a material's diffuse colour
        (textures are not sampled), None if the file has none.

    Raises:
        MeshError: one line naming the file: missing, unsupported type, unreadable, empty,
            no triangles, non-finite coordinates, zero extent, or no normals for "file".
    """
    try:
        path = user_path(path)
    except UserFileError as e:
        raise MeshError(str(e)) from None
    name = display_path(path)
    if normals not in FILE_NORMALS:
        hint = " " + _("(a mesh file has no analytic normals)") if normals == "analytic" else ""
        raise MeshError(_("{name}: normals = '{normals}' is not allowed for a file{hint} "
                          "(allowed: {allowed})").format(
            name=name, normals=normals, hint=hint, allowed=', '.join(FILE_NORMALS)))
    suffix = path.suffix.lower()
    if suffix not in SUPPORTED_SUFFIXES:
        raise MeshError(_("{name}: unsupported file type '{suffix}' (supported: "
                          "{supported})").format(
            name=name, suffix=printable(path.suffix, 20) or _("(none)"),
            supported=', '.join(SUPPORTED_SUFFIXES)))
    try:
        data = read_user_file(path, N_("mesh file"), MESH_FILE_LIMIT)
    except UserFileError as e:
        raise MeshError(str(e)) from None
    try:
        return _assemble(_read_parts(data, path, name), path, name, normals)
    except MemoryError:
        raise MeshError(_("{name}: not enough memory to read it").format(name=name)) from None


def _assemble(parts: list[_Part], path: Path, name: str, normals: str) -> Mesh:
    """The file's parts as one unitized mesh with the normals asked for."""
    offsets = np.cumsum([0] + [len(p.vertices) for p in parts])
    v = np.concatenate([p.vertices for p in parts])
    f = np.concatenate([p.faces + o for p, o in zip(parts, offsets[:-1], strict=True)])
    v = _unitize(v, name)
    have_n = [p.normals is not None for p in parts]
    if normals == "file" and not all(have_n):
        which = "" if len(parts) == 1 else " " + _("(in {n} of {m} parts)").format(
            n=have_n.count(False), m=len(parts))
        raise MeshError(_("{name}: has no vertex normals{which}; use normals = \"auto\" or "
                          "\"average\"").format(
            name=name, which=which))
    if normals in ("file", "auto") and all(have_n):
        n = np.concatenate([p.normals for p in parts])
        length = np.linalg.norm(n, axis=1)
        ok = np.isfinite(length) & (length > 0)
        # Normals the file stores as unit stay bit-exact: "file" means the file's values.
        rescale = ok & (np.abs(length - 1.0) > FILE_UNIT_TOLERANCE)
        n[rescale] /= length[rescale, None]
        if not ok.all():
            n[~ok] = welded_vertex_normals(v, f, "average")[~ok]
    else:
        n = welded_vertex_normals(v, f, "average" if normals in ("file", "auto") else normals)
    colors = None
    if any(p.colors is not None for p in parts):
        colors = np.concatenate([p.colors if p.colors is not None
                                 else np.tile(DEFAULT_COLOR, (len(p.vertices), 1))
                                 for p in parts])
        colors = np.clip(colors, 0.0, 1.0)
    return Mesh(v, f, n, colors, path.name)


