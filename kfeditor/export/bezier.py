"""What export builds on cubic Beziers (no Path, no scene): arc lengths,
parameters at arc-length fractions (how Lottie players move along a spatial
Bezier), the CSS/Lottie easing solve, the bounds of a path's Beziers.

The Bezier primitives themselves (Bernstein basis, evaluation, derivatives,
de Casteljau split, power-basis conversion) live in
:mod:`kfeditor.core.curves.bezier`; ``cubic_points``, ``cubic_derivatives`` and
``split`` are importable from here too.  Control points are ``(..., 4, 2)``
arrays ``[B0, B1, B2, B3]``; ``u`` is the Bezier parameter in ``[0, 1]``.
Everything is float64 and vectorized.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.curves.bezier import bernstein, cubic_derivatives, cubic_points, split
from kfeditor.core.curves.catmull_rom import norms  # hypot-safe lengths (tiny paths)

if TYPE_CHECKING:
    from kfeditor.core.curves.path import MotionPath

__all__ = ["cubic_derivatives", "cubic_lengths", "cubic_points", "params_at_length_fraction", "path_bounds",
           "points_at_length_fraction", "solve_ease", "solve_monotone", "split"]

# 16-point Gauss-Legendre rule on [0, 1]: exact for polynomials of degree 31.
_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)
_GL_X = 0.5 * (_GL_X + 1.0)
_GL_W = 0.5 * _GL_W


def cubic_lengths(ctrl: ArrayLike, pieces: int = 64) -> np.ndarray:
    """Arc length of each cubic ``(S, 4, 2) -> (S,)``: Gauss-Legendre
    (16 points) on ``pieces`` equal parameter intervals.  Relative error
    well below 1e-12 for the smooth curves here; a cusp (speed -> 0 at an
    interior point) converges more slowly but still far below 1e-9."""
    c = np.asarray(ctrl, dtype=np.float64)
    if c.shape[0] == 0:
        return np.zeros(0)
    edges = np.linspace(0.0, 1.0, pieces + 1)
    u = (edges[:-1, None] + (edges[1:] - edges[:-1])[:, None] * _GL_X[None, :]).ravel()
    w = np.tile(_GL_W / pieces, pieces)
    speed = norms(cubic_derivatives(c, u))
    return speed @ w


def solve_ease(x1: ArrayLike, y1: ArrayLike, x2: ArrayLike, y2: ArrayLike, x: ArrayLike) -> np.ndarray:
    """The CSS/Lottie easing curve: the cubic Bezier from (0, 0) through
    ``(x1, y1)``, ``(x2, y2)`` to (1, 1); returns ``y`` where its ``x``
    equals ``x`` (array in ``[0, 1]``).  ``x1, x2`` must lie in ``[0, 1]``
    (then ``x(u)`` is monotonic).  Solved by bisection to ~1e-15."""
    x = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    lo = np.zeros_like(x)
    hi = np.ones_like(x)

    def ease(u, p1, p2):
        # the Bernstein form with end values 0 and 1 (the zero term dropped)
        _, b1, b2, b3 = bernstein(u)
        return b1 * p1 + b2 * p2 + b3

    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = ease(mid, x1, x2) < x
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return ease(0.5 * (lo + hi), y1, y2)


def params_at_length_fraction(ctrl: ArrayLike, frac: ArrayLike, samples: int = 2048) -> np.ndarray:
    """Parameters ``u (M,)`` at arc-length fractions ``frac (M,)`` along ONE
    cubic ``ctrl (4, 2)``: a dense cumulative-length table (``samples``
    Gauss-integrated pieces) then Newton steps, accurate to ~1e-12 of the
    curve length.  A zero-length curve gives ``u = frac``."""
    c = np.asarray(ctrl, dtype=np.float64)[None]
    frac = np.clip(np.asarray(frac, dtype=np.float64), 0.0, 1.0)
    edges = np.linspace(0.0, 1.0, samples + 1)
    u = (edges[:-1, None] + (1.0 / samples) * _GL_X[None, :]).ravel()
    speed = norms(cubic_derivatives(c, u)[0]).reshape(samples, -1)
    piece = speed @ (_GL_W / samples)
    cum = np.concatenate([[0.0], np.cumsum(piece)])
    total = cum[-1]
    if total <= 0.0:
        return frac.copy()
    target = frac * total
    k = np.clip(np.searchsorted(cum, target, side="right") - 1, 0, samples - 1)
    a, b = edges[k], edges[k + 1]
    w = np.where(piece[k] > 0, (target - cum[k]) / np.where(piece[k] > 0, piece[k], 1.0), 0.0)
    uu = a + np.clip(w, 0.0, 1.0) * (b - a)
    for _ in range(3):
        h = uu - a
        nodes = a[:, None] + h[:, None] * _GL_X[None, :]
        sp = norms(cubic_derivatives(c, nodes.ravel())[0]).reshape(nodes.shape)
        s_uu = cum[k] + (sp @ _GL_W) * h
        sp_uu = norms(cubic_derivatives(c, uu)[0])
        ok = sp_uu > 1e-300
        uu = np.where(ok, uu - (s_uu - target) / np.where(ok, sp_uu, 1.0), uu)
        uu = np.clip(uu, a, b)
    uu[frac <= 0.0] = 0.0
    uu[frac >= 1.0] = 1.0
    return uu


def points_at_length_fraction(ctrl: ArrayLike, frac: ArrayLike, samples: int = 2048) -> np.ndarray:
    """Points at arc-length fractions ``frac (M,)`` along ONE cubic
    ``ctrl (4, 2)``, the way Lottie players move along a spatial Bezier
    (constant speed along the curve); see :func:`params_at_length_fraction`."""
    c = np.asarray(ctrl, dtype=np.float64)
    return cubic_points(c[None], params_at_length_fraction(c, frac, samples))[0]


def solve_monotone(values: Callable[[float], float], target: float, lo: float = 0.0, hi: float = 1.0,
                   iterations: int = 64) -> float:
    """Smallest ``u`` in ``[lo, hi]`` with ``values(u) >= target`` for a
    non-decreasing scalar function (bisection, ~1e-19 in ``u``)."""
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if values(mid) < target:
            lo = mid
        else:
            hi = mid
    return hi


def path_bounds(path: MotionPath) -> tuple[float, float, float, float]:
    """Bounding box (scene units) of the virtual keyframes and every Bezier
    control point of the path (which contain the curve)."""
    pts = [np.asarray(path.points, dtype=np.float64).reshape(-1, 2)]
    if path.n_segments > 0:
        pts.append(np.asarray(path.bezier_segments(), dtype=np.float64).reshape(-1, 2))
    p = np.concatenate(pts)
    return (*p.min(axis=0), *p.max(axis=0))
