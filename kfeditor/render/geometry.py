"""Pure numpy geometry primitives for the renderer (no GL; tested directly):
wide-line strips, grid steps, bounds, pixel rectangles and marker thinning.
What one canvas builds out of them is :mod:`kfeditor.render.canvas_geometry`.

Wide lines: the GL core profile has no line widths above 1 px, so a polyline
becomes a triangle strip.  Every strip vertex carries its *world* position
(which moves with pan through the projection uniform only) plus an *offset in
pixels* (which depends on the view scale only).  So a strip is rebuilt when
the curve or the zoom changes, never on pan.
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from kfeditor.core.curves.catmull_rom import norms
from kfeditor.core.view import Ortho2D
from kfeditor.render import style

# Strip vertex layout (float32): world x, world y, offset px x, offset px y, edge coordinate.
STRIP_FLOATS = 5


def _clean(points_px: np.ndarray, world: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Drop non-finite points and points closer than 1e-4 px to the previous one
    (no copy when nothing is dropped, the usual case).  Also returns the
    pixel steps of the cleaned points when only non-finite ones were dropped
    (None when a close point was: the steps around it change)."""
    if not (np.isfinite(points_px).all() and np.isfinite(world).all()):
        ok = np.isfinite(points_px).all(axis=1) & np.isfinite(world).all(axis=1)
        points_px, world = points_px[ok], world[ok]
    if len(points_px) < 2:
        return points_px, world, None
    d = np.diff(points_px, axis=0)
    keep = np.empty(len(points_px), dtype=bool)
    keep[0] = True
    np.greater(norms(d), 1e-4, out=keep[1:])
    if keep.all():
        return points_px, world, d
    return points_px[keep], world[keep], None


def stroke_strip(world: np.ndarray, scale: Sequence[float] | np.ndarray, width_px: float, feather_px: float = 1.0,
                 miter_limit: float = 3.0, closed: bool = False, return_starts: bool = False,
                 ) -> np.ndarray | tuple[np.ndarray, np.ndarray | None]:
    """Triangle strip for a polyline of width ``width_px`` pixels.

    ``world`` ``(M, 2)`` points in world units (relative to the cache origin);
    ``scale`` ``(sx, sy)`` pixels per world unit (they may differ).  Returns a
    ``(K, STRIP_FLOATS)`` float32 array (``K == 0`` when fewer than two distinct
    points).  Joins are mitred; where the mitre would exceed ``miter_limit``
    half-widths (sharp turns, cusps) the join is bevelled by emitting the two
    segment normals in turn, so there is never a gap.  Ends get square caps
    of half a width.  The edge coordinate runs -1 .. 1 across the strip; the
    strip is ``feather_px`` wider on each side for the antialiasing ramp.

    ``return_starts`` (open strips): also return ``(M + 1,)`` int64, the first
    strip vertex of every input point (and the total at the end), or None when
    cleaning dropped a point (then input and strip points do not correspond).
    A vertex depends only on its point and the two neighbours, which is what
    lets the renderer re-tessellate a few segments in place.

    (Written for a few hundred thousand points a frame, a scattered group
    drag: no pass is made twice and nothing is copied that is not changed.)
    """
    world = np.asarray(world, dtype=np.float64).reshape(-1, 2)
    scale = np.asarray(scale, dtype=np.float64).reshape(2)
    px = world * scale
    m_in = len(px)
    px, world, d = _clean(px, world)
    dropped = len(px) != m_in
    if closed and len(px) > 2 and np.linalg.norm(px[0] - px[-1]) > 1e-4:
        px = np.vstack([px, px[:1]])
        world = np.vstack([world, world[:1]])
        d = None
    m = len(px)
    if m < 2:
        empty = np.zeros((0, STRIP_FLOATS), np.float32)
        return (empty, None) if return_starts else empty
    h = width_px / 2.0 + feather_px
    if d is None:
        d = np.diff(px, axis=0)
    d /= norms(d)[:, None]
    nrm = np.empty_like(d)                                # left normal per segment (pixel space, y up)
    np.negative(d[:, 1], out=nrm[:, 0])
    nrm[:, 1] = d[:, 0]

    if closed:
        n_in = np.vstack([nrm[-1:], nrm])[:-1]           # segment arriving at each vertex
        n_out = nrm
        pts = px[:-1]
        wpts = world[:-1]
    else:
        n_in = np.vstack([nrm[:1], nrm])
        n_out = np.vstack([nrm, nrm[-1:]])
        pts = px
        wpts = world
    msum = n_in + n_out
    mlen = norms(msum)
    miter = msum / np.maximum(mlen, 1e-12)[:, None]
    cos_half = np.einsum("ij,ij->i", miter, n_out)      # cos of half the turn angle
    sharp = (mlen < 1e-9) | (cos_half < 1.0 / miter_limit)
    mvec = miter
    mvec *= (h / np.maximum(cos_half, 1e-6))[:, None]

    # Each vertex emits one strip pair (mitre) or two (bevel: incoming normal, then outgoing).
    bevels = bool(sharp.any())
    reps = np.where(sharp, 2, 1)
    if bevels:
        idx = np.repeat(np.arange(len(pts)), reps)
        starts = np.cumsum(reps) - reps
        off = mvec[idx]
        first_of_bevel = starts[sharp]
        off[first_of_bevel] = n_in[sharp] * h
        off[first_of_bevel + 1] = n_out[sharp] * h
        wv = wpts[idx]
    else:
        off, wv = mvec, wpts
    if closed:
        # Close the loop by repeating the first vertex pair.
        off = np.vstack([off, off[:1]])
        wv = np.vstack([wv, wv[:1]])
    k = len(off)
    out = np.empty((2 * k, STRIP_FLOATS), np.float32)   # values rounded once, as by astype
    out[0::2, 0:2] = wv
    out[1::2, 0:2] = wv
    # The two sides: off + cap and cap - off, the cap zero but at the ends of
    # an open strip (x + 0.0 and 0.0 - x, as written, so zeros keep their sign).
    np.add(off, 0.0, out=out[0::2, 2:4])
    np.subtract(0.0, off, out=out[1::2, 2:4])
    if not closed:
        # Square caps: push both end vertices out along the segment direction.
        for v, cap in ((0, -d[0] * (width_px / 2.0)), (k - 1, d[-1] * (width_px / 2.0))):
            out[2 * v, 2:4] = off[v] + cap
            out[2 * v + 1, 2:4] = cap - off[v]
    out[0::2, 4] = 1.0
    out[1::2, 4] = -1.0
    if not return_starts:
        return out
    starts = None
    if not dropped and not closed:
        starts = np.empty(len(reps) + 1, dtype=np.int64)
        starts[0] = 0
        np.cumsum(reps, out=starts[1:])
        starts[1:] *= 2
    return out, starts


