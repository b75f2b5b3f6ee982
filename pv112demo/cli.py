"""Command line: open the window, or render a screenshot / print a shader with no display.

Every mistake on the command line or in a file ends in one line on stderr naming what is
wrong, exit status 2, and no traceback.

Language: ``--lang cs|en`` (by default the system's, :func:`pv112demo.i18n.system_language`)
is the window's, and that of the messages about a scene, a mesh or a file, which the window
and the command line share. The flags themselves, ``--help`` and the messages about a flag
stay English: they are argparse's and this module's, for whoever writes the command line.
"""

from __future__ import annotations

import argparse
import contextlib
import difflib
import errno
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from pv112demo import fields, i18n
from pv112demo.commands import CODE_FORMS
from pv112demo.compare import COMPONENTS, Compare, parse_compare
from pv112demo.i18n import N_
from pv112demo.kinds import KindError, printable
from pv112demo.lab import cli as lab_cli
from pv112demo.lessons import Lesson, LessonError, load_lesson, packaged_lessons
from pv112demo.meshes import MeshError, check_picked_vertex, mesh_for_model
from pv112demo.resources import SCENES_DIR
from pv112demo.scene import Scene, SceneError, load_scene
from pv112demo.ui import lecture
from pv112demo.ui.state import UI_SCALE_RANGE, AppState
from pv112demo.userfiles import (
    UserFileError,
    display_path,
    os_problem,
    user_path,
    write_user_files,
)

if TYPE_CHECKING:
    from pv112demo.ui.app import TutorApp

DEMOS = {"material": SCENES_DIR / "light_material.toml",
         "position": SCENES_DIR / "light_position.toml"}
SCREENSHOT_VIEWS = ("screen", "world", "window", "compare", "components")
#: The size of a view image when --size is not given (--probe reads the same view).
VIEW_SIZE = (640, 480)
WINDOWS = ("glfw", "headless")
WINDOW_SIZE = (1280, 720)
#: The largest side of a window or image (a screenshot's buffer is allocated at once).
MAX_SIZE = 8192


def invoked_as(argv0: str) -> tuple[str, str]:
    """(the name usage and messages start with, the command a suggestion shows) for argv[0].

    ``app.py`` in the source tree, the installed ``pv112demo`` command, or
    ``python -m pv112demo``; anything else (a test calling :func:`main`) reads as ``app.py``.
    """
    path = Path(argv0)
    name = path.name.lower()
    if name == "__main__.py" and path.parent.name == "pv112demo":
        return "python -m pv112demo", "python -m pv112demo"
    if name.removesuffix(".exe").removesuffix("-script.py") == "pv112demo":
        return "pv112demo", "pv112demo"
    return "app.py", "python app.py"


PROG, COMMAND = invoked_as(sys.argv[0] if sys.argv else "")
#: The exit status when whoever read the output went away (``... | head``): silence, and the
#: status a Unix tool killed by SIGPIPE has (128 + 13).
EXIT_PIPE = 141
#: The longest message said (a longer one keeps its beginning and end).
MESSAGE_LIMIT = 2000


class OutputError(Exception):
    """The output could not be written (a full disk, an encoding that cannot hold it)."""


def emit(text: str) -> None:
    """Write ``text`` and a newline to stdout, whole or not at all; flushed.

    Raises:
        OutputError: the stream's encoding cannot hold the text (checked before a byte is
            written), or the write failed (a full disk: ENOSPC), in one line.
        BrokenPipeError: the reader went away (``| head``): for :func:`main` to end quietly.
    """
    out = sys.stdout
    encoding = getattr(out, "encoding", None) or "utf-8"
    try:
        (text + "\n").encode(encoding, getattr(out, "errors", None) or "strict")
    except UnicodeEncodeError as e:
        such = printable(e.object[e.start:e.end])
        raise OutputError(f"{PROG}: the output holds characters that this output's encoding "
                          f"({encoding}) cannot write, such as '{such}'; set "
                          "PYTHONIOENCODING=utf-8 (or use --lang en)") from None
    except LookupError:
        pass  # an encoding Python does not know: the write says what it can
    try:
        out.write(text + "\n")
        out.flush()
    except BrokenPipeError:
        raise
    except OSError as e:
        raise OutputError(f"{PROG}: cannot write the output: {os_problem(e)}") from None


