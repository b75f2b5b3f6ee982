"""Czech and English: the catalogue is complete, the whole window in Czech shows no English
word that bypassed it, and the font draws every Czech letter (issue 12, item 2)."""

from __future__ import annotations

import gettext
import io
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from catalogue import fields, messages
from test_app import center, click

from pv112demo import i18n
from pv112demo.i18n import CatalogueError, catalogue, compile_po, parse_po, system_language
from pv112demo.ui import lecture

ROOT = Path(__file__).resolve().parents[1]
CZECH_LETTERS = "áčďéěíňóřšťúůýžÁČĎÉĚÍŇÓŘŠŤÚŮÝŽ"


# --- the catalogue -----------------------------------------------------------------------------


def test_every_marked_string_has_its_czech_words():
    cs = catalogue("cs")
    found = messages()
    assert len(found) > 500  # the walk below depends on the marking being thorough
    missing = [m.msgid for m in found if not all(cs.get((m.context, m.msgid), [""]))]
    assert missing == [], f"{len(missing)} strings without Czech words: {missing[:5]}"
    for m in found:
        for text in cs[(m.context, m.msgid)]:
            # the same {fields} (str.format would fail, or drop a number, otherwise) and the
            # same spaces at the ends (the strings are pieces of longer ones)
            assert fields(text) == fields(m.msgid), (m.msgid, text)
            assert (text[:1] == " ", text[-1:] == " ") == (m.msgid[:1] == " ",
                                                            m.msgid[-1:] == " "), m.msgid
        if m.plural:
            assert len(cs[(m.context, m.msgid)]) == 3  # Czech: 1, 2-4, 5+


def test_the_catalogue_holds_nothing_the_code_does_not_use():
    used = {(m.context, m.msgid) for m in messages()}
    unused = [k for k in catalogue("cs") if k not in used]
    assert unused == []


def test_every_scene_field_doc_and_slider_format_is_in_the_catalogue():
    import dataclasses

    from pv112demo import scene

    cs = catalogue("cs")
    for cls in (scene.Camera, scene.LightModel, scene.Light, scene.Material, scene.Model,
                scene.Shading, scene.WorldView):
        for f in dataclasses.fields(cls):
            doc = f.metadata.get("doc")
            if doc:
                assert (None, doc) in cs, f"{cls.__name__}.{f.name}"
            sliders = f.metadata.get("slider")
            for s in sliders if isinstance(sliders, tuple) else [sliders]:
                if s is not None and re.search(r"[a-zA-Z]{2,}", s.format.replace("%.", "")):
                    assert (None, s.format) in cs, f"{cls.__name__}.{f.name}: {s.format}"


def test_plural_forms_and_fallback_of_the_compiled_catalogue():
    po = '''msgid ""
msgstr "Content-Type: text/plain; charset=UTF-8\\n"
"Plural-Forms: nplurals=3; plural=(n==1) ? 0 : (n>=2 && n<=4) ? 1 : 2;\\n"

msgid "{n} light"
msgid_plural "{n} lights"
msgstr[0] "{n} světlo"
msgstr[1] "{n} světla"
msgstr[2] "{n} světel"

msgctxt "tab"
msgid "Model"
msgstr "Model osvětlení"

msgid "untranslated"
msgstr ""
'''
    t = gettext.GNUTranslations(io.BytesIO(compile_po(po)))
    assert [t.ngettext("{n} light", "{n} lights", n) for n in (1, 3, 5)] == \
        ["{n} světlo", "{n} světla", "{n} světel"]
    assert t.pgettext("tab", "Model") == "Model osvětlení" and t.gettext("Model") == "Model"
    assert t.gettext("untranslated") == "untranslated"  # English where Czech is missing
    with pytest.raises(CatalogueError, match="line 2"):
        parse_po('msgid "a"\nnonsense "b"\n')


def test_the_language_in_use_translates_and_says_so():
    i18n.use("cs")
    from pv112demo.i18n import _, n_

    assert _("Add light") == "Přidat světlo"
    assert [n_("has {n} element", "has {n} elements", n).format(n=n) for n in (1, 2, 7)] == \
        ["má 1 prvek", "má 2 prvky", "má 7 prvků"]
    i18n.use("en")
    assert _("Add light") == "Add light"
    with pytest.raises(ValueError, match="cs, en"):
        i18n.use("de")


