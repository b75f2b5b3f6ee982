"""``python app.py --check student.frag ...``: the shader lab's grader on the command line.

::

    python app.py --check student.frag [--vert student.vert] [--exercise NAME] [--json]
                  [--report DIR] [--jobs N] [--time-limit S] [--lang cs|en]
    python app.py --check submissions/          # a class: one folder (or file) per student

Each argument of ``--check`` is a submission: a shader file (``.vert`` is the vertex stage,
any other the fragment stage), or a folder holding one student's shaders, or a folder of such
folders and files (a course's submissions: each student's folder, or ``NAME.frag`` with
``NAME.vert`` beside it). The exercise is ``--exercise`` or the file's first line
(``// exercise: 03-phong``, as the templates have it).

One submission is graded here, in this process: the table, a failing scene's worst pixel,
the diagnosis (or ``--json``: one object); a draw that runs past ``--time-limit`` ends the
grader with one line, exit 2. Several are graded by worker processes
(:mod:`pv112demo.lab.batch`), one line (or JSON line) per submission as each is done and a
summary table at the end (on stderr with ``--json``, so stdout is one JSON object per line).

Exit status: 0 every scene of every submission passes, 1 one fails, 2 a shader that does not
compile or that the lab cannot fill, a bad file or flag (one line each).

This module is imported when the command line is built: it adds the flags and imports nothing
heavy; the grader itself is imported by :func:`run`.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from pv112demo.i18n import N_, _, n_

#: How long one step of grading (the compile, one scene, the diagnosis) may take, in seconds.
TIME_LIMIT = 30.0
#: The stages as the messages name them (translated where shown).
STAGE_NAMES = {"vertex": N_("vertex"), "fragment": N_("fragment")}
#: Extensions of a submission folder's shader files, and their stage.
SHADER_EXTENSIONS = {".frag": "fragment", ".vert": "vertex"}
#: The largest class graded at once.
MAX_SUBMISSIONS = 5000


class CheckError(Exception):
    """A bad flag or file for --check: one line, exit status 2."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The grader's flags (``--json`` is the command line's own, shared with --probe)."""
    parser.add_argument("--check", nargs="+", type=Path, metavar="FILE|DIR",
                        help="grade shaders against the exact core: each a student's fragment "
                        "(or .vert) shader, a student's folder, or a folder of them (a class); "
                        "exit 0 all pass, 1 one fails, 2 refused")
    parser.add_argument("--vert", type=Path, metavar="FILE.vert",
                        help="with --check FILE: the student's vertex shader")
    parser.add_argument("--exercise", metavar="NAME",
                        help="with --check or --lab: the exercise (a name, its number, or a "
                        "folder; default: the file's first line, // exercise: NAME)")
    parser.add_argument("--report", type=Path, metavar="DIR",
                        help="with --check: write per scene the student's picture, the "
                        "reference and the amplified difference as PNGs (never overwriting)")
    parser.add_argument("--jobs", type=int, metavar="N",
                        help="with --check of several submissions: worker processes (default: "
                        "the CPU count)")
    parser.add_argument("--time-limit", type=float, metavar="S",
                        help=f"with --check: the longest one draw may take (default "
                        f"{TIME_LIMIT:g} s)")


def check_arguments(args: argparse.Namespace, prog: str) -> str | None:
    """The first problem with the grader's flags, as one line (None: they are fine)."""
    if args.check is None:
        for flag, given in (("--vert", args.vert), ("--report", args.report),
                            ("--jobs", args.jobs), ("--time-limit", args.time_limit)):
            if given is not None:
                return f"{prog}: {flag} goes with --check FILE"
        if args.exercise is not None and getattr(args, "lab", None) is None:
            return f"{prog}: --exercise goes with --check FILE or --lab [FILE]"
        return None
    if getattr(args, "lab", None) is not None:
        return f"{prog}: --lab with --check: the lab is the window's, the grader the command " \
            "line's (leave one out)"
    for flag, given in (("--screenshot", args.screenshot), ("--lesson", args.lesson),
                        ("--probe", args.probe), ("--print-shader", args.print_shader),
                        ("--compare", args.compare), ("--scene", args.scene)):
        if given:
            return (f"{prog}: {flag} with --check: the grader draws the exercise's own scenes "
                    "(leave it out)")
    if args.vert is not None and len(args.check) != 1:
        return f"{prog}: --vert goes with one --check FILE (a class: one folder per student)"
    if args.jobs is not None and not 1 <= args.jobs <= 64:
        return f"{prog}: --jobs {args.jobs}: allowed 1..64"
    if args.time_limit is not None and not 0.1 <= args.time_limit <= 3600:
        return f"{prog}: --time-limit {args.time_limit:g}: allowed 0.1..3600 seconds"
    return None


