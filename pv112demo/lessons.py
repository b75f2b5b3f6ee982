"""Lessons: a lecture as a sequence of live steps, each a scene and what the window shows of it.

A lesson is a folder of step files; its steps are the folder's ``*.toml`` files in the order
of their names (``01-intro.toml``, ``02-face-normals.toml``, ...; names starting with a dot,
an editor's temporaries, and files of other types are not steps). A step file is a scene file
(every table a scene file may have, with the same rules and defaults) plus one ``[step]``
table, :class:`StepTable`: the step's title and caption in Czech and English, the lecture's
slide, which tutor's views (``demo``), the layout (the tutor's views, a comparison, the
components) and what is on (a probed point with the Explain window and its curves, the
panel). Drawn normals and the terms are the scene's own (``[model] show_normals``,
``[shading] terms``).

Everything is checked when the lesson is loaded, every step at once, so a lecturer's typo is
refused before the lecture rather than at slide 14: one line naming the file, the key, the
value and what is allowed (:class:`LessonError`), as a scene file's mistakes are. Pure: no
GL, no UI (the window's side is :mod:`pv112demo.ui.lesson_bar` and ``ui.lecture.show_step``).
"""

from __future__ import annotations

import os
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pv112demo.commands import CODE_FORMS, COMMAND_PAGES
from pv112demo.compare import COMPONENTS, Compare, parse_compare
from pv112demo.i18n import N_, _, n_
from pv112demo.kinds import Choice, Flag, KindError, Numbers, OptionalText, Real, Whole, show
from pv112demo.meshes import MeshError, check_picked_vertex, mesh_for_model
from pv112demo.resources import EXERCISES_DIR, LESSONS_DIR
from pv112demo.scene import (
    Scene,
    SceneError,
    parse_toml,
    read_text_file,
    scene_from_doc,
    table_from_doc,
)
from pv112demo.userfiles import UserFileError, display_path, os_problem, user_path

#: The languages every caption is written in (the lecture is Czech; English for the others).
LANGUAGES = ("cs", "en")
DEMOS = ("material", "position")
LAYOUTS = ("tutor", "compare", "components", "lab")
#: The course whose exercises a lab step may name (``assets/exercises/``).
EXERCISE_COURSE = "pv112-05"
#: The most steps a lesson may have (a 90-minute lecture has about 20 live moments).
MAX_STEPS = 200
TITLE_LIMIT = 80
CAPTION_LIMIT = 400
LABEL_LIMIT = 40
#: A step's presenter notes: what the lecturer says (a few paragraphs, not the room's text).
NOTES_LIMIT = 2000
#: Unicode categories a title, caption or label may not hold: control characters (a tab, a
#: newline, ESC) and line and paragraph separators. One line each; the bar wraps a caption.
UNDRAWABLE = frozenset({"Cc", "Zl", "Zp"})


class LessonError(ValueError):
    """A lesson that cannot be used; the message is one line naming the file and the key."""


@dataclass(frozen=True)
class Texts:
    """A kind: one string per language, ``{ cs = "...", en = "..." }``, each non-empty.

    With ``lists``, one list of strings per language instead (a comparison's panel labels);
    with ``every`` False, any of the languages (a lecturer's notes, for the lecturer).
    """

    limit: int
    lists: bool = False
    every: bool = True

    @property
    def allowed(self) -> str:
        """What the kind allows, for messages."""
        langs = ", ".join(LANGUAGES)
        what = _("a list of strings") if self.lists else _("a string")
        table = (_("a table with {langs}, each {what} of 1 to {limit} characters, e.g. ")
                 if self.every else
                 _("a table with any of {langs}, each {what} of 1 to {limit} characters, "
                   "e.g. "))
        return (table.format(langs=langs, what=what, limit=self.limit)
                + ('{ cs = ["ano", "ne"], en = ["yes", "no"] }' if self.lists
                   else '{ cs = "Útlum", en = "Attenuation" }'))

    def parse(self, value: Any) -> dict[str, Any]:
        """The value, checked; raises KindError."""
        if not isinstance(value, dict):
            raise KindError(_("not a table"), self.allowed)
        for lang in value:
            if lang not in LANGUAGES:
                raise KindError(_("names the language {lang}").format(lang=show(lang)),
                                self.allowed)
        out = {}
        if not value and not self.every:
            raise KindError(_("is empty"), self.allowed)
        for lang in LANGUAGES:
            if lang not in value:
                if not self.every:
                    continue
                raise KindError(_("has no {lang} text").format(lang=lang), self.allowed)
            items = value[lang] if self.lists else [value[lang]]
            if self.lists and not isinstance(items, list):
                raise KindError(_("{lang} is not a list").format(lang=lang), self.allowed)
            for text in items:
                if not isinstance(text, str) or not text.strip():
                    raise KindError(_("{lang}: {text} is not a non-empty string").format(
                        lang=lang, text=show(text)), self.allowed)
                if any(unicodedata.category(ch) in UNDRAWABLE for ch in text):
                    # drawn as boxes, and a line break pushed a caption out of its bar
                    raise KindError(_("{lang}: {text} holds a control character or a line "
                                      "break").format(lang=lang, text=show(text)),
                                    self.allowed)
                if len(text) > self.limit:
                    raise KindError(_("{lang} has {n} characters").format(
                        lang=lang, n=len(text)), self.allowed)
            out[lang] = tuple(items) if self.lists else items[0]
        return out


