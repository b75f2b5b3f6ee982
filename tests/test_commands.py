"""The command window's text: the tutors' lines, one aligned number format, the state's."""

from __future__ import annotations

import dataclasses

import pytest

from pv112demo.commands import cells, command_text, exact_value, format_value
from pv112demo.scene import Light, Material, load_scene
from pv112demo.transforms import axis_angle_quaternion

MATERIAL_TOP = """\
GLfloat light_pos[] = { -2.00 ,  2.00 ,  2.00 ,  1.00 };
GLfloat light_Ka[]  = {  0.00 ,  0.00 ,  0.00 ,  1.00 };
GLfloat light_Kd[]  = {  1.00 ,  1.00 ,  1.00 ,  1.00 };
GLfloat light_Ks[]  = {  1.00 ,  1.00 ,  1.00 ,  1.00 };
glLightfv(GL_LIGHT0, GL_POSITION, light_pos);
glLightfv(GL_LIGHT0, GL_AMBIENT, light_Ka);
glLightfv(GL_LIGHT0, GL_DIFFUSE, light_Kd);
glLightfv(GL_LIGHT0, GL_SPECULAR, light_Ks);
""" + "MODEL\n"

MODEL = """\
glTranslatef(  0.00 ,  0.00 ,  0.00 );
glRotatef( 0.00 , 0.00 , 0.00 , 1.00 );
glScalef(  1.00 ,  1.00 ,  1.00 );"""
MATERIAL_TOP = MATERIAL_TOP.replace("MODEL", MODEL)

MATERIAL_PAGE = """\
GLfloat material_Ka[] = {  0.11 ,  0.06 ,  0.11 ,  1.00 };
GLfloat material_Kd[] = {  0.43 ,  0.47 ,  0.54 ,  1.00 };
GLfloat material_Ks[] = {  0.33 ,  0.33 ,  0.52 ,  1.00 };
GLfloat material_Ke[] = {  0.00 ,  0.00 ,  0.00 ,  0.00 };
GLfloat material_Se = 10.00 ;
glMaterialfv(GL_FRONT, GL_AMBIENT, material_Ka);
glMaterialfv(GL_FRONT, GL_DIFFUSE, material_Kd);
glMaterialfv(GL_FRONT, GL_SPECULAR, material_Ks);
glMaterialfv(GL_FRONT, GL_EMISSION, material_Ke);
glMaterialf(GL_FRONT, GL_SHININESS, material_Se);"""

SPOT_PAGE = """\
GLfloat spot_direction[] = {  1.00 , -1.00 , -1.00 };
GLint spot_exponent = 30 ,    spot_cutoff = 180 ;
glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, spot_direction);
glLighti(GL_LIGHT0, GL_SPOT_EXPONENT, spot_exponent);
glLighti(GL_LIGHT0, GL_SPOT_CUTOFF, spot_cutoff);
GLfloat Kc =  1.00 , Kl =  0.00 , Kq =  0.00 ;
glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, Kc);
glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, Kl);
glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, Kq);"""

LMODEL_PAGE = """\
GLfloat lmodel_Ka[] = {  0.20 ,  0.20 ,  0.20 ,  1.00 };
glLightModelfv(GL_LIGHT_MODEL_AMBIENT, lmodel_Ka);
glLightModelf(GL_LIGHT_MODEL_LOCAL_VIEWER, 0.00 );
glLightModelf(GL_LIGHT_MODEL_TWO_SIDE,     0.00 );"""

POSITION = """\
GLfloat pos[4] = {  1.50 ,  1.00 ,  1.00 ,  0.00 };
        gluLookAt(  0.00 ,  0.00 ,  2.00 ,   <- eye
                    0.00 ,  0.00 ,  0.00 ,   <- center
                    0.00 ,  1.00 ,  0.00 );  <- up
glLightfv(GL_LIGHT0, GL_POSITION, pos);
""" + MODEL

POSITION_SWAPPED = """\
GLfloat pos[4] = {  1.50 ,  1.00 ,  1.00 ,  1.00 };
glLightfv(GL_LIGHT0, GL_POSITION, pos);
        gluLookAt(  0.00 ,  0.00 ,  2.00 ,   <- eye
                    0.00 ,  0.00 ,  0.00 ,   <- center
                    0.00 ,  1.00 ,  0.00 );  <- up
""" + MODEL


@pytest.fixture
def material_scene():
    return load_scene("assets/scenes/light_material.toml")


