"""Field paths: one name for every value of a scene, such as ``"lights[0].position[3]"``.

The command window's cells, the panel, lessons' steps, the compare layout and the probe name
the values they read and write by path. A path is attribute names and indices, exactly as the
value is reached in Python (``scene.lights[0].position[3]``); the same names as the scene
file's keys (``[[lights]]`` ``position = [x, y, z, w]``).

:func:`info` says what a path allows: the kind and slider of the scene field it ends in (the
field's metadata, the one home of each range), narrowed to the component it indexes.
"""

from __future__ import annotations

import dataclasses
import difflib
import re
import typing
from dataclasses import dataclass
from functools import cache
from typing import Any

from pv112demo.i18n import _
from pv112demo.kinds import KindError, NumberLists, Numbers, Real, Slider, printable, show
from pv112demo.scene import Scene, SceneError, tomllib

Step = str | int

_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]")


class FieldPathError(ValueError):
    """A path that names no value of a scene; the message is one line."""


@cache
def parse(path: str) -> tuple[Step, ...]:
    """The steps of a path: names (attributes) and integers (indices).

    Raises:
        FieldPathError: the text is not a path, e.g. ``"lights[x]"`` or ``".camera"``.
    """
    steps: list[Step] = []
    pos = 0
    while pos < len(path):
        m = _TOKEN.match(path, pos)
        if m is None or (pos == 0 and path.startswith(".")) or (pos > 0 and m.group(1)
                                                                 and path[pos] != "."):
            raise FieldPathError(_("'{path}' is not a field path (e.g. "
                                   "lights[0].position[3])").format(path=printable(path)))
        steps.append(m.group(1) if m.group(1) else int(m.group(2)))
        pos = m.end()
    if not steps or not isinstance(steps[0], str):
        raise FieldPathError(_("'{path}' is not a field path (e.g. "
                               "lights[0].position[3])").format(path=printable(path)))
    return tuple(steps)


def get(scene: Scene, path: str) -> Any:
    """The value at ``path``.

    Raises:
        FieldPathError: no such value (an unknown name, an index out of range).
    """
    obj: Any = scene
    steps = parse(path)
    for k, step in enumerate(steps):
        obj = _step(obj, step, path, steps[:k])
    return obj


def _text(steps: tuple[Step, ...]) -> str:
    """Steps written as a path again: ("lights", 0, "position") -> "lights[0].position"."""
    return "".join(f"[{s}]" if isinstance(s, int) else f".{s}" for s in steps).lstrip(".")


def _step(obj: Any, step: Step, path: str, before: tuple[Step, ...] = ()) -> Any:
    # The command window reads every number it shows through here, every frame the scene
    # changes: plain type and set lookups (is_dataclass and isinstance cost several times more).
    try:
        cls = type(obj)
        if type(step) is int:
            if cls is not list and cls is not tuple and not isinstance(obj, (list, tuple)):
                raise TypeError
            if step >= len(obj):
                # lights[3] of a scene with one light: say which there are
                where = printable(_text(before))
                allowed = (_("none") if not obj else f"{where}[0]" if len(obj) == 1
                           else f"{where}[0]..{where}[{len(obj) - 1}]")
                raise FieldPathError(_("{path}: no such value in the scene ({where} has {n}; "
                                       "allowed: {allowed})").format(
                    path=printable(path), where=where, n=len(obj), allowed=allowed))
            return obj[step]
        names = _FIELD_NAMES.get(cls)
        if names is None:
            names = _FIELD_NAMES[cls] = _field_names(cls)
        if step not in names:
            raise AttributeError
        return getattr(obj, step)
    except (IndexError, TypeError, AttributeError):
        raise FieldPathError(_('{path}: no such value in the scene').format(
            path=printable(path))) from None


#: Each class's field names (empty: not a dataclass), filled as classes are met.
_FIELD_NAMES: dict[type, frozenset[str]] = {}


@cache
def _field_names(cls: type) -> frozenset[str]:
    if not dataclasses.is_dataclass(cls):
        return frozenset()
    return frozenset(f.name for f in dataclasses.fields(cls))


def assign(scene: Scene, path: str, value: Any) -> None:
    """Set the value at ``path`` in ``scene``.

    Everything below the scene (``scene.lights``, ``scene.lights[0]``, its ``position``) is
    replaced by an updated copy rather than changed in place, so that a copy taken before
    (an undo step, what ``r`` resets to) never sees the change. No range is checked here:
    :func:`pv112demo.scene.validate_scene` does that for the whole scene.

    Raises:
        FieldPathError: no such value.
    """
    _assign(scene, parse(path), value, path)


def _assign(obj: Any, steps: tuple[Step, ...], value: Any, path: str) -> Any:
    """``obj`` with the value at ``steps`` replaced; the scene itself is changed in place."""
    head, rest = steps[0], steps[1:]
    before = parse(path)[:len(parse(path)) - len(steps)]
    new = value if not rest else _assign(_step(obj, head, path, before), rest, value, path)
    if isinstance(obj, Scene) and isinstance(head, str):
        setattr(obj, head, new)
        return obj
    if isinstance(head, int):
        _step(obj, head, path, before)  # checks the index
        items = list(obj)
        items[head] = new
        return items if isinstance(obj, list) else tuple(items)
    _step(obj, head, path)
    return dataclasses.replace(obj, **{head: new})


