"""Pure numpy geometry for the renderer (no GL; tested directly).

Wide lines: the GL core profile has no line widths above 1 px, so a polyline
becomes a triangle strip.  Every strip vertex carries its *world* position
(which moves with pan through the projection uniform only) plus an *offset in
pixels* (which depends on the view scale only).  So a strip is rebuilt when
the curve or the zoom changes, never on pan.
"""
from __future__ import annotations

import math

import numpy as np

# Strip vertex layout (float32): world x, world y, offset px x, offset px y, edge coordinate.
STRIP_FLOATS = 5


def _clean(points_px, world):
    """Drop non-finite points and points closer than 1e-4 px to the previous one."""
    ok = np.isfinite(points_px).all(axis=1) & np.isfinite(world).all(axis=1)
    points_px, world = points_px[ok], world[ok]
    if len(points_px) < 2:
        return points_px, world
    step = np.linalg.norm(np.diff(points_px, axis=0), axis=1)
    keep = np.concatenate([[True], step > 1e-4])
    return points_px[keep], world[keep]


def stroke_strip(world, scale, width_px, feather_px=1.0, miter_limit=3.0, closed=False, return_starts=False):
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
    """
    world = np.asarray(world, dtype=np.float64).reshape(-1, 2)
    scale = np.asarray(scale, dtype=np.float64).reshape(2)
    px = world * scale
    m_in = len(px)
    px, world = _clean(px, world)
    dropped = len(px) != m_in
    if closed and len(px) > 2 and np.linalg.norm(px[0] - px[-1]) > 1e-4:
        px = np.vstack([px, px[:1]])
        world = np.vstack([world, world[:1]])
    m = len(px)
    if m < 2:
        empty = np.zeros((0, STRIP_FLOATS), np.float32)
        return (empty, None) if return_starts else empty
    h = width_px / 2.0 + feather_px
    d = np.diff(px, axis=0)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    nrm = np.stack([-d[:, 1], d[:, 0]], axis=1)          # left normal per segment (pixel space, y up)

    if closed:
        n_in = np.vstack([nrm[-1:], nrm[:-1]])           # segment arriving at each vertex
        n_out = nrm
        pts = px[:-1]
        wpts = world[:-1]
    else:
        n_in = np.vstack([nrm[:1], nrm])
        n_out = np.vstack([nrm, nrm[-1:]])
        pts = px
        wpts = world
    msum = n_in + n_out
    mlen = np.linalg.norm(msum, axis=1)
    miter = msum / np.maximum(mlen, 1e-12)[:, None]
    cos_half = np.einsum("ij,ij->i", miter, n_out)      # cos of half the turn angle
    sharp = (mlen < 1e-9) | (cos_half < 1.0 / miter_limit)
    mvec = miter * (h / np.maximum(cos_half, 1e-6))[:, None]

    # Each vertex emits one strip pair (mitre) or two (bevel: incoming normal, then outgoing).
    reps = np.where(sharp, 2, 1)
    idx = np.repeat(np.arange(len(pts)), reps)
    starts = np.cumsum(reps) - reps
    off = mvec[idx].copy()
    first_of_bevel = starts[sharp]
    off[first_of_bevel] = n_in[sharp] * h
    off[first_of_bevel + 1] = n_out[sharp] * h
    wv = wpts[idx]
    cap = np.zeros_like(off)
    if not closed:
        # Square caps: push both end vertices out along the segment direction.
        cap[0] = -d[0] * (width_px / 2.0)
        cap[-1] = d[-1] * (width_px / 2.0)
    else:
        # Close the loop by repeating the first vertex pair.
        off = np.vstack([off, off[:1]])
        cap = np.vstack([cap, cap[:1]])
        wv = np.vstack([wv, wv[:1]])
    k = len(off)
    out = np.empty((2 * k, STRIP_FLOATS), np.float64)
    out[0::2, 0:2] = wv
    out[1::2, 0:2] = wv
    out[0::2, 2:4] = off + cap
    out[1::2, 2:4] = -off + cap
    out[0::2, 4] = 1.0
    out[1::2, 4] = -1.0
    if not return_starts:
        return out.astype(np.float32)
    starts = None
    if not dropped and not closed:
        starts = np.concatenate([[0], 2 * np.cumsum(reps)]).astype(np.int64)
    return out.astype(np.float32), starts


def nice_step(min_world):
    """The smallest of 1, 2, 5 x 10^k that is >= ``min_world`` (> 0)."""
    if not (min_world > 0 and math.isfinite(min_world)):
        return 1.0
    e = math.floor(math.log10(min_world))
    for m in (1.0, 2.0, 5.0, 10.0):
        s = m * 10.0**e
        if s >= min_world * (1 - 1e-12):
            return s
    return 10.0 ** (e + 1)


def bounds_of(points):
    """``(xmin, ymin, xmax, ymax)`` of the finite rows of ``(N, 2)`` points, or None."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    p = p[np.isfinite(p).all(axis=1)]
    if len(p) == 0:
        return None
    lo, hi = p.min(axis=0), p.max(axis=0)
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])