# --------------------------------------------------------------------------------------------
# Submissions
# --------------------------------------------------------------------------------------------


@dataclass
class Submission:
    """One student's files.

    Attributes:
        label: How it is named (the path given, or the student's folder or file stem).
        files: Stage -> the file.
        problem: Why it cannot be graded (one line), or None.
    """

    label: str
    files: dict[str, Path] = field(default_factory=dict)
    problem: str | None = None


def _stage(path: Path) -> str:
    return SHADER_EXTENSIONS.get(path.suffix.lower(), "fragment")


def _shaders_in(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.suffix.lower() in SHADER_EXTENSIONS
                  and not p.name.startswith(".") and p.is_file())


def _from_files(label: str, files: list[Path]) -> Submission:
    sub = Submission(label)
    for f in files:
        stage = _stage(f)
        if stage in sub.files:
            sub.problem = _("{label}: two {stage} shaders ({a}, {b}): which one?").format(
                label=label, stage=_(STAGE_NAMES[stage]), a=sub.files[stage].name, b=f.name)
            return sub
        sub.files[stage] = f
    return sub


def submissions(paths: list[Path], vert: Path | None) -> list[Submission]:
    """The submissions the ``--check`` arguments name (see the module's text).

    A folder is one student's when it holds shader files, at most one per stage, and no
    folder of them; else it is a class: each of its folders is a student's, and its files
    are grouped by name (``alice.frag`` and ``alice.vert``).

    Raises:
        CheckError: an argument that is neither a file nor a folder, or a folder without
            shaders.
    """
    from pv112demo.userfiles import display_path

    out: list[Submission] = []
    for path in paths:
        name = display_path(path)
        try:
            is_dir, exists = path.is_dir(), path.exists()
            children = sorted(c for c in path.iterdir() if not c.name.startswith(".")) \
                if is_dir else []
            folders = [c for c in children if c.is_dir()]
        except OSError as e:
            raise CheckError(f"--check {name}: {e.strerror}") from None
        if not is_dir:
            if not exists:
                raise CheckError(f"--check {name}: no such file or folder")
            out.append(_from_files(name, [path] + ([vert] if vert is not None else [])))
            continue
        own = [c for c in children if c.suffix.lower() in SHADER_EXTENSIONS and c.is_file()]
        stages = [_stage(f) for f in own]
        if own and len(set(stages)) == len(stages) and not any(_shaders_in(f) for f in folders):
            out.append(_from_files(name, own))
            continue
        before = len(out)
        for child in folders:
            inner = _shaders_in(child)
            out.append(_from_files(display_path(child), inner) if inner else Submission(
                display_path(child), problem=_("{name}: no .frag or .vert file").format(
                    name=display_path(child))))
        groups: dict[Path, list[Path]] = {}
        for f in own:
            groups.setdefault(f.with_suffix(""), []).append(f)
        out += [_from_files(display_path(files[0] if len(files) == 1 else stem), files)
                for stem, files in groups.items()]
        if len(out) == before:
            raise CheckError(f"--check {name}: no shader files in the folder (.frag, .vert), "
                               "nor folders of them")
    if len(out) > MAX_SUBMISSIONS:
        raise CheckError(f"--check: {len(out)} submissions (allowed: at most {MAX_SUBMISSIONS})")
    return out


def _read(sub: Submission) -> tuple[dict[str, tuple[bytes, str]], str | None]:
    """The submission's files as (bytes, name) by stage, or the first problem reading them."""
    from pv112demo.lab.glsl_check import MAX_SOURCE_BYTES, SHADER_FILE, _too_big
    from pv112demo.userfiles import UserFileError, display_path, read_user_file

    student = {}
    for stage, path in sub.files.items():
        name = display_path(path)
        try:
            data = read_user_file(path, SHADER_FILE, MAX_SOURCE_BYTES + 1)
        except UserFileError as e:
            return {}, str(e)
        if len(data) > MAX_SOURCE_BYTES:
            return {}, str(_too_big(name, len(data)))
        student[stage] = (data, name)
    return student, None