def say(message: str) -> None:
    """A message on stderr: one line (controls escaped), in characters stderr can write."""
    err = sys.stderr
    encoding = getattr(err, "encoding", None) or "utf-8"
    text = printable(message, MESSAGE_LIMIT) + "\n"
    try:
        err.write(text.encode(encoding, "backslashreplace").decode(encoding, "replace"))
        err.flush()
    except (OSError, ValueError, LookupError):
        pass  # no stderr to say it on


def _quiet_stdout() -> None:
    """Point stdout at /dev/null, so that nothing more is tried on a pipe whose reader left.

    (Python flushes stdout once more at exit, and would report that failure itself.)
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass  # not a real file (a test's capture): nothing is flushed to a pipe at exit


class UsageError(Exception):
    """A bad flag or file: reported in one line, exit status 2."""


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports errors in one line (no usage block) and exits with status 2."""

    def error(self, message: str) -> None:  # noqa: D102 - argparse's hook
        raise UsageError(f"{self.prog}: {message}{self._did_you_mean(message)} (see --help)")

    def _did_you_mean(self, message: str) -> str:
        """"; did you mean --compare?" for a misspelt flag (``--compre``), else ""."""
        unknown = "unrecognized arguments: "
        if not message.startswith(unknown):
            return ""
        # the names without their dashes: "--" alike in every flag would make any word close
        names = [f[2:] for f in self._option_string_actions if f.startswith("--")]
        for arg in message[len(unknown):].split():
            if arg.startswith("--"):
                close = difflib.get_close_matches(arg[2:].split("=", 1)[0], names, n=1,
                                                  cutoff=0.7)
                if close:
                    return f"; did you mean --{close[0]}?"
        return ""

    def print_help(self, file=None) -> None:  # noqa: D102 - written as all output is
        if file is None or file is sys.stdout:
            emit(self.format_help().rstrip("\n"))
        else:
            super().print_help(file)


def _size(text: str) -> tuple[int, int]:
    w, sep, h = text.lower().partition("x")
    if not sep or not w.isdigit() or not h.isdigit():
        raise argparse.ArgumentTypeError(f"'{text}' is not WIDTHxHEIGHT, e.g. 1280x720")
    return int(w), int(h)


def _compare(text: str) -> Compare:
    try:
        return parse_compare(text)
    except SceneError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def _pixel(text: str) -> tuple[int, int]:
    x, sep, y = text.partition(",")
    if not sep or not x.strip().isdigit() or not y.strip().isdigit():
        raise argparse.ArgumentTypeError(f"'{text}' is not X,Y (a column and a row from the top "
                                         "left, e.g. 320,240)")
    return int(x), int(y)


def _terms(text: str) -> tuple[str, ...]:
    names = [t.strip() for t in text.split(",")] if text.strip() else []
    try:
        return fields.info("shading.terms").kind.parse(names)
    except KindError as e:
        raise argparse.ArgumentTypeError(f"'{text}': {e.problem} (allowed: {e.allowed})") \
            from None


