"""The strings the code marks for translation, found by reading the source (not importing it).

Every ``_("...")``, ``N_("...")``, ``n_("...", "...", n)`` and ``C_("context", "...")`` with
literal text (also spelled ``i18n._(...)``), in every module of the package.
``python tests/catalogue.py [LANG]`` is the helper for whoever adds or changes a string: it
prints the ones the catalogue (Czech by default) lacks as ``.po`` entries to translate (append
them to ``pv112demo/locale/LANG/LC_MESSAGES/pv112demo.po`` and fill in ``msgstr``), and on
stderr a summary: how many strings the code marks, how many are translated, the entries no
code marks any more (a string changed or removed: its translation is dead) and the
translations whose ``{fields}`` differ from the original's. Exit status 1 when anything is
to do, 0 when the catalogue is complete.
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
            shown = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
            where = f"{shown}:{node.lineno}"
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


def missing_entries(lang: str = "cs", root: Path = PACKAGE) -> str:
    """The marked strings the catalogue of ``lang`` lacks, as ``.po`` entries."""
    from pv112demo.i18n import catalogue

    have = catalogue(lang)
    out, seen = [], set()
    for m in messages(root):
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


def report(lang: str = "cs", root: Path = PACKAGE) -> tuple[str, list[str], bool]:
    """(the missing entries as ``.po`` text, the summary's lines, whether all is done)."""
    from pv112demo.i18n import catalogue, po_path

    have = catalogue(lang)
    keys = {(m.context, m.msgid) for m in messages(root)}
    missing = missing_entries(lang, root)
    n_missing = sum(1 for line in missing.splitlines() if line.startswith("msgid "))
    dead = sorted((k for k in have if k not in keys), key=lambda k: (k[0] or "", k[1]))
    broken = [(k, t) for k, ts in have.items() if k in keys for t in ts
              if t and fields(t) != fields(k[1])]
    po = Path(str(po_path(lang)))
    po = po.relative_to(ROOT) if po.is_relative_to(ROOT) else po
    lines = [f"{len(keys)} strings marked in the code, {len(keys) - n_missing} in {po}, "
             f"{n_missing} missing" + (" (printed above as .po entries: append them to the "
                                       "file and translate)" if n_missing else "")]
    if dead:
        lines.append(f"{len(dead)} entries no code marks any more (a changed or removed "
                     "string; remove them or mark the string again):")
        lines += [f"  {k[1]!r}" + (f" (context {k[0]!r})" if k[0] else "") for k in dead]
    if broken:
        lines.append(f"{len(broken)} translations whose {{fields}} differ from the original's:")
        lines += [f"  {k[1]!r} -> {t!r}" for k, t in broken]
    done = not (n_missing or dead or broken)
    if done:
        lines.append(f"the {lang} catalogue is complete")
    return missing, lines, done


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    entries, summary, done = report(sys.argv[1] if len(sys.argv) > 1 else "cs")
    if entries:
        print(entries)
    print("\n".join(summary), file=sys.stderr)
    sys.exit(0 if done else 1)
