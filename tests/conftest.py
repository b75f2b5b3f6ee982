"""Shared test set-up: strict floating point, hypothesis profiles, the stress budget.

With ``PV112DEMO_NO_SKIP=1`` (``.ci/run`` and the GitHub workflow set it) a GL, oracle or
real-window test that skips fails the run instead (:func:`pytest_runtest_makereport`): those
tests carry the accuracy claims, and on the CI machine (Mesa llvmpipe, Xvfb, xdotool) every
one of them can run. It is a variable of our own: GitHub sets ``CI=true`` on every runner,
also where a test cannot run (no Xvfb on macOS). A test that needs one system
(``@pytest.mark.needs("linux", "why")``, or "posix"; every ``xvfb`` test needs Linux) is
skipped elsewhere saying why, and that skip never fails the run; so is one that calls
:func:`platform_skip`.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

# PyOpenGL picks its platform once, on first import; the fixed-function oracle (tests/ffgl.py)
# drives an EGL context, which PyOpenGL 3.1.x sees only with its "egl" platform. Set before
# any test module (or anything it imports) can import OpenGL; ffgl probes that it worked.
if "OpenGL" not in sys.modules:
    os.environ["PYOPENGL_PLATFORM"] = "egl"
# The messages the tests read are the English ones, whatever this machine's locale (the app's
# default language is the system's); a test of the Czech ones asks for them (--lang cs).
os.environ["LANGUAGE"] = "en"
# The app's own file dialog, never the desktop's (zenity on a developer's machine): the tests,
# and the real windows they start, meet the same dialog everywhere (pv112demo/ui/dialog.py).
os.environ["PV112DEMO_DIALOGS"] = "app"

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import HealthCheck, Phase, settings  # noqa: E402

# Every overflow, invalid operation or division by zero in the code under test is a bug.
np.seterr(all="raise")

settings.register_profile(
    "default", max_examples=200, deadline=None, derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("thorough", max_examples=5000, deadline=None)
# tests/fuzz.py: random cases (its seed), no example database written into the project
settings.register_profile(
    "fuzz", max_examples=200, deadline=None, derandomize=False, database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
# tests/mutations.py: a planted bug only has to be found, not shrunk to its smallest example
settings.register_profile(
    "mutations", max_examples=200, deadline=None, derandomize=True,
    phases=[Phase.explicit, Phase.reuse, Phase.generate],
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--regenerate", action="store_true",
                     help="rewrite the reference screenshots instead of comparing with them")
    parser.addoption("--stress-budget", type=int, default=None,
                     help="cases per stress test (default: a small budget in the normal run)")


def _use_english() -> None:
    i18n = sys.modules.get("pv112demo.i18n")  # not imported yet: nothing was translated
    if i18n is not None:
        i18n.use("en")


@pytest.fixture(autouse=True)
def _english():
    """Every test starts in English; one that switches to Czech does not leak it."""
    _use_english()
    yield
    _use_english()


#: Where a test with cwd = the project would write by mistake (a default name in the current
#: folder, a copy kept at a window's close): looked at around every test.
_WATCHED = ("", "tests", "shaders", "shaders/lab", "assets", "docs")
#: Caches the tools write into the current folder by design.
_CACHES = {"__pycache__", ".pytest_cache", ".hypothesis", ".ruff_cache", ".venv",
           "pv112demo.egg-info"}
#: On CI's clean clone a changed file is a test's doing too; on a developer's machine it may
#: be their editor's (saved while the suite runs), so there only files made or removed count.
_STRICT = os.environ.get("CI") == "true" or os.environ.get("PV112DEMO_NO_SKIP") == "1"


def _editors_own(name: str) -> bool:
    """vim's swap files, emacs's locks and backups: an editor's, never a test's."""
    return name.startswith((".", "#")) or name.endswith("~")


def _project_files() -> dict[str, tuple[int, int]]:
    root = Path(__file__).resolve().parent.parent
    out: dict[str, tuple[int, int]] = {}
    if not (root / "pv112demo").is_dir():  # a copy of this file in a throwaway project
        return out
    for folder in _WATCHED:
        if not (root / folder).is_dir():
            continue
        with os.scandir(root / folder) as entries:
            for e in entries:
                if e.name in _CACHES or _editors_own(e.name):
                    continue
                st = e.stat(follow_symlinks=False)
                out[f"{folder}/{e.name}"] = ((st.st_size, st.st_mtime_ns) if _STRICT and
                                            e.is_file(follow_symlinks=False) else (0, 0))
    return out


@pytest.fixture(autouse=True)
def _no_project_file_changed():
    """No test writes into the project (its files are the user's, its folder the cwd of the
    run): after every test, and every fixture's teardown (autouse: torn down last), the
    project's folders hold the same files (on CI, unchanged too)."""
    before = _project_files()
    yield
    after = _project_files()
    changed = sorted(k for k in before.keys() | after.keys() if before.get(k) != after.get(k))
    assert not changed, f"the test changed project files: {changed}"