def _epilog() -> str:
    """What skips the window, what an export writes, and examples: the end of ``--help``."""
    lesson = (packaged_lessons() or ["LESSON"])[0]
    return "\n".join([
        "without a window (each does its work and exits; no display needed):",
        "  --screenshot OUT.png    one PNG of --view (screen, world, window, compare, "
        "components)",
        "  --probe X,Y             the lighting equation at a pixel, as text (or --json)",
        "  --print-shader          the shader specialized for the scene",
        "  --lesson L --export DIR every step as DIR/<step file name>.png (e.g.",
        f"                          {lesson} gives DIR/{_first_step(lesson)}.png, ...)",
        "  --check FILE|DIR        grade a student's shaders (see --exercise, --report)",
        "  --list-fields           the field paths, --version, --help",
        "",
        "examples:",
        f"  {COMMAND} --demo position",
        f"  {COMMAND} --screenshot world.png --view world --size 640x480",
        f"  {COMMAND} --compare material.shininess=8,64,128",
        f"  {COMMAND} --lesson {lesson} --export slides",
    ])


def _first_step(lesson: str) -> str:
    from pv112demo.lessons import find_lesson, step_files

    try:
        return step_files(find_lesson(lesson))[0].name.removesuffix(".toml")
    except (LessonError, IndexError):
        return "01-name"


def list_fields() -> str:
    """Every field path and what it allows, one a line (``--list-fields``)."""
    rows = [(path, fields.info(path).allowed) for path in fields.paths()]
    width = max(len(p) for p, _ in rows)
    return "\n".join([f"{p:<{width}}  {allowed}" for p, allowed in rows]
                     + ["(lights[0] stands for any light: lights[1], lights[2], ...; one "
                        "component of a vector: position[3])"])


