"""Hypothesis strategies for hostile input, built on strategies.py's valid scenes (the fuzzers).

Scene files (a valid scene's TOML, then values replaced by wrong or absurd ones, keys added
and removed, the text cut, a BOM, bytes that are not UTF-8), lesson folders (step files with
generated ``[step]`` tables), field paths, compare texts, glTF documents, and whole command
lines of flags and values. Each strategy draws mostly near the valid (so that the checks deep
inside are reached) and sometimes far from it.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

from hypothesis import strategies as st
from strategies import scenes

from pv112demo.compare import PRESETS
from pv112demo.materials import presets
from pv112demo.scene import SHAPES, TERMS, dumps_scene

# --- values --------------------------------------------------------------------------------

#: Text with what breaks messages and layouts: controls, separators, quotes, long runs.
nasty_text = st.one_of(
    st.text(max_size=12),
    st.sampled_from(["", " ", "\x1b[2J", "a\nb", "\t", "\u2028", "\x00", "\"'", "\\", "ž",
                     "\ufeff", "x" * 300, "torus", "brass", "phong", "world", "[1, 2]",
                     "lights[3].enabled", "\udcff"]),
)
#: Numbers at and beyond every edge a field has.
nasty_numbers = st.one_of(
    st.integers(-3, 300), st.integers(-(2**70), 2**70), st.just(10**400),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-30, 1e-31, 5e-324, 1e308, -1e308, 128.0, 128.5, 180.0,
                     90.0, 90.0001, 1e6, 1e6 + 1, 2.0**31]),
)
scalar = st.one_of(st.booleans(), nasty_numbers, nasty_text)
nasty_value = st.recursive(
    scalar, lambda inner: st.one_of(st.lists(inner, max_size=5),
                                    st.dictionaries(st.sampled_from(["a", "x", "cs", "en"]),
                                                    inner, max_size=2)),
    max_leaves=8)


# --- TOML text -----------------------------------------------------------------------------

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def toml_key(key: str) -> str:
    return key if _BARE.match(key) else toml_string(key)


def toml_string(text: str) -> str:
    out = []
    for ch in text:
        code = ord(ch)
        if ch in "\"\\":
            out.append("\\" + ch)
        elif code < 0x20 or code == 0x7F or 0xD800 <= code <= 0xDFFF:
            out.append(f"\\u{code:04x}" if code < 0xD800 else "\\ufffd")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return toml_string(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{toml_key(k)} = {toml_value(v)}" for k, v in value.items()) \
            + " }"
    raise TypeError(type(value))


def toml_doc(doc: dict) -> str:
    """A document as TOML: scalars first, then [tables] and [[arrays of tables]]."""
    head, tail = [], []
    for key, value in doc.items():
        if isinstance(value, dict):
            tail.append(f"[{toml_key(key)}]")
            tail += [f"{toml_key(k)} = {toml_value(v)}" for k, v in value.items()]
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for item in value:
                tail.append(f"[[{toml_key(key)}]]")
                tail += [f"{toml_key(k)} = {toml_value(v)}" for k, v in item.items()]
        else:
            head.append(f"{toml_key(key)} = {toml_value(value)}")
    return "\n".join(head + tail) + "\n"


# --- scene documents -----------------------------------------------------------------------


def scene_doc(scene) -> dict:
    import tomllib

    return tomllib.loads(dumps_scene(scene))


@st.composite
def mutated_doc(draw, doc: dict, mesh_names: tuple[str, ...] = ()) -> dict:
    """``doc`` with a few of its values replaced, keys removed or added (nothing, sometimes)."""
    doc = json.loads(json.dumps(doc, allow_nan=True))  # a deep copy
    for _ in range(draw(st.integers(0, 3))):
        tables = [k for k, v in doc.items() if isinstance(v, dict)]
        what = draw(st.sampled_from(["replace", "replace", "replace", "remove", "add",
                                     "lights", "path", "table"]))
        if what == "lights":
            light = doc.get("lights", [{}])[0] if doc.get("lights") else {}
            doc["lights"] = [dict(light) for _ in range(draw(st.sampled_from([0, 1, 8, 9])))]
            continue
        if what == "path":
            model = doc.setdefault("model", {})
            model.pop("shape", None)
            model["path"] = draw(st.sampled_from(mesh_names or ("none.obj",)) | nasty_text)
            continue
        if what == "table":
            doc[draw(st.sampled_from([*tables, "camera", "step", "modle"]))] = \
                draw(nasty_value)
            continue
        if not tables:
            doc[draw(nasty_text)] = draw(nasty_value)
            continue
        table = doc[draw(st.sampled_from(tables))]
        keys = sorted(table)
        if what == "add" or not keys:
            table[draw(st.sampled_from(["preset", "shape", "glow", "enabled"]) | nasty_text)] = \
                draw(nasty_value)
        elif what == "remove":
            table.pop(draw(st.sampled_from(keys)))
        else:
            key = draw(st.sampled_from(keys))
            old = table[key]
            if isinstance(old, list) and old and draw(st.booleans()):
                old = list(old)
                old[draw(st.integers(0, len(old) - 1))] = draw(nasty_value)
                table[key] = old
            else:
                table[key] = draw(nasty_value)
    return doc


@st.composite
def file_bytes(draw, text: str) -> bytes:
    """The text as a file: usually as it is, sometimes with a BOM, cut, or bytes broken."""
    data = text.encode("utf-8", "surrogatepass")
    how = draw(st.sampled_from(["as_is"] * 6 + ["bom", "cut", "byte", "nul"]))
    if how == "bom":
        return b"\xef\xbb\xbf" + data
    if how == "cut" and data:
        return data[:draw(st.integers(0, len(data) - 1))]
    if how == "byte" and data:
        k = draw(st.integers(0, len(data) - 1))
        return data[:k] + bytes([draw(st.integers(0, 255))]) + data[k + 1:]
    if how == "nul":
        return data + b"\0"
    return data


@st.composite
def scene_files(draw, mesh_names: tuple[str, ...] = ()) -> bytes:
    """A scene file's bytes: a valid scene of strategies.py, then maybe broken."""
    doc = draw(mutated_doc(scene_doc(draw(scenes())), mesh_names))
    return draw(file_bytes(toml_doc(doc)))