def _f(default: Any, kind: Any, doc: str) -> Any:
    # As the scene's fields: the kind on the metadata is what a file may say.
    return field(default=default, metadata={"kind": kind, "doc": doc, "slider": None})


#: A point of the screen view: fractions of its width and height from its top-left corner.
PROBE_POINT = Numbers(2, Real(0.0, 1.0), what="fractions (across, down) of the screen view")


@dataclass(frozen=True)
class StepTable:
    """A step file's ``[step]`` table: what the window shows of the step's scene."""

    title: dict = _f(None, Texts(TITLE_LIMIT), "the step's heading, in each language")
    caption: dict = _f(None, Texts(CAPTION_LIMIT),
                       "one or two sentences under the views, in each language")
    slide: int | None = _f(None, Whole(1, 999), "the lecture's slide the step shows")
    demo: str = _f("material", Choice(DEMOS),
                   "whose views and command window: material (Light & Material) or position "
                   "(Light Positioning)")
    page: str = _f("material", Choice(COMMAND_PAGES),
                   "Light & Material's command window page and the panel's tab: material, "
                   "spot (spotlight & attenuation) or lmodel (glLightModel)")
    layout: str = _f("tutor", Choice(LAYOUTS),
                     "tutor: the tutor's views; compare: one screen view per value of compare; "
                     "components: ambient, diffuse, specular and their sum; lab: the shader "
                     "lab on an exercise")
    compare: str | None = _f(None, OptionalText("PATH=V1,V2,... (e.g. material.shininess=8,"
                                                "64,128)"),
                             "with layout = compare: the field and its values")
    labels: dict | None = _f(None, Texts(LABEL_LIMIT, lists=True),
                             "the panels' labels (compare, components), one per panel, in each "
                             "language")
    probe: tuple[float, float] | None = _f(None, PROBE_POINT,
                                           "a probed point of the screen view (the Explain "
                                           "window with its equation, vectors and curves)")
    explain: bool = _f(False, Flag(), "the Explain window and its curves, no point probed yet")
    panel: bool = _f(True, Flag(), "whether the panel of sliders is shown (p toggles it)")
    notes: dict | None = _f(None, Texts(NOTES_LIMIT, every=False),
                            "the presenter's notes: what to say and show, for the lecturer "
                            "only (Ctrl N, or a second screen), in any of the languages")
    code: str = _f("1997", Choice(CODE_FORMS),
                   "the command window's form: 1997 (the tutors' fixed-function calls) or "
                   "modern (buffers, attributes, uniforms and the shader)")
    exercise: str | None = _f(None, OptionalText("an exercise's name, e.g. 01-difuzni"),
                              "with layout = lab: the shader lab's exercise (its template in "
                              "the editor, its battery of scenes)")


