"""PV112 lighting tutors: Light & Material and Light Positioning, in one window.

    python app.py                      # Light & Material
    python app.py --demo position      # Light Positioning
    python app.py --scene my.toml      # a saved scene
    python app.py --scene my.toml --screenshot out.png --view world   # headless, no display

The window is :class:`pv112demo.ui.app.TutorApp` (a moderngl-window ``WindowConfig``);
:func:`pv112demo.cli.main` parses the flags and runs it.
"""

import sys

from pv112demo.cli import main

if __name__ == "__main__":
    sys.exit(main())