# --- lessons -------------------------------------------------------------------------------


def texts(lists: bool = False) -> st.SearchStrategy:
    one = st.lists(nasty_text, min_size=1, max_size=4) if lists else nasty_text
    good = st.lists(st.sampled_from(["a", "b", "c"]), min_size=2, max_size=3) if lists \
        else st.sampled_from(["Útlum", "Attenuation", "Spot"])
    return st.one_of(
        st.fixed_dictionaries({"cs": good, "en": good}),
        st.fixed_dictionaries({"cs": one, "en": one}),
        st.dictionaries(st.sampled_from(["cs", "en", "de"]), one, max_size=3),
        nasty_value)


@st.composite
def step_tables(draw) -> dict:
    table = {"title": draw(texts()), "caption": draw(texts())}
    optional = {
        "slide": st.integers(-1, 1000) | nasty_value,
        "demo": st.sampled_from(["material", "position"]) | nasty_text,
        "page": st.sampled_from(["material", "spot", "lmodel"]) | nasty_text,
        "layout": st.sampled_from(["tutor", "compare", "components"]) | nasty_text,
        "compare": compare_texts(),
        "labels": texts(lists=True),
        "probe": st.lists(st.floats(-0.5, 1.5), min_size=2, max_size=2) | nasty_value,
        "explain": st.booleans() | nasty_value,
        "panel": st.booleans() | nasty_value,
    }
    for key in draw(st.lists(st.sampled_from(sorted(optional)), max_size=5, unique=True)):
        table[key] = draw(optional[key])
    if draw(st.integers(0, 9)) == 0:
        table.pop(draw(st.sampled_from(["title", "caption"])))
    return table


@st.composite
def good_step_tables(draw) -> dict:
    """A [step] table a lecturer might write (so that the step's scene and rules are reached)."""
    text = st.sampled_from(["Útlum", "Odrazivost", "Spot", "Phong vs Blinn", "A caption."])
    table = {"title": {"cs": draw(text), "en": draw(text)},
             "caption": {"cs": draw(text), "en": draw(text)},
             "demo": draw(st.sampled_from(["material", "position"])),
             "page": draw(st.sampled_from(["material", "spot", "lmodel"]))}
    layout = draw(st.sampled_from(["tutor", "tutor", "compare", "components"]))
    table["layout"] = layout
    if layout == "compare":
        table["compare"] = draw(compare_texts())
    elif layout == "tutor" and draw(st.booleans()):
        table["probe"] = draw(st.lists(st.floats(0, 1), min_size=2, max_size=2))
    if draw(st.booleans()):
        table["slide"] = draw(st.integers(1, 60))
    return table