@pytest.fixture(autouse=True)
def _strict_floats():
    """Raise on floating-point errors in every test (some libraries reset seterr)."""
    old = np.seterr(all="raise")
    yield
    np.seterr(**old)


@pytest.fixture(autouse=True, scope="session")
def _no_gl_error_after_any_draw():
    """Every draw and transform of every test is followed by ``ctx.error`` (issue 19).

    A forward-compatible context (macOS's; ``MESA_GL_VERSION_OVERRIDE=4.1FC`` here) answers
    what it refuses with an error and draws nothing: a test would otherwise pass on a
    picture that merely lacks a line.
    """
    import moderngl

    originals = {name: getattr(moderngl.VertexArray, name) for name in ("render", "transform")}

    def checked(name):
        original = originals[name]

        def call(self, *args, **kwargs):
            original(self, *args, **kwargs)
            error = self.ctx.error
            if error != "GL_NO_ERROR":
                raise AssertionError(f"{error} after VertexArray.{name} "
                                     f"(program {getattr(self.program, 'glo', '?')})")

        return call

    for name in originals:
        setattr(moderngl.VertexArray, name, checked(name))
    yield
    for name, original in originals.items():
        setattr(moderngl.VertexArray, name, original)


@pytest.fixture(scope="session")
def gl_context():
    """One headless OpenGL context for the whole run (EGL; Mesa's llvmpipe is enough)."""
    from pv112demo.gpu.headless import HeadlessError, create_context

    try:
        ctx = create_context()
    except HeadlessError as e:
        pytest.skip(str(e))
    yield ctx
    ctx.release()


@pytest.fixture
def ctx(gl_context):
    """The GL context, checked for errors after each test (as moderngl's own tests do)."""
    # Other tests make their own contexts current (ImGui's, the fixed-function oracle's).
    gl_context.__enter__()
    gl_context.error  # noqa: B018 - reading it clears a stale error from an earlier test
    yield gl_context
    assert gl_context.error == "GL_NO_ERROR"


@pytest.fixture
def headless(ctx):
    """A headless renderer of the screen and world views on the shared context."""
    from pv112demo.gpu.headless import HeadlessRenderer

    r = HeadlessRenderer(ctx)
    yield r
    r.release()


@pytest.fixture
def app_factory(monkeypatch):
    """Whole windows, headless, from command-line flags (``app_factory("--demo", "position")``),
    settled; closed after the test.

    ``monkeypatch`` first: a test's ``monkeypatch.chdir(tmp_path)`` is undone only after the
    windows are closed (a close writes the lab's unsaved edits into the current folder).
    """
    from pv112demo.cli import headless_app
    from pv112demo.ui.app import SETTLE_FRAMES

    made = []

    def make(*argv: str, size=(1280, 720)):
        app = headless_app(list(argv), size)
        made.append(app)
        for _ in range(SETTLE_FRAMES):
            app.render_frame()
        return app

    yield make
    for app in made:
        app.close()
        app.wnd.destroy()


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    """Say how many cases the stress suite and the fuzzers ran (their budgets: --stress-budget,
    FUZZ_SCALE)."""
    import sys

    module = sys.modules.get("test_stress")
    if module is not None and module.CASES:
        parts = ", ".join(f"{n} {what}" for what, n in module.CASES.items())
        terminalreporter.write_line(f"stress suite: {parts}")
    if module is not None and module.WORST:
        parts = ", ".join(f"{what} {e:.3g}" for what, e in module.WORST.items())
        terminalreporter.write_line(f"stress suite, worst error seen: {parts}")
    fuzz = sys.modules.get("test_fuzz")
    if fuzz is not None and fuzz.CASES:
        parts = ", ".join(f"{n} {what}" for what, n in sorted(fuzz.CASES.items()))
        terminalreporter.write_line(f"fuzzers: {sum(fuzz.CASES.values())} cases ({parts})")
        parts = ", ".join(f"{n} {what}" for what, n in sorted(fuzz.OUTCOMES.items()))
        terminalreporter.write_line(f"fuzzers, how they ended: {parts}")