class _VersionAction(argparse.Action):
    """``--version``: argparse's, with the version read only when asked (see pv112demo)."""

    def __init__(self, option_strings: list[str], dest: str = argparse.SUPPRESS,
                 default: str = argparse.SUPPRESS,
                 help: str = "show program's version number and exit") -> None:  # noqa: A002
        super().__init__(option_strings=option_strings, dest=dest, default=default, nargs=0,
                         help=help)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> None:
        from pv112demo import __version__

        print(f"{PROG} {__version__}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    """The app's flags (moderngl-window's generic ones are not offered: we open the window)."""
    parser = OneLineParser(
        prog=PROG, formatter_class=argparse.RawDescriptionHelpFormatter,
        description="PV112 lighting tutors: Light & Material and Light Positioning.\n"
        "Opens a window, unless a flag below that skips it is given.",
        epilog=_epilog())
    parser.add_argument("--version", action=_VersionAction)
    parser.add_argument("--list-fields", action="store_true",
                        help="print every field path (what --compare, a lesson's step and the "
                        "command window name) with what it allows, and exit")
    parser.add_argument("--demo", choices=sorted(DEMOS), default="material",
                        help="which tutor to start (default: material)")
    parser.add_argument("--scene", type=Path, metavar="S.toml",
                        help="start from a saved scene file instead of the demo's")
    parser.add_argument("--screenshot", type=Path, metavar="OUT.png",
                        help="render headless (no display needed) to a PNG and exit")
    parser.add_argument("--view", choices=SCREENSHOT_VIEWS, default="screen",
                        help="what --screenshot renders (default: screen; compare: one screen "
                        "view per --compare value, side by side; components: ambient, "
                        "diffuse, specular and their sum, side by side)")
    parser.add_argument("--compare", metavar="PATH=V1,V2", type=_compare,
                        help="compare one field's values side by side, e.g. "
                        "material.shininess=8,64,128 (the window opens in the compare layout)")
    parser.add_argument("--probe", type=_pixel, metavar="X,Y",
                        help="explain the screen-view pixel at column X, row Y (origin top "
                        "left, as in the PNG of --screenshot --view screen --size WxH): print "
                        "the lighting equation there and exit; with --screenshot --view window "
                        "the window is shot in probe mode on that pixel of its screen view")
    parser.add_argument("--json", action="store_true",
                        help="with --probe: print the explanation as one JSON object; with "
                        "--check: one JSON object per submission")
    parser.add_argument("--terms", type=_terms, metavar="T1,T2",
                        help="draw only these terms of the equation, overriding the scene's "
                        "[shading] terms: emission, global_ambient, ambient, diffuse, specular")
    parser.add_argument("--size", type=_size, metavar="WxH",
                        help="window or image size in pixels (default: 1280x720 for the "
                        "window, 640x480 for a view)")
    parser.add_argument("--overwrite", action="store_true",
                        help="let --screenshot replace an existing file")
    parser.add_argument("--print-shader", nargs="?", const="readable",
                        choices=("readable", "compiled"), metavar="readable|compiled",
                        help="print the shader source specialized for the scene and exit: "
                        "readable (default: each file's part named, no #line markers) or "
                        "compiled (as the driver is given it)")
    low, high = UI_SCALE_RANGE
    parser.add_argument("--ui-scale", type=float, default=None, metavar="F",
                        help=f"scale the interface ({low:g}..{high:g}, e.g. 1.5 on a projector)")
    parser.add_argument("--fullscreen", action="store_true",
                        help="open the window fullscreen (F11 switches)")
    parser.add_argument("--lang", choices=i18n.LANGUAGES, default=None,
                        help="the language of the window and of the messages about scenes, "
                        "meshes and files (default: the system's, "
                        f"{i18n.system_language()} here)")
    parser.add_argument("--lesson", metavar="NAME|DIR",
                        help="teach a lesson: a folder of step files, or one of the app's "
                        f"({', '.join(packaged_lessons())}); Page Down / Page Up step")
    parser.add_argument("--step", type=int, metavar="N",
                        help="with --lesson: start at step N (1 is the first)")
    parser.add_argument("--export", type=Path, metavar="DIR",
                        help="with --lesson: write every step's window as DIR/STEP.png (DIR is "
                        "made if missing; an existing image is never overwritten) and exit")
    parser.add_argument("--window", choices=WINDOWS, default="glfw",
                        help="glfw (a real window, default) or headless (offscreen, only with "
                        "--screenshot --view window)")
    parser.add_argument("--code", choices=CODE_FORMS, default="1997",
                        help="the command window's form: 1997 (the tutors' fixed-function "
                        "calls, default) or modern (buffers, attributes, uniforms and the "
                        "shader; key c switches)")
    parser.add_argument("--lab", nargs="?", const="", type=str, metavar="FILE",
                        help="open the shader lab: write the lighting in GLSL beside the exact "
                        "reference; FILE (a .frag, or .vert for a vertex-shader exercise) is "
                        "watched and reloaded when saved from any editor (made from the "
                        "exercise's template if missing); --exercise NAME picks the exercise "
                        "(default: FILE's first line, else the first)")
    lab_cli.add_arguments(parser)  # --check and its flags: the shader lab's grader
    return parser


def lesson_from_args(args: argparse.Namespace) -> Lesson | None:
    """The lesson ``--lesson`` names, every step checked (None without the flag).

    Raises:
        LessonError: a missing lesson or a broken step, in one line naming file and key.
        UsageError: ``--step`` beyond the lesson's steps.
    """
    if args.lesson is None:
        return None
    lesson = load_lesson(args.lesson)
    count = len(lesson.steps)
    if args.step is not None and not 1 <= args.step <= count:
        raise UsageError(f"{PROG}: --step {args.step}: lesson {lesson.name} has steps "
                         f"1..{count}")
    return lesson


def _step_index(args: argparse.Namespace) -> int:
    return args.step - 1 if args.step is not None else 0


def scene_from_args(args: argparse.Namespace, lesson: Lesson | None = None) -> Scene:
    """The scene the flags ask for (a lesson's step, a file, else the demo's; ``--terms``)."""
    if lesson is not None:
        return lesson.steps[_step_index(args)].scene.copy()
    scene = load_scene(args.scene if args.scene is not None else DEMOS[args.demo])
    if args.terms is not None:
        fields.assign(scene, "shading.terms", args.terms)
    return scene


def check_mesh(scene: Scene, args: argparse.Namespace) -> None:
    """Build the scene's mesh now, so that a bad mesh or pick is one line before any window.

    Raises:
        MeshError: the mesh cannot be built or read, or ``model.picked_vertex`` is not one
            of its vertices.
    """
    mesh = mesh_for_model(scene.model, scene.shading.mode)
    check_picked_vertex(scene.model, mesh, str(args.scene or DEMOS[args.demo]))


def state_from_args(args: argparse.Namespace, scene: Scene,
                    lesson: Lesson | None = None) -> AppState:
    """The window's state for the flags and their (already loaded) scene or lesson."""
    state = AppState.create(scene, args.demo, scene_path=args.scene,
                            ui_scale=args.ui_scale or 1.0, lang=args.lang or i18n.language())
    if lesson is not None:  # the step says the rest (parse refuses flags that would too)
        state.lesson = lesson
        lecture.show_step(state, _step_index(args))
        state.presentation.start()  # a lesson is taught: the text for the back of the hall
        return state
    if args.view == "components" and args.compare is None:
        state.comparison.set(state, COMPONENTS)
    if args.compare is not None:
        state.comparison.set(state, args.compare)
    if args.probe is not None:
        state.probe_at(args.probe)
    state.lab.code = args.code
    if args.lab is not None:
        exercise, document = lab_from_args(args)
        state.lab.open(state, exercise, document)
    return state


