"""The compare layout's part of the state: one field, :attr:`AppState.comparison` (pure, no GL).

What is compared (a :class:`~pv112demo.compare.Compare`: one scene value, several values), what
is typed in the panel's compare field, and the layout's panels, made once per scene version.
Like :class:`pv112demo.ui.lab_state.LabState`, its actions take the state: starting or
stopping a comparison sets the layout and is a change of the scene (the views redraw).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from pv112demo.compare import Compare, Variant, parse_compare
from pv112demo.i18n import _
from pv112demo.kinds import printable
from pv112demo.scene import SceneError

if TYPE_CHECKING:
    from pv112demo.ui.state import AppState


@dataclass
class CompareSession:
    """The compare layout: what it compares and its panels.

    Attributes:
        compare: What the compare layout compares, or None (the tutor's views).
        input: What is typed in the panel's compare field (``PATH=V1,V2``).
    """

    compare: Compare | None = None
    input: str = ""
    _variants: tuple[int, list[Variant]] | None = field(default=None, repr=False,
                                                         compare=False)

    def set(self, state: AppState, compare: Compare | None) -> None:
        """Show one screen view per value of ``compare`` (None: back to the tutor's views)."""
        self.compare = compare
        state.lab.drop()
        state.layout = "tutor" if compare is None else "compare"
        self._variants = None
        state.changed()

    def start(self, state: AppState, text: str) -> bool:
        """Compare ``PATH=V1,V2,...`` (a preset's or typed); a bad one goes to the status line.

        Returns:
            Whether the compare layout is now shown.
        """
        try:
            compare = parse_compare(text)
            compare.variants(state.scene)  # a value this scene cannot take is refused now
        except SceneError as e:
            state.message = str(e)
            return False
        self.set(state, compare)
        state.message = _("comparing {what} (stop: the panel's Model & normals page or the "
                          "view's menu)").format(
            what=printable(", ".join(compare.label(k) for k in range(len(compare.values)))))
        return True

    def take(self, state: AppState, k: int) -> None:
        """A click on panel ``k`` of a material table: that material, in the tutor's views."""
        variants = self.variants(state)
        if self.compare is None or not self.compare.is_preset or not 0 <= k < len(variants):
            return
        table = self.compare.path.split(".")[0]
        setattr(state.scene, table, dataclasses.replace(getattr(variants[k].scene, table)))
        self.set(state, None)
        state.message = f"{table}: {variants[k].label} (r: back)"

    def variants(self, state: AppState) -> list[Variant]:
        """The compare layout's panels for the current scene (made once per scene version).

        A value that does not fit the scene as it is now (a slider moved it elsewhere) is
        said in the status line, and the layout goes back to the tutor's views.
        """
        if self.compare is None:
            return []
        if self._variants is None or self._variants[0] != state.version:
            try:
                self._variants = (state.version, self.compare.variants(state.scene))
            except SceneError as e:
                state.message = str(e)
                self.set(state, None)
                return []
        return self._variants[1]