@pytest.mark.parametrize("env,lang", [
    ({"LANG": "cs_CZ.UTF-8"}, "cs"), ({"LANGUAGE": "sk:en", "LANG": "en_US"}, "cs"),
    ({"LC_ALL": "en_GB.UTF-8", "LANG": "cs_CZ"}, "en"), ({"LANG": "C"}, "en"),
    ({"LANG": "de_DE.UTF-8"}, "en"), ({}, "en")])
def test_the_system_language(env, lang):
    assert system_language(env) == lang


def run_app(*argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "app.py"), *argv], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


def test_a_bad_scene_is_refused_in_the_language_asked_for(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[camera]\nfovy = 500\n")
    cs = run_app("--lang", "cs", "--scene", str(bad), "--print-shader")
    en = run_app("--lang", "en", "--scene", str(bad), "--print-shader")
    assert cs.returncode == en.returncode == 2
    assert cs.stderr.count("\n") == 1 and en.stderr.count("\n") == 1  # one line each
    assert "camera.fovy = 500: mimo rozsah (povoleno: aspoň 0.001 a menší než 180)" in cs.stderr
    assert "camera.fovy = 500: out of range (allowed: at least 0.001 and less than 180)" \
        in en.stderr


def test_help_shows_only_our_flags():
    """``--help``: ours (with --lang), none of moderngl-window's generic flags."""
    out = run_app("--help")
    assert out.returncode == 0 and "--lang {cs,en}" in out.stdout
    flags = set(re.findall(r"(?<![\w-])(--?[a-z][\w-]*)", out.stdout))
    ours = {"-h", "--help", "--demo", "--scene", "--screenshot", "--view", "--compare",
            "--probe", "--json", "--terms", "--size", "--overwrite", "--print-shader",
            "--ui-scale", "--fullscreen", "--lang", "--window", "--lesson", "--step", "--export",
            "--version", "--list-fields",  # issue 24, item 4
            # the shader lab's grader (pv112demo/lab/cli.py)
            "--check", "--vert", "--exercise", "--report", "--jobs", "--time-limit",
            # the shader lab in the window, the command window's form (issue 23)
            "--lab", "--code"}
    assert flags <= ours, flags - ours
    for generic in ("-wnd", "--window-size", "-vs", "--vsync", "--size_mult", "-fs", "-c",
                    "--cursor", "-hd", "--samples", "-s"):
        assert f" {generic} " not in out.stdout and f"[{generic}" not in out.stdout


# --- the window in Czech: every label ImGui is given --------------------------------------------

#: Token shapes that are code, not words: GL names, paths, numbers with letters, formulas.
CODE = re.compile(r"^(gl[A-Z]\w*|glu[A-Z]\w*|GL\w*|.*[_./\\^()=\d].*|[A-Z]{2,}\w*)$")
#: Key caps as keyboards print them, each language's name in itself, and the equation's
#: symbols (material K, light I, shininess Se: notation, the same in both languages).
NAMES = {"Ctrl", "Shift", "Esc", "Enter", "PgDn", "PgUp", "Space", "Backspace", "Home", "End",
         *i18n.LANGUAGE_NAMES.values(),
         "Ka", "Kd", "Ks", "Ke", "Ia", "Id", "Is", "Se", "Kc", "Kl", "Kq"}
STRIP = ",;:!?()[]{}\"'<>=+*-…%°"


def _tokens(text: str) -> list[str]:
    text = re.sub(r"\{[^{}]*\}", " ", text)             # placeholders
    text = re.sub(r'"[^"]*"|\'[^\']*\'', " ", text)     # quoted values, names, devices
    out = []
    for t in text.split():
        t = t.strip(STRIP)
        out.append(t.rstrip(".") if not t.startswith(".") else t)  # ".obj" is a suffix
    return out


def _words(text: str) -> list[str]:
    out = []
    for t in _tokens(text):
        if not t or CODE.match(t) or t in NAMES:
            continue
        out += [w for w in re.findall(r"[^\W\d_]+", t) if len(w) >= 2]
    return out


def czech_vocabulary() -> set[str]:
    """Every word of the Czech catalogue (the only words a Czech window may show)."""
    words: set[str] = set()
    for strings in catalogue("cs").values():
        for s in strings:
            words.update(w.lower() for w in _words(s))
    return words


def code_vocabulary() -> set[str]:
    """The words of the command window's GL code (its names: pos, eye, center, up, ...), in
    both forms (1997 and modern).

    The GL code stays GL in every language: these are read off the code itself, every page
    of both tutors; its comments are prose and are not included.
    """
    from pv112demo.commands import command_lines
    from pv112demo.modern import modern_lines
    from pv112demo.scene import load_scene

    words: set[str] = set()
    for demo, scene in (("material", "light_material"), ("position", "light_position")):
        s = load_scene(ROOT / "assets" / "scenes" / f"{scene}.toml")
        s.light_model.two_side = True
        for page in ("material", "spot", "lmodel"):
            for line in command_lines(s, demo, page) + modern_lines(s, demo, page):
                if not line.comment:
                    for t in line.tokens:
                        if isinstance(t, str):
                            words.update(w.lower() for w in re.findall(r"[^\W\d_]+", t))
    return words


def english_only() -> set[str]:
    """English texts whose Czech differs: one of them shown whole is a miss for sure."""
    return {msgid for (_ctx, msgid), strs in catalogue("cs").items()
            if strs and strs[0] != msgid and len(_words(msgid)) > 0}


def shown(label: str) -> str:
    """What ImGui draws of a label ("text##id" and "text###id" draw "text")."""
    return label.split("##")[0]


class Capture:
    """Every text the UI hands ImGui: labels, hints, formats, combo items, tooltips, draw-list
    text, plot titles, window titles (wrapping the functions the UI calls)."""

    LABEL_FIRST = ("text", "text_colored", "text_wrapped", "text_disabled", "text_unformatted",
                   "button", "small_button", "checkbox", "radio_button", "selectable",
                   "menu_item", "begin_menu", "begin_combo", "combo", "slider_float",
                   "slider_float3", "slider_int", "drag_float2", "drag_float3", "color_edit3",
                   "color_edit4", "color_picker3", "color_picker4", "input_text",
                   "input_text_with_hint", "input_int", "separator_text", "set_tooltip",
                   "set_item_tooltip", "begin", "begin_popup_modal", "begin_tab_item",
                   "color_button")

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        from imgui_bundle import imgui, implot

        self.texts: list[tuple[str, str]] = []
        for name in self.LABEL_FIRST:
            self._wrap(monkeypatch, imgui, name)
        self._wrap(monkeypatch, implot, "begin_plot")
        self._wrap(monkeypatch, implot, "setup_axes")
        real_add_text = imgui.ImDrawList.add_text

        def add_text(dl, *args, **kwargs):
            for a in args:
                if isinstance(a, str):
                    self.texts.append(("draw_list.add_text", a))
            return real_add_text(dl, *args, **kwargs)

        monkeypatch.setattr(imgui.ImDrawList, "add_text", add_text)
        # Tooltips: the texts given, shown or not (a tooltip needs the mouse to rest).
        from pv112demo.ui import tooltips

        real_tip = tooltips.tip

        def tip(text) -> None:
            # a lazy tooltip (a function) is made here, as if shown, so that its words are read
            self.texts.append(("tip", text() if callable(text) else text))
            real_tip(text)

        for mod in list(sys.modules.values()):
            if getattr(mod, "__name__", "").startswith("pv112demo") and \
                    getattr(mod, "tip", None) is real_tip:
                monkeypatch.setattr(mod, "tip", tip)

    def _wrap(self, monkeypatch, module, name: str) -> None:
        real = getattr(module, name)

        def wrapper(*args, **kwargs):
            for a in list(args) + list(kwargs.values()):
                if isinstance(a, str):
                    self.texts.append((name, a))
                elif isinstance(a, list) and a and all(isinstance(x, str) for x in a):
                    self.texts += [(name, x) for x in a]  # a combo's items
            return real(*args, **kwargs)

        monkeypatch.setattr(module, name, wrapper)

    def misses(self, extra: frozenset[str] = frozenset()) -> list[tuple[str, str, list[str]]]:
        """(function, text, its words the Czech catalogue does not have) of every miss.

        ``extra``: more Czech words that may be shown (a lesson's own Czech texts).
        """
        vocabulary, english = czech_vocabulary() | code_vocabulary() | extra, english_only()
        out = []
        for fn, text in self.texts:
            label = shown(text)
            bad = [w for w in _words(label) if w.lower() not in vocabulary]
            if label.strip() in english:
                bad.append(f"<the English text {label!r}>")
            if bad:
                out.append((fn, label, bad))
        return out


def walk(app, tmp_path: Path) -> int:
    """Show every page, menu, dialog, the Explain window and the status lines; frames drawn."""
    from imgui_bundle import imgui

    from pv112demo.compare import COMPONENTS
    from pv112demo.materials import presets
    from pv112demo.scene import Material
    from pv112demo.ui.panels import PANEL_PAGES

    st = app.state
    frames = 0

    def frame(n: int = 2) -> None:
        nonlocal frames
        for _k in range(n):
            app.render_frame()
            frames += 1

    for key, _title, _what in PANEL_PAGES:
        st.panel_page = key
        frame()
    for page in ("material", "spot", "lmodel"):
        if st.demo == "material":
            st.set_page(page)
        frame()
    # the other states of the pages: a spot, a directional light, an alpha below 1, two-sided
    # lighting, toon bands, a wrong normal matrix, more lights, a disabled one
    sc = st.scene
    sc.lights[0].spot_cutoff = 30.0
    sc.lights[0].position = (1.0, 1.0, 1.0, 0.0)
    sc.material = Material.from_preset("emerald")
    sc.light_model.two_side = True
    st.changed()
    for key in ("light", "spot", "material"):
        st.panel_page = key
        frame()
    st.add_light()
    sc.lights[0].enabled = False
    sc.shading.mode = "toon"
    sc.shading.specular = "phong"
    sc.model.normal_matrix = "model"
    st.light_index = 1
    st.changed()
    for key in ("light", "shading", "model"):
        st.panel_page = key
        frame()
    sc.lights[0].enabled = True
    sc.shading.mode = "gouraud"
    sc.material.shininess = 128.0
    sc.material.specular = (1.0, 1.0, 1.0, 1.0)
    st.changed()
    frame()
    # every menu, with its submenus open (ImGui would open them on a click or hover)
    real_popup_item, real_popup_window = imgui.begin_popup_context_item, \
        imgui.begin_popup_context_window
    real_begin_menu, real_end_menu, real_end_popup = imgui.begin_menu, imgui.end_menu, \
        imgui.end_popup
    try:
        imgui.begin_popup_context_item = lambda *a, **k: True
        imgui.begin_popup_context_window = lambda *a, **k: True
        imgui.begin_menu = lambda label, *a, **k: (imgui.text(label), True)[1]
        imgui.end_menu = lambda: None
        imgui.end_popup = lambda: None
        frame(1)
    finally:
        imgui.begin_popup_context_item = real_popup_item
        imgui.begin_popup_context_window = real_popup_window
        imgui.begin_menu, imgui.end_menu, imgui.end_popup = real_begin_menu, real_end_menu, \
            real_end_popup
    # status lines: keys and refusals
    for action in ("undo", "redo", "redo", "flat_smooth", "flat_smooth", "cycle_weighting",
                   "term_diffuse", "term_diffuse", "zoom_in", "zoom_reset", "frame_world",
                   "copy_code", "probe", "probe", "swap", "reset", "undo", "per_fragment"):
        if action in app.actions and not (action == "swap" and st.demo != "position"):
            app.run(action)
            frame(1)
    st.pick_vertex(3)
    frame(1)
    for _k in range(8):
        st.add_light()
    frame(1)
    from pv112demo.commands import cells

    c = cells(st.scene, st.demo, st.page)
    st.apply(c["model.scale[0]"], 0.0)  # refused: a zero scale
    frame(1)
    st.comparison.start(st, "material.nothing=1,2")  # refused: no such value
    frame(1)
    # the Explain window: a probed pixel, then the background
    st.reset()
    frame()
    r = st.frame.rects["view.screen"]
    app.run("probe")
    frame()
    click(app, *center(r))
    frame()
    click(app, r.x + 3, r.y + r.h - 3)
    frame()
    app.run("probe")
    # the compare layout and the key help
    st.comparison.set(st, COMPONENTS)
    frame()
    st.comparison.set(st, None)
    st.show_key_help = True
    frame()
    st.show_key_help = False
    # the dialogs, with an error and a file that exists
    (tmp_path / "mine.toml").write_text("[camera]\nfovy = 500\n")
    for ask in (app.files.ask_mesh, app.files.ask_save, app.files.ask_load,
                lambda: app.files.ask_screenshot("window")):
        ask()
        frame()
        req = app.files.dialog.request
        req.path = str(tmp_path / "mine.toml")
        req.error = app.files.load(tmp_path / "mine.toml") or ""
        req.confirm = True
        frame()
        app.files.dialog.request = None
        frame(1)
    assert presets()  # the material menu listed them all
    return frames


@pytest.mark.parametrize("demo", ["material", "position"])
def test_the_window_in_czech_shows_no_untranslated_word(app_factory, monkeypatch,  # noqa: F811
                                                        tmp_path, demo):
    app = app_factory("--demo", demo, "--lang", "cs")
    capture = Capture(monkeypatch)
    walk(app, tmp_path)
    texts = {t for _fn, t in capture.texts}
    # the walk reached what it should: pages, menus, dialogs, the Explain window, tooltips
    for must in ("Model a normály", "Soubor a rozhraní", "Porovnat vedle sebe", "Nahradit",
                 "Otevřít soubor sítě###dialog", "Klávesy###keys", "útlum", "Lambert",
                 "Přidat světlo"):
        assert any(must in t for t in texts), must
    assert any(fn == "tip" for fn, _t in capture.texts)
    assert len(capture.texts) > 1000
    misses = capture.misses()
    assert misses == [], "\n".join(f"{fn}: {t!r} {w}" for fn, t, w in misses[:20])


def test_the_check_catches_a_string_that_bypasses_the_catalogue(app_factory,  # noqa: F811
                                                                monkeypatch, tmp_path):
    """The same walk in English misses everywhere, and one English label slipped into the
    Czech window is caught (the check is not vacuous)."""
    app = app_factory("--demo", "material", "--lang", "en")
    capture = Capture(monkeypatch)
    walk(app, tmp_path)
    english = capture.misses()
    assert len(english) > 300
    app.state.set_lang("cs")
    capture.texts.clear()
    from pv112demo.ui import panels

    real = panels.light_page

    def leaky(state):
        real(state)
        from imgui_bundle import imgui

        imgui.button("Remove the light##sneaky")  # not through the catalogue

    monkeypatch.setattr(panels, "light_page", leaky)
    app.state.panel_page = "light"
    app.render_frame()
    assert [t for _fn, t, _w in capture.misses()] == ["Remove the light"]


# --- the font --------------------------------------------------------------------------------


def draw_letters(app, letters: str, size: float) -> dict[str, tuple[float, float]]:
    """Draw each letter white on black over the whole window; where each went."""
    from imgui_bundle import imgui

    spots: dict[str, tuple[float, float]] = {}
    imgui.set_next_window_pos(imgui.ImVec2(0, 0))
    imgui.set_next_window_size(imgui.ImVec2(*app.wnd.size))
    imgui.begin("##glyphs", None, imgui.WindowFlags_.no_decoration)
    dl = imgui.get_window_draw_list()
    dl.add_rect_filled(imgui.ImVec2(0, 0), imgui.ImVec2(*app.wnd.size),
                       imgui.get_color_u32(imgui.ImVec4(0, 0, 0, 1)))
    imgui.push_font(app.contexts.ui_font, size)
    per_row = int((app.wnd.size[0] - 20) // (size * 1.2))
    for k, ch in enumerate(letters):
        x, y = 10 + (k % per_row) * size * 1.2, 10 + (k // per_row) * size * 1.5
        spots[ch] = (x, y)
        dl.add_text(imgui.ImVec2(x, y), imgui.get_color_u32(imgui.ImVec4(1, 1, 1, 1)), ch)
    imgui.pop_font()
    imgui.end()
    return spots


@pytest.mark.gl
@pytest.mark.parametrize("scale", [1.0, 2.0])
def test_the_font_draws_every_czech_letter_not_tofu(app_factory, monkeypatch,  # noqa: F811
                                                    scale):
    """Each Czech letter is in the font (no fallback glyph), and drawn it differs from the
    fallback box and from its letter without the accent, at the UI scales of a projector."""
    app = app_factory("--demo", "material", "--lang", "cs", "--ui-scale", str(scale))
    font = app.contexts.ui_font
    for c in CZECH_LETTERS:
        assert font.is_glyph_in_font(ord(c)), c
    missing = "\ue000"  # a private-use code point no font here has: drawn as the fallback
    assert not font.is_glyph_in_font(ord(missing))
    size = 40.0 * scale
    letters = CZECH_LETTERS + "acdeinorstuyzACDEINORSTUYZ" + missing
    spots: dict[str, tuple[float, float]] = {}
    real = app.draw_ui

    def draw_ui():
        real()
        spots.update(draw_letters(app, letters, size))

    monkeypatch.setattr(app, "draw_ui", draw_ui)
    for _k in range(3):
        app.render_frame()
    window = app.read_window()[..., 0].astype(int)

    def patch(ch: str) -> np.ndarray:
        x, y = (int(v) for v in spots[ch])
        return window[y:y + int(size * 1.3), x:x + int(size * 1.1)]

    tofu = patch(missing)
    plain = dict(zip(CZECH_LETTERS, "acdeeinorstuuyzACDEEINORSTUUYZ"))
    for c in CZECH_LETTERS:
        glyph = patch(c)
        assert (glyph > 128).sum() > 10, c  # drawn
        assert np.abs(glyph - tofu).sum() > 255 * 10, f"{c} looks like the fallback"
        assert np.abs(glyph - patch(plain[c])).sum() > 255 * 4, f"{c} lost its accent"


def test_the_system_locale_is_the_default_language(tmp_path):
    import os

    bad = tmp_path / "bad.toml"
    bad.write_text("[camera]\nfovy = 500\n")
    env = {**os.environ, "LANGUAGE": "", "LC_ALL": "", "LC_MESSAGES": "",
           "LANG": "cs_CZ.UTF-8"}
    p = subprocess.run([sys.executable, str(ROOT / "app.py"), "--scene", str(bad),
                        "--print-shader"], cwd=ROOT, capture_output=True, text=True,
                       timeout=120, env=env)
    assert p.returncode == 2 and "mimo rozsah" in p.stderr


def test_the_language_switches_live(app_factory, monkeypatch):  # noqa: F811
    app = app_factory("--demo", "material", "--lang", "en")
    capture = Capture(monkeypatch)
    app.render_frame()
    assert ("button", "Add light") in capture.texts
    capture.texts.clear()
    app.state.set_lang("cs")  # the panel's language combo does this
    app.render_frame()
    assert ("button", "Přidat světlo") in capture.texts
    assert app.state.lang == "cs" and i18n.language() == "cs"


def test_a_lesson_in_czech_shows_no_untranslated_word(app_factory, monkeypatch):  # noqa: F811
    """Every step of pv112-05 in Czech: the bar (step, slide, keys), the caption, the panels
    of its comparisons and the material grid's words all come from the catalogue or the
    step's own Czech text."""
    app = app_factory("--lesson", "pv112-05", "--lang", "cs")
    capture = Capture(monkeypatch)
    steps = len(app.state.lesson.steps)
    for k in range(steps):
        lecture.show_step(app.state, k)
        for _frame in range(3):
            app.render_frame()
    texts = {t for _fn, t in capture.texts}
    assert any(f"krok {steps} / {steps}" in t for t in texts)
    assert any("snímek" in t for t in texts) and any("obnovit krok" in t for t in texts)
    # the words the lesson's step files say in Czech (titles, captions, panel labels)
    own = set()
    for step in app.state.lesson.steps:
        table = step.table
        texts = [table.title["cs"], table.caption["cs"],
                 *(table.labels["cs"] if table.labels else ())]
        if step.exercise is not None:  # a lab step shows its exercise's own Czech texts
            from pv112demo.lab.exercises import load_exercise

            ex = load_exercise(step.exercise)
            texts += [ex.title("cs"), ex.task("cs"), *(b.heading("cs") for b in ex.scenes)]
        for text in texts:
            own.update(w.lower() for w in _words(text))
    misses = capture.misses(frozenset(own))
    assert misses == [], "\n".join(f"{fn}: {t!r} {w}" for fn, t, w in misses[:20])
