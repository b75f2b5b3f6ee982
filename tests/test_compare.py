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
