"""Scene files: the issue's example, GL defaults, round trips, and one test per kind of error."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import tomllib
from hypothesis import given
from hypothesis import strategies as st
from strategies import scenes

from pv112demo import fields
from pv112demo.materials import presets
from pv112demo.scene import (
    Light,
    Material,
    Scene,
    SceneError,
    _toml_value,
    dumps_scene,
    load_scene,
    loads_scene,
    save_scene,
    validate_scene,
)

DATA = Path(__file__).parent / "data"


def error_of(text: str, name: str = "bad.toml") -> str:
    with pytest.raises(SceneError) as info:
        loads_scene(text, name)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(name + ":")
    return message


# --- the example and the defaults ----------------------------------------------------------


def test_issue_example_loads_as_written():
    scene = load_scene(DATA / "example.toml")
    assert scene.camera.eye == (0.0, 0.0, 3.0)
    assert scene.camera.fovy == 60.0 and scene.camera.near == 0.5 and scene.camera.far == 8.0
    (light,) = scene.lights
    assert light.position == (-2.0, 2.0, 2.0, 1.0)
    assert light.spot_direction == (1.0, -1.0, -1.0)
    assert light.spot_exponent == 30.0 and light.spot_cutoff == 180.0
    pewter = presets()["pewter"]
    assert scene.material.ambient == pewter.ambient
    assert scene.material.diffuse == pewter.diffuse
    assert scene.material.shininess == pytest.approx(9.84615)
    assert scene.material.emission == (0.0, 0.0, 0.0, 1.0)  # the file overrides the preset
    assert scene.back_material.diffuse == presets()["ruby"].diffuse
    assert scene.model.shape == "torus" and scene.model.normals == "analytic"
    assert scene.shading.mode == "gouraud" and scene.shading.specular == "blinn"


def test_empty_file_is_gl_defaults():
    scene = loads_scene("")
    assert scene == Scene()
    (light,) = scene.lights
    # Spec table 2.14 / Mesa light.c: GL_LIGHT0 is white from +z, directional.
    assert light.position == (0.0, 0.0, 1.0, 0.0)
    assert light.ambient == (0.0, 0.0, 0.0, 1.0)
    assert light.diffuse == (1.0, 1.0, 1.0, 1.0) and light.specular == (1.0, 1.0, 1.0, 1.0)
    assert light.spot_direction == (0.0, 0.0, -1.0)
    assert light.spot_exponent == 0.0 and light.spot_cutoff == 180.0
    assert light.attenuation == (1.0, 0.0, 0.0)
    m = scene.material
    assert m.ambient == (0.2, 0.2, 0.2, 1.0) and m.diffuse == (0.8, 0.8, 0.8, 1.0)
    assert m.specular == (0.0, 0.0, 0.0, 1.0) and m.emission == (0.0, 0.0, 0.0, 1.0)
    assert m.shininess == 0.0
    assert scene.light_model.ambient == (0.2, 0.2, 0.2, 1.0)
    assert not scene.light_model.local_viewer and not scene.light_model.two_side


def test_lights_after_the_first_default_to_black_as_in_gl():
    scene = loads_scene("[[lights]]\n[[lights]]\nposition = [1, 2, 3, 1]\n")
    first, second = scene.lights
    assert first.diffuse == (1.0, 1.0, 1.0, 1.0)
    assert second.diffuse == (0.0, 0.0, 0.0, 1.0) and second.specular == (0.0, 0.0, 0.0, 1.0)
    assert second.position == (1.0, 2.0, 3.0, 1.0)


def test_no_lights_at_all():
    assert loads_scene("lights = []").lights == []


def test_preset_sets_ka_kd_ks_se_and_zeroes_ke():
    m = loads_scene('[material]\npreset = "gold"').material
    gold = presets()["gold"]
    assert (m.ambient, m.diffuse, m.specular, m.shininess) == (
        gold.ambient, gold.diffuse, gold.specular, gold.shininess)
    assert m.emission == (0.0, 0.0, 0.0, 0.0)
    assert m.matching_preset() == "gold"
    m2 = loads_scene('[material]\npreset = "gold"\nshininess = 3').material
    assert m2.shininess == 3.0 and m2.matching_preset() is None


def test_every_csv_row_is_a_preset():
    csv_lines = (Path(__file__).parents[1] / "pv112demo/data/materials.csv").read_text()
    names = [line.split(",")[0] for line in csv_lines.splitlines()[1:] if line]
    assert list(presets()) == names and len(names) == 29
    # The tutor's 19 come first, shininess already in GL units (x128).
    assert presets()["pewter"].shininess == pytest.approx(9.84615)
    assert presets()["polished_silver"].shininess == pytest.approx(89.6, abs=1e-4)
    assert all(0 <= p.shininess <= 128 for p in presets().values())


# --- round trips ---------------------------------------------------------------------------


def test_example_round_trip(tmp_path):
    scene = load_scene(DATA / "example.toml")
    out = save_scene(scene, tmp_path / "again.toml")
    assert load_scene(out) == scene


@given(scenes())
def test_round_trip_any_valid_scene(scene):
    assert loads_scene(dumps_scene(scene)) == scene
    assert validate_scene(scene) == scene


#: What TOML's basic strings refuse raw: U+0000-U+001F and DEL (U+007F).
_CONTROLS = "".join(map(chr, [*range(0x20), 0x7F]))


@given(st.text(alphabet=st.sampled_from(_CONTROLS) | st.characters(codec="utf-8")))
def test_any_string_written_to_toml_reads_back_as_itself(text):
    # DEL was written raw and tomllib refused the whole file ("Illegal character '\x7f'")
    assert tomllib.loads(f"k = {_toml_value(text)}\n")["k"] == text


@pytest.mark.parametrize("char", list(_CONTROLS[1:]),
                         ids=[f"U+{ord(c):04X}" for c in _CONTROLS[1:]])
def test_a_control_character_or_del_in_a_saved_path_loads_back(tmp_path, char):
    # NUL aside: no file name holds it (the scene refuses it, saying so)
    scene = Scene()
    scene.model = dataclasses.replace(scene.model, path=str(tmp_path / f"a{char}b.obj"))
    save_scene(scene, tmp_path / "s.toml")
    assert load_scene(tmp_path / "s.toml").model.path == scene.model.path


def test_model_path_is_relative_to_the_scene_file(tmp_path):
    (tmp_path / "models").mkdir()
    mesh = tmp_path / "models" / "ball.obj"
    mesh.write_text("v 0 0 0\n")
    (tmp_path / "s.toml").write_text('[model]\npath = "models/ball.obj"\n')
    scene = load_scene(tmp_path / "s.toml")
    assert scene.model.path == str(mesh.resolve())
    sub = tmp_path / "elsewhere"
    sub.mkdir()
    save_scene(scene, sub / "copy.toml")
    assert 'path = "../models/ball.obj"' in (sub / "copy.toml").read_text()
    assert load_scene(sub / "copy.toml") == scene


def test_save_never_overwrites_silently(tmp_path):
    target = tmp_path / "mine.toml"
    target.write_text("# my work\n")
    with pytest.raises(SceneError, match="exists"):
        save_scene(Scene(), target)
    assert target.read_text() == "# my work\n"
    save_scene(Scene(), target, overwrite=True)
    assert load_scene(target) == Scene()
    assert [p.name for p in tmp_path.iterdir()] == ["mine.toml"]  # no temporary left behind


# --- one test per kind of bad file ---------------------------------------------------------


def test_missing_file(tmp_path):
    with pytest.raises(SceneError, match=r"nope\.toml: no such scene file"):
        load_scene(tmp_path / "nope.toml")


def test_directory_instead_of_file(tmp_path):
    with pytest.raises(SceneError, match="is a directory"):
        load_scene(tmp_path)


def test_not_utf8(tmp_path):
    p = tmp_path / "latin1.toml"
    p.write_bytes(b"# caf\xe9\n")
    with pytest.raises(SceneError, match="not UTF-8"):
        load_scene(p)


def test_toml_syntax_error_names_the_line():
    msg = error_of("[camera]\neye = [0, 0, 3]\nfovy = = 60\n")
    assert "TOML syntax error at line 3" in msg


def test_unknown_top_level_key():
    msg = error_of("[lihgts]\n")
    assert "unknown key 'lihgts'" in msg and "did you mean 'lights'" in msg


def test_unknown_key_in_a_table_is_never_ignored():
    msg = error_of("[[lights]]\ndifuse = [1, 1, 1, 1]\n")
    assert "unknown key 'difuse' in [lights[0]]" in msg and "did you mean 'diffuse'" in msg
    assert "allowed: position, space" in msg


def test_wrong_type():
    msg = error_of('[light_model]\nlocal_viewer = 1\n')
    assert "light_model.local_viewer = 1: not a boolean (allowed: true or false)" in msg
    msg = error_of('[material]\nshininess = "high"\n')
    assert 'material.shininess = "high": not a number (allowed: 0..128)' in msg
    msg = error_of("[material]\nshininess = true\n")
    assert "material.shininess = true: not a number" in msg


def test_wrong_length():
    msg = error_of("[[lights]]\nposition = [1, 2, 3]\n")
    assert "lights[0].position = [1, 2, 3]: has 3 elements" in msg
    assert "allowed: 4 numbers (x, y, z, w)" in msg


@pytest.mark.parametrize("side", ["material", "back_material"])
@pytest.mark.parametrize("value", ["128.0001", "129", "-1", "-0.0001", "1e+300"])
def test_shininess_beyond_0_128_is_refused(side, value):
    """GL_SHININESS is 0..128 (spec 2.14.1): a file, a typed value and a scene say so."""
    msg = error_of(f"[{side}]\nshininess = {value}\n")
    assert f"{side}.shininess = {value}: out of range (allowed: 0..128)" in msg
    with pytest.raises(SceneError, match=rf"{side}\.shininess = .*out of range"):
        fields.parse_value(f"{side}.shininess", value)
    scene = Scene()
    setattr(scene, side, dataclasses.replace(Material(), shininess=float(value)))
    with pytest.raises(SceneError, match=rf"{side}\.shininess"):
        validate_scene(scene)


@pytest.mark.parametrize("value", [0.0, 1e-3, 127.9999, 128.0])
def test_shininess_from_0_to_128_is_accepted(value):
    assert loads_scene(f"[material]\nshininess = {value!r}\n").material.shininess == value
    assert fields.parse_value("material.shininess", repr(value)) == value


def test_values_out_of_range():
    msg = error_of("[[lights]]\nspot_cutoff = 95\n")
    assert "lights[0].spot_cutoff = 95: out of range (allowed: 0..90, or 180 (180 = not a spot))" \
        in msg
    msg = error_of("[material]\ndiffuse = [0.5, 1.5, 0.5, 1]\n")
    assert "material.diffuse = [0.5, 1.5, 0.5, 1]: element 1 (1.5) is out of range" in msg
    msg = error_of("[[lights]]\nposition = [0, 0, 1, 2]\n")
    assert "element 3 (2) is out of range" in msg and "0 directional, 0 < w <= 1" in msg
    msg = error_of("[[lights]]\nattenuation = [1, -0.5, 0]\n")
    assert "lights[0].attenuation" in msg and "element 1 (-0.5) is out of range" in msg
    msg = error_of("[[lights]]\nspot_exponent = 129\n")
    assert "lights[0].spot_exponent = 129: out of range (allowed: 0..128)" in msg
    msg = error_of("[camera]\nfovy = 180\n")
    assert "camera.fovy = 180: out of range (allowed: at least 0.001 and less than 180)" in msg


def test_nan_and_infinity():
    msg = error_of("[material]\nshininess = nan\n")
    assert "material.shininess = nan: NaN is not a value" in msg
    msg = error_of("[[lights]]\nposition = [inf, 0, 0, 1]\n")
    assert "lights[0].position = [inf, 0, 0, 1]: infinity is not a value" in msg


def test_unknown_preset():
    msg = error_of('[material]\npreset = "pewtre"\n')
    assert 'material.preset = "pewtre": unknown (did you mean "pewter"?)' in msg
    assert '"brass", "bronze"' in msg


def test_unknown_modes():
    msg = error_of('[shading]\nmode = "goraud"\n')
    assert 'shading.mode = "goraud": unknown (did you mean "gouraud"?)' in msg
    assert 'allowed: "gouraud", "phong", "flat", "toon"' in msg
    msg = error_of('[shading]\nspecular = "cook-torrance"\n')
    assert 'allowed: "blinn", "phong"' in msg
    msg = error_of('[[lights]]\nspace = "object"\n')
    assert 'allowed: "world", "eye"' in msg
    msg = error_of('[model]\nshape = "donut"\n')
    assert 'model.shape = "donut": unknown' in msg and '"torus"' in msg


def test_more_than_eight_lights():
    msg = error_of("[[lights]]\n" * 9)
    assert "lights = \"<9 lights>\": too many lights (allowed: at most 8" in msg


def test_degenerate_camera():
    assert "camera.center = [0.0, 0.0, 3.0]: equals camera.eye" in error_of(
        "[camera]\neye = [0, 0, 3]\ncenter = [0, 0, 3]\n")
    assert "camera.up = [0.0, 0.0, 2.0]: is parallel to the view direction" in error_of(
        "[camera]\nup = [0, 0, 2]\n")
    assert "camera.far = 0.4: is not beyond near (0.5)" in error_of("[camera]\nfar = 0.4\n")
    # far == near: a projection of zero depth (gluPerspective divides by near - far)
    assert "camera.far = 0.5: is not beyond near (0.5)" in error_of("[camera]\nfar = 0.5\n")


def test_model_rules(tmp_path):
    assert "given together with model.shape" in error_of(
        '[model]\nshape = "torus"\npath = "x.obj"\n')
    assert "a mesh file has no analytic normals" in error_of(
        '[model]\npath = "x.obj"\nnormals = "analytic"\n')
    assert "a built-in shape has no file normals" in error_of('[model]\nnormals = "file"\n')
    msg = error_of('[model]\nshape = "torus"\ntessellation = [2, 28]\n')
    assert "model.tessellation = [2, 28]: does not fit the shape" in msg
    assert "sides 3..1024, rings 3..1024" in msg


def test_not_a_table():
    assert "camera = 3: not a table" in error_of("camera = 3\n")
    assert "lights = 3: not an array of tables" in error_of("lights = 3\n")


def test_toon_thresholds_must_descend():
    assert "not descending" in error_of("[shading]\ntoon_thresholds = [0.2, 0.5, 0.9]\n")


def test_validate_in_memory_scene():
    scene = Scene(lights=[dataclasses.replace(Light(), spot_cutoff=120.0)])
    with pytest.raises(SceneError, match=r"lights\[0\]\.spot_cutoff = 120\.0: out of range"):
        validate_scene(scene)
    assert validate_scene(Scene(material=Material.from_preset("jade"))).material.matching_preset() \
        == "jade"


def test_model_transform_and_drawn_normals_load_and_save(tmp_path):
    scene = loads_scene('[model]\nshape = "sphere"\nscale = [2, -0.5, 1]\n'
                        'translation = [0.5, 0, -1]\nnormal_matrix = "model"\n'
                        'show_normals = "both"\nnormal_length = 0.3\npicked_vertex = 7\n')
    m = scene.model
    assert (m.scale, m.translation) == ((2.0, -0.5, 1.0), (0.5, 0.0, -1.0))
    assert (m.normal_matrix, m.show_normals, m.normal_length, m.picked_vertex) == \
        ("model", "both", 0.3, 7)
    save_scene(scene, tmp_path / "s.toml")
    assert load_scene(tmp_path / "s.toml") == scene
    # what a file leaves out: no scale, the right normal matrix, nothing drawn
    d = Scene().model
    assert (d.scale, d.translation, d.normal_matrix, d.show_normals, d.picked_vertex) == \
        ((1.0, 1.0, 1.0), (0.0, 0.0, 0.0), "inverse_transpose", "none", -1)


@pytest.mark.parametrize("text,expected", [
    ("scale = [2, 0, 1]", "model.scale = [2, 0, 1]: element 1 (0) is out of range (allowed: 3 "
     "factors (x, y, z), each -1000..1000, magnitude at least 0.001 (not 0))"),
    ("scale = [2, 1e-4, 1]", "element 1 (0.0001) is out of range"),
    ("scale = [2, 1]", "model.scale = [2, 1]: has 2 elements"),
    ("scale = [2, inf, 1]", "infinity is not a value"),
    ("translation = [0, nan, 0]", "NaN is not a value"),
    ('normal_matrix = "inverse_tranpose"', 'model.normal_matrix = "inverse_tranpose": unknown '
     '(did you mean "inverse_transpose"?) (allowed: "inverse_transpose", "model", "none")'),
    ('show_normals = "all"', 'allowed: "none", "face", "vertex", "both"'),
    ("normal_length = 0", "model.normal_length = 0: out of range (allowed: greater than 0"),
    ("picked_vertex = -2", "model.picked_vertex = -2: out of range (allowed: an integer -1.."),
    ("picked_vertex = 1.5", "model.picked_vertex = 1.5: not an integer"),
])
def test_bad_model_transform_and_normals_are_one_line_errors(text, expected):
    assert expected in error_of(f"[model]\n{text}\n")


@pytest.mark.parametrize("name", ["normal_matrix", "weighting"])
def test_normals_lab_scenes_load_and_round_trip(name, tmp_path):
    from pv112demo.meshes import WEIGHTING_VERTEX, check_picked_vertex, mesh_for_model

    scene = load_scene(Path(__file__).parents[1] / "assets" / "scenes" / f"{name}.toml")
    check_picked_vertex(scene.model, mesh_for_model(scene.model, scene.shading.mode))
    save_scene(scene, tmp_path / "s.toml")
    assert load_scene(tmp_path / "s.toml") == scene
    if name == "weighting":
        assert (scene.model.shape, scene.model.picked_vertex) == ("prism", WEIGHTING_VERTEX)
    else:
        assert scene.model.scale == (2.0, 0.5, 1.0) and scene.model.show_normals == "vertex"