@st.composite
def step_files(draw, mesh_names: tuple[str, ...] = ()) -> bytes:
    doc = draw(mutated_doc(scene_doc(draw(scenes())), mesh_names)) \
        if draw(st.booleans()) else {}
    if draw(st.integers(0, 15)):
        doc["step"] = draw(good_step_tables() if draw(st.integers(0, 4)) else step_tables())
    return draw(file_bytes(toml_doc(doc)))


@st.composite
def lesson_folders(draw, mesh_names: tuple[str, ...] = ()) -> dict[str, bytes]:
    """File name -> bytes of a lesson folder (steps, and a file that is not a step)."""
    count = draw(st.integers(1, 3))
    names = [f"{k + 1:02d}-{draw(st.sampled_from(['a', 'b', 'krok']))}.toml"
             for k in range(count)]
    files = {name: draw(step_files(mesh_names)) for name in names}
    if draw(st.booleans()):
        files["notes.md"] = b"not a step\n"
    return files


# --- field paths and comparisons -----------------------------------------------------------

PATH_NAMES = ("camera", "eye", "fovy", "lights", "position", "enabled", "material",
              "shininess", "preset", "model", "picked_vertex", "shape", "tessellation",
              "shading", "terms", "toon_colors", "mode", "back_material", "world_view",
              "light_model", "two_side", "attenuation", "spot_cutoff", "glow")


@st.composite
def field_paths(draw) -> str:
    """Mostly paths of the scene's grammar (names and indices), valid or not; sometimes junk."""
    if draw(st.integers(0, 9)) == 0:
        return draw(nasty_text)
    parts = []
    for k in range(draw(st.integers(1, 4))):
        name = draw(st.sampled_from(PATH_NAMES) | st.text(alphabet="ab_.[]0", max_size=4))
        parts.append(("." if k else "") + name)
        if draw(st.integers(0, 3)) == 0:
            parts.append(f"[{draw(st.sampled_from([0, 1, 3, 7, 8, 9, 2**40]))}]")
    return "".join(parts)


KNOWN_PATHS = ("material.shininess", "lights[0].position[3]", "lights[0].enabled",
               "lights[3].enabled", "model.picked_vertex", "model.shape", "model.normals",
               "model.tessellation", "model.normal_matrix", "shading.mode", "shading.terms",
               "shading.toon_colors[1]", "camera.fovy", "camera.near", "material.preset",
               "back_material.preset", "light_model.two_side", "model.scale[0]",
               "lights[0].spot_cutoff", "model.path", "model.surface")
#: Paths the valid values above are drawn for (every kind of field).
VALID_PATHS = ("material.shininess", "lights[0].position[3]", "lights[0].enabled",
               "model.picked_vertex", "model.shape", "model.normals", "model.normal_matrix",
               "shading.mode", "shading.specular", "shading.terms", "shading.toon_colors[1]",
               "camera.fovy", "material.preset", "light_model.two_side", "model.scale[0]",
               "lights[0].spot_cutoff", "lights[0].attenuation", "material.diffuse",
               "model.show_normals", "lights[0].spot_exponent", "model.normal_length",
               "shading.background", "light_model.local_viewer", "lights[0].space")
VALUE_WORDS = ("8", "64", "128", "900", "-1", "999999", "0", "1", "0.5", "true", "false",
               "nan", "inf", "1e400", "[1, 0, 0]", "[4, 4]", "[]", '["specular"]',
               '"model"', "model", "inverse_transpose", "phong", "toon", "flat", "teapot",
               "prism", "brass", "ruby", "x", "exact", "\x1b[31m", "[1,", "'", '"a,b"',
               *sorted(SHAPES)[:3], *sorted(presets())[:3], *TERMS[:2])