@dataclass(frozen=True)
class Step:
    """One step of a lesson.

    Attributes:
        path: The step file.
        name: Its name without ``.toml`` (the exported image is ``name.png``).
        scene: The step's scene (what ``r`` restores).
        table: What the window shows of it.
        compare: The comparison shown (labels in English), or None for the tutor's views.
    """

    path: Path
    name: str
    scene: Scene
    table: StepTable
    compare: Compare | None

    @property
    def demo(self) -> str:
        """Whose views and command window: "material" or "position"."""
        return self.table.demo

    def title(self, lang: str) -> str:
        """The heading in ``lang`` (English for a language the lesson is not written in)."""
        return self.table.title.get(lang, self.table.title["en"])

    def caption(self, lang: str) -> str:
        """The caption in ``lang`` (English for a language the lesson is not written in)."""
        return self.table.caption.get(lang, self.table.caption["en"])

    def notes(self, lang: str) -> str:
        """The presenter notes in ``lang``, else in the other language, else ""."""
        notes = self.table.notes or {}
        return notes.get(lang) or next(iter(notes.values()), "")

    @property
    def exercise(self) -> str | None:
        """The shader lab's exercise of a lab step (its folder's name), or None."""
        return self.table.exercise

    def compare_in(self, lang: str) -> Compare | None:
        """The comparison with its panels labelled in ``lang``."""
        labels = self.table.labels
        if self.compare is None or labels is None:
            return self.compare
        return Compare(self.compare.path, self.compare.values, labels.get(lang, labels["en"]))


@dataclass(frozen=True)
class Lesson:
    """A loaded lesson: its name, its folder and its steps in order."""

    name: str
    folder: Path
    steps: tuple[Step, ...]


def packaged_lessons() -> list[str]:
    """The names of the lessons that come with the app."""
    return sorted(p.name for p in LESSONS_DIR.iterdir() if p.is_dir())


def find_lesson(text: str) -> Path:
    """The folder a ``--lesson`` argument names: a folder path, else a packaged lesson's name.

    A folder wins over a packaged lesson of the same name, so a lecturer's edited copy in the
    current folder is the one used.

    Raises:
        LessonError: neither a folder nor a packaged lesson.
    """
    try:
        path = user_path(text)
        if path.is_dir():
            return path
        exists = path.exists()
    except (UserFileError, OSError, ValueError) as e:
        problem = os_problem(e) if isinstance(e, OSError) else str(e)
        raise LessonError(_("lesson {name}: {problem}").format(
            name=display_path(text), problem=problem)) from None
    packaged = packaged_lessons()
    if text in packaged:
        return LESSONS_DIR / text
    what = _("is not a folder") if exists else _("no such folder")
    raise LessonError(_("lesson {name}: {what}, and not a lesson of the app's (allowed: a "
                        "folder of step files, or {lessons})").format(
        name=display_path(text), what=what, lessons=", ".join(packaged)))


def step_files(folder: Path) -> list[Path]:
    """A lesson folder's step files, in order (``*.toml``, not hidden), at most MAX_STEPS.

    Raises:
        LessonError: the folder cannot be listed, holds no step file or too many.
    """
    name = display_path(folder)
    try:
        files = sorted((p for p in folder.iterdir()
                        if p.name.endswith(".toml") and not p.name.startswith(".")),
                       key=lambda p: p.name)
    except OSError as e:
        raise LessonError(_("{name}: cannot list the lesson folder: {problem}").format(
            name=name, problem=os_problem(e))) from None
    if not files:
        raise LessonError(_("{name}: no step files (a lesson is a folder of NN-name.toml "
                            "files, each a scene with a [step] table)").format(name=name))
    if len(files) > MAX_STEPS:
        raise LessonError(_("{name}: {n} step files (allowed: at most {limit})").format(
            name=name, n=len(files), limit=MAX_STEPS))
    return files


def load_lesson(text: str | os.PathLike[str]) -> Lesson:
    """Load and check every step of a lesson (a packaged lesson's name or a folder).

    Raises:
        LessonError: the first problem, in one line naming the file and the key.
    """
    folder = find_lesson(os.fspath(text))
    steps = tuple(load_step(p) for p in step_files(folder))
    return Lesson(folder.name, folder, steps)


