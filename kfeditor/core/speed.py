"""The speed curve: normalized time -> normalized distance, kept monotonic.

Control points ``S[0..m-1]`` of ``(time, distance)``; ``S[0]``/``S[m-1]``
are virtual, ``S[1] == (0, 0)`` and ``S[m-2] == (1, 1)`` are fixed.  The
curve is the uniform Catmull-Rom spline through them (as a path with
``alpha = 0``).

Validity is decided exactly: on each segment the derivatives ``x'(u)`` and
``y'(u)`` are quadratics; ``x`` must be strictly increasing and ``y``
non-decreasing on ``[0, 1]``.  A float test with a safety margin decides
the clear cases; anything near the boundary is decided in exact rational
arithmetic (:class:`fractions.Fraction` of the float inputs), so
"touches zero at one point" (an ease-in-out) is valid and "dips below
zero by 1e-17" is not.
"""
from __future__ import annotations

import math
from collections.abc import Iterable
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core import catmull_rom as cr
from kfeditor.core.chunks import for_each_chunk
from kfeditor.core.defaults import DEFAULT_SPEED_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.edits import EditResult
from kfeditor.core.errors import Problem
from kfeditor.core.path import BAD_POINT, _as_point, project_on_chords

_CHUNK = 1 << 15   # queries per vectorized chunk (fits the CPU cache)
_TABLE = 64        # inverse-table intervals per segment

# -- exact validity ---------------------------------------------------------------


def _quad_nonneg(A, B, C) -> bool:
    """Is ``A u^2 + B u + C >= 0`` for every ``u`` in ``[0, 1]``?  Works on
    floats or Fractions; exact for Fractions."""
    if C < 0 or A + B + C < 0:
        return False
    if A > 0:
        # Interior minimum at u* = -B / (2A) when it lies in (0, 1).
        if 0 < -B < 2 * A:
            return 4 * A * C - B * B >= 0
    return True


def _power_coefficients(p0, p1, p2, p3):
    """``(a, b, c, d)`` of ``q(u) = a + b u + c u^2 + d u^3``, one coordinate
    of the uniform Catmull-Rom segment ``p1 -> p2`` (floats or Fractions:
    exact for Fractions)."""
    m1 = (p2 - p0) / 2
    m2 = (p3 - p1) / 2
    return p1, m1, 3 * (p2 - p1) - 2 * m1 - m2, 2 * (p1 - p2) + m1 + m2


def _deriv_quadratic(p0, p1, p2, p3):
    """Coefficients ``(A, B, C)`` of ``dq/du = A u^2 + B u + C`` for one
    coordinate of the uniform Catmull-Rom segment ``p1 -> p2``."""
    _, b, c, d = _power_coefficients(p0, p1, p2, p3)
    return 3 * d, 2 * c, b


def _coord_ok(vals, strict: bool) -> bool:
    """Monotonicity of one coordinate of one segment, exactly."""
    A, B, C = _deriv_quadratic(*vals)
    scale = max(abs(A), abs(B), abs(C), 1e-300)
    margin = 1e-9 * scale
    # Clear cases in floats (fast): well inside or well outside.
    if C > margin and A + B + C > margin and (A <= 0 or not (0 < -B < 2 * A) or 4 * A * C - B * B > margin * scale * 8):
        return True
    if C < -margin or A + B + C < -margin:
        return False
    F = [Fraction(v) for v in vals]
    A, B, C = _deriv_quadratic(*F)
    if not _quad_nonneg(A, B, C):
        return False
    if strict and A == 0 and B == 0 and C == 0:
        return False  # constant time: not strictly increasing
    return True


def segment_valid(S: np.ndarray, k: int) -> bool:
    """Is segment ``k`` (``S[k+1] -> S[k+2]``) monotone as the format requires (docs/mathematics.md)?"""
    q = S[k:k + 4]
    xs = [float(v) for v in q[:, 0]]
    ys = [float(v) for v in q[:, 1]]
    return _coord_ok(xs, strict=True) and _coord_ok(ys, strict=False)


