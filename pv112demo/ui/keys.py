"""The window's keyboard shortcuts: one table that dispatch, menus and the help text read.

A shortcut names a key (moderngl-window's ``Keys`` attribute) and an action (a method name
that :class:`pv112demo.ui.app.TutorApp` provides in its action table); ``demo`` limits it to
one tutor, where the tutors give the same key different meanings (``s``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Shortcut:
    """One key and what it does.

    Attributes:
        key: The ``Keys`` attribute name ("R", "ESCAPE", "F1").
        label: How menus and the help print the key ("r", "Esc").
        action: The action's name in the app's action table.
        help: What it does, for the help text.
        demo: "material" or "position" when only that tutor has it, else None.
    """

    key: str
    label: str
    action: str
    help: str
    demo: str | None = None


SHORTCUTS: tuple[Shortcut, ...] = (
    Shortcut("R", "r", "reset", "reset to the start-up values"),
    Shortcut("S", "s", "swap", "swap gluLookAt and glLightfv (the light's space)", "position"),
    Shortcut("S", "s", "page_spot", "spotlight & attenuation page", "material"),
    Shortcut("M", "m", "page_material", "material page", "material"),
    Shortcut("L", "l", "page_lmodel", "light model page", "material"),
    Shortcut("P", "p", "toggle_panel", "hide or show the panel"),
    Shortcut("F", "f", "flat_smooth", "flat (face normals) or smooth (vertex normals)"),
    Shortcut("N", "n", "cycle_normals", "draw no / face / vertex / both normals"),
    Shortcut("W", "w", "cycle_weighting", "vertex normals: average, area or angle weighted"),
    Shortcut("I", "i", "probe", "probe mode: click the screen view to explain a pixel"),
    Shortcut("NUMBER_1", "1", "term_emission", "emission on/off"),
    Shortcut("NUMBER_2", "2", "term_global_ambient", "global ambient on/off"),
    Shortcut("NUMBER_3", "3", "term_ambient", "lights' ambient on/off"),
    Shortcut("NUMBER_4", "4", "term_diffuse", "diffuse on/off"),
    Shortcut("NUMBER_5", "5", "term_specular", "specular on/off"),
    Shortcut("ESCAPE", "Esc", "escape", "leave probe mode, else quit"),
)


def shortcuts(demo: str) -> list[Shortcut]:
    """The shortcuts of one tutor, in table order."""
    return [s for s in SHORTCUTS if s.demo in (None, demo)]


def find(key: Any, keys: Any, demo: str) -> Shortcut | None:
    """The shortcut for a pressed key code (``keys`` is the window's ``Keys`` class)."""
    for s in shortcuts(demo):
        if getattr(keys, s.key, None) == key:
            return s
    return None


def label(action: str, demo: str) -> str:
    """The key of an action, for a menu ("" when it has none)."""
    return next((s.label for s in shortcuts(demo) if s.action == action), "")


def help_text(demo: str) -> str:
    """Every key of the tutor, one clause each: "r reset to the start-up values, ..."."""
    return "Keys: " + ", ".join(f"{s.label} {s.help}" for s in shortcuts(demo)) + "."