def load_step(path: Path) -> Step:
    """Read one step file: its scene, its ``[step]`` table, and the rules between them.

    Raises:
        LessonError: one line naming the file and the key.
    """
    try:
        path, name, text = read_text_file(path, N_("step file"))
        doc = parse_toml(text, name)
        if "step" not in doc:
            raise SceneError(_("{name}: no [step] table (a step file is a scene plus a [step] "
                               "table with at least title and caption)").format(name=name))
        table = table_from_doc(StepTable, doc.pop("step"), "step", name)
        scene = scene_from_doc(doc, name, path.parent.resolve(), others=("step",))
    except SceneError as e:
        raise LessonError(str(e)) from None
    return Step(path, path.name.removesuffix(".toml"), scene, table,
                _check(table, scene, name))


def _fail(name: str, key: str, value: Any, problem: str, allowed: str) -> LessonError:
    return LessonError(_("{name}: step.{key} = {value}: {problem} (allowed: {allowed})").format(
        name=name, key=key, value=show(value), problem=problem, allowed=allowed))


def _check(table: StepTable, scene: Scene, name: str) -> Compare | None:
    """The rules tying the [step] table to itself and its scene; returns the comparison."""
    for key in ("title", "caption"):
        if getattr(table, key) is None:
            raise LessonError(_("{name}: [step] has no {key} (allowed: {allowed})").format(
                name=name, key=key, allowed=Texts(TITLE_LIMIT).allowed))
    compare = None
    if table.layout == "compare":
        if table.compare is None:
            raise LessonError(_('{name}: step.layout = "compare" needs step.compare (allowed: '
                                'PATH=V1,V2,..., e.g. material.shininess=8,64,128)').format(
                name=name))
        try:
            compare = parse_compare(table.compare)
        except SceneError as e:  # it says the value and what is allowed
            raise LessonError(f"{name}: step.compare: {e}") from None
    elif table.compare is not None:
        raise _fail(name, "compare", table.compare,
                    _('given with layout = "{layout}"').format(layout=table.layout),
                    _('compare only with layout = "compare"'))
    elif table.layout == "components":
        compare = COMPONENTS
    if table.labels is not None:
        if compare is None:
            raise _fail(name, "labels", list(table.labels["en"]), _("given without a comparison"),
                        _('labels only with layout = "compare" or "components"'))
        for lang, labels in table.labels.items():
            if len(labels) != len(compare.values):
                raise _fail(name, f"labels.{lang}", list(labels),
                            n_("{n} label", "{n} labels", len(labels)).format(n=len(labels)),
                            _("one per panel: {n}").format(n=len(compare.values)))
    _check_exercise(table, name)
    for key in ("probe", "explain"):
        if getattr(table, key) and table.layout != "tutor":
            raise _fail(name, key, getattr(table, key),
                        _('given with layout = "{layout}"').format(layout=table.layout),
                        _('a probe and the Explain window only with layout = "tutor"'))
    try:
        mesh = mesh_for_model(scene.model, scene.shading.mode)
        if compare is not None:
            compare.variants(scene)  # each panel's scene, mesh and picked vertex
    except (MeshError, SceneError) as e:
        raise LessonError(f"{name}: {e}") from None
    try:
        check_picked_vertex(scene.model, mesh, name)
    except MeshError as e:  # it names the file itself
        raise LessonError(str(e)) from None
    return compare


def exercise_names(course: str = EXERCISE_COURSE) -> list[str]:
    """The exercises a lab step may name (the app's, by their folders' names)."""
    folder = EXERCISES_DIR / course
    return sorted(p.name for p in folder.iterdir() if (p / "exercise.toml").is_file()) \
        if folder.is_dir() else []


def _check_exercise(table: StepTable, name: str) -> None:
    """A lab step names one of the app's exercises, and only a lab step names one.

    (The exercise itself is loaded, and checked as every exercise is, when the step is shown:
    the lab's modules load only when the lab opens.)
    """
    names = exercise_names()
    if table.layout == "lab":
        if table.exercise not in names:
            raise _fail(name, "exercise", table.exercise, _("not an exercise of the lab"),
                        ", ".join(names))
    elif table.exercise is not None:
        raise _fail(name, "exercise", table.exercise,
                    _('given with layout = "{layout}"').format(layout=table.layout),
                    _('an exercise only with layout = "lab"'))
