"""The Czech window as a Czech student reads it (issue 24, item 3): no English identifier or
phrase left in its words, one term per concept, the slide numbers the lesson's, and a
description line that wraps between words.

tests/test_i18n.py checks that every word shown comes from the catalogue; these check what
that cannot see: English kept inside the Czech translations themselves (``cutoff 180``,
``global_ambient``), two Czech words for one thing (slajd / snímek), and numbers.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import tomllib
from test_app import center
from test_i18n import Capture, walk

from pv112demo import i18n
from pv112demo.compare import PRESETS
from pv112demo.i18n import catalogue
from pv112demo.slides import NUMBERS, SLIDES, with_slides

ROOT = Path(__file__).resolve().parents[1]
LESSON = ROOT / "assets" / "lessons" / "pv112-05"
EXERCISES = ROOT / "assets" / "exercises" / "pv112-05"

#: A scene field's path, as a file or --compare types it.
PATH = (r"\b(?:material|back_material|light_model|model|shading|camera|world_view)\.[a-z_]+"
        r"(?:\[\d+\])?|\blights\[\d+\]\.[a-z_]+(?:\[\d+\])?")
#: English that Czech words must not carry (the lecture's own words, "Toon shading",
#: "clamped", stay; GL names and the GLSL the slides print stay).
ENGLISH = {
    "global_ambient": r"\bglobal_ambient\b",
    "cutoff": r"(?i)(?<![_A-Za-z])cutoff(?![_A-Za-z])",
    "Spot (a page)": r"\bSpot\b",
    "PATH": r"\bPATH\b",
    "a field path": PATH,
}


def english_in(text: str) -> list[str]:
    """The English identifiers in ``text``, but a field path where it is syntax.

    Syntax: typed as ``path=values`` (the compare field's examples), quoted (a did-you-mean's
    'material.shininess'), or a message naming the
    key it refuses (``model.scale[0] = 0: ...``, ``comparison: material.nothing: ...``), as
    every bad input's message must.
    """
    found = []
    for name, pattern in ENGLISH.items():
        for m in re.finditer(pattern, text):
            rest = text[m.end():]
            quoted = m.start() > 0 and text[m.start() - 1] in "'\""
            if name == "a field path" and (quoted or rest.startswith("=") or rest.startswith(":")
                                           or re.match(r" = [^:]*: ", rest)):
                continue
            found.append(f"{name}: {m.group(0)}")
    return found


def is_code(fn: str, text: str) -> bool:
    """A line of the command window's GL code (drawn as code, English in every language)."""
    return fn == "text_colored" and bool(re.match(r"\s*(GL|gl|/\*|[,;)}]|\s*$)", text))


@pytest.fixture(scope="module")
def czech_texts():
    """Every text the window hands ImGui in Czech: both tutors walked (pages, menus, the
    Explain window, the dialogs) and every step of the lesson, three frames each."""
    from pv112demo.cli import headless_app
    from pv112demo.ui import lecture
    from pv112demo.ui.app import SETTLE_FRAMES

    mp = pytest.MonkeyPatch()
    texts: list[tuple[str, str, str]] = []
    try:
        for argv in (["--demo", "material"], ["--demo", "position"], ["--lesson", "pv112-05"]):
            app = headless_app([*argv, "--lang", "cs"], (1280, 720))
            try:
                for _ in range(SETTLE_FRAMES):
                    app.render_frame()
                capture = Capture(mp)
                if argv[0] == "--lesson":
                    for k in range(len(app.state.lesson.steps)):
                        lecture.show_step(app.state, k)
                        for _frame in range(3):
                            app.render_frame()
                else:
                    walk(app, Path(__import__("tempfile").mkdtemp()))
                texts += [(argv[1], fn, text.split("##")[0]) for fn, text in capture.texts]
                mp.undo()
            finally:
                app.close()
                app.wnd.destroy()
    finally:
        mp.undo()
        i18n.use("en")
    return texts


