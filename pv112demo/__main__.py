"""``python -m pv112demo``: the same command line as ``app.py`` and the installed command."""

import sys

from pv112demo.cli import main

if __name__ == "__main__":
    sys.exit(main())