def valid_words(path: str) -> st.SearchStrategy[str]:
    """Values a field allows, written as in a scene file (from the field's own kind)."""
    from pv112demo import fields
    from pv112demo.kinds import Choice, Flag, NumberLists, Numbers, Real, Subset, Whole

    if path in ("material.preset", "back_material.preset"):
        return st.sampled_from(sorted(presets()))
    fi = fields.info(path)
    kind = fi.real if fi.real is not None and fi.index is not None else fi.kind
    if fi.index is not None and isinstance(kind, NumberLists):
        kind = kind.inner  # shading.toon_colors[1]: one of the lists

    def real(r: Real) -> st.SearchStrategy[float]:
        hi = min(r.high, 1e6)
        return st.one_of(st.floats(r.low, hi, exclude_min=r.low_open, exclude_max=r.high_open),
                         st.sampled_from(r.extra or (r.low,)))

    if isinstance(kind, Real):
        return real(kind).filter(lambda x: kind.check(x)).map(repr)
    if isinstance(kind, Whole):
        return st.integers(kind.low, min(kind.high, 10**6)).map(str)
    if isinstance(kind, Flag):
        return st.sampled_from(["true", "false"])
    if isinstance(kind, Choice):
        return st.sampled_from(kind.options)
    if isinstance(kind, Subset):
        return st.lists(st.sampled_from(kind.options), unique=True).map(
            lambda xs: "[" + ", ".join(json.dumps(x) for x in xs) + "]")
    if isinstance(kind, Numbers):
        return st.lists(real(kind.element), min_size=kind.length, max_size=kind.length).map(
            lambda xs: "[" + ", ".join(map(repr, xs)) + "]")
    if isinstance(kind, NumberLists):
        return st.just("[" + ", ".join(["[0.5, 0.5, 0.5]"] * kind.count) + "]")
    return st.sampled_from(VALUE_WORDS)


@st.composite
def compare_texts(draw) -> str:
    """``PATH=V1,V2,...``: the lecture's, valid values of known paths (half the time, so that
    the comparison is made and checked against the scene), plausible or wrong ones, junk."""
    kind = draw(st.integers(0, 9))
    if kind == 0:
        return draw(st.sampled_from(list(PRESETS.values())))
    if kind == 1:
        return draw(nasty_text)
    if kind <= 5:
        path = draw(st.sampled_from(VALID_PATHS))
        values = draw(st.lists(valid_words(path), min_size=1, max_size=4))
        return f"{path}={','.join(values)}"
    path = draw(st.sampled_from(KNOWN_PATHS) | field_paths())
    values = draw(st.lists(st.sampled_from(VALUE_WORDS) | nasty_text, min_size=0,
                           max_size=draw(st.sampled_from([3, 10, 30]))))
    return f"{path}{draw(st.sampled_from(['=', '=', ' = ', '']))}{','.join(values)}"


# --- glTF documents ------------------------------------------------------------------------


