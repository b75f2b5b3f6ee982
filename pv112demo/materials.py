"""Material presets: the lecture's table (``data/materials.csv``), shininess in GL units.

The table is the one from the Light & Material tutor (19 rows, from the classic SGI/Devernay
list) plus Devernay's plastic and rubber rows. Shininess is stored as OpenGL takes it
(``GL_SHININESS``, 0..128), i.e. already multiplied by 128, as the slides' table writes it:
76.8, not the 76.800003 that printing the tutor's float 0.6 * 128 with six decimals gave (the
same float32, no float32 leftovers shown anywhere).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache

from pv112demo.i18n import N_, _
from pv112demo.resources import DATA_DIR

RGBA = tuple[float, float, float, float]

#: How the menus call each preset (translated where shown); the names are the files' keys.
LABELS = {
    "brass": N_("brass"), "bronze": N_("bronze"), "polished_bronze": N_("polished bronze"),
    "chrome": N_("chrome"), "copper": N_("copper"), "polished_copper": N_("polished copper"),
    "gold": N_("gold"), "polished_gold": N_("polished gold"), "pewter": N_("pewter"),
    "silver": N_("silver"), "polished_silver": N_("polished silver"),
    "emerald": N_("emerald"), "jade": N_("jade"), "obsidian": N_("obsidian"),
    "pearl": N_("pearl"), "ruby": N_("ruby"), "turquoise": N_("turquoise"),
    "black_plastic": N_("black plastic"), "black_rubber": N_("black rubber"),
    "cyan_plastic": N_("cyan plastic"), "green_plastic": N_("green plastic"),
    "red_plastic": N_("red plastic"), "white_plastic": N_("white plastic"),
    "yellow_plastic": N_("yellow plastic"), "cyan_rubber": N_("cyan rubber"),
    "green_rubber": N_("green rubber"), "red_rubber": N_("red rubber"),
    "white_rubber": N_("white rubber"), "yellow_rubber": N_("yellow rubber"),
}


@dataclass(frozen=True)
class Preset:
    """One row of the material table.

    Attributes:
        name: Key used in scene files (``preset = "polished_gold"``).
        ambient: Ka, RGBA.
        diffuse: Kd, RGBA.
        specular: Ks, RGBA.
        shininess: Se in GL units, 0..128.
        source: Where the row comes from ("tutor" or "devernay").
    """

    name: str
    ambient: RGBA
    diffuse: RGBA
    specular: RGBA
    shininess: float
    source: str

    @property
    def label(self) -> str:
        """Human-readable name, as the tutor's menu shows it ("polished bronze"), translated."""
        return _(LABELS.get(self.name, self.name.replace("_", " ")))


def _rgba(row: dict[str, str], prefix: str) -> RGBA:
    return tuple(float(row[f"{prefix}_{c}"]) for c in "rgba")  # type: ignore[return-value]


@lru_cache(maxsize=1)
def presets() -> dict[str, Preset]:
    """All presets by name, in table order (the tutor's 19 first)."""
    text = (DATA_DIR / "materials.csv").read_text("utf-8")
    table: dict[str, Preset] = {}
    for row in csv.DictReader(text.splitlines()):
        table[row["name"]] = Preset(
            name=row["name"],
            ambient=_rgba(row, "ambient"),
            diffuse=_rgba(row, "diffuse"),
            specular=_rgba(row, "specular"),
            shininess=float(row["shininess"]),
            source=row["source"],
        )
    return table


def table_numbers(ambient: RGBA, diffuse: RGBA, specular: RGBA, shininess: float) -> str:
    """A material's numbers as the slides' table gives them, one line each: Ka, Kd, Ks, Se.

    Every digit the table has (the shortest text that reads back to the same number: 0.24725,
    51.2); the alpha only where it is not 1 (emerald's 0.55).
    """
    def line(name: str, rgba: RGBA) -> str:
        shown = rgba[:3] if rgba[3] == 1.0 else rgba
        return name + " " + " ".join(repr(float(v)) for v in shown)

    return "\n".join((line("Ka", ambient), line("Kd", diffuse), line("Ks", specular),
                      f"Se {float(shininess)!r}"))


def preset(name: str) -> Preset:
    """The preset called ``name``.

    Raises:
        KeyError: if there is no such preset.
    """
    return presets()[name]
