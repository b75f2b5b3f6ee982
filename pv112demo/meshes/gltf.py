"""What a glTF file (``.gltf``, ``.glb``) asks for, checked before trimesh reads it.

A glTF file is a small JSON text that can ask for a lot: a node hierarchy trimesh walks once
per instance (a chain of 4,000 nodes took over 300 s, the time growing with the cube of the
depth; a cycle raised out of trimesh), 200,000 instances of one triangle (40 s, 600 MB), the
same 100 MB buffer named 40 times (4 GB read), a buffer "http://..." that trimesh resolved to
a local file of the same name, a symbolic link out of the mesh's folder, an extension that is
not installed (Draco: trimesh drew the placeholder zeros). :func:`check_gltf` reads the JSON
alone and refuses such a file in one line naming the file, what it asks for and the allowed
range, before any of that work; what it lets through, trimesh reads in bounded time and memory.

A file whose JSON cannot be read is left to trimesh, which says so (the loader words it).
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import struct
from collections import Counter
from pathlib import Path
from typing import Any

from pv112demo.i18n import N_, _
from pv112demo.kinds import printable, show
from pv112demo.meshes.mesh import MeshError
from pv112demo.userfiles import UserFileError, size_text, stat_user_file

#: The most nodes a glTF file may have (a detailed model has hundreds).
GLTF_NODE_LIMIT = 50_000
#: The deepest node hierarchy (a root alone is 1 deep); trimesh's walk costs the cube of it.
GLTF_DEPTH_LIMIT = 128
#: The most instances drawn: (node, primitive) pairs of the scene's hierarchy.
GLTF_INSTANCE_LIMIT = 10_000
#: The most elements one accessor may have (three per triangle of the largest mesh read).
GLTF_ACCESSOR_LIMIT = 12_000_000
#: Required extensions trimesh reads without another package: material ones, which change no
#: geometry (the material's colour is taken, textures are not sampled).
READABLE_EXTENSIONS = frozenset({
    "KHR_materials_pbrSpecularGlossiness", "KHR_materials_emissive_strength",
    "KHR_materials_ior", "KHR_materials_specular", "KHR_materials_transmission",
    "KHR_materials_unlit", "KHR_materials_volume", "KHR_materials_clearcoat",
    "KHR_materials_sheen", "KHR_materials_iridescence", "KHR_materials_anisotropy",
    "KHR_materials_dispersion", "KHR_texture_transform", "KHR_texture_basisu",
    "EXT_texture_webp",
})
DRACO = "KHR_draco_mesh_compression"
#: "http:", "file:", "C:": a URI with a scheme names no file beside the mesh.
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.\-]*:")
GLB_MAGIC = b"glTF"
GLB_JSON = 0x4E4F534A


def has_scheme(uri: str) -> bool:
    """Whether ``uri`` has a scheme (``http://``, ``file:``, ``data:``, a drive letter)."""
    return SCHEME.match(uri.strip()) is not None


def _draco_installed() -> bool:
    return importlib.util.find_spec("DracoPy") is not None


def _document(data: bytes, suffix: str) -> dict | None:
    """The glTF JSON of a ``.gltf`` or ``.glb`` file, or None where it cannot be read."""
    try:
        if suffix == ".glb":
            if len(data) < 20 or data[:4] != GLB_MAGIC:
                return None
            length, kind = struct.unpack_from("<II", data, 12)
            if kind != GLB_JSON or 20 + length > len(data):
                return None
            data = data[20:20 + length]
        doc = json.loads(data)
    except (ValueError, RecursionError, struct.error):
        return None
    return doc if isinstance(doc, dict) else None


class _Checker:
    """One file's checks; each refusal is a MeshError naming the file and the key."""

    def __init__(self, doc: dict, name: str) -> None:
        self.doc = doc
        self.name = name

    def invalid(self, key: str, value: Any, allowed: str) -> MeshError:
        return MeshError(_("{name}: not a valid glTF file: {key} = {value} (allowed: "
                           "{allowed})").format(name=self.name, key=key,
                                                value=show(value, 40), allowed=allowed))

    def items(self, key: str) -> list:
        value = self.doc.get(key, [])
        if not isinstance(value, list):
            raise self.invalid(key, value, _("a list"))
        return value

    def index(self, key: str, value: Any, count: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < count:
            raise self.invalid(key, value, _("an index 0..{last}").format(last=count - 1)
                               if count else _("none: there is nothing to index"))
        return value

    def table(self, key: str, value: Any) -> dict:
        if not isinstance(value, dict):
            raise self.invalid(key, value, _("a table"))
        return value

    def count(self, key: str, value: Any, limit: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= limit:
            raise self.invalid(key, value, f"0..{limit}")
        return value


def check_gltf(data: bytes, suffix: str, name: str, folder: Path, file_size: int,
               budget: int, triangle_limit: int) -> frozenset[str]:
    """Refuse a glTF file that asks for more than a mesh may (see the module's text).

    Args:
        data: The file's bytes.
        suffix: ".gltf" or ".glb".
        name: The file as messages name it.
        folder: The mesh's folder (its buffers must be in it).
        file_size: The file's own size, counted in ``budget``.
        budget: The most bytes read for the mesh: the file and every buffer, each time named.
        triangle_limit: The most triangles of the whole mesh (every instance counted).

    Returns:
        The URIs of the file's images (trimesh is not to read them: textures are not sampled).

    Raises:
        MeshError: one line naming the file, what it asks for and the allowed range.
    """
    doc = _document(data, suffix)
    if doc is None:
        return frozenset()  # trimesh says what is wrong with it
    c = _Checker(doc, name)
    _extensions(c)
    nodes, meshes = c.items("nodes"), c.items("meshes")
    if len(nodes) > GLTF_NODE_LIMIT:
        raise MeshError(_("{name}: {n} nodes; at most {limit}").format(
            name=name, n=len(nodes), limit=GLTF_NODE_LIMIT))
    children = _hierarchy(c, nodes, len(meshes))
    roots = _roots(c, len(nodes))
    instances = _instances(c, nodes, children, roots)
    triangles = _triangles(c, meshes, instances)
    if triangles > triangle_limit:
        raise MeshError(_("{name}: {triangles} triangles; at most {limit} (simplify the mesh "
                          "first)").format(name=name, triangles=triangles, limit=triangle_limit))
    _buffers(c, folder, file_size, budget)
    images = c.items("images")
    return frozenset(img["uri"] for img in images
                     if isinstance(img, dict) and isinstance(img.get("uri"), str))


def _extensions(c: _Checker) -> None:
    required = c.doc.get("extensionsRequired", [])
    if not isinstance(required, list) or not all(isinstance(e, str) for e in required):
        raise c.invalid("extensionsRequired", required, _("a list of extension names"))
    readable = READABLE_EXTENSIONS | ({DRACO} if _draco_installed() else set())
    missing = [e for e in required if e not in readable]
    if missing:
        raise _unreadable(c.name, missing[0])


def _unreadable(name: str, extension: str) -> MeshError:
    hint = ("; " + _("Draco-compressed geometry needs DracoPy installed, or the file exported "
                     "without compression") if extension == DRACO else "")
    return MeshError(_("{name}: needs the glTF extension {ext}, which cannot be read here "
                       "(allowed: no required extension but material ones, e.g. "
                       "KHR_materials_unlit){hint}").format(
        name=name, ext=printable(extension, 60), hint=hint))


def _hierarchy(c: _Checker, nodes: list, mesh_count: int) -> list[list[int]]:
    """Each node's children, checked: indices in range, one parent each, no cycle, bounded depth."""
    children: list[list[int]] = []
    parent: dict[int, int] = {}
    for k, node in enumerate(nodes):
        node = c.table(f"nodes[{k}]", node)
        if "mesh" in node:
            c.index(f"nodes[{k}].mesh", node["mesh"], mesh_count)
        kids = node.get("children", [])
        if not isinstance(kids, list):
            raise c.invalid(f"nodes[{k}].children", kids, _("a list of node indices"))
        for j, kid in enumerate(kids):
            kid = c.index(f"nodes[{k}].children[{j}]", kid, len(nodes))
            if kid == k or kid in parent:
                if kid == k:
                    raise MeshError(_("{name}: nodes[{k}] is its own child (allowed: a tree "
                                      "of nodes, no cycle)").format(name=c.name, k=k))
                raise MeshError(_("{name}: nodes[{kid}] is a child of nodes[{a}] and of "
                                  "nodes[{b}] (allowed: one parent per node)").format(
                    name=c.name, kid=kid, a=parent[kid], b=k))
            parent[kid] = k
        children.append(kids)
    # With one parent per node, a cycle is a loop of parents; a depth is a chain of them.
    depth = [0] * len(nodes)  # 0: not known yet, -1: on the chain being walked
    for start in range(len(nodes)):
        chain, k = [], start
        while depth[k] == 0:
            chain.append(k)
            depth[k] = -1
            if k not in parent:
                break
            k = parent[k]
        else:
            if depth[k] == -1:  # walked back into this chain
                raise MeshError(_("{name}: nodes[{k}] is its own ancestor (allowed: a tree of "
                                  "nodes, no cycle)").format(name=c.name, k=k))
        base = max(depth[k], 0)
        for n, node in enumerate(reversed(chain)):
            depth[node] = base + n + 1
    deepest = max(depth, default=0)
    if deepest > GLTF_DEPTH_LIMIT:
        raise MeshError(_("{name}: the node hierarchy is {depth} levels deep; at most "
                          "{limit}").format(name=c.name, depth=deepest, limit=GLTF_DEPTH_LIMIT))
    return children


def _roots(c: _Checker, node_count: int) -> list[int]:
    """The root nodes of the scene trimesh shows (``scene``, else the first of ``scenes``)."""
    scenes = c.items("scenes")
    if not scenes:
        return []
    k = c.index("scene", c.doc.get("scene", 0), len(scenes))
    scene = c.table(f"scenes[{k}]", scenes[k])
    roots = scene.get("nodes", [])
    if not isinstance(roots, list):
        raise c.invalid(f"scenes[{k}].nodes", roots, _("a list of node indices"))
    return [c.index(f"scenes[{k}].nodes[{j}]", r, node_count) for j, r in enumerate(roots)]


def _instances(c: _Checker, nodes: list, children: list[list[int]],
               roots: list[int]) -> Counter:
    """How many times each mesh is drawn: its nodes under the scene's roots, once per root."""
    drawn: Counter = Counter()
    stack = list(roots)
    while stack:
        k = stack.pop()
        node = nodes[k]
        if "mesh" in node:
            drawn[node["mesh"]] += 1
        stack.extend(children[k])
    return drawn


def _triangles(c: _Checker, meshes: list, drawn: Counter) -> int:
    """Triangles of the whole scene, every instance counted; checks the instance count too."""
    accessors = c.items("accessors")
    for k, acc in enumerate(accessors):
        acc = c.table(f"accessors[{k}]", acc)
        c.count(f"accessors[{k}].count", acc.get("count", 0), GLTF_ACCESSOR_LIMIT)
    instances = triangles = 0
    primitives_of = {}
    for m, times in drawn.items():
        mesh = c.table(f"meshes[{m}]", meshes[m])
        primitives = primitives_of[m] = mesh.get("primitives", [])
        if not isinstance(primitives, list):
            raise c.invalid(f"meshes[{m}].primitives", primitives, _("a list"))
        instances += times * len(primitives)
    if instances > GLTF_INSTANCE_LIMIT:
        raise MeshError(_("{name}: draws its meshes {n} times (nodes times primitives); at "
                          "most {limit}").format(name=c.name, n=instances,
                                                 limit=GLTF_INSTANCE_LIMIT))
    for m, times in drawn.items():
        for p, prim in enumerate(primitives_of[m]):
            key = f"meshes[{m}].primitives[{p}]"
            prim = c.table(key, prim)
            attributes = c.table(f"{key}.attributes", prim.get("attributes", {}))
            _no_undecodable(c, key, prim, attributes, accessors)
            mode = prim.get("mode", 4)
            source = prim["indices"] if "indices" in prim else attributes.get("POSITION")
            if source is None:
                continue
            count = accessors[c.index(f"{key}.indices", source, len(accessors))].get("count", 0)
            per = count // 3 if mode == 4 else max(count - 2, 0) if mode in (5, 6) else 0
            triangles += times * per
    return triangles


def _no_undecodable(c: _Checker, key: str, prim: dict, attributes: dict,
                    accessors: list) -> None:
    """A Draco primitive without its uncompressed copy needs DracoPy (else: zeros drawn)."""
    extensions = prim.get("extensions", {})
    if not isinstance(extensions, dict) or DRACO not in extensions or _draco_installed():
        return
    for value in attributes.values():
        acc = accessors[c.index(f"{key}.attributes", value, len(accessors))]
        if "bufferView" not in acc:
            raise _unreadable(c.name, DRACO)


def _buffers(c: _Checker, folder: Path, file_size: int, budget: int) -> None:
    """Every buffer a file beside it (or in it), and all of them together within budget."""
    total = file_size
    named: Counter = Counter()
    top = folder.resolve()
    for k, buf in enumerate(c.items("buffers")):
        buf = c.table(f"buffers[{k}]", buf)
        uri = buf.get("uri")
        if uri is None:
            continue  # the GLB's own binary chunk
        if not isinstance(uri, str):
            raise c.invalid(f"buffers[{k}].uri", uri, _("a file name or a data: URI"))
        if uri.startswith("data:"):
            continue  # in the file itself: counted in its size
        if has_scheme(uri):
            raise MeshError(_("{name}: buffers[{k}].uri = {uri}: a URL, not a file beside the "
                              "mesh (allowed: a file name in the mesh's folder, or a data: "
                              "URI)").format(name=c.name, k=k, uri=show(uri, 80)))
        path = top / uri
        outside = outside_folder(uri, top)
        if outside:
            raise MeshError(_("{name}: buffers[{k}].uri = {uri}: {how} (allowed: files in the "
                              "mesh's folder {folder})").format(
                name=c.name, k=k, uri=show(uri, 80), how=outside,
                folder=printable(str(top), 100)))
        try:
            st = stat_user_file(path, N_("buffer of a glTF file"))[1]
        except UserFileError as e:
            raise MeshError(_("{name}: buffers[{k}]: {problem}").format(
                name=c.name, k=k, problem=str(e))) from None
        total += st.st_size
        named[uri] += 1
    if total > budget:
        uri, times = named.most_common(1)[0]
        raise MeshError(_("{name}: the file and its buffers are {total} in all ({uri} named "
                          "{times} times); at most {limit} for one mesh").format(
            name=c.name, total=size_text(total), uri=show(uri, 60), times=times,
            limit=size_text(budget)))


def outside_folder(uri: str, top: Path) -> str:
    """Why the file ``uri`` names, relative to the folder ``top`` (resolved), is outside it.

    Returns:
        "" where it is inside; else the reason in words (a symbolic link out, or a name that
        leads out).
    """
    path = top / uri
    try:
        resolved = path.resolve()
    except (OSError, RuntimeError):
        return ""  # a loop of links: reading it says so
    if resolved.is_relative_to(top):
        return ""
    if Path(os.path.normpath(path)).is_relative_to(top):  # the name stays in: a link leads out
        return _("a symbolic link out of the mesh's folder, to {target}").format(
            target=printable(str(resolved), 100))
    return _("outside the mesh's folder")
