"""The arc-length table of a path: arc length to position and tangent, and
rebuilding the segments an edit touched.

:class:`ArcTable` keeps the rows of every segment (fitted by
:func:`kfeditor.core.curves.arc_rows.build_rows`, accurate to about ``1e-10`` of the
path length) and can rebuild a range of segments alone (an edit touches at
most four), splicing them into the table.  Queries map arc length to a row
through a uniform bucket grid (amortized O(1), no binary search for almost
every query), then evaluate one small polynomial: no per-query root
finding.  Tangents at a cusp follow the rule of :mod:`kfeditor.core.curves.stationary`.

Everything here is pure numpy.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.arc_rows import DEFAULT_RELATIVE_TOL, DEG, build_lengths, build_rows
from kfeditor.core.curves.chunks import for_each_chunk
from kfeditor.core.curves.stationary import apply_cusp_rule, find_stationary_points, screen_segments
from kfeditor.core.ranges import concat_ranges

_CHUNK = 1 << 15             # queries per vectorized chunk (fits the CPU cache)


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
        self._screen = None        # segments with a stationary point, screened on first use
        self._pending: np.ndarray | None = None   # segments whose rows wait for a query (deferred)
        self._measured: np.ndarray | None = None  # segments whose length is build_lengths' (deferred)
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
        self._mark(np.arange(lo, hi), False, measured=False)
        self._rescreen(np.arange(lo, hi))
        self._retolerance()

    def _retolerance(self, defer: bool = False) -> None:
        """The tolerance is relative to the path length: when edits have
        shrunk (or grown) the path a lot, the old rows no longer meet (or
        far exceed) it, so rebuild everything against the new length (with
        ``defer``, every segment measured and its rows left for later)."""
        target = self.rel_tol * self.length
        if self.tol > 2.0 * target or self.tol < target / 16.0:
            self._screen = None
            if defer:
                self.tol = target
                every = np.arange(len(self.C))
                self._set_rows(self._placeholders(every))
                self._pending = self._measured = None
                self._mark(every, True)
                return
            rows, self.tol = build_rows(self.C, np.arange(len(self.C)), None, self.rel_tol)
            self._pending = self._measured = None
            self._set_rows(rows)

    def update_segment_set(self, C: np.ndarray, segs: np.ndarray, defer: bool = False,
                           _keep: np.ndarray | None = None) -> None:
        """Rebuild the rows of the (sorted, distinct) segments ``segs`` only,
        in one fit and one re-index: a group move of keyframes scattered
        over the path touches many small ranges.

        With ``defer`` only their lengths are measured now (to the same
        tolerance, about a fifth of the work: :func:`build_lengths`); each
        keeps one placeholder row until a query lands in it, which fits its
        rows then, scaled to that length (:meth:`materialize`).  Lengths,
        cumulative lengths and every query answer as they would (to the
        tolerance), and no length moves under a query by more than its
        rounding (a few ulps: the scaled rows' sum); a drag of many
        keyframes, whose frame asks for a hundred-odd positions, then fits
        rows for a few segments instead of thousands."""
        assert len(C) == len(self.C)
        self.C = C
        segs = np.asarray(segs, dtype=np.int64)
        new_rows = self._placeholders(segs) if defer else build_rows(C, segs, self.tol, self.rel_tol)[0]
        if _keep is not None:
            # Rows fitted for a query keep the length measured for their
            # segment (they differ by up to a tenth of the tolerance), so no
            # arc length moves under a query by more than a few ulps.
            rank = np.searchsorted(segs, new_rows["seg"])
            fitted = np.bincount(rank, weights=new_rows["length"], minlength=len(segs))
            scale = np.where(fitted > 0, _keep / np.where(fitted > 0, fitted, 1.0), 1.0)
            new_rows["length"] = new_rows["length"] * scale[rank]
        start = self.seg_row_start
        old_counts = start[segs + 1] - start[segs]
        new_counts = np.bincount(new_rows["seg"], minlength=len(C))[segs]
        # the rows of the touched segments in the old table
        touched = concat_ranges(start[segs], start[segs + 1])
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
        self._mark(segs, defer, measured=defer or _keep is not None)
        self._rescreen(segs)
        self._retolerance(defer)

    # -- deferred rows --------------------------------------------------------
    def _placeholders(self, segs: np.ndarray) -> dict[str, np.ndarray]:
        """One row per segment, of the segment's measured length: the chord
        as its position (never evaluated: a query fits the real rows first)."""
        C = self.C[segs]
        n = len(segs)
        p0 = C[:, 0, 0] + 1j * C[:, 0, 1]
        chord = (C[:, 1:, 0].sum(axis=1) + 1j * C[:, 1:, 1].sum(axis=1))
        coef = np.zeros((DEG + 1, n), dtype=complex)
        coef[0], coef[1] = p0, chord
        ucoef = np.zeros((DEG + 1, n))
        ucoef[1] = 1.0
        scale = float(np.abs(self.C).max()) if len(self.C) else 1.0
        return {"seg": segs.copy(), "ua": np.zeros(n), "ub": np.ones(n),
                "length": build_lengths(self.C, segs, self.tol, _scale=scale), "coef": coef, "ucoef": ucoef}

    def _mark(self, segs: np.ndarray, pending: bool, measured: bool | None = None) -> None:
        """Flag ``segs`` as holding placeholder rows (``pending``) and a
        measured length (``measured``, default: as ``pending``)."""
        for name, on in (("_pending", pending), ("_measured", pending if measured is None else measured)):
            flags = getattr(self, name)
            if on:
                if flags is None:
                    flags = np.zeros(len(self.C), dtype=bool)
                flags[segs] = True
            elif flags is not None:
                flags[segs] = False
                if not flags.any():
                    flags = None
            setattr(self, name, flags)

    @property
    def n_pending(self) -> int:
        """Segments whose rows are deferred (0: the table is complete)."""
        return 0 if self._pending is None else int(self._pending.sum())

    def complete(self) -> bool:
        """Fit the rows of every segment still holding a placeholder or a
        measured length, with the rows' own lengths: the table an edit
        without deferral would have made (:meth:`MotionPath.settle`).  Returns
        whether there was any (lengths may then have moved, by up to a
        tenth of the tolerance)."""
        if self._measured is None and self._pending is None:
            return False
        flags = np.zeros(len(self.C), dtype=bool)
        for f in (self._measured, self._pending):
            if f is not None:
                flags |= f
        self.update_segment_set(self.C, np.flatnonzero(flags))
        return True

    def materialize(self, segs: np.ndarray | None = None, keep_lengths: bool = False) -> None:
        """Fit the deferred rows of ``segs`` (None: of every segment).

        ``keep_lengths`` (a query's own fit): the rows are scaled to the
        lengths measured before, so the arc lengths the query was computed
        from still hold; otherwise the segments get the rows' own lengths."""
        if self._pending is None:
            return
        segs = np.flatnonzero(self._pending) if segs is None else np.asarray(segs, dtype=np.int64)
        todo = np.unique(segs[self._pending[segs]])
        if len(todo):
            self.update_segment_set(self.C, todo, _keep=self.segment_lengths[todo].copy() if keep_lengths else None)

    def _materialize_for(self, s: np.ndarray) -> None:
        """Fit the deferred rows of the segments the arc lengths ``s`` fall
        in, keeping every length (a query's lengths hold throughout it)."""
        for _ in range(4):           # (rounding can move a query at a segment's end into the next)
            if self._pending is None:
                return
            r = self.rows_for(np.clip(np.nan_to_num(s), 0.0, self.length))
            segs = np.unique(self.rows["seg"][r])
            hit = segs[self._pending[segs]]
            if not len(hit):
                return
            self.materialize(hit, keep_lengths=True)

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
        self._materialize_for(s)            # (before the chunks, which may run in threads)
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
        self._materialize_for(s)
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
        apply_cusp_rule(self, s, out)
        return out

    # -- stationary points (docs/mathematics.md, "Headings at a cusp") -------------------------------
    def screen(self) -> tuple[np.ndarray, ...]:
        """The segments with a stationary point (:func:`screen_segments`),
        kept across edits: an incremental rebuild rescreens only the
        segments it refitted."""
        if self._screen is None:
            self._screen = screen_segments(self.C, self.segment_lengths, np.arange(len(self.C)))
        return self._screen

    def _rescreen(self, segs: np.ndarray) -> None:
        if self._screen is None:
            return
        segs = np.asarray(segs, dtype=np.int64)
        old = self._screen
        keep = ~np.isin(old[0], segs)
        new = screen_segments(self.C, self.segment_lengths, segs)
        merged = [np.concatenate([a[keep], b]) for a, b in zip(old, new)]
        order = np.argsort(merged[0], kind="stable")
        self._screen = tuple(m[order] for m in merged)

    def stationary_points(self) -> tuple[np.ndarray, np.ndarray]:
        """``(M,)`` sorted arc-length positions of the points where the
        path's tangent vanishes and ``(M, 2)`` the heading direction that
        holds there: the direction of travel arriving (the limit from
        earlier arc lengths), or leaving for a point at ``s = 0``."""
        if self._pending is not None:        # their positions need the segments' rows
            self.materialize(self.screen()[0], keep_lengths=True)
        if self._stationary is None:
            self._stationary = find_stationary_points(self)
        return self._stationary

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
