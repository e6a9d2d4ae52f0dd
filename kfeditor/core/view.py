"""Ortho2D: the one mapping between world (scene units, y up) and screen
(pixels, y down) shared by both editor canvases and the headless renderer.

Pure Python + numpy, no GL: tests use it without a context.  The x and y
scales may differ (the speed curve shows [0, 1] x [0, 1] in a wide window).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

MIN_SCALE = 1e-6
MAX_SCALE = 1e6
#: the deepest zoom keeps a float64 step of the scene's largest coordinate
#: below 1/16 px (2**-52 * 2**4 = 2**-48)
RESOLVE_FACTOR = 2.0 ** 48


def resolvable_max_scale(magnitude: float) -> float:
    """The largest zoom (px per unit) at which coordinates up to
    ``magnitude`` in absolute value (a scene's points, the view's centre)
    still resolve a sixteenth of a pixel in float64: ``2**48 / magnitude``,
    at most :data:`MAX_SCALE` (and :data:`MAX_SCALE` for a magnitude of 0,
    NaN or infinity)."""
    m = float(magnitude)
    if not (math.isfinite(m) and m > 0.0):
        return MAX_SCALE
    return float(min(MAX_SCALE, max(MIN_SCALE, RESOLVE_FACTOR / m)))


def margins_ltrb(margins: float | Sequence[float]) -> tuple[float, float, float, float]:
    """``(left, top, right, bottom)`` pixels from one number (every side) or
    four numbers."""
    if np.ndim(margins) == 0:
        m = float(margins)
        return m, m, m, m
    sides = [float(m) for m in margins]
    if len(sides) != 4:
        raise ValueError(f"margins: one number or four (left, top, right, bottom), got {len(sides)}")
    left, top, right, bottom = sides
    return left, top, right, bottom


@dataclass(frozen=True)
class BoxFit:
    """A world box fitted into a viewport: world (y up) -> pixels (y down) is
    ``X = width/2 + sx * 2**exp2 * (x - cx)``, ``Y = height/2 - sy * 2**exp2 * (y - cy)``.

    ``rect`` is the world rectangle ``(x, y, w, h)`` the viewport shows when
    the viewport was sized to the box (a fixed ``scale``; None otherwise).
    """

    scale: tuple[float, float]     # px per world unit along x, y (times 2**exp2)
    center: tuple[float, float]    # the world point at the viewport centre
    width: float                   # viewport size in px
    height: float
    exp2: int = 0                  # nonzero only for boxes too small for a finite px-per-unit scale
    rect: tuple[float, float, float, float] | None = None


def fit_box(box: Sequence[float], width: float | None = None, height: float | None = None,
            margins: float | Sequence[float] = 40.0, *, uniform: bool = True,
            min_extent: float | None = 1e-9,
            scale_limits: tuple[float, float] | None = (MIN_SCALE, MAX_SCALE),
            scale: float | None = None) -> BoxFit:
    """Fit the world ``box = (xmin, ymin, xmax, ymax)`` into a ``width x
    height`` pixel viewport leaving ``margins`` pixels (one number, or
    ``(left, top, right, bottom)``) around it: the one fit behind the editor
    canvases, the headless renderer, Lottie and SVG.

    The box fills the room inside the margins (at least 1 px each way) along
    its limiting axis (``uniform``: one scale for both axes) and its centre
    sits at the centre of that room, ``(left - right) / 2`` and ``(top -
    bottom) / 2`` pixels from the viewport's centre.

    * ``min_extent``: the box's sides count as at least this long (world
      units).  None: a side of length 0 has nothing to fit and leaves the
      scale to the other axis (1 when neither has a length).
    * ``scale_limits``: the scale is clipped to ``(lo, hi)``; None: unbounded.
      A box so small (subnormal) that its scale would overflow gets the scale
      as ``scale * 2**exp2``, both finite (exact power-of-two rescale).
    * ``scale``: the other way round, for a viewport that follows the box
      (SVG): ``scale`` px per unit on both axes, the viewport is the box plus
      the margins, ``width`` and ``height`` are not given, and ``rect`` is
      the world rectangle it shows.
    """
    xmin, ymin, xmax, ymax = (float(b) for b in box)
    left, top, right, bottom = margins_ltrb(margins)
    bw, bh = xmax - xmin, ymax - ymin
    if scale is not None:
        if width is not None or height is not None:
            raise ValueError("fit_box: give either a viewport (width, height) or a scale, not both")
        s = float(scale)
        rect = (xmin - left / s, ymin - bottom / s, bw + (left + right) / s, bh + (bottom + top) / s)
        return BoxFit((s, s), ((xmin + xmax) / 2 - ((left - right) / 2) / s,
                               (ymin + ymax) / 2 - ((bottom - top) / 2) / s),
                      bw * s + (left + right), bh * s + (top + bottom), 0, rect)
    if width is None or height is None:
        raise ValueError("fit_box: a viewport (width, height) or a scale is needed")
    room_w = max(width - (left + right), 1.0)
    room_h = max(height - (top + bottom), 1.0)
    if min_extent is not None:
        bw, bh = max(bw, min_extent), max(bh, min_extent)
    exp2 = 0
    big = max(bw, bh)
    if big > 0 and max(room_w, room_h) / big > 2.0 ** 960:
        exp2 = -math.frexp(big)[1]              # exact power-of-two rescale
        bw, bh = math.ldexp(bw, exp2), math.ldexp(bh, exp2)
    sx = room_w / bw if bw > 0 else None
    sy = room_h / bh if bh > 0 else None
    if uniform:
        fitted = [s for s in (sx, sy) if s is not None]
        sx = sy = min(fitted) if fitted else 1.0
    sx, sy = (1.0 if sx is None else sx), (1.0 if sy is None else sy)
    if scale_limits is not None:
        sx, sy = (float(np.clip(s, *scale_limits)) for s in (sx, sy))
    # The room's centre is (left - right) / 2 px right of the viewport's
    # centre and (top - bottom) / 2 px below it (exactly 0 for equal margins).
    dx, dy = ((left - right) / 2) / sx, ((bottom - top) / 2) / sy
    if exp2:
        dx, dy = math.ldexp(dx, -exp2), math.ldexp(dy, -exp2)
    center = ((xmin + xmax) / 2 - dx, (ymin + ymax) / 2 - dy)
    return BoxFit((float(sx), float(sy)), center, float(width), float(height), exp2)


class Ortho2D:
    """World <-> screen mapping for a viewport of ``width x height`` pixels.

    ``center`` is the world point at the viewport centre; ``scale`` is
    pixels per world unit along (x, y).  Screen coordinates are relative to
    the viewport's top-left corner, y growing downwards.
    """

    MIN_SCALE = MIN_SCALE
    MAX_SCALE = MAX_SCALE

    def __init__(self, width: float = 800, height: float = 600, center: ArrayLike = (0.0, 0.0),
                 scale: float | ArrayLike = (1.0, 1.0)):
        self.width = float(width)
        self.height = float(height)
        self.center = np.array(center, dtype=np.float64)
        self.scale = np.array(np.broadcast_to(np.asarray(scale, dtype=np.float64), (2,)))
        self.revision = 0  # bumps whenever the scale changes (geometry density depends on it)

    # -- mapping -----------------------------------------------------------
    def world_to_screen(self, pts: ArrayLike) -> np.ndarray:
        """``(N, 2)`` world -> ``(N, 2)`` screen pixels (also accepts ``(2,)``)."""
        p = np.asarray(pts, dtype=np.float64)
        sx = (p[..., 0] - self.center[0]) * self.scale[0] + self.width / 2
        sy = self.height / 2 - (p[..., 1] - self.center[1]) * self.scale[1]
        return np.stack([sx, sy], axis=-1)

    def screen_to_world(self, pts: ArrayLike) -> np.ndarray:
        p = np.asarray(pts, dtype=np.float64)
        wx = (p[..., 0] - self.width / 2) / self.scale[0] + self.center[0]
        wy = (self.height / 2 - p[..., 1]) / self.scale[1] + self.center[1]
        return np.stack([wx, wy], axis=-1)

    def pixels_to_world_length(self, px: float) -> float:
        """A length in pixels as world units along x (for hit radii)."""
        return float(px) / float(self.scale[0])

    @property
    def px_per_unit(self) -> float:
        """The smaller of the two scales: the density curves are drawn at."""
        return float(min(self.scale[0], self.scale[1]))

    def world_bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the visible world rectangle."""
        hw = self.width / 2 / self.scale[0]
        hh = self.height / 2 / self.scale[1]
        return (self.center[0] - hw, self.center[1] - hh, self.center[0] + hw, self.center[1] + hh)

    def projection_matrix(self) -> np.ndarray:
        """4x4 float64 orthographic matrix (row-major, for ``M @ [x, y, 0, 1]``)
        taking world coordinates to GL clip space with y up."""
        xmin, ymin, xmax, ymax = self.world_bounds()
        m = np.eye(4)
        m[0, 0] = 2.0 / (xmax - xmin)
        m[1, 1] = 2.0 / (ymax - ymin)
        m[2, 2] = -1.0
        m[0, 3] = -(xmax + xmin) / (xmax - xmin)
        m[1, 3] = -(ymax + ymin) / (ymax - ymin)
        return m

    # -- navigation --------------------------------------------------------
    def resize(self, width: float, height: float) -> None:
        self.width, self.height = float(max(width, 1)), float(max(height, 1))

    def pan_pixels(self, dx: float, dy: float) -> None:
        """Move the view so world content follows the mouse by (dx, dy) pixels."""
        self.center[0] -= dx / self.scale[0]
        self.center[1] += dy / self.scale[1]

    def zoom_at(self, screen_pt: ArrayLike, factor: float, axes: Sequence[bool] = (True, True)) -> None:
        """Zoom by ``factor`` keeping the world point under ``screen_pt`` fixed."""
        before = self.screen_to_world(screen_pt)
        for i in (0, 1):
            if axes[i]:
                self.scale[i] = float(np.clip(self.scale[i] * factor, self.MIN_SCALE, self.MAX_SCALE))
        after = self.screen_to_world(screen_pt)
        self.center += before - after
        self.revision += 1

    def fit(self, xmin: float, ymin: float, xmax: float, ymax: float,
            margin_px: float | Sequence[float] = 40.0, uniform: bool = True) -> None:
        """Show the world box with ``margin_px`` pixels of margin: one number
        for every side or ``(left, top, right, bottom)`` (see :func:`fit_box`)."""
        f = fit_box((xmin, ymin, xmax, ymax), self.width, self.height, margin_px, uniform=uniform,
                    scale_limits=(self.MIN_SCALE, self.MAX_SCALE))
        self.scale[:] = f.scale
        self.center[:] = f.center
        self.revision += 1

    def fit_points(self, pts: ArrayLike, margin_px: float | Sequence[float] = 40.0, min_extent: float = 100.0) -> None:
        """Fit ``(N, 2)`` points; an empty set or a single point gets a box of
        ``min_extent`` world units around it."""
        p = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
        if len(p) == 0:
            c = np.zeros(2)
            lo, hi = c - min_extent / 2, c + min_extent / 2
        else:
            lo, hi = p.min(axis=0), p.max(axis=0)
            c = (lo + hi) / 2
            ext = np.maximum(hi - lo, min_extent)
            lo, hi = c - ext / 2, c + ext / 2
        self.fit(lo[0], lo[1], hi[0], hi[1], margin_px=margin_px, uniform=True)
