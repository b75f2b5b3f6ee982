"""The GPU layer's errors that the command line turns into one line and exit 2."""

from __future__ import annotations


class ContextError(RuntimeError):
    """No OpenGL context or window could be made on this machine; the message is one line."""
