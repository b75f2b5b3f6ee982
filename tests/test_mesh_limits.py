"""Mesh files cannot hang or exhaust the app (issue 18, item 2), and say nothing on success.

glTF files that ask for too much (a node cycle, a chain 4,000 deep, 200,000 instances, one
100 MB buffer named 40 times, a URL, a symbolic link out of the folder, Draco) are refused in
one line naming the file, what it asks for and the allowed range, before the work. The files
are made here, small: a big buffer is a sparse file (no disk used). A hang is caught by
faulthandler (a generous bound: a refusal takes milliseconds), never by timing a test.
"""

from __future__ import annotations

import base64
import faulthandler
import json
import struct
import subprocess
import sys
import zlib
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from pv112demo import meshes as mh
from pv112demo.meshes import gltf

ROOT = Path(__file__).resolve().parents[1]
TRIANGLE = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32).tobytes()


@pytest.fixture(autouse=True)
def _no_hang():
    """A file that hangs the loader kills the run, saying where (the refusals are instant)."""
    faulthandler.dump_traceback_later(120, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


def one_line(text: str) -> str:
    lines = text.strip().splitlines()
    assert len(lines) == 1, text
    assert "Traceback" not in text and "allow_anywhere" not in text
    assert all(ch.isprintable() for ch in lines[0]), repr(lines[0])
    return lines[0]


def data_uri(data: bytes) -> str:
    return "data:application/octet-stream;base64," + base64.b64encode(data).decode()


def document(nodes: list | None = None, roots: list | None = None, buffers=None,
             accessor_count: int = 3, primitives: int = 1, **extra) -> dict:
    """A glTF document drawing one triangle (by default: one node, its mesh, one buffer)."""
    doc = {
        "asset": {"version": "2.0"},
        "buffers": buffers or [{"uri": data_uri(TRIANGLE), "byteLength": len(TRIANGLE)}],
        "bufferViews": [{"buffer": 0, "byteLength": len(TRIANGLE)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": accessor_count,
                       "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}] * primitives}],
        "nodes": nodes if nodes is not None else [{"mesh": 0}],
        "scenes": [{"nodes": roots if roots is not None else [0]}],
        "scene": 0,
    }
    doc.update(extra)
    return doc


def write(folder: Path, name: str, doc: dict) -> Path:
    path = folder / name
    path.write_text(json.dumps(doc))
    return path


def glb(folder: Path, name: str, doc: dict) -> Path:
    """The same document as a binary glTF (its JSON chunk only; buffers as data URIs)."""
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    path = folder / name
    path.write_bytes(b"glTF" + struct.pack("<II", 2, 20 + len(text))
                     + struct.pack("<II", len(text), 0x4E4F534A) + text)
    return path


def sparse(path: Path, size: int) -> Path:
    with open(path, "wb") as fh:
        fh.truncate(size)
    return path


def png_header(width: int, height: int) -> bytes:
    """A PNG of which only the header is valid: Pillow opens it and checks its size."""
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    chunk = lambda kind, data: (struct.pack(">I", len(data)) + kind + data  # noqa: E731
                                + struct.pack(">I", zlib.crc32(kind + data)))
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IEND", b"")


def _chain(depth: int) -> dict:
    return document([{"children": [k + 1]} for k in range(depth - 1)] + [{"mesh": 0}], [0])


def _escape(folder: Path) -> Path:
    outside = folder / "outside"
    outside.mkdir()
    (outside / "tri.bin").write_bytes(TRIANGLE)
    inside = folder / "model"
    inside.mkdir()
    (inside / "tri.bin").symlink_to(outside / "tri.bin")
    return write(inside, "link.gltf", document(buffers=[{"uri": "tri.bin", "byteLength": 36}]))


def _url(folder: Path, uri: str) -> Path:
    (folder / "tri.bin").write_bytes(TRIANGLE)  # the local file of the same name: not read
    return write(folder, "url.gltf", document(buffers=[{"uri": uri, "byteLength": 36}]))


def _big_bin(folder: Path) -> Path:
    sparse(folder / "big.bin", 100 << 20)
    buffers = [{"uri": "big.bin", "byteLength": 100 << 20}] * 40
    return write(folder, "many.gltf", document(buffers=buffers))


def _draco_only(folder: Path) -> Path:
    # used but not required, and no uncompressed copy: trimesh drew the placeholder zeros
    doc = document(extensionsUsed=[gltf.DRACO])
    doc["accessors"][0].pop("bufferView")
    doc["meshes"][0]["primitives"][0]["extensions"] = {
        gltf.DRACO: {"bufferView": 0, "attributes": {"POSITION": 0}}}
    return write(folder, "draco.gltf", doc)


def _obj_with(folder: Path, mtl: str) -> Path:
    path = folder / "t.obj"
    path.write_text(f"mtllib {mtl}\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    return path


def _obj_mtl_link(folder: Path) -> Path:
    outside = folder / "elsewhere"
    outside.mkdir()
    (outside / "m.mtl").write_text("newmtl a\nKd 1 0 0\n")
    inside = folder / "model"
    inside.mkdir()
    (inside / "m.mtl").symlink_to(outside / "m.mtl")
    return _obj_with(inside, "m.mtl")


#: case -> (make the file in an empty folder, what the one line says).
REFUSED: dict[str, tuple[Callable[[Path], Path], str]] = {
    # trimesh: ValueError "Iteration limit exceeded!" raised outside the loader's try (a crash)
    "node_with_two_parents_in_a_loop": (
        lambda f: write(f, "cycle.gltf", document(
            [{"children": [1]}, {"mesh": 0, "children": [2]}, {"children": [1]}], [0])),
        "cycle.gltf: nodes[1] is a child of nodes[0] and of nodes[2] (allowed: one parent "
        "per node)"),
    "node_cycle": (lambda f: write(f, "loop.gltf", document(
        [{"mesh": 0}, {"children": [2]}, {"children": [1]}], [0])),
        "loop.gltf: nodes[1] is its own ancestor (allowed: a tree of nodes, no cycle)"),
    "node_its_own_child": (lambda f: glb(f, "self.glb", document([{"mesh": 0, "children": [0]}])),
                           "self.glb: nodes[0] is its own child"),
    # 50 KB; over 300 s in trimesh (cubic in the depth)
    "chain_of_4000_nodes": (lambda f: write(f, "chain.gltf", _chain(4000)),
                            "chain.gltf: the node hierarchy is 4000 levels deep; at most 128"),
    # 40 s and 600 MB in trimesh
    "200000_instances": (lambda f: write(f, "inst.gltf", document(
        [{"mesh": 0}] * 200_000, list(range(200_000)))),
        "inst.gltf: 200000 nodes; at most 50000"),
    "20000_instances": (lambda f: write(f, "inst.gltf", document(
        [{"mesh": 0}] * 20_000, list(range(20_000)))),
        "inst.gltf: draws its meshes 20000 times (nodes times primitives); at most 10000"),
    "100_primitives_200_times": (lambda f: glb(f, "prim.glb", document(
        [{"mesh": 0}] * 200, list(range(200)), primitives=100)),
        "prim.glb: draws its meshes 20000 times"),
    "more_triangles_than_allowed_in_instances": (lambda f: write(f, "tri.gltf", document(
        [{"mesh": 0}] * 5000, list(range(5000)), accessor_count=3000)),
        "tri.gltf: 5000000 triangles; at most 4000000 (simplify the mesh first)"),
    "accessor_of_a_trillion": (lambda f: write(f, "acc.gltf", document(
        accessor_count=10**12)),
        "acc.gltf: not a valid glTF file: accessors[0].count = 1000000000000 (allowed: "
        "0..12000000)"),
    # 4.3 GB read
    "one_100_MB_bin_named_40_times": (
        _big_bin, "many.gltf: the file and its buffers are 3.91 GiB in all (\"big.bin\" named "
                  "40 times); at most 512 MiB for one mesh"),
    "http_buffer": (lambda f: _url(f, "http://example.com/tri.bin"),
                    'url.gltf: buffers[0].uri = "http://example.com/tri.bin": a URL, not a '
                    "file beside the mesh"),
    "file_url_buffer": (lambda f: _url(f, "file:///etc/passwd"), 'buffers[0].uri = "file:'),
    "buffer_up_and_out": (lambda f: _url(f, "../tri.bin"),
                          'url.gltf: buffers[0].uri = "../tri.bin": outside the mesh\'s '
                          "folder (allowed: files in the mesh's folder"),
    "absolute_buffer": (lambda f: _url(f, "/etc/hostname"), "outside the mesh's folder"),
    "symlink_out_of_the_folder": (_escape, 'link.gltf: buffers[0].uri = "tri.bin": a symbolic '
                                           "link out of the mesh's folder, to "),
    "missing_buffer": (lambda f: _url(f, "nothing.bin"), "url.gltf: buffers[0]: "),
    "draco_required": (lambda f: write(f, "draco.gltf", document(
        extensionsUsed=[gltf.DRACO], extensionsRequired=[gltf.DRACO])),
        "draco.gltf: needs the glTF extension KHR_draco_mesh_compression, which cannot be "
        "read here"),
    "draco_without_a_fallback": (_draco_only, "needs the glTF extension "
                                              "KHR_draco_mesh_compression"),
    "meshopt_required": (lambda f: write(f, "opt.gltf", document(
        extensionsRequired=["EXT_meshopt_compression"])),
        "opt.gltf: needs the glTF extension EXT_meshopt_compression"),
    "root_out_of_range": (lambda f: write(f, "root.gltf", document(roots=[7])),
                          "root.gltf: not a valid glTF file: scenes[0].nodes[0] = 7 (allowed: "
                          "an index 0..0)"),
    "child_not_an_index": (lambda f: write(f, "kid.gltf", document(
        [{"mesh": 0, "children": ["x"]}])),
        'kid.gltf: not a valid glTF file: nodes[0].children[0] = "x"'),
    "mesh_out_of_range": (lambda f: write(f, "mesh.gltf", document([{"mesh": 3}])),
                          "nodes[0].mesh = 3 (allowed: an index 0..0)"),
    "obj_mtl_link_out": (_obj_mtl_link, "t.obj: refers to \"m.mtl\": a symbolic link out of "
                                        "the mesh's folder"),
    "obj_mtl_url": (lambda f: _obj_with(f, "http://example.com/m.mtl"),
                    't.obj: refers to "http://example.com/m.mtl": a URL'),
    "node_matrix_overflow": (lambda f: write(f, "huge.gltf", document(
        [{"matrix": [1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0, 1],
          "children": [1]}, {"mesh": 0, "matrix": [1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0,
                                                   1e300, 0, 0, 0, 0, 1]}])),
        "huge.gltf: non-finite vertex coordinates after the node transform"),
}

#: For the other modules' tests (the window's open dialog): every refused file.
HOSTILE = {name: make for name, (make, _part) in REFUSED.items()}


@pytest.mark.parametrize("case", list(REFUSED))
def test_a_hostile_mesh_file_is_refused_in_one_line(tmp_path, case):
    make, part = REFUSED[case]
    path = make(tmp_path)
    with pytest.raises(mh.MeshError) as info:
        mh.load_mesh_file(path)
    line = one_line(str(info.value))
    assert line.startswith(str(path) + ": "), line
    assert part in line, line


def test_the_limits_are_checked_before_trimesh_starts(tmp_path, monkeypatch):
    # Not a word of the file is given to trimesh: each refusal above comes from its JSON alone
    # (the sparse 100 MB buffer is never read, the 4000-deep chain never walked).
    import trimesh

    class Called(BaseException):  # not an Exception: the loader's own except lets it out
        pass

    def no_trimesh(*args, **kwargs):
        raise Called("trimesh.load called")

    monkeypatch.setattr(trimesh, "load", no_trimesh)
    for case in ("node_cycle", "chain_of_4000_nodes", "200000_instances",
                 "one_100_MB_bin_named_40_times", "http_buffer", "symlink_out_of_the_folder",
                 "draco_required", "more_triangles_than_allowed_in_instances"):
        folder = tmp_path / case
        folder.mkdir()
        with pytest.raises(mh.MeshError):
            mh.load_mesh_file(REFUSED[case][0](folder))


def test_a_scene_naming_a_hostile_mesh_is_one_line_and_exit_2(tmp_path):
    write(tmp_path, "chain.gltf", _chain(4000))
    scene = tmp_path / "s.toml"
    scene.write_text('[model]\npath = "chain.gltf"\n')
    p = subprocess.run([sys.executable, str(ROOT / "app.py"), "--scene", str(scene),
                        "--print-shader"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    assert "the node hierarchy is 4000 levels deep; at most 128" in one_line(p.stderr)


def test_the_limits_let_real_files_through(tmp_path):
    # Deep enough, wide enough, and a buffer file beside it (also in a subfolder).
    (tmp_path / "bin").mkdir()
    (tmp_path / "bin" / "tri.bin").write_bytes(TRIANGLE)
    doc = _chain(gltf.GLTF_DEPTH_LIMIT)
    doc["buffers"] = [{"uri": "bin/tri.bin", "byteLength": 36}]
    assert mh.load_mesh_file(write(tmp_path, "deep.gltf", doc)).triangle_count == 1
    n = gltf.GLTF_INSTANCE_LIMIT
    wide = document([{"mesh": 0, "translation": [k, 0, 0]} for k in range(n)], list(range(n)))
    assert mh.load_mesh_file(glb(tmp_path, "wide.glb", wide)).triangle_count == n


def test_the_depth_limit_itself_loads_and_one_level_more_is_refused(tmp_path):
    limit = gltf.GLTF_DEPTH_LIMIT
    assert mh.load_mesh_file(write(tmp_path, "deep.gltf", _chain(limit))).triangle_count == 1
    deeper = write(tmp_path, "deeper.gltf", _chain(limit + 1))
    with pytest.raises(mh.MeshError) as info:
        mh.load_mesh_file(deeper)
    assert one_line(str(info.value)) == (f"{deeper}: the node hierarchy is {limit + 1} levels "
                                         f"deep; at most {limit}")


@pytest.mark.parametrize(("mode", "name"), [(5, "TRIANGLE_STRIP"), (6, "TRIANGLE_FAN")])
def test_strips_and_fans_count_toward_the_triangle_limit(tmp_path, mode, name):
    # 2000 instances of 3000 vertices: 2 million triangles as a list (allowed), 2998 each as a
    # strip or a fan, 5996000 in all: over the limit, whatever the mode is called.
    nodes, roots = [{"mesh": 0}] * 2000, list(range(2000))
    listed = document(nodes, roots, accessor_count=3000)
    with pytest.raises(mh.MeshError) as info:  # past the limits: it fails reading the buffer
        mh.load_mesh_file(write(tmp_path, "list.gltf", listed))
    assert "triangles; at most" not in str(info.value)
    doc = document(nodes, roots, accessor_count=3000)
    doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}, "mode": mode}]}]
    path = write(tmp_path, f"{name}.gltf", doc)
    with pytest.raises(mh.MeshError) as info:
        mh.load_mesh_file(path)
    assert one_line(str(info.value)) == (f"{path}: 5996000 triangles; at most "
                                         f"{mh.MESH_TRIANGLE_LIMIT} (simplify the mesh first)")


#: What must stay quiet: files that load, each once a source of lines on stderr.
QUIET = {
    # trimesh: "failed to process extension KHR_draco_mesh_compression: No module named ..."
    "draco_used_with_a_fallback": lambda f: write(f, "d.gltf", {
        **document(extensionsUsed=[gltf.DRACO]),
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "extensions": {
            gltf.DRACO: {"bufferView": 0, "attributes": {"POSITION": 0}}}}]}]}),
    # Pillow: DecompressionBombWarning (an embedded 10000 x 10000 image; textures not sampled)
    "glb_with_a_huge_image": lambda f: _glb_with_image(f),
    # a texture by URL: never fetched, never read from a local file of that name
    "image_url": lambda f: write(f, "img.gltf", {
        **document(), "images": [{"uri": "http://example.com/t.png"}],
        "textures": [{"source": 0}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]}),
    "obj_with_a_missing_mtl": lambda f: _obj_with(f, "nothing.mtl"),
    # found by the fuzzers: numpy's "overflow encountered in det" (the winding's sign)
    "node_scale_1e300": lambda f: write(f, "big.gltf", document(
        [{"scale": [2.0, 2.0, 463.0], "children": [1]},
         {"mesh": 0, "scale": [224.0, 434.0, 1e300]}])),
}


