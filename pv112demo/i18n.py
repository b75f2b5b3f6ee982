"""The interface's words in Czech and English: one gettext catalogue, compiled when loaded.

English is the source language: every string a user reads is written in English in the code
and passed through :func:`_` where it is shown (``N_`` marks a string kept in a table to be
translated later, where it is shown; ``n_`` chooses a plural; ``C_`` adds a context where one
English word has two Czech ones). The Czech words are in
``pv112demo/locale/cs/LC_MESSAGES/pv112demo.po``, package data beside this module. It is
compiled into a ``.mo`` in memory the first time Czech is used (:func:`compile_po`) and read
by the standard library's :class:`gettext.GNUTranslations` (Czech's three plural forms come
from the file's ``Plural-Forms`` header). No build step and no dependency beyond the stdlib.

What is translated: everything the window shows (labels, tooltips, the status line, the
command window's descriptions, the explain panel, menus, dialogs, the key help) and the
one-line messages of a bad scene, mesh or file (the same text in the window and on the command
line). What is not: the GL code itself (function names, ``GL_`` constants, the variable names of
the tutors' text), the command line's ``--help`` and argparse's flag errors.

The language in use is process-wide, as gettext's is; the window keeps the user's choice in
``AppState.lang`` and sets it here every frame (:func:`use`).
"""

from __future__ import annotations

import ast
import gettext
import io
import locale
import os
import re
import struct
import subprocess
import sys

DOMAIN = "pv112demo"
#: The languages offered, the source language first.
LANGUAGES = ("cs", "en")
SOURCE = "en"
#: How each language calls itself (the panel's language switch).
LANGUAGE_NAMES = {"cs": "čeština", "en": "English"}

_current = SOURCE
_loaded: dict[str, gettext.NullTranslations] = {}


class CatalogueError(ValueError):
    """A ``.po`` file that cannot be read (a broken install or a bad edit)."""


# --- marking and translating ------------------------------------------------------------------


def N_(message: str) -> str:
    """Mark a string for translation where it is shown (tables, defaults); returns it as is."""
    return message


def _(message: str) -> str:
    """``message`` in the language in use."""
    if _current == SOURCE or not message:
        return message
    return _translations(_current).gettext(message)


def n_(singular: str, plural: str, n: int) -> str:
    """The singular or a plural form for ``n`` in the language in use (Czech has three)."""
    if _current == SOURCE:
        return singular if n == 1 else plural
    return _translations(_current).ngettext(singular, plural, n)


def C_(context: str, message: str) -> str:
    """``message`` translated in ``context`` (one English word, two Czech ones)."""
    if _current == SOURCE:
        return message
    return _translations(_current).pgettext(context, message)


# --- the language in use ----------------------------------------------------------------------


def use(lang: str) -> None:
    """Translate into ``lang`` ("cs" or "en") from now on.

    Raises:
        ValueError: a language that is not offered.
    """
    global _current
    if lang not in LANGUAGES:
        raise ValueError(f"language must be one of {', '.join(LANGUAGES)}, not {lang!r}")
    if lang != SOURCE:
        _translations(lang)  # a broken catalogue fails here, not in the middle of a frame
    _current = lang


def language() -> str:
    """The language in use."""
    return _current


def system_language(environ: dict[str, str] | None = None) -> str:
    """The language the system asks for: "cs" for a Czech (or Slovak) locale, else "en".

    Reads ``LANGUAGE``, ``LC_ALL``, ``LC_MESSAGES`` and ``LANG`` as gettext does; without them
    (Windows; a macOS app started from Finder, where ``getlocale()`` is ``(None, 'UTF-8')``)
    the system's display languages (Windows' ``GetUserDefaultUILanguage``, macOS's
    ``AppleLanguages``), then the locale module's guess (``Czech_Czechia`` on Windows).
    """
    env = os.environ if environ is None else environ
    names: list[str] = []
    for var in ("LANGUAGE", "LC_ALL", "LC_MESSAGES", "LANG"):
        value = env.get(var, "")
        if value:
            names += value.split(":")
            break
    if not names and environ is None:
        names += _ui_languages()
        try:
            guess = locale.getlocale()[0]
        except ValueError:
            guess = None
        names.append(guess or "")
    for name in names:
        code = _language_code(name)
        if code in ("cs", "sk"):  # Slovak students read the Czech words without effort
            return "cs"
        if code and code not in ("c", "posix"):
            return "en"
    return "en"


#: Windows' locale names start with the language's English name ("Czech_Czechia").
_WINDOWS_NAMES = {"czech": "cs", "slovak": "sk"}