@pytest.fixture
def position_scene():
    return load_scene("assets/scenes/light_position.toml")


@pytest.mark.parametrize("page,expected", [("material", MATERIAL_PAGE), ("spot", SPOT_PAGE),
                                           ("lmodel", LMODEL_PAGE)])
def test_light_material_pages_at_start_up(material_scene, page, expected):
    assert command_text(material_scene, "material", page) == MATERIAL_TOP + expected


def test_light_positioning_at_start_up(position_scene):
    assert command_text(position_scene, "position") == POSITION


def test_swapped_light_positioning_reorders_the_calls(position_scene):
    light = position_scene.lights[0]
    position_scene.lights[0] = dataclasses.replace(light, space="eye",
                                                   position=(1.5, 1.0, 1.0, 1.0))
    assert command_text(position_scene, "position") == POSITION_SWAPPED


def test_text_follows_every_change(material_scene):
    s = material_scene
    s.lights[0] = dataclasses.replace(s.lights[0], position=(0.5, 2.0, 2.0, 0.0),
                                      spot_cutoff=45.0, attenuation=(1.0, 0.25, 0.0))
    s.material = dataclasses.replace(s.material, shininess=64.0, diffuse=(1.0, 0.0, 0.5, 1.0))
    s.light_model = dataclasses.replace(s.light_model, local_viewer=True)
    text = command_text(s, "material", "material")
    assert "GLfloat light_pos[] = {  0.50 ,  2.00 ,  2.00 ,  0.00 };" in text
    assert "GLfloat material_Kd[] = {  1.00 ,  0.00 ,  0.50 ,  1.00 };" in text
    assert "GLfloat material_Se = 64.00 ;" in text
    spot = command_text(s, "material", "spot")
    assert "GLint spot_exponent = 30 ,    spot_cutoff = 45 ;" in spot
    assert "GLfloat Kc =  1.00 , Kl =  0.25 , Kq =  0.00 ;" in spot
    assert "glLightModelf(GL_LIGHT_MODEL_LOCAL_VIEWER, 1.00 );" in command_text(s, "material",
                                                                                 "lmodel")


def test_every_number_in_one_aligned_format_and_exact_in_the_copy(material_scene):
    s = material_scene
    s.material = Material.from_preset("pewter")
    s.lights[0] = dataclasses.replace(s.lights[0], position=(-2.0, 2.0, 2.0, 0.537))
    text = command_text(s, "material", "material")
    # the tutors' two decimals, aligned, whatever the value's digits (issue 12: 0.727811
    # beside 2.00)
    assert "GLfloat material_Ka[] = {  0.11 ,  0.06 ,  0.11 ,  1.00 };" in text
    assert "GLfloat material_Se = 9.85 ;" in text
    assert "GLfloat light_pos[] = { -2.00 ,  2.00 ,  2.00 ,  0.54 };" in text
    assert "0.105882" not in text
    # the copy (and the hover) has every digit: code that draws exactly this picture
    exact = command_text(s, "material", "material", exact=True)
    assert "0.105882" in exact and "0.058824" in exact and "9.84615" in exact
    assert "0.537 };" in exact
    assert cells(s, "material")["material.ambient[0]"].exact(s) == "0.105882"
    s.lights[0] = dataclasses.replace(s.lights[0], spot_exponent=2.5)
    spot = command_text(s, "material", "spot")
    assert "GLfloat spot_exponent = 2.50" in spot
    assert "glLightf(GL_LIGHT0, GL_SPOT_EXPONENT" in spot


def test_back_material_lines_with_two_sided_lighting(material_scene):
    material_scene.light_model.two_side = True
    text = command_text(material_scene, "material", "material")
    assert "GLfloat back_Kd[] =" in text and "glMaterialfv(GL_BACK, GL_DIFFUSE, back_Kd);" in text


def test_comments_say_what_plain_gl_would_not(material_scene):
    s = material_scene
    s.lights.append(Light(position=(1, 1, 1, 1)))
    s.shading.mode = "phong"
    s.shading.specular = "phong"
    text = command_text(s, "material", "material")
    assert "/* also enabled: GL_LIGHT1" in text
    assert "per fragment (Phong shading)" in text and "(R.Eye)^Se" in text
    assert "glLightfv(GL_LIGHT1" in command_text(s, "material", "material", light_index=1)


