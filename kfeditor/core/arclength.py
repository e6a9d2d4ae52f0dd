"""Arc length of Catmull-Rom paths and its inverse, to a stated accuracy.

The table
---------
Each segment is cut into *rows* (pieces ``[ua, ub]`` of its parameter).
For every row the arc length is integrated with Gauss-Legendre quadrature
and the position is fitted as a degree-``DEG`` polynomial of the *local arc
length* ``sigma`` in ``[0, 1]`` through Chebyshev-Lobatto nodes.  A row is
accepted only when, at test points between the nodes,

* the fitted position is within ``tol`` of the exact cubic, and
* the quadrature agrees with itself on halved intervals within ``tol``;

otherwise it is split in two and tried again (rows near cusps, where the
speed has a kink, get small).  With ``tol = 1e-10 * path_length`` (the
default) positions are accurate to about ``1e-10`` of the path length,
well inside SPEC's ``1e-6``.

Queries map arc length to a row through a uniform bucket grid (amortized
O(1), no binary search for almost every query), then evaluate one small
polynomial: no per-query root finding.

Everything here is pure numpy.  :class:`ArcTable` keeps the rows of every
segment and can rebuild a range of segments alone (an edit touches at most
four), splicing them into the table.
"""
from __future__ import annotations

import numpy as np

from kfeditor.core import catmull_rom as cr

DEG = 7                      # polynomial degree of x(sigma), y(sigma) per row
_NODES = (1.0 - np.cos(np.pi * np.arange(DEG + 1) / DEG)) / 2.0         # Chebyshev-Lobatto in [0, 1]
_TESTS = (1.0 - np.cos(np.pi * (np.arange(DEG) + 0.5) / DEG)) / 2.0     # one between each pair of nodes
_POWERS = np.arange(DEG + 1)
_GL_X, _GL_W = np.polynomial.legendre.leggauss(5)
_GL_X = (_GL_X + 1.0) / 2.0
_GL_W = _GL_W / 2.0
MAX_DEPTH = 36               # a row is never split below 2**-36 of its segment
DEFAULT_RELATIVE_TOL = 1e-10
_CHUNK = 1 << 15             # queries per vectorized chunk (fits the CPU cache)


def _speed(Cd: np.ndarray, u: np.ndarray) -> np.ndarray:
    """|p'(u)|.  ``Cd``: ``(R, 3, 2)`` derivative coefficients (b, 2c, 3d)
    per row; ``u``: ``(R, Q)``.  Returns ``(R, Q)``."""
    vx = (Cd[:, 2, 0, None] * u + Cd[:, 1, 0, None]) * u + Cd[:, 0, 0, None]
    vy = (Cd[:, 2, 1, None] * u + Cd[:, 1, 1, None]) * u + Cd[:, 0, 1, None]
    vx *= vx
    vy *= vy
    vx += vy
    return np.sqrt(vx, out=vx)