def _exercise_name(sub_label: str, student: dict[str, tuple[bytes, str]],
                   given: str | None) -> tuple[str | None, str | None]:
    from pv112demo.lab.exercises import exercise_of, packaged_exercises

    if given is not None:
        return given, None
    name = exercise_of([data.decode("utf-8", "replace") for data, _n in student.values()])
    if name is None:
        return None, _("{label}: which exercise? Give --exercise NAME, or keep the template's "
                       "first line // exercise: NAME (exercises: {names})").format(
            label=sub_label, names=", ".join(packaged_exercises()))
    return name, None


# --------------------------------------------------------------------------------------------
# Running
# --------------------------------------------------------------------------------------------


class Watchdog:
    """Ends the process with one line when a step of grading runs past its time limit.

    A GL draw cannot be interrupted from Python; a student's long loop would hold the grader
    for ever. The watchdog thread prints the step and exits with status 2.
    """

    def __init__(self, limit: float, label: str) -> None:
        self.limit = limit
        self.label = label
        self.phase = "start"
        self.since = time.monotonic()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, daemon=True)

    def step(self, phase: str) -> None:
        """A new step begins."""
        self.phase, self.since = phase, time.monotonic()

    def _watch(self) -> None:
        while not self._stop.wait(0.05):
            if time.monotonic() - self.since > self.limit:
                from pv112demo.lab.batch import timed_out

                sys.stdout.flush()
                print(timed_out(self.label, self.phase, self.limit), file=sys.stderr,
                      flush=True)
                os._exit(2)

    def __enter__(self) -> Watchdog:
        self.since = time.monotonic()
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()


_SAFE = re.compile(r"[^A-Za-z0-9._-]+")


def _report_folder(base: Path, label: str, taken: set[str]) -> Path:
    name = _SAFE.sub("_", Path(label).name.removesuffix(".frag").removesuffix(".vert")) or "s"
    candidate, k = name, 2
    while candidate in taken:
        candidate, k = f"{name}-{k}", k + 1
    taken.add(candidate)
    return base / candidate


def _check_report(base: Path | None) -> Path | None:
    """The report folder, refused in one line if it would overwrite anything."""
    if base is None:
        return None
    from pv112demo.userfiles import UserFileError, display_path, user_path

    name = display_path(base)
    try:
        folder = user_path(base)
        if folder.exists() and not folder.is_dir():
            raise CheckError(f"--report {name}: is not a folder")
        if folder.is_dir() and any(folder.iterdir()):
            raise CheckError(f"--report {name}: the folder is not empty; a report never "
                               "overwrites (choose a new folder)")
        if not folder.parent.is_dir():
            raise CheckError(f"--report {name}: no such folder {display_path(folder.parent)}")
    except UserFileError as e:
        raise CheckError(f"--report {e}") from None
    except OSError as e:
        raise CheckError(f"--report {name}: {e.strerror}") from None
    return folder


def run(args: argparse.Namespace) -> int:
    """Grade the ``--check`` submissions; returns the exit status."""
    from pv112demo import i18n

    try:
        subs = submissions(list(args.check), args.vert)
        report = _check_report(args.report)
    except CheckError as e:
        print(str(e), file=sys.stderr)
        return 2
    limit = args.time_limit or TIME_LIMIT
    if len(subs) == 1:
        return _run_one(subs[0], args, report, limit)
    return _run_class(subs, args, report, limit, i18n.language())


def _prepare(sub: Submission, given: str | None):
    """(job, None) or (None, the line that refuses it)."""
    from pv112demo.lab.batch import Job

    if sub.problem is not None:
        return None, sub.problem
    student, problem = _read(sub)
    if problem is not None:
        return None, problem
    name, problem = _exercise_name(sub.label, student, given)
    if problem is not None:
        return None, problem
    return Job(0, sub.label, name, student), None


def _needs(ex, job, label: str) -> str | None:
    for stage in ex.writes:
        if stage not in job.student:
            return _("{label}: exercise {name} needs your {stage} shader (--check FILE.{ext}"
                     "{more})").format(label=label, name=ex.name, stage=_(STAGE_NAMES[stage]),
                                       ext="vert" if stage == "vertex" else "frag",
                                       more=", --vert FILE.vert" if stage == "vertex" else "")
    return None


