"""In front of a class (issue 24, item 1): presentation mode's keys, the quit question, the
black screen, the notes, the clock, and text sizes for the back of a hall measured in the
window's pixels at 1920x1080, UI scale 1 and 2."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from test_app import press as press_key
from test_app import settle
from textsize import cap_height, crop, digit_height, green

from pv112demo.lessons import load_lesson
from pv112demo.resources import LESSONS_DIR
from pv112demo.scene import TERMS
from pv112demo.ui import keys
from pv112demo.ui.layout import BAR_MOST, BAR_SHARE, BELOW_SHARE
from pv112demo.ui.presentation import (
    CAPTION_CAP,
    CODE_DIGIT_RATIO,
    CODE_EM_RATIO,
    UI_DIGIT_RATIO,
    UI_EM_RATIO,
    Presentation,
)

#: The steps' numbers by their names (steps added to the lesson move the numbers); the one
#: with a probed pixel (the reflection vector: its Explain window).
STEP_OF = {s.name: str(k + 1) for k, s in enumerate(load_lesson("pv112-05").steps)}
REFLECTION = STEP_OF["12-vektor-odrazu"]

pytestmark = pytest.mark.gl
HALL = (1920, 1080)


def press(app, name: str, ctrl: bool = False, shift: bool = False) -> None:
    mods = app.wnd.modifiers
    mods.ctrl, mods.shift = ctrl, shift
    try:
        press_key(app, getattr(app.keys, name))
    finally:
        mods.ctrl = mods.shift = False


def type_text(app, text: str) -> None:
    for ch in text:
        app.on_unicode_char_entered(ch)
    app.render_frame()
    settle(app)


# --- the keys a clicker sends ----------------------------------------------------------------


def test_arrows_and_page_keys_step_the_lesson(app_factory):
    app = app_factory("--lesson", "pv112-05")
    st = app.state
    for name, step in (("RIGHT", 1), ("DOWN", 2), ("PAGE_DOWN", 3), ("LEFT", 2), ("UP", 1),
                       ("PAGE_UP", 0)):
        press(app, name)
        assert st.step == step, name


def test_digits_then_enter_jump_to_that_step_and_touch_no_term(app_factory):
    app = app_factory("--lesson", "pv112-05")
    st = app.state
    terms = st.scene.shading.terms
    type_text(app, "12")
    assert st.presentation.jump == "12"
    assert "lesson.jump" in st.frame.rects  # the bar says where Enter goes
    assert st.scene.shading.terms == terms  # "12" used to switch terms 1 and 2
    press(app, "ENTER")
    assert st.step == 11 and st.presentation.jump == ""
    type_text(app, "99")
    press(app, "ENTER")
    assert st.step == 11 and "99" in st.message
    type_text(app, "3")
    press(app, "ESCAPE")  # a typed number is let go
    assert st.presentation.jump == "" and st.step == 11


def test_outside_a_lesson_the_digits_still_switch_the_terms(app_factory):
    app = app_factory("--demo", "material")
    press(app, "NUMBER_5")
    assert "specular" not in app.state.scene.shading.terms
    assert set(app.state.scene.shading.terms) == set(TERMS) - {"specular"}


@pytest.mark.parametrize("name", ["B", "PERIOD"])
def test_b_and_period_black_the_screen_and_back(app_factory, name):
    app = app_factory("--lesson", "pv112-05")
    press(app, name)
    assert app.state.presentation.black
    assert app.read_window()[..., :3].max() == 0  # all of it: the room looks at the lecturer
    press(app, name)
    assert not app.state.presentation.black
    assert app.read_window()[..., :3].max() > 100


def test_f5_starts_from_step_one_and_shift_f5_from_here(app_factory):
    app = app_factory("--demo", "material")
    st = app.state
    assert not st.presentation.on  # a plain window: the interface's own sizes
    press(app, "F5", shift=True)
    assert st.presentation.on and app.fullscreen
    app2 = app_factory("--lesson", "pv112-05", "--step", "5")
    press(app2, "F5", shift=True)
    assert app2.state.step == 4
    press(app2, "F5")
    assert app2.state.step == 0 and app2.state.presentation.on
    # macOS keeps F5: Ctrl (Cmd) Shift Enter and Ctrl Enter, as PowerPoint there
    press(app2, "PAGE_DOWN")
    press(app2, "ENTER", ctrl=True)
    assert app2.state.step == 1
    press(app2, "ENTER", ctrl=True, shift=True)
    assert app2.state.step == 0


def test_esc_never_quits_during_a_lesson_ctrl_q_does(app_factory):
    app = app_factory("--lesson", "pv112-05", "--step", REFLECTION)
    for _ in range(5):  # a clicker's start/stop button sends Esc
        press(app, "ESCAPE")
        assert not app.wnd.is_closing
    assert not app.state.probe.on  # the first one left probe mode
    assert "Ctrl Q" in app.state.message
    press(app, "Q", ctrl=True)
    assert app.wnd.is_closing


def test_outside_a_lesson_esc_asks_once(app_factory):
    app = app_factory("--demo", "material")
    press(app, "ESCAPE")
    assert app.state.presentation.confirm_quit and not app.wnd.is_closing
    assert "quit" in app.state.frame.rects  # the question is on the screen
    press(app, "A")  # any other key: stay
    assert not app.state.presentation.confirm_quit and not app.wnd.is_closing
    press(app, "ESCAPE")
    press(app, "ESCAPE")  # asked once, then it quits
    assert app.wnd.is_closing
    app2 = app_factory("--demo", "material")
    press(app2, "ESCAPE")
    press(app2, "ENTER")
    assert app2.wnd.is_closing


def test_esc_while_presenting_without_a_lesson_stops_presenting(app_factory):
    app = app_factory("--demo", "material")
    press(app, "F5")
    assert app.state.presentation.on and app.fullscreen
    press(app, "ESCAPE")
    assert not app.state.presentation.on and not app.fullscreen and not app.wnd.is_closing


def test_every_key_is_in_the_one_table_and_the_help_follows_the_lesson():
    lesson = dict(keys.help_rows("material", lesson=True))
    plain = dict(keys.help_rows("material", lesson=False))
    assert any("0..9" in k for k in lesson) and not any("0..9" in k for k in plain)
    assert any(k.startswith("1") for k in plain) and not any(k == "1" for k in lesson)
    for label in ("Right", "Left", "b", ".", "F5", "Shift F5", "Ctrl Q", "Ctrl N"):
        assert any(label in k.split(", ") for k in lesson), label
    assert keys.label("quit", "material") == "Ctrl Q"  # menus read the same table
    assert keys.find_char("7", "material", lesson=True).action == "jump_digit"
    assert keys.find_char("7", "material", lesson=False) is None


def test_the_last_step_offers_no_next_and_the_first_no_back(app_factory):
    app = app_factory("--lesson", "pv112-05", "--lang", "en")
    from pv112demo.ui.lesson_bar import hint

    assert "next" in hint(app.state) and "back" not in hint(app.state)
    press(app, "END")
    assert "next" not in hint(app.state) and "back" in hint(app.state)


# --- notes and the clock ---------------------------------------------------------------------


@pytest.fixture
def noted_lesson(tmp_path):
    folder = tmp_path / "lesson"
    shutil.copytree(LESSONS_DIR / "pv112-05", folder)
    step = folder / "01-osvetleni.toml"
    text = step.read_text("utf-8").replace(
        "[step]\n", '[step]\nnotes = { cs = "Začněte tažením čísla x.", '
        'en = "Start by dragging x." }\n', 1)
    step.write_text(text, "utf-8")
    return folder


def test_presenter_notes_on_a_key(app_factory, noted_lesson):
    lesson = load_lesson(noted_lesson)
    assert lesson.steps[0].notes("en") == "Start by dragging x."
    assert lesson.steps[1].notes("en") == ""
    app = app_factory("--lesson", str(noted_lesson), "--lang", "en")
    press(app, "N", ctrl=True)
    assert app.state.presentation.notes and "notes" in app.state.frame.rects
    press(app, "ESCAPE")
    assert not app.state.presentation.notes


def test_the_clock_counts_minutes_and_draws_once_a_minute(app_factory):
    now = [1000.0]
    p = Presentation(clock=lambda: now[0])
    p.start()
    assert p.clock_text() == "0:00"
    now[0] += 61 * 60
    assert p.clock_text() == "1:01"
    app = app_factory("--lesson", "pv112-05")
    app.state.presentation.clock = lambda: now[0]
    app.state.presentation.start()
    settle(app)
    assert not app.wants_frame()  # idle: nothing to draw
    now[0] += 59.0
    assert not app.wants_frame()
    now[0] += 2.0
    assert app.wants_frame()  # the minute changed: one frame for the clock
    settle(app)
    assert not app.wants_frame()


# --- sizes for the back of a hall --------------------------------------------------------------


def measured(app) -> dict[str, float]:
    """The text heights in the window's pixels: the caption's capital, the code's and the
    Explain window's digits, as font sizes by the fonts' ratios."""
    image, rects = app.read_window(), app.state.frame.rects
    out = {"caption_cap": cap_height(image, rects["lesson.caption"])}
    if "commands.text" in rects:
        digits = digit_height(image, rects["commands.text"], green)
        out["code_digits"] = digits
        out["code_em"] = digits / CODE_DIGIT_RATIO * CODE_EM_RATIO
    if "explain.number" in rects:
        digits = digit_height(image, rects["explain.number"])
        out["panel_digits"] = digits
        out["panel_em"] = digits / UI_DIGIT_RATIO * UI_EM_RATIO
    return out


@pytest.mark.parametrize("scale", ["1", "2"])
def test_text_for_the_back_of_the_hall(app_factory, scale):
    tutor = app_factory("--lesson", "pv112-05", "--ui-scale", scale, size=HALL)
    sizes = measured(tutor)
    assert sizes["caption_cap"] >= CAPTION_CAP, sizes
    assert sizes["code_em"] >= 20.0, sizes
    explain = app_factory("--lesson", "pv112-05", "--step", REFLECTION, "--ui-scale", scale,
                          size=HALL)
    sizes = measured(explain)
    assert sizes["caption_cap"] >= CAPTION_CAP, sizes
    assert sizes["panel_em"] >= 18.0, sizes


def test_a_larger_ui_never_makes_the_code_smaller(app_factory):
    for argv in (["--lesson", "pv112-05"], ["--demo", "material"], ["--demo", "position"]):
        sizes = [app_factory(*argv, "--ui-scale", s, size=HALL).command_fit.large
                 for s in ("1", "1.5", "2")]
        # the fit is a fractional font size: a twentieth of a pixel less is no smaller text
        assert all(b >= sizes[0] - 0.05 for b in sizes[1:]), (argv, sizes)
        # between two larger scales the code is fitted to the room each leaves (the panel's
        # text narrowed by rounds): half a pixel of font, a third of a pixel of a digit
        assert all(b >= a - 0.5 for a, b in zip(sizes, sizes[1:])), (argv, sizes)
    # and measured: the digits of the command window
    small, big = (measured(app_factory("--lesson", "pv112-05", "--ui-scale", s, size=HALL))
                  for s in ("1", "2"))
    assert big["code_digits"] >= small["code_digits"], (small, big)


def test_each_size_has_its_own_scale(app_factory):
    app = app_factory("--lesson", "pv112-05", size=HALL)
    before = measured(app)
    views = app.state.frame.rects["view.screen"].h
    app.state.presentation.set_scale("caption", 1.5)
    settle(app)
    app.render_frame()
    after = measured(app)
    assert after["caption_cap"] >= 1.4 * before["caption_cap"], (before, after)
    assert abs(after["code_digits"] - before["code_digits"]) <= 1, (before, after)
    assert app.state.frame.rects["view.screen"].h >= 0.5 * views  # the views keep a pane


@pytest.mark.parametrize("step", ["1", STEP_OF["13-lesklost"]])
def test_at_1280x720_ui_scale_2_the_code_is_as_large_as_at_1(app_factory, step):
    # The lesson bar took 217 of the 720 rows, the panel the width of its page names and the
    # views their half of the rest: the code's digits were 4 pixels tall (9 at UI scale 1).
    one = app_factory("--lesson", "pv112-05", "--step", step)
    small, fit = measured(one), one.command_fit.large  # before the next window is made
    bar = one.state.frame.rects["lesson.bar"].h
    two = app_factory("--lesson", "pv112-05", "--step", step, "--ui-scale", "2")
    big = measured(two)
    assert small["code_digits"] >= 8, small  # readable to begin with
    assert big["code_digits"] >= small["code_digits"], (small, big)
    assert two.command_fit.large >= fit - 0.05
    assert big["caption_cap"] >= small["caption_cap"], (small, big)  # nor a smaller caption
    rects = two.state.frame.rects
    # the bar keeps its share (BAR_SHARE), or its height at UI scale 1 and the larger padding
    assert rects["lesson.bar"].h <= max(BAR_SHARE * 720 + 1, bar + 24), (bar, rects["lesson.bar"])
    usable = rects["lesson.bar"].y
    views = [r.h for name, r in rects.items() if name.startswith("view.")]
    assert views and min(views) >= 0.4 * usable, views  # the views keep a pane (VIEW_FLOOR)


def test_at_ui_scale_2_nothing_collapses(app_factory):
    app = app_factory("--lesson", "pv112-05", "--step", REFLECTION, "--ui-scale", "2", size=HALL)
    rects = app.state.frame.rects
    screen, world = rects["view.screen"], rects["view.world"]
    usable = rects["lesson.bar"].y
    assert world.h >= BELOW_SHARE * usable * 0.9, (world, usable)  # the world view's pane
    curves = rects["explain.curves"]
    font = 16 * 2
    assert curves.h >= 2 * 5 * font, curves  # two rows of plots, each a few lines tall
    assert screen.h > 0.3 * usable
    image = app.read_window()
    for name in ("view.screen", "view.world"):
        assert crop(image, rects[name]).std() > 5, name  # a picture, not a strip


def test_presentation_sizes_follow_the_windows_height():
    p = Presentation()
    assert p.sizes(1.0, 1080).caption == Presentation(on=False).sizes(1.0, 1080).caption
    p.start()
    big, small = p.sizes(1.0, 1080), p.sizes(1.0, 720)
    assert small.caption == pytest.approx(big.caption * 720 / 1080, abs=1.0)
    assert p.sizes(2.0, 1080).code >= big.code and p.sizes(2.0, 1080).panel >= big.panel
    p.set_scale("code", 9.0)
    assert p.code_scale == 2.5  # clamped
    with pytest.raises(ValueError):
        p.set_scale("views", 1.0)


def test_the_step_files_notes_are_checked(tmp_path):
    folder = tmp_path / "lesson"
    shutil.copytree(LESSONS_DIR / "pv112-05", folder)
    step = folder / "01-osvetleni.toml"
    step.write_text(step.read_text("utf-8").replace("[step]\n", "[step]\nnotes = 3\n", 1),
                    "utf-8")
    from pv112demo.lessons import LessonError

    with pytest.raises(LessonError, match="notes"):
        load_lesson(folder)


ROOT = Path(__file__).resolve().parents[1]


def right_click_menu(app, rect) -> None:
    """Right-click the middle of ``rect``: its context menu opens."""
    from imgui_bundle import imgui

    x, y = rect.x + rect.w / 2, rect.y + rect.h / 2
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()
    app.on_mouse_press_event(x, y, 2)
    app.render_frame()
    app.on_mouse_release_event(x, y, 2)
    app.render_frame()
    settle(app)
    assert imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id)


@pytest.mark.parametrize("argv", [("--demo", "material"), ("--lesson", "pv112-05")])
@pytest.mark.parametrize("where", ["view.screen", "commands.text"])
def test_esc_closing_a_context_menu_only_closes_it(app_factory, argv, where):
    # The lead's bug: Esc that closed a right-click menu also quit the app.
    from imgui_bundle import imgui

    app = app_factory(*argv, size=HALL)
    assert where in app.state.frame.rects
    right_click_menu(app, app.state.frame.rects[where])
    message = app.state.message
    press(app, "ESCAPE")
    assert not imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id)  # the menu closed
    assert not app.wnd.is_closing
    assert not app.state.presentation.confirm_quit  # nor asks to quit
    assert app.state.message == message  # nor says Esc does not end the lesson
    press(app, "ESCAPE")  # the next Esc is Esc again
    assert not app.wnd.is_closing
    assert app.state.presentation.confirm_quit == (app.state.lesson is None)


def test_the_lecturer_sets_each_size_in_the_panel(app_factory):
    app = app_factory("--lesson", "pv112-05", size=HALL)
    st = app.state
    assert "panel.size.caption" not in st.frame.rects  # the interface page is not shown yet
    st.panel_page = "interface"
    settle(app)
    app.render_frame()
    before = measured(app)
    r = st.frame.rects["panel.size.caption"]
    from test_app import drag

    drag(app, r.x + 2, r.y + r.h / 2, r.x + r.w + 300, r.y + r.h / 2)  # past the right end
    assert st.presentation.caption_scale == 2.5 and st.presentation.code_scale == 1.0
    settle(app)
    app.render_frame()
    after = measured(app)
    # as large as the bar's largest share (BAR_MOST) lets it: the code and the views stay
    assert after["caption_cap"] >= 1.4 * before["caption_cap"], (before, after)
    assert st.frame.rects["lesson.bar"].h <= BAR_MOST * HALL[1] + 1
    assert after["code_digits"] >= before["code_digits"] - 1, (before, after)
    assert st.frame.rects["view.screen"].h >= 0.3 * st.frame.rects["lesson.bar"].y
