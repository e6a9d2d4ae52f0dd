"""Arc length of Catmull-Rom paths and its inverse, to a stated accuracy.

The table
---------
Each segment is cut into *rows* (pieces ``[ua, ub]`` of its parameter).
For every row the speed ``|p'(u)|`` is sampled at 17 Chebyshev-Lobatto
nodes and integrated spectrally (its 9-node subset bounds the quadrature
error), and the position is fitted as a degree-``DEG`` polynomial of the *local arc
length* ``sigma`` in ``[0, 1]`` through Chebyshev-Lobatto nodes.  A row is
accepted only when, at test points between the nodes,

* the fitted position is within ``tol`` of the exact cubic, and
* the 17-node and 9-node integrals agree within ``tol``;

otherwise it is split in two and tried again (rows near cusps, where the
speed has a kink, get small).  With ``tol = 1e-10 * path_length`` (the
default) positions are accurate to about ``1e-10`` of the path length,
well inside the promised ``1e-6`` (docs/mathematics.md, "Accuracy").

Queries map arc length to a row through a uniform bucket grid (amortized
O(1), no binary search for almost every query), then evaluate one small
polynomial: no per-query root finding.

Headings at a cusp (docs/mathematics.md, "Headings at a cusp")
-----------------------------------------------
Where the tangent vanishes the heading is the direction of travel arriving
there (the limit from smaller arc lengths), at ``s = 0`` the limit from
larger ones.  :meth:`ArcTable.stationary_points` finds those points exactly
from the cubics' derivatives (a parameter where both components of
``p'(u)`` vanish, within ``STATIONARY_REL`` of the derivative's scale) and
stores, for each, its arc-length position and that limit direction.  A query
within ``CUSP_WINDOW * length`` of one gets the stored direction, so whether
rounding puts a query (say ``0.5 * L``) a few ulps before or after the point
no longer matters: the same scene heads the same way on every CPU.

Everything here is pure numpy.  :class:`ArcTable` keeps the rows of every
segment and can rebuild a range of segments alone (an edit touches at most
four), splicing them into the table.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core import catmull_rom as cr
from kfeditor.core.chunks import for_each_chunk

DEG = 7                      # polynomial degree of x(sigma), y(sigma) per row
_NODES = (1.0 - np.cos(np.pi * np.arange(DEG + 1) / DEG)) / 2.0         # Chebyshev-Lobatto in [0, 1]
_TESTS = (1.0 - np.cos(np.pi * (np.arange(DEG) + 0.5) / DEG)) / 2.0     # one between each pair of nodes
_NQ = 16                     # speed sampled at _NQ + 1 Chebyshev-Lobatto points per row


def _integration_matrix(n: int, targets: np.ndarray) -> np.ndarray:
    """``W`` with ``W @ f(x) ~= integral_0^target f`` for the degree-``n``
    interpolant of ``f`` at the ``n + 1`` Chebyshev-Lobatto points of [0, 1]
    (spectral integration, exact for polynomials of degree ``n``)."""
    from numpy.polynomial import chebyshev as ch
    x = -np.cos(np.pi * np.arange(n + 1) / n)         # on [-1, 1], the order of _SAMPLE_U
    V = ch.chebvander(x, n)                           # values = V @ coefs
    inv = np.linalg.inv(V)                            # coefs = inv @ values
    W = np.empty((len(targets), n + 1))
    for i in range(n + 1):
        c = ch.chebint(inv[:, i], lbnd=-1.0)          # basis i's antiderivative from -1
        W[:, i] = ch.chebval(2.0 * targets - 1.0, c) / 2.0   # d(tau) = dx / 2
    return W


_SAMPLE_U = (1.0 - np.cos(np.pi * np.arange(_NQ + 1) / _NQ)) / 2.0
_TARGETS = np.concatenate([_NODES, _TESTS])
_W_FINE_T = _integration_matrix(_NQ, _TARGETS)                  # (targets, _NQ+1)
# Every other point of the 17 is the 9-point Chebyshev-Lobatto set: a coarser
# rule for free, whose disagreement bounds the quadrature error.
_W_COARSE_T = np.zeros_like(_W_FINE_T)
_W_COARSE_T[:, ::2] = _integration_matrix(_NQ // 2, _TARGETS)
MAX_DEPTH = 36               # a row is never split below 2**-36 of its segment
DEFAULT_RELATIVE_TOL = 1e-10
_CHUNK = 1 << 15             # queries per vectorized chunk (fits the CPU cache)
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


def _fit_rows(C: np.ndarray, seg: np.ndarray, ua: np.ndarray, ub: np.ndarray):
    """Fit candidate rows.  Returns ``(length, coef, err)``: row arc length
    ``(R,)``, polynomial coefficients ``(2 * (DEG+1), R)`` in sigma (x
    coefficients then y, lowest degree first), the coefficients
    ``(DEG+1, R)`` of the segment parameter u(sigma), and the error
    estimate ``(R,)`` in scene units.

    Arc lengths come from the speed sampled at 17 Chebyshev-Lobatto points
    of the row, integrated spectrally; the 9-point rule on every other
    sample bounds the quadrature error.  The error estimate is the larger
    of that bound and the misfit against the exact cubic at a test point
    between every pair of nodes.

    Arrays are laid out point-major, ``(points, R)``, so every step is a
    contiguous vector operation over the rows.
    """
    a0, a1, a2, a3 = (np.ascontiguousarray(C[seg, j, 0]) for j in range(4))
    b0, b1, b2, b3 = (np.ascontiguousarray(C[seg, j, 1]) for j in range(4))
    w = ub - ua
    # Speed |p'(u)| at the sample points.
    u = ua + w * _SAMPLE_U[:, None]                      # (_NQ+1, R)
    vx = (3.0 * a3 * u + 2.0 * a2) * u + a1
    vy = (3.0 * b3 * u + 2.0 * b2) * u + b1
    sp = cr.norm_xy(vx, vy)  # hypot-safe: no underflow of the squares on tiny paths
    s_all = (_W_FINE_T @ sp) * w                         # arc length ua -> nodes, tests
    quad_err = np.abs(s_all - (_W_COARSE_T @ sp) * w).max(axis=0)
    n = DEG + 1
    s_nodes = s_all[:n]
    s_nodes[0] = 0.0
    length = s_nodes[-1].copy()
    safe = np.where(length > 0, length, 1.0)
    sig_nodes = s_nodes / safe
    sig_tests = s_all[n:] / safe
    # Exact positions at the nodes and tests.
    u_pts = ua + w * _TARGETS[:, None]                   # (2 DEG + 1, R)
    px = ((a3 * u_pts + a2) * u_pts + a1) * u_pts + a0
    py = ((b3 * u_pts + b2) * u_pts + b1) * u_pts + b0
    gaps = np.diff(sig_nodes, axis=0).min(axis=0)
    ok_fit = (length > 0) & (gaps > 1e-7)
    xs = np.where(ok_fit, sig_nodes, _NODES[:, None])
    coef = np.empty((2 * n, len(seg)))
    coef[:n] = _interpolate_monomial(xs, px[:n])
    coef[n:] = _interpolate_monomial(xs, py[:n])
    # u(sigma) through the same nodes: headings come from the exact cubic's
    # derivative at this u, not from the fitted polynomial's.
    ucoef = _interpolate_monomial(xs, u_pts[:n])
    bad = ~ok_fit
    if bad.any():
        ucoef[:, bad] = 0.0
        ucoef[0, bad] = ua[bad]
        ucoef[1, bad] = w[bad]
        # No length, or nodes squeezed together by a near-zero speed: the
        # straight line between the ends; the error estimate decides.
        coef[:, bad] = 0.0
        coef[0, bad] = px[0, bad]
        coef[1, bad] = px[n - 1, bad] - px[0, bad]
        coef[n, bad] = py[0, bad]
        coef[n + 1, bad] = py[n - 1, bad] - py[0, bad]
    ex = _horner(coef[:n], sig_tests) - px[n:]
    ey = _horner(coef[n:], sig_tests) - py[n:]
    err = np.maximum(cr.norm_xy(ex, ey).max(axis=0), quad_err)
    err = np.where(np.isfinite(err), err, np.inf)
    return length, coef, ucoef, err


def _horner(coef: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Evaluate ``(D+1, R)`` monomial coefficients at ``x`` ``(Q, R)``."""
    acc = np.broadcast_to(coef[-1], x.shape).copy()
    for j in range(len(coef) - 2, -1, -1):
        acc *= x
        acc += coef[j]
    return acc


