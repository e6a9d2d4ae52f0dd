"""Speed-curve validity, decided exactly: is every segment monotone?

On each segment of the speed curve (a uniform Catmull-Rom spline through
``(time, distance)`` points) the derivatives ``x'(u)`` and ``y'(u)`` are
quadratics; ``x`` must be strictly increasing and ``y`` non-decreasing on
``[0, 1]``.  A float test with a safety margin decides the clear cases;
anything near the boundary is decided in exact rational arithmetic
(:class:`fractions.Fraction` of the float inputs), so "touches zero at one
point" (an ease-in-out) is valid and "dips below zero by 1e-17" is not.
:func:`problems` checks a whole point list (and says why, per segment),
:func:`invalid_segments` the segments an edit changed.
"""
from __future__ import annotations

from collections.abc import Iterable
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.errors import Problem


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
    clear_ok, clear_bad = _clear_cases(S, ks)
    out = [int(k) for k in ks[clear_bad & ~clear_ok]]
    out += [int(k) for k in ks[~clear_ok & ~clear_bad] if not segment_valid(S, int(k))]
    return sorted(out)


def surely_valid(curves: list[np.ndarray]) -> np.ndarray:
    """For each ``(m, 2)`` float64 array of ``curves``: True when it is
    certainly a valid speed curve (finite, the fixed points in place, every
    segment one of :func:`invalid_segments`' clear cases), decided for all
    of them in one vectorized pass; False means "ask :func:`problems`",
    which then explains.  (A scene of many objects checks its curves at once.)"""
    ok = np.zeros(len(curves), dtype=bool)
    use = [j for j, S in enumerate(curves) if S.ndim == 2 and S.shape[1] == 2 and len(S) >= 4]
    if not use:
        return ok
    S = np.concatenate([curves[j] for j in use])
    sizes = np.array([len(curves[j]) for j in use])
    starts = np.cumsum(sizes) - sizes
    fixed = (S[starts + 1] == 0.0).all(axis=1) & (S[starts + sizes - 2] == 1.0).all(axis=1)
    finite = np.logical_and.reduceat(np.isfinite(S).all(axis=1), starts)
    seg_counts = sizes - 3
    ks = np.concatenate([np.arange(st, st + c) for st, c in zip(starts, seg_counts)])   # first point of each
    with np.errstate(all="ignore"):          # (a non-finite curve is not ok whatever its segments say)
        clear_ok = _clear_cases(S, ks)[0]
    seg_starts = np.cumsum(seg_counts) - seg_counts
    segs_ok = np.logical_and.reduceat(clear_ok, seg_starts)
    ok[use] = fixed & finite & segs_ok
    return ok


def _clear_cases(S: np.ndarray, ks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per segment starting at point ``ks``: whether it is one of the clear
    valid cases of :func:`segment_valid`'s test, and whether it is clearly
    invalid (both False: near a boundary, for the exact per-segment test).
    The very same float operations as ``_coord_ok``, vectorized."""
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
    return clear_ok, clear_bad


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
