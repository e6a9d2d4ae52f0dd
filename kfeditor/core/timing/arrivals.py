"""When the object reaches each keyframe, and how fast it moves (docs/mathematics.md,
"Keyframe times" and "Velocity"): pure functions of a path and a speed curve.

Keyframe ``P[i]`` lies at normalized arc length ``d_i``; its arrival time
``t_i`` solves ``distance(t) == d_i`` on the speed curve.  Velocity is
``path_length * distance'(t) * fps / (frames - 1)`` with
``distance'(t) = y'(u) / x'(u)`` on the segment holding ``t``.

Both work on the exact speed curve (uniform Catmull-Rom through the float
control points):

* ``y_k(u) = d`` is solved per query with Newton steps from a table guess,
  the residual taken about the nearer knot of the segment (where ``y`` is a
  control point's distance exactly), and a safeguarded Newton/bisection for
  the few queries that did not converge.
* ``distance'`` is a float ratio where the time slope is clearly positive,
  and exact (rational arithmetic on the control points) where it is small,
  with the limit from inside the segment (L'Hopital) where both derivatives
  vanish.
"""
from __future__ import annotations

import math
from fractions import Fraction
from typing import TYPE_CHECKING, Iterable

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.curves.chunks import for_each_chunk
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.core.timing.speed_solve import bracketed_newton
from kfeditor.core.timing.speed_validity import _power_coefficients

if TYPE_CHECKING:
    from kfeditor.core.timing.pins import Pin

_TABLE = 64            # forward samples of y per segment, for the first guess
_NEWTON = 2            # unguarded Newton steps before the convergence check
_RESIDUAL = 2.0 ** -50  # accepted |y(u) - d|, relative to the segment's coefficient size
_SLACK = 2.0 ** -40    # a root this far outside [0, 1] is rounding, not another root
_SLOW_SLOPE = 1e-3     # x'(u) / (segment duration) below this: exact velocity


# -- keyframe distances ----------------------------------------------------------------


def keyframe_distances(path: MotionPath) -> np.ndarray:
    """Normalized arc length ``d_i`` of every interpolated keyframe
    ``P[1..n-2]``: ``(K,)`` float64, ``K = n - 2``, non-decreasing in
    ``[0, 1]``.

    The first is exactly 0 and the last exactly 1; on a path of length 0
    (one keyframe, or all of them coincident) every ``d_i`` is 0; an empty
    path gives ``(0,)``.  Accuracy: that of the arc table's segment lengths
    (about ``1e-10`` of the path length, see :mod:`kfeditor.core.curves.arclength`).
    """
    K = path.n_keyframes
    table = path.arc_table
    if K == 0:
        return np.zeros(0)
    if table is None or not table.length > 0.0:
        return np.zeros(K)
    # Ratios in the table's own units (it may measure a tiny path scaled up);
    # cumulative[-1] is length itself, so the last ratio is exactly 1.
    d = table.cumulative / table.length
    np.clip(d, 0.0, 1.0, out=d)
    d[0] = 0.0
    d[-1] = 1.0
    return d


# -- knot-centred coefficients ---------------------------------------------------------


def _knot_taylor(q: np.ndarray) -> np.ndarray:
    """Taylor coefficients of one coordinate of every segment about both of
    its knots: row ``2k + s`` holds ``(v, b, c, e)`` with
    ``q_k(s + w) = v + b w + c w^2 + e w^3`` (``s = 0``: about ``u = 0``,
    ``s = 1``: about ``u = 1``).  ``v`` is the control point itself and
    ``b`` the Catmull-Rom tangent, so both are exact: a slope that vanishes
    at a knot is exactly 0 here.  ``q``: ``(m,)`` control values.
    Returns ``(4, 2 (m - 3))`` (contiguous rows for cheap gathers)."""
    p0, p1, p2, p3 = q[:-3], q[1:-2], q[2:-1], q[3:]
    m1 = (p2 - p0) * 0.5
    m2 = (p3 - p1) * 0.5
    e = 2.0 * (p1 - p2) + m1 + m2
    out = np.empty((4, 2 * len(p1)))
    out[0, 0::2], out[1, 0::2], out[2, 0::2], out[3, 0::2] = p1, m1, 3.0 * (p2 - p1) - 2.0 * m1 - m2, e
    out[0, 1::2], out[1, 1::2], out[2, 1::2], out[3, 1::2] = p2, m2, 3.0 * (p1 - p2) + m1 + 2.0 * m2, e
    return out