def _interval_lengths(Cd: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Gauss-Legendre (5 points) arc length of ``[lo, hi]``; ``lo``/``hi`` ``(R, Q)``."""
    h = hi - lo
    R, Q = lo.shape
    u = (lo[..., None] + h[..., None] * _GL_X).reshape(R, Q * 5)
    sp = _speed(Cd, u).reshape(R, Q, 5)
    return (sp @ _GL_W) * h


def _cubic(Cs: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Positions ``(R, Q, 2)`` of per-row cubics ``Cs`` ``(R, 4, 2)`` at ``u`` ``(R, Q)``."""
    out = np.empty(u.shape + (2,))
    for c in (0, 1):
        out[..., c] = ((Cs[:, 3, c, None] * u + Cs[:, 2, c, None]) * u + Cs[:, 1, c, None]) * u + Cs[:, 0, c, None]
    return out


def _horner(coef: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Evaluate ``(R, D+1, 2)`` monomial coefficients at ``x`` ``(R, Q)`` -> ``(R, Q, 2)``."""
    acc = np.broadcast_to(coef[:, None, -1, :], x.shape + (2,)).copy()
    for j in range(coef.shape[1] - 2, -1, -1):
        acc *= x[..., None]
        acc += coef[:, None, j, :]
    return acc


def _interpolate_monomial(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Interpolating polynomials through ``(x[r, j], y[r, j])``, all rows at
    once: Newton divided differences, then expanded to monomial
    coefficients ``(R, D+1, 2)`` (lowest degree first).  ``x`` ``(R, D+1)``
    strictly increasing per row, ``y`` ``(R, D+1, 2)``."""
    n = x.shape[1]
    dd = y.copy()
    for level in range(1, n):
        dx = (x[:, level:] - x[:, :-level])[..., None]
        dd[:, level:] = (dd[:, level:] - dd[:, level - 1:-1]) / dx
    # Expand p(x) = dd0 + (x - x0)(dd1 + (x - x1)(dd2 + ...)) from the inside out.
    coef = np.zeros_like(y)
    coef[:, 0] = dd[:, n - 1]
    for k in range(n - 2, -1, -1):
        xk = x[:, k, None]
        # coef <- coef * (x - xk) + dd[k]
        shifted = np.zeros_like(coef)
        shifted[:, 1:] = coef[:, :-1]
        coef = shifted - xk[:, :, None] * coef
        coef[:, 0] += dd[:, k]
    return coef


def _fit_rows(C: np.ndarray, seg: np.ndarray, ua: np.ndarray, ub: np.ndarray):
    """Fit candidate rows.  Returns ``(length, coef, err)``: row arc length
    ``(R,)``, polynomial coefficients ``(R, DEG+1, 2)`` in sigma (lowest
    degree first) and the error estimate ``(R,)`` in scene units.

    The error estimate compares the fit with the exact cubic at a test
    point between every pair of nodes.  The test points' arc lengths come
    from integrating [node, test] while the nodes' come from [node, test] +
    [test, next node], so a quadrature that is not converged (near a cusp)
    shows up as a misfit too.
    """
    Cs = C[seg]                                          # (R, 4, 2)
    Cd = np.stack([Cs[:, 1], 2.0 * Cs[:, 2], 3.0 * Cs[:, 3]], axis=1)
    w = (ub - ua)[:, None]
    nodes = ua[:, None] + w * _NODES                     # (R, DEG+1)
    tests = ua[:, None] + w * _TESTS                     # (R, DEG)
    first = _interval_lengths(Cd, nodes[:, :-1], tests)
    second = _interval_lengths(Cd, tests, nodes[:, 1:])
    pieces = first + second
    s_nodes = np.zeros((len(seg), DEG + 1))
    np.cumsum(pieces, axis=1, out=s_nodes[:, 1:])
    length = s_nodes[:, -1].copy()
    s_tests = s_nodes[:, :-1] + first
    safe_len = np.where(length > 0, length, 1.0)
    sig_nodes = s_nodes / safe_len[:, None]
    sig_tests = s_tests / safe_len[:, None]
    p_nodes = _cubic(Cs, nodes)                          # (R, DEG+1, 2)
    p_tests = _cubic(Cs, tests)
    gaps = np.diff(sig_nodes, axis=1).min(axis=1)
    ok_fit = (length > 0) & (gaps > 1e-7)
    coef = _interpolate_monomial(np.where(ok_fit[:, None], sig_nodes, _NODES), p_nodes)
    # Rows that cannot be fitted (no length, or nodes squeezed together by a
    # near-zero speed) get the straight line between their ends; their
    # error estimate below decides whether that is good enough.
    bad = ~ok_fit
    if bad.any():
        coef[bad] = 0.0
        coef[bad, 0] = p_nodes[bad, 0]
        coef[bad, 1] = p_nodes[bad, -1] - p_nodes[bad, 0]
    fitted = _horner(coef, sig_tests)
    diff = fitted - p_tests
    err = np.sqrt((diff * diff).sum(axis=2)).max(axis=1)
    err = np.where(np.isfinite(err), err, np.inf)
    return length, coef, err


def build_rows(C: np.ndarray, segments: np.ndarray, tol: float | None, rel_tol: float = DEFAULT_RELATIVE_TOL):
    """Adaptive rows for the given segments (sorted segment indices).

    ``tol``: absolute position tolerance in scene units, or None to derive
    it as ``rel_tol`` times the total length of these segments.  Returns a
    dict of row arrays sorted by (segment, ua) and the tolerance used.
    """
    segments = np.asarray(segments, dtype=np.int64)
    seg = segments.copy()
    ua = np.zeros(len(seg))
    ub = np.ones(len(seg))
    depth = 0
    done = {k: [] for k in ("seg", "ua", "ub", "length", "coef")}
    scale = float(np.abs(C[segments]).max()) if len(segments) else 1.0
    while len(seg):
        length, coef, err = _fit_rows(C, seg, ua, ub)
        if tol is None:
            total = float(length.sum())
            tol = rel_tol * total if total > 0 else 0.0
        # Below this, differences are floating-point noise of the coordinates.
        floor = 64 * np.finfo(float).eps * max(scale, 1e-300)
        accept = (err <= max(tol, floor)) | (depth >= MAX_DEPTH)
        for key, arr in (("seg", seg), ("ua", ua), ("ub", ub), ("length", length), ("coef", coef)):
            done[key].append(arr[accept])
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
    rows = {k: np.concatenate(v) if v else np.zeros((0,) if k != "coef" else (0, DEG + 1, 2))
            for k, v in done.items()}
    order = np.lexsort((rows["ua"], rows["seg"]))
    rows = {k: v[order] for k, v in rows.items()}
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
        self.rebuilds = 1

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
        self.row_inv = np.where(rows["length"] > 0, 1.0 / np.where(rows["length"] > 0, rows["length"], 1.0), 0.0)
        # Coefficients as contiguous 1-D columns: cheap gathers per query.
        self.cx = [np.ascontiguousarray(rows["coef"][:, j, 0]) for j in range(DEG + 1)]
        self.cy = [np.ascontiguousarray(rows["coef"][:, j, 1]) for j in range(DEG + 1)]
        # Bucket grid over [0, L]: bucket b covers [b h, (b+1) h).
        B = max(64, 2 * R)
        self.bucket_h = self.length / B if self.length > 0 else 1.0
        self.bucket_inv = 1.0 / self.bucket_h
        edges = np.arange(B + 1) * self.bucket_h
        nxt = np.append(self.row_s0[1:], np.inf) if R else np.zeros(0)
        self.row_next = nxt
        if R:
            first = np.clip(np.searchsorted(self.row_s0, edges[:-1], "right") - 1, 0, R - 1)
            last = np.clip(np.searchsorted(self.row_s0, edges[1:], "right") - 1, 0, R - 1)
            self.bucket_row = first
            self.bucket_crowded = (last - first) > 1
            self.any_crowded = bool(self.bucket_crowded.any())
        else:
            self.bucket_row = np.zeros(B, dtype=np.int64)
            self.bucket_crowded = np.zeros(B, dtype=bool)
            self.any_crowded = False

    def update_segments(self, C: np.ndarray, lo: int, hi: int):
        """Rebuild rows of segments ``lo..hi-1`` only (same segment count)."""
        assert len(C) == len(self.C)
        self.C = C
        new_rows, _ = build_rows(C, np.arange(lo, hi), self.tol, self.rel_tol)
        a, b = self.seg_row_start[lo], self.seg_row_start[hi]
        rows = {k: np.concatenate([v[:a], new_rows[k], v[b:]]) for k, v in self.rows.items()}
        self._set_rows(rows)

    # -- queries ------------------------------------------------------------
    def rows_for(self, s: np.ndarray) -> np.ndarray:
        """Row index of every arc length ``s`` (clipped to ``[0, L]``)."""
        R = len(self.row_s0)
        b = (s * self.bucket_inv).astype(np.int64)
        np.clip(b, 0, len(self.bucket_row) - 1, out=b)
        r = self.bucket_row[b]
        r += s >= self.row_next[r]
        if self.any_crowded:
            m = self.bucket_crowded[b]
            if m.any():
                r[m] = np.searchsorted(self.row_s0, s[m], "right") - 1
        np.clip(r, 0, R - 1, out=r)
        return r

    def _local(self, s: np.ndarray):
        s = np.clip(np.asarray(s, dtype=np.float64), 0.0, self.length)
        r = self.rows_for(s)
        sig = (s - self.row_s0[r]) * self.row_inv[r]
        np.clip(sig, 0.0, 1.0, out=sig)
        return r, sig

    def positions(self, s) -> np.ndarray:
        """``(N,)`` arc lengths -> ``(N, 2)`` positions (in cache-sized chunks)."""
        s = np.asarray(s, dtype=np.float64)
        out = np.empty((len(s), 2))
        for lo in range(0, len(s), _CHUNK):
            self._eval_chunk(s[lo:lo + _CHUNK], out[lo:lo + _CHUNK], derivative=False)
        return out

    def tangents(self, s) -> np.ndarray:
        """``(N,)`` arc lengths -> ``(N, 2)`` tangent directions (not normalized)."""
        s = np.asarray(s, dtype=np.float64)
        out = np.empty((len(s), 2))
        for lo in range(0, len(s), _CHUNK):
            self._eval_chunk(s[lo:lo + _CHUNK], out[lo:lo + _CHUNK], derivative=True)
        return out

    def _eval_chunk(self, s, out, derivative: bool):
        r, sig = self._local(s)
        for dim, cols in ((0, self.cx), (1, self.cy)):
            if derivative:
                acc = DEG * cols[DEG][r]
                for j in range(DEG - 1, 0, -1):
                    acc *= sig
                    acc += j * cols[j][r]
            else:
                acc = cols[DEG][r]
                for j in range(DEG - 1, -1, -1):
                    acc *= sig
                    acc += cols[j][r]
            out[:, dim] = acc

    @property
    def n_rows(self) -> int:
        return len(self.row_s0)
