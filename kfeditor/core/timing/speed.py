"""The speed curve: normalized time -> normalized distance, kept monotonic.

Control points ``S[0..m-1]`` of ``(time, distance)``; ``S[0]``/``S[m-1]``
are virtual, ``S[1] == (0, 0)`` and ``S[m-2] == (1, 1)`` are fixed.  The
curve is the uniform Catmull-Rom spline through them (as a path with
``alpha = 0``).

:class:`SpeedCurve` is the validating, revision-stamped model of that curve
with its edits; every point list it holds passes the exact monotonicity
test of :mod:`kfeditor.core.timing.speed_validity`, and its time -> distance
queries are solved by :class:`kfeditor.core.timing.speed_solve.TimeSolver` (one
per revision).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.point_input import BAD_POINT, _as_point, project_on_chords
from kfeditor.core.defaults import DEFAULT_SPEED_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.edits import EditResult
from kfeditor.core.timing.speed_solve import TimeSolver
from kfeditor.core.timing.speed_validity import _segment_reason, invalid_segments, problems


class SpeedCurve:
    """A valid speed curve (construction raises ``ValueError`` otherwise).

    :meth:`distance` (scalar) keeps a cursor of the last segment found, so
    increasing times cost amortized O(1); :meth:`distance_at` is the
    vectorized form.  Both solve ``x(u) = t`` with a safeguarded Newton
    iteration (bisection fallback).  Accuracy against the exact rational
    distance (tests/core/test_speed.py): :meth:`distance_at` within
    ``2e-14`` (measured at most 1.1e-14, on the default curve, whose
    residual is evaluated in floats), :meth:`distance` within ``1e-15``.
    """

    problems = staticmethod(problems)

    def __init__(self, points: ArrayLike = DEFAULT_SPEED_POINTS):
        S = np.array(points, dtype=np.float64)
        probs = problems(S)
        if probs:
            raise ValueError("; ".join(p.format() for p in probs))
        self._S = S
        self.revision = 0
        self._built_for = -1

    @classmethod
    def checked(cls, points: np.ndarray) -> "SpeedCurve":
        """A curve of ``points`` that :func:`problems` has already found valid
        (the scene loader's, which checked them with their JSON locations):
        the same curve as ``SpeedCurve(points)`` without checking twice."""
        curve = cls.__new__(cls)
        curve._S = np.array(points, dtype=np.float64)
        curve.revision = 0
        curve._built_for = -1
        return curve

    # -- properties ------------------------------------------------------------------
    @property
    def points(self) -> np.ndarray:
        v = self._S.view()
        v.flags.writeable = False
        return v

    @property
    def n_points(self) -> int:
        return len(self._S)

    @property
    def n_segments(self) -> int:
        return len(self._S) - 3

    def copy(self) -> "SpeedCurve":
        return SpeedCurve(self._S.copy())

    def _ensure(self):
        if self._built_for == self.revision:
            return
        self._solver = TimeSolver(self._S)
        self._built_for = self.revision

    @property
    def coefficients(self) -> np.ndarray:
        self._ensure()
        return self._solver.C

    def evaluate(self, k: ArrayLike, u: ArrayLike) -> np.ndarray:
        C = self.coefficients
        u = np.atleast_1d(np.asarray(u, dtype=np.float64))
        k = np.broadcast_to(np.asarray(k, dtype=np.int64), u.shape)
        return cr.evaluate_segments(C, k, u)

    def subdivision_counts(self, px_per_unit: float, cap: int = 512) -> np.ndarray:
        return cr.subdivision_counts(self._S, px_per_unit, cap)

    def polyline(self, px_per_unit: float, cap: int = 512) -> np.ndarray:
        return cr.polyline(self.coefficients, self.subdivision_counts(px_per_unit, cap))

    def nearest_point_index(self, xy: ArrayLike, radius: float, scale: ArrayLike = (1.0, 1.0)) -> int | None:
        """Nearest control point within ``radius`` after scaling both axes by
        ``scale`` (pixels per unit), i.e. a radius in screen pixels."""
        d = (self._S - np.asarray(xy, dtype=np.float64)) * np.asarray(scale, dtype=np.float64)
        dist = np.hypot(d[:, 0], d[:, 1])
        i = int(np.argmin(dist))
        return i if dist[i] <= radius else None

    # -- time -> distance ----------------------------------------------------------------
    def distance(self, t: float) -> float:
        """Normalized distance at normalized time ``t`` (clipped to [0, 1])."""
        self._ensure()
        return self._solver.distance(t)

    def distance_at(self, ts: ArrayLike) -> np.ndarray:
        """Vectorized :meth:`distance`: ``(N,)`` times -> ``(N,)`` distances.

        Per query: the segment by comparison with the knot times, a first
        guess of ``u`` from a per-segment table of ``x(u)``'s inverse
        (linear interpolation, error ~1e-5), two Newton steps (error
        ~1e-16), and a safeguarded Newton/bisection for the rare queries
        where those did not converge (near a zero of ``x'``).  Works in
        chunks that stay in the CPU cache.
        """
        self._ensure()
        return self._solver.distance_at(ts)

    def locate(self, ts: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Where :meth:`distance_at` evaluates each time: ``(k, u)``, the
        segment ``(N,)`` int64 and its parameter ``(N,)`` float64 with
        ``x_k(u) == t``, for ``(N,)`` normalized times (clipped to [0, 1]).

        The same solve as :meth:`distance_at` (same segment at a knot: the
        one starting there, the last one at ``t == 1``), except that a time
        equal to the segment's start or end knot gives ``u`` exactly 0 or 1
        (the solver may stop a few ulps inside where ``x'`` vanishes there).
        NaN times give ``k == 0``, ``u == NaN``.
        """
        self._ensure()
        return self._solver.locate(ts)

    def distance_and_locate(self, ts: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(distance_at(ts), k, u)`` with ``(k, u) = locate(ts)``, from one
        solve (the trace needs both): the same values, bit for bit."""
        self._ensure()
        return self._solver.distance_and_locate(ts)

    # -- edits -----------------------------------------------------------------------------
    def _try(self, S: np.ndarray, affected: range, index: int | None, what: str) -> EditResult:
        """Apply ``S`` if the segments it changed stay monotone."""
        bad = invalid_segments(S, affected)
        if bad:
            return EditResult.refused(f"{what} refused: {_segment_reason(S, bad[0])}")
        self._S = S
        self.revision += 1
        return EditResult(True, "", index)

    def _fixed(self, i: int) -> bool:
        return i in (1, len(self._S) - 2)

    def insert_at(self, i: int, xy: ArrayLike) -> EditResult:
        """Insert a control point before index ``i`` (``2 <= i <= m-2``)."""
        p = _as_point(xy)
        if p is None:
            return EditResult.refused(BAD_POINT)
        m = len(self._S)
        if not (2 <= i <= m - 2):
            return EditResult.refused("points go between (0, 0) and (1, 1)")
        S = np.insert(self._S, i, p, axis=0)
        return self._try(S, range(i - 3, i + 1), i, "insert")

    def insert_start(self, xy: ArrayLike) -> EditResult:
        """Insert right after the fixed start (0, 0)."""
        return self.insert_at(2, xy)

    def insert_end(self, xy: ArrayLike) -> EditResult:
        """Insert right before the fixed end (1, 1)."""
        return self.insert_at(len(self._S) - 2, xy)

    def insert_nearest(self, xy: ArrayLike) -> EditResult:
        """Insert into the segment whose chord is nearest (projection inside)."""
        p = _as_point(xy)
        if p is None:
            return EditResult.refused(BAD_POINT)
        K = self._S[1:-1]
        i, _ = project_on_chords(K[:-1], K[1:], p)
        if i is None:
            return EditResult.refused("the point lies beyond the ends of every segment; "
                                      "insert at the start or end instead")
        return self.insert_at(i + 2, p)

    def _movable(self, i: int, xy):
        """``(point, None)`` when point ``i`` may be moved to ``xy`` as far as
        its index and value go, else ``(None, refusal)``."""
        p = _as_point(xy)
        if p is None:
            return None, EditResult.refused(BAD_POINT)
        if not (0 <= i < len(self._S)):
            return None, EditResult.refused(f"there is no point {i}")
        if self._fixed(i):
            return None, EditResult.refused("(0, 0) and (1, 1) are fixed")
        return p, None

    def move(self, i: int, xy: ArrayLike) -> EditResult:
        """Move point ``i`` (virtual ones too; not the fixed (0,0) / (1,1))."""
        p, refusal = self._movable(i, xy)
        if refusal is not None:
            return refusal
        S = self._S.copy()
        S[i] = p
        return self._try(S, range(i - 3, i + 1), i, "move")

    def drag(self, i: int, xy: ArrayLike) -> EditResult:
        """Move point ``i`` toward ``xy`` as far as the curve stays valid: the
        nearest allowed position on the straight way from the current
        (valid) position to ``xy``.  ``reason`` says when it stopped short."""
        p, refusal = self._movable(i, xy)
        if refusal is not None:
            return refusal
        full = self.move(i, p)
        if full.ok:
            return full
        start = self._S[i].copy()
        S = self._S.copy()
        affected = range(i - 3, i + 1)
        lo, hi = 0.0, 1.0  # lo: known valid fraction of the way
        for _ in range(48):
            mid = 0.5 * (lo + hi)
            S[i] = start + mid * (p - start)
            if invalid_segments(S, affected):
                hi = mid
            else:
                lo = mid
        if lo == 0.0:
            return EditResult(False, full.reason, i)
        S[i] = start + lo * (p - start)
        self._S = S
        self.revision += 1
        return EditResult(True, "stopped at the last valid position: " + full.reason.split(": ", 1)[-1], i)

    def remove(self, i: int) -> EditResult:
        m = len(self._S)
        if not (0 <= i < m):
            return EditResult.refused(f"there is no point {i}")
        if self._fixed(i):
            return EditResult.refused("(0, 0) and (1, 1) cannot be removed")
        if i in (0, m - 1):
            return EditResult.refused("virtual points cannot be removed (drag them instead)")
        S = np.delete(self._S, i, axis=0)
        return self._try(S, range(i - 3, i), None, "remove")

    def clear(self) -> EditResult:
        """Remove every point between (0, 0) and (1, 1), virtual ones back to
        the default: linear timing (distance == time), no ease left over."""
        self._S = np.array(DEFAULT_SPEED_POINTS, dtype=np.float64)
        self.revision += 1
        return EditResult(True)

    def reset(self) -> EditResult:
        """Back to the start-up curve (the demo's ease in and out)."""
        self._S = np.array(DEMO_SPEED_POINTS, dtype=np.float64)
        self.revision += 1
        return EditResult(True)

    def assign_checked(self, S: np.ndarray) -> None:
        """Replace the points by ``S`` that the caller has already checked
        (a pinned edit checks only the segments it changed)."""
        self._S = np.array(S, dtype=np.float64)
        self.revision += 1

    def set_points(self, points: ArrayLike) -> EditResult:
        try:
            S = np.array(points, dtype=np.float64)
        except (TypeError, ValueError):
            return EditResult.refused("speed points must be [time, distance] pairs")
        probs = problems(S)
        if probs:
            return EditResult.refused("; ".join(p.format() for p in probs))
        self._S = S
        self.revision += 1
        return EditResult(True)
