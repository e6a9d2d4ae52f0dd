"""One object per canvas kind: everything in which the Keyframes canvas (a
:class:`~kfeditor.core.curves.path.MotionPath`) and the Speed Curve canvas (a
:class:`~kfeditor.core.timing.speed.SpeedCurve`) differ, behind one small interface
(:class:`CanvasKind`) that the GL renderer calls without asking which kind
it has.  Pure numpy, no GL: a kind says *what* to draw (arrays, styles, the
per-frame items), :mod:`kfeditor.render.renderer` draws it.

=====================  ==============================  ==============================
                       :class:`PathCanvas`             :class:`SpeedCanvas`
=====================  ==============================  ==============================
geometry origin        centre of the points (kept      centre of the unit box
                       while inside them)
curve subdivision      ``view.px_per_unit``            the denser axis (non-uniform)
extra lines            none                            the [0,1]x[0,1] box
interior markers       teapot sprites, thinned         circles
drag (one keyframe     spliced in place, partial       full rebuild
or a selection)        redraw of the changed rectangle
rings                  teapot-sized round one          round / square ones
the time ``t``         the blue teapot (pose,          a dot at ``(t, d(t))``
                       heading)
=====================  ==============================  ==============================
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.curve import Curve
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.core.view import Ortho2D
from kfeditor.render import style
from kfeditor.render.canvas_geometry import (
    CanvasGeometry,
    Color,
    LineStyle,
    build_geometry,
    changed_rect,
    merge_geometries,
    splice_curve_strip,
)
from kfeditor.render.geometry import Rect, bounds_of

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene

SQUARE, CIRCLE = 0, 1          # marker shapes (the marker shader's ``u_shape``)
NO_FILL = (0.0, 0.0, 0.0, 0.0)
RING_BORDER_PX = 2.5


@dataclass(frozen=True)
class MarkerStyle:
    """How the static layer draws one marker group (``"virtual"`` / ``"interior"``)."""

    group: str
    shape: int
    size: float
    fill: Color
    border: Color


@dataclass(frozen=True)
class Spot:
    """One marker drawn over the static layer in a frame (a ring, the time dot):
    at ``world``, covering the pixels within ``radius`` of it."""

    world: np.ndarray
    shape: int
    size: float
    fill: Color
    border: Color
    border_px: float
    radius: float


@dataclass(frozen=True)
class ObjectPose:
    """The animated object (blue teapot) at ``world``, turned by the 2x2
    ``rotation``; ``angle`` is the path's heading there (radians), from
    which an object with another orientation is turned
    (:func:`kfeditor.core.scene.look.orientation_matrix`)."""

    world: np.ndarray
    rotation: np.ndarray
    angle: float = 0.0


UPRIGHT_TIE = 1e-9
"""A heading within this many radians of straight up or down is not mirrored."""


def object_rotation(angle: float, keep_upright: bool = True) -> np.ndarray:
    """2x2 in-plane rotation of the marker by ``angle`` (radians).  With
    ``keep_upright`` a heading to the left mirrors the teapot instead of
    turning it upside down (its spout still points along the heading).
    Headings within ``UPRIGHT_TIE`` of vertical are never mirrored, so an
    ulp of rounding in the heading (which differs between CPUs) cannot
    flip the picture of a path that runs straight up or down."""
    if not math.isfinite(angle):
        return np.eye(2)
    if keep_upright and math.cos(angle) < -UPRIGHT_TIE:
        a = angle - math.pi
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, -s], [s, c]]) @ np.diag([-1.0, 1.0])
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class ViewWindow:
    """The world box a deep zoom tessellates (:meth:`CanvasKind.window`):
    ``key`` names its tile, ``box`` is ``(xmin, ymin, xmax, ymax)``."""

    key: tuple
    box: tuple[float, float, float, float]

    @property
    def center(self) -> np.ndarray:
        x0, y0, x1, y1 = self.box
        return np.array([(x0 + x1) / 2, (y0 + y1) / 2])


class CanvasKind:
    """The interface.  Attributes describe the static layer: ``clear_color``,
    ``background_box`` (a world rectangle filled with ``style.BACKGROUND``
    before the grid, or None), ``static_markers`` (drawn antialiased, in
    order) and ``sprite_group`` (a marker group drawn as the keyframe sprite
    after the resolve, or None).

    ``px``: framebuffer pixels per logical pixel (the display's content
    scale; 1 for ``render`` and ``export``).  Every size of ``style`` in
    pixels (markers, line widths, rings, margins) is multiplied by it."""

    name = ""
    clear_color: Color = style.BACKGROUND
    background_box: tuple[float, float, float, float] | None = None
    static_markers: tuple[MarkerStyle, ...] = ()
    sprite_group: str | None = None

    def __init__(self, px: float = 1.0) -> None:
        self.px = float(px)
        self.handle = LineStyle(style.HANDLE_COLOR, style.HANDLE_WIDTH_PX * self.px)

    def static_draws(self, geo: CanvasGeometry) -> list[tuple[int, int, MarkerStyle]]:
        """``(first instance, count, style)`` of each marker draw of the static
        layer, in order: by default each of ``static_markers``' whole group."""
        return [(*geo.groups.get(st.group, (0, 0)), st) for st in self.static_markers]

    def curve_of(self, scene: Scene | Curve) -> Curve:
        """The curve this canvas shows of ``scene`` (or ``scene`` itself when it is a bare curve)."""
        raise NotImplementedError

    def build(self, curve: Curve, view: Ortho2D, previous: CanvasGeometry,
              window: ViewWindow | None = None) -> CanvasGeometry:
        """A full geometry build for ``curve`` at ``view``'s scale (``previous``:
        the last build; ``window``: :meth:`window`'s answer)."""
        raise NotImplementedError

    def window(self, curve: Curve, view: Ortho2D) -> ViewWindow | None:
        """Where the view is zoomed in so far that drawing the whole curve
        would cost more than what is on screen
        (:func:`~kfeditor.core.curves.catmull_rom.needs_window`): the part of the
        world to tessellate, three view tiles each way around the view, on a
        grid of view-sized tiles (a pan inside a tile rebuilds nothing).
        None at ordinary zooms: the whole curve, built once per scale."""
        need_key = (id(curve), int(getattr(curve, "revision", 0)), _scale(view))
        if getattr(self, "_need", (None, False))[0] != need_key:
            self._need = (need_key, cr.needs_window(curve.points, _scale(view)))
        if not self._need[1]:
            return None
        tw, th = view.width / float(view.scale[0]), view.height / float(view.scale[1])
        ix, iy = math.floor(float(view.center[0]) / tw), math.floor(float(view.center[1]) / th)
        box = ((ix - 1) * tw, (iy - 1) * th, (ix + 2) * tw, (iy + 2) * th)
        return ViewWindow((ix, iy, tw, th), box)

    def update_in_place(self, old: CanvasGeometry, curve: Curve, view: Ortho2D
                        ) -> tuple[CanvasGeometry, list[tuple[int, np.ndarray]] | None] | None:
        """``old`` updated for an edit at the same view scale, or None: build afresh.
        See :func:`~kfeditor.render.canvas_geometry.splice_curve_strip`."""
        return None

    def changed_rect(self, old: CanvasGeometry, new: CanvasGeometry, view: Ortho2D, w: int, h: int,
                     sprite_size: tuple[int, int]) -> Rect | None:
        """The pixels an edit from ``old`` to ``new`` can change, or None: redraw everything."""
        return None

    def ring_style(self, virtual: bool) -> tuple[float, int]:
        """``(size px, shape)`` of the ring around a selected / hovered control point."""
        return style.RING_SIZE_PX * self.px, (SQUARE if virtual else CIRCLE)

    def time_item(self, scene: Scene | Curve, curve: Curve, time: float) -> Spot | ObjectPose | None:
        """What shows normalized time ``time`` (None: nothing to draw)."""
        raise NotImplementedError

    def dynamic_items(self, scene: Scene | Curve, curve: Curve, time: float | None, selected: int | None,
                      hover: int | None) -> list[Spot | ObjectPose]:
        """Everything drawn over the static layer, bottom first: the hover ring,
        the selection ring, then the time item."""
        pts = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        n = len(pts)
        items: list[Spot | ObjectPose] = []
        for idx, color in ((hover, style.HOVER_COLOR), (selected, style.SELECTED_COLOR)):
            if idx is None or n < 3 or not (-n <= int(idx) < n):
                continue
            i = int(idx) % n
            size, shape = self.ring_style(i in (0, n - 1))
            items.append(Spot(pts[i], shape, size, NO_FILL, color, RING_BORDER_PX * self.px,
                              size * 0.75 + 3 * self.px))
        if time is not None:
            item = self.time_item(scene, curve, time)
            if item is not None:
                items.append(item)
        return items