def _interpolate_monomial(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Interpolating polynomials through ``(x[j, r], y[j, r])`` for all rows
    ``r`` at once: Newton divided differences, expanded to monomial
    coefficients ``(D+1, R)`` (lowest degree first).  ``x`` strictly
    increasing along axis 0."""
    n = len(x)
    if x.shape[1] <= 48:
        # Few rows (an edit's rebuild): one batched solve beats n^2 tiny
        # vector operations.
        V = x.T[:, :, None] ** np.arange(n)
        return np.linalg.solve(V, y.T[:, :, None])[:, :, 0].T
    dd = y.copy()
    for level in range(1, n):
        for i in range(n - 1, level - 1, -1):
            dd[i] -= dd[i - 1]
            dd[i] /= x[i] - x[i - level]
    # p = dd0 + (x - x0)(dd1 + (x - x1)(dd2 + ...)), expanded from the inside.
    coef = np.zeros_like(y)
    coef[0] = dd[n - 1]
    for k in range(n - 2, -1, -1):
        xk = x[k]
        for j in range(n - 1 - k, 0, -1):
            coef[j] *= -xk
            coef[j] += coef[j - 1]
        coef[0] *= -xk
        coef[0] += dd[k]
    return coef


BUILD_CHUNK = 8192
"""Segments fitted at once: the fit's work arrays (about 20 floats per
sample point and row) then stay a few tens of MB however long the path is,
instead of ~5 KB per keyframe for the whole path at once."""


def _build_in_chunks(C: np.ndarray, segments: np.ndarray, tol: float | None, rel_tol: float):
    """:func:`build_rows` for many segments, :data:`BUILD_CHUNK` at a time,
    with the tolerance and noise floor of the whole set (as one call)."""
    scale = float(np.abs(C[segments]).max())
    parts = [segments[i:i + BUILD_CHUNK] for i in range(0, len(segments), BUILD_CHUNK)]
    if tol is None:
        lengths = np.concatenate([_fit_rows(C, p, np.zeros(len(p)), np.ones(len(p)))[0] for p in parts])
        total = float(lengths.sum())
        tol = rel_tol * total if total > 0 else 0.0
    built = [build_rows(C, p, tol, rel_tol, _scale=scale)[0] for p in parts]
    rows = {k: np.concatenate([b[k] for b in built], axis=-1) for k in built[0]}
    rows["coef"] = np.ascontiguousarray(rows["coef"])
    rows["ucoef"] = np.ascontiguousarray(rows["ucoef"])
    return rows, float(tol or 0.0)


def build_rows(C: np.ndarray, segments: np.ndarray, tol: float | None, rel_tol: float = DEFAULT_RELATIVE_TOL,
               *, _scale: float | None = None) -> tuple[dict[str, np.ndarray], float]:
    """Adaptive rows for the given segments (sorted segment indices).

    ``tol``: absolute position tolerance in scene units, or None to derive
    it as ``rel_tol`` times the total length of these segments.  Returns a
    dict of row arrays sorted by (segment, ua) and the tolerance used.
    More than :data:`BUILD_CHUNK` segments are built in chunks (bounded
    memory).
    """
    segments = np.asarray(segments, dtype=np.int64)
    if len(segments) > BUILD_CHUNK:
        return _build_in_chunks(C, segments, tol, rel_tol)
    seg = segments.copy()
    ua = np.zeros(len(seg))
    ub = np.ones(len(seg))
    depth = 0
    done = {k: [] for k in ("seg", "ua", "ub", "length", "coef", "ucoef")}
    if _scale is not None:
        scale = _scale
    else:
        scale = float(np.abs(C[segments]).max()) if len(segments) else 1.0
    while len(seg):
        length, coef, ucoef, err = _fit_rows(C, seg, ua, ub)
        if tol is None:
            total = float(length.sum())
            tol = rel_tol * total if total > 0 else 0.0
        # Below this, differences are floating-point noise of the coordinates.
        floor = 64 * np.finfo(float).eps * max(scale, 1e-300)
        accept = (err <= max(tol, floor)) | (depth >= MAX_DEPTH)
        for key, arr in (("seg", seg), ("ua", ua), ("ub", ub), ("length", length)):
            done[key].append(arr[accept])
        n = DEG + 1
        # Positions as complex numbers x + iy: one gather and one multiply-add
        # per coefficient evaluates both coordinates (about 25% faster).
        done["coef"].append(coef[:n, accept] + 1j * coef[n:, accept])
        done["ucoef"].append(ucoef[:, accept])
        rej = ~accept
        if not rej.any():
            break
        # The fit error shrinks like h**(DEG+1): split a failing row into as
        # many pieces as that predicts (a power of two, at least 2) at once
        # instead of halving it level by level.
        ratio = np.where(np.isfinite(err[rej]), err[rej] / max(tol, floor), 2.0 ** (DEG + 1))
        levels = np.clip(np.ceil(np.log2(np.maximum(ratio, 2.0)) / (DEG + 1)), 1, 4).astype(np.int64)
        levels = np.minimum(levels, MAX_DEPTH - depth)
        pieces = 2 ** np.maximum(levels, 1)
        seg_r, ua_r, w_r = seg[rej], ua[rej], (ub[rej] - ua[rej]) / pieces
        idx = np.repeat(np.arange(len(seg_r)), pieces)
        j = np.arange(len(idx)) - np.repeat(np.cumsum(pieces) - pieces, pieces)
        seg = seg_r[idx]
        ua = ua_r[idx] + j * w_r[idx]
        ub = np.where(j == pieces[idx] - 1, ub[rej][idx], ua + w_r[idx])
        depth += int(levels.max()) if len(levels) else 1
    empty = {"coef": (DEG + 1, 0), "ucoef": (DEG + 1, 0)}
    rows = {k: np.concatenate(v, axis=-1) if v else np.zeros(empty.get(k, 0), dtype=complex if k == "coef" else float)
            for k, v in done.items()}
    order = np.lexsort((rows["ua"], rows["seg"]))
    rows = {k: v[..., order] for k, v in rows.items()}
    rows["coef"] = np.ascontiguousarray(rows["coef"])
    rows["ucoef"] = np.ascontiguousarray(rows["ucoef"])
    return rows, float(tol or 0.0)


class ArcTable:
    """Arc-length table of a whole path, with incremental segment rebuilds.

    ``length`` total arc length; ``segment_lengths`` ``(S,)``;
    ``cumulative`` ``(S+1,)``.  :meth:`positions` maps arc lengths to
    points, :meth:`tangents` to unit-ish tangent vectors.
    """

    def __init__(self, C: np.ndarray, rel_tol: float = DEFAULT_RELATIVE_TOL):
        self.C = C
        self.rel_tol = rel_tol
        S = len(C)
        rows, self.tol = build_rows(C, np.arange(S), None, rel_tol)
        self._set_rows(rows)

    # -- construction -------------------------------------------------------
    def _set_rows(self, rows):
        self.rows = rows
        S = len(self.C)
        counts = np.bincount(rows["seg"], minlength=S) if S else np.zeros(0, dtype=np.int64)
        self.seg_row_start = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        self.segment_lengths = np.bincount(rows["seg"], weights=rows["length"], minlength=S) if S else np.zeros(0)
        self._index()

    def _index(self):
        """Global row offsets, per-row coefficient columns and the bucket grid."""
        rows = self.rows
        self.cumulative = np.concatenate([[0.0], np.cumsum(self.segment_lengths)])
        self.length = float(self.cumulative[-1])
        R = len(rows["seg"])
        # Rows are sorted by (segment, ua), so the running sum of row lengths
        # is each row's start in global arc length.
        self.row_s0 = np.cumsum(rows["length"]) - rows["length"]
        with np.errstate(over="ignore"):
            inv = 1.0 / np.where(rows["length"] > 0, rows["length"], 1.0)
        # A row too short for a finite reciprocal (below ~5.6e-309, a subnormal
        # chord inside an ordinary path) is evaluated at its start, as a
        # zero-length row is: the error is below that length.
        self.row_inv = np.where((rows["length"] > 0) & np.isfinite(inv), inv, 0.0)
        # Coefficients (DEG+1, R) complex: every row of it is a contiguous
        # 1-D column, so per-query gathers are cheap.
        self.cc = rows["coef"]
        # Bucket grid over [0, L]: bucket b covers [b h, (b+1) h).  bucket_row[b]
        # is the row holding the bucket's start: the number of rows starting
        # at or before b h, minus one, counted with bincount (O(R + B)).
        B = max(64, 2 * R)
        self.bucket_h = self.length / B if self.length > 0 else 1.0
        self.bucket_inv = 1.0 / self.bucket_h
        self.row_next = np.append(self.row_s0[1:], np.inf) if R else np.zeros(0)
        self._row_heading = None  # built on first use (headings only)
        self._stationary = None   # (positions, directions) of cusps, built on first use
        if R:
            # Map row starts with the very formula queries use, so a query in
            # bucket b is never before row base[b] (float multiplication is
            # monotone); at most one row may start inside a bucket for the
            # single forward step in rows_for, else the bucket is crowded.
            fb = np.minimum((self.row_s0 * self.bucket_inv).astype(np.int64), B - 1)
            fb[0] = -1                              # row 0 starts every path
            inside = np.bincount(fb[1:], minlength=B)
            before = np.concatenate([[1], 1 + np.cumsum(inside)[:-1]])  # rows starting before bucket b
            self.bucket_row = before - 1
            self.bucket_crowded = inside > 1
            self.any_crowded = bool(self.bucket_crowded.any())
        else:
            self.bucket_row = np.zeros(B, dtype=np.int64)
            self.bucket_crowded = np.zeros(B, dtype=bool)
            self.any_crowded = False

    def update_segments(self, C: np.ndarray, lo: int, hi: int) -> None:
        """Rebuild rows of segments ``lo..hi-1`` only (same segment count)."""
        assert len(C) == len(self.C)
        self.C = C
        new_rows, _ = build_rows(C, np.arange(lo, hi), self.tol, self.rel_tol)
        a, b = self.seg_row_start[lo], self.seg_row_start[hi]
        if len(new_rows["seg"]) == b - a:
            # Same number of rows (the usual small drag): overwrite in place.
            for k, v in self.rows.items():
                v[..., a:b] = new_rows[k]
            rows = self.rows
        else:
            rows = {k: np.concatenate([v[..., :a], new_rows[k], v[..., b:]], axis=-1) for k, v in self.rows.items()}
        self._set_rows(rows)
        # The tolerance is relative to the path length: when edits have
        # shrunk (or grown) the path a lot, the old rows no longer meet (or
        # far exceed) it, so rebuild everything against the new length.
        target = self.rel_tol * self.length
        if self.tol > 2.0 * target or self.tol < target / 16.0:
            rows, self.tol = build_rows(C, np.arange(len(C)), None, self.rel_tol)
            self._set_rows(rows)

    def update_segment_set(self, C: np.ndarray, segs: np.ndarray) -> None:
        """Rebuild the rows of the (sorted, distinct) segments ``segs`` only,
        in one fit and one re-index: a group move of keyframes scattered
        over the path touches many small ranges."""
        assert len(C) == len(self.C)
        self.C = C
        segs = np.asarray(segs, dtype=np.int64)
        new_rows, _ = build_rows(C, segs, self.tol, self.rel_tol)
        start = self.seg_row_start
        old_counts = start[segs + 1] - start[segs]
        new_counts = np.bincount(new_rows["seg"], minlength=len(C))[segs]
        # the rows of the touched segments in the old table
        touched = np.repeat(start[segs], old_counts) + (np.arange(int(old_counts.sum()))
                                                        - np.repeat(np.cumsum(old_counts) - old_counts, old_counts))
        if np.array_equal(old_counts, new_counts):
            # Same rows per segment: overwrite in place (rows are sorted by
            # segment, then ua, in both).
            for k, v in self.rows.items():
                v[..., touched] = new_rows[k]
            rows = self.rows
        else:
            # Merge without sorting: every segment's rows stay together, in
            # order, so each row's new place is its segment's new start plus
            # its rank within the segment.
            counts = np.diff(start)
            counts[segs] = new_counts
            new_start = np.concatenate([[0], np.cumsum(counts)])
            old_seg = self.rows["seg"]
            keep = np.ones(len(old_seg), dtype=bool)
            keep[touched] = False
            kept = np.flatnonzero(keep)
            dest_old = kept - start[old_seg[kept]] + new_start[old_seg[kept]]
            ns = new_rows["seg"]
            first_new = np.repeat(np.cumsum(new_counts) - new_counts, new_counts)
            dest_new = new_start[ns] + (np.arange(len(ns)) - first_new)
            total = int(new_start[-1])
            rows = {}
            for k, v in self.rows.items():
                out = np.empty(v.shape[:-1] + (total,), dtype=v.dtype)
                out[..., dest_old] = v[..., kept]
                out[..., dest_new] = new_rows[k]
                rows[k] = out
        self._set_rows(rows)
        target = self.rel_tol * self.length
        if self.tol > 2.0 * target or self.tol < target / 16.0:
            rows, self.tol = build_rows(C, np.arange(len(C)), None, self.rel_tol)
            self._set_rows(rows)

    # -- queries ------------------------------------------------------------
    def rows_for(self, s: np.ndarray) -> np.ndarray:
        """Row index of every arc length ``s`` (clipped to ``[0, L]``)."""
        R = len(self.row_s0)
        b = (s * self.bucket_inv).astype(np.int64)
        np.clip(b, 0, len(self.bucket_row) - 1, out=b)
        r = self.bucket_row[b]
        r += s >= self.row_next[r]  # the bucket's row, or one starting inside the bucket
        if self.any_crowded:
            m = self.bucket_crowded[b]
            if m.any():
                r[m] = np.searchsorted(self.row_s0, s[m], "right") - 1
        np.clip(r, 0, R - 1, out=r)
        return r

    def _local(self, s: np.ndarray):
        s = np.clip(np.asarray(s, dtype=np.float64), 0.0, self.length)
        r = self.rows_for(s)
        sig = (s - self.row_s0[r]) * self.row_inv[r]   # in [0, 1] up to rounding
        return r, sig

    def positions(self, s: ArrayLike) -> np.ndarray:
        """``(N,)`` arc lengths -> ``(N, 2)`` positions (in cache-sized chunks)."""
        s = np.asarray(s, dtype=np.float64)
        out = np.empty((len(s), 2))
        for_each_chunk(len(s), lambda lo, hi: self._eval_chunk(s[lo:hi], out[lo:hi]))
        return out

    @property
    def row_heading(self) -> np.ndarray:
        """Row to take a heading from: a zero-length row (coincident control
        points) has no direction, so it maps to the previous row with length
        (or the next one at the very start)."""
        if self._row_heading is None:
            R = len(self.row_s0)
            idx = np.arange(R)
            pos = self.rows["length"] > 0
            prev = np.maximum.accumulate(np.where(pos, idx, -1)) if R else idx
            nxt = np.minimum.accumulate(np.where(pos, idx, R)[::-1])[::-1] if R else idx
            self._row_heading = np.where(pos, idx, np.where(prev >= 0, prev, np.where(nxt < R, nxt, idx)))
        return self._row_heading

    def tangents(self, s: ArrayLike) -> np.ndarray:
        """``(N,)`` arc lengths -> ``(N, 2)`` tangent vectors ``dp/du`` of the
        exact cubic (not normalized), at the parameter ``u`` the row's
        ``u(sigma)`` fit gives; exact at row ends."""
        s = np.clip(np.asarray(s, dtype=np.float64), 0.0, self.length)
        out = np.empty((len(s), 2))
        rows = self.rows
        for lo in range(0, len(s), _CHUNK):
            sc = s[lo:lo + _CHUNK]
            r = self.row_heading[self.rows_for(sc)]
            sig = np.clip((sc - self.row_s0[r]) * self.row_inv[r], 0.0, 1.0)
            uc = rows["ucoef"]
            u = uc[DEG][r]
            for j in range(DEG - 1, -1, -1):
                u = u * sig + uc[j][r]
            ua, ub = rows["ua"][r], rows["ub"][r]
            u = np.where(sig <= 0.0, ua, np.where(sig >= 1.0, ub, np.clip(u, ua, ub)))
            tan = cr.derivative(self.C[rows["seg"][r]], u)
            # Where the cubic stops (p'(u) = 0: a cusp, or a segment ending
            # at a coincident point) its own derivative has no direction;
            # the fitted position-by-arc-length polynomial's derivative
            # still points along the motion.
            still = np.abs(tan).max(axis=1) <= 1e-12 * max(self.length, 1e-300)
            if still.any():
                rr, ss = r[still], sig[still]
                acc = DEG * self.cc[DEG][rr]
                for j in range(DEG - 1, 0, -1):
                    acc = acc * ss + j * self.cc[j][rr]
                tan[still, 0], tan[still, 1] = acc.real, acc.imag
            out[lo:lo + _CHUNK] = tan
        self._apply_cusp_rule(s, out)
        return out

    # -- stationary points (docs/mathematics.md, "Headings at a cusp") -------------------------------
    def stationary_points(self) -> tuple[np.ndarray, np.ndarray]:
        """``(M,)`` sorted arc-length positions of the points where the
        path's tangent vanishes and ``(M, 2)`` the heading direction that
        holds there: the direction of travel arriving (the limit from
        earlier arc lengths), or leaving for a point at ``s = 0``."""
        if self._stationary is None:
            self._stationary = _stationary_points(self)
        return self._stationary

    def _apply_cusp_rule(self, s: np.ndarray, out: np.ndarray) -> None:
        """Replace the tangent of every query within ``CUSP_WINDOW * length``
        of a stationary point by that point's direction (in place)."""
        pos, dirs = self.stationary_points()
        if len(pos) == 0 or len(s) == 0:
            return
        win = CUSP_WINDOW * self.length
        i = np.searchsorted(pos, s)
        lo = np.clip(i - 1, 0, len(pos) - 1)
        hi = np.clip(i, 0, len(pos) - 1)
        d_lo, d_hi = np.abs(s - pos[lo]), np.abs(pos[hi] - s)
        near = np.where(d_hi < d_lo, hi, lo)
        hit = np.minimum(d_lo, d_hi) <= win
        if hit.any():
            out[hit] = dirs[near[hit]]

    def _eval_chunk(self, s, out):
        r, sig = self._local(s)
        cc = self.cc
        acc = cc[DEG][r]
        for j in range(DEG - 1, -1, -1):
            acc *= sig
            acc += cc[j][r]
        out[:] = acc.view(np.float64).reshape(-1, 2)

    @property
    def n_rows(self) -> int:
        return len(self.row_s0)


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