def lab_from_args(args: argparse.Namespace):
    """The exercise and the student's document ``--lab [FILE] [--exercise NAME]`` ask for.

    A FILE that does not exist is made from the exercise's template (never replacing one
    that appears meanwhile); one that exists names its exercise on its first line unless
    ``--exercise`` does.

    Raises:
        UsageError: a bad exercise or file, in one line.
    """
    import time

    from pv112demo.lab.document import LabDocument, stage_of
    from pv112demo.lab.exercises import ExerciseError, exercise_of, load_exercise

    path = user_path(args.lab) if args.lab else None
    try:
        name = args.exercise
        if name is None and path is not None and path.is_file():
            from pv112demo.lab.document import read_shader_text

            name = exercise_of([read_shader_text(path)])
        exercise = load_exercise(name or "01")
    except (ExerciseError, UserFileError) as e:
        raise UsageError(f"{PROG}: --lab: {e}") from None
    if path is None:
        return exercise, None
    stage = stage_of(path, exercise.writes[0])
    if stage not in exercise.writes:
        ext = {"vertex": ".vert", "fragment": ".frag"}[exercise.writes[0]]
        raise UsageError(f"{PROG}: --lab {display_path(args.lab)}: exercise {exercise.name} "
                         f"is written in the {exercise.writes[0]} shader: name a {ext} file")
    try:
        if not path.exists():
            from pv112demo.userfiles import write_user_file

            _name, text = exercise.templates[stage]
            write_user_file(path, text.encode("utf-8"), N_("shader file"))
            print(f"made {display_path(path)} from the template of {exercise.name}")
        return exercise, LabDocument.of_file(path, time.monotonic())
    except UserFileError as e:
        raise UsageError(f"{PROG}: --lab {e}") from None


def _export_folder(text: Path) -> Path:
    """The folder ``--export`` names, checked: not empty, not a link to nowhere or a loop.

    Raises:
        UsageError: in one line.
    """
    name = display_path(text)
    if not str(text).strip() or str(text) == ".":  # Path("") is ".": the current folder
        raise UsageError(f"{PROG}: --export '{name}': an empty folder name (name the folder "
                         "the step images go into, e.g. --export out)")
    try:
        folder = user_path(text)
        if folder.is_symlink() and not folder.exists():
            try:
                os.stat(folder)
            except OSError as e:
                if e.errno == errno.ELOOP:
                    raise UsageError(f"{PROG}: --export {name}: a loop of symbolic links") \
                        from None
            raise UsageError(f"{PROG}: --export {name}: a symbolic link to a missing folder "
                             f"({display_path(os.readlink(folder))}); not followed")
        if folder.exists() and not folder.is_dir():
            raise UsageError(f"{PROG}: --export {name}: is not a folder")
        if not folder.parent.is_dir():
            raise UsageError(f"{PROG}: --export {name}: no such folder "
                             f"{display_path(folder.parent)}")
    except UserFileError as e:
        raise UsageError(f"{PROG}: --export {e}") from None
    except OSError as e:
        raise UsageError(f"{PROG}: --export {name}: {os_problem(e)}") from None
    return folder


