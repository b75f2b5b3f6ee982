"""The strings the code marks for translation, found by reading the source (not importing it).

Every ``_("...")``, ``N_("...")``, ``n_("...", "...", n)`` and ``C_("context", "...")`` with
literal text (also spelled ``i18n._(...)``), in every module of the package.
``python tests/catalogue.py`` prints the ones the Czech catalogue lacks as ``.po`` entries to
translate (a helper for whoever adds a string).
"""

from __future__ import annotations

import ast
import re
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "pv112demo"
MARKERS = {"_": 1, "N_": 1, "n_": 2, "C_": 2}
#: str.format's named fields: "{name}", "{n}", "{x!r}", "{v:.3g}" (not "{{").
FIELDS = re.compile(r"(?<!\{)\{([A-Za-z_][A-Za-z0-9_]*)(?:![rsa])?(?::[^{}]*)?\}(?!\})")


@dataclass(frozen=True)
class Message:
    """One marked string: its context, its text, its plural, where it is."""

    context: str | None
    msgid: str
    plural: str | None
    where: str


def _literal(node: ast.AST) -> str | None:
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) else None


def messages(root: Path = PACKAGE) -> list[Message]:
    """Every marked string of the package, in file and line order."""
    out = []
    for path in sorted(root.rglob("*.py")):
        tree = ast.parse(path.read_text("utf-8"), str(path))
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call) or not node.args:
                continue
            func = node.func
            if isinstance(func, ast.Name):
                name = func.id
            elif isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) \
                    and func.value.id == "i18n":
                name = func.attr  # i18n._("..."), where _ is a module's throwaway name
            else:
                continue
            if name not in MARKERS:
                continue
            where = f"{path.relative_to(ROOT)}:{node.lineno}"
            texts = [_literal(a) for a in node.args[:MARKERS[name]]]
            if any(t is None for t in texts):
                continue  # a variable: translated where shown, marked where defined
            if name == "C_":
                out.append(Message(texts[0], texts[1], None, where))
            elif name == "n_":
                out.append(Message(None, texts[0], texts[1], where))
            else:
                out.append(Message(None, texts[0], None, where))
    return out


def fields(text: str) -> set[str]:
    """The named format fields of a string."""
    return set(FIELDS.findall(text))


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def missing_entries(lang: str = "cs") -> str:
    """The marked strings the catalogue of ``lang`` lacks, as ``.po`` entries."""
    from pv112demo.i18n import catalogue

    have = catalogue(lang)
    out, seen = [], set()
    for m in messages():
        key = (m.context, m.msgid)
        if key in have or key in seen:
            continue
        seen.add(key)
        out.append(f"#: {m.where}")
        if m.context:
            out.append(f"msgctxt {_quote(m.context)}")
        out.append(f"msgid {_quote(m.msgid)}")
        if m.plural:
            out += [f"msgid_plural {_quote(m.plural)}", 'msgstr[0] ""', 'msgstr[1] ""',
                    'msgstr[2] ""']
        else:
            out.append('msgstr ""')
        out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    print(missing_entries(sys.argv[1] if len(sys.argv) > 1 else "cs"))