@st.composite
def gltf_docs(draw) -> dict:
    """A small glTF document: half the time a valid tree of nodes drawing a triangle (moved,
    turned, scaled), else a node graph of any shape; buffers local, remote, missing or inline;
    extensions; then maybe a part replaced by junk."""
    import base64

    import numpy as np

    triangle = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32).tobytes()
    n = draw(st.integers(1 if draw(st.booleans()) else 0, 8))
    valid = draw(st.booleans())
    index = st.integers(-1, n + 1)
    nodes: list[dict] = [{} for _ in range(n)]
    roots: list = []
    for k, node in enumerate(nodes):
        if valid:  # a tree: each node's parent is an earlier node, or none (a root)
            parent = draw(st.integers(-1, k - 1))
            if parent < 0:
                roots.append(k)
            else:
                nodes[parent].setdefault("children", []).append(k)
            if draw(st.integers(0, 2)):
                node["mesh"] = 0
        else:
            if draw(st.booleans()):
                node["mesh"] = draw(st.sampled_from([0, 0, 0, 1, -1, "0"]))
            if draw(st.booleans()):
                node["children"] = draw(st.lists(index, max_size=3))
        transform = draw(st.integers(0, 5))
        if transform == 0:
            node["matrix"] = draw(st.lists(st.floats(-1e3, 1e3) | nasty_numbers.filter(
                lambda x: isinstance(x, float)), min_size=16, max_size=16))
        elif transform == 1:
            node[draw(st.sampled_from(["scale", "translation"]))] = draw(
                st.lists(st.floats(-1e3, 1e3) | st.sampled_from([0.0, 1e300]), min_size=3,
                         max_size=3))
        elif transform == 2:
            node["rotation"] = draw(st.lists(st.floats(-1, 1), min_size=4, max_size=4))
    if not valid:
        roots = draw(st.lists(index, max_size=4))
    uri = draw(st.sampled_from([
        "data:application/octet-stream;base64," + base64.b64encode(triangle).decode()] * 4
        + ["tri.bin", "tri.bin", "http://example.com/tri.bin", "../tri.bin", "missing.bin",
           "/etc/hostname", "data:,", "tri.bin#x"]))
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"uri": uri, "byteLength": 36}],
        "bufferViews": [{"buffer": 0, "byteLength": 36 if valid else draw(
            st.sampled_from([36, 12, 1000]))}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0},
                                    "mode": draw(st.sampled_from([4, 4, 4, 4, 5, 6, 0]))}]
                    * draw(st.integers(1 if valid else 0, 3))}],
        "nodes": nodes,
        "scenes": [{"nodes": roots}],
    }
    if not valid:
        doc["accessors"][0]["count"] = draw(st.sampled_from([3, 0, 4, 10**9]))
        doc["accessors"][0]["componentType"] = draw(st.sampled_from([5126, 5123, 1]))
    if draw(st.booleans()):
        doc["scene"] = 0 if valid else draw(st.sampled_from([0, 1, -1]))
    if draw(st.integers(0, 4)) == 0:
        ext = draw(st.sampled_from(["KHR_draco_mesh_compression", "KHR_materials_unlit",
                                    "EXT_meshopt_compression", "KHR_mesh_quantization"]))
        doc["extensionsUsed"] = [ext]
        if draw(st.booleans()):
            doc["extensionsRequired"] = [ext]
    for _ in range(0 if valid and draw(st.booleans()) else draw(st.integers(0, 2))):
        key = draw(st.sampled_from(sorted(doc)))
        doc[key] = draw(nasty_value)
    return doc


# --- command lines -------------------------------------------------------------------------


def flag_values(folder: Path) -> dict[str, st.SearchStrategy]:
    """Each flag of the command line with the values it is tried with (files in ``folder``)."""
    size = st.one_of(st.tuples(st.integers(1, 160), st.integers(1, 120)).map(
        lambda s: f"{s[0]}x{s[1]}"), st.sampled_from(["0x0", "8193x2", "64X48", "x", "-1x5",
                                                      "64x48x1", "\x1b"]))
    return {
        "--demo": st.sampled_from(["material", "position", "Material", ""]),
        "--scene": st.sampled_from([str(folder / n) for n in ("s0.toml", "s1.toml", "s2.toml",
                                                              "missing.toml", "fifo.toml",
                                                              "dir.toml")] + ["~nobody/x"]),
        "--screenshot": st.sampled_from([str(folder / "out.png"), str(folder / "out2.png"),
                                         str(folder / "kept.png"), str(folder / "no/x.png"),
                                         str(folder / "o.jpg"), str(folder / "dir.toml")]),
        "--view": st.sampled_from(["screen", "world", "window", "compare", "components",
                                   "side"]),
        "--compare": compare_texts(),
        "--probe": st.one_of(st.tuples(st.integers(0, 170), st.integers(0, 130)).map(
            lambda p: f"{p[0]},{p[1]}"), st.sampled_from(["-1,0", "1", "a,b", "1,2,3"])),
        "--terms": st.lists(st.sampled_from([*TERMS, "glow", ""]), max_size=4).map(",".join),
        "--size": size,
        "--ui-scale": st.sampled_from(["1", "0.5", "4", "4.01", "nan", "inf", "-1", "x"]),
        "--lang": st.sampled_from(["cs", "en", "de"]),
        "--lesson": st.sampled_from([str(folder / "lesson"), "pv112-05", str(folder / "none"),
                                     str(folder / "s0.toml")]),
        "--step": st.sampled_from(["1", "2", "3", "0", "27", "-1", "x"]),
        "--export": st.sampled_from([str(folder / "export"), str(folder / "kept.png"),
                                     str(folder / "no/deeper")]),
        "--window": st.sampled_from(["glfw", "headless", "sdl"]),
    }


