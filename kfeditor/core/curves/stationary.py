"""Headings at a cusp (docs/mathematics.md, "Headings at a cusp"): the
points where a path's tangent vanishes, and the direction that holds there.

Where the tangent vanishes the heading is the direction of travel arriving
there (the limit from smaller arc lengths), at ``s = 0`` the limit from
larger ones.  :func:`find_stationary_points` finds those points exactly
from the cubics' derivatives (a parameter where both components of
``p'(u)`` vanish, within ``STATIONARY_REL`` of the derivative's scale) and
returns, for each, its arc-length position and that limit direction
(:meth:`ArcTable.stationary_points <kfeditor.core.curves.arclength.ArcTable.stationary_points>`
caches them).  :func:`apply_cusp_rule` gives a query within
``CUSP_WINDOW * length`` of one the stored direction, so whether rounding
puts a query (say ``0.5 * L``) a few ulps before or after the point no
longer matters: the same scene heads the same way on every CPU.
"""
from __future__ import annotations

from typing import Protocol

import numpy as np

from kfeditor.core.curves import catmull_rom as cr


class ArcTable(Protocol):
    """What this module reads of an arc-length table
    (:class:`kfeditor.core.curves.arclength.ArcTable`, which imports this module):
    the segments' power-basis coefficients ``C`` ``(S, 4, 2)``, their
    ``segment_lengths`` and ``cumulative`` lengths, the total ``length``,
    the fitted ``rows`` (their ``ua`` column) with each segment's first row
    ``seg_row_start`` and each row's start length ``row_s0``, the kept
    stationary-point screen (``screen()``) and the points themselves
    (``stationary_points()``)."""

    C: np.ndarray
    segment_lengths: np.ndarray
    cumulative: np.ndarray
    length: float
    rows: np.ndarray
    seg_row_start: np.ndarray
    row_s0: np.ndarray

    def screen(self) -> tuple: ...

    def stationary_points(self) -> tuple[np.ndarray, np.ndarray]: ...

_CHUNK = 1 << 15             # segments screened at once (bounded memory)
CUSP_WINDOW = 1e-12
"""docs/mathematics.md, "Headings at a cusp": a position within this fraction of the path length of a
stationary point counts as that point."""
STATIONARY_REL = 1e-9
"""``|p'(u)| <= STATIONARY_REL * (|a1| + 2|a2| + 3|a3|)`` counts as a vanishing
tangent.  Rounding of the coefficients leaves ~1e-15 of that scale at an exact
cusp, so exact cusps are always found; a near-cusp this close turns within an
arc of ~1e-18 of the segment's size, far inside ``CUSP_WINDOW``."""
_SAME_ROOT_U = 1e-6          # stationary candidates of one segment closer than this are one point
_GL_X, _GL_W = np.polynomial.legendre.leggauss(20)