# --------------------------------------------------------------------------------------------
# Under PV112DEMO_NO_SKIP, GL tests may not skip; tests of one system skip on the others
# --------------------------------------------------------------------------------------------

#: The variable that makes a skipped GL test fail (not CI: GitHub sets CI=true everywhere).
NO_SKIP = "PV112DEMO_NO_SKIP"
#: How a skip for want of a system starts (such a skip never fails the run).
PLATFORM_SKIP = "not on this system: "
#: What each name of ``needs`` means.
SYSTEMS = {"linux": lambda: sys.platform.startswith("linux"),
           "posix": lambda: os.name == "posix", "windows": lambda: os.name == "nt",
           "macos": lambda: sys.platform == "darwin"}


def platform_skip(system: str, reason: str) -> None:
    """Skip the test unless this is ``system`` (a key of SYSTEMS), saying ``reason``."""
    if not SYSTEMS[system]():
        pytest.skip(f"{PLATFORM_SKIP}{system} only ({reason})")


def pytest_runtest_setup(item: pytest.Item) -> None:
    """Skip a test marked ``needs(system, reason)`` (or ``xvfb``) on other systems."""
    for marker in item.iter_markers("needs"):
        platform_skip(*marker.args)
    if item.get_closest_marker("xvfb") is not None:
        platform_skip("linux", "Xvfb and xdotool")

#: Markers of the tests that need OpenGL (EGL) or a real window (Xvfb, xdotool).
GL_MARKERS = ("gl", "xvfb")
#: Fixtures that make an OpenGL context (conftest's and test_imgui_renderer's), a headless
#: window (``app_factory``) or give the fixed-function oracle (test_oracle's ``gl``): a test
#: using one is a GL test, marked or not.
GL_FIXTURES = frozenset({"gl_context", "ctx", "headless", "gl", "headless_window",
                         "app_factory"})


def in_ci() -> bool:
    """True where PV112DEMO_NO_SKIP says so (``1``, ``true``, ``yes``): skips may not hide."""
    return os.environ.get(NO_SKIP, "").strip().lower() in {"1", "true", "yes", "on"}


def is_gl_test(item: pytest.Item) -> bool:
    """Whether a test needs OpenGL or a real window (by marker or by fixture)."""
    if any(item.get_closest_marker(name) is not None for name in GL_MARKERS):
        return True
    return not GL_FIXTURES.isdisjoint(getattr(item, "fixturenames", ()))


def _skip_reason(report: pytest.BaseReport) -> str:
    longrepr = report.longrepr
    if isinstance(longrepr, tuple) and len(longrepr) == 3:
        return str(longrepr[2]).removeprefix("Skipped: ")
    return str(longrepr)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo):
    """Under PV112DEMO_NO_SKIP, turn the skip of a GL, oracle or real-window test into a
    failure (not one for want of a system: :func:`platform_skip`)."""
    outcome = yield
    report = outcome.get_result()
    if report.skipped and not hasattr(report, "wasxfail") and in_ci() and is_gl_test(item) \
            and not _skip_reason(report).startswith(PLATFORM_SKIP):
        report.outcome = "failed"
        report.longrepr = (
            f"{NO_SKIP}=1: GL, oracle and real-window tests may not skip, and this one did "
            f"({report.when}): {_skip_reason(report)}. Install what README's 'Set up and "
            f"run' names (.ci/run does), or run without {NO_SKIP} to allow the skip.")


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector: pytest.Collector):
    """Under PV112DEMO_NO_SKIP, a module skipped as a whole fails: its tests would go
    uncounted (unless it is skipped for want of a system)."""
    outcome = yield
    report = outcome.get_result()
    if report.skipped and in_ci() and isinstance(collector, pytest.Module) \
            and not _skip_reason(report).startswith(PLATFORM_SKIP):
        report.outcome = "failed"
        report.longrepr = (f"{NO_SKIP}=1: the whole module was skipped at import: "
                           f"{_skip_reason(report)}")
