"""The lecture's slide numbers that the interface names: one home for menus, tooltips, plots.

The numbers are the slides of the lecture's Czech original, the same that lesson pv112-05's
steps show ("slide 7" on the normal matrix's step). A string that names a slide says so
with a placeholder (``"normal matrix: right vs wrong (slide {normal_matrix})"``) and is
shown through :func:`with_slides`; tests/test_czech_terms.py holds every number here equal
to its step's ``[step] slide`` and finds any slide number written into a string instead.
"""

from __future__ import annotations

#: What a slide shows -> (its number, the pv112-05 step file that shows it).
SLIDES: dict[str, tuple[int, str]] = {
    "lighting": (2, "01-osvetleni"),                # modern OpenGL has no built-in lighting
    "face_normal": (3, "02-normala-trojuhelniku"),  # cross(v2 - v1, v3 - v1): flat
    "vertex_normal": (4, "03-normaly-vrcholu"),     # the faces' normals summed: smooth
    "normals_in_gl": (5, "04b-normaly-v-opengl"),   # a vertex attribute, a buffer
    "normal_matrix": (7, "05-normalova-matice"),    # (M^-1)^T
    "components": (16, "09-kombinace-slozek"),      # ambient, diffuse, specular and the sum
    "phong_specular": (26, "12-vektor-odrazu"),     # R and (R.Eye)^s
    "shininess": (27, "13-lesklost"),               # shininess 8, 64, 128
    "blinn_phong": (29, "14-blinn-phong"),          # H and (N.H)^s
}

#: The numbers alone, by name (the placeholders' values).
NUMBERS: dict[str, int] = {name: number for name, (number, _step) in SLIDES.items()}


def slide(name: str) -> int:
    """The number of the slide that shows ``name`` (a key of :data:`SLIDES`)."""
    return NUMBERS[name]


def with_slides(text: str) -> str:
    """``text`` (already translated) with its ``{name}`` placeholders given their slides."""
    return text.format_map(NUMBERS)
