"""Time to distance on a speed curve: solving ``x(u) = t`` per segment.

:class:`TimeSolver` holds one revision of a speed curve's points (their
segment coefficients, knot times and the tables built from them) and maps
normalized times to the segment and parameter where ``x_k(u) == t``, and so
to distances.  The scalar :meth:`TimeSolver.distance` keeps a cursor of the
last segment found (amortized O(1) for increasing times) and runs a
safeguarded Newton iteration; the vectorized :meth:`TimeSolver.distance_at`
and :meth:`TimeSolver.locate` start from a per-segment table of ``x(u)``'s
inverse, take two Newton steps and redo the rare unconverged queries with
the safeguarded solve.  Where the time slope vanishes inside a segment the
root is bisected with the residual computed exactly (rational arithmetic).
:class:`kfeditor.core.timing.speed.SpeedCurve` builds one solver per revision.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.chunks import for_each_chunk
from kfeditor.core.timing.speed_validity import _power_coefficients

_TABLE = 64        # inverse-table intervals per segment
_TABLE_BLOCK = 2048  # segments whose table is solved at once (bounds the solve's temporaries)


def bracketed_newton(residual: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
                     u: np.ndarray) -> np.ndarray:
    """Solve ``f(u) = 0`` on ``[0, 1]`` elementwise for an ``f`` that rises
    through its root (negative below, positive above), from any start ``u``:
    Newton steps kept inside a bisection bracket, to ``|du| <= 4e-16`` or
    200 steps.  ``residual(u)`` returns ``(f(u), f'(u))``; the caller picks
    how ``f`` is evaluated (e.g. about the nearer knot).  Serves
    :meth:`TimeSolver._solve_safeguarded` (time to ``u``) and
    :func:`kfeditor.core.timing.arrivals._solve_safeguarded` (distance to ``u``)."""
    lo = np.zeros_like(u)
    hi = np.ones_like(u)
    for _ in range(200):
        f, fp = residual(u)
        neg = f < 0
        lo = np.where(neg, u, lo)
        hi = np.where(neg | (f == 0), hi, u)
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


class TimeSolver:
    """``x(u) = t`` on every segment of the (valid) speed points ``S``
    ``(m, 2)``; ``S`` must not change while the solver is used."""

    def __init__(self, S: np.ndarray):
        self._S = S
        self.C = cr.segment_coefficients(S, 0.0)            # (K, 4, 2)
        self._T = S[1:-1, 0].copy()                          # segment start/end times
        self._cx = [np.ascontiguousarray(self.C[:, j, 0]) for j in range(4)]
        self._cy = [np.ascontiguousarray(self.C[:, j, 1]) for j in range(4)]
        self._c2 = 2.0 * self._cx[2]
        self._d3 = 3.0 * self._cx[3]
        self._inv_dt = 1.0 / np.diff(self._T)
        self._cursor = 0
        self._inv: np.ndarray | None = None
        self._exact: dict[int, tuple[Fraction, Fraction, Fraction, Fraction]] = {}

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
        """:meth:`SpeedCurve.distance <kfeditor.core.timing.speed.SpeedCurve.distance>`."""
        t = float(t)
        if math.isnan(t):
            return math.nan
        t = min(max(t, 0.0), 1.0)
        if t <= 0.0:
            return 0.0
        if t >= 1.0:
            return 1.0
        k = self._segment_of(t)
        a, b, c, d = (float(self.C[k, j, 0]) for j in range(4))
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
        ya, yb, yc, yd = (float(self.C[k, j, 1]) for j in range(4))
        return min(max(((yd * u + yc) * u + yb) * u + ya, 0.0), 1.0)

    def distance_at(self, ts: ArrayLike) -> np.ndarray:
        """:meth:`SpeedCurve.distance_at <kfeditor.core.timing.speed.SpeedCurve.distance_at>`."""
        return self._solve(ts, distance=True, location=False)[0]

    def _solve(self, ts: ArrayLike, distance: bool, location: bool) -> tuple:
        """The solve behind :meth:`distance_at`, :meth:`locate` and
        :meth:`distance_and_locate`: ``(d, k, u)``, each None unless asked
        for.  Times are clipped to [0, 1]; NaN in, NaN out (never an index
        error); at a knot ``u`` is exactly 0 or 1."""
        t_all = np.clip(np.atleast_1d(np.asarray(ts, dtype=np.float64)).ravel(), 0.0, 1.0)
        nan = np.isnan(t_all)
        if nan.any():
            t_all = np.where(nan, 0.0, t_all)
        n = len(t_all)
        d_out = np.empty(n) if distance else None
        k_out = np.empty(n, dtype=np.int64) if location else None
        u_out = np.empty(n) if location else None
        self._inverse_table()            # built once, before chunks may run in threads

        def work(lo, hi):
            k, u = self._locate_chunk(t_all[lo:hi])
            if distance:
                d_out[lo:hi] = self._distance_of(k, u)
            if location:
                k_out[lo:hi], u_out[lo:hi] = k, u
        for_each_chunk(n, work)
        if distance:
            d_out[t_all >= 1.0] = 1.0
            d_out[t_all <= 0.0] = 0.0
            d_out[nan] = np.nan
        if location:
            u_out[t_all == self._T[k_out]] = 0.0
            u_out[t_all == self._T[k_out + 1]] = 1.0
            u_out[nan] = np.nan
        return d_out, k_out, u_out

    def _inverse_table(self):
        """``u`` at ``_TABLE + 1`` equally spaced times of every segment."""
        if self._inv is not None:
            return self._inv
        K = len(self._T) - 1
        tau = np.linspace(0.0, 1.0, _TABLE + 1)
        T = self._T
        u = np.empty((K, _TABLE + 1))
        # In blocks of segments: the solve's temporaries (some twenty
        # arrays of the block's queries) stay bounded however many speed
        # points there are; only the table itself (520 bytes a segment) grows.
        for lo in range(0, K, _TABLE_BLOCK):
            hi = min(lo + _TABLE_BLOCK, K)
            k = np.repeat(np.arange(lo, hi), _TABLE + 1)
            tt = np.tile(tau, hi - lo)
            u[lo:hi] = self._solve_safeguarded(k, T[k] + tt * (T[k + 1] - T[k]), tt.copy()).reshape(hi - lo, -1)
        u[:, 0], u[:, -1] = 0.0, 1.0
        self._inv = u.ravel()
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

        def residual(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            v = u - 1.0
            near0 = u < 0.5
            f = np.where(near0, (t0 - t) + u * (b + u * (c + d * u)), (t1 - t) + v * (b1 + v * (c1 + d * v)))
            return f, (3.0 * d * u + 2.0 * c) * u + b

        return bracketed_newton(residual, u)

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
        the float control points), cached."""
        if k not in self._exact:
            self._exact[k] = _power_coefficients(*(Fraction(float(v)) for v in self._S[k:k + 4, 0]))
        return self._exact[k]

    def locate(self, ts: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`SpeedCurve.locate <kfeditor.core.timing.speed.SpeedCurve.locate>`."""
        return self._solve(ts, distance=False, location=True)[1:]

    def distance_and_locate(self, ts: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(distance_at(ts), *locate(ts))`` from one solve: the same values,
        bit for bit, as the two calls."""
        return self._solve(ts, distance=True, location=True)

    def _distance_of(self, k, u):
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