def _second_derivative(C: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``p''(u)`` of segments ``C`` ``(N, 4, 2)`` at ``u`` ``(N,)``."""
    return 2.0 * C[:, 2] + 6.0 * C[:, 3] * u[:, None]


def _limit_direction(C: np.ndarray, u: np.ndarray, scale: np.ndarray, side: float) -> np.ndarray:
    """Direction of travel on segments ``C`` ``(N, 4, 2)`` as ``u`` tends to
    ``u`` from below (``side = -1``) or above (``+1``): ``p'(u)`` where it
    does not vanish, else the first non-vanishing term of the Taylor
    expansion ``p'(u + h) = p'(u) + p''(u) h + 3 a3 h^2`` with the sign of
    ``h``.  Bitwise the same on every CPU (only multiplications and
    additions of the coefficients)."""
    d1 = cr.derivative(C, u)
    d2 = side * _second_derivative(C, u)
    d3 = 3.0 * C[:, 3]
    small1 = np.hypot(d1[:, 0], d1[:, 1]) <= STATIONARY_REL * scale
    small2 = np.hypot(d2[:, 0], d2[:, 1]) <= STATIONARY_REL * scale
    return np.where(small1[:, None], np.where(small2[:, None], d3, d2), d1)


def _derivative_scale(C: np.ndarray) -> np.ndarray:
    """``|a1| + 2|a2| + 3|a3|``: a bound of ``|p'(u)|`` on ``[0, 1]`` per segment."""
    n = lambda v: np.hypot(v[:, 0], v[:, 1])
    return n(C[:, 1]) + 2.0 * n(C[:, 2]) + 3.0 * n(C[:, 3])


def _stationary_candidates(C: np.ndarray) -> np.ndarray:
    """``(S, 8)`` parameters where ``p'`` may vanish: both ends, and per
    component the roots and the vertex of the quadratic ``x'(u)`` (the
    vertex catches a double root that rounding turned complex).  NaN where
    a candidate does not exist."""
    S = len(C)
    cand = np.full((S, 8), np.nan)
    cand[:, 0], cand[:, 1] = 0.0, 1.0
    with np.errstate(all="ignore"):
        for comp in (0, 1):
            qa, qb, qc = 3.0 * C[:, 3, comp], 2.0 * C[:, 2, comp], C[:, 1, comp]
            disc = qb * qb - 4.0 * qa * qc
            sq = np.sqrt(np.maximum(disc, 0.0))
            q = -0.5 * (qb + np.where(qb >= 0.0, sq, -sq))    # the stable quadratic formula
            quad = qa != 0.0
            r1 = np.where(quad, q / qa, np.where(qb != 0.0, -qc / qb, np.nan))
            r2 = np.where(quad & (q != 0.0), qc / q, np.nan)
            vertex = np.where(quad, -qb / (2.0 * qa), np.nan)
            j = 2 + 3 * comp
            cand[:, j], cand[:, j + 1], cand[:, j + 2] = r1, r2, vertex
    # Just outside [0, 1] by rounding: the end itself.
    cand = np.where((cand > -1e-9) & (cand < 1e-9), 0.0, cand)
    cand = np.where((cand > 1.0 - 1e-9) & (cand < 1.0 + 1e-9), 1.0, cand)
    cand[(cand < 0.0) | (cand > 1.0)] = np.nan
    return cand


def screen_segments(C: np.ndarray, lengths: np.ndarray, segs: np.ndarray) -> tuple[np.ndarray, ...]:
    """The segments among ``segs`` (sorted) that have a stationary point:
    ``(hit_segs (H,), cand (H, 8), speed (H, 8), ok (H, 8))``, the
    candidate parameters, ``|p'|`` there and which candidates count.  Each
    segment is screened on its own, so an edit rescreens only the segments
    it touched (:meth:`ArcTable.update_screen`)."""
    segs = np.asarray(segs, dtype=np.int64)
    found = []
    for lo in range(0, len(segs), _CHUNK):
        k = segs[lo:lo + _CHUNK]
        Cc = C[k]
        scale = _derivative_scale(Cc)
        cand = _stationary_candidates(Cc)                          # (n, K)
        uu = np.nan_to_num(cand, nan=0.0)
        # p'(u), the same operations as catmull_rom.derivative
        dx = (3.0 * Cc[:, 3, 0, None] * uu + 2.0 * Cc[:, 2, 0, None]) * uu + Cc[:, 1, 0, None]
        dy = (3.0 * Cc[:, 3, 1, None] * uu + 2.0 * Cc[:, 2, 1, None]) * uu + Cc[:, 1, 1, None]
        speed = np.hypot(dx, dy)
        ok = np.isfinite(cand) & (speed <= STATIONARY_REL * scale[:, None]) & (lengths[k, None] > 0.0)
        hit = np.flatnonzero(ok.any(axis=1))
        if len(hit):
            found.append((k[hit], cand[hit], speed[hit], ok[hit]))
    if not found:
        return np.zeros(0, np.int64), np.zeros((0, 8)), np.zeros((0, 8)), np.zeros((0, 8), bool)
    return tuple(np.concatenate([f[i] for f in found]) for i in range(4))


def find_stationary_points(table: ArcTable) -> tuple[np.ndarray, np.ndarray]:
    """Stationary points of every segment of ``table`` with length, as
    ``(positions (M,), directions (M, 2))`` sorted by position (from the
    table's per-segment screen)."""
    C = table.C
    lengths = table.segment_lengths
    S = len(C)
    none = (np.zeros(0), np.zeros((0, 2)))
    if S == 0 or table.length <= 0.0:
        return none
    rows, cand, speed, ok = table.screen()
    if not len(rows):
        return none
    scale = _derivative_scale(C)
    K = cand.shape[1]
    # One point per cluster of candidates (the roots of x' and y' at a cusp
    # agree only to rounding): sorted by u, a candidate within _SAME_ROOT_U
    # of the cluster's first joins it; an end (u = 0 or 1) represents its
    # cluster, else the candidate with the smallest |p'|.
    cu = np.where(ok, cand, np.inf)
    score = np.where(ok, speed, np.inf)
    score = np.where((cu == 0.0) | (cu == 1.0), -1.0, score)
    order = np.argsort(cu, axis=1, kind="stable")
    cu = np.take_along_axis(cu, order, axis=1)
    score = np.take_along_axis(score, order, axis=1)
    keep = np.zeros(cu.shape, dtype=bool)
    first = np.full(len(rows), -np.inf)          # u of the current cluster's first member
    best = np.full(len(rows), -1)                # column of its representative
    for j in range(K):
        valid = np.isfinite(cu[:, j])
        new = valid & (cu[:, j] - first > _SAME_ROOT_U)
        join = valid & ~new
        b = np.maximum(best, 0)
        better = join & (score[:, j] < score[np.arange(len(rows)), b])
        idx = np.flatnonzero(better)
        keep[idx, best[idx]] = False
        keep[idx, j] = True
        best = np.where(better | new, j, best)
        keep[new, j] = True
        first = np.where(new, cu[:, j], first)
    r_idx, c_idx = np.nonzero(keep)
    seg = rows[r_idx]
    u = cu[r_idx, c_idx]
    pos = np.empty(len(seg))
    at0, at1 = u == 0.0, u == 1.0
    pos[at0] = table.cumulative[seg[at0]]
    pos[at1] = table.cumulative[seg[at1] + 1]
    mid = ~(at0 | at1)
    if mid.any():
        pos[mid] = _arclength_to(table, seg[mid], u[mid])
    # Arriving direction: on the segment itself below u, or for u = 0 at
    # the end of the previous segment with length; at the very start of
    # the path the leaving direction instead.
    has_len = lengths > 0.0
    last_before = np.maximum.accumulate(np.where(has_len, np.arange(S), -1))
    prev = np.where(seg > 0, last_before[np.maximum(seg - 1, 0)], -1)
    src_seg = np.where(at0, np.maximum(prev, 0), seg)
    src_u = np.where(at0, 1.0, u)
    dirs = _limit_direction(C[src_seg], src_u, scale[src_seg], -1.0)
    start = at0 & (prev < 0)
    if start.any():
        dirs[start] = _limit_direction(C[seg[start]], u[start], scale[seg[start]], +1.0)
    order = np.argsort(pos, kind="stable")
    return pos[order], dirs[order]



def apply_cusp_rule(table: ArcTable, s: np.ndarray, out: np.ndarray) -> None:
    """Replace the tangent ``out`` ``(N, 2)`` of every query ``s`` ``(N,)``
    within ``CUSP_WINDOW * table.length`` of a stationary point by that
    point's direction (in place)."""
    pos, dirs = table.stationary_points()
    if len(pos) == 0 or len(s) == 0:
        return
    win = CUSP_WINDOW * table.length
    i = np.searchsorted(pos, s)
    lo = np.clip(i - 1, 0, len(pos) - 1)
    hi = np.clip(i, 0, len(pos) - 1)
    d_lo, d_hi = np.abs(s - pos[lo]), np.abs(pos[hi] - s)
    near = np.where(d_hi < d_lo, hi, lo)
    hit = np.minimum(d_lo, d_hi) <= win
    if hit.any():
        out[hit] = dirs[near[hit]]


def _arclength_to(table: ArcTable, seg: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Arc-length positions of parameters ``u`` on segments ``seg``: the
    start of the row holding ``u`` plus a 20-point Gauss-Legendre integral
    of the speed from the row's start (rows are small where the speed
    varies, and the speed is smooth on the side before a stationary point)."""
    ua_rows = table.rows["ua"]
    lo = table.seg_row_start[seg].copy()          # ua_rows[lo] <= u (the segment's first row starts at 0)
    hi = table.seg_row_start[seg + 1].copy()      # one past the segment's last row
    while True:                                   # vectorized binary search for the last row with ua <= u
        open_ = hi - lo > 1
        if not open_.any():
            break
        mid = (lo + hi) // 2
        go = open_ & (ua_rows[np.minimum(mid, len(ua_rows) - 1)] <= u)
        lo = np.where(go, mid, lo)
        hi = np.where(open_ & ~go, mid, hi)
    ua = ua_rows[lo]
    h = u - ua
    uq = ua[:, None] + h[:, None] * (_GL_X + 1.0) / 2.0                 # (M, 20)
    k = np.repeat(seg, len(_GL_X))
    d = cr.derivative(table.C[k], uq.ravel()).reshape(len(seg), len(_GL_X), 2)
    speed = np.hypot(d[..., 0], d[..., 1])
    return table.row_s0[lo] + h / 2.0 * np.sum(speed * _GL_W, axis=1)
