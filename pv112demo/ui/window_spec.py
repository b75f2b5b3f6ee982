"""What the window is opened with: read before the window class's modules are loaded.

:func:`pv112demo.ui.launch.create_app` opens the glfw window and its OpenGL context while
another thread imports :mod:`pv112demo.ui.app` (ImGui and the rest of the interface: most of
the start's import time; glfw's C calls let that thread run). So the window's parameters live
here, in a module that imports nothing heavy, and :class:`~pv112demo.ui.app.TutorApp`'s
``WindowConfig`` attributes read them from here.
"""

from __future__ import annotations

import logging

#: The window's size, pixels (the tutors' window scaled to a laptop's screen).
WINDOW_SIZE = (1280, 720)
#: The OpenGL version the context must provide (core profile, forward compatible on macOS).
GL_VERSION = (3, 3)
TITLE = "PV112 lighting tutor"
#: None: a fixed ratio letterboxes the viewport and shifts mouse coordinates.
ASPECT_RATIO = None
RESIZABLE = True
VSYNC = True
SAMPLES = 0
LOG_LEVEL = logging.WARNING