class PathCanvas(CanvasKind):
    """The Keyframes canvas: the motion path, teapot keyframes, the blue teapot."""

    name = "path"
    sprite_group = "interior"

    def __init__(self, px: float = 1.0) -> None:
        super().__init__(px)
        self.static_markers = (MarkerStyle("virtual", SQUARE, style.VIRTUAL_SIZE_PX * self.px, style.VIRTUAL_FILL,
                                           style.VIRTUAL_BORDER),)
        self.line = LineStyle(style.PATH_COLOR, style.PATH_WIDTH_PX * self.px)

    def curve_of(self, scene: Scene | MotionPath) -> MotionPath:
        return scene if isinstance(scene, Curve) else scene.path

    def build(self, curve: MotionPath, view: Ortho2D, previous: CanvasGeometry,
              window: ViewWindow | None = None) -> CanvasGeometry:
        if window is not None:
            # Vertices relative to the window's centre: float32 then keeps
            # sub-pixel detail however far the view is zoomed in.
            return build_geometry(curve, _scale(view), view.px_per_unit, window.center, self.line, self.handle,
                                  style.FEATHER_PX * self.px, style.MITER_LIMIT,
                                  dedup_px=style.MARKER_DEDUP_PX * self.px,
                                  alpha=curve.alpha, window=window.box)
        pts = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        b = bounds_of(pts)
        origin = np.zeros(2)
        if b is not None:
            origin = np.array([(b[0] + b[2]) / 2, (b[1] + b[3]) / 2])
            # Keep the previous origin while it is still inside the bounds: a
            # drag then leaves untouched pixels bit-identical to a full redraw.
            prev = previous.origin if previous.built else None
            if prev is not None and b[0] <= prev[0] <= b[2] and b[1] <= prev[1] <= b[3]:
                origin = prev.copy()
        return build_geometry(curve, _scale(view), view.px_per_unit, origin, self.line, self.handle,
                              style.FEATHER_PX * self.px, style.MITER_LIMIT, track_line=True,
                              dedup_px=style.MARKER_DEDUP_PX * self.px, alpha=curve.alpha)

    def build_many(self, curves: list[MotionPath], view: Ortho2D) -> CanvasGeometry:
        """One build of several paths (several objects, drawing order) around
        one origin, the centre of all their points: each path's geometry is
        one of the result's ``parts`` (:func:`merge_geometries`)."""
        pts = [np.asarray(c.points, dtype=np.float64).reshape(-1, 2) for c in curves]
        b = bounds_of(np.concatenate(pts)) if pts else None
        origin = np.zeros(2) if b is None else np.array([(b[0] + b[2]) / 2, (b[1] + b[3]) / 2])
        parts = [build_geometry(c, _scale(view), view.px_per_unit, origin, self.line, self.handle,
                                style.FEATHER_PX * self.px, style.MITER_LIMIT, dedup_px=style.MARKER_DEDUP_PX * self.px,
                                alpha=c.alpha) for c in curves]
        return merge_geometries(parts, origin)

    def update_in_place(self, old: CanvasGeometry, curve: MotionPath, view: Ortho2D
                        ) -> tuple[CanvasGeometry, list[tuple[int, np.ndarray]] | None] | None:
        return splice_curve_strip(old, curve, _scale(view), view.px_per_unit, self.line, style.FEATHER_PX * self.px,
                                  style.MITER_LIMIT, dedup_px=style.MARKER_DEDUP_PX * self.px, alpha=curve.alpha)

    def changed_rect(self, old: CanvasGeometry, new: CanvasGeometry, view: Ortho2D, w: int, h: int,
                     sprite_size: tuple[int, int]) -> Rect | None:
        k = self.px
        marker_pad = 0.5 * max(style.TEAPOT_SIZE_PX * k, *sprite_size,
                               (style.VIRTUAL_SIZE_PX + 2 * style.MARKER_BORDER_PX) * k) + (style.MARKER_DEDUP_PX
                                                                                          + 2.0) * k
        line_pad = style.MITER_LIMIT * (style.PATH_WIDTH_PX / 2.0 + style.FEATHER_PX) * k + 2.0
        handle_pad = (style.HANDLE_WIDTH_PX / 2.0 + style.FEATHER_PX) * k + 2.0
        return changed_rect(old, new, view, w, h, marker_pad, line_pad, handle_pad)

    def ring_style(self, virtual: bool) -> tuple[float, int]:
        return super().ring_style(virtual) if virtual else ((style.TEAPOT_SIZE_PX + 10.0) * self.px, CIRCLE)

    def time_item(self, scene: Scene | MotionPath, curve: MotionPath, time: float) -> ObjectPose | None:
        pos, angle = self.object_pose(scene, curve, time)
        if pos is None:
            return None
        return ObjectPose(pos, object_rotation(angle) if style.OBJECT_FOLLOWS_HEADING else np.eye(2), angle)

    @staticmethod
    def object_pose(scene: Scene | MotionPath, curve: MotionPath, time: float) -> tuple[np.ndarray | None, float]:
        """World position and heading (radians) of the animated object at
        normalized time ``time`` (clamped to [0, 1]); ``(None, 0.0)`` when
        not finite.  When ``scene`` is the bare ``Path``, time is the distance."""
        t = float(time)
        if not math.isfinite(t):
            return None, 0.0
        t = min(max(t, 0.0), 1.0)
        if scene is curve:  # a bare Path: time == distance
            pos = np.asarray(curve.position_at_distance([t]), dtype=np.float64).reshape(-1, 2)[0]
            angle = float(np.asarray(curve.angle_at_distance([t])).reshape(-1)[0])
        else:
            pos = np.asarray(scene.sample([t]), dtype=np.float64).reshape(-1, 2)[0]
            angle = float(np.asarray(scene.angle_at([t])).reshape(-1)[0])
        if not np.isfinite(pos).all():
            return None, 0.0
        return pos, angle


