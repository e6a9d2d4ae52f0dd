"""The motion path: a Catmull-Rom spline through 2D keyframes.

:class:`MotionPath` is a thin, validating, revision-stamped wrapper over the array
functions of :mod:`kfeditor.core.curves.catmull_rom` and the arc-length table of
:mod:`kfeditor.core.curves.arclength`.  Derived data (segment coefficients, the
arc-length table) is rebuilt lazily when ``built_for != revision``; moving
one keyframe rebuilds only the (at most four) segments that use it.
"""
from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.arclength import ArcTable
from kfeditor.core.curves.bezier import bezier_from_coefficients
from kfeditor.core.curves.point_input import BAD_POINT, COORD_LIMIT, _as_point, project_on_chords
from kfeditor.core.defaults import DEFAULT_PATH_POINTS
from kfeditor.core.edits import EditResult
from kfeditor.core.ranges import concat_ranges

TINY_PATH = 2.0 ** -600
"""A path whose coefficients are all smaller than this (about 2.4e-181) is
measured scaled up by a power of two (exact), so that arc lengths and their
reciprocals stay normal floats even for subnormal coordinates."""


def _measure_exponent(C: np.ndarray) -> int:
    """``k`` such that the arc table is built on ``C * 2**k``: 0 for any
    path of ordinary size, else the power of two that brings the largest
    coefficient into ``[0.5, 1)``."""
    big = float(np.max(np.abs(C))) if C.size else 0.0
    if big == 0.0 or big >= TINY_PATH:
        return 0
    return -math.frexp(big)[1]


DEFER_MIN = 64
"""``defer_rows`` applies to edits that touch at least this many segments."""


def _merge_ranges(ranges, n: int) -> list[tuple[int, int]]:
    """Sorted, disjoint, clipped to ``[0, n)``; touching ranges are merged."""
    out: list[list[int]] = []
    for lo, hi in sorted((max(int(a), 0), min(int(b), n)) for a, b in ranges):
        if hi <= lo:
            continue
        if out and lo <= out[-1][1]:
            out[-1][1] = max(out[-1][1], hi)
        else:
            out.append([lo, hi])
    return [(a, b) for a, b in out]



def _alpha_number(alpha: object) -> float:
    """``alpha`` as a float; only numbers are (not ``"0.5"``, ``True`` or
    None), as in scene files and every other numeric argument."""
    if isinstance(alpha, (bool, np.bool_)) or not isinstance(alpha, (int, float, np.integer, np.floating)):
        raise ValueError(f"alpha must be a number in [0, 1], not {alpha!r}")
    try:
        return float(alpha)
    except OverflowError:
        raise ValueError("alpha must be in [0, 1], not an integer too large for a float") from None