def test_the_czech_window_and_lesson_show_no_english_identifier(czech_texts):
    assert len(czech_texts) > 3000
    leaks = sorted({(fn, text[:90], tuple(english_in(text))) for _where, fn, text in czech_texts
                    if not is_code(fn, text) and english_in(text)})
    assert leaks == [], "\n".join(map(str, leaks[:20]))


def test_the_check_finds_the_english_it_looks_for():
    assert english_in("1 (není reflektor: cutoff 180)") == ["cutoff: cutoff"]
    assert english_in("barva = emise + global_ambient * Ka") == ["global_ambient: global_ambient"]
    assert english_in("material.shininess = 8") == ["a field path: material.shininess"]
    assert english_in("Na kartě Spot vpravo") == ["Spot (a page): Spot"]
    for fine in ("spot_cutoff: polovina úhlu", "GL_SPOT_CUTOFF", "spotCutoff úhel ořezání",
                 "material.shininess=8,64,128", "model.scale[0] = 0: nepovoleno (-1000..1000)"):
        assert english_in(fine) == [], fine


# --- one term per concept ------------------------------------------------------------------

#: Czech words the UI does not use, with the one it uses instead (the lecture's original has
#: no word for these: chosen once, kept everywhere).
BANNED = {
    r"(?i)slajd": "snímek (a slide)",
    r"(?i)snímek obrazovky|sním(?:ek|ky) (?:pohledu|světového|celého okna|\(PNG\))":
        "obrázek (a screenshot)",
    r"poslední snímek": "vykreslení (a frame)",
    r"(?i)dvoustrann": "oboustranné",
    r"(?i)nerovnoměrn|(?<!ne)rovnoměrné měřítko": "nestejnoměrné / stejnoměrné",
    r"(?i)konvičk": "konvice",
    r"(?i)proměřen": "zvolený (pixel, bod)",
    r"\bPhong:": "Phongovo stínování or Phongův model, said",
    r"Phongovo (?!stínování)": "Phongovo stínování (the shading)",
    r"(?<!Blinn-)Phongův (?!(?:osvětlovací )?model)": "Phongův model (the reflection model)",
}
#: (English, Czech): a catalogue entry says the one exactly when it says the other.
PAIRS = [(r"(?i)\bslides?\b", r"(?i)\bsním(?:e|k)"),
         (r"(?i)two[- ]sided", r"(?i)oboustrann"),
         (r"(?i)non-uniform", r"(?i)nestejnoměrn")]


def czech_texts_of_the_files() -> dict[str, str]:
    """Every Czech text of the lesson's steps and the lab's exercises, by where it is."""
    out: dict[str, str] = {}

    def collect(where: str, node) -> None:
        if isinstance(node, dict):
            for key, value in node.items():
                if key == "cs":
                    out[where + ".cs"] = " ".join(value) if isinstance(value, list) else value
                else:
                    collect(f"{where}.{key}", value)
        elif isinstance(node, list):
            for k, value in enumerate(node):
                collect(f"{where}[{k}]", value)

    for path in [*sorted(LESSON.glob("*.toml")), *sorted(EXERCISES.glob("*/exercise.toml"))]:
        collect(path.relative_to(ROOT).as_posix(), tomllib.loads(path.read_text("utf-8")))
    return out


def test_one_czech_term_per_concept():
    texts = {f"catalogue: {msgid[:50]}": s for (_c, msgid), strs in catalogue("cs").items()
             for s in strs}
    files = czech_texts_of_the_files()
    assert len(files) > 100
    texts.update(files)
    bad = [(where, pattern, instead) for where, text in texts.items()
           for pattern, instead in BANNED.items() if re.search(pattern, text)]
    assert bad == [], "\n".join(map(str, bad))


