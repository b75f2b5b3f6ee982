"""The window's picture, kept between frames: each frame repaints only what changed.

A software rasterizer (Mesa's llvmpipe on the lab's virtual desktops) pays for every pixel,
so a frame in which the mouse only moved over the panel must not repaint the two 3D views and
the command window. The window draws ImGui into a :class:`Canvas` (an offscreen framebuffer of
the window's size that keeps its pixels) and copies that to the window to present it.

Per frame the canvas compares each ImGui draw list (one per window, tooltip, popup) with the
same list of the previous frame: its vertices, indices, commands and stacking position, and
whether a texture it shows (a view) was re-rendered. The *damage* is where they differ: the
triangles whose vertices changed (a hovered button's colours, a dragged number's glyphs), or
a whole list where it was and where it is (one that appeared, moved in the stacking order or
shows a re-rendered view). Only there is the canvas cleared and every list drawn again,
clipped to it, in stacking order (so what overlaps a change is redrawn too). Nothing changed:
nothing is drawn, the canvas is only presented.

The fixed windows' backgrounds are not ImGui quads blended over the clear colour: the window
passes them as :class:`Fill` rectangles, which the canvas paints with scissored clears.

Where the window's own framebuffer keeps its pixels from frame to frame (an offscreen window;
a GLX window presented with ``glXCopySubBufferMESA``, :mod:`pv112demo.ui.backend.present`),
the canvas *is* that framebuffer (``Canvas(..., target=wnd.fbo)``): what changed is drawn
straight into the window's picture and :meth:`Canvas.present` has nothing to copy. Elsewhere
(a window that swaps) the canvas keeps its own texture and copies it to the window.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass, field
from functools import cached_property

import moderngl
import numpy as np
from imgui_bundle import imgui

from pv112demo.ui.backend.imgui_renderer import ImguiRenderer

#: The clear colour between the windows.
CLEAR_COLOR = (0.16, 0.16, 0.16, 1.0)
#: At most this many separate damage rectangles.
MAX_RECTS = 4
#: What one more damage rectangle costs, in pixels repainted: every list is submitted again
#: for it (vertex work and draw calls). Two rectangles are merged into their bounding box when
#: that repaints fewer than this many extra pixels.
RECT_COST = 4_000
#: Changed triangles at most this far apart in a list's order count as one widget.
RUN_GAP = 16

PixelRect = tuple[int, int, int, int]  # x0, y0, x1, y1: framebuffer pixels, top-left origin


@dataclass(frozen=True)
class Fill:
    """An opaque rectangle painted under the draw lists (a fixed window's background).

    Attributes:
        rect: (x0, y0, x1, y1) in ImGui display coordinates.
        color: Opaque RGBA.
    """

    rect: tuple[float, float, float, float]
    color: tuple[float, float, float, float]


def window_fill(pos: imgui.ImVec2, size: imgui.ImVec2) -> Fill:
    """The background of an ImGui window at ``pos`` / ``size``, as the style colours it.

    A translucent ``WindowBg`` is composed over :data:`CLEAR_COLOR` here, as the blended quad
    would have been, so the picture stays as it was.
    """
    bg = imgui.get_style().color_(imgui.Col_.window_bg)
    a = bg.w
    rgb = tuple(c * a + k * (1.0 - a) for c, k in zip((bg.x, bg.y, bg.z), CLEAR_COLOR))
    return Fill((pos.x, pos.y, pos.x + size.x, pos.y + size.y), (*rgb, 1.0))


@dataclass(frozen=True)
class _Frame:
    """How display coordinates map to the canvas's pixels in one frame."""

    left: float
    top: float
    sx: float
    sy: float
    w: int
    h: int

    @classmethod
    def of(cls, draw_data: imgui.ImDrawData, size: tuple[int, int]) -> _Frame:
        return cls(draw_data.display_pos.x, draw_data.display_pos.y,
                   draw_data.framebuffer_scale.x, draw_data.framebuffer_scale.y, *size)

    def box(self, x: np.ndarray, y: np.ndarray) -> PixelRect | None:
        """The pixels that triangles with vertices at (x, y) may touch."""
        # A widget laid out from a value that is not a number (a NaN size) has NaN vertices:
        # GL draws nothing of those, and neither may they decide the damage.
        finite = np.isfinite(x) & np.isfinite(y)
        if not finite.all():
            if not finite.any():
                return None
            x, y = x[finite], y[finite]
        # One pixel of margin: rasterization rounding and anti-aliased fringes.
        r = (max(0, int(np.floor((float(x.min()) - self.left) * self.sx)) - 1),
             max(0, int(np.floor((float(y.min()) - self.top) * self.sy)) - 1),
             min(self.w, int(np.ceil((float(x.max()) - self.left) * self.sx)) + 1),
             min(self.h, int(np.ceil((float(y.max()) - self.top) * self.sy)) + 1))
        return r if _area(r) else None

    def pixels(self, rect: tuple[float, float, float, float]) -> PixelRect:
        """A rectangle in display coordinates as whole pixels."""
        return (max(0, round((rect[0] - self.left) * self.sx)),
                max(0, round((rect[1] - self.top) * self.sy)),
                min(self.w, round((rect[2] - self.left) * self.sx)),
                min(self.h, round((rect[3] - self.top) * self.sy)))


@dataclass(frozen=True, eq=False)
class _ListState:
    """One draw list as it was drawn."""

    vtx: bytes
    idx: bytes
    clips: tuple            # (texture id, clip rect) of each command
    counts: tuple           # (elem count, idx offset, vtx offset) of each command
    frame: _Frame = field(repr=False)

    def same(self, other: _ListState) -> bool:
        return (self.vtx == other.vtx and self.idx == other.idx and self.clips == other.clips
                and self.counts == other.counts)

    @cached_property
    def textures(self) -> frozenset[int]:
        return frozenset(c[0] for c in self.clips)

    @cached_property
    def bbox(self) -> PixelRect | None:
        return self.frame.box(*self.xy()) if self.vtx else None

    def words(self) -> np.ndarray:
        """The vertices as uint32 words, five a vertex (position, uv, colour).

        Compared bitwise: a changed colour or glyph is a changed word.
        """
        return np.frombuffer(self.vtx, dtype=np.uint32)

    def xy(self) -> tuple[np.ndarray, np.ndarray]:
        """The vertices' x and y (contiguous: reductions over strided columns are slow)."""
        rows = np.frombuffer(self.vtx, dtype=np.float32).reshape(-1, 5)
        return np.ascontiguousarray(rows[:, 0]), np.ascontiguousarray(rows[:, 1])

    def command_boxes(self, textures: frozenset[int] | set[int]) -> list[PixelRect]:
        """Where the commands that draw one of these textures may touch."""
        tris, (x, y) = self.triangles(), self.xy()
        boxes = []
        for (tex, *_), (count, offset, vtx_offset) in zip(self.clips, self.counts):
            if tex in textures and count:
                corners = tris.ravel()[offset: offset + count].astype(np.int64) + vtx_offset
                box = self.frame.box(x.take(corners), y.take(corners))
                if box is not None:
                    boxes.append(box)
        return boxes

    @cached_property
    def idx_max(self) -> int:
        dtype = np.uint16 if imgui.INDEX_SIZE == 2 else np.uint32
        return int(np.frombuffer(self.idx, dtype=dtype).max()) if self.idx else -1

    def triangles(self) -> np.ndarray:
        dtype = np.uint16 if imgui.INDEX_SIZE == 2 else np.uint32
        return np.frombuffer(self.idx, dtype=dtype).reshape(-1, 3)


@dataclass
class CanvasStats:
    """What the last frame repainted (tests and the benchmark's breakdown).

    Attributes:
        rects: The damage rectangles repainted (empty: nothing changed).
        pixels: How many pixels they cover.
        draw_calls: Draw calls (and image copies) made for the lists.
        full: Whether the whole canvas was repainted (first frame, resize).
    """

    rects: list[PixelRect]
    pixels: int
    draw_calls: int
    full: bool


class Canvas:
    """The window's persistent picture; draws ImGui's frame where it changed and presents it.

    Attributes:
        stats: What the last :meth:`draw` repainted.
        direct: Whether the canvas is the window's own framebuffer (``target``).
    """

    def __init__(self, ctx: moderngl.Context, gui: ImguiRenderer,
                 target: moderngl.Framebuffer | None = None) -> None:
        """A canvas of its own (a texture), or ``target``: a framebuffer that keeps its pixels.

        Args:
            ctx: The context.
            gui: The ImGui renderer that draws the lists.
            target: The window's framebuffer, if it keeps its pixels between frames (nothing
                else may draw into it); the canvas then draws there and presents nothing.
        """
        self.ctx = ctx
        self.gui = gui
        self.size = (0, 0)
        self.direct = target is not None
        self.texture: moderngl.Texture | None = None
        self.fbo: moderngl.Framebuffer | None = target
        self._lists: dict[str, _ListState] = {}
        self._order: list[str] = []
        self._fills: tuple[Fill, ...] = ()
        self.stats = CanvasStats([], 0, 0, True)

    def _resize(self, size: tuple[int, int]) -> bool:
        if size == self.size and self.fbo is not None:
            return False
        self._free()
        self.size = size
        if self.direct:  # a resized window's framebuffer holds nothing yet: repaint it all
            return True
        self.texture = self.ctx.texture(size, 4)
        self.fbo = self.ctx.framebuffer([self.texture])
        return True

    def draw(self, draw_data: imgui.ImDrawData, fills: tuple[Fill, ...] = (),
             changed_textures: frozenset[int] | set[int] = frozenset()) -> CanvasStats:
        """Repaint what changed since the last frame.

        Args:
            draw_data: ``imgui.get_draw_data()`` after ``imgui.render()``.
            fills: Opaque rectangles under everything (the fixed windows' backgrounds).
            changed_textures: Ids of user textures whose pixels changed since the last frame
                (re-rendered views): the lists showing them are repainted.
        """
        size = (max(1, int(draw_data.display_size.x * draw_data.framebuffer_scale.x)),
                max(1, int(draw_data.display_size.y * draw_data.framebuffer_scale.y)))
        # Glyphs ImGui adds to its atlas (1.92 rasterizes fonts on demand) go where nothing
        # was: what is on screen stays valid. A re-created atlas gets a new texture id, which
        # changes every list that shows text.
        full = self._resize(size)
        frame = _Frame.of(draw_data, size)
        lists = self._states(draw_data, frame)
        damage: list[PixelRect] = []
        if not full:
            for k, (name, state) in enumerate(lists.items()):
                old = self._lists.get(name)
                moved = k >= len(self._order) or self._order[k] != name
                if old is None or moved:
                    damage += [r for r in (state.bbox, old and old.bbox) if r is not None]
                    continue
                if not state.same(old):
                    damage += _changed_parts(old, state)
                if state.textures & changed_textures:
                    # A re-rendered view: where its commands draw (its image), not its window.
                    damage += state.command_boxes(changed_textures)
            damage += [old.bbox for name, old in self._lists.items()
                       if name not in lists and old.bbox is not None]
            damage += [frame.pixels(f.rect) for f in set(fills) ^ set(self._fills)]
        self._lists, self._order, self._fills = lists, list(lists), tuple(fills)
        rects = [(0, 0, *size)] if full else merge(damage, size)
        calls = 0
        if rects:
            boxes = [(frame.pixels(f.rect), f.color) for f in fills]
            calls = self.gui.render(draw_data, self.fbo, clip=rects,
                                    under=lambda parts: self._paint_under(parts, boxes))
        self.stats = CanvasStats(rects, sum(_area(r) for r in rects), calls, full)
        return self.stats

    def _paint_under(self, rects: list[PixelRect],
                     fills: list[tuple[PixelRect, tuple[float, ...]]]) -> None:
        """Clear the damage (less the views, copied over it) to the clear colour and fills."""
        h = self.size[1]
        for r in rects:
            inside = [color for box, color in fills if _intersect(r, box) == r]
            if inside:  # all in one window (the usual case): one clear
                self.fbo.clear(*inside[-1], viewport=_gl_box(r, h))
                continue
            self.fbo.clear(*CLEAR_COLOR, viewport=_gl_box(r, h))
            for box, color in fills:
                both = _intersect(r, box)
                if both is not None:
                    self.fbo.clear(*color, viewport=_gl_box(both, h))

    def present(self, target: moderngl.Framebuffer) -> None:
        """Copy the canvas to ``target`` (the window's framebuffer): the whole picture.

        The window's own back buffer is not kept between frames (its contents are undefined
        after a swap), so the canvas is copied whole. A direct canvas is the window's
        framebuffer: nothing to copy.
        """
        if self.direct:
            return
        self.ctx.scissor = None
        self.ctx.copy_framebuffer(target, self.fbo)

    @staticmethod
    def _states(draw_data: imgui.ImDrawData, frame: _Frame) -> dict[str, _ListState]:
        """Each draw list, by its window's name, in stacking order."""
        out: dict[str, _ListState] = {}
        for n, cmd_list in enumerate(draw_data.cmd_lists):
            vtx = ctypes.string_at(cmd_list.vtx_buffer.data_address(),
                                   cmd_list.vtx_buffer.size() * imgui.VERTEX_SIZE)
            idx = ctypes.string_at(cmd_list.idx_buffer.data_address(),
                                   cmd_list.idx_buffer.size() * imgui.INDEX_SIZE)
            cmds = list(cmd_list.cmd_buffer)
            clips, counts = [], []
            for c in cmds:
                r = c.clip_rect
                clips.append((c.tex_ref.get_tex_id(), r.x, r.y, r.z, r.w))
                counts.append((c.elem_count, c.idx_offset, c.vtx_offset))
            name = getattr(cmd_list, "_owner_name", "") or f"#{n}"
            while name in out:
                name += "+"
            out[name] = _ListState(vtx, idx, tuple(clips), tuple(counts), frame)
        return out

    def read(self) -> np.ndarray:
        """The canvas's pixels, top row first, (H, W, 4) uint8 (tests)."""
        w, h = self.size
        data = self.fbo.read(components=4)
        return np.frombuffer(data, np.uint8).reshape(h, w, 4)[::-1].copy()

    def invalidate(self) -> None:
        """Repaint everything next frame (the picture was lost or drawn over)."""
        self._lists, self._order, self._fills = {}, [], ()
        self.size = (0, 0)

    def _free(self) -> None:
        if self.direct:  # the window's framebuffer is the window's
            self._lists, self._order, self._fills = {}, [], ()
            return
        if self.fbo is not None and self.ctx.fbo is self.fbo:
            (self.ctx.screen or self.ctx.detect_framebuffer(0)).use()
        for obj in (self.fbo, self.texture):
            if obj is not None:
                obj.release()
        self.fbo = self.texture = None
        self._lists, self._order, self._fills = {}, [], ()

    def release(self) -> None:
        """Free the GL objects."""
        self._free()


def _changed_parts(old: _ListState, new: _ListState) -> list[PixelRect]:
    """Where a list that stayed in place differs: the triangles whose vertices changed.

    A hovered button changes a few colours, a dragged number a few glyphs: repainting its
    whole window would cost as much as the first frame. Vertices are compared where both
    lists have them; when the count differs (a longer number), the changed run is what lies
    between the common beginning and the common end. Anything else (other textures or clip
    rectangles, index changes with the same vertices, vertex offsets): the whole list, where
    it was and where it is.
    """
    whole = [r for r in (old.bbox, new.bbox) if r is not None]
    if (old.clips != new.clips or any(c[2] for c in old.counts + new.counts)
            or (len(old.vtx) == len(new.vtx) and old.idx != new.idx)):
        return whole
    a, b = old.words(), new.words()
    n_a, n_b = len(a) // 5, len(b) // 5
    n = min(n_a, n_b)
    # Flat word comparisons (numpy's reductions over a row of five are ten times slower).
    rows = np.flatnonzero(a[: 5 * n] != b[: 5 * n]) // 5
    changed_old = np.zeros(n_a, dtype=bool)
    changed_new = np.zeros(n_b, dtype=bool)
    if n_a == n_b:
        changed_old[rows] = changed_new[rows] = True
    else:
        first = int(rows[0]) if rows.size else n
        m = 5 * (n - first)
        tail = np.flatnonzero(a[len(a) - m:][::-1] != b[len(b) - m:][::-1]) if m else rows[:0]
        same_end = int(tail[0]) // 5 if tail.size else n - first
        changed_old[first: n_a - same_end] = True
        changed_new[first: n_b - same_end] = True
    parts: list[PixelRect] = []
    for state, changed in ((old, changed_old), (new, changed_new)):
        tris = state.triangles()
        if not len(tris) or int(state.idx_max) >= len(changed):
            return whole
        hit = np.flatnonzero(changed[tris[:, 0]] | changed[tris[:, 1]] | changed[tris[:, 2]])
        if not hit.size:
            continue
        x, y = state.xy()
        # Widgets are emitted one after another: a run of nearby triangles is one widget.
        for run in np.split(hit, np.flatnonzero(np.diff(hit) > RUN_GAP) + 1):
            corners = tris[run].ravel()
            box = state.frame.box(x.take(corners), y.take(corners))
            if box is not None:
                parts.append(box)
    return parts


def _area(r: PixelRect) -> int:
    return max(0, r[2] - r[0]) * max(0, r[3] - r[1])


def _intersect(a: PixelRect, b: PixelRect) -> PixelRect | None:
    r = (max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3]))
    return r if _area(r) else None


