"""What the window is opened with: its size, OpenGL version, title and flags.

One home, in a module that imports nothing: :class:`~pv112demo.ui.app.TutorApp`'s
``WindowConfig`` attributes read it, and :func:`pv112demo.ui.launch.create_app` opens the
window with it.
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
