"""Rules the suite keeps about itself (issue 18, item 5).

No test times anything: the machine is shared and loaded (load 5-7 on 2 cores seen), and a
wall-clock bound failed README's test command on a fresh clone
(``test_hostile.py::test_absurd_toml[array_of_300000]``: 4.4 s against 2.0 s). A hang guard
is a generous subprocess timeout or faulthandler's; a speed claim is the benchmark's. Tools
beside the tests (the window monkey's run length, a script waiting for a window to appear)
may read a clock; the tests themselves do not.
"""

from __future__ import annotations

import ast
from pathlib import Path

TESTS = Path(__file__).resolve().parent
#: Clocks that measure durations: any use in a test is timing something.
DURATION_CLOCKS = {"perf_counter", "perf_counter_ns", "monotonic", "monotonic_ns",
                   "process_time", "process_time_ns", "thread_time", "thread_time_ns",
                   "default_timer", "timeit"}
#: The wall clock: a test may take a time of day (a file made an hour old), not a difference.
WALL_CLOCKS = {"time", "time_ns"}


def _clock(node: ast.AST, imported: set[str], names: set[str]) -> bool:
    if not isinstance(node, ast.Call):
        return False
    f = node.func
    if isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name) \
            and f.value.id in ("time", "timeit"):
        return f.attr in names
    return isinstance(f, ast.Name) and f.id in imported  # a clock imported by its name


def clock_reads(path: Path) -> list[str]:
    """Where a test module times something: a duration clock read, or a difference of the
    wall clock with anything but a constant (``time.time() - start``)."""
    tree = ast.parse(path.read_text("utf-8"))
    imported = {alias.asname or alias.name for node in ast.walk(tree)
                if isinstance(node, ast.ImportFrom) and node.module in ("time", "timeit")
                for alias in node.names if alias.name in DURATION_CLOCKS}
    found = []
    for node in ast.walk(tree):
        if _clock(node, imported, DURATION_CLOCKS):
            found.append(f"{path.name}:{node.lineno}")
        elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Sub):
            sides = (node.left, node.right)
            if any(_clock(x, set(), WALL_CLOCKS) for x in sides) and not any(
                    isinstance(x, ast.Constant) for x in sides):
                found.append(f"{path.name}:{node.lineno}")
    return sorted(set(found), key=lambda w: int(w.split(":")[1]))


def test_no_test_times_anything():
    found = [where for p in sorted(TESTS.glob("test_*.py")) for where in clock_reads(p)]
    assert found == [], f"tests that time something (use a generous timeout instead): {found}"


def test_the_rule_sees_a_timed_test(tmp_path):
    p = tmp_path / "test_x.py"
    p.write_text("import time\nfrom time import perf_counter as pc\n"
                 "def test_a():\n    t = time.perf_counter()\n    assert pc() - t < 2\n"
                 "    s = time.time()\n    assert time.time() - s < 2\n"
                 "    an_hour_ago = time.time() - 3600\n")
    assert clock_reads(p) == ["test_x.py:4", "test_x.py:5", "test_x.py:7"]