def invalid_segments(S: np.ndarray, ks: Iterable[int] | None = None) -> list[int]:
    """Indices of the segments (all, or those in ``ks``) that break monotonicity."""
    n = max(len(S) - 3, 0)
    ks = np.arange(n) if ks is None else np.array([k for k in ks if 0 <= k < n], dtype=np.int64)
    if len(ks) < 8:
        return [int(k) for k in ks if not segment_valid(S, int(k))]
    # Many segments (a pinned path edit checks every pinned point's
    # neighbourhood): the clear cases of _coord_ok vectorized, with the very
    # same float operations, so the answer is identical; only the
    # near-boundary ones go through the exact per-segment test.
    S = np.asarray(S, dtype=np.float64)
    q = np.stack([S[ks + r] for r in range(4)])            # (4, K, 2)
    m1 = (q[2] - q[0]) / 2
    m2 = (q[3] - q[1]) / 2
    c = 3 * (q[2] - q[1]) - 2 * m1 - m2
    d = 2 * (q[1] - q[2]) + m1 + m2
    A, B, C = 3 * d, 2 * c, m1
    scale = np.maximum(np.maximum(np.abs(A), np.abs(B)), np.maximum(np.abs(C), 1e-300))
    margin = 1e-9 * scale
    end = A + B + C
    no_dip = (A <= 0) | ~((0 < -B) & (-B < 2 * A)) | (4 * A * C - B * B > margin * scale * 8)
    # A*u^2 + B*u + C >= C + min(B, 0) + min(A, 0) on [0, 1]: also clear when
    # the quadratic is nearly linear (A and B rounding noise of a straight run).
    floor_ok = C + np.minimum(B, 0) + np.minimum(A, 0) > margin
    clear_ok = (((C > margin) & (end > margin) & no_dip) | floor_ok).all(axis=1)
    clear_bad = ((C < -margin) | (end < -margin)).any(axis=1)
    out = [int(k) for k in ks[clear_bad & ~clear_ok]]
    out += [int(k) for k in ks[~clear_ok & ~clear_bad] if not segment_valid(S, int(k))]
    return sorted(out)


def problems(points: ArrayLike) -> list[Problem]:
    """Every reason ``points`` is not a valid speed curve; empty if valid.
    Locations are relative (``"[3]"``); the scene loader prefixes them."""
    try:
        S = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
        return [Problem("", "speed points must be [time, distance] pairs of numbers")]
    if S.ndim != 2 or S.shape[1] != 2:
        return [Problem("", "speed points must be [time, distance] pairs")]
    m = len(S)
    if m < 4:
        return [Problem("", f"a speed curve needs at least 4 points (2 virtual + (0, 0) + (1, 1)), got {m}")]
    out = []
    if not np.all(np.isfinite(S)):
        return [Problem("", "speed points must be finite")]
    if not (S[1, 0] == 0.0 and S[1, 1] == 0.0):
        out.append(Problem("[1]", f"must be [0, 0] (the fixed start), not {_fmt(S[1])}"))
    if not (S[m - 2, 0] == 1.0 and S[m - 2, 1] == 1.0):
        out.append(Problem(f"[{m - 2}]", f"must be [1, 1] (the fixed end), not {_fmt(S[m - 2])}"))
    if out:
        return out
    for k in invalid_segments(S):
        out.append(Problem(f"[{k + 1}]", _segment_reason(S, k)))
    return out


def _fmt(p) -> str:
    return f"[{p[0]:.6g}, {p[1]:.6g}]"