class SpeedCanvas(CanvasKind):
    """The Speed Curve canvas: the curve in its unit box, circles, the time dot."""

    name = "speed"
    clear_color = style.OUTSIDE_BOX
    background_box = (0.0, 0.0, 1.0, 1.0)

    def __init__(self, px: float = 1.0) -> None:
        super().__init__(px)
        k = self.px
        self.static_markers = (
            MarkerStyle("virtual", SQUARE, style.VIRTUAL_SIZE_PX * k, style.VIRTUAL_FILL, style.SPEED_POINT_BORDER),
            MarkerStyle("interior", CIRCLE, style.SPEED_POINT_SIZE_PX * k, style.SPEED_POINT_FILL,
                        style.SPEED_POINT_BORDER),
        )
        self.fixed = MarkerStyle("interior", SQUARE, style.FIXED_POINT_SIZE_PX * k, style.FIXED_POINT_FILL,
                                 style.FIXED_POINT_BORDER)
        self.line = LineStyle(style.SPEED_COLOR, style.SPEED_WIDTH_PX * k)
        self.box = (np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float64),
                    LineStyle(style.BOX_COLOR, style.BOX_WIDTH_PX * k))

    def curve_of(self, scene: Scene | SpeedCurve) -> SpeedCurve:
        return scene if isinstance(scene, Curve) else scene.speed

    def static_draws(self, geo: CanvasGeometry) -> list[tuple[int, int, MarkerStyle]]:
        """The first and last interior points are the fixed (0, 0) and (1, 1):
        filled dark squares (anchors), unlike the free points' circles."""
        virtual, interior = self.static_markers
        first, count = geo.groups.get("interior", (0, 0))
        out = [(*geo.groups.get("virtual", (0, 0)), virtual)]
        if count < 2:
            return out + [(first, count, interior)]
        return out + [(first + 1, count - 2, interior), (first, 1, self.fixed), (first + count - 1, 1, self.fixed)]

    def build(self, curve: SpeedCurve, view: Ortho2D, previous: CanvasGeometry,
              window: ViewWindow | None = None) -> CanvasGeometry:
        scale = _scale(view)
        # Non-uniform scales: subdivide for the denser axis.
        return build_geometry(curve, scale, float(max(scale)), np.array([0.5, 0.5]) if window is None
                              else window.center, self.line, self.handle, style.FEATHER_PX * self.px,
                              style.MITER_LIMIT, boxes=(self.box,), window=None if window is None else window.box)

    def time_item(self, scene: Scene | SpeedCurve, curve: SpeedCurve, time: float) -> Spot | None:
        if not math.isfinite(float(time)):
            return None
        t = float(np.clip(time, 0.0, 1.0))
        size = style.NOW_POINT_SIZE_PX * self.px
        return Spot(np.array([t, float(curve.distance(t))]), CIRCLE, size, style.NOW_POINT_FILL,
                    (1, 1, 1, 1), 2.0 * self.px, size)


KINDS: dict[str, type[CanvasKind]] = {"path": PathCanvas, "speed": SpeedCanvas}


def _scale(view: Ortho2D) -> tuple[float, float]:
    return float(view.scale[0]), float(view.scale[1])


def canvas_kind(name: str, px: float = 1.0) -> CanvasKind:
    """The canvas kind called ``name`` (``"path"`` or ``"speed"``), its pixel
    sizes times ``px`` (the content scale)."""
    if name not in KINDS:
        raise ValueError(f"kind must be one of {tuple(KINDS)}, not {name!r}")
    return KINDS[name](px)