def _horner(coef, w):
    """``v + b w + c w^2 + e w^3`` and its derivative ``b + 2 c w + 3 e w^2``."""
    v, b, c, e = coef
    return v + w * (b + w * (c + e * w)), b + w * (2.0 * c + 3.0 * e * w)


# -- arrival times ---------------------------------------------------------------------


def arrival_times(speed: SpeedCurve, d: ArrayLike) -> np.ndarray:
    """Normalized time at which the speed curve reaches each normalized
    distance: ``(N,)`` distances in ``[0, 1]`` (any order; clipped, NaN gives
    NaN) -> ``(N,)`` times ``t`` with ``distance(t) == d``.

    ``d == 0`` gives exactly 0, ``d == 1`` exactly 1, and a distance equal to
    a control point's gives that point's time exactly.  Accuracy: the
    residual ``|y(u) - d|`` is at the rounding level (about ``1e-15``), so
    ``|distance(t) - d| <= 1e-12`` wherever ``distance'(t)`` is below about
    ``1e3`` (beyond that, where the curve is nearly vertical, rounding ``t``
    to a float moves the distance by ``distance' * ulp(t)``: ``t`` is then
    still within a few ulps of the exact time), and ``t`` is within
    ``1e-11`` of the exact time wherever ``distance'(t) >= 1e-3``.
    Distance strictly increases with time on a valid curve, so each answer
    is unique.  Cost: O(1) numpy passes per query (a table search, two Newton
    steps), a careful solve only for the rare ones that did not converge.
    """
    d = np.atleast_1d(np.asarray(d, dtype=np.float64)).ravel()
    nan = np.isnan(d)
    if nan.any():
        d = np.where(nan, 0.0, d)
    d = np.clip(d, 0.0, 1.0)
    S = np.asarray(speed.points)
    G = _TABLE
    ty = _knot_taylor(np.ascontiguousarray(S[:, 1]))
    tx = _knot_taylor(np.ascontiguousarray(S[:, 0]))
    yg = _node_values(ty, G)
    np.maximum.accumulate(yg, out=yg)       # rounding must not break the order
    g = _interval_of(yg, d)
    # Taylor coefficients of y (residual form) and x at once, about the
    # interval's end nearer to the segment's nearer knot: an interval next
    # to a knot is expanded about the knot itself.
    j = g % G
    j += j >= G // 2                            # the expansion node, 0 .. G
    v, b, c, e, xv, xb, xc, xe = _node_taylor(ty, tx, G, g // G * (G + 1) + j)
    node = j * (1.0 / G)
    v -= d                                      # y(node + w) - d = v + w (b + w (c + e w))
    with np.errstate(divide="ignore", invalid="ignore"):
        # First guess: the root of the quadratic part, in its stable form
        # (exact where y' vanishes at the node, as at an ease); then Newton.
        w = -2.0 * v / (b + np.sqrt(np.maximum(b * b - 4.0 * c * v, 0.0)))
        b2, e3 = 2.0 * c, 3.0 * e
        for _ in range(_NEWTON):
            f = ((e * w + c) * w + b) * w + v
            f /= (e3 * w + b2) * w + b
            w -= f
    f = ((e * w + c) * w + b) * w + v
    tol = (np.abs(b) + np.abs(c) + np.abs(e) + 1.0) * _RESIDUAL
    t = ((xe * w + xc) * w + xb) * w + xv
    # Accepted: a residual at the rounding level, and the root inside the
    # segment (the cubic may have others outside it; inside, y increases,
    # so a root there is the one).  The rest (a guess that divided by a
    # vanishing slope, slow convergence where the slope is small) get more
    # care; the ends are exact below and need none.
    u = node + w
    ok = (np.abs(f) <= tol) & (u >= -_SLACK) & (u <= 1.0 + _SLACK)
    bad = np.flatnonzero(~ok & (d > 0.0) & (d < 1.0))
    if len(bad):
        # Most of these are slow only because the slope is small: a few more
        # Newton steps on them alone.
        cb = (v[bad], b[bad], c[bad], e[bad])
        wb = w[bad]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for _ in range(4):
                fb, fpb = _horner(cb, wb)
                wb = wb - fb / fpb
            fb, _ = _horner(cb, wb)
        ub = node[bad] + wb
        done = (np.abs(fb) <= tol[bad]) & (ub >= -_SLACK) & (ub <= 1.0 + _SLACK)
        good = bad[done]
        t[good], _ = _horner((xv[good], xb[good], xc[good], xe[good]), wb[done])
        bad = bad[~done]
    if len(bad):
        k = g[bad] // G
        ub = _solve_safeguarded(ty, k, d[bad], np.full(len(bad), 0.5))
        sb = (ub >= 0.5).astype(np.int64)
        t[bad], _ = _horner(tx.take(2 * k + sb, axis=1), ub - sb)
    np.clip(t, 0.0, 1.0, out=t)
    t[d <= 0.0] = 0.0
    t[d >= 1.0] = 1.0
    if nan.any():
        t[nan] = np.nan
    return t


_NODE_BLOCK = 2048     # segments whose node values are computed at once (bounded temporaries)


def _node_values(ty: np.ndarray, G: int) -> np.ndarray:
    """``y`` at the first ``G`` nodes of every segment, then 1.0: the
    ``(K G + 1,)`` table the queries are located in (row 0 of
    :func:`_node_taylor` at those columns, the same values bit for bit),
    in blocks of segments: 8 bytes a node, whatever the temporaries."""
    K = ty.shape[1] // 2
    out = np.empty(K * G + 1)
    for lo in range(0, K, _NODE_BLOCK):
        hi = min(lo + _NODE_BLOCK, K)
        cols = (np.arange(lo, hi)[:, None] * (G + 1) + np.arange(G)).ravel()
        out[lo * G:hi * G] = _node_taylor(ty, None, G, cols, rows=1)[0]
    out[-1] = 1.0
    return out


def _node_taylor(ty: np.ndarray, tx: np.ndarray | None, G: int, cols: np.ndarray | None = None,
                 rows: int = 8) -> np.ndarray:
    """Taylor coefficients of y and x about the ``G + 1`` equally spaced
    nodes ``u = j / G`` of every segment, shifted from the nearer knot's
    expansion (so a knot node keeps its exact value and slope):
    ``(8, K (G + 1))``, rows ``v, b, c, e`` of y then of x, column
    ``k (G + 1) + j``; only the columns ``cols`` when given (the few an
    arrival-time query needs: memory per query, not per speed point), only
    the first ``rows`` rows."""
    K = ty.shape[1] // 2
    ug = np.arange(G + 1) / G
    side = (ug >= 0.5).astype(np.int64)
    if cols is None:
        rows_of = (2 * np.arange(K)[:, None] + side).ravel()
        w = np.tile(ug - side, K)
    else:
        kk, jj = np.divmod(np.asarray(cols, dtype=np.int64), G + 1)
        rows_of = 2 * kk + side[jj]
        w = (ug - side)[jj]
    out = np.empty((rows, len(w)))
    if rows < 8:
        v, b, c, e = ty.take(rows_of, axis=1)
        out[0] = v + w * (b + w * (c + e * w))
        return out
    for base, tay in ((0, ty), (4, tx)):
        v, b, c, e = tay.take(rows_of, axis=1)
        out[base] = v + w * (b + w * (c + e * w))
        out[base + 1] = b + w * (2.0 * c + 3.0 * e * w)
        out[base + 2] = c + 3.0 * e * w
        out[base + 3] = e
    return out


def _interval_of(y: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Index ``g`` in ``[0, len(y) - 2]`` with ``y[g] <= d < y[g + 1]`` (the
    last interval for ``d >= y[-1]``), for a non-decreasing ``y`` with
    ``y[0] <= d``.  Sorted queries (keyframe distances) search the few
    table values among the queries instead of the other way round."""
    M = len(y)
    if len(d) > 4 * M and bool(np.all(d[1:] >= d[:-1])):
        c = np.searchsorted(d, y[1:-1], "left")     # queries below each inner node
        return np.cumsum(np.bincount(c, minlength=len(d) + 1)[:len(d)])
    return np.clip(np.searchsorted(y, d, "right") - 1, 0, M - 2)


def _solve_safeguarded(taylor: np.ndarray, k: np.ndarray, target: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Solve ``q_k(u) = target`` on ``[0, 1]`` for a non-decreasing cubic
    ``q_k`` (coefficients from :func:`_knot_taylor`): Newton kept inside a
    bisection bracket (:func:`kfeditor.core.timing.speed_solve.bracketed_newton`),
    the residual about the nearer knot.  Any start ``u``."""
    c0 = taylor[:, 2 * k]
    c1 = taylor[:, 2 * k + 1]

    def residual(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        near0 = u < 0.5
        coef = np.where(near0, c0, c1)
        coef[0] -= target
        return _horner(coef, np.where(near0, u, u - 1.0))

    return bracketed_newton(residual, u)


def keyframe_times(path: MotionPath, speed: SpeedCurve, pins: Iterable[Pin] = ()) -> np.ndarray:
    """Arrival time of every interpolated keyframe, in order: ``(K,)``
    normalized times (docs/mathematics.md, "Keyframe times").  The first keyframe
    arrives at exactly 0 and the last at exactly 1; on a path of length 0
    every keyframe arrives at 0; an empty path gives ``(0,)``.  Accuracy as
    :func:`arrival_times`.

    A keyframe pinned by one of ``pins`` (:class:`~kfeditor.core.timing.pins.Pin`,
    control-point indices) arrives at its pinned point's time exactly: the
    solve is not asked, because the pinned distance it would be asked about
    (healed from the segment lengths, or kept within
    :data:`~kfeditor.core.timing.pins.HEAL_TOLERANCE` on load) and the arc table's
    ``d_i`` may differ in the last bits, and so would the solved time."""
    d = keyframe_distances(path)
    if len(d) == 0 or not d[-1] > 0.0:
        return np.zeros(len(d))
    t = arrival_times(speed, d)
    S = np.asarray(speed.points)
    at = [(p.keyframe - 1, S[p.point, 0]) for p in pins if 1 <= p.keyframe <= len(d) and 0 <= p.point < len(S)]
    if not at:
        return t
    # Pinned times exactly; a keyframe at a pinned one's distance (a
    # zero-length stretch beside it) arrives with it, and no other keyframe
    # crosses a pinned one by a rounding step: the list stays non-decreasing.
    k, tk = np.array([a[0] for a in at]), np.array([a[1] for a in at])
    floor = np.full(len(t), -np.inf)
    ceil = np.full(len(t), np.inf)
    floor[k] = tk
    ceil[k] = tk
    np.maximum.accumulate(floor, out=floor)
    ceil = np.minimum.accumulate(ceil[::-1])[::-1]
    np.clip(t, floor, ceil, out=t)
    lo = np.searchsorted(d, d[k], "left")
    hi = np.searchsorted(d, d[k], "right")
    for a, b, v in zip(lo.tolist(), hi.tolist(), tk.tolist()):
        t[a:b] = v
    return t


# -- velocity --------------------------------------------------------------------------


def velocity(path_length: float, speed: SpeedCurve, times: ArrayLike, frames: int, fps: float,
             located: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """Speed of the object in scene units per second at each normalized time:
    ``(N,)`` times (clipped to [0, 1]; NaN gives NaN) -> ``(N,)``
    ``path_length * distance'(t) * fps / (frames - 1)`` (docs/mathematics.md, "Velocity").

    ``distance'(t) = y'(u) / x'(u)`` at the ``(k, u)`` that
    :meth:`SpeedCurve.locate` gives for ``t`` (the segment that
    :meth:`SpeedCurve.distance_at` uses).  Where ``x'(u) == 0 < y'(u)`` the
    result is ``+inf`` (the trace writes ``null``); where both vanish it is
    the limit from inside the segment: the ratio of the lowest-order
    non-vanishing Taylor coefficients of ``y'`` and ``x'`` at ``u``
    (``y''/x''``, else ``y'''/x'''``; ``+inf`` when ``y'`` vanishes to a
    lower order than ``x'``, 0 when to a higher one).

    Which side of a knot: both derivatives vanish at once only at ``t == 0``
    and ``t == 1`` (a zero tangent at an interior knot would need its two
    neighbours at the same time, which a curve increasing in time cannot
    have), so the limit there is the one inside the curve.  At an interior
    knot ``x' > 0`` and the curve is C1, so both sides give the same slope;
    the value is taken on the segment starting there.

    Where ``x'(u)`` is at least ``1e-3`` of the segment's duration the ratio
    is a float one (relative error about ``1e-13``); elsewhere (a time
    slope that vanishes at a knot or touches 0 inside a segment) it is
    computed in exact rational arithmetic at ``u``, after checking whether a
    neighbouring float of ``u`` solves ``x(u) == t`` exactly.  A path of
    length 0 gives 0.  ``frames >= 2`` (an integer) and ``fps > 0``.
    ``located``: ``speed.locate(times)`` when the caller has it already
    (:meth:`SpeedCurve.distance_and_locate`), saving the solve.
    """
    if isinstance(frames, bool) or not isinstance(frames, (int, np.integer)) or frames < 2:
        raise ValueError(f"frames must be an integer >= 2, not {frames!r}")
    fps = float(fps)
    if not (math.isfinite(fps) and fps > 0.0):
        raise ValueError(f"fps must be a positive number, not {fps!r}")
    path_length = float(path_length)
    if not (math.isfinite(path_length) and path_length >= 0.0):
        raise ValueError(f"path_length must be a finite number >= 0, not {path_length!r}")
    t = np.clip(np.atleast_1d(np.asarray(times, dtype=np.float64)).ravel(), 0.0, 1.0)
    nan = np.isnan(t)
    if path_length == 0.0:
        return np.where(nan, np.nan, 0.0)
    S = np.asarray(speed.points)
    k, u = speed.locate(t) if located is None else located
    T = S[1:-1, 0]
    # Derivative rows (b, 2c, 3e) of x then y about both knots of each segment.
    tx = _knot_taylor(np.ascontiguousarray(S[:, 0]))
    ty = _knot_taylor(np.ascontiguousarray(S[:, 1]))
    deriv = np.stack([tx[1], 2.0 * tx[2], 3.0 * tx[3], ty[1], 2.0 * ty[2], 3.0 * ty[3]])
    min_xp = _SLOW_SLOPE * np.repeat(np.diff(T), 2)       # per row: 1e-3 of the segment's duration
    slope = np.empty(len(t))
    slow_parts = []

    def work(lo, hi):
        kk, uu = k[lo:hi], u[lo:hi]
        s = uu >= 0.5
        w = uu - s
        row = 2 * kk + s
        xb, xc, xe, yb, yc, ye = deriv.take(row, axis=1)
        xp = (xe * w + xc) * w + xb
        yp = (ye * w + yc) * w + yb
        fast = xp >= min_xp[row]          # False for NaN times too
        with np.errstate(divide="ignore", invalid="ignore"):
            slope[lo:hi] = yp / xp
        slow_parts.append(lo + np.flatnonzero(~fast))
    for_each_chunk(len(t), work)
    slow = np.concatenate(slow_parts) if slow_parts else np.zeros(0, dtype=np.int64)
    slow = slow[~nan[slow]]
    exact = {}
    for i in slow:
        seg = int(k[i])
        if seg not in exact:
            exact[seg] = tuple(_power_coefficients(*(Fraction(float(v)) for v in S[seg:seg + 4, j]))
                               for j in (0, 1))
        slope[i] = _exact_slope(*exact[seg], float(t[i]), float(u[i]))
    slope[nan] = np.nan
    return slope * (path_length * fps / (frames - 1))


def _exact_slope(cx, cy, t: float, u: float) -> float:
    """``y'(u) / x'(u)`` exactly (rounded once), or its limit from inside
    the segment where both vanish; ``cx``, ``cy``: exact power coefficients
    ``(a, b, c, d)`` of the segment.  ``u`` is first replaced by a
    neighbouring float that solves ``x(u) == t`` exactly, if one does (the
    solver may stop one ulp beside an exact root)."""
    target = Fraction(t)

    def x_at(v):
        return ((cx[3] * v + cx[2]) * v + cx[1]) * v + cx[0]
    U = Fraction(u)
    if x_at(U) != target:
        for v in (math.nextafter(u, -1.0), math.nextafter(u, 2.0)):
            if 0.0 <= v <= 1.0 and x_at(Fraction(v)) == target:
                U = Fraction(v)
                break
    # Taylor coefficients of x' and y' at U: q'(U), q''(U), q'''(U) / 2.
    def orders(c):
        return ((3 * c[3] * U + 2 * c[2]) * U + c[1], 6 * c[3] * U + 2 * c[2], 3 * c[3])
    ax, ay = orders(cx), orders(cy)
    jx = next((j for j, a in enumerate(ax) if a != 0), None)
    jy = next((j for j, a in enumerate(ay) if a != 0), None)
    if jy is None:
        return 0.0
    if jx is None or jy < jx:
        # x' vanishes to a higher order (or is identically 0, which no valid
        # curve has): y' / x' grows without bound, positive inside the segment.
        return math.inf
    if jy > jx:
        return 0.0
    return float(ay[jx] / ax[jx])
