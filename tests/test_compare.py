"""Compare: one scene per value of a field, side by side (headless strip and window layout)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pv112demo.compare import parse_compare, split_values
from pv112demo.scene import SceneError, load_scene

ROOT = Path(__file__).resolve().parents[1]


def test_values_split_at_top_level_commas_only():
    assert split_values("8, 64,128") == ["8", "64", "128"]
    assert split_values('[1, 0, 0], [0, 1, 0], "a,b"') == ["[1, 0, 0]", "[0, 1, 0]", '"a,b"']


def test_each_variant_changes_only_its_field():
    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    c = parse_compare("material.shininess=8,64,128")
    variants = c.variants(scene)
    assert [v.label for v in variants] == ["shininess = 8", "shininess = 64", "shininess = 128"]
    for value, v in zip((8.0, 64.0, 128.0), variants):
        expected = scene.copy()
        expected.material.shininess = value
        assert v.scene == expected
    assert scene == load_scene(ROOT / "assets/scenes/light_material.toml")  # untouched


@pytest.mark.parametrize("text,message", [
    ("material.shininess", "expected PATH=V1,V2"),
    ("material.shininess=8,640", "out of range (allowed: 0..128)"),
    ("material.glow=1", "no value named 'glow'"),
    ("shading.mode=gouraud,sideways", "allowed"),
    ("material.shininess=" + ",".join(["1"] * 9), "allowed: 1 to 8"),
])
def test_bad_comparisons_are_one_line_errors(text, message):
    with pytest.raises(SceneError) as e:
        parse_compare(text)
    assert message in str(e.value) and "\n" not in str(e.value)


@pytest.mark.gl
def test_headless_strip_has_one_labelled_panel_per_value(tmp_path):
    out = tmp_path / "strip.png"
    p = subprocess.run([sys.executable, str(ROOT / "app.py"), "--view", "compare", "--compare",
                        "material.shininess=8,64,128", "--size", "200x150", "--screenshot",
                        str(out)], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert p.returncode == 0, p.stderr
    img = np.asarray(Image.open(out)).astype(int)
    label = img.shape[0] - 150
    assert img.shape[1] == 600 and 20 <= label <= 40
    panels = [img[label:, 200 * k:200 * (k + 1)] for k in range(3)]
    # each panel is the model (not blank) and differs from its neighbours (the highlight)
    for a, b in zip(panels, panels[1:]):
        assert np.abs(a - b).max() > 30
    assert all(np.abs(pn - pn[0, 0]).max() > 50 for pn in panels)
    # the label strip has text in it (bright pixels on the dark strip)
    assert (img[:label, :, :3] > 180).any(axis=2).sum() > 50


def test_compare_view_needs_compare(tmp_path):
    p = subprocess.run([sys.executable, str(ROOT / "app.py"), "--view", "compare",
                        "--screenshot", str(tmp_path / "x.png")], capture_output=True, text=True,
                       cwd=ROOT, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
    assert "--compare PATH=V1,V2" in p.stderr


def run_app(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "app.py"), *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)


@pytest.mark.gl
def test_headless_normal_matrix_compare_shows_right_against_wrong(tmp_path):
    out = tmp_path / "nm.png"
    p = run_app("--scene", "assets/scenes/normal_matrix.toml", "--view", "compare",
                "--compare", "model.normal_matrix=inverse_transpose,model", "--size", "320x240",
                "--screenshot", str(out))
    assert p.returncode == 0, p.stderr
    img = np.asarray(Image.open(out)).astype(int)
    label = img.shape[0] - 240
    right, wrong = img[label:, :320], img[label:, 320:]
    diff = np.abs(right - wrong)[..., :3].max(axis=2)
    assert (diff > 30).sum() > 2000  # the highlight and the drawn normals are elsewhere
    # the scene's own normals are drawn (cyan), and the wrong panel has the faint white ones
    def cyan(a):
        return ((a[..., 2] > 200) & (a[..., 1] > 150) & (a[..., 0] < 120)).sum()

    def grey_white(a):
        return ((np.abs(a[..., 0] - a[..., 2]) < 12) & (a[..., 0] > 110)).sum()

    assert cyan(right) > 300 and cyan(wrong) > 300
    assert grey_white(wrong) > grey_white(right) + 100


@pytest.mark.gl
def test_screenshots_honour_the_model_transform_and_drawn_normals(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text('[model]\nshape = "prism"\nscale = [1.5, -1, 1]\ntranslation = [0, 0.3, 0]\n'
                     'show_normals = "both"\npicked_vertex = 0\nnormals = "area"\n')
    plain = tmp_path / "plain.toml"
    plain.write_text('[model]\nshape = "prism"\nnormals = "area"\n')
    images = {}
    for name, path in (("scene", scene), ("plain", plain)):
        for view in ("screen", "world", "window"):
            out = tmp_path / f"{name}-{view}.png"
            p = run_app("--scene", str(path), "--view", view, "--screenshot", str(out))
            assert p.returncode == 0, p.stderr
            images[name, view] = np.asarray(Image.open(out)).astype(int)
    for view in ("screen", "world", "window"):
        assert np.abs(images["scene", view] - images["plain", view]).max() > 100, view
    # the picked vertex's three normals (red, green, violet) are on the screen view
    s = images["scene", "screen"]
    assert ((s[..., 0] > 230) & (s[..., 1] < 110) & (s[..., 2] < 110)).sum() > 20


def test_a_picked_vertex_beyond_the_mesh_is_one_line(tmp_path):
    scene = tmp_path / "bad.toml"
    scene.write_text('[model]\nshape = "prism"\npicked_vertex = 500\n')
    p = run_app("--scene", str(scene), "--screenshot", str(tmp_path / "x.png"))
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
    assert "model.picked_vertex = 500: out of range (allowed: -1..83" in p.stderr
    assert not (tmp_path / "x.png").exists()


# --- the labels in words, in both languages (issue 24, item 3) --------------------------------


@pytest.mark.parametrize("text,en,cs", [
    ("material.shininess=8,64", ["shininess = 8", "shininess = 64"],
     ["lesklost = 8", "lesklost = 64"]),
    ("lights[0].spot_cutoff=30,180", ["spot cutoff angle = 30", "spot cutoff angle = 180"],
     ["úhel ořezání = 30", "úhel ořezání = 180"]),
    ("lights[0].attenuation[2]=0,1", ["Kq = 0", "Kq = 1"], ["Kq = 0", "Kq = 1"]),
    ("light_model.two_side=false,true", ["two-sided lighting = off", "two-sided lighting = on"],
     ["oboustranné osvětlení = vypnuto", "oboustranné osvětlení = zapnuto"]),
    ("shading.specular=blinn,phong", ["Blinn-Phong model", "Phong model"],
     ["Blinn-Phongův model", "Phongův model"]),
    ("shading.mode=flat,phong", ["flat shading", "Phong shading"],
     ["ploché stínování", "Phongovo stínování"]),
    ("model.normal_matrix=inverse_transpose,model",
     ["normal matrix (M^-1)^T: right", "normal matrix M: wrong"],
     ["normálová matice (M^-1)^T: správně", "normálová matice M: špatně"]),
])
def test_compare_labels_are_words_in_both_languages(text, en, cs):
    from pv112demo import i18n

    scene = load_scene(ROOT / "assets/scenes/light_material.toml")
    variants = parse_compare(text).variants(scene)
    try:
        i18n.use("en")
        assert [v.label for v in variants] == en
        i18n.use("cs")  # the same variants renamed: a language switch needs no new ones
        assert [v.label for v in variants] == cs
    finally:
        i18n.use("en")


def test_every_field_path_has_words_and_a_second_light_is_named():
    from pv112demo import field_words
    from pv112demo.fields import paths

    # every path a comparison can name has words, but a file's path and the world view (which
    # is no comparison's panel)
    left = [p for p in paths() if field_words.field(p) == p
            and not p.startswith("world_view.") and p not in ("model.path", "model.picked_vertex",
                                                              "shading.toon_colors")]
    assert left == []
    assert field_words.field("lights[1].position[3]") == "light position w (GL_LIGHT1)"
    assert field_words.field("material.diffuse[0]") == "Kd r"
    assert field_words.field("model.nonsense") == "model.nonsense"  # no words: the path