def _union(a: PixelRect, b: PixelRect) -> PixelRect:
    return (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))


def _gl_box(r: PixelRect, height: int) -> tuple[int, int, int, int]:
    """(x, y, w, h) with GL's bottom-left origin."""
    return (r[0], height - r[3], r[2] - r[0], r[3] - r[1])


def merge(rects: list[PixelRect], size: tuple[int, int]) -> list[PixelRect]:
    """The damage as at most :data:`MAX_RECTS` disjoint rectangles covering ``rects``.

    Overlapping rectangles become their bounding box (no pixel is painted twice); then, while
    there are too many or a merge repaints fewer extra pixels than :data:`RECT_COST`, the pair
    whose bounding box adds the fewest pixels is merged.
    """
    out: list[PixelRect] = []
    for r in rects:
        r = (max(0, r[0]), max(0, r[1]), min(size[0], r[2]), min(size[1], r[3]))
        if _area(r):
            out = _absorb(out, r)
    while len(out) > 1:
        extra, i, j = min((_area(_union(out[i], out[j])) - _area(out[i]) - _area(out[j]), i, j)
                          for i in range(len(out)) for j in range(i + 1, len(out)))
        if len(out) <= MAX_RECTS and extra >= RECT_COST:
            break
        a, b = out.pop(j), out.pop(i)
        out = _absorb(out, _union(a, b))
    return out


def _absorb(rects: list[PixelRect], r: PixelRect) -> list[PixelRect]:
    """``rects`` with ``r`` added, every rectangle it overlaps merged into it."""
    keep = []
    for o in rects:
        if _intersect(o, r) is not None:
            r = _union(r, o)
        else:
            keep.append(o)
    # The grown rectangle may now overlap one kept before it.
    if any(_intersect(o, r) is not None for o in keep):
        return _absorb(keep, r)
    return [*keep, r]