def _run_one(sub: Submission, args: argparse.Namespace, report: Path | None,
             limit: float) -> int:
    import json

    from pv112demo.lab.exercises import ExerciseError, load_exercise

    job, problem = _prepare(sub, args.exercise)
    if problem is not None:
        print(problem, file=sys.stderr)
        return 2
    try:
        ex = load_exercise(job.exercise)
    except ExerciseError as e:
        print(str(e), file=sys.stderr)
        return 2
    problem = _needs(ex, job, sub.label)
    if problem is not None:
        print(problem, file=sys.stderr)
        return 2
    from pv112demo.gpu.headless import create_context
    from pv112demo.lab.grade import grade
    from pv112demo.lab.output import text, to_json
    from pv112demo.lab.render import LabRenderer

    lab = LabRenderer(create_context())
    with Watchdog(limit, sub.label) as dog:
        g = grade(lab, ex, job.student, progress=dog.step)
    words = text(g)
    if args.json:
        print(json.dumps({"submission": sub.label, **to_json(g)}, ensure_ascii=False))
    elif g.refused:
        print(words, file=sys.stderr)
    else:
        print(words)
    if report is not None and not g.refused:
        from pv112demo.lab.report import write_report
        from pv112demo.userfiles import UserFileError

        try:
            write_report(report, g, words)
        except UserFileError as e:
            print(f"--report {e}", file=sys.stderr)
            return 2
    return g.status


def _run_class(subs: list[Submission], args: argparse.Namespace, report: Path | None,
               limit: float, lang: str) -> int:
    import json

    from pv112demo.lab.batch import Result, grade_all, refused
    from pv112demo.lab.exercises import ExerciseError, load_exercise

    start = time.perf_counter()
    jobs, results = [], []
    exercises: dict[str, object] = {}
    taken: set[str] = set()
    for index, sub in enumerate(subs):
        job, problem = _prepare(sub, args.exercise)
        if job is not None:
            job.index = index
            try:
                ex = exercises.get(job.exercise) or load_exercise(job.exercise)
                exercises[job.exercise] = ex
                problem = _needs(ex, job, sub.label)
            except ExerciseError as e:
                problem = str(e)
        if problem is not None:
            from pv112demo.lab.batch import Job

            results.append(refused(Job(index, sub.label, args.exercise or "", {}), problem))
            continue
        if report is not None:
            job.report = str(_report_folder(report, sub.label, taken))
        jobs.append(job)
    out = sys.stdout

    def emit(r: Result) -> None:
        if args.json:
            print(json.dumps(r.json, ensure_ascii=False), file=out, flush=True)
        elif r.status == 2:  # its one line (or the compiler's lines) names it
            print(r.text, file=out, flush=True)
        else:
            passed, total, what = r.summary
            print(f"{r.label}: {_status(r.status)} ({passed}/{total})"
                  + (f": {what}" if what else ""), file=out, flush=True)

    for r in results:
        emit(r)
    workers = args.jobs or min(os.cpu_count() or 1, max(1, len(jobs)))
    if jobs:
        for r in grade_all(jobs, workers, limit, lang):
            results.append(r)
            emit(r)
    seconds = time.perf_counter() - start
    summary = _summary(results, seconds, workers if jobs else 0)
    print(summary, file=sys.stderr if args.json else sys.stdout)
    return max((r.status for r in results), default=0)


def _status(status: int) -> str:
    return (_("pass"), _("FAIL"), _("error"))[status]


def _summary(results: list, seconds: float, workers: int) -> str:
    results = sorted(results, key=lambda r: r.index)
    width = max([len(r.label) for r in results] + [len(_("submission"))])
    lines = [f"{_('submission'):<{width}}  {_('exercise'):<20}  {_('result'):<6}  "
             f"{_('scenes'):>6}  {_('diagnosis')}"]
    for r in results:
        passed, total, what = r.summary
        scenes = f"{passed}/{total}" if total else "-"
        what = what if r.status != 2 else what.removeprefix(f"{r.label}: ")
        lines.append(f"{r.label:<{width}}  {r.json.get('exercise', ''):<20}  "
                     f"{_status(r.status):<6}  "
                     f"{scenes:>6}  {what}")
    counts = [sum(r.status == s for r in results) for s in (0, 1, 2)]
    per_minute = len(results) / seconds * 60 if seconds > 0 else 0.0
    lines.append(n_("{n} submission: {p} pass, {f} fail, {e} refused; {s:.1f} s ({m:.1f} per "
                    "minute, {w} workers)",
                    "{n} submissions: {p} pass, {f} fail, {e} refused; {s:.1f} s ({m:.1f} per "
                    "minute, {w} workers)", len(results)).format(
        n=len(results), p=counts[0], f=counts[1], e=counts[2], s=seconds, m=per_minute,
        w=workers))
    return "\n".join(lines)