class MotionPath:
    """Control points ``P`` ``(n, 2)`` (``n == 0`` or ``n >= 3``) and ``alpha``.

    ``P[0]``/``P[n-1]`` are virtual keyframes.  Accuracy: positions from
    :meth:`position_at_distance` are within ``1e-10 * length`` (relative
    tolerance of the arc table, see :mod:`kfeditor.core.curves.arclength`).
    """

    def __init__(self, points: ArrayLike = (), alpha: float = 0.0):
        P = np.array(points, dtype=np.float64)
        if P.size == 0:
            P = P.reshape(0, 2)
        elif P.ndim != 2 or P.shape[1] != 2:
            raise ValueError(f"path points must be [x, y] pairs, not an array of shape {P.shape}")
        if 0 < len(P) < 3:
            raise ValueError(f"a path has 0 or at least 3 control points, not {len(P)}")
        if not np.all(np.isfinite(P)):
            raise ValueError("path points must be finite")
        if np.any(np.abs(P) > COORD_LIMIT):
            raise ValueError("path coordinates must lie within [-1e7, 1e7]")
        alpha = _alpha_number(alpha)
        if not (0.0 <= alpha <= 1.0):
            raise ValueError(f"alpha must be in [0, 1], not {alpha}")
        self._P = P
        self._alpha = alpha
        self.revision = 0
        self._built_for = -1
        self._C = None
        self._table = None
        self._k = 0   # the arc table is built on coefficients * 2**_k (tiny paths)
        self._dirty: list[tuple[int, int]] | None = None  # segment ranges awaiting an incremental rebuild
        self.full_rebuilds = 0
        self.partial_rebuilds = 0
        self.defer_rows = False   # (an editor's group drag) see settle()

    # -- plain properties ----------------------------------------------------
    @property
    def points(self) -> np.ndarray:
        v = self._P.view()
        v.flags.writeable = False
        return v

    @property
    def alpha(self) -> float:
        return self._alpha

    @property
    def n_points(self) -> int:
        return len(self._P)

    @property
    def n_keyframes(self) -> int:
        return max(len(self._P) - 2, 0)

    @property
    def n_segments(self) -> int:
        return max(len(self._P) - 3, 0)

    @property
    def keyframes(self) -> np.ndarray:
        """The interpolated keyframes ``P[1..n-2]``."""
        return self.points[1:-1] if len(self._P) else self.points

    def copy(self) -> "MotionPath":
        return MotionPath(self._P.copy(), self._alpha)

    # -- derived data ----------------------------------------------------------
    def _ensure(self):
        if self._built_for == self.revision:
            return
        if self._table is not None and self._dirty is not None:
            ranges = self._dirty
            C = self._C.copy()
            segs = concat_ranges(*(np.array([r[k] for r in ranges], dtype=np.int64) for k in (0, 1)))
            C[segs] = cr.window_coefficients(self._P, segs, self._alpha)     # one call, however scattered
            self._C = C
            # Still of ordinary size when the rebuilt segments are (cheap);
            # otherwise the whole path decides.
            local = _measure_exponent(C[segs])
            k = 0 if (self._k == 0 and local == 0 and len(segs)) else _measure_exponent(C)
            if k == self._k:
                Ck = np.ldexp(C, k) if k else C
                if len(ranges) == 1:
                    self._table.update_segments(Ck, *ranges[0])
                else:
                    self._table.update_segment_set(Ck, segs, defer=self.defer_rows and len(segs) >= DEFER_MIN)
                self.partial_rebuilds += 1
            else:
                self._k = k
                self._table = ArcTable(np.ldexp(C, k))
                self.full_rebuilds += 1
        else:
            self._C = cr.segment_coefficients(self._P, self._alpha)
            self._k = _measure_exponent(self._C)
            if len(self._C):
                self._table = ArcTable(np.ldexp(self._C, self._k) if self._k else self._C)
            else:
                self._table = None
            self.full_rebuilds += 1
        self._dirty = None
        self._built_for = self.revision

    def _changed(self, segments: tuple[int, int] | list[tuple[int, int]] | None = None) -> None:
        """Record an edit.  ``segments``: the range (or list of ranges) of
        segments it touched, when the segment count did not change (then
        only those rebuild); None means everything is stale."""
        if segments is not None and self._table is not None and len(self._C) == self.n_segments:
            ranges = [segments] if isinstance(segments, tuple) else list(segments)
            if self._dirty is not None:
                ranges += self._dirty
            self._dirty = _merge_ranges(ranges, self.n_segments)
        else:
            self._dirty = None
            self._table = None
            self._C = None
        self.revision += 1

    def settle(self) -> None:
        """Fit every arc-table row an edit under ``defer_rows`` left for
        later (:meth:`ArcTable.update_segment_set`), give every segment whose
        length was measured its rows' own length (:meth:`ArcTable.complete`:
        the table an edit without deferral makes), and stop deferring.

        ``defer_rows`` is for an editor's drag of many keyframes: each of its
        edits then measures the segment lengths it changed and fits rows only
        where a query lands, and the gesture's end settles the table.

        When that changed the table, ``revision`` moves on (the points did
        not): lengths, keyframe times and frame positions may have moved by
        a tenth of the tolerance, and whatever was cached on the revision
        (timing marks, labels) must be computed again."""
        self.defer_rows = False
        self._ensure()
        if self._table is not None and self._table.complete():
            self.revision += 1
            self._built_for = self.revision     # the table is the new revision's

    @property
    def coefficients(self) -> np.ndarray:
        """``(S, 4, 2)`` power-basis coefficients (see :mod:`catmull_rom`)."""
        self._ensure()
        return self._C

    @property
    def length(self) -> float:
        """Exact arc length in scene units (0 for empty / one keyframe)."""
        self._ensure()
        return math.ldexp(self._table.length, -self._k) if self._table is not None else 0.0

    @property
    def segment_lengths(self) -> np.ndarray:
        self._ensure()
        return np.ldexp(self._table.segment_lengths, -self._k) if self._table is not None else np.zeros(0)

    @property
    def cumulative_lengths(self) -> np.ndarray:
        self._ensure()
        return np.ldexp(self._table.cumulative, -self._k) if self._table is not None else np.zeros(1)

    @property
    def arc_table(self) -> ArcTable | None:
        self._ensure()
        return self._table

    def evaluate(self, k: ArrayLike, u: ArrayLike) -> np.ndarray:
        """Positions on segment(s) ``k`` at parameters ``u``; ``(N, 2)``."""
        C = self.coefficients
        u = np.atleast_1d(np.asarray(u, dtype=np.float64))
        return cr.evaluate_segments(C, np.broadcast_to(np.asarray(k, dtype=np.int64), u.shape), u)

    def derivative(self, k: ArrayLike, u: ArrayLike) -> np.ndarray:
        C = self.coefficients
        k = np.broadcast_to(np.asarray(k, dtype=np.int64), np.shape(np.atleast_1d(u)))
        return cr.derivative(C[k], np.atleast_1d(np.asarray(u, dtype=np.float64)))

    def bezier_segments(self) -> np.ndarray:
        """``(S, 4, 2)`` exact cubic Bezier control points of every segment."""
        return bezier_from_coefficients(self.coefficients)

    def subdivision_counts(self, px_per_unit: float, cap: int = 512) -> np.ndarray:
        return cr.subdivision_counts(self._P, px_per_unit, cap)

    def polyline(self, px_per_unit: float, cap: int = 512) -> np.ndarray:
        """Drawing polyline with the adaptive subdivision; a one-keyframe path
        gives its single point, an empty one ``(0, 2)``."""
        if self.n_segments == 0:
            return self._P[1:2].copy() if len(self._P) else np.zeros((0, 2))
        return cr.polyline(self.coefficients, self.subdivision_counts(px_per_unit, cap))

    # -- arc-length queries --------------------------------------------------------
    def position_at_arclength(self, s: ArrayLike) -> np.ndarray:
        """``(N,)`` arc lengths (scene units, clipped to ``[0, length]``) ->
        ``(N, 2)``.  Empty path: NaN; one keyframe: that point."""
        s = np.atleast_1d(np.asarray(s, dtype=np.float64))
        if len(self._P) == 0:
            return np.full((len(s), 2), np.nan)
        self._ensure()
        if self._table is None or self._table.length == 0.0:
            return np.broadcast_to(self._P[1], (len(s), 2)).copy()
        s = np.ldexp(s, self._k) if self._k else s       # the table's units (tiny paths)
        out = self._table.positions(s)
        if self._k:
            out = np.ldexp(out, -self._k)
        # The ends are exact, not fitted.
        out[s <= 0.0] = self._P[1]
        out[s >= self._table.length] = self._P[-2]
        return out

    def position_at_distance(self, d: ArrayLike) -> np.ndarray:
        """``(N,)`` normalized distances in ``[0, 1]`` -> ``(N, 2)``."""
        d = np.atleast_1d(np.asarray(d, dtype=np.float64))
        return self.position_at_arclength(d * self.length)

    def angle_at_distance(self, d: ArrayLike) -> np.ndarray:
        """Heading ``atan2(dy, dx)`` of the path tangent, radians, in
        ``(-pi, pi]``.  One keyframe: 0; empty path: NaN.

        At a cusp (where the tangent vanishes) the heading is the direction
        of travel arriving there, at distance 0 the direction leaving; a
        distance within ``1e-12`` (of the path length) of a cusp counts as
        the cusp (docs/mathematics.md, see :mod:`kfeditor.core.curves.stationary`).  A
        zero ``dy`` is taken as ``+0``, so travel along ``-x`` is ``pi``
        whatever sign rounding gave that zero."""
        d = np.atleast_1d(np.asarray(d, dtype=np.float64))
        if len(self._P) == 0:
            return np.full(len(d), np.nan)
        self._ensure()
        if self._table is None or self._table.length == 0.0:
            return np.zeros(len(d))
        t = self._table.tangents(d * self._table.length)
        return np.arctan2(t[:, 1] + 0.0, t[:, 0])     # + 0.0 turns -0.0 into +0.0

    # -- hit testing ----------------------------------------------------------
    def nearest_point_index(self, xy: ArrayLike, radius: float) -> int | None:
        """Index of the control point (virtual ones included) nearest to
        ``xy`` within ``radius`` scene units, or None."""
        if len(self._P) == 0:
            return None
        dist = cr.norms(self._P - np.asarray(xy, dtype=np.float64))
        i = int(np.argmin(dist))
        return i if dist[i] <= radius else None

    # -- edits ------------------------------------------------------------------
    def _replace(self, P: np.ndarray, segments=None):
        self._P = P
        self._changed(segments)

    def set_points(self, points: ArrayLike, alpha: float | None = None) -> EditResult:
        """Replace everything (undo, load).  Validates first."""
        try:
            new = MotionPath(points, self._alpha if alpha is None else alpha)
        except ValueError as exc:
            return EditResult.refused(str(exc))
        self._P, self._alpha = new._P, new._alpha
        self._changed(None)
        return EditResult(True)

    def set_alpha(self, alpha: float) -> EditResult:
        try:
            alpha = _alpha_number(alpha)
        except ValueError as exc:
            return EditResult.refused(str(exc))
        if not (0.0 <= alpha <= 1.0):
            return EditResult.refused(f"alpha must be in [0, 1], not {alpha}")
        self._alpha = alpha
        self._changed(None)
        return EditResult(True)

    def _grow(self, p: np.ndarray, at_start: bool) -> EditResult:
        n = len(self._P)
        if n == 0:
            self._replace(np.array([p, p, p]))
            return EditResult(True, "", 1)
        if n == 3:
            k = self._P[1]
            a, b = (p, k) if at_start else (k, p)
            # Two keyframes: place the virtual ones by reflection (coincident
            # keyframes are legal; the path then has length 0).
            self._replace(np.array([2 * a - b, a, b, 2 * b - a]))
            return EditResult(True, "", 1 if at_start else 2)
        i = 1 if at_start else n - 1
        P = np.insert(self._P, i, p, axis=0)
        # The virtual keyframe moves along, keeping its offset from the end
        # keyframe, so the new end segment does not hook back to where the
        # old end was (unless that would leave the coordinate range).
        v = 0 if at_start else len(P) - 1
        moved = p + (self._P[0] - self._P[1] if at_start else self._P[-1] - self._P[-2])
        if np.abs(moved).max() <= COORD_LIMIT:
            P[v] = moved
        self._replace(P)
        return EditResult(True, "", i)

    def insert_start(self, xy: ArrayLike) -> EditResult:
        """A new first keyframe (``P[1]``); the virtual start moves along,
        keeping its offset from the first keyframe."""
        p = _as_point(xy)
        if p is None:
            return EditResult.refused(BAD_POINT)
        return self._grow(p, at_start=True)

    def insert_end(self, xy: ArrayLike) -> EditResult:
        """A new last keyframe (``P[n-2]``); the virtual end moves along,
        keeping its offset from the last keyframe."""
        p = _as_point(xy)
        if p is None:
            return EditResult.refused(BAD_POINT)
        return self._grow(p, at_start=False)

    def insert_nearest(self, xy: ArrayLike) -> EditResult:
        """Insert into the middle of the nearest segment: project ``xy`` on the
        chord of each segment, drop chords whose projection falls outside,
        insert into the closest remaining one; refuse when none remains."""
        p = _as_point(xy)
        if p is None:
            return EditResult.refused(BAD_POINT)
        if self.n_keyframes < 2:
            return EditResult.refused("inserting into a segment needs at least two keyframes")
        K = self._P[1:-1]
        i, _ = project_on_chords(K[:-1], K[1:], p)
        if i is None:
            return EditResult.refused("the point lies beyond the ends of every segment; "
                                      "insert at the start or end instead")
        idx = i + 2  # between keyframe P[i+1] and P[i+2]
        self._replace(np.insert(self._P, idx, p, axis=0))
        return EditResult(True, "", idx)

    def move(self, i: int, xy: ArrayLike) -> EditResult:
        """Move control point ``i`` (virtual ones too)."""
        p = _as_point(xy)
        if p is None:
            return EditResult.refused(BAD_POINT)
        n = len(self._P)
        if not (0 <= i < n):
            return EditResult.refused(f"there is no control point {i}")
        P = self._P.copy()
        P[i] = p
        # Segment k uses P[k..k+3]: moving P[i] touches segments i-3 .. i.
        self._replace(P, (i - 3, i + 1) if n > 3 else None)
        return EditResult(True, "", i)

    def move_many(self, indices: ArrayLike, points: ArrayLike) -> EditResult:
        """Move control points ``indices`` (any, virtual ones too) to
        ``points`` ``(K, 2)`` in one edit; only the segments they shape
        rebuild, however scattered."""
        idx = np.asarray(indices, dtype=np.int64).reshape(-1)
        try:
            pts = np.asarray(points, dtype=np.float64).reshape(len(idx), 2)
        except (TypeError, ValueError):
            return EditResult.refused(BAD_POINT)
        n = len(self._P)
        if len(idx) == 0:
            return EditResult(True)
        if idx.min() < 0 or idx.max() >= n:
            return EditResult.refused(f"there is no control point {int(idx[(idx < 0) | (idx >= n)][0])}")
        if not np.isfinite(pts).all() or np.abs(pts).max() > COORD_LIMIT:
            return EditResult.refused(BAD_POINT)
        P = self._P.copy()
        P[idx] = pts
        self._replace(P, [(i - 3, i + 1) for i in np.unique(idx).tolist()] if n > 3 else None)
        return EditResult(True, "", int(idx[0]))

    def remove(self, i: int) -> EditResult:
        """Remove interpolated keyframe ``i``; virtual keyframes stay."""
        n = len(self._P)
        if not (0 <= i < n):
            return EditResult.refused(f"there is no control point {i}")
        if i == 0 or i == n - 1:
            return EditResult.refused("virtual keyframes cannot be removed (drag them instead)")
        if n == 3:
            self._replace(np.zeros((0, 2)))
        else:
            self._replace(np.delete(self._P, i, axis=0))
        return EditResult(True, "", None)

    def clear(self) -> EditResult:
        self._replace(np.zeros((0, 2)))
        return EditResult(True)

    def reset(self) -> EditResult:
        self._P = np.array(DEFAULT_PATH_POINTS, dtype=np.float64)
        self._alpha = 0.0
        self._changed(None)
        return EditResult(True)


Path = MotionPath
"""The name before 0.2 (it collided with :class:`pathlib.Path`); kept for old imports."""