BARE_FLAGS = ("--json", "--overwrite", "--print-shader", "--fullscreen")


@st.composite
def plausible_command_lines(draw, folder: Path) -> list[str]:
    """A command line someone would type: one end (print the shader, a screenshot of a view,
    a probe, an export) with flags that go with it, mostly valid values."""
    size = st.tuples(st.integers(1, 120), st.integers(1, 90)).map(lambda s: f"{s[0]}x{s[1]}")
    scene = st.sampled_from([str(folder / n) for n in ("s0.toml", "s1.toml", "s3.toml")])
    end = draw(st.sampled_from(["shader", "screen", "world", "compare", "components", "probe",
                                "probe", "lesson_shot", "export", "window"]))
    argv: list[str] = []
    lesson = end in ("lesson_shot", "export") or (end == "shader" and draw(st.booleans()))
    if lesson:
        argv += ["--lesson", str(folder / "lesson")]
        if end != "export" and draw(st.booleans()):
            argv += ["--step", draw(st.sampled_from(["1", "2"]))]
    else:
        if draw(st.booleans()):
            argv += ["--scene", draw(scene)]
        else:
            argv += ["--demo", draw(st.sampled_from(["material", "position"]))]
        if draw(st.integers(0, 3)) == 0:
            argv += ["--terms", ",".join(draw(st.lists(st.sampled_from(TERMS), unique=True)))]
    if end == "shader":
        argv.append("--print-shader")
    elif end in ("screen", "world", "compare", "components", "window", "lesson_shot"):
        view = "window" if end == "lesson_shot" and draw(st.booleans()) else \
            "screen" if end == "lesson_shot" else end
        argv += ["--screenshot", str(folder / "out.png"), "--view", view,
                 "--size", draw(size)]
        if view == "compare" and not lesson:
            argv += ["--compare", draw(compare_texts())]
        if view == "window" and not lesson and draw(st.booleans()):
            argv += ["--probe", "10,10"]
    elif end == "probe":
        argv += ["--probe", f"{draw(st.integers(0, 60))},{draw(st.integers(0, 40))}",
                 "--size", draw(size)]
        if draw(st.booleans()):
            argv.append("--json")
    elif end == "export":
        argv += ["--export", str(folder / "export"), "--size", draw(size)]
    if draw(st.booleans()):
        argv += ["--lang", draw(st.sampled_from(["cs", "en"]))]
    if draw(st.integers(0, 4)) == 0:
        argv += ["--ui-scale", draw(st.sampled_from(["0.5", "1.5", "4"]))]
    if draw(st.integers(0, 5)) == 0:  # one thing wrong
        values = flag_values(folder)
        flag = draw(st.sampled_from(sorted(values)))
        argv += [flag, draw(values[flag])]
    return argv


@st.composite
def command_lines(draw, folder: Path) -> list[str]:
    """A command line: mostly a plausible one (:func:`plausible_command_lines`); else flags
    in any order, with values near and far from the valid ones.

    The most expensive ends (a whole window's screenshot, an export of the 26-step lesson)
    are drawn rarely, so that the budget buys many command lines.
    """
    if draw(st.integers(0, 9)) < 6:
        return draw(plausible_command_lines(folder))
    values = flag_values(folder)
    chosen = draw(st.lists(st.sampled_from(sorted(values) + list(BARE_FLAGS) * 2),
                           max_size=6, unique=True))
    argv: list[str] = []
    for flag in chosen:
        argv.append(flag)
        if flag in values:
            argv.append(draw(values[flag]))
    if draw(st.integers(0, 19)) == 0:
        argv.insert(draw(st.integers(0, len(argv))), draw(st.sampled_from(
            ["--nope", "-x", "positional", "--", "--scene"])))
    if "--view" in argv and argv[argv.index("--view") + 1] == "window" and draw(st.booleans()):
        argv[argv.index("--view") + 1] = "screen"  # half as often: a whole window is slow
    if "--export" in argv and "pv112-05" in argv:
        argv[argv.index("pv112-05")] = str(folder / "lesson")  # 26 windows: too slow here
    return argv
