"""The window monkey in the suite (issue 18, item 1): tests/monkey.py for a bounded time.

Seeded random input to the real window under Xvfb (clicks, drags, the wheel, keys with F-keys,
Ctrl combinations, Page keys and digits, resizes from 50 x 50 to 4000 x 4000, undo / redo
storms, language switches, typed comparisons). It fails on any traceback, an exit status
other than 0, or a frame that does not come within 5 s of the event before it (a hang guard,
generous, inside monkey.py; the subprocess timeout here is the hang guard of the whole run).
Longer: ``python tests/monkey.py --seconds 600 --seed N``.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: The suite's share: about a minute on the 2-core machine, in two sessions' worth of seeds.
SECONDS = 45
SEED = 18


@pytest.mark.xvfb
def test_the_window_monkey_cannot_crash_or_hang_the_window():
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb not installed (apt-get install xvfb)")
    # In an X server of its own (monkey.py --xvfb), whatever display this session has.
    p = subprocess.run([sys.executable, str(ROOT / "tests" / "monkey.py"), "--xvfb",
                        "--seconds", str(SECONDS), "--seed", str(SEED)], capture_output=True,
                       text=True, cwd=ROOT, timeout=SECONDS + 400)
    assert p.returncode == 0, p.stderr[-6000:]
    assert "Traceback" not in p.stderr, p.stderr[-6000:]
    result = json.loads(p.stdout.strip().splitlines()[-1])
    print(f"monkey: seed {SEED}, {SECONDS} s: {result['events']} events, {result['frames']} "
          f"frames, {result['sessions']} sessions, slowest frame {result['slowest_frame_s']} s; "
          f"{result['by_kind']}")
    # It did what it is for: every kind of event, many frames.
    kinds = {k for k in result["by_kind"] if not k.startswith(("session", "closed"))}
    assert {"click", "drag", "wheel", "key", "resize", "undo_storm", "language"} <= kinds
    assert result["events"] > 100 and result["frames"] > 200
