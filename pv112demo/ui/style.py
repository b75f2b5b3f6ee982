"""The interface's scale (Ctrl + / Ctrl - / Ctrl 0, ``--ui-scale``): ImGui's style sizes.

ImGui's ``ScaleAllSizes`` multiplies every size and rounds it: scaling the scaled style by
new / old each time wore the sizes down (four Ctrl - and ``WindowBorderHoverPadding`` was 0,
which ImGui asserts against, ending the app). So the unscaled style is kept, and each scale is
made from it.
"""

from __future__ import annotations

import math
from typing import Any

from imgui_bundle import imgui

#: Style fields that are not sizes (the font's scale is set on its own).
NOT_SIZES = frozenset({"font_scale_main", "font_scale_dpi", "font_size_base"})


def _copy(value: Any) -> Any:
    # An ImVec2 read from the style is a view into it: keep a copy.
    return imgui.ImVec2(value.x, value.y) if isinstance(value, imgui.ImVec2) else value


class StyleScale:
    """The style at scale 1, and the scale applied now.

    Args:
        style: ImGui's style as configured, unscaled (colours, tooltips' delays, sizes).
    """

    def __init__(self, style: imgui.Style) -> None:
        self.base = {name: _copy(getattr(style, name)) for name in dir(style)
                     if not name.startswith("_") and name not in NOT_SIZES
                     and not callable(getattr(style, name))}
        self.scale = 1.0

    def apply(self, style: imgui.Style, scale: float) -> None:
        """Make ``style`` the unscaled one times ``scale`` (and the fonts ``scale``).

        A scale that is not a positive finite number is not applied (ImGui would assert).
        """
        if scale == self.scale or not (math.isfinite(scale) and scale > 0):
            return
        for name, value in self.base.items():
            setattr(style, name, _copy(value))
        style.scale_all_sizes(scale)
        style.font_scale_main = scale
        self.scale = scale