def nice_step(min_world: float) -> float:
    """The smallest of 1, 2, 5 x 10^k that is >= ``min_world`` (> 0)."""
    if not (min_world > 0 and math.isfinite(min_world)):
        return 1.0
    e = math.floor(math.log10(min_world))
    for m in (1.0, 2.0, 5.0, 10.0):
        s = m * 10.0**e
        if s >= min_world * (1 - 1e-12):
            return s
    return 10.0 ** (e + 1)


def bounds_of(points: np.ndarray) -> tuple[float, float, float, float] | None:
    """``(xmin, ymin, xmax, ymax)`` of the finite rows of ``(N, 2)`` points, or None."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    p = p[np.isfinite(p).all(axis=1)]
    if len(p) == 0:
        return None
    lo, hi = p.min(axis=0), p.max(axis=0)
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


def grid_steps(scale_px: float, min_spacing_px: float = style.GRID_MIN_SPACING_PX) -> tuple[float, int]:
    """Minor grid step in world units for ``scale_px`` pixels per unit, and how
    many minor steps make a major one (so majors land on 1, 2, 5 x 10^k too)."""
    step = nice_step(min_spacing_px / scale_px)
    mant = round(step / 10.0 ** math.floor(math.log10(step) + 1e-12))
    return step, (2 if mant == 5 else 5)


Rect = tuple[int, int, int, int]
"""``(x0, y0, x1, y1)`` framebuffer pixels, origin bottom-left, ``x1``/``y1`` exclusive."""


def pixel_rect(view: Ortho2D, world_xy: np.ndarray, radius: float) -> Rect | None:
    """The framebuffer rectangle of pixels within ``radius`` of the world point
    ``world_xy`` as seen through ``view`` (an ``Ortho2D``), or None when the
    point is not finite on screen."""
    sx, sy = view.world_to_screen(np.asarray(world_xy, dtype=np.float64))
    if not (math.isfinite(sx) and math.isfinite(sy)):
        return None
    fy = view.height - sy
    return (math.floor(sx - radius), math.floor(fy - radius), math.ceil(sx + radius), math.ceil(fy + radius))


def merge_rects(rects: Iterable[Rect], w: int, h: int) -> list[Rect]:
    """Clip rectangles to the ``w x h`` framebuffer and merge overlapping ones."""
    out = []
    for x0, y0, x1, y1 in rects:
        r = [max(0, x0), max(0, y0), min(w, x1), min(h, y1)]
        if r[2] > r[0] and r[3] > r[1]:
            out.append(r)
    merged = True
    while merged:
        merged = False
        for i in range(len(out)):
            for j in range(i + 1, len(out)):
                a, b = out[i], out[j]
                if a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]:
                    out[i] = [min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3])]
                    del out[j]
                    merged = True
                    break
            if merged:
                break
    return [tuple(r) for r in out]


def topmost_per_cell(points: np.ndarray, cell: np.ndarray) -> np.ndarray:
    """Keyframe markers that land in the same ``cell``-sized square (world
    units; a couple of pixels) look identical, and the later one is drawn on
    top: keep only the last of each cell, in order.  Dense paths (thousands
    of keyframes) then cost as many sprites as there is room for on screen."""
    keys = np.floor(points / cell).astype(np.int64)
    # one int64 per cell (row-major over the occupied box): a 1-D unique is
    # several times faster than unique(axis=0)
    keys -= keys.min(axis=0)
    span = int(keys[:, 1].max()) + 1
    if (int(keys[:, 0].max()) + 1) * span < 2**62:
        flat = keys[:, 0] * span + keys[:, 1]
        _, first_from_end = np.unique(flat[::-1], return_index=True)
    else:
        _, first_from_end = np.unique(keys[::-1], axis=0, return_index=True)
    keep = np.sort(len(points) - 1 - first_from_end)
    return points[keep]


def touched_segments(moved: np.ndarray, n_segments: int) -> np.ndarray:
    """Sorted segments (of ``n_segments``) that use any of the ``moved``
    control points: segment ``k`` uses points ``k .. k+3``."""
    segs = np.unique((moved[:, None] - np.arange(4)[None, :]).ravel())
    return segs[(segs >= 0) & (segs < n_segments)]