def _export(args: argparse.Namespace, scene: Scene, lesson: Lesson) -> int:
    """``--lesson L --export DIR``: every step's window as DIR/STEP.png, all or none.

    Nothing is overwritten, and a failure (a full disk, a file that appeared) leaves no part
    of the set: every image is rendered and written to a temporary before any is published.
    """
    from pv112demo.gpu.headless import png_bytes
    from pv112demo.ui.launch import window_shots

    name = display_path(args.export)
    folder = _export_folder(args.export)
    targets = [folder / f"{step.name}.png" for step in lesson.steps]
    taken = [t for t in targets if t.exists() or t.is_symlink()]
    if taken:
        more = f" (and {len(taken) - 1} more)" if len(taken) > 1 else ""
        raise UsageError(f"{PROG}: --export {name}: {display_path(taken[0].name)} exists"
                         f"{more}; an export never overwrites (choose a new folder)")
    images = [png_bytes(image) for image in window_shots(
        state_from_args(args, scene, lesson), args.size or WINDOW_SIZE,
        range(len(lesson.steps)))]
    made = not folder.exists()
    try:
        folder.mkdir(exist_ok=True)
        write_user_files(list(zip(targets, images)), N_("screenshot"))
    except (UserFileError, OSError) as e:
        if made:
            with contextlib.suppress(OSError):
                folder.rmdir()  # only if nothing is in it
        if isinstance(e, UserFileError):
            raise UsageError(f"{PROG}: --export {e}") from None
        raise UsageError(f"{PROG}: --export {name}: {os_problem(e)}") from None
    emit(f"{len(targets)} step images of lesson {lesson.name} in {name}")
    return 0


def _screenshot(args: argparse.Namespace, scene: Scene, lesson: Lesson | None = None) -> int:
    from pv112demo.gpu.headless import HeadlessRenderer, save_png

    name = display_path(args.screenshot)
    try:
        out = user_path(args.screenshot)
        if out.suffix.lower() != ".png":
            raise UsageError(f"{PROG}: --screenshot {name}: the file name must end in .png")
        exists, folder = out.exists(), out.parent.is_dir()
    except UserFileError as e:
        raise UsageError(f"{PROG}: --screenshot {e}") from None
    except OSError as e:  # a name too long for the file system, a loop of links
        raise UsageError(f"{PROG}: --screenshot {name}: {os_problem(e)}") from None
    if exists and not args.overwrite:
        raise UsageError(f"{PROG}: --screenshot {name}: file exists; not overwritten "
                         "(add --overwrite to replace it)")
    if not folder:
        raise UsageError(f"{PROG}: --screenshot {name}: no such directory "
                         f"{display_path(out.parent)}")
    step = lesson.steps[_step_index(args)] if lesson is not None else None
    given = args.compare or (step.compare_in("en") if step is not None else None)
    if args.view == "compare" and given is None:
        raise UsageError(f"{PROG}: --view compare needs --compare PATH=V1,V2,... "
                         "(e.g. --compare material.shininess=8,64,128)")
    if args.view == "window":
        from pv112demo.ui.launch import screenshot_window

        image = screenshot_window(state_from_args(args, scene, lesson),
                                  size=args.size or WINDOW_SIZE)
    else:
        renderer = HeadlessRenderer()
        size = args.size or VIEW_SIZE
        if args.view in ("compare", "components"):
            compare = given if args.view == "compare" else COMPONENTS
            image = renderer.render_compare(compare.variants(scene), size)
        else:
            image = renderer.render(scene, args.view, size)
    try:
        save_png(image, out, overwrite=args.overwrite)
    except UserFileError as e:
        raise UsageError(f"{PROG}: --screenshot {e}") from None
    return 0


