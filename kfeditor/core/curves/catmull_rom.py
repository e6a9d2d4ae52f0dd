"""Catmull-Rom segments as cubic polynomials: pure array functions.

Every function here takes and returns numpy arrays and never mutates its
input.  The classes in :mod:`kfeditor.core.curves.path` and
:mod:`kfeditor.core.timing.speed` are thin, validating wrappers over these.

A segment is stored in the power basis: ``C[k] = (a, b, c, d)``, each a
2-vector, with ``p(u) = a + b u + c u^2 + d u^3`` for ``u`` in ``[0, 1]``.

Lengths of 2-vectors (chords, speeds) are computed with :func:`norms`
(``hypot``), never ``sqrt(dx*dx + dy*dy)``: the squares underflow to 0 for
components below about ``1e-154`` (and lose all precision in the subnormal
range), so a keyframe ``1e-170`` from its neighbour would otherwise look
coincident with it.

Coincident control points (the convention, for every ``alpha``)
----------------------------------------------------------------
With ``alpha = 0`` (uniform) the knot spacing does not depend on the points
and a coincident pair needs no special case.  With ``alpha > 0`` a zero
chord ``P[k] == P[k+1]`` gives a zero knot interval; every term
``(P[k+1] - P[k]) / |P[k+1] - P[k]|^alpha`` of the tangent formula is then
taken as **0**, and nothing else changes.  So at a doubled keyframe the
spline's tangent is zero (the curve stops there for an instant), a zero
chord between keyframes is a segment of length 0, and evaluation stays
finite.

Is that the limit as a point moves onto its neighbour?  The dropped term has
size ``|chord|^(1 - alpha)``:

* for ``0 <= alpha < 1`` it tends to 0, so positions, lengths and
  everything derived from them are *continuous* in the control points: the
  value at coincidence is the limit from every direction of approach;
* for ``alpha = 1`` (chordal) it is a unit vector pointing along the
  approach, so there is **no** limit: a point arriving from ``+x``, ``+y``
  or ``-x`` gives three different curves, and the value at coincidence
  (this convention) is a fourth.  The convention is the one choice that
  favours no direction.  A chord that is tiny but not zero (``1e-170``, or
  even subnormal) is *not* coincident and keeps its unit term.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def _safe_div(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    """``num / den[..., None]`` with 0 wherever ``den == 0``.

    A zero knot interval only happens for coincident control points with
    ``alpha > 0``.  The term is then 0 by convention (see the module
    docstring): its magnitude is ``|chord|^(1 - alpha)``, so 0 is its limit
    for ``alpha < 1``; for ``alpha = 1`` it has no limit (a unit vector
    along the direction of approach) and 0 is the direction-free choice.
    """
    den = den[..., None]
    out = np.zeros(np.broadcast_shapes(num.shape, den.shape))
    np.divide(num, den, out=out, where=den != 0)
    return out


_SQUARES_SAFE = (1e-290, 1e290)
"""Where ``x*x + y*y`` lies in this range its square root is as exact as
``hypot`` (no subnormal or overflowing squares)."""


def norm_xy(x: ArrayLike, y: ArrayLike) -> np.ndarray:
    """``sqrt(x**2 + y**2)`` elementwise without underflow or overflow.

    The plain formula (fast, and bit-for-bit what earlier versions computed)
    wherever the sum of squares is a normal float far from the ends of the
    range; ``np.hypot`` (about 2.5 times slower) only where it is not: tiny
    vectors, whose squares would underflow to 0 below about ``1e-154``, and
    exact zeros."""
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    q = x * x + y * y
    out = np.sqrt(q)
    if q.size and q.min() >= _SQUARES_SAFE[0] and q.max() <= _SQUARES_SAFE[1]:
        return out                  # the usual case, told by two reductions (a NaN fails both)
    redo = ~((q >= _SQUARES_SAFE[0]) & (q <= _SQUARES_SAFE[1]))
    if redo.any():
        if out.ndim == 0:
            return np.hypot(x, y)
        xb, yb = np.broadcast_to(x, q.shape), np.broadcast_to(y, q.shape)
        out[redo] = np.hypot(xb[redo], yb[redo])
    return out


def norms(v: ArrayLike) -> np.ndarray:
    """Euclidean lengths of the 2-vectors ``v[..., 0:2]`` (shape
    ``v.shape[:-1]``), by :func:`norm_xy` (no underflow for tiny vectors)."""
    v = np.asarray(v, dtype=np.float64)
    return norm_xy(v[..., 0], v[..., 1])


def segment_coefficients(points: ArrayLike, alpha: float = 0.0) -> np.ndarray:
    """Power-basis coefficients of every segment of a Catmull-Rom path.

    ``points``: ``(n, 2)`` control points, ``n >= 4`` for any segment to
    exist (virtual keyframes included).  ``alpha`` in ``[0, 1]``: 0 uniform,
    0.5 centripetal, 1 chordal (knot intervals ``|P[k+1]-P[k]|^alpha``).
    Returns ``(n - 3, 4, 2)`` float64; segment ``k`` runs from ``P[k+1]``
    (``u = 0``) to ``P[k+2]`` (``u = 1``) and equals the Barry-Goldman
    non-uniform Catmull-Rom curve reparametrized to ``[0, 1]``.
    """
    P = np.asarray(points, dtype=np.float64)
    if len(P) < 4:
        return np.zeros((0, 4, 2))
    return _coefficients(P[:-3], P[1:-2], P[2:-1], P[3:], alpha)


def window_coefficients(points: ArrayLike, segments: ArrayLike, alpha: float = 0.0) -> np.ndarray:
    """:func:`segment_coefficients` of the given segments only (any order,
    any spread): ``(len(segments), 4, 2)``, the same numbers bit for bit."""
    P = np.asarray(points, dtype=np.float64)
    k = np.asarray(segments, dtype=np.int64)
    return _coefficients(P[k], P[k + 1], P[k + 2], P[k + 3], alpha)


def _coefficients(P0: np.ndarray, P1: np.ndarray, P2: np.ndarray, P3: np.ndarray, alpha: float) -> np.ndarray:
    if alpha == 0.0:
        # Classic uniform Catmull-Rom: tangents (P2 - P0) / 2 and (P3 - P1) / 2.
        M1 = (P2 - P0) * 0.5
        M2 = (P3 - P1) * 0.5
    else:
        d0, d1, d2 = (norms(b - a) ** float(alpha) for a, b in ((P0, P1), (P1, P2), (P2, P3)))
        m1 = _safe_div(P1 - P0, d0) - _safe_div(P2 - P0, d0 + d1) + _safe_div(P2 - P1, d1)
        m2 = _safe_div(P2 - P1, d1) - _safe_div(P3 - P1, d1 + d2) + _safe_div(P3 - P2, d2)
        # Tangents with respect to u in [0, 1] (the knot span of this segment is d1).
        M1 = m1 * d1[:, None]
        M2 = m2 * d1[:, None]
    C = np.empty((len(P1), 4, 2))
    C[:, 0] = P1
    C[:, 1] = M1
    C[:, 2] = 3.0 * (P2 - P1) - 2.0 * M1 - M2
    C[:, 3] = 2.0 * (P1 - P2) + M1 + M2
    return C


def evaluate(C: np.ndarray, u: ArrayLike) -> np.ndarray:
    """Positions: ``C`` is ``(N, 4, 2)`` (one segment per query) or ``(4, 2)``;
    ``u`` is ``(N,)``.  Returns ``(N, 2)``."""
    u = np.asarray(u, dtype=np.float64)[..., None]
    return ((C[..., 3, :] * u + C[..., 2, :]) * u + C[..., 1, :]) * u + C[..., 0, :]


def evaluate_segments(C: np.ndarray, k: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``evaluate(C[k], u)`` bit for bit (the same Horner steps), for many
    queries on ``C`` ``(S, 4, 2)``: each coefficient is taken as a column
    instead of gathering a ``(N, 4, 2)`` block, about twice as fast."""
    k = np.asarray(k, dtype=np.int64)
    u = np.asarray(u, dtype=np.float64)
    out = np.empty(u.shape + (2,))
    for j in range(2):
        c0, c1, c2, c3 = (np.ascontiguousarray(C[:, i, j]) for i in range(4))
        r = np.take(c3, k)
        r *= u
        r += np.take(c2, k)
        r *= u
        r += np.take(c1, k)
        r *= u
        r += np.take(c0, k)
        out[..., j] = r
    return out