def test_cells_read_and_write_the_scene(material_scene):
    s = material_scene
    c = cells(s, "material", "spot")
    assert c["lights[0].spot_cutoff"].get(s) == 180.0
    c["lights[0].spot_direction[1]"].set(s, 0.25)
    assert s.lights[0].spot_direction == (1.0, 0.25, -1.0)
    c["lights[0].attenuation[2]"].set(s, 0.5)
    assert s.lights[0].attenuation == (1.0, 0.0, 0.5)


def test_drag_semantics():
    s = load_scene("assets/scenes/light_material.toml")
    c = cells(s, "material", "spot")
    cutoff = c["lights[0].spot_cutoff"]
    assert cutoff.drag_value(180.0, -1) == 90.0      # one pixel down from "off"
    assert cutoff.drag_value(80.0, 11) == 180.0      # past 90: off
    assert cutoff.drag_value(10.0, -50) == 0.0       # clamped
    kd = cells(s, "material", "material")["material.diffuse[0]"]
    assert kd.drag_value(0.43, 30) == 0.73           # 0.01 per pixel, snapped
    assert kd.drag_value(0.43, 100) == 1.0
    w = cells(s, "material", "material")["lights[0].position[3]"]
    assert w.drag_value(1.0, -1) == 0.0 and w.drag_value(0.537, 1) == 1.0


def test_format_value():
    assert format_value(-2.0) == "-2.00"
    assert format_value(0.105882) == "0.11" and exact_value(0.105882) == "0.105882"
    assert format_value(10.0, "whole") == "10.00" and format_value(9.84615, "whole") == "9.85"
    assert format_value(1.0, "flag") == "1.00"
    assert format_value(30.0, "int") == "30"  # a GLint
    assert format_value(-0.001) == "0.00" and format_value(-0.0) == "0.00"  # no "-0.00"


def test_model_transform_lines_are_cells_in_gl_order(material_scene):
    s = material_scene
    s.model = dataclasses.replace(s.model, translation=(0.5, 0.0, -1.0), scale=(2.0, 0.5, 1.0),
                                  orientation=axis_angle_quaternion((0.0, 1.0, 0.0), 30.0))
    lines = command_text(s, "material").splitlines()
    k = lines.index("glTranslatef(  0.50 ,  0.00 , -1.00 );")
    assert lines[k + 1] == "glRotatef( 30.00 , 0.00 , 1.00 , 0.00 );"
    assert lines[k + 2] == "glScalef(  2.00 ,  0.50 ,  1.00 );"
    assert lines[k + 3].startswith("glEnable(GL_NORMALIZE);")  # a scale: GL needs it
    assert lines[k - 1].startswith("glLightfv(GL_LIGHT0, GL_SPECULAR")  # after the lights
    c = cells(s, "material")
    for k in range(3):
        assert f"model.translation[{k}]" in c and f"model.scale[{k}]" in c
    assert (c["model.scale[0]"].low, c["model.scale[0]"].high) == (-3.0, 3.0)
    # the wrong normal matrices are said, as what GL would not do
    s.model = dataclasses.replace(s.model, normal_matrix="model")
    assert "/* normals by M's own 3x3, not (M^-1)^T" in command_text(s, "material")
    s.model = dataclasses.replace(s.model, normal_matrix="none")
    assert "/* normals not transformed at all" in command_text(s, "position")


def test_a_quaternion_with_negative_w_prints_its_angle_in_0_to_180(material_scene):
    # (-w, -x, -y, -z) is the same 30 degrees about +y; it must not read glRotatef(330, 0, -1, 0)
    q = axis_angle_quaternion((0.0, 1.0, 0.0), 30.0)
    s = material_scene
    s.model = dataclasses.replace(s.model, orientation=tuple(-c for c in q))
    assert "glRotatef( 30.00 , 0.00 , 1.00 , 0.00 );" in command_text(s, "material").splitlines()


def test_dragging_a_scale_cell_jumps_over_zero(material_scene):
    from pv112demo.ui.state import AppState

    st = AppState.create(material_scene, "material")
    c = cells(st.scene, "material")["model.scale[1]"]
    assert st.apply(c, 0.01) and st.scene.model.scale[1] == 0.01
    assert not st.apply(c, 0.0)  # refused: a zero scale flattens the model
    assert st.scene.model.scale[1] == 0.01 and "not allowed" in st.message
    assert st.apply(c, c.drag_value(0.01, -2)) and st.scene.model.scale[1] == -0.01  # a mirror
