"""``python tests/catalogue.py``: the translator's helper says what is to do (issue 24, item 4)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from catalogue import report

ROOT = Path(__file__).resolve().parents[1]


def test_the_helper_says_the_catalogue_is_complete():
    p = subprocess.run([sys.executable, str(ROOT / "tests" / "catalogue.py")],
                       capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout == ""
    first, last = p.stderr.strip().splitlines()
    assert first.endswith(" 0 missing") and " strings marked in the code, " in first
    assert int(first.split()[0]) > 100
    assert last == "the cs catalogue is complete"


def test_a_new_string_is_printed_as_an_entry_to_translate(tmp_path):
    (tmp_path / "mod.py").write_text(
        'from pv112demo.i18n import _\n\nx = _("a string nobody translated, {n} times")\n'
        'y = _("{path}: no value named \'{step}\' there")\n')
    entries, summary, done = report("cs", tmp_path)
    assert not done
    assert entries.splitlines()[:3] == [f"#: {tmp_path / 'mod.py'}:3",
                                        'msgid "a string nobody translated, {n} times"',
                                        'msgstr ""']
    assert "{path}: no value named" not in entries  # translated already
    assert summary[0].startswith("2 strings marked in the code, 1 in ")
    assert summary[0].split(", ")[2].startswith("1 missing")
    # Every other entry of the catalogue is one this code does not mark: listed as dead.
    assert summary[1].endswith("(a changed or removed string; remove them or mark the "
                               "string again):")