def derivative(C: np.ndarray, u: ArrayLike) -> np.ndarray:
    """``dp/du``, same shapes as :func:`evaluate`."""
    u = np.asarray(u, dtype=np.float64)[..., None]
    return (3.0 * C[..., 3, :] * u + 2.0 * C[..., 2, :]) * u + C[..., 1, :]


TOTAL_CAP = 1_000_000
"""At most this many line segments for a whole curve, whatever the zoom."""


def subdivision_counts(points: ArrayLike, px_per_unit: float, cap: int = 512, total_cap: int = TOTAL_CAP) -> np.ndarray:
    """Line segments to draw each path segment with (the original design's
    rule): ``(|K0K1| + 4 |K1K2| + |K2K3|) / 6`` measured in screen pixels.

    The neighbour terms matter because a short segment between far
    neighbours can loop out and needs more lines than its own chord says.
    Each count is at least 1 and at most ``cap`` so a huge zoom cannot
    allocate millions of vertices; if the counts still add up to more than
    ``total_cap`` (many segments at a huge zoom) they are scaled down
    proportionally.  Returns ``(n - 3,)`` int64.
    """
    P = np.asarray(points, dtype=np.float64)
    if len(P) < 4:
        return np.zeros(0, dtype=np.int64)
    ch = norms(np.diff(P, axis=0)) * float(px_per_unit)
    est = (ch[:-2] + 4.0 * ch[1:-1] + ch[2:]) / 6.0
    est = np.nan_to_num(est, nan=1.0, posinf=float(cap))
    counts = np.clip(np.ceil(est), 1, cap)
    total = counts.sum()
    if total > total_cap:
        counts = np.maximum(np.floor(counts * (total_cap / total)), 1)
    return counts.astype(np.int64)