def _probe(args: argparse.Namespace, scene: Scene) -> int:
    """Print the explanation of one screen-view pixel (``--probe X,Y [--json]``)."""
    from pv112demo.explain import text, to_json
    from pv112demo.gpu.headless import HeadlessRenderer

    w, h = size = args.size or VIEW_SIZE
    x, y = args.probe
    if not (x < w and y < h):
        raise UsageError(f"{PROG}: --probe {x},{y}: outside the {w}x{h} screen view (columns "
                         f"0..{w - 1}, rows 0..{h - 1}; --size sets it)")
    renderer = HeadlessRenderer()
    try:
        (ex,) = renderer.explain(scene, size, [args.probe])
    except (MeshError, ValueError) as e:
        raise UsageError(f"{PROG}: --probe {x},{y}: {e}") from None
    finally:
        renderer.release()
    emit(json.dumps(to_json(ex)) if args.json else text(ex))
    return 0


def _print_shader(scene: Scene, form: str = "readable") -> int:
    from pv112demo.gpu.programs import feature_key, program_shader_sources
    from pv112demo.gpu.shader_source import readable_text

    mesh = mesh_for_model(scene.model, scene.shading.mode)
    key = feature_key(scene, color_material=mesh.colors is not None and scene.model.vertex_colors)
    vs, fs = (readable_text(s) if form == "readable" else s.text
              for s in program_shader_sources(key))
    emit("\n".join([f"// feature key: {key.describe()}",
                    "// ---- vertex shader (shaders/surface.vert with its #defines and "
                    "includes) ----", vs,
                    "// ---- fragment shader (shaders/surface.frag) ----", fs]))
    return 0


def _has_display() -> bool:
    if sys.platform != "linux":
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def parse(argv: Sequence[str]) -> argparse.Namespace:
    """The flags, checked beyond what argparse checks.

    Raises:
        UsageError: a bad flag, in one line.
    """
    args = build_parser().parse_args(list(argv))
    i18n.use(args.lang or i18n.system_language())
    low, high = UI_SCALE_RANGE
    if args.ui_scale is not None and not low <= args.ui_scale <= high:
        raise UsageError(f"{PROG}: --ui-scale {args.ui_scale:g}: allowed {low:g}..{high:g}")
    if args.size is not None and not (1 <= args.size[0] <= MAX_SIZE
                                      and 1 <= args.size[1] <= MAX_SIZE):
        raise UsageError(f"{PROG}: --size {args.size[0]}x{args.size[1]}: each side must be "
                         f"1..{MAX_SIZE}")
    if args.json and args.probe is None and args.check is None:
        raise UsageError(f"{PROG}: --json goes with --probe X,Y (it prints the probe's "
                         "explanation as JSON) or --check FILE")
    problem = lab_cli.check_arguments(args, PROG)
    if problem is not None:
        raise UsageError(problem)
    if args.view == "components" and args.compare is not None:
        raise UsageError(f"{PROG}: --view components is a comparison of its own; leave out "
                         "--compare (or use --view compare)")
    for flag, given in (("--step", args.step is not None), ("--export", args.export)):
        if given and args.lesson is None:
            raise UsageError(f"{PROG}: {flag} goes with --lesson NAME|DIR")
    if args.lesson is not None:
        for flag, given in (("--scene", args.scene), ("--compare", args.compare),
                            ("--probe", args.probe), ("--terms", args.terms is not None)):
            if given:
                raise UsageError(f"{PROG}: {flag} with --lesson: each step of a lesson says "
                                 "its scene, layout and probe (edit the step file instead)")
    if args.lab is not None:
        for flag, given in (("--lesson", args.lesson), ("--scene", args.scene),
                            ("--compare", args.compare), ("--probe", args.probe),
                            ("--print-shader", args.print_shader), ("--terms", args.terms)):
            if given:
                raise UsageError(f"{PROG}: {flag} with --lab: the lab draws its exercise's "
                                 "scenes (leave it out)")
        if args.screenshot is not None and args.view != "window":
            raise UsageError(f"{PROG}: --lab --screenshot takes the whole window: add --view "
                             "window")
    if args.export is not None:
        for flag, given in (("--step", args.step is not None),
                            ("--screenshot", args.screenshot), ("--print-shader",
                                                                args.print_shader)):
            if given:
                raise UsageError(f"{PROG}: {flag} with --export: the export writes every "
                                 "step's window (leave it out)")
    return args


