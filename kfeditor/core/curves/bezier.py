"""Cubic Beziers: the one place for the Bernstein basis, evaluation,
derivatives, de Casteljau subdivision and the power-basis conversion.

Pure array functions, float64, vectorized.  Control points are ``(..., 4,
D)`` arrays ``[B0, B1, B2, B3]``; ``u`` is the Bezier parameter in ``[0, 1]``.
The core uses the conversion (``MotionPath.bezier_segments``); export builds its
lengths, easing and arc-length helpers on the rest
(:mod:`kfeditor.export.bezier`).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def bernstein(u: float | np.ndarray) -> tuple[float | np.ndarray, ...]:
    """The cubic Bernstein basis ``((1-u)^3, 3(1-u)^2 u, 3(1-u) u^2, u^3)``
    at ``u`` (a float or an array; the four results broadcast like ``u``).
    Evaluated as products of ``u`` and ``1 - u`` (stable on ``[0, 1]``)."""
    v = 1.0 - u
    return v * v * v, 3.0 * v * v * u, 3.0 * v * u * u, u * u * u


def cubic_value(p: ArrayLike, u: float | np.ndarray) -> float | np.ndarray:
    """One coordinate of a cubic Bezier: ``p = (p0, p1, p2, p3)`` (floats, or
    arrays that broadcast with ``u``) at ``u``."""
    b0, b1, b2, b3 = bernstein(u)
    return b0 * p[0] + b1 * p[1] + b2 * p[2] + b3 * p[3]


def cubic_points(ctrl: ArrayLike, u: ArrayLike) -> np.ndarray:
    """Points of cubic Beziers.  ``ctrl (S, 4, D)``, ``u (M,)`` ->
    ``(S, M, D)``, in the Bernstein form."""
    c = np.asarray(ctrl, dtype=np.float64)
    b0, b1, b2, b3 = bernstein(np.asarray(u, dtype=np.float64)[None, :, None])
    return b0 * c[:, None, 0] + b1 * c[:, None, 1] + b2 * c[:, None, 2] + b3 * c[:, None, 3]


def cubic_derivatives(ctrl: ArrayLike, u: ArrayLike) -> np.ndarray:
    """d/du of :func:`cubic_points`, same shapes: three times the quadratic
    Bezier of the control point differences (the hodograph)."""
    c = np.asarray(ctrl, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)[None, :, None]
    v = 1.0 - u
    d0, d1, d2 = (c[:, None, 1] - c[:, None, 0]), (c[:, None, 2] - c[:, None, 1]), (c[:, None, 3] - c[:, None, 2])
    return 3.0 * (v * v * d0 + 2.0 * v * u * d1 + u * u * d2)


def split(ctrl: ArrayLike, ua: float, ub: float) -> np.ndarray:
    """The piece ``ua <= u <= ub`` of one cubic ``ctrl (4, D)`` as its own
    cubic ``(4, D)`` (exact: blossoming / de Casteljau)."""
    c = np.asarray(ctrl, dtype=np.float64)

    def blossom(a, b, d):
        p = c.copy()
        for t in (a, b, d):
            p = p[:-1] + t * (p[1:] - p[:-1])
        return p[0]

    return np.array([blossom(ua, ua, ua), blossom(ua, ua, ub), blossom(ua, ub, ub), blossom(ub, ub, ub)])


def bezier_from_coefficients(C: ArrayLike) -> np.ndarray:
    """Exact cubic Bezier control points ``(S, 4, D)`` of power-basis segments
    ``C[k] = (a, b, c, d)``, ``p(u) = a + b u + c u^2 + d u^3``."""
    C = np.asarray(C, dtype=np.float64)
    B = np.empty_like(C)
    a, b, c, d = C[:, 0], C[:, 1], C[:, 2], C[:, 3]
    B[:, 0] = a
    B[:, 1] = a + b / 3.0
    B[:, 2] = a + (2.0 * b + c) / 3.0
    B[:, 3] = a + b + c + d
    return B