def _segment_reason(S: np.ndarray, k: int) -> str:
    a, b = S[k + 1], S[k + 2]
    where = f"the curve from {_fmt(a)} to {_fmt(b)}"
    if not _coord_ok([float(v) for v in S[k:k + 4, 0]], strict=True):
        if b[0] <= a[0]:
            return f"{where} goes back in time (times must increase)"
        return f"{where} folds back in time between its points"
    if b[1] < a[1]:
        return f"{where} goes down (distance must not decrease)"
    return f"{where} overshoots: its distance goes down between the points"


# -- the class -------------------------------------------------------------------------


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
        self._cursor = 0
        self._built_for = -1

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
        S = self._S
        self._C = cr.segment_coefficients(S, 0.0)           # (K, 4, 2)
        self._T = S[1:-1, 0].copy()                          # segment start/end times
        self._cx = [np.ascontiguousarray(self._C[:, j, 0]) for j in range(4)]
        self._cy = [np.ascontiguousarray(self._C[:, j, 1]) for j in range(4)]
        self._c2 = 2.0 * self._cx[2]
        self._d3 = 3.0 * self._cx[3]
        self._inv_dt = 1.0 / np.diff(self._T)
        self._cursor = 0
        self._built_for = self.revision

    @property
    def coefficients(self) -> np.ndarray:
        self._ensure()
        return self._C

    def evaluate(self, k: ArrayLike, u: ArrayLike) -> np.ndarray:
        C = self.coefficients
        u = np.atleast_1d(np.asarray(u, dtype=np.float64))
        k = np.broadcast_to(np.asarray(k, dtype=np.int64), u.shape)
        return cr.evaluate(C[k], u)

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
    def _segment_of(self, t: float) -> int:
        T = self._T
        k = self._cursor
        last = len(T) - 2
        if T[k] <= t < T[k + 1] or (k == last and t >= T[k]):
            return k
        if k < last and T[k + 1] <= t < (T[k + 2] if k + 2 <= last else math.inf):
            self._cursor = k + 1
            return k + 1
        k = int(np.searchsorted(T, t, "right")) - 1
        k = min(max(k, 0), last)
        self._cursor = k
        return k

    def distance(self, t: float) -> float:
        """Normalized distance at normalized time ``t`` (clipped to [0, 1])."""
        self._ensure()
        t = float(t)
        if math.isnan(t):
            return math.nan
        t = min(max(t, 0.0), 1.0)
        if t <= 0.0:
            return 0.0
        if t >= 1.0:
            return 1.0
        k = self._segment_of(t)
        a, b, c, d = (float(self._C[k, j, 0]) for j in range(4))
        t0, t1 = float(self._T[k]), float(self._T[k + 1])
        b1, c1 = b + 2 * c + 3 * d, c + 3 * d
        u = (t - t0) / (t1 - t0)
        lo, hi = 0.0, 1.0
        for _ in range(200):
            # Residual about the nearer end (exact knot time), as in
            # _solve_safeguarded, so a vanishing time slope at an end costs
            # no precision.
            if u < 0.5:
                f = (t0 - t) + u * (b + u * (c + d * u))
            else:
                v = u - 1.0
                f = (t1 - t) + v * (b1 + v * (c1 + d * v))
            if f == 0.0:
                break
            if f < 0:
                lo = u
            else:
                hi = u
            fp = (3 * d * u + 2 * c) * u + b
            un = u - f / fp if fp > 0 else -1.0
            if not (lo < un < hi or un == u):   # un == u: converged (u may equal a bound)
                un = 0.5 * (lo + hi)
            if abs(un - u) <= 4e-16:
                u = un
                break
            u = un
        if abs((3 * d * u + 2 * c) * u + b) / (t1 - t0) < 1e-3:
            u = float(self._refine_stationary(np.array([k]), np.array([t]), np.array([u]))[0])
        ya, yb, yc, yd = (float(self._C[k, j, 1]) for j in range(4))
        return min(max(((yd * u + yc) * u + yb) * u + ya, 0.0), 1.0)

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
        t_all = np.clip(np.atleast_1d(np.asarray(ts, dtype=np.float64)).ravel(), 0.0, 1.0)
        nan = np.isnan(t_all)
        if nan.any():  # NaN in, NaN out (never an index error)
            t_all = np.where(nan, 0.0, t_all)
        out = np.empty(len(t_all))
        self._inverse_table()            # built once, before chunks may run in threads

        def work(lo, hi):
            out[lo:hi] = self._distance_chunk(t_all[lo:hi])
        for_each_chunk(len(t_all), work)
        out[t_all >= 1.0] = 1.0
        out[t_all <= 0.0] = 0.0
        if nan.any():
            out[nan] = np.nan
        return out

    def _inverse_table(self):
        """``u`` at ``_TABLE + 1`` equally spaced times of every segment."""
        if getattr(self, "_inv_for", -1) == self.revision:
            return self._inv
        K = self.n_segments
        tau = np.linspace(0.0, 1.0, _TABLE + 1)
        T = self._T
        k = np.repeat(np.arange(K), _TABLE + 1)
        tt = np.tile(tau, K)
        u = self._solve_safeguarded(k, T[k] + tt * (T[k + 1] - T[k]), tt.copy()).reshape(K, _TABLE + 1)
        u[:, 0], u[:, -1] = 0.0, 1.0
        self._inv = u.ravel()
        self._inv_for = self.revision
        return self._inv

    def _solve_safeguarded(self, k, t, u):
        """Newton with a bisection bracket on ``x_k(u) = t``; any start ``u``.

        The residual is evaluated about the nearer end of the segment, where
        ``x`` equals a knot time exactly: ``(T0 - t) + u (b + u (c + d u))``
        near ``u = 0`` and ``(T1 - t) + v (b1 + v (c1 + d v))`` with
        ``v = u - 1`` near ``u = 1``.  Both differences are exact, so where
        the time slope vanishes at an end (an ease in time) the root is
        still found to full precision.
        """
        a, b, c, d = (col[k] for col in self._cx)
        t0, t1 = self._T[k], self._T[k + 1]
        b1 = b + 2.0 * c + 3.0 * d
        c1 = c + 3.0 * d
        lo = np.zeros_like(u)
        hi = np.ones_like(u)
        for _ in range(200):
            v = u - 1.0
            near0 = u < 0.5
            f = np.where(near0, (t0 - t) + u * (b + u * (c + d * u)), (t1 - t) + v * (b1 + v * (c1 + d * v)))
            neg = f < 0
            lo = np.where(neg, u, lo)
            hi = np.where(neg | (f == 0), hi, u)
            fp = (3.0 * d * u + 2.0 * c) * u + b
            with np.errstate(divide="ignore", invalid="ignore"):
                un = u - f / fp
            # Keep a Newton step inside the bracket; one that lands back on u
            # has converged (u may equal the bound it just set).
            un = np.where(((un > lo) & (un < hi)) | (un == u), un, 0.5 * (lo + hi))
            un = np.where(f == 0, u, un)
            step = np.abs(un - u)
            u = un
            if np.all(step <= 4e-16):
                break
        return u

    def _refine_stationary(self, k, t, u):
        """Where the time slope vanishes inside a segment (x' has a double
        root, valid when it only touches 0), ``x(u) = t`` is ill-conditioned:
        a float residual carries ~1e-16 of noise, which moves the root by its
        cube root (~5e-6).  Those few queries are bisected with the residual
        computed exactly (rational arithmetic on the control points), to
        one ulp of u.  Ends are handled by the residual about the nearer knot."""
        near = np.flatnonzero(
            (np.abs((3.0 * self._cx[3][k] * u + 2.0 * self._cx[2][k]) * u + self._cx[1][k]) * self._inv_dt[k] < 1e-3)
            & (u > 1e-3) & (u < 1.0 - 1e-3))
        if not len(near):
            return u
        u = u.copy()
        for i in near:
            coef = self._exact_coefficients(int(k[i]))
            target = Fraction(float(t[i]))
            lo, hi = 0.0, 1.0
            while True:
                mid = 0.5 * (lo + hi)
                if mid <= lo or mid >= hi:
                    break
                m = Fraction(mid)
                if ((coef[3] * m + coef[2]) * m + coef[1]) * m + coef[0] < target:
                    lo = mid
                else:
                    hi = mid
            u[i] = lo
        return u

    def _exact_coefficients(self, k: int):
        """Exact power-basis coefficients of x on segment ``k`` (Fractions of
        the float control points), cached per revision."""
        cache = getattr(self, "_exact", None)
        if cache is None or cache[0] != self.revision:
            cache = self._exact = (self.revision, {})
        if k not in cache[1]:
            cache[1][k] = _power_coefficients(*(Fraction(float(v)) for v in self._S[k:k + 4, 0]))
        return cache[1][k]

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
        t_all = np.clip(np.atleast_1d(np.asarray(ts, dtype=np.float64)).ravel(), 0.0, 1.0)
        nan = np.isnan(t_all)
        if nan.any():
            t_all = np.where(nan, 0.0, t_all)
        k_out = np.empty(len(t_all), dtype=np.int64)
        u_out = np.empty(len(t_all))
        self._inverse_table()

        def work(lo, hi):
            k_out[lo:hi], u_out[lo:hi] = self._locate_chunk(t_all[lo:hi])
        for_each_chunk(len(t_all), work)
        u_out[t_all == self._T[k_out]] = 0.0
        u_out[t_all == self._T[k_out + 1]] = 1.0
        u_out[nan] = np.nan
        return k_out, u_out

    def _distance_chunk(self, t):
        k, u = self._locate_chunk(t)
        ya, yb, yc, yd = (col[k] for col in self._cy)
        y = ((yd * u + yc) * u + yb) * u + ya
        np.clip(y, 0.0, 1.0, out=y)
        return y

    def _locate_chunk(self, t):
        T = self._T
        K = len(T) - 1
        if K <= 16:
            k = np.zeros(len(t), dtype=np.int64)
            for j in range(1, K):
                k += t >= T[j]
        else:
            k = np.clip(np.searchsorted(T, t, "right") - 1, 0, K - 1)
        inv = self._inverse_table()
        idt = self._inv_dt[k]
        tau = (t - T[k]) * idt
        np.clip(tau, 0.0, 1.0, out=tau)
        x = tau * _TABLE
        j = np.minimum(x.astype(np.int64), _TABLE - 1)
        x -= j
        j += k * (_TABLE + 1)
        u0 = inv[j]
        u = u0 + x * (inv[j + 1] - u0)
        a, b, c, d = (col[k] for col in self._cx)
        b2, d3 = self._c2[k], self._d3[k]
        for _ in range(2):
            f = ((d * u + c) * u + b) * u + a
            f -= t
            fp = (d3 * u + b2) * u + b
            with np.errstate(divide="ignore", invalid="ignore"):
                step = f / fp
            u -= step
        # Newton converges quadratically where x' is not tiny: after a last
        # step of size e the error is about |x''/2x'| e^2 < 1e-3 e^2 / dt ...
        # so |step| <= 1e-7 with x' > 1e-3 dt leaves < 1e-11 in u.  Elsewhere
        # (or if a step left [0, 1]) redo those queries the careful way.
        bad = ~((np.abs(step) <= 1e-7) & (u >= 0.0) & (u <= 1.0) & (np.abs(fp) * idt > 1e-3))
        if bad.any():
            u[bad] = self._solve_safeguarded(k[bad], t[bad], np.clip(np.nan_to_num(u[bad], nan=0.5), 0, 1))
            u[bad] = self._refine_stationary(k[bad], t[bad], u[bad])
        return k, u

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