def headless_app(argv: Sequence[str], size: tuple[int, int] = WINDOW_SIZE) -> TutorApp:
    """The app in an offscreen window from command-line flags (tests, the benchmark)."""
    from pv112demo.ui.launch import create_app

    args = parse(argv)
    lesson = lesson_from_args(args)
    return create_app(state_from_args(args, scene_from_args(args, lesson), lesson), "headless",
                      size)


def _is_context_error(e: Exception) -> bool:
    # Imported only here: the command line does not load GL libraries before it needs them.
    from pv112demo.gpu.errors import ContextError

    return isinstance(e, ContextError)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status.

    0, or 2 with one line on stderr (a bad flag or file, output that cannot be written: a full
    disk, an encoding that cannot hold it); :data:`EXIT_PIPE` and silence when the reader of
    the output went away (``| head``), as Unix tools do.
    """
    try:
        try:
            code = _run(argv)
        except SystemExit as e:  # argparse, after --help
            if e.code not in (0, None):
                raise
            code = 0
        sys.stdout.flush()  # what is still buffered fails here, not at exit
        return code
    except BrokenPipeError:
        _quiet_stdout()
        return EXIT_PIPE
    except OutputError as e:
        say(str(e))
        return 2


def _run(argv: Sequence[str] | None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = parse(argv)
        if args.list_fields:
            emit(list_fields())
            return 0
        if args.check is not None:
            return lab_cli.run(args)
        # The scene is loaded once, here; a bad scene or mesh file is reported in one line
        # before any window opens.
        lesson = lesson_from_args(args)  # every step checked before any window opens
        scene = scene_from_args(args, lesson)
        check_mesh(scene, args)
        if args.compare is not None:  # each value checked as in a scene file, before a window
            args.compare.variants(scene)
        if args.print_shader:
            return _print_shader(scene, args.print_shader)
        if lesson is not None and args.export is not None:
            return _export(args, scene, lesson)
        if args.probe is not None and (args.screenshot is None or args.view != "window"):
            _probe(args, scene)
            if args.screenshot is None:
                return 0
        if args.screenshot is not None:
            return _screenshot(args, scene, lesson)
        if args.window == "headless":
            raise UsageError(f"{PROG}: --window headless draws nothing to look at; use it with "
                             "--screenshot OUT.png --view window")
        if not _has_display():
            raise UsageError(f"{PROG}: no display to open a window on (DISPLAY is not set); "
                             f"render headless instead: {COMMAND} --screenshot out.png "
                             "[--view screen|world|window]")
        from pv112demo.ui.launch import create_app, run_loop

        run_loop(create_app(state_from_args(args, scene, lesson), "glfw",
                            args.size or WINDOW_SIZE, fullscreen=args.fullscreen,
                            system_scale=args.ui_scale is None))
        return 0
    except (UsageError, SceneError, MeshError, LessonError) as e:
        say(str(e))
        return 2
    except Exception as e:
        # What the machine lacks (EGL, GL 3.3, a display a window can open on), in one line;
        # anything else is a bug of ours and keeps its traceback.
        if not _is_context_error(e):
            raise
        say(f"{PROG}: {printable(str(e), 300)}")
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