def polyline(C: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Concatenated polyline through all segments: segment ``k`` is sampled
    at ``counts[k] + 1`` uniform ``u`` (shared end points written once).
    Returns ``(sum(counts) + 1, 2)``, or ``(0, 2)`` with no segment."""
    S = len(C)
    if S == 0:
        return np.zeros((0, 2))
    counts = np.asarray(counts, dtype=np.int64)
    seg = np.repeat(np.arange(S), counts)
    starts = np.cumsum(counts) - counts
    u = (np.arange(int(counts.sum())) - np.repeat(starts, counts)) / np.repeat(counts, counts)
    pts = evaluate(C[seg], u)
    end = evaluate(C[-1], np.array([1.0]))
    return np.concatenate([pts, end])


#: below this many pixels a visible piece of curve is drawn as one line
VISIBLE_PIECE_PX = 3.0
#: at most this many pieces a visible piece is split into per refinement step
_SPLIT = 16


def needs_window(points: ArrayLike, scale: ArrayLike, cap: int = 512, budget: int = 20_000) -> bool:
    """Whether drawing every segment whole at ``scale`` (pixels per unit
    along x and y) would cost more than what is on screen: some segment
    longer than ``cap`` lines of :data:`VISIBLE_PIECE_PX`, or more than
    ``budget`` such lines in all, by the original design's length estimate
    ``(|K0K1| + 4 |K1K2| + |K2K3|) / 6`` of each segment in pixels
    (``points``: the ``(n, 2)`` control points).  Then
    :func:`visible_polyline` draws what is in view instead."""
    P = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(P) < 4:
        return False
    ch = norms(np.diff(P, axis=0) * np.asarray(scale, dtype=np.float64))
    est = np.nan_to_num((ch[:-2] + 4.0 * ch[1:-1] + ch[2:]) / 6.0, nan=0.0, posinf=np.inf)
    return bool(est.max() > cap * VISIBLE_PIECE_PX or est.sum() > budget * VISIBLE_PIECE_PX)


def _bezier_points(C: np.ndarray) -> np.ndarray:
    """``(S, 4, 2)`` Bezier control points of power-basis segments ``C``."""
    a, b, c, d = C[:, 0], C[:, 1], C[:, 2], C[:, 3]
    return np.stack([a, a + b / 3.0, a + (2.0 * b + c) / 3.0, a + b + c + d], axis=1)


def visible_polyline(C: np.ndarray, scale: ArrayLike, window: tuple[float, float, float, float],
                     piece_px: float = VISIBLE_PIECE_PX, max_points: int = 2_000_000) -> np.ndarray:
    """A drawing polyline whose cost follows what is in ``window`` (world
    ``xmin, ymin, xmax, ymax``), not the zoom: ``(M, 2)`` world points
    through every segment's ends in order.

    A segment whose Bezier hull misses the window is one chord (the chord
    lies in the hull, so it misses the window too).  A piece ``[u0, u1]`` of
    a segment that may reach into the window (the bounding box of its chord
    grown by the chord's distance bound ``(u1 - u0)^2 / 8 * max |p''|``)
    is split into ``_SPLIT`` pieces until each is at most ``piece_px``
    pixels long (``scale``: pixels per unit along x and y); pieces outside
    stay single chords.  So inside the window the polyline is within about
    ``piece_px^2 * curvature`` of the curve, and the number of points is
    about the segments plus the window's visible curve length over
    ``piece_px``.  ``max_points`` stops the refinement (a curve crossing the
    window hundreds of thousands of times)."""
    C = np.asarray(C, dtype=np.float64)
    S = len(C)
    if S == 0:
        return np.zeros((0, 2))
    s = np.asarray(scale, dtype=np.float64)
    x0, y0, x1, y1 = (float(v) for v in window)
    lo_w, hi_w = np.array([x0, y0]), np.array([x1, y1])
    B = _bezier_points(C)
    hit = np.all((B.max(axis=1) >= lo_w) & (B.min(axis=1) <= hi_w), axis=1)
    # |p''(u)| <= |2c| + |6d| on [0, 1], per axis (world units)
    acc = np.abs(2.0 * C[:, 2]) + np.abs(6.0 * C[:, 3])
    # pieces: (segment, u0, u1); every segment starts as one piece
    seg = np.arange(S)
    u0, u1 = np.zeros(S), np.ones(S)
    done_seg, done_u = [seg[~hit]], [u0[~hit]]
    seg, u0, u1 = seg[hit], u0[hit], u1[hit]
    total = S
    while len(seg):
        a = evaluate_segments(C, seg, u0)
        b = evaluate_segments(C, seg, u1)
        du = u1 - u0
        grow = acc[seg] * (du * du / 8.0)[:, None]
        inside = np.all((np.maximum(a, b) + grow >= lo_w) & (np.minimum(a, b) - grow <= hi_w), axis=1)
        px = norms((b - a) * s) + norms(grow * s)
        split = inside & (px > piece_px)
        n = np.where(split, np.minimum(np.ceil(px / piece_px), _SPLIT), 1).astype(np.int64)
        if total + int(n.sum()) - len(n) > max_points:
            split[:] = False
        done_seg.append(seg[~split])
        done_u.append(u0[~split])
        seg, u0, u1, du, n = seg[split], u0[split], u1[split], du[split], n[split]
        total += int(n.sum()) - len(n)
        first = np.cumsum(n) - n
        j = np.arange(int(n.sum())) - np.repeat(first, n)
        step = np.repeat(du / n, n)
        last = j == np.repeat(n, n) - 1
        ends = np.repeat(u1, n)
        seg = np.repeat(seg, n)
        u0 = np.repeat(u0, n) + j * step
        u1 = np.where(last, ends, u0 + step)
    ks = np.concatenate(done_seg)
    us = np.concatenate(done_u)
    order = np.lexsort((us, ks))
    pts = evaluate_segments(C, ks[order], us[order])
    end = evaluate(C[-1], np.array([1.0]))
    return np.concatenate([pts, end])
