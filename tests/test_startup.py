"""The start to the first frame loads only what that frame needs (issue 25, item 3).

Counted, not timed: a fresh interpreter imports the command line and the window, draws the
first frames of each demo offscreen, and lists the modules loaded by then. What only a later
action needs (a probe, a mesh file, the lab's grader) must not be
among them; the benchmark's part ``tutors`` times the start itself.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.gl
ROOT = Path(__file__).resolve().parents[1]

#: Loaded only when first wanted: the probe and its explanation (a click in probe mode),
#: trimesh and scipy (a mesh file, the normals lab), the lab's grader and mistake catalogue.
#: The package's version (importlib.metadata, with email, zipfile and csv): ``--version``.
#: importlib.resources: an installed wheel's files and a catalogue's (English needs none).
#: (The TOML parser is not among them: the demos' scenes are files.)
LATER = ("pv112demo.explain", "pv112demo.gpu.probe", "trimesh", "scipy",
         "pv112demo.lab.grade", "pv112demo.lab.mistakes", "importlib.metadata",
         "importlib.resources")

PROGRAM = """
import json, sys
from pv112demo.cli import headless_app
loaded = {}
for demo in ("material", "position"):
    app = headless_app(["--demo", demo])
    for _ in range(3):
        app.render_frame()
    app.close()
    app.wnd.destroy()
    loaded[demo] = sorted(m for m in sys.modules if m in LATER or m.split(".")[0] in LATER)
print(json.dumps(loaded))
"""


def test_first_frames_load_nothing_for_later() -> None:
    program = f"LATER = {LATER!r}\n{PROGRAM}"
    p = subprocess.run([sys.executable, "-c", program], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    loaded = json.loads(p.stdout.strip().splitlines()[-1])
    assert loaded == {"material": [], "position": []}