@dataclass(frozen=True)
class FieldInfo:
    """What a path names, from the scene field's metadata.

    Attributes:
        path: The path.
        table: The dataclass holding the field (``Light``, ``Material``, ...).
        name: The field's name.
        index: The component index for a path into a list (``position[3]``: 3), else None.
        kind: The whole field's kind (what a file may say for it).
        doc: The field's one-line description.
        slider: How the UI edits this value (of the component, for a list), or None.
        real: The range of a single number (the component's, for a list), or None.
    """

    path: str
    table: type
    name: str
    index: int | None
    kind: Any
    doc: str
    slider: Slider | None
    real: Real | None

    @property
    def allowed(self) -> str:
        """What the value may be, in words (the scene file's messages use the same)."""
        return self.real.allowed if self.real is not None else self.kind.allowed

    @property
    def special(self) -> float | None:
        """A value beyond the slider's top that a drag snaps to (cutoff 180), or None."""
        if self.real is None or self.slider is None:
            return None
        above = [e for e in self.real.extra if e > self.slider.high]
        return above[0] if above else None


@cache
def info(path: str) -> FieldInfo:
    """What ``path`` names and allows (cached: paths are few).

    Raises:
        FieldPathError: the path names no field of a scene.
    """
    steps = parse(path)
    cls: Any = Scene
    field_ = None
    owner: type = Scene
    index: int | None = None
    for n, step in enumerate(steps):
        origin = typing.get_origin(cls)
        if isinstance(step, int):
            if origin is list:
                cls = typing.get_args(cls)[0]
                continue
            if field_ is not None and n == len(steps) - 1 and origin is tuple:
                index = step
                continue
            raise FieldPathError(_("{path}: [{step}] indexes nothing that has elements").format(
                path=path, step=step))
        if not (isinstance(cls, type) and dataclasses.is_dataclass(cls)) \
                or step not in _field_names(cls):
            raise FieldPathError(_("{path}: no value named '{step}' there").format(
                path=path, step=step) + _did_you_mean(path))
        owner = cls
        field_ = next(f for f in dataclasses.fields(cls) if f.name == step)
        cls = _hints(cls)[step]
    if field_ is None or "kind" not in field_.metadata:
        raise FieldPathError(_('{path}: names a table, not a value').format(path=path))
    meta = field_.metadata
    kind, slider = meta["kind"], meta["slider"]
    real = None
    if isinstance(kind, Real):
        real = kind
    elif index is not None:
        if not isinstance(kind, (Numbers, NumberLists)):  # shading.terms[0]: set whole
            raise FieldPathError(_("{path}: {table}.{field} is set whole, not element by "
                                   "element (allowed: {field} without [{index}])").format(
                path=path, table=owner.__name__, field=field_.name, index=index))
        length = kind.length if isinstance(kind, Numbers) else kind.count
        if index >= length:
            raise FieldPathError(_("{path}: {table}.{field} has {n} elements").format(
                path=path, table=owner.__name__, field=field_.name, n=length))
        if isinstance(kind, Numbers):
            real = kind.last if kind.last is not None and index == length - 1 else kind.element
    if isinstance(slider, tuple):
        slider = slider[index] if index is not None else None
    return FieldInfo(path, owner, field_.name, index, kind, meta["doc"], slider, real)


@cache
def paths() -> tuple[str, ...]:
    """Every path that names a value, in the scene's order (a list's first element for all).

    The table ``--list-fields`` prints and a misspelt path is matched against: built from the
    scene's dataclasses, so a new field is listed without being named here.
    """
    out: list[str] = []

    def walk(cls: Any, prefix: str) -> None:
        for f in dataclasses.fields(cls):
            hint = _hints(cls)[f.name]
            path = f"{prefix}{f.name}"
            if typing.get_origin(hint) is list:
                walk(typing.get_args(hint)[0], f"{path}[0].")
            elif dataclasses.is_dataclass(hint):
                walk(hint, f"{path}.")
            elif "kind" in f.metadata:
                out.append(path)

    walk(Scene, "")
    return tuple(out)


def _did_you_mean(path: str) -> str:
    """" (did you mean 'x'?)" for the nearest known path, or "" when none is near."""
    # Indices of any light stand for the table's lights[0]; the suggestion keeps the user's.
    generic = re.sub(r"\[\d+\]", "[0]", path)
    near = difflib.get_close_matches(generic, paths(), n=1, cutoff=0.6)
    if not near:
        return ""
    user_index = re.search(r"^\w+(\[\d+\])", path)
    best = near[0]
    if user_index and re.match(r"^\w+\[0\]", best):
        best = re.sub(r"\[0\]", user_index.group(1), best, count=1)
    return _(" (did you mean '{path}'?)").format(path=best)


@cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def parse_value(path: str, text: str) -> Any:
    """A value for ``path`` written as in a scene file (``8``, ``"model"``, ``[1, 0, 0]``).

    Raises:
        SceneError: the text is not a value, or not one the field allows.
    """
    try:
        raw = tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        # A bare word is a string: model.normal_matrix=model reads as "model".
        raw = text
    fi = info(path)
    try:
        if fi.real is not None and fi.index is not None:
            return fi.real.parse(raw)
        if fi.index is not None and isinstance(fi.kind, NumberLists):
            return fi.kind.inner.parse(raw)  # shading.toon_colors[1]: one of the lists
        return fi.kind.parse(raw)
    except KindError as p:
        raise SceneError(_("{path} = {value}: {problem} (allowed: {allowed})").format(
            path=path, value=show(raw), problem=p.problem, allowed=p.allowed)) from None