def _stationary_points(table: "ArcTable") -> tuple[np.ndarray, np.ndarray]:
    """Stationary points of every segment with length, as
    ``(positions (M,), directions (M, 2))`` sorted by position."""
    C = table.C
    lengths = table.segment_lengths
    S = len(C)
    none = (np.zeros(0), np.zeros((0, 2)))
    if S == 0 or table.length <= 0.0:
        return none
    scale = _derivative_scale(C)
    # Screen the candidates in chunks of segments (bounded memory); keep the
    # few segments that have a stationary point.
    found = []
    for lo in range(0, S, _CHUNK):
        hi = min(lo + _CHUNK, S)
        Cc = C[lo:hi]
        cand = _stationary_candidates(Cc)                          # (n, K)
        uu = np.nan_to_num(cand, nan=0.0)
        # p'(u), the same operations as catmull_rom.derivative
        dx = (3.0 * Cc[:, 3, 0, None] * uu + 2.0 * Cc[:, 2, 0, None]) * uu + Cc[:, 1, 0, None]
        dy = (3.0 * Cc[:, 3, 1, None] * uu + 2.0 * Cc[:, 2, 1, None]) * uu + Cc[:, 1, 1, None]
        speed = np.hypot(dx, dy)
        ok = np.isfinite(cand) & (speed <= STATIONARY_REL * scale[lo:hi, None]) & (lengths[lo:hi, None] > 0.0)
        hit = np.flatnonzero(ok.any(axis=1))
        if len(hit):
            found.append((hit + lo, cand[hit], speed[hit], ok[hit]))
    if not found:
        return none
    rows = np.concatenate([f[0] for f in found])
    cand = np.concatenate([f[1] for f in found])
    speed = np.concatenate([f[2] for f in found])
    ok = np.concatenate([f[3] for f in found])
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


def _arclength_to(table: "ArcTable", seg: np.ndarray, u: np.ndarray) -> np.ndarray:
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
