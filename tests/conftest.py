"""Shared test set-up: strict floating point, hypothesis profiles, the stress budget."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

# Every overflow, invalid operation or division by zero in the code under test is a bug.
np.seterr(all="raise")

settings.register_profile(
    "default", max_examples=200, deadline=None, derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("thorough", max_examples=5000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--regenerate", action="store_true",
                     help="rewrite the reference screenshots instead of comparing with them")
    parser.addoption("--stress-budget", type=int, default=None,
                     help="cases per stress test (default: a small budget in the normal run)")


@pytest.fixture(autouse=True)
def _strict_floats():
    """Raise on floating-point errors in every test (some libraries reset seterr)."""
    old = np.seterr(all="raise")
    yield
    np.seterr(**old)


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


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    """Say how many cases the stress suite ran (its budget is --stress-budget)."""
    import sys

    module = sys.modules.get("test_stress")
    if module is not None and module.CASES:
        parts = ", ".join(f"{n} {what}" for what, n in module.CASES.items())
        terminalreporter.write_line(f"stress suite: {parts}")