def test_the_banned_variants_are_found():
    for text in ("ze slajdu", "Uložit snímek celého okna", "dvoustranné osvětlení",
                 "po nerovnoměrném glScalef", "Konvička", "v proměřeném pixelu",
                 "Phong: po fragmentech", "Phongovo model", "Phongův stínování"):
        assert any(re.search(p, text) for p in BANNED), text
    for text in ("ze snímku", "Phongovo stínování", "Phongův model", "Phongův osvětlovací model",
                 "oboustranné", "nestejnoměrné měřítko", "konvice", "ve zvoleném pixelu"):
        assert not any(re.search(p, text) for p in BANNED), text


def test_a_catalogue_entry_says_slide_exactly_where_its_czech_says_snimek():
    odd = []
    for (_ctx, msgid), strs in catalogue("cs").items():
        for en, cs in PAIRS:
            for s in strs:
                if bool(re.search(en, msgid)) != bool(re.search(cs, s)):
                    odd.append((msgid[:70], s[:70]))
    assert odd == [], "\n".join(map(str, odd))


# --- slide numbers ---------------------------------------------------------------------------


def step_slides() -> dict[str, int]:
    return {p.stem: tomllib.loads(p.read_text("utf-8"))["step"].get("slide")
            for p in LESSON.glob("*.toml")}


def test_every_slide_number_the_ui_names_is_its_lesson_steps():
    steps = step_slides()
    for name, (number, step) in SLIDES.items():
        assert step in steps, (name, step)
        assert steps[step] == number, f"{name}: slide {number}, but {step} says {steps[step]}"


def test_no_slide_number_is_written_into_a_string():
    """A string that names a slide takes it from pv112demo/slides.py (a placeholder), so
    that a lesson gaining steps cannot leave a stale number behind."""
    written = [msgid for (_c, msgid), _s in catalogue("cs").items()
               if re.search(r"(?i)\bslides? \d", msgid)]
    assert written == []
    for (_c, msgid), strs in catalogue("cs").items():
        for name in re.findall(r"\{(\w+)\}", msgid):
            if name in NUMBERS:
                assert all(f"{{{name}}}" in s for s in strs), msgid
                assert with_slides(msgid)  # every placeholder has its number


def test_the_menus_say_the_lessons_slide_numbers(czech_texts):
    i18n.use("cs")
    try:
        labels = [with_slides(i18n._(label)) for label in PRESETS]
    finally:
        i18n.use("en")
    assert "normálová matice: správně proti špatně (snímek 7)" in labels
    assert "lesklost 8, 64, 128 (snímek 27)" in labels
    # every slide number the tutors' Czech windows show (menus, tooltips, plots, panels) is
    # a slide of the lesson (a step's caption may name the slides beside its own: 23 and 24)
    lesson = set(step_slides().values())
    named = set()
    for _where, _fn, text in [t for t in czech_texts if t[0] != "pv112-05"]:
        for m in re.finditer(r"(?i)\bsním(?:ek|ky|ku|ků)((?: \d+(?:-\d+)?,?)+)", text):
            named.update(int(n) for n in re.findall(r"\d+", m.group(1)))
    assert {7, 27} <= named
    assert named <= lesson, named - lesson


# --- the description line --------------------------------------------------------------------