def _language_code(name: str) -> str:
    """The language code ("cs") of ``cs_CZ.UTF-8``, ``cs-CZ`` or ``Czech_Czechia``; or ""."""
    code = name.split(".")[0].split("_")[0].split("-")[0].split("@")[0].strip().lower()
    return _WINDOWS_NAMES.get(code, code)


def _platform() -> str:
    return sys.platform


def _ui_languages() -> list[str]:
    """The display languages the user chose in the system's settings, first choice first."""
    platform = _platform()
    try:
        if platform == "win32":
            return _windows_ui_languages()
        if platform == "darwin":
            return _apple_languages()
    except (OSError, ValueError, AttributeError):
        return []
    return []


def _windll_kernel32():  # pragma: no cover - Windows only
    import ctypes

    return ctypes.windll.kernel32


def _windows_ui_languages() -> list[str]:
    """GetUserDefaultUILanguage as a locale name ("cs_CZ"), where kernel32 has it."""
    langid = int(_windll_kernel32().GetUserDefaultUILanguage())
    name = locale.windows_locale.get(langid)
    return [name] if name else []


#: Runs ``defaults`` on macOS (tests put an answer here).
_run = subprocess.run


def _apple_languages() -> list[str]:
    """The preferred languages of macOS: CoreFoundation's list, else ``defaults read``."""
    found = _core_foundation_languages()
    if found:
        return found
    try:
        done = _run(["defaults", "read", "-g", "AppleLanguages"], capture_output=True,
                    text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return []
    if done.returncode != 0:
        return []
    # A property list array: ( "cs-CZ", "en-US" ), one per line.
    return re.findall(r'"?([A-Za-z]{2,3}(?:[-_][A-Za-z0-9]+)*)"?\s*,?\s*$', done.stdout,
                      re.MULTILINE)


def _core_foundation_languages() -> list[str] | None:  # pragma: no cover - macOS only
    """CFLocaleCopyPreferredLanguages through ctypes; None where CoreFoundation is missing."""
    import ctypes
    import ctypes.util

    path = ctypes.util.find_library("CoreFoundation")
    if not path:
        return None
    cf = ctypes.cdll.LoadLibrary(path)
    cf.CFLocaleCopyPreferredLanguages.restype = ctypes.c_void_p
    cf.CFArrayGetCount.restype = ctypes.c_long
    cf.CFArrayGetCount.argtypes = [ctypes.c_void_p]
    cf.CFArrayGetValueAtIndex.restype = ctypes.c_void_p
    cf.CFArrayGetValueAtIndex.argtypes = [ctypes.c_void_p, ctypes.c_long]
    cf.CFStringGetCString.restype = ctypes.c_bool
    cf.CFStringGetCString.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_long,
                                      ctypes.c_uint32]
    cf.CFRelease.argtypes = [ctypes.c_void_p]
    languages = cf.CFLocaleCopyPreferredLanguages()
    if not languages:
        return None
    try:
        out = []
        buffer = ctypes.create_string_buffer(64)
        for i in range(cf.CFArrayGetCount(languages)):
            item = cf.CFArrayGetValueAtIndex(languages, i)
            if cf.CFStringGetCString(item, buffer, len(buffer), 0x08000100):  # UTF-8
                out.append(buffer.value.decode("utf-8", "replace"))
        return out
    finally:
        cf.CFRelease(languages)


# --- the catalogue ----------------------------------------------------------------------------


def po_path(lang: str):
    """The ``.po`` file of a language (a Traversable: a real path in a checkout or a wheel)."""
    from importlib import resources  # only for a catalogue: the English start does without

    return resources.files("pv112demo").joinpath("locale", lang, "LC_MESSAGES", f"{DOMAIN}.po")


def _translations(lang: str) -> gettext.NullTranslations:
    if lang not in _loaded:
        try:
            text = po_path(lang).read_text("utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise CatalogueError(f"the {lang} catalogue cannot be read ({e}): reinstall "
                                 "pv112demo") from None
        _loaded[lang] = gettext.GNUTranslations(io.BytesIO(compile_po(text)))
    return _loaded[lang]


def _unquote(token: str, where: str) -> str:
    # Most strings have no escapes: the text between the quotes is the string (the Czech
    # catalogue is compiled at every start; literal_eval costs twenty times as much).
    inner = token[1:-1]
    if len(token) >= 2 and token[0] == token[-1] == '"' and "\\" not in inner \
            and '"' not in inner:
        return inner
    try:
        value = ast.literal_eval(token)
    except (ValueError, SyntaxError):
        value = None
    if not isinstance(value, str):
        raise CatalogueError(f"{where}: not a quoted string: {token[:60]}")
    return value


