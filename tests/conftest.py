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