@pytest.mark.parametrize("lang", ["cs", "en"])
def test_the_description_line_wraps_between_words(app_factory, monkeypatch, lang):
    """The screen view's description (the longest: what each drag does), hovered in a window
    narrower than it: its lines break between words, each inside the command window (cut by
    its edge it ended mid-word, at 1920x1080 too)."""
    from imgui_bundle import imgui

    from pv112demo.ui import command_window

    # narrow and tall: the text is as large as at 1920x1080, the window half as wide
    app = app_factory("--demo", "material", "--lang", lang, size=(960, 1080))
    st = app.state
    seen = []
    real = command_window.description_lines

    def recorded(text: str, width: float) -> str:
        out = real(text, width)
        seen.append((text, width, out, [imgui.calc_text_size(s).x for s in out.split("\n")],
                     [imgui.calc_text_size(w).x for w in text.split()]))
        return out

    monkeypatch.setattr(command_window, "description_lines", recorded)
    x, y = center(st.frame.rects["view.screen"])
    app.on_mouse_position_event(x, y, 0, 0)
    app.render_frame()
    app.render_frame()
    text, width, out, widths, word_widths = seen[-1]
    assert ("Pohled obrazovky" if lang == "cs" else "Screen view") in text
    lines = out.split("\n")
    assert len(lines) >= 2, (width, text)  # too long for 640 pixels: wrapped
    # only spaces became line breaks: every word whole, in order
    assert " ".join(lines) == " ".join(text.split())
    assert all(line == line.strip() and line for line in lines)
    # each line fits, unless it is one word wider than the line (kept whole)
    for line, w in zip(lines, widths):
        assert w <= width + 0.5 or " " not in line, (line, w, width)
    assert max(word_widths) < width  # here every word fits: so every line does
    assert max(widths) <= width + 0.5
    window = st.frame.rects["window.commands"]
    box = st.frame.rects["commands.description"]
    assert window.x <= box.x and box.x + box.w <= window.x + window.w + 1
    assert box.y + box.h <= window.y + window.h + 1


def test_the_description_line_keeps_one_line_when_it_fits(app_factory):
    from pv112demo.ui import command_window

    app = app_factory("--demo", "material", "--lang", "cs", size=(1920, 1080))
    app.render_frame()
    box = app.state.frame.rects["commands.description"]
    from imgui_bundle import imgui

    assert command_window.description_lines("a b c", 1e6) == "a b c"
    assert box.h < 2.2 * imgui.get_text_line_height_with_spacing() + 40


# --- the command line in Czech -----------------------------------------------------------------


def test_the_probes_names_keep_their_column_in_czech():
    """--probe in Czech: every name, the longest ("globální ambientní") too, ends before the
    column its formula starts in (at a fixed 18 characters it ran into its numbers)."""
    import subprocess
    import sys

    p = subprocess.run([sys.executable, str(ROOT / "app.py"), "--lang", "cs", "--demo",
                        "position", "--probe", "320,240"], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert any(line.startswith("globální ambientní ") for line in lines), p.stdout
    column = len(re.match(r"globální ambientní +", next(
        line for line in lines if line.startswith("globální ambientní"))).group(0))
    for line in lines:
        assert line[column - 1] == " " and line[column] != " " or line.startswith("    "), line
    assert english_in(p.stdout.replace("shaders/", "")) == []


# --- the world view's own labels (drawn by GL, not ImGui: the walk above does not read them) ----


def test_the_world_views_labels_are_the_panels_words_in_czech():
    """The world view names the eye and the center as the Camera page does, in the language
    in use (they said "eye" and "center" in Czech mode)."""
    from pv112demo.gpu.gizmos import build_gizmos
    from pv112demo.scene import Scene

    words = i18n.catalogue("cs")
    czech = {words[(None, "eye")][0], words[(None, "center")][0]}
    texts = {}
    for lang in ("en", "cs"):
        i18n.use(lang)
        try:
            texts[lang] = {label.text for label in build_gizmos(Scene(), 4 / 3).labels}
        finally:
            i18n.use("en")
    assert {"eye", "center"} <= texts["en"]
    assert czech <= texts["cs"], (czech, texts["cs"])
    assert not {"eye", "center"} & texts["cs"]


def test_a_started_comparisons_status_line_is_in_words():
    """The status line of a comparison names it as its panels do ("porovnávám lesklost = 8,
    lesklost = 32"), not by its field path (material.shininess=8,32)."""
    from pv112demo.scene import Scene
    from pv112demo.ui.state import AppState

    try:
        for lang, words in (("en", "shininess = 8, shininess = 32"),
                            ("cs", "lesklost = 8, lesklost = 32")):
            i18n.use(lang)
            state = AppState.create(Scene(), "material")
            assert state.comparison.start(state, "material.shininess=8,32")
            assert words in state.message and "material.shininess" not in state.message
    finally:
        i18n.use("en")
