"""What the probe is on: one field of the state (:attr:`AppState.probe`), pure, no GL.

The Explain window's GL side, the G-buffer and the explanation computed from it, is
:class:`pv112demo.ui.explain_panel.ProbeSession`, which reads and updates this: a click
waiting to be probed becomes the anchored point, which it then follows.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the explanation loads when first probed, after the first frame
    from pv112demo.explain import Anchor


@dataclass
class ProbeState:
    """The probe mode and the probed point.

    Attributes:
        on: Whether a click in the screen view probes a pixel (``i``); the Explain window
            shows the equation there, the views its vectors.
        anchor: The probed point, fixed on the model (a triangle and barycentric weights),
            or None.
        click: A clicked screen-view pixel (column, row from the top) waiting to be probed
            on the next frame, or None.
        fraction: A point to probe given as fractions (across, down) of the screen view,
            whatever its size (a lesson's step), waiting for the next frame, or None.
        term: The Explain window's row selected (its label: "diffuse", "attenuation", ...):
            the lines that compute it are highlighted in the modern command window's shader;
            None for none.
    """

    on: bool = False
    anchor: Anchor | None = None
    click: tuple[int, int] | None = None
    fraction: tuple[float, float] | None = None
    term: str | None = None

    def leave(self) -> None:
        """Probe mode off, without a probe."""
        self.on = False
        self.anchor = None
        self.click = self.fraction = None
        self.term = None

    def at(self, pixel: tuple[int, int]) -> None:
        """Probe a screen-view pixel (column, row from the top) on the next frame."""
        self.on = True
        self.click = (int(pixel[0]), int(pixel[1]))