def _glb_with_image(folder: Path) -> Path:
    image = png_header(10_000, 10_000)
    blob = TRIANGLE + image + b"\0" * (-len(image) % 4)
    doc = document(buffers=[{"uri": data_uri(blob), "byteLength": len(blob)}])
    doc["bufferViews"].append({"buffer": 0, "byteOffset": 36, "byteLength": len(image)})
    doc["images"] = [{"bufferView": 1, "mimeType": "image/png"}]
    doc["textures"] = [{"source": 0}]
    doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    return glb(folder, "img.glb", doc)


@pytest.mark.parametrize("case", list(QUIET))
def test_library_messages_never_reach_stderr_when_a_mesh_loads(tmp_path, case):
    path = QUIET[case](tmp_path)
    scene = tmp_path / "s.toml"
    scene.write_text(f"[model]\npath = {json.dumps(path.name)}\n")
    # With logging set up as the window's is (moderngl-window: the root logger, WARNING)
    # and every warning shown.
    code = ("import logging, sys; logging.basicConfig(level=logging.WARNING); "
            "from pv112demo.cli import main; sys.exit(main(sys.argv[1:]))")
    p = subprocess.run([sys.executable, "-W", "always", "-c", code, "--scene", str(scene),
                        "--print-shader"], capture_output=True, text=True, cwd=ROOT,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    assert "feature key" in p.stdout


def test_the_glTF_limits_are_what_readme_says():
    readme = (ROOT / "README.md").read_text()
    assert f"at most {gltf.GLTF_NODE_LIMIT:,} nodes" in readme
    assert f"at most {gltf.GLTF_INSTANCE_LIMIT:,} instances" in readme
    assert f"at most {gltf.GLTF_DEPTH_LIMIT}\nlevels deep" in readme