def parse_po(text: str, name: str = "pv112demo.po") -> list[dict[str, object]]:
    """The entries of a ``.po`` file: dicts with msgctxt, msgid, msgid_plural, msgstr (a list).

    Comments and the obsolete (``#~``) entries are skipped; a string continues on the lines
    that start with a quote, as in GNU gettext.

    Raises:
        CatalogueError: a line that is not part of an entry, naming the line.
    """
    entries: list[dict[str, object]] = []
    entry: dict[str, object] = {}
    key: tuple[str, int | None] | None = None

    def finish() -> None:
        nonlocal entry
        if "msgid" in entry:
            entries.append(entry)
        entry = {}

    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        where = f"{name}: line {lineno}"
        if not line or line.startswith("#"):
            if not line:
                key = None
            continue
        if line.startswith('"'):
            if key is None:
                raise CatalogueError(f"{where}: a string outside an entry")
            field, index = key
            if index is None:
                entry[field] = str(entry[field]) + _unquote(line, where)
            else:
                strings = entry["msgstr"]
                strings[index] += _unquote(line, where)  # type: ignore[index]
            continue
        keyword, _sep, rest = line.partition(" ")
        if keyword in ("msgctxt", "msgid") and ("msgstr" in entry or keyword in entry
                                                 or (keyword == "msgctxt" and "msgid" in entry)):
            finish()
        if keyword in ("msgctxt", "msgid", "msgid_plural"):
            entry[keyword] = _unquote(rest, where)
            key = (keyword, None)
        elif keyword.startswith("msgstr"):
            index = 0
            if keyword != "msgstr":
                if not (keyword.startswith("msgstr[") and keyword.endswith("]")
                        and keyword[7:-1].isdigit()):
                    raise CatalogueError(f"{where}: unknown keyword {keyword[:20]}")
                index = int(keyword[7:-1])
            strings = entry.setdefault("msgstr", [])
            while len(strings) <= index:  # type: ignore[arg-type]
                strings.append("")  # type: ignore[union-attr]
            strings[index] = _unquote(rest, where)  # type: ignore[index]
            key = ("msgstr", index)
        else:
            raise CatalogueError(f"{where}: unknown keyword {keyword[:20]}")
    finish()
    return entries


def compile_po(text: str) -> bytes:
    """A ``.po`` file's text as the bytes of a ``.mo`` file (GNU gettext's format).

    Untranslated entries (an empty msgstr) are left out, so gettext falls back to English.
    """
    messages: dict[bytes, bytes] = {}
    for e in parse_po(text):
        strings = [str(s) for s in e.get("msgstr", [])]  # type: ignore[union-attr]
        if not strings or not all(strings) and e["msgid"]:
            continue
        msgid = str(e["msgid"])
        if "msgid_plural" in e:
            msgid += "\0" + str(e["msgid_plural"])
        if "msgctxt" in e:
            msgid = str(e["msgctxt"]) + "\x04" + msgid
        messages[msgid.encode("utf-8")] = "\0".join(strings).encode("utf-8")
    keys = sorted(messages)
    ids = b"".join(k + b"\0" for k in keys)
    strs = b"".join(messages[k] + b"\0" for k in keys)
    header = 7 * 4
    table = header + 16 * len(keys)
    id_offsets, str_offsets, pos = [], [], 0
    for k in keys:
        id_offsets += [len(k), table + pos]
        pos += len(k) + 1
    pos = 0
    for k in keys:
        str_offsets += [len(messages[k]), table + len(ids) + pos]
        pos += len(messages[k]) + 1
    out = struct.pack("<7I", 0x950412DE, 0, len(keys), header, header + 8 * len(keys), 0, 0)
    out += struct.pack(f"<{2 * len(keys)}I", *id_offsets)
    out += struct.pack(f"<{2 * len(keys)}I", *str_offsets)
    return out + ids + strs


def catalogue(lang: str) -> dict[tuple[str | None, str], list[str]]:
    """(context, msgid) -> its translations (one, or one per plural form) in a language."""
    text = po_path(lang).read_text("utf-8")
    return {(e.get("msgctxt"), str(e["msgid"])): [str(s) for s in e.get("msgstr", [])]
            for e in parse_po(text) if e["msgid"]}  # type: ignore[misc]
